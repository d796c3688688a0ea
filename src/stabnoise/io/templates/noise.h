/*
 * stabnoise ${version}: quadratic B-spline noise of a ${shape} table.
 * Values lie in [${lo}, ${hi}] (the noise's output range); seed: ${seed}.
 * Point component k indexes table axis k; table value i sits at lattice coordinate i; periodic.
 * Per axis: m = ceil(p - 1/2), t = m - (p - 1/2); weights t^2/2, 1 - t^2/2 - (1-t)^2/2, (1-t)^2/2
 * on cells m-1, m, m+1 (mod size); 2D/3D is the tensor product (Yoon & Lee 2007, Cook & DeRose 2005).
 * ${name}_table holds the table's values rounded to float32 (each literal reads back as exactly that
 * float32), and the functions compute in double on them: they give the library's noise of the
 * float32-rounded table (TableNoise(table.astype(numpy.float32))) to 1e-12. The noise of the table
 * itself, if it is float64, differs by the rounding: the value and the fBm's every band by at most
 * 2^-24 (6e-8) of the table's largest |value| (the fBm: times the sum of the band gains), the gradient
 * by at most twice that.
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

/* ---- cellular noise ------------------------------------------------------------------------------ */
/* Cellular (Worley) noise on this table, as stabnoise.CellularNoise(table) with its default shifts: one
   feature point per lattice cell c (wrapped into the table), component k at
   c_k + q_k, q_k = 1/2 + jitter * (-1)^c_k * ((T[c + s_k] - LO) / (HI - LO) - 1/2) rounded to 2^-8 within
   [(1 - jitter)/2, (1 + jitter)/2], where s_k = k * size_a / (DIM + 1) along every axis a; the cell value is
   T[c + s_DIM]. ${name}_cellular returns F1, F2, F2 - F1 (distances to the nearest and second-nearest
   feature points, square-rooted for euclidean) or the nearest point's cell value; the search is exact. */
#define ${NAME}_CELLULAR_F1 0
#define ${NAME}_CELLULAR_F2 1
#define ${NAME}_CELLULAR_F2_MINUS_F1 2
#define ${NAME}_CELLULAR_VALUE 3
#define ${NAME}_CELLULAR_EUCLIDEAN 0
#define ${NAME}_CELLULAR_MANHATTAN 1
#define ${NAME}_CELLULAR_CHEBYSHEV 2

#if DIM == 1
static const long ${name}_cellular_sizes[1] = {${NAME}_SIZE0};
#elif DIM == 2
static const long ${name}_cellular_sizes[2] = {${NAME}_SIZE0, ${NAME}_SIZE1};
#elif DIM == 3
static const long ${name}_cellular_sizes[3] = {${NAME}_SIZE0, ${NAME}_SIZE1, ${NAME}_SIZE2};
#endif

static inline long ${name}_cellular_wrap(long i, long n)
{
    i %= n;
    return i < 0 ? i + n : i;
}

/* Position (k < DIM) of the feature point in cell c (wrapped), within the cell. */
static inline double ${name}_cellular_position(const long *c, int k, double jitter)
{
    long index = 0;
    for (int a = 0; a < ${NAME}_DIM; ++a) {
        long n = ${name}_cellular_sizes[a];
        index = index * n + ${name}_cellular_wrap(c[a] + k * n / (${NAME}_DIM + 1), n);
    }
    if (k == ${NAME}_DIM)
        return ${name}_table[index];
    double u = ((double)${name}_table[index] - ${NAME}_LO) / (${NAME}_HI - ${NAME}_LO);
    double sign = c[k] % 2 ? -1.0 : 1.0;
    double q = 0.5 + jitter * sign * (u - 0.5);
    double low = ceil((1.0 - jitter) / 2.0 * 256.0), high = floor((1.0 + jitter) / 2.0 * 256.0);
    double code = nearbyint(q * 256.0);
    high = high > 255.0 ? 255.0 : high;
    code = code < low ? low : code > high ? high : code;
    return code / 256.0;
}

static inline double ${name}_cellular_fold(double measure, double delta, int distance)
{
    double size = fabs(delta);
    if (distance == ${NAME}_CELLULAR_EUCLIDEAN)
        return measure + delta * delta;
    if (distance == ${NAME}_CELLULAR_MANHATTAN)
        return measure + size;
    return size > measure ? size : measure;
}

