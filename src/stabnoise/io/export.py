"""Exports of a table for shaders and engines: .npy, raw float32, PNG, EXR, DDS, C, GLSL, HLSL, WGSL, OSL, web.

Every export writes its data file(s) and a JSON sidecar beside them, named after the output with
``.json`` appended (``noise.h`` → ``noise.h.json``, so that several formats of one table sit side by
side), that says how to read them back: shape, value bounds, axis order, seed, the measures CS/AC/BL of
the table and the stabnoise version. All files of one export appear together or not at all
(:func:`~stabnoise.io.files.atomic_write_group`): an existing file is refused (unless `overwrite`)
before anything is written, and an error or an interruption leaves nothing behind.

Formats
-------
``npy``
    The table as a NumPy ``.npy`` array, in its own dtype (the dtype a table file stores it in).
``raw``
    Little-endian float32 values in C order (the last axis varies fastest), no header: the texels of a
    1D, 2D or 3D texture whose width runs along the last table axis; the sidecar's ``texture`` gives
    width, height, depth, the byte offset of each texel and the import settings engines need
    (:mod:`stabnoise.io.textures`).
``png``
    16-bit grayscale; value ``v`` is stored as ``round((v - lo) / (hi - lo) * 65535)``. 1D tables are a
    single image row, 2D tables an image with row ↔ axis 0 and column ↔ axis 1, 3D tables a tiled atlas
    of the slices along axis 0 (the layout is in the sidecar, see :func:`atlas_layout`).
``exr``
    The same image (or atlas) as one float32 channel ``Y``, lossless; needs the optional ``OpenEXR``
    package (``pip install 'stabnoise[exr]'``).
``c``
    A C header (also valid C++): the table as a ``static const float`` array, its sizes and bounds as
    macros, and reference functions evaluating the quadratic B-spline noise, its analytic gradient and
    its fBm exactly as the library does.
``glsl``
    A self-contained GLSL ES 3.00 / GLSL 3.30 snippet with ``float stabnoise(vec2 p)`` (or ``float``/
    ``vec3`` for 1D/3D tables), ``stabnoise_gradient`` and ``stabnoise_fbm``, reading the table with
    ``texelFetch``; the texture data is written beside it as ``<output>.raw`` (float32, see ``raw``).
``glsl-vulkan``
    The same snippet for Vulkan (``#version 450``): the table declared with
    ``layout(set = GROUP, binding = BINDING)`` as a sampled image (or, with ``NAME_COMBINED_SAMPLER``
    defined, a combined image sampler); ``.raw`` texture beside it.
``hlsl``
    An HLSL include for Unity and Unreal (Shader Model 5.0 and later, no entry point):
    ``stabnoise(table, p)``, ``stabnoise_gradient(table, p)``, ``stabnoise_fbm(table, p, ...)`` taking the
    ``Texture2D<float>``/``Texture3D<float>``, or without it reading the global named by ``STABNOISE_TABLE``;
    read with ``Load``; ``.raw`` texture beside it.
``wgsl``
    A WGSL module for WebGPU, wgpu and Bevy (no entry point) with the table texture at
    ``@group(GROUP) @binding(BINDING)`` and the same three functions, read with ``textureLoad``;
    ``.raw`` texture beside it.
``web``
    A folder (the output) with a WebGL2 page, ``index.html`` and ``stabnoise.js``, that renders the
    ``glsl`` export written beside them (``stabnoise.glsl`` and its texture): serve the folder over HTTP
    and open the page. 2D tables and slices of 3D tables.
``dds``
    The ``raw`` texels behind a DirectDraw Surface header with the DX10 extension: an uncompressed
    ``DXGI_FORMAT_R32_FLOAT`` 1D, 2D or 3D texture (a real volume texture for 3D tables), one MIP level;
    the sidecar's ``texture`` says how to import it.
``osl``
    An Open Shading Language file that is both a shader (``NAME_shader``: a Blender, Arnold or RenderMan
    script node) and a function library (``NAME``, ``NAME_gradient``, ``NAME_fbm``), reading the table
    from a one-channel float32 TIFF written beside it as ``<output>.tif`` (3D tables as the ``png``
    atlas of slices) with closest-texel lookups at texel centres (:mod:`stabnoise.io.osl`).

The code comes from one template file per language, ``templates/noise.h``, ``noise.glsl``, ``noise.hlsl``,
``noise.wgsl`` and ``noise.osl`` (:mod:`stabnoise.io.code`, :mod:`stabnoise.io.osl`). The shader formats
refuse a table larger than their target's texture limits (:data:`~stabnoise.io.code.TEXTURE_LIMITS`).

Notes
-----
Every code export evaluates the noise the library defines: value ``table[i]`` sits at lattice
coordinate ``i``, the table wraps periodically, and along each axis

.. math::

    m = \\lceil p - \\tfrac12 \\rceil, \\quad t = m - (p - \\tfrac12), \\quad
    n(p) = \\tfrac{t^2}{2}\\, x_{m-1} + \\left(1 - \\tfrac{t^2}{2} - \\tfrac{(1-t)^2}{2}\\right) x_m
         + \\tfrac{(1-t)^2}{2}\\, x_{m+1}

with indices taken modulo the table size; 2D and 3D noise is the tensor product. Point component
``k`` indexes table axis ``k``. In a texture the last table axis runs along the width (texel ``x``), so
table value ``[i0, i1]`` is ``texelFetch(tex, ivec2(i1, i0), 0)``.

Every code export (and the web page) also holds, in a section of its own, the combinators over that
noise: ``NAME_ridged``, ``NAME_billow``, ``NAME_hybrid``, ``NAME_pingpong`` and ``NAME_warp``, the rules
of :class:`stabnoise.MultifractalNoise` and :class:`stabnoise.DomainWarpNoise` with the fBm's band
offsets (see :mod:`stabnoise.io.code`).

References
----------
.. [1] J.-C. Yoon and I.-K. Lee, "Stabilized Noise", Eurographics 2007 (short papers).
.. [2] R. L. Cook and T. DeRose, "Wavelet Noise", ACM SIGGRAPH 2005 (the quadratic B-spline evaluation).
"""

