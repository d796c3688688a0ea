"""Writing files safely: output checks before long work, and atomic writes (temporary file + rename).

Every file stabnoise writes goes through :func:`atomic_write`, so an interrupted run never leaves a
half-written file and never loses one it had already saved.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from pathlib import Path

from .._validation import InputError

__all__ = ["atomic_write", "check_output"]


def check_output(path, *, overwrite: bool = False) -> Path:
    """Refuse an output that exists (unless `overwrite`) or whose folder is missing or not writable.

    Called before long work, so that a run does not end by failing to save.
    """
    path = Path(path)
    if path.is_dir():
        raise InputError(f"output {str(path)!r} is a folder; give a file name")
    if path.exists() and not overwrite:
        raise InputError(f"output {str(path)!r} exists; pass overwrite (--overwrite) to replace it")
    folder = path.parent
    if not folder.is_dir():
        raise InputError(f"output {str(path)!r}: folder {str(folder)!r} does not exist")
    if not os.access(folder, os.W_OK):
        raise InputError(f"output {str(path)!r}: folder {str(folder)!r} is not writable")
    return path


@contextlib.contextmanager
def atomic_write(path, *, overwrite: bool = False, suffix: str = ""):
    """Yield a temporary path beside `path`; on success rename it onto `path`, on failure remove it.

    Refuses an existing `path` unless `overwrite`, and a folder that does not exist.
    """
    path = check_output(path, overwrite=overwrite)
    folder = path.parent
    handle, temporary = tempfile.mkstemp(dir=folder, prefix=f".{path.name}.", suffix=suffix or path.suffix)
    os.close(handle)
    try:
        yield Path(temporary)
        # mkstemp creates the file private (0600); the output gets the permissions of any new file
        os.chmod(temporary, _new_file_mode())
        os.replace(temporary, path)
    finally:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(temporary)


def _new_file_mode() -> int:
    """Permissions of a newly created file under the current umask (0666 minus the umask)."""
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask
