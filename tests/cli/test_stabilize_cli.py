"""``stabnoise stabilize``: outputs with metadata, reproducible bytes, Ctrl-C, one-line errors."""

import importlib
import json
import os
import signal
import subprocess
import sys
import time
import types
import zipfile

import numpy as np
import pytest

import stabnoise
from cli_helpers import run
from stabnoise.cli import options
from stabnoise.cli import stabilize as stabilize_command
from stabnoise.cli.main import main
from stabnoise.defaults import open_table as load_table
from stabnoise.io.tables import save_table
from stabnoise.measures import Measures


def test_npz_carries_table_and_metadata(tmp_path, capsys):
    output = tmp_path / "t.npz"
    main(["stabilize", "--shape", "16,16", "--seed", "4", "--output", str(output)])
    out = capsys.readouterr().out
    assert "before" in out and "after/before" in out and f"saved {output}" in out
    loaded = load_table(output)
    meta = loaded.metadata
    assert loaded.values.shape == (16, 16) and loaded.bounds == (-1.0, 1.0)
    assert meta["shape"] == [16, 16] and meta["seed"] == 4 and meta["method"] == "spectral"
    assert meta["weights"] == [1.0, 1.0, 4.0] and meta["periodic"] is True
    assert set(meta["before"]) == set(meta["after"]) == {"cs", "ac", "ac_kind", "bl", "band_limit", "d2", "p_value"}
    assert meta["after"]["ac_kind"] == "periodic" and meta["band_limit"] == "radial"  # the default preset's
    assert meta["after"]["ac"] < meta["before"]["ac"] and meta["stabnoise_version"]


def test_same_seed_same_bytes(tmp_path, capsys):
    paths = [tmp_path / "a.npz", tmp_path / "b.npz"]
    for path in paths:
        main(["stabilize", "--dim", "1", "--size", "64", "--preset", "paper", "-q", "-o", str(path)])
    assert paths[0].read_bytes() == paths[1].read_bytes()


def test_options_reach_the_optimizer(tmp_path, capsys):
    output = tmp_path / "t.npy"
    main(
        [
            "stabilize",
            "--shape",
            "32",
            "--weights",
            "1,2,3",
            "--bounds",
            "0,1",
            "--autocorrelation",
            "aperiodic",
            "--method",
            "paper",
            "--max-iter",
            "3",
            "-q",
            "-o",
            str(output),
        ]
    )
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
    code, _, err = run(["stabilize", "--shape", "32,32", "-o", str(output)], capsys)
    assert code == 130 and "Interrupted: saved the best table so far" in err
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
        (["--shape", "4,4,4,4,4"], "1 to 4 sizes"),
        (["--shape", "a,b"], "numbers"),
        (["--dim", "2"], "go together"),
        (["--shape", "16", "--weights", "1,-1,1"], "negative"),
        (["--shape", "16", "--weights", "0,0,0"], "all be zero"),
        (["--shape", "16", "--weights", "1,1"], "3 comma-separated"),
        (["--shape", "16", "--bounds", "1,0"], "lo < hi"),
        (["--shape", "16", "--method", "newton"], "newton"),
        (["--shape", "16", "--band-limit", "round"], "Invalid value for '--band-limit': 'round' is not one of"),
        (["--shape", "16", "--preset", "round"], "Invalid value for '--preset': 'round' is not one of"),
        (["--shape", "8"], "CS needs at least 2 buckets"),
        (["--shape", "4"], "CS needs at least 2 buckets"),
        (["--shape", "6"], "CS needs at least 2 buckets"),
        (["--shape", "8", "--weights", "1,0,0", "--preset", "paper", "--max-time", "1"], "CS needs at least 2 buckets"),
        (["--shape", "16", "--bounds=-1e308,1e308"], "width inf"),
        (["--shape", "16", "--bounds=1e-300,2e-300"], "width 1e-300"),
        (["--shape", "100000,100000"], "GiB to stabilize"),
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


def test_tiny_weights_finish(tmp_path, capsys):
    output = tmp_path / "t.npy"
    main(["stabilize", "--shape", "16", "--weights", "1e-320,0,0", "-q", "-o", str(output)])
    assert np.load(output).shape == (16,)


def test_float32_initial_table_on_bounds_float32_cannot_represent(tmp_path, capsys):
    initial = tmp_path / "f32.npy"
    table = np.random.default_rng(2).uniform(-0.1, 0.1, (16, 16)).astype(np.float32)
    np.save(initial, np.clip(table, np.nextafter(np.float32(-0.1), 0), np.nextafter(np.float32(0.1), 0)))
    output = tmp_path / "out.npy"
    main(["stabilize", "--initial", str(initial), "--bounds=-0.1,0.1", "-q", "-o", str(output)])
    saved = np.load(output)
    assert saved.dtype == np.float32 and -0.1 <= float(saved.min()) and float(saved.max()) <= 0.1


