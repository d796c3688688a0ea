"""Looping animation: a noise whose last axis is time running around a closed circle through its source.

:class:`LoopNoise` turns a noise of ``d`` axes into one of ``d - 1``: the first ``d - 2`` axes are the
source's (space: they tile when the source is periodic), and the last is time ``τ``, which moves the
point around a circle in the source's last two axes,

    ``N_loop(x, τ) = N(x, c + r cos θ, c + r sin θ)``, ``θ = 2π τ / L``, ``r = L / (2π)``,

so ``τ`` is arc length in lattice units and the animation repeats exactly after ``L`` (its period along
time). A 4D table gives a tiling, looping 2D animation; a 3D table a looping 1D strip. (A 3D table's
own third axis, sampled over one period, is already a looping time axis for a 2D texture; a 4D table's
fourth axis likewise for a 3D volume: those need no wrapper.)

A circle rather than a straight line through one table axis: the loop closes for any loop length and
any lacunarity of a fractal source (the path is closed in the source's coordinates, whatever the
band), and a round path has no preferred lattice direction.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from .._validation import MAX_COORDINATE, InputError, check_real, describe
from .base import Noise

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = ["LOOP_CENTRE", "LoopNoise", "MAX_LENGTH"]

#: Centre ``c`` of the circle, in lattice units along each of the source's last two axes: off the
#: lattice points, so no frame sits on a row of lattice values.
LOOP_CENTRE = 0.5
#: Longest loop: its circle, of radius ``L / (2π)`` about :data:`LOOP_CENTRE`, stays within the source's
#: coordinate limit :data:`~stabnoise._validation.MAX_COORDINATE`.
MAX_LENGTH = 2.0 * math.pi * (MAX_COORDINATE - LOOP_CENTRE)


class LoopNoise(Noise):
    """A noise of ``source.dim - 1`` axes whose last axis is time on a closed loop (see the module notes).

    Parameters
    ----------
    source : noise object
        A noise of at least 2 dimensions (a :class:`~stabnoise.TableNoise`, a
        :class:`~stabnoise.FractalNoise` of one, ...).
    length : float, optional
        Loop length ``L`` in lattice units: the time period, from 0 (excluded) to :data:`MAX_LENGTH`.
        Default: the source's period along its last axis (as many lattice cells per loop as one period
        of a straight time axis), or 32 for a source without a period.

    Notes
    -----
    :attr:`range` is the source's (every value is a value of the source). :attr:`period` is the source's
    periods along its first ``d - 2`` axes followed by ``L``; without a source period, None. The time is
    reduced modulo ``L`` (exactly, with ``fmod``) before the angle is formed, so the loop repeats at any
    time coordinate up to the coordinate limit, not only near 0. The gradient follows by the chain rule:
    ``∂/∂τ = (∂N/∂z)(-sin θ) + (∂N/∂w)(cos θ)``.
    """

    def __init__(self, source: Noise, *, length: float | None = None) -> None:
        if not isinstance(source, Noise):
            raise TypeError(f"source must be a stabnoise noise; got {describe(source)}")
        if source.dim < 2:
            raise InputError(f"a loop needs a source of at least 2 dimensions; got a {source.dim}D {describe(source)}")
        if length is None:
            length = float(source.period[-1]) if source.period is not None else 32.0
        self._length = check_real(
            length,
            name="length",
            low=0.0,
            high=MAX_LENGTH,
            why="lattice units per loop; the circle of radius length / (2 pi) must stay within "
            "the coordinate limit 2**50",
        )
        self._source = source
        self._dim = source.dim - 1
        self._range = source.range
        self._period = None if source.period is None else (*source.period[:-2], self._length)

    source = property(lambda self: self._source, doc="The noise the loop runs through.")
    length = property(lambda self: self._length, doc="Loop length L (lattice units): the period along time.")
    radius = property(lambda self: self._length / (2.0 * math.pi), doc="Radius r = L / (2π) of the circle.")
    source = property(lambda self: self._source, doc="The looped noise, of one axis more.")

    @property
    def grid_dtype(self) -> np.dtype:  # type: ignore[override]  # the source's
        """Default grid dtype: the source's."""
        return self._source.grid_dtype

    def __repr__(self) -> str:
        return f"LoopNoise({self._source!r}, length={self._length:g})"

    def _angles(self, time: ArrayLike) -> np.ndarray:
        # the time reduced modulo the loop length first, exactly (fmod rounds nothing), so that a large
        # time keeps its phase: 2π τ / L rounded at τ = 1e15 would be off by hundredths of a radian
        phase = np.fmod(np.asarray(time, dtype=np.float64), self._length)
        return (2.0 * math.pi) * (phase / self._length)

    def _source_points(self, flat: np.ndarray) -> np.ndarray:
        theta = self._angles(flat[:, -1])
        circle = np.stack([LOOP_CENTRE + self.radius * np.cos(theta), LOOP_CENTRE + self.radius * np.sin(theta)], 1)
        return np.concatenate([flat[:, :-1].astype(np.float64), circle], axis=1).astype(flat.dtype, copy=False)

    def _evaluate(self, flat: np.ndarray) -> np.ndarray:
        return self._source(self._source_points(flat))

    def _gradient(self, flat: np.ndarray) -> np.ndarray:
        g = self._source.gradient(self._source_points(flat)).astype(np.float64)
        theta = self._angles(flat[:, -1])
        # d(c + r cos θ)/dτ = -sin θ and d(c + r sin θ)/dτ = cos θ, as r dθ/dτ = 1
        time = -np.sin(theta) * g[:, -2] + np.cos(theta) * g[:, -1]
        return np.concatenate([g[:, :-2], time[:, None]], axis=1)

    def _grid(self, axes: Sequence[np.ndarray], dtype: np.dtype) -> np.ndarray:
        theta = self._angles(axes[-1])
        z, w = LOOP_CENTRE + self.radius * np.cos(theta), LOOP_CENTRE + self.radius * np.sin(theta)
        out = np.empty(tuple(a.size for a in axes), dtype=dtype)
        for t in range(theta.size):  # one frame: the source's grid with its last two axes one sample each
            frame = self._source._grid([*axes[:-1], z[t : t + 1], w[t : t + 1]], dtype)
            out[..., t] = frame.reshape(frame.shape[:-2])
        return out
