"""Comparison reports: analyse noise kinds side by side and write ``report.json``, ``report.md`` and figures.

:func:`compare` measures a table (before and after stabilization) and any number of noise kinds with
:mod:`stabnoise.analysis`; :func:`write_report` writes what it found into a folder:

- ``report.json`` — every number;
- ``report.md`` — one row per noise kind, one column per property of the paper's section 1, what the
  numbers say (including where stabilized noise is *not* better), and the figures embedded;
- ``figure4.png``, ``spectra.png``, ``radial.png``, ``histograms.png``, ``samples.png``;
- ``spectra.npz`` — the averaged power spectra, one array per kind.
"""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import numpy as np

from . import analysis
from ._validation import InputError, as_table
from ._version import __version__
from .io.files import atomic_write
from .noise.registry import KINDS, make_noise, table_noise

__all__ = [
    "BASELINE_KINDS", "PROPERTIES", "Comparison", "compare", "noise_factory", "prepare_output_dir", "write_report",
]

#: Noise kinds that need no table (:data:`stabnoise.noise.KINDS`), with what they are.
BASELINE_KINDS = {name: kind.description for name, kind in KINDS.items()}
#: Rows made from the user's table and its stabilized version: the registry's table kind
#: (:data:`stabnoise.noise.TABLE_KINDS`) and the table it is fed with.
TABLE_ROWS = {
    "table": ("table", "table"),
    "stabilized": ("table", "stabilized"),
    "table-gradient": ("table-gradient", "table"),
    "stabilized-gradient": ("table-gradient", "stabilized"),
}
#: What each table row is.
TABLE_KINDS = {
    "table": "quadratic B-spline of the given table",
    "stabilized": "the given table, stabilized",
    "table-gradient": "gradient noise with lattice gradient angles from the given 2D table",
    "stabilized-gradient": "gradient noise with lattice gradient angles from the stabilized table",
}
#: Pairs compared in the findings: before and after stabilization, for each mechanism.
STABILIZED_PAIRS = (("table", "stabilized", "Noise"), ("table-gradient", "stabilized-gradient", "Gradient noise"))

#: Table side of the seeded baselines.
BASELINE_TABLE_SIZE = 128


@dataclasses.dataclass(frozen=True)
class Property:
    """One column of the comparison: where its number lives, how to print it and which way is better."""

    label: str
    ideal: str
    number: object  # NoiseAnalysis -> float (the score compared; lower is better)
    text: object  # NoiseAnalysis -> str


def _periodicity_text(n):
    p = n.periodicity
    return f"{p.peak:.3f} at {tuple(p.peak_lag)} ({p.peak_over_level:.1f}× 3σ)"


#: The properties of the paper's section 1, each scored so that lower is better.
PROPERTIES = {
    "reproducible": Property(
        "reproducible", "same seed, same bytes",
        lambda n: 0.0 if n.reproducibility.same_seed_identical else 1.0,
        lambda n: "yes" if n.reproducibility.same_seed_identical else "NO",
    ),
    "bounded": Property(
        "bounded", "no sample outside the documented range",
        lambda n: n.amplitude.outside_range_fraction if n.amplitude.range else math.nan,
        lambda n: (f"{n.amplitude.outside_range_fraction:.2%} out, uses {n.amplitude.range_used:.0%}"
                   if n.amplitude.range else "no range declared"),
    ),
    "band_limited": Property(
        "band-limited", "no energy outside the octave [1/4, 1/2]",
        lambda n: n.band.outside,
        lambda n: f"{n.band.outside:.1%} outside ({n.band.below:.1%} below)",
    ),
    "non_periodic": Property(
        "non-periodic", "no autocorrelation peak beyond the 3σ level",
        lambda n: n.periodicity.peak_over_level, _periodicity_text,
    ),
    "stationary": Property(
        "stationary", "equal local variance everywhere",
        lambda n: n.stationarity.local_variance_cv,
        lambda n: f"CV {n.stationarity.local_variance_cv:.3f}",
    ),
    "isotropic": Property(
        "isotropic", "equal power in every direction",
        lambda n: n.anisotropy.value, lambda n: f"{n.anisotropy.value:.3f}",
    ),
    "lattice": Property(
        "lattice-free", "lattice points like any other (std ratio 1, axis energy 1)",
        lambda n: abs(math.log(max(n.lattice.lattice_std_ratio, 1e-12)))
        + abs(math.log(max(n.lattice.axis_energy_ratio, 1e-12))),
        lambda n: f"std {n.lattice.lattice_std_ratio:.2f}, axes {n.lattice.axis_energy_ratio:.2f}",
    ),
}


