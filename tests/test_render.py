"""``stabnoise render``: PNG and .npy output, tiling, metadata, determinism and one-line errors."""

import json

import numpy as np
import pytest
from PIL import Image

import stabnoise
from stabnoise.cli.main import main
from stabnoise.io.images import to_uint16

from cli_helpers import run


def read_png(path):
    with Image.open(path) as image:
        return np.array(image), dict(image.text)


def test_png_is_16_bit_mapped_from_the_range_with_metadata(tmp_path, rng):
    table = rng.uniform(-1, 1, (32, 32))
    np.save(tmp_path / "t.npy", table)
    out = tmp_path / "n.png"
    main(["render", str(tmp_path / "t.npy"), "--size", "64x48", "--output", str(out)])
    pixels, text = read_png(out)
    assert pixels.dtype == np.uint16 and pixels.shape == (64, 48)  # rows = axis 0
    noise = stabnoise.TableNoise(table)
    lo, hi = json.loads(text["stabnoise:range"])
    assert (lo, hi) == noise.range
    assert json.loads(text["stabnoise:scale"]) == [0.5, 32 / 48]
    assert json.loads(text["stabnoise:offset"]) == [0.0, 0.0]
    assert text["stabnoise:mode"] == "noise" and "table t.npy" in text["stabnoise:kind"]
    expected = noise.grid((64, 48))
    np.testing.assert_allclose(lo + (hi - lo) * pixels / 65535.0, expected, atol=(hi - lo) / 65535)


def test_to_uint16_maps_ends():
    np.testing.assert_array_equal(to_uint16(np.array([-2.0, 0.0, 2.0]), (-2.0, 2.0)), [0, 32768, 65535])


@pytest.mark.parametrize("kind", ["value", "wavelet", "perlin", "perlin-classic"])
def test_whole_periods_tile_seamlessly(kind, tmp_path):
    """Opposite edges continue each other: the column after the last equals the first one."""
    out = tmp_path / "n.npy"
    main(["render", "--kind", kind, "--seed", "3", "--period", "16", "--size", "64x64", "--output", str(out)])
    image = np.load(out)
    period = 16 if kind in ("value", "wavelet") else 256
    step = period / 64
    # Continuing one sample past the right edge (and the bottom edge) wraps to the first column (row).
    source = {
        "value": lambda: stabnoise.ValueNoise((16, 16), rng=3),
        "wavelet": lambda: stabnoise.WaveletNoise((16, 16), rng=3),
        "perlin": lambda: stabnoise.PerlinNoise(rng=3, dim=2),
        "perlin-classic": lambda: stabnoise.PerlinNoise(rng=3, kind="classic", dim=2),
    }[kind]()
    wider = source.grid((65, 65), spacing=step)
    np.testing.assert_allclose(wider[:64, :64], image, atol=1e-12)
    np.testing.assert_allclose(wider[:64, 64], image[:, 0], atol=1e-12)
    np.testing.assert_allclose(wider[64, :64], image[0, :], atol=1e-12)


def test_same_seed_same_bytes(tmp_path):
    a, b = tmp_path / "a.png", tmp_path / "b.png"
    for path in (a, b):
        main(["render", "--kind", "wavelet", "--seed", "5", "--period", "16", "--size", "32x32", "--mode", "fbm", "--octaves", "3", "-o", str(path)])
    assert a.read_bytes() == b.read_bytes()


def test_3d_volume_npy_and_png_stack(tmp_path):
    main(["render", "--kind", "value", "--seed", "1", "--period", "8", "--size", "16x8x3", "-o", str(tmp_path / "v.npy")])
    volume = np.load(tmp_path / "v.npy")
    assert volume.shape == (16, 8, 3)
    main(["render", "--kind", "value", "--seed", "1", "--period", "8", "--size", "16x8x3", "-o", str(tmp_path / "v.png")])
    for k in range(3):
        pixels, text = read_png(tmp_path / f"v_{k:04d}.png")
        assert pixels.shape == (16, 8) and text["stabnoise:slice"].startswith(f"axis 2 index {k}")
        lo, hi = json.loads(text["stabnoise:range"])
        np.testing.assert_allclose(lo + (hi - lo) * pixels / 65535.0, volume[:, :, k], atol=(hi - lo) / 65535)


def test_turbulence_mode_and_scale(tmp_path):
    out = tmp_path / "t.npy"
    main(["render", "--kind", "perlin", "--size", "8x8", "--scale", "0.3", "--offset", "2", "--mode", "turbulence", "--octaves", "2", "-o", str(out)])
    expected = stabnoise.FractalNoise(stabnoise.PerlinNoise(dim=2), mode="turbulence", octaves=2).grid((8, 8), spacing=0.3, offset=2.0)
    np.testing.assert_allclose(np.load(out), expected)


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--size", "8x8", "-o", "x.png"], "give a TABLE"),
        (["--kind", "perlin", "--size", "8x8", "-o", "x.jpg"], "must end in .png or .npy"),
        (["--kind", "perlin", "--size", "8", "-o", "x.png"], "1D"),
        (["--kind", "perlin", "--size", "8xA", "-o", "x.png"], "expected sizes"),
        (["--kind", "perlin", "--size", "8x8", "--octaves", "3", "-o", "x.png"], "--octaves needs"),
        (["--kind", "perlin", "--size", "8x8", "--scale", "-1", "-o", "x.png"], "spacing must be > 0"),
        (["--kind", "wavelet", "--period", "9", "--size", "8x8", "-o", "x.png"], "even"),
        (["--kind", "perlin", "--size", "8x8", "--mode", "fbm", "--lacunarity", "0", "-o", "x.png"], "lacunarity"),
        (["missing.npy", "--size", "8x8", "-o", "x.png"], "does not exist"),
    ],
)
def test_errors_are_one_line_with_status_2(argv, message, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, _, err = run(["render", *argv], capsys)
    assert code == 2 and message in err and err.count("\n") == 1
    assert not list(tmp_path.glob("x.*"))


def test_existing_output_needs_overwrite(tmp_path, capsys):
    out = tmp_path / "x.png"
    argv = ["render", "--kind", "perlin", "--size", "8x8", "-o", str(out)]
    main(argv)
    code, _, err = run(argv, capsys)
    assert code == 2 and "--overwrite" in err
    main([*argv, "--overwrite"])


def test_table_dimension_must_match_size(tmp_path, capsys, rng):
    np.save(tmp_path / "t.npy", rng.uniform(-1, 1, (8, 8)))
    code, _, err = run(["render", str(tmp_path / "t.npy"), "--size", "8x8x8", "-o", str(tmp_path / "x.npy")], capsys)
    assert code == 2 and "3 axes" in err
