"""Input checks shared by every stage.

Each check raises :class:`InputError` (a ``ValueError``) whose message names the parameter, the value it
got and what is allowed, so that a user never sees a traceback from deep inside numpy.
"""

from __future__ import annotations

import importlib
import math
import numbers
import os
from collections.abc import Sequence
from types import ModuleType
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from numpy.typing import ArrayLike, DTypeLike

__all__ = [
    "BAND_LIMITS",
    "DEFAULT_BOUNDS",
    "InputError",
    "as_generator",
    "available_memory",
    "check_band_limit",
    "check_bounds",
    "check_choice",
    "check_count",
    "check_even_sizes",
    "check_flag",
    "check_periodic",
    "check_real",
    "check_seed",
    "check_shape",
    "check_table_values",
    "check_within_bounds",
    "describe",
]

#: Table dimensions the measures, the optimizer and the noise support.
SUPPORTED_DIMS = (1, 2, 3, 4)

#: Value bounds used when neither the call nor the table declares any: the range of stabnoise's
#: default tables. This is the one meaning of ``bounds=None`` everywhere (measures, stabilizer, noise,
#: export): the bounds the table declares (a loaded file's or a stabilization result's), else these.
DEFAULT_BOUNDS = (-1.0, 1.0)

#: Band limits BL can measure: the separable down-up operator X↓↑ of Cook & DeRose (one filter per axis,
#: the paper's), and the same filter's half-band response made radially symmetric (see
#: :func:`stabnoise.measures.bl`).
BAND_LIMITS = ("separable", "radial")

#: Largest number of values a table or a grid may hold (2**31, an 8 GiB float32 array).
MAX_SIZE = 2**31

#: Largest seed (``rng=`` and ``--seed``): seeds are 64-bit unsigned integers (:func:`check_seed`).
MAX_SEED = 2**64 - 1

#: Largest magnitude of the bounds of a table that is measured or read as noise (``check_bounds(...,
#: within=MAX_VALUE)``). The measures sum squares of up to :data:`MAX_SIZE` values within the bounds (BL,
#: the variance of AC): at 1e100 those sums stay below 1e210, far inside float64 (largest value 1.8e308).
MAX_VALUE = 1e100

#: Largest accepted coordinate magnitude (points of a noise, of a constraint, lattice indices). The lattice
#: index is split off in float64, so the fraction is exact for any float; beyond 2**50 a float64 has less
#: than 1/4 lattice unit of resolution left and the noise would be meaningless, so such points are refused.
MAX_COORDINATE = 2.0**50

#: Largest magnitude of a quantity computed from noise values, in units of what it must resolve: a
#: displacement (lattice cells), an offset added to the values (the width of the noise's range), the
#: argument of a periodic fold (its half-period). A float64 of magnitude 2**42 is spaced 2**-10 units
#: apart, so the noise values' own rounding (a few units in their last place) moves such a quantity by a
#: few thousandths of a cell or of the range; beyond, by visible fractions, and from 2**52 on one step of
#: the float is a whole unit: the results no longer depend on the noise in any meaningful way.
MAX_RESOLVED = 2.0**42


class InputError(ValueError):
    """A parameter has a value that is not allowed; the message says which and what is."""


def describe(value: object, limit: int = 60) -> str:
    """Short printable form of a value for an error message, on one line."""
    if isinstance(value, np.ndarray):
        return f"array of shape {value.shape} and dtype {value.dtype}"
    if isinstance(value, int) and value.bit_length() > 4 * limit:  # printing it could take long, or be refused
        return f"{'-' if value < 0 else ''}an integer of {value.bit_length()} bits"
    try:
        text = " ".join(repr(value).split())  # a sequence holding arrays prints over several lines
    except ValueError:  # it holds an integer of more digits than Python prints
        return f"{type(value).__name__} holding an integer too long to print"
    return text if len(text) <= limit else text[: limit - 3] + "..."


def float_dtype(dtype: DTypeLike) -> np.dtype:
    """The float dtype we compute in: float32 stays float32, everything else becomes float64."""
    return np.dtype(np.float32) if np.dtype(dtype) == np.float32 else np.dtype(np.float64)


