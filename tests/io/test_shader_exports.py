"""The HLSL, WGSL and Vulkan GLSL exports and the C header's gradient and fBm: compiled and run.

Each export is compiled by its language's real compiler (glslangValidator for Vulkan GLSL and, through
its HLSL front end, HLSL; naga, the WGSL validator of wgpu and Firefox; gcc and g++), and executed on a
real runtime: the C functions as a program, the shaders as compute shaders on a Vulkan device through
wgpu (tests/shader_runtime.py; Mesa's lavapipe, a CPU device, where there is no GPU), compared with the
frozen values of :class:`~stabnoise.TableNoise`, its gradient and :class:`~stabnoise.FractalNoise` on the
same tables and points (tests/data, groups ``shader_<d>d``: near points with lattice points and cell
boundaries among them, then far points).

Tolerance of the float32 shaders: 1e-5 of the output range (the issue's target). The shaders compute in
float32, so a point ``p`` is itself known to ``ulp(p)/2`` and the noise, whose slope is at most
``hi - lo`` per lattice unit along an axis (the derivative weights' positive part sums to at most 1),
moves by up to ``(hi - lo)·|p|·2^-24`` from the coordinate rounding alone, plus a few float32 roundings
of the 3^d weighted terms. With ``|p| <= 2n`` (n <= 32) that is below 4e-6 of the range; the fBm's band
coordinates ``λ^b p + o_b`` are rounded the same way, each band's error scaled by ``g^b`` against a slope
``λ^b`` larger (``g λ = 1`` with the defaults), so the fBm stays within the same fraction of its range.
Far points (±1000 periods) are whole and half lattice coordinates, exact in float32, so they check the
wrap without coordinate rounding; the fBm is compared on the near points only (its higher bands scale
far coordinates beyond float32's resolution, as any float32 shader does).
"""

from __future__ import annotations

import re
import subprocess

import numpy as np
import pytest

import _tools
import shader_runtime
from cli_helpers import run
from stabnoise import FractalNoise, TableNoise
from stabnoise.io.code import TEXTURE_LIMITS, c_header, glsl_source, hlsl_source, wgsl_source
from stabnoise.io.export import export_table
from stabnoise.noise.fractal import DEFAULT_GAIN, DEFAULT_OCTAVES
from test_export import EDGE_TABLES, edge_table
from test_reference_values import frozen, record

SHAPES = [(32,), (16, 24), (8, 12, 16)]
GCC, GXX = _tools.path("gcc"), _tools.path("g++")
GLSLANG = _tools.path("glslang")
NAGA = _tools.path("naga")
#: Largest difference from the library, as a fraction of the output range (see the module docstring).
TOLERANCE = 1e-5

needs_glslang = _tools.needs("glslang")
needs_naga = _tools.needs("naga")


def table_for(shape, rng):
    return rng.uniform(-1.0, 1.0, shape).astype(np.float32)


def shader_case(shape):
    """The frozen float64 table, float32 points (near, then far), far count and expected values of `shape`."""
    case = frozen(f"shader_{len(shape)}d")
    assert case["table"].shape == shape
    assert tuple(record()["other_fbm"]) == shader_runtime.OTHER_FBM
    return case


def expected_values(case) -> np.ndarray:
    """The frozen (value, fBm with the defaults, fBm with the drivers' other options), shape (N, 3)."""
    return np.stack([case["value"], case["fbm"], case["fbm_other"]], axis=1)


def reference(table, points):
    """(value, fBm with the defaults, fBm with the drivers' other options) and the gradient, in float64, live."""
    noise = TableNoise(table.astype(np.float64), bounds=(-1.0, 1.0))
    octaves, lacunarity, gain = shader_runtime.OTHER_FBM
    other = FractalNoise(noise, octaves=octaves, lacunarity=lacunarity, gain=gain)
    points = points.astype(np.float64)
    return np.stack([noise(points), FractalNoise(noise)(points), other(points)], axis=1), noise.gradient(points)


