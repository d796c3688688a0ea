"""``stabnoise analyze``: measure a table and noise kinds side by side and write a report folder.

Which tables are compared, one rule: TABLE (default: the shipped ``default-2d``) is the "before" and
``--stabilized FILE`` the "after"; without ``--stabilized`` a TABLE that was stabilized already (a shipped
table, or a file whose metadata says so) is the "after" as it is, against its plain "before" (the uniform
table of its shape, bounds and seed: the table its stabilization started from), and any other TABLE is
stabilized now.

Before any work it refuses figures without matplotlib (the ``plot`` extra), sampling whose estimated
memory exceeds what the machine has available, and more than :data:`stabnoise.report.MAX_SAMPLES` noise
samples; on a terminal it shows a progress bar with the time left.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable, Iterable
from typing import TYPE_CHECKING

import click

from .. import analysis
from .._validation import DEFAULT_BOUNDS, InputError, as_generator
from ..defaults import open_table
from ..noise import fastnoiselite
from ..noise.registry import FRACTAL_MODES
from ..report import (
    BASELINE_KINDS,
    MAX_SAMPLES,
    TABLE_KINDS,
    check_kinds,
    check_work,
    compare,
    prepare_output_dir,
    split_kind,
    write_report,
)
from .options import (
    FLOAT64_BYTES,
    MAX_SEED,
    POINTWISE_VALUES_PER_SAMPLE,
    autocorrelation_option,
    bounds_option,
    check_memory,
    output_option,
    overwrite_option,
    periodic_flag,
    periodic_from,
    require_extra,
    seed_option,
    size_option,
    table_argument,
)

if TYPE_CHECKING:
    import numpy as np

    from ..table import Table

#: The TABLE compared when none is given: the shipped stabilized table of the baselines' dimension.
DEFAULT_TABLE = "default-2d"

#: Float64 values held per sample of all tiles at once (measured as the growth of peak RSS with 16
#: tiles of 512x512): the tiles, their tapered copy, the complex FFT and the averaged spectrum.
SPECTRUM_VALUES_PER_SAMPLE = 5


def parse_kinds(ctx: click.Context, param: click.Parameter, value: str | None) -> list[str] | None:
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


def _default_kinds(echo: Callable[[str], None]) -> list[str]:
    """Every kind that needs no table; FastNoiseLite's only when its package is installed."""
    if fastnoiselite.available():
        return list(BASELINE_KINDS)
    left_out = [kind for kind in BASELINE_KINDS if kind in fastnoiselite.FASTNOISELITE_KINDS]
    echo(f'note: {", ".join(left_out)} left out: pip install "stabnoise[{fastnoiselite.EXTRA}]" to compare them')
    return [kind for kind in BASELINE_KINDS if kind not in left_out]


def _was_stabilized(loaded: Table) -> bool:
    """Whether a table's metadata says that the stabilizer made it (what ``stabnoise stabilize`` stores)."""
    return isinstance(loaded.metadata.get("after"), dict) and "method" in loaded.metadata


def _tables(
    table: str | None,
    loaded: Table,
    stabilized_path: str | None,
    stabilized: Table | None,
    periodic: bool,
    bounds: tuple[float, float] | None,
    seed: int,
    echo: Callable[[str], None],
) -> tuple[np.ndarray, np.ndarray, str]:
    """The tables compared, before and after stabilization, and a sentence saying what they are."""
    name = DEFAULT_TABLE if table is None else table
    shape = "x".join(map(str, loaded.values.shape))
    if stabilized is not None:
        return loaded.values, stabilized.values, f"{name} against --stabilized {stabilized_path}"
    if not _was_stabilized(loaded):
        from .._stabilize import stabilize

        echo("stabilizing the table ...")
        after = stabilize(loaded.values, bounds=bounds or loaded.bounds, periodic=periodic, rng=seed).table
        return loaded.values, after, f"{name} against {name} stabilized now (seed {seed})"
    recorded = loaded.metadata.get("seed")
    start = recorded if isinstance(recorded, int) and not isinstance(recorded, bool) else seed
    lo, hi = loaded.bounds or DEFAULT_BOUNDS  # the bounds it was stabilized in
    plain = as_generator(start).uniform(lo, hi, loaded.values.shape)  # as the stabilizer draws its start
    where = "the seed its stabilization started from" if start is recorded else "--seed: the table records none"
    given = f"{name} (the shipped stabilized table: no TABLE given)" if table is None else name
    return (
        plain,
        loaded.values,
        (
            f"{given}, stabilized already, compared as it is against its plain before: a "
            f"uniform {shape} table in [{lo:g}, {hi:g}] from seed {start} ({where})"
        ),
    )


