/*
 * stabnoise ${version}: quadratic B-spline noise of a ${shape} table.
 * Values lie in [${lo}, ${hi}] (the noise's output range); seed: ${seed}.
 * Point component k indexes table axis k; table value i sits at lattice coordinate i; periodic.
 * Per axis: m = ceil(p - 1/2), t = m - (p - 1/2); weights t^2/2, 1 - t^2/2 - (1-t)^2/2, (1-t)^2/2
 * on cells m-1, m, m+1 (mod size); 2D/3D is the tensor product (Yoon & Lee 2007, Cook & DeRose 2005).
 */
#ifndef ${NAME}_H
#define ${NAME}_H

#include <math.h>

#define ${NAME}_DIM ${dim}
#if DIM == 1
#define ${NAME}_SIZE0 ${size0}
#elif DIM == 2
#define ${NAME}_SIZE0 ${size0}
#define ${NAME}_SIZE1 ${size1}
#elif DIM == 3
#define ${NAME}_SIZE0 ${size0}
#define ${NAME}_SIZE1 ${size1}
#define ${NAME}_SIZE2 ${size2}
#endif
#define ${NAME}_LO ${lo}
#define ${NAME}_HI ${hi}
#define ${NAME}_FBM_OCTAVES ${octaves}
#define ${NAME}_FBM_LACUNARITY ${lacunarity}
#define ${NAME}_FBM_GAIN ${gain}
#define ${NAME}_MAX_OCTAVES ${max_octaves}

