/* The B-spline kernels for one arithmetic type, included by _ckernels.c once per type.
 *
 * Before inclusion: REAL is the type (float or double) and NAME(x) gives x a suffix for it. Every
 * kernel takes `order` and `dim` as arguments but is inlined into call sites where they are
 * constants, so the compiler specializes (and unrolls) each of the 1D to 4D, quadratic/cubic cases.
 */

/* The 4 weights of fraction f; w[3] = 0 for the quadratic. Quadratic on the cells
 * floor(p - 1/2) + (0, 1, 2): where p - 1/2 is an integer these are the cells one to the right of the
 * reference's ceil, with weights (1/2, 1/2, 0) instead of (0, 1/2, 1/2): the same value. */
ALWAYS void NAME(weights)(REAL f, const int order, REAL *w)
{
    const REAL u = (REAL)1 - f;
    if (order == 2) {
        const REAL w0 = (REAL)0.5 * u * u, w2 = (REAL)0.5 * f * f;
        w[0] = w0;
        w[1] = (REAL)1 - w0 - w2;
        w[2] = w2;
        w[3] = 0;
    } else {
        const REAL w0 = u * u * u / (REAL)6, w3 = f * f * f / (REAL)6;
        const REAL w1 = ((REAL)3 * f * f * f - (REAL)6 * f * f + (REAL)4) / (REAL)6;
        w[0] = w0;
        w[1] = w1;
        w[2] = (REAL)1 - w0 - w1 - w3;
        w[3] = w3;
    }
}

/* Σ_j w[j] * v[j * step] over the order + 1 taps. */
ALWAYS REAL NAME(taps)(const REAL *v, const Py_ssize_t step, const int order, const REAL *w)
{
    REAL value = w[0] * v[0] + w[1] * v[step] + w[2] * v[2 * step];
    if (order == 3)
        value += w[3] * v[3 * step];
    return value;
}

ALWAYS REAL NAME(clip)(REAL value, REAL lo, REAL hi)
{
    value = value < lo ? lo : value;
    return value > hi ? hi : value;
}

/* The B-spline value at table + offset, fractions fraction[k][m] (1 to 4 axes): the last axis's taps
 * first, then each earlier axis combines the order + 1 values of the axis after it. */
ALWAYS REAL NAME(combine)(const REAL *table, const Py_ssize_t *stride, const int dim, const int order,
                          REAL (*fraction)[BLOCK], const int m)
{
    REAL w[MAX_DIM][4], v[4], u[4], t[4];
    for (int k = 0; k < dim; k++)
        NAME(weights)(fraction[k][m], order, w[k]);
    if (dim == 1)
        return NAME(taps)(table, 1, order, w[0]);
    for (int i = 0; i <= order; i++) {
        const REAL *plane = table + i * stride[0];
        if (dim == 2) {
            v[i] = NAME(taps)(plane, 1, order, w[1]);
        } else if (dim == 3) {
            for (int j = 0; j <= order; j++)
                u[j] = NAME(taps)(plane + j * stride[1], 1, order, w[2]);
            v[i] = NAME(taps)(u, 1, order, w[1]);
        } else {
            for (int j = 0; j <= order; j++) {
                const REAL *row = plane + j * stride[1];
                for (int l = 0; l <= order; l++)
                    t[l] = NAME(taps)(row + l * stride[2], 1, order, w[3]);
                u[j] = NAME(taps)(t, 1, order, w[2]);
            }
            v[i] = NAME(taps)(u, 1, order, w[1]);
        }
    }
    return NAME(taps)(v, 1, order, w[0]);
}

/* Points start .. stop - 1 of points (N, dim) from the padded table into out, in blocks of BLOCK:
 * first the cell offsets and fractions axis by axis (plain loops the compiler vectorizes), then the
 * table lookups. The cell index is split off in double whatever REAL is. */
