"""The exports' cellular noise, compiled and executed, against stabnoise.CellularNoise on the exported table."""

import subprocess

import numpy as np
import pytest

import _tools
from stabnoise import export_table
from stabnoise.noise import CellularNoise
from stabnoise.noise.cellular import CELL_RETURNS, DISTANCES
from test_export import SHAPES, compile_c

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


@pytest.fixture
def rng():
    return np.random.default_rng(1515)


@_tools.needs("gcc")
@pytest.mark.parametrize("shape", SHAPES)
def test_c_header_cellular_matches_the_library(tmp_path, rng, shape):
    """Every return type and metric at jitter 1 and 0.6, inside and far outside the table: to 1e-12.

    The header reads the float32 table it stores, so the library is given the same float32 values.
    """
    table = rng.uniform(-1, 1, shape).astype(np.float32)
    export_table(table, tmp_path / "table.h")
    arguments = ", ".join(f"p[{k}]" for k in range(len(shape)))
    program = compile_c(tmp_path, _C_CELLULAR_DRIVER.replace("%ARGS%", arguments))
    points = rng.uniform(-3.0, 3.0, (150, len(shape))) * np.array(shape)
    points[:20] += 1000.0 * np.array(shape)
    points[20:40] -= 1000.0 * np.array(shape)
    cases = [(r, d, j) for r in range(len(CELL_RETURNS)) for d in range(len(DISTANCES)) for j in (1.0, 0.6)]
    lines = [f"{r} {d} {j!r} " + " ".join(repr(float(v)) for v in p) for r, d, j in cases for p in points]
    done = subprocess.run([str(program)], input="\n".join(lines), check=True, capture_output=True, text=True)
    from_c = np.array(done.stdout.split(), dtype=np.float64).reshape(len(cases), len(points))
    for row, (r, d, j) in zip(from_c, cases):
        noise = CellularNoise(table.astype(np.float64), cell_return=CELL_RETURNS[r], distance=DISTANCES[d], jitter=j)
        np.testing.assert_allclose(row, noise(points), rtol=0, atol=1e-12, err_msg=f"{noise!r}")


# --- GLSL (Vulkan) and WGSL, run as compute shaders on lavapipe ----------------------------------------------------
#: What the driver writes per point: three values, then one per axis (the runtime's layout).
_GLSL_CASES = [("f1", "euclidean"), ("f2", "manhattan"), ("f2-f1", "chebyshev"),
               ("value", "euclidean"), ("f1", "chebyshev"), ("f2", "euclidean")]


def _glsl_cellular_driver(snippet, dim, jitter):
    call = [f"stabnoise_cellular(p, {CELL_RETURNS.index(r)}, {DISTANCES.index(d)}, {jitter!r})" for r, d in _GLSL_CASES]
    second = ", ".join(call[3:3 + dim] + ["0.0"] * (4 - dim))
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


def _quarter_step_table(shape, rng):
    """A float32 table whose feature positions (jitter 1 and 1/2) keep away from the 2^-8 grid's rounding edges.

    Every position lies a quarter step or more from a boundary, so float32 and float64 round it alike.
    """
    steps = rng.integers(0, 256, shape)
    return (-1.0 + 2.0 * (steps + 0.25) / 256).astype(np.float32)


