"""Measure the properties the paper asks of noise — for tables and for the noise built on them.

Yoon & Lee (section 1) want noise that is reproducible, bounded, band-limited, non-periodic, stationary
and isotropic; their Fig. 4 shows a table's autocorrelation and spectrum before and after stabilization.

- :func:`analyze_table` — one table: its autocorrelation at every offset with the offsets above the
  white-noise 3σ level marked (Fig. 4 a-b), its energy per frequency and the share below half Nyquist
  that the band-limitation term removes (Fig. 4 c-d), its histogram against the uniform target, and the
  three measures.
- :func:`analyze_fields` — tiles of samples (plain arrays): averaged power spectrum, band limitation,
  anisotropy, axis energy, amplitude distribution and stationarity.
- :func:`analyze_noise` — a noise: samples tiles (through ``.grid``) and adds what needs the function
  itself: periodicity over a large field, values at lattice points, reproducibility.

References
----------
.. [1] J.-C. Yoon and I.-K. Lee, "Stabilized Noise", Eurographics 2007 (short papers), Fig. 4.
.. [2] A. Lagae et al., "A Survey of Procedural Noise Functions", Computer Graphics Forum 29(8), 2010.
.. [3] M. S. Bartlett, "On the theoretical specification and sampling properties of autocorrelated
   time-series", J. Royal Statistical Society B 8, 1946 (variance of sample autocorrelations).
"""

from __future__ import annotations

import dataclasses
import time
import warnings

import numpy as np

from . import spectrum as _spectrum
from ._validation import InputError, as_generator, as_table, check_count, describe
from .measures import Measures, autocorrelation, measure
from .noise.base import Noise

__all__ = [
    "Amplitude",
    "AnalysisSetup",
    "Anisotropy",
    "BandLimitation",
    "DEFAULT_SIGMAS",
    "DEFAULT_SPACING",
    "DEFAULT_TILES",
    "DEFAULT_TILE_SIZE",
    "LatticeArtefacts",
    "NoiseAnalysis",
    "Periodicity",
    "RadialSpectrum",
    "Reproducibility",
    "Stationarity",
    "TableAnalysis",
    "analyze_fields",
    "analyze_noise",
    "analyze_table",
    "sample_tiles",
    "white_noise_level",
]

#: Autocorrelations beyond this many standard deviations of white noise are marked as periodic.
DEFAULT_SIGMAS = 3.0
#: Periodograms averaged for a noise spectrum (Lagae et al. averaged 100; more on request).
DEFAULT_TILES = 16
#: Samples per side of each tile.
DEFAULT_TILE_SIZE = 128
#: Units between samples: four samples per lattice cell put the lattice Nyquist frequency (1/2) at a
#: quarter of the sampling Nyquist frequency (2), so the first spectral images above the band show.
DEFAULT_SPACING = 0.25
#: Side of the field sampled at one point per cell to look for periods (lags up to half of it).
DEFAULT_PERIODICITY_SIZE = 512
#: Lags closer than this many cells (per axis) to the origin are the noise's own correlation, not a
#: period: a quadratic B-spline spans 3 cells, so its autocorrelation vanishes from lag 3 on.
CORRELATION_RADIUS = 3
#: Bins of the amplitude and table histograms.
HISTOGRAM_BINS = 64
#: Points sampled at the lattice and at random positions to compare their amplitudes.
LATTICE_POINTS = 4096
#: Offsets are drawn in [0, this) when a noise has no period.
APERIODIC_OFFSET_SPAN = 4096.0


def _centred_lags(values: np.ndarray, periodic: bool) -> np.ndarray:
    """FFT-order lags → centred; the aperiodic grid loses its all-zero offset ``-n`` row."""
    shifted = np.fft.fftshift(values)
    if periodic:
        return shifted
    return shifted[tuple(slice(1, None) for _ in range(values.ndim))]


def _lag_vectors(shape, periodic: bool) -> list[np.ndarray]:
    """Centred integer lag along each axis, matching :func:`_centred_lags`."""
    if periodic:
        return [np.fft.fftshift(np.fft.fftfreq(n, 1.0 / n)).astype(np.int64) for n in shape]
    return [np.arange(-(n - 1), n) for n in shape]


