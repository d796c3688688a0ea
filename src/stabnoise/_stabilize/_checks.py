"""Checks of the stabilizer's arguments: weights, width, limits, shape, memory, buckets, constraints."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any, Literal, overload

import numpy as np

from .. import measures
from .._validation import (
    SUPPORTED_DIMS,
    InputError,
    as_generator,
    available_memory,
    check_table_values,
    check_within_bounds,
    describe,
)
from ..constraints import Constraints
from ._constants import BYTES_PER_LAG, BYTES_PER_VALUE, MAX_WEIGHT, MIN_SIZE, WIDTH_RANGE

if TYPE_CHECKING:
    from ..noise.base import Seed

__all__ = [
    "check_buckets",
    "check_constraints",
    "check_limit",
    "check_memory",
    "check_table_shape",
    "check_weights",
    "check_width",
    "initial_table",
    "is_shape",
    "working_memory",
]


def check_weights(weights: Any) -> tuple[float, float, float]:
    """`weights` as three floats (w_cs, w_ac, w_bl) from 0 to MAX_WEIGHT, not all zero."""
    try:
        if isinstance(weights, (str, bytes)):  # "114" would iterate as (1, 1, 4)
            raise TypeError
        values = tuple(float(w) for w in weights)
    except (TypeError, ValueError):
        values = ()
    if len(values) != 3 or not all(np.isfinite(values)):
        raise InputError(f"weights must be three finite numbers (w_cs, w_ac, w_bl); got {describe(weights)}")
    if min(values) < 0:
        raise InputError(f"weights must not be negative; got {values}")
    if not any(values):
        raise InputError(f"weights must not all be zero; got {values}")
    if max(values) > MAX_WEIGHT:
        raise InputError(
            f"weights {values}: each must be at most {MAX_WEIGHT:g} (beyond, the objective's products and sums "
            f"leave float64's range); scale the three together, only their ratios matter"
        )
    return values


def check_width(bounds: tuple[float, float]) -> tuple[float, float]:
    """`bounds` (checked already) when their width is within WIDTH_RANGE."""
    low, high = WIDTH_RANGE
    with np.errstate(over="ignore"):
        width = bounds[1] - bounds[0]
    if not low <= width <= high:
        raise InputError(
            f"bounds [{bounds[0]:g}, {bounds[1]:g}] have width {width:g}; the stabilizer needs a width from "
            f"{low:g} to {high:g} (rescale the table into such bounds, and back afterwards)"
        )
    return bounds


@overload
def check_limit(value: object, name: str, integer: Literal[True]) -> int | None: ...
@overload
def check_limit(value: object, name: str, integer: Literal[False]) -> float | None: ...
def check_limit(value: object, name: str, integer: bool) -> int | float | None:
    """`value` of `max_iter` or `max_time`: None, or a number (whole when `integer`) greater than 0."""
    if value is None:
        return None
    kinds = (int, np.integer) if integer else (int, float, np.integer, np.floating)
    if isinstance(value, bool) or not isinstance(value, kinds) or not value > 0 or not np.isfinite(float(value)):
        kind = "a whole number" if integer else "a number of seconds"
        raise InputError(f"{name} must be {kind} greater than 0, or None; got {describe(value)}")
    return int(value) if integer else float(value)


def is_shape(value: object) -> bool:
    return isinstance(value, (tuple, list)) and all(
        isinstance(n, (int, np.integer)) and not isinstance(n, bool) for n in value
    )


def check_table_shape(shape: Sequence[int]) -> tuple[int, ...]:
    """`shape` as a tuple of 1 to 4 even sizes of at least MIN_SIZE each."""
    shape = tuple(int(n) for n in shape)
    if len(shape) not in SUPPORTED_DIMS:
        raise InputError(f"shape must have {min(SUPPORTED_DIMS)} to {max(SUPPORTED_DIMS)} sizes; got {shape}")
    if any(n < MIN_SIZE or n % 2 for n in shape):
        raise InputError(f"shape sizes must be even and at least {MIN_SIZE}; got {shape}")
    return shape


def working_memory(shape: Sequence[int], periodic: bool) -> int:
    """Estimated peak bytes of stabilizing a table of `shape` (within a factor of about 1.5)."""
    size = int(np.prod([int(n) for n in shape], dtype=object))
    lag_values = size if periodic else size * 2 ** len(shape)
    return size * BYTES_PER_VALUE + lag_values * BYTES_PER_LAG


def check_memory(shape: Sequence[int], periodic: bool) -> None:
    """Refuse, before allocating anything, a table whose stabilization would not fit in memory."""
    needed, available = working_memory(shape, periodic), available_memory()
    if available is not None and needed > available:
        raise InputError(
            f"a table of shape {tuple(shape)} needs about {needed / 2**30:,.1f} GiB to stabilize; "
            f"{available / 2**30:,.1f} GiB of memory are available"
        )


def initial_table(
    initial_or_shape: Any, rng: Seed, bounds: tuple[float, float], periodic: bool
) -> tuple[np.ndarray, int | None]:
    """The starting table: given, or uniform random in the bounds for a shape. Returns (table, seed)."""
    generator = as_generator(rng)  # checked even when a table is given: a bad rng is a mistake anyway
    if is_shape(initial_or_shape):
        shape = check_table_shape(initial_or_shape)
        check_memory(shape, periodic)
        seed = int(rng) if isinstance(rng, (int, np.integer)) else None
        return generator.uniform(bounds[0], bounds[1], shape), seed
    table = check_table_values(initial_or_shape, name="initial table")
    if min(table.shape) < MIN_SIZE:
        raise InputError(f"initial table sizes must be at least {MIN_SIZE}; got shape {table.shape}")
    check_memory(table.shape, periodic)
    check_within_bounds(table, bounds, name="initial table")
    return table, None


def check_buckets(size: int, buckets: object, w_cs: float) -> int:
    """The number of CS buckets for a table of `size` values; at least 2 when CS weighs."""
    k = measures.bucket_count(size, buckets)
    if w_cs > 0 and k < 2:
        raise InputError(
            f"CS needs at least 2 buckets, and a table of {size} values gets {k} (buckets={buckets!r}; "
            f"default N // {measures.VALUES_PER_BUCKET}): one bucket holds every value, so CS is always 0. "
            f"Give buckets >= 2, a larger table, or weights with w_cs = 0"
        )
    return k


def check_constraints(constraints: object) -> Constraints | None:
    """`constraints` as Constraints, or None when there are none."""
    if isinstance(constraints, dict):
        constraints = Constraints.from_dict(constraints)
    if constraints is not None and not isinstance(constraints, Constraints):
        raise InputError(
            f"constraints must be a stabnoise.constraints.Constraints, its as_dict(), or None; "
            f"got {describe(constraints)}"
        )
    return constraints if constraints is not None and len(constraints) else None
