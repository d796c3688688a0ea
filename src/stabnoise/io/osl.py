"""Open Shading Language source of a table's noise, from the template file ``templates/noise.osl``.

The OSL export is for renderers that run OSL shaders: Blender Cycles (a Script node), Arnold and
RenderMan (``oslc``). It is one file that is both a shader (``NAME_shader``, a drop-in node with the
noise, its gradient and its fBm as outputs) and, with ``NAME_FUNCTIONS_ONLY`` defined before it is
included, a function library: ``NAME(p)``, ``NAME_gradient(p)`` and ``NAME_fbm(p, octaves, lacunarity,
gain)``, with the names, defaults and coordinate conventions of the Python API and the GLSL export.

OSL has no integer texel load, so the table is a texture read one texel at a time: ``texture()`` at the
texel's centre with ``"interp", "closest"`` and zero derivatives (no filtering, no MIP level), which
returns the stored float exactly. The texture is a one-channel float32 TIFF (which OpenImageIO, the
texture system of every OSL renderer, reads); 3D tables are stored as the 2D atlas of slices of the
``png``/``exr`` exports (:func:`stabnoise.io.export.atlas_layout`), because OSL's ``texture3d`` reads only
volume formats (OpenVDB, Field3D) that not every renderer opens.

The code comes from the template machinery of :mod:`stabnoise.io.code` (DIM blocks and ``${fields}``),
the evaluation is the one the Notes of :mod:`stabnoise.io.export` state.
"""

from __future__ import annotations

import functools
import re
from collections.abc import Sequence
from typing import TYPE_CHECKING

from .._validation import InputError, describe
from ..noise.fractal import DEFAULT_GAIN, DEFAULT_LACUNARITY, DEFAULT_OCTAVES, MAX_OCTAVES, octave_offsets
from ..noise.warp import warp_shifts
from ..table import table_and_bounds
from .atlas import atlas_layout
from .code import (
    _COMMENT,
    _IDENTIFIER,
    _PLACEHOLDER,
    DEFAULT_EXPORT_NAME,
    _check_float32,
    _combinator_fields,
    _comment_text,
    _common_fields,
    _float_literal,
    _render,
    _template,
)

if TYPE_CHECKING:
    from ..noise.base import TableLike

__all__ = ["OSL_TEMPLATE", "check_osl_name", "osl_source", "osl_texture_description"]

#: The template file of the OSL export (in ``templates/``).
OSL_TEMPLATE = "noise.osl"

# The OSL language specification (1.14): keywords, reserved words, shader types, global variables and
# the standard library's functions and closures (stdosl.h), which a function of the same name would
# shadow or clash with.
_OSL_WORDS = frozenset(
    """
    and break closure color continue do else emit float for if illuminance illuminate int matrix normal
    not or output point public return string struct vector void while
    bool case catch char class const delete default double enum extern false friend goto inline long new
    operator private protected short signed sizeof static switch template this throw true try typedef
    uniform union unsigned varying virtual volatile
    shader surface displacement volume light
    P I N Ng u v dPdu dPdv dPdz Ps time dtime dPdtime Ci
    abs ceil floor round trunc sign sqrt inversesqrt exp exp2 expm1 log log2 log10 logb pow sin cos tan
    asin acos atan atan2 sinh cosh tanh sincos degrees radians hypot fmod mod min max clamp mix select
    step smoothstep linearstep smooth_linearstep isnan isinf isfinite erf erfc cbrt fabs length distance
    normalize dot cross faceforward reflect refract fresnel rotate transform transformu transformc
    determinant transpose luminance blackbody wavelength_color noise pnoise snoise psnoise cellnoise
    hashnoise texture texture3d environment gettextureinfo pointcloud_search pointcloud_get
    pointcloud_write getattribute setmessage getmessage surfacearea raytype backfacing isconnected
    isconstant dict_find dict_next dict_value trace calculatenormal area filterwidth Dx Dy Dz printf
    format error warning fprintf concat strlen startswith endswith stoi stof split substr hash getchar
    regex_search regex_match random emission background diffuse oren_nayar phong ward microfacet
    reflection refraction transparent translucent holdout debug displace bump arraylength
    M_PI M_PI_2 M_PI_4 M_2_PI M_2_SQRTPI M_E M_LN2 M_LN10 M_LOG2E M_LOG10E M_SQRT2 M_SQRT1_2
""".split()
)


@functools.cache
def _template_names() -> frozenset[str]:
    """Identifiers the OSL template declares or calls (outside comments, directives and placeholders)."""
    code = _COMMENT.sub(" ", _PLACEHOLDER.sub(" ", _template(OSL_TEMPLATE)))
    code = "\n".join(line for line in code.splitlines() if not line.lstrip().startswith("#"))
    return frozenset(re.findall(r"(?<![.\w])[A-Za-z_]\w*", code))


def check_osl_name(name: object) -> str:
    """`name` if every name the OSL export derives from it (``name``, ``name_fbm``, ``NAME_LO``...) is valid."""
    if not isinstance(name, str) or not _IDENTIFIER.match(name):
        raise InputError(
            f"name must be an OSL identifier (letters, digits and '_', not starting with a digit); got {describe(name)}"
        )
    if name in _OSL_WORDS:
        reason = "an OSL keyword, reserved word, global or standard function"
    elif name in _template_names():
        reason = "a name the exported OSL code uses itself"
    elif name.startswith("_") or "__" in name:
        reason = "reserved in OSL (names starting with '_' or containing '__' are the implementation's)"
    else:
        return name
    raise InputError(
        f"name {name!r} is {reason}, so the exported shader would not compile; choose another, "
        f"for example {'_'.join(['noise', *re.findall('[A-Za-z0-9]+', name)])!r}"
    )


