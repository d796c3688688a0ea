"""C, GLSL, HLSL and WGSL source of a table's noise, made from the template files in ``templates/``.

One template per language: ``noise.h`` (C), ``noise.glsl`` (GLSL ES 3.00 / 3.30 and, with a
``layout(set, binding)``, Vulkan GLSL), ``noise.hlsl`` and ``noise.wgsl``. A template is the exported
code as it stands, with two additions the exporter resolves: blocks ``#if DIM == k`` /
``#elif DIM == k`` / ``#endif``, of which the branch for the table's dimension is kept, and ``${fields}``
(name, sizes, bounds, values; :class:`string.Template`). Every float is written as a literal that reads
back exactly (``-1.0f``, not ``-1f``), metadata text (the seed) as text that cannot end a comment, and
the name must be one every language can take.

Each defines ``NAME(p)``, its analytic gradient ``NAME_gradient(p)``, both in one pass
``NAME_value_gradient(p)`` and the fBm ``NAME_fbm(p, octaves, lacunarity, gain)``, evaluating the noise
the library defines, as the Notes of :mod:`stabnoise.io.export` state it. A section of its own holds the
combinators over the noise, as :class:`~stabnoise.noise.multifractal.MultifractalNoise` and
:class:`~stabnoise.noise.warp.DomainWarpNoise` define them: ``NAME_ridged(p, octaves, lacunarity, gain,
offset, ridge_gain)``, ``NAME_billow(p, octaves, lacunarity, gain)``, ``NAME_hybrid(p, ..., offset)``,
``NAME_pingpong(p, ..., strength)`` and ``NAME_warp(p, amplitude, octaves, lacunarity, gain)``, with
their defaults as ``NAME_RIDGED_OFFSET``, ``NAME_RIDGE_GAIN``, ``NAME_HYBRID_OFFSET``,
``NAME_PINGPONG_STRENGTH`` and ``NAME_WARP_AMPLITUDE``. The shaders read the table
from a texture with integer texel loads (``texelFetch``, ``Load``, ``textureLoad``), so no filtering or
mipmap setting changes the values.

References
----------
.. [1] J.-C. Yoon and I.-K. Lee, "Stabilized Noise", Eurographics 2007 (short papers).
.. [2] R. L. Cook and T. DeRose, "Wavelet Noise", ACM SIGGRAPH 2005 (the quadratic B-spline evaluation).
"""

from __future__ import annotations

import dataclasses
import functools
import json
import re
import string
from collections.abc import Iterable, Mapping, Sequence
from importlib import resources
from typing import TYPE_CHECKING, Any

import numpy as np

from .._validation import InputError, check_count, describe
from .._version import __version__
from ..noise.fractal import (
    DEFAULT_GAIN,
    DEFAULT_LACUNARITY,
    DEFAULT_OCTAVES,
    MAX_OCTAVES,
    octave_offsets,
)
from ..noise.multifractal import (
    DEFAULT_HYBRID_OFFSET,
    DEFAULT_PINGPONG_STRENGTH,
    DEFAULT_RIDGE_GAIN,
    DEFAULT_RIDGED_OFFSET,
)
from ..noise.warp import DEFAULT_WARP_AMPLITUDE, warp_shifts
from ..table import table_and_bounds
from ._identifiers import reserved_reason

if TYPE_CHECKING:
    from ..noise.base import TableLike

__all__ = [
    "DEFAULT_EXPORT_NAME",
    "TEXTURE_LIMITS",
    "c_header",
    "check_binding",
    "check_texture_size",
    "glsl_source",
    "hlsl_source",
    "wgsl_source",
]

#: Default prefix of the names in the C and GLSL exports (functions ``stabnoise``, ``stabnoise_fbm``).
DEFAULT_EXPORT_NAME = "stabnoise"

_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
_FLOAT32_MAX = float(np.finfo(np.float32).max)