from __future__ import annotations

import contextlib
import dataclasses
import json
import math
import os
from importlib import resources
from pathlib import Path

import numpy as np

from .._validation import (
    InputError,
    check_choice,
    check_count,
    check_flag,
    check_within_bounds,
    describe,
    import_optional,
)
from .._version import __version__
from ..measures import measure
from ..table import as_table, table_and_bounds
from .atlas import atlas_layout, table_from_atlas, table_to_atlas
from .code import (
    DEFAULT_EXPORT_NAME,
    _check_float32,
    _check_name,
    c_header,
    check_binding,
    check_texture_size,
    glsl_source,
    hlsl_source,
    wgsl_source,
)
from .files import atomic_write_group
from .images import PNG_MAX, save_float_tiff, save_png16, to_uint16
from .osl import check_osl_name, osl_source, osl_texture_description
from .textures import IMPORT_SETTINGS, check_dds_size, dds_bytes, texture_layout

__all__ = [
    "DEFAULT_EXPORT_NAME",
    "EXPORT_FORMATS",
    "FORMAT_SUFFIXES",
    "PNG_MAX",
    "atlas_layout",
    "c_header",
    "export_metadata",
    "export_table",
    "glsl_source",
    "hlsl_source",
    "table_from_atlas",
    "table_to_atlas",
    "wgsl_source",
]

#: Formats :func:`export_table` writes.
EXPORT_FORMATS = ("npy", "raw", "png", "exr", "c", "glsl", "glsl-vulkan", "hlsl", "wgsl", "osl", "dds", "web")
#: File suffixes each file format accepts for its output (the first is the usual one); ``web`` writes a
#: folder, whatever its name.
FORMAT_SUFFIXES = {
    "npy": (".npy",),
    "raw": (".raw", ".f32", ".bin"),
    "png": (".png",),
    "exr": (".exr",),
    "c": (".h",),
    "glsl": (".glsl",),
    "glsl-vulkan": (".glsl",),
    "hlsl": (".hlsl", ".hlsli", ".ush"),
    "wgsl": (".wgsl",),
    "osl": (".osl",),
    "dds": (".dds",),
}
#: Formats that read the table from a texture written beside the code (``<output>.raw``).
_SHADER_FORMATS = ("glsl", "glsl-vulkan", "hlsl", "wgsl")
#: Formats whose texture is bound at a group (Vulkan: set) and binding the caller chooses.
_BOUND_FORMATS = ("glsl-vulkan", "wgsl")