def largest_differences(case, values, gradients):
    """Largest differences from the frozen values as fractions of the ranges: value, fBm, other fBm, gradient."""
    difference = np.abs(values - expected_values(case)) / case["widths"]
    difference[len(case["points"]) - int(case["far"]) :, 1:] = 0.0  # no fBm at far points (see the module docstring)
    gradient = np.abs(gradients - case["gradient"]).max() / 2.0  # the slope's bound is hi - lo = 2
    return {
        "value": difference[:, 0].max(),
        "fbm": difference[:, 1].max(),
        "fbm_other": difference[:, 2].max(),
        "gradient": gradient,
    }


def compile_or_fail(command, *, cwd=None):
    done = subprocess.run(command, capture_output=True, text=True, check=False, cwd=cwd)
    assert done.returncode == 0, f"{' '.join(map(str, command))}:\n{done.stdout}{done.stderr}"
    return done


# --- the C header: gradient and fBm, compiled as C and C++ and run ------------------------------------------

_C_DRIVER = r"""
#include <stdio.h>
#include "table.h"
int main(void)
{
    double p[3], g[3] = {0.0, 0.0, 0.0};
    while (1) {
        for (int k = 0; k < STABNOISE_DIM; ++k)
            if (scanf("%lf", &p[k]) != 1) return 0;
#if STABNOISE_DIM == 1
        g[0] = stabnoise_gradient(p[0]);
        double f = stabnoise_fbm(p[0], STABNOISE_FBM_OCTAVES, STABNOISE_FBM_LACUNARITY, STABNOISE_FBM_GAIN);
        double h = stabnoise_fbm(p[0], %OTHER%);
        double v = stabnoise(p[0]);
#elif STABNOISE_DIM == 2
        stabnoise_gradient(p[0], p[1], g);
        double f = stabnoise_fbm(p[0], p[1], STABNOISE_FBM_OCTAVES, STABNOISE_FBM_LACUNARITY, STABNOISE_FBM_GAIN);
        double h = stabnoise_fbm(p[0], p[1], %OTHER%);
        double v = stabnoise(p[0], p[1]);
#else
        stabnoise_gradient(p[0], p[1], p[2], g);
        double f = stabnoise_fbm(p[0], p[1], p[2], STABNOISE_FBM_OCTAVES, STABNOISE_FBM_LACUNARITY,
                                 STABNOISE_FBM_GAIN);
        double h = stabnoise_fbm(p[0], p[1], p[2], %OTHER%);
        double v = stabnoise(p[0], p[1], p[2]);
#endif
        printf("%.17g %.17g %.17g %.17g %.17g %.17g\n", v, f, h, g[0], g[1], g[2]);
    }
}
"""


