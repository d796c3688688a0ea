"""Figures: PNG files of the expected size that are not blank, and the marks of Fig. 4."""

import numpy as np
import pytest

pytest.importorskip("matplotlib")
Image = pytest.importorskip("PIL.Image")

import stabnoise  # noqa: E402
from stabnoise import figures  # noqa: E402
from stabnoise.analysis import analyze_fields, analyze_table  # noqa: E402
from test_analysis import whitened_uniform  # noqa: E402


def check_png(path, size):
    """A PNG of `size` pixels whose pixels are not all one colour."""
    assert path.stat().st_size > 1000
    with Image.open(path) as image:
        assert image.format == "PNG"
        assert image.size == size
        pixels = np.asarray(image.convert("L"), dtype=np.float64)
    assert pixels.std() > 5, "figure is blank"


@pytest.mark.parametrize("shape", [(64,), (32, 32), (8, 8, 8)])
def test_figure4_in_every_dimension(tmp_path, rng, shape):
    table = rng.uniform(-1, 1, shape)
    path = figures.figure4(table, whitened_uniform(table), tmp_path / "fig4.png")
    check_png(path, figures.FIGURE4_PIXELS)


def test_figure4_marks_fewer_offsets_after(tmp_path, rng):
    """The unstabilized table shows marked periodic offsets; the less periodic one shows fewer."""
    table = rng.uniform(-1, 1, (64, 64))
    before = analyze_table(table, periodic=True)
    after = analyze_table(whitened_uniform(table), periodic=True)
    assert before.marked_count > 5 and after.marked_count < before.marked_count / 3
    check_png(figures.figure4(before, after, tmp_path / "fig4.png"), figures.FIGURE4_PIXELS)


@pytest.mark.skipif(not hasattr(stabnoise, "stabilize"), reason="needs the stabilizer")
def test_figure4_with_the_stabilizer(tmp_path, rng):
    """At 128² the stabilized table has fewer marks than the random one (46 → 24 for seeds 0 and 1).

    Its marks sit at small offsets (|k| <= 5): band limitation shapes the spectrum, which correlates
    near neighbours. At 32² those few short-range marks outnumber a random table's (2-6 → 8).
    """
    table = rng.uniform(-1, 1, (128, 128))
    result = stabnoise.stabilize(table, rng=1)
    before, after = analyze_table(table, periodic=True), analyze_table(result.table, periodic=True)
    assert after.marked_count < before.marked_count
    assert after.low_frequency_fraction < before.low_frequency_fraction / 2
    check_png(figures.figure4(table, result.table, tmp_path / "fig4.png", periodic=True), figures.FIGURE4_PIXELS)


def test_noise_figures(tmp_path, rng):
    analyses = [
        analyze_fields(rng.normal(size=(4, 32, 32)) * (k + 1), name=f"field {k}", bounds=(-9, 9)) for k in range(5)
    ]
    expected = figures.grid_pixels(5)
    assert expected == (4 * figures.PANEL_PIXELS, 2 * figures.PANEL_PIXELS)
    for draw in (figures.spectra_figure, figures.histogram_figure, figures.samples_figure):
        check_png(draw(analyses, tmp_path / f"{draw.__name__}.png"), expected)
    check_png(
        figures.radial_figure(analyses, tmp_path / "radial.png"),
        (2 * figures.PANEL_PIXELS, figures.PANEL_PIXELS * 3 // 2),
    )


def test_without_a_path_a_figure_is_returned_for_a_group_to_write(tmp_path, rng):
    analyses = [analyze_fields(rng.normal(size=(4, 16, 16)), name="field")]
    drawn = figures.samples_figure(analyses)
    assert not list(tmp_path.iterdir())
    figures.write_png(drawn, tmp_path / "samples.png")
    check_png(tmp_path / "samples.png", figures.grid_pixels(1))


def test_figures_refuse_bad_input(tmp_path, rng):
    table = rng.uniform(-1, 1, (16, 16))
    path = figures.figure4(table, table, tmp_path / "a.png")
    with pytest.raises(stabnoise.InputError, match="exists"):
        figures.figure4(table, table, path)
    figures.figure4(table, table, path, overwrite=True)
    with pytest.raises(stabnoise.InputError, match=r"\.png"):
        figures.figure4(table, table, tmp_path / "a.jpg")
    with pytest.raises(stabnoise.InputError, match="after: .*constant"):
        figures.figure4(table, np.zeros((16, 16)), tmp_path / "b.png")
    with pytest.raises(stabnoise.InputError, match="same number of dimensions"):
        figures.figure4(table, table[0], tmp_path / "c.png")
    with pytest.raises(stabnoise.InputError, match="does not exist"):
        figures.figure4(table, table, tmp_path / "missing" / "d.png")
    with pytest.raises(stabnoise.InputError, match="empty"):
        figures.spectra_figure([], tmp_path / "e.png")
