"""Big fields into a Zarr v3 store, block by block, on any :mod:`~stabnoise.io.schedulers` scheduler.

The store's chunks are the blocks of the dask array (one task computes a block and writes its chunk),
compressed with Blosc (zstd level 1 over byte-shuffled values: noise barely compresses, so a fast codec
keeps the writer as fast as the noise; the shuffle still takes the redundant exponent bytes). The
render's metadata is in the array's attributes.

The store says whether it is whole: it is created with the attribute ``complete: false`` before any
chunk is written and gets ``complete: true`` only after every chunk has been written. An interrupted
render (Ctrl-C, SIGTERM) therefore leaves the chunks that were finished and a store marked incomplete
(unwritten chunks read as the fill value: NaN for floats, 0 for 16-bit), never one that looks complete.
A render that fails (a full disk, a task that raises) removes the store instead, once the tasks that
were running have ended: there is nothing to keep of it. Replacing an existing store (`overwrite`)
first removes its ``zarr.json``, so an interruption while the old chunks are deleted leaves no store
rather than an old one with holes.

One writer at a time: a render holds the lock file ``.NAME.lock`` beside the store ``NAME`` (see
:func:`stabnoise.io.files.held_lock`) from before it replaces an existing store until the store is
complete, and a second writer of the same store is refused at once, so every finished store holds
exactly one render. The lock serializes writers that see the same lock (one machine, or a file
system with working ``flock``).
"""

from __future__ import annotations

import contextlib
import os
import shutil
from collections.abc import Callable
from pathlib import Path
from types import ModuleType
from typing import TYPE_CHECKING, Any

import numpy as np

from .._validation import InputError, import_optional
from .files import check_folder, held_lock
from .schedulers import block_tasks

if TYPE_CHECKING:
    import dask.array as da

    from .schedulers import Scheduler

__all__ = ["COMPLETE", "MISSING_ZARR", "check_zarr_output", "import_zarr", "store_block", "write_zarr"]

#: The attribute that says every chunk has been written.
COMPLETE = "complete"
#: The one-line message of a missing zarr.
MISSING_ZARR = 'Zarr output needs zarr (3.0 or later), which is not installed: pip install "stabnoise[big]"'
#: Zarr's metadata document of a v3 store (present in every store this writer makes).
METADATA = "zarr.json"


def import_zarr() -> ModuleType:
    """The ``zarr`` package (version 3), or an ImportError naming the extra that installs it."""
    zarr = import_optional("zarr", MISSING_ZARR)
    if int(zarr.__version__.split(".")[0]) < 3:
        raise ImportError(MISSING_ZARR.replace("is not installed", f"and zarr {zarr.__version__} is installed"))
    return zarr


def check_zarr_output(path: str | os.PathLike[str], *, overwrite: bool) -> Path:
    """Refuse an existing output without `overwrite`, a folder that is not a Zarr store, or a missing folder.

    Also refuses a store that another render is writing (whose lock is held), where a store half
    replaced is no reason to refuse it as "not a Zarr store".
    """
    path = check_folder(Path(path))
    with _store_lock(path):
        return _check_store(path, overwrite)


def _check_store(path: Path, overwrite: bool) -> Path:
    if path.exists() or path.is_symlink():
        if not overwrite:
            raise InputError(f"output {str(path)!r} exists; pass overwrite (--overwrite) to replace it")
        if path.is_dir() and not (path / METADATA).is_file():
            raise InputError(f"output {str(path)!r} is a folder that is not a Zarr store; it is not replaced")
    return path


def _store_lock(path: Path) -> contextlib.AbstractContextManager[None]:
    """The lock of the store `path` (``.NAME.lock`` beside it), refused at once if another render holds it."""
    busy = f"output {str(path)!r} is being written by another render; try again when it has finished"
    return held_lock(path.with_name(f".{path.name}.lock"), busy=busy)


def _remove(path: Path) -> None:
    if path.is_dir() and not path.is_symlink():
        with contextlib.suppress(FileNotFoundError):
            os.unlink(path / METADATA)  # first: from here on it is no store at all
        shutil.rmtree(path)
    else:
        os.unlink(path)


def store_block(block: np.ndarray, region: tuple[slice, ...], path: str) -> None:
    """Write one block into its region of the Zarr array at `path` (a task, run where the block was made)."""
    zarr = import_zarr()
    zarr.open_array(path, mode="r+")[region] = block


def write_zarr(
    array: da.Array,
    path: str | os.PathLike[str],
    *,
    attributes: dict,
    scheduler: Scheduler,
    overwrite: bool = False,
    progress: Callable[[int], object] | None = None,
) -> Any:
    """Compute the dask `array` block by block into a new Zarr v3 store at `path`.

    Parameters
    ----------
    array : dask.array.Array
        The field; its blocks (regular, the last per axis may be smaller) become the store's chunks.
    path : str or Path
        The store (a folder), on a file system every worker of `scheduler` can write.
    attributes : dict
        JSON-compatible metadata for the array's attributes; :data:`COMPLETE` is added.
    scheduler : Scheduler
        Where the blocks are computed (:func:`stabnoise.io.schedulers.open_scheduler`).
    overwrite : bool
        Replace an existing store.
    progress : callable, optional
        Called with the number of chunks just finished.

    Returns
    -------
    zarr.Array
        The store's array, marked complete.

    Raises
    ------
    InputError
        Another render is writing the store, or the store exists and `overwrite` is not given.
    OSError
        A chunk could not be written (a full disk): the store has been removed (the message says so).

    Notes
    -----
    Interrupted (KeyboardInterrupt), the store is kept with the chunks that were finished and the
    attribute :data:`COMPLETE` false; failed, it is removed. See the module notes.
    """
    zarr = import_zarr()
    from zarr.codecs import BloscCodec

    path = check_folder(Path(path))
    chunks = tuple(sizes[0] for sizes in array.chunks)
    if any(any(s != c for s in sizes[:-1]) or sizes[-1] > c for sizes, c in zip(array.chunks, chunks)):
        raise InputError(f"a Zarr store needs regular chunks (the last per axis may be smaller); got {array.chunks}")
    dtype = np.dtype(array.dtype)
    with _store_lock(path):
        _check_store(path, overwrite)
        if path.exists() or path.is_symlink():
            _remove(path)
        try:
            target = zarr.create_array(
                store=str(path),
                shape=array.shape,
                chunks=chunks,
                dtype=dtype,
                compressors=BloscCodec(cname="zstd", clevel=1, shuffle="shuffle", typesize=dtype.itemsize),
                fill_value=np.nan if dtype.kind == "f" else 0,
                attributes={**attributes, COMPLETE: False},
                dimension_names=[f"axis_{k}" for k in range(array.ndim)],
            )
            graph, keys = block_tasks(array, f"stabnoise-zarr-{array.name}", store_block, str(path))
            for _ in scheduler.results(graph, keys, progress=progress):
                pass
            target.update_attributes({COMPLETE: True})
        except Exception as error:  # a full disk, a failed task: the tasks have ended, nothing is kept
            with contextlib.suppress(OSError):
                if path.exists() or path.is_symlink():
                    _remove(path)
            if isinstance(error, OSError) and error.errno is not None:
                left = "could not be removed" if path.exists() or path.is_symlink() else "was removed"
                raise OSError(
                    error.errno,
                    f"{error.strerror} ({error.filename or path}); the store {str(path)!r} "
                    f"could not be completed and {left}",
                ) from error
            raise
    return target
