/* Compiled kernel of cellular (Worley) noise: scattered points and regular grids.
 *
 * Built at install as the extension module stabnoise.noise._ccellular; stabnoise/noise/cellular.py
 * checks and prepares the arrays (the feature table: per cell the point's position in the cell and the
 * cell value), splits the work over threads and keeps the plain-numpy reference (cellular_reference),
 * which this kernel matches: the same cells in the same order (shells max|o| = r around the point's
 * cell, offsets in lexicographic order inside a shell), the same arithmetic in float64 and the same
 * strict comparisons, so ties resolve alike. Arrays arrive through the buffer protocol (no numpy
 * headers needed), and each call computes one range [start, stop) of the outputs with the GIL
 * released.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include "_kernels_common.h"

enum { EUCLIDEAN, MANHATTAN, CHEBYSHEV };

/* A position code's unit: 2^-8 of a cell (exact in binary, as in the numpy reference). */
#define UNIT (1.0 / 256.0)
enum { F1, F2, F2_MINUS_F1, VALUE };

typedef struct {
    const uint8_t *positions; /* (cells, dim): each cell's point within the cell, in 1/256 of a cell */
    const double *values;   /* (cells,): the cell values */
    Py_ssize_t period[MAX_DIM], stride[MAX_DIM];
    int dim, metric, ret;
    double qmin, qmax; /* extreme point positions in a cell: the search's stopping bound */
} Lattice;

/* The 3^d cells of the first shell in lexicographic order (last axis fastest) of their digits per axis:
 * 0 the point's own cell, 1 the neighbour on the side of the cell's centre the point lies on (nearer),
 * 2 the one on the other side. */
static signed char cube[MAX_DIM + 1][81][MAX_DIM];

/* UNIT * q for every position code q (exact): a load in place of a conversion and a product. */
static double unit_positions[256];

static void fill_tables(void)
{
    for (int q = 0; q < 256; q++)
        unit_positions[q] = UNIT * (double)q;
    for (int d = 1; d <= MAX_DIM; d++) {
        int count = 1;
        for (int a = 0; a < d; a++)
            count *= 3;
        for (int t = 0; t < count; t++) {
            int rest = t;
            for (int a = d - 1; a >= 0; a--) {
                cube[d][t][a] = (signed char)(rest % 3);
                rest /= 3;
            }
        }
    }
}

/* One axis's difference folded into the distance measure (squared for euclidean). */
ALWAYS double fold(double acc, double delta, const int metric)
{
    if (metric == EUCLIDEAN)
        return acc + delta * delta;
    const double size = fabs(delta);
    if (metric == MANHATTAN)
        return acc + size;
    return size > acc ? size : acc;
}

/* Keep the two smallest measures, the first of equals (strict comparisons, as the numpy reference). */
#define KEEP(m, index)                                        \
    do {                                                      \
        const double m_ = (m);                                \
        const double high_ = m_ > b1 ? m_ : b1;               \
        b2 = high_ < b2 ? high_ : b2;                         \
        if (track)                                            \
            i1 = m_ < b1 ? (index) : i1;                      \
        b1 = m_ < b1 ? m_ : b1;                               \
    } while (0)

/* The three cells of one row along the last axis (the first axes' choices fixed: `row` their index sum,
 * `step` their offsets minus f), merged into the two smallest measures so far. The row's own minimum
 * (first of equals) and median are found apart from b1 and b2, so the merge is short: the same result
 * as visiting the three cells one by one with KEEP. */
ALWAYS void row3(const Lattice *L, Py_ssize_t row, const double *step, const Py_ssize_t *last_rows,
                 const double *last_step, const int d, const int metric, const int track, double *b1, double *b2,
                 Py_ssize_t *i1)
{
    double m[3];
    Py_ssize_t index[3];
    for (int k = 0; k < 3; k++) {
        index[k] = row + last_rows[k];
        const uint8_t *q = L->positions + index[k] * d;
        double measure = 0.0;
        for (int a = 0; a < d - 1; a++)
            measure = fold(measure, unit_positions[q[a]] + step[a], metric);
        m[k] = fold(measure, unit_positions[q[d - 1]] + last_step[k], metric);
    }
    int j = m[1] < m[0];
    j = m[2] < m[j] ? 2 : j;
    const double low = m[0] < m[1] ? m[0] : m[1], high = m[0] < m[1] ? m[1] : m[0];
    const double median_high = high < m[2] ? high : m[2];
    const double s0 = m[j], s1 = low > median_high ? low : median_high;
    const double top = *b1 > s0 ? *b1 : s0, next = *b2 < s1 ? *b2 : s1;
    *b2 = top < next ? top : next;
    if (track)
        *i1 = s0 < *b1 ? index[j] : *i1;
    *b1 = s0 < *b1 ? s0 : *b1;
}

