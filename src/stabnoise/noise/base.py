"""The noise interface every kind implements, and the checks of points and grids it shares.

Every noise object in :mod:`stabnoise.noise` follows one small interface (:class:`Noise`):

- ``noise(points)`` evaluates at points of shape ``(..., d)`` (float32 or float64, the dtype is kept)
  and returns shape ``(...)``; float32 points (and grids) are refused for a noise whose :attr:`range`
  float32 cannot hold (beyond ±3.4e38: the values would overflow to inf and NaN), rather than computed
  in float64 behind the caller's back;
- ``noise.gradient(points)`` returns the analytic gradient, shape ``(..., d)``;
- ``noise.grid(shape, *, spacing=None, offset=None, dtype=None)`` samples a regular grid: sample
  ``(i_0, ..., i_{d-1})`` is the point ``p_k = offset_k + i_k * spacing_k``; the default spacing puts
  one whole period on the grid (so the result tiles) and the default offset is 0;
- ``noise.grid_blocks(shape, *, chunks, ...)`` and ``noise.to_dask(shape, *, chunks, ...)``: the same
  grid block by block (in memory one block at a time, or as a lazy ``dask.array``);
- ``noise.dim``, ``noise.range`` (documented bounds ``(lo, hi)`` the output never leaves) and
  ``noise.period`` (the lattice periods, or None).

Blocks of a grid
----------------
A block is computed as :func:`grid_block`: the noise's own grid evaluation on the *slices* of the whole
grid's coordinate vectors (not on coordinates recomputed from the block's corner, which would round
differently). Every kind computes each grid sample from its own coordinates only, so blocks assemble
into the one-shot :meth:`Noise.grid` bit for bit, whatever the chunks: block borders are seamless.
"""

from __future__ import annotations

import numbers
from collections.abc import Iterable, Iterator, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from .._validation import MAX_COORDINATE, InputError, check_shape, describe, float_dtype

if TYPE_CHECKING:
    from numpy.typing import ArrayLike, DTypeLike

__all__ = [
    "DEFAULT_CHUNK_SAMPLES",
    "MAX_COORDINATE",
    "NONPERIODIC_DEFAULT_SPACING",
    "Noise",
    "as_points",
    "block_regions",
    "check_chunks",
    "check_reach",
    "default_spacing",
    "grid_block",
    "grid_coordinates",
]

#: Largest finite float32: a noise whose range goes beyond is evaluated in float64 only.
FLOAT32_MAX = float(np.finfo(np.float32).max)

#: Grid spacing (lattice units per sample) used when a noise has no period to fill.
NONPERIODIC_DEFAULT_SPACING = 0.125

#: Samples per block when no chunks are given (16 MiB of float32): large enough that a block's
#: per-task overhead is negligible, small enough that a few blocks in flight per core stay far below a
#: GiB. Per axis: the largest power of two whose d-th power does not exceed it (2D 2048², 3D 128³).
DEFAULT_CHUNK_SAMPLES = 2**22
#: A seed: an integer, a numpy SeedSequence or Generator, or None for a fresh one (SPEC 7).
Seed = int | np.integer | np.random.SeedSequence | np.random.Generator | None
#: A table: an array, a :class:`~stabnoise.Table` or a stabilization result (what :func:`~stabnoise.as_table` takes).
TableLike = Any
#: Block sizes of a blocked grid: one for every axis, one per axis, or each axis's sizes (None: the default).
Chunks = int | Sequence[int | Sequence[int]] | None


