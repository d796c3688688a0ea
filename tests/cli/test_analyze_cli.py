"""``stabnoise analyze``: the report folder, and one-line errors with exit status 2."""

import errno
import importlib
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
    names = {
        "report.json",
        "report.md",
        "spectra.npz",
        "figure4.png",
        "samples.png",
        "spectra.png",
        "radial.png",
        "histograms.png",
    }
    assert names <= {p.name for p in out_dir.iterdir()}
    report = json.loads((out_dir / "report.json").read_text())
    # the kinds named, then the table's rows: a 2D table also feeds gradient noise, before and after stabilization
    assert list(report["noises"]) == [
        "value",
        "table",
        "stabilized",
        "table-gradient",
        "stabilized-gradient",
        "table-cellular",
        "stabilized-cellular",
    ]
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


# ------------------------------------------------------------------------ which tables are compared


def _no_stabilizing(monkeypatch):
    """Make a call of the stabilizer fail the test."""

    def refuse(*args, **kwargs):
        raise AssertionError("the table was stabilized again")

    monkeypatch.setattr(importlib.import_module("stabnoise._stabilize"), "stabilize", refuse)


def test_a_shipped_table_is_compared_as_it_is_against_its_plain_before(tmp_path, capsys, monkeypatch):
    # `analyze default-2d` stabilized the stabilized table again and opened with "WORSE after stabilization"
    _no_stabilizing(monkeypatch)
    shipped = stabnoise.default_table(1)
    code, out, err = run(["analyze", "default-1d", "--no-figures", "-o", str(tmp_path / "r")], capsys)
    assert code == 0, err
    assert out.startswith(
        "Compared: default-1d, stabilized already, compared as it is against its plain before: "
        "a uniform 128 table in [-1, 1] from seed 1 (the seed its stabilization started from)."
    )
    report = json.loads((tmp_path / "r" / "report.json").read_text())
    assert report["settings"]["compared"] in out
    # the plain before is the very table the shipped one was stabilized from: the same measures as it records
    # (within 1e-9: the FFTs of another processor may differ in the last digits)
    for side in ("before", "after"):
        measures = report["table"][side]["measures"]
        for term in ("cs", "ac", "bl"):
            assert measures[term] == pytest.approx(shipped.metadata[side][term], rel=1e-9), (side, term)
    table_lines = [line for line in report["findings"] if line.startswith("Table ")]
    assert [line.split(":")[0] for line in table_lines[:3]] == ["Table CS", "Table AC", "Table BL"]
    assert all(line.endswith("better after stabilization.") for line in table_lines[:3]), table_lines


@needs_noise
def test_a_stabilized_file_is_compared_against_its_plain_before(tmp_path, capsys, monkeypatch):
    from stabnoise.io.tables import save_table

    result = stabnoise.stabilize((16, 16), rng=5, max_iter=20)
    save_table(tmp_path / "t.npz", result.table, result.metadata)
    _no_stabilizing(monkeypatch)
    code, out, err = run(["analyze", str(tmp_path / "t.npz"), "--no-figures", "-o", str(tmp_path / "r"), *FAST], capsys)
    assert code == 0, err
    assert "a uniform 16x16 table in [-1, 1] from seed 5 (the seed its stabilization started from)" in out
    report = json.loads((tmp_path / "r" / "report.json").read_text())
    assert report["table"]["before"]["measures"]["cs"] == pytest.approx(result.before.cs, rel=1e-9)
    assert report["table"]["after"]["measures"]["cs"] == pytest.approx(result.after.cs, rel=1e-9)
    assert list(report["noises"]) == [
        "table",
        "stabilized",
        "table-gradient",
        "stabilized-gradient",
        "table-cellular",
        "stabilized-cellular",
    ]


