"""What an analysis of noise finds: one record per property, and the whole of one run."""

from __future__ import annotations

import dataclasses

import numpy as np

from .. import spectrum as _spectrum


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
                out[field.name] = dataclasses.asdict(value) if dataclasses.is_dataclass(value) else value  # type: ignore[arg-type]
        return out