# ----------------------------------------------------------------------------------------------- checks
def as_points(points: ArrayLike, dim: int, *, name: str = "points") -> tuple[np.ndarray, tuple[int, ...]]:
    """Check `points` of shape ``(..., dim)`` and return them flattened to ``(N, dim)`` plus the lead shape.

    float32 stays float32; other real dtypes become float64. NaN, infinite and too large coordinates
    (beyond :data:`MAX_COORDINATE`) raise :class:`~stabnoise.InputError`.
    """
    try:
        array = np.asarray(points)
    except Exception as error:  # ragged nested lists and objects numpy cannot hold
        raise InputError(f"{name} must be a numeric array of shape (..., {dim}); got {describe(points)}") from error
    if array.dtype.kind not in "iuf":
        raise InputError(f"{name} must hold real numbers; got dtype {array.dtype} (allowed: integer or float arrays)")
    if array.ndim == 0 or array.shape[-1] != dim:
        raise InputError(
            f"{name} must have shape (..., {dim}) for this {dim}-dimensional noise; got shape {array.shape}"
        )
    array = np.ascontiguousarray(array, dtype=float_dtype(array.dtype))
    flat = array.reshape(-1, dim)
    if flat.size:
        lo, hi = float(flat.min()), float(flat.max())
        if not (np.isfinite(lo) and np.isfinite(hi)):
            bad = int(flat.size - np.count_nonzero(np.isfinite(flat)))
            raise InputError(f"{name} contains {bad} NaN or infinite coordinate(s); all must be finite")
        if max(-lo, hi) > MAX_COORDINATE:
            raise InputError(
                f"{name} has a coordinate of magnitude {max(-lo, hi):.3g}; at most {MAX_COORDINATE:.3g} is "
                f"allowed (beyond it a float64 cannot resolve a lattice cell)"
            )
    return flat, array.shape[:-1]


def _per_axis(value: ArrayLike, dim: int, *, name: str, positive: bool) -> np.ndarray:
    """A scalar or a length-`dim` sequence of finite numbers as a float64 array of length `dim`."""
    try:
        array = np.array(value, dtype=float)
    except (TypeError, ValueError) as error:
        raise InputError(f"{name} must be a number or {dim} numbers; got {describe(value)}") from error
    if array.ndim == 0:
        array = np.full(dim, float(array))
    if array.shape != (dim,):
        raise InputError(f"{name} must be a number or {dim} numbers (one per axis); got {describe(value)}")
    if not np.all(np.isfinite(array)):
        raise InputError(f"{name} must be finite; got {describe(value)}")
    if positive and not np.all(array > 0):
        raise InputError(f"{name} must be > 0 (lattice units per sample); got {describe(value)}")
    return array


def default_spacing(period: Sequence[float] | None, shape: Sequence[int]) -> list[float]:
    """The grid spacing used when none is given: one whole period over the grid (so it tiles seamlessly).

    ``period_k / shape_k`` per axis, or :data:`NONPERIODIC_DEFAULT_SPACING` for a noise without a period.
    """
    if period is None:
        return [NONPERIODIC_DEFAULT_SPACING] * len(shape)
    return [p / n for p, n in zip(period, shape)]


def grid_coordinates(
    shape: Sequence[int],
    dim: int,
    period: Sequence[float] | None,
    *,
    spacing: ArrayLike | None = None,
    offset: ArrayLike | None = None,
) -> list[np.ndarray]:
    """Per-axis sample coordinates ``offset_k + i * spacing_k`` (float64) of a regular grid.

    Parameters
    ----------
    shape : sequence of int
        Number of samples along each of the `dim` axes.
    dim : int
        Dimension of the noise.
    period : tuple of float or None
        Lattice periods, for the default spacing (:func:`default_spacing`).
    spacing, offset : float or sequence of float, optional
        Lattice units per sample (> 0) and the coordinate of sample 0, scalar or per axis (default 0).

    Returns
    -------
    list of ndarray
        One float64 coordinate vector per axis.
    """
    sizes = check_shape(shape, dims=(dim,))
    if spacing is None:
        spacing = default_spacing(period, sizes)
    spacing = _per_axis(spacing, dim, name="spacing", positive=True)
    offset = _per_axis(0.0 if offset is None else offset, dim, name="offset", positive=False)
    context = f"offset {describe(offset.tolist())}, spacing {describe(spacing.tolist())}"
    # the furthest sample from the parameters alone (Python floats reach inf without a warning), before any array
    reach = max(abs(float(o)) + (n - 1) * float(h) for o, n, h in zip(offset, sizes, spacing))
    if reach > MAX_COORDINATE:
        raise InputError(f"grid reaches coordinate {reach:.3g} ({context}); at most {MAX_COORDINATE:.3g} is allowed")
    axes = [offset[k] + np.arange(sizes[k]) * spacing[k] for k in range(dim)]
    check_reach(axes, context)
    return axes