def white_noise_level(shape, *, periodic: bool = False, sigmas: float = DEFAULT_SIGMAS) -> np.ndarray:
    """`sigmas` standard deviations of the autocorrelation of white noise at every centred offset.

    Notes
    -----
    For independent values of variance σ², ``R_k = sum_i y_i y_{i+k}`` sums ``M_k`` products with
    variance σ⁴ each, and ``R_0 ≈ N σ²``, so ``std(autoc(k)) ≈ sqrt(M_k) / N``. Aperiodic (zero-padded):
    ``M_k = prod_i (n_i - |k_i|)`` overlapping pairs. Periodic: ``M_k = N``, and the offsets equal to
    their own negative (every component 0 or n_i/2) count each pair twice, doubling the variance.
    The offset 0 gets level 0 (it is not a lag).
    """
    if not (np.isfinite(sigmas) and sigmas > 0):
        raise InputError(f"sigmas must be a positive number; got {describe(sigmas)}")
    shape = tuple(int(n) for n in shape)
    size = float(np.prod(shape))
    lags = np.meshgrid(*_lag_vectors(shape, periodic), indexing="ij")
    if periodic:
        pairs = np.full(lags[0].shape, size)
        self_paired = np.ones(lags[0].shape, dtype=bool)
        for lag, n in zip(lags, shape):
            self_paired &= (lag == 0) | (2 * np.abs(lag) == n)
        pairs[self_paired] *= 2.0
    else:
        pairs = np.ones(lags[0].shape)
        for lag, n in zip(lags, shape):
            pairs = pairs * (n - np.abs(lag))
    level = sigmas * np.sqrt(pairs) / size
    level[_origin(lags)] = 0.0
    return level


def _origin(lags) -> np.ndarray:
    origin = np.ones(lags[0].shape, dtype=bool)
    for lag in lags:
        origin &= lag == 0
    return origin


@dataclasses.dataclass(frozen=True)
class TableAnalysis:
    """What :func:`analyze_table` measured on one table. Arrays are centred (offset/frequency 0 in the middle).

    Attributes
    ----------
    autocorrelation : ndarray
        ``autoc(k)`` (eq. 4) at every offset; aperiodic: offsets ``-(n-1) .. n-1`` per axis.
    lags : tuple of ndarray
        The integer offset along each axis.
    level : ndarray
        The white-noise `sigmas` level at every offset (:func:`white_noise_level`).
    marked : ndarray of bool
        Offsets with ``|autoc(k)| > level`` — the paper's "unstable periodic points".
    energy : ndarray
        ``|F[x - mean](f)|² / N`` at every frequency (its mean is the table's variance).
    frequencies : tuple of ndarray
        Frequency along each axis in cycles per table cell.
    low_frequency_fraction : float
        Share of the energy with every ``|f_i| < 1/4`` (below half Nyquist): the band that the
        down-up operator of BL keeps, ≈ 2^-d for a white table, ≈ 0 for a band-limited one.
    histogram, edges : ndarray
        Counts of the values in `HISTOGRAM_BINS` equal bins spanning the bounds, and the bin edges.
    measures : Measures
        CS, AC, BL, D² and its p-value (AC periodic or not as `periodic`).
    periodic, sigmas : bool, float
        The settings used.
    """

    autocorrelation: np.ndarray
    lags: tuple
    level: np.ndarray
    marked: np.ndarray
    energy: np.ndarray
    frequencies: tuple
    low_frequency_fraction: float
    histogram: np.ndarray
    edges: np.ndarray
    measures: Measures
    periodic: bool
    sigmas: float

    @property
    def marked_count(self) -> int:
        """Number of marked offsets (k and -k counted separately, as the map shows them)."""
        return int(np.count_nonzero(self.marked))

    @property
    def expected_white_marks(self) -> float:
        """Marks expected for white noise by chance: the Gaussian tail beyond `sigmas` at every lag."""
        import scipy.special  # a tenth of a second to import: only this tail needs it

        lags = int(np.count_nonzero(self.level > 0))
        return float(lags * scipy.special.erfc(self.sigmas / np.sqrt(2.0)))  # two-sided normal tail

    @property
    def peak(self) -> float:
        """Largest ``|autoc(k)|`` over the offsets ``k != 0``."""
        values = np.abs(self.autocorrelation[self.level > 0])
        return float(values.max()) if values.size else 0.0

    def as_dict(self) -> dict:
        """Every scalar, the histogram, and the marked offsets as a list of lag vectors."""
        grids = np.meshgrid(*self.lags, indexing="ij")
        where = np.nonzero(self.marked)
        offsets = np.stack([g[where] for g in grids], axis=-1) if where[0].size else np.zeros((0, len(grids)))
        lo, hi = self.measures.bounds
        expected = float(self.energy.size) / HISTOGRAM_BINS
        return {
            "shape": list(self.energy.shape),
            "periodic": self.periodic,
            "sigmas": self.sigmas,
            "measures": {**self.measures.as_dict(), "buckets": self.measures.buckets, "bounds": [lo, hi]},
            "marked_offsets": self.marked_count,
            "expected_white_marks": self.expected_white_marks,
            "peak_autocorrelation": self.peak,
            "marked": offsets.astype(int).tolist(),
            "low_frequency_fraction": self.low_frequency_fraction,
            "histogram": {"counts": self.histogram.astype(int).tolist(), "edges": self.edges.tolist(),
                          "expected_per_bin": expected},
        }