/* F1 in 2D, the most used case, with every value in registers: the 3x3 block without tests (F1 is the
 * least of the nine, in any order), then a check that no cell further out can be nearer; if one could,
 * the general search below answers (rare: the nearest point is then more than one cell away). The
 * arithmetic is the general search's, so the result is the same to the bit. Returns -1 for "ask it". */
ALWAYS double nearest_2d(const Lattice *L, const double *p, const int metric)
{
    Py_ssize_t c0 = (Py_ssize_t)p[0], c1 = (Py_ssize_t)p[1];
    c0 -= p[0] < (double)c0;
    c1 -= p[1] < (double)c1;
    const double f0 = p[0] - (double)c0, f1 = p[1] - (double)c1;
    const Py_ssize_t n0 = L->period[0], n1 = L->period[1], w0 = wrap(c0, n0), w1 = wrap(c1, n1);
    const Py_ssize_t rows[3] = {(w0 == 0 ? n0 - 1 : w0 - 1) * L->stride[0], w0 * L->stride[0],
                                (w0 == n0 - 1 ? 0 : w0 + 1) * L->stride[0]};
    const Py_ssize_t cols[3] = {(w1 == 0 ? n1 - 1 : w1 - 1) * L->stride[1], w1 * L->stride[1],
                                (w1 == n1 - 1 ? 0 : w1 + 1) * L->stride[1]};
    const double s0[3] = {-1.0 - f0, 0.0 - f0, 1.0 - f0}, s1[3] = {-1.0 - f1, 0.0 - f1, 1.0 - f1};
    double best = INFINITY;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            const uint8_t *q = L->positions + (rows[i] + cols[j]) * 2;
            const double m = fold(fold(0.0, unit_positions[q[0]] + s0[i], metric), unit_positions[q[1]] + s1[j],
                                  metric);
            best = m < best ? m : best;
        }
    }
    double gap = INFINITY; /* the nearest a point two cells away can be, as the general search's shell 2 */
    for (int a = 0; a < 2; a++) {
        const double f = a ? f1 : f0;
        const double up = (2.0 + L->qmin) - f, down = f - (L->qmax - 2.0);
        const double g = up < down ? up : down;
        gap = g < gap ? g : gap;
    }
    if (fold(0.0, gap, metric) < best)
        return -1.0;
    return metric == EUCLIDEAN ? sqrt(best) : best;
}

/* The noise at one point; `d`, `metric`, `track` (keep the nearest cell: for the cell value) and `need2`
 * (F2 is returned) are constants where it is inlined (one loop per combination). Without F2 a cell only
 * counts if it can be nearer than F1 so far, so far fewer cells are visited; F1 and the nearest cell
 * come out the same (a skipped cell could not have beaten them under the strict comparisons). */
