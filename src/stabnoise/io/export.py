"""Exports of a table for shaders and engines: ``.npy``, raw float32, 16-bit PNG, float EXR, C, GLSL.

Every export writes its data file(s) and a JSON sidecar beside them (``<output stem>.json``) that says
how to read them back: shape, value bounds, axis order, seed, the measures CS/AC/BL of the table and the
stabnoise version. All files of one export are written atomically together: an existing file is
refused (unless `overwrite`) before anything is written, and an error leaves nothing behind.

Formats
-------
``npy``
    The table as a NumPy ``.npy`` array, in its own dtype.
``raw``
    Little-endian float32 values in C order (the last axis varies fastest), no header.
``png``
    16-bit grayscale; value ``v`` is stored as ``round((v - lo) / (hi - lo) * 65535)``. 1D tables are a
    single image row, 2D tables an image with row ↔ axis 0 and column ↔ axis 1, 3D tables a tiled atlas
    of the slices along axis 0 (the layout is in the sidecar, see :func:`atlas_layout`).
``exr``
    The same image (or atlas) as one float32 channel ``Y``, lossless; needs the optional ``OpenEXR``
    package (``pip install 'stabnoise[exr]'``).
``c``
    A C header: the table as a ``static const float`` array, its sizes and bounds as macros, and a
    reference function evaluating the quadratic B-spline noise exactly as the library does.
``glsl``
    A self-contained GLSL ES 3.00 / GLSL 3.30 snippet with ``float stabnoise(vec2 p)`` (or ``float``/
    ``vec3`` for 1D/3D tables) and an fBm helper, reading the table with ``texelFetch``; the texture data
    is written beside it as ``<output stem>.raw`` (float32, see ``raw``).

Notes
-----
Both code exports evaluate the noise the library defines: value ``table[i]`` sits at lattice
coordinate ``i``, the table wraps periodically, and along each axis

.. math::

    m = \\lceil p - \\tfrac12 \\rceil, \\quad t = m - (p - \\tfrac12), \\quad
    n(p) = \\tfrac{t^2}{2}\\, x_{m-1} + \\left(1 - \\tfrac{t^2}{2} - \\tfrac{(1-t)^2}{2}\\right) x_m
         + \\tfrac{(1-t)^2}{2}\\, x_{m+1}

with indices taken modulo the table size; 2D and 3D noise is the tensor product. Point component
``k`` indexes table axis ``k``. In a texture the last table axis runs along the width (texel ``x``), so
table value ``[i0, i1]`` is ``texelFetch(tex, ivec2(i1, i0), 0)``.

References
----------
.. [1] J.-C. Yoon and I.-K. Lee, "Stabilized Noise", Eurographics 2007 (short papers).
.. [2] R. L. Cook and T. DeRose, "Wavelet Noise", ACM SIGGRAPH 2005 (the quadratic B-spline evaluation).
"""

from __future__ import annotations

import contextlib
import json
import math
import re
from pathlib import Path

import numpy as np

from .._validation import InputError, as_table, check_bounds, check_choice, check_within_bounds, describe
from .._version import __version__
from ..noise.fractal import DEFAULT_GAIN, DEFAULT_LACUNARITY, DEFAULT_OCTAVES, MAX_OCTAVES, octave_offsets
from .images import PNG_MAX, save_png16, to_uint16
from ..measures import measure
from .files import atomic_write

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
    "table_from_atlas",
    "table_to_atlas",
]

#: Formats :func:`export_table` writes.
EXPORT_FORMATS = ("npy", "raw", "png", "exr", "c", "glsl")
#: File suffixes each format accepts for its output (the first is the usual one).
FORMAT_SUFFIXES = {
    "npy": (".npy",),
    "raw": (".raw", ".f32", ".bin"),
    "png": (".png",),
    "exr": (".exr",),
    "c": (".h",),
    "glsl": (".glsl",),
}
#: Default prefix of the names in the C and GLSL exports (functions ``stabnoise``, ``stabnoise_fbm``).
DEFAULT_EXPORT_NAME = "stabnoise"

_AXIS_ORDER = (
    "C order: the last axis varies fastest; point component k indexes table axis k; "
    "table value i sits at lattice coordinate i and the table wraps periodically"
)
_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")


# --- pure helpers: layout, metadata and source text -------------------------------------------------


def atlas_layout(shape) -> dict:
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


def table_to_atlas(table) -> np.ndarray:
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


def table_from_atlas(image, shape) -> np.ndarray:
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


