"""Comparison reports: analyse noise kinds side by side and write ``report.json``, ``report.md`` and figures.

:func:`compare` measures a table (before and after stabilization) and any number of noise kinds with
:mod:`stabnoise.analysis`, each over independent seeds (every property a mean ± standard deviation, and
"better" or "worse" only beyond twice the combined uncertainty); :func:`write_report` writes what it
found into a folder:

- ``report.json`` — every number;
- ``report.md`` — one row per noise kind, one column per property of the paper's section 1, what the
  numbers say (including where stabilized noise is *not* better), and the figures embedded;
- ``figure4.png``, ``spectra.png``, ``radial.png``, ``histograms.png``, ``samples.png``;
- ``spectra.npz`` — the power spectrum of each kind's first seed, one array per kind (one whole period,
  or the average of the tiles).

They are written as one group, all or none. A comparison of more than :data:`MAX_SAMPLES` noise samples
is refused before any work (:func:`check_work`).
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from . import analysis
from ._validation import MAX_VALUE, InputError, check_bounds, check_count, check_flag, describe
from ._version import __version__
from .io.files import atomic_write_group
from .measures import check_periodic
from .noise import registry
from .noise.registry import FRACTAL_MODES, KINDS, builtin_noise, fractal_noise, table_noise
from .spectrum import check_spacing
from .table import as_table

if TYPE_CHECKING:
    from .analysis._types import NoiseFactory, Pair
    from .noise.base import Noise, Seed, TableLike

__all__ = [
    "BASELINE_KINDS",
    "MAX_SAMPLES",
    "PROPERTIES",
    "Comparison",
    "check_kinds",
    "check_work",
    "compare",
    "noise_factory",
    "prepare_output_dir",
    "split_kind",
    "write_report",
]

#: Noise kinds that need no table (:data:`stabnoise.noise.KINDS`), with what they are.
BASELINE_KINDS = {name: kind.description for name, kind in KINDS.items()}
#: Rows made from the user's table and its stabilized version: the registry's table kind
#: (:data:`stabnoise.noise.TABLE_KINDS`) and the table it is fed with. A row is always built over the
#: table it names, never over a shipped one (``cellular`` is also a baseline, over the shipped table).
TABLE_ROWS = {
    "table": ("table", "table"),
    "stabilized": ("table", "stabilized"),
    "table-gradient": ("table-gradient", "table"),
    "stabilized-gradient": ("table-gradient", "stabilized"),
    "table-cellular": ("cellular", "table"),
    "stabilized-cellular": ("cellular", "stabilized"),
}
#: What each table row is.
TABLE_KINDS = {
    "table": "quadratic B-spline of the given table",
    "stabilized": "the given table, stabilized",
    "table-gradient": "gradient noise with lattice gradient angles from the given 2D table",
    "stabilized-gradient": "gradient noise with lattice gradient angles from the stabilized table",
    "table-cellular": "cellular (Worley) noise, F1, with feature points from the given table",
    "stabilized-cellular": "cellular (Worley) noise, F1, with feature points from the stabilized table",
}
#: Pairs compared in the findings: before and after stabilization, for each mechanism.
STABILIZED_PAIRS = (
    ("table", "stabilized", "Noise"),
    ("table-gradient", "stabilized-gradient", "Gradient noise"),
    ("table-cellular", "stabilized-cellular", "Cellular noise"),
)

#: A kind ``KIND+MODE`` is the combinator MODE of :data:`stabnoise.noise.FRACTAL_MODES` (ridged, warp, ...)
#: with its default settings over the noise KIND (a baseline or a table row): ``value+ridged``,
#: ``stabilized+warp``.
MODE_SEPARATOR = "+"

#: Table side of the seeded baselines.
BASELINE_TABLE_SIZE = 128

#: Most noise samples one comparison evaluates (:func:`check_work`): 2**30, about a billion, which at
#: the one to three microseconds per sample that an analysis takes (sampling, FFTs and statistics) is a
#: quarter of an hour to an hour; the default comparison of every kind over 8 seeds is about 5e7.
MAX_SAMPLES = 2**30


@dataclasses.dataclass(frozen=True)
class Property:
    """One column of the comparison: its score per seed (lower is better) and what to print beside it."""

    label: str
    ideal: str
    # each of a NoiseAnalysis of a noise (analyze_noise sets every part of it, which its type leaves optional)
    number: Callable[[Any], float]  # the score of one seed, averaged over the seeds
    detail: Callable[[Any], str] | None = None  # more about the first seed, or None

    def estimate(self, result: analysis.SeededAnalysis) -> analysis.Estimate:
        """Mean and standard deviation of the score over the seeds of `result`."""
        return result.estimate(self.number)

    def text(self, result: analysis.SeededAnalysis) -> str:
        """``mean ± std`` of the score, and the detail of the first seed in brackets."""
        value = _mean_std(self.estimate(result))
        return f"{value} ({self.detail(result.first)})" if self.detail else value


def _mean_std(estimate: analysis.Estimate) -> str:
    if math.isnan(estimate.mean):
        return "n/a"
    return f"{estimate.mean:.3g} ± {estimate.std:.2g}"


def _periodicity_detail(n: Any) -> str:
    p = n.periodicity
    where = "over one period" if p.exact else f"over {p.field_samples}² cells"
    return f"peak {p.peak:.3f} at {tuple(p.peak_lag)}, correlation length {p.correlation_length}, {where}"


def _bounded_score(n: Any) -> float:
    return n.amplitude.outside_range_fraction if n.amplitude.range else math.nan


#: The properties of the paper's section 1, each scored so that lower is better.
PROPERTIES = {
    "reproducible": Property(
        "reproducible",
        "same seed, same bytes (score 0)",
        lambda n: 0.0 if n.reproducibility.same_seed_identical else 1.0,
    ),
    "bounded": Property(
        "bounded",
        "no sample outside the documented range",
        _bounded_score,
        lambda n: f"uses {n.amplitude.range_used:.0%} of it" if n.amplitude.range else "no range declared",
    ),
    "band_limited": Property(
        "band-limited",
        "no energy outside the best octave [f, 2f]",
        lambda n: n.band.best_outside,
        lambda n: f"f = {n.band.best_low:.3g}; {n.band.outside:.1%} outside [{n.band.low:g}, {n.band.high:g}]",
    ),
    "non_periodic": Property(
        "non-periodic",
        "no autocorrelation peak beyond the correlation length above the level (score < 1)",
        lambda n: n.periodicity.peak_over_level,
        _periodicity_detail,
    ),
    "stationary": Property(
        "stationary",
        "equal local variance everywhere (CV of block variances)",
        lambda n: n.stationarity.local_variance_cv,
    ),
    "isotropic": Property(
        "isotropic",
        "equal power in every direction (CV of wedge powers)",
        lambda n: n.anisotropy.value,
    ),
    "lattice": Property(
        "lattice-free",
        "lattice points like any other (|log std ratio| + |log axis energy|)",
        lambda n: (
            abs(math.log(max(n.lattice.lattice_std_ratio, 1e-12)))
            + abs(math.log(max(n.lattice.axis_energy_ratio, 1e-12)))
        ),
        lambda n: f"std {n.lattice.lattice_std_ratio:.2f}, axes {n.lattice.axis_energy_ratio:.2f}",
    ),
}


def split_kind(kind: str) -> tuple[str, str | None]:
    """``"KIND+MODE"`` → ``("KIND", "MODE")``; a plain kind → ``(kind, None)`` (neither part is checked here)."""
    if not isinstance(kind, str):
        raise TypeError(f"noise kind must be a name (text), e.g. 'value' or 'value+ridged'; got {describe(kind)}")
    base, _, mode = kind.partition(MODE_SEPARATOR)
    return base, (mode if mode else None) if MODE_SEPARATOR in kind else None


def noise_factory(kind: str, *, table: TableLike = None, bounds: Pair | None = None) -> tuple[NoiseFactory, bool]:
    """A ``seed -> noise`` builder for a kind, and whether the noise depends on the seed.

    One rule: with `table` given the kind is built over that table, without it the kind is a baseline.

    Parameters
    ----------
    kind : str
        Without `table`: one of :data:`BASELINE_KINDS` (2D, a 128 x 128 table for the table-based ones).
        With `table`: a row of :data:`TABLE_KINDS` (``table-cellular`` and ``stabilized-cellular`` are
        cellular noise over `table`) or a table kind of :data:`stabnoise.noise.TABLE_KINDS`. Either may
        be followed by ``+MODE``, a combinator of :data:`stabnoise.noise.FRACTAL_MODES` with its defaults.
    table : ndarray, Table or StabilizationResult, optional
        The table of a table kind.
    bounds : (float, float), optional
        Its value bounds (default: declared, else (-1, 1)).

    Returns
    -------
    (callable, bool)
    """
    base, mode = split_kind(kind)
    if mode is not None and mode not in FRACTAL_MODES:
        raise InputError(f"unknown mode {mode!r} in noise kind {kind!r}; choose from {', '.join(FRACTAL_MODES)}")

    def combined(noise: Noise) -> Noise:
        return noise if mode is None else fractal_noise(mode, noise)

    if table is not None:
        name = TABLE_ROWS[base][0] if base in TABLE_ROWS else base
        if name not in registry.TABLE_KINDS:
            choices = ", ".join(map(repr, [*TABLE_KINDS, *registry.TABLE_KINDS]))
            raise InputError(f"noise kind {kind!r} is not built over a table; with a table choose from {choices}")
        fixed = combined(table_noise(name, table, bounds=bounds))
        return (lambda seed: fixed), False
    if base in KINDS:
        return (lambda seed: combined(builtin_noise(base, dim=2, rng=seed))), True
    if base in TABLE_ROWS:
        raise InputError(f"noise kind {kind!r} needs {_needed_table(TABLE_ROWS[base][1])}")
    choices = ", ".join(map(repr, [*BASELINE_KINDS, *TABLE_KINDS]))
    raise InputError(f"unknown noise kind {kind!r}; choose from {choices} (each optionally +MODE)")


def _needed_table(role: str) -> str:
    """What a table row needs, and the ways to give it."""
    if role == "table":
        return "a table: pass table= to compare (stabnoise analyze: TABLE, or no TABLE for the shipped default-2d)"
    return (
        "a stabilized table: pass stabilized= to compare, e.g. stabnoise.default_table(2) or "
        "stabnoise.stabilize(table) (stabnoise analyze: --stabilized FILE, a TABLE it stabilizes or "
        "that was stabilized, or no TABLE for the shipped default-2d)"
    )


def check_kinds(kinds: Sequence[str]) -> None:
    """Refuse, before any long work, unknown kinds and kinds whose optional package is missing."""
    for kind in _kind_list(kinds):
        base, mode = split_kind(kind)
        if mode is not None and mode not in FRACTAL_MODES:
            raise InputError(f"unknown mode {mode!r} in noise kind {kind!r}; choose from {', '.join(FRACTAL_MODES)}")
        if base not in TABLE_ROWS:
            make, _ = noise_factory(kind)
            make(0)  # FastNoiseLite's kinds without pyfastnoiselite: a one-line error naming the extra


def _source(kind: str, tables: Mapping[str, TableLike]) -> TableLike:
    """The table a kind is built over (None for a baseline); a table row without a table it can use is refused."""
    base, _ = split_kind(kind)
    if base not in TABLE_ROWS:
        return None
    name, role = TABLE_ROWS[base]
    source = tables.get(role)
    if source is None:
        raise InputError(f"noise kind {kind!r} needs {_needed_table(role)}")
    ndim = as_table(source, name=role).ndim
    if ndim == 1:
        raise InputError(f"noise kind {kind!r}: a 1D table makes 1D noise; noise analysis needs 2D, 3D or 4D")
    if name == "table-gradient" and ndim != 2:
        raise InputError(f"noise kind {kind!r} needs a 2D table; got {ndim} dimensions")
    return source


def check_work(
    kinds: Sequence[str],
    *,
    table: TableLike = None,
    stabilized: TableLike = None,
    bounds: Pair | None = None,
    seeds: int = analysis.DEFAULT_SEEDS,
    tiles: int = analysis.DEFAULT_TILES,
    size: int = analysis.DEFAULT_TILE_SIZE,
    spacing: float = analysis.DEFAULT_SPACING,
) -> int:
    """Refuse, before any work, a comparison of more than :data:`MAX_SAMPLES` noise samples; return its count.

    Parameters
    ----------
    kinds, table, stabilized, bounds, seeds, tiles, size, spacing
        As for :func:`compare`; `stabilized` may be any table of its shape (its values do not matter).

    Returns
    -------
    int
        The noise samples the comparison evaluates (:func:`stabnoise.analysis.analysis_samples` of every
        kind, times the seeds).
    """
    kinds = _kind_list(kinds)
    seeds = check_count(seeds, name="seeds")
    tiles = check_count(tiles, name="tiles")
    size = check_count(size, name="size")
    tables = {"table": table, "stabilized": stabilized}
    per_seed = 0
    for kind in kinds:
        make, _ = noise_factory(kind, table=_source(kind, tables), bounds=bounds)
        per_seed += analysis.analysis_samples(make(0), tiles=tiles, size=size, spacing=spacing)
    if per_seed * seeds > MAX_SAMPLES:
        allowed = MAX_SAMPLES // per_seed
        instead = f"use at most {allowed} seeds, or" if allowed else "use"
        raise InputError(
            f"seeds (--seeds) = {seeds} means about {per_seed * seeds:.2g} noise samples for {len(kinds)} noise "
            f"kinds ({per_seed:.2g} per seed), more than the most one comparison evaluates, {MAX_SAMPLES:.2g} "
            f"(2**30, a quarter of an hour to an hour of work): {instead} fewer kinds or smaller tiles "
            "(--tiles, --size)"
        )
    return per_seed * seeds


@dataclasses.dataclass(frozen=True)
class Comparison:
    """What :func:`compare` measured: the table before/after (if any) and every noise kind over its seeds."""

    before: analysis.TableAnalysis | None
    after: analysis.TableAnalysis | None
    noises: dict[str, analysis.SeededAnalysis]  # by kind
    settings: dict[str, Any]

    def findings(self) -> list[str]:
        """Plain sentences on what the numbers show, stabilized against unstabilized first.

        Two noises differ on a property only when their mean scores differ by more than twice the
        combined standard error of the means (:func:`stabnoise.analysis.separated`); otherwise they are
        the same within uncertainty.
        """
        lines: list[str] = []
        if self.before is not None and self.after is not None:
            b, a = self.before, self.after
            for label, old, new in (
                ("CS", b.measures.cs, a.measures.cs),
                ("AC", b.measures.ac, a.measures.ac),
                ("BL", b.measures.bl, a.measures.bl),
                ("marked periodic offsets", b.marked_count, a.marked_count),
                ("energy below half Nyquist", b.low_frequency_fraction, a.low_frequency_fraction),
            ):
                lines.append(f"Table {label}: {old:.4g} before, {new:.4g} after — {_table_verdict(old, new)}.")
        combined = [
            (f"{plain}{MODE_SEPARATOR}{mode}", f"{stabilized}{MODE_SEPARATOR}{mode}", f"{mechanism} ({mode})")
            for plain, stabilized, mechanism in STABILIZED_PAIRS
            for mode in FRACTAL_MODES
        ]
        for plain, stabilized, mechanism in (*STABILIZED_PAIRS, *combined):  # before and after, also KIND+MODE
            if plain in self.noises and stabilized in self.noises:
                was, now = self.noises[plain], self.noises[stabilized]
                for prop in PROPERTIES.values():
                    verdict = _verdict(prop.estimate(was), prop.estimate(now))
                    lines.append(
                        f"{mechanism} {prop.label}: stabilized {prop.text(now)} vs table {prop.text(was)} — {verdict}."
                    )
        for key, prop in PROPERTIES.items():
            scores = {name: prop.estimate(result) for name, result in self.noises.items()}
            scores = {name: s for name, s in scores.items() if not math.isnan(s.mean)}
            if len(scores) > 1 and key != "reproducible":
                best = min(scores, key=lambda name: scores[name].mean)
                tied = [name for name in scores if name != best and not analysis.separated(scores[best], scores[name])]
                ties = f", tied within uncertainty with {', '.join(tied)}" if tied else ""
                lines.append(f"Best {prop.label} ({prop.ideal}): {best} ({_mean_std(scores[best])}){ties}.")
        return lines

    def as_dict(self) -> dict[str, Any]:
        """The settings, the table's before and after, every noise's results and the findings, as plain JSON.

        Each noise has ``properties`` (mean, std, standard error and per-seed values of every score of
        :data:`PROPERTIES`), ``seeds``, and ``first_seed`` (every number of the first seed's analysis).
        """
        return {
            "stabnoise_version": __version__,
            "settings": self.settings,
            "table": None
            if self.before is None
            else {"before": self.before.as_dict(), "after": None if self.after is None else self.after.as_dict()},
            "noises": {name: _noise_dict(result) for name, result in self.noises.items()},
            "findings": self.findings(),
        }


def _noise_dict(result: analysis.SeededAnalysis) -> dict[str, Any]:
    return {
        "seeds": result.seeds,
        "seeded": result.seeded,
        "sampling": result.first.setup.sampling,  # type: ignore[union-attr]  # set for every noise analysed
        "properties": {key: prop.estimate(result).as_dict() for key, prop in PROPERTIES.items()},
        "first_seed": result.first.as_dict(),
    }


def _table_verdict(old: float, new: float) -> str:
    """Measures of one table are exact: 'better' when the new one is lower, with a 5% band of 'about the same'."""
    scale = max(abs(old), abs(new))
    if scale == 0 or abs(new - old) <= 0.05 * scale:
        return "about the same"
    return "better after stabilization" if new < old else "WORSE after stabilization"


def _verdict(old: analysis.Estimate, new: analysis.Estimate) -> str:
    """'better'/'WORSE' only when the means are separated beyond twice their combined uncertainty."""
    if math.isnan(old.mean) or math.isnan(new.mean):
        return "not comparable"
    if not analysis.separated(old, new):
        return "same within uncertainty"
    return "better after stabilization" if new.mean < old.mean else "WORSE after stabilization"


def compare(
    kinds: Sequence[str] = (),
    *,
    table: TableLike = None,
    stabilized: TableLike = None,
    periodic: bool = True,
    bounds: Pair | None = None,
    seeds: int = analysis.DEFAULT_SEEDS,
    tiles: int = analysis.DEFAULT_TILES,
    size: int = analysis.DEFAULT_TILE_SIZE,
    spacing: float = analysis.DEFAULT_SPACING,
    rng: Seed = 0,
    progress: Callable[[str, int], object] | None = None,
) -> Comparison:
    """Analyse a table (before and after) and noise kinds with the same settings.

    Parameters
    ----------
    kinds : sequence of str
        Noise kinds (:data:`BASELINE_KINDS`, and the rows of :data:`TABLE_KINDS` when their tables are
        given: ``table-cellular`` over `table`, ``stabilized-cellular`` over `stabilized`, ...), each
        optionally ``KIND+MODE`` (a combinator over it, :func:`split_kind`); each is analysed by
        :func:`stabnoise.analysis.analyze_seeds`.
    table, stabilized : array_like, optional
        The table before and after stabilization (Fig. 4 and the rows over them). For a stabilized
        table compared as it is, `table` is its plain before: the uniform table of its shape, bounds and
        seed, e.g. ``np.random.default_rng(2).uniform(-1, 1, (128, 128))`` for ``default_table(2)``.
    periodic : bool
        Circular (True, tiles that wrap) or zero-padded (False, the paper's) autocorrelation for the tables.
    bounds : (float, float), optional
        Value bounds of the tables.
    seeds : int
        Independent seeds of every property's mean ± standard deviation (at least 1). A seeded kind gets
        a new table or permutation per seed; the table rows keep their one table, so for them the seeds
        only move the sampling origin (see :class:`stabnoise.analysis.SeededAnalysis`).
    tiles, size, spacing, rng
        Sampling of every noise (see :func:`stabnoise.analysis.analyze_noise`).
    progress : callable ``(str, int) -> None``, optional
        Told each analysis as it starts: the kind and the index of the seed (from 0).

    Returns
    -------
    Comparison

    Notes
    -----
    A comparison of more than :data:`MAX_SAMPLES` noise samples is refused before any work
    (:func:`check_work`).
    """
    kinds = _kind_list(kinds)
    check_kinds(kinds)
    if not kinds and table is None:
        raise InputError("nothing to analyse: give a table and/or noise kinds")
    periodic = check_periodic(periodic)
    if bounds is not None:
        bounds = check_bounds(bounds, within=MAX_VALUE)
    spacing = check_spacing(spacing)  # also without kinds: the settings record it
    if progress is not None and not callable(progress):
        raise TypeError(f"progress must be a callable (kind, seed index) -> None, or None; got {describe(progress)}")
    seed = analysis.root_seed(rng)  # one seed for every kind, recorded in the settings
    tables = {"table": table, "stabilized": stabilized}
    check_work(
        kinds, table=table, stabilized=stabilized, bounds=bounds, seeds=seeds, tiles=tiles, size=size, spacing=spacing
    )
    seeds = check_count(seeds, name="seeds", maximum=MAX_SAMPLES)  # without kinds too: a seed is work
    before, after = (
        None if source is None else _analyze_table(source, role, periodic, bounds) for role, source in tables.items()
    )
    noises = {}
    for kind in kinds:
        make, seeded = noise_factory(kind, table=_source(kind, tables), bounds=bounds)
        told = (lambda index, kind=kind: progress(kind, index)) if progress else None
        noises[kind] = analysis.analyze_seeds(
            make,
            seeds=seeds,
            name=kind,
            tiles=tiles,
            size=size,
            spacing=spacing,
            rng=seed,
            seeded=seeded,
            progress=told,
        )
    shape = None if table is None else list(as_table(table).shape)
    settings = {
        "kinds": kinds,
        "periodic": periodic,
        "seeds": seeds,
        "tiles": tiles,
        "size": size,
        "spacing": spacing,
        "seed": seed,
        "table_shape": shape,
    }
    return Comparison(before=before, after=after, noises=noises, settings=settings)


def _analyze_table(table: TableLike, role: str, periodic: bool, bounds: Pair | None) -> analysis.TableAnalysis:
    """:func:`stabnoise.analysis.analyze_table` of the table `role` (table or stabilized); a refusal names it."""
    try:
        return analysis.analyze_table(table, periodic=periodic, bounds=bounds)
    except InputError as error:
        if role in str(error):
            raise
        raise InputError(f"{role}: {error}") from None


def _kind_list(kinds: object) -> list[str]:
    """`kinds` (a sequence of names) as a list without repeats; text alone and other items are refused."""
    if not isinstance(kinds, (list, tuple, np.ndarray)) or (isinstance(kinds, np.ndarray) and kinds.ndim != 1):
        raise TypeError(f"kinds must be a sequence of noise kind names, e.g. ['value']; got {describe(kinds)}")
    for kind in kinds:
        if not isinstance(kind, str):
            raise TypeError(f"kinds must hold noise kind names (text); got {describe(kind)} in {describe(kinds)}")
    return list(dict.fromkeys(str(kind) for kind in kinds))


def _markdown(comparison: Comparison, figures: Mapping[str, str]) -> str:
    lines = [
        "# Noise analysis",
        "",
        f"stabnoise {__version__}; settings: " + ", ".join(f"{k} = {v}" for k, v in comparison.settings.items()),
        "",
    ]
    if comparison.before is not None:
        lines += [
            "## The table",
            "",
            "| | CS | AC | BL | marked offsets (chance) | energy below 1/4 |",
            "|---|---:|---:|---:|---:|---:|",
        ]
        for label, result in (("before", comparison.before), ("after", comparison.after)):
            if result is not None:
                m = result.measures
                lines.append(
                    f"| {label} | {m.cs:.4g} | {m.ac:.4g} | {m.bl:.4g} | {result.marked_count} "
                    f"({result.expected_white_marks:.0f}) | {result.low_frequency_fraction:.1%} |"
                )
        lines.append("")
    if comparison.noises:
        lines += [
            "## Noise kinds",
            "",
            "| kind | " + " | ".join(p.label for p in PROPERTIES.values()) + " | variance |",
            "|---" * (len(PROPERTIES) + 2) + "|",
        ]
        for name, seeded in comparison.noises.items():
            cells = [prop.text(seeded) for prop in PROPERTIES.values()]
            variance = _mean_std(seeded.estimate(lambda n: n.amplitude.variance))
            lines.append(f"| {name} | " + " | ".join(cells) + f" | {variance} |")
        lines += [
            "",
            f"Every cell is the mean ± standard deviation over {comparison.settings['seeds']} seeds of a "
            "score where lower is better (in brackets: more about the first seed). Sampling: "
            + "; ".join(f"{name} {_sampling(result)}" for name, result in comparison.noises.items())
            + ".",
            "",
            "Ideal: " + "; ".join(f"{p.label}: {p.ideal}" for p in PROPERTIES.values()) + ".",
            "",
        ]
    lines += ["## What the numbers show", ""] + [f"- {line}" for line in comparison.findings()] + [""]
    for title, name in figures.items():
        lines += [f"## {title}", "", f"![{title}]({name})", ""]
    return "\n".join(lines)


def _sampling(result: analysis.SeededAnalysis) -> str:
    setup: analysis.AnalysisSetup = result.first.setup  # type: ignore[assignment]  # set for every noise analysed
    if setup.sampling == "period":
        return f"one whole period ({setup.size}² samples, no window)"
    return f"{setup.tiles} Hann-windowed tiles of {setup.size}²"


def prepare_output_dir(output_dir: str | os.PathLike[str], *, overwrite: bool = False) -> Path:
    """Create `output_dir` if needed and refuse one holding a report already (unless `overwrite`).

    Call it before long work so that a bad folder fails at once.
    """
    if not isinstance(output_dir, (str, os.PathLike)):
        raise TypeError(f"output_dir must be a folder name (a str or os.PathLike); got {describe(output_dir)}")
    overwrite = check_flag(overwrite, name="overwrite")
    folder = Path(output_dir)
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise InputError(f"output-dir {str(folder)!r} cannot be created: {error.strerror or error}") from error
    if not overwrite and (folder / "report.json").exists():
        raise InputError(f"output-dir {str(folder)!r} already holds a report; pass --overwrite to replace it")
    return folder


def write_report(
    comparison: Comparison, output_dir: str | os.PathLike[str], *, overwrite: bool = False, figures: bool = True
) -> dict[str, Path]:
    """Write ``report.json``, ``report.md``, the figures and ``spectra.npz`` into `output_dir`.

    The folder is created if needed. Existing outputs are refused unless `overwrite`. The files are one
    all-or-nothing group (:func:`stabnoise.io.files.atomic_write_group`): if any of them cannot be
    written (a full disk), none appears and existing ones are left as they were. ``report.json`` holds
    no wall time, so the same comparison gives the same bytes. Returns the paths written, by name.
    """
    if not isinstance(comparison, Comparison):
        raise TypeError(f"comparison must be a Comparison (as compare returns); got {describe(comparison)}")
    figures = check_flag(figures, name="figures")
    folder = prepare_output_dir(output_dir, overwrite=overwrite)
    drawn = {}
    if figures:
        from . import figures as draw

        if comparison.before is not None and comparison.after is not None:
            drawn["Fig. 4: the table before and after stabilization"] = "figure4.png"
        if comparison.noises:
            drawn.update(
                {
                    "Sample tiles": "samples.png",
                    "Averaged power spectra": "spectra.png",
                    "Radially averaged power": "radial.png",
                    "Amplitude histograms": "histograms.png",
                }
            )
    names = ["report.json", "report.md", *(["spectra.npz"] if comparison.noises else []), *drawn.values()]
    results = [result.first for result in comparison.noises.values()]
    with atomic_write_group([folder / name for name in names], overwrite=overwrite) as temporaries:
        temporary = dict(zip(names, temporaries))
        for name in drawn.values():
            if name == "figure4.png":
                figure = draw.figure4(comparison.before, comparison.after)
            else:
                figure = {
                    "samples.png": draw.samples_figure,
                    "spectra.png": draw.spectra_figure,
                    "radial.png": draw.radial_figure,
                    "histograms.png": draw.histogram_figure,
                }[name](results)
            draw.write_png(figure, temporary[name])  # type: ignore[arg-type]  # without a path: a Figure
        if comparison.noises:
            with open(temporary["spectra.npz"], "wb") as stream:
                # (no kind is named as savez's own keyword allow_pickle)
                np.savez(
                    stream,
                    **{
                        name.replace("-", "_"): r.first.spectrum.power  # type: ignore[arg-type]
                        for name, r in comparison.noises.items()
                    },
                )
        temporary["report.json"].write_text(
            json.dumps(comparison.as_dict(), indent=1, allow_nan=True), encoding="utf-8"
        )
        temporary["report.md"].write_text(_markdown(comparison, drawn), encoding="utf-8")
    return {name: folder / name for name in names}