def _check_name(name: object) -> str:
    """`name` if every name the code exports derives from it validly in C and GLSL."""
    if not isinstance(name, str) or not _IDENTIFIER.match(name):
        raise InputError(
            "name must be a C/GLSL/HLSL/WGSL identifier (letters, digits and '_', not starting with a digit); "
            f"got {describe(name)}"
        )
    reason = reserved_reason(name, _template_names())
    if reason is not None:
        raise InputError(
            f"name {name!r} is {reason}, so the exported code would not compile; choose another, "
            f"for example {'_'.join(['noise', *re.findall('[A-Za-z0-9]+', name)])!r}"
        )
    return name


# --- the code templates -----------------------------------------------------------------------------

_DIM_BRANCH = re.compile(r"#(if|elif) DIM == ([123])")
_CONDITIONAL = re.compile(r"#\s*(if|ifdef|ifndef|elif|else|endif)\b")
_PLACEHOLDER = re.compile(r"\w*\$\{\w+\}\w*")  # with the name parts around it (NAME_LO)
_COMMENT = re.compile(r"/\*.*?\*/|//[^\n]*", re.DOTALL)


def _template(file_name: str) -> str:
    return (resources.files(__package__) / "templates" / file_name).read_text(encoding="utf-8")


def _select_dim(text: str, dim: int) -> str:
    """`text` with each ``#if DIM == k`` / ``#elif DIM == k`` / ``#endif`` block cut to the branch for `dim`.

    These blocks are the templates' own and are resolved here, so that an export holds only the code
    of its dimension; every other preprocessor line belongs to the exported code and stays (a DIM block
    therefore holds no other conditional).
    """
    kept, branch = [], None
    for line in text.splitlines(keepends=True):
        directive = line.rstrip("\n")
        match = _DIM_BRANCH.fullmatch(directive)
        if match:
            if (match[1] == "if") != (branch is None):
                raise RuntimeError(f"template: {directive!r} out of place")
            branch = int(match[2])
        elif branch is not None and _CONDITIONAL.match(directive):
            if directive != "#endif":
                raise RuntimeError(f"template: {directive!r} inside a DIM block")
            branch = None
        elif branch in (None, dim):
            kept.append(line)
    if branch is not None:
        raise RuntimeError("template: a DIM block has no #endif")
    return "".join(kept)


def _render(file_name: str, dim: int, fields: dict) -> str:
    """The template `file_name` for a `dim`-D table with its ``${fields}`` filled in.

    The DIM blocks are resolved first, so that field values (seed text, say) are never read as blocks.
    """
    return string.Template(_select_dim(_template(file_name), dim)).substitute(fields)


#: The template files, one per language.
_TEMPLATES = ("noise.h", "noise.glsl", "noise.hlsl", "noise.wgsl")

#: Names the web page's own shader declares around the snippet (templates/web/stabnoise.js).
_PAGE_SHADER_NAMES = frozenset(
    {"corner", "scale", "offset", "height", "depth", "lo", "hi", "fbm", "color", "sample_index"}
)


@functools.cache
def _template_names() -> frozenset[str]:
    """Identifiers the exported code declares or calls (outside comments, directives and ``.member``)."""
    names = set(_PAGE_SHADER_NAMES)
    for file_name in _TEMPLATES:
        code = _COMMENT.sub(" ", _PLACEHOLDER.sub(" ", _template(file_name)))
        code = "\n".join(line for line in code.splitlines() if not line.lstrip().startswith("#"))
        names |= set(re.findall(r"(?<![.\w])[A-Za-z_]\w*", code))
    return frozenset(names)


def _with_point(text: str) -> str:
    """`text` (a number) as a floating literal: ``-1`` alone is an integer in C and GLSL."""
    return text if any(ch in text for ch in ".e") else text + ".0"


def _float_literal(value: float) -> str:
    """A C double / GLSL float literal: Python's shortest round-trip form (``1.0``, ``-0.0``, ``1e-30``)."""
    return _with_point(repr(float(value)))