def osl_texture_description(shape: Sequence[int]) -> dict:
    """The OSL export's texture file: its format, layout, how the shader reads it, what a renderer must keep."""
    layout = atlas_layout(shape)
    (height, width), columns = layout["image_shape"], layout["tiles"][1]
    return {
        "file_format": "TIFF, one channel, 32-bit IEEE float (SampleFormat 3), uncompressed, little-endian",
        "width": width,
        "height": height,
        "layout": layout["description"] + "; row 0 is the file's first row (OSL's t = 0)",
        "atlas_columns": columns if len(shape) == 3 else None,
        "lookup": 'texture(file, (column + 0.5) / width, (row + 0.5) / height, 0, 0, 0, 0, "interp", '
        '"closest", "wrap", "periodic"): one texel, no filtering, MIP level 0',
        "renderer_settings": "keep the texture as 32-bit float data: no colour space conversion (Blender: "
        "the file is float, read as it is; if an image node asks, Non-Color), no resizing or "
        "compression when converting it to a renderer's tiled format (maketx/txmake)",
    }


def osl_source(
    table: TableLike,
    *,
    bounds: tuple[float, float] | None = None,
    name: str = DEFAULT_EXPORT_NAME,
    metadata: dict | None = None,
    texture_file: str = "stabnoise.osl.tif",
) -> str:
    """OSL shader and function file evaluating the noise of `table`, its gradient and its fBm.

    Parameters
    ----------
    table : (n0[, n1[, n2]]) array_like
        The table (1D to 3D): its shape goes into the source, its values into the texture.
    bounds : (float, float), optional
        The output range, macros ``NAME_LO`` and ``NAME_HI``; default: the bounds the table declares,
        else (-1, 1).
    name : str
        Prefix of every name: functions ``NAME``, ``NAME_gradient``, ``NAME_fbm``, shader ``NAME_shader``,
        macros ``NAME_TABLE``, ``NAME_LO``, ``NAME_FUNCTIONS_ONLY``...; an OSL keyword or standard
        function is refused.
    metadata : dict, optional
        The table's metadata (its ``seed`` goes into the header comment).
    texture_file : str
        The texture's file name, the default of ``NAME_TABLE`` and of the shader's ``Table`` input.

    Returns
    -------
    str
        OSL source (from ``templates/noise.osl``).

    Notes
    -----
    The point is a ``float`` for 1D tables and a ``point`` for 2D (components 0 and 1; 2 is ignored)
    and 3D tables; component ``k`` indexes table axis ``k``. ``NAME_gradient(p[, output float value])``
    returns the analytic gradient (a ``float`` in 1D, else a ``vector`` whose unused components are 0)
    and, through `value`, the noise. ``NAME_fbm`` is :func:`stabnoise.fbm` of the table noise with its
    default options, :math:`\\sum_{b<B} g^b n(\\lambda^b p + o_b)` with the per-band offsets of
    :func:`stabnoise.fractal.octave_offsets` for up to :data:`~stabnoise.fractal.MAX_OCTAVES` bands.
    Every function also takes the texture name as a last argument (``NAME(p, table)``), for shaders
    that read several tables.
    """
    table, bounds = table_and_bounds(table, bounds)
    name = check_osl_name(name)
    _check_float32(table, "osl", bounds)
    if not isinstance(texture_file, str) or any(ch in texture_file for ch in '"\\\n'):
        raise InputError(
            f"texture_file must be a file name without quotes, backslashes or newlines; got {describe(texture_file)}"
        )
    dim = table.ndim
    point = "float" if dim == 1 else "point"
    rows = octave_offsets(MAX_OCTAVES, dim)
    offsets, shifts = (
        [
            _float_literal(row[0]) if dim == 1 else f"point({', '.join(_float_literal(v) for v in (*row, 0.0)[:3])})"
            for row in vectors
        ]
        for vectors in (rows, warp_shifts(dim))
    )
    layout = atlas_layout(table.shape)
    (height, width), columns = layout["image_shape"], layout["tiles"][1]
    fields = {
        **_common_fields(table, bounds, name, metadata),
        "point": point,
        "gradient_type": "float" if dim == 1 else "vector",
        "texture_file": texture_file,
        "texture_size": f"width {width}, height {height}",
        "texture_layout": _comment_text(layout["description"] + "; row 0 is the file's first row, t = 0"),
        "texture_width": width,
        "texture_height": height,
        "atlas_columns": columns,
        "octaves": DEFAULT_OCTAVES,
        "lacunarity": _float_literal(DEFAULT_LACUNARITY),
        "gain": _float_literal(DEFAULT_GAIN),
        "max_octaves": MAX_OCTAVES,
        "band_offsets": ",\n".join(f"        {item}" for item in offsets),
        **_combinator_fields(dim, None),
        "warp_shifts": ",\n".join(f"        {item}" for item in shifts),
    }
    return _render(OSL_TEMPLATE, dim, fields)
