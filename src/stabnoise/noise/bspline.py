"""B-spline table noise: the plain-numpy reference kernels, :class:`TableNoise` and :class:`ValueNoise`.

Table noise (the paper's Fig. 1) interpolates a table with a quadratic (or cubic) B-spline: table value
``i`` sits at lattice coordinate ``i`` and the table wraps periodically. The B-spline weights are a
partition of unity and nonnegative, so every output is a convex combination of table values and lies
within the table's bounds.

References
----------
.. [1] J.-C. Yoon and I.-K. Lee, "Stabilized noise", Eurographics 2007 (short papers).
.. [2] R. L. Cook and T. DeRose, "Wavelet noise", ACM SIGGRAPH 2005, pp. 803-811.
"""

from __future__ import annotations

import functools
import math
import numbers
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from .._validation import (
    DEFAULT_BOUNDS,
    MAX_VALUE,
    InputError,
    as_generator,
    check_bounds,
    check_shape,
    check_within_bounds,
    describe,
)
from ..splines import bspline_weights  # the one weight rule, shared with the constraints
from ..table import Table, as_table
from . import _kernels
from .base import Noise, Seed, TableLike
from .variants import Variant, VariantGroup, variant_group

if TYPE_CHECKING:
    from numpy.typing import ArrayLike, DTypeLike

__all__ = [
    "ORDERS",
    "TableNoise",
    "ValueNoise",
    "bspline_gradient",
    "bspline_value",
    "bspline_weights",
    "contract_axis_reference",
]

#: B-spline orders: 2 (quadratic, the paper's and Cook & DeRose's) and 3 (cubic).
ORDERS = (2, 3)

#: ``A(k) = ∫ B(x) B(x - k) dx`` at integer lags ``k = -m..m``: the centered B-spline of degree
#: ``2*order + 1`` at the integers (used for the exact spatial variance of table noise).
_SPLINE_AUTOCORRELATION = {
    2: np.array([1.0, 26.0, 66.0, 26.0, 1.0]) / 120.0,
    3: np.array([1.0, 120.0, 1191.0, 2416.0, 1191.0, 120.0, 1.0]) / 5040.0,
}


def _check_order(order: object) -> int:
    if isinstance(order, bool) or not isinstance(order, numbers.Integral) or order not in ORDERS:
        raise InputError(f"order must be 2 (quadratic B-spline) or 3 (cubic); got {describe(order)}")
    return int(order)


# ------------------------------------------------------------------------------------- B-spline kernels
def _bspline_sum(
    points: ArrayLike,
    table: np.ndarray,
    order: int,
    derivative_axis: int | None = None,
    dtype: DTypeLike = np.float64,
) -> np.ndarray:
    """Σ over the (order+1)^d neighbours of Π_k w_k · table, the plain-numpy reference.

    The weights are computed in float64 and the products and sums in `dtype` (float32 points).
    """
    points = np.asarray(points, dtype=np.float64)
    table = table.astype(dtype, copy=False)
    dim = table.ndim
    taps = []
    for k in range(dim):
        base, weights = bspline_weights(points[:, k], order, derivative=(k == derivative_axis))
        taps.append((base, weights.astype(dtype, copy=False)))
    total = np.zeros(points.shape[0], dtype=dtype)
    for combination in np.ndindex(*(order + 1,) * dim):
        index = tuple((taps[k][0] + j) % table.shape[k] for k, j in enumerate(combination))
        weight = np.prod([taps[k][1][:, j] for k, j in enumerate(combination)], axis=0)
        total += weight * table[index]
    return total


def bspline_value(points: ArrayLike, table: ArrayLike, *, order: int = 2) -> np.ndarray:
    """B-spline interpolation of a periodic `table` at `points` (plain numpy, float64 result).

    Parameters
    ----------
    points : (N, d) array_like
        Point component ``k`` indexes table axis ``k``; table value ``i`` sits at coordinate ``i``.
    table : ndarray with d dimensions
    order : {2, 3}

    Returns
    -------
    (N,) float64 ndarray

    Notes
    -----
    .. math:: N(p) = \\sum_{i \\in \\mathbb{Z}^d} T[i \\bmod n] \\prod_k B(p_k - i_k)

    with :math:`B` the centered B-spline of the given order (see :func:`bspline_weights`). This gathers
    the :math:`(order+1)^d` neighbours of every point; :class:`TableNoise` uses a compiled kernel that is
    tested against it.
    """
    return _bspline_sum(points, np.asarray(table), order)


