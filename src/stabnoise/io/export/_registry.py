"""The export formats: one record per format, holding everything the exporter and the CLI know of it.

A record (:class:`ExportFormat`) says which suffixes the output takes, which files the export writes
beside it, which tables and options the format accepts, what it refuses (float32 range, texture size),
how its files are written and what its sidecar adds. :data:`FORMATS` holds them in the order of
:data:`EXPORT_FORMATS`; :func:`~stabnoise.io.export.export_table` reads only the record.
"""

from __future__ import annotations

import dataclasses
import functools
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..._validation import InputError, check_choice
from ..code import _check_name, check_texture_size
from ..images import PNG_MAX
from ..osl import check_osl_name
from ..textures import check_dds_size
from . import _binary, _code_files, _sidecar
from ._sidecar import ShaderTexture

if TYPE_CHECKING:
    from ._binary import Export, Writers


@dataclasses.dataclass(frozen=True)
class ExportFormat:
    """One export format.

    Attributes
    ----------
    name : str
        The format's name (``--format``).
    description : str
        What it writes, for the CLI's help.
    suffixes : tuple of str
        Suffixes its output may end in (any case; the first is the usual one). Empty for a format that
        writes a folder.
    files : tuple of (str, str)
        Role and name of every file written, the main output first: the suffix appended to the output
        (``""`` for the output itself, ``".json"`` for the sidecar), or for a folder the file's name in it.
    write : callable
        ``write(export)`` → role → function writing that file to a path (the sidecar's excepted); the
        export has ``table``, ``own``, ``bounds``, ``name``, ``metadata``, ``group``, ``binding`` and
        ``paths``.
    sidecar : callable
        ``sidecar(shape, binding)`` → the entries the format adds to the common sidecar (`binding`: None,
        or ``{binding_key: group, "binding": binding}``).
    dims : tuple of int, optional
        The numbers of table axes it holds; None for any.
    dims_text : str
        What it holds, said when a table with too few axes is refused.
    float32 : bool
        It stores the values as float32 (which must hold them).
    float32_bounds : bool
        It writes the bounds as float32 too.
    own_dtype : bool
        It keeps the table in the dtype it is stored in (a table file's), not float64 or float32.
    check_name : callable, optional
        The check of the name prefixing the code's names; None for a format without code.
    binding_key : str, optional
        The word for the group of its texture binding (``"group"``, ``"set"``); None for a format whose
        code declares no binding.
    check_size : callable, optional
        ``check_size(shape)`` refuses a table beyond the format's size limits, or a format that cannot
        be written here (``exr`` without OpenEXR).
    folder : bool
        The output is a folder.
    """

    name: str
    description: str
    suffixes: tuple[str, ...]
    files: tuple[tuple[str, str], ...]
    write: Callable[[Export], Writers]
    sidecar: Callable[..., dict] = _sidecar.no_entries
    dims: tuple[int, ...] | None = (1, 2, 3)
    dims_text: str = "holds 1D to 3D tables"
    float32: bool = True
    float32_bounds: bool = False
    own_dtype: bool = False
    check_name: Callable[[object], str] | None = None
    binding_key: str | None = None
    check_size: Callable[[Sequence[int]], None] | None = None
    folder: bool = False

    def paths(self, output: Path) -> dict[str, Path]:
        """Role → path of every file of an export to `output`, the main output first."""
        if self.folder:
            return {role: output / file_name for role, file_name in self.files}
        return {role: output.with_name(output.name + suffix) for role, suffix in self.files}


_DATA = (("data", ""), ("sidecar", ".json"))
_SHADER = (("shader", ""), ("sidecar", ".json"), ("texture", ".raw"))
_CODE: dict[str, Any] = {"check_name": _check_name, "float32_bounds": True}


def _shader_texture(flat: str, volume: str, texel: str, read: str) -> Callable[..., dict]:
    return functools.partial(_sidecar.shader_texture_entries, texture=ShaderTexture(flat, volume, texel, read))


_GLSL_TEXTURE = _shader_texture(
    "TEXTURE_2D (sampler2D)", "TEXTURE_3D (sampler3D)", "R32F (format RED, type FLOAT)", "texelFetch"
)


def _size_limit(format: str) -> Callable[[Sequence[int]], None]:
    return functools.partial(check_texture_size, format=format)


def _openexr_present(shape: Sequence[int]) -> None:
    _binary.openexr()


