"""Compiled kernels (numba) for B-spline table noise: scattered points and separable grids.

These are fast paths only. The plain-numpy kernels in :mod:`stabnoise.noise` are the reference; the tests
compare both. Each kernel assumes checked, C-contiguous input (the Python layer does every check) and
runs its loop in parallel with ``numba.prange``, so the thread count is ``numba.set_num_threads``.

Scattered points read a *padded* table: the table extended periodically by ``order`` values at the end
of every axis (:func:`pad_table`), so the ``order + 1`` cells of an axis are always
``base .. base + order`` with ``base`` wrapped into ``[0, n)`` once per axis and point. The per-axis
B-spline weights are written out once more here (numba cannot call numpy's vectorized reference);
``tests/test_noise.py`` checks that both give the same values. The lattice index is split off in
float64; the fractions and weights then use the arithmetic dtype of the padded table, so float32 noise
is computed in float32. Each output depends only on its own point, so results are identical for any
thread count and any evaluation order.

A 3D table larger than the per-core cache (128^3 float32 is 8 MiB) makes scattered lookups wait on
memory: the 27 values of a point lie on about ten cache lines, so random points are bounded by the
memory latency, not by the arithmetic (about 26-31 million points per second on one core, against
63-72 for a 64^3 table). Measured against this kernel on 1M random points and not adopted: software
prefetching of the next points' rows (+8% on 128^3, -16% in cache); a layout of 2x2x4 bricks, one per
cache line (6 lines per point instead of 10; the extra index arithmetic cancels the gain); storing
each cell's neighbours redundantly (3x and 9x the memory: slower); bucketing the points by slab of
the table first (the bucketing costs what the locality saves). The same kernel written in C (gcc -O3
-march=native) reaches 33-40 on 128^3, and 47-49 with 2x2x4 bricks, prefetching and huge pages: the
remaining factor is the memory system, whatever the compiler.
"""

from __future__ import annotations

import functools

import numpy as np

__all__ = ["AVAILABLE", "bspline_points", "contract_axis", "pad_table"]

try:
    import numba
except ImportError:  # pragma: no cover - numba is a dependency; this keeps the numpy path usable
    numba = None

#: True when the compiled kernels can be used (numba imports).
AVAILABLE = numba is not None

#: Points per block of the scattered-point kernel (its offsets and fractions stay in the first-level cache).
BLOCK = 512


def pad_table(table: np.ndarray, order: int) -> np.ndarray:
    """`table` extended periodically by `order` values at the end of every axis (C-contiguous)."""
    return np.ascontiguousarray(np.pad(table, [(0, order)] * table.ndim, mode="wrap"))


