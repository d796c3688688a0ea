"""Exports for shaders and engines read back, compile, evaluate the library's noise and fail cleanly.

Every format reads back to the table, the C reference function and the GLSL compile and (C) evaluate the
library's noise, and bad input leaves nothing behind.
"""

from __future__ import annotations

import contextlib
import fnmatch
import json
import os
import re
import signal
import stat
import subprocess
import sys
import threading
import time

import numpy as np
import pytest
from PIL import Image

import _tools
import stabnoise
import stabnoise.defaults
import stabnoise.io.export
from cli_helpers import run
from stabnoise.cli.main import main
from stabnoise.io.export import (
    FORMAT_SUFFIXES,
    PNG_MAX,
    atlas_layout,
    c_header,
    export_table,
    glsl_source,
    hlsl_source,
    table_from_atlas,
    table_to_atlas,
    wgsl_source,
)
from stabnoise.io.files import atomic_write_group
from stabnoise.io.tables import save_table
from test_reference_values import frozen

SHAPES = [(16,), (8, 6), (4, 6, 8)]
GCC = _tools.path("gcc")
GLSLANG = _tools.path("glslang")


def export_all(table, folder, **options):
    """Export `table` in every format (EXR only when OpenEXR is installed); format → written paths."""
    formats = [f for f in FORMAT_SUFFIXES if f != "exr" or _has_openexr()]
    return {f: export_table(table, folder / f"t_{f}{FORMAT_SUFFIXES[f][0]}", format=f, **options) for f in formats}


def _has_openexr():
    try:
        import OpenEXR  # noqa: F401
    except ImportError:
        return False
    return True


# --- formats read back ------------------------------------------------------------------------------


def test_a_stabilization_result_exports_with_its_bounds_and_description(tmp_path):
    result = stabnoise.stabilize((16, 16), rng=4, max_iter=5)
    data, sidecar_path = export_table(result, tmp_path / "t.raw")
    np.testing.assert_array_equal(np.fromfile(data, dtype="<f4").reshape(16, 16), result.table.astype(np.float32))
    sidecar = json.loads(sidecar_path.read_text())
    assert sidecar["bounds"] == list(result.bounds)
    assert sidecar["source"]["preset"] == "default" and sidecar["source"]["after"] == result.after.as_dict()


@pytest.mark.parametrize("shape", SHAPES)
def test_raw_and_npy_read_back_exactly_and_sidecar_describes_them(tmp_path, rng, shape):
    table = rng.uniform(-1, 1, shape)
    raw, raw_sidecar = export_table(table, tmp_path / "t.raw")
    data = np.fromfile(raw, dtype="<f4").reshape(shape)
    np.testing.assert_array_equal(data, table.astype(np.float32))
    npy, _ = export_table(table, tmp_path / "u.npy")
    loaded = np.load(npy)
    assert loaded.dtype == table.dtype
    np.testing.assert_array_equal(loaded, table)

    sidecar = json.loads(raw_sidecar.read_text())
    assert sidecar["shape"] == list(shape) and sidecar["bounds"] == list(stabnoise.DEFAULT_BOUNDS)  # none declared
    assert sidecar["dtype"] == "float32" and sidecar["byte_order"] == "little"
    assert "last axis varies fastest" in sidecar["axis_order"]
    assert sidecar["stabnoise_version"] == stabnoise.__version__
    assert sidecar["files"] == {"data": "t.raw"}
    assert sidecar["measures"] == pytest.approx(stabnoise.measure(table).as_dict())


def test_sidecar_carries_seed_and_bounds_declared_by_an_npz_table(tmp_path, rng, capsys):
    source = tmp_path / "table.npz"
    save_table(source, rng.uniform(0, 1, (8, 8)), {"bounds": [0, 1], "seed": 42, "method": "test"})
    main(["export", str(source), "--output", str(tmp_path / "out.raw")])
    out = capsys.readouterr().out.split()
    assert out == [str(tmp_path / "out.raw"), str(tmp_path / "out.raw.json")]
    sidecar = json.loads((tmp_path / "out.raw.json").read_text())
    assert sidecar["seed"] == 42 and sidecar["bounds"] == [0.0, 1.0]
    assert sidecar["source"]["method"] == "test"


def test_atlas_layout_places_slices_row_by_row():
    layout = atlas_layout((5, 4, 6))  # ceil(sqrt(5)) = 3 tile columns, 2 tile rows
    assert layout["tiles"] == [2, 3] and layout["tile_shape"] == [4, 6] and layout["image_shape"] == [8, 18]
    table = np.arange(5 * 4 * 6, dtype=np.float64).reshape(5, 4, 6) + 1
    image = table_to_atlas(table)
    np.testing.assert_array_equal(image[4:8, 6:12], table[4])  # slice 4: tile row 1, tile column 1
    np.testing.assert_array_equal(image[0:4, 12:18], table[2])
    assert np.all(image[4:8, 12:18] == 0)  # the unused sixth tile
    np.testing.assert_array_equal(table_from_atlas(image, table.shape), table)
    assert atlas_layout((8, 6))["image_shape"] == [8, 6] and atlas_layout((16,))["image_shape"] == [1, 16]


