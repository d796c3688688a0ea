"""The front door of the exports: :func:`export_table` checks a table against its format's record and writes it.

Everything a format is (its suffixes, files, options, limits, writer, sidecar) is its record in
:mod:`stabnoise.io.export._registry`; this module only walks the record: the checks in the order the
messages promise, then every file through one :func:`~stabnoise.io.files.atomic_write_group`.
"""

from __future__ import annotations

import contextlib
import dataclasses
import os
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..._validation import (
    InputError,
    check_count,
    check_flag,
    check_within_bounds,
    describe,
)
from ...table import as_table, table_and_bounds
from ..code import DEFAULT_EXPORT_NAME, _check_float32, check_binding
from ..files import atomic_write_group
from ._code_files import web_folder, write_text
from ._registry import EXPORT_FORMATS, FORMATS, format_for
from ._sidecar import json_text, plain_json, sidecar_document

if TYPE_CHECKING:
    from ...noise.base import TableLike
    from ._registry import ExportFormat

__all__ = ["export_metadata", "export_table"]

#: The formats whose code declares where its texture is bound (group or set, binding).
_BOUND_FORMATS = tuple(name for name, record in FORMATS.items() if record.binding_key is not None)


@dataclasses.dataclass(frozen=True)
class _Export:
    """One export, checked: what a format's writer reads."""

    table: np.ndarray  # the values (float32 or float64)
    own: np.ndarray  # the table in the dtype it is stored in (npy)
    bounds: tuple[float, float]
    name: str | None  # the checked name of the code (None for a format without code)
    metadata: dict
    group: int | None
    binding: int | None
    paths: dict  # role → path of every file, the main output first


def export_metadata(
    table: np.ndarray,
    *,
    bounds: tuple[float, float],
    format: str,
    files: dict,
    metadata: dict | None = None,
    name: str | None = None,
    binding: tuple[int, int] | None = None,
) -> dict:
    """The JSON sidecar of an export.

    Parameters
    ----------
    table : ndarray
        The exported table (for ``npy``, in the dtype written).
    bounds : (float, float)
        Value bounds of the table (the noise's output range).
    format : str
        One of :data:`~stabnoise.io.export.EXPORT_FORMATS`.
    files : dict
        Role (``"data"``, ``"shader"``, ``"texture"``, ``"page"``, ``"script"``) → file name, relative
        to the sidecar.
    metadata : dict, optional
        Metadata the table file declared; its ``seed`` is copied and the whole dict kept as ``source``.
    name : str, optional
        The prefix of the names in the code (``c``, the shader formats, ``web``).
    binding : (int, int), optional
        Group (Vulkan: set) and binding of the texture (``wgsl``, ``glsl-vulkan``).

    Returns
    -------
    dict
        ``format, files, shape, dtype, byte_order, axis_order, bounds, seed, measures (None for a constant
        table, whose AC is undefined), evaluation, stabnoise_version, source``; for ``png``/``exr`` also
        ``atlas`` and ``encoding``, for the code formats ``name``; ``texture`` for the shader formats and
        ``web`` (with its group or set and binding for ``wgsl`` and ``glsl-vulkan``), and for
        ``raw``/``dds``/``osl`` (the texture's size, layout and import settings).
    """
    if format not in FORMATS:
        raise InputError(f"format must be one of {', '.join(EXPORT_FORMATS)}; got {describe(format)}")
    return sidecar_document(
        FORMATS[format], table, bounds=bounds, files=files, metadata=metadata, name=name, binding=binding
    )


def _table_of(
    source: TableLike,
    bounds: tuple[float, float] | None,
    metadata: dict | None,
) -> tuple[np.ndarray, tuple[float, float], dict, np.ndarray]:
    """The table's values, bounds and metadata as `source` brings them, and the table in its own dtype."""
    declared = as_table(source)
    table, bounds = table_and_bounds(declared, bounds)
    if metadata is None:  # a Table (a loaded file, a stabilization result) brings its metadata along
        metadata = dict(declared.metadata)
    # the table in its own dtype, which npy keeps (a loaded file says which it held)
    own = np.asarray(declared.values, dtype=declared.stored_dtype)
    return table, bounds, metadata, own


def _output_path(output: object) -> Path:
    if not isinstance(output, (str, os.PathLike)):
        raise InputError(f"output must be a file name (a str or a path); got {describe(output)}")
    return Path(output)


def _check_axes(record: ExportFormat, table: np.ndarray, dim: int | None) -> None:
    """Refuse a table with another number of axes than `dim`, or than the format holds."""
    if dim is not None:
        dim = check_count(dim, name="dim", maximum=4)
    if dim is not None and dim != table.ndim:
        kind = f"{record.name} {dim}D" if record.check_name is not None else f"{dim}D"
        raise InputError(
            f"dim={describe(dim)}: cannot export a {table.ndim}D table (shape {table.shape}) as {kind}; "
            f"export a {dim}D table or ask for dim={table.ndim}"
        )
    if record.dims is None or table.ndim in record.dims:
        return
    if table.ndim > 3:  # textures and shader languages have 1 to 3 axes
        raise InputError(
            f"format {record.name!r} holds 1D to 3D tables; got a {table.ndim}D table (shape {table.shape}): export "
            "it as npy, or render its noise (stabnoise render)"
        )
    raise InputError(f"format {record.name!r} {record.dims_text}; got a {table.ndim}D table (shape {table.shape})")