def check_table_values(
    table: ArrayLike, *, name: str = "table", dims: Sequence[int] = SUPPORTED_DIMS, even: bool = True
) -> np.ndarray:
    """Return the values of `table` as a finite float32/float64 array of a supported dimension and size.

    Parameters
    ----------
    table : array_like
        The values to check (anything :func:`numpy.asarray` takes, a :class:`~stabnoise.Table` too).
    name : str
        Parameter name used in error messages.
    dims : tuple of int
        Allowed numbers of dimensions.
    even : bool
        Require an even size (at least 2) along every axis, as the wavelet filters do.

    Returns
    -------
    ndarray
        The values, float32 when given in float32, else float64 (not copied when already so).
    """
    if np.ma.is_masked(table):  # np.asarray would drop the mask and keep the hidden values
        masked = int(np.ma.count_masked(table))
        raise InputError(f"{name} is a masked array with {masked} masked value(s); a table needs every value")
    try:
        array = np.asarray(table)
    except Exception as error:  # ragged lists and other objects numpy cannot hold
        raise InputError(f"{name} must be a numeric array; got {describe(table)} ({error})") from error
    if array.dtype.kind not in "iuf":  # booleans too: a mask is not a table of values
        raise InputError(f"{name} must hold real numbers; got dtype {array.dtype} (allowed: integer or float arrays)")
    if array.size == 0:
        raise InputError(f"{name} is empty (shape {array.shape}); a table needs at least 2 values per axis")
    if array.ndim not in dims:
        raise InputError(
            f"{name} has {array.ndim} dimensions (shape {array.shape}); allowed: {', '.join(map(str, dims))}"
        )
    if even:
        check_even_sizes(array.shape, name=name)
    array = array.astype(float_dtype(array.dtype), copy=False)
    if not np.all(np.isfinite(array)):
        bad = int(np.size(array) - np.count_nonzero(np.isfinite(array)))
        raise InputError(f"{name} contains {bad} NaN or infinite value(s); all values must be finite")
    return array


def check_even_sizes(shape: tuple[int, ...], *, name: str = "table") -> None:
    """Refuse a table `shape` with a size that is odd or below 2 (the wavelet filters halve each axis)."""
    if any(n < 2 or n % 2 for n in shape):
        raise InputError(
            f"{name} has shape {shape}; every size must be even and at least 2 "
            f"(the wavelet down/up-sampling halves each axis)"
        )


def check_periodic(periodic: object, *, name: str = "periodic") -> bool:
    """`periodic` (the kind of AC) as a bool: True or False only (:func:`check_flag`)."""
    return check_flag(periodic, name=name)


def check_band_limit(band_limit: object, *, name: str = "band_limit") -> str:
    """`band_limit` as one of :data:`BAND_LIMITS`."""
    return check_choice(band_limit, BAND_LIMITS, name=name)


def check_bounds(bounds: Any, *, name: str = "bounds", within: float | None = None) -> tuple[float, float]:
    """Return `bounds` as a pair of finite floats ``(lo, hi)`` with ``lo < hi`` (and within ``±within``)."""
    try:
        lo, hi = bounds
        ok = all(
            (isinstance(v, numbers.Real) or (isinstance(v, np.ndarray) and v.ndim == 0 and v.dtype.kind in "iuf"))
            and not isinstance(v, (bool, np.bool_))
            for v in (lo, hi)
        )
        lo, hi = float(lo), float(hi)
    except (TypeError, ValueError, OverflowError):
        ok = False
    if not ok or not (np.isfinite(lo) and np.isfinite(hi)):
        raise InputError(f"{name} must be a pair of finite numbers (lo, hi); got {describe(bounds)}")
    if within is not None and max(abs(lo), abs(hi)) > within:
        raise InputError(
            f"{name} ({lo:g}, {hi:g}) must lie within ±{within:g} (the measures and the noise sum squares and "
            f"multiples of the values)"
        )
    if not lo < hi:
        raise InputError(f"{name} must satisfy lo < hi; got lo={lo!r}, hi={hi!r}")
    return lo, hi


def check_within_bounds(
    array: np.ndarray,
    bounds: Sequence[float],
    *,
    name: str = "table",
    hint: str = "pass bounds that contain every value",
) -> None:
    """Refuse an array with values outside ``bounds = (lo, hi)``: values are never clamped."""
    lo, hi = bounds
    low, high = float(np.min(array)), float(np.max(array))
    if low < lo or high > hi:
        raise InputError(f"{name} values span [{low:.6g}, {high:.6g}], outside bounds [{lo:g}, {hi:g}]; {hint}")


def check_flag(value: object, *, name: str) -> bool:
    """`value` as a bool: True or False only (text such as "no" is not read as a truth value)."""
    if not isinstance(value, (bool, np.bool_)):
        raise InputError(f"{name} must be True or False; got {describe(value)}")
    return bool(value)


def check_choice(value: object, choices: Sequence[str], *, name: str) -> str:
    """Return `value` if it is one of `choices` (case-insensitive), else raise naming them all."""
    if isinstance(value, str):
        lowered = value.lower()
        for choice in choices:
            if choice == lowered:
                return choice
    raise InputError(f"{name} must be one of {', '.join(map(repr, choices))}; got {describe(value)}")


