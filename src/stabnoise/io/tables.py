"""Table files: ``.npy`` (the bare table) and ``.npz`` (the table plus its metadata), written atomically.

An ``.npz`` table holds the array ``table`` and a JSON string ``metadata`` (shape, bounds, seed, weights,
method, measures, stabnoise version, ...). Files are written to a temporary file in the same folder and
renamed into place, so an interrupted run never leaves a half-written file and never loses one it had
already saved.

Reading refuses crafted files before it spends memory or time on them: an array may hold at most
:data:`MAX_TABLE_BYTES` and must be as large as its header says (checked from the ``.npy`` header and,
in an ``.npz``, from the size the zip directory declares, before anything is decompressed: a zip of a
few kilobytes can inflate to gigabytes), and the metadata may have at most :data:`MAX_METADATA_CHARS`
characters nested at most :data:`MAX_METADATA_DEPTH` deep (checked before the JSON is parsed).
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
import re
import types
import zipfile
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import IO, TYPE_CHECKING, Any

import numpy as np

from .._validation import (
    InputError,
    check_band_limit,
    check_bounds,
    check_flag,
    check_periodic,
    check_table_values,
    describe,
)
from ..constraints import Constraints
from ..table import Table
from .files import atomic_write

if TYPE_CHECKING:
    from ..noise.base import TableLike

__all__ = ["load_table", "save_table"]

#: Fixed timestamp of the members of .npz files, so that the same table gives the same bytes.
_ZIP_DATE = (1980, 1, 1, 0, 0, 0)

TABLE_SUFFIXES = (".npy", ".npz")

#: Largest array a table file may hold, in bytes (4 GiB: a 1024³ float32 table; the shipped default-4d, 32⁴
#: float64 values, holds 8 MiB).
MAX_TABLE_BYTES = 2**32
#: Longest metadata JSON of an .npz, in characters, and the deepest nesting of its lists and objects
#: (the metadata stabnoise writes is a few kilobytes, nested 4 deep with constraints).
MAX_METADATA_CHARS = 2**24
MAX_METADATA_DEPTH = 32


def _json_default(value: object) -> Any:
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    if dataclasses.is_dataclass(value):
        # an instance: a dataclass itself is no metadata, and asdict refuses it with a TypeError as well
        return dataclasses.asdict(value)  # type: ignore[arg-type]
    raise TypeError(f"cannot store {type(value).__name__} in table metadata")


def save_table(
    path: str | os.PathLike[str],
    table: TableLike,
    metadata: dict | None = None,
    *,
    overwrite: bool = False,
) -> Path:
    """Write a table as ``.npy`` (bare) or ``.npz`` (with `metadata` as JSON), atomically.

    Parameters
    ----------
    path : str or Path
        Output file; its suffix picks the format.
    table : array_like or Table
        The table: what :func:`load_table` reads back (finite integer or float values, 1 to 4 dimensions,
        even sizes), stored in its own dtype (a :class:`~stabnoise.Table`'s ``stored_dtype``).
    metadata : dict, optional
        JSON data (text, finite numbers, booleans, None, lists and dicts with text keys; NumPy scalars
        and arrays are converted), at most :data:`MAX_METADATA_CHARS` characters nested at most
        :data:`MAX_METADATA_DEPTH` deep; checked always, stored only in ``.npz`` files. Default: a
        :class:`~stabnoise.Table`'s own metadata, else none.
    overwrite : bool
        Replace an existing file.

    Raises
    ------
    InputError
        A path that is not a ``.npy`` or ``.npz`` file name, a table :func:`load_table` would refuse,
        metadata that is not such JSON data. Nothing is written then.
    """
    path = _table_path(path, "path")
    if path.suffix not in TABLE_SUFFIXES:
        raise InputError(f"path {str(path)!r} must end in .npy or .npz; got suffix {path.suffix!r}")
    check_table_values(table, name="table")  # refused here rather than by load_table later
    if isinstance(table, Table):  # in the dtype it was stored in, with its metadata unless others are given
        metadata = dict(table.metadata) if metadata is None else metadata
        table = table.values.astype(table.stored_dtype, copy=False)
    table = np.asarray(table)
    overwrite = check_flag(overwrite, name="overwrite")
    text = _metadata_text(metadata)  # checked for .npy too: metadata that is not JSON data is a mistake anyway
    with atomic_write(path, overwrite=overwrite) as temporary:
        if path.suffix == ".npy":
            with open(temporary, "wb") as stream:
                np.save(stream, table, allow_pickle=False)
        else:
            # np.savez stamps members with the current time; a fixed stamp keeps the bytes reproducible.
            with zipfile.ZipFile(temporary, "w") as archive:
                for name, array in (("table", table), ("metadata", np.array(text))):
                    with archive.open(zipfile.ZipInfo(f"{name}.npy", date_time=_ZIP_DATE), "w") as member:
                        np.lib.format.write_array(member, array, allow_pickle=False)
    return path


def _table_path(path: object, name: str) -> Path:
    """`path` (a str or os.PathLike) as a Path; anything else is refused naming `name`."""
    if not isinstance(path, (str, os.PathLike)):
        raise TypeError(f"{name} must be a file name (a str or os.PathLike); got {describe(path)}")
    return Path(path)


def _metadata_text(metadata: Mapping[str, Any] | None) -> str:
    """`metadata` (None or a dict) as the JSON text of an .npz, checked as :func:`load_table` reads it back."""
    if metadata is None:
        metadata = {}
    if isinstance(metadata, types.MappingProxyType):  # a Table's metadata
        metadata = dict(metadata)
    if not isinstance(metadata, dict):
        raise InputError(f"metadata must be a dict (or None); got {describe(metadata)}")
    try:
        text = json.dumps(metadata, default=_json_default, sort_keys=True, allow_nan=False)
    except (TypeError, ValueError, RecursionError) as error:  # NaN, keys that do not sort, deep nesting ...
        raise InputError(f"metadata cannot be stored as JSON: {' '.join(str(error).split())}") from None
    if len(text) > MAX_METADATA_CHARS:
        raise InputError(f"metadata takes {len(text):,} characters as JSON; at most {MAX_METADATA_CHARS:,} are allowed")
    depth = _nesting(text)
    if depth > MAX_METADATA_DEPTH:
        raise InputError(f"metadata is nested {depth} deep; at most {MAX_METADATA_DEPTH} is allowed")
    return text


def load_table(path: str | os.PathLike[str]) -> Table:
    """Read a table from ``.npy`` or ``.npz`` and check it (finite values, 1 to 4 dimensions, even sizes).

    :func:`stabnoise.defaults.open_table` also accepts the names of the shipped tables.

    Parameters
    ----------
    path : str or Path
        A ``.npy`` (the bare values) or ``.npz`` file (the values and their metadata).

    Returns
    -------
    Table
        The values (float32 or float64; ``stored_dtype`` is the file's) with what the file declares,
        each None when it does not say: ``bounds`` (metadata ``bounds``), ``periodic`` (the kind of AC
        it was made for), ``band_limit``, ``constraints`` (as
        :meth:`~stabnoise.constraints.Constraints.as_dict` wrote them), all of ``metadata``, and
        ``path``.
    """
    path = _table_path(path, "path (TABLE)")
    if path.suffix not in TABLE_SUFFIXES:
        raise InputError(f"TABLE {str(path)!r} must be a .npy or .npz file; got suffix {path.suffix!r}")
    if not path.is_file():
        raise InputError(f"TABLE {str(path)!r} does not exist or is not a file")
    where = f"TABLE {str(path)!r}"
    metadata: dict = {}
    try:
        if path.suffix == ".npy":
            with open(path, "rb") as stream:
                _check_npy(stream, os.fstat(stream.fileno()).st_size, MAX_TABLE_BYTES, where)
            array = np.load(path, allow_pickle=False)
        else:
            array, metadata = _read_npz(path, where)
    except (ValueError, OSError, EOFError, zipfile.BadZipFile) as error:
        if isinstance(error, InputError):
            raise
        raise InputError(f"{where} is not a readable {path.suffix} table: {error}") from error
    return Table(
        values=check_table_values(array, name=where),
        bounds=_declared(metadata, "bounds", _check_file_bounds, where),
        metadata=metadata,
        path=path,
        periodic=_declared(metadata, "periodic", check_periodic, where),
        band_limit=_declared(metadata, "band_limit", check_band_limit, where),
        stored_dtype=array.dtype,
        constraints=_declared(metadata, "constraints", Constraints.from_dict, where),
    )


def _read_npz(path: Path, where: str) -> tuple[np.ndarray, dict]:
    """The table and the metadata dict of an .npz file; refuses anything else under that suffix."""
    contents = np.load(path, allow_pickle=False)
    if not isinstance(contents, np.lib.npyio.NpzFile):
        raise InputError(f"{where} is a bare .npy array, not an .npz archive; rename it to .npy")
    with contents as archive:
        if "table" not in archive.files:
            raise InputError(f"{where} has no array named 'table' (found: {archive.files})")
        _check_member(archive, "table", MAX_TABLE_BYTES, where)
        array = archive["table"]
        if "metadata" not in archive.files:
            return array, {}
        _check_member(archive, "metadata", MAX_METADATA_CHARS * np.dtype("U1").itemsize, where)
        text = str(archive["metadata"])
        depth = _nesting(text)
        if depth > MAX_METADATA_DEPTH:
            raise InputError(f"{where} has metadata nested {depth} deep; at most {MAX_METADATA_DEPTH} is allowed")
        try:
            metadata = json.loads(text)
        except json.JSONDecodeError as error:
            raise InputError(f"{where} has metadata that is not JSON: {error}") from error
    if not isinstance(metadata, dict):
        raise InputError(f"{where} has metadata {describe(metadata)}; it must be a JSON object")
    return array, metadata


def _check_member(archive: np.lib.npyio.NpzFile, name: str, limit: int, where: str) -> None:
    """Refuse the member `name` of an .npz whose declared size exceeds `limit` or disagrees with its header."""
    # an NpzFile opened from a file always has its zip (None only once it is closed)
    info = archive.zip.getinfo(next(member for member in archive.zip.namelist() if member.removesuffix(".npy") == name))  # type: ignore[union-attr]
    with archive.zip.open(info) as stream:  # type: ignore[union-attr]  # decompresses the header only
        _check_npy(stream, info.file_size, limit, f"{where}: its {name!r}")


def _check_npy(stream: IO[bytes], size: int, limit: int, where: str) -> None:
    """Refuse an .npy of `size` bytes whose array exceeds `limit` bytes or is not the size its header says."""
    version = np.lib.format.read_magic(stream)
    read_header = np.lib.format.read_array_header_1_0 if version == (1, 0) else np.lib.format.read_array_header_2_0
    shape, _, dtype = read_header(stream)
    data = math.prod(shape) * dtype.itemsize
    if data > limit:
        raise InputError(
            f"{where} holds an array of shape {shape} and dtype {dtype} ({data:,} bytes); at most "
            f"{limit:,} bytes are allowed"
        )
    if stream.tell() + data != size:
        raise InputError(
            f"{where} declares an array of shape {shape} and dtype {dtype} ({data:,} bytes) in "
            f"{size - stream.tell():,} bytes of data: the file is damaged or crafted"
        )


def _nesting(text: str) -> int:
    """The deepest nesting of lists and objects in the JSON `text` (brackets inside strings do not count)."""
    brackets = re.sub(r"[^\[\]{}]", "", re.sub(r'"(?:[^"\\]|\\.)*"', "", text)).encode("ascii")
    steps = np.frombuffer(brackets, dtype=np.uint8)
    return int(np.cumsum(np.where((steps == ord("[")) | (steps == ord("{")), 1, -1)).max(initial=0))


def _check_file_bounds(bounds: object, *, name: str) -> tuple[float, float]:
    # JSON true/false are numbers to Python; as bounds they are a mistake.
    if not isinstance(bounds, list) or any(isinstance(v, bool) for v in bounds):
        raise InputError(f"{name} must be a list of two numbers [lo, hi]; got {describe(bounds)}")
    return check_bounds(bounds, name=name)


def _declared(metadata: dict, key: str, check: Callable[..., Any], where: str) -> Any:
    """``metadata[key]`` checked, or None when absent (a JSON null counts as absent)."""
    value = metadata.get(key)
    return None if value is None else check(value, name=f"{key} in {where}")
