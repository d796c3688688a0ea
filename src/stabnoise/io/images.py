"""Images of noise and tables: 16-bit grayscale PNG with the value mapping in its text chunk, float32 TIFF."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .files import atomic_write

__all__ = ["PNG_MAX", "save_float_tiff", "save_png16", "to_uint16", "write_png16"]

#: Largest 16-bit pixel value: the upper bound of the value range maps to it.
PNG_MAX = 65535


def to_uint16(values: np.ndarray, value_range) -> np.ndarray:
    """Map `values` linearly from ``value_range`` (lo → 0, hi → 65535), rounding to nearest."""
    lo, hi = value_range
    if not hi > lo:
        return np.zeros(values.shape, dtype=np.uint16)
    scaled = np.rint((values.astype(np.float64) - lo) * (PNG_MAX / (hi - lo)))
    # Values are within the range by construction; clipping only absorbs the last rounding error.
    return np.clip(scaled, 0, PNG_MAX).astype(np.uint16)


def save_png16(path: Path, image: np.ndarray, text: dict) -> None:
    """Save a 2D uint16 array as a 16-bit grayscale PNG with `text` in its text chunk (not atomic)."""
    from PIL import Image, PngImagePlugin  # Pillow is needed only where images are written

    info = PngImagePlugin.PngInfo()
    for key, value in text.items():
        info.add_text(key, str(value))
    Image.fromarray(np.ascontiguousarray(image, dtype=np.uint16)).save(path, format="PNG", pnginfo=info)


def write_png16(path: Path, image: np.ndarray, text: dict, *, overwrite: bool) -> None:
    """:func:`save_png16` through a temporary file renamed into place."""
    with atomic_write(path, overwrite=overwrite) as temporary:
        save_png16(temporary, image, text)


def save_float_tiff(path: Path, image: np.ndarray) -> None:
    """Save a 2D array as a one-channel 32-bit float TIFF, uncompressed, little-endian (not atomic)."""
    from PIL import Image

    # a float32 array becomes mode "F", which Pillow writes as 32-bit IEEE float samples (SampleFormat 3)
    Image.fromarray(np.ascontiguousarray(image, dtype=np.float32)).save(path, format="TIFF")