def _wgsl_cellular_driver(module, dim, jitter):
    call = [f"stabnoise_cellular(p, {CELL_RETURNS.index(r)}, {DISTANCES.index(d)}, {jitter!r})" for r, d in _GLSL_CASES]
    second = ", ".join(call[3:3 + dim] + ["0.0"] * (4 - dim))
    return module + f"""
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


def _hlsl_cellular_driver(include, dim, jitter, group, binding):
    call = [f"stabnoise_cellular(noise_texture, p, {CELL_RETURNS.index(r)}, {DISTANCES.index(d)}, {jitter!r})"
            for r, d in _GLSL_CASES]
    call[0] = call[0].replace("noise_texture, ", "")  # one call through STABNOISE_TABLE
    second = ", ".join(call[3:3 + dim] + ["0.0"] * (4 - dim))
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
def test_shader_cellular_runs_on_vulkan_and_matches_the_library(tmp_path, rng, shape, jitter, language):
    """Six return/metric pairs at 700 points (some 1000 periods away) within 1e-5 of the range, in float32.

    Vulkan GLSL and HLSL go to wgpu as the SPIR-V glslangValidator makes of them, WGSL as text.
    """
    import shader_runtime
    from stabnoise.io.code import glsl_source, hlsl_source, wgsl_source
    from test_shader_exports import GLSLANG

    reason = shader_runtime.device()
    if isinstance(reason, str):
        pytest.skip(reason)
    dim = len(shape)
    table = _quarter_step_table(shape, rng)
    near = rng.uniform(-2.0, 2.0, (600, dim)) * np.array(shape)
    far = np.round(rng.uniform(-3.0, 3.0, (100, dim)) * np.array(shape)) + 0.25 + 1000.0 * np.array(shape)
    points = np.concatenate([near, far]).astype(np.float32)
    if language == "wgsl":
        shader, group, binding = _wgsl_cellular_driver(wgsl_source(table, group=1, binding=2), dim, jitter), 1, 2
    else:
        if GLSLANG is None:
            pytest.skip("glslangValidator not found (Debian package glslang-tools): cannot make the SPIR-V")
        if language == "hlsl":
            group, binding = 1, 3
            source = _hlsl_cellular_driver(hlsl_source(table), dim, jitter, group, binding)
        else:
            group, binding = 2, 0
            source = _glsl_cellular_driver(glsl_source(table, vulkan=True, group=2, binding=0), dim, jitter)
        shader = shader_runtime.spirv(source, tmp_path, hlsl=language == "hlsl")
    first, second = shader_runtime.run_compute(shader, table, points, group=group, binding=binding)
    got = np.concatenate([first, second], axis=1)
    for column, (cell_return, distance) in enumerate(_GLSL_CASES[:3 + dim]):
        noise = CellularNoise(table.astype(np.float64), cell_return=cell_return, distance=distance, jitter=jitter)
        expected = noise(points.astype(np.float64))
        width = noise.range[1] - noise.range[0]
        largest = np.abs(got[:, column] - expected).max() / width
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
    """Six return/metric pairs at jitter 1 on the render's grid of points within 1e-5 of the range."""
    import blender_osl
    from test_osl import GRIDS, SHAPES, _points

    _tools.require("blender-python")
    table = _quarter_step_table(SHAPES[dim], np.random.default_rng(dim))
    _, _, texture = export_table(table, tmp_path / "noise.osl")
    point = "Vector[0]" if dim == 1 else "Vector"
    names = [f"C{k}" for k in range(len(_GLSL_CASES))]
    outputs = ", ".join(f"output float {n} = 0.0" for n in names)
    body = "\n".join(f"    {n} = stabnoise_cellular({point}, {CELL_RETURNS.index(r)}, {DISTANCES.index(d)}, 1.0);"
                     for n, (r, d) in zip(names, _GLSL_CASES))
    user = tmp_path / "user.osl"
    user.write_text(_OSL_USER_SHADER.format(texture=texture, outputs=outputs, body=body))
    columns, rows, out = blender_osl.render(tmp_path, user, inputs={}, outputs=names, origin=GRIDS[dim][0],
                                            column_step=GRIDS[dim][1], row_step=GRIDS[dim][2])
    points = _points(dim, columns, rows)
    for n, (cell_return, distance) in zip(names, _GLSL_CASES):
        noise = CellularNoise(table.astype(np.float64), cell_return=cell_return, distance=distance)
        largest = np.abs(out[n] - noise(points)).max() / (noise.range[1] - noise.range[0])
        assert largest <= 1e-5, (cell_return, distance, largest)


# --- WebGL2 in headless Chromium: the web export's page in mode=cellular ------------------------------------
def test_webgl_cellular_matches_library_render(tmp_path, tmp_path_factory):
    """The page's cellular mode (F1, euclidean, jitter 1) against `stabnoise render --mode cellular`, to 2/255."""
    import functools
    import http.server
    import threading

    from stabnoise.cli.main import main
    from test_browser import MAX_LEVEL_DIFFERENCE, SIZE, SPACING, _QuietHandler, render_in_browser, to_8bit

    _tools.require("chromium")
    table = np.random.default_rng(3).uniform(-1, 1, (16, 12))
    np.save(tmp_path / "t.npy", table)
    main(["export", str(tmp_path / "t.npy"), "--format", "web", "--output", str(tmp_path / "plane")])
    handler = functools.partial(_QuietHandler, directory=str(tmp_path))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        rows, columns = SIZE
        url = (f"http://127.0.0.1:{server.server_address[1]}/plane/index.html?size={rows}x{columns}"
               f"&spacing={SPACING}&offset=-3,2&mode=cellular")
        browser = render_in_browser(url, tmp_path_factory.mktemp("profile"))
    finally:
        server.shutdown()
        server.server_close()
        thread.join()
    main(["render", str(tmp_path / "t.npy"), "--mode", "cellular", "--size", f"{rows}x{columns}", "--spacing",
          str(SPACING), "--offset", "-3,2", "-o", str(tmp_path / "c.png")])
    from PIL import Image

    with Image.open(tmp_path / "c.png") as image:
        expected = to_8bit(np.asarray(image, dtype=np.int64))
    difference = np.abs(browser.astype(np.int64) - expected)
    assert difference.max() <= MAX_LEVEL_DIFFERENCE, difference.max()
    assert browser.std() > 10  # a real image
