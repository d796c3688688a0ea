"""Constraint files: CSV tables of the values a stabilized table must hold.

Format (one header line naming the columns, in any order; names are case-insensitive; lines that
start with ``#`` and blank lines are skipped)::

    kind,x,y,value,gx,gy
    point,12.5,40.25,0.8,,
    point,64,64,-0.6,0,0
    pin,100,20,0.95,,

- ``x``, ``y``, ``z``: coordinates in lattice units; the columns present set the dimension (``x``;
  ``x,y``; ``x,y,z``). Table value ``i`` sits at coordinate ``i`` and the table wraps.
- ``value``: the noise value at the point (``point`` rows), or the table value (``pin`` rows).
- ``gx``, ``gy``, ``gz`` (optional, one per coordinate): the noise gradient at a point; empty cells
  mean none for that row.
- ``kind`` (optional, default ``point``): ``point`` constrains the quadratic B-spline noise at the
  point (:class:`stabnoise.TableNoise`); ``pin`` sets the table value at a lattice index, whose
  coordinates must then be whole numbers from 0 to n - 1 and whose gradient cells must be empty.

Errors name the file and the line.
"""

from __future__ import annotations

import csv
import math
import os
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from .._validation import InputError, check_flag, describe
from ..constraints import AXES, Constraints
from .files import atomic_write

__all__ = ["ROW_KINDS", "load_constraints", "save_constraints"]

#: The kinds of rows a constraint file holds.
ROW_KINDS = ("point", "pin")
_GRADIENTS = tuple(f"g{axis}" for axis in AXES)


def _columns(header: Sequence[str], where: str) -> tuple[dict[str, int], int, bool]:
    names = [name.strip().lower() for name in header]
    allowed = {"kind", "value", *AXES, *_GRADIENTS}
    unknown = [name for name in names if name not in allowed]
    if unknown:
        raise InputError(f"{where}: unknown column {unknown[0]!r}; allowed: kind, x, y, z, value, gx, gy, gz")
    repeated = [name for name in names if names.count(name) > 1]
    if repeated:
        raise InputError(f"{where}: column {repeated[0]!r} appears twice")
    dim = sum(axis in names for axis in AXES)
    if dim == 0 or any(axis not in names for axis in AXES[:dim]):
        raise InputError(f"{where}: the coordinate columns must be x, x,y or x,y,z; got {', '.join(names)}")
    if "value" not in names:
        raise InputError(f"{where}: a column 'value' is needed")
    gradients = [name for name in _GRADIENTS if name in names]
    if gradients and gradients != list(_GRADIENTS[:dim]):
        raise InputError(
            f"{where}: gradient columns must be {', '.join(_GRADIENTS[:dim])} (one per coordinate); "
            f"got {', '.join(gradients)}"
        )
    return {name: names.index(name) for name in names}, dim, bool(gradients)