def noise_factory(kind: str, *, table=None, bounds=None):
    """A ``seed -> noise`` builder for a kind, and whether the noise depends on the seed.

    Parameters
    ----------
    kind : str
        One of :data:`BASELINE_KINDS` (2D, a 128 x 128 table for the table-based ones), or a table
        kind of :data:`stabnoise.noise.TABLE_KINDS` with `table` given.
    table : ndarray, optional
        The table of a table kind.
    bounds : (float, float), optional
        Its value bounds (default: declared, else (-1, 1)).

    Returns
    -------
    (callable, bool)
    """
    if kind in KINDS:
        return (lambda seed: make_noise(kind, dim=2, rng=seed)), True
    if table is None:
        choices = ", ".join(map(repr, [*BASELINE_KINDS, *TABLE_KINDS]))
        raise InputError(f"unknown noise kind {kind!r}; choose from {choices}")
    fixed = table_noise(kind, table, bounds=bounds)
    return (lambda seed: fixed), False


@dataclasses.dataclass(frozen=True)
class Comparison:
    """What :func:`compare` measured: the table before/after (if any) and every noise kind."""

    before: analysis.TableAnalysis | None
    after: analysis.TableAnalysis | None
    noises: dict
    settings: dict

    def findings(self) -> list[str]:
        """Plain sentences on what the numbers show, stabilized against unstabilized first."""
        lines = []
        if self.before is not None and self.after is not None:
            b, a = self.before, self.after
            for label, old, new in (
                ("CS", b.measures.cs, a.measures.cs), ("AC", b.measures.ac, a.measures.ac),
                ("BL", b.measures.bl, a.measures.bl), ("marked periodic offsets", b.marked_count, a.marked_count),
                ("energy below half Nyquist", b.low_frequency_fraction, a.low_frequency_fraction),
            ):
                lines.append(f"Table {label}: {old:.4g} before, {new:.4g} after — {_verdict(old, new)}.")
        for plain, stabilized, mechanism in STABILIZED_PAIRS:
            if plain in self.noises and stabilized in self.noises:
                old, new = self.noises[plain], self.noises[stabilized]
                for prop in PROPERTIES.values():
                    verdict = _verdict(prop.number(old), prop.number(new))
                    lines.append(
                        f"{mechanism} {prop.label}: stabilized {prop.text(new)} vs table {prop.text(old)} — {verdict}."
                    )
        for key, prop in PROPERTIES.items():
            scores = {name: prop.number(result) for name, result in self.noises.items()}
            scores = {name: s for name, s in scores.items() if not math.isnan(s)}
            if len(scores) > 1 and key != "reproducible":
                best = min(scores, key=scores.get)
                lines.append(f"Best {prop.label} ({prop.ideal}): {best}.")
        return lines

    def as_dict(self) -> dict:
        """The settings, the table's before and after, every noise's results and the findings, as plain JSON."""
        return {
            "stabnoise_version": __version__,
            "settings": self.settings,
            "table": None if self.before is None else {
                "before": self.before.as_dict(), "after": None if self.after is None else self.after.as_dict()},
            "noises": {name: result.as_dict() for name, result in self.noises.items()},
            "findings": self.findings(),
        }