ALWAYS double search(const Lattice *L, const double *p, const int d, const int metric, const int track,
                     const int need2)
{
    Py_ssize_t cell[MAX_DIM], rows[MAX_DIM][3];
    double f[MAX_DIM], step[MAX_DIM][3], gap[MAX_DIM][3]; /* step: offset - f */
    for (int a = 0; a < d; a++) {
        /* floor without a libm call (baseline x86-64 has no rounding instruction); exact, |p| <= 2^50 */
        Py_ssize_t c = (Py_ssize_t)p[a];
        c -= p[a] < (double)c;
        cell[a] = c;
        f[a] = p[a] - (double)c;
        const int side = f[a] >= 0.5 ? 1 : -1; /* own cell, then the nearer neighbour, then the other */
        const int o[3] = {0, side, -side};
        const Py_ssize_t n = L->period[a], w = wrap(c, n), up = w == n - 1 ? 0 : w + 1, down = w == 0 ? n - 1 : w - 1;
        rows[a][0] = w * L->stride[a];
        rows[a][1] = (side > 0 ? up : down) * L->stride[a];
        rows[a][2] = (side > 0 ? down : up) * L->stride[a];
        for (int k = 0; k < 3; k++) {
            step[a][k] = (double)o[k] - f[a];
            gap[a][k] = o[k] > 0 ? ((double)o[k] + L->qmin) - f[a] : o[k] < 0 ? f[a] - ((double)o[k] + L->qmax) : 0.0;
        }
    }
    double b1 = INFINITY, b2 = INFINITY;
    Py_ssize_t i1 = 0;
    /* Shell 1: the 3^d block around the point's cell, in the order of cube[d]. A cell (or a row of
     * cells along the last axis) whose nearest possible point is no nearer than F2 so far is skipped. */
#define MEASURE(index, k0, k1, k2, k3)                                                              \
    do {                                                                                            \
        const uint8_t *q = L->positions + (index) * d;                                              \
        double m = fold(0.0, unit_positions[q[0]] + step[0][k0], metric);                           \
        if (d > 1)                                                                                  \
            m = fold(m, unit_positions[q[1]] + step[1][k1], metric);                                \
        if (d > 2)                                                                                  \
            m = fold(m, unit_positions[q[2]] + step[2][k2], metric);                                \
        if (d > 3)                                                                                  \
            m = fold(m, unit_positions[q[3]] + step[3][k3], metric);                                \
        KEEP(m, index);                                                                             \
    } while (0)
#define BOUND (need2 ? b2 : b1)
    if (d == 2 && need2) { /* 3 rows: testing them against F2 costs more than visiting them */
        for (int k0 = 0; k0 < 3; k0++)
            row3(L, rows[0][k0], &step[0][k0], rows[1], step[1], d, metric, track, &b1, &b2, &i1);
    } else if (d == 2) { /* against F1 each cell's test pays: most of the block cannot hold the nearest point */
        for (int k0 = 0; k0 < 3; k0++) {
            const double g0 = fold(0.0, gap[0][k0], metric);
            if (!(g0 < b1))
                continue;
            for (int k1 = 0; k1 < 3; k1++) {
                if (fold(g0, gap[1][k1], metric) < b1)
                    MEASURE(rows[0][k0] + rows[1][k1], k0, k1, 0, 0);
            }
        }
    } else if (d == 3) { /* rows and then cells that cannot count are skipped: each saves a cache miss */
        for (int k0 = 0; k0 < 3; k0++) {
            const double g0 = fold(0.0, gap[0][k0], metric);
            for (int k1 = 0; k1 < 3; k1++) {
                const double g01 = fold(g0, gap[1][k1], metric);
                if (!(g01 < BOUND))
                    continue;
                const Py_ssize_t row = rows[0][k0] + rows[1][k1];
                for (int k2 = 0; k2 < 3; k2++) {
                    if (fold(g01, gap[2][k2], metric) < BOUND)
                        MEASURE(row + rows[2][k2], k0, k1, k2, 0);
                }
            }
        }
    } else {
        const int count = d == 1 ? 3 : 81;
        for (int t = 0; t < count; t++) {
            const signed char *k = cube[d][t];
            double lower = 0.0;
            for (int a = 0; a < d; a++)
                lower = fold(lower, gap[a][k[a]], metric);
            if (!(lower < BOUND))
                continue;
            Py_ssize_t index = 0;
            for (int a = 0; a < d; a++)
                index += rows[a][k[a]];
            MEASURE(index, k[0], d > 1 ? k[1] : 0, d > 2 ? k[2] : 0, d > 3 ? k[3] : 0);
        }
    }
#undef MEASURE
    for (int r = 2;; r++) { /* further shells, while one of their cells can still be nearer than F2 */
        double gap = INFINITY;
        for (int a = 0; a < d; a++) {
            const double up = ((double)r + L->qmin) - f[a], down = f[a] - (L->qmax - (double)r);
            const double g = up < down ? up : down;
            gap = g < gap ? g : gap;
        }
        if (!(fold(0.0, gap, metric) < BOUND))
            break;
        int o[MAX_DIM];
        for (int a = 0; a < d; a++)
            o[a] = -r;
        for (;;) {
            int edge = 0;
            for (int a = 0; a < d; a++)
                edge |= o[a] == r || o[a] == -r;
            double lower = 0.0; /* this cell's nearest possible point: a cell that cannot count is skipped */
            for (int a = 0; a < d; a++) {
                double g = 0.0;
                if (o[a] > 0)
                    g = ((double)o[a] + L->qmin) - f[a];
                else if (o[a] < 0)
                    g = f[a] - ((double)o[a] + L->qmax);
                lower = fold(lower, g, metric);
            }
            if (edge && lower < BOUND) {
                Py_ssize_t index = 0;
                for (int a = 0; a < d; a++)
                    index += wrap(cell[a] + o[a], L->period[a]) * L->stride[a];
                const uint8_t *q = L->positions + index * d;
                double m = 0.0;
                for (int a = 0; a < d; a++)
                    m = fold(m, unit_positions[q[a]] + ((double)o[a] - f[a]), metric);
                KEEP(m, index);
            }
            int a = d - 1; /* next offset, last axis fastest */
            while (a >= 0 && o[a] == r)
                o[a--] = -r;
            if (a < 0)
                break;
            o[a]++;
        }
    }
#undef BOUND
    if (track)
        return L->values[i1];
    if (metric == EUCLIDEAN)
        return L->ret == F1 ? sqrt(b1) : L->ret == F2 ? sqrt(b2) : sqrt(b2) - sqrt(b1);
    return L->ret == F1 ? b1 : L->ret == F2 ? b2 : b2 - b1;
}

