"""The exports' combinators (ridged, billow, hybrid, ping-pong, warp), compiled, executed and compared with the library.

C (gcc), the shaders as compute shaders on a Vulkan device and the OSL export in Blender's Cycles, against
the library's values frozen in tests/data (groups ``combinators_<d>d`` and ``osl_<d>d``); the WebGL page's
combinators are in tests/io/test_browser.py.
"""

from __future__ import annotations

import subprocess

import numpy as np
import pytest

import _tools
import blender_osl
import shader_runtime
import stabnoise
from stabnoise.io.export import export_table
from test_export import compile_c
from test_reference_values import frozen, record

SHAPES = [(16,), (8, 6), (4, 6, 8)]

#: Each exported combinator call, as (function, its arguments after the point, the library's mode and options):
#: the calls whose values are frozen.
CASES = [tuple(case) for case in record()["combinator_cases"]]


_DRIVER = r"""
#include <stdio.h>
#include "table.h"

int main(void)
{
    double p[3];
    while (1) {
        for (int k = 0; k < STABNOISE_DIM; ++k)
            if (scanf("%lf", &p[k]) != 1) return 0;
%CALLS%
    }
}
"""


@_tools.needs("gcc")
@pytest.mark.parametrize("shape", SHAPES)
def test_c_combinators_compile_and_match_the_library(tmp_path, shape):
    """The header's combinators on the float32 table it stores, to 1e-11 of the frozen values (lattice points too)."""
    case = frozen(f"combinators_{len(shape)}d")
    table, points = case["table"], case["points"].astype(np.float64)
    assert table.shape == shape
    export_table(table, tmp_path / "table.h")
    point = ", ".join(f"p[{k}]" for k in range(len(shape)))
    calls = "\n".join(
        f'        printf("%.17g\\n", stabnoise_{function}({point}, {arguments}));'
        for function, arguments, _, _ in CASES
    )
    program = compile_c(tmp_path, _DRIVER.replace("%CALLS%", calls))
    done = subprocess.run(
        [str(program)],
        input="\n".join(" ".join(repr(float(v)) for v in p) for p in points),
        check=True,
        capture_output=True,
        text=True,
    )
    from_c = np.array(done.stdout.split(), dtype=np.float64).reshape(len(points), len(CASES))
    for column, (function, arguments, _, _) in enumerate(CASES):
        np.testing.assert_allclose(
            from_c[:, column], case["values"][column], rtol=0, atol=1e-11, err_msg=f"{function}({arguments})"
        )


def test_c_header_declares_the_combinators(rng):
    text = stabnoise.io.code.c_header(rng.uniform(-1, 1, (8, 6)), name="tile")
    for declaration in (
        "static inline double tile_ridged(double x0, double x1, int octaves, double lacunarity, double gain, "
        "double offset,",
        "static inline double tile_billow(double x0, double x1, int octaves, double lacunarity, double gain)",
        "static inline double tile_hybrid(double x0, double x1, int octaves, double lacunarity, double gain, "
        "double offset)",
        "static inline double tile_pingpong(double x0, double x1, int octaves, double lacunarity, double gain, "
        "double strength)",
        "static inline double tile_warp(double x0, double x1, double amplitude, int octaves, double lacunarity, "
        "double gain)",
        "#define TILE_RIDGED_OFFSET 1.0",
        "#define TILE_RIDGE_GAIN 2.0",
        "#define TILE_HYBRID_OFFSET 0.7",
        "#define TILE_PINGPONG_STRENGTH 2.0",
        "#define TILE_WARP_AMPLITUDE 1.0",
    ):
        assert declaration in text, declaration


# --- the shaders, as compute shaders on a Vulkan device ----------------------------------------------------

#: Largest difference of a float32 shader from the library, as a fraction of the case's output range.
#: The shaders compute in float32: the band coordinates carry the rounding the fBm's do (within 1e-5 of
#: the range, tests/io/test_shader_exports.py), which ping-pong's folds multiply by 2·strength per band and
#: the warp's displacement by the source's slope times the amplitude; measured on lavapipe at most 8.5e-6
#: (the warp with amplitude -4.5), so twice 1e-5.
SHADER_TOLERANCE = 2e-5


def _calls(language: str, name: str = "stabnoise") -> list[str]:
    """The driver's expressions, one per case of :data:`CASES`.

    HLSL passes the texture first in every other case, and the others read it through ``NAME_TABLE``.
    """
    return [
        f"{name}_{function}({'noise_texture, ' if language == 'hlsl' and i % 2 == 0 else ''}p, {arguments})"
        for i, (function, arguments, _, _) in enumerate(CASES)
    ]