def as_generator(rng: object, *, name: str = "rng") -> np.random.Generator:
    """`rng` (None, an integer seed from 0 to :data:`MAX_SEED`, a SeedSequence or a Generator) as a Generator (SPEC 7).

    A Generator passed in is used as it is (its state advances); a seed is checked by :func:`check_seed`;
    anything else that :func:`numpy.random.default_rng` would misread (text, floats, booleans, arrays) is
    refused.
    """
    if isinstance(rng, np.random.Generator):
        return rng
    if rng is None or isinstance(rng, np.random.SeedSequence):
        return np.random.default_rng(rng)
    return np.random.default_rng(check_seed(rng, name=name))


def check_seed(seed: Any, *, name: str = "rng") -> int:
    """`seed` as an int from 0 to :data:`MAX_SEED` (a 64-bit unsigned integer); anything else is refused.

    numpy's SeedSequence would take any integer >= 0 and use all of its bits, but a seed is recorded in
    table metadata, sidecars and reports and given back to ``stabnoise --seed``, which takes this range:
    a larger seed is refused, never reduced.
    """
    if isinstance(seed, (bool, np.bool_)) or not isinstance(seed, numbers.Integral):
        raise InputError(
            f"{name} must be None, an integer seed >= 0 (at most 2**64-1), a numpy.random.SeedSequence or a "
            f"numpy.random.Generator; got {describe(seed)}"
        )
    if not 0 <= seed <= MAX_SEED:  # type: ignore[operator]  # the stubs of numbers.Integral declare no comparison
        raise InputError(
            f"{name} must be a seed >= 0 and at most 2**64-1 (a 64-bit unsigned integer); got {describe(seed)}"
        )
    return int(seed)


def check_real(
    value: Any,
    *,
    name: str,
    low: float | None = None,
    low_open: bool = True,
    high: float | None = None,
    why: str = "",
) -> float:
    """`value` as a finite float, above `low` (or at it unless `low_open`) and at most `high` when given.

    Booleans, text, arrays and complex numbers are refused, as are NaN and infinities; `why` (a clause)
    tells in a refusal where the limits come from.
    """
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real) or not _finite_real(value):
        raise InputError(f"{name} must be a finite number; got {describe(value)}")
    reason = f" ({why})" if why else ""
    if low is not None and (value <= low if low_open else value < low):
        raise InputError(f"{name} must be {'>' if low_open else '>='} {low:.6g}{reason}; got {describe(value)}")
    if high is not None and value > high:  # type: ignore[operator]  # the stubs of numbers.Real declare no comparison
        raise InputError(f"{name} must be at most {high:.6g}{reason}; got {describe(value)}")
    return float(value)


def _finite_real(value: Any) -> bool:
    """Whether a real number is finite as a float64 (an integer beyond the float range is not)."""
    try:
        return math.isfinite(value)
    except OverflowError:
        return False


def check_count(value: Any, *, name: str, minimum: int = 1, maximum: int | None = None) -> int:
    """`value` as an int in ``[minimum, maximum]``; booleans and non-integers are refused."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise InputError(f"{name} must be a whole number; got {describe(value)}")
    if value < minimum or (maximum is not None and value > maximum):  # type: ignore[operator]  # as in check_seed
        allowed = f"from {minimum} to {maximum}" if maximum is not None else f"at least {minimum}"
        raise InputError(f"{name} must be a whole number {allowed}; got {describe(value)}")
    return int(value)


def check_shape(
    shape: Any, *, name: str = "shape", dims: Sequence[int] = SUPPORTED_DIMS, even: bool = False
) -> tuple[int, ...]:
    """`shape` (an int for one axis, or a sequence of ints) as a tuple with a supported number of axes.

    Sizes must be positive (even and at least 2 with `even`, as the wavelet filters need), and the
    total at most :data:`MAX_SIZE`.
    """
    if isinstance(shape, numbers.Integral) and not isinstance(shape, bool):
        shape = (shape,)
    try:
        ok = all(isinstance(n, numbers.Integral) and not isinstance(n, (bool, np.bool_)) for n in shape)
        sizes = tuple(int(n) for n in shape) if ok else ()
    except TypeError:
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
        raise InputError(f"{name} {describe(sizes)} has {describe(total)} values; at most {MAX_SIZE} are allowed")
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


def import_optional(module: str, message: str, *, error: type[Exception] = ImportError) -> ModuleType:
    """`module` imported, or `error` with `message`, one line naming the extra that installs it."""
    try:
        # the top-level package first, as the import statement does: a submodule already loaded must not
        # hide that its package cannot be imported
        importlib.import_module(module.partition(".")[0])
        return importlib.import_module(module)
    except ImportError:
        raise error(message) from None
