"""``stabnoise analyze``: the report folder, and one-line errors with exit status 2."""

import json
import sys

import numpy as np
import pytest

import stabnoise
from cli_helpers import run
from stabnoise.cli.main import main

pytest.importorskip("matplotlib")
needs_noise = pytest.mark.skipif(not hasattr(stabnoise, "TableNoise"), reason="needs the noise classes")

FAST = ["--seeds", "2", "--tiles", "4", "--size", "32"]


@pytest.fixture
def tables(tmp_path, rng):
    before = rng.uniform(-1, 1, (32, 32))
    np.save(tmp_path / "before.npy", before)
    after = np.sort(before.ravel())[np.argsort(np.argsort(rng.random(before.size)))].reshape(before.shape)
    np.save(tmp_path / "after.npy", after)
    return tmp_path / "before.npy", tmp_path / "after.npy"


@pytest.mark.slow  # the whole default report of a table (about 20 s); test_same_seed_same_report runs one
@needs_noise
def test_table_report(tmp_path, tables, capsys):
    before, after = tables
    out_dir = tmp_path / "report"
    main(["analyze", str(before), "--stabilized", str(after), "--compare", "value", "-o", str(out_dir), *FAST])
    out = capsys.readouterr().out
    assert "Table AC:" in out and "wrote" in out
    names = {"report.json", "report.md", "spectra.npz", "figure4.png", "samples.png", "spectra.png",
             "radial.png", "histograms.png"}
    assert names <= {p.name for p in out_dir.iterdir()}
    report = json.loads((out_dir / "report.json").read_text())
    # a 2D table also feeds gradient noise, before and after stabilization
    assert list(report["noises"]) == ["table", "stabilized", "table-gradient", "stabilized-gradient", "table-cellular",
                                      "stabilized-cellular", "value"]
    assert any(line.startswith("Gradient noise band-limited") for line in report["findings"])
    assert report["table"]["before"]["measures"]["ac"] == pytest.approx(stabnoise.ac(np.load(before), periodic=True))
    markdown = (out_dir / "report.md").read_text()
    for row in ("| table |", "| stabilized |", "| value |", "![Fig. 4"):
        assert row in markdown
    with np.load(out_dir / "spectra.npz") as spectra:
        assert spectra["value"].shape == (512, 512)  # value noise's whole period: 128 cells at 4 samples per cell
    value = report["noises"]["value"]
    assert len(value["seeds"]) == report["settings"]["seeds"] == 2 and value["sampling"] == "period"
    isotropy = value["properties"]["isotropic"]
    assert len(isotropy["values"]) == 2 and isotropy["mean"] == pytest.approx(np.mean(isotropy["values"]))
    assert isotropy["std"] == pytest.approx(np.std(isotropy["values"], ddof=1))
    assert " ± " in markdown and "one whole period (512² samples, no window)" in markdown
    code, _, err = run(["analyze", str(before), "--stabilized", str(after), "-o", str(out_dir), *FAST], capsys)
    assert code == 2 and "--overwrite" in err and len(err.strip().splitlines()) == 1
    main(["analyze", str(before), "--stabilized", str(after), "-o", str(out_dir), "--overwrite", *FAST])


@needs_noise
def test_same_seed_same_report(tmp_path, tables, capsys):
    # report.json holds no wall time: two runs give the same bytes (the timing goes to the console)
    before, after = tables
    for name in ("a", "b"):
        main(["analyze", str(before), "--stabilized", str(after), "-o", str(tmp_path / name), "--no-figures", *FAST])
    first, second = ((tmp_path / n / "report.json").read_bytes() for n in ("a", "b"))
    assert first == second
    assert "seconds" not in json.loads(first)["noises"]["table"]["first_seed"]["setup"]
    assert "analysed 6 noise kinds over 2 seeds in " in capsys.readouterr().err