_AXIS_ORDER = (
    "C order: the last axis varies fastest; point component k indexes table axis k; "
    "table value i sits at lattice coordinate i and the table wraps periodically"
)
#: Formats that store the values as float32 (the others keep them as they are or map them to levels).
_FLOAT32_FORMATS = ("raw", "exr", "c", *_SHADER_FORMATS, "osl", "dds", "web")
#: Formats whose code takes a name, and the check of that name (one name serves C and the shader
#: languages; OSL has reserved words of its own).
_CODE_FORMATS = {"c": _check_name, **dict.fromkeys(_SHADER_FORMATS, _check_name), "web": _check_name,
                 "osl": check_osl_name}
#: The web page's files (copied from templates/web) and the name of the GLSL export it renders.
_WEB_PAGE = ("index.html", "stabnoise.js")
_WEB_SHADER = "stabnoise.glsl"


# --- pure helpers: layout and metadata -------------------------------------------------------------


def export_metadata(table, *, bounds, format: str, files: dict, metadata: dict | None = None,
                    name: str | None = None, binding: tuple[int, int] | None = None) -> dict:
    """The JSON sidecar of an export.

    Parameters
    ----------
    table : ndarray
        The exported table (for ``npy``, in the dtype written).
    bounds : (float, float)
        Value bounds of the table (the noise's output range).
    format : str
        One of :data:`EXPORT_FORMATS`.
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
    metadata = dict(metadata or {})
    lo, hi = bounds
    sidecar = {
        "format": format,
        "files": dict(files),
        "shape": list(table.shape),
        "dtype": str(table.dtype) if format == "npy" else "float32",
        "byte_order": "little",
        "axis_order": _AXIS_ORDER,
        "bounds": [lo, hi],
        "seed": metadata.get("seed"),
        # a constant table has no measures (AC divides by its variance, 0) but is a table all the same
        "measures": None if np.ptp(table) == 0 else measure(
            table, bounds=bounds, periodic=metadata.get("periodic"), band_limit=metadata.get("band_limit")
        ).as_dict(),
        "evaluation": "quadratic B-spline: per axis m = ceil(p - 1/2), t = m - (p - 1/2), weights "
        "t^2/2, 1 - t^2/2 - (1-t)^2/2, (1-t)^2/2 on cells m-1, m, m+1 (mod size); tensor product",
        "stabnoise_version": __version__,
        "source": metadata,
    }
    if format in ("png", "exr"):
        sidecar["atlas"] = atlas_layout(table.shape)
    if format == "png":
        sidecar["encoding"] = f"16-bit grayscale; value = lo + (hi - lo) * pixel / {PNG_MAX}"
    elif format == "exr":
        sidecar["encoding"] = "one float32 channel 'Y' holding the table values"
    if name is not None:
        sidecar["name"] = name
    if format in (*_SHADER_FORMATS, "web"):
        sidecar["texture"] = _texture_description(table.shape, format, binding)
    elif format in ("raw", "dds"):
        sidecar["texture"] = {**texture_layout(table.shape), "import_settings": IMPORT_SETTINGS}
    elif format == "osl":
        sidecar["texture"] = osl_texture_description(table.shape)
    return sidecar


#: Per shader format: the texture type of 2D and 3D textures, the texel format, how it is read.
_TEXTURES = {
    "glsl": ("TEXTURE_2D (sampler2D)", "TEXTURE_3D (sampler3D)", "R32F (format RED, type FLOAT)", "texelFetch"),
    "glsl-vulkan": ("VK_IMAGE_TYPE_2D (texture2D)", "VK_IMAGE_TYPE_3D (texture3D)", "VK_FORMAT_R32_SFLOAT",
                    "texelFetch"),
    "hlsl": ("Texture2D<float>", "Texture3D<float>", "R32_FLOAT (DXGI_FORMAT_R32_FLOAT)", "Load"),
    "wgsl": ("texture_2d<f32>", "texture_3d<f32>", "r32float (sample type unfilterable-float)", "textureLoad"),
}


def _texture_description(shape, format: str, binding=None) -> dict:
    """How the shader export expects the ``.raw`` texture data to be uploaded (and, if bound, where)."""
    flat, volume, texel, read = _TEXTURES["glsl" if format == "web" else format]
    if len(shape) == 3:
        target, size = volume, {"width": shape[2], "height": shape[1], "depth": shape[0]}
    else:
        target, size = flat, {"width": shape[-1], "height": shape[0] if len(shape) == 2 else 1}
    description = {
        "target": target,
        "internal_format": texel,
        **size,
        "note": f"the last table axis runs along the texture width; read with {read}, no filtering or mipmaps",
    }
    if binding is not None:
        description["group" if format == "wgsl" else "set"], description["binding"] = binding
    return description


def _json_text(document, *, name: str = "metadata") -> str:
    """`document` as indented JSON with sorted keys; a value JSON cannot hold is an InputError."""
    return json.dumps(_plain_json(document, name), indent=2, sort_keys=True, allow_nan=False) + "\n"


def _plain_json(value, where: str):
    """`value` as plain JSON data (NumPy scalars and arrays, tuples and dataclasses converted).

    A number that is not finite (a measure of a table near the float range's ends) becomes ``null``:
    JSON has no NaN or infinity.
    """
    if isinstance(value, np.generic):
        value = value.item()
    elif isinstance(value, np.ndarray):
        value = value.tolist()
    elif dataclasses.is_dataclass(value) and not isinstance(value, type):
        value = dataclasses.asdict(value)
    if value is None or isinstance(value, (str, bool, int)):
        return value
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        plain = {}
        for key, item in value.items():
            if not isinstance(key, (str, int)) or isinstance(key, bool):
                raise InputError(f"{where} has key {describe(key)}; keys must be text")
            plain[str(key)] = _plain_json(item, f"{where}[{str(key)!r}]")
        return plain
    if isinstance(value, (list, tuple)):
        return [_plain_json(item, f"{where}[{i}]") for i, item in enumerate(value)]
    raise InputError(
        f"{where} is {describe(value)} ({type(value).__name__}); it must be JSON data: text, numbers, "
        "booleans, None, lists and dicts"
    )


# --- writing files ----------------------------------------------------------------------------------


def _output_path(output) -> Path:
    if not isinstance(output, (str, os.PathLike)):
        raise InputError(f"output must be a file name (a str or a path); got {describe(output)}")
    return Path(output)


def _format_for(output: Path, format) -> str:
    """The export format: `format` checked, or inferred from the output suffix (any case)."""
    if format is None:
        for choice, suffixes in FORMAT_SUFFIXES.items():
            if output.suffix.lower() in suffixes:
                return choice
        known = ", ".join(f"{s} ({f})" for f, ss in FORMAT_SUFFIXES.items() for s in ss)
        raise InputError(
            f"format not given and output suffix {output.suffix!r} is not one of {known} "
            "(a folder needs format 'web')"
        )
    format = check_choice(format, EXPORT_FORMATS, name="format")
    if format != "web" and output.suffix.lower() not in FORMAT_SUFFIXES[format]:
        raise InputError(
            f"output {str(output)!r} must end in {' or '.join(FORMAT_SUFFIXES[format])} for format {format!r}"
        )
    return format


def _beside(path: Path, suffix: str) -> Path:
    """`path` with `suffix` appended: ``n.h`` → ``n.h.json``, so that every format's files have own names."""
    return path.with_name(path.name + suffix)


def _outputs(output: Path, format: str) -> dict:
    """Role → path of every file of the export, the main output first."""
    if format == "web":
        shader = output / _WEB_SHADER
        page = {"page": output / _WEB_PAGE[0], "script": output / _WEB_PAGE[1], "shader": shader}
        return {**page, "sidecar": _beside(shader, ".json"), "texture": _beside(shader, ".raw")}
    if format in _SHADER_FORMATS:
        return {"shader": output, "sidecar": _beside(output, ".json"), "texture": _beside(output, ".raw")}
    if format == "osl":
        return {"shader": output, "sidecar": _beside(output, ".json"), "texture": _beside(output, ".tif")}
    return {"data": output, "sidecar": _beside(output, ".json")}


@contextlib.contextmanager
def _web_folder(folder: Path):
    """The output folder of a ``web`` export: created if missing, and removed again if the export fails."""
    if folder.is_dir():
        yield
        return
    if folder.exists():
        raise InputError(f"output {str(folder)!r} is a file; format 'web' writes a folder")
    if not folder.parent.is_dir():
        raise InputError(f"output {str(folder)!r}: folder {str(folder.parent)!r} does not exist")
    folder.mkdir()
    try:
        yield
    except BaseException:
        with contextlib.suppress(OSError):
            folder.rmdir()
        raise


def _openexr():
    return import_optional(
        "OpenEXR", "format 'exr' needs the optional OpenEXR package; install it with pip install 'stabnoise[exr]'",
        error=InputError,
    )


def _write_png(path: Path, table, bounds, sidecar_name: str) -> None:
    lo, hi = bounds
    levels = to_uint16(table_to_atlas(np.asarray(table, dtype=np.float64)), bounds)
    save_png16(path, levels, {"stabnoise": json.dumps({
        "shape": list(table.shape), "bounds": [lo, hi], "sidecar": sidecar_name,
        "encoding": f"value = lo + (hi - lo) * pixel / {PNG_MAX}", "version": __version__,
    }, sort_keys=True)})


def _write_exr(path: Path, table) -> None:
    OpenEXR = _openexr()
    atlas = np.ascontiguousarray(table_to_atlas(table), dtype=np.float32)
    header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage}
    OpenEXR.File(header, {"Y": atlas}).write(str(path))