/* Outputs start .. stop - 1 at scattered points (coordinates == NULL: points (N, d)) or on a grid
 * (axis a's coordinates from first[a] in `coordinates`, sizes[a] of them). */
ALWAYS void evaluate(const Lattice *L, const double *points, const double *coordinates, const Py_ssize_t *first,
                     const Py_ssize_t *sizes, double *out, Py_ssize_t start, Py_ssize_t stop, const int d,
                     const int metric, const int track, const int need2)
{
    for (Py_ssize_t m = start; m < stop; m++) {
        double p[MAX_DIM];
        if (coordinates == NULL) {
            for (int a = 0; a < d; a++)
                p[a] = points[m * d + a];
        } else {
            Py_ssize_t rest = m;
            for (int a = d - 1; a >= 0; a--) {
                p[a] = coordinates[first[a] + rest % sizes[a]];
                rest /= sizes[a];
            }
        }
        if (d == 2 && !need2 && !track) { /* F1 in 2D: the short path, the general search if it asks */
            const double value = nearest_2d(L, p, metric);
            out[m] = value >= 0.0 ? value : search(L, p, d, metric, track, need2);
        } else {
            out[m] = search(L, p, d, metric, track, need2);
        }
    }
}

/* kind 0: F1, 1: F2 or F2 - F1, 2: the cell value */
#define CASE(d, metric, kind)                                                                     \
    case ((d) * 3 + (metric)) * 3 + (kind):                                                          \
        evaluate(L, points, coordinates, first, sizes, out, start, stop, (d), (metric), (kind) == 2,  \
                 (kind) == 1);                                                                       \
        break;
#define CASES(d, metric) CASE(d, metric, 0) CASE(d, metric, 1) CASE(d, metric, 2)

CLONES static void run(const Lattice *L, const double *points, const double *coordinates, const Py_ssize_t *first,
                       const Py_ssize_t *sizes, double *out, Py_ssize_t start, Py_ssize_t stop)
{
    switch ((L->dim * 3 + L->metric) * 3 + (L->ret == VALUE ? 2 : L->ret == F1 ? 0 : 1)) {
        CASES(1, EUCLIDEAN) CASES(1, MANHATTAN) CASES(1, CHEBYSHEV)
        CASES(2, EUCLIDEAN) CASES(2, MANHATTAN) CASES(2, CHEBYSHEV)
        CASES(3, EUCLIDEAN) CASES(3, MANHATTAN) CASES(3, CHEBYSHEV)
        CASES(4, EUCLIDEAN) CASES(4, MANHATTAN) CASES(4, CHEBYSHEV)
    }
}

/* ---------------------------------------------------------------------------------- argument checks */

/* Get a C-contiguous buffer of `ndim` dimensions holding `kind` elements: 'B' uint8, 'd' float64,
 * 'q' int64. */