def analyze_table(table, *, periodic=None, bounds=None, sigmas: float = DEFAULT_SIGMAS) -> TableAnalysis:
    """Autocorrelation, spectrum, histogram and measures of a table (the paper's Fig. 4).

    Parameters
    ----------
    table : (n,) or (n, m) or (n, m, l) array_like, or an object with ``.table`` and ``.bounds``
        A non-constant table of even sizes.
    periodic : bool, optional
        Circular offsets (for tables used as wrapping tiles) instead of the paper's zero-padded ones.
        Default: the kind the table declares (a stabilization result, a loaded file), else False.
    bounds : (float, float), optional
        Value bounds for the histogram and CS; default: the table's declared bounds, else (-1, 1).
    sigmas : float
        Mark offsets whose autocorrelation exceeds this many white-noise standard deviations.

    Returns
    -------
    TableAnalysis

    Notes
    -----
    For a white table about ``2 Φ(-sigmas)`` of all offsets are marked by chance (0.27% at 3σ);
    :attr:`TableAnalysis.expected_white_marks` gives that count, so a figure can say how many marks
    a table has beyond chance.
    """
    result = measure(table, bounds=bounds, periodic=periodic)
    periodic = result.periodic  # as given, else as the table declares
    x = as_table(getattr(table, "table", table))
    r = _centred_lags(autocorrelation(x, periodic=periodic), periodic)
    level = white_noise_level(x.shape, periodic=periodic, sigmas=sigmas)
    marked = (np.abs(r) > level) & (level > 0)
    centred = x.astype(np.float64) - x.mean(dtype=np.float64)
    energy = np.fft.fftshift(np.abs(np.fft.fftn(centred)) ** 2) / x.size
    frequencies = tuple(np.fft.fftshift(np.fft.fftfreq(n)) for n in x.shape)
    grids = np.meshgrid(*frequencies, indexing="ij")
    low = np.ones(x.shape, dtype=bool)
    for grid in grids:
        low &= np.abs(grid) < 0.25
    total = float(energy.sum())
    histogram, edges = np.histogram(x, bins=HISTOGRAM_BINS, range=result.bounds)
    return TableAnalysis(
        autocorrelation=r, lags=tuple(_lag_vectors(x.shape, periodic)), level=level, marked=marked,
        energy=energy, frequencies=frequencies, low_frequency_fraction=float(energy[low].sum()) / total,
        histogram=histogram, edges=edges, measures=result, periodic=bool(periodic), sigmas=float(sigmas),
    )


# ---------------------------------------------------------------------------------------------- noise


@dataclasses.dataclass(frozen=True)
class RadialSpectrum:
    """The radially averaged power of the averaged periodogram (frequencies in cycles per unit)."""

    frequency: list
    power: list
    tiles: int
    window: str


@dataclasses.dataclass(frozen=True)
class BandLimitation:
    """Shares of the energy below, inside and above the octave ``[low, high]`` (cycles per unit)."""

    low: float
    high: float
    below: float
    inside: float
    above: float
    outside: float


