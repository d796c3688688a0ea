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

Each format is one record of the registry (:mod:`stabnoise.io.export._registry`): its suffixes, the files
it writes, the options it takes, its limits, its writer and what its sidecar adds. The writers are in
:mod:`~stabnoise.io.export._binary` (``npy``, ``raw``, ``png``, ``exr``, ``dds``) and
:mod:`~stabnoise.io.export._code_files` (the code formats and ``web``), the sidecar in
:mod:`~stabnoise.io.export._sidecar`, and :func:`export_table` in :mod:`~stabnoise.io.export._front`.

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

from ..atlas import atlas_layout, table_from_atlas, table_to_atlas
from ..code import DEFAULT_EXPORT_NAME, c_header, glsl_source, hlsl_source, wgsl_source
from ..images import PNG_MAX
from ._front import export_metadata, export_table
from ._registry import EXPORT_FORMATS, FORMAT_SUFFIXES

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
