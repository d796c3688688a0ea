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

from .._validation import InputError, as_table, check_bounds, describe
from ..constraints import Constraints
from ..measures import check_band_limit, check_periodic
from .files import atomic_write

__all__ = ["LoadedTable", "load_table", "save_table"]

#: Fixed timestamp of the members of .npz files, so that the same table gives the same bytes.
_ZIP_DATE = (1980, 1, 1, 0, 0, 0)

TABLE_SUFFIXES = (".npy", ".npz")


@dataclasses.dataclass(frozen=True)
class LoadedTable:
    """A table read from a file, with what it declares (each None when the file does not say).

    Attributes
    ----------
    table : ndarray
    bounds : (float, float) or None
        The value bounds (metadata ``bounds``).
    metadata : dict
        Everything the file stores beside the table.
    path : Path
    periodic : bool or None
        The kind of AC the table was made for (metadata ``periodic``), which :func:`~stabnoise.measure`
        inherits.
    band_limit : str or None
        The band limit it was made for (metadata ``band_limit``).
    stored_dtype : numpy.dtype or None
        The dtype the file holds the table in (``table`` itself is float32 or float64).
    constraints : Constraints or None
        The constraints it was stabilized under (metadata ``constraints``, as
        :meth:`~stabnoise.constraints.Constraints.as_dict` wrote them), which a later stabilization of
        the table keeps.
    """

    table: np.ndarray
    bounds: tuple[float, float] | None
    metadata: dict
    path: Path
    periodic: bool | None = None
    band_limit: str | None = None
    stored_dtype: np.dtype | None = None
    constraints: Constraints | None = None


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
    """Read a table from ``.npy`` or ``.npz`` and check it (finite values, 1 to 4 dimensions, even sizes).

    :func:`stabnoise.defaults.open_table` also accepts the names of the shipped tables.
    """
    path = Path(path)
    if path.suffix not in TABLE_SUFFIXES:
        raise InputError(
            f"TABLE {str(path)!r} must be a .npy or .npz file; got suffix {path.suffix!r}"
        )
    if not path.is_file():
        raise InputError(f"TABLE {str(path)!r} does not exist or is not a file")
    where = f"TABLE {str(path)!r}"
    metadata: dict = {}
    try:
        if path.suffix == ".npy":
            array = np.load(path, allow_pickle=False)
        else:
            array, metadata = _read_npz(path, where)
    except (ValueError, OSError, EOFError, zipfile.BadZipFile) as error:
        if isinstance(error, InputError):
            raise
        raise InputError(f"{where} is not a readable {path.suffix} table: {error}") from error
    return LoadedTable(
        table=as_table(array, name=where),
        bounds=_declared(metadata, "bounds", _check_file_bounds, where),
        metadata=metadata,
        path=path,
        periodic=_declared(metadata, "periodic", check_periodic, where),
        band_limit=_declared(metadata, "band_limit", check_band_limit, where),
        stored_dtype=array.dtype,
        constraints=_declared(metadata, "constraints", Constraints.from_dict, where),
    )


def _read_npz(path: Path, where: str):
    """The table and the metadata dict of an .npz file; refuses anything else under that suffix."""
    contents = np.load(path, allow_pickle=False)
    if not isinstance(contents, np.lib.npyio.NpzFile):
        raise InputError(f"{where} is a bare .npy array, not an .npz archive; rename it to .npy")
    with contents as archive:
        if "table" not in archive.files:
            raise InputError(f"{where} has no array named 'table' (found: {archive.files})")
        array = archive["table"]
        if "metadata" not in archive.files:
            return array, {}
        try:
            metadata = json.loads(str(archive["metadata"]))
        except json.JSONDecodeError as error:
            raise InputError(f"{where} has metadata that is not JSON: {error}") from error
    if not isinstance(metadata, dict):
        raise InputError(f"{where} has metadata {describe(metadata)}; it must be a JSON object")
    return array, metadata


def _check_file_bounds(bounds, *, name):
    # JSON true/false are numbers to Python; as bounds they are a mistake.
    if not isinstance(bounds, list) or any(isinstance(v, bool) for v in bounds):
        raise InputError(f"{name} must be a list of two numbers [lo, hi]; got {describe(bounds)}")
    return check_bounds(bounds, name=name)


def _declared(metadata: dict, key: str, check, where: str):
    """``metadata[key]`` checked, or None when absent (a JSON null counts as absent)."""
    value = metadata.get(key)
    return None if value is None else check(value, name=f"{key} in {where}")