@dataclasses.dataclass(frozen=True)
class Anisotropy:
    """Power per angular wedge over what an isotropic spectrum would put there, and their spread."""

    value: float  # coefficient of variation of the wedges (:func:`stabnoise.spectrum.anisotropy`)
    wedges: list


@dataclasses.dataclass(frozen=True)
class Amplitude:
    """The distribution of the values: moments, distance to a Gaussian, histogram, use of the range."""

    min: float
    max: float
    mean: float
    variance: float
    skewness: float
    excess_kurtosis: float
    gaussian_ks_distance: float
    histogram: dict  # ``counts`` and ``edges``
    range: list | None  # the declared range, if any
    outside_range_fraction: float | None
    range_used: float | None


@dataclasses.dataclass(frozen=True)
class Stationarity:
    """Local statistics over blocks of each tile."""

    block_samples: int
    local_variance_cv: float  # coefficient of variation of the block variances
    local_mean_spread: float  # spread of the block means over the overall standard deviation


@dataclasses.dataclass(frozen=True)
class Periodicity:
    """Autocorrelation peaks of a field sampled once per cell, away from the noise's own correlation."""

    field_samples: int
    peak: float
    peak_lag: list
    peak_over_level: float
    marked_fraction: float
    declared_period: list | None
    period_peak: float | None


@dataclasses.dataclass(frozen=True)
class LatticeArtefacts:
    """Values at lattice points against values anywhere, and energy on the frequency axes."""

    lattice_std_ratio: float
    lattice_mean_abs: float
    axis_energy_ratio: float


@dataclasses.dataclass(frozen=True)
class Reproducibility:
    """Same seed, same bytes; another seed, other bytes (None when the noise has no seed)."""

    same_seed_identical: bool
    other_seed_differs: bool | None


@dataclasses.dataclass(frozen=True)
class AnalysisSetup:
    """How a noise was sampled."""

    dim: int
    tiles: int
    size: int
    spacing: float
    seed: int
    seconds: float


@dataclasses.dataclass(frozen=True)
class NoiseAnalysis:
    """Every property :func:`analyze_fields` / :func:`analyze_noise` measured.

    Attributes
    ----------
    name : str
    spectrum : PowerSpectrum
        The averaged power spectrum (kept out of :meth:`as_dict`; its radial profile is `radial`).
    sample : ndarray
        The first tile, for pictures.
    radial, band, anisotropy, axis_energy_ratio, amplitude, stationarity
        What the tiles show (:func:`analyze_fields`).
    periodicity, lattice, reproducibility, setup
        What needs the noise function itself (:func:`analyze_noise`); None for plain fields.
    """

    name: str
    spectrum: _spectrum.PowerSpectrum
    sample: np.ndarray
    radial: RadialSpectrum
    band: BandLimitation
    anisotropy: Anisotropy
    axis_energy_ratio: float
    amplitude: Amplitude
    stationarity: Stationarity
    periodicity: Periodicity | None = None
    lattice: LatticeArtefacts | None = None
    reproducibility: Reproducibility | None = None
    setup: AnalysisSetup | None = None

    def as_dict(self) -> dict:
        """Every number as plain JSON-ready values (the radial profile under ``spectrum``)."""
        out = {"name": self.name, "spectrum": dataclasses.asdict(self.radial)}
        for field in dataclasses.fields(self)[4:]:
            value = getattr(self, field.name)
            if value is not None:
                out[field.name] = dataclasses.asdict(value) if dataclasses.is_dataclass(value) else value
        return out


def _noise_dim(noise) -> int:
    if not isinstance(noise, Noise):
        raise TypeError(f"noise analysis needs a stabnoise noise (a Noise); got {describe(noise)}")
    if noise.dim not in (2, 3):
        raise InputError(
            f"noise analysis needs a 2D or 3D noise (3D noise is analysed on 2D slices); got dim={noise.dim!r}"
        )
    return noise.dim


def root_seed(rng) -> int:
    """The integer every sample is derived from: a seed as given, else one drawn from `rng`."""
    if isinstance(rng, (int, np.integer)) and not isinstance(rng, bool) and rng >= 0:
        return int(rng)
    return int(as_generator(rng).integers(2**63))


