"""One noise for one seed: its tiles' properties and what needs the function itself (lattice, reproducibility)."""

from __future__ import annotations

import dataclasses
import time
import warnings

import numpy as np

from .. import spectrum as _spectrum
from .._validation import InputError, check_count
from ..noise.base import Noise
from ._fields import analyze_fields
from ._periodicity import _periodicity
from ._results import AnalysisSetup, LatticeArtefacts, NoiseAnalysis, Reproducibility
from ._sampling import _exact_tile, _grid_slice, _noise_dim, _offset, _whole_period, root_seed, sample_tiles
from ._settings import (
    DEFAULT_PERIODICITY_SIZE,
    DEFAULT_SPACING,
    DEFAULT_TILE_SIZE,
    DEFAULT_TILES,
    EXACT_PERIOD_SAMPLES,
    EXACT_PERIODICITY_CELLS,
    LATTICE_POINTS,
    MIN_PERIODICITY_SIZE,
)
from ._types import NoiseFactory, Pair, Seed


def _lattice(noise: Noise, rng: np.random.Generator, spectrum: _spectrum.PowerSpectrum) -> LatticeArtefacts:
    dim = noise.dim
    origin = np.floor(_offset(noise, rng))
    integer = origin + rng.integers(0, 256, (LATTICE_POINTS, dim))
    anywhere = origin + rng.uniform(0, 256, (LATTICE_POINTS, dim))
    at_lattice = np.asarray(noise(integer.astype(np.float64)), dtype=np.float64)
    at_random = np.asarray(noise(anywhere), dtype=np.float64)
    spread = float(at_random.std())
    return LatticeArtefacts(
        lattice_std_ratio=float(at_lattice.std()) / spread if spread > 0 else float("nan"),
        lattice_mean_abs=float(np.mean(np.abs(at_lattice))),
        axis_energy_ratio=_spectrum.axis_energy_ratio(spectrum),
    )


def analyze_noise(
    make_noise: NoiseFactory,
    *,
    name: str = "noise",
    tiles: int = DEFAULT_TILES,
    size: int = DEFAULT_TILE_SIZE,
    spacing: float = DEFAULT_SPACING,
    rng: Seed = 0,
    band: Pair = (0.25, 0.5),
    periodicity_size: int = DEFAULT_PERIODICITY_SIZE,
    seeded: bool = True,
) -> NoiseAnalysis:
    """Measure every property of section 1 of the paper on a noise, for one seed.

    Parameters
    ----------
    make_noise : callable ``seed -> Noise``
        Builds the noise for a seed; see :func:`sample_tiles`.
    name : str
        Label (the noise kind).
    tiles, size, spacing : int, int, float
        Tiles averaged for the spectrum, their side in samples, and units between samples. A periodic
        noise whose whole (square) period is at most :data:`EXACT_PERIOD_SAMPLES` samples at `spacing`
        is instead sampled exactly once over that period from a random origin, without a window
        (``setup.sampling == "period"``); `tiles` and `size` then do not apply.
    rng : {int, None, numpy.random.Generator}
        Seed of every sample (default 0): same seed, same numbers.
    band : (float, float)
        The octave in cycles per unit; the default is that of one lattice cell per unit.
    periodicity_size : int
        Side of the field sampled once per cell to look for periods of a noise not searched over its
        whole period (finds periods up to half of it).
    seeded : bool
        Whether the noise depends on the seed; if not, the "other seed differs" check is not applicable.

    Returns
    -------
    NoiseAnalysis
        The properties of :func:`analyze_fields` plus ``periodicity`` (:class:`Periodicity`: the largest
        autocorrelation beyond the correlation length over its level), ``lattice`` (standard deviation at
        lattice points over that anywhere — 0 for noise that is constant on the lattice, as Perlin
        noise is — and the axis energy ratio), ``reproducibility`` (the same seed gives identical bytes;
        another seed gives different ones) and ``setup``.
    """
    start = time.perf_counter()
    periodicity_size = check_count(periodicity_size, name="periodicity_size", minimum=MIN_PERIODICITY_SIZE)
    if periodicity_size % 2:
        raise InputError(f"periodicity_size must be even; got {periodicity_size}")
    seed = root_seed(rng)
    noise = make_noise(seed)
    dim = _noise_dim(noise)
    fields = _exact_tile(noise, spacing, np.random.default_rng(np.random.SeedSequence([seed, 2])))
    exact = fields is not None
    if fields is None:
        if tiles < _spectrum.MIN_TILES_WARNING:
            warnings.warn(
                f"tiles={tiles} gives a noisy spectrum; use at least {_spectrum.MIN_TILES_WARNING}", stacklevel=2
            )
        fields = sample_tiles(make_noise, tiles=tiles, size=size, spacing=spacing, rng=seed)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # one exact period, or a tile count already warned about
        result = analyze_fields(
            fields, spacing=spacing, band=band, bounds=noise.range, name=name, window="none" if exact else "hann"
        )
    generator = np.random.default_rng(np.random.SeedSequence([seed, 1]))
    return dataclasses.replace(
        result,
        periodicity=_periodicity(noise, periodicity_size, generator),
        lattice=_lattice(noise, generator, result.spectrum),
        reproducibility=_reproducibility(make_noise, seed, spacing, seeded),
        setup=AnalysisSetup(
            dim=dim,
            tiles=fields.shape[0],
            size=fields.shape[1],
            spacing=float(spacing),
            seed=seed,
            seconds=time.perf_counter() - start,
            sampling="period" if exact else "tiles",
        ),
    )


