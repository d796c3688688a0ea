"""Periodicity: the autocorrelation of a table (eq. 4) and the term AC (eq. 5), with its derivatives.

AC sums ``|autoc(k)|`` over every non-zero offset vector, aperiodic (zero-padded, the paper's) or
periodic (circular, for tiles that wrap); the vector-Jacobian and Jacobian-vector products of the
autocorrelation serve the stabilizer. Public through :mod:`stabnoise.measures`.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Literal, overload

import numpy as np

from ._measure_inputs import _Gradient, _resolve
from ._validation import InputError, check_real

__all__ = [
    "AC_SMOOTHING_RANGE",
    "DEFAULT_AC_SMOOTHING",
    "ac",
    "autocorrelation",
    "autocorrelation_jvp",
    "autocorrelation_vjp",
    "lag_products",
]

#: Default ε of the smoothed absolute value ``sqrt(r² + ε²) - ε`` used by ``ac(..., gradient=True)``.
#: Each |autocorrelation| moves by at most ε, and a lag with ``|r| >> ε`` keeps its exact slope ±1.
DEFAULT_AC_SMOOTHING = 1e-6
#: Smallest and largest ε accepted (see :func:`ac`).
AC_SMOOTHING_RANGE = (1e-150, 1.0)

#: Centred tables whose largest magnitude lies outside this range are rescaled by a power of two (exact)
#: before their autocorrelation: its squared sums would underflow or overflow (AC is scale-invariant).
_SAFE_MAGNITUDE = (2.0**-200, 2.0**200)


def _lag_shape(shape: Sequence[int], periodic: bool) -> tuple[int, ...]:
    return tuple(shape) if periodic else tuple(2 * n for n in shape)


def _centred(x: np.ndarray) -> tuple[np.ndarray, int]:
    """``x - mean(x)`` in float64, times ``2**exponent``; returns ``(centred, exponent)``.

    The exponent is 0 unless the centred values are so small or so large that the squared sums of the
    autocorrelation would underflow or overflow (tables around 1e-200 would give 0/0): then they are
    rescaled by a power of two, which is exact and leaves every autocorrelation unchanged.
    """
    values = x.astype(np.float64)
    low, high = _SAFE_MAGNITUDE
    if float(np.max(np.abs(values))) <= high:  # (else the mean itself can overflow: rescaled first, below)
        centred = values - x.mean(dtype=np.float64)
        peak = float(np.max(np.abs(centred)))
        if peak == 0.0 or low <= peak <= high:
            return centred, 0
    # Rescale before centring too: the mean of values near the float64 limit can overflow.
    first = -int(np.frexp(np.max(np.abs(values)))[1])
    values = np.ldexp(values, first)
    centred = values - values.mean()
    peak = float(np.max(np.abs(centred)))
    second = -int(np.frexp(peak)[1]) if peak > 0.0 else 0
    return np.ldexp(centred, second), first + second


def autocorrelation(table: Any, *, periodic: bool | None = None) -> np.ndarray:
    """Autocorrelation ``autoc(k)`` (eq. 4) of a table at every offset vector.

    Returns an array in FFT lag order: entry ``k`` (indices modulo the array size) is the offset ``k``;
    entry 0 is 1. Periodic: the table's shape, every circular offset. Aperiodic (zero-padded): twice
    the size per axis, offsets ``-(n-1) .. n-1``; the entries at offset ``n`` are exactly 0. `periodic`
    None: the table's declared kind, else aperiodic.
    """
    x, _, periodic, _ = _resolve(table, periodic=periodic)
    centred, _ = _centred(x)
    lags, _ = lag_products(centred, periodic)
    return lags / lags.flat[0]


def lag_products(centred: np.ndarray, periodic: bool) -> tuple[np.ndarray, np.ndarray]:
    """``R_k = sum_i y_i y_{i+k}`` at every offset of a centred table, and its spectrum on the lag grid.

    The lag grid is the table's shape (periodic) or twice it per axis (zero-padded, with the offsets
    ``n`` set to 0). Returns ``(lags, spectrum)``; ``spectrum`` is the rfftn of `centred` on that grid.
    """
    import scipy.fft  # on first use: most of the package's import time

    if not np.any(centred):
        raise InputError("table is constant; its autocorrelation is undefined (eq. 4 divides by its variance)")
    shape = _lag_shape(centred.shape, periodic)
    axes = tuple(range(centred.ndim))
    spectrum = scipy.fft.rfftn(centred, s=shape, axes=axes, workers=-1)
    lags = scipy.fft.irfftn(np.abs(spectrum) ** 2, s=shape, axes=axes, workers=-1)
    _zero_padding_offsets(lags, centred.shape, periodic)
    return lags, spectrum


def _zero_padding_offsets(lags: np.ndarray, shape: Sequence[int], periodic: bool) -> None:
    """On the zero-padded grid, offset n along an axis is no offset of the table: set it to 0."""
    if periodic:
        return
    for axis, n in enumerate(shape):
        index: list[slice | int] = [slice(None)] * len(shape)
        index[axis] = n
        lags[tuple(index)] = 0.0


@overload
def ac(table: Any, *, periodic: bool | None = ..., gradient: Literal[False] = ..., smoothing: float = ...) -> float: ...
@overload
def ac(table: Any, *, periodic: bool | None = ..., gradient: Literal[True], smoothing: float = ...) -> _Gradient: ...
def ac(
    table: Any, *, periodic: bool | None = None, gradient: bool = False, smoothing: float = DEFAULT_AC_SMOOTHING
) -> float | _Gradient:
    """Autocorrelation term AC (Yoon & Lee eqs. 4-5): the sum of ``|autoc(k)|`` over offsets ``k != 0``.

    Parameters
    ----------
    table : array_like of 1 to 4 dimensions
        A table that is not constant.
    periodic : bool, optional
        False (the paper's): zero-padded, offsets ``-(n-1) .. n-1`` per axis. True: circular offsets,
        for tables used as wrapping tiles. None: the kind the table declares, else False.
    gradient : bool
        Return the value and gradient of the smoothed term instead of the exact value.
    smoothing : float
        ε of the smoothed absolute value ``sqrt(r² + ε²) - ε`` used when `gradient` is True, from
        :data:`AC_SMOOTHING_RANGE` ``[1e-150, 1]``: ε² must be a normal float64 (its slope ``r / sqrt(r² + ε²)``
        is 0/0 at ``r = 0`` otherwise), and the autocorrelations ``r`` lie in [-1, 1], so a larger ε
        would smooth the whole term away.

    Returns
    -------
    value : float
        Exact AC, or with `gradient` the smoothed AC (within ε per offset of the exact one).
    grad : ndarray, only if `gradient`

    Notes
    -----
    For any table the autocorrelations over all offsets ``k != 0`` sum to -1 (the sum over every offset
    of ``R_k`` is ``(sum y)² = 0``), hence ``AC >= 1``. With ``R_k = sum_i y_i y_{i+k}`` and
    ``y = x - mean(x)``, the gradient is ``2 (w * y - c y)`` minus its mean, where
    ``w_k = s'(r_k) / R_0`` and ``c = sum_k s'(r_k) r_k / R_0``: two more FFTs.
    """
    x, _, periodic, _ = _resolve(table, periodic=periodic)
    if gradient:
        check_real(smoothing, name="smoothing", low=AC_SMOOTHING_RANGE[0], low_open=False, high=AC_SMOOTHING_RANGE[1])
    centred, exponent = _centred(x)
    lags, spectrum = lag_products(centred, periodic)
    energy = lags.flat[0]
    r = np.divide(lags, energy, out=lags)  # in place: the zero-padded lag grid is 8x the table
    r.flat[0] = 0.0
    if not gradient:
        return float(np.abs(r).sum())
    soft = np.multiply(r, r)
    soft += smoothing * smoothing
    np.sqrt(soft, out=soft)
    value = float(soft.sum() - smoothing * soft.size)
    # s'(r) = r / soft is 0 at the excluded offset 0 and at the padding offsets, where r is 0.
    grad = autocorrelation_vjp(centred, spectrum, np.divide(r, soft, out=soft), r, energy)
    # centred = 2**exponent (x - mean) and AC is scale-invariant, so d/dx = 2**exponent d/d(centred)
    return value, np.ldexp(grad, exponent).astype(x.dtype, copy=False)


def autocorrelation_vjp(
    centred: np.ndarray, spectrum: np.ndarray, weights: np.ndarray, r: np.ndarray, energy: float
) -> np.ndarray:
    """``sum_k weights_k d autoc(k) / dx`` for a table ``x`` with ``centred = x - mean(x)``.

    `spectrum`, `r` and `energy` (``R_0``) come from the same autocorrelation computation; `weights`
    lives on the lag grid and must be 0 at offset 0 and at the padding offsets. With
    ``R_k = sum_i y_i y_{i+k}``: ``sum_k u_k dR_k/dy_m = sum_k u_k (y_{m+k} + y_{m-k})``, the spectrum
    ``2 Re(U) Y``, and ``autoc = R / R_0`` adds ``-2 y sum_k u_k r_k / R_0``. The mean removal makes
    the result sum to zero.
    """
    import scipy.fft  # on first use: most of the package's import time

    shape = r.shape
    axes = tuple(range(centred.ndim))
    u_spectrum = scipy.fft.rfftn(weights, s=shape, axes=axes, workers=-1)
    product = np.multiply(spectrum, 2.0 * u_spectrum.real, out=u_spectrum)
    spread = scipy.fft.irfftn(product, s=shape, axes=axes, workers=-1, overwrite_x=True)
    crop = tuple(slice(0, n) for n in centred.shape)
    grad_y = (spread[crop] - 2.0 * float(np.vdot(weights.ravel(), r.ravel())) * centred) / energy
    return grad_y - grad_y.mean()


def autocorrelation_jvp(
    centred: np.ndarray, spectrum: np.ndarray, direction: np.ndarray, r: np.ndarray, energy: float, periodic: bool
) -> np.ndarray:
    """Directional derivative of ``autoc(k)`` at every offset along `direction` (table-shaped).

    ``dR_k = sum_i (v_i y_{i+k} + y_i v_{i+k})`` has the spectrum ``2 Re(conj(Y) V)``; offset 0 and the
    padding offsets are set to 0 to match the terms of AC.
    """
    import scipy.fft  # on first use: most of the package's import time

    shape = r.shape
    axes = tuple(range(centred.ndim))
    v = direction - direction.mean()
    v_spectrum = scipy.fft.rfftn(v, s=shape, axes=axes, workers=-1)
    d_lags = scipy.fft.irfftn(2.0 * (np.conj(spectrum) * v_spectrum).real, s=shape, axes=axes, workers=-1)
    d_r = (d_lags - r * 2.0 * float(np.vdot(centred, v))) / energy
    d_r.flat[0] = 0.0
    _zero_padding_offsets(d_r, centred.shape, periodic)
    return d_r
