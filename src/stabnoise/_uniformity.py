"""Uniformity: the smoothed chi-squared term CS (eq. 2) with its gradient, and the plain D² (eq. 1).

Both count the values in K equal buckets spanning the value bounds: CS with a smooth quadratic bucket
kernel (Fig. 2b), D² with hard buckets and its p-value. Public through :mod:`stabnoise.measures`.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Literal, overload

import numpy as np

from ._measure_inputs import _Bounds, _Gradient, _resolve
from ._validation import InputError, check_within_bounds, describe

__all__ = ["VALUES_PER_BUCKET", "bucket_count", "chi_squared", "cs", "soft_bucket_counts"]

#: The paper's rule of thumb: at least five values per bucket, so K = N / 5.
VALUES_PER_BUCKET = 5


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
        Value range the K equal buckets span; see :mod:`stabnoise.measures` for the default.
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
