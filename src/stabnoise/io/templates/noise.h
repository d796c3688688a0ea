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

/* Cells m-1, m, m+1 (wrapped into [0, n)) and their quadratic B-spline weights along one axis. */
static void ${name}_axis(double p, long n, long cells[3], double weights[3])
{
    double m = ceil(p - 0.5);
    double t = m - (p - 0.5);
    long c = (long)fmod(m, (double)n);
    if (c < 0) c += n;
    weights[0] = 0.5 * t * t;
    weights[1] = 1.0 - 0.5 * t * t - 0.5 * (1.0 - t) * (1.0 - t);
    weights[2] = 0.5 * (1.0 - t) * (1.0 - t);
    cells[0] = c == 0 ? n - 1 : c - 1;
    cells[1] = c;
    cells[2] = c == n - 1 ? 0 : c + 1;
}

/* The noise at point (x0, ...): x_k indexes table axis k; the value lies in [${NAME}_LO, ${NAME}_HI]. */
#if DIM == 1
static double ${name}(double x0)
{
    long c0[3];
    double w0[3];
    ${name}_axis(x0, ${NAME}_SIZE0, c0, w0);
    double value = 0.0;
    for (int i = 0; i < 3; ++i)
        value += w0[i] * ${name}_table[c0[i]];
    return value;
}
#elif DIM == 2
static double ${name}(double x0, double x1)
{
    long c0[3], c1[3];
    double w0[3], w1[3];
    ${name}_axis(x0, ${NAME}_SIZE0, c0, w0);
    ${name}_axis(x1, ${NAME}_SIZE1, c1, w1);
    double value = 0.0;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            value += w0[i] * w1[j] * ${name}_table[(c0[i] * ${NAME}_SIZE1 + c1[j])];
    return value;
}
#elif DIM == 3
static double ${name}(double x0, double x1, double x2)
{
    long c0[3], c1[3], c2[3];
    double w0[3], w1[3], w2[3];
    ${name}_axis(x0, ${NAME}_SIZE0, c0, w0);
    ${name}_axis(x1, ${NAME}_SIZE1, c1, w1);
    ${name}_axis(x2, ${NAME}_SIZE2, c2, w2);
    double value = 0.0;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            for (int k = 0; k < 3; ++k)
                value += w0[i] * w1[j] * w2[k] * ${name}_table[((c0[i] * ${NAME}_SIZE1 + c1[j]) * ${NAME}_SIZE2 + c2[k])];
    return value;
}
#endif

#endif /* ${NAME}_H */
