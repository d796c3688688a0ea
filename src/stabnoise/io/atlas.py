"""The 2D image of a table: 1D as one row, 2D as it is, 3D as a tiled atlas of its slices along axis 0.

The ``png``, ``exr`` and ``osl`` exports store tables as such an image, because their readers (image
viewers and editors, OpenImageIO, OSL's ``texture``) take 2D images.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from .._validation import InputError, describe

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = ["atlas_layout", "table_from_atlas", "table_to_atlas"]


def atlas_layout(shape: Sequence[int]) -> dict:
    """Where each table value sits in the 2D image of the ``png`` and ``exr`` exports.

    Parameters
    ----------
    shape : tuple of int
        Table shape (1 to 3 axes).

    Returns
    -------
    dict
        ``image_shape`` (rows, columns), ``tile_shape``, ``tiles`` (tile rows, tile columns) and a
        description. A 1D table is one image row; a 2D table is the image itself (row ↔ axis 0, column ↔
        axis 1); a 3D table of shape (n0, n1, n2) is a grid of ``ceil(sqrt(n0))`` tile columns, slice
        ``k`` (``table[k]``, n1 rows by n2 columns) at tile row ``k // columns`` and tile column
        ``k % columns``; tiles past the last slice are 0.
    """
    shape = tuple(int(n) for n in shape)
    if len(shape) == 1:
        tile, tiles = (1, shape[0]), (1, 1)
        text = "one image row: column i is table[i]"
    elif len(shape) == 2:
        tile, tiles = shape, (1, 1)
        text = "pixel (row r, column c) is table[r, c]"
    elif len(shape) == 3:
        columns = math.ceil(math.sqrt(shape[0]))
        tile, tiles = shape[1:], (math.ceil(shape[0] / columns), columns)
        text = (
            f"slices along axis 0 tiled row by row, {columns} per tile row: pixel "
            f"(R*{shape[1]} + r, C*{shape[2]} + c) is table[R*{columns} + C, r, c]; unused tiles are 0"
        )
    else:
        raise InputError(f"shape {describe(shape)} must have 1, 2 or 3 axes")
    return {
        "image_shape": [tile[0] * tiles[0], tile[1] * tiles[1]],
        "tile_shape": list(tile),
        "tiles": list(tiles),
        "slice_axis": 0 if len(shape) == 3 else None,
        "description": text,
    }


def table_to_atlas(table: ArrayLike) -> np.ndarray:
    """Lay a 1D/2D/3D table out as the 2D image described by :func:`atlas_layout` (same dtype)."""
    table = np.asarray(table)
    layout = atlas_layout(table.shape)
    if table.ndim < 3:
        return table.reshape(layout["image_shape"])
    (rows, columns), (h, w) = layout["tiles"], layout["tile_shape"]
    padded = np.zeros((rows * columns, h, w), dtype=table.dtype)
    padded[: table.shape[0]] = table
    # (tile row, tile column, r, c) -> (tile row, r, tile column, c) is the row-major image
    return padded.reshape(rows, columns, h, w).transpose(0, 2, 1, 3).reshape(rows * h, columns * w)


def table_from_atlas(image: ArrayLike, shape: Sequence[int]) -> np.ndarray:
    """Inverse of :func:`table_to_atlas`: the table of `shape` stored in the 2D `image`."""
    image = np.asarray(image)
    layout = atlas_layout(shape)
    if list(image.shape) != layout["image_shape"]:
        raise InputError(
            f"image has shape {image.shape}; a table of shape {tuple(shape)} needs {tuple(layout['image_shape'])}"
        )
    if len(shape) < 3:
        return image.reshape(shape)
    (rows, columns), (h, w) = layout["tiles"], layout["tile_shape"]
    tiles = image.reshape(rows, h, columns, w).transpose(0, 2, 1, 3).reshape(rows * columns, h, w)
    return tiles[: shape[0]]