def _driver(language: str, source: str, dim: int) -> str:
    """A compute shader writing the 8 cases of :data:`CASES` per point as two vec4."""
    calls = _calls(language)
    swizzle = shader_runtime._swizzle(dim)
    if language == "wgsl":
        return (
            source
            + f"""
@group(0) @binding(0) var<storage, read> points: array<vec4<f32>>;
@group(0) @binding(1) var<storage, read_write> results: array<vec4<f32>>;

@compute @workgroup_size({shader_runtime.WORKGROUP})
fn main(@builtin(global_invocation_id) id: vec3<u32>) {{
    let i = id.x;
    if (i >= arrayLength(&points)) {{ return; }}
    let p = points[i].{swizzle};
    results[2u * i] = vec4<f32>({", ".join(calls[:4])});
    results[2u * i + 1u] = vec4<f32>({", ".join(calls[4:])});
}}
"""
        )
    if language == "glsl-vulkan":
        return f"""#version 450
{source}
layout(local_size_x = {shader_runtime.WORKGROUP}) in;
layout(std430, set = 0, binding = 0) readonly buffer Points {{ vec4 points[]; }};
layout(std430, set = 0, binding = 1) buffer Results {{ vec4 results[]; }};

void main()
{{
    uint i = gl_GlobalInvocationID.x;
    if (i >= uint(points.length())) return;
    {("float", "vec2", "vec3")[dim - 1]} p = points[i].{swizzle};
    results[2u * i] = vec4({", ".join(calls[:4])});
    results[2u * i + 1u] = vec4({", ".join(calls[4:])});
}}
"""
    texture = "Texture3D<float>" if dim == 3 else "Texture2D<float>"
    return f"""[[vk::binding(3, 1)]] {texture} noise_texture;
#define STABNOISE_TABLE noise_texture
{source}
[[vk::binding(0, 0)]] StructuredBuffer<float4> points;
[[vk::binding(1, 0)]] RWStructuredBuffer<float4> results;

[numthreads({shader_runtime.WORKGROUP}, 1, 1)]
void main(uint3 id : SV_DispatchThreadID)
{{
    uint count, stride;
    points.GetDimensions(count, stride);
    uint i = id.x;
    if (i >= count) return;
    {("float", "float2", "float3")[dim - 1]} p = points[i].{swizzle};
    results[2 * i] = float4({", ".join(calls[:4])});
    results[2 * i + 1] = float4({", ".join(calls[4:])});
}}
"""


def shader_values(language: str, table, points, folder) -> np.ndarray:
    """The (N, 8) values of :data:`CASES` the `language` export computes on the Vulkan device."""
    from stabnoise.io.code import glsl_source, hlsl_source, wgsl_source

    reason = shader_runtime.device()
    if isinstance(reason, str):
        pytest.skip(reason)
    dim = table.ndim
    if language == "wgsl":
        return shader_runtime.run_compute(
            _driver("wgsl", wgsl_source(table, group=1, binding=2), dim), table, points, group=1, binding=2, raw=True
        )
    _tools.require("glslang")  # to make the SPIR-V
    if language == "glsl-vulkan":
        source, group, binding = glsl_source(table, vulkan=True, group=2, binding=0), 2, 0
    else:
        source, group, binding = hlsl_source(table), 1, 3
    module = shader_runtime.spirv(_driver(language, source, dim), folder, hlsl=language == "hlsl")
    return shader_runtime.run_compute(module, table, points, group=group, binding=binding, raw=True)


@pytest.mark.vulkan
@pytest.mark.parametrize("shape", SHAPES)
@pytest.mark.parametrize("language", ["glsl-vulkan", "hlsl", "wgsl"])
def test_shader_combinators_run_on_vulkan_and_match_the_library(tmp_path, shape, language):
    """Every case at 400 points of [-2n, 2n] (lattice points among them) on the float32-rounded frozen table."""
    case = frozen(f"combinators_{len(shape)}d")
    values = shader_values(language, case["table"].astype(np.float32), case["points"], tmp_path)
    largest = {}
    for column, (function, arguments, _, _) in enumerate(CASES):
        difference = np.abs(values[:, column] - case["values"][column]).max()
        largest[f"{function}({arguments})"] = difference / case["widths"][column]
    print(
        f"{language} {len(shape)}D largest differences / range: "
        + ", ".join(f"{k} {v:.2e}" for k, v in largest.items())
    )
    assert max(largest.values()) <= SHADER_TOLERANCE, largest


# --- OSL, in a user's shader rendered by Blender's Cycles ----------------------------------------------------

#: A user's shader including the OSL export's functions; one output per case of :data:`CASES`.
_OSL_USER = """\
#define STABNOISE_FUNCTIONS_ONLY
#define STABNOISE_TABLE "{texture}"
#include "noise.osl"

shader user_combinators(point Vector = P, {outputs})
{{
{point}
{assignments}
}}
"""


@pytest.mark.blender
@_tools.needs("blender-python")
@pytest.mark.parametrize("dim", [1, 2, 3])
def test_osl_combinators_rendered_by_cycles_match_the_library(tmp_path, dim):
    """Every case on the render's coarse grid of points, against the frozen values (group ``osl_<d>d``)."""
    from test_osl import coarse_grid, coarse_index

    case = frozen(f"osl_{dim}d")
    _, _, texture = export_table(case["table"], tmp_path / "noise.osl")
    names = [f"Case{k}" for k in range(len(CASES))]
    user = tmp_path / "user.osl"
    user.write_text(
        _OSL_USER.format(
            texture=texture,
            outputs=", ".join(f"output float {name} = 0.0" for name in names),
            point="    float p = Vector[0];" if dim == 1 else "    point p = Vector;",
            assignments="\n".join(
                f"    {name} = stabnoise_{function}(p, {arguments});"
                for name, (function, arguments, _, _) in zip(names, CASES)
            ),
        )
    )
    columns, rows, out = blender_osl.render(tmp_path, user, inputs={}, outputs=names, **coarse_grid(dim))
    index = coarse_index(columns, rows)
    largest = {}
    for column, (name, (function, arguments, _, _)) in enumerate(zip(names, CASES)):
        difference = np.abs(out[name] - case["combinators"][column][index]).max()
        largest[f"{function}({arguments})"] = difference / case["combinator_widths"][column]
    print(
        f"OSL {dim}D combinators in Cycles, largest differences / range: "
        + ", ".join(f"{k} {v:.2e}" for k, v in largest.items())
    )
    assert max(largest.values()) <= SHADER_TOLERANCE, largest