def _c_float(value: float) -> str:
    """A C ``float`` literal that reads back as exactly the float32 `value` (9 significant digits)."""
    return _with_point(f"{float(value):.9g}") + "f"


def _comment_text(value: object) -> str:
    """`value` as text that can neither end nor break a C or GLSL comment.

    Printable ASCII without ``*/``, ``/*`` or a backslash stays as it is; anything else (a newline,
    ``*/``, non-ASCII) is written as a JSON string with ``/`` escaped as ``\\u002f``, which any JSON
    parser reads back.
    """
    text = str(value)
    if text.isascii() and text.isprintable() and not any(s in text for s in ("*/", "/*", "\\")):
        return text
    return json.dumps(text).replace("/", "\\u002f")


def _common_fields(
    table: np.ndarray,
    bounds: tuple[float, float],
    name: str,
    metadata: Mapping[str, Any] | None,
) -> dict:
    """The fields both templates share: the table's description, its sizes and the names."""
    seed = (metadata or {}).get("seed")
    fields = {
        "version": __version__,
        "shape": "x".join(map(str, table.shape)),
        "seed": _comment_text(seed) if seed is not None else "unknown",
        "lo": _float_literal(bounds[0]),
        "hi": _float_literal(bounds[1]),
        "name": name,
        "NAME": name.upper(),
        "dim": table.ndim,
    }
    fields.update({f"size{k}": n for k, n in enumerate(table.shape)})
    return fields


def _vector_rows(rows: Iterable[Sequence[float]], vector: str | None, separator: str) -> str:
    """Rows of vectors as initializer lines: ``{a, b}`` (C, `vector` None), ``vec2(a, b)``, or ``a`` in 1D."""
    items = [separator.join(_float_literal(v) for v in row) for row in rows]
    lines = [
        "{" + item + "}" if vector is None else item if len(row) == 1 else f"{vector}({item})"
        for item, row in zip(items, rows)
    ]
    return ",\n".join(f"    {line}" for line in lines)


def _fbm_fields(dim: int, vector: str | None, separator: str = ", ") -> dict:
    """The fBm defaults and the per-band offsets, each written as `vector` (``vec2`` → ``vec2(a, b)``).

    Without `vector`, each offset is a C initializer ``{a, b}``; in 1D a shader offset is the number alone.
    """
    return {
        "octaves": DEFAULT_OCTAVES,
        "lacunarity": _float_literal(DEFAULT_LACUNARITY),
        "gain": _float_literal(DEFAULT_GAIN),
        "max_octaves": MAX_OCTAVES,
        "band_offsets": _vector_rows(octave_offsets(MAX_OCTAVES, dim), vector, separator),
    }


def _combinator_fields(dim: int, vector: str | None, separator: str = ", ") -> dict:
    """The combinators' defaults and the warp's shifts ``c_k`` (as :func:`_fbm_fields` writes offsets)."""
    return {
        "ridged_offset": _float_literal(DEFAULT_RIDGED_OFFSET),
        "ridge_gain": _float_literal(DEFAULT_RIDGE_GAIN),
        "hybrid_offset": _float_literal(DEFAULT_HYBRID_OFFSET),
        "pingpong_strength": _float_literal(DEFAULT_PINGPONG_STRENGTH),
        "warp_amplitude": _float_literal(DEFAULT_WARP_AMPLITUDE),
        "warp_shifts": _vector_rows(warp_shifts(dim), vector, separator),
        "c_params": ", ".join(f"double x{k}" for k in range(dim)),
        "c_point": "{" + ", ".join(f"x{k}" for k in range(dim)) + "}",
    }


