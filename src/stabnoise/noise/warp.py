"""Domain warp: a noise source displaced by a vector field of noise, ``n(x + a · w(x))``.

The displacement ``w = (w_0, ..., w_{d-1})`` has one component per axis, each the warp field ``W`` (a
noise, by default an fBm of the warp source with its own octaves, lacunarity and gain) read at a
shifted point, ``w_k(x) = W(x + c_k)``. The shifts ``c_k`` are the first ``d`` non-zero band offsets of
:func:`~stabnoise.noise.fractal.octave_offsets` (tens of lattice cells apart, with evenly spread
fractional parts), so the components are decorrelated from each other and from ``W(x)`` itself.
The amplitude ``a`` is in lattice units of the source.

This is noise-rs's ``Displace`` with the displacements made from one field, and FastNoiseLite's
domain warp with a noise of the library as the warp.

References
----------
.. [1] K. Perlin and E. M. Hoffert, "Hypertexture", SIGGRAPH 1989 (displacing the domain of a noise).
.. [2] I. Quilez, "Domain warping", 2002 (fBm warped by fBm).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from .._validation import MAX_RESOLVED, InputError, check_real
from .base import Noise, as_points
from .fractal import (
    DEFAULT_GAIN,
    DEFAULT_LACUNARITY,
    DEFAULT_OCTAVES,
    FractalNoise,
    _check_source,
    octave_offsets,
)

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = ["DEFAULT_WARP_AMPLITUDE", "DomainWarpNoise", "domain_warp", "warp_shifts"]

#: Displacement amplitude ``a`` in lattice units when none is given.
DEFAULT_WARP_AMPLITUDE = 1.0


def warp_shifts(dim: int) -> np.ndarray:
    """The shifts ``c_k`` of the displacement's components, shape (dim, dim): row k is ``c_k``."""
    return octave_offsets(dim + 1, dim)[1:]


def _common_period(a: Sequence[float] | None, b: Sequence[float] | None) -> tuple[float, ...] | None:
    """A period of both noises: equal periods, else the least common multiple of integer ones, else None."""
    if a is None or b is None:
        return None
    if tuple(a) == tuple(b):
        return tuple(a)
    if all(float(p).is_integer() for p in (*a, *b)):
        return tuple(float(math.lcm(int(p), int(q))) for p, q in zip(a, b))
    return None


