"""The wavelet-noise filters of Cook & DeRose (2005): periodic down- and up-sampling.

These filters define the band-limitation term BL of the stabilizer (``BL = ||X↓↑||²``), its exact
projection, and the wavelet-noise baseline. Everything is periodic, so every axis must have an even size.

- :func:`downsample` / :func:`upsample` along one axis, and their adjoints (transposes), which the
  gradient of BL needs.
- :func:`down_up` — the separable operator X↓↑ (downsample then upsample along every axis in turn) —
  and :func:`down_up_adjoint`.
- :func:`band_limit_projection` — the orthogonal projection onto the tables with X↓↑ = 0.
- :func:`half_band_response` along one axis, and :func:`radial_half_band_response`, the same response
  evaluated at the radius of every frequency of a 1D to 4D grid (the radial band limit).

Downsampling is a circular correlation with the 32 analysis taps followed by decimation; it is done with
FFTs, so every operator here costs O(N log N) for a table of N values (the projection, a dense product
with one small matrix per axis, costs O(N·n) for axes of length n).

References
----------
.. [1] R. L. Cook and T. DeRose, "Wavelet noise", ACM SIGGRAPH 2005, pp. 803-811 (Appendix 1).
"""

from __future__ import annotations

import functools
import numbers
from typing import TYPE_CHECKING

import numpy as np

from ._validation import MAX_VALUE, SUPPORTED_DIMS, InputError, check_table_values, describe

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = [
    "ANALYSIS_COEFFS",
    "REFINEMENT_COEFFS",
    "band_limit_projection",
    "down_up",
    "down_up_adjoint",
    "downsample",
    "half_band_response",
    "downsample_adjoint",
    "radial_half_band_response",
    "radial_low_band",
    "upsample",
    "upsample_adjoint",
]

#: Analysis (downsampling) filter taps a_{-16} ... a_{15}, exactly as printed by Cook & DeRose,
#: including the slight asymmetry 0.003545 / 0.003546.
ANALYSIS_COEFFS = np.array(
    [
        0.000334,
        -0.001528,
        0.000410,
        0.003545,
        -0.000938,
        -0.008233,
        0.002172,
        0.019120,
        -0.005040,
        -0.044412,
        0.011655,
        0.103311,
        -0.025936,
        -0.243780,
        0.033979,
        0.655340,
        0.655340,
        0.033979,
        -0.243780,
        -0.025936,
        0.103311,
        0.011655,
        -0.044412,
        -0.005040,
        0.019120,
        0.002172,
        -0.008233,
        -0.000938,
        0.003546,
        0.000410,
        -0.001528,
        0.000334,
    ]
)
_ANALYSIS_RADIUS = 16  # a[k] is ANALYSIS_COEFFS[k + 16]

#: Refinement (upsampling) filter of the quadratic B-spline: p_{-2}, p_{-1}, p_0, p_1.
REFINEMENT_COEFFS = np.array([0.25, 0.75, 0.75, 0.25])


def _check_axis_length(x: np.ndarray, axis: int) -> int:
    n = x.shape[axis]
    if n < 2 or n % 2:
        raise InputError(f"axis {axis} has length {n}; the wavelet filters need an even length >= 2")
    return n


def _checked(x: ArrayLike, *, even: bool = False) -> np.ndarray:
    """The check of every public filter's input.

    A finite real array of 1 to 4 dimensions (float32 kept, other dtypes as float64), of even sizes on
    every axis with `even`, with values within ±:data:`~stabnoise._validation.MAX_VALUE` (1e100), so
    that the FFTs' sums of up to 2**31 of them stay finite.
    """
    x = check_table_values(x, name="x", even=even)
    top = max(-float(x.min()), float(x.max()))
    if top > MAX_VALUE:
        raise InputError(
            f"x holds a value of magnitude {top:.3g}; at most {MAX_VALUE:g} is allowed (the filters "
            f"sum up to 2**31 values)"
        )
    return x


