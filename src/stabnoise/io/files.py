"""Writing files safely: output checks before long work, and atomic writes of one file or of a group.

Every file stabnoise writes goes through :func:`atomic_write` or :func:`atomic_write_group`: the data
goes to temporary files beside the outputs, which get their names only once all of them are complete.
So an interrupted or failed run never leaves a half-written file or a part of a group (a table without
its sidecar, 4 slices of 64), and never loses a file it had already saved.

Notes
-----
Without `overwrite`, "refuse if it exists" is atomic: a finished temporary file is hard-linked to its
name (``os.link`` fails if the name exists) and then unlinked, so of two writers racing for one name
exactly one wins; the loser takes back the names it had already given. The names of a group are given
under an exclusive lock of the output folder (``fcntl.flock`` of a lock file that lives only as long as
the lock) and with SIGINT and SIGTERM held back until the group is complete, so two writers of one
group with `overwrite` cannot interleave (the table of one run beside the sidecar of the other) and an
interruption cannot split a group. Where ``fcntl`` or hard links are missing (Windows, some network and
FAT file systems) the group is still all-or-nothing for one writer, but concurrent writers are not
serialized.

A temporary file's name says whose it is (``.NAME`` of its output, then :data:`TEMPORARY_MARK`, the
writer's process id and host): a writer killed outright (SIGKILL, a power cut) cannot remove its temporaries, so
the next write into that folder removes those of writers of this host that are no longer running.
A full disk is reported as :class:`DiskFullError`, once the temporaries are removed.
"""

from __future__ import annotations

import contextlib
import errno
import os
import re
import signal
import socket
import stat
import tempfile
import threading
from collections.abc import Iterable, Iterator, Sequence
from pathlib import Path
from typing import TypeVar

from .._validation import InputError

#: A file name given as text or as a path (returned as given by :func:`check_path_text`).
T = TypeVar("T")

try:
    import fcntl
except ImportError:  # Windows
    fcntl = None  # type: ignore[assignment]  # no fcntl module here: held_lock checks for None

__all__ = [
    "DiskFullError",
    "atomic_write",
    "atomic_write_group",
    "check_file_name",
    "check_folder",
    "check_output",
    "check_path_text",
    "held_lock",
]

#: Name of the lock file that serializes the renames of stabnoise writers in one folder.
LOCK_NAME = ".stabnoise.lock"
#: What the name of every temporary file holds after ``.`` and its output's name, followed by ``PID-HOST.``.
TEMPORARY_MARK = ".stabnoise-tmp-"
#: This host as it appears in temporary names (letters, digits and underscores only, at most 40).
_HOST = (re.sub(r"[^A-Za-z0-9]", "_", socket.gethostname()) or "host")[:40]
_TEMPORARY = re.compile(re.escape(TEMPORARY_MARK) + r"(\d+)-([A-Za-z0-9_]+)\.")
#: The errors of a full disk (and of a full quota, where the system has quotas).
_FULL = {errno.ENOSPC} | ({errno.EDQUOT} if hasattr(errno, "EDQUOT") else set())


class DiskFullError(OSError):
    """An output could not be written because the disk (or the quota) is full; nothing is left of it.

    Its message, one line, names the output and says what was removed. `filename` is that output.
    """

    def __init__(self, path: Path, count: int, kept: int) -> None:
        super().__init__(errno.ENOSPC, os.strerror(errno.ENOSPC), str(path))
        group = f" (none of the {count} outputs of the group was written)" if count > 1 else ""
        left = f"; the {kept} existing output(s) are as they were" if kept else ""
        self.message = (
            f"the disk is full: no space left on device while writing {str(path)!r}{group}; its temporary "
            f"files were removed{left}"
        )

    def __str__(self) -> str:
        return self.message


def check_output(path: str | os.PathLike[str], *, overwrite: bool = False) -> Path:
    """Refuse an output that exists (unless `overwrite`) or whose folder is missing or not writable.

    Called before long work, so that a run does not end by failing to save.
    """
    path = check_file_name(path)
    if path.is_dir():
        raise InputError(f"output {str(path)!r} is a folder; give a file name")
    if path.exists() and not overwrite:
        raise _exists(path)
    return check_folder(path)


def check_file_name(path: str | os.PathLike[str]) -> Path:
    """`path` as a Path, refused if it ends in a slash (which names a folder, and which Path would drop)."""
    text = os.fspath(path)
    if isinstance(text, str) and text.endswith(tuple({"/", os.sep, os.altsep or "/"})):
        raise InputError(f"output {text!r} ends in a slash, which names a folder; give a file name (without the slash)")
    return Path(check_path_text(text, "output"))


def check_path_text(text: T, what: str) -> T:
    """`text` if a file system can hold it as a name: not empty, no NUL character."""
    if not text or "\x00" in str(text):
        raise InputError(f"{what} {str(text)!r} is not a possible file name (it is empty or holds a NUL character)")
    return text


