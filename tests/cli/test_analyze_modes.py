"""``KIND+MODE`` kinds in ``stabnoise analyze --compare`` and :func:`stabnoise.compare`: combinators over any kind."""

import json

import numpy as np
import pytest

import stabnoise
from cli_helpers import run
from stabnoise.cli.main import main
from stabnoise.report import noise_factory, split_kind

FAST = ["--seeds", "2", "--tiles", "4", "--size", "32"]


def test_split_kind():
    assert split_kind("value") == ("value", None)
    assert split_kind("stabilized+warp") == ("stabilized", "warp")
    assert split_kind("table-gradient+ridged") == ("table-gradient", "ridged")


@pytest.mark.parametrize("mode", stabnoise.noise.FRACTAL_MODES)
def test_factory_wraps_the_kind_in_the_combinator(mode, rng):
    make, seeded = noise_factory(f"value+{mode}")
    assert seeded
    noise = make(5)
    expected = stabnoise.fractal_noise(mode, stabnoise.builtin_noise("value", dim=2, rng=5))
    points = rng.uniform(-9, 9, (50, 2))
    np.testing.assert_array_equal(noise(points), expected(points))
    table = rng.uniform(-1, 1, (16, 16))
    make, seeded = noise_factory(f"table+{mode}", table=table)
    assert not seeded and make(0) is make(1)
    np.testing.assert_array_equal(make(0)(points), stabnoise.fractal_noise(mode, stabnoise.TableNoise(table))(points))


def test_report_rows_for_combinators_stay_within_their_ranges(tmp_path, rng, capsys):
    pytest.importorskip("matplotlib")
    table = rng.uniform(-1, 1, (32, 32))
    np.save(tmp_path / "t.npy", table)
    out_dir = tmp_path / "report"
    kinds = "table+ridged,stabilized+ridged,table+pingpong,stabilized+warp,table+hybrid"  # one period of 32² each
    main(
        [
            "analyze",
            str(tmp_path / "t.npy"),
            "--stabilized",
            str(tmp_path / "t.npy"),
            "--compare",
            kinds,
            "--no-figures",
            "-o",
            str(out_dir),
            "--seeds",
            "1",
            "--tiles",
            "2",
            "--size",
            "32",
        ]
    )
    report = json.loads((out_dir / "report.json").read_text())
    for kind in kinds.split(","):
        bounded = report["noises"][kind]["properties"]["bounded"]
        assert bounded["mean"] == 0.0, (kind, bounded)  # no sample outside the documented range
    assert "| table+ridged |" in (out_dir / "report.md").read_text()
    # before and after stabilization, for a combinator too
    assert any(line.startswith("Noise (ridged) band-limited: stabilized ") for line in report["findings"])


@pytest.mark.parametrize(
    ("kinds", "message"),
    [
        ("value+wibble", "unknown mode in 'value+wibble'"),
        ("simplex+ridged", "unknown noise kind(s) 'simplex+ridged'"),
    ],
)
def test_bad_kinds_exit_2(kinds, message, tmp_path, capsys):
    code, _, err = run(["analyze", "--compare", kinds, "--no-figures", "-o", str(tmp_path / "r"), *FAST], capsys)
    assert code == 2 and message in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "r").exists()


def test_compare_refuses_an_unknown_mode():
    with pytest.raises(stabnoise.InputError, match="unknown mode 'wibble' in noise kind 'value\\+wibble'"):
        stabnoise.compare(["value+wibble"], seeds=1, tiles=1, size=16)
