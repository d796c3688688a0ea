"""Measure the properties the paper asks of noise — for tables and for the noise built on them.

Yoon & Lee (section 1) want noise that is reproducible, bounded, band-limited, non-periodic, stationary
and isotropic; their Fig. 4 shows a table's autocorrelation and spectrum before and after stabilization.

- :func:`analyze_table` — one table: its autocorrelation at every offset with the offsets above the
  white-noise 3σ level marked (Fig. 4 a-b), its energy per frequency and the share below half Nyquist
  that the band-limitation term removes (Fig. 4 c-d), its histogram against the uniform target, and the
  three measures.
- :func:`analyze_fields` — tiles of samples (plain arrays): averaged power spectrum, band limitation,
  anisotropy, axis energy, amplitude distribution and stationarity.
- :func:`analyze_noise` — a noise: samples it (through ``.grid``; one whole period when it has one and
  that is affordable, else averaged windowed tiles) and adds what needs the function itself:
  periodicity beyond the correlation length, values at lattice points, reproducibility.
- :func:`analyze_seeds` — :func:`analyze_noise` over independent seeds: every property as a mean and a
  standard deviation (:class:`Estimate`), and :func:`separated` says when two differ beyond their
  uncertainty.
- :func:`analyze_volume` / :func:`volume_anisotropy` — the anisotropy and band limitation of a 2D or 3D
  noise from its full-dimensional spectrum
  over independent seeds (:func:`analyze_noise` sees a 3D or 4D noise on 2D slices only, and a slice of an
  isotropic 3D spectrum is not the spectrum of an isotropic 2D field).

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
from ._validation import (
    MAX_VALUE,
    InputError,
    as_generator,
    check_bounds,
    check_count,
    check_real,
    check_seed,
    describe,
)
from .measures import Measures, autocorrelation, measure
from .noise.base import Noise
from .table import as_table

__all__ = [
    "Amplitude",
    "AnalysisSetup",
    "Anisotropy",
    "BandLimitation",
    "DEFAULT_SEEDS",
    "DEFAULT_SIGMAS",
    "DEFAULT_SPACING",
    "DEFAULT_TILES",
    "DEFAULT_TILE_SIZE",
    "Estimate",
    "LatticeArtefacts",
    "NoiseAnalysis",
    "Periodicity",
    "RadialSpectrum",
    "Reproducibility",
    "SeededAnalysis",
    "Stationarity",
    "TableAnalysis",
    "VolumeAnalysis",
    "analyze_fields",
    "analyze_noise",
    "analyze_seeds",
    "analyze_table",
    "analyze_volume",
    "analysis_samples",
    "sample_tiles",
    "separated",
    "volume_anisotropy",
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
#: Side of the stationarity score's blocks in wavelengths ``1/f`` of the noise's best octave [f, 2f]:
#: blocks then hold as many features whatever a noise's scale or the size of its tiles (a fixed number
#: of blocks per tile gave a noise measured over a longer period bigger blocks, hence a lower score).
STATIONARITY_WAVELENGTHS = 8.0
#: Independent seeds of every property's mean and standard deviation (:func:`analyze_seeds`).
DEFAULT_SEEDS = 8
#: A periodic noise whose whole period (a 2D slice of it at the analysis spacing) has at most this many
#: samples is measured exactly over it, as one tile without a window.
EXACT_PERIOD_SAMPLES = 2**22
#: A periodic noise whose whole period (in all its dimensions, at the analysis spacing) has at most this
#: many samples is measured exactly over it by :func:`volume_anisotropy` (a 64³ table at 4 samples per
#: cell), as one volume without a window.
EXACT_VOLUME_SAMPLES = 2**24
#: Side in samples of the Hann-windowed cubes :func:`volume_anisotropy` averages for a 3D noise that is
#: not sampled over its period (2D noise: :data:`DEFAULT_TILE_SIZE`).
DEFAULT_VOLUME_SIZE = 64
#: Side of the field sampled at one point per cell to look for periods of an aperiodic noise (lags up
#: to half of it); a periodic noise is searched over one whole period when it has at most
#: ``EXACT_PERIODICITY_CELLS`` cells.
DEFAULT_PERIODICITY_SIZE = 512
EXACT_PERIODICITY_CELLS = 2**20
#: Smallest periodicity field: a correlation length and a few lags beyond it.
MIN_PERIODICITY_SIZE = 16
#: Chance that a noise without any period is flagged anyway: the level of :class:`Periodicity` is the
#: Bonferroni bound for this false-alarm rate over all the lags searched.
PERIODICITY_FALSE_ALARM = 0.01
#: Lags within this many correlation lengths of the origin are the noise's own correlation (the
#: ringing of band-limited noise), not a period.
CORRELATION_EXCLUSION = 2
#: A ring of lags with more than this share above the level is still within the correlation length.
CORRELATED_RING_SHARE = 0.1
#: Median of |x| times this is the standard deviation of a normal x (1 / Φ⁻¹(3/4)).
MAD_TO_STD = 1.482602218505602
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
    sigmas = check_real(sigmas, name="sigmas", low=0.0)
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
    level = np.sqrt(pairs) / size * sigmas  # sqrt(M_k) / N <= sqrt(2), so finite for any finite sigmas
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
    table : (n,) or (n, m) or (n, m, l) array_like, Table or StabilizationResult
        A non-constant table of even sizes (a :class:`~stabnoise.Table` or a result lends what it
        declares).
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
    x = as_table(table).values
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
    """Shares of the energy below, inside and above the octave ``[low, high]`` (cycles per unit).

    ``best_low`` and ``best_outside``: the octave ``[best_low, 2 best_low]`` of frequency magnitudes
    holding the most energy, and the share outside it (:func:`stabnoise.spectrum.best_octave`) — the
    scale-free figure, comparable between noises of any feature size.
    """

    low: float
    high: float
    below: float
    inside: float
    above: float
    outside: float
    best_low: float
    best_outside: float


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
    """Local statistics over square blocks of the tiles, :data:`STATIONARITY_WAVELENGTHS` wavelengths wide."""

    block_samples: int
    local_variance_cv: float  # coefficient of variation of the block variances
    local_mean_spread: float  # spread of the block means over the overall standard deviation


@dataclasses.dataclass(frozen=True)
class Periodicity:
    """Autocorrelation peaks of a field sampled once per cell, beyond the noise's own correlation length.

    Attributes
    ----------
    field_samples : int
        Side of the field in cells (one whole period when `exact`).
    exact : bool
        The field is one whole period and its autocorrelation circular (lags up to half the period).
    correlation_length : int
        Smallest lag distance ``d`` (cells) from which no ring of lags in ``[d, 2d)`` has more than
        :data:`CORRELATED_RING_SHARE` of its lags above the level.
    sigmas : float
        The level in Bartlett standard deviations: the Bonferroni bound for
        :data:`PERIODICITY_FALSE_ALARM` over the lags searched.
    peak, peak_lag, peak_over_level : float, list, float
        The largest ``|r|`` beyond :data:`CORRELATION_EXCLUSION` correlation lengths, its lag, and its
        ratio to the level (above 1: a period).
    marked_fraction : float
        Share of the searched lags above the level.
    declared_period : list or None
    period_peak : float or None
        The correlation at one declared period (1 for a true period); None if not measured.
    """

    field_samples: int
    exact: bool
    correlation_length: int
    sigmas: float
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
    """How a noise was sampled.

    ``sampling`` is ``"period"`` when one whole period was sampled (``tiles == 1``, ``size`` its side in
    samples, no window: the spectrum is exact) and ``"tiles"`` when `tiles` Hann-windowed tiles at random
    places were averaged.
    """

    dim: int
    tiles: int
    size: int
    spacing: float
    seed: int
    seconds: float
    sampling: str

    def as_dict(self) -> dict:
        """Every field but the wall time `seconds`, so that the same seed gives the same numbers, byte for byte."""
        out = dataclasses.asdict(self)
        del out["seconds"]
        return out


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
        """Every number as plain JSON-ready values (the radial profile under ``spectrum``; no wall time)."""
        out = {"name": self.name, "spectrum": dataclasses.asdict(self.radial)}
        for field in dataclasses.fields(self)[4:]:
            value = getattr(self, field.name)
            if isinstance(value, AnalysisSetup):
                out[field.name] = value.as_dict()
            elif value is not None:
                out[field.name] = dataclasses.asdict(value) if dataclasses.is_dataclass(value) else value
        return out


def _noise_dim(noise) -> int:
    if not isinstance(noise, Noise):
        raise TypeError(f"noise analysis needs a stabnoise noise (a Noise); got {describe(noise)}")
    if noise.dim not in (2, 3, 4):
        raise InputError(
            f"noise analysis needs a 2D, 3D or 4D noise (3D and 4D noise are analysed on 2D slices); "
            f"got dim={noise.dim!r}"
        )
    return noise.dim


def root_seed(rng) -> int:
    """The integer every sample is derived from: a seed as given, else one drawn from `rng`."""
    if isinstance(rng, (int, np.integer)) and not isinstance(rng, bool):
        return check_seed(rng)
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


def _block_side(size: int, tiles: int, wavelength_samples: float, wavelengths: float) -> int:
    """Samples per block side: `wavelengths` wavelengths, within the tile, with at least two blocks in all."""
    side = int(np.clip(round(wavelengths * wavelength_samples), 2, size))
    return side if tiles * (size // side) ** 2 >= 2 else max(2, size // 2)


def _stationarity(fields: np.ndarray, side: int) -> Stationarity:
    tiles, size = fields.shape[0], fields.shape[1]
    blocks = size // side
    cut = fields[:, : side * blocks, : side * blocks].reshape(tiles, blocks, side, blocks, side)
    local_mean = cut.mean(axis=(2, 4))
    local_variance = cut.var(axis=(2, 4))
    std = float(fields.std())
    return Stationarity(
        block_samples=side,
        local_variance_cv=float(local_variance.std() / local_variance.mean()),
        local_mean_spread=float(local_mean.std() / std) if std > 0 else 0.0,
    )


def _band_limitation(power: _spectrum.PowerSpectrum, band) -> BandLimitation:
    fractions = _spectrum.band_fractions(power, band)
    best_low, best_inside = _spectrum.best_octave(power)
    return BandLimitation(low=float(band[0]), high=float(band[1]), **fractions, best_low=best_low,
                          best_outside=1.0 - best_inside)


def analyze_fields(fields, *, spacing: float = DEFAULT_SPACING, band=(0.25, 0.5), bounds=None,
                   name: str = "fields", block_wavelengths: float = STATIONARITY_WAVELENGTHS,
                   window: str = "hann") -> NoiseAnalysis:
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
    block_wavelengths : float
        Side of the square blocks of the local statistics, in wavelengths ``1/f`` of the best octave
        [f, 2f] of the tiles' spectrum (at least 2 samples, at most a tile, and two blocks in all).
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
    if not (isinstance(block_wavelengths, (int, float)) and np.isfinite(block_wavelengths) and block_wavelengths > 0):
        raise InputError(f"block_wavelengths must be a positive number; got {describe(block_wavelengths)}")
    bounds = None if bounds is None else check_bounds(bounds, within=MAX_VALUE)
    power = _spectrum.power_spectrum(array, spacing=spacing, window=window)
    band_limitation = _band_limitation(power, band)
    side = _block_side(array.shape[1], array.shape[0], 1.0 / (band_limitation.best_low * power.spacing),
                       float(block_wavelengths))
    frequency, radial, _ = _spectrum.radial_profile(power)
    values = np.asarray(array, dtype=np.float64)
    return NoiseAnalysis(
        name=name, spectrum=power, sample=values[0],
        radial=RadialSpectrum(frequency=frequency.tolist(), power=radial.tolist(), tiles=power.tiles,
                              window=power.window),
        band=band_limitation,
        anisotropy=Anisotropy(value=_spectrum.anisotropy(power), wedges=_spectrum.wedge_power(power).tolist()),
        axis_energy_ratio=_spectrum.axis_energy_ratio(power),
        amplitude=_amplitude(values, bounds),
        stationarity=_stationarity(values, side),
    )


def _whole_period(noise, limit: int, step: float = 1.0) -> int | None:
    """Samples per side of one whole period of the first two axes at `step` units, if square and within `limit`."""
    period = noise.period
    if period is None or float(period[0]) != float(period[1]):
        return None
    samples = float(period[0]) / step
    side = int(round(samples))
    if side < _spectrum.MIN_TILE_SIZE or abs(samples - side) > 1e-9 * samples or side * side > limit:
        return None
    return side


def _bonferroni_sigmas(lags: int) -> float:
    """Standard deviations one of `lags` independent normal values exceeds (two-sided) with the false-alarm chance."""
    import scipy.special  # only this tail needs it

    return float(np.sqrt(2.0) * scipy.special.erfcinv(PERIODICITY_FALSE_ALARM / max(lags, 1)))


def _correlation_length(excess: np.ndarray, ring: np.ndarray, searched: np.ndarray, reach: int) -> int:
    """Smallest ``d >= 1`` from which the lags stay below their level over ``[d, 2d)``.

    A ring of lags (integer distance) is above the level when more than :data:`CORRELATED_RING_SHARE`
    of its lags are (``excess >= 1``): the noise's own correlation fills its rings near the origin, while
    isolated peaks — a period, a hashing artefact — are what is searched for beyond.
    """
    rings = np.minimum(ring[searched], reach)
    lags = np.bincount(rings, minlength=reach + 1)
    above = np.bincount(rings, excess[searched] >= 1.0, minlength=reach + 1)
    correlated = above > CORRELATED_RING_SHARE * np.maximum(lags, 1)
    for d in range(1, reach + 1):
        if not correlated[d : min(2 * d, reach + 1)].any():
            return d
    return reach


def _periodicity(noise, size: int, rng: np.random.Generator) -> Periodicity:
    """Autocorrelation peaks of a field sampled once per cell, beyond the noise's own correlation length.

    A periodic noise is sampled over one whole period (circular lags, so the declared period itself is
    lag 0 and every other lag is a candidate); otherwise a `size`² field, whose lags near whole numbers
    of a declared period are reported apart as ``period_peak``.

    Beyond the correlation length Bartlett's standard deviation of a sample autocorrelation is
    ``sqrt(sum_j rho_j² / M_k)`` with ``M_k`` the pairs at lag ``k``: the same up to ``1 / sqrt(M_k)``
    at every lag. So the spread is measured on those lags themselves, as the median of
    ``|r_k| sqrt(M_k)`` (a robust estimate that a few period peaks do not move, and that stays right
    when the field repeats itself and holds fewer independent values than samples), at least white
    noise's 1, and the level of a lag is that spread over ``sqrt(M_k)`` times the Bonferroni sigmas.
    The correlation length and the level are found together, in three fixed-point rounds.
    """
    offset = _offset(noise, rng) + rng.uniform(0.25, 0.75)
    side = _whole_period(noise, EXACT_PERIODICITY_CELLS)
    exact = side is not None
    field = _grid_slice(noise, side if exact else size, 1.0, offset)
    n = field.shape[0]
    k0, k1 = np.meshgrid(*_lag_vectors(field.shape, exact), indexing="ij")
    if exact:
        pairs = np.full(k0.shape, float(n * n))
        r = _centred_lags(autocorrelation(field, periodic=True), periodic=True)
    else:
        pairs = ((n - np.abs(k0)) * (n - np.abs(k1))).astype(np.float64)
        # The correlation over the overlap of the field with its shifted copy (1 at an exact period),
        # not eq. (4)'s, which shrinks with the overlap.
        r = _centred_lags(autocorrelation(field), periodic=False) * (n * n / pairs)
    distance = np.hypot(k0, k1)
    ring = np.floor(distance).astype(np.int64)
    reach = n // 2
    searched = (distance > 0) & (distance <= reach)
    tiling = np.zeros(k0.shape, dtype=bool)
    period = noise.period
    if period is not None and not exact:  # the documented tiling: lags near whole periods on both axes
        tiling = np.ones(k0.shape, dtype=bool)
        for lag, p in zip((k0, k1), period[:2]):
            tiling &= np.abs(lag - p * np.round(lag / p)) < 1.5
        tiling &= searched & (np.maximum(np.abs(k0), np.abs(k1)) >= 1.5)
    sigmas = _bonferroni_sigmas(int(np.count_nonzero(searched & ~tiling)) // 2)  # r(k) = r(-k)
    scaled = np.abs(r) * np.sqrt(pairs)  # Bartlett: the same spread at every lag beyond the correlation
    length = 1
    for _ in range(3):
        beyond = searched & ~tiling & (distance >= CORRELATION_EXCLUSION * length)
        # never below white noise's (Bartlett's sum holds rho_0² = 1): a stabilized table's correlations,
        # made smaller than chance, are no reason to call its ringing a period
        spread = max(MAD_TO_STD * float(np.median(scaled[beyond])), 1.0) if beyond.any() else float("inf")
        level = sigmas * spread / np.sqrt(pairs)
        excess = np.where(searched & ~tiling, np.abs(r) / level, 0.0)
        length = _correlation_length(excess, ring, searched, reach)
    candidates = searched & ~tiling & (distance >= CORRELATION_EXCLUSION * length)
    excess = np.where(candidates, excess, 0.0)
    at = np.unravel_index(int(np.argmax(excess)), excess.shape)
    if exact:  # the declared period, checked: the field against the field one period on
        shifted = _grid_slice(noise, n, 1.0, offset + np.eye(noise.dim)[0] * float(period[0]))
        period_peak = float(np.corrcoef(field.ravel(), shifted.ravel())[0, 1])
    else:
        period_peak = float(np.abs(r[tiling]).max()) if np.any(tiling) else None
    count = int(np.count_nonzero(candidates))
    return Periodicity(
        field_samples=n, exact=exact, correlation_length=int(length), sigmas=sigmas,
        peak=float(np.abs(r[at])) if count else 0.0,
        peak_lag=[int(k0[at]), int(k1[at])],
        peak_over_level=float(excess[at]),
        marked_fraction=float(np.count_nonzero(excess > 1.0)) / count if count else 0.0,
        declared_period=None if period is None else [float(p) for p in period],
        period_peak=period_peak,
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


def _exact_tile(noise, spacing: float, rng: np.random.Generator) -> np.ndarray | None:
    """One whole period of the first two axes at `spacing`, from a random origin; None when unaffordable."""
    side = _whole_period(noise, EXACT_PERIOD_SAMPLES, spacing)
    if side is None:
        return None
    return _grid_slice(noise, side, spacing, _offset(noise, rng))[None]


def analyze_noise(make_noise, *, name: str = "noise", tiles: int = DEFAULT_TILES,
                  size: int = DEFAULT_TILE_SIZE, spacing: float = DEFAULT_SPACING, rng=0,
                  band=(0.25, 0.5), periodicity_size: int = DEFAULT_PERIODICITY_SIZE,
                  seeded: bool = True) -> NoiseAnalysis:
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
    if not exact:
        if tiles < _spectrum.MIN_TILES_WARNING:
            warnings.warn(f"tiles={tiles} gives a noisy spectrum; use at least {_spectrum.MIN_TILES_WARNING}",
                          stacklevel=2)
        fields = sample_tiles(make_noise, tiles=tiles, size=size, spacing=spacing, rng=seed)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # one exact period, or a tile count already warned about
        result = analyze_fields(fields, spacing=spacing, band=band, bounds=noise.range, name=name,
                                window="none" if exact else "hann")
    generator = np.random.default_rng(np.random.SeedSequence([seed, 1]))
    return dataclasses.replace(
        result,
        periodicity=_periodicity(noise, periodicity_size, generator),
        lattice=_lattice(noise, generator, result.spectrum),
        reproducibility=_reproducibility(make_noise, seed, spacing, seeded),
        setup=AnalysisSetup(dim=dim, tiles=fields.shape[0], size=fields.shape[1], spacing=float(spacing),
                            seed=seed, seconds=time.perf_counter() - start,
                            sampling="period" if exact else "tiles"),
    )


#: Side of the small grid compared between builds of a noise for reproducibility.
REPRODUCIBILITY_SAMPLES = 64
#: Samples every run of :func:`analyze_noise` evaluates beside its tiles and its periodicity field: the
#: lattice check's points and the three reproducibility grids.
FIXED_SAMPLES = 2 * LATTICE_POINTS + 3 * REPRODUCIBILITY_SAMPLES**2


def analysis_samples(noise, *, tiles: int = DEFAULT_TILES, size: int = DEFAULT_TILE_SIZE,
                     spacing: float = DEFAULT_SPACING, periodicity_size: int = DEFAULT_PERIODICITY_SIZE) -> int:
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


def _reproducibility(make_noise, seed: int, spacing: float, seeded: bool) -> Reproducibility:
    """Two builds for `seed` give identical bytes; a build for another seed gives other values."""
    origin = _offset(make_noise(seed), np.random.default_rng(np.random.SeedSequence([seed, 3])))

    def grid(for_seed):
        return _grid_slice(make_noise(for_seed), REPRODUCIBILITY_SAMPLES, spacing, origin).tobytes()

    first = grid(seed)
    return Reproducibility(same_seed_identical=grid(seed) == first,
                           other_seed_differs=grid(seed ^ 1) != first if seeded else None)  # within 64 bits


# ------------------------------------------------------------------------------------------ over seeds


@dataclasses.dataclass(frozen=True)
class Estimate:
    """A property over independent seeds: its mean, its standard deviation and the value of every seed.

    NaN values (a property that does not apply) make the estimate NaN.
    """

    mean: float
    std: float
    values: tuple

    @classmethod
    def of(cls, values) -> Estimate:
        """The estimate of the values of a property over seeds (sample standard deviation, ddof = 1)."""
        array = np.asarray([float(v) for v in values], dtype=np.float64)
        if array.size == 0 or np.isnan(array).any():
            return cls(mean=float("nan"), std=float("nan"), values=tuple(array.tolist()))
        std = float(array.std(ddof=1)) if array.size > 1 else 0.0
        return cls(mean=float(array.mean()), std=std, values=tuple(array.tolist()))

    @property
    def standard_error(self) -> float:
        """The standard deviation of the mean, ``std / sqrt(seeds)``."""
        return self.std / np.sqrt(len(self.values))

    def as_dict(self) -> dict:
        """Mean, standard deviation, standard error of the mean and the per-seed values."""
        return {"mean": self.mean, "std": self.std, "standard_error": float(self.standard_error),
                "values": list(self.values)}


def separated(a: Estimate, b: Estimate, *, factor: float = 2.0) -> bool:
    """Whether two means differ by more than `factor` times their combined uncertainty.

    The combined uncertainty of ``mean_a - mean_b`` is ``sqrt(se_a² + se_b²)`` with ``se = std /
    sqrt(seeds)`` the standard error of each mean (independent seeds: the variances add). With the
    default factor 2 two estimates of the same property of the same process are separated by chance in
    about 5% of comparisons (for means close to normal). NaN is never separated.
    """
    if np.isnan(a.mean) or np.isnan(b.mean):
        return False
    combined = float(np.hypot(a.standard_error, b.standard_error))
    return abs(a.mean - b.mean) > factor * combined


@dataclasses.dataclass(frozen=True)
class SeededAnalysis:
    """:func:`analyze_noise` for each of independent seeds (:func:`analyze_seeds`).

    Attributes
    ----------
    name : str
    runs : tuple of NoiseAnalysis
        One per seed, in order; ``runs[0]`` is drawn in the figures.
    seeded : bool
        Whether the noise depends on the seed. If not (a noise on one fixed table), the seeds only
        move the sampling: over a whole period (``setup.sampling == "period"``) they change its
        sub-sample origin alone, so the standard deviation covers the sampling and nothing else — the
        mean is that one table's property, not that of the process the table came from; with
        windowed tiles it also covers which parts of the table were seen.
    """

    name: str
    runs: tuple
    seeded: bool

    @property
    def first(self) -> NoiseAnalysis:
        """The analysis of the first seed."""
        return self.runs[0]

    @property
    def seeds(self) -> list[int]:
        """The seed of every run."""
        return [run.setup.seed for run in self.runs]

    def estimate(self, score) -> Estimate:
        """Mean and standard deviation of ``score(run)`` (a NoiseAnalysis → float) over the runs."""
        return Estimate.of(score(run) for run in self.runs)


def seed_sequence(rng, seeds: int) -> list[int]:
    """`seeds` independent integer seeds spawned from the root seed of `rng`."""
    seeds = check_count(seeds, name="seeds")
    children = np.random.SeedSequence(root_seed(rng)).spawn(seeds)
    return [int(child.generate_state(1)[0]) for child in children]


def analyze_seeds(make_noise, *, seeds: int = DEFAULT_SEEDS, name: str = "noise", rng=0, seeded: bool = True,
                  progress=None, **options) -> SeededAnalysis:
    """:func:`analyze_noise` for `seeds` independent seeds spawned from `rng`.

    Parameters
    ----------
    make_noise : callable ``seed -> Noise``
    seeds : int
        Number of independent seeds (at least 1; :data:`DEFAULT_SEEDS`). A seeded noise gets a new
        table or permutation for each; every noise gets new sampling origins.
    name, rng, seeded, **options
        As for :func:`analyze_noise` (`rng` seeds the seeds).
    progress : callable ``int -> None``, optional
        Told the index of each seed (from 0) as its analysis starts.

    Returns
    -------
    SeededAnalysis
        Use :meth:`SeededAnalysis.estimate` for any property's mean ± standard deviation, and
        :func:`separated` to compare two.
    """
    runs = []
    for index, seed in enumerate(seed_sequence(rng, seeds)):
        if progress:
            progress(index)
        runs.append(analyze_noise(make_noise, name=name, rng=seed, seeded=seeded, **options))
    return SeededAnalysis(name=name, runs=tuple(runs), seeded=bool(seeded))


# -------------------------------------------------------------------------------- full-dimensional


def _whole_volume(noise, limit: int, step: float) -> int | None:
    """Samples per side of one whole period at `step` units, if it is a cube of at most `limit` samples."""
    period = noise.period
    if period is None or len({float(p) for p in period}) != 1:
        return None
    samples = float(period[0]) / step
    side = int(round(samples))
    if side < _spectrum.MIN_TILE_SIZE or abs(samples - side) > 1e-9 * samples or side**noise.dim > limit:
        return None
    return side


def _grid_volume(noise, size: int, spacing: float, offset) -> np.ndarray:
    """A cube (square in 2D) of ``size`` samples per side over every axis of the noise."""
    values = noise.grid((size,) * noise.dim, spacing=(spacing,) * noise.dim,
                        offset=tuple(float(o) for o in offset))
    return np.asarray(values, dtype=np.float64)


def _volume_spectrum(make_noise, seed: int, *, tiles: int, size: int | None,
                     spacing: float) -> _spectrum.PowerSpectrum:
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
            return _spectrum.power_spectrum(_grid_volume(noise, side, spacing, origin)[None], spacing=spacing,
                                            window="none")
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


def analyze_volume(make_noise, *, seeds: int = DEFAULT_SEEDS, spacing: float = DEFAULT_SPACING, rng=0,
                   tiles: int = DEFAULT_TILES, size: int | None = None, wedges: int | None = None) -> VolumeAnalysis:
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
    return VolumeAnalysis(anisotropy=Estimate.of(anisotropy), band_outside=Estimate.of(outside),
                          best_low=Estimate.of(lows))


def volume_anisotropy(make_noise, **options) -> Estimate:
    """The anisotropy of :func:`analyze_volume` (options as there): the 3D isotropy of a 3D noise."""
    return analyze_volume(make_noise, **options).anisotropy
