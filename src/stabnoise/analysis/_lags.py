"""Lags of an autocorrelation and the level white noise reaches at each (the table map's marks)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .._validation import check_real
from ._settings import DEFAULT_SIGMAS


def _centred_lags(values: np.ndarray, periodic: bool) -> np.ndarray:
    """FFT-order lags → centred; the aperiodic grid loses its all-zero offset ``-n`` row."""
    shifted = np.fft.fftshift(values)
    if periodic:
        return shifted
    return shifted[tuple(slice(1, None) for _ in range(values.ndim))]


def _lag_vectors(shape: Sequence[int], periodic: bool) -> list[np.ndarray]:
    """Centred integer lag along each axis, matching :func:`_centred_lags`."""
    if periodic:
        return [np.fft.fftshift(np.fft.fftfreq(n, 1.0 / n)).astype(np.int64) for n in shape]
    return [np.arange(-(n - 1), n) for n in shape]


def white_noise_level(shape: Sequence[int], *, periodic: bool = False, sigmas: float = DEFAULT_SIGMAS) -> np.ndarray:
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


def _origin(lags: Sequence[np.ndarray]) -> np.ndarray:
    origin = np.ones(lags[0].shape, dtype=bool)
    for lag in lags:
        origin &= lag == 0
    return origin