#: Side of the small grid compared between builds of a noise for reproducibility.
REPRODUCIBILITY_SAMPLES = 64
#: Samples every run of :func:`analyze_noise` evaluates beside its tiles and its periodicity field: the
#: lattice check's points and the three reproducibility grids.
FIXED_SAMPLES = 2 * LATTICE_POINTS + 3 * REPRODUCIBILITY_SAMPLES**2


def analysis_samples(
    noise: Noise,
    *,
    tiles: int = DEFAULT_TILES,
    size: int = DEFAULT_TILE_SIZE,
    spacing: float = DEFAULT_SPACING,
    periodicity_size: int = DEFAULT_PERIODICITY_SIZE,
) -> int:
    """Noise samples one run of :func:`analyze_noise` evaluates on `noise` with these settings: its work.

    One whole period when it is sampled exactly (else `tiles` tiles of `size`² samples), the periodicity
    field (one whole period of cells and the same field one period on, else `periodicity_size`² cells) and
    :data:`FIXED_SAMPLES`. The time of a run grows with this count (the FFTs and the statistics of the
    samples as well as the noise itself), never below it for tiny tiles.
    """
    side = _whole_period(noise, EXACT_PERIOD_SAMPLES, spacing)
    spectrum = side * side if side is not None else tiles * size * size
    cells = _whole_period(noise, EXACT_PERIODICITY_CELLS)
    periodicity = 2 * cells * cells if cells is not None else periodicity_size * periodicity_size
    return spectrum + periodicity + FIXED_SAMPLES


def _reproducibility(make_noise: NoiseFactory, seed: int, spacing: float, seeded: bool) -> Reproducibility:
    """Two builds for `seed` give identical bytes; a build for another seed gives other values."""
    origin = _offset(make_noise(seed), np.random.default_rng(np.random.SeedSequence([seed, 3])))

    def grid(for_seed: int) -> bytes:
        return _grid_slice(make_noise(for_seed), REPRODUCIBILITY_SAMPLES, spacing, origin).tobytes()

    first = grid(seed)
    return Reproducibility(
        same_seed_identical=grid(seed) == first, other_seed_differs=grid(seed ^ 1) != first if seeded else None
    )  # within 64 bits