/* The table in C order (the last axis varies fastest). */
#if DIM == 1
static const float ${name}_table[${NAME}_SIZE0] = {
#elif DIM == 2
static const float ${name}_table[${NAME}_SIZE0 * ${NAME}_SIZE1] = {
#elif DIM == 3
static const float ${name}_table[${NAME}_SIZE0 * ${NAME}_SIZE1 * ${NAME}_SIZE2] = {
#endif
${values}
};

/* Cells m-1, m, m+1 (wrapped into [0, n)), their quadratic B-spline weights along one axis and the
   weights' derivatives d/dp (-t, 2t - 1, 1 - t). */
static inline void ${name}_axis(double p, long n, long cells[3], double weights[3], double slopes[3])
{
    double m = ceil(p - 0.5);
    double t = m - (p - 0.5);
    long c = (long)fmod(m, (double)n);
    if (c < 0) c += n;
    weights[0] = 0.5 * t * t;
    weights[1] = 1.0 - 0.5 * t * t - 0.5 * (1.0 - t) * (1.0 - t);
    weights[2] = 0.5 * (1.0 - t) * (1.0 - t);
    slopes[0] = -t;
    slopes[1] = 2.0 * t - 1.0;
    slopes[2] = 1.0 - t;
    cells[0] = c == 0 ? n - 1 : c - 1;
    cells[1] = c;
    cells[2] = c == n - 1 ? 0 : c + 1;
}

/* The noise at point (x0, ...) and its analytic gradient (d/dx_k along table axis k, as TableNoise.gradient)
   in one pass over the 3^d table values: result = {value, gradient...}. */
#if DIM == 1
static inline void ${name}_value_gradient(double x0, double result[2])
{
    long c0[3];
    double w0[3], d0[3];
    ${name}_axis(x0, ${NAME}_SIZE0, c0, w0, d0);
    result[0] = result[1] = 0.0;
    for (int i = 0; i < 3; ++i) {
        double v = ${name}_table[c0[i]];
        result[0] += w0[i] * v;
        result[1] += d0[i] * v;
    }
}
#elif DIM == 2
static inline void ${name}_value_gradient(double x0, double x1, double result[3])
{
    long c0[3], c1[3];
    double w0[3], w1[3], d0[3], d1[3];
    ${name}_axis(x0, ${NAME}_SIZE0, c0, w0, d0);
    ${name}_axis(x1, ${NAME}_SIZE1, c1, w1, d1);
    result[0] = result[1] = result[2] = 0.0;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            double v = ${name}_table[(c0[i] * ${NAME}_SIZE1 + c1[j])];
            result[0] += w0[i] * w1[j] * v;
            result[1] += d0[i] * w1[j] * v;
            result[2] += w0[i] * d1[j] * v;
        }
}
#elif DIM == 3
static inline void ${name}_value_gradient(double x0, double x1, double x2, double result[4])
{
    long c0[3], c1[3], c2[3];
    double w0[3], w1[3], w2[3], d0[3], d1[3], d2[3];
    ${name}_axis(x0, ${NAME}_SIZE0, c0, w0, d0);
    ${name}_axis(x1, ${NAME}_SIZE1, c1, w1, d1);
    ${name}_axis(x2, ${NAME}_SIZE2, c2, w2, d2);
    result[0] = result[1] = result[2] = result[3] = 0.0;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            for (int k = 0; k < 3; ++k) {
                double v = ${name}_table[((c0[i] * ${NAME}_SIZE1 + c1[j]) * ${NAME}_SIZE2 + c2[k])];
                result[0] += w0[i] * w1[j] * w2[k] * v;
                result[1] += d0[i] * w1[j] * w2[k] * v;
                result[2] += w0[i] * d1[j] * w2[k] * v;
                result[3] += w0[i] * w1[j] * d2[k] * v;
            }
}
#endif

/* The noise at point (x0, ...): x_k indexes table axis k; the value lies in [${NAME}_LO, ${NAME}_HI].
   ${name}_gradient gives its analytic gradient (1D: returns it; 2D, 3D: writes gradient[k]). */
#if DIM == 1
static inline double ${name}(double x0)
{
    double result[2];
    ${name}_value_gradient(x0, result);
    return result[0];
}

static inline double ${name}_gradient(double x0)
{
    double result[2];
    ${name}_value_gradient(x0, result);
    return result[1];
}
#elif DIM == 2
static inline double ${name}(double x0, double x1)
{
    double result[3];
    ${name}_value_gradient(x0, x1, result);
    return result[0];
}

static inline void ${name}_gradient(double x0, double x1, double gradient[2])
{
    double result[3];
    ${name}_value_gradient(x0, x1, result);
    gradient[0] = result[1];
    gradient[1] = result[2];
}
#elif DIM == 3
static inline double ${name}(double x0, double x1, double x2)
{
    double result[4];
    ${name}_value_gradient(x0, x1, x2, result);
    return result[0];
}

static inline void ${name}_gradient(double x0, double x1, double x2, double gradient[3])
{
    double result[4];
    ${name}_value_gradient(x0, x1, x2, result);
    gradient[0] = result[1];
    gradient[1] = result[2];
    gradient[2] = result[3];
}
#endif

/* Per-band offsets o_b (lattice units), so that the lattices of the bands do not line up. */
static const double ${name}_band_offsets[${NAME}_MAX_OCTAVES][${NAME}_DIM] = {
${band_offsets}
};

/* Fractal sum of `octaves` bands (at most MAX_OCTAVES): sum of gain^b * noise(lacunarity^b * x + o_b), as
   stabnoise.fbm with its default options (pass NAME_FBM_OCTAVES, NAME_FBM_LACUNARITY, NAME_FBM_GAIN for
   its defaults); for gain > 0 the range is [LO, HI] times sum gain^b. */
#if DIM == 1
static inline double ${name}_fbm(double x0, int octaves, double lacunarity, double gain)
#elif DIM == 2
static inline double ${name}_fbm(double x0, double x1, int octaves, double lacunarity, double gain)
#elif DIM == 3
static inline double ${name}_fbm(double x0, double x1, double x2, int octaves, double lacunarity, double gain)
#endif
{
    double value = 0.0, amplitude = 1.0, frequency = 1.0;
    for (int b = 0; b < octaves && b < ${NAME}_MAX_OCTAVES; ++b) {
        const double *o = ${name}_band_offsets[b];
#if DIM == 1
        value += amplitude * ${name}(frequency * x0 + o[0]);
#elif DIM == 2
        value += amplitude * ${name}(frequency * x0 + o[0], frequency * x1 + o[1]);
#elif DIM == 3
        value += amplitude * ${name}(frequency * x0 + o[0], frequency * x1 + o[1], frequency * x2 + o[2]);
#endif
        frequency *= lacunarity;
        amplitude *= gain;
    }
    return value;
}

/* ===== Combinators over the noise: ridged and hybrid multifractal, billow, ping-pong, domain warp =====
   As stabnoise.MultifractalNoise and stabnoise.DomainWarpNoise with their default band options (band b at
   frequency lacunarity^b, weight gain^b, offset o_b); each function's range is the library's .range. */
#define ${NAME}_RIDGED_OFFSET ${ridged_offset}
#define ${NAME}_RIDGE_GAIN ${ridge_gain}
#define ${NAME}_HYBRID_OFFSET ${hybrid_offset}
#define ${NAME}_PINGPONG_STRENGTH ${pingpong_strength}
#define ${NAME}_WARP_AMPLITUDE ${warp_amplitude}

/* Shifts c_k of the warp's components: component k is the fBm at x + c_k. */
static const double ${name}_warp_shifts[${NAME}_DIM][${NAME}_DIM] = {
${warp_shifts}
};

/* Band b of the point p[DIM]: the noise at frequency * p + o_b. */
static inline double ${name}_band(const double *p, int b, double frequency)
{
    const double *o = ${name}_band_offsets[b];
#if DIM == 1
    return ${name}(frequency * p[0] + o[0]);
#elif DIM == 2
    return ${name}(frequency * p[0] + o[0], frequency * p[1] + o[1]);
#elif DIM == 3
    return ${name}(frequency * p[0] + o[0], frequency * p[1] + o[1], frequency * p[2] + o[2]);
#endif
}

/* Ridged multifractal (Musgrave): s_0 = (offset - |n_0|)^2, s_b = clamp(ridge_gain * s_{b-1}, 0, 1) *
   (offset - |n_b|)^2, value = sum of gain^b * s_b. */
static inline double ${name}_ridged(${c_params}, int octaves, double lacunarity, double gain, double offset,
                                    double ridge_gain)
{
    const double p[${NAME}_DIM] = ${c_point};
    double value = 0.0, amplitude = 1.0, frequency = 1.0, s = 0.0;
    for (int b = 0; b < octaves && b < ${NAME}_MAX_OCTAVES; ++b) {
        double ridge = offset - fabs(${name}_band(p, b, frequency));
        double weight = b == 0 ? 1.0 : fmin(fmax(ridge_gain * s, 0.0), 1.0);
        s = weight * ridge * ridge;
        value += amplitude * s;
        frequency *= lacunarity;
        amplitude *= gain;
    }
    return value;
}

/* Billow: sum of gain^b * (2 |n_b| - 1). */
static inline double ${name}_billow(${c_params}, int octaves, double lacunarity, double gain)
{
    const double p[${NAME}_DIM] = ${c_point};
    double value = 0.0, amplitude = 1.0, frequency = 1.0;
    for (int b = 0; b < octaves && b < ${NAME}_MAX_OCTAVES; ++b) {
        value += amplitude * (2.0 * fabs(${name}_band(p, b, frequency)) - 1.0);
        frequency *= lacunarity;
        amplitude *= gain;
    }
    return value;
}

/* Hybrid multifractal (Musgrave): P_0 = n_0 + offset, P_b = min(P_{b-1}, 1) * gain^b * (n_b + offset),
   value = sum of P_b. */
static inline double ${name}_hybrid(${c_params}, int octaves, double lacunarity, double gain, double offset)
{
    const double p[${NAME}_DIM] = ${c_point};
    double value = 0.0, amplitude = 1.0, frequency = 1.0, term = 0.0;
    for (int b = 0; b < octaves && b < ${NAME}_MAX_OCTAVES; ++b) {
        double signal = amplitude * (${name}_band(p, b, frequency) + offset);
        term = b == 0 ? signal : fmin(term, 1.0) * signal;
        value += term;
        frequency *= lacunarity;
        amplitude *= gain;
    }
    return value;
}

/* Ping-pong (FastNoiseLite's): sum of gain^b * (2 T(strength * (n_b + 1)) - 1), T(t) = 1 - |t mod 2 - 1|. */
static inline double ${name}_pingpong(${c_params}, int octaves, double lacunarity, double gain, double strength)
{
    const double p[${NAME}_DIM] = ${c_point};
    double value = 0.0, amplitude = 1.0, frequency = 1.0;
    for (int b = 0; b < octaves && b < ${NAME}_MAX_OCTAVES; ++b) {
        double t = strength * (${name}_band(p, b, frequency) + 1.0);
        double folded = 1.0 - fabs(t - 2.0 * floor(0.5 * t) - 1.0);
        value += amplitude * (2.0 * folded - 1.0);
        frequency *= lacunarity;
        amplitude *= gain;
    }
    return value;
}

/* Domain warp: the noise at x + amplitude * w(x), w_k(x) = fBm(x + c_k) with the given fBm settings. */
static inline double ${name}_warp(${c_params}, double amplitude, int octaves, double lacunarity, double gain)
{
    const double p[${NAME}_DIM] = ${c_point};
    double moved[${NAME}_DIM];
    for (int k = 0; k < ${NAME}_DIM; ++k) {
        double shifted[${NAME}_DIM];
        double w = 0.0, weight = 1.0, frequency = 1.0;
        for (int j = 0; j < ${NAME}_DIM; ++j)
            shifted[j] = p[j] + ${name}_warp_shifts[k][j];
        for (int b = 0; b < octaves && b < ${NAME}_MAX_OCTAVES; ++b) {
            w += weight * ${name}_band(shifted, b, frequency);
            frequency *= lacunarity;
            weight *= gain;
        }
        moved[k] = p[k] + amplitude * w;
    }
#if DIM == 1
    return ${name}(moved[0]);
#elif DIM == 2
    return ${name}(moved[0], moved[1]);
#elif DIM == 3
    return ${name}(moved[0], moved[1], moved[2]);
#endif
}
/* ===== end of the combinators ===== */

#endif /* ${NAME}_H */
