"""The exports' cellular noise, compiled and executed, against stabnoise.CellularNoise on the exported table.

The expected values are the library's, frozen in tests/data (groups ``cellular_c_<d>d``,
``cellular_shader_<d>d``, ``osl_<d>d`` and ``browser``, with their tables and points).
"""

import subprocess

import numpy as np
import pytest

import _tools
from stabnoise import export_table
from stabnoise.noise.cellular import CELL_RETURNS, DISTANCES
from test_export import SHAPES, compile_c
from test_reference_values import frozen, record

_C_CELLULAR_DRIVER = r"""
#include <stdio.h>
#include "table.h"
int main(void)
{
    double p[3], jitter;
    int cell_return, distance;
    while (1) {
        if (scanf("%d %d %lf", &cell_return, &distance, &jitter) != 3) return 0;
        for (int k = 0; k < STABNOISE_DIM; ++k)
            if (scanf("%lf", &p[k]) != 1) return 0;
        printf("%.17g\n", stabnoise_cellular(%ARGS%, cell_return, distance, jitter));
    }
}
"""


@_tools.needs("gcc")
@pytest.mark.parametrize("shape", SHAPES)
def test_c_header_cellular_matches_the_library(tmp_path, shape):
    """Every return type and metric at jitter 1 and 0.6, inside and far outside the table: to 1e-12.

    The header reads the float32 table it stores, and the frozen values are the library's on the same
    float32 values.
    """
    case = frozen(f"cellular_c_{len(shape)}d")
    table, points = case["table"], case["points"]
    assert table.shape == shape and table.dtype == np.float32
    export_table(table, tmp_path / "table.h")
    arguments = ", ".join(f"p[{k}]" for k in range(len(shape)))
    program = compile_c(tmp_path, _C_CELLULAR_DRIVER.replace("%ARGS%", arguments))
    cases = [(CELL_RETURNS.index(r), DISTANCES.index(d), j) for r, d, j in record()["cellular_c_cases"]]
    lines = [f"{r} {d} {j!r} " + " ".join(repr(float(v)) for v in p) for r, d, j in cases for p in points]
    done = subprocess.run([str(program)], input="\n".join(lines), check=True, capture_output=True, text=True)
    from_c = np.array(done.stdout.split(), dtype=np.float64).reshape(len(cases), len(points))
    for row, expected, call in zip(from_c, case["values"], record()["cellular_c_cases"]):
        np.testing.assert_allclose(row, expected, rtol=0, atol=1e-12, err_msg=f"{call}")


# --- GLSL (Vulkan) and WGSL, run as compute shaders on lavapipe ----------------------------------------------------
#: What the driver writes per point: three values, then one per axis (the runtime's layout).
_GLSL_CASES = [tuple(case) for case in record()["cellular_shader_cases"]]


def _glsl_cellular_driver(snippet, dim, jitter):
    call = [f"stabnoise_cellular(p, {CELL_RETURNS.index(r)}, {DISTANCES.index(d)}, {jitter!r})" for r, d in _GLSL_CASES]
    second = ", ".join(call[3 : 3 + dim] + ["0.0"] * (4 - dim))
    return f"""#version 450
{snippet}
layout(local_size_x = 64) in;
layout(std430, set = 0, binding = 0) readonly buffer Points {{ vec4 points[]; }};
layout(std430, set = 0, binding = 1) buffer Results {{ vec4 results[]; }};

void main()
{{
    uint i = gl_GlobalInvocationID.x;
    if (i >= uint(points.length())) return;
    {("float", "vec2", "vec3")[dim - 1]} p = points[i].{"xyz"[:dim]};
    results[2u * i] = vec4({call[0]}, {call[1]}, {call[2]}, 0.0);
    results[2u * i + 1u] = vec4({second});
}}
"""


