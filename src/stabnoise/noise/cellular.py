"""Cellular (Worley) noise with one feature point per lattice cell, placed by a table.

Every integer lattice cell ``c`` (``c_k <= p_k < c_k + 1``) holds one feature point
``c + q(c)``, and cellular noise at a point ``p`` is built from the distances to the nearest feature
points (Worley 1996): ``F1`` (the nearest), ``F2`` (the second nearest), ``F2 - F1`` (zero on the
borders between cells, the "cracks"), or the *cell value* of the nearest point's cell.

Where the points come from
--------------------------
The feature points are read from one table ``T`` of shape ``n = (n_0, ..., n_{d-1})`` with bounds
``[lo, hi]``: the lattice wraps with ``n``, so the noise is periodic with :attr:`period` ``n``, as
table noise is. Component ``k`` of the point of cell ``c`` reads the table at the cell shifted by
``s_k`` (one integer shift per axis, for each component), and the cell value at a shift ``s_d``:

.. math:: u_k(c) = \\frac{T[(c + s_k) \\bmod n] - lo}{hi - lo} \\in [0, 1], \\qquad
          q_k(c) = \\tfrac12 + j\\,(-1)^{c_k \\bmod n_k}\\,(u_k(c) - \\tfrac12), \\qquad
          v(c) = T[(c + s_d) \\bmod n].

The *jitter* ``j`` in [0, 1] scales how far a point may stray from its cell's centre: ``j = 0`` puts
every point at the centre (a regular lattice), ``j = 1`` lets it lie anywhere in its cell. The
default shifts ``s_k`` are ``k * n_a // (d + 1)`` along every axis ``a``: d + 1 positions of the table
far apart on its diagonal, where a stabilized table (low autocorrelation) has uncorrelated values, so
the components are independent of one another. The sign ``(-1)^{c_k}`` alternates along axis ``k``:
a stabilized table is band-limited to high frequencies, so neighbouring values tend to lie on
opposite sides of the middle, which without the sign would push the points of neighbouring cells
towards each other (pairs and clusters); with it neighbours are displaced alike and keep their
distance. Measured (``tests/noise/test_cellular.py``): the mean nearest-neighbour distance of the feature
points is 0.672 cells with the shipped 2D table against 0.633 with uniform random tables (0.604
without the sign), 0.644 against 0.635 in 3D; the price is that the positions' histogram is that of
two halves of the table (one mirrored), not exactly the table's flat one. For an odd ``n_k`` two
neighbours across the wrap share a sign.
``rng`` draws the shifts at random instead: a new pattern at no cost, each component still the whole
table.

Output bounds (:attr:`CellularNoise.range`)
--------------------------------------------
Every ``q_k`` lies in ``[(1 - j)/2, (1 + j)/2]``. A point ``p`` in cell ``c`` is then at most
``A = (1 + j)/2`` from its own cell's point along every axis, so ``F1 <= ||(A, ..., A)||``. Let axis 0
be any axis and ``e = ±1`` the side of the cell's centre ``p`` lies on (``p_0 - c_0 >= 1/2`` gives
``e = 1``). The point of cell ``c + e·e_0`` is at most ``1/2 + A = 1 + j/2 = B`` away along axis 0 and
at most ``A`` along the others, so two distinct feature points lie within ``||(B, A, ..., A)||`` and
``F2 <= ||(B, A, ..., A)||`` (B >= A). In the three metrics (``||x||_2``, ``||x||_1``,
``||x||_inf``) this gives

=========  ======================  ======================================
metric     F1 <=                   F2 and F2 - F1 <=
=========  ======================  ======================================
euclidean  ``A sqrt(d)``           ``sqrt(B^2 + (d - 1) A^2)``
manhattan  ``A d``                 ``B + (d - 1) A``
chebyshev  ``A``                   ``B``
=========  ======================  ======================================

and 0 below (F2 >= F1 >= 0); the cell value stays within the table's bounds. These bounds hold for
every table; they are not claimed to be reached.

The search is exact
-------------------
Both kernels (the plain-numpy reference here and the compiled one, ``_ccellular.c``) visit the cells
in shells ``max_k |o_k| = r`` around ``p``'s cell, ``r = 1`` (the 3^d block, nearer cells first) first. A cell of shell
``r + 1`` is at least ``g = min_k min(r + 1 + q_min - f_k, f_k + r + 1 - q_max)`` away (``f = p - c``,
``q_min``/``q_max`` the extreme point positions of the table), so the search stops once ``g`` is no
less than the second-nearest distance so far: F1 and F2 are the true nearest distances over the whole
periodic point set, with any jitter and any metric (no 3^d approximation). Both kernels visit the
cells in one order (:func:`_first_shell`, then each further shell in lexicographic order) and keep
the first of equal distances, so they agree also at ties (points equidistant from two feature
points); the compiled kernel also skips the cells that cannot be nearer than the second nearest so
far, which changes no result.

Gradient
--------
Away from ties (where F1 or F2 is reached by two points and is not differentiable), with
``x = p - f`` for the nearest feature point ``f``: ``∇F1 = x / |x|`` (euclidean), ``sign(x)``
(manhattan), ``sign(x_a) e_a`` for the axis ``a`` of the largest ``|x_a|`` (chebyshev); the same with the
second-nearest point for F2; their difference for F2 - F1; zero for the cell value (piecewise
constant).

References
----------
.. [1] S. Worley, "A cellular texture basis function", SIGGRAPH 1996, pp. 291-294.
.. [2] J.-C. Yoon and I.-K. Lee, "Stabilized noise", Eurographics 2007: the table "can be used by any
       other noise mechanism which is based on predefined random numbers".
"""

