"""The three measures of a random-number table (Yoon & Lee 2007, section 3), with exact gradients.

- :func:`cs` — uniformity: the chi-squared-style sum ``sum_j (m_j - N/K)^2`` over K buckets spanning the
  value bounds, with the counts ``m_j`` taken with a smooth quadratic bucket kernel (eq. 2, Fig. 2b).
- :func:`ac` — periodicity: the sum of ``|autoc(k)|`` over all non-zero offset vectors (eqs. 4-5),
  aperiodic (zero-padded, the paper's) or periodic (circular, for tiles that wrap).
- :func:`bl` — band limitation: ``||X↓↑||²`` with the wavelet-noise filters (eq. 6), or the energy
  under a radially symmetric low band (``band_limit="radial"``).
- :func:`chi_squared` — the plain statistic D² of eq. (1) with hard buckets, and its p-value.
- :func:`measure` — all of them at once, as a :class:`Measures`.

Every measure works on 1D to 4D tables of even sizes in float32 or float64; values are computed in
float64 and gradients returned in the table's dtype. Each costs O(N log N) for N values.

What a table declares
---------------------
CS and D² bucket the values over ``bounds = (lo, hi)``, and BL measures the table about the centre of
its bounds, its zero level: shifting a table and its bounds together changes no measure. A table may
declare its bounds, its kind of AC (``periodic``) and its band limit (``band_limit``, one of
:data:`BAND_LIMITS`): a :class:`~stabnoise.Table` (a table read from a file) and a stabilization result
do. Every measure takes them from
the table when the call does not give them (explicit arguments win), else :data:`DEFAULT_BOUNDS` (the
value range of stabnoise's default tables) and the paper's aperiodic AC. Values outside the bounds are
an error, never clamped.

References
----------
.. [1] J.-C. Yoon and I.-K. Lee, "Stabilized Noise", Eurographics 2007 (short papers).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import Any, Literal, overload

import numpy as np

from . import filters
from ._validation import (
    BAND_LIMITS,
    DEFAULT_BOUNDS,
    MAX_VALUE,
    InputError,
    check_band_limit,
    check_bounds,
    check_periodic,
    check_real,
    check_within_bounds,
    describe,
)
from .table import as_table

__all__ = [
    "BAND_LIMITS",
    "DEFAULT_AC_SMOOTHING",
    "DEFAULT_BOUNDS",
    "Measures",
    "ac",
    "autocorrelation",
    "bl",
    "bucket_count",
    "check_band_limit",
    "check_periodic",
    "chi_squared",
    "cs",
    "expected_terms",
    "measure",
]

#: Default ε of the smoothed absolute value ``sqrt(r² + ε²) - ε`` used by ``ac(..., gradient=True)``.
#: Each |autocorrelation| moves by at most ε, and a lag with ``|r| >> ε`` keeps its exact slope ±1.
DEFAULT_AC_SMOOTHING = 1e-6
#: Smallest and largest ε accepted (see :func:`ac`).
AC_SMOOTHING_RANGE = (1e-150, 1.0)

#: The paper's rule of thumb: at least five values per bucket, so K = N / 5.
VALUES_PER_BUCKET = 5

#: Centred tables whose largest magnitude lies outside this range are rescaled by a power of two (exact)
#: before their autocorrelation: its squared sums would underflow or overflow (AC is scale-invariant).
_SAFE_MAGNITUDE = (2.0**-200, 2.0**200)

#: Bounds a measure is given (``(lo, hi)``, or None: the table's own); a measure with its gradient (table-shaped).
_Bounds = Sequence[float] | None
_Gradient = tuple[float, np.ndarray]


@dataclasses.dataclass(frozen=True)
class Measures:
    """The measures of one table.

    Attributes
    ----------
    cs : float
        Smoothed chi-squared uniformity term (eq. 2); 0 for a perfectly uniform histogram.
    ac : float
        Sum of absolute autocorrelations over all non-zero offsets (eq. 5); at least 1.
    bl : float
        Energy of the table's low band (eq. 6) for :attr:`band_limit`; 0 when band-limited.
    d2 : float
        Plain chi-squared statistic with hard buckets (eq. 1).
    p_value : float
        Probability of a D² at least this large for a uniform random table (K - 1 degrees of freedom).
    buckets : int
        Number of buckets K used for CS and D².
    bounds : tuple of float
        Value bounds the buckets span.
    periodic : bool
        Whether AC is circular (True) or zero-padded (False, the paper's).
    band_limit : str
        The band limit BL measures (one of :data:`BAND_LIMITS`).
    """

    cs: float
    ac: float
    bl: float
    d2: float
    p_value: float
    buckets: int
    bounds: tuple[float, float]
    periodic: bool
    band_limit: str = "separable"

    @property
    def ac_kind(self) -> str:
        """``"periodic"`` or ``"aperiodic"``: which AC :attr:`ac` is."""
        return "periodic" if self.periodic else "aperiodic"

    def as_dict(self) -> dict[str, Any]:
        """The five measures as a plain dict, each with the kind it is of.

        ``cs, ac, ac_kind, bl, band_limit, d2, p_value``: a number is never separated from its kind.
        """
        return {
            "cs": self.cs,
            "ac": self.ac,
            "ac_kind": self.ac_kind,
            "bl": self.bl,
            "band_limit": self.band_limit,
            "d2": self.d2,
            "p_value": self.p_value,
        }


def _resolve(
    table: Any, bounds: object = None, periodic: object = None, band_limit: object = None
) -> tuple[np.ndarray, tuple[float, float], bool, str]:
    """The values of `table` (a :class:`~stabnoise.Table` or an array), and its bounds, AC kind and band limit.

    Each is the argument when given, else what the table declares, else the default
    (:meth:`stabnoise.Table.resolve`).
    """
    declared = as_table(table)
    return (declared.values, *declared.resolve(bounds, periodic, band_limit))


def bucket_count(table_size: int, buckets: object = None) -> int:
    """Number of buckets K: `buckets` if given, else ``table_size // 5`` (at least 1)."""
    if buckets is None:
        return max(1, table_size // VALUES_PER_BUCKET)
    if isinstance(buckets, bool) or not isinstance(buckets, (int, np.integer)):
        raise InputError(f"buckets must be a whole number from 1 to the table size; got {describe(buckets)}")
    if not 1 <= buckets <= table_size:
        raise InputError(f"buckets must be from 1 to the table size {table_size}; got {buckets}")
    return int(buckets)


def _bucket_positions(x: np.ndarray, bounds: Sequence[float], buckets: int) -> np.ndarray:
    """Positions of the values in bucket units, 0 at `lo` and K at `hi`; refuses values outside."""
    check_within_bounds(x, bounds)
    lo, hi = bounds
    return (x.astype(np.float64).ravel() - lo) * (buckets / (hi - lo))


@overload
def cs(table: Any, *, bounds: _Bounds = ..., buckets: int | None = ..., gradient: Literal[False] = ...) -> float: ...
@overload
def cs(table: Any, *, bounds: _Bounds = ..., buckets: int | None = ..., gradient: Literal[True]) -> _Gradient: ...
def cs(table: Any, *, bounds: _Bounds = None, buckets: int | None = None, gradient: bool = False) -> float | _Gradient:
    """Smoothed chi-squared uniformity term CS (Yoon & Lee eq. 2).

    .. math:: CS(X) = \\sum_{j=1}^{K} \\Big(\\sum_i \\phi_j(x_i) - N/K\\Big)^2

    (the paper prints ``K/N``; the expected count per bucket is ``N/K``).

    Parameters
    ----------
    table : array_like of 1 to 4 dimensions
        Table of values inside `bounds`.
    bounds : (float, float), optional
        Value range the K equal buckets span; see the module notes for the default.
    buckets : int, optional
        Number of buckets K; default ``N // 5`` (the paper's five-per-bucket rule).
    gradient : bool
        Also return the gradient with respect to every table value.

    Returns
    -------
    value : float
    grad : ndarray, only if `gradient`
        Same shape and dtype as the table.

    Notes
    -----
    The smooth bucket kernel, in bucket units ``t`` from the bucket centre, is the boxcar with its
    edges rounded by quadratic ramps one bucket wide:

    .. math:: \\phi(t) = 1 - 2t^2 \\ (|t| \\le 1/2), \\quad 2(1-|t|)^2 \\ (1/2 \\le |t| \\le 1)

    It is C¹, touches two buckets and is a partition of unity, so every value counts exactly once. Weight
    that would fall outside the first or last bucket is reflected back into it, which keeps the expected
    count of every bucket at N/K for uniformly distributed values. For N values uniform in the bounds,
    ``E[CS] = N (1 - 1/K) (23/30)``; an exactly uniform table (the uniform quantiles) has CS near 0.
    """
    x, bounds, _, _ = _resolve(table, bounds)
    k = bucket_count(x.size, buckets)
    counts, left, right, slope = soft_bucket_counts(x, bounds, k)
    excess = counts - x.size / k
    # numpy's own sum, not a BLAS dot product: its order of summation does not depend on the number
    # of BLAS threads (OpenBLAS splits long dot products between threads), so neither does CS
    value = float(np.sum(excess * excess))
    if not gradient:
        return value
    grad = 2.0 * (excess[right] - excess[left]) * slope
    return value, grad.reshape(x.shape).astype(x.dtype, copy=False)


def soft_bucket_counts(x: np.ndarray, bounds: Sequence[float], buckets: int) -> tuple[np.ndarray, ...]:
    """Smooth bucket counts of CS and their sparse derivative.

    Every value lands in two neighbouring buckets, ``left`` and ``right``; moving it up by ``dx`` moves
    ``slope * dx`` of its weight from the left bucket to the right one.

    Returns
    -------
    counts : (K,) ndarray
    left, right : (N,) int ndarray
        Bucket indices of every value (equal at the outer edges, where the weight is reflected).
    slope : (N,) ndarray
    """
    u = _bucket_positions(x, bounds, buckets) - 0.5
    left = np.floor(u)
    t = u - left  # distance from the centre of the left bucket, in [0, 1)
    left = left.astype(np.int64)
    w_left = np.where(t <= 0.5, 1.0 - 2.0 * t * t, 2.0 * (1.0 - t) ** 2)
    right = np.clip(left + 1, 0, buckets - 1)  # reflection: bucket K folds into bucket K-1
    left = np.clip(left, 0, buckets - 1)  # and bucket -1 into bucket 0
    counts = np.bincount(left, w_left, minlength=buckets) + np.bincount(right, 1.0 - w_left, minlength=buckets)
    # d w_left / du = -4 min(t, 1-t); the right bucket gains what the left one loses.
    slope = 4.0 * np.minimum(t, 1.0 - t) * (buckets / (bounds[1] - bounds[0]))
    return counts, left, right, slope


def chi_squared(table: Any, *, bounds: _Bounds = None, buckets: int | None = None) -> tuple[float, float]:
    """Plain chi-squared statistic D² (eq. 1) with K hard buckets, and its p-value.

    .. math:: D^2 = \\sum_j (m_j - N/K)^2 / (N/K)

    Returns
    -------
    d2 : float
    p_value : float
        ``P(chi2(K-1) >= D²)``, the chi-squared survival function (:func:`scipy.special.chdtrc`,
        which ``scipy.stats.chi2.sf`` also evaluates); for K = 1 it is 1.
    """
    x, bounds, _, _ = _resolve(table, bounds)
    k = bucket_count(x.size, buckets)
    u = _bucket_positions(x, bounds, k)
    counts = np.bincount(np.minimum(u.astype(np.int64), k - 1), minlength=k)
    expected = x.size / k
    d2 = float(np.sum((counts - expected) ** 2) / expected)
    import scipy.special  # a tenth of a second to import: only the p-value needs it

    p_value = float(scipy.special.chdtrc(k - 1, d2)) if k > 1 else 1.0
    return d2, p_value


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


@overload
def bl(table: Any, *, bounds: _Bounds = ..., band_limit: str | None = ..., gradient: Literal[False] = ...) -> float: ...
@overload
def bl(table: Any, *, bounds: _Bounds = ..., band_limit: str | None = ..., gradient: Literal[True]) -> _Gradient: ...
def bl(
    table: Any, *, bounds: _Bounds = None, band_limit: str | None = None, gradient: bool = False
) -> float | _Gradient:
    """Band-limitation term BL (Yoon & Lee eq. 6): the energy of the table's low band.

    Parameters
    ----------
    table : array_like of 1 to 4 dimensions
    bounds : (float, float), optional
        BL is measured about their centre ``c``. The low band holds a constant (the mean) almost
        unchanged, so without it a table in [0, 1] would count its offset 0.5 as low band and BL would
        depend on where the bounds sit. Default: the table's declared bounds, else
        :data:`DEFAULT_BOUNDS`; for bounds centred on 0 the separable BL is the paper's ``||X↓↑||²``.
    band_limit : {"separable", "radial"}, optional
        Default: the table's declared band limit, else ``"separable"``.

        ``"separable"``: ``||(X - c)↓↑||²``, the energy the wavelet pyramid of Cook & DeRose removes
        (its filters act along each axis in turn, so its low band is a square).

        ``"radial"``: ``(1/N) sum_f L(|f|) |Y(f)|²`` with ``Y`` the DFT of ``X - c``, ``N`` the table
        size and ``L(|f|)`` the half-band response of the same analysis filter evaluated at the radius
        of every frequency (:func:`stabnoise.filters.radial_half_band_response`): the energy under a
        round low band, ``||M(X - c)||²`` for the spectral weight ``M = sqrt(L(|f|))``. ``L`` is the
        share of power at a frequency that downsampling keeps, so this is the energy a radially
        symmetric downsampling would keep. A white table has the separable expected BL in 1D, about
        4/5 of it in 2D and a little over half in 3D (:func:`expected_terms`). BL is 0 only for tables
        whose energy lies wholly at ``|f| >= 1/2``: a filter, unlike X↓↑ (which discards half the
        samples), has no large null space. In 1D both measure the same band, up to the definition (an
        energy share against the down-up energy, and the filter's half-sample phase); both are accepted.
    gradient : bool
        Also return the gradient ``2 MᵀM (X - c)``, for the down-up operator M (separable) or the
        spectral weight ``sqrt(L(|f|))`` (radial, :func:`stabnoise.filters.radial_low_band`).

    Returns
    -------
    value : float
        Separable: 0 exactly for ``X - c`` in the range of
        :func:`stabnoise.filters.band_limit_projection`.
    grad : ndarray, only if `gradient`
    """
    x, bounds, _, band_limit = _resolve(table, bounds, band_limit=band_limit)
    centred = _about_centre(x.astype(np.float64), bounds)
    low = filters.radial_low_band(centred) if band_limit == "radial" else filters.down_up(centred)
    with np.errstate(over="ignore"):  # beyond the float64 range BL is inf, as it should be
        value = float(np.sum(low * low))
    if not gradient:
        return value
    adjoint = filters.radial_low_band if band_limit == "radial" else filters.down_up_adjoint  # radial: symmetric
    return value, (2.0 * adjoint(low)).astype(x.dtype, copy=False)


def _rfft_multiplicity(shape: Sequence[int]) -> np.ndarray:
    """How many frequencies of the full grid every rfftn entry stands for (1 or 2), last-axis shaped."""
    n = shape[-1]
    counts = np.full(n // 2 + 1, 2.0)
    counts[0] = counts[-1] = 1.0  # frequency 0 and the Nyquist frequency n/2 (n even) have no mirror
    return counts


def _about_centre(x: np.ndarray, bounds: Sequence[float]) -> np.ndarray:
    """`x` minus the centre of `bounds` (untouched when the bounds are centred on 0)."""
    centre = (bounds[0] + bounds[1]) / 2.0
    return x - centre if centre else x


def measure(
    table: Any,
    *,
    bounds: _Bounds = None,
    periodic: bool | None = None,
    buckets: int | None = None,
    band_limit: str | None = None,
) -> Measures:
    """All measures of a table in one call.

    Parameters
    ----------
    table : array_like, Table or StabilizationResult
        The table (1D to 4D, even sizes, finite values inside the bounds). A :class:`~stabnoise.Table`
        (a table read from a file) or a stabilization result lends what it declares: its bounds, its
        kind of AC and its band limit.
    bounds : (float, float), optional
        Value bounds for CS, D² and BL; default: the table's declared bounds, else
        :data:`DEFAULT_BOUNDS`.
    periodic : bool, optional
        Circular (True) or zero-padded (False, the paper's) autocorrelation for AC; default: the
        table's declared kind, else False.
    buckets : int, optional
        Number of buckets K; default ``N // 5``.
    band_limit : str, optional
        One of :data:`BAND_LIMITS`; default: the table's declared band limit, else ``"separable"``.

    Returns
    -------
    Measures
    """
    x, bounds, periodic, band_limit = _resolve(table, bounds, periodic, band_limit)
    k = bucket_count(x.size, buckets)
    d2, p_value = chi_squared(x, bounds=bounds, buckets=k)
    return Measures(
        cs=cs(x, bounds=bounds, buckets=k),
        ac=ac(x, periodic=periodic),
        bl=bl(x, bounds=bounds, band_limit=band_limit),
        d2=d2,
        p_value=p_value,
        buckets=k,
        bounds=bounds,
        periodic=periodic,
        band_limit=band_limit,
    )


def expected_terms(
    shape: Sequence[int],
    *,
    bounds: Sequence[float] = DEFAULT_BOUNDS,
    periodic: bool = False,
    buckets: int | None = None,
    band_limit: str = "separable",
) -> tuple[float, float, float]:
    """Expected CS, AC and BL of a table of independent values uniform in `bounds`.

    These are the scales that make the terms comparable across sizes (a normalized term is 1 for a
    plain random table).

    Returns
    -------
    cs, ac, bl : float

    Notes
    -----
    - CS: exactly ``N (1 - 1/K) 23/30`` for the smooth bucket kernel (see :func:`cs`).
    - BL: exactly ``σ² tr(MᵀM)`` with ``σ²`` the variance of the uniform distribution and ``M`` the
      down-up operator (a product over the axes); BL is measured about the centre of the bounds, which
      is the distribution's mean, so the mean adds nothing. Radial: exactly ``σ² sum_f L(|f|)``, as
      every DFT coefficient of independent values of variance ``σ²`` (frequency 0 included, the mean
      being the centre) has ``E|Y(f)|² = N σ²``.
    - AC: the large-N value. The autocorrelation at an offset covering ``P_k`` pairs of values is close
      to normal with standard deviation ``sqrt(P_k) / N``, so ``E|autoc(k)| = sqrt(2/π) sqrt(P_k) / N``,
      summed over the offsets ``k != 0``; ``P_k = N`` for every circular offset, and
      ``prod_i (n_i - |k_i|)`` without wrapping. Within 2% of Monte Carlo means from 1D 128 to 3D 16³.
    """
    shape = tuple(int(n) for n in shape)
    lo, hi = check_bounds(bounds, within=MAX_VALUE)
    size = int(np.prod(shape))
    k = bucket_count(size, buckets)
    expected_cs = size * (1.0 - 1.0 / k) * 23.0 / 30.0
    if periodic:
        pair_root_sum = (size - 1) * np.sqrt(size)
    else:
        per_axis = [np.sqrt(n - np.abs(np.arange(-(n - 1), n))) for n in shape]
        pair_root_sum = float(np.prod([axis.sum() for axis in per_axis])) - np.sqrt(size)
    expected_ac = float(np.sqrt(2.0 / np.pi) * pair_root_sum / size)
    variance = (hi - lo) ** 2 / 12.0
    if check_band_limit(band_limit) == "radial":
        response = filters.radial_half_band_response(shape)
        return expected_cs, expected_ac, variance * float(np.sum(_rfft_multiplicity(shape) * response))
    trace = 1.0
    for n in shape:
        matrix = filters.upsample(filters.downsample(np.eye(n), axis=0), axis=0)
        trace *= float(np.sum(matrix * matrix))
    expected_bl = variance * trace
    return expected_cs, expected_ac, expected_bl
