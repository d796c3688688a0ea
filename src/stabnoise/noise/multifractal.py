"""Multifractals over any noise source: ridged and hybrid multifractal (Musgrave), billow and ping-pong.

Each is a :class:`~stabnoise.noise.fractal.FractalNoise` whose bands ``n_b = N_b(L^b R_b x + o_b)``
(octaves, lacunarity, band weights ``w_b = gain^b``, offsets, rotations, periods and grids as fBm) are
combined by another rule than the plain sum:

- ``billow``:   :math:`\\sum_b w_b (2|n_b| - 1)` (libnoise's and noise-rs's Billow);
- ``pingpong``: :math:`\\sum_b w_b (2 T(k (n_b + 1)) - 1)` with the triangle wave
  :math:`T(t) = 1 - |t \\bmod 2 - 1|` in [0, 1] and the strength ``k`` (FastNoiseLite's PingPong);
- ``ridged``:   :math:`\\sum_b w_b s_b`, :math:`s_0 = (c - |n_0|)^2`,
  :math:`s_b = \\mathrm{clamp}(g\\, s_{b-1}, 0, 1)\\,(c - |n_b|)^2` with the offset ``c`` and the
  ridge gain ``g`` (Musgrave's RidgedMultifractal; noise-rs's RidgedMulti has ``g = 1/attenuation``);
- ``hybrid``:   :math:`\\sum_b P_b`, :math:`P_0 = w_0 (n_0 + c)`,
  :math:`P_b = \\min(P_{b-1}, 1)\\, w_b (n_b + c)` (Musgrave's HybridMultifractal).

Musgrave writes the weights as ``w_b = L^{-bH}``: pass ``gain = lacunarity**-H`` (his examples use
``H = 1``, offset 1 and gain 2 for the ridged, ``H = 0.25`` and offset 0.7 for the hybrid multifractal).

References
----------
.. [1] F. K. Musgrave, "A Fractal Terrain Model", in D. S. Ebert et al., "Texturing & Modeling: A
   Procedural Approach", 3rd ed., 2002, chapter 16 (ridged and hybrid multifractals).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Iterator, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from .._validation import MAX_RESOLVED, MAX_VALUE, InputError, check_choice, check_real
from .base import Noise, check_reach
from .fractal import DEFAULT_GAIN, DEFAULT_LACUNARITY, DEFAULT_OCTAVES, FractalNoise, _check_source

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = [
    "DEFAULT_HYBRID_OFFSET",
    "DEFAULT_PINGPONG_STRENGTH",
    "DEFAULT_RIDGE_GAIN",
    "DEFAULT_RIDGED_OFFSET",
    "MULTIFRACTAL_MODES",
    "MultifractalNoise",
    "billow",
    "hybrid_multifractal",
    "pingpong",
    "ridged_multifractal",
]

#: The combination rules :class:`MultifractalNoise` offers.
MULTIFRACTAL_MODES = ("ridged", "billow", "hybrid", "pingpong")
#: Musgrave's offset of the ridged multifractal (the ridges' height: ``s = (offset - |n|)^2``).
DEFAULT_RIDGED_OFFSET = 1.0
#: Musgrave's gain of the ridged multifractal: band b's weight is ``clamp(gain * s_{b-1}, 0, 1)``.
DEFAULT_RIDGE_GAIN = 2.0
#: Musgrave's offset of the hybrid multifractal (``P_b`` uses ``n_b + offset``).
DEFAULT_HYBRID_OFFSET = 0.7
#: FastNoiseLite's ping-pong strength k: for n in [-1, 1], t = k (n + 1) crosses 2k folds of the triangle wave.
DEFAULT_PINGPONG_STRENGTH = 2.0

#: Which of the parameters each mode takes (the others are refused rather than ignored).
_PARAMETERS = {"ridged": ("offset", "ridge_gain"), "billow": (), "hybrid": ("offset",), "pingpong": ("strength",)}
_DEFAULTS = {
    "ridged": {"offset": DEFAULT_RIDGED_OFFSET, "ridge_gain": DEFAULT_RIDGE_GAIN},
    "billow": {},
    "hybrid": {"offset": DEFAULT_HYBRID_OFFSET},
    "pingpong": {"strength": DEFAULT_PINGPONG_STRENGTH},
}


def _magnitudes(lo: float, hi: float) -> tuple[float, float]:
    """Bounds of ``|n|`` for ``n`` in ``[lo, hi]``."""
    top = max(abs(lo), abs(hi))
    return (0.0 if lo <= 0.0 <= hi else min(abs(lo), abs(hi))), top


def _product(a: tuple[float, float], b: tuple[float, float]) -> tuple[float, float]:
    """Interval product ``a · b`` of two intervals (lo, hi)."""
    ends = [x * y for x in a for y in b]
    return min(ends), max(ends)


def _triangle(t: ArrayLike) -> np.ndarray:
    """``T(t) = 1 - |t mod 2 - 1|``: 0 at even, 1 at odd integers, slope ±1 between."""
    return 1.0 - np.abs(np.mod(t, 2.0) - 1.0)


def _triangle_bounds(t0: float, t1: float) -> tuple[float, float]:
    """Exact bounds of :func:`_triangle` over ``[t0, t1]``: an odd integer inside reaches 1, an even one 0."""
    ends = [float(_triangle(t0)), float(_triangle(t1))]
    top = 1.0 if math.ceil((t0 - 1) / 2) <= math.floor((t1 - 1) / 2) else max(ends)
    bottom = 0.0 if math.ceil(t0 / 2) <= math.floor(t1 / 2) else min(ends)
    return bottom, top


class MultifractalNoise(FractalNoise):
    """Ridged or hybrid multifractal, billow or ping-pong of a noise `source` (see the module's formulas).

    Parameters
    ----------
    source : noise object
        Any noise with the common interface (:class:`stabnoise.TableNoise`, ``PerlinNoise``, ...).
    mode : {"ridged", "billow", "hybrid", "pingpong"}
    octaves, lacunarity, gain, weights, offset_octaves, rotate
        The bands, as :class:`~stabnoise.noise.fractal.FractalNoise` (default 6 octaves, lacunarity 2,
        gain 0.5).
    offset : float, optional
        ``c`` of ridged (default :data:`DEFAULT_RIDGED_OFFSET`) and hybrid (default
        :data:`DEFAULT_HYBRID_OFFSET`); refused by the other modes. At most
        :data:`~stabnoise._validation.MAX_RESOLVED` (2**42) times the source's range width ``hi - lo`` in
        magnitude: beyond, ``|n| - c`` and ``n + c`` are rounded to steps larger than a thousandth of the
        noise's range, and from 2**52 on the noise is lost in the offset altogether.
    ridge_gain : float, optional
        ``g >= 0`` of ridged (default :data:`DEFAULT_RIDGE_GAIN`); refused by the other modes. At most
        ``1e100 / Q`` (:data:`~stabnoise._validation.MAX_VALUE`, ``Q`` the largest ``(c - |n|)^2``, see
        the notes), so that ``g s`` stays finite; the band weights ``clamp(g s, 0, 1)`` are long a step
        at ``s = 0`` by then.
    strength : float, optional
        ``k > 0`` of ping-pong (default :data:`DEFAULT_PINGPONG_STRENGTH`); refused by the other modes.
        ``t = k (n + 1)`` must stay within 2**42 (``k <= 2**42 / max(|lo + 1|, |hi + 1|)``, about 2.2e12
        for a source in [-1, 1]): beyond, the noise's rounding moves ``t`` by visible fractions of a fold
        of the triangle wave (period 2), and from 2**52 on by whole folds, so the values are no longer a
        function of the noise.

    Notes
    -----
    :attr:`range` (proved bounds, for a source range ``[lo, hi]``, ``|n|`` in ``[m, M]`` with ``m = 0``
    when ``lo <= 0 <= hi``, else ``min(|lo|, |hi|)``, and ``M = max(|lo|, |hi|)``). Each band's term lies
    in an interval ``I_b``; the sum lies in ``Σ_b w_b I_b`` (interval arithmetic, so any sign of ``w_b``):

    - billow: ``2|n| - 1`` lies in ``I = [2m - 1, 2M - 1]``.
    - ping-pong: ``t = k(n + 1)`` lies in ``[k(lo + 1), k(hi + 1)]``; ``T`` over it is bounded exactly by
      its ends, by 1 if the interval holds an odd integer and by 0 if it holds an even one; the term is
      ``2T - 1``, so within [-1, 1].
    - ridged: ``q = (c - |n|)^2`` lies in ``[q_lo, Q]``, with ``Q`` the larger of ``(c - m)^2`` and
      ``(c - M)^2`` and ``q_lo = 0`` if ``m <= c <= M``, else the smaller. The clamp is in [0, 1], so
      ``s_0`` lies in ``[q_lo, Q]`` and ``s_b`` (b ≥ 1) in ``[0, S_b]`` with ``S_0 = Q`` and
      ``S_b = Q · min(1, g S_{b-1})`` (``s_b <= Q clamp(g s_{b-1}) <= Q min(1, g S_{b-1})`` as g ≥ 0).
    - hybrid: ``P_0`` lies in ``w_0 [lo + c, hi + c]`` and ``P_b`` in the interval product
      ``[min(lo_{b-1}, 1), min(hi_{b-1}, 1)] · w_b [lo + c, hi + c]`` of the previous interval; the sum
      of the ``P_b`` lies in the sum of these intervals.

    :meth:`gradient`: the chain rule through every band (``∇n_b = L^b R_b^T ∇N_b``). Where the rule has a
    kink the gradient takes one side, stated here: ``|n|`` at ``n = 0`` (billow, ridged) uses
    ``sign(0) = 0``, the mean of the two one-sided gradients; the ping-pong folds at integer ``t`` take
    the side of increasing ``t`` (slope +1 at even, -1 at odd integers); the clamps (ridged at
    ``g s = 0`` and ``g s = 1``, hybrid at ``P = 1``) take the clamped side, gradient 0 through the clamp.
    """

    # The parameters of the mode (None for the modes that do not take them): numbers wherever they are used.
    _offset: Any
    _ridge_gain: Any
    _strength: Any

    def __init__(
        self,
        source: Noise,
        *,
        mode: str = "ridged",
        octaves: int = DEFAULT_OCTAVES,
        lacunarity: float = DEFAULT_LACUNARITY,
        gain: float = DEFAULT_GAIN,
        weights: ArrayLike | None = None,
        offset_octaves: bool = True,
        rotate: bool = False,
        offset: float | None = None,
        ridge_gain: float | None = None,
        strength: float | None = None,
    ) -> None:
        mode = check_choice(mode, MULTIFRACTAL_MODES, name="mode")
        given = {"offset": offset, "ridge_gain": ridge_gain, "strength": strength}
        for name, value in given.items():
            if value is not None and name not in _PARAMETERS[mode]:
                takes = ", ".join(_PARAMETERS[mode]) or "none of offset, ridge_gain, strength"
                raise InputError(f"{name} does not apply to {mode} noise (it takes {takes}); got {name}={value!r}")
        values = {**_DEFAULTS[mode], **{k: v for k, v in given.items() if v is not None}}
        # set before FractalNoise.__init__, which computes the range through _bounds
        self._combination = mode
        self._offset = self._ridge_gain = self._strength = None
        lo, hi = _check_source(source).range
        if "offset" in values:
            width = hi - lo
            self._offset = check_real(
                values["offset"],
                name="offset",
                low=-MAX_RESOLVED * width,
                low_open=False,
                high=MAX_RESOLVED * width,
                why=f"in magnitude 2**42 times the source's range width {width:g}, beyond "
                f"which n + c no longer resolves the noise",
            )
        if "ridge_gain" in values:
            m, top = _magnitudes(lo, hi)
            q_hi = max((self._offset - m) * (self._offset - m), (self._offset - top) * (self._offset - top))
            self._ridge_gain = check_real(
                values["ridge_gain"],
                name="ridge_gain",
                low=0.0,
                low_open=False,
                high=MAX_VALUE / q_hi if q_hi else None,
                why=f"g (c - |n|)^2 must stay within {MAX_VALUE:g}; the largest ridge (c - |n|)^2 is {q_hi:g}",
            )
        if "strength" in values:
            reach = max(abs(lo + 1), abs(hi + 1))
            self._strength = check_real(
                values["strength"],
                name="strength",
                low=0.0,
                high=MAX_RESOLVED / reach,
                why="t = k (n + 1) must stay within 2**42 over the source's range; beyond, the folds are not resolved",
            )
        super().__init__(
            source,
            octaves=octaves,
            lacunarity=lacunarity,
            gain=gain,
            weights=weights,
            offset_octaves=offset_octaves,
            rotate=rotate,
        )
        self._mode = mode

    def _parameters(self) -> str:
        given = "".join(f", {name} {getattr(self, '_' + name)!r}" for name in _PARAMETERS[self._combination])
        return f"{super()._parameters()}{given}"

    offset = property(lambda self: self._offset, doc="Offset c of ridged and hybrid (None for the others).")
    ridge_gain = property(lambda self: self._ridge_gain, doc="Ridge gain g of ridged (None for the others).")
    strength = property(lambda self: self._strength, doc="Ping-pong strength k (None for the others).")

    def __repr__(self) -> str:
        extra = "".join(f", {name}={getattr(self, name)!r}" for name in _PARAMETERS[self._combination])
        return (
            f"MultifractalNoise({self.source!r}, mode={self._combination!r}, octaves={self.octaves}, "
            f"lacunarity={self.lacunarity}{extra})"
        )

    # ------------------------------------------------------------------------------------------ range
    def _bounds(self, source_range: tuple[float, float]) -> tuple[float, float]:
        lo, hi = source_range
        mode = self._combination
        if mode == "hybrid":
            total, previous = (0.0, 0.0), None
            for w in self.weights:
                signal = _product((w, w), (lo + self._offset, hi + self._offset))
                term = signal if previous is None else _product((min(previous[0], 1.0), min(previous[1], 1.0)), signal)
                total, previous = (total[0] + term[0], total[1] + term[1]), term
            return (float(total[0]), float(total[1]))
        if mode == "billow":
            m, top = _magnitudes(lo, hi)
            intervals = [(2 * m - 1, 2 * top - 1)] * self.octaves
        elif mode == "pingpong":
            t_lo, t_hi = _triangle_bounds(self._strength * (lo + 1), self._strength * (hi + 1))
            intervals = [(2 * t_lo - 1, 2 * t_hi - 1)] * self.octaves
        else:  # ridged
            m, top = _magnitudes(lo, hi)
            ends = ((self._offset - m) * (self._offset - m), (self._offset - top) * (self._offset - top))
            q_lo, q_hi = (0.0 if m <= self._offset <= top else min(ends)), max(ends)
            intervals, reach = [(q_lo, q_hi)], q_hi
            for _ in range(1, self.octaves):
                reach = q_hi * min(1.0, self._ridge_gain * reach)
                intervals.append((0.0, reach))
        low = sum(min(w * a, w * b) for w, (a, b) in zip(self.weights, intervals))
        high = sum(max(w * a, w * b) for w, (a, b) in zip(self.weights, intervals))
        return (float(low), float(high))

    # ------------------------------------------------------------------------------------ combination
    def _combine(self, bands: Iterable[np.ndarray], gradients: Iterator[np.ndarray] | None = None) -> Any:
        """The rule applied to the bands, one at a time: value (and gradient if band gradients are given).

        `bands` yields the band values ``n_b`` (any shape; they are overwritten); `gradients` the matching
        ``∇n_b`` (shape + (d,)). Values are combined in place, in the bands' dtype, as a grid needs.
        """
        mode = self._combination
        total: Any
        total_gradient: Any
        state: Any
        state_gradient: Any
        term_gradient: Any
        slope: Any
        s_gradient: Any
        total = total_gradient = state = state_gradient = term_gradient = None
        for b, n in enumerate(bands):
            g = None if gradients is None else next(gradients)
            w = float(self.weights[b])
            if mode == "billow":  # w (2|n| - 1)
                slope = None if g is None else 2 * w * np.sign(n)
                term = np.abs(n, out=n)
                term *= 2 * w
                term -= w
            elif mode == "pingpong":  # w (2 T(t) - 1) = w (1 - 2 |t mod 2 - 1|), t = k (n + 1)
                n += 1
                n *= self._strength
                halves = np.floor(0.5 * n)  # t mod 2 as t - 2 floor(t/2), as the exports write it
                halves *= 2
                folded = np.subtract(n, halves, out=n)
                slope = None if g is None else np.where(folded < 1.0, 2 * w, -2 * w) * self._strength
                folded -= 1
                term = np.abs(folded, out=folded)
                term *= -2 * w
                term += w
            elif mode == "ridged":  # s_b = clamp(g s_{b-1}, 0, 1) (c - |n|)^2
                ridge_slope = None if g is None else np.sign(n)
                ridge = np.abs(n, out=n)
                np.subtract(self._offset, ridge, out=ridge)
                if g is not None:
                    q_gradient = (-2 * ridge * ridge_slope)[..., None] * g
                q = np.square(ridge, out=ridge)
                if state is None:
                    s, s_gradient = q, (None if g is None else q_gradient)
                else:
                    scaled = self._ridge_gain * state
                    if g is not None:
                        inside = ((scaled > 0.0) & (scaled < 1.0)) * self._ridge_gain
                        s_gradient = (inside * q)[..., None] * state_gradient
                    clamp = np.clip(scaled, 0.0, 1.0, out=scaled)
                    if g is not None:
                        s_gradient += clamp[..., None] * q_gradient
                    s = np.multiply(clamp, q, out=q)
                state, state_gradient = s, (None if g is None else s_gradient)
                term = w * s
                term_gradient = None if g is None else w * s_gradient
            else:  # hybrid: P_b = min(P_{b-1}, 1) w (n + c)
                signal = n
                signal += self._offset
                signal *= w
                if state is None:
                    term, term_gradient = signal, (None if g is None else w * g)
                else:
                    weight = np.minimum(state, 1.0)
                    if g is not None:
                        term_gradient = ((state < 1.0) * signal)[..., None] * state_gradient + (weight * w)[
                            ..., None
                        ] * g
                    term = np.multiply(weight, signal, out=signal)
                state, state_gradient = term, term_gradient
            if mode in ("billow", "pingpong") and g is not None:
                term_gradient = slope[..., None] * g
            if total is None:
                total = term.copy() if mode == "hybrid" else term  # a hybrid term is also the next state
            else:
                total += term
            if g is not None:
                total_gradient = term_gradient if total_gradient is None else total_gradient + term_gradient
        return total if gradients is None else (total, total_gradient)

    def _band_values(self, flat: np.ndarray) -> Iterator[np.ndarray]:
        for b in range(self.octaves):
            yield self._band_source(b)(self._band_points(flat, b)).astype(np.float64, copy=False)

    def _band_gradients(self, flat: np.ndarray) -> Iterator[np.ndarray]:
        for b in range(self.octaves):
            g = self._band_source(b).gradient(self._band_points(flat, b)).astype(np.float64) * self.frequencies[b]
            yield g if self.rotations is None else g @ self.rotations[b]  # d/dx N(R x) = R^T ∇N

    def _evaluate(self, flat: np.ndarray) -> np.ndarray:
        flat = flat.astype(np.float64)
        return self._combine(self._band_values(flat))

    def _gradient(self, flat: np.ndarray) -> np.ndarray:
        flat = flat.astype(np.float64)
        return self._combine(self._band_values(flat), self._band_gradients(flat))[1]

    def _grid(self, axes: Sequence[np.ndarray], dtype: np.dtype) -> np.ndarray:
        if self.rotations is not None:
            return super()._grid(axes, dtype)

        def bands() -> Iterator[np.ndarray]:
            for b in range(self.octaves):
                # band coordinates sample by sample as at points (x*L^b + o_b), so blocks match the whole
                band_axes = [a * self.frequencies[b] + o for a, o in zip(axes, self.offsets[b])]
                check_reach(band_axes, f"band {b} at frequency {self.frequencies[b]:g}")
                yield self._band_source(b)._grid(band_axes, dtype)

        total = self._combine(bands())
        return np.clip(total, *self.range, out=total).astype(dtype, copy=False)


def ridged_multifractal(source: Noise, points: ArrayLike, **options: Any) -> np.ndarray:
    """Musgrave's ridged multifractal of `source` at `points` (..., d); options as :class:`MultifractalNoise`.

    Output range: ``MultifractalNoise(source, mode="ridged", **options).range``; for a source in [-1, 1]
    with the default offset 1 and positive weights that is ``[0, Σ_b w_b]``.
    """
    return MultifractalNoise(source, mode="ridged", **options)(points)


def billow(source: Noise, points: ArrayLike, **options: Any) -> np.ndarray:
    """Billow ``Σ_b w_b (2|n_b| - 1)`` of `source` at `points` (..., d); options as :class:`MultifractalNoise`.

    Output range: ``MultifractalNoise(source, mode="billow", **options).range``; ``[-1, 1] Σ_b w_b`` for
    a source in [-1, 1] and positive weights.
    """
    return MultifractalNoise(source, mode="billow", **options)(points)


def hybrid_multifractal(source: Noise, points: ArrayLike, **options: Any) -> np.ndarray:
    """Musgrave's hybrid multifractal of `source` at `points` (..., d); options as :class:`MultifractalNoise`.

    Output range: ``MultifractalNoise(source, mode="hybrid", **options).range`` (interval bounds).
    """
    return MultifractalNoise(source, mode="hybrid", **options)(points)


def pingpong(source: Noise, points: ArrayLike, **options: Any) -> np.ndarray:
    """Ping-pong ``Σ_b w_b (2 T(k (n_b + 1)) - 1)`` of `source` at `points`; options as :class:`MultifractalNoise`.

    Output range: ``MultifractalNoise(source, mode="pingpong", **options).range``, within
    ``[-1, 1] Σ_b |w_b|``.
    """
    return MultifractalNoise(source, mode="pingpong", **options)(points)