def export_metadata(table, *, bounds, format: str, files: dict, metadata: dict | None = None) -> dict:
    """The JSON sidecar of an export.

    Parameters
    ----------
    table : ndarray
        The exported table.
    bounds : (float, float)
        Value bounds of the table (the noise's output range).
    format : str
        One of :data:`EXPORT_FORMATS`.
    files : dict
        Role (``"data"``, ``"shader"``, ``"texture"``) → file name, relative to the sidecar.
    metadata : dict, optional
        Metadata the table file declared; its ``seed`` is copied and the whole dict kept as ``source``.

    Returns
    -------
    dict
        ``format, files, shape, dtype, byte_order, axis_order, bounds, seed, measures, evaluation,
        stabnoise_version, source`` and, for ``png``/``exr``, ``atlas`` and ``encoding``.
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
        "measures": measure(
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
    if format == "glsl":
        sidecar["texture"] = _texture_description(table.shape)
    return sidecar


def _texture_description(shape) -> dict:
    """How the GLSL snippet expects the ``.raw`` texture data to be uploaded."""
    if len(shape) == 3:
        target, size = "TEXTURE_3D (sampler3D)", {"width": shape[2], "height": shape[1], "depth": shape[0]}
    else:
        target, size = "TEXTURE_2D (sampler2D)", {"width": shape[-1], "height": shape[0] if len(shape) == 2 else 1}
    return {
        "target": target,
        "internal_format": "R32F (format RED, type FLOAT)",
        **size,
        "note": "the last table axis runs along the texture width; read with texelFetch, no filtering",
    }


def _header_lines(table, bounds, metadata) -> list[str]:
    """Lines (without comment markers) that open both code exports."""
    lo, hi = bounds
    seed = (metadata or {}).get("seed")
    return [
        f"stabnoise {__version__}: quadratic B-spline noise of a {'x'.join(map(str, table.shape))} table.",
        f"Values lie in [{lo!r}, {hi!r}] (the noise's output range); seed: {seed if seed is not None else 'unknown'}.",
        "Point component k indexes table axis k; table value i sits at lattice coordinate i; periodic.",
        "Per axis: m = ceil(p - 1/2), t = m - (p - 1/2); weights t^2/2, 1 - t^2/2 - (1-t)^2/2, (1-t)^2/2",
        "on cells m-1, m, m+1 (mod size); 2D/3D is the tensor product (Yoon & Lee 2007, Cook & DeRose 2005).",
    ]


def _resolve_bounds(table, bounds) -> tuple[float, float]:
    """`bounds` checked, or by default the table's min and max (the range TableNoise gives it)."""
    if bounds is not None:
        return check_bounds(bounds)
    low, high = float(table.min()), float(table.max())
    if not low < high:
        raise InputError(f"table is constant (every value is {low:g}); pass bounds (--bounds LO,HI) to export it")
    return low, high


def _check_name(name) -> str:
    if not isinstance(name, str) or not _IDENTIFIER.match(name) or name.lower().startswith("gl_"):
        raise InputError(
            "name must be a C/GLSL identifier (letters, digits, '_', not starting with a digit or 'gl_'); "
            f"got {describe(name)}"
        )
    return name


def _loop_sum(dims: int, fetch: str, scalar: str, indent: str) -> list[str]:
    """Lines summing ``w0[i] * w1[j] * ... * fetch`` over the 3^dims neighbouring cells."""
    index = "ijk"[:dims]
    lines = [f"{indent}{scalar} value = 0.0;"]
    for depth, variable in enumerate(index):
        lines.append(f"{indent}{'    ' * depth}for (int {variable} = 0; {variable} < 3; ++{variable})")
    weights = " * ".join(f"w{k}[{variable}]" for k, variable in enumerate(index))
    lines.append(f"{indent}{'    ' * dims}value += {weights} * {fetch};")
    lines.append(f"{indent}return value;")
    return lines


