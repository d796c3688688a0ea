"""The table as a GPU texture file: its texel layout, a DDS writer and the import settings engines need.

A table of shape ``(n0)``, ``(n0, n1)`` or ``(n0, n1, n2)`` is a 1D, 2D or 3D texture whose width runs
along the last table axis: width ``n_last``, height ``n0`` (2D) or ``n1`` (3D), depth ``n0`` (3D), and
texel ``(x, y, z)`` is table value ``[z, y, x]`` (``[y, x]``, ``[x]``). The ``raw`` export is exactly
those texels, float32 little-endian, x fastest; the ``dds`` export is the same bytes behind a DirectDraw
Surface header with the DX10 extension [1]_ (``DXGI_FORMAT_R32_FLOAT``, a ``TEXTURE1D``/``2D``/``3D``
resource, one MIP level), which DirectX tools and engines that read DDS load as a real 3D texture.

No well-kept Python KTX2 writer installs from the package registries (``pyktx``, the Khronos
bindings, needs the native libktx to build), so KTX2 is not written; DDS is small enough to write here
and is checked against OpenImageIO's reader in the tests.

References
----------
.. [1] Microsoft, "DDS programming guide" and "DDS_HEADER_DXT10 structure", Direct3D 11 documentation.
"""

from __future__ import annotations

import struct
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from .._validation import InputError
from .code import TEXTURE_LIMITS

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = ["DDS_HEADER_BYTES", "DDS_SIZE_LIMITS", "IMPORT_SETTINGS", "check_dds_size", "dds_bytes", "texture_layout"]

#: Import settings every engine needs for a table texture: the code reads single texels as data.
IMPORT_SETTINGS = {
    "format": "R32F: one 32-bit float channel (DXGI_FORMAT_R32_FLOAT, VK_FORMAT_R32_SFLOAT, WebGPU "
    "r32float, OpenGL R32F, Unity TextureFormat.RFloat)",
    "filter": "point (nearest): the shaders load single texels, so filtering must not mix them",
    "mipmaps": "none: one level; the shaders read level 0",
    "colour_space": "linear, not sRGB, no colour management: the texels are data, not colours",
    "wrap": "repeat (the shaders wrap the indices themselves; repeat keeps any sampler harmless)",
    "compression": "none (block compression would change the values)",
    "engines": {
        "Unity": "new Texture3D(width, height, depth, TextureFormat.RFloat, false) (Texture2D(width, height, "
        "TextureFormat.RFloat, false, true) for 1D/2D), filterMode = FilterMode.Point, wrapMode = "
        "TextureWrapMode.Repeat, SetPixelData(the .raw bytes, 0), Apply(false)",
        "Unreal": "texture settings: Filter Nearest, Mip Gen Settings NoMipmaps, sRGB off, Compression "
        "Settings Single Float (R32F) (HDR where that is not offered), Address Wrap",
        "WebGPU/Bevy": "TextureFormat r32float, dimension 1d/2d/3d, one mip level, read with textureLoad (no sampler)",
        "Vulkan": "VK_FORMAT_R32_SFLOAT, VK_IMAGE_TYPE_1D/2D/3D, mipLevels 1, read with texelFetch",
        "OpenGL/WebGL2": "internal format R32F, format RED, type FLOAT, GL_NEAREST, no mipmaps",
    },
}

#: Size of a DDS file's header: magic, DDS_HEADER and DDS_HEADER_DXT10.
DDS_HEADER_BYTES = 4 + 124 + 20

#: Largest size along any axis of a 1D, 2D and 3D texture that Direct3D 11 (feature level 11_0, what
#: DDS targets) guarantees: the limits of the HLSL export (D3D11_REQ_TEXTURE1D_U_DIMENSION and
#: ..._TEXTURE2D_U_OR_V_DIMENSION are both 16384, ..._TEXTURE3D_U_V_OR_W_DIMENSION 2048).
_D3D11_FLAT, _D3D11_VOLUME, _ = TEXTURE_LIMITS["hlsl"]
DDS_SIZE_LIMITS = {1: _D3D11_FLAT, 2: _D3D11_FLAT, 3: _D3D11_VOLUME}

