"""``stabnoise stabilize``: optimize a table and save it with its metadata."""

from __future__ import annotations

import signal
import sys
import threading

import click

from .._validation import SUPPORTED_DIMS
from ..defaults import open_table
from ..io.constraint_files import load_constraints
from ..io.files import check_output
from ..io.tables import save_table
from ..measures import BAND_LIMITS
from ..stabilize import METHODS, PRESETS, stabilize
from . import _interrupts
from .options import SEED, ProgressBar, bounds_option, parse_numbers

TERMS = (("CS", "cs"), ("AC", "ac"), ("BL", "bl"), ("D²", "d2"), ("p", "p_value"))


def _shape(ctx, param, value):
    numbers = parse_numbers(value, param, example="128,128")
    if numbers is not None and not all(n.is_integer() for n in numbers):
        raise click.BadParameter(f"expected whole numbers such as 128,128; got {value!r}", param=param)
    return None if numbers is None else tuple(int(n) for n in numbers)


def results_table(result) -> str:
    """The paper's Table 1 layout: before, after and their ratio for every term."""
    lines = [f"{'':<10}{'before':>14}{'after':>14}{'after/before':>14}"]
    rows = [(label, getattr(result.before, key), getattr(result.after, key), key != "p_value") for label, key in TERMS]
    rows.append(("objective", result.objective_before, result.objective_after, True))
    for label, before, after, has_ratio in rows:
        ratio = f"{after / before:>14.4g}" if has_ratio and before else f"{'':>14}"  # no ratio to a 0
        lines.append(f"{label:<10}{before:>14.6g}{after:>14.6g}{ratio}")
    return "\n".join(lines)


#: Up to this many constraints the summary lists each one's residual.
LISTED_CONSTRAINTS = 20


def constraints_summary(result, constraints) -> str:
    """How well the constraints hold and what they cost beside the unconstrained run."""
    report = result.constraint_report
    points, pins = report["point_residuals"], report["pin_residuals"]
    lines = [
        f"constraints: {report['points']} points ({report['gradients']} with gradients), {report['pins']} pinned "
        f"values; largest residual {report['largest_residual']:.3g} ({report['largest_relative']:.3g} of the range)"
    ]
    if len(points) + len(pins) <= LISTED_CONSTRAINTS:
        lines += [f"  {constraints.point_name(j)}: residual {r:.3g}" for j, r in enumerate(points)]
        lines += [f"  {constraints.pin_name(j)}: residual {r:.3g}" for j, r in enumerate(pins)]
    unconstrained = report["unconstrained"]
    if unconstrained is None:
        lines.append("no unconstrained run to compare with")
        return "\n".join(lines)
    lines.append("cost: beside the unconstrained run from the same initial table")
    lines.append(f"{'':<10}{'constrained':>14}{'unconstrained':>14}{'ratio':>14}")
    rows = [(label, getattr(result.after, key), unconstrained[key]) for label, key in TERMS[:3]]
    rows.append(("seconds", result.elapsed, report["unconstrained_elapsed"]))
    for label, mine, theirs in rows:
        ratio = f"{mine / theirs:>14.4g}" if theirs else f"{'':>14}"
        lines.append(f"{label:<10}{mine:>14.6g}{theirs:>14.6g}{ratio}")
    return "\n".join(lines)


class _Interrupts:
    """SIGINT and SIGTERM during a run: the first stops the optimizer, none loses the table.

    The first signal raises KeyboardInterrupt, which :func:`stabilize` turns into a result holding the
    best table so far; later ones, and any that arrive once the run is over (while saving), are only
    recorded. SIGTERM is handled like Ctrl-C so that a stopped job also keeps its table. The previous
    handlers are restored on exit.
    """

    SIGNALS = tuple(getattr(signal, name) for name in ("SIGINT", "SIGTERM") if hasattr(signal, name))

    def __init__(self):
        self.received, self.armed, self.previous = [], True, {}

    def __enter__(self):
        if threading.current_thread() is threading.main_thread():  # signals reach the main thread only
            self.previous = {number: signal.signal(number, self._handle) for number in self.SIGNALS}
        return self

    def __exit__(self, *exc):
        for number, handler in self.previous.items():
            signal.signal(number, handler)
        return False

    def _handle(self, number, frame):
        self.received.append(number)
        _interrupts.record(number)
        if self.armed:
            self.armed = False
            raise KeyboardInterrupt

    def disarm(self):
        """From now on signals are recorded only: the table is being saved."""
        self.armed = False


@click.command("stabilize")
@click.option("--shape", callback=_shape, metavar="N[,M[,L[,K]]]", help="Table shape, e.g. 128,128.")
@click.option("--dim", type=click.IntRange(min(SUPPORTED_DIMS), max(SUPPORTED_DIMS)),
              help="Number of dimensions (with --size).")
