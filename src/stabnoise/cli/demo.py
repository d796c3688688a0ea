"""``stabnoise demo``: the whole pipeline on an embedded default, in a few seconds.

Stabilizes a 2D 128x128 table from a fixed seed, prints its measures before and after beside the
paper's Table 1 (and a 1D reproduction of that table), renders noise and fBm from the plain and the
stabilized table, draws the paper's Fig. 4 and writes a README pointing at every file. The files
appear together or not at all: a run that fails part way (a full disk) leaves none of them.

Fig. 4 needs matplotlib (the ``plot`` extra): without it the demo refuses before writing anything
unless ``--no-figures`` is given, as ``stabnoise analyze`` does.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import click
import numpy as np

from .._stabilize import stabilize
from .._validation import InputError
from ..io.files import atomic_write_group, check_path_text
from ..io.images import save_png16, to_uint16
from ..io.tables import save_table
from ..noise import FractalNoise, TableNoise
from .options import ProgressBar, overwrite_option, require_extra
from .stabilize import results_table

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

#: The paper's Table 1 (1D tables of 128 values, mean of 100): before, and after the composite run.
PAPER_TABLE1 = {"before": (102.5153, 12.2456, 5.7672), "after": (25.0466, 4.6672, 0.0)}
DEMO_SEED = 2007
TABLE1_SEEDS = range(10)
IMAGE_SIZE = (512, 512)
FILES = {
    "plain.npy": 'the plain uniform random table (the paper\'s "before")',
    "stabilized.npz": "the stabilized table with its metadata (seed, weights, measures before and after)",
    "noise-plain.png": "quadratic B-spline noise of the plain table (one period, tiles seamlessly)",
    "noise-stabilized.png": "the same noise of the stabilized table",
    "fbm-plain.png": "fBm (6 octaves, lacunarity 2, gain 1/2) of the plain table",
    "fbm-stabilized.png": "the same fBm of the stabilized table",
    "figure4.png": "the paper's Fig. 4: autocorrelation over all offsets (unstable offsets marked) and energy "
    "spectrum, before and after",
}


def _table1_lines() -> list[str]:
    """Reproduce Table 1's composite row with the paper's setting and weights, next to the paper."""
    rows = [stabilize((128,), rng=seed, preset="paper") for seed in TABLE1_SEEDS]
    before = np.mean([[r.before.cs, r.before.ac, r.before.bl] for r in rows], axis=0)
    after = np.mean([[r.after.cs, r.after.ac, r.after.bl] for r in rows], axis=0)
    seconds = np.mean([r.elapsed for r in rows])
    lines = [
        f"Table 1 setting (1D, 128 values in [-0.5, 0.5], aperiodic AC, weights 0.1, 1, 2), "
        f"mean of {len(rows)} tables:",
        f"{'':<6}{'paper before':>14}{'paper after':>14}{'ours before':>14}{'ours after':>14}",
    ]
    for i, label in enumerate(("CS", "AC", "BL")):
        lines.append(
            f"{label:<6}{PAPER_TABLE1['before'][i]:>14.4f}{PAPER_TABLE1['after'][i]:>14.4f}{before[i]:>14.4f}{after[i]:>14.4f}"
        )
    lines.append(f"time per table: paper 12 s (2007 Core2), ours {seconds:.3f} s")
    return lines


def _render(table: ArrayLike, bounds: tuple[float, float], name: str, into: dict) -> None:
    """Write the noise and fBm images of `table` to their temporary files in `into` (output name → path)."""
    noise = TableNoise(table, bounds=bounds)
    fractal = FractalNoise(noise, mode="fbm")
    for kind, source in (("noise", noise), ("fbm", fractal)):
        values = source.grid(IMAGE_SIZE)
        text = {"stabnoise": f"{kind} of the {name} table", "range": f"{source.range[0]:.6g},{source.range[1]:.6g}"}
        save_png16(into[f"{kind}-{name}.png"], to_uint16(values, source.range), text)


@click.command("demo")
@click.option(
    "--output-dir",
    default="demo",
    show_default=True,
    type=click.Path(file_okay=False),
    help="Folder for the tables, images and figure.",
)
@click.option("--no-figures", is_flag=True, help="Skip figure4.png (no matplotlib needed).")
@overwrite_option("Replace the files of an earlier demo in the folder.")
def command(output_dir: str, no_figures: bool, overwrite: bool) -> None:
    """Stabilize a 2D table, compare with the paper's Table 1, render noise and draw Fig. 4."""
    if not no_figures:
        require_extra("matplotlib", extra="plot", needed_for="drawing Fig. 4", instead="pass --no-figures")
    folder = Path(check_path_text(output_dir, "--output-dir"))
    if folder.resolve().exists() and not folder.resolve().is_dir():  # before mkdir creates any folder on the way
        raise InputError(f"--output-dir {output_dir!r} is a file, not a folder")
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise InputError(f"--output-dir {output_dir!r} cannot be created: {error.strerror or error}") from error
    existing = [name for name in (*FILES, "README.md") if (folder / name).exists()]
    if existing and not overwrite:
        raise InputError(
            f"--output-dir {output_dir!r} already holds {', '.join(existing)}; pass --overwrite to replace them"
        )

    plain = np.random.default_rng(DEMO_SEED).uniform(-1.0, 1.0, (128, 128))
    click.echo(f"Stabilizing a 128x128 table (seed {DEMO_SEED}, default method and preset) ...")
    progress = ProgressBar(enabled=True)
    try:
        result = stabilize(plain, callback=progress)
    finally:
        progress.close()
    click.echo(f"{result.nit} iterations in {result.elapsed:.2f} s: {result.message}")
    click.echo(results_table(result))
    click.echo("")
    for line in _table1_lines():
        click.echo(line)

    written = [name for name in FILES if name != "figure4.png" or not no_figures]
    readme = [
        "# stabnoise demo",
        "",
        f"A 128x128 table of uniform random values in [-1, 1] (seed {DEMO_SEED}), stabilized with the default",
        "method and preset, and the noise built on both. Regenerate with `stabnoise demo --overwrite`.",
        "",
        "| measure | before | after | after/before |",
        "|---|---:|---:|---:|",
        *(
            f"| {label} | {getattr(result.before, key):.6g} | {getattr(result.after, key):.6g} | "
            f"{getattr(result.after, key) / getattr(result.before, key):.3g} |"
            for label, key in (("CS", "cs"), ("AC (periodic)", "ac"), ("BL", "bl"))
        ),
        "",
        "Files:",
        "",
        *(f"- [`{name}`]({name}): {FILES[name]}" for name in written),
        "",
    ]
    names = [*written, "README.md"]
    # every file or none: a run that fails part way (a full disk, say) leaves the folder as it was
    with atomic_write_group([folder / name for name in names], overwrite=overwrite) as temporaries:
        into = dict(zip(names, temporaries))
        save_table(into["plain.npy"], plain, overwrite=True)
        save_table(into["stabilized.npz"], result.table, {**result.metadata, "seed": DEMO_SEED}, overwrite=True)
        _render(plain, (-1.0, 1.0), "plain", into)
        _render(result.table, (-1.0, 1.0), "stabilized", into)
        if not no_figures:
            from .. import figures

            figures.figure4(plain, result.table, into["figure4.png"], periodic=True, bounds=(-1.0, 1.0), overwrite=True)
        into["README.md"].write_text("\n".join(readme), encoding="utf-8")
    click.echo(f"\nWrote {', '.join(written)} and README.md to {folder}/")
