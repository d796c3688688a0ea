"""The comparison behind ``stabnoise analyze``: which table each row is built over, the work limit, the report files."""

import errno
import json

import numpy as np
import pytest

import stabnoise
from stabnoise import analysis, report
from stabnoise.analysis import _seeds as analysis_seeds
from stabnoise.analysis import _volume as analysis_volume
from stabnoise.noise import CellularNoise
from stabnoise.report import check_work, compare, noise_factory, write_report

#: The cheapest sampling: a 16² table is one whole period of 64² samples at the analysis spacing.
SMALL = {"seeds": 1, "tiles": 1, "size": 16}


@pytest.fixture
def two_tables(rng):
    return rng.uniform(-1, 1, (16, 16)), rng.uniform(-1, 1, (16, 16))


def test_cellular_rows_are_built_over_the_table_they_name(two_tables, rng):
    # table-cellular and stabilized-cellular were both cellular noise over the shipped table
    before, after = two_tables
    points = rng.uniform(-40, 40, (200, 2))
    for row, table in (("table-cellular", before), ("stabilized-cellular", after), ("cellular", before)):
        make, seeded = noise_factory(row, table=table)
        assert not seeded
        np.testing.assert_array_equal(make(0)(points), CellularNoise(table)(points), err_msg=row)
    shipped, seeded = noise_factory("cellular")  # without a table: the baseline over the shipped table
    assert seeded and shipped(3).period == stabnoise.default_table(2).values.shape


def test_the_two_cellular_rows_of_a_comparison_differ_and_match_their_tables(two_tables):
    before, after = two_tables
    comparison = compare(["table-cellular", "stabilized-cellular"], table=before, stabilized=after, **SMALL)
    rows = comparison.noises
    assert not np.array_equal(rows["table-cellular"].first.sample, rows["stabilized-cellular"].first.sample)
    for row, table in (("table-cellular", before), ("stabilized-cellular", after)):
        expected = analysis.analyze_seeds(
            lambda seed, table=table: CellularNoise(table), name=row, seeded=False, rng=0, **SMALL
        )
        np.testing.assert_array_equal(rows[row].first.sample, expected.first.sample, err_msg=row)
    assert any(line.startswith("Cellular noise") for line in comparison.findings())


def test_a_baseline_takes_no_table(two_tables):
    with pytest.raises(stabnoise.InputError, match="noise kind 'value' is not built over a table"):
        noise_factory("value", table=two_tables[0])


@pytest.mark.parametrize(
    ("kind", "ways"),
    [
        ("stabilized", ["stabilized=", "stabnoise.default_table(2)", "--stabilized FILE", "no TABLE"]),
        ("table-gradient+ridged", ["table=", "TABLE", "no TABLE"]),
    ],
)
def test_a_table_row_without_its_table_names_the_ways_to_give_one(kind, ways):
    with pytest.raises(stabnoise.InputError) as error:
        compare([kind], **SMALL)
    message = str(error.value)
    assert "\n" not in message and all(way in message for way in ways), message


def test_progress_is_told_every_analysis_as_it_starts(two_tables):
    before, after = two_tables
    told = []
    compare(
        ["table", "stabilized"],
        table=before,
        stabilized=after,
        seeds=2,
        tiles=1,
        size=16,
        progress=lambda kind, index: told.append((kind, index)),
    )
    assert told == [("table", 0), ("table", 1), ("stabilized", 0), ("stabilized", 1)]


def test_work_is_counted_in_noise_samples(two_tables):
    before, after = two_tables
    one = analysis.analysis_samples(stabnoise.TableNoise(before), tiles=1, size=16)
    # one whole period of 64² samples, the periodicity field (16² cells and the same one period on), the rest
    assert one == 64**2 + 2 * 16**2 + analysis.FIXED_SAMPLES
    assert check_work(["table", "stabilized"], table=before, stabilized=after, seeds=3) == 2 * 3 * one


def test_tiny_tiles_do_not_make_the_work_vanish():
    # a noise measured on tiles: a tile of 8² samples, but still its 512² periodicity field and the fixed checks
    noise = stabnoise.ValueNoise((16, 8), rng=1)  # a period that is not square: sampled on tiles
    samples = analysis.analysis_samples(noise, tiles=1, size=8)
    assert samples == 8**2 + analysis.DEFAULT_PERIODICITY_SIZE**2 + analysis.FIXED_SAMPLES


def test_a_billion_seeds_is_refused_before_any_seed_is_drawn(monkeypatch):
    # drawing the seeds would fail loudly, in every module of the analysis that draws them
    for module in (analysis, analysis_seeds, analysis_volume):
        monkeypatch.setattr(module, "seed_sequence", None)
    with pytest.raises(stabnoise.InputError) as error:
        compare(["value"], seeds=10**9)
    message = str(error.value)
    per_seed = analysis.analysis_samples(stabnoise.builtin_noise("value", rng=0))
    assert "seeds (--seeds) = 1000000000" in message
    assert f"use at most {report.MAX_SAMPLES // per_seed} seeds" in message
    assert f"{report.MAX_SAMPLES:.2g} (2**30, a quarter of an hour to an hour of work)" in message


# ---------------------------------------------------------------------------------------------- files


@pytest.fixture(scope="module")
def comparison():
    generator = np.random.default_rng(7)
    before, after = generator.uniform(-1, 1, (16, 16)), generator.uniform(-1, 1, (16, 16))
    return compare(["table", "stabilized"], table=before, stabilized=after, **SMALL)


def test_report_json_is_the_same_bytes_for_the_same_comparison(comparison, tmp_path):
    for name in ("a", "b"):
        write_report(comparison, tmp_path / name, figures=False)
    assert (tmp_path / "a" / "report.json").read_bytes() == (tmp_path / "b" / "report.json").read_bytes()
    setup = json.loads((tmp_path / "a" / "report.json").read_text())["noises"]["table"]["first_seed"]["setup"]
    assert "seconds" not in setup and setup["seed"] == comparison.noises["table"].first.setup.seed


def _full_disk_at(monkeypatch, call: int):
    """Make the `call`-th figure written (from 1) fail as a full disk does."""
    import matplotlib.figure

    calls = []
    save = matplotlib.figure.Figure.savefig

    def savefig(self, *args, **kwargs):
        calls.append(1)
        if len(calls) == call:
            raise OSError(errno.ENOSPC, "No space left on device")
        return save(self, *args, **kwargs)

    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", savefig)


def test_a_full_disk_leaves_no_part_of_the_report(comparison, tmp_path, monkeypatch):
    pytest.importorskip("matplotlib")
    _full_disk_at(monkeypatch, call=2)  # Fig. 4 is written; the sample tiles fail
    folder = tmp_path / "report"
    with pytest.raises(OSError, match="the disk is full"):
        write_report(comparison, folder)
    assert sorted(path.name for path in folder.iterdir()) == []  # no output and no temporary file


@pytest.mark.slow  # draws every figure, then all but one again (about 10 s)
def test_a_full_disk_leaves_an_earlier_report_as_it_was(comparison, tmp_path, monkeypatch):
    pytest.importorskip("matplotlib")
    folder = tmp_path / "report"
    write_report(comparison, folder)
    before = {path.name: path.read_bytes() for path in folder.iterdir()}
    assert {"report.json", "report.md", "spectra.npz", "figure4.png", "samples.png"} <= set(before)
    _full_disk_at(monkeypatch, call=5)
    with pytest.raises(OSError, match="the disk is full"):
        write_report(comparison, folder, overwrite=True)
    assert {path.name: path.read_bytes() for path in folder.iterdir()} == before
