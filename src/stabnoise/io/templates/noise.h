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

#endif /* ${NAME}_H */
