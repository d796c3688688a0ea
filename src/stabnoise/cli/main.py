"""Root ``stabnoise`` command group and the handling every subcommand shares.

- Every user error — a bad option, a bad table, an unwritable output, a size that does not fit in
  memory — is printed as one line on stderr and exits with status 2; no traceback.
- SIGINT (Ctrl-C) and SIGTERM stop any command with one line on stderr and exit status 130, also
  while the commands are still being imported. Both arrive as :class:`KeyboardInterrupt`, so a command
  that saves its work on an interrupt (``stabilize`` keeps its best table) does so for either signal;
  such a command then returns normally and the exit status is still 130.
- Subcommands are imported when they are used: ``stabnoise render`` does not load the stabilizer.

The group works the same with every click from the declared minimum (8.1) on.
"""

from __future__ import annotations

import importlib
import signal
import sys
import threading

import click

#: Every command (listed in this order by ``--help``, each in the module of its name): the summary the
#: command list shows (short enough not to be cut) and the example ending its ``--help``. The shipped
#: tables default-1d/2d/3d/4d and separable-1d/2d/3d/4d stand for a table file wherever a command takes TABLE.
COMMANDS = {
    "stabilize": ("Optimize a random-number table and save it.",
                  "stabnoise stabilize --shape 128,128 --seed 1 -o table.npz"),
    "measure": ("Print CS, AC, BL, D² and p-value of a table.",
                "stabnoise measure default-2d --periodic --json"),
    "render": ("Render noise to PNG, .npy, Zarr or tiled TIFF.",
               "stabnoise render default-2d --mode fbm --size 512x512 -o fbm.png"),
    "export": ("Write a table for shaders and engines (C, GLSL...).",
               "stabnoise export default-2d --format glsl -o noise.glsl"),
    "analyze": ("Measure a table and noise kinds; write a report.",
                "stabnoise analyze default-2d --compare value,perlin -o report"),
    "demo": ("Run the whole pipeline on a 128x128 table.",
             "stabnoise demo --output-dir demo"),
}

TABLE_HELP = "TABLE is a .npy or .npz file, or a shipped table: default-1d/2d/3d/4d or separable-1d/2d/3d/4d."

#: Exit status of a run stopped by SIGINT or SIGTERM (128 + SIGINT, the shell's convention for Ctrl-C).
INTERRUPTED_STATUS = 130
#: Exit status of every user error.
USAGE_STATUS = 2

#: Name of the first stopping signal received by this run, or None.
_received_signal: str | None = None


class _Commands(click.Group):
    """A group whose subcommands are imported on first use, with their summary and example."""

    def list_commands(self, ctx) -> list[str]:
        return list(COMMANDS)

    def get_command(self, ctx, name):
        if name not in COMMANDS:
            return None
        command = importlib.import_module(f".{name}", __package__).command
        summary, example = COMMANDS[name]
        command.short_help = summary
        command.epilog = f"Example:\n\n\b\n  {example}"
        if any(param.name == "table" for param in command.params):
            command.epilog += f"\n\n{TABLE_HELP}"
        return command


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
def cli(ctx) -> None:
    """Stabilized random-number tables and the noise built on them (Yoon & Lee 2007)."""
    if ctx.invoked_subcommand is None:  # bare `stabnoise`: the help, as a usage error
        click.echo(ctx.get_help())
        ctx.exit(USAGE_STATUS)


def _interrupt(signum, frame) -> None:
    """Signal handler: remember the signal and stop the way Ctrl-C does."""
    global _received_signal
    if _received_signal is None:
        _received_signal = signal.Signals(signum).name
    raise KeyboardInterrupt(_received_signal)


def _fail(message: str, status: int) -> None:
    click.echo(" ".join(message.split("\n")), err=True)
    sys.exit(status)


def main(argv=None) -> None:
    """Console entry point: run the group; one line and exit status 2 for user errors, 130 on a signal."""
    global _received_signal
    _received_signal = None
    previous = {}
    if threading.current_thread() is threading.main_thread():  # only the main thread may set handlers
        previous = {sig: signal.signal(sig, _interrupt) for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        status = _run(argv)
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    if status:
        sys.exit(status)


def _run(argv) -> int:
    """Run the group and return the exit status (0 for success)."""
    try:
        from .._validation import InputError

        try:
            status = cli.main(args=argv, prog_name="stabnoise", standalone_mode=False)
        except click.exceptions.Abort:  # click's form of KeyboardInterrupt (and of EOF at a prompt)
            raise KeyboardInterrupt from None
        except click.ClickException as error:
            _fail(f"Error: {error.format_message()}", USAGE_STATUS)
        except (InputError, OSError) as error:
            _fail(f"Error: {error}", USAGE_STATUS)
        except MemoryError as error:  # what the up-front estimates did not foresee
            _fail(f"Error: not enough memory ({error or 'allocation failed'}); try smaller sizes", USAGE_STATUS)
    except KeyboardInterrupt:
        _fail(f"Interrupted ({_received_signal or 'SIGINT'}).", INTERRUPTED_STATUS)
    if _received_signal is not None:  # the command caught the interrupt, saved its work and returned
        return INTERRUPTED_STATUS
    return status if isinstance(status, int) else 0


if __name__ == "__main__":
    main()