class DomainWarpNoise(Noise):
    """`source` at points displaced by a vector noise: ``n(x + a · w(x))``, ``w_k(x) = W(x + c_k)``.

    Parameters
    ----------
    source : noise object
        The noise that is displaced.
    warp : noise object, optional
        The warp source, of the same dimension (default: `source`). The warp field ``W`` is
        ``FractalNoise(warp, octaves=..., lacunarity=..., gain=...)`` (an fBm; with one octave, `warp`
        itself). For other band settings (rotations, weights) pass a ready
        :class:`~stabnoise.noise.fractal.FractalNoise` as `warp` and ``octaves=1``.
    amplitude : float
        Displacement scale ``a`` in lattice units (default :data:`DEFAULT_WARP_AMPLITUDE`; 0 gives
        `source`). The displacement ``a W`` may reach at most :data:`~stabnoise._validation.MAX_RESOLVED`
        (2**42) lattice units, ``|a| <= 2**42 / max|W|`` (about 2.2e12 for the default fBm of a source in
        [-1, 1]): a float64 displacement that large is spaced 2**-10 cells apart, so the warp field's
        rounding already moves the point by thousandths of a cell; beyond, by visible fractions, and the
        warped noise is no longer a function of the field.
    octaves, lacunarity, gain
        The warp field's fBm (default 6, 2, 0.5).

    Notes
    -----
    :attr:`range` is the source's: the warped noise takes the source's values at other points, so it
    never leaves the source's bounds. :attr:`period`: if `source` and ``W`` repeat on ``P``, then
    ``n(x + P + a w(x + P)) = n(x + a w(x) + P) = n(x + a w(x))``: the common period of the two (equal
    periods, or their least common multiple when integer), else None.
    :meth:`gradient` by the chain rule: ``∇ = (I + a J_w)^T ∇n(x + a w(x))``, with row ``k`` of the
    Jacobian ``J_w`` the gradient of ``W`` at ``x + c_k``; exact where the source and the warp field
    have gradients.
    :meth:`grid` evaluates the displacement on the grid (through the warp field's own grid path) and
    the source at the displaced points.
    """

    def __init__(
        self,
        source: Noise,
        warp: Noise | None = None,
        *,
        amplitude: float = DEFAULT_WARP_AMPLITUDE,
        octaves: int = DEFAULT_OCTAVES,
        lacunarity: float = DEFAULT_LACUNARITY,
        gain: float = DEFAULT_GAIN,
    ) -> None:
        self._source = _check_source(source)
        warp = self._source if warp is None else _check_source(warp, "warp")
        if warp.dim != source.dim:
            raise InputError(f"warp must have the dimension of the source ({source.dim}); got a {warp.dim}D {warp!r}")
        self._field = FractalNoise(warp, octaves=octaves, lacunarity=lacunarity, gain=gain)
        reach = max(abs(end) for end in self._field.range)
        limit = MAX_RESOLVED / reach if reach else None
        self._amplitude = check_real(
            amplitude,
            name="amplitude",
            low=None if limit is None else -limit,
            low_open=False,
            high=limit,
            why=f"in magnitude 2**42 lattice units over the warp field's reach {reach:g}",
        )
        self._dim = source.dim
        self._shifts = warp_shifts(self._dim)
        self._shifts.setflags(write=False)
        self._range = tuple(source.range)
        self._period = _common_period(source.period, self._field.period)

    source = property(lambda self: self._source, doc="The displaced noise n.")
    field = property(lambda self: self._field, doc="The warp field W (a FractalNoise of the warp source).")
    amplitude = property(lambda self: self._amplitude, doc="Displacement scale a (lattice units).")
    shifts = property(lambda self: self._shifts, doc="Shifts c_k of the components, shape (dim, dim).")

    @property
    def grid_dtype(self) -> np.dtype:  # type: ignore[override]  # the source's
        """Default grid dtype: the source's."""
        return self.source.grid_dtype

    def __repr__(self) -> str:
        return f"DomainWarpNoise({self.source!r}, warp={self.field!r}, amplitude={self.amplitude!r})"

    def displacement(self, points: ArrayLike) -> np.ndarray:
        """The displacement ``a · w(x)`` at `points` (..., d), shape (..., d)."""
        flat, lead = as_points(points, self.dim)
        return (self._amplitude * self._components(flat.astype(np.float64))).reshape(lead + (self.dim,))

    def _components(self, flat: np.ndarray) -> np.ndarray:
        return np.stack([self._field._evaluate(flat + c) for c in self._shifts], axis=-1)

    def _evaluate(self, flat: np.ndarray) -> np.ndarray:
        flat = flat.astype(np.float64)
        return self._source(flat + self._amplitude * self._components(flat)).astype(np.float64)

    def _gradient(self, flat: np.ndarray) -> np.ndarray:
        flat = flat.astype(np.float64)
        moved = flat + self._amplitude * self._components(flat)
        outer = self._source.gradient(moved).astype(np.float64)  # ∇n at the displaced points
        jacobian = np.stack([self._field._gradient(flat + c) for c in self._shifts], axis=1)  # (N, k, j)
        return outer + self._amplitude * np.einsum("nk,nkj->nj", outer, jacobian)

    def _grid(self, axes: Sequence[np.ndarray], dtype: np.dtype) -> np.ndarray:
        mesh = np.meshgrid(*axes, indexing="ij")
        moved = np.empty(mesh[0].shape + (self.dim,))
        for k, shift in enumerate(self._shifts):
            # component k on the grid shifted by c_k (the warp field's separable grid path where it has one)
            component = self._field._grid([a + c for a, c in zip(axes, shift)], np.dtype(np.float64))
            moved[..., k] = mesh[k] + self._amplitude * component
        return self._source(moved).astype(dtype, copy=False)


def domain_warp(source: Noise, points: ArrayLike, warp: Noise | None = None, **options: Any) -> np.ndarray:
    """`source` warped by `warp` (default: itself) at `points` (..., d); options as :class:`DomainWarpNoise`.

    Output range: the source's, ``source.range``.
    """
    return DomainWarpNoise(source, warp, **options)(points)
