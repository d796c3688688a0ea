"""Exports for shaders and engines: every format reads back to the table, the C reference function and
the GLSL compile and (C) evaluate the library's noise, and bad input leaves nothing behind."""

from __future__ import annotations

import json
import os
import re
import shutil
import stat
import subprocess
import sys

import numpy as np
import pytest
from PIL import Image

import stabnoise
from stabnoise import TableNoise
from stabnoise.cli.main import main
from stabnoise.io.export import (
    EXPORT_FORMATS,
    FORMAT_SUFFIXES,
    PNG_MAX,
    atlas_layout,
    c_header,
    export_table,
    glsl_source,
    table_from_atlas,
    table_to_atlas,
)
from stabnoise.io.tables import save_table

from cli_helpers import run


SHAPES = [(16,), (8, 6), (4, 6, 8)]
GCC = shutil.which("gcc")
GLSLANG = shutil.which("glslangValidator")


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
    assert sidecar["shape"] == list(shape) and sidecar["bounds"] == [table.min(), table.max()]
    assert sidecar["dtype"] == "float32" and sidecar["byte_order"] == "little"
    assert "last axis varies fastest" in sidecar["axis_order"]
    assert sidecar["stabnoise_version"] == stabnoise.__version__
    assert sidecar["files"] == {"data": "t.raw"}
    assert sidecar["measures"] == pytest.approx(stabnoise.measure(table, bounds=(table.min(), table.max())).as_dict())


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


def points_for(shape, rng):
    """Points inside and far outside the table, on cell boundaries (half-integers) and on lattice
    points, in both signs, so that every branch of the wrap is taken."""
    count = 300
    points = rng.uniform(-3.0, 3.0, (count, len(shape))) * np.array(shape)
    points[:40] = np.round(points[:40])  # lattice points: weights 1/8, 3/4, 1/8
    points[40:80] = np.round(points[40:80]) + 0.5  # cell boundaries: t = 0
    points[80:90] += 1000.0 * np.array(shape)
    points[90:100] -= 1000.0 * np.array(shape)
    return points


@pytest.mark.skipif(GCC is None, reason="gcc not found: cannot compile the exported C header")
@pytest.mark.parametrize("shape", SHAPES)
def test_c_header_compiles_and_its_function_matches_the_library(tmp_path, rng, shape):
    """The header's reference function, compiled with gcc -std=c99 -Wall -Werror, evaluates the same
    noise as the library on the float32 values it stores (double arithmetic, so to ~1e-15)."""
    table = rng.uniform(-1, 1, shape)
    export_table(table, tmp_path / "table.h")
    arguments = ", ".join(f"p[{k}]" for k in range(len(shape)))
    (tmp_path / "driver.c").write_text(_C_DRIVER.replace("%ARGS%", arguments))
    program = tmp_path / "driver"
    subprocess.run(
        [GCC, "-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-pedantic", str(tmp_path / "driver.c"),
         "-o", str(program), "-lm"], check=True, capture_output=True, text=True,
    )
    points = points_for(shape, rng)
    done = subprocess.run(
        [str(program)], input="\n".join(" ".join(repr(float(v)) for v in p) for p in points),
        check=True, capture_output=True, text=True,
    )
    from_c = np.array(done.stdout.split(), dtype=np.float64)
    expected = TableNoise(table.astype(np.float32).astype(np.float64))(points)
    np.testing.assert_allclose(from_c, expected, rtol=0, atol=1e-12)


def test_c_header_declares_the_table_sizes_and_bounds(rng):
    text = c_header(rng.uniform(0, 1, (8, 6)), bounds=(0, 1), name="tile")
    assert "static const float tile_table[TILE_SIZE0 * TILE_SIZE1] = {" in text
    assert "#define TILE_SIZE0 8" in text and "#define TILE_SIZE1 6" in text
    assert "#define TILE_LO 0.0" in text and "#define TILE_HI 1.0" in text
    assert "static double tile(double x0, double x1)" in text


# --- the GLSL snippet ---------------------------------------------------------------------------------


@pytest.mark.skipif(GLSLANG is None, reason="glslangValidator not found (Debian package glslang-tools)")
@pytest.mark.parametrize("shape", SHAPES)
@pytest.mark.parametrize("version", ["300 es", "330"])
def test_glsl_compiles_as_es300_and_330(tmp_path, rng, shape, version):
    """The snippet is valid GLSL ES 3.00 and GLSL 3.30 behind either #version line, in 1D/2D/3D.
    (Its values are checked in a browser by tests/test_browser.py.)"""
    point = {1: "0.3", 2: "vec2(0.3, -1.2)", 3: "vec3(0.3, -1.2, 7.5)"}[len(shape)]
    source = glsl_source(rng.uniform(-1, 1, shape))
    shader = tmp_path / "noise.frag"
    shader.write_text(
        f"#version {version}\n{source}\nout vec4 color;\n"
        f"void main() {{ color = vec4(stabnoise({point}), stabnoise_fbm({point}), stabnoise_fbm({point}, 3, 2.0, 0.5), 1.0); }}\n"
    )
    done = subprocess.run([GLSLANG, str(shader)], capture_output=True, text=True)
    assert done.returncode == 0, done.stdout + done.stderr


def test_glsl_export_writes_its_texture_beside_it(tmp_path, rng):
    table = rng.uniform(-1, 1, (8, 6))
    written = export_table(table, tmp_path / "noise.glsl")
    assert [p.name for p in written] == ["noise.glsl", "noise.glsl.json", "noise.glsl.raw"]
    sidecar = json.loads((tmp_path / "noise.glsl.json").read_text())
    assert sidecar["files"] == {"shader": "noise.glsl", "texture": "noise.glsl.raw"}
    assert sidecar["texture"]["width"] == 6 and sidecar["texture"]["height"] == 8
    np.testing.assert_array_equal(np.fromfile(tmp_path / "noise.glsl.raw", "<f4").reshape(8, 6), table.astype(np.float32))
    text = (tmp_path / "noise.glsl").read_text()
    assert "float stabnoise(vec2 p)" in text and "float stabnoise_fbm(vec2 p)" in text and "texelFetch" in text
    assert "float stabnoise(vec3 p)" in glsl_source(rng.uniform(-1, 1, (4, 4, 4)))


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
        (["--format", "c", "--name", "2bad", "--output", "out.h"], "name must be a C/GLSL identifier"),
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
    """The texture of a glsl export fails after its shader and sidecar were written to temporaries:
    nothing of the three files (and no temporary) may remain."""
    def broken(path, table):
        path.write_bytes(b"half")
        raise OSError("disk full")

    monkeypatch.setattr("stabnoise.io.export._write_raw", broken)
    with pytest.raises(OSError, match="disk full"):
        export_table(rng.uniform(-1, 1, (4, 4)), tmp_path / "noise.glsl")
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"format": "NPY"}, None),  # formats are case-insensitive
        ({"dim": 3}, "cannot export a 2D table"),
        ({"format": "png", "bounds": (1, 0)}, "lo < hi"),
        ({"format": "png", "table": np.full((4, 4), 0.25)}, r"table is constant \(every value is 0.25\)"),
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