def _along(x: ArrayLike, axis: int, *, even: bool = True) -> tuple[np.ndarray, int]:
    """`x` checked and `axis` as one of its axes (a non-negative int), of even length with `even`."""
    x = _checked(x)
    if isinstance(axis, (bool, np.bool_)) or not isinstance(axis, numbers.Integral) or not -x.ndim <= axis < x.ndim:
        raise InputError(
            f"axis must be a whole number from {-x.ndim} to {x.ndim - 1} (x has {x.ndim} "
            f"dimensions); got {describe(axis)}"
        )
    axis = int(axis) % x.ndim
    if even:
        _check_axis_length(x, axis)
    return x, axis


def _wrapped_taps(n: int) -> np.ndarray:
    """The analysis taps wrapped onto a periodic axis of length n (taps fold when n < 32)."""
    kernel = np.zeros(n)
    offsets = np.arange(ANALYSIS_COEFFS.size) - _ANALYSIS_RADIUS
    np.add.at(kernel, offsets % n, ANALYSIS_COEFFS)
    return kernel


@functools.lru_cache(maxsize=32)
def _analysis_spectrum(n: int) -> np.ndarray:
    """Rfft of the wrapped analysis taps on a periodic axis of length n."""
    import scipy.fft  # on first use: most of the package's import time

    spectrum = scipy.fft.rfft(_wrapped_taps(n))
    spectrum.setflags(write=False)
    return spectrum