def _offset(noise, rng: np.random.Generator) -> np.ndarray:
    """A random sampling origin: anywhere in the period, or far out in an aperiodic noise."""
    dim = noise.dim
    span = (
        np.asarray(noise.period, dtype=np.float64) if noise.period is not None else np.full(dim, APERIODIC_OFFSET_SPAN)
    )
    return rng.uniform(0.0, 1.0, dim) * np.broadcast_to(span, (dim,))


def _grid_slice(noise, size: int, spacing: float, offset) -> np.ndarray:
    """A size × size grid of samples in the plane of the first two axes (the others fixed at `offset`)."""
    dim = noise.dim
    shape = (size, size) + (1,) * (dim - 2)
    values = noise.grid(shape, spacing=(spacing,) * dim, offset=tuple(float(o) for o in offset))
    return np.asarray(values, dtype=np.float64).reshape(size, size)


def sample_tiles(make_noise, *, tiles: int = DEFAULT_TILES, size: int = DEFAULT_TILE_SIZE,
                 spacing: float = DEFAULT_SPACING, rng=0) -> np.ndarray:
    """Sample `tiles` independent square tiles of a noise.

    Parameters
    ----------
    make_noise : callable ``rng -> Noise``
        Builds the noise for a seed. Tile ``t`` uses its own seed (spawned from `rng`) and a random
        origin, so a seeded noise gives independent tiles; a noise that ignores the seed (one fixed
        table) gives tiles at independent random places of its period.
    tiles, size : int
        Number of tiles and samples per side.
    spacing : float
        Units between samples.
    rng : {int, None, numpy.random.Generator}
        Seeds the tile seeds and origins: the same seed gives the same samples (default 0).

    Returns
    -------
    (tiles, size, size) ndarray of float64
    """
    tiles = check_count(tiles, name="tiles")
    size = check_count(size, name="size", minimum=_spectrum.MIN_TILE_SIZE)
    children = np.random.SeedSequence(root_seed(rng)).spawn(tiles)
    out = np.empty((tiles, size, size))
    for index, child in enumerate(children):
        tile_seed = int(child.generate_state(1)[0])
        noise = make_noise(tile_seed)
        _noise_dim(noise)
        out[index] = _grid_slice(noise, size, spacing, _offset(noise, np.random.default_rng(child)))
    return out