def _wgsl_cellular_driver(module, dim, jitter):
    call = [f"stabnoise_cellular(p, {CELL_RETURNS.index(r)}, {DISTANCES.index(d)}, {jitter!r})" for r, d in _GLSL_CASES]
    second = ", ".join(call[3 : 3 + dim] + ["0.0"] * (4 - dim))
    return (
        module
        + f"""
@group(0) @binding(0) var<storage, read> points: array<vec4<f32>>;
@group(0) @binding(1) var<storage, read_write> results: array<vec4<f32>>;

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {{
    let i = id.x;
    if (i >= arrayLength(&points)) {{ return; }}
    let p = points[i].{"xyz"[:dim]};
    results[2u * i] = vec4<f32>({call[0]}, {call[1]}, {call[2]}, 0.0);
    results[2u * i + 1u] = vec4<f32>({second});
}}
"""
    )


def _hlsl_cellular_driver(include, dim, jitter, group, binding):
    call = [
        f"stabnoise_cellular(noise_texture, p, {CELL_RETURNS.index(r)}, {DISTANCES.index(d)}, {jitter!r})"
        for r, d in _GLSL_CASES
    ]
    call[0] = call[0].replace("noise_texture, ", "")  # one call through STABNOISE_TABLE
    second = ", ".join(call[3 : 3 + dim] + ["0.0"] * (4 - dim))
    texture = "Texture3D<float>" if dim == 3 else "Texture2D<float>"
    return f"""[[vk::binding({binding}, {group})]] {texture} noise_texture;
#define STABNOISE_TABLE noise_texture
{include}
[[vk::binding(0, 0)]] StructuredBuffer<float4> points;
[[vk::binding(1, 0)]] RWStructuredBuffer<float4> results;

[numthreads(64, 1, 1)]
void main(uint3 id : SV_DispatchThreadID)
{{
    uint count, stride;
    points.GetDimensions(count, stride);
    uint i = id.x;
    if (i >= count) return;
    {("float", "float2", "float3")[dim - 1]} p = points[i].{"xyz"[:dim]};
    results[2 * i] = float4({call[0]}, {call[1]}, {call[2]}, 0.0);
    results[2 * i + 1] = float4({second});
}}
"""


@pytest.mark.vulkan
@pytest.mark.parametrize("shape", SHAPES)
@pytest.mark.parametrize("jitter", [1.0, 0.5])
@pytest.mark.parametrize("language", ["glsl-vulkan", "wgsl", "hlsl"])
def test_shader_cellular_runs_on_vulkan_and_matches_the_library(tmp_path, shape, jitter, language):
    """Six return/metric pairs at 350 points (some 1000 periods away) within 1e-5 of the range, in float32.

    The table's feature positions keep a quarter step away from the 2^-8 grid's rounding edges, so that
    float32 and float64 round them alike. Vulkan GLSL and HLSL go to wgpu as the SPIR-V glslangValidator
    makes of them, WGSL as text.
    """
    import shader_runtime
    from stabnoise.io.code import glsl_source, hlsl_source, wgsl_source

    reason = shader_runtime.device()
    if isinstance(reason, str):
        pytest.skip(reason)
    dim = len(shape)
    case = frozen(f"cellular_shader_{dim}d")
    table, points = case["table"], case["points"]
    assert table.shape == shape
    if language == "wgsl":
        shader, group, binding = _wgsl_cellular_driver(wgsl_source(table, group=1, binding=2), dim, jitter), 1, 2
    else:
        _tools.require("glslang")  # to make the SPIR-V
        if language == "hlsl":
            group, binding = 1, 3
            source = _hlsl_cellular_driver(hlsl_source(table), dim, jitter, group, binding)
        else:
            group, binding = 2, 0
            source = _glsl_cellular_driver(glsl_source(table, vulkan=True, group=2, binding=0), dim, jitter)
        shader = shader_runtime.spirv(source, tmp_path, hlsl=language == "hlsl")
    first, second = shader_runtime.run_compute(shader, table, points, group=group, binding=binding)
    got = np.concatenate([first, second], axis=1)
    expected, widths = case[f"values_{jitter}"], case[f"widths_{jitter}"]
    for column, (cell_return, distance) in enumerate(_GLSL_CASES[: 3 + dim]):
        largest = np.abs(got[:, column] - expected[column]).max() / widths[column]
        assert largest <= 1e-5, (language, cell_return, distance, largest)