_DDSD_CAPS, _DDSD_HEIGHT, _DDSD_WIDTH, _DDSD_PITCH = 0x1, 0x2, 0x4, 0x8
_DDSD_PIXELFORMAT, _DDSD_MIPMAPCOUNT, _DDSD_DEPTH = 0x1000, 0x20000, 0x800000
_DDPF_FOURCC = 0x4
_DDSCAPS_COMPLEX, _DDSCAPS_TEXTURE, _DDSCAPS2_VOLUME = 0x8, 0x1000, 0x200000
_DXGI_FORMAT_R32_FLOAT = 41
_RESOURCE_DIMENSION = {1: 2, 2: 3, 3: 4}  # D3D10_RESOURCE_DIMENSION_TEXTURE1D / 2D / 3D


def texture_layout(shape: Sequence[int]) -> dict:
    """Size and texel order of the texture holding a table of `shape` (the ``raw`` and ``dds`` bytes).

    Returns
    -------
    dict
        ``dimension`` (1D/2D/3D), ``width``, ``height``, ``depth``, ``texel`` (which table value texel
        (x, y, z) is), ``byte_offset`` (where texel (x, y, z) starts) and ``texel_format``.
    """
    shape = tuple(int(n) for n in shape)
    dim = len(shape)
    width, height, depth = shape[-1], shape[-2] if dim >= 2 else 1, shape[0] if dim == 3 else 1
    return {
        "dimension": f"{dim}D",
        "width": width,
        "height": height,
        "depth": depth,
        "texel": {1: "texel x is table[x]", 2: "texel (x, y) is table[y, x]", 3: "texel (x, y, z) is table[z, y, x]"}[
            dim
        ],
        "byte_offset": f"4 * (x + {width} * (y + {height} * z)) (x fastest, then y, then z: the table in C order)",
        "texel_format": "float32, little-endian, no padding between rows or slices",
    }


def check_dds_size(shape: Sequence[int]) -> None:
    """Refuse a table whose texture exceeds the Direct3D 11 size limit of its dimension (:data:`DDS_SIZE_LIMITS`)."""
    limit = DDS_SIZE_LIMITS[len(shape)]
    if max(shape) > limit:
        raise InputError(
            f"table of shape {tuple(shape)} is too large for format 'dds': a {len(shape)}D texture may have at "
            f"most {limit} texels along each axis (Direct3D 11); export it as raw instead"
        )


def dds_bytes(table: ArrayLike) -> bytes:
    """A DDS file holding `table` as an uncompressed R32_FLOAT 1D, 2D or 3D texture with one MIP level.

    The header is DDS_HEADER with the ``DX10`` four-character code and DDS_HEADER_DXT10 (format
    ``DXGI_FORMAT_R32_FLOAT``, resource dimension ``TEXTURE1D``/``2D``/``3D``, array size 1); the data
    are the texels of :func:`texture_layout`, rows of ``4 * width`` bytes, slice after slice.
    """
    table = np.asarray(table)
    layout = texture_layout(table.shape)
    width, height, depth = layout["width"], layout["height"], layout["depth"]
    volume = table.ndim == 3
    flags = _DDSD_CAPS | _DDSD_HEIGHT | _DDSD_WIDTH | _DDSD_PITCH | _DDSD_PIXELFORMAT | _DDSD_MIPMAPCOUNT
    pixel_format = struct.pack("<II4s5I", 32, _DDPF_FOURCC, b"DX10", 0, 0, 0, 0, 0)
    header = struct.pack(
        "<7I44x32s5I",
        124,
        flags | (_DDSD_DEPTH if volume else 0),
        height,
        width,
        4 * width,
        depth if volume else 0,
        1,
        pixel_format,
        _DDSCAPS_TEXTURE | (_DDSCAPS_COMPLEX if volume else 0),
        _DDSCAPS2_VOLUME if volume else 0,
        0,
        0,
        0,
    )
    dx10 = struct.pack("<5I", _DXGI_FORMAT_R32_FLOAT, _RESOURCE_DIMENSION[table.ndim], 0, 1, 0)
    return b"DDS " + header + dx10 + np.ascontiguousarray(table, dtype="<f4").tobytes()