_FORMAT_LIST = (
    ExportFormat(
        "npy",
        "the table in its own dtype",
        (".npy",),
        _DATA,
        _binary.npy_files,
        dims=None,
        float32=False,
        own_dtype=True,
    ),
    ExportFormat(
        "raw",
        "little-endian float32, C order",
        (".raw", ".f32", ".bin"),
        _DATA,
        _binary.raw_files,
        sidecar=_sidecar.file_texture_entries,
    ),
    ExportFormat(
        "png",
        "16-bit grayscale (3D as an atlas of slices)",
        (".png",),
        _DATA,
        _binary.png_files,
        float32=False,
        sidecar=functools.partial(
            _sidecar.image_entries, encoding=f"16-bit grayscale; value = lo + (hi - lo) * pixel / {PNG_MAX}"
        ),
    ),
    ExportFormat(
        "exr",
        'the same image as float32 (pip install "stabnoise[exr]")',
        (".exr",),
        _DATA,
        _binary.exr_files,
        sidecar=functools.partial(_sidecar.image_entries, encoding="one float32 channel 'Y' holding the table values"),
        check_size=_openexr_present,
    ),
    ExportFormat(
        "c",
        "a C/C++ header with reference functions (noise, gradient, fBm)",
        (".h",),
        _DATA,
        _code_files.c_files,
        check_name=_check_name,
    ),
    ExportFormat(
        "glsl",
        "a GLSL ES 3.00/3.30 snippet and its .raw texture",
        (".glsl",),
        _SHADER,
        _code_files.glsl_files,
        sidecar=_GLSL_TEXTURE,
        **_CODE,
    ),
    ExportFormat(
        "glsl-vulkan",
        "the snippet for Vulkan (#version 450, layout(set, binding))",
        (".glsl",),
        _SHADER,
        _code_files.glsl_vulkan_files,
        binding_key="set",
        check_size=_size_limit("glsl-vulkan"),
        **_CODE,
        sidecar=_shader_texture(
            "VK_IMAGE_TYPE_2D (texture2D)", "VK_IMAGE_TYPE_3D (texture3D)", "VK_FORMAT_R32_SFLOAT", "texelFetch"
        ),
    ),
    ExportFormat(
        "hlsl",
        "an HLSL include for Unity and Unreal",
        (".hlsl", ".hlsli", ".ush"),
        _SHADER,
        _code_files.hlsl_files,
        check_size=_size_limit("hlsl"),
        **_CODE,
        sidecar=_shader_texture("Texture2D<float>", "Texture3D<float>", "R32_FLOAT (DXGI_FORMAT_R32_FLOAT)", "Load"),
    ),
    ExportFormat(
        "wgsl",
        "a WGSL module for WebGPU",
        (".wgsl",),
        _SHADER,
        _code_files.wgsl_files,
        binding_key="group",
        check_size=_size_limit("wgsl"),
        **_CODE,
        sidecar=_shader_texture(
            "texture_2d<f32>", "texture_3d<f32>", "r32float (sample type unfilterable-float)", "textureLoad"
        ),
    ),
    ExportFormat(
        "osl",
        "an OSL shader and function file and its float32 .tif texture",
        (".osl",),
        (("shader", ""), ("sidecar", ".json"), ("texture", ".tif")),
        _code_files.osl_files,
        sidecar=_sidecar.osl_entries,
        check_name=check_osl_name,
        float32_bounds=True,
    ),
    ExportFormat(
        "dds",
        "an R32F 1D/2D/3D DDS texture",
        (".dds",),
        _DATA,
        _binary.dds_files,
        sidecar=_sidecar.file_texture_entries,
        check_size=check_dds_size,
    ),
    ExportFormat(
        "web",
        "a folder with a WebGL2 page that renders the GLSL export",
        (),
        (
            ("page", _code_files.WEB_PAGE[0]),
            ("script", _code_files.WEB_PAGE[1]),
            ("shader", _code_files.WEB_SHADER),
            ("sidecar", _code_files.WEB_SHADER + ".json"),
            ("texture", _code_files.WEB_SHADER + ".raw"),
        ),
        _code_files.web_files,
        sidecar=_GLSL_TEXTURE,
        dims=(2, 3),
        dims_text="shows 2D tables and slices of 3D ones",
        folder=True,
        **_CODE,
    ),
)

#: The export formats by name, in the order of :data:`EXPORT_FORMATS`.
FORMATS = {record.name: record for record in _FORMAT_LIST}
#: Formats :func:`~stabnoise.io.export.export_table` writes.
EXPORT_FORMATS = tuple(FORMATS)
#: File suffixes each file format accepts for its output (the first is the usual one); ``web`` writes a
#: folder, whatever its name.
FORMAT_SUFFIXES = {record.name: record.suffixes for record in _FORMAT_LIST if not record.folder}


def format_for(output: Path, format: str | None) -> ExportFormat:
    """The record of the export format: `format` checked, or inferred from the output suffix (any case)."""
    if format is None:
        for choice, suffixes in FORMAT_SUFFIXES.items():
            if output.suffix.lower() in suffixes:
                return FORMATS[choice]
        known = ", ".join(f"{s} ({f})" for f, ss in FORMAT_SUFFIXES.items() for s in ss)
        raise InputError(
            f"format not given and output suffix {output.suffix!r} is not one of {known} (a folder needs format 'web')"
        )
    record = FORMATS[check_choice(format, EXPORT_FORMATS, name="format")]
    if not record.folder and output.suffix.lower() not in record.suffixes:
        raise InputError(
            f"output {str(output)!r} must end in {' or '.join(record.suffixes)} for format {record.name!r}"
        )
    return record


def writes_folder(format: object) -> bool:
    """Whether the export format named `format` (any case; None: inferred from the suffix) writes a folder."""
    record = FORMATS.get(format.lower()) if isinstance(format, str) else None
    return record is not None and record.folder


def format_help() -> str:
    """The help of ``--format``: each format and what it writes, and the suffixes that choose one."""
    usual = dict.fromkeys(record.suffixes[0] for record in _FORMAT_LIST if record.suffixes)
    described = "; ".join(f"{record.name}: {record.description}" for record in _FORMAT_LIST)
    return f"{described} (default: from the output's suffix: {' '.join(usual)})."