@functools.lru_cache(maxsize=16)
def half_band_response(n: int) -> np.ndarray:
    """Half-band response ``L(ω) = |a(ω)|² / (|a(ω)|² + |a(ω+π)|²)`` of the analysis filter at n points.

    Entry ``k`` is the frequency ``k / n`` cycles per sample (FFT order, n even). ``L(ω) + L(ω+π) = 1``:
    the share of power at ω that downsampling keeps; the band-limited tables (X↓↑ = 0) have power
    ``1 - L`` on average along each axis.
    """
    if n < 2 or n % 2:
        raise InputError(f"n must be an even length >= 2; got {n!r}")
    power = np.abs(np.fft.fft(_wrapped_taps(n))) ** 2
    response = power / (power + np.roll(power, n // 2))
    response.setflags(write=False)
    return response


#: Points of the 1D half-band response that :func:`radial_half_band_response` interpolates: fine enough
#: that linear interpolation is exact to about 1e-6 (the response is smooth, with no tap folding).
RADIAL_RESPONSE_POINTS = 4096


@functools.lru_cache(maxsize=16)
def radial_half_band_response(shape: tuple[int, ...], radius_scale: float = 1.0) -> np.ndarray:
    """The half-band response at the radius of every frequency of a periodic grid: ``L(|f|)``.

    Parameters
    ----------
    shape : tuple of int
        Grid shape (1 to 4 even sizes); the frequencies are ``k_i / n_i`` cycles per sample.
    radius_scale : float
        The response at ``|f| / radius_scale`` instead: a round low band `radius_scale` times as wide
        (the stabilizer's target widens it to the separable band's volume). Default 1, the measure's.

    Returns
    -------
    (n_1, ..., n_d // 2 + 1) ndarray
        ``L(|f|)`` on the rfftn grid of `shape` (the last axis holds the frequencies 0 .. 1/2), read-only.

    Notes
    -----
    ``L`` is :func:`half_band_response` along one axis, interpolated linearly at ``r = |f|`` from
    :data:`RADIAL_RESPONSE_POINTS` points between 0 and 1/2. Beyond the Nyquist radius 1/2 (the corners
    of the square of frequencies) it is 0: the 1D response falls to 0 at 1/2 (1e-12 with the printed
    taps), so the radial one stays continuous and every frequency with ``|f| >= 1/2`` lies wholly in the
    high band. Along an axis ``L(|f|)`` is the 1D response; in 1D it *is* the 1D response.
    """
    shape = tuple(int(n) for n in shape)
    if len(shape) not in SUPPORTED_DIMS or any(n < 2 or n % 2 for n in shape):
        dims = f"{min(SUPPORTED_DIMS)} to {max(SUPPORTED_DIMS)}"
        raise InputError(f"shape must have {dims} even sizes >= 2; got {shape!r}")
    axes = [np.fft.fftfreq(n) for n in shape[:-1]] + [np.fft.rfftfreq(shape[-1])]
    squared = sum(np.square(f).reshape([-1 if i == j else 1 for j in range(len(shape))]) for i, f in enumerate(axes))
    points = RADIAL_RESPONSE_POINTS
    profile = half_band_response(points)[: points // 2 + 1]
    radius = np.sqrt(squared) / radius_scale
    response = np.interp(radius, np.arange(points // 2 + 1) / points, profile, right=0.0)
    response.setflags(write=False)
    return response


def radial_low_band(x: ArrayLike) -> np.ndarray:
    """The radial low band of a periodic table: its spectrum weighted by ``sqrt(L(|f|))``.

    The operator is symmetric (a real, even weight on the spectrum), and ``||radial_low_band(X)||²`` is
    the radial band-limitation term: ``(1/N) sum_f L(|f|) |X̂(f)|²`` by Parseval. Float64 inside;
    returns the input's dtype.
    """
    import scipy.fft  # on first use: most of the package's import time

    x = _checked(x, even=True)
    axes = tuple(range(x.ndim))
    weight = np.sqrt(radial_half_band_response(x.shape))
    spectrum = scipy.fft.rfftn(x.astype(np.float64, copy=False), axes=axes, workers=-1)
    low = scipy.fft.irfftn(spectrum * weight, s=x.shape, axes=axes, workers=-1, overwrite_x=True)
    return low.astype(x.dtype, copy=False)


def _spectrum_along(n: int, axis: int, ndim: int) -> np.ndarray:
    shape = [1] * ndim
    shape[axis] = n // 2 + 1
    return _analysis_spectrum(n).reshape(shape)


def downsample(x: ArrayLike, axis: int = -1) -> np.ndarray:
    """Periodic wavelet downsampling along one axis, halving its length.

    ``to[i] = sum_{k=2i-16}^{2i+15} a[k-2i] * from[k mod n]`` (Cook & DeRose's loop with the exclusive
    upper bound; the printed ``<=`` reads one tap past the filter).

    Parameters
    ----------
    x : ndarray
        Input array; ``x.shape[axis]`` must be even.
    axis : int
        Axis to downsample.

    Returns
    -------
    ndarray
        Array of the same dtype with ``shape[axis]`` halved.
    """
    return _downsample(*_along(x, axis))


def _downsample(x: np.ndarray, axis: int) -> np.ndarray:
    import scipy.fft  # on first use: most of the package's import time

    n = x.shape[axis]
    # c[k] = sum_d a[d] x[k + d] is a circular correlation: conj of the kernel spectrum.
    spectrum = scipy.fft.rfft(x, axis=axis, workers=-1) * np.conj(_spectrum_along(n, axis, x.ndim))
    # Keeping every other sample folds the spectrum: Y[k] = (C[k] + C[k + n/2]) / 2, and for a real
    # signal C[k + n/2] = conj(C[n/2 - k]); the inverse transform then runs at half length.
    half = n // 2
    low = np.take(spectrum, np.arange(half // 2 + 1), axis=axis)
    high = np.conj(np.take(spectrum, half - np.arange(half // 2 + 1), axis=axis))
    return scipy.fft.irfft((low + high) / 2, n=half, axis=axis, workers=-1).astype(x.dtype, copy=False)


def downsample_adjoint(y: ArrayLike, axis: int = -1) -> np.ndarray:
    """Transpose of :func:`downsample`: doubles the length of `axis`."""
    return _downsample_adjoint(*_along(y, axis, even=False))


def _downsample_adjoint(y: np.ndarray, axis: int) -> np.ndarray:
    import scipy.fft  # on first use: most of the package's import time

    n = 2 * y.shape[axis]
    shape = list(y.shape)
    shape[axis] = n
    spread = np.zeros(shape, dtype=y.dtype)
    index = [slice(None)] * y.ndim
    index[axis] = slice(0, None, 2)
    spread[tuple(index)] = y
    # The transpose of a correlation is the convolution with the same kernel.
    spectrum = scipy.fft.rfft(spread, axis=axis, workers=-1) * _spectrum_along(n, axis, y.ndim)
    return scipy.fft.irfft(spectrum, n=n, axis=axis, workers=-1).astype(y.dtype, copy=False)


def upsample(x: ArrayLike, axis: int = -1) -> np.ndarray:
    """Periodic quadratic B-spline upsampling along one axis, doubling its length.

    ``to[2m] = 3/4 from[m] + 1/4 from[m+1]`` and ``to[2m+1] = 1/4 from[m] + 3/4 from[m+1]``,
    indices modulo the input length.
    """
    return _upsample(*_along(x, axis, even=False))


def _upsample(x: np.ndarray, axis: int) -> np.ndarray:
    following = np.roll(x, -1, axis=axis)
    shape = list(x.shape)
    shape[axis] *= 2
    out = np.empty(shape, dtype=x.dtype)
    even = [slice(None)] * x.ndim
    odd = list(even)
    even[axis], odd[axis] = slice(0, None, 2), slice(1, None, 2)
    out[tuple(even)] = 0.75 * x + 0.25 * following
    out[tuple(odd)] = 0.25 * x + 0.75 * following
    return out


def upsample_adjoint(y: ArrayLike, axis: int = -1) -> np.ndarray:
    """Transpose of :func:`upsample`: halves the length of `axis` (which must be even)."""
    return _upsample_adjoint(*_along(y, axis))


def _upsample_adjoint(y: np.ndarray, axis: int) -> np.ndarray:
    y = np.moveaxis(y, axis, -1)
    even, odd = y[..., 0::2], y[..., 1::2]
    # from[m] feeds to[2m], to[2m+1] (weights 3/4, 1/4) and to[2m-2], to[2m-1] (weights 1/4, 3/4).
    out = 0.75 * even + 0.25 * odd + np.roll(0.25 * even + 0.75 * odd, 1, axis=-1)
    return np.moveaxis(out.astype(y.dtype, copy=False), -1, axis)


def down_up(x: ArrayLike) -> np.ndarray:
    """The separable down-up operator X↓↑: downsample then upsample along every axis.

    ``X - X↓↑`` is Cook & DeRose's band-limited noise tile; ``||X↓↑||²`` is the stabilizer's BL term.
    The operator is the Kronecker product of the per-axis ``U_i D_i``, which equals ``(⊗U_i)(⊗D_i)``:
    downsampling every axis first keeps each following FFT on a halved array.
    """
    out = _checked(x, even=True)
    for axis in range(out.ndim):
        out = _downsample(out, axis)
    for axis in range(out.ndim):
        out = _upsample(out, axis)
    return out


def down_up_adjoint(x: ArrayLike) -> np.ndarray:
    """Transpose of :func:`down_up`: ``(⊗D_i^T)(⊗U_i^T)``."""
    out = _checked(x, even=True)
    for axis in range(out.ndim):
        out = _upsample_adjoint(out, axis)
    for axis in range(out.ndim):
        out = _downsample_adjoint(out, axis)
    return out


@functools.lru_cache(maxsize=32)
def _row_space_basis(n: int) -> np.ndarray:
    """Orthonormal basis (n, n/2) of the row space of the down-up matrix of one axis.

    The upsampling matrix has full column rank, so the down-up matrix U·D has the row space of D.
    """
    down = _downsample(np.eye(n), 0)  # (n/2, n): the downsampling matrix
    basis, _ = np.linalg.qr(down.T)
    basis.setflags(write=False)
    return basis


def band_limit_projection(x: ArrayLike) -> np.ndarray:
    """Orthogonal projection of a table onto the tables with X↓↑ = 0.

    The down-up operator is a Kronecker product of per-axis matrices ``M_i``, so the tables it maps to
    zero are the orthogonal complement of the tensor product of their row spaces, and the projection is
    ``X - (R_1 ⊗ ... ⊗ R_d) X`` with ``R_i = Q_i Q_iᵀ`` the projector onto the row space of ``M_i``.
    As with :func:`down_up`, ``⊗(Q_i Q_iᵀ) = (⊗Q_i)(⊗Q_iᵀ)``: every axis is first reduced to its n/2
    coefficients, then expanded back. Exact up to rounding.
    """
    x = _checked(x, even=True)
    low = x.astype(np.float64)
    for axis in range(x.ndim):  # coefficients in the row-space bases, every axis halved
        low = np.moveaxis(np.tensordot(_row_space_basis(x.shape[axis]).T, low, axes=([1], [axis])), 0, axis)
    for axis in range(x.ndim):
        low = np.moveaxis(np.tensordot(_row_space_basis(x.shape[axis]), low, axes=([1], [axis])), 0, axis)
    return (x - low).astype(x.dtype, copy=False)