def check_reach(axes: Iterable[np.ndarray], context: str) -> None:
    """Refuse grid coordinate vectors that go beyond :data:`MAX_COORDINATE`; `context` says how they were made."""
    extreme = max(float(np.max(np.abs(axis))) for axis in axes)
    if extreme > MAX_COORDINATE:
        raise InputError(f"grid reaches coordinate {extreme:.3g} ({context}); at most {MAX_COORDINATE:.3g} is allowed")


def _default_chunk(dim: int) -> int:
    edge = 1
    while (2 * edge) ** dim <= DEFAULT_CHUNK_SAMPLES:
        edge *= 2
    return edge


def check_chunks(chunks: Any, shape: Sequence[int], *, name: str = "chunks") -> tuple[tuple[int, ...], ...]:
    """Block sizes per axis of a grid of `shape`, from `chunks` in any of the forms :meth:`Noise.to_dask` takes.

    `chunks` is None (:data:`DEFAULT_CHUNK_SAMPLES` per block, cut to the grid), one int for every axis,
    one int per axis (the last block of an axis may be smaller), or one sequence of block sizes per
    axis summing to that axis's size (uneven blocks, as ``dask.array`` writes them). A size must be from
    1 to the grid's size on its axis.
    """
    shape = tuple(int(n) for n in shape)
    dim = len(shape)
    if chunks is None:
        chunks = tuple(min(n, _default_chunk(dim)) for n in shape)
    elif isinstance(chunks, numbers.Integral) and not isinstance(chunks, bool):
        chunks = (chunks,) * dim
    try:
        per_axis = list(chunks)
    except TypeError:
        raise InputError(
            f"{name} must be an int, {dim} ints (one per axis) or {dim} sequences of block sizes; "
            f"got {describe(chunks)}"
        ) from None
    if len(per_axis) != dim:
        raise InputError(
            f"{name} must give {dim} axes (the grid is {'x'.join(map(str, shape))}); got {describe(chunks)}"
        )
    blocks = []
    for k, (size, chunk) in enumerate(zip(shape, per_axis)):
        if isinstance(chunk, numbers.Integral) and not isinstance(chunk, bool):
            if not 1 <= chunk <= size:  # type: ignore[operator]  # numbers.Integral declares no comparison
                raise InputError(
                    f"{name} {int(chunk)} on axis {k} must be from 1 to {size} (the grid's size on that axis)"
                )
            chunk = int(chunk)
            blocks.append((chunk,) * (size // chunk) + ((size % chunk,) if size % chunk else ()))
            continue
        try:
            sizes = tuple(chunk)
        except TypeError:
            sizes = None
        if (
            not sizes
            or not all(isinstance(c, numbers.Integral) and not isinstance(c, bool) and c >= 1 for c in sizes)  # type: ignore[operator]
            or sum(sizes) != size
        ):
            raise InputError(
                f"{name} on axis {k} must be a block size from 1 to {size} or positive block sizes summing to "
                f"{size}; got {describe(chunk)}"
            )
        blocks.append(tuple(int(c) for c in sizes))
    return tuple(blocks)


def block_regions(blocks: Sequence[Sequence[int]]) -> list[tuple[tuple[int, ...], tuple[slice, ...]]]:
    """Every block's index and its region of the grid (one slice per axis), in C order."""
    starts = [np.concatenate([[0], np.cumsum(sizes)]).astype(int) for sizes in blocks]
    return [
        (index, tuple(slice(int(s[i]), int(s[i + 1])) for s, i in zip(starts, index)))
        for index in np.ndindex(*(len(sizes) for sizes in blocks))
    ]


def grid_block(noise: Noise, dtype: DTypeLike, *axes: np.ndarray) -> np.ndarray:
    """One block of a grid: `noise` at the coordinate vectors `axes`, slices of the whole grid's.

    The one rule of every blocked grid (:meth:`Noise.grid_blocks`, :meth:`Noise.to_dask` and the
    writers of big fields); a module-level function so that a task of a process pool or a cluster
    refers to it by name.
    """
    return noise._grid(list(axes), np.dtype(dtype))


def _check_dtype(dtype: DTypeLike | None, default: DTypeLike | None, noise: Noise | None = None) -> np.dtype:
    """`dtype` (None: `default`) as float32 or float64; float32 only if it can hold `noise`'s range."""
    if dtype is None:
        dtype = default
    try:
        dtype = np.dtype(dtype)
    except TypeError as error:
        raise InputError(f"dtype must be float32 or float64; got {describe(dtype)}") from error
    if dtype not in (np.float32, np.float64):
        raise InputError(f"dtype must be float32 or float64; got {dtype}")
    if dtype == np.float32 and noise is not None and max(map(abs, noise.range)) > FLOAT32_MAX:
        raise InputError(
            f"dtype float32 cannot hold this noise's range {noise.range} (float32 reaches ±{FLOAT32_MAX:.4g}); "
            f"use float64 points or grids"
        )
    return dtype


# ------------------------------------------------------------------------------------------- interface
class Noise:
    """The interface of every noise: checked points and grids around a few private evaluation methods.

    Subclasses set ``_dim``, ``_range`` and ``_period`` in ``__init__`` and implement ``_evaluate(flat)``
    and ``_gradient(flat)`` on checked ``(N, d)`` arrays; they may override ``_grid(axes, dtype)`` with a
    faster separable evaluation. Noise objects are immutable: public attributes cannot be set, so a
    derived value such as :attr:`range` can never go stale (make a new noise instead).
    """

    dim = property(lambda self: self._dim, doc="Dimension d of the points.")
    range = property(lambda self: self._range, doc="Documented bounds (lo, hi) the output never leaves.")
    period = property(lambda self: self._period, doc="Lattice periods per axis, or None (aperiodic).")
    #: Default dtype of :meth:`grid`.
    grid_dtype: np.dtype = np.dtype(np.float64)

    def __setattr__(self, name: str, value: object) -> None:
        if not name.startswith("_"):
            raise AttributeError(f"{type(self).__name__} is immutable: cannot set {name!r}; make a new noise")
        object.__setattr__(self, name, value)

    def __call__(self, points: ArrayLike) -> np.ndarray:
        """Noise values at `points` of shape ``(..., dim)``; returns shape ``(...)`` in the points' dtype."""
        flat, lead = as_points(points, self.dim)
        _check_dtype(flat.dtype, None, self)
        return self._evaluate(flat).astype(flat.dtype, copy=False).reshape(lead)

    def gradient(self, points: ArrayLike) -> np.ndarray:
        """Analytic gradient at `points` of shape ``(..., dim)``; returns shape ``(..., dim)``."""
        flat, lead = as_points(points, self.dim)
        _check_dtype(flat.dtype, None, self)
        return self._gradient(flat).astype(flat.dtype, copy=False).reshape(lead + (self.dim,))

    def grid(
        self,
        shape: Sequence[int],
        *,
        spacing: ArrayLike | None = None,
        offset: ArrayLike | None = None,
        dtype: DTypeLike | None = None,
    ) -> np.ndarray:
        """Noise on a regular grid: sample ``i`` is the point ``offset + i * spacing`` (per axis).

        Parameters
        ----------
        shape : sequence of int
            Samples per axis (``dim`` values); axis 0 is the first index of the result.
        spacing : float or sequence of float, optional
            Lattice units per sample. Default (:func:`default_spacing`): ``period_k / shape_k``, one
            whole period, so the grid tiles seamlessly; without a period,
            :data:`NONPERIODIC_DEFAULT_SPACING`.
        offset : float or sequence of float, optional
            Coordinate of sample 0 (default 0).
        dtype : {None, float32, float64}
            Result dtype; default :attr:`grid_dtype`.

        Returns
        -------
        ndarray of `shape`
        """
        axes = grid_coordinates(shape, self.dim, self.period, spacing=spacing, offset=offset)
        return self._grid(axes, _check_dtype(dtype, self.grid_dtype, self))

    def grid_blocks(
        self,
        shape: Sequence[int],
        *,
        chunks: Chunks = None,
        spacing: ArrayLike | None = None,
        offset: ArrayLike | None = None,
        dtype: DTypeLike | None = None,
    ) -> Iterator[tuple[tuple[slice, ...], np.ndarray]]:
        """The grid of :meth:`grid`, one block at a time: yields ``(region, values)`` in C order.

        `region` is a tuple of slices of the whole grid; ``grid(...)[region]`` equals `values` bit for
        bit. Only one block is in memory at a time, so a writer can fill a file or a smaller array
        (16-bit pixels) of a grid too large to hold in floats. `chunks` as in :meth:`to_dask`.
        """
        axes = grid_coordinates(shape, self.dim, self.period, spacing=spacing, offset=offset)
        dtype = _check_dtype(dtype, self.grid_dtype, self)
        for _, region in block_regions(check_chunks(chunks, shape)):
            yield region, grid_block(self, dtype, *(a[r] for a, r in zip(axes, region)))

    def to_dask(
        self,
        shape: Sequence[int],
        *,
        chunks: Chunks = None,
        spacing: ArrayLike | None = None,
        offset: ArrayLike | None = None,
        dtype: DTypeLike | None = None,
    ) -> Any:
        """The grid of :meth:`grid` as a lazy ``dask.array``, one task per block (``pip install "stabnoise[big]"``).

        Parameters
        ----------
        shape, spacing, offset, dtype
            As in :meth:`grid`.
        chunks : int, sequence of int or sequence of sequences of int, optional
            Block shape: one size for every axis, one per axis, or each axis's block sizes (uneven
            blocks, summing to the axis's size); every size from 1 to the grid's size on its axis.
            Default: about :data:`DEFAULT_CHUNK_SAMPLES` samples per block (2048² in 2D, 128³ in 3D).

        Returns
        -------
        dask.array.Array
            Blocks computed by :func:`grid_block`, each costing in memory what a grid of its shape
            costs; assembled, the array equals ``grid(shape, spacing=..., offset=..., dtype=...)`` bit
            for bit. The noise travels once per worker, as a dependency of every block.
        """
        axes = grid_coordinates(shape, self.dim, self.period, spacing=spacing, offset=offset)
        dtype = _check_dtype(dtype, self.grid_dtype, self)
        blocks = check_chunks(chunks, shape)
        from .dask_grid import dask_grid  # dask is an optional dependency

        return dask_grid(grid_block, self, axes, dtype, blocks)

    def _grid(self, axes: Sequence[np.ndarray], dtype: np.dtype) -> np.ndarray:
        mesh = np.meshgrid(*axes, indexing="ij")
        flat = np.stack([m.ravel() for m in mesh], axis=-1)
        return self._evaluate(flat).astype(dtype, copy=False).reshape(tuple(a.size for a in axes))

    def _evaluate(self, flat: np.ndarray) -> np.ndarray:  # pragma: no cover - abstract
        raise NotImplementedError

    def _gradient(self, flat: np.ndarray) -> np.ndarray:  # pragma: no cover - abstract
        raise NotImplementedError
