"""The table: its values and what it declares, one value from the first measure to the last export.

A :class:`Table` holds a random-number table's values with what it was made for: its value bounds, the
kind of AC (``periodic``) and the band limit it was stabilized for, the constraints it holds, and the
metadata of its file. :func:`~stabnoise.io.tables.load_table`, :func:`~stabnoise.default_table` and
:meth:`StabilizationResult.as_table() <stabnoise.StabilizationResult.as_table>` return one; the
measures, the stabilizer, the noise and the exports take one (or a plain array) and use what it
declares wherever the call does not say otherwise.

A plain array declares nothing: every field but the values is None, and each consumer then uses its
default (:data:`~stabnoise.DEFAULT_BOUNDS`, the paper's zero-padded AC, the separable band limit; the
stabilizer its preset's). :func:`as_table` is the one conversion.
"""

from __future__ import annotations

import dataclasses
import types
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ._validation import (
    BAND_LIMITS,
    DEFAULT_BOUNDS,
    MAX_VALUE,
    InputError,
    check_band_limit,
    check_bounds,
    check_even_sizes,
    check_periodic,
    check_table_values,
    describe,
)

if TYPE_CHECKING:
    from numpy.typing import DTypeLike

__all__ = ["Table", "as_table", "table_and_bounds"]

#: The metadata of a table that declares nothing.
_NOTHING: Mapping[str, Any] = types.MappingProxyType({})
#: The fields that a plain array leaves None.
_DECLARED = ("bounds", "periodic", "band_limit", "constraints", "path")


@dataclasses.dataclass(frozen=True, eq=False, repr=False, slots=True)
class Table:
    """A random-number table with what it declares (each None when it declares nothing).

    Parameters
    ----------
    values : array_like
        The table: finite real values, 1 to 4 dimensions. Kept as a read-only float32 array when given
        in float32, else float64 (a read-only view of the array given when it already is one: the
        table is not copied, so do not change that array afterwards).
    bounds : (float, float), optional
        The value bounds the table lies in (a stabilized table's box constraints).
    periodic : bool, optional
        The kind of AC the table was made for: circular (True) or the paper's zero-padded (False).
        :func:`~stabnoise.measure` measures that one, and :class:`~stabnoise.TableNoise` offers the
        variants it keeps (a circular AC allows cyclic shifts).
    band_limit : {"separable", "radial"}, optional
        The band limit it was made for (one of :data:`stabnoise.measures.BAND_LIMITS`).
    constraints : Constraints, optional
        The constraints it was stabilized under (:class:`stabnoise.Constraints`), which a later
        stabilization of the table keeps; they are checked where they are used.
    metadata : mapping, optional
        Everything a table file stores beside the values (seed, weights, method, measures, ...), kept
        as a read-only mapping (a copy of the one given; the lists and dicts it holds are not copied).
    path : str or Path, optional
        The file the table was read from.
    stored_dtype : numpy.dtype, optional
        The dtype the values are stored in (a file's, an array's own; :func:`~stabnoise.export_table`
        writes ``npy`` in it). Default: the dtype of `values` as given.

    Notes
    -----
    A Table is frozen: make another with :meth:`replace`. Two tables are equal only when they are the
    same object (compare ``values`` with :func:`numpy.array_equal`). ``numpy.asarray(table)`` gives the
    values.

    Examples
    --------
    >>> import numpy as np, stabnoise
    >>> table = stabnoise.Table(np.zeros((4, 4)), bounds=(-1, 1), periodic=True)
    >>> table
    Table(shape=(4, 4), dtype=float64, bounds=(-1.0, 1.0), periodic=True, band_limit=None)
    >>> np.asarray(table).shape
    (4, 4)
    """

    values: np.ndarray
    bounds: tuple[float, float] | None = None
    periodic: bool | None = None
    band_limit: str | None = None
    constraints: object | None = None
    metadata: Mapping[str, Any] = dataclasses.field(default_factory=dict)
    path: Path | None = None
    stored_dtype: np.dtype | None = None

    def __post_init__(self) -> None:
        given = self.values
        values = check_table_values(given, name="Table values", even=False).view()
        values.setflags(write=False)
        if not isinstance(self.metadata, Mapping):
            raise InputError(f"metadata must be a mapping (a dict); got {describe(self.metadata)}")
        if self.path is not None and not isinstance(self.path, (str, Path)):
            raise InputError(f"path must be a file name (a str or Path) or None; got {describe(self.path)}")
        fields = {
            "values": values,
            "bounds": None if self.bounds is None else check_bounds(self.bounds),
            "periodic": None if self.periodic is None else check_periodic(self.periodic),
            "band_limit": None if self.band_limit is None else check_band_limit(self.band_limit),
            "metadata": types.MappingProxyType(dict(self.metadata)),
            "path": None if self.path is None else Path(self.path),
            "stored_dtype": np.dtype(_dtype_of(given) if self.stored_dtype is None else self.stored_dtype),
        }
        for name, value in fields.items():
            object.__setattr__(self, name, value)

    @classmethod
    def _declaring_nothing(cls, values: np.ndarray, stored_dtype: np.dtype) -> Table:
        """The table of `values` that :func:`check_table_values` returned, declaring nothing.

        What the constructor makes of them, without checking them again: the measures convert every
        array they are given, many times in a stabilization.
        """
        table = object.__new__(cls)
        values = values.view()
        values.setflags(write=False)
        for name in _DECLARED:
            object.__setattr__(table, name, None)
        object.__setattr__(table, "values", values)
        object.__setattr__(table, "metadata", _NOTHING)
        object.__setattr__(table, "stored_dtype", stored_dtype)
        return table

    # ------------------------------------------------------------------------------------ like an array
    shape = property(lambda self: self.values.shape, doc="The shape of the values.")
    ndim = property(lambda self: self.values.ndim, doc="The number of axes.")
    dtype = property(lambda self: self.values.dtype, doc="The dtype of the values (float32 or float64).")
    size = property(lambda self: self.values.size, doc="The number of values.")

    def __array__(self, dtype: DTypeLike | None = None, copy: bool | None = None) -> np.ndarray:
        """The values for numpy (``numpy.asarray(table)``), in `dtype` when given; a copy when `copy`."""
        if copy is False and dtype is not None and np.dtype(dtype) != self.values.dtype:
            raise ValueError(f"the values of a Table are {self.values.dtype}; {np.dtype(dtype)} needs a copy")
        array = self.values if dtype is None else self.values.astype(dtype, copy=False)
        return array.copy() if copy else array

    def __len__(self) -> int:
        return len(self.values)

    def __repr__(self) -> str:
        bounds = None if self.bounds is None else tuple(self.bounds)
        extra = "" if self.constraints is None else ", constraints=..."
        extra += "" if self.path is None else f", path={str(self.path)!r}"
        return (
            f"Table(shape={self.shape}, dtype={self.dtype}, bounds={bounds}, periodic={self.periodic}, "
            f"band_limit={self.band_limit!r}{extra})"
        )

    def replace(self, **changes: Any) -> Table:
        """A copy with the fields in `changes` replaced (:func:`dataclasses.replace`), checked again."""
        return dataclasses.replace(self, **changes)

    def resolve(
        self, bounds: object = None, periodic: object = None, band_limit: object = None
    ) -> tuple[tuple[float, float], bool, str]:
        """The bounds, kind of AC and band limit to measure this table with.

        Each is the argument when given, else what the table declares, else the measures' default:
        :data:`~stabnoise.DEFAULT_BOUNDS`, zero-padded AC (False) and ``"separable"``.

        Returns
        -------
        bounds : (float, float)
            Checked, within ``±MAX_VALUE``.
        periodic : bool
        band_limit : str
        """
        # what the table declares was checked when it was made (its bounds, not yet against MAX_VALUE)
        bounds = _first(bounds, self.bounds)
        bounds = DEFAULT_BOUNDS if bounds is None else check_bounds(bounds, within=MAX_VALUE)
        periodic = _first(self.periodic, False) if periodic is None else check_periodic(periodic)
        band_limit = _first(self.band_limit, BAND_LIMITS[0]) if band_limit is None else check_band_limit(band_limit)
        return bounds, periodic, band_limit


