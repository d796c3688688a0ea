"""Multi-band noise over any noise source: fractal Brownian motion (fBm) and turbulence.

.. math:: \\text{fbm}(x) = s \\sum_{b=0}^{B-1} w_b\\, N(L^b R_b x + o_b), \\qquad
          \\text{turbulence}(x) = s \\sum_{b=0}^{B-1} w_b\\, |N(L^b R_b x + o_b)|

with octaves ``B``, lacunarity ``L``, band weights ``w_b = gain^b`` (or given, as in wavelet noise),
per-band offsets ``o_b`` and optional rotations ``R_b`` so that the bands' lattices do not line up, and
the amplitude ``s = 1`` or, with ``normalize``, ``s = 1 / sqrt(σ² Σ w_b²)`` where ``σ²`` is the single-band
variance. For band-limited bands (wavelet noise, stabilized tables) the bands are nearly uncorrelated
and the fBm variance is :math:`σ^2 \\sum_b w_b^2` (Cook & DeRose 2005, section 5), so the normalized fBm
has unit variance.

References
----------
.. [1] D. S. Ebert et al., "Texturing & Modeling: A Procedural Approach", 3rd ed., 2002.
.. [2] R. L. Cook and T. DeRose, "Wavelet noise", ACM SIGGRAPH 2005 (multi-band noise, eq. 9).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from .._validation import MAX_COORDINATE, InputError, check_choice, check_count, check_real, describe
from .base import Noise, check_reach

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = [
    "DEFAULT_GAIN",
    "DEFAULT_LACUNARITY",
    "DEFAULT_OCTAVES",
    "MAX_GRADIENT_SCALE",
    "MAX_OCTAVES",
    "FractalNoise",
    "fbm",
    "octave_offsets",
    "octave_rotations",
    "turbulence",
]

#: Default number of bands.
DEFAULT_OCTAVES = 6
#: Most bands accepted: with lacunarity 2, band 31 already scales coordinates by 2**31.
MAX_OCTAVES = 32
#: Largest scale ``s Σ_b |w_b| L^b max(|lo|, |hi|)`` of the gradient: float64 reaches 1.8e308, and the
#: source's own gradient is a few times its range per lattice unit.
MAX_GRADIENT_SCALE = 1e300
#: Default frequency ratio of successive bands.
DEFAULT_LACUNARITY = 2.0
#: Default amplitude ratio of successive bands (``w_b = gain**b``).
DEFAULT_GAIN = 0.5
#: Fractal modes.
MODES = ("fbm", "turbulence")

# Additive recurrence with the generalized golden ratio (Roberts' R_d sequence): per-band offsets
# whose fractional parts are evenly spread, so no two bands share their lattice alignment.
# (φ_d is the positive root of x^(d+1) = x + 1.)
_PLASTIC = {1: 1.6180339887498949, 2: 1.3247179572447460, 3: 1.2207440846057596, 4: 1.1673039782614187}


def octave_offsets(octaves: int, dim: int) -> np.ndarray:
    """Per-band offsets ``o_b`` (lattice units), shape (octaves, dim); band 0 has offset 0.

    ``o_{b,k} = frac(b · φ_d^{-(k+1)})`` scaled by 64, with ``φ_d`` the generalized golden ratio: the
    fractional parts (what matters relative to the lattice) are evenly spread over the cell.
    """
    phi = _PLASTIC[dim]
    alpha = phi ** -np.arange(1.0, dim + 1)
    return 64.0 * np.mod(np.arange(octaves)[:, None] * alpha, 1.0)


def octave_rotations(octaves: int, dim: int) -> np.ndarray:
    """Per-band rotation matrices ``R_b``, shape (octaves, dim, dim); band 0 is the identity.

    2D: rotation by ``b`` times the golden angle. 3D: ``b`` times a fixed rotation about the axis
    (1, 2, 3)/sqrt(14) by the golden angle. 4D: ``b`` times a fixed double rotation, by the golden angle
    in one plane and by ``φ_4`` times it in the orthogonal plane, the planes spanned by the columns of
    the Householder reflection ``H = I - 2vvᵀ``, ``v = (1, 2, 3, 4)/sqrt(30)`` (so no plane is a
    coordinate plane). 1D: identity (there is nothing to rotate).
    """
    golden_angle = math.pi * (3.0 - math.sqrt(5.0))
    out = np.tile(np.eye(dim), (octaves, 1, 1))
    for b in range(1, octaves):
        angle = b * golden_angle
        c, s = math.cos(angle), math.sin(angle)
        if dim == 2:
            out[b] = [[c, -s], [s, c]]
        elif dim == 3:
            axis = np.array([1.0, 2.0, 3.0]) / math.sqrt(14.0)
            cross = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
            out[b] = c * np.eye(3) + s * cross + (1 - c) * np.outer(axis, axis)  # Rodrigues
        elif dim == 4:
            v = np.arange(1.0, 5.0) / math.sqrt(30.0)
            basis = np.eye(4) - 2.0 * np.outer(v, v)
            c2, s2 = math.cos(angle * _PLASTIC[4]), math.sin(angle * _PLASTIC[4])
            planes = np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, c2, -s2], [0, 0, s2, c2]])
            out[b] = basis @ planes @ basis.T
    return out


def _check_source(source: object, name: str = "source") -> Noise:
    if not isinstance(source, Noise):
        raise TypeError(
            f"{name} must be a stabnoise noise (a Noise such as TableNoise or PerlinNoise); got {describe(source)}"
        )
    return source


def _frozen(array: np.ndarray) -> np.ndarray:
    array = np.array(array, dtype=np.float64)
    array.setflags(write=False)
    return array


def _band_variant_sources(source: Any, octaves: int, band_variants: bool) -> tuple[Noise, ...] | None:
    """One table-noise variant per band (band 0 the source itself), or None without `band_variants`."""
    if not isinstance(band_variants, (bool, np.bool_)):
        raise InputError(f"band_variants must be True or False; got {describe(band_variants)}")
    if not band_variants:
        return None
    if not hasattr(source, "with_variant"):
        raise InputError(
            f"band_variants needs table noise (a TableNoise source, whose table has variants); got {describe(source)}"
        )
    from .variants import spread_variants  # (table noise only)

    chosen = spread_variants(source.variants_of(), octaves)
    return (source,) + tuple(source.with_variant(variant) for variant in chosen[1:])


def _band_weights(weights: ArrayLike | None, gain: float, octaves: int) -> np.ndarray:
    """The weight of each band: `weights` checked (one finite number per octave), else ``gain**b``."""
    if weights is None:
        gain = check_real(gain, name="gain")
        with np.errstate(over="ignore"):  # an overflowing weight is refused later, by the range check
            return gain ** np.arange(octaves)
    try:
        checked = np.asarray(weights, dtype=float) if np.ndim(weights) == 1 else None
    except (TypeError, ValueError):  # text, complex numbers, objects
        checked = None
    if checked is None or checked.size != octaves or not np.all(np.isfinite(checked)):
        raise InputError(f"weights must be {octaves} finite numbers (one per octave); got {describe(checked)}")
    return checked


class FractalNoise(Noise):
    """fBm or turbulence of a noise `source`, itself a noise object (callable, ``.grid``, ``.gradient``).

    Parameters
    ----------
    source : noise object
        Any noise with the common interface (:class:`stabnoise.TableNoise`, ``PerlinNoise``, ...).
    mode : {"fbm", "turbulence"}
    octaves : int
        Number of bands, 1 to :data:`MAX_OCTAVES` (default :data:`DEFAULT_OCTAVES`).
    lacunarity : float
        Frequency ratio of successive bands (> 0, default 2).
    gain : float
        Amplitude ratio: ``w_b = gain**b`` (default 0.5). Ignored when `weights` is given.
    weights : sequence of float, optional
        Explicit band weights ``w_b``, one per octave (as in wavelet noise).
    offset_octaves : bool
        Shift band ``b`` by :func:`octave_offsets` (default True), so lattice points of different bands
        do not coincide (at lattice points table noise has lower variance, gradient noise is zero).
    rotate : bool
        Rotate band ``b`` by :func:`octave_rotations` (default False). Rotation removes periodicity
        (:attr:`period` becomes None) and makes :meth:`grid` evaluate point by point.
    normalize : bool
        Scale by ``1 / sqrt(σ² Σ w_b²)`` (unit variance for uncorrelated bands).
    variance : float, optional
        Single-band variance ``σ²`` for `normalize`; default ``source.variance`` (table noise has it).
    band_variants : bool
        Band ``b > 0`` reads its own variant of the source's table (:meth:`TableNoise.with_variant`,
        chosen by :func:`stabnoise.noise.variants.spread_variants`; the offsets still apply), for table
        noise sources only. Default False: measured, the bands of offsets alone are as uncorrelated as
        those of per-band variants (``benchmarks/results/seeds.md``), and the shader exports evaluate
        offsets. Each band keeps a copy of the table.

    Notes
    -----
    :attr:`range`: for fBm, ``s Σ_b [min(w_b lo, w_b hi), max(w_b lo, w_b hi)]`` for a source range
    ``(lo, hi)``; for turbulence, ``s Σ_b |w_b| [m, M]`` with ``M = max(|lo|, |hi|)`` and ``m = 0`` if
    ``lo <= 0 <= hi`` else ``min(|lo|, |hi|)`` (lower ends with negative weights taken accordingly).
    :attr:`period` is the source's period when the lacunarity is an integer and there is no rotation
    (each band then repeats on the source period), else None.
    """

    def __init__(
        self,
        source: Noise,
        *,
        mode: str = "fbm",
        octaves: int = DEFAULT_OCTAVES,
        lacunarity: float = DEFAULT_LACUNARITY,
        gain: float = DEFAULT_GAIN,
        weights: ArrayLike | None = None,
        offset_octaves: bool = True,
        rotate: bool = False,
        normalize: bool = False,
        variance: float | None = None,
        band_variants: bool = False,
    ) -> None:
        self._source = _check_source(source)
        self._mode = check_choice(mode, MODES, name="mode")
        self._octaves = check_count(octaves, name="octaves", minimum=1, maximum=MAX_OCTAVES)
        self._lacunarity = check_real(lacunarity, name="lacunarity", low=0.0)
        if (self._octaves - 1) * math.log(self._lacunarity) > math.log(MAX_COORDINATE):
            top = MAX_COORDINATE ** (1 / (self._octaves - 1))
            raise InputError(
                f"lacunarity {self._lacunarity!r} scales band {self._octaves - 1}'s coordinates by lacunarity**"
                f"{self._octaves - 1}, beyond {MAX_COORDINATE:.3g} (where a float64 cannot resolve a lattice cell); "
                f"with {self._octaves} octaves it must be at most {top:.6g}"
            )
        weights = _band_weights(weights, gain, self._octaves)
        self._dim = source.dim
        self._band_sources = _band_variant_sources(source, self._octaves, band_variants)
        self._weights = _frozen(weights)
        self._frequencies = _frozen(self._lacunarity ** np.arange(self._octaves))
        offsets = octave_offsets(self._octaves, self._dim) if offset_octaves else np.zeros((self._octaves, self._dim))
        self._offsets = _frozen(offsets)
        self._rotations = _frozen(octave_rotations(self._octaves, self._dim)) if rotate else None
        self._amplitude, self._variance = 1.0, None
        if normalize:
            if variance is None:
                variance = getattr(source, "variance", None)
                if variance is None:
                    raise InputError(
                        "normalize needs the single-band variance: "
                        f"pass variance= (the source {describe(source)} has none)"
                    )
            variance = check_real(variance, name="variance", low=0.0)
            self._variance = variance
            energy = variance * sum(float(w) * float(w) for w in weights)  # Python floats: inf, never a warning
            if energy == 0.0:
                raise InputError(
                    f"variance {variance!r} times the weights' squares rounds to 0; normalize divides by it"
                )
            self._amplitude = 1.0 / math.sqrt(energy)
        integer_lacunarity = float(self._lacunarity).is_integer()
        self._period = source.period if (integer_lacunarity and not rotate) else None
        with np.errstate(over="ignore", invalid="ignore"):
            self._range = self._bounds(source.range)
        if not all(math.isfinite(end) for end in self._range):
            raise InputError(
                f"the output range {self._range} is not finite for {self._parameters()} over {self._octaves} "
                f"octaves; use smaller gain or weights"
            )
        # the gradient sums w_b L^b ∇N_b: its scale (Python floats, inf rather than a warning) must leave
        # room for the source's own gradient, a few times its range per lattice unit
        reach = max(abs(end) for end in source.range)
        scale = self._amplitude * sum(abs(float(w)) * float(f) * reach for w, f in zip(weights, self._frequencies))
        if not scale <= MAX_GRADIENT_SCALE:
            raise InputError(
                f"the gradient's scale sum |w_b| lacunarity**b max|n| = {scale:.3g} is beyond {MAX_GRADIENT_SCALE:g} "
                f"for {self._parameters()} over {self._octaves} octaves; use smaller gain or weights"
            )

    def _parameters(self) -> str:
        """The settings the output range follows from, for a refusal."""
        scale = "" if self._variance is None else f" and amplitude {self._amplitude:g} (variance {self._variance:g})"
        return f"the weights {describe(self._weights.tolist())}{scale}"

    source = property(lambda self: self._source, doc="The single-band noise.")
    mode = property(lambda self: self._mode, doc="'fbm' or 'turbulence'.")
    octaves = property(lambda self: self._octaves, doc="Number of bands B.")
    lacunarity = property(lambda self: self._lacunarity, doc="Frequency ratio L of successive bands.")
    weights = property(lambda self: self._weights, doc="Band weights w_b (read-only array).")
    frequencies = property(lambda self: self._frequencies, doc="Band frequencies L**b (read-only array).")
    offsets = property(lambda self: self._offsets, doc="Per-band offsets o_b, shape (octaves, dim).")
    rotations = property(lambda self: self._rotations, doc="Per-band rotations R_b, or None.")
    amplitude = property(lambda self: self._amplitude, doc="The factor s of the sum: 1, or the normalization.")

    def _bounds(self, source_range: tuple[float, float]) -> tuple[float, float]:
        lo, hi = source_range
        if self.mode == "turbulence":
            top = max(abs(lo), abs(hi))
            lo, hi = (0.0 if lo <= 0.0 <= hi else min(abs(lo), abs(hi))), top
        low = sum(min(w * lo, w * hi) for w in self.weights)
        high = sum(max(w * lo, w * hi) for w in self.weights)
        return (self._amplitude * low, self._amplitude * high)

    @property
    def grid_dtype(self) -> np.dtype:  # type: ignore[override]  # the source's
        """Default grid dtype: the source's."""
        return self.source.grid_dtype

    def __repr__(self) -> str:
        return (
            f"FractalNoise({self.source!r}, mode={self.mode!r}, octaves={self.octaves}, "
            f"lacunarity={self.lacunarity}{', band_variants=True' if self.band_variants else ''})"
        )

    band_variants = property(
        lambda self: self._band_sources is not None,
        doc="Whether band b > 0 reads its own variant of the table (:attr:`band_sources`).",
    )

    @property
    def band_sources(self) -> tuple:
        """The single-band noise of every band (each the source unless :attr:`band_variants`)."""
        return self._band_sources or (self._source,) * self._octaves

    def _band_source(self, b: int) -> Noise:
        """The single-band noise of band `b`: the source, or its band's variant of the table."""
        return self._source if self._band_sources is None else self._band_sources[b]

    def _band_points(self, flat: np.ndarray, b: int) -> np.ndarray:
        x = flat if self.rotations is None else flat @ self.rotations[b].T
        return x * self.frequencies[b] + self.offsets[b]

    def _evaluate(self, flat: np.ndarray) -> np.ndarray:
        flat = flat.astype(np.float64)
        total = np.zeros(flat.shape[0])
        for b in range(self.octaves):
            band = self._band_source(b)(self._band_points(flat, b)).astype(np.float64)
            total += self.weights[b] * (np.abs(band) if self.mode == "turbulence" else band)
        return self._amplitude * total

    def _gradient(self, flat: np.ndarray) -> np.ndarray:
        flat = flat.astype(np.float64)
        total = np.zeros_like(flat)
        for b in range(self.octaves):
            x = self._band_points(flat, b)
            source = self._band_source(b)
            g = source.gradient(x).astype(np.float64) * self.frequencies[b]
            if self.rotations is not None:
                g = g @ self.rotations[b]  # chain rule: d/dx N(R x) = R^T ∇N
            if self.mode == "turbulence":
                g *= np.sign(source(x).astype(np.float64))[:, None]
            total += self.weights[b] * g
        return self._amplitude * total

    def _grid(self, axes: Sequence[np.ndarray], dtype: np.dtype) -> np.ndarray:
        if self.rotations is not None:
            return super()._grid(axes, dtype)
        total: Any = None
        for b in range(self.octaves):
            # Each band's coordinate vectors from the grid's, sample by sample as at points (x*L^b + o_b):
            # a block of the grid then gets exactly the band coordinates of the same samples of the whole.
            band_axes = [a * self.frequencies[b] + o for a, o in zip(axes, self.offsets[b])]
            check_reach(band_axes, f"band {b} at frequency {self.frequencies[b]:g}")
            band = self._band_source(b)._grid(band_axes, dtype)
            if self.mode == "turbulence":
                np.abs(band, out=band)
            band *= dtype.type(self.weights[b] * self._amplitude)
            if total is None:
                total = band
            else:
                total += band
        return np.clip(total, *self.range, out=total)


def fbm(source: Noise, points: ArrayLike, **options: Any) -> np.ndarray:
    """Fractal Brownian motion of `source` at `points` (..., d); options as :class:`FractalNoise`.

    Output range: ``FractalNoise(source, **options).range``; for weights ``gain**b > 0`` and a source in
    ``[lo, hi]`` that is ``[lo, hi] · Σ_b gain^b`` (times the amplitude).
    """
    return FractalNoise(source, mode="fbm", **options)(points)


def turbulence(source: Noise, points: ArrayLike, **options: Any) -> np.ndarray:
    """Turbulence ``Σ_b w_b |N_b|`` of `source` at `points` (..., d); options as :class:`FractalNoise`.

    Output range: ``FractalNoise(source, mode="turbulence", **options).range``, within
    ``[0, max(|lo|, |hi|) Σ_b |w_b|]``.
    """
    return FractalNoise(source, mode="turbulence", **options)(points)