@pytest.mark.parametrize("shape", SHAPES)
@pytest.mark.parametrize("compiler", ["gcc", "g++"])
def test_c_gradient_and_fbm_compile_strictly_and_match_the_library(tmp_path, shape, compiler):
    """Compiled as C99 and C++11 with -Wall -Wextra -Werror -pedantic, value, gradient and fBm agree.

    With the frozen values of the library's noise of the float32-rounded table to 1e-12: the header
    computes in double on the float32 table it stores, with the same band offsets. With the library's
    noise of the float64 table itself (computed here) within
    what its header comment states: the rounding moves each table value by at most 2^-24 of the largest
    |value|, the B-spline weights are non-negative and sum to one (value, every fBm band) and the
    derivative weights' absolute values sum to at most 2 (gradient).
    """
    path = _tools.require(compiler)
    case = shader_case(shape)
    table = case["table"]  # float64, as a stabilized table is
    header = c_header(table)
    (tmp_path / "table.h").write_text(header)
    # the tolerances the header's comment states: against the float32-rounded table, and the rounding
    comment = " ".join(header[: header.index("*/")].replace("*", " ").split())
    float32_tolerance = float(re.search(r"float32-rounded table \(.*?\) to (\d+e-\d+)", comment)[1])
    rounding = 2.0 ** -float(re.search(r"at most 2\^-(\d+) \(\S+\) of the table's largest \|value\|", comment)[1])
    other = ", ".join(map(str, shader_runtime.OTHER_FBM))
    (tmp_path / "driver.c").write_text(_C_DRIVER.replace("%OTHER%", other))
    language = ["-x", "c", "-std=c99"] if compiler == "gcc" else ["-x", "c++", "-std=c++11"]
    compile_or_fail(
        [path, *language, "-O2", "-Wall", "-Wextra", "-Werror", "-pedantic", "driver.c", "-o", "driver", "-lm"],
        cwd=tmp_path,
    )
    points = case["points"].astype(np.float64)
    lines = "\n".join(" ".join(repr(float(v)) for v in p) for p in points)
    done = subprocess.run([str(tmp_path / "driver")], input=lines, capture_output=True, text=True, check=True)
    out = np.array(done.stdout.split(), dtype=np.float64).reshape(len(points), 6)
    np.testing.assert_allclose(out[:, :3], expected_values(case), rtol=0, atol=float32_tolerance)
    np.testing.assert_allclose(out[:, 3 : 3 + len(shape)], case["gradient"], rtol=0, atol=float32_tolerance)
    rounding *= np.abs(table).max()
    fbm_options = ((DEFAULT_OCTAVES, DEFAULT_GAIN), shader_runtime.OTHER_FBM[::2])
    gains = [sum(gain**b for b in range(octaves)) for octaves, gain in fbm_options]
    values, gradient = reference(table, points)
    assert np.all(np.abs(out[:, :3] - values) <= rounding * np.array([1.0, *gains]) + float32_tolerance)
    assert np.all(np.abs(out[:, 3 : 3 + len(shape)] - gradient) <= 2.0 * rounding + float32_tolerance)
    assert np.abs(out[:, 0] - values[:, 0]).max() > 1e-10  # so the header comment has to say which table


# --- compiled by the languages' compilers ------------------------------------------------------------


@needs_naga
@pytest.mark.parametrize("shape", SHAPES)
@pytest.mark.parametrize("group, binding", [(1, 0), (3, 999)])  # the driver uses group 0
def test_wgsl_module_and_a_shader_calling_it_validate_with_naga(tmp_path, rng, shape, group, binding):
    module = wgsl_source(table_for(shape, rng), group=group, binding=binding)
    assert f"@group({group}) @binding({binding}) var stabnoise_table:" in module
    for name, text in (("module.wgsl", module), ("driver.wgsl", shader_runtime.wgsl_driver(module, len(shape)))):
        (tmp_path / name).write_text(text)
        compile_or_fail([NAGA, str(tmp_path / name)])