def test_initial_table_lends_its_declared_bounds(tmp_path, capsys):
    initial = tmp_path / "initial.npz"
    save_table(initial, np.random.default_rng(1).uniform(0, 1, (16, 16)), {"bounds": [0, 1], "periodic": False})
    output = tmp_path / "out.npz"
    main(["stabilize", "--initial", str(initial), "--max-iter", "4", "-q", "-o", str(output)])
    loaded = load_table(output)
    assert loaded.bounds == (0.0, 1.0) and loaded.periodic is False
    main(
        [
            "stabilize",
            "--initial",
            str(initial),
            "--bounds=-1,1",
            "--max-iter",
            "4",
            "-q",
            "-o",
            str(tmp_path / "b.npz"),
        ]
    )
    assert load_table(tmp_path / "b.npz").bounds == (-1.0, 1.0)  # --bounds wins


def _npz(path, members):
    with zipfile.ZipFile(path, "w") as archive:
        for name, array in members.items():
            with archive.open(f"{name}.npy", "w") as member:
                np.lib.format.write_array(member, array)
    return path


@pytest.mark.parametrize(
    "make, message",
    [
        (lambda p: np.save(open(p, "wb"), np.zeros((8, 8))), "bare .npy array, not an .npz archive"),
        (lambda p: _npz(p, {"table": np.zeros((8, 8)), "metadata": np.array("[1, 2]")}), "it must be a JSON object"),
        (lambda p: _npz(p, {"table": np.zeros((8, 8)), "metadata": np.array("{nope")}), "metadata that is not JSON"),
        (
            lambda p: _npz(p, {"table": np.zeros((8, 8)), "metadata": np.array('{"bounds": [false, true]}')}),
            "two numbers",
        ),
        (lambda p: _npz(p, {"table": np.zeros((8, 8)), "metadata": np.array('{"periodic": "no"}')}), "periodic in"),
        (lambda p: _npz(p, {"table": np.zeros((8, 8)), "metadata": np.array('{"band_limit": 3}')}), "band_limit in"),
    ],
)
def test_malformed_initial_files(tmp_path, capsys, make, message):
    initial = tmp_path / "bad.npz"
    make(initial)
    code, _, err = run(["stabilize", "--initial", str(initial), "-o", str(tmp_path / "o.npy")], capsys)
    assert code == 2 and message in err and len(err.strip().splitlines()) == 1, err


def test_existing_output_is_refused_before_the_run(tmp_path, capsys, monkeypatch):
    output = tmp_path / "t.npz"
    output.write_bytes(b"")

    def never(*args, **kwargs):
        raise AssertionError("the run started although its output exists")

    monkeypatch.setattr(stabilize_command, "stabilize", never)
    code, _, err = run(["stabilize", "--shape", "16", "-o", str(output)], capsys)
    assert code == 2 and "exists" in err


def test_results_table_has_no_ratio_to_zero():
    zero = Measures(cs=0.0, ac=1.5, bl=0.0, d2=0.0, p_value=1.0, buckets=1, bounds=(-1, 1), periodic=False)
    result = types.SimpleNamespace(before=zero, after=zero, objective_before=0.0, objective_after=0.0)
    lines = stabilize_command.results_table(result).splitlines()
    assert lines[-1].split() == ["objective", "0", "0"] and lines[2].split() == ["AC", "1.5", "1.5", "1"]


def test_signal_during_the_save_still_saves_and_exits_130(tmp_path, capsys, monkeypatch):
    """A Ctrl-C once the run is over (the save): the table is written completely, then exit 130."""
    real = stabilize_command.save_table

    def interrupted_save(*args, **kwargs):
        os.kill(os.getpid(), signal.SIGINT)
        return real(*args, **kwargs)

    monkeypatch.setattr(stabilize_command, "save_table", interrupted_save)
    output = tmp_path / "t.npz"
    code, _, err = run(["stabilize", "--shape", "16,16", "-o", str(output)], capsys)
    assert code == 130 and "Interrupted: saved" in err
    assert load_table(output).values.shape == (16, 16)
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler  # the handler is restored


@pytest.mark.parametrize("number", [signal.SIGINT, signal.SIGTERM])
def test_a_signal_mid_run_saves_the_best_table_and_exits_130(tmp_path, number):
    """A real process sent SIGINT or SIGTERM while it optimizes a 3D table (many seconds)."""
    output = tmp_path / "t.npz"
    code = "import sys; from stabnoise.cli.main import main; sys.argv[0] = 'stabnoise'; main()"
    argv = [sys.executable, "-c", code, "stabilize", "--shape", "48,48,48", "--max-time", "120", "-o", str(output)]
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}
    process = subprocess.Popen(argv, stderr=subprocess.PIPE, stdout=subprocess.PIPE, text=True, env=env)
    started = process.stderr.readline()  # printed just before the run
    assert "stabilizing a 48x48x48 table" in started, started
    time.sleep(1.0)
    process.send_signal(number)
    out, err = process.communicate(timeout=120)
    assert process.returncode == 130, (out, err)
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("Interrupted: saved the best table so far"), err
    meta = load_table(output).metadata
    assert meta["interrupted"] is True and meta["success"] is False
    assert meta["objective_after"] < meta["objective_before"]