def _verdict(old: float, new: float) -> str:
    """'better' when the new score is lower, with a 5% band of 'about the same'."""
    if math.isnan(old) or math.isnan(new):
        return "not comparable"
    scale = max(abs(old), abs(new))
    if scale == 0 or abs(new - old) <= 0.05 * scale:
        return "about the same"
    return "better after stabilization" if new < old else "WORSE after stabilization"


def compare(kinds=(), *, table=None, stabilized=None, periodic: bool = True, bounds=None,
            tiles: int = analysis.DEFAULT_TILES, size: int = analysis.DEFAULT_TILE_SIZE,
            spacing: float = analysis.DEFAULT_SPACING, rng=0, progress=None) -> Comparison:
    """Analyse a table (before and after) and noise kinds with the same settings.

    Parameters
    ----------
    kinds : sequence of str
        Noise kinds (:data:`BASELINE_KINDS`, and ``"table"``/``"stabilized"`` when those tables are
        given); each is analysed by :func:`stabnoise.analysis.analyze_noise`.
    table, stabilized : array_like, optional
        The table before and after stabilization (Fig. 4 and the ``table``/``stabilized`` rows).
    periodic : bool
        Circular (True, tiles that wrap) or zero-padded (False, the paper's) autocorrelation for the tables.
    bounds : (float, float), optional
        Value bounds of the tables.
    tiles, size, spacing, rng
        Sampling of every noise (see :func:`stabnoise.analysis.analyze_noise`).
    progress : callable ``str -> None``, optional
        Told the name of each step as it starts.

    Returns
    -------
    Comparison
    """
    kinds = list(dict.fromkeys(kinds))
    for kind in kinds:  # fail before any long work: unknown kinds, or kinds this version lacks
        if kind not in TABLE_ROWS:
            noise_factory(kind)
    if not kinds and table is None:
        raise InputError("nothing to analyse: give a table and/or noise kinds")
    seed = analysis.root_seed(rng)  # one seed for every kind, recorded in the settings
    tables = {"table": table, "stabilized": stabilized}
    before = after = None
    if table is not None:
        before = analysis.analyze_table(table, periodic=periodic, bounds=bounds)
    if stabilized is not None:
        after = analysis.analyze_table(stabilized, periodic=periodic, bounds=bounds)
    noises = {}
    for kind in kinds:
        if progress:
            progress(kind)
        registry_kind, role = TABLE_ROWS.get(kind, (kind, None))
        source = tables.get(role)
        if role is not None and source is None:
            raise InputError(f"noise kind {kind!r} needs {'a TABLE' if role == 'table' else 'a stabilized table'}")
        if source is not None:
            ndim = as_table(getattr(source, "table", source)).ndim
            if ndim == 1:
                raise InputError(f"noise kind {kind!r}: a 1D table makes 1D noise; noise analysis needs 2D or 3D")
            if registry_kind == "table-gradient" and ndim != 2:
                raise InputError(f"noise kind {kind!r} needs a 2D table; got {ndim} dimensions")
        make, seeded = noise_factory(registry_kind, table=source, bounds=bounds)
        noises[kind] = analysis.analyze_noise(make, name=kind, tiles=tiles, size=size, spacing=spacing,
                                              rng=seed, seeded=seeded)
    settings = {"kinds": kinds, "periodic": bool(periodic), "tiles": tiles, "size": size, "spacing": spacing,
                "seed": seed, "table_shape": None if table is None else list(np.shape(table))}
    return Comparison(before=before, after=after, noises=noises, settings=settings)