def c_header(table, *, bounds=None, name: str = DEFAULT_EXPORT_NAME, metadata: dict | None = None) -> str:
    """C header holding `table` and a reference function evaluating its quadratic B-spline noise.

    Parameters
    ----------
    table : (n0[, n1[, n2]]) array_like
        The table; stored as float32 (9 significant digits, which round-trip exactly).
    bounds : (float, float), optional
        Value bounds, written as ``NAME_LO``/``NAME_HI`` (default: the table's min and max).
    name : str
        Prefix of every name: array ``NAME_table``, macros ``NAME_DIM``, ``NAME_SIZE0``..., function
        ``double NAME(double x0[, double x1[, double x2]])``.
    metadata : dict, optional
        The table's metadata (its ``seed`` goes into the header comment).

    Returns
    -------
    str
        C99 source; include it in one translation unit and link with ``-lm``.
    """
    table = as_table(table)
    bounds = _resolve_bounds(table, bounds)
    name = _check_name(name)
    macro, dims = name.upper(), table.ndim
    values = np.asarray(table, dtype=np.float32).ravel()
    rows = [
        "    " + " ".join(f"{float(v):.9g}f," for v in values[start : start + 8])
        for start in range(0, values.size, 8)
    ]
    arguments = ", ".join(f"double x{k}" for k in range(dims))
    flat = "c0[i]"
    for k in range(1, dims):
        flat = f"({flat} * {macro}_SIZE{k} + c{k}[{'ijk'[k]}])"
    lines = ["/*", *(f" * {line}" for line in _header_lines(table, bounds, metadata)), " */"]
    lines += [f"#ifndef {macro}_H", f"#define {macro}_H", "", "#include <math.h>", ""]
    lines += [f"#define {macro}_DIM {dims}"]
    lines += [f"#define {macro}_SIZE{k} {n}" for k, n in enumerate(table.shape)]
    lines += [f"#define {macro}_LO {bounds[0]!r}", f"#define {macro}_HI {bounds[1]!r}", ""]
    lines += ["/* The table in C order (the last axis varies fastest). */"]
    sizes = " * ".join(f"{macro}_SIZE{k}" for k in range(dims))
    lines += [f"static const float {name}_table[{sizes}] = {{", *rows, "};", ""]
    lines += [
        "/* Cells m-1, m, m+1 (wrapped into [0, n)) and their quadratic B-spline weights along one axis. */",
        f"static void {name}_axis(double p, long n, long cells[3], double weights[3])",
        "{",
        "    double m = ceil(p - 0.5);",
        "    double t = m - (p - 0.5);",
        "    long c = (long)fmod(m, (double)n);",
        "    if (c < 0) c += n;",
        "    weights[0] = 0.5 * t * t;",
        "    weights[1] = 1.0 - 0.5 * t * t - 0.5 * (1.0 - t) * (1.0 - t);",
        "    weights[2] = 0.5 * (1.0 - t) * (1.0 - t);",
        "    cells[0] = c == 0 ? n - 1 : c - 1;",
        "    cells[1] = c;",
        "    cells[2] = c == n - 1 ? 0 : c + 1;",
        "}",
        "",
        f"/* The noise at point (x0, ...): x_k indexes table axis k; the value lies in [{macro}_LO, {macro}_HI]. */",
        f"static double {name}({arguments})",
        "{",
        f"    long c0[3]{''.join(f', c{k}[3]' for k in range(1, dims))};",
        f"    double w0[3]{''.join(f', w{k}[3]' for k in range(1, dims))};",
        *(f"    {name}_axis(x{k}, {macro}_SIZE{k}, c{k}, w{k});" for k in range(dims)),
        *_loop_sum(dims, f"{name}_table[{flat}]", "double", "    "),
        "}",
        "",
        f"#endif /* {macro}_H */",
        "",
    ]
    return "\n".join(lines)