def _write_npy(path: Path, table) -> None:
    # through a stream: np.save(path) appends ".npy" to a name that does not end in exactly ".npy"
    with open(path, "wb") as stream:
        np.save(stream, table, allow_pickle=False)


def _write_text(path: Path, text: str) -> None:
    with open(path, "w", encoding="utf-8", newline="\n") as stream:
        stream.write(text)


def _write_raw(path: Path, table) -> None:
    with open(path, "wb") as stream:
        stream.write(np.ascontiguousarray(table, dtype="<f4").tobytes())


def _write_page_file(path: Path, file_name: str) -> None:
    path.write_bytes((resources.files(__package__) / "templates" / "web" / file_name).read_bytes())


def export_table(table, output, *, format: str | None = None, bounds=None, metadata: dict | None = None,
                 dim: int | None = None, name: str = DEFAULT_EXPORT_NAME, group: int | None = None,
                 binding: int | None = None, overwrite: bool = False) -> list[Path]:
    """Write `table` for use outside Python, with a JSON sidecar, all files together or none.

    Parameters
    ----------
    table : (n0[, n1[, n2]]) array_like, Table or StabilizationResult
        The table (1D to 3D, even sizes, finite values inside `bounds`). A :class:`~stabnoise.Table`
        (a loaded file) or a :class:`~stabnoise.StabilizationResult` brings its bounds and metadata
        along.
    output : str or Path
        The main output file; its suffix must suit the format (see :data:`FORMAT_SUFFIXES`, any case).
        The sidecar is `output` with ``.json`` appended; the shader formats (``glsl``, ``glsl-vulkan``,
        ``hlsl``, ``wgsl``) also write their texture as `output` with ``.raw`` appended, ``osl`` as
        `output` with ``.tif`` appended. For ``web``, the folder to write (created if missing).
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
    declared = as_table(table)
    table, bounds = table_and_bounds(declared, bounds)
    if metadata is None:  # a Table (a loaded file, a stabilization result) brings its metadata along
        metadata = dict(declared.metadata)
    # the table in its own dtype, which npy keeps (a loaded file says which it held)
    own = np.asarray(declared.values, dtype=declared.stored_dtype)
    if metadata is not None and not isinstance(metadata, dict):
        raise InputError(f"metadata must be a dict; got {describe(metadata)}")
    metadata = _plain_json(dict(metadata or {}), "metadata")
    output = _output_path(output)
    format = _format_for(output, format)
    overwrite = check_flag(overwrite, name="overwrite")
    if dim is not None:
        dim = check_count(dim, name="dim", maximum=4)
    if dim is not None and dim != table.ndim:
        kind = f"{format} {dim}D" if format in _CODE_FORMATS else f"{dim}D"
        raise InputError(
            f"dim={describe(dim)}: cannot export a {table.ndim}D table (shape {table.shape}) as {kind}; "
            f"export a {dim}D table or ask for dim={table.ndim}"
        )
    if table.ndim > 3 and format != "npy":  # textures and shader languages have 1 to 3 axes
        raise InputError(
            f"format {format!r} holds 1D to 3D tables; got a {table.ndim}D table (shape {table.shape}): export it as "
            "npy, or render its noise (stabnoise render)"
        )
    if format == "web" and table.ndim == 1:
        raise InputError(f"format 'web' shows 2D tables and slices of 3D ones; got a 1D table (shape {table.shape})")
    code = format in _CODE_FORMATS
    if code:
        name = _CODE_FORMATS[format](name)
    if format in _BOUND_FORMATS:
        group, binding = check_binding(0 if group is None else group, 0 if binding is None else binding)
    elif group is not None or binding is not None:
        given = "group" if group is not None else "binding"
        raise InputError(
            f"{given} is for formats {' and '.join(map(repr, _BOUND_FORMATS))}, whose code declares where the texture "
            f"is bound; got {given}={describe(group if given == 'group' else binding)} with format {format!r}"
        )
    check_within_bounds(table, bounds, hint="pass bounds (--bounds LO,HI) that contain them")
    if format in _FLOAT32_FORMATS:
        _check_float32(table, format, bounds if format in (*_SHADER_FORMATS, "web", "osl") else None)
    check_texture_size(table.shape, format)
    if format == "exr":
        _openexr()
    if format == "dds":
        check_dds_size(table.shape)
    paths = _outputs(output, format)
    files = {role: path.name for role, path in paths.items() if role != "sidecar"}
    sidecar = export_metadata(own if format == "npy" else table, bounds=bounds, format=format, files=files,
                              metadata=metadata, name=name if code else None,
                              binding=(group, binding) if format in _BOUND_FORMATS else None)
    writers = {"sidecar": lambda p: _write_text(p, _json_text(sidecar)), "texture": lambda p: _write_raw(p, table)}
    if format == "npy":
        writers["data"] = lambda p: _write_npy(p, own)
    elif format == "raw":
        writers["data"] = lambda p: _write_raw(p, table)
    elif format == "png":
        writers["data"] = lambda p: _write_png(p, table, bounds, paths["sidecar"].name)
    elif format == "exr":
        writers["data"] = lambda p: _write_exr(p, table)
    elif format == "c":
        header = c_header(table, bounds=bounds, name=name, metadata=metadata)
        writers["data"] = lambda p: _write_text(p, header)
    elif format == "dds":
        writers["data"] = lambda p: p.write_bytes(dds_bytes(table))
    elif format == "osl":
        shader = osl_source(table, bounds=bounds, name=name, metadata=metadata, texture_file=paths["texture"].name)
        writers["shader"] = lambda p: _write_text(p, shader)
        writers["texture"] = lambda p: save_float_tiff(p, table_to_atlas(np.asarray(table, dtype=np.float32)))
    else:
        options = {"bounds": bounds, "name": name, "metadata": metadata, "texture_file": paths["texture"].name}
        if format == "hlsl":
            shader = hlsl_source(table, **options)
        elif format == "wgsl":
            shader = wgsl_source(table, group=group, binding=binding, **options)
        elif format == "glsl-vulkan":
            shader = glsl_source(table, vulkan=True, group=group, binding=binding, **options)
        else:
            shader = glsl_source(table, **options)
        writers["shader"] = lambda p: _write_text(p, shader)
        if format == "web":
            writers["page"] = lambda p: _write_page_file(p, _WEB_PAGE[0])
            writers["script"] = lambda p: _write_page_file(p, _WEB_PAGE[1])
    folder = _web_folder(output) if format == "web" else contextlib.nullcontext()
    with folder, atomic_write_group(list(paths.values()), overwrite=overwrite) as temporaries:
        for role, temporary in zip(paths, temporaries):
            writers[role](temporary)
    return list(paths.values())