# --- OSL, compiled by Blender's oslc and rendered by Cycles ----------------------------------------------
_OSL_USER_SHADER = """\
#define STABNOISE_FUNCTIONS_ONLY
#define STABNOISE_TABLE "{texture}"
#include "noise.osl"

shader user_cells(point Vector = P, {outputs})
{{
{body}
}}
"""


@pytest.mark.blender
@pytest.mark.parametrize("dim", [1, 2, 3])
def test_osl_cellular_rendered_by_cycles_matches_the_library(tmp_path, dim):
    """Six return/metric pairs at jitter 1 on the render's coarse grid of points within 1e-5 of the range."""
    import blender_osl
    from test_osl import coarse_grid, coarse_index

    _tools.require("blender-python")
    case = frozen(f"osl_{dim}d")
    table = case["cells"]
    _, _, texture = export_table(table, tmp_path / "noise.osl")
    point = "Vector[0]" if dim == 1 else "Vector"
    names = [f"C{k}" for k in range(len(_GLSL_CASES))]
    outputs = ", ".join(f"output float {n} = 0.0" for n in names)
    body = "\n".join(
        f"    {n} = stabnoise_cellular({point}, {CELL_RETURNS.index(r)}, {DISTANCES.index(d)}, 1.0);"
        for n, (r, d) in zip(names, _GLSL_CASES)
    )
    user = tmp_path / "user.osl"
    user.write_text(_OSL_USER_SHADER.format(texture=texture, outputs=outputs, body=body))
    columns, rows, out = blender_osl.render(tmp_path, user, inputs={}, outputs=names, **coarse_grid(dim))
    index = coarse_index(columns, rows)
    for k, (n, (cell_return, distance)) in enumerate(zip(names, _GLSL_CASES)):
        largest = np.abs(out[n] - case["cellular"][k][index]).max() / case["cellular_widths"][k]
        assert largest <= 1e-5, (cell_return, distance, largest)


# --- WebGL2 in headless Chromium: the web export's page in mode=cellular ------------------------------------
def test_webgl_cellular_matches_library_render(tmp_path, tmp_path_factory):
    """The page's cellular mode (F1, euclidean, jitter 1) against `stabnoise render --mode cellular`, to 2/255.

    The render's 8-bit levels are frozen (group ``browser``).
    """
    import functools
    import http.server
    import threading

    from stabnoise.cli.main import main
    from test_browser import MAX_LEVEL_DIFFERENCE, SIZE, SPACING, _QuietHandler, render_in_browser

    _tools.require("chromium")
    case = frozen("browser")
    np.save(tmp_path / "t.npy", case["cells"])
    main(["export", str(tmp_path / "t.npy"), "--format", "web", "--output", str(tmp_path / "plane")])
    handler = functools.partial(_QuietHandler, directory=str(tmp_path))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        rows, columns = SIZE
        url = (
            f"http://127.0.0.1:{server.server_address[1]}/plane/index.html?size={rows}x{columns}"
            f"&spacing={SPACING}&offset=-3,2&mode=cellular"
        )
        browser = render_in_browser(url, tmp_path_factory.mktemp("profile"))
    finally:
        server.shutdown()
        server.server_close()
        thread.join()
    difference = np.abs(browser.astype(np.int64) - case["cellular"].astype(np.int64))
    assert difference.max() <= MAX_LEVEL_DIFFERENCE, difference.max()
    assert browser.std() > 10  # a real image
