"""The data files of the exports: ``npy``, ``raw``, ``png``, ``exr`` and ``dds``, and the textures beside code.

Each ``*_files`` function is the writer of one format's record (:mod:`stabnoise.io.export._registry`):
given the export it returns, per role of a file (``"data"``), the function that writes that file to a
path. The byte writers (:func:`write_raw` and the others) also serve the code formats' textures.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from types import ModuleType
from typing import TYPE_CHECKING, Protocol

import numpy as np

from ..._validation import InputError, import_optional
from ..._version import __version__
from ..atlas import table_to_atlas
from ..images import PNG_MAX, save_float_tiff, save_png16, to_uint16
from ..textures import dds_bytes

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

#: What a format's writer returns: role of a file → the function writing that file to a path.
Writers = dict[str, Callable[[Path], None]]


class Export(Protocol):
    """What the writers read of an export (made by :func:`~stabnoise.io.export.export_table`)."""

    @property
    def table(self) -> np.ndarray: ...  # the values (float32 or float64)
    @property
    def own(self) -> np.ndarray: ...  # the table in the dtype it is stored in
    @property
    def bounds(self) -> tuple[float, float]: ...
    @property
    def name(self) -> str | None: ...  # the checked name of the code (None for a format without code)
    @property
    def metadata(self) -> dict: ...
    @property
    def group(self) -> int | None: ...
    @property
    def binding(self) -> int | None: ...
    @property
    def paths(self) -> dict[str, Path]: ...  # role → path of every file, the main output first


def openexr() -> ModuleType:
    """The OpenEXR module, or the InputError saying how to install it."""
    return import_optional(
        "OpenEXR",
        "format 'exr' needs the optional OpenEXR package; install it with pip install 'stabnoise[exr]'",
        error=InputError,
    )


def write_npy(path: Path, table: np.ndarray) -> None:
    """`table` as a ``.npy`` file in its own dtype."""
    # through a stream: np.save(path) appends ".npy" to a name that does not end in exactly ".npy"
    with open(path, "wb") as stream:
        np.save(stream, table, allow_pickle=False)


def write_raw(path: Path, table: ArrayLike) -> None:
    """`table` as little-endian float32 values in C order, no header."""
    with open(path, "wb") as stream:
        stream.write(np.ascontiguousarray(table, dtype="<f4").tobytes())


def write_png(path: Path, table: np.ndarray, bounds: tuple[float, float], sidecar_name: str) -> None:
    """`table` (3D: its atlas of slices) as a 16-bit grayscale PNG mapping `bounds` onto 0 to :data:`PNG_MAX`."""
    lo, hi = bounds
    levels = to_uint16(table_to_atlas(np.asarray(table, dtype=np.float64)), bounds)
    save_png16(
        path,
        levels,
        {
            "stabnoise": json.dumps(
                {
                    "shape": list(table.shape),
                    "bounds": [lo, hi],
                    "sidecar": sidecar_name,
                    "encoding": f"value = lo + (hi - lo) * pixel / {PNG_MAX}",
                    "version": __version__,
                },
                sort_keys=True,
            )
        },
    )


def write_exr(path: Path, table: ArrayLike) -> None:
    """`table` (3D: its atlas of slices) as one lossless float32 channel ``Y`` of an OpenEXR image."""
    OpenEXR = openexr()
    atlas = np.ascontiguousarray(table_to_atlas(table), dtype=np.float32)
    header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage}
    OpenEXR.File(header, {"Y": atlas}).write(str(path))


def write_dds(path: Path, table: ArrayLike) -> None:
    """`table` as an R32_FLOAT DirectDraw Surface (:func:`~stabnoise.io.textures.dds_bytes`)."""
    path.write_bytes(dds_bytes(table))


def write_tiff(path: Path, table: ArrayLike) -> None:
    """`table` (3D: its atlas of slices) as a one-channel float32 TIFF, the texture of the OSL export."""
    save_float_tiff(path, table_to_atlas(np.asarray(table, dtype=np.float32)))


def npy_files(job: Export) -> Writers:
    """``npy``: the table in its own dtype."""
    return {"data": lambda path: write_npy(path, job.own)}


def raw_files(job: Export) -> Writers:
    """``raw``: the float32 texels."""
    return {"data": lambda path: write_raw(path, job.table)}


def png_files(job: Export) -> Writers:
    """``png``: the 16-bit image, whose text chunk names the sidecar."""
    return {"data": lambda path: write_png(path, job.table, job.bounds, job.paths["sidecar"].name)}


def exr_files(job: Export) -> Writers:
    """``exr``: the float32 image."""
    return {"data": lambda path: write_exr(path, job.table)}


def dds_files(job: Export) -> Writers:
    """``dds``: the float32 texels behind a DDS header."""
    return {"data": lambda path: write_dds(path, job.table)}
