"""``stabnoise stabilize``: outputs with metadata, reproducible bytes, Ctrl-C, one-line errors."""

import numpy as np
import pytest

from stabnoise.cli import options
from stabnoise.cli.main import main
from stabnoise.defaults import open_table as load_table

from cli_helpers import run


def test_npz_carries_table_and_metadata(tmp_path, capsys):
    output = tmp_path / "t.npz"
    main(["stabilize", "--shape", "16,16", "--seed", "4", "--output", str(output)])
    out = capsys.readouterr().out
    assert "before" in out and "after/before" in out and f"saved {output}" in out
    loaded = load_table(output)
    meta = loaded.metadata
    assert loaded.table.shape == (16, 16) and loaded.bounds == (-1.0, 1.0)
    assert meta["shape"] == [16, 16] and meta["seed"] == 4 and meta["method"] == "spectral"
    assert meta["weights"] == [1.0, 1.0, 4.0] and meta["periodic"] is True
    assert set(meta["before"]) == set(meta["after"]) == {"cs", "ac", "bl", "d2", "p_value"}
    assert meta["after"]["ac"] < meta["before"]["ac"] and meta["stabnoise_version"]


def test_same_seed_same_bytes(tmp_path, capsys):
    paths = [tmp_path / "a.npz", tmp_path / "b.npz"]
    for path in paths:
        main(["stabilize", "--dim", "1", "--size", "64", "--preset", "paper", "-q", "-o", str(path)])
    assert paths[0].read_bytes() == paths[1].read_bytes()


def test_options_reach_the_optimizer(tmp_path, capsys):
    output = tmp_path / "t.npy"
    main([
        "stabilize", "--shape", "32", "--weights", "1,2,3", "--bounds", "0,1", "--autocorrelation", "aperiodic",
        "--method", "paper", "--max-iter", "3", "-q", "-o", str(output),
    ])
    table = np.load(output)
    assert table.shape == (32,) and 0 <= table.min() and table.max() <= 1


def test_initial_table(tmp_path, capsys):
    initial = tmp_path / "initial.npy"
    np.save(initial, np.random.default_rng(1).uniform(-1, 1, (8, 8)))
    output = tmp_path / "out.npz"
    main(["stabilize", "--initial", str(initial), "--max-iter", "4", "-q", "-o", str(output)])
    assert load_table(output).metadata["initial"] == str(initial)


def test_ctrl_c_saves_the_best_table(tmp_path, capsys, monkeypatch):
    calls = []

    def interrupting(self, iterate):
        calls.append(iterate)
        if len(calls) == 5:
            raise KeyboardInterrupt
        return False

    monkeypatch.setattr(options.ProgressBar, "__call__", interrupting)
    output = tmp_path / "t.npz"
    main(["stabilize", "--shape", "32,32", "-o", str(output)])
    err = capsys.readouterr().err
    assert "Interrupted: saved the best table so far" in err
    meta = load_table(output).metadata
    assert meta["success"] is False and meta["interrupted"] is True and "interrupted" in meta["message"]
    assert meta["objective_after"] == pytest.approx(min(it.objective for it in calls))


def test_existing_output_needs_overwrite(tmp_path, capsys):
    output = tmp_path / "t.npy"
    np.save(output, np.zeros(4))
    code, _, err = run(["stabilize", "--shape", "16", "-o", str(output)], capsys)
    assert code == 2 and "exists" in err and len(err.strip().splitlines()) == 1
    main(["stabilize", "--shape", "16", "-q", "--overwrite", "-o", str(output)])
    assert np.load(output).shape == (16,)


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--shape", "15"], "even"),
        (["--shape", "2,2"], "at least 4"),
        (["--shape", "4,4,4,4"], "1, 2 or 3"),
        (["--shape", "a,b"], "numbers"),
        (["--dim", "2"], "go together"),
        (["--shape", "16", "--weights", "1,-1,1"], "negative"),
        (["--shape", "16", "--weights", "0,0,0"], "all be zero"),
        (["--shape", "16", "--weights", "1,1"], "3 comma-separated"),
        (["--shape", "16", "--bounds", "1,0"], "lo < hi"),
        (["--shape", "16", "--method", "newton"], "newton"),
        ([], "exactly one of"),
    ],
)
def test_bad_options(tmp_path, argv, message, capsys):
    code, _, err = run(["stabilize", *argv, "-o", str(tmp_path / "t.npy")], capsys)
    assert code == 2 and message in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "t.npy").exists()


def test_bad_outputs(tmp_path, capsys):
    for output, message in [(tmp_path / "missing" / "t.npy", "does not exist"), (tmp_path / "t.txt", ".npy or .npz")]:
        code, _, err = run(["stabilize", "--shape", "16", "-o", str(output)], capsys)
        assert code == 2 and message in err and len(err.strip().splitlines()) == 1
    initial = tmp_path / "nan.npy"
    np.save(initial, np.array([0.1, np.nan, 0.2, 0.3]))
    code, _, err = run(["stabilize", "--initial", str(initial), "-o", str(tmp_path / "o.npy")], capsys)
    assert code == 2 and "NaN" in err