from __future__ import annotations

import itertools
import math
import numbers
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from .._validation import (
    SUPPORTED_DIMS,
    InputError,
    as_generator,
    check_choice,
    check_within_bounds,
    describe,
)
from ..table import table_and_bounds
from . import _kernels
from .base import Noise, Seed, TableLike

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

try:
    from . import _ccellular  # type: ignore[attr-defined]  # compiled, without a stub
except ImportError:  # built without a C compiler (the extension is optional): the numpy kernel remains
    _ccellular = None

__all__ = [
    "CELL_RETURNS",
    "DEFAULT_JITTER",
    "DISTANCES",
    "POSITION_STEPS",
    "CellularNoise",
    "cellular_bounds",
    "cellular_reference",
    "default_shifts",
    "feature_table",
]

#: What the noise returns: the nearest distance, the second nearest, their difference, the cell value.
CELL_RETURNS = ("f1", "f2", "f2-f1", "value")
#: Distance metrics: ||x||_2, ||x||_1 and ||x||_inf.
DISTANCES = ("euclidean", "manhattan", "chebyshev")
#: Default jitter: a feature point may lie anywhere in its cell.
DEFAULT_JITTER = 1.0

#: True when CellularNoise uses the compiled kernel (built, and STABNOISE_PURE_NUMPY not set).
COMPILED = _ccellular is not None and not _kernels.PURE_NUMPY

#: Points evaluated at a time by the numpy kernel (bounds its temporaries to a few MiB).
_NUMPY_BLOCK = 65536


def _check_jitter(jitter: object) -> float:
    if isinstance(jitter, bool) or not isinstance(jitter, numbers.Real) or not 0.0 <= float(jitter) <= 1.0:
        raise InputError(
            f"jitter must be a number from 0 (points at the cell centres) to 1 (anywhere in the cell); "
            f"got {describe(jitter)}"
        )
    return float(jitter)