if AVAILABLE:
    _inline = numba.njit(inline="always", nogil=True)
    _jit_parallel = numba.njit(cache=True, nogil=True, parallel=True, fastmath=False)
    _prange = numba.prange

    @_inline
    def _wrap(i, n):
        # Power-of-two periods (the usual 128) wrap with a mask instead of an integer division.
        return i & (n - 1) if n & (n - 1) == 0 else i % n

    @_inline
    def _split(p, order, n):
        """First cell (wrapped into [0, n)) and fraction of one float64 coordinate.

        Quadratic: cells floor(p - 1/2) + (0, 1, 2). Where p - 1/2 is an integer this uses the cells one
        to the right of the reference's ``ceil`` with weights (1/2, 1/2, 0) instead of (0, 1/2, 1/2):
        the same value. Cubic: cells floor(p) - 1 + (0, 1, 2, 3).
        """
        s = p - 0.5 if order == 2 else p
        cell = np.floor(s)
        base = int(cell) - (0 if order == 2 else 1)
        return _wrap(base, n), s - cell

    @_inline
    def _weights(f, order, real):
        """The 4 weights of fraction `f`, computed in the dtype `real`; w3 = 0 for the quadratic."""
        f = real(f)
        u = real(1) - f
        if order == 2:
            w0 = real(0.5) * u * u
            w2 = real(0.5) * f * f
            return w0, real(1) - w0 - w2, w2, real(0)
        w0 = u * u * u / real(6)
        w3 = f * f * f / real(6)
        w1 = (real(3) * f * f * f - real(6) * f * f + real(4)) / real(6)
        return w0, w1, real(1) - w0 - w1 - w3, w3

    @_inline
    def _line(flat, o, order, c0, c1, c2, c3):
        """Weighted sum of the order + 1 consecutive values flat[o:]."""
        v3 = flat[o + 3] if order == 3 else c3
        return _weighted(order, (c0, c1, c2, c3), flat[o], flat[o + 1], flat[o + 2], v3)

    @_inline
    def _weighted(order, weights, v0, v1, v2, v3):
        """Σ_j weights[j] * v_j over the order + 1 taps."""
        value = weights[0] * v0 + weights[1] * v1 + weights[2] * v2
        return value + weights[3] * v3 if order == 3 else value

    @_inline
    def _value_2d(flat, o, s0, order, f0, f1, real):
        c0, c1, c2, c3 = _weights(f1, order, real)
        v3 = _line(flat, o + 3 * s0, order, c0, c1, c2, c3) if order == 3 else real(0)
        v0 = _line(flat, o, order, c0, c1, c2, c3)
        v1 = _line(flat, o + s0, order, c0, c1, c2, c3)
        v2 = _line(flat, o + 2 * s0, order, c0, c1, c2, c3)
        return _weighted(order, _weights(f0, order, real), v0, v1, v2, v3)

    @_inline
    def _value_3d(flat, o, s0, s1, order, f0, f1, f2, real):
        v3 = _value_2d(flat, o + 3 * s0, s1, order, f1, f2, real) if order == 3 else real(0)
        v0 = _value_2d(flat, o, s1, order, f1, f2, real)
        v1 = _value_2d(flat, o + s0, s1, order, f1, f2, real)
        v2 = _value_2d(flat, o + 2 * s0, s1, order, f1, f2, real)
        return _weighted(order, _weights(f0, order, real), v0, v1, v2, v3)

    @_inline
    def _prepare(points, start, count, order, periods, strides, offset, fraction):
        """Flat table offset and per-axis fractions of points start .. start + count - 1.

        Axis by axis over the points (no loop over the dimension per point): simple loops the compiler
        turns into vector code, kept apart from the table lookups.
        """
        for m in range(count):
            offset[m] = 0
        for k in range(points.shape[1]):
            n, stride = periods[k], strides[k]
            for m in range(count):
                base, f = _split(np.float64(points[start + m, k]), order, n)
                offset[m] += base * stride
                fraction[k, m] = f

    @_inline
    def _combine(flat, o, strides, dim, order, fraction, m, real):
        """The B-spline value at flat offset `o` with the fractions fraction[:, m] (1 to 3 axes)."""
        if dim == 1:
            c0, c1, c2, c3 = _weights(fraction[0, m], order, real)
            return _line(flat, o, order, c0, c1, c2, c3)
        if dim == 2:
            return _value_2d(flat, o, strides[0], order, fraction[0, m], fraction[1, m], real)
        return _value_3d(flat, o, strides[0], strides[1], order, fraction[0, m], fraction[1, m], fraction[2, m], real)

    @functools.cache
    def _point_kernel(dim, order):
        """The scattered-point kernel for one dimension and order (compile-time constants)."""

        @_jit_parallel
        def direct(points, flat, periods, strides, lo, hi, out):
            real = flat.dtype.type
            total = points.shape[0]
            for block in _prange((total + BLOCK - 1) // BLOCK):
                start = block * BLOCK
                count = min(BLOCK, total - start)
                offset = np.empty(BLOCK, np.int64)
                fraction = np.empty((dim, BLOCK), flat.dtype)
                _prepare(points, start, count, order, periods, strides, offset, fraction)
                for m in range(count):
                    value = _combine(flat, offset[m], strides, dim, order, fraction, m, real)
                    out[start + m] = min(max(value, lo), hi)

        return direct

    @_jit_parallel
    def _contract(inp, index, weight, lo, hi, out):
        # out[p, r, q] = sum_j weight[r, j] * inp[p, index[r, j], q], clipped; parallel over (p, r).
        npre, nout, nq = out.shape
        taps = index.shape[1]
        for pr in _prange(npre * nout):
            p = pr // nout
            r = pr - p * nout
            i0, i1, i2 = index[r, 0], index[r, 1], index[r, 2]
            w0, w1, w2 = weight[r, 0], weight[r, 1], weight[r, 2]
            if taps == 4:
                i3 = index[r, 3]
                w3 = weight[r, 3]
                for q in range(nq):
                    value = w0 * inp[p, i0, q] + w1 * inp[p, i1, q] + w2 * inp[p, i2, q] + w3 * inp[p, i3, q]
                    out[p, r, q] = min(max(value, lo), hi)
            else:
                for q in range(nq):
                    value = w0 * inp[p, i0, q] + w1 * inp[p, i1, q] + w2 * inp[p, i2, q]
                    out[p, r, q] = min(max(value, lo), hi)

    @_jit_parallel
    def _contract_last(inp, index, weight, lo, hi, out):
        # The same contraction along the last axis (one value per row and tap): a loop per row.
        npre, nout = out.shape[0], out.shape[1]
        taps = index.shape[1]
        for p in _prange(npre):
            for r in range(nout):
                value = weight[r, 0] * inp[p, index[r, 0], 0] + weight[r, 1] * inp[p, index[r, 1], 0]
                value += weight[r, 2] * inp[p, index[r, 2], 0]
                if taps == 4:
                    value += weight[r, 3] * inp[p, index[r, 3], 0]
                out[p, r, 0] = min(max(value, lo), hi)


def bspline_points(points, padded, order, lo, hi, out):
    """Evaluate the B-spline at ``points`` (N, d) from a :func:`pad_table` table into ``out`` (N,).

    The arithmetic uses ``padded.dtype``; results are clipped to ``[lo, hi]``.
    """
    real = padded.dtype.type
    periods = np.array([n - order for n in padded.shape], dtype=np.int64)
    strides = np.array(padded.strides, dtype=np.int64) // padded.itemsize
    flat = padded.reshape(-1)
    _point_kernel(padded.ndim, order)(points, flat, periods, strides, real(lo), real(hi), out)


def contract_axis(inp, index, weight, out, lo=-np.inf, hi=np.inf):
    """``out[p, r, q] = sum_j weight[r, j] * inp[p, index[r, j], q]`` clipped to ``[lo, hi]`` (C-contiguous).

    ``index`` and ``weight`` have 3 (quadratic) or 4 (cubic) taps per output.
    """
    lo, hi = weight.dtype.type(lo), weight.dtype.type(hi)
    if out.shape[2] == 1:
        _contract_last(inp, index, weight, lo, hi, out)
    else:
        _contract(inp, index, weight, lo, hi, out)
