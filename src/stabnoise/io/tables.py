"""Table files: ``.npy`` (the bare table) and ``.npz`` (the table plus its metadata), written atomically.

An ``.npz`` table holds the array ``table`` and a JSON string ``metadata`` (shape, bounds, seed, weights,
method, measures, stabnoise version, ...). Files are written to a temporary file in the same folder and
renamed into place, so an interrupted run never leaves a half-written file and never loses one it had
already saved.
"""

from __future__ import annotations

import dataclasses
import json
import zipfile
from pathlib import Path

import numpy as np

from .._validation import InputError, as_table, check_bounds
from .files import atomic_write

__all__ = ["LoadedTable", "load_table", "save_table"]

#: Fixed timestamp of the members of .npz files, so that the same table gives the same bytes.
_ZIP_DATE = (1980, 1, 1, 0, 0, 0)

TABLE_SUFFIXES = (".npy", ".npz")


@dataclasses.dataclass(frozen=True)
class LoadedTable:
    """A table read from a file, with the bounds and metadata it declares (``bounds`` may be None).

    ``table`` is float32/float64; ``stored_dtype`` is the dtype the file holds it in.
    """

    table: np.ndarray
    bounds: tuple[float, float] | None
    metadata: dict
    path: Path
    stored_dtype: np.dtype | None = None


def _json_default(value):
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    if dataclasses.is_dataclass(value):
        return dataclasses.asdict(value)
    raise TypeError(f"cannot store {type(value).__name__} in table metadata")


def save_table(path, table, metadata: dict | None = None, *, overwrite: bool = False) -> Path:
    """Write a table as ``.npy`` (bare) or ``.npz`` (with `metadata` as JSON), atomically.

    Parameters
    ----------
    path : str or Path
        Output file; its suffix picks the format.
    table : ndarray
        The table.
    metadata : dict, optional
        JSON-serializable description; stored only in ``.npz`` files.
    overwrite : bool
        Replace an existing file.
    """
    path = Path(path)
    if path.suffix not in TABLE_SUFFIXES:
        raise InputError(f"output {str(path)!r} must end in .npy or .npz; got suffix {path.suffix!r}")
    table = np.asarray(table)
    with atomic_write(path, overwrite=overwrite) as temporary:
        if path.suffix == ".npy":
            with open(temporary, "wb") as stream:
                np.save(stream, table)
        else:
            text = json.dumps(metadata or {}, default=_json_default, sort_keys=True)
            # np.savez stamps members with the current time; a fixed stamp keeps the bytes reproducible.
            with zipfile.ZipFile(temporary, "w") as archive:
                for name, array in (("table", table), ("metadata", np.array(text))):
                    with archive.open(zipfile.ZipInfo(f"{name}.npy", date_time=_ZIP_DATE), "w") as member:
                        np.lib.format.write_array(member, array, allow_pickle=False)
    return path


def load_table(path) -> LoadedTable:
    """Read a table from ``.npy`` or ``.npz`` and check it (finite values, 1-3 dimensions, even sizes).

    :func:`stabnoise.defaults.open_table` also accepts the names of the shipped tables.
    """
    path = Path(path)
    if path.suffix not in TABLE_SUFFIXES:
        raise InputError(
            f"TABLE {str(path)!r} must be a .npy or .npz file; got suffix {path.suffix!r}"
        )
    if not path.is_file():
        raise InputError(f"TABLE {str(path)!r} does not exist or is not a file")
    metadata: dict = {}
    try:
        if path.suffix == ".npy":
            array = np.load(path, allow_pickle=False)
        else:
            with np.load(path, allow_pickle=False) as archive:
                if "table" not in archive.files:
                    raise InputError(f"TABLE {str(path)!r} has no array named 'table' (found: {archive.files})")
                array = archive["table"]
                if "metadata" in archive.files:
                    metadata = json.loads(str(archive["metadata"]))
    except (ValueError, OSError, EOFError, zipfile.BadZipFile, json.JSONDecodeError) as error:
        if isinstance(error, InputError):
            raise
        raise InputError(f"TABLE {str(path)!r} is not a readable {path.suffix} table: {error}") from error
    bounds = metadata.get("bounds")
    return LoadedTable(
        table=as_table(array, name=f"TABLE {str(path)!r}"),
        bounds=check_bounds(bounds, name=f"bounds in {str(path)!r}") if bounds is not None else None,
        metadata=metadata,
        path=path,
        stored_dtype=array.dtype,
    )