def _markdown(comparison: Comparison, figures: dict) -> str:
    lines = ["# Noise analysis", "", f"stabnoise {__version__}; settings: "
             + ", ".join(f"{k} = {v}" for k, v in comparison.settings.items()), ""]
    if comparison.before is not None:
        lines += ["## The table", "", "| | CS | AC | BL | marked offsets (chance) | energy below 1/4 |",
                  "|---|---:|---:|---:|---:|---:|"]
        for label, result in (("before", comparison.before), ("after", comparison.after)):
            if result is not None:
                m = result.measures
                lines.append(f"| {label} | {m.cs:.4g} | {m.ac:.4g} | {m.bl:.4g} | {result.marked_count} "
                             f"({result.expected_white_marks:.0f}) | {result.low_frequency_fraction:.1%} |")
        lines.append("")
    if comparison.noises:
        lines += ["## Noise kinds", "", "| kind | " + " | ".join(p.label for p in PROPERTIES.values())
                  + " | variance |", "|---" * (len(PROPERTIES) + 2) + "|"]
        for name, result in comparison.noises.items():
            cells = [prop.text(result) for prop in PROPERTIES.values()]
            lines.append(f"| {name} | " + " | ".join(cells) + f" | {result.amplitude.variance:.4g} |")
        lines += ["", "Ideal: " + "; ".join(f"{p.label}: {p.ideal}" for p in PROPERTIES.values()) + ".", ""]
    lines += ["## What the numbers show", ""] + [f"- {line}" for line in comparison.findings()] + [""]
    for title, name in figures.items():
        lines += [f"## {title}", "", f"![{title}]({name})", ""]
    return "\n".join(lines)


def _write_text(path: Path, text: str, overwrite: bool) -> None:
    with atomic_write(path, overwrite=overwrite) as temporary:
        temporary.write_text(text, encoding="utf-8")


def prepare_output_dir(output_dir, *, overwrite: bool = False) -> Path:
    """Create `output_dir` if needed and refuse one holding a report already (unless `overwrite`).

    Call it before long work so that a bad folder fails at once.
    """
    folder = Path(output_dir)
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise InputError(f"output-dir {str(folder)!r} cannot be created: {error.strerror or error}") from error
    if not overwrite and (folder / "report.json").exists():
        raise InputError(f"output-dir {str(folder)!r} already holds a report; pass --overwrite to replace it")
    return folder


def write_report(comparison: Comparison, output_dir, *, overwrite: bool = False, figures: bool = True) -> dict:
    """Write ``report.json``, ``report.md``, the figures and ``spectra.npz`` into `output_dir`.

    The folder is created if needed. Existing outputs are refused unless `overwrite`; every file is
    written atomically. Returns the paths written, by name.
    """
    folder = prepare_output_dir(output_dir, overwrite=overwrite)
    names = ["report.json", "report.md"]
    drawn = {}
    if figures:
        from . import figures as draw

        if comparison.before is not None and comparison.after is not None:
            drawn["Fig. 4: the table before and after stabilization"] = "figure4.png"
        if comparison.noises:
            drawn.update({"Sample tiles": "samples.png", "Averaged power spectra": "spectra.png",
                          "Radially averaged power": "radial.png", "Amplitude histograms": "histograms.png"})
    if comparison.noises:
        names.append("spectra.npz")
    names += list(drawn.values())
    if not overwrite:
        existing = [name for name in names if (folder / name).exists()]
        if existing:
            raise InputError(f"output-dir {str(folder)!r} already holds {', '.join(existing)}; pass --overwrite")
    written = {}
    results = list(comparison.noises.values())
    for name in drawn.values():
        path = folder / name
        if name == "figure4.png":
            draw.figure4(comparison.before, comparison.after, path, overwrite=overwrite)
        else:
            {"samples.png": draw.samples_figure, "spectra.png": draw.spectra_figure,
             "radial.png": draw.radial_figure, "histograms.png": draw.histogram_figure}[name](
                results, path, overwrite=overwrite)
        written[name] = path
    if comparison.noises:
        path = folder / "spectra.npz"
        with atomic_write(path, overwrite=overwrite) as temporary:
            with open(temporary, "wb") as stream:
                np.savez(stream, **{name.replace("-", "_"): r.spectrum.power for name, r in comparison.noises.items()})
        written["spectra.npz"] = path
    _write_text(folder / "report.json", json.dumps(comparison.as_dict(), indent=1, allow_nan=True), overwrite)
    _write_text(folder / "report.md", _markdown(comparison, drawn), overwrite)
    written["report.json"], written["report.md"] = folder / "report.json", folder / "report.md"
    return written
