"""C and GLSL source of a table's noise, made from the template files ``templates/noise.h`` and ``noise.glsl``.

A template is the exported code as it stands, with two additions the exporter resolves: blocks
``#if DIM == k`` / ``#elif DIM == k`` / ``#endif``, of which the branch for the table's dimension is
kept, and ``${fields}`` (name, sizes, bounds, values; :class:`string.Template`). Every float is written
as a literal that reads back exactly (``-1.0f``, not ``-1f``), metadata text (the seed) as text that
cannot end a comment, and the name must be one C and GLSL can take.

Both evaluate the noise the library defines, as the Notes of :mod:`stabnoise.io.export` state it.

References
----------
.. [1] J.-C. Yoon and I.-K. Lee, "Stabilized Noise", Eurographics 2007 (short papers).
.. [2] R. L. Cook and T. DeRose, "Wavelet Noise", ACM SIGGRAPH 2005 (the quadratic B-spline evaluation).
"""

from __future__ import annotations

import functools
import json
import re
import string
from importlib import resources

import numpy as np

from .._validation import InputError, describe, table_and_bounds
from .._version import __version__
from ..noise.fractal import (
    DEFAULT_GAIN,
    DEFAULT_LACUNARITY,
    DEFAULT_OCTAVES,
    MAX_OCTAVES,
    octave_offsets,
)
from ._identifiers import reserved_reason

__all__ = ["DEFAULT_EXPORT_NAME", "c_header", "glsl_source"]

#: Default prefix of the names in the C and GLSL exports (functions ``stabnoise``, ``stabnoise_fbm``).
DEFAULT_EXPORT_NAME = "stabnoise"

_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
_FLOAT32_MAX = float(np.finfo(np.float32).max)


def _check_name(name) -> str:
    """`name` if every name the code exports derives from it validly in C and GLSL."""
    if not isinstance(name, str) or not _IDENTIFIER.match(name):
        raise InputError(
            "name must be a C/GLSL identifier (letters, digits and '_', not starting with a digit); "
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


#: Names the web page's own shader declares around the snippet (templates/web/stabnoise.js).
_PAGE_SHADER_NAMES = frozenset(
    {"corner", "scale", "offset", "height", "depth", "lo", "hi", "fbm", "color", "sample_index"}
)


@functools.cache
def _template_names() -> frozenset[str]:
    """Identifiers the exported code declares or calls (outside comments, directives and ``.member``)."""
    names = set(_PAGE_SHADER_NAMES)
    for file_name in ("noise.h", "noise.glsl"):
        code = _COMMENT.sub(" ", _PLACEHOLDER.sub(" ", _template(file_name)))
        code = "\n".join(line for line in code.splitlines() if not line.lstrip().startswith("#"))
        names |= set(re.findall(r"(?<![.\w])[A-Za-z_]\w*", code))
    return frozenset(names)


def _with_point(text: str) -> str:
    """`text` (a number) as a floating literal: ``-1`` alone is an integer in C and GLSL."""
    return text if any(ch in text for ch in ".e") else text + ".0"


def _float_literal(value) -> str:
    """A C double / GLSL float literal: Python's shortest round-trip form (``1.0``, ``-0.0``, ``1e-30``)."""
    return _with_point(repr(float(value)))


def _c_float(value) -> str:
    """A C ``float`` literal that reads back as exactly the float32 `value` (9 significant digits)."""
    return _with_point(f"{float(value):.9g}") + "f"


def _comment_text(value) -> str:
    """`value` as text that can neither end nor break a C or GLSL comment.

    Printable ASCII without ``*/``, ``/*`` or a backslash stays as it is; anything else (a newline,
    ``*/``, non-ASCII) is written as a JSON string with ``/`` escaped as ``\\u002f``, which any JSON
    parser reads back.
    """
    text = str(value)
    if text.isascii() and text.isprintable() and not any(s in text for s in ("*/", "/*", "\\")):
        return text
    return json.dumps(text).replace("/", "\\u002f")


def _common_fields(table, bounds, name: str, metadata) -> dict:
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


def c_header(table, *, bounds=None, name: str = DEFAULT_EXPORT_NAME, metadata: dict | None = None) -> str:
    """C header holding `table` and a reference function evaluating its quadratic B-spline noise.

    Parameters
    ----------
    table : (n0[, n1[, n2]]) array_like
        The table; stored as float32 literals of 9 significant digits, which read back exactly.
    bounds : (float, float), optional
        Value bounds, written as ``NAME_LO``/``NAME_HI`` (default: declared, else (-1, 1)).
    name : str
        Prefix of every name: array ``NAME_table``, macros ``NAME_DIM``, ``NAME_SIZE0``..., function
        ``double NAME(double x0[, double x1[, double x2]])``.
    metadata : dict, optional
        The table's metadata (its ``seed`` goes into the header comment).

    Returns
    -------
    str
        C99 source (from ``templates/noise.h``); include it in one translation unit and link with
        ``-lm``.
    """
    table, bounds = table_and_bounds(table, bounds)
    name = _check_name(name)
    _check_float32(table, "c")
    values = np.asarray(table, dtype=np.float32).ravel()
    rows = [
        "    " + " ".join(f"{_c_float(v)}," for v in values[start : start + 8])
        for start in range(0, values.size, 8)
    ]
    fields = {**_common_fields(table, bounds, name, metadata), "values": "\n".join(rows)}
    return _render("noise.h", table.ndim, fields)


def glsl_source(table, *, bounds=None, name: str = DEFAULT_EXPORT_NAME, metadata: dict | None = None,
                texture_file: str | None = None) -> str:
    """Self-contained GLSL ES 3.00 / GLSL 3.30 snippet evaluating the noise of `table` on the GPU.

    Parameters
    ----------
    table : (n0[, n1[, n2]]) array_like
        The table; only its shape goes into the source (the values come from the texture).
    bounds : (float, float), optional
        Value bounds, written as ``NAME_LO``/``NAME_HI`` (default: declared, else (-1, 1)).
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
        GLSL (from ``templates/noise.glsl``) without a ``#version`` line: put ``#version 300 es`` or
        ``#version 330`` before it.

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
    table, bounds = table_and_bounds(table, bounds)
    name = _check_name(name)
    _check_float32(table, "glsl", bounds)
    dim, shape = table.ndim, table.shape
    point = {1: "float", 2: "vec2", 3: "vec3"}[dim]
    offsets = [
        _float_literal(row[0]) if dim == 1 else f"{point}({', '.join(_float_literal(v) for v in row)})"
        for row in octave_offsets(MAX_OCTAVES, dim)
    ]
    fields = {
        **_common_fields(table, bounds, name, metadata),
        "point": point,
        "sampler": "sampler3D" if dim == 3 else "sampler2D",
        "texture_file": f" ({_comment_text(texture_file)})" if texture_file else "",
        "texture_size": (
            f"width {shape[-1]}, height {shape[0] if dim == 2 else 1}" if dim < 3
            else f"width {shape[2]}, height {shape[1]}, depth {shape[0]}"
        ),
        "octaves": DEFAULT_OCTAVES,
        "lacunarity": _float_literal(DEFAULT_LACUNARITY),
        "gain": _float_literal(DEFAULT_GAIN),
        "max_octaves": MAX_OCTAVES,
        "band_offsets": ",\n".join(f"    {item}" for item in offsets),
    }
    return _render("noise.glsl", dim, fields)


def _check_float32(table, format: str, bounds=None) -> None:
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