@needs_glslang
@pytest.mark.parametrize("shape", SHAPES)
@pytest.mark.parametrize("combined", [False, True], ids=["sampled-image", "combined-sampler"])
def test_vulkan_glsl_compiles_with_glslang_v(tmp_path, rng, shape, combined):
    """`glslangValidator -V` (Vulkan SPIR-V) takes the snippet behind #version 450.

    As a sampled image and, with STABNOISE_COMBINED_SAMPLER defined, as a combined image sampler.
    """
    snippet = glsl_source(table_for(shape, rng), vulkan=True, group=2, binding=7)
    assert "layout(set = 2, binding = 7) uniform" in snippet
    driver = shader_runtime.glsl_driver(snippet, len(shape))
    if combined:
        driver = driver.replace("#version 450\n", "#version 450\n#define STABNOISE_COMBINED_SAMPLER\n", 1)
    (tmp_path / "driver.comp").write_text(driver)
    compile_or_fail([GLSLANG, "-V", "-o", str(tmp_path / "driver.spv"), str(tmp_path / "driver.comp")])
    disassembly = subprocess.run(
        [GLSLANG, "-V", "-H", "-o", str(tmp_path / "d.spv"), str(tmp_path / "driver.comp")],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    assert (" TypeSampledImage " in disassembly) == combined  # glslang's -H listing drops the Op prefix
    assert " ImageFetch " in disassembly and " ImageSample" not in disassembly  # integer texel loads only


@needs_glslang
@pytest.mark.parametrize("shape", SHAPES)
@pytest.mark.parametrize("combined", [False, True], ids=["sampled-image", "combined-sampler"])
@pytest.mark.parametrize("stage", ["frag", "comp"])
def test_vulkan_glsl_compiles_without_a_warning(tmp_path, rng, shape, combined, stage):
    """`glslangValidator -V` prints nothing but the file name for the snippet, in a fragment and in a compute shader.

    (A ``highp`` on the table's declaration made it warn "all default precisions are highp" at every
    fragment-shader compile.)
    """
    snippet = glsl_source(table_for(shape, rng), vulkan=True, group=0, binding=3)
    if stage == "comp":
        shader = shader_runtime.glsl_driver(snippet, len(shape))
    else:
        point = {1: "0.3", 2: "vec2(0.3, -1.2)", 3: "vec3(0.3, -1.2, 7.5)"}[len(shape)]
        shader = (
            f"#version 450\n{snippet}\nlayout(location = 0) out vec4 color;\n"
            f"void main() {{ color = vec4(stabnoise({point}), stabnoise_fbm({point}), 0.0, 1.0); }}\n"
        )
    if combined:
        shader = shader.replace("#version 450\n", "#version 450\n#define STABNOISE_COMBINED_SAMPLER\n", 1)
    path = tmp_path / f"driver.{stage}"
    path.write_text(shader)
    done = compile_or_fail([GLSLANG, "-V", "-o", str(tmp_path / "driver.spv"), str(path)])
    assert (done.stdout + done.stderr).strip() == str(path), done.stdout + done.stderr


_HLSL_POINT = {1: "0.3", 2: "float2(0.3, -1.2)", 3: "float3(0.3, -1.2, 7.5)"}


@needs_glslang
@pytest.mark.parametrize("shape", SHAPES)
@pytest.mark.parametrize("stage", ["comp", "frag"])
@pytest.mark.parametrize("target", ["vulkan1.0", "vulkan1.3"])
def test_hlsl_include_compiles_with_glslangs_hlsl_front_end(tmp_path, rng, shape, stage, target):
    """The include compiles with glslang's HLSL front end, in a compute and a pixel shader.

    To SPIR-V 1.0 and 1.6, called both with the texture as an argument and through a global named by
    STABNOISE_TABLE.
    """
    dim = len(shape)
    texture = "Texture3D<float>" if dim == 3 else "Texture2D<float>"
    include = hlsl_source(table_for(shape, rng))
    p = _HLSL_POINT[dim]
    calls = (
        f"stabnoise(table, {p}) + stabnoise_fbm(table, {p}) + stabnoise_fbm(table, {p}, 3, 1.9, 0.6)"
        f" + stabnoise_fbm({p}, 4) + length(stabnoise_gradient(table, {p})) + length(stabnoise_gradient({p}))"
    )
    if stage == "comp":
        entry = (
            f"RWStructuredBuffer<float> result;\n[numthreads(1, 1, 1)]\nvoid main(uint3 id : SV_DispatchThreadID)"
            f" {{ result[id.x] = {calls}; }}\n"
        )
    else:
        entry = f"float4 main(float4 position : SV_Position) : SV_Target {{ return float4({calls}, 0, 0, 1); }}\n"

    def to_spirv(name: str) -> None:
        """Compile ``name.hlsl`` through glslang's HLSL front end to SPIR-V for the stage and target."""
        hlsl, spirv = str(tmp_path / f"{name}.hlsl"), str(tmp_path / f"{name}.spv")
        command = [GLSLANG, "-D", "-V", "-S", stage, "-e", "main", "--target-env", target, "--auto-map-bindings"]
        compile_or_fail([*command, "-o", spirv, hlsl])

    (tmp_path / "shader.hlsl").write_text(f"{texture} table;\n#define STABNOISE_TABLE table\n{include}\n{entry}")
    to_spirv("shader")
    # the texture-argument form alone, without the global
    (tmp_path / "plain.hlsl").write_text(
        f"{texture} table;\n{include}\n{entry.replace(f'stabnoise_fbm({p}, 4)', '0')}".replace(
            f"length(stabnoise_gradient({p}))", "0"
        )
    )
    to_spirv("plain")


# --- executed on a Vulkan device through wgpu, compared with the library ------------------------------


def _run(language, table, points, tmp_path):
    """The export of `table` in `language`, run on `points`: values and gradients."""
    reason = shader_runtime.device()
    if isinstance(reason, str):
        pytest.skip(reason)
    dim = table.ndim
    if language == "wgsl":
        shader = shader_runtime.wgsl_driver(wgsl_source(table, group=1, binding=2), dim)
        group, binding = 1, 2
    else:
        _tools.require("glslang")  # to make the SPIR-V
        if language == "glsl-vulkan":
            source = shader_runtime.glsl_driver(glsl_source(table, vulkan=True, group=2, binding=0), dim)
            group, binding = 2, 0
        else:
            group, binding = 1, 3
            source = shader_runtime.hlsl_driver(hlsl_source(table), dim, group, binding)
        shader = shader_runtime.spirv(source, tmp_path, hlsl=language == "hlsl")
    return shader_runtime.run_compute(shader, table, points, group=group, binding=binding)


@pytest.mark.vulkan
@pytest.mark.parametrize("shape", SHAPES)
@pytest.mark.parametrize("language", ["wgsl", "glsl-vulkan", "hlsl"])
def test_shader_runs_on_vulkan_and_matches_the_library(tmp_path, shape, language):
    """Value, gradient, default fBm and another fBm within 1e-5 of their ranges of the frozen values.

    At 525 points of the float32-rounded frozen table. WGSL goes to wgpu as text; Vulkan GLSL and HLSL as
    the SPIR-V glslangValidator makes of them.
    """
    case = shader_case(shape)
    values, gradients = _run(language, case["table"].astype(np.float32), case["points"], tmp_path)
    largest = largest_differences(case, values, gradients)
    print(
        f"{language} {len(shape)}D largest differences / range: "
        + ", ".join(f"{k} {v:.2e}" for k, v in largest.items())
    )
    assert max(largest.values()) <= TOLERANCE, largest


# --- bad input ----------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "format, shape",
    [
        ("wgsl", (TEXTURE_LIMITS["wgsl"][0] + 2,)),
        ("wgsl", (TEXTURE_LIMITS["wgsl"][1] + 2, 2, 2)),
        ("hlsl", (TEXTURE_LIMITS["hlsl"][0] + 2,)),
        ("glsl-vulkan", (TEXTURE_LIMITS["glsl-vulkan"][1] + 2, 2, 2)),
        ("glsl-vulkan", (2, TEXTURE_LIMITS["glsl-vulkan"][0] + 2)),
    ],
)
def test_a_table_beyond_the_targets_texture_limits_is_refused_naming_the_limit(tmp_path, capsys, format, shape):
    path = tmp_path / "big.npy"
    np.save(path, np.zeros(shape))
    output = tmp_path / f"n{'.glsl' if format == 'glsl-vulkan' else '.' + format}"
    code, out, err = run(["export", str(path), "--format", format, "-o", str(output)], capsys)
    assert code == 2 and out == "" and err.count("\n") == 1
    limit = TEXTURE_LIMITS[format][1 if len(shape) == 3 else 0]
    assert f"allows at most {limit} (" in err and TEXTURE_LIMITS[format][2] in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["big.npy"]


