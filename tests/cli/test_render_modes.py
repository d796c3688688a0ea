"""``stabnoise render --mode ridged|billow|hybrid|pingpong|warp``: the library's noise, its options and errors."""

import json

import numpy as np
import pytest
from PIL import Image

import stabnoise
from cli_helpers import run
from stabnoise.cli.main import main


@pytest.mark.parametrize(
    ("argv", "mode", "options"),
    [
        (["--mode", "ridged"], "ridged", {}),
        (
            ["--mode", "ridged", "--signal-offset", "0.8", "--ridge-gain", "1.5", "--octaves", "4"],
            "ridged",
            {"signal_offset": 0.8, "ridge_gain": 1.5, "octaves": 4},
        ),
        (["--mode", "billow", "--gain", "0.6"], "billow", {"gain": 0.6}),
        (
            ["--mode", "hybrid", "--signal-offset", "0.5", "--lacunarity", "3"],
            "hybrid",
            {"signal_offset": 0.5, "lacunarity": 3},
        ),
        (["--mode", "pingpong", "--pingpong-strength", "1.5"], "pingpong", {"strength": 1.5}),
        (["--mode", "warp", "--warp-amplitude", "4", "--octaves", "3"], "warp", {"amplitude": 4.0, "octaves": 3}),
        (["--mode", "WARP"], "warp", {}),
    ],
)
def test_render_modes_equal_the_library(argv, mode, options, tmp_path):
    out = tmp_path / "x.npy"
    main(["render", "default-2d", "--size", "24x20", "--spacing", "0.7", "--offset", "3,-2", *argv, "-o", str(out)])
    source = stabnoise.TableNoise(stabnoise.default_table(2).values)
    expected = stabnoise.fractal_noise(mode, source, **options).grid((24, 20), spacing=0.7, offset=(3, -2))
    np.testing.assert_array_equal(np.load(out), expected)


def test_png_states_the_mode_its_settings_and_range(tmp_path):
    out = tmp_path / "r.png"
    main(["render", "--kind", "value", "--size", "16x16", "--mode", "ridged", "--ridge-gain", "1.5", "-o", str(out)])
    with Image.open(out) as image:
        text = dict(image.text)
    assert text["stabnoise:mode"] == "ridged, 6 octaves, lacunarity 2.0, gain 0.5, signal offset 1, ridge gain 1.5"
    noise = stabnoise.MultifractalNoise(stabnoise.builtin_noise("value", dim=2, rng=0), mode="ridged", ridge_gain=1.5)
    assert json.loads(text["stabnoise:range"]) == pytest.approx(list(noise.range))


@pytest.mark.parametrize("suffix", [".npy", ".png"])
@pytest.mark.parametrize("mode", ["ridged", "billow", "pingpong", "warp"])
def test_a_looping_combinator_renders_and_states_its_settings(mode, suffix, tmp_path):
    """A 3D table with two sizes loops through its last axes; the combinator's settings are those of the loop's."""
    out = tmp_path / f"loop{suffix}"
    main(["render", "default-3d", "--size", "12x10", "--mode", mode, "--octaves", "2", "-o", str(out)])
    source = stabnoise.TableNoise(stabnoise.default_table(3).values)
    looped = stabnoise.fractal_noise(mode, source, octaves=2)
    expected = stabnoise.LoopNoise(looped).grid((12, 10))
    if suffix == ".npy":
        np.testing.assert_array_equal(np.load(out), expected)
        return
    with Image.open(out) as image:
        text = dict(image.text)
    setting = {"ridged": "signal offset 1", "billow": "", "pingpong": "pingpong strength", "warp": "warp amplitude"}
    assert text["stabnoise:mode"].startswith(f"{mode}, 2 octaves") and setting[mode] in text["stabnoise:mode"]


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (
            ["--mode", "warp", "--warp-amplitude", "nan"],
            "--warp-amplitude must be a finite number (lattice units); got nan",
        ),
        (
            ["--mode", "warp", "--warp-amplitude", "inf"],
            "--warp-amplitude must be a finite number (lattice units); got inf",
        ),
        (["--mode", "warp", "--warp-amplitude", "-inf"], "--warp-amplitude must be a finite number"),
        (["--mode", "warp", "--warp-amplitude", "1e300"], "amplitude must be at most 2.23393e+12"),
        (["--mode", "billow", "--warp-amplitude", "2"], "--warp-amplitude 2.0 does not apply to --mode billow"),
        (["--mode", "billow", "--signal-offset", "2"], "--signal-offset 2.0 does not apply to --mode billow"),
        (["--mode", "hybrid", "--ridge-gain", "2"], "--ridge-gain 2.0 does not apply to --mode hybrid"),
        (["--mode", "ridged", "--pingpong-strength", "2"], "--pingpong-strength 2.0 does not apply to --mode ridged"),
        (["--mode", "fbm", "--warp-amplitude", "1"], "does not apply to --mode fbm"),
        (["--warp-amplitude", "1"], "does not apply to --mode noise"),
        (["--mode", "ridged", "--ridge-gain", "-1"], "--ridge-gain"),
        (["--mode", "pingpong", "--pingpong-strength", "0"], "--pingpong-strength"),
        (["--mode", "ridged", "--signal-offset", "nan"], "offset must be a finite number"),
        (["--mode", "cellular-ish"], "Invalid value for '--mode'"),
        (["--mode", "billow", "--gain", "1e100"], "range of the noise"),
        (["--mode", "warp", "--octaves", "32", "--lacunarity", "4"], "beyond coordinate"),
    ],
)
def test_errors_are_one_line_with_status_2(argv, message, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, _, err = run(["render", "--kind", "value", *argv, "--size", "8x8", "-o", "x.png"], capsys)
    assert code == 2 and message in err and err.count("\n") == 1, err
    assert not list(tmp_path.iterdir())
