"""The report's files: ``report.json``, ``report.md``, the figures and ``spectra.npz``, written as one group.

:func:`write_report` writes a :class:`~stabnoise.report.Comparison` into a folder, all files or none;
:func:`prepare_output_dir` checks the folder before long work.
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from .. import analysis
from .._validation import InputError, check_flag, describe
from .._version import __version__
from ..io.files import atomic_write_group
from ._comparison import Comparison
from ._properties import PROPERTIES, _mean_std

__all__ = ["prepare_output_dir", "write_report"]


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
        from .. import figures as draw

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