def default_shifts(shape: Sequence[int]) -> np.ndarray:
    """The table shifts of the d point components and the cell value: ``k * n_a // (d + 1)``, (d + 1, d)."""
    dim = len(shape)
    return np.array([[k * n // (dim + 1) for n in shape] for k in range(dim + 1)], dtype=np.int64)


def _check_shifts(shifts: ArrayLike, shape: Sequence[int]) -> np.ndarray:
    dim = len(shape)
    array = np.asarray(shifts)
    if array.shape != (dim + 1, dim) or array.dtype.kind not in "iu":
        raise InputError(
            f"shifts must be {dim + 1} rows of {dim} integers (one table shift per point component and one for "
            f"the cell value); got {describe(shifts)}"
        )
    return np.mod(array.astype(np.int64), np.array(shape, dtype=np.int64))


#: Resolution of the feature points: positions in a cell are whole multiples of 2^-8 (exact in binary).
POSITION_STEPS = 2**8


def feature_table(
    table: np.ndarray, bounds: tuple[float, float], jitter: float, shifts: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Each cell's feature point within the cell and its cell value: (cells, d) uint8 and (cells,) float64.

    Row ``i`` is the cell of flat (C-order) index ``i`` of the table's lattice. Column ``k`` of the
    first array is ``q_k = 1/2 + jitter * (-1)^c_k * (u_k - 1/2)`` (module notes) in units of 2^-8 of a cell,
    rounded to the nearest unit within ``[(1 - jitter)/2, (1 + jitter)/2]`` (so the proved bounds hold
    as they are) and at most ``1 - 2^-8``; the second array holds the cell values. 8-bit positions keep
    a 64^3 lattice's points in 768 KiB, in a core's cache (scattered 3D points ran about 1.5x faster than
    with 16-bit ones, which spill into the shared cache); 1/256 of a cell is far below what a rendering
    resolves. The one rule of where the points are,
    read by both kernels and the exports.
    """
    lo, hi = bounds
    dim = table.ndim
    shifted = [np.roll(table, tuple(-int(s) for s in shifts[k]), axis=tuple(range(dim))) for k in range(dim + 1)]
    low = math.ceil((1.0 - jitter) / 2.0 * POSITION_STEPS)
    high = min(math.floor((1.0 + jitter) / 2.0 * POSITION_STEPS), POSITION_STEPS - 1)
    codes = []
    for k, column in enumerate(shifted[:dim]):
        sign = np.where(np.arange(table.shape[k]) % 2, -1.0, 1.0).reshape([-1 if a == k else 1 for a in range(dim)])
        q = 0.5 + jitter * sign * ((column.astype(np.float64) - lo) / (hi - lo) - 0.5)
        codes.append(np.clip(np.rint(q * POSITION_STEPS), low, high).ravel())
    positions = np.ascontiguousarray(np.stack(codes, axis=-1).astype(np.uint8))
    values = np.ascontiguousarray(shifted[dim].ravel(), dtype=np.float64)
    return positions, values


def cellular_bounds(dim: int, distance: str, jitter: float) -> tuple[float, float]:
    """Proved upper bounds of (F1, F2) for `dim`, the `distance` metric and `jitter` (module notes)."""
    a, b = (1.0 + jitter) / 2.0, 1.0 + jitter / 2.0
    if distance == "euclidean":
        return a * math.sqrt(dim), math.sqrt(b * b + (dim - 1) * a * a)
    if distance == "manhattan":
        return a * dim, b + (dim - 1) * a
    return a, b


def _shell(radius: int, dim: int) -> np.ndarray:
    """Cell offsets with ``max |o_k| == radius`` (radius >= 2) in lexicographic order."""
    offsets = np.array(list(itertools.product(range(-radius, radius + 1), repeat=dim)), dtype=np.int64)
    return offsets[np.max(np.abs(offsets), axis=1) == radius]


def _first_shell(frac: np.ndarray) -> list[np.ndarray]:
    """The 3^d offsets around each point's cell, (N, d) each, in the order both kernels visit them.

    Per axis the point's own cell (0), then the neighbour on the side of the cell's centre the point
    lies on (nearer), then the other; the cells in lexicographic order of these choices. Nearer cells
    first let the compiled kernel skip most far ones; the order also decides ties.
    """
    side = np.where(frac >= 0.5, 1, -1)
    choices = (np.zeros_like(side), side, -side)
    return [
        np.stack([choices[k][:, a] for a, k in enumerate(digits)], axis=1)
        for digits in itertools.product(range(3), repeat=frac.shape[1])
    ]


def _measure(delta_sum: np.ndarray, delta: np.ndarray, distance: str) -> np.ndarray:
    """Fold one axis's difference into the running distance measure (squared for euclidean)."""
    if distance == "euclidean":
        return delta_sum + delta * delta
    if distance == "manhattan":
        return delta_sum + np.abs(delta)
    return np.maximum(delta_sum, np.abs(delta))


def cellular_reference(
    points: ArrayLike,
    positions: ArrayLike,
    values: np.ndarray,
    period: ArrayLike,
    distance: str,
    *,
    vectors: bool = False,
) -> tuple[np.ndarray, ...]:
    """Nearest and second-nearest feature distances and the nearest cell's value, in plain numpy.

    Parameters
    ----------
    points : (N, d) array_like
        Points (computed in float64).
    positions : (cells, d) array_like
        Each cell's point within the cell, in cell units (:func:`feature_table`'s codes / 2^8).
    values : (cells,) ndarray
        The cell values.
    period : tuple of int
        The lattice (table) shape.
    distance : {"euclidean", "manhattan", "chebyshev"}
    vectors : bool
        Also return ``p - f`` for the nearest and the second-nearest feature point, (N, d) each.

    Returns
    -------
    f1, f2, value : (N,) float64 ndarrays (and the two vector arrays with `vectors`)
    """
    points = np.asarray(points, dtype=np.float64)
    positions = np.asarray(positions, dtype=np.float64)
    parts = [
        _reference_block(points[s : s + _NUMPY_BLOCK], positions, values, period, distance, vectors)
        for s in range(0, max(points.shape[0], 1), _NUMPY_BLOCK)
    ]
    return tuple(np.concatenate(column) for column in zip(*parts))


def _reference_block(
    points: np.ndarray, positions: np.ndarray, values: np.ndarray, period: ArrayLike, distance: str, vectors: bool
) -> tuple[np.ndarray, ...]:
    n, dim = points.shape
    period = np.array(period, dtype=np.int64)
    strides = np.array([math.prod(period[a + 1 :]) for a in range(dim)], dtype=np.int64)
    q_min, q_max = float(positions.min()), float(positions.max())
    floor = np.floor(points)
    cell = floor.astype(np.int64)
    frac = points - floor
    best1, best2 = np.full(n, np.inf), np.full(n, np.inf)
    index1 = np.zeros(n, dtype=np.int64)
    offset1 = np.zeros((n, dim), dtype=np.int64)
    index2, offset2 = index1.copy(), offset1.copy()
    radius = 1
    active = np.arange(n)
    while active.size:
        if radius > 1:  # the nearest cell of this shell, one axis at a time (module notes)
            f = frac[active]
            gap = np.min(np.minimum((radius + q_min) - f, f - (q_max - radius)), axis=1)
            bound = gap * gap if distance == "euclidean" else gap
            active = active[bound < best2[active]]
            if not active.size:
                break
        f, c = frac[active], cell[active]
        b1, b2 = best1[active], best2[active]
        i1, i2, o1, o2 = index1[active], index2[active], offset1[active], offset2[active]
        for offset in _first_shell(f) if radius == 1 else _shell(radius, dim):
            offset = np.broadcast_to(offset, f.shape)
            flat = np.zeros(active.size, dtype=np.int64)
            for a in range(dim):
                flat += np.mod(c[:, a] + offset[:, a], period[a]) * strides[a]
            measure = np.zeros(active.size)
            for a in range(dim):
                measure = _measure(measure, positions[flat, a] + (offset[:, a] - f[:, a]), distance)
            first = measure < b1
            second = ~first & (measure < b2)
            b2 = np.where(first, b1, np.where(second, measure, b2))
            i2 = np.where(first, i1, np.where(second, flat, i2))
            o2 = np.where(first[:, None], o1, np.where(second[:, None], offset, o2))
            b1 = np.where(first, measure, b1)
            i1 = np.where(first, flat, i1)
            o1 = np.where(first[:, None], offset, o1)
        best1[active], best2[active] = b1, b2
        index1[active], index2[active], offset1[active], offset2[active] = i1, i2, o1, o2
        radius += 1
    if distance == "euclidean":
        best1, best2 = np.sqrt(best1), np.sqrt(best2)
    result: tuple[np.ndarray, ...] = (best1, best2, values[index1])
    if vectors:
        result += (frac - (offset1 + positions[index1]), frac - (offset2 + positions[index2]))
    return result


def _distance_gradient(x: np.ndarray, distance: str) -> np.ndarray:
    """Gradient of the distance |x| (x = p - f) with respect to p: unit vector, sign vector or axis vector."""
    if distance == "euclidean":
        norm = np.sqrt(np.sum(x * x, axis=1, keepdims=True))
        return np.divide(x, norm, out=np.zeros_like(x), where=norm > 0)
    if distance == "manhattan":
        return np.sign(x)
    axis = np.argmax(np.abs(x), axis=1)
    gradient = np.zeros_like(x)
    rows = np.arange(x.shape[0])
    gradient[rows, axis] = np.sign(x[rows, axis])
    return gradient


class CellularNoise(Noise):
    """Cellular (Worley) noise: distances to feature points placed one per lattice cell by a table.

    Parameters
    ----------
    table : array_like with 1 to 4 dimensions (``_validation.SUPPORTED_DIMS``), or a table with bounds
        Places the feature points and gives the cell values (module notes); the lattice wraps with its
        shape, which is :attr:`period`. A stabilized table gives evenly filled cells.
    cell_return : {"f1", "f2", "f2-f1", "value"}
        Nearest distance (default), second-nearest distance, their difference, or the table value of the
        nearest point's cell.
    distance : {"euclidean", "manhattan", "chebyshev"}
        The metric (default euclidean).
    jitter : float in [0, 1]
        How far a point may stray from its cell's centre (default 1: anywhere in the cell; 0: a regular
        lattice). Component ``k`` of a point is ``1/2 + jitter * (-1)^c_k * ((T - lo) / (hi - lo) - 1/2)``
        (module notes).
    bounds : (float, float), optional
        Bounds of the table values (default: the declared ones, else (-1, 1)); the table must lie in
        them.
    rng : {None, int, numpy.random.Generator}, optional
        None: the fixed table shifts of :func:`default_shifts`; otherwise one random shift per point
        component and for the cell value, drawn from `rng` (a new pattern from the same table).

    Notes
    -----
    :attr:`range` is ``(0, bound)`` with the proved bounds of the module notes for the distances, and
    the table's bounds for ``"value"``. Scattered points and grids use a compiled kernel (C, on
    ``STABNOISE_NUM_THREADS`` threads) when built, the numpy reference :func:`cellular_reference`
    otherwise; both search exactly and agree to rounding.

    Examples
    --------
    >>> import numpy as np, stabnoise
    >>> from stabnoise.noise import CellularNoise
    >>> noise = CellularNoise(np.random.default_rng(1).uniform(-1, 1, (32, 32)))
    >>> noise.grid((128, 128)).shape
    (128, 128)
    """

    def __init__(
        self,
        table: TableLike,
        *,
        cell_return: str = "f1",
        distance: str = "euclidean",
        jitter: float = DEFAULT_JITTER,
        bounds: tuple[float, float] | None = None,
        rng: Seed = None,
    ) -> None:
        self._return = check_choice(cell_return, CELL_RETURNS, name="cell_return")
        self._distance = check_choice(distance, DISTANCES, name="distance")
        self._jitter = _check_jitter(jitter)
        table, self._table_bounds = table_and_bounds(table, bounds, even=False)
        if table.ndim not in SUPPORTED_DIMS:
            raise InputError(f"table has {table.ndim} dimensions; allowed: {', '.join(map(str, SUPPORTED_DIMS))}")
        check_within_bounds(table, self._table_bounds)
        self._dim = table.ndim
        self._period = table.shape
        if rng is None:
            shifts = default_shifts(table.shape)
        else:
            generator = as_generator(rng)
            shifts = np.stack([generator.integers(0, n, self._dim + 1) for n in table.shape], axis=1)
        self._shifts = _check_shifts(shifts, table.shape)
        self._shifts.setflags(write=False)
        self._codes, self._values = feature_table(table, self._table_bounds, self._jitter, self._shifts)
        self._positions = self._codes / POSITION_STEPS  # exact
        for array in (self._codes, self._values, self._positions):
            array.setflags(write=False)
        self._stop = (float(self._positions.min()), float(self._positions.max()))  # q_min, q_max: the search's stop
        if self._return == "value":
            self._range = self._table_bounds
        else:
            f1, f2 = cellular_bounds(self._dim, self._distance, self._jitter)
            self._range = (0.0, f1 if self._return == "f1" else f2)

    cell_return = property(lambda self: self._return, doc="'f1', 'f2', 'f2-f1' or 'value'.")
    distance = property(lambda self: self._distance, doc="'euclidean', 'manhattan' or 'chebyshev'.")
    jitter = property(lambda self: self._jitter, doc="Jitter amount in [0, 1].")
    shifts = property(lambda self: self._shifts, doc="Table shifts of the point components and the cell value.")
    positions = property(
        lambda self: self._positions,
        doc="Per cell (C order): its feature point's position within the cell, (cells, d), in cells.",
    )
    position_codes = property(
        lambda self: self._codes, doc="The same positions in units of 2^-8 of a cell, (cells, d) uint8 (the kernels')."
    )
    values = property(lambda self: self._values, doc="Per cell (C order): its cell value, (cells,) float64.")

    def __repr__(self) -> str:
        return (
            f"CellularNoise(table of shape {self.period}, cell_return={self._return!r}, "
            f"distance={self._distance!r}, jitter={self._jitter:g})"
        )

    _cells = property(lambda self: (self._positions, self._values))

    def _combine(self, f1: np.ndarray, f2: np.ndarray, value: np.ndarray) -> np.ndarray:
        if self._return == "f1":
            return f1
        if self._return == "f2":
            return f2
        if self._return == "f2-f1":
            return f2 - f1
        return value

    def _evaluate(self, flat: np.ndarray) -> np.ndarray:
        points = np.ascontiguousarray(flat, dtype=np.float64)
        if not COMPILED:
            return self._combine(*cellular_reference(points, *self._cells, self._period, self._distance))  # type: ignore[call-arg]  # _cells: two arrays
        out = np.empty(points.shape[0])
        _kernels._run(_ccellular.points, (points, *self._kernel_args(), out), points.shape[0], _kernels.GRAIN)
        return out

    def _kernel_args(self) -> tuple[Any, ...]:
        period = np.array(self._period, dtype=np.int64)
        return (
            self._codes,
            self._values,
            period,
            *self._stop,
            DISTANCES.index(self._distance),
            CELL_RETURNS.index(self._return),
        )

    def _gradient(self, flat: np.ndarray) -> np.ndarray:
        if self._return == "value":
            return np.zeros_like(flat, dtype=np.float64)
        _, _, _, x1, x2 = cellular_reference(flat, *self._cells, self._period, self._distance, vectors=True)  # type: ignore[call-arg, misc]
        g1 = _distance_gradient(x1, self._distance)
        if self._return == "f1":
            return g1
        g2 = _distance_gradient(x2, self._distance)
        return g2 if self._return == "f2" else g2 - g1

    def _grid(self, axes: Sequence[np.ndarray], dtype: np.dtype) -> np.ndarray:
        shape = tuple(a.size for a in axes)
        if not COMPILED:
            return super()._grid(axes, dtype)
        coordinates = np.ascontiguousarray(np.concatenate(axes), dtype=np.float64)
        sizes = np.array(shape, dtype=np.int64)
        out = np.empty(math.prod(shape))
        _kernels._run(_ccellular.grid, (coordinates, sizes, *self._kernel_args(), out), out.size, _kernels.GRAIN)
        return out.astype(dtype, copy=False).reshape(shape)
