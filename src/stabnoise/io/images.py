"""Images of noise and tables: 16-bit grayscale PNG with the value mapping in its text chunk, float32 TIFF."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .files import atomic_write

__all__ = ["PIECE", "PNG_MAX", "PNG_MAX_PIXELS", "save_float_tiff", "save_png16", "to_uint16", "write_png16"]

#: Largest 16-bit pixel value: the upper bound of the value range maps to it.
PNG_MAX = 65535


#: Values converted at a time by :func:`to_uint16`: its float64 scratch stays at 2 MiB for any image size.
PIECE = 2**18

#: Pixels of the largest image Pillow opens by default (``PIL.Image.MAX_IMAGE_PIXELS``, its
#: decompression-bomb limit: beyond it Pillow warns, beyond twice it refuses); the PNGs stabnoise writes
#: stay within it so that they open anywhere.
PNG_MAX_PIXELS = 89_478_485


def to_uint16(values: np.ndarray, value_range: tuple[float, float], *, out: np.ndarray | None = None) -> np.ndarray:
    """Map `values` linearly from ``value_range`` (lo → 0, hi → 65535), rounding to nearest.

    The arithmetic is float64 on pieces of :data:`PIECE` values, so the memory beyond the input and the
    16-bit result is a few MiB whatever the size; `out` (uint16, the shape of `values`) receives the
    pixels if given (a region of a larger image, say).
    """
    values = np.asarray(values)
    if out is None:
        out = np.empty(values.shape, dtype=np.uint16)
    lo, hi = value_range
    if not hi > lo:
        out[...] = 0
        return out
    scale = PNG_MAX / (hi - lo)
    source = values.reshape(-1) if values.flags.c_contiguous else np.ascontiguousarray(values).reshape(-1)
    target = out.reshape(-1) if out.flags.c_contiguous else None
    pixels = target if target is not None else np.empty(source.size, dtype=np.uint16)
    scratch = np.empty(min(PIECE, source.size))
    for start in range(0, source.size, PIECE):
        piece = scratch[: min(PIECE, source.size - start)]
        np.subtract(source[start : start + piece.size], lo, out=piece, dtype=np.float64)
        piece *= scale
        np.rint(piece, out=piece)
        # Values are within the range by construction; clipping only absorbs the last rounding error.
        np.clip(piece, 0, PNG_MAX, out=piece)
        pixels[start : start + piece.size] = piece
    if target is None:
        out[...] = pixels.reshape(values.shape)
    return out


def save_png16(path: Path, image: np.ndarray, text: dict) -> None:
    """Save a 2D uint16 array as a 16-bit grayscale PNG with `text` in its text chunk (not atomic)."""
    from PIL import Image, PngImagePlugin  # Pillow is needed only where images are written

    info = PngImagePlugin.PngInfo()
    for key, value in text.items():
        info.add_text(key, str(value))
    # Pillow maps its 16-bit mode onto the array's own memory (no copy of a large image); "I;16" is little-endian
    pixels = np.ascontiguousarray(image, dtype="<u2")
    picture = Image.frombuffer("I;16", (pixels.shape[1], pixels.shape[0]), pixels, "raw", "I;16", 0, 1)
    picture.save(path, format="PNG", pnginfo=info)


def write_png16(path: Path, image: np.ndarray, text: dict, *, overwrite: bool) -> None:
    """:func:`save_png16` through a temporary file renamed into place."""
    with atomic_write(path, overwrite=overwrite) as temporary:
        save_png16(temporary, image, text)


def save_float_tiff(path: Path, image: np.ndarray) -> None:
    """Save a 2D array as a one-channel 32-bit float TIFF, uncompressed, little-endian (not atomic)."""
    from PIL import Image

    # a float32 array becomes mode "F", which Pillow writes as 32-bit IEEE float samples (SampleFormat 3)
    Image.fromarray(np.ascontiguousarray(image, dtype=np.float32)).save(path, format="TIFF")
