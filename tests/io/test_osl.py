"""The OSL export: its files, its names, and its shader compiled by oslc and rendered by Blender's Cycles.

The renders (``blender_osl``) evaluate the exported shader, as a script node and as functions included
in a user's shader, at a grid of points and compare value, gradient and fBm with the frozen values of
:class:`TableNoise`, :meth:`TableNoise.gradient` and :func:`stabnoise.fbm` on the same table and points
(tests/data, groups ``osl_<d>d``).
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from PIL import Image

import _tools
import blender_osl
from cli_helpers import run
from stabnoise.io.export import export_table, table_to_atlas
from stabnoise.io.osl import osl_source
from stabnoise.io.tables import save_table
from stabnoise.noise.fractal import MAX_OCTAVES, octave_offsets
from test_reference_values import frozen, record

#: Blender renders are heavy (seconds each): behind the `blender` marker, which CI runs on purpose.
_skip_without_blender = _tools.needs("blender-python")


def needs_blender(test):
    return pytest.mark.blender(_skip_without_blender(test))


#: Grids of points per dimension (origin, column step, row step) at RESOLUTION pixels a side: dyadic
#: steps, so that the shader's float32 arithmetic Origin + Column * ColumnStep + Row * RowStep gives the
#: points exactly; they cover negative coordinates and more than one period of the frozen tables.
GRIDS = {int(dim): grid for dim, grid in record()["osl_grids"].items()}
RESOLUTION = record()["osl_resolution"]
#: The coarser grid of the combinator and cellular renders: the same region at twice the steps.
COARSE_RESOLUTION = record()["osl_coarse_resolution"]


def grid_index(columns, rows):
    """Where the pixels (columns, rows) of a render of GRIDS sit in the frozen arrays."""
    return columns * RESOLUTION + rows


def coarse_grid(dim) -> dict:
    """The :func:`blender_osl.render` grid arguments of the coarse grid of `dim` dimensions."""
    origin, column_step, row_step = GRIDS[dim]
    scale = RESOLUTION // COARSE_RESOLUTION
    return {
        "origin": origin,
        "column_step": [scale * v for v in column_step],
        "row_step": [scale * v for v in row_step],
        "resolution": COARSE_RESOLUTION,
    }


def coarse_index(columns, rows):
    """Where the pixels (columns, rows) of a render of :func:`coarse_grid` sit in the frozen coarse arrays."""
    return columns * COARSE_RESOLUTION + rows


# --- the files ---------------------------------------------------------------------------------------


@pytest.mark.parametrize("shape", [(16,), (8, 6), (6, 4, 8)])
def test_osl_export_writes_shader_float_tiff_and_sidecar(tmp_path, rng, shape):
    table = rng.uniform(-1, 1, shape)
    written = export_table(table, tmp_path / "noise.osl")
    assert [p.name for p in written] == ["noise.osl", "noise.osl.json", "noise.osl.tif"]
    with Image.open(tmp_path / "noise.osl.tif") as image:  # one float32 channel, the atlas exactly
        assert image.mode == "F" and image.tag_v2[339] == (3,) and image.tag_v2[258] == (32,)
        np.testing.assert_array_equal(np.asarray(image), table_to_atlas(table.astype(np.float32)))
    sidecar = json.loads((tmp_path / "noise.osl.json").read_text())
    assert sidecar["files"] == {"shader": "noise.osl", "texture": "noise.osl.tif"} and sidecar["name"] == "stabnoise"
    texture = sidecar["texture"]
    assert [texture["height"], texture["width"]] == list(table_to_atlas(table).shape)
    assert '"interp", "closest"' in texture["lookup"]
    text = (tmp_path / "noise.osl").read_text()
    assert '#define STABNOISE_TABLE "noise.osl.tif"' in text and "shader stabnoise_shader(" in text


def test_osl_source_holds_only_its_dimension_and_no_template_fields(rng):
    for shape, point in (((16,), "float"), ((8, 6), "point"), ((6, 4, 8), "point")):
        text = osl_source(rng.uniform(-1, 1, shape))
        assert "${" not in text and "DIM ==" not in text
        assert f"float stabnoise({point} p)" in text and f"float stabnoise_fbm({point} p)" in text
        assert ("ATLAS_COLUMNS" in text) == (len(shape) == 3)


def test_osl_band_offsets_are_the_librarys(rng):
    text = osl_source(rng.uniform(-1, 1, (8, 6)))
    offsets = octave_offsets(MAX_OCTAVES, 2)
    for row in offsets[:4]:
        assert f"point({float(row[0])!r}, {float(row[1])!r}, 0.0)" in text


def test_osl_export_gives_the_same_bytes_twice(tmp_path, rng):
    table = rng.uniform(-1, 1, (6, 4, 8))
    (tmp_path / "a").mkdir(), (tmp_path / "b").mkdir()
    first = [p.read_bytes() for p in export_table(table, tmp_path / "a" / "n.osl", metadata={"seed": 3})]
    second = [p.read_bytes() for p in export_table(table, tmp_path / "b" / "n.osl", metadata={"seed": 3})]
    assert len(first) == 3 and first == second


@pytest.fixture
def table_file(tmp_path, rng):
    return save_table(tmp_path / "t.npy", rng.uniform(-1, 1, (8, 6)))


@pytest.mark.parametrize(
    "name",
    [
        "color",
        "noise",
        "texture",
        "P",
        "shader",
        "point",
        "output",
        "value",
        "gradient",
        "_noise",
        "my__noise",
        "9lives",
        "mod",
    ],
)
def test_names_osl_cannot_take_are_refused_in_one_line(tmp_path, table_file, capsys, name):
    code, out, err = run(
        ["export", str(table_file), "--format", "osl", "--name", name, "-o", str(tmp_path / "n.osl")], capsys
    )
    assert code == 2 and out == "" and err.count("\n") == 1 and "name" in err
    assert not list(tmp_path.glob("n.osl*"))


def test_osl_refuses_bounds_beyond_float32(tmp_path, table_file, capsys):
    code, _, err = run(["export", str(table_file), "--bounds=-1e39,1", "-o", str(tmp_path / "n.osl")], capsys)
    assert code == 2 and "float32" in err and not list(tmp_path.glob("n.osl*"))


# --- compiled by oslc and rendered by Cycles --------------------------------------------------------


def _tolerance(value_range, gain=None, octaves=None):
    """The issue's bound for float32 targets: 1e-5 of the output range (of fBm's range for fBm).

    What float32 costs here: the value is a sum of at most 27 products of values <= 1 (about 2e-6);
    the grid points are exact (dyadic steps); fBm rounds its band coordinates lacunarity^b p + o_b
    (below 256 here: half an ulp is 1.5e-5 cells, times a slope <= max |table difference| = 2, times
    gain^b), which sums to about 1.5e-5 over the bands, below 1e-5 of fBm's range (2 * sum gain^b).
    """
    lo, hi = value_range
    return 1e-5 * (hi - lo) * (1.0 if gain is None else sum(gain**b for b in range(octaves)))


@needs_blender
@pytest.mark.parametrize("dim", [1, 2, 3])
def test_osl_shader_rendered_by_cycles_matches_the_library(tmp_path, dim):
    case = frozen(f"osl_{dim}d")
    table = case["table"]
    name = "rock_noise" if dim == 3 else "stabnoise"
    shader, _, texture = export_table(table, tmp_path / "noise.osl", name=name)
    octaves, lacunarity, gain = 5, 1.875, 0.6
    components = [f"Gradient.{k}" for k in range(dim)]
    columns, rows, out = blender_osl.render(
        tmp_path,
        shader,
        inputs={"Table": str(texture), "Octaves": octaves, "Lacunarity": lacunarity, "Gain": gain},
        outputs=["Value", *components, "Fbm"],
        origin=GRIDS[dim][0],
        column_step=GRIDS[dim][1],
        row_step=GRIDS[dim][2],
    )
    index = grid_index(columns, rows)
    errors = {
        "value": np.abs(out["Value"] - case["value"][index]).max(),
        "gradient": max(np.abs(out[c] - case["gradient"][index, k]).max() for k, c in enumerate(components)),
        "fbm": np.abs(out["Fbm"] - case["fbm"][index]).max(),  # the frozen fBm has these options
    }
    print(f"OSL {dim}D in Cycles, largest differences: {errors}")
    assert errors["value"] <= _tolerance(case["range"]) and errors["gradient"] <= _tolerance(case["range"])
    assert errors["fbm"] <= _tolerance(case["range"], gain, octaves)


@needs_blender
def test_osl_shader_finds_its_texture_by_the_default_relative_name(tmp_path):
    """Dropped in as it is (Table left at its default file name), it finds the texture in the working directory."""
    case = frozen("osl_2d")
    shader, _, _ = export_table(case["table"], tmp_path / "noise.osl")
    columns, rows, out = blender_osl.render(
        tmp_path,
        shader,
        inputs={},
        outputs=["Value"],
        origin=GRIDS[2][0],
        column_step=GRIDS[2][1],
        row_step=GRIDS[2][2],
        resolution=8,
        cwd=tmp_path,
    )  # the first 8 columns and rows of the grid
    assert np.abs(out["Value"] - case["value"][grid_index(columns, rows)]).max() <= _tolerance(case["range"])


@needs_blender
def test_osl_compiles_with_any_accepted_name_and_any_seed_text(tmp_path, rng):
    """Names next to reserved ones and seed text that would end a comment or a string still compile."""
    table = rng.uniform(-1, 1, (4, 6))
    shaders = [
        export_table(table, tmp_path / f"{name}.osl", name=name)[0]
        for name in ("tile", "noise_int", "Stab2", "color_noise", "x")
    ]
    for k, seed in enumerate(["a\n// b", '*/ \\ "q"', "émile"]):
        shaders.append(export_table(table, tmp_path / f"seed{k}.osl", metadata={"seed": seed})[0])
    for shape in ((16,), (6, 4, 8)):
        shaders.append(export_table(rng.uniform(-1, 1, shape), tmp_path / f"d{len(shape)}.osl", name="rock")[0])
    blender_osl.compile_osl(tmp_path, shaders)


USER_SHADER = """\
#define STABNOISE_FUNCTIONS_ONLY
#define STABNOISE_TABLE "{texture}"
#include "noise.osl"