class _Progress:
    """Told each analysis as it starts: a tqdm bar with the time left on a terminal, else a line per kind."""

    def __init__(self, kinds: Iterable[str], seeds: int, echo: Callable[[str], None]):
        # imported here: only long-running commands draw progress (tqdm's type stubs are not installed)
        from tqdm import tqdm  # type: ignore[import-untyped]

        self.kinds, self.echo, self.started = list(kinds), echo, 0
        # disable=None hides the bar when stderr is not a terminal (logs, pipes)
        self.bar = tqdm(total=len(self.kinds) * seeds, unit="analysis", delay=0.5, disable=None, leave=False)

    def __call__(self, kind: str, index: int) -> None:
        if self.started:
            self.bar.update(1)  # the analysis before this one is done
        self.started += 1
        if index == 0:
            if self.bar.disable:
                self.echo(f"analysing {kind} ({self.kinds.index(kind) + 1} of {len(self.kinds)}) ...")
            else:
                self.bar.set_description(kind)

    def close(self) -> None:
        """Remove the bar from the terminal."""
        self.bar.close()


@click.command("analyze")
@table_argument(required=False)
@click.option(
    "--compare",
    "kinds",
    callback=parse_kinds,
    metavar="KINDS",
    help=f"Comma-separated noise kinds to compare: {', '.join(BASELINE_KINDS)}"
    " (default: all of them when no TABLE is given), followed by the rows of the table before and "
    "after stabilization (table, stabilized; for a 2D table -gradient; -cellular); KIND+MODE "
    "compares a combinator over it with its default settings, MODE one of "
    f"{', '.join(FRACTAL_MODES)} (e.g. value+ridged, table+warp).",
)
@click.option(
    "--stabilized",
    "stabilized_path",
    type=click.Path(dir_okay=False),
    help="The stabilized version of TABLE. Default: TABLE itself when it was stabilized already "
    "(a shipped table, or a file whose metadata says so), against its plain before (the uniform "
    "table of its shape, bounds and seed); any other TABLE is stabilized now.",
)
@output_option(
    "Folder for report.json, report.md, spectra.npz and the PNG figures (created if needed).",
    names=("--output-dir", "-o"),
    type=click.Path(file_okay=False),
)
@click.option(
    "--seeds",
    default=analysis.DEFAULT_SEEDS,
    show_default=True,
    type=click.IntRange(min=1),
    help="Independent seeds of every property's mean ± standard deviation. A run of more than "
    f"{MAX_SAMPLES:.2g} (2**30) noise samples over all kinds and seeds, a quarter of an hour to an "
    "hour of work, is refused at once with the most seeds allowed.",
)
@click.option(
    "--tiles",
    default=analysis.DEFAULT_TILES,
    show_default=True,
    type=click.IntRange(min=1),
    help="Independent tiles averaged per spectrum of a noise not measured over one whole period.",
)
@size_option(
    "Samples per side of each tile.", default=analysis.DEFAULT_TILE_SIZE, show_default=True, type=click.IntRange(min=8)
)
@seed_option(f"Seed of every sample (0 to {MAX_SEED}).", default=0, show_default=True)
@autocorrelation_option(
    "Kind of AC of the tables: periodic, circular (tiles that wrap; the default), or aperiodic, "
    "the paper's zero-padded one."
)
@periodic_flag
@bounds_option
@click.option("--no-figures", is_flag=True, help="Write the numbers only.")
@overwrite_option("Replace existing report files.")
def command(
    table: str | None,
    kinds: list[str] | None,
    stabilized_path: str | None,
    output_dir: str,
    seeds: int,
    tiles: int,
    size: int,
    seed: int,
    autocorrelation: str | None,
    periodic: bool | None,
    bounds: tuple[float, float] | None,
    no_figures: bool,
    overwrite: bool,
) -> None:
    """Analyse TABLE before and after stabilization (the paper's Fig. 4) beside noise kinds.

    Measures what the paper asks of noise — reproducible, bounded, band-limited, non-periodic,
    stationary, isotropic — over independent seeds and writes a comparison with one row per noise
    kind: every property as mean ± standard deviation, better or worse only beyond the uncertainty.

    Without TABLE the shipped stabilized default-2d is compared. A TABLE that was stabilized already
    (a shipped table, or a stabnoise stabilize output) is not stabilized again: it is compared as it is
    against its plain before, the uniform table of its shape, bounds and seed; any other TABLE is
    stabilized now, unless --stabilized FILE gives the after. The output says which.
    """

    def echo(message: str) -> None:
        click.echo(message, err=True)

    periodic = periodic_from(autocorrelation, periodic, default=True)
    if not no_figures:
        require_extra("matplotlib", extra="plot", needed_for="drawing the figures", instead="pass --no-figures")
    # All tiles are held together for their spectrum; one tile at a time is evaluated (point by point
    # for gradient noise).
    # A periodic noise is sampled as one whole period of at most EXACT_PERIOD_SAMPLES instead.
    samples = max(tiles * size**2, analysis.EXACT_PERIOD_SAMPLES)
    needed = (SPECTRUM_VALUES_PER_SAMPLE * samples + POINTWISE_VALUES_PER_SAMPLE * size**2) * FLOAT64_BYTES
    check_memory(needed, f"--tiles {tiles} of --size {size}x{size}")
    if stabilized_path is not None and table is None:
        raise InputError(
            f"--stabilized {stabilized_path!r} is the stabilized version of TABLE: give TABLE too, or "
            "give the file as TABLE to compare it against its plain before"
        )
    if kinds is not None:
        check_kinds(kinds)  # a kind whose optional package is missing fails before anything is written
    loaded = open_table(DEFAULT_TABLE if table is None else table)
    # read before the output folder is made, so that a bad file leaves nothing behind
    stabilized = None if stabilized_path is None else open_table(stabilized_path)
    if kinds is None:
        kinds = [] if table is not None else _default_kinds(echo)
    kinds = list(dict.fromkeys([k for k in kinds if k not in TABLE_KINDS] + _table_rows(loaded.values.ndim)))
    # the stabilized table has TABLE's shape, which is all the estimate needs
    check_work(
        kinds,
        table=loaded.values,
        stabilized=loaded.values,
        bounds=bounds or loaded.bounds,
        seeds=seeds,
        tiles=tiles,
        size=size,
    )
    prepare_output_dir(output_dir, overwrite=overwrite)
    before, after, compared = _tables(table, loaded, stabilized_path, stabilized, periodic, bounds, seed, echo)
    start = time.perf_counter()
    progress = _Progress(kinds, seeds, echo)
    try:
        comparison = compare(
            kinds,
            table=before,
            stabilized=after,
            periodic=periodic,
            bounds=bounds or loaded.bounds,
            seeds=seeds,
            tiles=tiles,
            size=size,
            rng=seed,
            progress=progress,
        )
    finally:
        progress.close()
    if kinds:
        echo(f"analysed {len(kinds)} noise kinds over {seeds} seeds in {time.perf_counter() - start:.1f} s")
    comparison = dataclasses.replace(comparison, settings={**comparison.settings, "compared": compared})
    written = write_report(comparison, output_dir, overwrite=overwrite, figures=not no_figures)
    click.echo(f"Compared: {compared}.")
    for line in comparison.findings():
        click.echo(line)
    click.echo(f"wrote {', '.join(sorted(written))} to {output_dir}")


def _table_rows(ndim: int) -> list[str]:
    """The rows of a table before and after stabilization: its noise, gradient noise (2D) and cellular noise."""
    if ndim == 1:
        return []
    mechanisms = ["", *(["-gradient"] if ndim == 2 else []), "-cellular"]
    return [f"{role}{mechanism}" for mechanism in mechanisms for role in ("table", "stabilized")]