@pytest.mark.parametrize(
    "argv_tail, message",
    [
        (["--format", "wgsl", "--group", "4", "-o", "n.wgsl"], "group must be a whole number from 0 to 3; got 4"),
        (["--format", "wgsl", "--binding", "1000", "-o", "n.wgsl"], "binding must be a whole number from 0 to 999"),
        (
            ["--format", "glsl-vulkan", "--binding", "-1", "-o", "n.glsl"],
            "binding must be a whole number from 0 to 999",
        ),
        (["--format", "hlsl", "--group", "1", "-o", "n.hlsl"], "group is for formats 'glsl-vulkan' and 'wgsl'"),
        (["--format", "glsl", "--binding", "1", "-o", "n.glsl"], "binding is for formats 'glsl-vulkan' and 'wgsl'"),
        (["--format", "wgsl", "-o", "n.hlsl"], r"must end in \.wgsl for format 'wgsl'"),
        (["--format", "hlsl", "--name", "lerp", "-o", "n.hlsl"], "name 'lerp' is an HLSL intrinsic function"),
        (["--format", "wgsl", "--name", "fn", "-o", "n.wgsl"], "name 'fn' is a WGSL keyword or reserved word"),
        (["--format", "c", "--name", "float2", "-o", "n.h"], "name 'float2' is an HLSL keyword"),
        (["--format", "glsl-vulkan", "--name", "textureLoad", "-o", "n.glsl"], "WGSL predeclared type or built-in"),
    ],
)
def test_bad_shader_options_are_one_line_exit_2_and_write_nothing(tmp_path, capsys, monkeypatch, argv_tail, message):
    monkeypatch.chdir(tmp_path)
    np.save(tmp_path / "t.npy", np.zeros((4, 6)))
    code, out, err = run(["export", "t.npy", *argv_tail], capsys)
    assert code == 2 and out == "" and err.count("\n") == 1 and err.startswith("Error: ")
    assert re.search(message, err), err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["t.npy"]