shader user_noise(point Vector = P, output float Value = 0.0, output vector Gradient = vector(0.0),
                  output float Fbm = 0.0, output float Twice = 0.0)
{{
    Value = stabnoise(Vector);
    float value;
    Gradient = stabnoise_gradient(Vector, value);
    Twice = value - Value;  // the gradient's value output is the noise
    Fbm = stabnoise_fbm(Vector);
}}
"""


@needs_blender
def test_osl_functions_included_in_a_users_shader_match_the_library(tmp_path):
    """The function file included by a user's shader, with the fBm defaults (6 octaves, 2, 0.5)."""
    case = frozen("osl_2d")
    _, _, texture = export_table(case["table"], tmp_path / "noise.osl")
    user = tmp_path / "user.osl"
    user.write_text(USER_SHADER.format(texture=texture))
    columns, rows, out = blender_osl.render(
        tmp_path,
        user,
        inputs={},
        outputs=["Value", "Gradient.0", "Gradient.1", "Twice", "Fbm"],
        origin=GRIDS[2][0],
        column_step=GRIDS[2][1],
        row_step=GRIDS[2][2],
    )
    index = grid_index(columns, rows)
    errors = {
        "value": np.abs(out["Value"] - case["value"][index]).max(),
        "gradient": max(np.abs(out[f"Gradient.{k}"] - case["gradient"][index, k]).max() for k in range(2)),
        "fbm": np.abs(out["Fbm"] - case["fbm_default"][index]).max(),
    }
    print(f"OSL functions in a user's shader in Cycles, largest differences: {errors}")
    assert np.array_equal(out["Twice"], np.zeros_like(out["Twice"]))
    assert errors["value"] <= _tolerance(case["range"]) and errors["gradient"] <= _tolerance(case["range"])
    assert errors["fbm"] <= _tolerance(case["range"], 0.5, 6)