@pytest.mark.parametrize("shape", SHAPES)
def test_png_is_16_bit_and_decodes_to_the_table_within_half_a_level(tmp_path, rng, shape):
    bounds = (-0.5, 2.0)
    table = rng.uniform(*bounds, shape)
    table.flat[0], table.flat[1] = bounds  # both ends map to 0 and 65535 exactly
    png, sidecar_path = export_table(table, tmp_path / "t.png", bounds=bounds)
    with Image.open(png) as image:
        assert image.mode.startswith("I;16") or image.mode == "I"
        levels = np.asarray(image, dtype=np.int64)
        text = json.loads(image.text["stabnoise"])
    sidecar = json.loads(sidecar_path.read_text())
    assert list(levels.shape) == sidecar["atlas"]["image_shape"] == atlas_layout(shape)["image_shape"]
    assert levels.min() == 0 and levels.max() == PNG_MAX
    decoded = bounds[0] + (bounds[1] - bounds[0]) * table_from_atlas(levels, shape) / PNG_MAX
    np.testing.assert_allclose(decoded, table, rtol=0, atol=(bounds[1] - bounds[0]) / PNG_MAX / 2 + 1e-12)
    assert text["bounds"] == list(bounds) and text["shape"] == list(shape)


@pytest.mark.parametrize("shape", SHAPES)
def test_exr_holds_the_float32_table(tmp_path, rng, shape):
    OpenEXR = pytest.importorskip("OpenEXR", reason="OpenEXR not installed (pip install 'stabnoise[exr]')")
    table = rng.uniform(-1, 1, shape)
    exr, _ = export_table(table, tmp_path / "t.exr")
    with OpenEXR.File(str(exr), separate_channels=True) as image:
        pixels = image.channels()["Y"].pixels
    assert pixels.dtype == np.float32
    np.testing.assert_array_equal(table_from_atlas(pixels, shape), table.astype(np.float32))


def test_exr_without_openexr_is_a_clear_error_and_writes_nothing(tmp_path, rng, monkeypatch):
    monkeypatch.setitem(sys.modules, "OpenEXR", None)  # makes `import OpenEXR` raise ImportError
    with pytest.raises(stabnoise.InputError, match=r"OpenEXR.*stabnoise\[exr\]"):
        export_table(rng.uniform(-1, 1, (4, 4)), tmp_path / "t.exr")
    assert list(tmp_path.iterdir()) == []


def test_exported_files_get_the_usual_permissions(tmp_path, rng):
    """Not the private 0600 of a temporary file: 0666 minus the umask, like any file a tool creates."""
    umask = os.umask(0o022)
    try:
        for path in export_table(rng.uniform(-1, 1, (4, 4)), tmp_path / "t.glsl"):
            assert stat.S_IMODE(path.stat().st_mode) == 0o644, path.name
    finally:
        os.umask(umask)


def test_same_table_gives_the_same_bytes(tmp_path, rng):
    table = rng.uniform(-1, 1, (4, 6, 8))
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    first, second = export_all(table, tmp_path / "a"), export_all(table, tmp_path / "b")
    for format, paths in first.items():
        for one, other in zip(paths, second[format]):
            assert one.read_bytes() == other.read_bytes(), f"{format}: {one.name} differs"


# --- the C header -------------------------------------------------------------------------------------

_C_DRIVER = r"""
#include <stdio.h>
#include "table.h"
int main(void)
{
    double p[3];
    while (1) {
        for (int k = 0; k < STABNOISE_DIM; ++k)
            if (scanf("%lf", &p[k]) != 1) return 0;
        printf("%.17g\n", stabnoise(%ARGS%));
    }
}
"""


def compile_c(folder, driver: str):
    """Compile `driver` (which includes "table.h" from `folder`) strictly as C99; the program's path."""
    (folder / "driver.c").write_text(driver)
    program = folder / "driver"
    done = subprocess.run(
        [
            GCC,
            "-std=c99",
            "-O2",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-pedantic",
            str(folder / "driver.c"),
            "-o",
            str(program),
            "-lm",
        ],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    return program


@_tools.needs("gcc")
@pytest.mark.parametrize("shape", SHAPES)
def test_c_header_compiles_and_its_function_matches_the_library(tmp_path, shape):
    """The header's reference function, compiled by gcc, evaluates the same noise as the library.

    Compiled with gcc -std=c99 -Wall -Werror, it works on the float32 values it stores, in double
    arithmetic, so it agrees to ~1e-15 with the library's frozen values of the float32-rounded table
    (tests/data, group ``c_header_<d>d``: points on lattice points and cell boundaries, inside the table
    and about 1000 periods away in both signs, so that every branch of the wrap is taken).
    """
    case = frozen(f"c_header_{len(shape)}d")
    table, points = case["table"], case["points"]
    assert table.shape == shape
    export_table(table, tmp_path / "table.h")
    arguments = ", ".join(f"p[{k}]" for k in range(len(shape)))
    program = compile_c(tmp_path, _C_DRIVER.replace("%ARGS%", arguments))
    done = subprocess.run(
        [str(program)],
        input="\n".join(" ".join(repr(float(v)) for v in p) for p in points),
        check=True,
        capture_output=True,
        text=True,
    )
    from_c = np.array(done.stdout.split(), dtype=np.float64)
    np.testing.assert_allclose(from_c, case["value"], rtol=0, atol=1e-12)


def test_c_header_declares_the_table_sizes_and_bounds(rng):
    text = c_header(rng.uniform(0, 1, (8, 6)), bounds=(0, 1), name="tile")
    assert "static const float tile_table[TILE_SIZE0 * TILE_SIZE1] = {" in text
    assert "#define TILE_SIZE0 8" in text and "#define TILE_SIZE1 6" in text
    assert "#define TILE_LO 0.0" in text and "#define TILE_HI 1.0" in text
    assert "static inline double tile(double x0, double x1)" in text
    assert "static inline void tile_gradient(double x0, double x1, double gradient[2])" in text
    assert "static inline double tile_fbm(double x0, double x1, int octaves, double lacunarity, double gain)" in text


# --- the GLSL snippet ---------------------------------------------------------------------------------


@_tools.needs("glslang")
@pytest.mark.parametrize("shape", SHAPES)
@pytest.mark.parametrize("version", ["300 es", "330"])
def test_glsl_compiles_as_es300_and_330(tmp_path, rng, shape, version):
    """The snippet is valid GLSL ES 3.00 and GLSL 3.30 behind either #version line, in 1D/2D/3D.

    Its values are checked in a browser by tests/io/test_browser.py.
    """
    check_glsl(tmp_path, glsl_source(rng.uniform(-1, 1, shape)), len(shape), version)


def check_glsl(folder, source: str, dim: int, version: str, name: str = "stabnoise"):
    """`source` behind `#version VERSION` in a fragment shader calling its functions: glslangValidator, no warning."""
    point = {1: "0.3", 2: "vec2(0.3, -1.2)", 3: "vec3(0.3, -1.2, 7.5)"}[dim]
    shader = folder / "noise.frag"
    shader.write_text(
        f"#version {version}\n{source}\nout vec4 color;\n"
        f"void main() {{ color = vec4({name}({point}), {name}_fbm({point}), "
        f"{name}_fbm({point}, 3, 2.0, 0.5), length({name}_gradient({point}))); }}\n"
    )
    done = subprocess.run([GLSLANG, str(shader)], capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stdout + done.stderr
    assert "WARNING" not in done.stdout + done.stderr, done.stdout + done.stderr


def test_glsl_export_writes_its_texture_beside_it(tmp_path, rng):
    table = rng.uniform(-1, 1, (8, 6))
    written = export_table(table, tmp_path / "noise.glsl")
    assert [p.name for p in written] == ["noise.glsl", "noise.glsl.json", "noise.glsl.raw"]
    sidecar = json.loads((tmp_path / "noise.glsl.json").read_text())
    assert sidecar["files"] == {"shader": "noise.glsl", "texture": "noise.glsl.raw"}
    assert sidecar["texture"]["width"] == 6 and sidecar["texture"]["height"] == 8
    np.testing.assert_array_equal(
        np.fromfile(tmp_path / "noise.glsl.raw", "<f4").reshape(8, 6), table.astype(np.float32)
    )
    text = (tmp_path / "noise.glsl").read_text()
    assert "float stabnoise(vec2 p)" in text and "float stabnoise_fbm(vec2 p)" in text and "texelFetch" in text
    assert "float stabnoise(vec3 p)" in glsl_source(rng.uniform(-1, 1, (4, 4, 4)))


# --- every float written reads back ----------------------------------------------------------------

_TINY = float(np.finfo(np.float32).smallest_subnormal)  # 2**-149, the smallest positive float32
#: Tables whose values C and GLSL literals have to get exactly right: integer values (a polished table
#: reaches its bounds exactly, as ±1), signed zeros, both bounds, subnormal float32 and float32 extremes.
EDGE_TABLES = {
    "integer-valued at the bounds": ([-1.0, 1.0, 0.0, -0.0, 1.0, -1.0, 0.5, -0.5], (-1.0, 1.0)),
    "integer-valued wide": ([-3.0, 2.0, 0.0, 1.0, -2.0, 3.0, 100000000.0, -1e9], (-1e9, 1e9)),
    "tiny": ([1e-30, -1e-30, _TINY, -_TINY, 0.0, -0.0, 3 * _TINY, 1e-38], (-1e-30, 1e-30)),
    "huge": (
        [3e38, -3e38, 1e38, 0.0, -0.0, 1.0, -2.5e38, float(np.finfo(np.float32).max)],
        (-float(np.finfo(np.float32).max), float(np.finfo(np.float32).max)),
    ),
}

_C_VALUES_DRIVER = r"""
#include <stdio.h>
#include <string.h>
#include "table.h"
int main(void)
{
    for (int i = 0; i < (int)(sizeof stabnoise_table / sizeof stabnoise_table[0]); ++i) {
        unsigned int bits;
        memcpy(&bits, &stabnoise_table[i], sizeof bits);
        printf("%u\n", bits);
    }
    printf("%a %a\n", (double)STABNOISE_LO, (double)STABNOISE_HI);
    return stabnoise(0.5, 0.5) != stabnoise(0.5, 0.5);  /* uses the function, as a program would */
}
"""


def edge_table(case):
    values, bounds = EDGE_TABLES[case]
    return np.array(values, dtype=np.float64).reshape(2, 4), bounds


@_tools.needs("gcc")
@pytest.mark.parametrize("case", EDGE_TABLES)
def test_c_header_literals_compile_and_read_back_bit_for_bit(tmp_path, case):
    """Gcc -std=c99 -pedantic -Werror accepts every literal of the C header, and each reads back exactly.

    Each table value reads back as exactly the float32 the table rounds to (the bits, so -0.0 too), and the
    bounds as exactly the doubles.
    """
    table, bounds = edge_table(case)
    export_table(table, tmp_path / "table.h", bounds=bounds)
    program = compile_c(tmp_path, _C_VALUES_DRIVER)
    *bits, last = subprocess.run([str(program)], check=True, capture_output=True, text=True).stdout.splitlines()
    expected = table.astype(np.float32).ravel().view(np.uint32)
    np.testing.assert_array_equal(np.array(bits, dtype=np.uint64), expected)
    assert [float.fromhex(v) for v in last.split()] == list(bounds)


@_tools.needs("glslang")
@pytest.mark.parametrize("case", EDGE_TABLES)
def test_glsl_literals_compile_and_read_back(tmp_path, case):
    """The GLSL snippet compiles as ES 3.00 and 3.30, and its literals and its texture read back.

    Its literals are the bounds, the fBm constants and the band offsets; its bounds read back as the float32
    of the bounds; the texture holds the table's float32 values bit for bit.
    """
    table, bounds = edge_table(case)
    shader, _, texture = export_table(table, tmp_path / "t.glsl", bounds=bounds)
    source = shader.read_text()
    for version in ("300 es", "330"):
        check_glsl(tmp_path, source, 2, version)
    literals = dict(re.findall(r"#define STABNOISE_(LO|HI) (\S+)", source))
    assert [np.float32(literals[k]) for k in ("LO", "HI")] == [np.float32(b) for b in bounds]
    assert texture.read_bytes() == table.astype("<f4").tobytes()


@pytest.mark.parametrize("case", EDGE_TABLES)
def test_sidecars_are_strict_json_and_keep_the_bounds_exactly(tmp_path, case):
    """Every sidecar is strict JSON and holds the bounds exactly.

    Strict is JSON as the standard defines it: no NaN or Infinity, which a measure of an extreme table can
    produce (those are null).
    """
    table, bounds = edge_table(case)

    def refuse(constant):
        raise AssertionError(f"sidecar holds {constant}, which is not JSON")

    for written in export_all(table, tmp_path, bounds=bounds).values():
        sidecar = json.loads(written[1].read_text(), parse_constant=refuse)
        assert sidecar["bounds"] == list(bounds)


@pytest.mark.parametrize(
    "seed",
    [
        "a */ int broken; /* b",
        "line\nbreak",
        "trailing backslash \\",
        "\u00fcn\u00efcode \u2014 text",
        "*/\n#error x",
        "tab\there",
    ],
)
def test_seed_text_cannot_break_the_code_comments(tmp_path, rng, seed):
    """Metadata text cannot break the header comments of the C and GLSL exports.

    Metadata text goes into those comments; whatever it holds, the code compiles, and text that is not plain
    is written as a JSON string that reads back.
    """
    table = rng.uniform(-1, 1, (4, 4))
    export_table(table, tmp_path / "table.h", metadata={"seed": seed})
    shader, _, _ = export_table(table, tmp_path / "t.glsl", metadata={"seed": seed})
    header = (tmp_path / "table.h").read_text()
    written = re.search(r"seed: (.*)\.$", header, re.MULTILINE).group(1)
    assert json.loads(written) == seed
    if GCC is not None:
        compile_c(tmp_path, '#include "table.h"\nint main(void) { return stabnoise(0.5, 0.5) > 2.0; }\n')
    if GLSLANG is not None:
        check_glsl(tmp_path, shader.read_text(), 2, "300 es")


@pytest.mark.parametrize(
    "name",
    [
        "int",
        "static",
        "sin",
        "vec2",
        "main",
        "texture",
        "value",
        "float",
        "ceil",
        "texelFetch",
        "sampler2D",
        "gl_noise",
        "gl",
        "_noise",
        "my__noise",
        "NAN",
        "class",
    ],
)
def test_names_c_or_glsl_cannot_take_are_refused_in_one_line(tmp_path, table_file, capsys, name):
    code, out, err = run(
        ["export", str(table_file), "--format", "glsl", "--name", name, "-o", str(tmp_path / "n.glsl")], capsys
    )
    assert code == 2 and out == "" and err.count("\n") == 1
    assert f"name {name!r} is " in err and "would not compile" in err
    assert not (tmp_path / "n.glsl").exists()


@pytest.mark.parametrize("name", ["tile", "noise_int", "Stab2", "sin_table", "x"])
def test_other_names_compile_in_c_and_glsl(tmp_path, rng, name):
    table = rng.uniform(-1, 1, (4, 6))
    export_table(table, tmp_path / "table.h", name=name)
    shader, _, _ = export_table(table, tmp_path / "t.glsl", name=name)
    if GCC is not None:
        compile_c(tmp_path, f'#include "table.h"\nint main(void) {{ return {name}(0.5, 1.5) > 2.0; }}\n')
    if GLSLANG is not None:
        check_glsl(tmp_path, shader.read_text(), 2, "330", name=name)


def test_exports_contain_only_their_dimension_and_no_template_fields(rng):
    for shape in SHAPES:
        table = rng.uniform(-1, 1, shape)
        for text in (
            c_header(table),
            glsl_source(table),
            glsl_source(table, vulkan=True),
            hlsl_source(table),
            wgsl_source(table),
        ):
            assert "DIM ==" not in text and "${" not in text


# --- bad input ------------------------------------------------------------------------------------------


@pytest.fixture
def table_file(tmp_path, rng):
    path = tmp_path / "table.npy"
    np.save(path, rng.uniform(-1, 1, (4, 6, 8)))
    return path


@pytest.mark.parametrize(
    "argv_tail, message",
    [
        (["--format", "tiff", "--output", "out.tiff"], "format must be one of 'npy', 'raw'"),
        (["--output", "out.tiff"], "output suffix '.tiff' is not one of"),
        (["--format", "png", "--output", "out.raw"], "must end in .png for format 'png'"),
        (["--format", "glsl", "--dim", "2", "--output", "out.glsl"], "cannot export a 3D table .* as glsl 2D"),
        (["--output", "out.json"], "not one of"),
        (["--format", "c", "--name", "2bad", "--output", "out.h"], "name must be a C/GLSL/HLSL/WGSL identifier"),
        (["--bounds", "-0.5,0.5", "--output", "out.raw"], r"outside bounds \[-0.5, 0.5\]"),
        (["--output", "missing/out.raw"], "folder .*missing' does not exist"),
    ],
)
def test_bad_input_is_one_line_exit_2_and_writes_nothing(tmp_path, table_file, capsys, monkeypatch, argv_tail, message):
    monkeypatch.chdir(tmp_path)
    before = sorted(tmp_path.iterdir())
    code, out, err = run(["export", str(table_file), *argv_tail], capsys)
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and err.startswith("Error: ")
    assert re.search(message, err), err
    assert sorted(tmp_path.iterdir()) == before


def test_output_beneath_a_file_is_refused(tmp_path, table_file, capsys):
    code, _, err = run(["export", str(table_file), "--output", str(table_file / "out.raw")], capsys)
    assert code == 2 and "does not exist" in err


def test_existing_output_is_kept_unless_overwrite(tmp_path, table_file, capsys):
    output = tmp_path / "out.glsl"
    main(["export", str(table_file), "--output", str(output)])
    capsys.readouterr()
    (tmp_path / "out.glsl.raw").write_bytes(b"keep me")  # one of the three files exists: refuse them all
    shader = output.read_bytes()
    output.unlink()
    code, _, err = run(["export", str(table_file), "--output", str(output)], capsys)
    assert code == 2 and "exists" in err and "pass overwrite (--overwrite)" in err
    assert not output.exists() and (tmp_path / "out.glsl.raw").read_bytes() == b"keep me"
    main(["export", str(table_file), "--output", str(output), "--overwrite"])
    assert output.read_bytes() == shader and (tmp_path / "out.glsl.raw").stat().st_size == 4 * 6 * 8 * 4


def test_a_failure_while_writing_leaves_no_file_behind(tmp_path, rng, monkeypatch):
    """A failure while writing a glsl export leaves none of its files behind, and no temporary.

    The texture fails after the shader and the sidecar were written to temporaries: nothing of the three
    files (and no temporary) may remain.
    """

    def broken(path, table):
        path.write_bytes(b"half")
        raise OSError("disk full")

    monkeypatch.setattr("stabnoise.io.export._binary.write_raw", broken)
    with pytest.raises(OSError, match="disk full"):
        export_table(rng.uniform(-1, 1, (4, 4)), tmp_path / "noise.glsl")
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"format": "NPY"}, None),  # formats are case-insensitive
        ({"dim": 3}, "cannot export a 2D table"),
        ({"format": "png", "bounds": (1, 0)}, "lo < hi"),
        ({"format": "png", "table": np.full((4, 4), 3.0)}, r"outside bounds \[-1, 1\]; pass bounds"),
    ],
)
def test_api_checks(tmp_path, rng, kwargs, message):
    suffix = ".png" if kwargs.get("format") == "png" else ".npy"
    table = kwargs.pop("table", rng.uniform(-1, 1, (4, 4)))
    call = lambda: export_table(table, tmp_path / f"t{suffix}", **kwargs)  # noqa: E731
    if message is None:
        assert call()[0].exists()
    else:
        with pytest.raises(stabnoise.InputError, match=message):
            call()
        assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda t, d: export_table(t, None), r"output must be a file name \(a str or a path\); got None"),
        (lambda t, d: export_table(t, 3.5), "output must be a file name"),
        (lambda t, d: export_table(t, d / "t.raw", metadata={"when": object()}), r"metadata\['when'\] is <object"),
        (
            lambda t, d: export_table(t, d / "t.raw", metadata={"tags": {1, 2}}),
            r"metadata\['tags'\] is \{1, 2\} \(set\)",
        ),
        (
            lambda t, d: export_table(t, d / "t.raw", metadata={"a": [1, {"b": b"x"}]}),
            r"metadata\['a'\]\[1\]\['b'\] is b'x' \(bytes\)",
        ),
        (
            lambda t, d: export_table(t, d / "t.raw", metadata={(1, 2): 3}),
            r"metadata has key \(1, 2\); keys must be text",
        ),
        (lambda t, d: export_table(t, d / "t.raw", metadata=[1, 2]), r"metadata must be a dict; got \[1, 2\]"),
        (lambda t, d: export_table(t, d / "t.h", name="int"), "name 'int' is a C"),
        (lambda t, d: export_table(t, d / "t.glsl", bounds=(-1e39, 1)), "bounds .* do not fit the float32"),
        (
            lambda t, d: export_table(t * 1e39, d / "t.raw", bounds=(-1e39, 1e39)),
            "table values reach 1e\\+39; format 'raw' stores float32",
        ),
        (lambda t, d: export_table(t, d / "site", format="web"), "format 'web' shows 2D tables"),
    ],
)
def test_api_errors_are_one_line_input_errors_and_write_nothing(tmp_path, call, message):
    table = np.linspace(-1, 1, 16) if "web" in message else np.linspace(-1, 1, 16).reshape(4, 4)
    with pytest.raises(stabnoise.InputError, match=message) as error:
        call(table, tmp_path)
    assert "\n" not in str(error.value)
    assert list(tmp_path.iterdir()) == []


