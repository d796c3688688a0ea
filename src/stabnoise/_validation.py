"""Input checks shared by every stage.

Each check raises :class:`InputError` (a ``ValueError``) whose message names the parameter, the value it
got and what is allowed, so that a user never sees a traceback from deep inside numpy.
"""

from __future__ import annotations

import numbers

import numpy as np

__all__ = [
    "InputError",
    "as_generator",
    "as_table",
    "check_bounds",
    "check_choice",
    "check_within_bounds",
    "describe",
]

#: Table dimensions the measures, the optimizer and the noise support.
SUPPORTED_DIMS = (1, 2, 3)


class InputError(ValueError):
    """A parameter has a value that is not allowed; the message says which and what is."""


def describe(value, limit: int = 60) -> str:
    """Short printable form of a value for an error message."""
    if isinstance(value, np.ndarray):
        return f"array of shape {value.shape} and dtype {value.dtype}"
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def float_dtype(dtype) -> np.dtype:
    """The float dtype we compute in: float32 stays float32, everything else becomes float64."""
    return np.dtype(np.float32) if np.dtype(dtype) == np.float32 else np.dtype(np.float64)


def as_table(table, *, name: str = "table", dims=SUPPORTED_DIMS, even: bool = True) -> np.ndarray:
    """Return `table` as a finite float32/float64 array of a supported dimension and size.

    Parameters
    ----------
    table : array_like
        The table to check.
    name : str
        Parameter name used in error messages.
    dims : tuple of int
        Allowed numbers of dimensions.
    even : bool
        Require an even size (at least 2) along every axis, as the wavelet filters do.
    """
    if np.ma.is_masked(table):  # np.asarray would drop the mask and keep the hidden values
        masked = int(np.ma.count_masked(table))
        raise InputError(f"{name} is a masked array with {masked} masked value(s); a table needs every value")
    try:
        array = np.asarray(table)
    except Exception as error:  # ragged lists and other objects numpy cannot hold
        raise InputError(f"{name} must be a numeric array; got {describe(table)} ({error})") from error
    if array.dtype.kind not in "biuf":
        raise InputError(
            f"{name} must hold real numbers; got dtype {array.dtype} (allowed: integer or float arrays)"
        )
    if array.size == 0:
        raise InputError(f"{name} is empty (shape {array.shape}); a table needs at least 2 values per axis")
    if array.ndim not in dims:
        raise InputError(
            f"{name} has {array.ndim} dimensions (shape {array.shape}); allowed: {', '.join(map(str, dims))}"
        )
    if even:
        odd = [n for n in array.shape if n < 2 or n % 2]
        if odd:
            raise InputError(
                f"{name} has shape {array.shape}; every size must be even and at least 2 "
                f"(the wavelet down/up-sampling halves each axis)"
            )
    array = array.astype(float_dtype(array.dtype), copy=False)
    if not np.all(np.isfinite(array)):
        bad = int(np.size(array) - np.count_nonzero(np.isfinite(array)))
        raise InputError(f"{name} contains {bad} NaN or infinite value(s); all values must be finite")
    return array


def check_bounds(bounds, *, name: str = "bounds") -> tuple[float, float]:
    """Return `bounds` as a pair of finite floats ``(lo, hi)`` with ``lo < hi``."""
    try:
        lo, hi = bounds
        ok = all((isinstance(v, numbers.Real) or np.ndim(v) == 0) and not isinstance(v, (bool, np.bool_)) for v in (lo, hi))
        lo, hi = float(lo), float(hi)
    except (TypeError, ValueError):
        ok = False
    if not ok or not (np.isfinite(lo) and np.isfinite(hi)):
        raise InputError(f"{name} must be a pair of finite numbers (lo, hi); got {describe(bounds)}")
    if not lo < hi:
        raise InputError(f"{name} must satisfy lo < hi; got lo={lo!r}, hi={hi!r}")
    return lo, hi


def check_within_bounds(array: np.ndarray, bounds, *, name: str = "table", hint: str = "pass bounds that contain every value"):
    """Refuse an array with values outside ``bounds = (lo, hi)``: values are never clamped."""
    lo, hi = bounds
    low, high = float(np.min(array)), float(np.max(array))
    if low < lo or high > hi:
        raise InputError(f"{name} values span [{low:.6g}, {high:.6g}], outside bounds [{lo:g}, {hi:g}]; {hint}")


def check_choice(value, choices, *, name: str) -> str:
    """Return `value` if it is one of `choices` (case-insensitive), else raise naming them all."""
    if isinstance(value, str):
        lowered = value.lower()
        for choice in choices:
            if choice == lowered:
                return choice
    raise InputError(f"{name} must be one of {', '.join(map(repr, choices))}; got {describe(value)}")


def as_generator(rng, *, name: str = "rng") -> np.random.Generator:
    """`rng` (None, a non-negative integer seed, a SeedSequence or a Generator) as a Generator (SPEC 7).

    A Generator passed in is used as it is (its state advances); anything else that
    :func:`numpy.random.default_rng` would misread — text, floats, booleans, negative seeds — is refused.
    """
    if isinstance(rng, np.random.Generator):
        return rng
    if rng is None or isinstance(rng, np.random.SeedSequence):
        return np.random.default_rng(rng)
    if isinstance(rng, numbers.Integral) and not isinstance(rng, bool):
        if rng < 0:
            raise InputError(f"{name} must be a seed >= 0 or a numpy.random.Generator; got {rng!r}")
        return np.random.default_rng(int(rng))
    raise InputError(
        f"{name} must be None, an integer seed >= 0 or a numpy.random.Generator; got {describe(rng)}"
    )
