"""Spectral and statistical properties of tiles of samples: spectrum, band, anisotropy, amplitude, stationarity."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .. import spectrum as _spectrum
from .._validation import MAX_VALUE, InputError, check_bounds, describe
from ._results import Amplitude, Anisotropy, BandLimitation, NoiseAnalysis, RadialSpectrum, Stationarity
from ._settings import DEFAULT_SPACING, HISTOGRAM_BINS, STATIONARITY_WAVELENGTHS
from ._types import Pair

if TYPE_CHECKING:
    from numpy.typing import ArrayLike


def _amplitude(values: np.ndarray, bounds: Pair | None) -> Amplitude:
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
        min=float(values.min()),
        max=float(values.max()),
        mean=mean,
        variance=std * std,
        skewness=float(scipy.stats.skew(values)),
        excess_kurtosis=float(scipy.stats.kurtosis(values)),
        gaussian_ks_distance=gaussian,
        histogram={"counts": counts.astype(int).tolist(), "edges": edges.tolist()},
        range=None if bounds is None else [float(bounds[0]), float(bounds[1])],
        outside_range_fraction=outside,
        range_used=used,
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


def _band_limitation(power: _spectrum.PowerSpectrum, band: Pair) -> BandLimitation:
    fractions = _spectrum.band_fractions(power, band)
    best_low, best_inside = _spectrum.best_octave(power)
    return BandLimitation(
        low=float(band[0]), high=float(band[1]), **fractions, best_low=best_low, best_outside=1.0 - best_inside
    )


def analyze_fields(
    fields: ArrayLike,
    *,
    spacing: float = DEFAULT_SPACING,
    band: Pair = (0.25, 0.5),
    bounds: Pair | None = None,
    name: str = "fields",
    block_wavelengths: float = STATIONARITY_WAVELENGTHS,
    window: str = "hann",
) -> NoiseAnalysis:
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
    side = _block_side(
        array.shape[1], array.shape[0], 1.0 / (band_limitation.best_low * power.spacing), float(block_wavelengths)
    )
    frequency, radial, _ = _spectrum.radial_profile(power)
    values = np.asarray(array, dtype=np.float64)
    return NoiseAnalysis(
        name=name,
        spectrum=power,
        sample=values[0],
        radial=RadialSpectrum(
            frequency=frequency.tolist(), power=radial.tolist(), tiles=power.tiles, window=power.window
        ),
        band=band_limitation,
        anisotropy=Anisotropy(value=_spectrum.anisotropy(power), wedges=_spectrum.wedge_power(power).tolist()),
        axis_energy_ratio=_spectrum.axis_energy_ratio(power),
        amplitude=_amplitude(values, bounds),
        stationarity=_stationarity(values, side),
    )
