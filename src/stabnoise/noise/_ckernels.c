/* Compiled kernels of B-spline table noise: scattered points and the per-axis contraction of grids.
 *
 * Built at install as the extension module stabnoise.noise._ckernels; the Python wrapper
 * stabnoise/noise/_kernels.py checks and prepares the arrays, splits the work over threads and keeps
 * the plain-numpy reference as the fallback. Arrays arrive through the buffer protocol (no numpy
 * headers are needed to build), and every function computes one range [start, stop) of its outputs
 * with the GIL released, so that threads can share a call. Each output depends only on its own
 * inputs, so the results are identical for any split.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>

#include "_kernels_common.h"

/* Points per block of the scattered-point kernel (its offsets and fractions stay in the L1 cache). */
#define BLOCK 512

#define REAL float
#define NAME(x) x##_float
#include "_ckernels_real.h"
#undef REAL
#undef NAME

#define REAL double
#define NAME(x) x##_double
#include "_ckernels_real.h"
#undef REAL
#undef NAME

/* ---------------------------------------------------------------------------------- argument checks */

/* Get a C-contiguous buffer of `ndim` dimensions (0: 1 to MAX_DIM) holding `kind` elements (0: float32 or
 * float64; the caller reads the kind from view->format with element()). */
static int get(PyObject *object, Py_buffer *view, int ndim, char kind, int writable, const char *name)
{
    if (get_buffer(object, view, writable) < 0)
        return -1;
    const char found = element(view);
    const int shape_ok = ndim ? view->ndim == ndim : view->ndim >= 1 && view->ndim <= MAX_DIM;
    const int kind_ok = kind ? found == kind : found == 'f' || found == 'd';
    if (!shape_ok || !kind_ok) {
        PyErr_Format(PyExc_TypeError, "%s: expected a C-contiguous array of %s with %s dimensions; got %d of '%s'",
                     name, kind == 'q' ? "int64" : kind == 'f' ? "float32" : kind == 'd' ? "float64" : "floats",
                     ndim == 3 ? "3" : ndim == 2 ? "2" : ndim == 1 ? "1" : "1 to 4", view->ndim,
                     view->format ? view->format : "B");
        PyBuffer_Release(view);
        return -1;
    }
    return 0;
}

/* ---------------------------------------------------------------------------------------- functions */

PyDoc_STRVAR(points_doc,
             "points(points, table, order, lo, hi, out, start, stop)\n\n"
             "out[m] = the B-spline of `order` (2 or 3) at points[m] (N, d) from a padded table (the\n"
             "table extended periodically by `order` values per axis), clipped to [lo, hi], for m in\n"
             "start .. stop - 1. points, table and out are all float32 or all float64.");

static PyObject *points(PyObject *self, PyObject *args)
{
    PyObject *points_object, *table_object, *out_object;
    int order;
    double lo, hi;
    Py_ssize_t start, stop, period[MAX_DIM], stride[MAX_DIM];
    Py_buffer pts, table, out;
    if (!PyArg_ParseTuple(args, "OOiddOnn", &points_object, &table_object, &order, &lo, &hi, &out_object,
                          &start, &stop))
        return NULL;
    if (order != 2 && order != 3)
        return PyErr_Format(PyExc_ValueError, "order must be 2 or 3; got %d", order);
    if (get(table_object, &table, 0, 0, 0, "table") < 0)
        return NULL;
    const char kind = element(&table);
    const int dim = table.ndim;
    if (get(points_object, &pts, 2, kind, 0, "points") < 0) {
        PyBuffer_Release(&table);
        return NULL;
    }
    if (get(out_object, &out, 1, kind, 1, "out") < 0) {
        PyBuffer_Release(&pts);
        PyBuffer_Release(&table);
        return NULL;
    }
    PyObject *result = NULL;
    const Py_ssize_t total = pts.shape[0];
    if (pts.shape[1] != dim || out.shape[0] != total) {
        PyErr_Format(PyExc_ValueError, "points (%zd, %zd), table of %d dimensions and out (%zd) disagree",
                     total, pts.shape[1], dim, out.shape[0]);
        goto done;
    }
    for (int k = dim - 1; k >= 0; k--) {
        if (table.shape[k] <= order) {
            PyErr_Format(PyExc_ValueError, "padded table axis %d has %zd values; more than %d needed", k,
                         table.shape[k], order);
            goto done;
        }
        period[k] = table.shape[k] - order;
        stride[k] = k == dim - 1 ? 1 : stride[k + 1] * table.shape[k + 1];
    }
    if (check_range(start, stop, total) < 0)
        goto done;
    Py_BEGIN_ALLOW_THREADS
    if (kind == 'f')
        points_float(pts.buf, table.buf, period, stride, dim, order, lo, hi, out.buf, start, stop);
    else
        points_double(pts.buf, table.buf, period, stride, dim, order, lo, hi, out.buf, start, stop);
    Py_END_ALLOW_THREADS
    result = Py_NewRef(Py_None);
done:
    PyBuffer_Release(&out);
    PyBuffer_Release(&pts);
    PyBuffer_Release(&table);
    return result;
}