def glsl_source(table, *, bounds=None, name: str = DEFAULT_EXPORT_NAME, metadata: dict | None = None,
                texture_file: str | None = None) -> str:
    """Self-contained GLSL ES 3.00 / GLSL 3.30 snippet evaluating the noise of `table` on the GPU.

    Parameters
    ----------
    table : (n0[, n1[, n2]]) array_like
        The table; only its shape goes into the source (the values come from the texture).
    bounds : (float, float), optional
        Value bounds, written as ``NAME_LO``/``NAME_HI`` (default: the table's min and max).
    name : str
        Function ``float NAME(vec2 p)`` (``float``/``vec3`` for 1D/3D tables), ``NAME_fbm`` and the
        sampler uniform ``NAME_table``.
    metadata : dict, optional
        The table's metadata (its ``seed`` goes into the header comment).
    texture_file : str, optional
        Name of the texture data file, mentioned in the header comment.

    Returns
    -------
    str
        GLSL without a ``#version`` line: put ``#version 300 es`` or ``#version 330`` before it.

    Notes
    -----
    The sampler is a ``sampler2D`` (1D, 2D tables) or ``sampler3D`` (3D tables) holding an R32F texture
    whose width runs along the last table axis. The fBm helper is :func:`stabnoise.fbm` of the table
    noise with its default options (band offsets, no rotation, no normalization):

    .. math:: f(p) = \\sum_{b=0}^{B-1} g^b\\, n(\\lambda^b p + o_b),

    with gain ``g``, lacunarity ``λ`` and the per-band offsets ``o_b`` of
    :func:`stabnoise.fractal.octave_offsets`, embedded for up to
    :data:`~stabnoise.fractal.MAX_OCTAVES` bands (defaults
    :data:`~stabnoise.fractal.DEFAULT_OCTAVES`, ``DEFAULT_LACUNARITY``, ``DEFAULT_GAIN``); its range is
    ``[lo, hi]`` times ``sum g^b`` for a positive gain.
    """
    table = as_table(table)
    bounds = _resolve_bounds(table, bounds)
    name = _check_name(name)
    macro, dims = name.upper(), table.ndim
    point = {1: "float", 2: "vec2", 3: "vec3"}[dims]
    sampler = "sampler3D" if dims == 3 else "sampler2D"
    # table axis k runs along texture coordinate dims-1-k; a 1D table is a texture one texel high
    components = ["p"] if dims == 1 else ["p.x", "p.y", "p.z"][:dims]
    extents = {1: ["size.x"], 2: ["size.y", "size.x"], 3: ["size.z", "size.y", "size.x"]}[dims]
    cells = ", ".join(f"c{k}[{'ijk'[k]}]" for k in reversed(range(dims)))
    texel = {1: "ivec2(c0[i], 0)", 2: f"ivec2({cells})", 3: f"ivec3({cells})"}[dims]
    texture_note = f" ({texture_file})" if texture_file else ""
    shape = table.shape
    upload = (
        f"width {shape[-1]}, height {shape[0] if dims == 2 else 1}" if dims < 3
        else f"width {shape[2]}, height {shape[1]}, depth {shape[0]}"
    )
    lines = [*(f"// {line}" for line in _header_lines(table, bounds, metadata))]
    lines += [
        "//",
        "// GLSL ES 3.00 and GLSL 3.30: put `#version 300 es` or `#version 330` before this snippet.",
        f"// Bind the table{texture_note}, little-endian float32 in C order, as an R32F {sampler} of",
        f"// {upload} (the last table axis runs along the width); it is read with texelFetch only,",
        "// so no filtering or mipmaps are needed.",
        "",
        "#ifdef GL_ES",
        "precision highp float;",
        "precision highp int;",
        f"precision highp {sampler};",
        "#endif",
        "",
        f"uniform highp {sampler} {name}_table;",
        "",
        f"#define {macro}_LO {_glsl_float(bounds[0])}",
        f"#define {macro}_HI {_glsl_float(bounds[1])}",
        f"#define {macro}_FBM_OCTAVES {DEFAULT_OCTAVES}",
        f"#define {macro}_FBM_LACUNARITY {_glsl_float(DEFAULT_LACUNARITY)}",
        f"#define {macro}_FBM_GAIN {_glsl_float(DEFAULT_GAIN)}",
        f"#define {macro}_MAX_OCTAVES {MAX_OCTAVES}",
        "",
        "// Cells m-1, m, m+1 (wrapped into [0, n)) and their quadratic B-spline weights along one axis.",
        f"void {name}_axis(float p, int n, out ivec3 cells, out vec3 weights)",
        "{",
        "    float m = ceil(p - 0.5);",
        "    float t = m - (p - 0.5);",
        "    weights = vec3(0.5 * t * t, 1.0 - 0.5 * t * t - 0.5 * (1.0 - t) * (1.0 - t), 0.5 * (1.0 - t) * (1.0 - t));",
        "    float size = float(n);",
        "    // floor-based modulo: GLSL leaves % of negative integers undefined",
        "    int c = int(m - size * floor(m / size));",
        "    if (c >= n) c -= n;  // a rounding of the division can land one period off",
        "    if (c < 0) c += n;",
        "    cells = ivec3(c == 0 ? n - 1 : c - 1, c, c == n - 1 ? 0 : c + 1);",
        "}",
        "",
        f"// The noise at p: component k indexes table axis k; the value lies in [{macro}_LO, {macro}_HI].",
        f"float {name}({point} p)",
        "{",
        f"    ivec{3 if dims == 3 else 2} size = textureSize({name}_table, 0);",
        f"    ivec3 c0{''.join(f', c{k}' for k in range(1, dims))};",
        f"    vec3 w0{''.join(f', w{k}' for k in range(1, dims))};",
        *(f"    {name}_axis({components[k]}, {extents[k]}, c{k}, w{k});" for k in range(dims)),
        *_loop_sum(dims, f"texelFetch({name}_table, {texel}, 0).r", "float", "    "),
        "}",
        "",
        "// Per-band offsets o_b (lattice units), so that the lattices of the bands do not line up.",
        f"const {point} {name}_band_offsets[{MAX_OCTAVES}] = {point}[{MAX_OCTAVES}](",
        *_glsl_rows(octave_offsets(MAX_OCTAVES, dims), point),
        ");",
        "",
        "// Fractal sum of `octaves` bands (at most MAX_OCTAVES): sum of gain^b * noise(lacunarity^b * p + o_b),",
        "// as stabnoise.fbm with its default options; for gain > 0 the range is [LO, HI] times sum gain^b.",
        f"float {name}_fbm({point} p, int octaves, float lacunarity, float gain)",
        "{",
        "    float value = 0.0;",
        "    float amplitude = 1.0;",
        "    float frequency = 1.0;",
        f"    for (int b = 0; b < min(octaves, {macro}_MAX_OCTAVES); ++b) {{",
        f"        value += amplitude * {name}(frequency * p + {name}_band_offsets[b]);",
        "        frequency *= lacunarity;",
        "        amplitude *= gain;",
        "    }",
        "    return value;",
        "}",
        "",
        f"float {name}_fbm({point} p)",
        "{",
        f"    return {name}_fbm(p, {macro}_FBM_OCTAVES, {macro}_FBM_LACUNARITY, {macro}_FBM_GAIN);",
        "}",
        "",
    ]
    return "\n".join(lines)


