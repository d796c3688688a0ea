/* What the two compiled kernels (_ckernels.c: table noise, _ccellular.c: cellular noise) share: the
 * inlining and function-clone attributes, the largest number of axes, the periodic wrap of a cell
 * index, and the checks of the arrays and ranges they are handed. Included after <Python.h>.
 */
#ifndef STABNOISE_KERNELS_COMMON_H
#define STABNOISE_KERNELS_COMMON_H

#include <stdint.h>

#if defined(_MSC_VER)
#define ALWAYS static __forceinline
#define RESTRICT __restrict
#else
#define ALWAYS static inline __attribute__((always_inline))
#define RESTRICT __restrict__
#endif

/* On x86-64 Linux the kernels are also compiled for AVX2 and chosen at load time (GCC and clang
 * function clones): wheels stay portable, the vector loops get twice the width. No FMA, so that every
 * CPU computes the same bytes (and the same as the numpy references). */
#if defined(__x86_64__) && defined(__linux__) && defined(__GLIBC__) /* ifunc: glibc, not musl */ \
    && ((defined(__clang__) && __clang_major__ >= 14) || (!defined(__clang__) && __GNUC__ >= 6))
#define CLONES __attribute__((target_clones("avx2", "default")))
#else
#define CLONES
#endif

/* Most axes a table has (stabnoise's SUPPORTED_DIMS). */
#define MAX_DIM 4

/* i mod n in [0, n); power-of-two periods (the usual 128) wrap with a mask instead of a division. */
ALWAYS Py_ssize_t wrap(Py_ssize_t i, Py_ssize_t n)
{
    if ((n & (n - 1)) == 0)
        return i & (n - 1);
    i %= n;
    return i < 0 ? i + n : i;
}

/* The element type of a buffer: 'f' (float32), 'd' (float64), 'q' (int64), 'B' (uint8) or 0 for
 * anything else. */
static char element(const Py_buffer *view)
{
    const char *format = view->format ? view->format : "B";
    if (*format == '@' || *format == '=')
        format++;
    if (format[0] == 0 || format[1] != 0)
        return 0;
    if (format[0] == 'f' && view->itemsize == 4)
        return 'f';
    if (format[0] == 'd' && view->itemsize == 8)
        return 'd';
    if ((format[0] == 'l' || format[0] == 'q') && view->itemsize == 8)
        return 'q';
    if (format[0] == 'B' && view->itemsize == 1)
        return 'B';
    return 0;
}

/* A C-contiguous buffer of `object` with its format (writable if asked); -1 with a Python error if none. */
static int get_buffer(PyObject *object, Py_buffer *view, int writable)
{
    return PyObject_GetBuffer(object, view, PyBUF_C_CONTIGUOUS | PyBUF_FORMAT | (writable ? PyBUF_WRITABLE : 0));
}

/* 0 if [start, stop) lies in [0, total); -1 with a ValueError otherwise. */
static int check_range(Py_ssize_t start, Py_ssize_t stop, Py_ssize_t total)
{
    if (start < 0 || start > stop || stop > total) {
        PyErr_Format(PyExc_ValueError, "range [%zd, %zd) outside [0, %zd)", start, stop, total);
        return -1;
    }
    return 0;
}

#endif /* STABNOISE_KERNELS_COMMON_H */