def test_metadata_with_numpy_values_is_written_as_json(tmp_path, rng):
    metadata = {"seed": np.int64(3), "weights": np.array([1.0, 0.5]), "gain": np.float32(0.25), "shape": (4, 4)}
    _, sidecar = export_table(rng.uniform(-1, 1, (4, 4)), tmp_path / "t.raw", metadata=metadata)
    source = json.loads(sidecar.read_text())["source"]
    assert source == {"seed": 3, "weights": [1.0, 0.5], "gain": 0.25, "shape": [4, 4]}


@pytest.mark.parametrize("dtype", ["float16", "float32", "float64", "int8", "int32", "uint16"])
def test_npy_keeps_the_tables_own_dtype_from_an_array_and_from_a_file(tmp_path, capsys, dtype):
    table = np.array(
        [[-3, 1, 2, 0], [1, 2, 3, -1]] if not dtype.startswith("uint") else [[3, 1, 2, 0], [1, 2, 3, 5]], dtype=dtype
    )
    written, sidecar = export_table(table, tmp_path / "a.npy", bounds=(-3, 5))
    np.save(tmp_path / "table.npy", table)
    main(["export", str(tmp_path / "table.npy"), "--bounds=-3,5", "-o", str(tmp_path / "b.npy")])
    for path in (written, tmp_path / "b.npy"):
        loaded = np.load(path)
        assert loaded.dtype == np.dtype(dtype), path.name
        np.testing.assert_array_equal(loaded, table)
    assert json.loads(sidecar.read_text())["dtype"] == dtype


@pytest.mark.parametrize("output", ["UP.NPY", "Up.Npy", "T.RAW", "T.H", "T.GLSL", "T.PNG", "t.F32"])
def test_output_suffixes_in_any_case_hold_the_data(tmp_path, monkeypatch, capsys, output):
    """`-o UP.NPY` used to exit 0 leaving UP.NPY empty: np.save appended .npy to the temporary file."""
    monkeypatch.chdir(tmp_path)
    main(["export", "default-2d", "-o", output])
    table = stabnoise.defaults.open_table("default-2d").values
    written = sorted(p.name for p in tmp_path.iterdir())
    assert output in written and f"{output}.json" in written and not [n for n in written if n.startswith(".")]
    if output.lower().endswith(".npy"):
        np.testing.assert_array_equal(np.load(output), table)
    elif output.lower().endswith((".raw", ".f32")):
        np.testing.assert_array_equal(np.fromfile(output, "<f4").reshape(table.shape), table.astype(np.float32))
    else:
        assert (tmp_path / output).stat().st_size > 1000


def test_every_format_of_one_table_sits_side_by_side(tmp_path, table_file, capsys):
    """Exporting one stem in every format writes every file, each sidecar naming its own files.

    `-o n.h`, then `-o n.glsl`, ... used to be refused because n.json existed. (glsl-vulkan, whose suffix
    .glsl is glsl's too, goes beside them under another stem.)
    """
    outputs, used = {}, set()
    for format, suffixes in FORMAT_SUFFIXES.items():
        if format != "exr" or _has_openexr():
            stem = "n" if suffixes[0] not in used else "m"
            used.add(suffixes[0])
            outputs[format] = tmp_path / f"{stem}{suffixes[0]}"
            main(["export", str(table_file), "--format", format, "-o", str(outputs[format])])
    for format, output in outputs.items():
        sidecar = json.loads(output.with_name(output.name + ".json").read_text())
        assert sidecar["format"] == format
        assert all((tmp_path / name).is_file() for name in sidecar["files"].values())


# --- the web page -------------------------------------------------------------------------------------


def test_web_export_writes_the_page_and_the_glsl_it_renders(tmp_path, capsys):
    main(["export", "default-3d", "--format", "web", "--name", "tile", "-o", str(tmp_path / "site")])
    names = sorted(p.name for p in (tmp_path / "site").iterdir())
    assert names == ["index.html", "stabnoise.glsl", "stabnoise.glsl.json", "stabnoise.glsl.raw", "stabnoise.js"]
    sidecar = json.loads((tmp_path / "site" / "stabnoise.glsl.json").read_text())
    assert sidecar["format"] == "web" and sidecar["name"] == "tile" and sidecar["shape"] == [64, 64, 64]
    assert sidecar["files"]["texture"] == "stabnoise.glsl.raw" and sidecar["files"]["page"] == "index.html"
    assert 'src="stabnoise.js"' in (tmp_path / "site" / "index.html").read_text()
    assert "float tile(vec3 p)" in (tmp_path / "site" / "stabnoise.glsl").read_text()


def test_a_failed_web_export_removes_the_folder_it_created(tmp_path, monkeypatch):
    def broken(path, table):
        raise OSError("disk full")

    monkeypatch.setattr("stabnoise.io.export._binary.write_raw", broken)
    with pytest.raises(OSError, match="disk full"):
        export_table(np.linspace(-1, 1, 16).reshape(4, 4), tmp_path / "site", format="web")
    assert list(tmp_path.iterdir()) == []