def c_header(
    table: TableLike,
    *,
    bounds: tuple[float, float] | None = None,
    name: str = DEFAULT_EXPORT_NAME,
    metadata: dict | None = None,
) -> str:
    """C header holding `table` and reference functions evaluating its noise, gradient and fBm.

    Parameters
    ----------
    table : (n0[, n1[, n2]]) array_like
        The table; stored as float32 literals of 9 significant digits, which read back exactly. The
        functions compute in double on these float32 values: they match the library's noise of
        ``table.astype(numpy.float32)`` to 1e-12, and that of a float64 `table` within the rounding
        (value: ``2**-24 * max|table|``; fBm: that times the sum of the band gains; gradient: twice it).
    bounds : (float, float), optional
        Value bounds, written as ``NAME_LO``/``NAME_HI`` (default: declared, else (-1, 1)).
    name : str
        Prefix of every name: array ``NAME_table``, macros ``NAME_DIM``, ``NAME_SIZE0``...,
        ``NAME_FBM_OCTAVES``, ``NAME_FBM_LACUNARITY``, ``NAME_FBM_GAIN``, and the functions
        ``double NAME(double x0[, double x1[, double x2]])``, ``NAME_gradient(x0, ..., double g[d])``
        (1D: ``double NAME_gradient(double x0)``), ``NAME_value_gradient(x0, ..., double r[1 + d])``
        (value, then gradient) and ``double NAME_fbm(x0, ..., int octaves, double lacunarity, double gain)``.
    metadata : dict, optional
        The table's metadata (its ``seed`` goes into the header comment).

    Returns
    -------
    str
        C99 source (from ``templates/noise.h``), also valid C++; include it and link with ``-lm``. The
        functions are ``static inline``, so unused ones cost nothing and raise no warning.
    """
    table, bounds = table_and_bounds(table, bounds)
    name = _check_name(name)
    _check_float32(table, "c")
    values = np.asarray(table, dtype=np.float32).ravel()
    rows = [
        "    " + " ".join(f"{_c_float(v)}," for v in values[start : start + 8]) for start in range(0, values.size, 8)
    ]
    fields = {
        **_common_fields(table, bounds, name, metadata),
        **_fbm_fields(table.ndim, None),
        **_combinator_fields(table.ndim, None),
        "values": "\n".join(rows),
    }
    return _render("noise.h", table.ndim, fields)


@dataclasses.dataclass(frozen=True)
class _Shader:
    """What a shader language calls the exported code's types."""

    template: str
    points: tuple[str, str, str]  # the point (and gradient) type of a 1D, 2D, 3D table
    textures: tuple[str, str]  # the texture of a 1D or 2D table, and of a 3D one
    vectors: tuple[str, str, str]  # vectors of 2, 3, 4 floats: (value, gradient) of a 1D, 2D, 3D table


_SHADERS = {
    "glsl": _Shader("noise.glsl", ("float", "vec2", "vec3"), ("sampler2D", "sampler3D"), ("vec2", "vec3", "vec4")),
    "hlsl": _Shader(
        "noise.hlsl",
        ("float", "float2", "float3"),
        ("Texture2D<float>", "Texture3D<float>"),
        ("float2", "float3", "float4"),
    ),
    "wgsl": _Shader(
        "noise.wgsl",
        ("f32", "vec2<f32>", "vec3<f32>"),
        ("texture_2d<f32>", "texture_3d<f32>"),
        ("vec2<f32>", "vec3<f32>", "vec4<f32>"),
    ),
}

#: Largest texture side each shader format accepts, for tables stored as 2D textures (1D and 2D tables)
#: and as 3D textures, with where the limit comes from: the size every device of the target supports.
TEXTURE_LIMITS = {
    "glsl-vulkan": (4096, 256, "Vulkan's guaranteed maxImageDimension2D / maxImageDimension3D"),
    "hlsl": (16384, 2048, "Direct3D 11's texture limits (D3D11_REQ_TEXTURE2D_U_OR_V_DIMENSION / TEXTURE3D)"),
    "wgsl": (8192, 2048, "WebGPU's default maxTextureDimension2D / maxTextureDimension3D"),
}