PyDoc_STRVAR(contract_doc,
             "contract(inp, index, weight, lo, hi, out, start, stop)\n\n"
             "out[p, r, q] = sum_j weight[r, j] * inp[p, index[r, j], q] clipped to [lo, hi], for the\n"
             "rows p * R + r in start .. stop - 1. inp (P, n, Q), index (R, taps) int64 in [0, n), weight\n"
             "(R, taps) with 3 or 4 taps, out (P, R, Q); inp, weight and out all float32 or all float64.");

static PyObject *contract(PyObject *self, PyObject *args)
{
    PyObject *inp_object, *index_object, *weight_object, *out_object;
    double lo, hi;
    Py_ssize_t start, stop;
    Py_buffer inp, index, weight, out;
    if (!PyArg_ParseTuple(args, "OOOddOnn", &inp_object, &index_object, &weight_object, &lo, &hi, &out_object,
                          &start, &stop))
        return NULL;
    if (get(inp_object, &inp, 3, 0, 0, "inp") < 0)
        return NULL;
    const char kind = element(&inp);
    if (get(index_object, &index, 2, 'q', 0, "index") < 0) {
        PyBuffer_Release(&inp);
        return NULL;
    }
    if (get(weight_object, &weight, 2, kind, 0, "weight") < 0) {
        PyBuffer_Release(&index);
        PyBuffer_Release(&inp);
        return NULL;
    }
    if (get(out_object, &out, 3, kind, 1, "out") < 0) {
        PyBuffer_Release(&weight);
        PyBuffer_Release(&index);
        PyBuffer_Release(&inp);
        return NULL;
    }
    PyObject *result = NULL;
    const Py_ssize_t npre = inp.shape[0], nin = inp.shape[1], nq = inp.shape[2];
    const Py_ssize_t nout = index.shape[0], taps = index.shape[1];
    if ((taps != 3 && taps != 4) || weight.shape[0] != nout || weight.shape[1] != taps || out.shape[0] != npre
        || out.shape[1] != nout || out.shape[2] != nq) {
        PyErr_Format(PyExc_ValueError,
                     "shapes disagree: inp (%zd, %zd, %zd), index (%zd, %zd), weight (%zd, %zd), out (%zd, %zd, %zd)",
                     npre, nin, nq, nout, taps, weight.shape[0], weight.shape[1], out.shape[0], out.shape[1],
                     out.shape[2]);
        goto done;
    }
    /* The indices come from the caller: a wrong one would read outside inp. */
    const int64_t *taps_index = index.buf;
    for (Py_ssize_t j = 0; j < nout * taps; j++) {
        if (taps_index[j] < 0 || taps_index[j] >= nin) {
            PyErr_Format(PyExc_ValueError, "index %lld outside [0, %zd)", (long long)taps_index[j], nin);
            goto done;
        }
    }
    if (check_range(start, stop, npre * nout) < 0)
        goto done;
    Py_BEGIN_ALLOW_THREADS
    if (kind == 'f')
        contract_float(inp.buf, index.buf, weight.buf, (int)taps, nin, nout, nq, lo, hi, out.buf, start, stop);
    else
        contract_double(inp.buf, index.buf, weight.buf, (int)taps, nin, nout, nq, lo, hi, out.buf, start, stop);
    Py_END_ALLOW_THREADS
    result = Py_NewRef(Py_None);
done:
    PyBuffer_Release(&out);
    PyBuffer_Release(&weight);
    PyBuffer_Release(&index);
    PyBuffer_Release(&inp);
    return result;
}

static PyMethodDef methods[] = {
    {"points", points, METH_VARARGS, points_doc},
    {"contract", contract, METH_VARARGS, contract_doc},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT, "_ckernels", "Compiled kernels of B-spline table noise (see stabnoise.noise._kernels).",
    -1, methods,
};

PyMODINIT_FUNC PyInit__ckernels(void)
{
    return PyModule_Create(&module);
}