def check_folder(path: Path) -> Path:
    """`path` if its folder exists and is writable (the one rule of every output, file or store)."""
    folder = path.parent
    if not folder.is_dir():
        raise InputError(f"output {str(path)!r}: folder {str(folder)!r} does not exist")
    if not os.access(folder, os.W_OK):
        raise InputError(f"output {str(path)!r}: folder {str(folder)!r} is not writable")
    return path


@contextlib.contextmanager
def atomic_write(path: str | os.PathLike[str], *, overwrite: bool = False, suffix: str = "") -> Iterator[Path]:
    """Yield a temporary path beside `path`; on success rename it onto `path`, on failure remove it.

    Refuses an existing `path` unless `overwrite` (atomically, see the module notes), and a folder that
    does not exist. `suffix` is the temporary file's suffix (default: that of `path`).
    """
    with _atomic_group([path], overwrite, suffixes=[suffix]) as (temporary,):
        yield temporary


@contextlib.contextmanager
def atomic_write_group(paths: Iterable[str | os.PathLike[str]], *, overwrite: bool = False) -> Iterator[list[Path]]:
    """Write several files all-or-nothing: yield one temporary path per output, in the same order.

    When the block ends normally, every temporary file gets its output name; when it raises or is
    interrupted, none of the outputs appears (and existing ones are left as they were).

    Parameters
    ----------
    paths : sequence of str or Path
        The outputs, all distinct.
    overwrite : bool
        Replace existing outputs; otherwise an existing one is refused before the block runs, and also
        if another writer creates it meanwhile.

    Yields
    ------
    list of Path
        Temporary files beside the outputs (each with its output's suffix), to be written by the caller.
    """
    with _atomic_group(paths, overwrite) as temporaries:
        yield temporaries


@contextlib.contextmanager
def _atomic_group(
    paths: Iterable[str | os.PathLike[str]],
    overwrite: bool,
    suffixes: Sequence[str] | None = None,
) -> Iterator[list[Path]]:
    paths = [check_output(path, overwrite=True) for path in paths]
    if len({path.resolve() for path in paths}) < len(paths):
        raise InputError(f"outputs must be distinct files; got {[str(p) for p in paths]}")
    existing = [path for path in paths if path.exists()]
    if existing and not overwrite:
        raise _exists(existing[0], len(existing) - 1)
    for folder in {path.parent for path in paths}:
        _remove_stale_temporaries(folder)
    temporaries: list[Path] = []
    temporary: str | Path  # mkstemp's name, then each temporary Path
    try:
        for path, suffix in zip(paths, suffixes or [""] * len(paths)):
            # the output's name is cut so that the temporary's stays within the file system's limit (255)
            handle, temporary = tempfile.mkstemp(
                dir=path.parent,
                prefix=f".{path.name[:120]}{TEMPORARY_MARK}{os.getpid()}-{_HOST}.",
                suffix=(suffix or path.suffix)[:40],
            )
            os.close(handle)
            temporaries.append(Path(temporary))
        yield list(temporaries)
        mode = _new_file_mode()
        for temporary in temporaries:
            # mkstemp creates the file private (0600); an output gets the permissions of any new file
            os.chmod(temporary, mode)
        with contextlib.ExitStack() as locks:
            for folder in sorted({path.parent.resolve() for path in paths}):
                locks.enter_context(_folder_lock(folder))
            with _signals_held():
                _give_names(list(zip(temporaries, paths)), overwrite)
    except OSError as error:
        if error.errno not in _FULL:
            raise
        written = dict(zip(map(str, temporaries), paths)).get(
            str(error.filename), paths[0] if len(paths) == 1 else None
        )
        raise DiskFullError(written or paths[0], len(paths), len(existing)) from error
    finally:
        for temporary in temporaries:
            with contextlib.suppress(FileNotFoundError):
                os.unlink(temporary)


def _remove_stale_temporaries(folder: Path) -> None:
    """Remove the temporary files in `folder` of writers of this host that are no longer running."""
    if os.name != "posix":  # os.kill(pid, 0) asks whether a process runs only on POSIX
        return
    try:
        entries = [entry for entry in os.scandir(folder) if entry.name.startswith(".") and TEMPORARY_MARK in entry.name]
    except OSError:
        return
    for entry in entries:
        match = _TEMPORARY.search(entry.name)
        if match is None or match[2] != _HOST or _running(int(match[1])) or not entry.is_file(follow_symlinks=False):
            continue
        with contextlib.suppress(OSError):
            os.unlink(entry.path)