#: WebGPU's default maxBindGroups (Vulkan guarantees as many descriptor sets) and maxBindingsPerBindGroup.
MAX_BIND_GROUPS = 4
MAX_BINDINGS = 1000


def check_texture_size(shape: Sequence[int], format: str) -> None:
    """Refuse a table whose texture is larger than the texture limits of `format` (:data:`TEXTURE_LIMITS`)."""
    if format not in TEXTURE_LIMITS:
        return
    flat_limit, volume_limit, source = TEXTURE_LIMITS[format]
    limit = volume_limit if len(shape) == 3 else flat_limit
    if max(shape) > limit:
        kind = "3D" if len(shape) == 3 else "2D"
        raise InputError(
            f"a table of shape {tuple(shape)} needs a {kind} texture side of {max(shape)}; format {format!r} "
            f"allows at most {limit} ({source})"
        )


def check_binding(group: int, binding: int) -> tuple[int, int]:
    """`group` (WGSL ``@group``, Vulkan ``set``) and `binding` as whole numbers within WebGPU's limits."""
    group = check_count(group, name="group", minimum=0, maximum=MAX_BIND_GROUPS - 1)
    binding = check_count(binding, name="binding", minimum=0, maximum=MAX_BINDINGS - 1)
    return group, binding


def _shader_source(
    table: TableLike,
    language: str,
    *,
    bounds: tuple[float, float] | None,
    name: str,
    metadata: Mapping[str, Any] | None,
    texture_file: str | None,
    format: str,
    **extra: object,
) -> str:
    """The `language` template for `table`: the fields every shader shares, plus `extra`."""
    table, bounds = table_and_bounds(table, bounds)
    name = _check_name(name)
    _check_float32(table, format, bounds)
    check_texture_size(table.shape, format)
    dim, shape, shader = table.ndim, table.shape, _SHADERS[language]
    point = shader.points[dim - 1]
    fields = {
        **_common_fields(table, bounds, name, metadata),
        **_fbm_fields(dim, point),
        **_combinator_fields(dim, point),
        "point": point,
        "value_gradient": shader.vectors[dim - 1],
        "gradient_part": "yzw"[:dim],
        "sampler": shader.textures[dim == 3],
        "texture": shader.textures[dim == 3],
        "texture_file": f" ({_comment_text(texture_file)})" if texture_file else "",
        "texture_size": (
            f"width {shape[-1]}, height {shape[0] if dim == 2 else 1}"
            if dim < 3
            else f"width {shape[2]}, height {shape[1]}, depth {shape[0]}"
        ),
        **extra,
    }
    return _render(shader.template, dim, fields)


