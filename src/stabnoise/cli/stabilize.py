"""``stabnoise stabilize``: optimize a table and save it with its metadata."""

from __future__ import annotations

import math
import signal
import sys
import threading
from collections.abc import Callable, Iterable, Sequence
from types import FrameType
from typing import TYPE_CHECKING, Any, Literal

import click

from .._stabilize import METHODS, PRESETS, stabilize
from .._stabilize import check_memory as _check_memory
from .._stabilize import check_table_shape as _check_shape
from .._validation import InputError
from ..defaults import open_table
from ..io.constraint_files import load_constraints
from ..io.files import check_output
from ..io.tables import save_table
from ..measures import BAND_LIMITS
from . import _interrupts
from .options import (
    ProgressBar,
    autocorrelation_option,
    bounds_option,
    dim_option,
    output_option,
    overwrite_option,
    parse_numbers,
    seed_option,
    size_option,
)

if TYPE_CHECKING:
    from .._stabilize import StabilizationResult
    from .._stabilize._tracker import Iterate
    from ..constraints import Constraints

TERMS = (("CS", "cs"), ("AC", "ac"), ("BL", "bl"), ("D²", "d2"), ("p", "p_value"))


def _shape(ctx: click.Context, param: click.Parameter, value: str | None) -> tuple[int, ...] | None:
    numbers = parse_numbers(value, param, example="128,128")
    if numbers is not None and not all(n.is_integer() for n in numbers):
        raise click.BadParameter(f"expected whole numbers such as 128,128; got {value!r}", param=param)
    return None if numbers is None else tuple(int(n) for n in numbers)


def results_table(result: StabilizationResult) -> str:
    """The paper's Table 1 layout: before, after and their ratio for every term."""
    lines = [f"{'':<10}{'before':>14}{'after':>14}{'after/before':>14}"]
    rows = [(label, getattr(result.before, key), getattr(result.after, key), key != "p_value") for label, key in TERMS]
    rows.append(("objective", result.objective_before, result.objective_after, True))
    for label, before, after, has_ratio in rows:
        ratio = f"{after / before:>14.4g}" if has_ratio and before else f"{'':>14}"  # no ratio to a 0
        lines.append(f"{label:<10}{before:>14.6g}{after:>14.6g}{ratio}")
    return "\n".join(lines)


#: The cost model of :func:`estimated_seconds`, measured on two cores with a second job on them (load
#: average 1.7 to 3.1). The spectral method's iterations are a few FFTs of the table each, and its stall
#: rules end it after 30 to 120 iterations at any size (about 50 from 256x256 and 32x32x32 on), so a whole
#: run costs a constant times N log2 N for N values: 0.80 to 0.93 µs measured from 256x256 to 1024x1024
#: (19 s) and from 32x32x32 to 64x64x64. An iteration of the paper's method (a trust-region step, an lsmr
#: solve of many FFT products) costs 12.5 to 15 µs times N log2 N (0.6 s at 64x64), and it needs more
#: iterations than the table has values (a 16x16 table had not converged after 471 in 90 s): its estimate
#: is a lower bound of 2 N iterations.
SPECTRAL_SECONDS = 1.0e-6
PAPER_SECONDS_PER_ITERATION = 1.5e-5
PAPER_ITERATIONS_PER_VALUE = 2
#: Estimates from this many seconds on are printed before the run.
ESTIMATE_SHOWN = 10.0
#: Without --max-time or --max-iter, runs estimated to take longer than this (3 hours) are refused.
ESTIMATE_LIMIT = 3 * 3600.0


def estimated_seconds(shape: Iterable[int], method: str, runs: int = 1) -> float:
    """Seconds that `runs` stabilizations of a table of `shape` by `method` take without limits, from the cost model.

    ``SPECTRAL_SECONDS * N log2 N`` for the spectral method, ``PAPER_ITERATIONS_PER_VALUE * N`` iterations of
    ``PAPER_SECONDS_PER_ITERATION * N log2 N`` for the paper's: within a factor of about 2 on a machine like the
    one measured for the spectral method, a lower bound for the paper's.
    """
    size = math.prod(int(n) for n in shape)
    work = size * max(1.0, math.log2(size))
    if method == "spectral":
        return runs * SPECTRAL_SECONDS * work
    return runs * PAPER_ITERATIONS_PER_VALUE * size * PAPER_SECONDS_PER_ITERATION * work


def duration(seconds: float) -> str:
    """`seconds` for a person: 40 s, 12 min, 3.5 hours, 2.1 days."""
    for unit, length in (("days", 86400.0), ("hours", 3600.0), ("min", 60.0)):
        if seconds >= 2 * length:
            return f"{seconds / length:.2g} {unit}" if seconds < 10 * length else f"{seconds / length:,.0f} {unit}"
    return f"{seconds:.2g} s" if seconds < 10 else f"{seconds:.0f} s"