def test_shader_exports_write_their_texture_and_say_where_it_is_bound(tmp_path, rng):
    table = table_for((4, 6, 8), rng)
    for format, output, binding in (
        ("wgsl", "n.wgsl", {"group": 1, "binding": 5}),
        ("hlsl", "n.hlsl", {}),
        ("glsl-vulkan", "v.glsl", {"group": 3, "binding": 0}),
    ):
        written = export_table(table, tmp_path / output, format=format, **binding)
        assert [p.name for p in written] == [output, output + ".json", output + ".raw"]
        np.testing.assert_array_equal(np.fromfile(written[2], "<f4").reshape(table.shape), table)
        texture = __import__("json").loads(written[1].read_text())["texture"]
        assert (texture["width"], texture["height"], texture["depth"]) == (8, 6, 4)
        if format == "wgsl":
            assert (texture["group"], texture["binding"]) == (1, 5)
        elif format == "glsl-vulkan":
            assert (texture["set"], texture["binding"]) == (3, 0)
        else:
            assert "binding" not in texture


def test_one_name_serves_every_language(rng):
    """`name` prefixes every exported function, in each language, with the same three functions."""
    table = table_for((4, 6), rng)
    texts = {
        "c": c_header(table, name="tile"),
        "glsl": glsl_source(table, name="tile"),
        "hlsl": hlsl_source(table, name="tile"),
        "wgsl": wgsl_source(table, name="tile"),
    }
    for language, text in texts.items():
        for function in ("tile", "tile_gradient", "tile_fbm"):
            assert re.search(rf"\b{function}\(", text), (language, function)
        assert "stabnoise(" not in text and "DIM ==" not in text and "${" not in text


@pytest.mark.parametrize("case", EDGE_TABLES)
def test_edge_literals_compile_in_every_shader_language(tmp_path, case):
    """Bounds at float32's ends (huge, tiny, integer-valued) are literals WGSL, HLSL and Vulkan GLSL take."""
    table, bounds = edge_table(case)
    if NAGA is not None:
        (tmp_path / "n.wgsl").write_text(shader_runtime.wgsl_driver(wgsl_source(table, bounds=bounds, group=1), 2))
        compile_or_fail([NAGA, str(tmp_path / "n.wgsl")])
    if GLSLANG is not None:
        shader_runtime.spirv(
            shader_runtime.glsl_driver(glsl_source(table, bounds=bounds, vulkan=True, group=1), 2), tmp_path, hlsl=False
        )
        shader_runtime.spirv(
            shader_runtime.hlsl_driver(hlsl_source(table, bounds=bounds), 2, 1, 0), tmp_path, hlsl=True
        )
    missing = _tools.missing("naga", "glslang")
    if missing:
        pytest.skip(f"{missing}: only the other languages' literals were compiled")