def _check_code_options(
    record: ExportFormat,
    name: str,
    group: int | None,
    binding: int | None,
) -> tuple[str | None, tuple[int, int] | None]:
    """The checked name of the code (None without code) and texture binding (None unbound) of the export."""
    if record.check_name is not None:
        name = record.check_name(name)
    if record.binding_key is not None:
        return name, check_binding(0 if group is None else group, 0 if binding is None else binding)
    if group is not None or binding is not None:
        given = "group" if group is not None else "binding"
        raise InputError(
            f"{given} is for formats {' and '.join(map(repr, _BOUND_FORMATS))}, whose code declares where the texture "
            f"is bound; got {given}={describe(group if given == 'group' else binding)} with format {record.name!r}"
        )
    return (name if record.check_name is not None else None), None


def _check_values(record: ExportFormat, table: np.ndarray, bounds: tuple[float, float]) -> None:
    """Refuse values outside the bounds, beyond the format's float32, or a table beyond its size limits."""
    check_within_bounds(table, bounds, hint="pass bounds (--bounds LO,HI) that contain them")
    if record.float32:
        _check_float32(table, record.name, bounds if record.float32_bounds else None)
    if record.check_size is not None:
        record.check_size(table.shape)


def export_table(
    table: TableLike,
    output: str | os.PathLike[str],
    *,
    format: str | None = None,
    bounds: tuple[float, float] | None = None,
    metadata: dict | None = None,
    dim: int | None = None,
    name: str = DEFAULT_EXPORT_NAME,
    group: int | None = None,
    binding: int | None = None,
    overwrite: bool = False,
) -> list[Path]:
    """Write `table` for use outside Python, with a JSON sidecar, all files together or none.

    Parameters
    ----------
    table : (n0[, n1[, n2]]) array_like, Table or StabilizationResult
        The table (1D to 3D, even sizes, finite values inside `bounds`). A :class:`~stabnoise.Table`
        (a loaded file) or a :class:`~stabnoise.StabilizationResult` brings its bounds and metadata
        along.
    output : str or Path
        The main output file; its suffix must suit the format (see
        :data:`~stabnoise.io.export.FORMAT_SUFFIXES`, any case). The sidecar is `output` with ``.json``
        appended; the shader formats (``glsl``, ``glsl-vulkan``, ``hlsl``, ``wgsl``) also write their
        texture as `output` with ``.raw`` appended, ``osl`` as `output` with ``.tif`` appended. For
        ``web``, the folder to write (created if missing).
    format : {'npy', 'raw', 'png', 'exr', 'c', 'glsl', 'glsl-vulkan', 'hlsl', 'wgsl', 'osl', 'dds', 'web'}, optional
        Default: inferred from the output suffix (``.glsl`` is ``glsl``).
    bounds : (float, float), optional
        Value bounds; default: those the table declares, else (-1, 1), as
        :class:`~stabnoise.TableNoise` takes them (so that exports and ``stabnoise render`` agree).
    metadata : dict, optional
        The table's metadata (seed, method, ...), copied into the sidecar; it must be JSON data.
    dim : int, optional
        Number of table axes the caller expects (for example 2 for a shader using ``vec2``); a table
        with another number is refused instead of exported.
    name : str
        Prefix of the names in the code exports; a keyword, reserved word or built-in of C, GLSL, HLSL
        or WGSL (``int``, ``sin``, ``vec2``, ``float2``, ``fn``, ``main``, ...) is refused, so that one name
        serves every language; for ``osl`` also OSL's own (``color``, ``noise``, ...).
    group, binding : int, optional
        Where ``wgsl`` binds the table texture (``@group``, ``@binding``) and ``glsl-vulkan`` its
        descriptor (``set``, ``binding``): 0 to 3 and 0 to 999 (default 0, 0); other formats refuse them.
    overwrite : bool
        Replace existing files; otherwise an existing output or sidecar is an error.

    Returns
    -------
    list of Path
        The files written, the main output first.

    Raises
    ------
    InputError
        Unknown format, unsuitable suffix, wrong number of axes, values outside the bounds or beyond
        float32 for a float32 format, a table larger than the format's texture limits (for ``dds``
        :data:`~stabnoise.io.textures.DDS_SIZE_LIMITS`), a name the code cannot take, a group or binding
        out of range or for a format without one, metadata that is not JSON data, an existing file
        without `overwrite`, a missing or unwritable folder. Nothing is written then.
    """
    table, bounds, metadata, own = _table_of(table, bounds, metadata)
    if metadata is not None and not isinstance(metadata, dict):
        raise InputError(f"metadata must be a dict; got {describe(metadata)}")
    metadata = plain_json(dict(metadata or {}), "metadata")
    output = _output_path(output)
    record = format_for(output, format)
    overwrite = check_flag(overwrite, name="overwrite")
    _check_axes(record, table, dim)
    # the name becomes None for a format without code
    name, bound = _check_code_options(record, name, group, binding)  # type: ignore[assignment]
    _check_values(record, table, bounds)
    paths = record.paths(output)
    files = {role: path.name for role, path in paths.items() if role != "sidecar"}
    sidecar = sidecar_document(
        record,
        own if record.own_dtype else table,
        bounds=bounds,
        files=files,
        metadata=metadata,
        name=name,
        binding=bound,
    )
    # `bound or (None, None)` is two values: the group and the binding
    export = _Export(table, own, bounds, name, metadata, *(bound or (None, None)), paths)  # type: ignore[call-arg]
    writers = {"sidecar": lambda path: write_text(path, json_text(sidecar)), **record.write(export)}
    folder = web_folder(output) if record.folder else contextlib.nullcontext()
    with folder, atomic_write_group(list(paths.values()), overwrite=overwrite) as temporaries:
        for role, temporary in zip(paths, temporaries):
            writers[role](temporary)
    return list(paths.values())