def check_duration(
    given: str,
    shape: Sequence[int],
    method: str,
    runs: int,
    max_time: float | None,
    max_iter: int | None,
) -> float:
    """The estimate of the run (:func:`estimated_seconds`); refuse one beyond :data:`ESTIMATE_LIMIT` without a limit.

    `given` names the option that gave the table (``--shape 1024,1024``) for the message.
    """
    seconds = estimated_seconds(shape, method, runs)
    if seconds > ESTIMATE_LIMIT and max_time is None and max_iter is None:
        size = "x".join(map(str, shape))
        runs_text = f" ({runs} runs: with and without the constraints)" if runs > 1 else ""
        raise InputError(
            f"{given}: stabilizing a {size} table with method {method} would take about "
            f"{duration(seconds)}{runs_text}, beyond the {duration(ESTIMATE_LIMIT)} allowed without a limit; give "
            f"--max-time SECONDS or --max-iter N (it saves the best table so far when the limit is reached)"
        )
    return seconds


#: Up to this many constraints the summary lists each one's residual.
LISTED_CONSTRAINTS = 20


def constraints_summary(result: StabilizationResult, constraints: Constraints) -> str:
    """How well the constraints hold and what they cost beside the unconstrained run."""
    # called for a constrained result only, which has its report
    report: dict = result.constraint_report  # type: ignore[assignment]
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

    received: list[int]  # the signals received
    armed: bool  # the next signal stops the optimizer
    previous: dict[int, Any]  # the handlers replaced

    def __init__(self) -> None:
        self.received, self.armed, self.previous = [], True, {}

    def __enter__(self) -> _Interrupts:
        if threading.current_thread() is threading.main_thread():  # signals reach the main thread only
            self.previous = {number: signal.signal(number, self._handle) for number in self.SIGNALS}
        return self

    def __exit__(self, *exc: object) -> Literal[False]:
        for number, handler in self.previous.items():
            signal.signal(number, handler)
        return False

    def _handle(self, number: int, frame: FrameType | None) -> None:
        self.received.append(number)
        _interrupts.record(number)
        if self.armed:
            self.armed = False
            raise KeyboardInterrupt

    def disarm(self) -> None:
        """From now on signals are recorded only: the table is being saved."""
        self.armed = False


def _requested_shape(
    shape: tuple[int, ...] | None,
    dim: int | None,
    size: int | None,
    initial: str | None,
    output: str,
) -> tuple[int, ...] | None:
    """The table shape --shape or --dim with --size ask for (None with --initial); refuse other combinations."""
    if sum(x is not None for x in (shape, initial)) + (dim is not None or size is not None) != 1:
        raise click.UsageError("give exactly one of --shape, --dim with --size, or --initial")
    if (dim is None) != (size is None):
        raise click.UsageError("--dim and --size go together")
    if dim is not None:
        shape = (size,) * dim  # type: ignore[assignment]  # --size is given with --dim
    if not output.endswith((".npy", ".npz")):
        raise click.BadParameter(f"must end in .npy or .npz; got {output!r}", param_hint="--output")
    return shape


def _announcing(
    progress: ProgressBar,
    quiet: bool,
    table_shape: Sequence[int],
    seconds: float,
    max_time: float | None,
) -> Callable[[Iterate], bool]:
    """The stabilizer's callback: one line on stderr as the run begins (with its estimate), then `progress`."""

    def callback(iterate: Iterate) -> bool:
        if iterate.iteration == 0 and not quiet:  # the checks have passed and the run begins
            estimate = ""
            if seconds >= ESTIMATE_SHOWN:
                limit = f", at most {duration(max_time)} (--max-time)" if max_time and max_time < seconds else ""
                estimate = f", estimated {duration(seconds)}{limit}"
            click.echo(
                f"stabilizing a {'x'.join(map(str, table_shape))} table{estimate} (Ctrl-C stops and saves "
                f"the best so far)",
                err=True,
            )
        return progress(iterate)

    return callback


def _print_summary(result: StabilizationResult, method: str, preset: str, constraints: Constraints | None) -> None:
    """What the run did: its settings and length, the measures before and after, the constraints' residuals."""
    shape_text = "x".join(map(str, result.table.shape))
    periodic = "periodic" if result.parameters["periodic"] else "aperiodic"
    click.echo(
        f"{shape_text} table, method {method}, preset {preset}, {periodic} AC, "
        f"{result.band_limit} band limit, {result.nit} iterations in {result.elapsed:.2f} s: "
        f"{result.message}"
    )
    click.echo(results_table(result))
    if result.constraint_report is not None:
        # a constrained result has its constraints
        click.echo(constraints_summary(result, constraints or result.constraints))  # type: ignore[arg-type]


