"""Anisotropy and band limitation of a noise from its spectrum over all its dimensions."""

from __future__ import annotations

import dataclasses
import warnings
from collections.abc import Iterable
from typing import Any

import numpy as np

from .. import spectrum as _spectrum
from .._validation import check_count
from ..noise.base import Noise
from ._sampling import _noise_dim, _offset
from ._seeds import Estimate, seed_sequence
from ._settings import (
    DEFAULT_SEEDS,
    DEFAULT_SPACING,
    DEFAULT_TILE_SIZE,
    DEFAULT_TILES,
    DEFAULT_VOLUME_SIZE,
    EXACT_VOLUME_SAMPLES,
)
from ._types import NoiseFactory, Seed


def _whole_volume(noise: Noise, limit: int, step: float) -> int | None:
    """Samples per side of one whole period at `step` units, if it is a cube of at most `limit` samples."""
    period = noise.period
    if period is None or len({float(p) for p in period}) != 1:
        return None
    samples = float(period[0]) / step
    side = int(round(samples))
    if side < _spectrum.MIN_TILE_SIZE or abs(samples - side) > 1e-9 * samples or side**noise.dim > limit:
        return None
    return side


def _grid_volume(noise: Noise, size: int, spacing: float, offset: Iterable[float]) -> np.ndarray:
    """A cube (square in 2D) of ``size`` samples per side over every axis of the noise."""
    values = noise.grid((size,) * noise.dim, spacing=(spacing,) * noise.dim, offset=tuple(float(o) for o in offset))
    return np.asarray(values, dtype=np.float64)


def _volume_spectrum(
    make_noise: NoiseFactory, seed: int, *, tiles: int, size: int | None, spacing: float
) -> _spectrum.PowerSpectrum:
    """The full-dimensional spectrum of the noise of one seed: over one whole period, else averaged tiles.

    Origins and tile seeds are drawn as :func:`analyze_noise` and :func:`sample_tiles` draw them, so a 2D
    noise gets the very samples (and spectrum) of :func:`analyze_noise`.
    """
    noise = make_noise(seed)
    dim = _noise_dim(noise)
    side = _whole_volume(noise, EXACT_VOLUME_SAMPLES, spacing)
    if side is not None:
        origin = _offset(noise, np.random.default_rng(np.random.SeedSequence([seed, 2])))
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # one whole period: exact, not a noisy average of one tile
            return _spectrum.power_spectrum(
                _grid_volume(noise, side, spacing, origin)[None], spacing=spacing, window="none"
            )
    if size is None:
        size = DEFAULT_VOLUME_SIZE if dim == 3 else DEFAULT_TILE_SIZE
    fields = []
    for child in np.random.SeedSequence(seed).spawn(tiles):
        tile_noise = make_noise(int(child.generate_state(1)[0]))
        _noise_dim(tile_noise)
        fields.append(_grid_volume(tile_noise, size, spacing, _offset(tile_noise, np.random.default_rng(child))))
    return _spectrum.power_spectrum(np.stack(fields), spacing=spacing, window="hann")


@dataclasses.dataclass(frozen=True)
class VolumeAnalysis:
    """What :func:`analyze_volume` measured on the spectrum of a noise over all its dimensions.

    Attributes
    ----------
    anisotropy : Estimate
        :func:`stabnoise.spectrum.anisotropy` of each seed's spectrum.
    band_outside : Estimate
        Share of the energy outside the best octave ``[f, 2f]`` of the whole spectrum
        (:func:`stabnoise.spectrum.best_octave`): the band limitation of the noise itself, where a 2D
        slice of a 3D noise is not band-limited even when the noise is (the Fourier slice theorem).
    best_low : Estimate
        That octave's ``f`` in cycles per unit.
    """

    anisotropy: Estimate
    band_outside: Estimate
    best_low: Estimate


def analyze_volume(
    make_noise: NoiseFactory,
    *,
    seeds: int = DEFAULT_SEEDS,
    spacing: float = DEFAULT_SPACING,
    rng: Seed = 0,
    tiles: int = DEFAULT_TILES,
    size: int | None = None,
    wedges: int | None = None,
) -> VolumeAnalysis:
    """Anisotropy and band limitation of a noise from its spectrum over all its dimensions, over seeds.

    :func:`analyze_noise` measures a 3D noise on 2D slices, whose spectrum is the 3D spectrum integrated
    along the third axis: the separable lattice's preference for the axes is largely averaged away
    there, and every kind scores alike. This measures :func:`stabnoise.spectrum.anisotropy` on the 3D
    spectrum itself (cells of equal solid angle over the half sphere).

    Parameters
    ----------
    make_noise : callable ``seed -> Noise``
        Builds the 2D or 3D noise for a seed, as for :func:`analyze_noise`.
    seeds : int
        Independent seeds spawned from `rng` (as :func:`analyze_seeds` spawns them).
    spacing : float
        Units between samples.
    rng : {int, None, numpy.random.Generator}
        Seeds the seeds (default 0): same seed, same numbers.
    tiles, size : int
        A noise whose period is a cube of at most :data:`EXACT_VOLUME_SAMPLES` samples at `spacing` is
        sampled once over that whole period from a random origin, without a window (its spectrum is
        exact); any other is measured on `tiles` Hann-windowed cubes of `size` samples per side
        (default :data:`DEFAULT_VOLUME_SIZE` in 3D, :data:`DEFAULT_TILE_SIZE` in 2D), each for its own
        seed and origin.
    wedges : int, optional
        Direction cells, as for :func:`stabnoise.spectrum.wedge_power`.

    Returns
    -------
    VolumeAnalysis
        Each property of every seed, their mean and standard deviation; compare two with
        :func:`separated`. For a 2D noise the anisotropy values are those of
        ``analyze_seeds(...).estimate(lambda run: run.anisotropy.value)`` whenever both sample the same
        way (one period of at most :data:`EXACT_PERIOD_SAMPLES` samples, or the same tiles).
    """
    tiles = check_count(tiles, name="tiles")
    if size is not None:
        size = check_count(size, name="size", minimum=_spectrum.MIN_TILE_SIZE)
    spacing = _spectrum.check_spacing(spacing)
    anisotropy, outside, lows = [], [], []
    for seed in seed_sequence(rng, seeds):
        spectrum = _volume_spectrum(make_noise, seed, tiles=tiles, size=size, spacing=spacing)
        anisotropy.append(_spectrum.anisotropy(spectrum, wedges=wedges))
        low, inside = _spectrum.best_octave(spectrum)
        outside.append(1.0 - inside)
        lows.append(low)
    return VolumeAnalysis(
        anisotropy=Estimate.of(anisotropy), band_outside=Estimate.of(outside), best_low=Estimate.of(lows)
    )


def volume_anisotropy(make_noise: NoiseFactory, **options: Any) -> Estimate:
    """The anisotropy of :func:`analyze_volume` (options as there): the 3D isotropy of a 3D noise."""
    return analyze_volume(make_noise, **options).anisotropy
