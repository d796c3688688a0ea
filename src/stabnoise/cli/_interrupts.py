"""The signals that stop a command (SIGINT, SIGTERM): handled from the first line of the entry point on.

This module imports nothing but the standard library, so that :func:`stabnoise.cli.main.main` can install
the handlers before it loads click, numpy or any command: a signal that arrives while they are still
being imported is reported like one that arrives during the work. Both signals arrive as
:class:`KeyboardInterrupt`; the name of the first one received is kept for the message.
"""

from __future__ import annotations

import signal
import threading
from types import FrameType

#: The signals that stop a command.
STOPPING_SIGNALS = (signal.SIGINT, signal.SIGTERM)
#: Exit status of a run they stopped (128 + SIGINT, the shell's convention for Ctrl-C), for either signal.
INTERRUPTED_STATUS = 130

_received: list[str] = []


def received() -> str | None:
    """Name of the first stopping signal received since :func:`install` (``"SIGTERM"``), or None."""
    return _received[0] if _received else None


def stopped_line() -> str:
    """The one line a stopped run prints."""
    return f"Interrupted ({received() or 'SIGINT'})."


def record(signum: int) -> str:
    """Remember that `signum` arrived (the first one counts); return the name to report."""
    if not _received:
        _received.append(signal.Signals(signum).name)
    return _received[0]


def _interrupt(signum: int, frame: FrameType | None) -> None:
    """Signal handler: remember the signal and stop the way Ctrl-C does."""
    raise KeyboardInterrupt(record(signum))


def install(previous: dict) -> None:
    """Install the handlers (in the main thread; elsewhere none can be), noting in `previous` what to restore.

    A stopping signal the process was started with blocked (a parent may hold signals back while it
    starts a child) is unblocked once its handler is in: one already pending is then reported like
    any other, whenever it was sent. The handler may stop this very call; `previous` then holds what
    was replaced so far.
    """
    _received.clear()
    if threading.current_thread() is not threading.main_thread():
        return
    for number in STOPPING_SIGNALS:
        previous[number] = signal.getsignal(number)
        signal.signal(number, _interrupt)
    if hasattr(signal, "pthread_sigmask"):  # POSIX
        previous["mask"] = signal.pthread_sigmask(signal.SIG_BLOCK, ())
        signal.pthread_sigmask(signal.SIG_UNBLOCK, STOPPING_SIGNALS)


def restore(previous: dict) -> None:
    """Put back the handlers (and the blocked signals) :func:`install` replaced."""
    previous = dict(previous)
    mask = previous.pop("mask", None)
    for number, handler in previous.items():
        signal.signal(number, handler)
    if mask is not None:
        signal.pthread_sigmask(signal.SIG_SETMASK, mask)