ALWAYS void NAME(points_range)(const REAL *RESTRICT points, const REAL *RESTRICT table,
                               const Py_ssize_t *period, const Py_ssize_t *stride, const int dim,
                               const int order, const REAL lo, const REAL hi, REAL *RESTRICT out,
                               const Py_ssize_t start, const Py_ssize_t stop)
{
    Py_ssize_t offset[BLOCK];
    REAL fraction[MAX_DIM][BLOCK];
    for (Py_ssize_t first = start; first < stop; first += BLOCK) {
        const int count = (int)(stop - first < BLOCK ? stop - first : BLOCK);
        for (int m = 0; m < count; m++)
            offset[m] = 0;
        for (int k = 0; k < dim; k++) {
            const Py_ssize_t n = period[k], s = stride[k];
            const REAL *p = points + first * dim + k;
            for (int m = 0; m < count; m++) {
                const double x = (double)p[m * dim] - (order == 2 ? 0.5 : 0.0);
                const double cell = floor(x);
                offset[m] += wrap((Py_ssize_t)cell - (order == 2 ? 0 : 1), n) * s;
                fraction[k][m] = (REAL)(x - cell);
            }
        }
        for (int m = 0; m < count; m++)
            out[first + m] = NAME(clip)(NAME(combine)(table + offset[m], stride, dim, order, fraction, m), lo, hi);
    }
}

CLONES static void NAME(points)(const REAL *points, const REAL *table, const Py_ssize_t *period,
                         const Py_ssize_t *stride, const int dim, const int order, const double lo,
                         const double hi, REAL *out, const Py_ssize_t start, const Py_ssize_t stop)
{
    /* One call site per (dim, order) with constants, so that each case is compiled on its own. */
#define CASE(d, o)                                                                                     \
    case 4 * d + o:                                                                                    \
        NAME(points_range)(points, table, period, stride, d, o, (REAL)lo, (REAL)hi, out, start, stop); \
        break;
    switch (4 * dim + order) {
        CASE(1, 2) CASE(1, 3) CASE(2, 2) CASE(2, 3) CASE(3, 2) CASE(3, 3) CASE(4, 2) CASE(4, 3)
    }
#undef CASE
}

/* out[p, r, q] = Σ_j weight[r, j] * inp[p, index[r, j], q], clipped, for the rows p * nout + r in
 * start .. stop - 1; inp is (npre, nin, nq), out (npre, nout, nq). */
ALWAYS void NAME(contract_range)(const REAL *RESTRICT inp, const int64_t *RESTRICT index,
                                 const REAL *RESTRICT weight, const int taps, const Py_ssize_t nin,
                                 const Py_ssize_t nout, const Py_ssize_t nq, const REAL lo, const REAL hi,
                                 REAL *RESTRICT out, const Py_ssize_t start, const Py_ssize_t stop)
{
    Py_ssize_t p = start / nout, r = start % nout;
    for (Py_ssize_t row = start; row < stop; row++) {
        const REAL *plane = inp + p * nin * nq, *w = weight + r * taps;
        const int64_t *i = index + r * taps;
        const REAL *a = plane + i[0] * nq, *b = plane + i[1] * nq, *c = plane + i[2] * nq;
        REAL *o = out + row * nq;
        if (taps == 4) {
            const REAL *d = plane + i[3] * nq;
            for (Py_ssize_t q = 0; q < nq; q++)
                o[q] = NAME(clip)(w[0] * a[q] + w[1] * b[q] + w[2] * c[q] + w[3] * d[q], lo, hi);
        } else {
            for (Py_ssize_t q = 0; q < nq; q++)
                o[q] = NAME(clip)(w[0] * a[q] + w[1] * b[q] + w[2] * c[q], lo, hi);
        }
        if (++r == nout) {
            r = 0;
            p++;
        }
    }
}

CLONES static void NAME(contract)(const REAL *inp, const int64_t *index, const REAL *weight, const int taps,
                           const Py_ssize_t nin, const Py_ssize_t nout, const Py_ssize_t nq, const double lo,
                           const double hi, REAL *out, const Py_ssize_t start, const Py_ssize_t stop)
{
    /* The last axis (nq = 1) and the others, each with 3 or 4 taps, as constants. */
    if (nq == 1) {
        if (taps == 4)
            NAME(contract_range)(inp, index, weight, 4, nin, nout, 1, (REAL)lo, (REAL)hi, out, start, stop);
        else
            NAME(contract_range)(inp, index, weight, 3, nin, nout, 1, (REAL)lo, (REAL)hi, out, start, stop);
    } else if (taps == 4) {
        NAME(contract_range)(inp, index, weight, 4, nin, nout, nq, (REAL)lo, (REAL)hi, out, start, stop);
    } else {
        NAME(contract_range)(inp, index, weight, 3, nin, nout, nq, (REAL)lo, (REAL)hi, out, start, stop);
    }
}