def _amplitude(values: np.ndarray, bounds) -> Amplitude:
    values = values.ravel()
    mean, std = float(values.mean()), float(values.std())
    lo, hi = (float(values.min()), float(values.max())) if bounds is None else bounds
    counts, edges = np.histogram(values, bins=HISTOGRAM_BINS, range=(lo, hi) if hi > lo else None)
    subsample = values[:: max(1, values.size // 65536)]
    import scipy.stats  # most of a second to import: only these statistics need it

    gaussian = float(scipy.stats.kstest(subsample, "norm", args=(mean, std)).statistic) if std > 0 else 1.0
    outside = used = None
    if bounds is not None:
        outside = float(np.count_nonzero((values < bounds[0]) | (values > bounds[1]))) / values.size
        used = float((values.max() - values.min()) / (bounds[1] - bounds[0]))
    return Amplitude(
        min=float(values.min()), max=float(values.max()), mean=mean, variance=std * std,
        skewness=float(scipy.stats.skew(values)), excess_kurtosis=float(scipy.stats.kurtosis(values)),
        gaussian_ks_distance=gaussian,
        histogram={"counts": counts.astype(int).tolist(), "edges": edges.tolist()},
        range=None if bounds is None else [float(bounds[0]), float(bounds[1])],
        outside_range_fraction=outside, range_used=used,
    )


def _stationarity(fields: np.ndarray, blocks: int) -> Stationarity:
    tiles, size = fields.shape[0], fields.shape[1]
    side = size // blocks
    cut = fields[:, : side * blocks, : side * blocks].reshape(tiles, blocks, side, blocks, side)
    local_mean = cut.mean(axis=(2, 4))
    local_variance = cut.var(axis=(2, 4))
    std = float(fields.std())
    return Stationarity(
        block_samples=side,
        local_variance_cv=float(local_variance.std() / local_variance.mean()),
        local_mean_spread=float(local_mean.std() / std) if std > 0 else 0.0,
    )


def analyze_fields(fields, *, spacing: float = DEFAULT_SPACING, band=(0.25, 0.5), bounds=None,
                   name: str = "fields", blocks: int = 4, window: str = "hann") -> NoiseAnalysis:
    """Spectral and statistical properties of square tiles of samples.

    Parameters
    ----------
    fields : (tiles, n, n) array_like
        Independent tiles on a regular grid.
    spacing : float
        Units between samples (frequencies are reported in cycles per unit).
    band : (float, float)
        The octave the noise is meant to fill, for :func:`stabnoise.spectrum.band_fractions`.
    bounds : (float, float), optional
        Declared output range; adds the fraction of samples outside it.
    name : str
        Label of the result.
    blocks : int
        Each tile is cut into blocks × blocks squares for the local statistics.
    window : {'hann', 'none'}
        Taper for the periodograms ('none' only for tiles that wrap).

    Returns
    -------
    NoiseAnalysis
        With the radial profile, the band fractions, the anisotropy (:func:`stabnoise.spectrum.anisotropy`
        and its wedges), the axis energy ratio, the amplitude distribution (moments,
        Kolmogorov-Smirnov distance to the Gaussian of the same mean and variance, histogram, fraction
        outside `bounds`) and the stationarity; the properties that need the noise itself are None.
    """
    array = np.asarray(fields)
    if array.ndim != 3 or array.shape[1] != array.shape[2]:
        raise InputError(f"fields must be square tiles of shape (tiles, n, n); got {describe(array)}")
    blocks = check_count(blocks, name="blocks", minimum=2)
    if array.shape[1] // blocks < 2:
        raise InputError(f"blocks={blocks} leaves fewer than 2 samples per block in tiles of side {array.shape[1]}")
    power = _spectrum.power_spectrum(array, spacing=spacing, window=window)
    frequency, radial, _ = _spectrum.radial_profile(power)
    values = np.asarray(array, dtype=np.float64)
    return NoiseAnalysis(
        name=name, spectrum=power, sample=values[0],
        radial=RadialSpectrum(frequency=frequency.tolist(), power=radial.tolist(), tiles=power.tiles,
                              window=power.window),
        band=BandLimitation(low=float(band[0]), high=float(band[1]), **_spectrum.band_fractions(power, band)),
        anisotropy=Anisotropy(value=_spectrum.anisotropy(power), wedges=_spectrum.wedge_power(power).tolist()),
        axis_energy_ratio=_spectrum.axis_energy_ratio(power),
        amplitude=_amplitude(values, bounds),
        stationarity=_stationarity(values, blocks),
    )


def _periodicity(noise, size: int, rng: np.random.Generator) -> Periodicity:
    """Autocorrelation peaks of a field sampled once per cell, away from the noise's own correlation.

    Lags at whole numbers of the declared period (the documented tiling) are reported apart, as
    ``period_peak``; ``peak`` is the strongest correlation anywhere else: a hidden period.
    """
    field = _grid_slice(noise, size, 1.0, _offset(noise, rng) + rng.uniform(0.25, 0.75))
    k0, k1 = np.meshgrid(*_lag_vectors(field.shape, False), indexing="ij")
    pairs = (size - np.abs(k0)) * (size - np.abs(k1))
    # The correlation over the overlap of the field with its shifted copy (1 at an exact period),
    # not eq. (4)'s, which shrinks with the overlap.
    r = _centred_lags(autocorrelation(field), periodic=False) * (size * size / pairs)
    distance = np.maximum(np.abs(k0), np.abs(k1))
    near = distance < CORRELATION_RADIUS
    candidates = (~near) & (distance <= size // 2)
    period = noise.period
    tiling = np.zeros(k0.shape, dtype=bool)
    if period is not None:  # the documented tiling: lags near a whole number of periods on both axes
        tiling = np.ones(k0.shape, dtype=bool)
        for lag, p in zip((k0, k1), period[:2]):
            tiling &= np.abs(lag - p * np.round(lag / p)) < CORRELATION_RADIUS
        tiling &= ~near
        candidates &= ~tiling
    # Bartlett: var(r_k) ≈ sum_j rho_j² / M_k for a correlated field with M_k overlapping pairs.
    level = DEFAULT_SIGMAS * np.sqrt(np.sum(r[near] ** 2) / pairs)
    excess = np.where(candidates, np.abs(r) / level, 0.0)
    at = np.unravel_index(int(np.argmax(excess)), excess.shape)
    at_period = tiling & (distance <= size // 2)
    return Periodicity(
        field_samples=size,
        peak=float(np.abs(r[at])),
        peak_lag=[int(k0[at]), int(k1[at])],
        peak_over_level=float(excess[at]),
        marked_fraction=float(np.count_nonzero(excess > 1.0)) / int(np.count_nonzero(candidates)),
        declared_period=None if period is None else [float(p) for p in period],
        period_peak=float(np.abs(r[at_period]).max()) if np.any(at_period) else None,
    )


def _lattice(noise, rng: np.random.Generator, spectrum: _spectrum.PowerSpectrum) -> LatticeArtefacts:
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


def analyze_noise(make_noise, *, name: str = "noise", tiles: int = DEFAULT_TILES,
                  size: int = DEFAULT_TILE_SIZE, spacing: float = DEFAULT_SPACING, rng=0,
                  band=(0.25, 0.5), periodicity_size: int = DEFAULT_PERIODICITY_SIZE,
                  seeded: bool = True) -> NoiseAnalysis:
    """Measure every property of section 1 of the paper on a noise.

    Parameters
    ----------
    make_noise : callable ``seed -> Noise``
        Builds the noise for a seed; see :func:`sample_tiles`.
    name : str
        Label (the noise kind).
    tiles, size, spacing : int, int, float
        Tiles averaged for the spectrum, their side in samples, and units between samples.
    rng : {int, None, numpy.random.Generator}
        Seed of every sample (default 0): same seed, same numbers.
    band : (float, float)
        The octave in cycles per unit; the default is that of one lattice cell per unit.
    periodicity_size : int
        Side of the field sampled once per cell to look for periods (finds periods up to half of it).
    seeded : bool
        Whether the noise depends on the seed; if not, the "other seed differs" check is not applicable.

    Returns
    -------
    NoiseAnalysis
        The properties of :func:`analyze_fields` plus ``periodicity`` (largest autocorrelation beyond the
        correlation radius and away from multiples of the declared period, its lag in cells, its ratio
        to the 3σ sampling level; the declared period and the correlation at it),
        ``lattice`` (standard deviation at lattice points over that anywhere — 0 for noise that is
        constant on the lattice, as Perlin noise is —
        and the axis energy ratio), ``reproducibility`` (the same seed gives identical bytes; another seed
        gives different ones) and ``setup``.
    """
    start = time.perf_counter()
    periodicity_size = check_count(periodicity_size, name="periodicity_size", minimum=4 * CORRELATION_RADIUS)
    if periodicity_size % 2:
        raise InputError(f"periodicity_size must be even; got {periodicity_size}")
    if tiles < _spectrum.MIN_TILES_WARNING:
        warnings.warn(f"tiles={tiles} gives a noisy spectrum; use at least {_spectrum.MIN_TILES_WARNING}",
                      stacklevel=2)
    seed = root_seed(rng)
    fields = sample_tiles(make_noise, tiles=tiles, size=size, spacing=spacing, rng=seed)
    noise = make_noise(seed)
    dim = _noise_dim(noise)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the tile count was already warned about above
        result = analyze_fields(fields, spacing=spacing, band=band, bounds=noise.range, name=name)
    generator = np.random.default_rng(np.random.SeedSequence([seed, 1]))
    again = sample_tiles(make_noise, tiles=1, size=size, spacing=spacing, rng=seed)
    other = sample_tiles(make_noise, tiles=1, size=size, spacing=spacing, rng=seed + 1)
    return dataclasses.replace(
        result,
        periodicity=_periodicity(noise, periodicity_size, generator),
        lattice=_lattice(noise, generator, result.spectrum),
        reproducibility=Reproducibility(
            same_seed_identical=bool(again[0].tobytes() == fields[0].tobytes()),
            other_seed_differs=bool(other[0].tobytes() != fields[0].tobytes()) if seeded else None,
        ),
        setup=AnalysisSetup(dim=dim, tiles=tiles, size=size, spacing=float(spacing), seed=seed,
                            seconds=time.perf_counter() - start),
    )