@pytest.mark.slow  # seven noises analysed over the shipped 128² tables (about 10 s)
def test_without_a_table_the_shipped_stabilized_table_is_compared(tmp_path, capsys):
    code, out, err = run(
        ["analyze", "--compare", "value", "--seeds", "1", "--no-figures", "-o", str(tmp_path / "r")], capsys
    )
    assert code == 0, err
    assert out.startswith("Compared: default-2d (the shipped stabilized table: no TABLE given), stabilized already")
    report = json.loads((tmp_path / "r" / "report.json").read_text())
    assert list(report["noises"]) == [
        "value",
        "table",
        "stabilized",
        "table-gradient",
        "stabilized-gradient",
        "table-cellular",
        "stabilized-cellular",
    ]
    shipped = stabnoise.default_table(2)
    assert report["table"]["after"]["measures"]["ac"] == pytest.approx(shipped.metadata["after"]["ac"], rel=1e-9)
    assert report["table"]["before"]["measures"]["ac"] == pytest.approx(shipped.metadata["before"]["ac"], rel=1e-9)
    assert any(line.startswith("Noise band-limited: stabilized ") for line in report["findings"])


def test_stabilized_without_a_table_is_refused(tmp_path, capsys):
    code, _, err = run(["analyze", "--stabilized", "s.npz", "-o", str(tmp_path / "r")], capsys)
    assert code == 2 and "give TABLE too" in err and err.count("\n") == 1, err
    assert not (tmp_path / "r").exists()


def test_help_says_what_is_compared_and_the_work_limit(capsys):
    code, out, _ = run(["analyze", "--help"], capsys)
    text = " ".join(out.split())
    assert code == 0
    for words in (
        "Without TABLE the shipped stabilized default-2d is compared",
        "against its plain before",
        "is not stabilized again",
        "1.1e+09 (2**30) noise samples",
    ):
        assert words in text, words


# ------------------------------------------------------------------------------------- long runs


@pytest.mark.parametrize(
    ("argv", "seeds"),
    [
        (["--compare", "value", "--seeds", "1000000000"], "1000000000"),
        (["--seeds", "1000", "--tiles", "1", "--size", "8"], "1000"),  # tiny tiles: every seed still costs its checks
    ],
)
def test_hours_of_work_are_refused_at_once(argv, seeds, tmp_path, capsys):
    code, _, err = run(["analyze", "--no-figures", "-o", str(tmp_path / "r"), *argv], capsys)
    assert code == 2 and err.count("\n") == 1, err
    assert f"seeds (--seeds) = {seeds} means about" in err and "use at most" in err and "(2**30, " in err
    assert not (tmp_path / "r").exists()


def test_a_terminal_shows_a_progress_bar_with_the_time_left(tmp_path, tables, capsys, monkeypatch):
    before, after = tables
    monkeypatch.setattr(sys.stderr, "isatty", lambda: True)
    from tqdm import tqdm

    monkeypatch.setattr(tqdm, "__init__", _without_delay(tqdm.__init__))
    code, _, err = run(
        ["analyze", str(before), "--stabilized", str(after), "--no-figures", "-o", str(tmp_path / "r"), *FAST], capsys
    )
    assert code == 0, err
    # 6 rows × 2 seeds, [elapsed<left, rate] (analysis/s, or s/analysis on a slow machine)
    assert "/12 [" in err and "<" in err and "analysis" in err, err
    assert "analysing table (1 of 6)" not in err  # the bar names the kind instead


def _without_delay(init):
    def start_at_once(self, *args, **kwargs):
        kwargs["delay"] = 0
        init(self, *args, **kwargs)

    return start_at_once


def test_a_full_disk_is_one_line_and_leaves_no_report(tmp_path, rng, capsys, monkeypatch):
    import matplotlib.figure

    def full(self, *args, **kwargs):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", full)
    np.save(tmp_path / "t.npy", rng.uniform(-1, 1, 64))
    np.save(tmp_path / "s.npy", np.linspace(-0.99, 0.99, 64))
    code, _, err = run(
        ["analyze", str(tmp_path / "t.npy"), "--stabilized", str(tmp_path / "s.npy"), "-o", str(tmp_path / "r")], capsys
    )
    assert code == 2 and "the disk is full" in err and err.count("\n") == 1, err
    assert list((tmp_path / "r").iterdir()) == []