def bspline_gradient(points: ArrayLike, table: ArrayLike, *, order: int = 2) -> np.ndarray:
    """Analytic gradient of :func:`bspline_value`, shape ``(N, d)`` (plain numpy, float64)."""
    table = np.asarray(table)
    return np.stack([_bspline_sum(points, table, order, derivative_axis=k) for k in range(table.ndim)], axis=-1)


def _grid_operator(
    coords: np.ndarray, order: int, n: int, dtype: DTypeLike
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Cells one grid axis uses (wrapped, in order) and its taps as positions in that list, with weights.

    The coordinates increase along the axis, so the cells form the run ``first .. last`` (unwrapped);
    when it is shorter than the period `n` only those cells are kept.
    """
    base, weights = bspline_weights(coords, order)
    taps = base[:, None] + np.arange(order + 1)
    first, last = int(base[0]), int(base[-1]) + order
    if last - first + 1 < n:
        used = (first + np.arange(last - first + 1)) % n
        index = taps - first
    else:
        used = np.arange(n)
        index = taps % n
    return used, np.ascontiguousarray(index), np.ascontiguousarray(weights, dtype=dtype)


def contract_axis_reference(inp: np.ndarray, index: np.ndarray, weight: np.ndarray) -> np.ndarray:
    """``out[p, r, q] = Σ_j weight[r, j] · inp[p, index[r, j], q]`` in plain numpy (test oracle)."""
    return np.einsum("rj,prjq->prq", weight, inp[:, index, :])


# ---------------------------------------------------------------------------------------- table noise
class TableNoise(Noise):
    """Periodic B-spline noise from any 1D to 4D table (the paper's noise, Fig. 1).

    Parameters
    ----------
    table : array_like with 1 to 4 dimensions, Table or StabilizationResult
        Random-number table: an array, or a :class:`~stabnoise.Table` (a loaded table file) or a
        stabilization result, which lend what they declare. Point component ``k`` indexes axis ``k``;
        value ``i`` sits at lattice coordinate ``i``; the table wraps, so :attr:`period` is
        ``table.shape``. float32 tables stay float32.
    order : {2, 3}
        Quadratic (default, as in the paper and in wavelet noise) or cubic B-spline.
    bounds : (float, float), optional
        Bounds of the table values, the noise's :attr:`range`. Default: the bounds the table declares,
        else (-1, 1). The table must lie within them.
    rng : {None, int, numpy.random.Generator}
        A seed that costs nothing: use one of the table's variants that keep its measures and give
        mutually uncorrelated noises (cyclic shifts and rotations of the lattice;
        :mod:`stabnoise.noise.variants`), chosen by the seed (:attr:`variant`). None (default): the table
        as given. Which variants a table offers depends on the kind of AC and the band limit it declares
        (a stabilization result or a loaded ``.npz`` declares them). A plain array has the measures'
        defaults, zero-padded AC and the separable band limit, hence no shifts: a 3D one offers its
        cyclic axis orders, a 1D or 2D one nothing, and `rng` is then refused (declare the table's AC
        with ``stabnoise.Table(values, periodic=True)``).

    Notes
    -----
    .. math:: N(p) = \\sum_{i} T[i \\bmod n] \\prod_{k} B(p_k - i_k)

    The weights are nonnegative and sum to one, so ``N`` is a convex combination of table values and
    never leaves :attr:`range` (the result is clipped to it only to absorb the last rounding error).
    A constant table is reproduced to rounding. The noise is :math:`C^{order-1}`: values and first
    derivatives are continuous across cell boundaries for both orders.

    Scattered points use a compiled kernel (C) when available, the numpy reference
    :func:`bspline_value` otherwise. The arithmetic is in the points' dtype, as on grids: float32
    points are computed in float32 (on a float32 copy of the table) after the lattice index is split
    off in float64. :meth:`grid` is separable: per axis a list of
    ``order + 1`` cell indices and weights per sample, contracted one axis at a time (``order + 1``
    multiply-adds per output and axis instead of ``(order + 1)^d`` gathers), on the block of the table
    the grid covers. The compiled kernels run on ``STABNOISE_NUM_THREADS`` threads (default: every
    available CPU); results do not depend on the thread count.

    Examples
    --------
    >>> import numpy as np, stabnoise
    >>> noise = stabnoise.TableNoise(np.random.default_rng(1).uniform(-1, 1, (64, 64)))
    >>> noise([[0.5, 2.25], [10.0, 3.0]]).shape
    (2,)
    >>> noise.grid((256, 256)).shape  # one whole period: tiles seamlessly
    (256, 256)
    """

    def __init__(
        self, table: TableLike, *, order: int = 2, bounds: Sequence[float] | None = None, rng: Seed = None
    ) -> None:
        self._order = _check_order(order)
        declared = as_table(table, even=False)
        self._range, periodic, band_limit = declared.resolve(bounds)
        self._declared = (periodic, band_limit)  # what the variants of the table keep
        table = declared.values
        check_within_bounds(table, self._range)
        chosen = None if rng is None else self.variants_of(table).choose(rng, declared=declared.periodic is not None)
        self._variant = chosen
        self._table = np.ascontiguousarray(table) if self._variant is None else self._variant.apply(table)
        self._table.setflags(write=False)
        self._dim = self._table.ndim
        self._period = self._table.shape

    @classmethod
    def default(cls, dim: int = 2, *, order: int = 2, rng: Seed = None) -> TableNoise:
        """Noise on the shipped stabilized table of `dim` dimensions (see :mod:`stabnoise.defaults`).

        `rng` picks one of its variants, as in :class:`TableNoise`.
        """
        from ..defaults import default_table  # the shipped tables are read only when asked for

        return cls(default_table(dim), order=order, rng=rng)

    table = property(lambda self: self._table, doc="The table (read-only).")
    order = property(lambda self: self._order, doc="B-spline order (2 or 3).")
    grid_dtype = property(lambda self: self._table.dtype, doc="Default grid dtype: the table's.")
    variant = property(
        lambda self: self._variant,
        doc="The :class:`~stabnoise.noise.variants.Variant` of the table that `rng` chose, or None.",
    )

    def variants_of(self, table: ArrayLike | None = None, *, proper: bool = True) -> VariantGroup:
        """The :class:`~stabnoise.noise.variants.VariantGroup` of this noise's table (or of `table`'s shape).

        `proper`: the variants seeds choose from (rotations of the lattice and shifts, whose noises are
        mutually uncorrelated); False: every variant that keeps the measures.
        """
        shape = self._table.shape if table is None else np.shape(table)
        periodic, band_limit = self._declared
        return variant_group(shape, periodic=periodic, band_limit=band_limit, proper=proper)

    def with_variant(self, variant: Variant) -> TableNoise:
        """The same noise on `variant` of this noise's table (same order, bounds and declared measures).

        Any variant that keeps the measures is accepted (``variants_of(proper=False)``), not only those
        seeds choose from.
        """
        if variant not in self.variants_of(proper=False):
            raise InputError(f"variant {describe(variant)} is not one of this table's variants that keep its measures")
        periodic, band_limit = self._declared
        declared = Table(variant.apply(self._table), bounds=self._range, periodic=periodic, band_limit=band_limit)
        other = TableNoise(declared, order=self._order)
        other._variant = variant
        return other

    def __repr__(self) -> str:
        chosen = "" if self._variant is None else f", variant {self._variant}"
        return f"{type(self).__name__}(table of shape {self._table.shape}, order={self._order}{chosen})"

    @functools.cached_property
    def variance(self) -> float:
        """Exact spatial variance of the noise over one period.

        Notes
        -----
        With :math:`x = T - \\bar T` and the circular autocorrelation :math:`R(k) = \\sum_i x_i x_{i+k}`,

        .. math:: \\frac{1}{|n|}\\int_{\\text{period}} (N - \\bar T)^2\\,dp = \\frac{1}{|n|}
                  \\sum_{k} R(k) \\prod_a A(k_a),\\qquad A(k) = \\int B(x) B(x-k)\\,dx,

        where :math:`A` at the integers is the centered B-spline of degree ``2*order + 1``.
        """
        x = self._table.astype(np.float64) - self._table.mean(dtype=np.float64)
        spectrum = np.fft.fftn(x)
        correlation = np.fft.ifftn(spectrum * np.conj(spectrum)).real
        lags = _SPLINE_AUTOCORRELATION[self._order]
        half = lags.size // 2
        total = 0.0
        for combination in np.ndindex(*(lags.size,) * x.ndim):
            shift = tuple((j - half) % n for j, n in zip(combination, x.shape))
            total += correlation[shift] * np.prod([lags[j] for j in combination])
        return float(total / x.size)

    def _padded(self, dtype: np.dtype) -> np.ndarray:
        """The table in `dtype`, extended periodically by ``order`` values per axis (compiled kernels)."""
        cache = self.__dict__.setdefault("_padded_tables", {})
        if dtype not in cache:
            cache[dtype] = _kernels.pad_table(self._table.astype(dtype, copy=False), self._order)
        return cache[dtype]

    def _evaluate(self, flat: np.ndarray) -> np.ndarray:
        lo, hi = self._range
        # Arithmetic in the points' dtype, as on grids: float32 points read a float32 copy of the table,
        # half the bytes of a float64 one (scattered 3D points wait on memory, not on arithmetic).
        if not _kernels.AVAILABLE:
            return np.clip(_bspline_sum(flat, self._table, self._order, dtype=flat.dtype), lo, hi)
        out = np.empty(flat.shape[0], dtype=flat.dtype)
        _kernels.bspline_points(flat, self._padded(flat.dtype), self._order, lo, hi, out)
        return out

    def _gradient(self, flat: np.ndarray) -> np.ndarray:
        return bspline_gradient(flat, self._table, order=self._order)

    def _grid(self, axes: Sequence[np.ndarray], dtype: np.dtype) -> np.ndarray:
        lo, hi = self._range
        # A grid that covers less than a period per axis needs only a block of the table: cut it out
        # first (a 128x128x64 grid at scale 1/8 reads 19x19x11 of a 128^3 table).
        cells, operators = [], []
        for k, n in enumerate(self._table.shape):
            used, index, weight = _grid_operator(axes[k], self._order, n, dtype)
            cells.append(used)
            operators.append((index, weight))
        current = self._table[np.ix_(*cells)] if any(c.size < n for c, n in zip(cells, self.period)) else self._table
        current = np.ascontiguousarray(current, dtype=dtype)
        # Contract the last axis first: the final (largest) step then combines whole contiguous rows.
        for k in reversed(range(self.dim)):
            index, weight = operators[k]
            before = math.prod(current.shape[:k])
            after = math.prod(current.shape[k + 1 :])
            inp = np.ascontiguousarray(current).reshape(before, current.shape[k], after)
            if _kernels.AVAILABLE:
                out = np.empty((before, axes[k].size, after), dtype=dtype)
                _kernels.contract_axis(inp, index, weight, out, lo, hi)
            else:
                out = contract_axis_reference(inp, index, weight)
            current = out.reshape(current.shape[:k] + (axes[k].size,) + current.shape[k + 1 :])
        if not _kernels.AVAILABLE:  # the compiled contraction clips as it goes
            np.clip(current, lo, hi, out=current)
        return current


class ValueNoise(TableNoise):
    """Value noise: :class:`TableNoise` on a plain uniform random table (the paper's "before").

    Parameters
    ----------
    shape : int or sequence of int
        Table shape (1 to 4 axes); an int means a 1D table. Default 128 x 128.
    rng : {None, int, numpy.random.Generator}
        Source of the table values.
    bounds : (float, float), optional
        The values are uniform in ``[lo, hi)``; :attr:`range` is `bounds`. Default (-1, 1).
    order : {2, 3}
        B-spline order.
    """

    def __init__(
        self,
        shape: int | Sequence[int] = (128, 128),
        *,
        rng: Seed = None,
        bounds: Sequence[float] | None = None,
        order: int = 2,
    ) -> None:
        lo, hi = check_bounds(DEFAULT_BOUNDS if bounds is None else bounds, name="bounds", within=MAX_VALUE)
        table = as_generator(rng).uniform(lo, hi, check_shape(shape))
        super().__init__(table, order=order, bounds=(lo, hi))