def _glsl_rows(values, point: str) -> list[str]:
    """Constructor arguments ``vec2(a, b),`` ... for a GLSL array of `point` values (no trailing comma)."""
    items = [
        _glsl_float(row[0]) if point == "float" else f"{point}({', '.join(_glsl_float(v) for v in row)})"
        for row in np.atleast_2d(values)
    ]
    return [f"    {item}{',' if i < len(items) - 1 else ''}" for i, item in enumerate(items)]


def _glsl_float(value: float) -> str:
    """A GLSL float literal (always with a decimal point or exponent)."""
    text = repr(float(value))
    return text if any(ch in text for ch in ".e") else text + ".0"


# --- writing files ----------------------------------------------------------------------------------


def _format_for(output: Path, format) -> str:
    """The export format: `format` checked, or inferred from the output suffix."""
    if format is None:
        for choice, suffixes in FORMAT_SUFFIXES.items():
            if output.suffix.lower() in suffixes:
                return choice
        known = ", ".join(f"{s} ({f})" for f, ss in FORMAT_SUFFIXES.items() for s in ss)
        raise InputError(f"format not given and output suffix {output.suffix!r} is not one of {known}")
    format = check_choice(format, EXPORT_FORMATS, name="format")
    if output.suffix.lower() not in FORMAT_SUFFIXES[format]:
        raise InputError(
            f"output {str(output)!r} must end in {' or '.join(FORMAT_SUFFIXES[format])} for format {format!r}"
        )
    return format


def _check_inside(table, bounds) -> None:
    check_within_bounds(table, bounds, hint="pass bounds (--bounds LO,HI) that contain them")


def _write_png(path: Path, table, bounds, sidecar_name: str) -> None:
    lo, hi = bounds
    levels = to_uint16(table_to_atlas(np.asarray(table, dtype=np.float64)), bounds)
    save_png16(path, levels, {"stabnoise": json.dumps({
        "shape": list(table.shape), "bounds": [lo, hi], "sidecar": sidecar_name,
        "encoding": f"value = lo + (hi - lo) * pixel / {PNG_MAX}", "version": __version__,
    }, sort_keys=True)})


def _write_exr(path: Path, table, bounds) -> None:
    try:
        import OpenEXR
    except ImportError as error:
        raise InputError(
            "format 'exr' needs the optional OpenEXR package; install it with pip install 'stabnoise[exr]'"
        ) from error
    atlas = np.ascontiguousarray(table_to_atlas(table), dtype=np.float32)
    header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage}
    OpenEXR.File(header, {"Y": atlas}).write(str(path))


def _write_text(path: Path, text: str) -> None:
    with open(path, "w", encoding="utf-8", newline="\n") as stream:
        stream.write(text)