def _running(pid: int) -> bool:
    """Whether a process `pid` runs on this host (one of another user counts)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OverflowError):
        return True
    return True


def _give_names(pairs: Iterable[tuple[Path, Path]], overwrite: bool) -> None:
    """Rename each temporary file onto its output; without `overwrite`, never onto an existing file."""
    created = []
    try:
        for temporary, path in pairs:
            if overwrite:
                os.replace(temporary, path)
            else:
                _link_new(temporary, path)
                created.append(path)
    except BaseException:
        for path in created:  # names this writer created a moment ago: the group appears whole or not at all
            with contextlib.suppress(FileNotFoundError):
                os.unlink(path)
        raise


def _link_new(temporary: Path, path: Path) -> None:
    """Give `temporary` the name `path` only if no file has it, in one step (``os.link``)."""
    try:
        os.link(temporary, path)
    except FileExistsError:
        raise _exists(path) from None
    except OSError:
        # no hard links on this file system: exists-then-rename, atomic among writers holding the lock
        if os.path.lexists(path):
            raise _exists(path) from None
        os.replace(temporary, path)
        return
    os.unlink(temporary)


@contextlib.contextmanager
def _folder_lock(folder: Path) -> Iterator[None]:
    """Hold the exclusive lock of `folder`, a lock file that exists only while it is held."""
    with held_lock(folder / LOCK_NAME):
        yield


@contextlib.contextmanager
def held_lock(path: str | os.PathLike[str], *, busy: str | None = None) -> Iterator[None]:
    """Hold the exclusive lock file `path`, which exists only while it is held; a symbolic link there is refused.

    The lock is an ``fcntl.flock`` of the file, so a holder that dies (even by SIGKILL) releases it; the
    file is created if missing and removed before it is unlocked. It is opened with ``O_NOFOLLOW``, so
    that a link planted at its name (pointing anywhere, existing or not) is refused rather than followed,
    and it must be a regular file. It need not be new: another writer may hold it, or a killed one may
    have left it, which is why "new" (``O_EXCL``) is not asked for and the lock, not the file, decides.

    Parameters
    ----------
    path : str or Path
        The lock file.
    busy : str, optional
        Refuse with this message (an InputError) if another process holds the lock; by default the
        lock is waited for.
    """
    if fcntl is None:  # Windows: one writer at a time is not enforced
        yield
        return
    path = Path(path)
    descriptor = _lock(path, busy)
    try:
        yield
    finally:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(path)
        if descriptor is not None:
            os.close(descriptor)  # releases the lock


#: Flags of a lock file: never through a symbolic link, not inherited by child processes.
_LOCK_FLAGS = os.O_RDWR | os.O_CREAT | getattr(os, "O_NOFOLLOW", 0) | getattr(os, "O_CLOEXEC", 0)


def _lock(path: Path, busy: str | None) -> int | None:
    """A descriptor holding the exclusive ``flock`` of `path`, or None on a file system without locks."""
    while True:
        try:
            descriptor = os.open(path, _LOCK_FLAGS, 0o600)
        except OSError:
            if not os.path.islink(path):
                raise
            # ELOOP (EMLINK on some systems) from O_NOFOLLOW
            raise InputError(f"lock file {str(path)!r} is a symbolic link, which is not followed; remove it") from None
        try:
            if not stat.S_ISREG(os.fstat(descriptor).st_mode):
                raise InputError(f"lock file {str(path)!r} is not a regular file, which is not used; remove it")
            fcntl.flock(descriptor, fcntl.LOCK_EX | (fcntl.LOCK_NB if busy else 0))
            # the previous holder removes the file before unlocking it: retry unless ours is still there
            opened, current = os.fstat(descriptor), os.lstat(path)
            if (opened.st_dev, opened.st_ino) == (current.st_dev, current.st_ino):
                return descriptor
        except FileNotFoundError:
            pass
        except BlockingIOError:
            os.close(descriptor)
            raise InputError(busy) from None
        except OSError:  # no locks here (some network mounts): the writer goes on unserialized
            os.close(descriptor)
            return None
        except BaseException:
            os.close(descriptor)
            raise
        os.close(descriptor)


@contextlib.contextmanager
def _signals_held() -> Iterator[None]:
    """Hold back SIGINT and SIGTERM until the block ends, then deliver them.

    The handlers are swapped for a recorder rather than the signals blocked: Python runs its handlers
    in the main thread even when another thread (a BLAS worker, say) receives the signal. Elsewhere
    than in the main thread nothing is needed, since no handler interrupts it.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    pending: list[int] = []
    number: int  # a signal, then each pending signal number
    held = [s for s in (signal.SIGINT, signal.SIGTERM) if signal.getsignal(s) is not None]
    previous = {s: signal.signal(s, lambda number, frame: pending.append(number)) for s in held}
    try:
        yield
    finally:
        for number, handler in previous.items():
            signal.signal(number, handler)
        for number in pending:
            signal.raise_signal(number)


def _exists(path: Path, more: int = 0) -> InputError:
    also = f" (and {more} more of the outputs)" if more else ""
    return InputError(f"output {str(path)!r} exists{also}; pass overwrite (--overwrite) to replace it")


def _new_file_mode() -> int:
    """Permissions of a newly created file under the current umask (0666 minus the umask)."""
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask
