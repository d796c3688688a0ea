"""``stabnoise analyze``: measure a table and noise kinds side by side and write a report folder.

Before any work it refuses figures without matplotlib (the ``plot`` extra) and sampling whose
estimated memory exceeds what the machine has available.
"""

from __future__ import annotations

import click

from .. import analysis
from ..defaults import open_table
from ..noise import fastnoiselite
from ..noise.registry import FRACTAL_MODES
from ..report import BASELINE_KINDS, TABLE_KINDS, check_kinds, compare, prepare_output_dir, split_kind, write_report
from .options import FLOAT64_BYTES, POINTWISE_VALUES_PER_SAMPLE, bounds_option, check_memory, require_extra

#: Float64 values held per sample of all tiles at once (measured as the growth of peak RSS with 16
#: tiles of 512x512): the tiles, their tapered copy, the complex FFT and the averaged spectrum.
SPECTRUM_VALUES_PER_SAMPLE = 5


def parse_kinds(ctx, param, value):
    """``value,wavelet,perlin+ridged,...`` → a list of known kind names, each optionally +MODE (case-insensitive)."""
    if value is None:
        return None
    kinds = [part.strip().lower() for part in value.split(",") if part.strip()]
    known = [*BASELINE_KINDS, *TABLE_KINDS]
    unknown = [kind for kind in kinds if split_kind(kind)[0] not in known]
    if unknown or not kinds:
        raise click.BadParameter(
            f"unknown noise kind(s) {', '.join(map(repr, unknown)) or 'none given'}; choose from {', '.join(known)}"
            " (each optionally +MODE)",
            param=param,
        )
    modes = [kind for kind in kinds if split_kind(kind)[1] not in (None, *FRACTAL_MODES)]
    if modes:
        raise click.BadParameter(
            f"unknown mode in {', '.join(map(repr, modes))}; KIND+MODE takes a MODE from {', '.join(FRACTAL_MODES)}",
            param=param,
        )
    return kinds


def _default_kinds(echo) -> list[str]:
    """Every kind that needs no table; FastNoiseLite's only when its package is installed."""
    if fastnoiselite.available():
        return list(BASELINE_KINDS)
    left_out = [kind for kind in BASELINE_KINDS if kind in fastnoiselite.FASTNOISELITE_KINDS]
    echo(f'note: {", ".join(left_out)} left out: pip install "stabnoise[{fastnoiselite.EXTRA}]" to compare them')
    return [kind for kind in BASELINE_KINDS if kind not in left_out]


def _stabilized(table, stabilized_path, periodic, bounds, seed, echo):
    """Return the 'after' table: from a file, else the stabilizer run on TABLE."""
    if stabilized_path is not None:
        return open_table(stabilized_path).table
    try:
        from ..stabilize import stabilize
    except ImportError:
        echo("note: this version has no stabilizer; give --stabilized FILE for the 'after' table")
        return None
    echo("stabilizing the table ...")
    return stabilize(table.table, bounds=bounds or table.bounds, periodic=periodic, rng=seed).table


@click.command("analyze")
@click.argument("table", required=False, type=click.Path(dir_okay=False))
@click.option("--compare", "kinds", callback=parse_kinds, metavar="KINDS",
              help=f"Comma-separated noise kinds to compare: {', '.join(BASELINE_KINDS)}"
                   " (default: all of them when no TABLE is given); KIND+MODE compares a combinator over it with its "
                   f"default settings, MODE one of {', '.join(FRACTAL_MODES)} (e.g. value+ridged, table+warp).")
@click.option("--stabilized", "stabilized_path", type=click.Path(dir_okay=False),
              help="The stabilized version of TABLE (default: stabilize TABLE now).")
@click.option("--output-dir", "-o", required=True, type=click.Path(file_okay=False),
              help="Folder for report.json, report.md, spectra.npz and the PNG figures (created if needed).")
@click.option("--seeds", default=analysis.DEFAULT_SEEDS, show_default=True, type=click.IntRange(min=1),
              help="Independent seeds of every property's mean ± standard deviation.")
@click.option("--tiles", default=analysis.DEFAULT_TILES, show_default=True, type=click.IntRange(min=1),
              help="Independent tiles averaged per spectrum of a noise not measured over one whole period.")
@click.option("--size", default=analysis.DEFAULT_TILE_SIZE, show_default=True, type=click.IntRange(min=8),
              help="Samples per side of each tile.")
@click.option("--seed", default=0, show_default=True, type=click.IntRange(min=0), help="Seed of every sample.")
@click.option("--periodic/--aperiodic", default=True, show_default=True,
              help="Circular autocorrelation (tiles that wrap) or the paper's zero-padded one, for the tables.")
@bounds_option
@click.option("--no-figures", is_flag=True, help="Write the numbers only.")
@click.option("--overwrite", is_flag=True, help="Replace existing report files.")
def command(table, kinds, stabilized_path, output_dir, seeds, tiles, size, seed, periodic, bounds, no_figures,
            overwrite):
    """Analyse TABLE (before and after stabilization, the paper's Fig. 4) and/or noise kinds.

    Measures what the paper asks of noise — reproducible, bounded, band-limited, non-periodic,
    stationary, isotropic — over independent seeds and writes a comparison with one row per noise
    kind: every property as mean ± standard deviation, better or worse only beyond the uncertainty.
    """
    def echo(message):
        click.echo(message, err=True)

    if not no_figures:
        require_extra("matplotlib", extra="plot", needed_for="drawing the figures", instead="pass --no-figures")
    # All tiles are held together for their spectrum; one tile at a time is evaluated (point by point
    # for gradient noise).
    # A periodic noise is sampled as one whole period of at most EXACT_PERIOD_SAMPLES instead.
    samples = max(tiles * size**2, analysis.EXACT_PERIOD_SAMPLES)
    needed = (SPECTRUM_VALUES_PER_SAMPLE * samples + POINTWISE_VALUES_PER_SAMPLE * size**2) * FLOAT64_BYTES
    check_memory(needed, f"--tiles {tiles} of --size {size}x{size}")
    if kinds is not None:
        check_kinds(kinds)  # a kind whose optional package is missing fails before anything is written
    loaded = open_table(table) if table is not None else None
    prepare_output_dir(output_dir, overwrite=overwrite)
    if kinds is None:
        kinds = [] if loaded is not None else _default_kinds(echo)
    after = _stabilized(loaded, stabilized_path, periodic, bounds, seed, echo) if loaded is not None else None
    if loaded is not None and loaded.table.ndim > 1:
        own = ["table"] + (["stabilized"] if after is not None else [])
        tables = list(own)
        if loaded.table.ndim == 2:  # gradient noise fed by the same tables
            own += [f"{kind}-gradient" for kind in tables]
        own += [f"{kind}-cellular" for kind in tables]  # and cellular noise
        kinds = own + [k for k in kinds if k not in TABLE_KINDS]
    comparison = compare(
        kinds, table=None if loaded is None else loaded.table, stabilized=after, periodic=periodic,
        bounds=bounds or (None if loaded is None else loaded.bounds), seeds=seeds, tiles=tiles, size=size,
        rng=seed, progress=lambda kind: echo(f"analysing {kind} ..."),
    )
    written = write_report(comparison, output_dir, overwrite=overwrite, figures=not no_figures)
    for line in comparison.findings():
        click.echo(line)
    click.echo(f"wrote {', '.join(sorted(written))} to {output_dir}")