@click.option("--size", type=click.IntRange(min=1), help="Size of every axis (with --dim).")
@click.option(
    "--initial", type=click.Path(dir_okay=False),
    help="Start from this table (.npy/.npz, or a shipped table such as default-2d) instead of a random one; "
    "it lends its declared bounds and kind of AC.",
)
@click.option(
    "--seed", type=SEED, default=0, show_default=True, help="Seed of the random initial table (0 to 2**64-1)."
)
@click.option(
    "--preset", type=click.Choice(sorted(PRESETS)), default="default", show_default=True,
    help="default (= isotropic): normalized terms, [-1, 1], periodic AC, radial band limit; separable: "
    "the same with the paper's separable band limit; paper: the paper's Table 1 setting.",
)
@click.option(
    "--weights", callback=lambda c, p, v: parse_numbers(v, p, count=3, example="1,1,4"), metavar="W1,W2,W3",
    help="Weights of CS, AC, BL (default: the preset's).",
)
@click.option(
    "--method", type=click.Choice(METHODS), default="spectral", show_default=True,
    help="spectral: fast alternating projections + polish; paper: trust-region reflective least squares.",
)
@bounds_option
@click.option(
    "--autocorrelation", type=click.Choice(["periodic", "aperiodic"]),
    help="Kind of AC (default: the initial table's, else the preset's).",
)
@click.option(
    "--band-limit", type=click.Choice(BAND_LIMITS),
    help="Band limit of BL: separable (a square low band) or radial (a round one); "
    "default: the initial table's, else the preset's.",
)
@click.option("--max-time", type=click.FloatRange(min=0, min_open=True), help="Stop after this many seconds.")
@click.option("--max-iter", type=click.IntRange(min=1), help="Stop after this many iterations.")
@click.option(
    "--constraints", "constraints_file", type=click.Path(dir_okay=False), metavar="FILE.csv",
    help="Values the table must hold: a CSV file with a header (kind,x[,y[,z]],value[,gx..]): noise values "
    "and gradients at points, and pinned table values (kind pin). Default: the initial table's.",
)
@click.option(
    "--no-compare", is_flag=True,
    help="With constraints, skip the unconstrained run from the same table that the summary compares with.",
)
@click.option(
    "--output", "-o", required=True, type=click.Path(dir_okay=False),
    help="Output table: FILE.npy (bare) or FILE.npz (with metadata).",
)
@click.option("--overwrite", is_flag=True, help="Replace an existing output file.")
@click.option("--quiet", "-q", is_flag=True, help="No progress bar and no table.")
def command(
    shape, dim, size, initial, seed, preset, weights, method, bounds, autocorrelation, band_limit, max_time, max_iter,
    constraints_file, no_compare, output, overwrite, quiet,
):
    """Stabilize a random-number table (minimize w1·CS + w2·AC + w3·BL within the bounds).

    With --constraints the table's noise passes through the values set there (checked before the run);
    the summary gives every constraint's residual and the measures of the same run without them.

    Ctrl-C or SIGTERM stops the run, saves the best table so far and exits with status 130.
    """
    if sum(x is not None for x in (shape, initial)) + (dim is not None or size is not None) != 1:
        raise click.UsageError("give exactly one of --shape, --dim with --size, or --initial")
    if (dim is None) != (size is None):
        raise click.UsageError("--dim and --size go together")
    if dim is not None:
        shape = (size,) * dim
    if not output.endswith((".npy", ".npz")):
        raise click.BadParameter(f"must end in .npy or .npz; got {output!r}", param_hint="--output")
    check_output(output, overwrite=overwrite)  # before the run, not after it
    start = open_table(initial) if initial else shape
    constraints = load_constraints(constraints_file) if constraints_file else None
    with _Interrupts() as interrupts:
        progress = ProgressBar(enabled=not quiet, total=max_iter)

        def callback(iterate):
            if iterate.iteration == 0 and not quiet:  # the checks have passed and the run begins
                size = "x".join(map(str, start.table.shape if initial else shape))
                click.echo(f"stabilizing a {size} table (Ctrl-C stops and saves the best so far)", err=True)
            return progress(iterate)

        try:
            result = stabilize(
                start,
                weights=weights,
                bounds=bounds,
                periodic=None if autocorrelation is None else autocorrelation == "periodic",
                band_limit=band_limit,
                preset=preset,
                method=method,
                rng=seed,
                max_iter=max_iter,
                max_time=max_time,
                callback=callback,
                constraints=constraints,
                compare_unconstrained=not no_compare,
            )
        except KeyboardInterrupt:  # before the first iteration: there is no table yet
            click.echo(f"{_interrupts.stopped_line()[:-1]} before the first iteration; nothing saved.", err=True)
            sys.exit(_interrupts.INTERRUPTED_STATUS)
        finally:
            interrupts.disarm()
            progress.close()
        metadata = {**result.metadata, "seed": seed if initial is None else None, "initial": initial}
        save_table(output, result.table, metadata, overwrite=overwrite)
    if not quiet:
        shape_text = "x".join(map(str, result.table.shape))
        periodic = "periodic" if result.parameters["periodic"] else "aperiodic"
        click.echo(f"{shape_text} table, method {method}, preset {preset}, {periodic} AC, "
                   f"{result.band_limit} band limit, {result.nit} iterations in {result.elapsed:.2f} s: "
                   f"{result.message}")
        click.echo(results_table(result))
        if result.constraint_report is not None:
            click.echo(constraints_summary(result, constraints or result.constraints))
    if result.interrupted or interrupts.received:
        click.echo(f"Interrupted: saved the best table so far ({result.nit} iterations) to {output}", err=True)
        sys.exit(_interrupts.INTERRUPTED_STATUS)
    if not quiet:
        click.echo(f"saved {output}")