def as_table(table: Any, *, name: str = "table", even: bool = True) -> Table:
    """`table` as a :class:`Table`: the one conversion every stage uses.

    Parameters
    ----------
    table : Table, array_like or StabilizationResult
        A :class:`Table` is returned as it is; a stabilization result (anything with an ``as_table()``
        method) gives its own; the values of anything else are checked (finite real values, 1 to 4
        dimensions) and declare nothing: bounds, periodic, band_limit, constraints and path None, an
        empty metadata.
    name : str
        Parameter name used in error messages.
    even : bool
        Require an even size (at least 2) along every axis, as the measures and the wavelet filters do.

    Returns
    -------
    Table

    Raises
    ------
    InputError
        Values that are not a table (of even sizes with `even`).

    Examples
    --------
    >>> import numpy as np
    >>> from stabnoise.table import as_table
    >>> as_table(np.ones((2, 4))).bounds is None
    True
    """
    if not isinstance(table, Table) and callable(getattr(table, "as_table", None)):
        table = table.as_table()  # a stabilization result, which knows what it was made for
    if isinstance(table, Table):
        if even:
            check_even_sizes(table.shape, name=name)
        return table
    return Table._declaring_nothing(check_table_values(table, name=name, even=even), _dtype_of(table))


def table_and_bounds(
    table: Any, bounds: object = None, *, name: str = "table", even: bool = True
) -> tuple[np.ndarray, tuple[float, float]]:
    """The checked values of `table` (a :class:`Table` or an array) and its bounds.

    `bounds` given wins; else the bounds the table declares; else :data:`~stabnoise.DEFAULT_BOUNDS`
    (checked, within ``±MAX_VALUE``). Whether the values lie within the bounds is for the caller to
    check (:func:`~stabnoise._validation.check_within_bounds`): they are never clamped.
    """
    declared = as_table(table, name=name, even=even)
    return declared.values, check_bounds(_first(bounds, declared.bounds, DEFAULT_BOUNDS), within=MAX_VALUE)


def _first(*choices: Any) -> Any:
    """The first of `choices` that is not None (the last when all are)."""
    for choice in choices[:-1]:
        if choice is not None:
            return choice
    return choices[-1]


def _dtype_of(values: object) -> np.dtype:
    """The dtype `values` have as given (an array's own, the one numpy picks for a list)."""
    return values.dtype if isinstance(values, (np.ndarray, Table)) else np.asarray(values).dtype
