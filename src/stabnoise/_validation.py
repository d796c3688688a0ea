"""Input checks shared by every stage.

Each check raises :class:`InputError` (a ``ValueError``) whose message names the parameter, the value it
got and what is allowed, so that a user never sees a traceback from deep inside numpy.
"""

from __future__ import annotations

import importlib
import numbers
import os

import numpy as np

__all__ = [
    "DEFAULT_BOUNDS",
    "InputError",
    "as_generator",
    "available_memory",
    "as_table",
    "check_bounds",
    "check_choice",
    "check_count",
    "check_shape",
    "check_within_bounds",
    "describe",
    "table_and_bounds",
]

#: Table dimensions the measures, the optimizer and the noise support.
SUPPORTED_DIMS = (1, 2, 3, 4)

#: Value bounds used when neither the call nor the table declares any: the range of stabnoise's
#: default tables. This is the one meaning of ``bounds=None`` everywhere (measures, stabilizer, noise,
#: export): the bounds the table declares (a loaded file's or a stabilization result's), else these.
DEFAULT_BOUNDS = (-1.0, 1.0)

#: Largest number of values a table or a grid may hold (2**31, an 8 GiB float32 array).
MAX_SIZE = 2**31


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
        ok = all(
            (isinstance(v, numbers.Real) or np.ndim(v) == 0) and not isinstance(v, (bool, np.bool_)) for v in (lo, hi)
        )
        lo, hi = float(lo), float(hi)
    except (TypeError, ValueError):
        ok = False
    if not ok or not (np.isfinite(lo) and np.isfinite(hi)):
        raise InputError(f"{name} must be a pair of finite numbers (lo, hi); got {describe(bounds)}")
    if not lo < hi:
        raise InputError(f"{name} must satisfy lo < hi; got lo={lo!r}, hi={hi!r}")
    return lo, hi


def check_within_bounds(
    array: np.ndarray, bounds, *, name: str = "table", hint: str = "pass bounds that contain every value"
):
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


def table_and_bounds(
    table, bounds=None, *, name: str = "table", even: bool = True
) -> tuple[np.ndarray, tuple[float, float]]:
    """Split a table-like input into its checked array and its bounds.

    `table` is an array or an object with ``.table`` and ``.bounds`` (a loaded table file, a
    stabilization result). `bounds` given wins; else the declared bounds; else :data:`DEFAULT_BOUNDS`.
    Whether the values lie within the bounds is for the caller to check (:func:`check_within_bounds`):
    they are never clamped.
    """
    declared = None
    if hasattr(table, "table") and hasattr(table, "bounds"):
        table, declared = table.table, table.bounds
    if bounds is None:
        bounds = declared if declared is not None else DEFAULT_BOUNDS
    array = as_table(table, name=name, even=even)
    checked = check_bounds(bounds)
    return array, checked


def check_count(value, *, name: str, minimum: int = 1, maximum: int | None = None) -> int:
    """`value` as an int in ``[minimum, maximum]``; booleans and non-integers are refused."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise InputError(f"{name} must be a whole number; got {describe(value)}")
    if value < minimum or (maximum is not None and value > maximum):
        allowed = f"from {minimum} to {maximum}" if maximum is not None else f"at least {minimum}"
        raise InputError(f"{name} must be a whole number {allowed}; got {value!r}")
    return int(value)


def check_shape(shape, *, name: str = "shape", dims=SUPPORTED_DIMS, even: bool = False) -> tuple[int, ...]:
    """`shape` (an int for one axis, or a sequence of ints) as a tuple with a supported number of axes.

    Sizes must be positive (even and at least 2 with `even`, as the wavelet filters need), and the
    total at most :data:`MAX_SIZE`.
    """
    if isinstance(shape, numbers.Integral) and not isinstance(shape, bool):
        shape = (shape,)
    try:
        sizes = tuple(int(n) for n in shape)
        ok = all(isinstance(n, numbers.Integral) and not isinstance(n, bool) for n in shape)
    except (TypeError, ValueError):
        ok = False
    if ok:
        ok = len(sizes) in dims and min(sizes) >= (2 if even else 1) and not (even and any(n % 2 for n in sizes))
    if not ok:
        need = "even integers >= 2" if even else "positive integers"
        axes = f"{min(dims)} to {max(dims)}" if len(dims) > 1 else f"{dims[0]}"
        raise InputError(f"{name} must be {axes} {need} (one per axis); got {describe(shape)}")
    total = 1
    for n in sizes:
        total *= n
    if total > MAX_SIZE:
        raise InputError(f"{name} {sizes} has {total} values; at most {MAX_SIZE} are allowed")
    return sizes


def available_memory() -> int | None:
    """Bytes of memory the system can give this process now, or None where that cannot be read.

    Linux's ``MemAvailable`` (free memory plus what the kernel can reclaim), else the free physical
    pages that ``os.sysconf`` reports. Size checks compare their estimates with it before any work.
    """
    try:
        with open("/proc/meminfo", encoding="ascii") as meminfo:
            for line in meminfo:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        return os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (AttributeError, ValueError, OSError):
        return None


def import_optional(module: str, message: str, *, error: type[Exception] = ImportError):
    """`module` imported, or `error` with `message`, one line naming the extra that installs it."""
    try:
        # the top-level package first, as the import statement does: a submodule already loaded must not
        # hide that its package cannot be imported
        importlib.import_module(module.partition(".")[0])
        return importlib.import_module(module)
    except ImportError:
        raise error(message) from None