static int get(PyObject *object, Py_buffer *view, int ndim, char kind, int writable, const char *name)
{
    if (get_buffer(object, view, writable) < 0)
        return -1;
    if (view->ndim != ndim || element(view) != kind) {
        PyErr_Format(PyExc_TypeError, "%s: expected a C-contiguous %s array with %d dimension(s); got %d of '%s'",
                     name, kind == 'd' ? "float64" : kind == 'B' ? "uint8" : "int64", ndim, view->ndim,
                     view->format ? view->format : "B");
        PyBuffer_Release(view);
        return -1;
    }
    return 0;
}

/* The arguments every call shares: the cells' points and values, the period, the search bound, the
 * metric and the return type. */
typedef struct {
    Py_buffer positions, values, period;
} Shared;

static void release(Shared *shared)
{
    PyBuffer_Release(&shared->period);
    PyBuffer_Release(&shared->values);
    PyBuffer_Release(&shared->positions);
}

/* Fill the lattice from the shared arguments; Python error and -1 when they disagree. */
static int lattice(Lattice *L, Shared *shared, PyObject *positions, PyObject *values, PyObject *period, double qmin,
                   double qmax, int metric, int ret)
{
    if (get(positions, &shared->positions, 2, 'B', 0, "positions") < 0)
        return -1;
    if (get(values, &shared->values, 1, 'd', 0, "values") < 0) {
        PyBuffer_Release(&shared->positions);
        return -1;
    }
    if (get(period, &shared->period, 1, 'q', 0, "period") < 0) {
        PyBuffer_Release(&shared->values);
        PyBuffer_Release(&shared->positions);
        return -1;
    }
    const Py_ssize_t d = shared->period.shape[0], rows = shared->positions.shape[0];
    if (d < 1 || d > MAX_DIM || shared->positions.shape[1] != d || shared->values.shape[0] != rows
        || metric < EUCLIDEAN || metric > CHEBYSHEV || ret < F1 || ret > VALUE) {
        PyErr_Format(PyExc_ValueError, "positions (%zd, %zd), values (%zd), period (%zd), metric %d, return %d disagree",
                     rows, shared->positions.shape[1], shared->values.shape[0], d, metric, ret);
        release(shared);
        return -1;
    }
    const int64_t *n = shared->period.buf;
    Py_ssize_t cells = 1;
    for (Py_ssize_t a = d - 1; a >= 0; a--) {
        if (n[a] < 1) {
            PyErr_Format(PyExc_ValueError, "period %lld on axis %zd must be positive", (long long)n[a], a);
            release(shared);
            return -1;
        }
        L->period[a] = (Py_ssize_t)n[a];
        L->stride[a] = cells;
        cells *= (Py_ssize_t)n[a];
    }
    if (cells != rows) {
        PyErr_Format(PyExc_ValueError, "positions has %zd rows; the period has %zd cells", rows, cells);
        release(shared);
        return -1;
    }
    L->positions = shared->positions.buf;
    L->values = shared->values.buf;
    L->dim = (int)d;
    L->metric = metric;
    L->ret = ret;
    L->qmin = qmin;
    L->qmax = qmax;
    return 0;
}

/* ---------------------------------------------------------------------------------------- functions */

PyDoc_STRVAR(points_doc,
             "points(points, positions, values, period, qmin, qmax, metric, ret, out, start, stop)\n\n"
             "out[m] = cellular noise at points[m] (N, d) float64 for m in start .. stop - 1: metric 0/1/2\n"
             "(euclidean, manhattan, chebyshev), ret 0/1/2/3 (F1, F2, F2 - F1, cell value); positions\n"
             "(cells, d) uint8 (units of 2^-8 of a cell) and values (cells,) float64 per cell in C order, period (d,) int64,\n"
             "qmin/qmax the extreme positions in a cell.");