def test_isotropic_preset_and_band_limit_reach_the_file_and_measure(tmp_path, capsys):
    """A table stabilized for the radial band limit says so, and ``measure`` measures it that way."""
    output = tmp_path / "t.npz"
    main(["stabilize", "--shape", "16,16", "--preset", "isotropic", "--max-iter", "5", "-o", str(output)])
    assert "radial band limit" in capsys.readouterr().out
    loaded = load_table(output)
    assert loaded.band_limit == "radial" and loaded.metadata["preset"] == "isotropic"
    assert loaded.metadata["after"]["band_limit"] == "radial"
    code, out, _ = run(["measure", str(output), "--json"], capsys)
    measured = json.loads(out)
    assert code == 0 and measured["band_limit"] == "radial"
    assert measured["bl"] == pytest.approx(stabnoise.bl(loaded.values, band_limit="radial"), rel=1e-12)
    code, out, _ = run(["measure", str(output), "--json", "--band-limit", "separable"], capsys)
    assert json.loads(out)["bl"] == pytest.approx(stabnoise.bl(loaded.values), rel=1e-12)
    separable = tmp_path / "s.npz"
    main(
        [
            "stabilize",
            "--initial",
            str(output),
            "--band-limit",
            "separable",
            "--max-iter",
            "2",
            "-q",
            "-o",
            str(separable),
        ]
    )
    assert load_table(separable).band_limit == "separable"  # the option beats the initial table's


def test_measure_refuses_an_unknown_band_limit(tmp_path, capsys):
    path = tmp_path / "t.npy"
    np.save(path, np.random.default_rng(0).uniform(-1, 1, (8, 8)))
    code, out, err = run(["measure", str(path), "--band-limit", "round"], capsys)
    assert code == 2 and out == "" and "'--band-limit': 'round' is not one of 'separable', 'radial'" in err
    assert len(err.strip().splitlines()) == 1


@pytest.mark.parametrize(
    "command",
    [
        ["stabilize", "--shape", "8,8", "--max-iter", "1", "-q", "-o", "t.npy"],
        ["render", "--kind", "value", "--period", "8", "--size", "8x8", "-o", "t.npy"],
    ],
)
def test_seeds_beyond_64_bits_are_refused_with_the_range(command, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, _, err = run([*command, "--seed", str(2**64)], capsys)
    assert code == 2 and err.count("\n") == 1 and "0<=x<=18446744073709551615" in err, err
    assert not list(tmp_path.iterdir())
    code, _, err = run([*command, "--seed", str(2**64 - 1)], capsys)
    assert code == 0 and (tmp_path / "t.npy").is_file(), err


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (
            ["--shape", "128,128", "--method", "paper"],
            "--shape 128,128: stabilizing a 128x128 table with method paper would take about 31 hours, beyond the 3 "
            "hours allowed without a limit; give --max-time SECONDS or --max-iter N",
        ),
        (
            ["--dim", "2", "--size", "32768"],  # as if the memory were there
            "--dim 2 --size 32768: stabilizing a 32768x32768 table with method spectral would take about 8.9 hours",
        ),
    ],
)
def test_a_run_estimated_beyond_hours_is_refused_before_it_starts(argv, message, tmp_path, capsys, monkeypatch):
    def never(*args, **kwargs):
        raise AssertionError("the run started")

    monkeypatch.setattr(stabilize_command, "stabilize", never)
    monkeypatch.setattr(importlib.import_module("stabnoise._stabilize._checks"), "available_memory", lambda: 2**50)
    code, out, err = run(["stabilize", *argv, "-o", str(tmp_path / "t.npz")], capsys)
    assert code == 2 and message in err and err.count("\n") == 1, err
    assert out == "" and not list(tmp_path.iterdir())


def test_a_run_estimated_beyond_hours_runs_with_a_limit_and_says_its_estimate(tmp_path, capsys):
    output = tmp_path / "t.npz"
    code, out, err = run(
        ["stabilize", "--shape", "128,128", "--method", "paper", "--max-time", "0.2", "-o", str(output)], capsys
    )
    assert code == 0, err
    assert err.splitlines()[0] == (
        "stabilizing a 128x128 table, estimated 31 hours, at most 0.2 s (--max-time) "
        "(Ctrl-C stops and saves the best so far)"
    )
    assert "reached max_time=0.2 s" in out and f"saved {output}" in out
    loaded = load_table(output)
    assert loaded.values.shape == (128, 128) and loaded.metadata["max_time"] == 0.2


def test_the_estimate_is_shown_for_large_tables_only():
    from stabnoise.cli.stabilize import ESTIMATE_SHOWN, duration, estimated_seconds

    assert estimated_seconds((48, 48, 48), "spectral") < ESTIMATE_SHOWN <= estimated_seconds((1024, 1024), "spectral")
    assert estimated_seconds((16, 16), "paper") > estimated_seconds((256, 256), "spectral")  # the paper's is slower
    assert estimated_seconds((64, 64), "spectral", runs=2) == 2 * estimated_seconds((64, 64), "spectral")
    assert [duration(s) for s in (4.2, 42, 420, 4200, 42000, 420000)] == [
        "4.2 s",
        "42 s",
        "7 min",
        "70 min",
        "12 hours",
        "4.9 days",
    ]
