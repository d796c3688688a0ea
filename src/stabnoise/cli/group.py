"""Root ``stabnoise`` command group and the handling every subcommand shares.

- Every user error — a bad option, a bad table, an unwritable output, a full disk, a size that does
  not fit in memory — is printed as one line on stderr and exits with status 2; anything unforeseen
  is one line too (naming the error, to be reported) with status 1; never a traceback. The group does
  this however it is run (the console entry point, ``python -m``, click's test runner).
- SIGINT and SIGTERM: see :mod:`.main` (the handlers) and :mod:`._interrupts`.
- Subcommands are imported when they are used: ``stabnoise render`` does not load the stabilizer.
- A deprecated spelling that still works adds one note on stderr once the command has succeeded.

The group works the same with every click from the declared minimum (8.1) on.
"""

from __future__ import annotations

import importlib
import sys
from collections.abc import Sequence
from typing import Any

import click

from .._validation import InputError
from . import _interrupts
from .options import take_deprecations

#: Every command (listed in this order by ``--help``, each in the module of its name): the summary the
#: command list shows (short enough not to be cut) and the example ending its ``--help``. The shipped
#: tables default-1d/2d/3d/4d and separable-1d/2d/3d/4d stand for a table file wherever a command takes TABLE.
COMMANDS = {
    "stabilize": (
        "Optimize a random-number table and save it.",
        "stabnoise stabilize --shape 128,128 --seed 1 -o table.npz",
    ),
    "measure": (
        "Print CS, AC, BL, D² and p-value of a table.",
        "stabnoise measure default-2d --autocorrelation periodic --json",
    ),
    "render": (
        "Render noise to PNG, .npy, Zarr or tiled TIFF.",
        "stabnoise render default-2d --mode fbm --size 512x512 -o fbm.png",
    ),
    "export": (
        "Write a table for shaders and engines (C, GLSL...).",
        "stabnoise export default-2d --format glsl -o noise.glsl",
    ),
    "analyze": (
        "Measure a table and noise kinds; write a report.",
        "stabnoise analyze default-2d --compare value,perlin -o report",
    ),
    "demo": ("Run the whole pipeline on a 128x128 table.", "stabnoise demo --output-dir demo"),
}

TABLE_HELP = "TABLE is a .npy or .npz file, or a shipped table: default-1d/2d/3d/4d or separable-1d/2d/3d/4d."

#: Exit status of every user error.
USAGE_STATUS = 2
#: Exit status of an error no check foresaw (a bug to report).
UNEXPECTED_STATUS = 1


class _Commands(click.Group):
    """A group whose subcommands are imported on first use, with their summary and example."""

    def list_commands(self, ctx: click.Context) -> list[str]:
        return list(COMMANDS)

    def get_command(self, ctx: click.Context, name: str) -> click.Command | None:
        if name not in COMMANDS:
            return None
        command = importlib.import_module(f".{name}", __package__).command
        summary, example = COMMANDS[name]
        command.short_help = summary
        command.epilog = f"Example:\n\n\b\n  {example}"
        if any(param.name == "table" for param in command.params):
            command.epilog += f"\n\n{TABLE_HELP}"
        return command

    def main(
        self,
        args: Sequence[str] | None = None,
        prog_name: str | None = None,
        complete_var: str | None = None,
        standalone_mode: bool = True,
        **extra: Any,
    ) -> Any:
        """Run as a program: every failure becomes one line on stderr and a non-zero exit status."""
        if not standalone_mode:
            return super().main(args, prog_name, complete_var, standalone_mode=False, **extra)
        sys.exit(run(args, prog_name=prog_name, complete_var=complete_var, **extra))


def _version() -> str:
    from .._version import __version__

    return __version__


@click.group(
    cls=_Commands,
    invoke_without_command=True,
    context_settings={"help_option_names": ["-h", "--help"]},
    epilog="Shipped tables: default-1d/2d/3d/4d (the default, isotropic preset) and separable-1d/2d/3d/4d "
    "stand for a table file wherever a command takes TABLE. Run stabnoise COMMAND --help for a command's "
    "options and an example.",
)
@click.version_option(_version(), prog_name="stabnoise")
@click.pass_context
def cli(ctx: click.Context) -> None:
    """Stabilized random-number tables and the noise built on them (Yoon & Lee 2007)."""
    if ctx.invoked_subcommand is None:  # bare `stabnoise`: the help, as a usage error
        click.echo(ctx.get_help())
        ctx.exit(USAGE_STATUS)


def _fail(message: str, status: int) -> int:
    click.echo(" ".join(str(message).split()), err=True)
    return status


def run(argv: Sequence[str] | None = None, *, prog_name: str | None = "stabnoise", **extra: Any) -> int:
    """Run the group on `argv` and return the exit status (0 for success); print one line for any failure."""
    take_deprecations()  # none left from an earlier run in this process
    try:
        try:
            # a shell cannot pass a NUL character (each argument is a C string); a caller in Python can
            nul = next((argument for argument in argv or () if "\x00" in str(argument)), None)
            if nul is not None:
                raise InputError(f"argument {nul!r} holds a NUL character, which no value or file name may hold")
            status = click.Group.main(
                cli, args=argv, prog_name=prog_name or "stabnoise", standalone_mode=False, **extra
            )
        except click.exceptions.Abort:  # click's form of KeyboardInterrupt (and of EOF at a prompt)
            raise KeyboardInterrupt from None
        except click.ClickException as error:
            return _fail(f"Error: {error.format_message()}", USAGE_STATUS)
        except (InputError, OSError) as error:
            return _fail(f"Error: {error}", USAGE_STATUS)
        except MemoryError as error:  # what the up-front estimates did not foresee
            return _fail(f"Error: not enough memory ({error or 'allocation failed'}); try smaller sizes", USAGE_STATUS)
        except Exception as error:  # no check foresaw it: still one line, naming it for a report
            return _fail(
                f"Error: unexpected {type(error).__name__} ({error}); please report this with the command "
                "line that caused it",
                UNEXPECTED_STATUS,
            )
    except KeyboardInterrupt:
        return _fail(_interrupts.stopped_line(), _interrupts.INTERRUPTED_STATUS)
    if _interrupts.received() is not None:  # the command caught the interrupt, saved its work and returned
        return _interrupts.INTERRUPTED_STATUS
    for note in take_deprecations():
        click.echo(note, err=True)
    return status if isinstance(status, int) else 0