static PyObject *points(PyObject *self, PyObject *args)
{
    PyObject *points_object, *positions, *values, *period, *out_object;
    double qmin, qmax;
    int metric, ret;
    Py_ssize_t start, stop;
    Py_buffer pts, out;
    Shared shared;
    Lattice L;
    PyObject *result = NULL;
    (void)self;
    if (!PyArg_ParseTuple(args, "OOOOddiiOnn", &points_object, &positions, &values, &period, &qmin, &qmax, &metric,
                          &ret, &out_object, &start, &stop))
        return NULL;
    if (lattice(&L, &shared, positions, values, period, qmin, qmax, metric, ret) < 0)
        return NULL;
    if (get(points_object, &pts, 2, 'd', 0, "points") < 0)
        goto release_shared;
    if (get(out_object, &out, 1, 'd', 1, "out") < 0)
        goto release_points;
    const Py_ssize_t total = pts.shape[0];
    if (pts.shape[1] != L.dim || out.shape[0] != total) {
        PyErr_Format(PyExc_ValueError, "points (%zd, %zd), period (%d) and out (%zd) disagree", total, pts.shape[1],
                     L.dim, out.shape[0]);
        goto done;
    }
    if (check_range(start, stop, total) < 0)
        goto done;
    Py_BEGIN_ALLOW_THREADS
    run(&L, pts.buf, NULL, NULL, NULL, out.buf, start, stop);
    Py_END_ALLOW_THREADS
    result = Py_NewRef(Py_None);
done:
    PyBuffer_Release(&out);
release_points:
    PyBuffer_Release(&pts);
release_shared:
    release(&shared);
    return result;
}

PyDoc_STRVAR(grid_doc,
             "grid(coordinates, sizes, positions, values, period, qmin, qmax, metric, ret, out, start, stop)\n\n"
             "As points() on the regular grid whose axis k has the sizes[k] coordinates that follow those\n"
             "of the axes before it in `coordinates` (float64); out holds the grid in C order.");

static PyObject *grid(PyObject *self, PyObject *args)
{
    PyObject *coordinates_object, *sizes_object, *positions, *values, *period, *out_object;
    double qmin, qmax;
    int metric, ret;
    Py_ssize_t start, stop;
    Py_buffer coordinates, sizes, out;
    Shared shared;
    Lattice L;
    PyObject *result = NULL;
    (void)self;
    if (!PyArg_ParseTuple(args, "OOOOOddiiOnn", &coordinates_object, &sizes_object, &positions, &values, &period,
                          &qmin, &qmax, &metric, &ret, &out_object, &start, &stop))
        return NULL;
    if (lattice(&L, &shared, positions, values, period, qmin, qmax, metric, ret) < 0)
        return NULL;
    if (get(coordinates_object, &coordinates, 1, 'd', 0, "coordinates") < 0)
        goto release_shared;
    if (get(sizes_object, &sizes, 1, 'q', 0, "sizes") < 0)
        goto release_coordinates;
    if (get(out_object, &out, 1, 'd', 1, "out") < 0)
        goto release_sizes;
    const int64_t *n = sizes.buf;
    Py_ssize_t first[MAX_DIM], size[MAX_DIM], total = 1, used = 0;
    int ok = sizes.shape[0] == L.dim;
    for (int a = 0; ok && a < L.dim; a++) {
        ok = n[a] >= 1;
        first[a] = used;
        size[a] = (Py_ssize_t)n[a];
        used += size[a];
        total *= size[a];
    }
    if (!ok || used != coordinates.shape[0] || total != out.shape[0]) {
        PyErr_Format(PyExc_ValueError, "sizes (%zd), coordinates (%zd), period (%d) and out (%zd) disagree",
                     sizes.shape[0], coordinates.shape[0], L.dim, out.shape[0]);
        goto done;
    }
    if (check_range(start, stop, total) < 0)
        goto done;
    Py_BEGIN_ALLOW_THREADS
    run(&L, NULL, coordinates.buf, first, size, out.buf, start, stop);
    Py_END_ALLOW_THREADS
    result = Py_NewRef(Py_None);
done:
    PyBuffer_Release(&out);
release_sizes:
    PyBuffer_Release(&sizes);
release_coordinates:
    PyBuffer_Release(&coordinates);
release_shared:
    release(&shared);
    return result;
}

static PyMethodDef methods[] = {
    {"points", points, METH_VARARGS, points_doc},
    {"grid", grid, METH_VARARGS, grid_doc},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT, "_ccellular", "Compiled kernel of cellular noise (see stabnoise.noise.cellular).", -1,
    methods, NULL, NULL, NULL, NULL,
};

PyMODINIT_FUNC PyInit__ccellular(void)
{
    fill_tables();
    return PyModule_Create(&module);
}