def glsl_source(
    table: TableLike,
    *,
    bounds: tuple[float, float] | None = None,
    name: str = DEFAULT_EXPORT_NAME,
    metadata: dict | None = None,
    texture_file: str | None = None,
    vulkan: bool = False,
    group: int = 0,
    binding: int = 0,
) -> str:
    """Self-contained GLSL snippet evaluating the noise of `table` on the GPU (GLSL ES 3.00 / 3.30, or Vulkan).

    Parameters
    ----------
    table : (n0[, n1[, n2]]) array_like
        The table; only its shape goes into the source (the values come from the texture).
    bounds : (float, float), optional
        Value bounds, written as ``NAME_LO``/``NAME_HI`` (default: declared, else (-1, 1)).
    name : str
        Functions ``float NAME(vec2 p)`` (``float``/``vec3`` for 1D/3D tables), ``vec2 NAME_gradient(vec2 p)``,
        ``vec3 NAME_value_gradient(vec2 p)`` (value, gradient), ``float NAME_fbm(vec2 p[, int octaves,
        float lacunarity, float gain])`` and the sampler uniform ``NAME_table``.
    metadata : dict, optional
        The table's metadata (its ``seed`` goes into the header comment).
    texture_file : str, optional
        Name of the texture data file, mentioned in the header comment.
    vulkan : bool
        Declare the sampler ``layout(set = group, binding = binding)``, as Vulkan GLSL (``glslangValidator
        -V``) requires, instead of a plain uniform; put ``#version 450`` before it.
    group, binding : int
        The Vulkan descriptor set and binding of the sampler (0 to 3, 0 to 999).

    Returns
    -------
    str
        GLSL (from ``templates/noise.glsl``) without a ``#version`` line: put ``#version 300 es`` or
        ``#version 330`` (Vulkan: ``#version 450``) before it.

    Notes
    -----
    The sampler is a ``sampler2D`` (1D, 2D tables) or ``sampler3D`` (3D tables) holding an R32F texture
    whose width runs along the last table axis, read with ``texelFetch``. ``NAME_gradient`` is the analytic
    gradient, as :meth:`stabnoise.TableNoise.gradient`. The fBm is :func:`stabnoise.fbm` of the table noise
    with its default options (band offsets, no rotation, no normalization):

    .. math:: f(p) = \\sum_{b=0}^{B-1} g^b\\, n(\\lambda^b p + o_b),

    with gain ``g``, lacunarity ``λ`` and the per-band offsets ``o_b`` of
    :func:`stabnoise.fractal.octave_offsets`, embedded for up to
    :data:`~stabnoise.fractal.MAX_OCTAVES` bands (defaults
    :data:`~stabnoise.fractal.DEFAULT_OCTAVES`, ``DEFAULT_LACUNARITY``, ``DEFAULT_GAIN``); its range is
    ``[lo, hi]`` times ``sum g^b`` for a positive gain.
    """
    sampler = "sampler3D" if np.ndim(table) == 3 else "sampler2D"
    if vulkan:
        group, binding = check_binding(group, binding)
        layout = f"layout(set = {group}, binding = {binding}) uniform"
        upper = name.upper() if isinstance(name, str) else ""
        # A sampled image read with texelFetch needs no sampler (and binds where WebGPU-based runtimes,
        # which have no combined image samplers, can bind it); NAME_COMBINED_SAMPLER picks the sampler.
        # No precision qualifier: Vulkan GLSL is highp throughout, and glslang warns at every compile of
        # a `highp` that no precision statement asked for.
        declaration = (
            "#extension GL_EXT_samplerless_texture_functions : require\n"
            f"#ifdef {upper}_COMBINED_SAMPLER\n{layout} {sampler} {name}_table;\n"
            f"#else\n{layout} {sampler.replace('sampler', 'texture')} {name}_table;\n#endif"
        )
        note = (
            "Vulkan GLSL: put `#version 450` before this snippet (glslangValidator -V compiles it). The table is\n"
            f"// a sampled image (descriptor type SAMPLED_IMAGE); #define {upper}_COMBINED_SAMPLER before it for a\n"
            "// combined image sampler (COMBINED_IMAGE_SAMPLER) instead."
        )
        texture = f"{sampler.replace('sampler', 'texture')} (or {sampler})"
    else:
        texture = sampler
        declaration = f"uniform highp {sampler} {name}_table;"
        note = "GLSL ES 3.00 and GLSL 3.30: put `#version 300 es` or `#version 330` before this snippet."
    return _shader_source(
        table,
        "glsl",
        bounds=bounds,
        name=name,
        metadata=metadata,
        texture_file=texture_file,
        format="glsl-vulkan" if vulkan else "glsl",
        table_declaration=declaration,
        version_note=note,
        texture=texture,
    )