def test_web_export_into_a_file_is_refused(tmp_path, table_file, capsys):
    (tmp_path / "site").write_text("a file")
    code, _, err = run(["export", str(table_file), "--format", "web", "-o", str(tmp_path / "site")], capsys)
    assert code == 2 and "is a file; format 'web' writes a folder" in err


# --- writing files: groups, interruptions, concurrent writers --------------------------------------


def test_an_interrupted_group_leaves_none_of_its_files(tmp_path):
    paths = [tmp_path / f"slice_{k}.png" for k in range(8)]
    with pytest.raises(KeyboardInterrupt), atomic_write_group(paths) as temporaries:
        for k, temporary in enumerate(temporaries):
            if k == 4:
                raise KeyboardInterrupt
            temporary.write_bytes(b"slice")
    assert list(tmp_path.iterdir()) == []


def test_sigint_while_a_group_gets_its_names_comes_after_the_whole_group(tmp_path, monkeypatch):
    """A SIGINT arriving between two renames of a group is held back until every file has its name."""
    rename, renamed = os.replace, []

    def interrupted(source, target):
        if not renamed:
            os.kill(os.getpid(), signal.SIGINT)
        rename(source, target)
        renamed.append(target)

    monkeypatch.setattr(os, "replace", interrupted)
    paths = [tmp_path / f"{k}.out" for k in range(3)]
    with pytest.raises(KeyboardInterrupt), atomic_write_group(paths, overwrite=True) as temporaries:
        for temporary in temporaries:
            temporary.write_bytes(b"data")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["0.out", "1.out", "2.out"]


def test_an_interrupted_3d_png_stack_render_leaves_no_slice_and_the_rerun_works(tmp_path, monkeypatch, capsys):
    from stabnoise.cli import render

    save = render.formats.save_png16
    calls = []

    def interrupted(path, image, text):
        calls.append(path)
        if len(calls) == 5:
            raise KeyboardInterrupt
        save(path, image, text)

    argv = [
        "render",
        "--kind",
        "value",
        "--seed",
        "1",
        "--period",
        "8",
        "--size",
        "8x8x16",
        "-o",
        str(tmp_path / "v.png"),
    ]
    monkeypatch.setattr(render.formats, "save_png16", interrupted)
    code, _, _ = run(argv, capsys)
    assert code == 130 and list(tmp_path.iterdir()) == []
    monkeypatch.setattr(render.formats, "save_png16", save)
    main(argv)
    assert sorted(p.name for p in tmp_path.iterdir()) == [f"v_{k:04d}.png" for k in range(16)]
    code, _, err = run(argv, capsys)
    assert code == 2 and "v_0000.png' exists (and 15 more of the outputs)" in err


