"""Big 2D fields into a tiled BigTIFF file (16-bit or float), block by block, for GIS and terrain tools.

The blocks of the dask array are runs of whole tiles; they are computed on any
:mod:`~stabnoise.io.schedulers` scheduler a few at a time and their tiles written in the file's order,
so memory holds a few blocks, never the field. Tiles are stored uncompressed: noise barely compresses
(deflate saves 5-15 % of a float32 or 16-bit field) and would cost more time than the noise itself
(about 15 MB/s per core), and uncompressed tiles are read by every TIFF reader. The render's metadata
is the JSON of the ImageDescription tag (tifffile's shaped metadata, ``TiffFile.shaped_metadata``), with
the axes of the page, ``"YX"``, under ``axes`` as tifffile reads them back.
The file is written to a temporary name and renamed when complete: an interrupted render leaves
nothing.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterable, Iterator, Sequence
from types import ModuleType
from typing import TYPE_CHECKING

import numpy as np

from .._validation import InputError, import_optional
from .files import atomic_write
from .schedulers import block_tasks

if TYPE_CHECKING:
    import dask.array as da

    from .schedulers import Scheduler

__all__ = ["MISSING_TIFFFILE", "TIFF_DTYPES", "TILE_MULTIPLE", "check_tile", "import_tifffile", "write_tiff"]

#: The one-line message of a missing tifffile.
MISSING_TIFFFILE = 'TIFF output needs tifffile, which is not installed: pip install "stabnoise[big]"'
#: Sample types written (TIFF readers take all three; GIS tools expect 16-bit or float32).
TIFF_DTYPES = ("uint16", "float32", "float64")
#: The TIFF specification's rule for tile sizes.
TILE_MULTIPLE = 16


def import_tifffile() -> ModuleType:
    """The ``tifffile`` package, or an ImportError naming the extra that installs it."""
    return import_optional("tifffile", MISSING_TIFFFILE)


def check_tile(tile: Iterable[int], shape: Sequence[int], *, name: str = "--chunks") -> tuple[int, int]:
    """The tile shape (rows, columns) of a TIFF of `shape`: multiples of 16, at most the image plus padding."""
    tile = tuple(int(t) for t in tile)
    if len(tile) != 2 or any(t % TILE_MULTIPLE or t < TILE_MULTIPLE for t in tile):
        raise InputError(
            f"{name} {'x'.join(map(str, tile))}: TIFF tiles must be 2 sizes, each a multiple of {TILE_MULTIPLE} "
            f"(such as 512x512)"
        )
    return tile


def _tile_block(block: np.ndarray, region: tuple[slice, ...], tile: tuple[int, int]) -> list[np.ndarray]:
    """The tiles of one block (a run of whole tiles of one tile row), each padded to the full tile shape."""
    rows, cols = tile
    tiles = []
    for c in range(0, block.shape[1], cols):
        piece = block[:, c : c + cols]
        if piece.shape != (rows, cols):
            padded = np.zeros((rows, cols), dtype=block.dtype)
            padded[: piece.shape[0], : piece.shape[1]] = piece
            piece = padded
        tiles.append(np.ascontiguousarray(piece))
    return tiles


def write_tiff(
    array: da.Array,
    path: str | os.PathLike[str],
    *,
    tile: Iterable[int],
    metadata: dict,
    scheduler: Scheduler,
    overwrite: bool = False,
    progress: Callable[[int], object] | None = None,
    software: str = "stabnoise",
) -> None:
    """Compute the 2D dask `array` into a tiled BigTIFF at `path`.

    Parameters
    ----------
    array : dask.array.Array
        2D field of dtype uint16, float32 or float64 whose blocks are one tile high and a whole number
        of tiles wide (the last may be cut by the image's edge).
    tile : (int, int)
        Tile rows and columns (multiples of 16).
    metadata : dict
        JSON-compatible metadata for the ImageDescription tag; its ``axes`` is tifffile's, ``"YX"``.
    scheduler : Scheduler
        Where the blocks are computed.
    overwrite : bool
        Replace an existing file.
    progress : callable, optional
        Called with the number of blocks just finished.
    """
    tifffile = import_tifffile()
    if array.ndim != 2:
        raise InputError(f"a TIFF holds a 2D field; got {array.ndim} axes (write .zarr for volumes)")
    if str(array.dtype) not in TIFF_DTYPES:
        raise InputError(f"TIFF samples must be one of {', '.join(TIFF_DTYPES)}; got {array.dtype}")
    rows, cols = check_tile(tile, array.shape)
    heights, widths = array.chunks
    if any(h != rows for h in heights[:-1]) or heights[-1] > rows or any(w % cols for w in widths[:-1]):
        raise InputError(f"the blocks {array.chunks} are not runs of whole {rows}x{cols} tiles of one tile row")
    graph, keys = block_tasks(array, f"stabnoise-tiff-{array.name}", _tile_block, (rows, cols))

    def tiles() -> Iterator[np.ndarray]:
        # a few blocks ahead of the writer: the workers stay busy while memory holds only those
        for block_tiles in scheduler.results(graph, keys, window=2 * scheduler.workers, progress=progress):
            yield from block_tiles

    with atomic_write(path, overwrite=overwrite) as temporary:
        tifffile.imwrite(
            temporary,
            data=tiles(),
            shape=array.shape,
            dtype=array.dtype,
            tile=(rows, cols),
            bigtiff=True,
            photometric="minisblack",
            metadata={**metadata, "axes": "YX"},
            software=software,
        )