def test_1d_table_report_without_noise(tmp_path, rng, capsys):
    path = tmp_path / "t.npy"
    np.save(path, rng.uniform(-1, 1, 64))
    np.save(tmp_path / "s.npy", np.linspace(-0.99, 0.99, 64))
    main(["analyze", str(path), "--stabilized", str(tmp_path / "s.npy"), "-o", str(tmp_path / "r")])
    report = json.loads((tmp_path / "r" / "report.json").read_text())
    assert report["noises"] == {} and report["table"]["after"]["shape"] == [64]
    assert (tmp_path / "r" / "figure4.png").stat().st_size > 1000


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--compare", "simplex"], "unknown noise kind"),
        (["--compare", ","], "none given"),
        (["--tiles", "0"], "tiles"),
        (["--size", "4"], "size"),
        (["--seeds", "0"], "--seeds"),
        (["--seeds", "x"], "--seeds"),
    ],
)
def test_bad_options_exit_2(tmp_path, capsys, argv, message):
    code, _, err = run(["analyze", "-o", str(tmp_path / "r"), *argv], capsys)
    assert code == 2 and message in err and len(err.strip().splitlines()) == 1


def test_missing_fastnoiselite_is_refused_before_writing(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "pyfastnoiselite", None)  # import pyfastnoiselite now raises ImportError
    code, _, err = run(["analyze", "--compare", "value,opensimplex2", "-o", str(tmp_path / "r"), *FAST], capsys)
    assert code == 2 and err.count("\n") == 1 and 'pip install "stabnoise[peers]"' in err, err
    assert not (tmp_path / "r").exists()


def test_bad_tables_and_folders_exit_2(tmp_path, rng, capsys):
    odd = tmp_path / "odd.npy"
    np.save(odd, rng.uniform(-1, 1, (7, 8)))
    code, _, err = run(["analyze", str(odd), "-o", str(tmp_path / "r")], capsys)
    assert code == 2 and "even" in err
    blocker = tmp_path / "file"
    blocker.write_text("x")
    good = tmp_path / "good.npy"
    np.save(good, rng.uniform(-1, 1, 16))
    code, _, err = run(["analyze", str(good), "--stabilized", str(good), "-o", str(blocker / "r")], capsys)
    assert code == 2 and "cannot be created" in err and len(err.strip().splitlines()) == 1


@pytest.mark.parametrize(
    "argv",
    [
        ["--size", "100000"],  # one tile of 1e10 samples
        ["--tiles", "100000000"],  # refused at once, not after spawning 1e8 seeds
        ["--tiles", "4096", "--size", "256"],
    ],
)
def test_sampling_beyond_available_memory_is_refused_before_any_work(argv, tmp_path, capsys, monkeypatch):
    from stabnoise.cli import options

    monkeypatch.setattr(options, "available_memory", lambda: 2**30)  # a machine with 1 GiB free
    code, _, err = run(["analyze", "--compare", "value", "-o", str(tmp_path / "r"), *argv], capsys)
    assert code == 2 and "GiB of memory; this machine has 1 GiB available" in err and err.count("\n") == 1, err
    assert not (tmp_path / "r").exists()


def test_figures_without_matplotlib_fail_before_writing(tmp_path, rng, capsys, monkeypatch):
    path = tmp_path / "t.npy"
    np.save(path, rng.uniform(-1, 1, 64))
    monkeypatch.setitem(sys.modules, "matplotlib", None)  # import matplotlib now raises ImportError
    code, _, err = run(["analyze", str(path), "--stabilized", str(path), "-o", str(tmp_path / "r")], capsys)
    assert code == 2 and err.count("\n") == 1
    assert 'pip install "stabnoise[plot]"' in err and "--no-figures" in err
    assert not (tmp_path / "r").exists()
    # the numbers alone need no matplotlib
    main(["analyze", str(path), "--stabilized", str(path), "-o", str(tmp_path / "r"), "--no-figures"])
    assert {p.name for p in (tmp_path / "r").iterdir()} >= {"report.json", "report.md"}