def _write_raw(path: Path, table) -> None:
    with open(path, "wb") as stream:
        stream.write(np.ascontiguousarray(table, dtype="<f4").tobytes())


def export_table(table, output, *, format: str | None = None, bounds=None, metadata: dict | None = None,
                 dims: int | None = None, name: str = DEFAULT_EXPORT_NAME, overwrite: bool = False) -> list[Path]:
    """Write `table` for use outside Python, with a JSON sidecar, atomically.

    Parameters
    ----------
    table : (n0[, n1[, n2]]) array_like or LoadedTable
        The table (1D to 3D, even sizes, finite values inside `bounds`). A
        :class:`~stabnoise.tables.LoadedTable` brings its bounds and metadata along.
    output : str or Path
        The main output file; its suffix must suit the format (see :data:`FORMAT_SUFFIXES`). The
        sidecar is ``output`` with suffix ``.json``; ``glsl`` also writes its texture as ``.raw``.
    format : {'npy', 'raw', 'png', 'exr', 'c', 'glsl'}, optional
        Default: inferred from the output suffix.
    bounds : (float, float), optional
        Value bounds; default: those the table declares, else its min and max, as
        :class:`~stabnoise.TableNoise` takes them (so that exports and ``stabnoise render`` agree).
    metadata : dict, optional
        The table's metadata (seed, method, ...), copied into the sidecar.
    dims : int, optional
        Number of table axes the caller expects (for example 2 for a shader using ``vec2``); a table
        with another number is refused instead of exported.
    name : str
        Prefix of the names in the ``c`` and ``glsl`` exports.
    overwrite : bool
        Replace existing files; otherwise an existing output or sidecar is an error.

    Returns
    -------
    list of Path
        The files written, the main output first.

    Raises
    ------
    InputError
        Unknown format, unsuitable suffix, wrong number of axes, values outside the bounds, an existing
        file without `overwrite`, a missing or unwritable folder. Nothing is written then.
    """
    if hasattr(table, "table") and hasattr(table, "bounds"):
        bounds = bounds if bounds is not None else table.bounds
        metadata = metadata if metadata is not None else getattr(table, "metadata", None)
        table = table.table
    table = as_table(table)
    bounds = _resolve_bounds(table, bounds)
    output = Path(output)
    format = _format_for(output, format)
    if dims is not None and dims != table.ndim:
        kind = f"{format} {dims}D" if format in ("c", "glsl") else f"{dims}D"
        raise InputError(
            f"dims={describe(dims)}: cannot export a {table.ndim}D table (shape {table.shape}) as {kind}; "
            f"export a {dims}D table or ask for dims={table.ndim}"
        )
    if format in ("c", "glsl"):
        name = _check_name(name)
    _check_inside(table, bounds)
    sidecar_path = output.with_suffix(".json")
    if sidecar_path == output:
        raise InputError(f"output {str(output)!r} must not end in .json: that name is kept for the sidecar")
    texture_path = output.with_suffix(".raw")
    files = {"data": output.name}
    if format == "glsl":
        files = {"shader": output.name, "texture": texture_path.name}
    sidecar = export_metadata(table, bounds=bounds, format=format, files=files, metadata=metadata)

    # output first (it is reported first); its writer depends on the format
    writers = {output: None, sidecar_path: lambda p: _write_text(p, json.dumps(sidecar, indent=2, sort_keys=True) + "\n")}
    if format == "npy":
        writers[output] = lambda p: np.save(p, table)
    elif format == "raw":
        writers[output] = lambda p: _write_raw(p, table)
    elif format == "png":
        writers[output] = lambda p: _write_png(p, table, bounds, sidecar_path.name)
    elif format == "exr":
        writers[output] = lambda p: _write_exr(p, table, bounds)
    elif format == "c":
        writers[output] = lambda p: _write_text(p, c_header(table, bounds=bounds, name=name, metadata=metadata))
    else:
        writers[output] = lambda p: _write_text(
            p, glsl_source(table, bounds=bounds, name=name, metadata=metadata, texture_file=texture_path.name))
        writers[texture_path] = lambda p: _write_raw(p, table)
    with contextlib.ExitStack() as stack:
        # enter every file first, so that an existing one is refused before anything is written
        temporaries = {path: stack.enter_context(atomic_write(path, overwrite=overwrite)) for path in writers}
        for path, write in writers.items():
            write(temporaries[path])
    return list(writers)