@click.command("stabilize")
@click.option("--shape", callback=_shape, metavar="N[,M[,L[,K]]]", help="Table shape, e.g. 128,128.")
@dim_option("Number of dimensions (with --size).")
@size_option("Size of every axis (with --dim).", type=click.IntRange(min=1))
@click.option(
    "--initial",
    type=click.Path(dir_okay=False),
    help="Start from this table (.npy/.npz, or a shipped table such as default-2d) instead of a random one; "
    "it lends its declared bounds and kind of AC.",
)
@seed_option("Seed of the random initial table (0 to 2**64-1).", default=0, show_default=True)
@click.option(
    "--preset",
    type=click.Choice(sorted(PRESETS)),
    default="default",
    show_default=True,
    help="default (= isotropic): normalized terms, [-1, 1], periodic AC, radial band limit; separable: "
    "the same with the paper's separable band limit; paper: the paper's Table 1 setting.",
)
@click.option(
    "--weights",
    callback=lambda c, p, v: parse_numbers(v, p, count=3, example="1,1,4"),
    metavar="W1,W2,W3",
    help="Weights of CS, AC, BL (default: the preset's).",
)
@click.option(
    "--method",
    type=click.Choice(METHODS),
    default="spectral",
    show_default=True,
    help="spectral: fast alternating projections + polish; paper: trust-region reflective least squares.",
)
@bounds_option
@autocorrelation_option("Kind of AC (default: the initial table's, else the preset's).")
@click.option(
    "--band-limit",
    type=click.Choice(BAND_LIMITS),
    help="Band limit of BL: separable (a square low band) or radial (a round one); "
    "default: the initial table's, else the preset's.",
)
@click.option("--max-time", type=click.FloatRange(min=0, min_open=True), help="Stop after this many seconds.")
@click.option("--max-iter", type=click.IntRange(min=1), help="Stop after this many iterations.")
@click.option(
    "--constraints",
    "constraints_file",
    type=click.Path(dir_okay=False),
    metavar="FILE.csv",
    help="Values the table must hold: a CSV file with a header (kind,x[,y[,z]],value[,gx..]): noise values "
    "and gradients at points, and pinned table values (kind pin). Default: the initial table's.",
)
@click.option(
    "--no-compare",
    is_flag=True,
    help="With constraints, skip the unconstrained run from the same table that the summary compares with.",
)
@output_option("Output table: FILE.npy (bare) or FILE.npz (with metadata).", type=click.Path(dir_okay=False))
@overwrite_option("Replace an existing output file.")
@click.option("--quiet", "-q", is_flag=True, help="No progress bar and no table.")
def command(
    shape: tuple[int, ...] | None,
    dim: int | None,
    size: int | None,
    initial: str | None,
    seed: int,
    preset: str,
    weights: tuple[float, ...] | None,
    method: str,
    bounds: tuple[float, float] | None,
    autocorrelation: str | None,
    band_limit: str | None,
    max_time: float | None,
    max_iter: int | None,
    constraints_file: str | None,
    no_compare: bool,
    output: str,
    overwrite: bool,
    quiet: bool,
) -> None:
    """Stabilize a random-number table (minimize w1·CS + w2·AC + w3·BL within the bounds).

    With --constraints the table's noise passes through the values set there (checked before the run);
    the summary gives every constraint's residual and the measures of the same run without them.

    A run estimated to take 10 s or more says so as it starts; one estimated beyond 3 hours is refused
    unless --max-time or --max-iter limits it.

    Ctrl-C or SIGTERM stops the run, saves the best table so far and exits with status 130.
    """
    shape = _requested_shape(shape, dim, size, initial, output)
    check_output(output, overwrite=overwrite)  # before the run, not after it
    start: Any  # the initial table (a Table), or the shape of a random one
    start = open_table(initial) if initial else shape
    constraints = load_constraints(constraints_file) if constraints_file else None
    # without --initial, the shape asked for (_requested_shape gives it)
    table_shape: tuple[int, ...] = start.values.shape if initial else shape  # type: ignore[assignment]
    given = (
        f"--initial {initial}"
        if initial
        else f"--shape {','.join(map(str, table_shape))}"
        if size is None
        else f"--dim {dim} --size {size}"
    )
    constrained = constraints is not None or (initial and start.constraints is not None)
    periodic = autocorrelation == "periodic" if autocorrelation else start.periodic if initial else None
    if not initial:
        _check_shape(table_shape)  # what the run would refuse first, before its estimate
    _check_memory(table_shape, PRESETS[preset].periodic if periodic is None else periodic)
    seconds = check_duration(given, table_shape, method, 2 if constrained and not no_compare else 1, max_time, max_iter)
    with _Interrupts() as interrupts:
        progress = ProgressBar(enabled=not quiet, total=max_iter)
        callback = _announcing(progress, quiet, table_shape, seconds, max_time)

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
        _print_summary(result, method, preset, constraints)
    if result.interrupted or interrupts.received:
        click.echo(f"Interrupted: saved the best table so far ({result.nit} iterations) to {output}", err=True)
        sys.exit(_interrupts.INTERRUPTED_STATUS)
    if not quiet:
        click.echo(f"saved {output}")
