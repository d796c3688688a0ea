"""The ``stabnoise`` console entry point: signal handlers first, then the command group.

- SIGINT (Ctrl-C) and SIGTERM stop any command with one line on stderr naming the signal and exit
  status 130. The handlers are installed before anything heavy is imported (this module and
  :mod:`._interrupts` import only the standard library), so a signal that arrives while click, numpy
  or a command is still being imported gets the same line. Both arrive as :class:`KeyboardInterrupt`,
  so a command that saves its work on an interrupt (``stabilize`` keeps its best table) does so for
  either signal; such a command then returns normally and the exit status is still 130.
- Every user error is one line on stderr and exit status 2, and anything unforeseen one line and
  status 1 (:mod:`.group`); never a traceback.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence
from typing import Any

from . import _interrupts


def main(argv: Sequence[str] | None = None) -> None:
    """Console entry point: run the group; one line and a non-zero exit status for every failure."""
    previous: dict = {}  # what the handlers replaced
    try:
        try:
            _interrupts.install(previous)
            from .group import run
        except KeyboardInterrupt:  # while the group and its imports load
            status = _stopped()
        else:
            status = run(argv)
    except KeyboardInterrupt:  # between the two (the group's own run handles the rest)
        status = _stopped()
    finally:
        _interrupts.restore(previous)
    if status:
        sys.exit(status)


def _stopped() -> int:
    print(_interrupts.stopped_line(), file=sys.stderr)
    return _interrupts.INTERRUPTED_STATUS


def __getattr__(name: str) -> Any:
    # the group and its tables, loaded only when asked for (the entry point itself stays light)
    if name in ("cli", "COMMANDS", "TABLE_HELP", "USAGE_STATUS", "UNEXPECTED_STATUS"):
        from . import group

        return getattr(group, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


if __name__ == "__main__":
    main()
