"""Periods of a noise: autocorrelation peaks of a field sampled once per cell, beyond its correlation length."""

from __future__ import annotations

import numpy as np

from ..measures import autocorrelation
from ..noise.base import Noise
from ._lags import _centred_lags, _lag_vectors
from ._results import Periodicity
from ._sampling import _grid_slice, _offset, _whole_period
from ._settings import (
    CORRELATED_RING_SHARE,
    CORRELATION_EXCLUSION,
    EXACT_PERIODICITY_CELLS,
    MAD_TO_STD,
    PERIODICITY_FALSE_ALARM,
)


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


def _periodicity(noise: Noise, size: int, rng: np.random.Generator) -> Periodicity:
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
    field = _grid_slice(noise, side if side is not None else size, 1.0, offset)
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
        period_peak: float | None = float(np.corrcoef(field.ravel(), shifted.ravel())[0, 1])
    else:
        period_peak = float(np.abs(r[tiling]).max()) if np.any(tiling) else None
    count = int(np.count_nonzero(candidates))
    return Periodicity(
        field_samples=n,
        exact=exact,
        correlation_length=int(length),
        sigmas=sigmas,
        peak=float(np.abs(r[at])) if count else 0.0,
        peak_lag=[int(k0[at]), int(k1[at])],
        peak_over_level=float(excess[at]),
        marked_fraction=float(np.count_nonzero(excess > 1.0)) / count if count else 0.0,
        declared_period=None if period is None else [float(p) for p in period],
        period_peak=period_peak,
    )