def _number(text: str, column: str, where: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise InputError(f"{where}: {column} {text!r} is not a number") from None
    if not math.isfinite(value):
        raise InputError(f"{where}: {column} is {text!r}; values must be finite numbers")
    return value


def load_constraints(path: str | os.PathLike[str]) -> Constraints:
    """Read a constraint CSV file (format in the module notes) as :class:`~stabnoise.constraints.Constraints`."""
    if not isinstance(path, (str, os.PathLike)):
        raise TypeError(f"constraints file must be a path (str or os.PathLike); got {describe(path)}")
    path = Path(path)
    if not path.is_file():
        raise InputError(f"constraints file {str(path)!r} does not exist or is not a file")
    try:
        # utf-8-sig: a byte-order mark (what spreadsheet programs write) is read past, as it should be
        with open(path, newline="", encoding="utf-8-sig") as stream:
            lines = [
                (number, row)
                for number, row in enumerate(csv.reader(stream), start=1)
                if row and any(cell.strip() for cell in row) and not row[0].lstrip().startswith("#")
            ]
    except (OSError, UnicodeDecodeError, csv.Error) as error:
        raise InputError(f"constraints file {str(path)!r} cannot be read as CSV: {error}") from None
    if not lines:
        raise InputError(f"constraints file {str(path)!r} is empty; it needs a header line such as x,y,value")
    header_line, header = lines[0]
    columns, dim, with_gradients = _columns(header, f"{path} line {header_line}")
    points, values, gradients, has_gradient, point_labels = [], [], [], [], []
    pins, pin_values, pin_labels = [], [], []
    for number, row in lines[1:]:
        where = f"{path} line {number}"
        if len(row) != len(columns):
            raise InputError(f"{where}: {len(row)} cells; the header names {len(columns)} columns")
        cell = {name: row[index].strip() for name, index in columns.items()}
        kind = cell.get("kind", "point").lower() or "point"
        if kind not in ROW_KINDS:
            raise InputError(f"{where}: kind {cell['kind']!r} must be one of {', '.join(ROW_KINDS)}")
        coords = [_number(cell[axis], axis, where) for axis in AXES[:dim]]
        value = _number(cell["value"], "value", where)
        given = [cell[name] for name in _GRADIENTS[:dim]] if with_gradients else []
        if any(given) and not all(given):
            raise InputError(f"{where}: give all of {', '.join(_GRADIENTS[:dim])} or none")
        if kind == "pin":
            if any(given):
                raise InputError(f"{where}: a pin sets a table value; it has no gradient (leave gx.. empty)")
            if any(c != round(c) for c in coords):
                raise InputError(f"{where}: a pin needs whole-number lattice indices; got {coords}")
            pins.append([int(c) for c in coords])
            pin_values.append(value)
            pin_labels.append(where)
            continue
        points.append(coords)
        values.append(value)
        gradients.append([_number(g, name, where) for g, name in zip(given, _GRADIENTS)] if any(given) else [0.0] * dim)
        has_gradient.append(bool(any(given)))
        point_labels.append(where)
    if not points and not pins:
        raise InputError(f"constraints file {str(path)!r} has a header but no constraints")
    masked = np.ma.masked_array(
        np.array(gradients).reshape(-1, dim), mask=np.repeat(~np.array(has_gradient, dtype=bool)[:, None], dim, axis=1)
    )
    return Constraints(
        points or None,
        values or None,
        masked if any(has_gradient) else None,
        pinned=pins or None,
        pinned_values=pin_values or None,
        point_labels=point_labels or None,
        pin_labels=pin_labels or None,
    )


def save_constraints(path: str | os.PathLike[str], constraints: Constraints, *, overwrite: bool = False) -> Path:
    """Write `constraints` as a CSV file :func:`load_constraints` reads back (atomically)."""
    if not isinstance(path, (str, os.PathLike)):
        raise TypeError(f"constraints file must be a path (str or os.PathLike); got {describe(path)}")
    if not isinstance(constraints, Constraints):
        raise TypeError(f"constraints must be a Constraints; got {describe(constraints)}")
    overwrite = check_flag(overwrite, name="overwrite")
    path = Path(path)
    dim = constraints.dim or 1
    gradients = bool(constraints.has_gradient.any())
    header = ["kind", *AXES[:dim], "value", *(_GRADIENTS[:dim] if gradients else ())]
    rows = []
    for point, value, gradient, has in zip(
        constraints.points, constraints.values, constraints.gradients, constraints.has_gradient
    ):
        tail = [repr(float(g)) for g in gradient] if has else [""] * dim
        rows.append(["point", *map(repr, map(float, point)), repr(float(value)), *(tail if gradients else ())])
    for index, value in zip(constraints.pins, constraints.pin_values):
        rows.append(["pin", *map(str, map(int, index)), repr(float(value)), *([""] * dim if gradients else ())])
    with atomic_write(path, overwrite=overwrite) as temporary:
        with open(temporary, "w", newline="", encoding="utf-8") as stream:
            writer = csv.writer(stream, lineterminator="\n")
            writer.writerow(header)
            writer.writerows(rows)
    return path