/* result = {F1, F2, cell value} at point p: the cells of shells max|o| = r around p's cell, r = 1, 2, ...,
   until no cell of the next shell can be nearer than F2 (which makes it exact for any jitter). */
static inline void ${name}_cellular_search(const double *p, int distance, double jitter, double result[3])
{
    long cell[${NAME}_DIM], nearest[${NAME}_DIM];
    double f[${NAME}_DIM], b1 = HUGE_VAL, b2 = HUGE_VAL;
    double qmin = ceil((1.0 - jitter) / 2.0 * 256.0) / 256.0, qmax = floor((1.0 + jitter) / 2.0 * 256.0) / 256.0;
    for (int a = 0; a < ${NAME}_DIM; ++a) {
        double fl = floor(p[a]);
        cell[a] = (long)fmod(fl, (double)${name}_cellular_sizes[a]);
        f[a] = p[a] - fl;
        nearest[a] = 0;
    }
    for (int r = 1;; ++r) {
        if (r > 1) {
            double gap = HUGE_VAL;
            for (int a = 0; a < ${NAME}_DIM; ++a) {
                double up = ((double)r + qmin) - f[a], down = f[a] - (qmax - (double)r);
                double g = up < down ? up : down;
                gap = g < gap ? g : gap;
            }
            if (!(${name}_cellular_fold(0.0, gap, distance) < b2))
                break;
        }
        int o[${NAME}_DIM];
        for (int a = 0; a < ${NAME}_DIM; ++a)
            o[a] = -r;
        for (;;) {
            int edge = r == 1;
            for (int a = 0; a < ${NAME}_DIM; ++a)
                edge |= o[a] == r || o[a] == -r;
            if (edge) {
                long c[${NAME}_DIM];
                double m = 0.0;
                for (int a = 0; a < ${NAME}_DIM; ++a)
                    c[a] = ${name}_cellular_wrap(cell[a] + o[a], ${name}_cellular_sizes[a]);
                for (int a = 0; a < ${NAME}_DIM; ++a)
                    m = ${name}_cellular_fold(m, ${name}_cellular_position(c, a, jitter) + ((double)o[a] - f[a]),
                                              distance);
                if (m < b1) {
                    b2 = b1;
                    b1 = m;
                    for (int a = 0; a < ${NAME}_DIM; ++a)
                        nearest[a] = c[a];
                } else if (m < b2) {
                    b2 = m;
                }
            }
            int a = ${NAME}_DIM - 1;
            while (a >= 0 && o[a] == r)
                o[a--] = -r;
            if (a < 0)
                break;
            o[a]++;
        }
    }
    if (distance == ${NAME}_CELLULAR_EUCLIDEAN) {
        b1 = sqrt(b1);
        b2 = sqrt(b2);
    }
    result[0] = b1;
    result[1] = b2;
    result[2] = ${name}_cellular_position(nearest, ${NAME}_DIM, jitter);
}

/* Cellular noise at (x0, ...): cell_return NAME_CELLULAR_F1/F2/F2_MINUS_F1/VALUE, distance
   NAME_CELLULAR_EUCLIDEAN/MANHATTAN/CHEBYSHEV, jitter in [0, 1] (stabnoise's default: 1). */
#if DIM == 1
static inline double ${name}_cellular(double x0, int cell_return, int distance, double jitter)
{
    double p[1] = {x0}, result[3];
#elif DIM == 2
static inline double ${name}_cellular(double x0, double x1, int cell_return, int distance, double jitter)
{
    double p[2] = {x0, x1}, result[3];
#elif DIM == 3
static inline double ${name}_cellular(double x0, double x1, double x2, int cell_return, int distance, double jitter)
{
    double p[3] = {x0, x1, x2}, result[3];
#endif
    ${name}_cellular_search(p, distance, jitter, result);
    if (cell_return == ${NAME}_CELLULAR_F2_MINUS_F1)
        return result[1] - result[0];
    return result[cell_return == ${NAME}_CELLULAR_F1 ? 0 : cell_return == ${NAME}_CELLULAR_F2 ? 1 : 2];
}
/* ---- end of cellular noise ------------------------------------------------------------------------ */

#endif /* ${NAME}_H */