def hlsl_source(
    table: TableLike,
    *,
    bounds: tuple[float, float] | None = None,
    name: str = DEFAULT_EXPORT_NAME,
    metadata: dict | None = None,
    texture_file: str | None = None,
) -> str:
    """HLSL include (Shader Model 5.0 and later: Unity, Unreal) evaluating the noise of `table`.

    Parameters
    ----------
    table, bounds, name, metadata, texture_file
        As :func:`glsl_source`.

    Returns
    -------
    str
        HLSL (from ``templates/noise.hlsl``) with no entry point: ``float NAME(Texture2D<float> table,
        float2 p)`` (``float``/``float3`` and ``Texture3D<float>`` for 1D/3D tables),
        ``float2 NAME_gradient(table, p)``, ``float3 NAME_value_gradient(table, p)`` (value, gradient) and
        ``float NAME_fbm(table, p, octaves = NAME_FBM_OCTAVES, lacunarity = NAME_FBM_LACUNARITY,
        gain = NAME_FBM_GAIN)``. With ``#define NAME_TABLE your_texture``
        before the ``#include``, the same functions without the texture argument read that global.

    Notes
    -----
    The texture holds the table as ``R32_FLOAT``, its width along the last table axis, and is read with
    ``Load``, so no sampler state applies. Values, gradient and fBm as :func:`glsl_source` states them.
    """
    return _shader_source(
        table, "hlsl", bounds=bounds, name=name, metadata=metadata, texture_file=texture_file, format="hlsl"
    )


def wgsl_source(
    table: TableLike,
    *,
    bounds: tuple[float, float] | None = None,
    name: str = DEFAULT_EXPORT_NAME,
    metadata: dict | None = None,
    texture_file: str | None = None,
    group: int = 0,
    binding: int = 0,
) -> str:
    """WGSL module (WebGPU, wgpu, Bevy) evaluating the noise of `table`.

    Parameters
    ----------
    table, bounds, name, metadata, texture_file
        As :func:`glsl_source`.
    group, binding : int
        Where the table texture is bound: ``@group(group) @binding(binding)`` (0 to 3, 0 to 999: WebGPU's
        default ``maxBindGroups`` and ``maxBindingsPerBindGroup``).

    Returns
    -------
    str
        WGSL (from ``templates/noise.wgsl``) with no entry point: ``fn NAME(p: vec2<f32>) -> f32``
        (``f32``/``vec3<f32>`` for 1D/3D tables), ``fn NAME_gradient(p) -> vec2<f32>``,
        ``fn NAME_value_gradient(p) -> vec3<f32>`` (value, gradient) and
        ``fn NAME_fbm(p, octaves: i32, lacunarity: f32, gain: f32) -> f32`` (WGSL has no default
        arguments: the constants ``NAME_FBM_OCTAVES``, ``NAME_FBM_LACUNARITY``, ``NAME_FBM_GAIN`` hold
        the library's), and the texture ``var NAME_table: texture_2d<f32>`` (``texture_3d`` in 3D).

    Notes
    -----
    The texture is ``r32float`` (sample type ``unfilterable-float``), its width along the last table axis,
    read with ``textureLoad``. Values, gradient and fBm as :func:`glsl_source` states them.
    """
    group, binding = check_binding(group, binding)
    return _shader_source(
        table,
        "wgsl",
        bounds=bounds,
        name=name,
        metadata=metadata,
        texture_file=texture_file,
        format="wgsl",
        group=group,
        binding=binding,
    )


def _check_float32(table: np.ndarray, format: str, bounds: tuple[float, float] | None = None) -> None:
    """Refuse values (and GLSL bounds) that float32, the type `format` stores them in, cannot hold."""
    largest = float(np.max(np.abs(table)))
    if largest > _FLOAT32_MAX:
        raise InputError(
            f"table values reach {largest:.6g}; format {format!r} stores float32, whose largest value is "
            f"{_FLOAT32_MAX:.8g} (export as npy or png instead)"
        )
    if bounds is not None and max(abs(b) for b in bounds) > _FLOAT32_MAX:
        raise InputError(
            f"bounds {list(bounds)} do not fit the float32 of format {format!r} (largest {_FLOAT32_MAX:.8g}); "
            "pass bounds (--bounds LO,HI) within it"
        )