def _race(tmp_path, monkeypatch, tables, overwrite):
    """Export each table (as thread A, B, ...) to one stem at the same time.

    All are past their existence checks before any commits; thread → the exception it raised (or None).
    """
    barrier = threading.Barrier(len(tables))
    write_raw = stabnoise.io.export._binary.write_raw

    def write_after_all_checked(path, table):
        barrier.wait(timeout=10)
        write_raw(path, table)

    monkeypatch.setattr("stabnoise.io.export._binary.write_raw", write_after_all_checked)
    outcome = {}

    def export(label, table):
        try:
            export_table(table, tmp_path / "n.raw", overwrite=overwrite)
            outcome[label] = None
        except Exception as error:  # noqa: BLE001 - the test reports it
            outcome[label] = error

    threads = [threading.Thread(target=export, args=(label, table), name=label) for label, table in tables.items()]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join(timeout=60)
    return outcome


def test_of_two_writers_refusing_to_overwrite_exactly_one_wins(tmp_path, monkeypatch):
    """Of two exports to one stem that refuse to overwrite, exactly one succeeds and the files are its.

    Both pass the existence check before either writes; the name is taken atomically (os.link), so one
    export succeeds and the other is refused.
    """
    tables = {"A": np.linspace(-1, 1, 16).reshape(4, 4), "B": np.linspace(-1, 1, 36).reshape(6, 6)}
    outcome = _race(tmp_path, monkeypatch, tables, overwrite=False)
    winners = [label for label, error in outcome.items() if error is None]
    assert len(winners) == 1, outcome
    loser = ({"A", "B"} - set(winners)).pop()
    assert isinstance(outcome[loser], stabnoise.InputError) and "exists" in str(outcome[loser])
    shape = json.loads((tmp_path / "n.raw.json").read_text())["shape"]
    assert shape == list(tables[winners[0]].shape) and (tmp_path / "n.raw").stat().st_size == 4 * np.prod(shape)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["n.raw", "n.raw.json"]


def test_two_writers_with_overwrite_never_mix_their_files(tmp_path, monkeypatch):
    """Two exports to one stem with overwrite leave a table and a sidecar from the same export.

    The renames are timed so that, unserialized, the table of A would end up beside the sidecar of B: A
    renames its table last (B goes first), then B its sidecar last. The folder lock makes each group's
    renames one step, so the table and the sidecar come from the same export.
    """
    rename, ready = os.replace, threading.Barrier(2)

    def staggered(source, target):
        first = str(target).endswith(".raw")
        me = threading.current_thread().name
        if (me == "A") == first:
            time.sleep(0.2)  # A's table and B's sidecar come second
        rename(source, target)
        if first:
            with contextlib.suppress(threading.BrokenBarrierError):
                ready.wait(timeout=0.5)  # both tables renamed before either sidecar (unless serialized)

    monkeypatch.setattr(os, "replace", staggered)
    tables = {"A": np.linspace(-1, 1, 16).reshape(4, 4), "B": np.linspace(-1, 1, 36).reshape(6, 6)}
    outcome = _race(tmp_path, monkeypatch, tables, overwrite=True)
    assert outcome == {"A": None, "B": None}
    shape = json.loads((tmp_path / "n.raw.json").read_text())["shape"]
    assert (tmp_path / "n.raw").stat().st_size == 4 * np.prod(shape), "table of one export, sidecar of the other"


# --- packaging ----------------------------------------------------------------------------------------

ROOT = _tools.ROOT


def test_every_template_file_is_package_data():
    """Every file under io/templates matches a package-data pattern of pyproject.toml.

    The exports read their templates and the web page from the installed package, so a file no pattern
    matches would be missing from a wheel. (The sdist and wheel themselves are listed by `python -m build`;
    see the packaging note of docs/guide/install.md.)
    """
    tomllib = pytest.importorskip("tomllib", reason="tomllib is in the standard library from Python 3.11")
    patterns = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["package-data"]["stabnoise"]
    package = ROOT / "src" / "stabnoise"
    files = [p.relative_to(package).as_posix() for p in (package / "io" / "templates").rglob("*") if p.is_file()]
    assert {"io/templates/noise.h", "io/templates/noise.glsl", "io/templates/web/index.html"} <= set(files)
    missing = [f for f in files if not any(fnmatch.fnmatch(f, pattern) for pattern in patterns)]
    assert missing == []


def test_each_format_is_one_record_that_the_cli_help_lists(capsys):
    """EXPORT_FORMATS, FORMAT_SUFFIXES and the --format help all come from the one registry of formats."""
    from stabnoise.io.export._registry import FORMATS

    assert stabnoise.io.export.EXPORT_FORMATS == tuple(FORMATS)
    assert FORMAT_SUFFIXES == {name: record.suffixes for name, record in FORMATS.items() if not record.folder}
    code, out, _ = run(["export", "--help"], capsys)
    help_text = " ".join(out.split())
    assert code == 0 and all(f"{name}: {record.description}" in help_text for name, record in FORMATS.items())
