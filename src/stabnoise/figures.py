"""Figures of the analysis, written as PNG files: the paper's Fig. 4 and the noise comparisons.

- :func:`figure4` — a table before and after stabilization: autocorrelation with the offsets above the
  white-noise 3σ level marked in red (Fig. 4 a-b), energy per frequency with the band that BL removes
  outlined (Fig. 4 c-d), and the histogram against the uniform target.
- :func:`spectra_figure`, :func:`radial_figure`, :func:`histogram_figure`, :func:`samples_figure` — one
  panel per noise kind from :func:`stabnoise.analysis.analyze_noise` results.

Every figure is drawn on its own ``matplotlib.figure.Figure`` (no global pyplot state) with a fixed pixel
size, and written atomically; without a path it is returned instead, for :func:`write_png` to write into a
file of a group (:func:`stabnoise.io.files.atomic_write_group`). matplotlib is the optional extra
``stabnoise[plot]``.

References
----------
.. [1] J.-C. Yoon and I.-K. Lee, "Stabilized Noise", Eurographics 2007 (short papers), Fig. 4.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Union

import numpy as np

from ._validation import InputError, check_count, check_flag, describe, import_optional
from .analysis import NoiseAnalysis, TableAnalysis, analyze_table
from .io.files import atomic_write
from .measures import check_periodic

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from .analysis._types import Pair, TableLike

#: A file name: a str or an os.PathLike.
FileName = Union[str, "os.PathLike[str]"]

__all__ = [
    "DPI",
    "FIGURE4_PIXELS",
    "MAX_PANELS",
    "PANEL_PIXELS",
    "PANELS_PER_ROW",
    "figure4",
    "grid_pixels",
    "histogram_figure",
    "radial_figure",
    "samples_figure",
    "spectra_figure",
    "write_png",
]

DPI = 100
#: Width and height in pixels of :func:`figure4` (two columns, three rows of panels).
FIGURE4_PIXELS = (1000, 1350)
#: Side in pixels of one panel of the per-kind figures.
PANEL_PIXELS = 320
#: Kinds per row of the per-kind figures.
PANELS_PER_ROW = 4
#: Most panels of a per-kind figure (64: 16 rows, 1280 x 5120 pixels).
MAX_PANELS = 64


def _figure(pixels: tuple[int, int]) -> Figure:
    Figure = import_optional("matplotlib.figure", "figures need matplotlib: pip install 'stabnoise[plot]'").Figure
    return Figure(figsize=(pixels[0] / DPI, pixels[1] / DPI), dpi=DPI, layout="constrained")


def write_png(figure: Figure, path: FileName) -> None:
    """Write a drawn figure to `path` as a PNG of its pixel size, in place (not atomically)."""
    if not callable(getattr(figure, "savefig", None)):
        raise TypeError(f"figure must be a matplotlib Figure (as the functions here return); got {describe(figure)}")
    if not isinstance(path, (str, os.PathLike)):
        raise TypeError(f"path must be a file name (a str or os.PathLike); got {describe(path)}")
    figure.savefig(path, format="png", dpi=DPI)


def _output(path: object, overwrite: object) -> tuple[Path | None, bool]:
    """`path` (None or a ``.png`` file name) and `overwrite` checked, before a figure is drawn."""
    overwrite = check_flag(overwrite, name="overwrite")
    if path is None:
        return None, overwrite
    if not isinstance(path, (str, os.PathLike)):
        raise TypeError(f"figure path must be a file name (a str or os.PathLike) or None; got {describe(path)}")
    path = Path(path)
    if path.suffix.lower() != ".png":
        raise InputError(f"figure path {str(path)!r} must end in .png")
    return path, overwrite


def _save(figure: Figure, path: FileName | None, overwrite: bool) -> Path | Figure:
    """Write `figure` atomically to `path` and return the path; return the figure itself when `path` is None."""
    path, overwrite = _output(path, overwrite)
    if path is None:
        return figure
    with atomic_write(path, overwrite=overwrite) as temporary:
        write_png(figure, temporary)
    return path


def grid_pixels(count: int) -> tuple[int, int]:
    """Pixel size of a per-kind figure with `count` panels, :data:`PANELS_PER_ROW` to a row."""
    count = check_count(count, name="count", maximum=MAX_PANELS)
    columns = min(count, PANELS_PER_ROW)
    rows = math.ceil(count / PANELS_PER_ROW)
    return columns * PANEL_PIXELS, rows * PANEL_PIXELS


def _as_analysis(table: TableLike, periodic: bool, bounds: Pair | None, name: str) -> TableAnalysis:
    if isinstance(table, TableAnalysis):
        return table
    try:
        return analyze_table(table, periodic=periodic, bounds=bounds)
    except InputError as error:
        raise InputError(f"{name}: {error}") from error


def _slice_2d(values: np.ndarray) -> np.ndarray:
    """The central slice (offset or frequency 0 along the last axis) of a centred 3D array."""
    return values[..., values.shape[-1] // 2] if values.ndim == 3 else values


def _draw_autocorrelation(axes: Axes, result: TableAnalysis, limit: float) -> None:
    r, marked = result.autocorrelation, result.marked
    if r.ndim == 1:
        lags = result.lags[0]
        axes.plot(lags, r, color="0.3", lw=0.6)
        axes.plot(lags, result.level, "b--", lw=0.6, label=f"white noise {result.sigmas:g}σ")
        axes.plot(lags, -result.level, "b--", lw=0.6)
        axes.plot(lags[marked], r[marked], "r.", ms=4)
        axes.set_ylim(-limit, limit)
        axes.set_xlabel("offset k")
        axes.legend(loc="upper right", fontsize=7)
        return
    r2, m2 = _slice_2d(r), _slice_2d(marked)
    l0, l1 = result.lags[0], result.lags[1]
    extent = (l1[0] - 0.5, l1[-1] + 0.5, l0[-1] + 0.5, l0[0] - 0.5)
    axes.imshow(r2, cmap="gray", vmin=-limit, vmax=limit, extent=extent, interpolation="nearest")
    rows, columns = np.nonzero(m2)
    axes.scatter(l1[columns], l0[rows], s=6, c="red", marker="s", linewidths=0)
    axes.set_xlabel("offset k₂")
    axes.set_ylabel("offset k₁")


def _draw_energy(axes: Axes, result: TableAnalysis, limits: Pair) -> None:
    energy = result.energy
    if energy.ndim == 1:
        f = result.frequencies[0]
        keep = f >= 0
        axes.semilogy(f[keep], np.maximum(energy[keep], limits[0]), color="0.2", lw=0.7)
        axes.axvspan(0, 0.25, color="orange", alpha=0.2, label="band BL removes (|f| < 1/4)")
        axes.set_ylim(*limits)
        axes.set_xlabel("frequency (cycles per cell)")
        axes.legend(loc="lower right", fontsize=7)
        return
    e2 = np.log10(np.maximum(_slice_2d(energy), limits[0]))
    f0, f1 = result.frequencies[0], result.frequencies[1]
    axes.imshow(
        e2,
        cmap="magma",
        vmin=np.log10(limits[0]),
        vmax=np.log10(limits[1]),
        extent=(f1[0], f1[-1], f0[-1], f0[0]),
        interpolation="nearest",
    )
    axes.plot([-0.25, 0.25, 0.25, -0.25, -0.25], [-0.25, -0.25, 0.25, 0.25, -0.25], color="cyan", lw=0.8)
    axes.set_xlabel("f₂ (cycles per cell)")
    axes.set_ylabel("f₁")


def _draw_table_histogram(axes: Axes, result: TableAnalysis) -> None:
    edges, counts = result.edges, result.histogram
    axes.stairs(counts, edges, fill=True, color="0.6")
    axes.axhline(counts.sum() / counts.size, color="red", lw=1, label="uniform target")
    axes.set_xlabel("table value")
    axes.legend(loc="lower right", fontsize=7)


def figure4(
    before: TableLike,
    after: TableLike,
    path: FileName | None = None,
    *,
    periodic: bool = False,
    bounds: Pair | None = None,
    overwrite: bool = False,
) -> Path | Figure:
    """Write the paper's Fig. 4 for two tables: before and after stabilization.

    Parameters
    ----------
    before, after : array_like, Table, StabilizationResult or TableAnalysis
        Two 1D, 2D or 3D tables (3D tables are shown by their central slices).
    path : str or Path, optional
        Output ``.png`` file; its folder must exist. None: return the drawn figure.
    periodic : bool
        Circular offsets instead of the paper's zero-padded ones.
    bounds : (float, float), optional
        Value bounds for histograms and CS (default: each table's declared bounds, else (-1, 1)).
    overwrite : bool
        Replace an existing file.

    Returns
    -------
    Path or matplotlib.figure.Figure
        The file written, :data:`FIGURE4_PIXELS` in size (or the figure, when `path` is None).

    Notes
    -----
    Rows: (a, b) autocorrelation ``autoc(k)`` with red marks where ``|autoc(k)| > 3σ`` of white noise;
    (c, d) ``log10 |F[x - mean]|² / N``, the square ``|f_i| < 1/4`` outlined; the value histogram against
    the uniform count. Both columns share their colour scales, so they can be compared by eye. Column
    titles give the measures and the number of marks against the number expected by chance.
    """
    _output(path, overwrite)
    periodic = check_periodic(periodic)
    results = [_as_analysis(before, periodic, bounds, "before"), _as_analysis(after, periodic, bounds, "after")]
    if results[0].energy.ndim != results[1].energy.ndim:
        raise InputError(
            f"before and after must have the same number of dimensions; got shapes "
            f"{results[0].energy.shape} and {results[1].energy.shape}"
        )
    levels = [float(np.max(r.level)) for r in results]
    limit = 4.0 * max(levels) if results[0].energy.ndim > 1 else 1.5 * max(max(levels), *(r.peak for r in results))
    positive = np.concatenate([r.energy[r.energy > 0].ravel() for r in results])
    top = float(positive.max())
    energy_limits = (max(float(np.percentile(positive, 1)), top * 1e-8), top)
    figure = _figure(FIGURE4_PIXELS)
    panels = figure.subplots(3, 2, squeeze=False)
    for column, (label, result) in enumerate(zip(("before", "after"), results)):
        m = result.measures
        shape = "×".join(map(str, result.energy.shape))
        slice_note = ", central slice" if result.energy.ndim == 3 else ""
        panels[0, column].set_title(
            f"({'ab'[column]}) {label}: {shape}{slice_note}\nAC {m.ac:.4g}, {result.marked_count} marked "
            f"(chance ≈ {result.expected_white_marks:.0f})",
            fontsize=9,
        )
        _draw_autocorrelation(panels[0, column], result, limit)
        panels[1, column].set_title(
            f"({'cd'[column]}) energy: BL {m.bl:.4g}, below 1/4: {result.low_frequency_fraction:.1%}", fontsize=9
        )
        _draw_energy(panels[1, column], result, energy_limits)
        panels[2, column].set_title(f"histogram: CS {m.cs:.4g}, D² p = {m.p_value:.3g}", fontsize=9)
        _draw_table_histogram(panels[2, column], result)
    return _save(figure, path, overwrite)


def _check_analyses(analyses: object) -> list[NoiseAnalysis]:
    if not isinstance(analyses, (list, tuple)):
        raise TypeError(f"analyses must be a list of noise analyses (NoiseAnalysis); got {describe(analyses)}")
    if not analyses:
        raise InputError("analyses is empty; give at least one noise analysis to draw")
    for analysis in analyses:
        if not isinstance(analysis, NoiseAnalysis):
            raise TypeError(
                f"analyses must hold noise analyses (NoiseAnalysis, as analyze_noise returns); got {describe(analysis)}"
            )
    if len(analyses) > MAX_PANELS:
        raise InputError(f"analyses holds {len(analyses)} noise analyses; a figure draws at most {MAX_PANELS}")
    return list(analyses)


def _panels(count: int) -> tuple[Figure, np.ndarray]:
    figure = _figure(grid_pixels(count))
    rows, columns = math.ceil(count / PANELS_PER_ROW), min(count, PANELS_PER_ROW)
    axes = figure.subplots(rows, columns, squeeze=False).ravel()
    for extra in axes[count:]:
        extra.set_visible(False)
    return figure, axes[:count]


def spectra_figure(
    analyses: Sequence[NoiseAnalysis], path: FileName | None = None, *, overwrite: bool = False
) -> Path | Figure:
    """Power spectra (log10, a shared colour scale) of each noise, with its octaves outlined.

    The fixed octave is a cyan square (the lattice's band); the noise's best octave ``[f, 2f]`` a
    dashed white annulus.
    """
    _output(path, overwrite)
    analyses = _check_analyses(analyses)
    figure, axes = _panels(len(analyses))
    logs = [np.log10(np.maximum(a.spectrum.power, 1e-300) / a.spectrum.power.max()) for a in analyses]
    for ax, analysis, log in zip(axes, analyses, logs):
        f0, f1 = analysis.spectrum.frequencies
        ax.imshow(log, cmap="magma", vmin=-6, vmax=0, extent=(f1[0], f1[-1], f0[-1], f0[0]))
        low, high = analysis.band.low, analysis.band.high
        for edge in (low, high):
            ax.plot([-edge, edge, edge, -edge, -edge], [-edge, -edge, edge, edge, -edge], color="cyan", lw=0.6)
        angle = np.linspace(0.0, 2.0 * np.pi, 181)
        for radius in (analysis.band.best_low, 2.0 * analysis.band.best_low):
            ax.plot(radius * np.cos(angle), radius * np.sin(angle), color="white", lw=0.6, ls="--")
        ax.set_title(
            f"{analysis.name}\noutside band {analysis.band.outside:.1%}, best octave {analysis.band.best_outside:.1%}",
            fontsize=9,
        )
        ax.set_xlabel("cycles per unit", fontsize=8)
    return _save(figure, path, overwrite)


def radial_figure(
    analyses: Sequence[NoiseAnalysis], path: FileName | None = None, *, overwrite: bool = False
) -> Path | Figure:
    """Radially averaged power of every noise on one plot (each scaled to its peak), the octave shaded."""
    _output(path, overwrite)
    analyses = _check_analyses(analyses)
    figure = _figure((2 * PANEL_PIXELS, PANEL_PIXELS + PANEL_PIXELS // 2))
    ax = figure.subplots()
    for analysis in analyses:
        frequency = np.asarray(analysis.radial.frequency)
        power = np.asarray(analysis.radial.power)
        ax.semilogy(frequency[1:], np.maximum(power[1:] / power.max(), 1e-12), lw=1, label=analysis.name)
    band = analyses[0].band
    ax.axvspan(band.low, band.high, color="0.85", zorder=0, label="octave")
    ax.set_ylim(1e-8, 2)
    ax.set_xlabel("frequency (cycles per unit)")
    ax.set_ylabel("power / peak")
    ax.legend(fontsize=7, loc="lower left")
    return _save(figure, path, overwrite)


def histogram_figure(
    analyses: Sequence[NoiseAnalysis], path: FileName | None = None, *, overwrite: bool = False
) -> Path | Figure:
    """Amplitude histogram of each noise against the Gaussian of the same mean and variance and its bounds."""
    _output(path, overwrite)
    analyses = _check_analyses(analyses)
    figure, axes = _panels(len(analyses))
    for ax, analysis in zip(axes, analyses):
        amplitude = analysis.amplitude
        counts = np.asarray(amplitude.histogram["counts"], dtype=np.float64)
        edges = np.asarray(amplitude.histogram["edges"])
        density = counts / max(counts.sum(), 1) / np.diff(edges)
        ax.stairs(density, edges, fill=True, color="0.6")
        x = np.linspace(edges[0], edges[-1], 200)
        std = math.sqrt(amplitude.variance) or 1.0
        ax.plot(x, np.exp(-0.5 * ((x - amplitude.mean) / std) ** 2) / (std * math.sqrt(2 * math.pi)), "r-", lw=1)
        for bound in amplitude.range or ():
            ax.axvline(bound, color="blue", lw=0.8, ls="--")
        ax.set_title(
            f"{analysis.name}\nvar {amplitude.variance:.3g}, KS {amplitude.gaussian_ks_distance:.3f}", fontsize=9
        )
    return _save(figure, path, overwrite)


def samples_figure(
    analyses: Sequence[NoiseAnalysis], path: FileName | None = None, *, overwrite: bool = False
) -> Path | Figure:
    """One sampled tile of each noise, grey from its minimum to its maximum."""
    _output(path, overwrite)
    analyses = _check_analyses(analyses)
    figure, axes = _panels(len(analyses))
    for ax, analysis in zip(axes, analyses):
        ax.imshow(analysis.sample, cmap="gray", interpolation="nearest")
        spacing = analysis.setup.spacing if analysis.setup is not None else analysis.spectrum.spacing
        ax.set_title(f"{analysis.name}\n{analysis.sample.shape[0] * spacing:g} units wide", fontsize=9)
        ax.set_xticks([])
        ax.set_yticks([])
    return _save(figure, path, overwrite)
