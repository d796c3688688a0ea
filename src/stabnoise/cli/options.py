"""Options and checks shared by several commands, each defined once.

- :func:`parse_numbers`, :func:`parse_bounds`, ``bounds_option``, ``json_option``: number lists and
  the options built on them;
- :data:`SEED`: the type of every ``--seed`` (0 to :data:`MAX_SEED`);
- the TABLE argument and the options several commands take (``--seed``, ``--size``, ``--dim``,
  ``--autocorrelation``, ``--output``, ``--overwrite``), each defined once here;
- :func:`require_extra`: refuse, before anything is written, work that needs an optional dependency
  that is not installed (naming the extra that brings it);
- :func:`check_memory`: refuse, before anything is computed, work whose estimated memory exceeds what
  the machine has available;
- :class:`ProgressBar`: the progress of long stabilizations.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any, overload

import click

from .._validation import MAX_SEED, SUPPORTED_DIMS, InputError, available_memory, check_bounds, import_optional

if TYPE_CHECKING:
    from click.decorators import FC

    from .._stabilize._tracker import Iterate

#: The type of every --seed option: the library's seeds, 64-bit unsigned integers (every bit is used,
#: through numpy's SeedSequence; a larger number is refused rather than reduced).
SEED = click.IntRange(0, MAX_SEED)

#: Bytes of one float64 value, the unit of the commands' memory estimates.
FLOAT64_BYTES = 8

# Peak working memory of a grid, in float64 values per sample, measured as the growth of peak RSS over
# 2000x2000 and 150x150x150 renders: table noise (files, value, wavelet) evaluates separably, axis by
# axis (the result and partial contractions: up to 2.5 values in 3D); Perlin noise evaluates point by
# point (coordinates, lattice corners, gradients and fades: up to 41 values in 3D).
SEPARABLE_VALUES_PER_SAMPLE = 3
POINTWISE_VALUES_PER_SAMPLE = 48


def parse_numbers(
    value: str | None,
    param: click.Parameter | None,
    count: int | None = None,
    example: str = "1,2",
) -> tuple[float, ...] | None:
    """``A,B,...`` → tuple of floats (exactly `count` of them when given), or None."""
    if value is None:
        return None
    try:
        numbers = tuple(float(part) for part in value.split(","))
    except ValueError:
        raise click.BadParameter(
            f"expected comma-separated numbers such as {example}; got {value!r}", param=param
        ) from None
    if count is not None and len(numbers) != count:
        raise click.BadParameter(
            f"expected {count} comma-separated numbers such as {example}; got {value!r}", param=param
        )
    return numbers


def parse_bounds(ctx: click.Context, param: click.Parameter, value: str | None) -> tuple[float, float] | None:
    """``LO,HI`` → ``(lo, hi)`` with lo < hi, or None."""
    bounds = parse_numbers(value, param, count=2, example="LO,HI = -1,1")
    if bounds is None:
        return None
    try:
        return check_bounds(bounds, name="--bounds")
    except InputError as error:
        raise click.BadParameter(str(error), param=param) from None


bounds_option = click.option(
    "--bounds",
    callback=parse_bounds,
    metavar="LO,HI",
    help="Value bounds of the table (default: those the table file declares, else -1,1).",
)
json_option = click.option("--json", "as_json", is_flag=True, help="Print one JSON object instead of text.")


def require_extra(module: str, *, extra: str, needed_for: str, instead: str) -> None:
    """Refuse with one line naming the extra to install if `module` cannot be imported.

    Parameters
    ----------
    module : str
        The optional dependency (``"matplotlib"``).
    extra : str
        The stabnoise extra that installs it (``"plot"``).
    needed_for : str
        What the command was asked to do that needs it (``"drawing the figures"``).
    instead : str
        How to run the command without it (``"pass --no-figures"``).
    """
    import_optional(
        module,
        f'{needed_for} needs {module}, which is not installed: pip install "stabnoise[{extra}]" (or {instead})',
        error=InputError,
    )


def check_memory(needed: float, what: str) -> None:
    """Refuse work estimated to need `needed` bytes when less memory is available.

    Called before the work starts, so that a size too large for the machine fails at once with the
    numbers instead of with a ``MemoryError`` (or the system's out-of-memory killer) part way through.
    """
    limit = available_memory()
    if limit is not None and needed > limit:
        raise InputError(
            f"{what} needs about {needed / 2**30:.3g} GiB of memory; this machine has {limit / 2**30:.3g} GiB available"
        )


class ProgressBar:
    """Stabilizer callback drawing a tqdm bar with the current terms, once a run passes half a second."""

    def __init__(self, enabled: bool, total: int | None = None):
        # imported here: only long-running commands draw progress (tqdm's type stubs are not installed)
        from tqdm import tqdm  # type: ignore[import-untyped]

        # disable=None hides the bar when stderr is not a terminal (logs, pipes)
        self.bar = tqdm(total=total, unit="it", delay=0.5, disable=None if enabled else True, leave=False)

    def __call__(self, iterate: Iterate) -> bool:
        """Advance the bar by one iterate and show its terms; never asks the run to stop."""
        self.bar.set_postfix_str(
            f"obj {iterate.objective:.4g} CS {iterate.cs:.3g} AC {iterate.ac:.4g} BL {iterate.bl:.3g}", refresh=False
        )
        self.bar.update(1)
        return False

    def close(self) -> None:
        """Remove the bar from the terminal."""
        self.bar.close()


def table_argument(*, required: bool = True) -> Callable[[FC], FC]:
    """The TABLE argument: a .npy or .npz file, or a shipped table (default-2d, ...)."""
    return click.argument("table", required=required, type=click.Path(dir_okay=False))


def seed_option(help: str, **settings: Any) -> Callable[[FC], FC]:
    """``--seed``: an integer from 0 to :data:`MAX_SEED` (what it seeds is each command's `help`)."""
    return click.option("--seed", type=SEED, help=help, **settings)


def output_option(help: str, *, names: Sequence[str] = ("--output", "-o"), **settings: Any) -> Callable[[FC], FC]:
    """The required output (``--output``/``-o``: a file, a folder or a store, as `settings`' type says)."""
    return click.option(*names, required=True, type=settings.pop("type", click.Path()), help=help, **settings)


def overwrite_option(help: str = "Replace existing output files.") -> Callable[[FC], FC]:
    """``--overwrite``: replace what the command would otherwise refuse to write over."""
    return click.option("--overwrite", is_flag=True, help=help)


def dim_option(help: str, *, maximum: int = max(SUPPORTED_DIMS)) -> Callable[[FC], FC]:
    """``--dim``: a number of axes, 1 to `maximum`."""
    return click.option("--dim", type=click.IntRange(min(SUPPORTED_DIMS), maximum), help=help)


def size_option(help: str, **settings: Any) -> Callable[[FC], FC]:
    """``--size``: samples (or values) per axis; its type and default are each command's `settings`."""
    return click.option("--size", help=help, **settings)


#: ``--autocorrelation``: the kind of AC, circular (periodic) or the paper's zero-padded one (aperiodic).
AC_KINDS = ("periodic", "aperiodic")


def autocorrelation_option(help: str) -> Callable[[FC], FC]:
    """``--autocorrelation periodic|aperiodic``: the kind of AC of the measures (None when not given)."""
    return click.option("--autocorrelation", type=click.Choice(AC_KINDS), help=help)


#: ``--periodic/--aperiodic``: the deprecated spelling of ``--autocorrelation`` (hidden; works through 0.2.x).
periodic_flag = click.option("--periodic/--aperiodic", default=None, hidden=True)


@overload
def periodic_from(autocorrelation: str | None, periodic: bool | None, default: bool) -> bool: ...
@overload
def periodic_from(autocorrelation: str | None, periodic: bool | None, default: None = None) -> bool | None: ...


def periodic_from(autocorrelation: str | None, periodic: bool | None, default: bool | None = None) -> bool | None:
    """The kind of AC asked for, True (periodic), False or `default`: --autocorrelation or --periodic/--aperiodic."""
    if periodic is None:
        return default if autocorrelation is None else autocorrelation == "periodic"
    if autocorrelation is not None:
        raise InputError("give either --autocorrelation or --periodic/--aperiodic (its deprecated spelling), not both")
    deprecated("--periodic/--aperiodic", "--autocorrelation periodic|aperiodic")
    return periodic


#: Deprecation notes of the run under way, printed on stderr once it has succeeded (a refused run keeps its
#: one line).
_DEPRECATIONS: list[str] = []


def deprecated(old: str, new: str) -> None:
    """Note that the spelling `old` is deprecated (it works through 0.2.x) and `new` is the one to use."""
    note = f"note: {old} is deprecated and will be removed after 0.2.x; use {new}"
    if note not in _DEPRECATIONS:
        _DEPRECATIONS.append(note)


def take_deprecations() -> list[str]:
    """The deprecation notes noted since the last call (emptied)."""
    notes = list(_DEPRECATIONS)
    _DEPRECATIONS.clear()
    return notes
