"""The table as a texture file: the raw texel layout the sidecar states, and the DDS export read by a DDS reader.

The DDS files are read back by the ``ddsfile`` crate (the DDS parser of Bevy's image loader), built
from ``tests/dds_reader`` with cargo; the test skips, saying so, where cargo is missing.
"""

from __future__ import annotations

import json
import subprocess

import numpy as np
import pytest

import _tools
from cli_helpers import run
from stabnoise.io.export import export_table
from stabnoise.io.tables import save_table
from stabnoise.io.textures import DDS_HEADER_BYTES, texture_layout

SHAPES = [(16,), (8, 6), (6, 4, 8)]
READER = _tools.DDS_READER


@pytest.mark.parametrize("shape", SHAPES)
def test_raw_sidecar_states_where_each_texel_is(tmp_path, rng, shape):
    table = rng.uniform(-1, 1, shape)
    export_table(table, tmp_path / "t.raw")
    texture = json.loads((tmp_path / "t.raw.json").read_text())["texture"]
    assert texture == json.loads(json.dumps(texture_layout(shape) | {"import_settings": texture["import_settings"]}))
    width, height, depth = texture["width"], texture["height"], texture["depth"]
    assert width * height * depth == table.size and texture["dimension"] == f"{len(shape)}D"
    data = (tmp_path / "t.raw").read_bytes()
    for z, y, x in [(0, 0, 0), (depth - 1, height - 1, width - 1), (depth // 2, height - 1, 1)]:
        offset = 4 * (x + width * (y + height * z))  # the sidecar's byte_offset, evaluated
        value = np.frombuffer(data, "<f4", count=1, offset=offset)[0]
        index = (z, y, x)[3 - len(shape) :]
        assert value == np.float32(table[index])
    settings = texture["import_settings"]
    assert settings["mipmaps"].startswith("none") and settings["filter"].startswith("point")
    assert "R32F" in settings["format"] and "linear" in settings["colour_space"]


def test_dds_export_is_the_raw_texels_behind_a_dx10_header(tmp_path, rng, capsys):
    table_file = save_table(tmp_path / "t.npy", rng.uniform(-1, 1, (6, 4, 8)))
    code, out, _ = run(["export", str(table_file), "-o", str(tmp_path / "t.dds")], capsys)
    assert code == 0 and out.split() == [str(tmp_path / "t.dds"), str(tmp_path / "t.dds.json")]
    export_table(np.load(table_file), tmp_path / "t.raw")
    data = (tmp_path / "t.dds").read_bytes()
    assert data[:4] == b"DDS " and data[84:88] == b"DX10"
    assert data[DDS_HEADER_BYTES:] == (tmp_path / "t.raw").read_bytes()
    sidecar = json.loads((tmp_path / "t.dds.json").read_text())
    assert sidecar["format"] == "dds" and sidecar["texture"]["depth"] == 6


@pytest.fixture(scope="module")
def dds_reader():
    """The reader, built by cargo in its own target/ (about 20 s the first time, then up to date at once)."""
    cargo = _tools.require("cargo")
    subprocess.run([cargo, "build", "--quiet", "--manifest-path", str(READER / "Cargo.toml")], check=True, timeout=900)
    return READER / "target" / "debug" / "dds_reader"


@pytest.mark.parametrize("shape", SHAPES)
def test_dds_reads_back_in_a_dds_reader_as_an_r32_float_texture(tmp_path, rng, dds_reader, shape):
    table = rng.uniform(-1, 1, shape)
    export_table(table, tmp_path / "t.dds")
    found = json.loads(
        subprocess.run([dds_reader, tmp_path / "t.dds"], capture_output=True, text=True, check=True).stdout
    )
    layout = texture_layout(shape)
    assert found["format"] == "R32_Float" and found["dimension"] == f"Texture{len(shape)}D"
    assert (found["width"], found["height"], found["depth"]) == (layout["width"], layout["height"], layout["depth"])
    assert found["mip_levels"] == 1 and found["array_layers"] == 1 and found["pitch"] == 4 * layout["width"]
    assert found["volume"] == (len(shape) == 3)
    bits = np.array(found["bits"], dtype=np.uint32)
    np.testing.assert_array_equal(bits.view(np.float32), table.astype(np.float32).ravel())


def test_dds_refuses_a_table_beyond_the_direct3d_limit_and_writes_nothing(tmp_path, rng, capsys):
    table_file = save_table(tmp_path / "t.npy", rng.uniform(-1, 1, (2050, 2, 2)))
    code, out, err = run(["export", str(table_file), "-o", str(tmp_path / "t.dds")], capsys)
    assert code == 2 and out == "" and err.count("\n") == 1 and "at most 2048 texels" in err
    assert not list(tmp_path.glob("t.dds*"))
