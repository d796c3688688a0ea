"""The command line: output formats, and one-line errors with exit status 2."""

import json

import numpy as np
import pytest

import stabnoise
from stabnoise.cli.main import main
from stabnoise.defaults import open_table as load_table
from stabnoise.io.tables import save_table

from cli_helpers import run


def run_ok(argv, capsys):
    main(argv)
    return capsys.readouterr().out


@pytest.fixture
def table_file(tmp_path, rng):
    path = tmp_path / "table.npy"
    np.save(path, rng.uniform(-1, 1, (32, 32)))
    return path


def test_version(capsys):
    assert stabnoise.__version__ in run_ok(["--version"], capsys)


def test_measure_json_matches_api(table_file, capsys):
    out = run_ok(["measure", str(table_file), "--json", "--periodic"], capsys)
    data = json.loads(out)
    assert set(data) == {"cs", "ac", "ac_kind", "bl", "band_limit", "d2", "p_value"}
    expected = stabnoise.measure(np.load(table_file), periodic=True)
    assert data == pytest.approx(expected.as_dict())


def test_measure_text(table_file, capsys):
    out = run_ok(["measure", str(table_file), "--bounds", "-2,2"], capsys)
    assert "bounds [-2, 2]" in out and "aperiodic AC" in out
    for label in ("CS", "AC", "BL", "D²", "p"):
        assert any(line.startswith(label) for line in out.splitlines())


def test_measure_reads_declared_bounds_from_npz(tmp_path, rng, capsys):
    path = tmp_path / "table.npz"
    save_table(path, rng.uniform(0, 1, 64), {"bounds": [0, 1], "seed": 3})
    assert load_table(path).metadata["seed"] == 3
    assert "bounds [0, 1]" in run_ok(["measure", str(path)], capsys)


@pytest.mark.parametrize(
    "argv_tail, message",
    [
        (["--bounds", "1,0"], "lo < hi"),
        (["--bounds", "x"], "LO,HI"),
        (["--bounds", "0,0.5"], "outside bounds"),
    ],
)
def test_measure_bad_options(table_file, argv_tail, message, capsys):
    code, out, err = run(["measure", str(table_file), *argv_tail], capsys)
    assert code == 2 and message in err and len(err.strip().splitlines()) == 1


def test_measure_bad_files(tmp_path, capsys):
    missing = tmp_path / "missing.npy"
    garbage = tmp_path / "garbage.npy"
    garbage.write_text("not a table")
    odd = tmp_path / "odd.npy"
    np.save(odd, np.zeros(5))
    text = tmp_path / "table.txt"
    text.write_text("1 2")
    for path, message in [(missing, "does not exist"), (garbage, "not a readable"), (odd, "even"), (text, ".npy or .npz")]:
        code, _, err = run(["measure", str(path)], capsys)
        assert code == 2 and message in err and len(err.strip().splitlines()) == 1


def test_save_table_is_atomic_and_refuses_overwrite(tmp_path, rng):
    path = tmp_path / "t.npy"
    save_table(path, rng.uniform(-1, 1, 8))
    with pytest.raises(stabnoise.InputError, match="exists"):
        save_table(path, np.zeros(8))
    save_table(path, np.zeros(8), overwrite=True)
    assert not np.any(np.load(path)) and sorted(p.name for p in tmp_path.iterdir()) == ["t.npy"]
