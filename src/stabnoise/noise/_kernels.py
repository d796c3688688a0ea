"""Compiled kernels of B-spline table noise: scattered points and the per-axis contraction of grids.

The loops are C (``_ckernels.c``, an extension module built at install), so nothing is compiled at the
first call and nothing is cached at run time: a read-only install without a home directory works as
any other. These are fast paths only; the plain-numpy kernels in :mod:`stabnoise.noise.bspline` are the
reference, and the tests compare both. :class:`~stabnoise.TableNoise` uses the compiled kernels when
:data:`AVAILABLE`, the reference otherwise.

Each kernel assumes checked, C-contiguous input (the Python layer does every check). Scattered points
read a *padded* table: the table extended periodically by ``order`` values at the end of every axis
(:func:`pad_table`), so the ``order + 1`` cells of an axis are always ``base .. base + order`` with
``base`` wrapped into ``[0, n)`` once per axis and point. The lattice index is split off in float64;
the fractions and weights then use the dtype of the padded table, so float32 noise is computed in
float32. The C loops release the GIL, and large inputs are split over a small thread pool; every output
depends only on its own inputs, so results are identical for any thread count and any split.

Environment
-----------
STABNOISE_NUM_THREADS
    Threads the kernels use (read at every call; default: the CPUs this process may run on). An
    environment variable rather than a function, so that the library and the ``stabnoise`` command
    take the same setting, as OpenMP's ``OMP_NUM_THREADS`` does.
STABNOISE_PURE_NUMPY
    ``1`` (read at import) makes :class:`~stabnoise.TableNoise` use the numpy reference even when the
    extension is built: the fallback path, testable on any install.
"""

from __future__ import annotations

import functools
import itertools
import os
import threading
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import numpy as np

from .._validation import InputError

if TYPE_CHECKING:
    from concurrent.futures import Executor

try:
    from . import _ckernels  # type: ignore[attr-defined]  # compiled, without a stub
except ImportError:  # built without a C compiler (the extension is optional): the numpy path remains
    _ckernels = None

__all__ = ["AVAILABLE", "BUILT", "PURE_NUMPY", "bspline_points", "contract_axis", "num_threads", "pad_table"]

#: True when the C extension was built and imports.
BUILT = _ckernels is not None

#: True when STABNOISE_PURE_NUMPY asks for the numpy reference kernels of every noise (read at import).
PURE_NUMPY: bool = os.environ.get("STABNOISE_PURE_NUMPY", "").strip() not in ("", "0")

#: True when TableNoise uses the compiled kernels: built, and STABNOISE_PURE_NUMPY not set.
AVAILABLE = BUILT and not PURE_NUMPY

#: Fewest outputs per thread: below it a thread costs more to start than it saves.
GRAIN = 32768


@functools.cache
def _cpus() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


def num_threads() -> int:
    """Threads the compiled kernels use: ``STABNOISE_NUM_THREADS``, by default the available CPUs."""
    text = os.environ.get("STABNOISE_NUM_THREADS", "").strip()
    if not text:
        return _cpus()
    if not text.isdigit() or int(text) < 1:
        raise InputError(f"STABNOISE_NUM_THREADS must be a positive integer; got {text!r}")
    return int(text)


_pool_lock = threading.Lock()
_pool: tuple[int, int, Executor] | None = None  # (process id, workers, executor): a forked child makes its own


def _executor(workers: int) -> Executor:
    global _pool
    with _pool_lock:
        if _pool is None or _pool[0] != os.getpid() or _pool[1] < workers:
            # Imported only once threads are used (it imports logging: start-up time).
            from concurrent.futures import ThreadPoolExecutor

            _pool = (os.getpid(), workers, ThreadPoolExecutor(workers, thread_name_prefix="stabnoise"))
        return _pool[2]


def _run(kernel: Callable[..., object], args: tuple[Any, ...], total: int, grain: int) -> None:
    """``kernel(*args, start, stop)`` over ``0 .. total``, split into up to num_threads() parts."""
    parts = min(num_threads(), total // max(grain, 1))
    if parts <= 1:
        kernel(*args, 0, total)
        return
    edges = [total * i // parts for i in range(parts + 1)]
    pool = _executor(parts - 1)
    futures = [pool.submit(kernel, *args, a, b) for a, b in itertools.pairwise(edges[1:])]
    try:
        kernel(*args, edges[0], edges[1])  # the calling thread takes the first part
    finally:
        for future in futures:
            future.result()


def pad_table(table: np.ndarray, order: int) -> np.ndarray:
    """`table` extended periodically by `order` values at the end of every axis (C-contiguous)."""
    return np.ascontiguousarray(np.pad(table, [(0, order)] * table.ndim, mode="wrap"))


def bspline_points(points: np.ndarray, padded: np.ndarray, order: int, lo: float, hi: float, out: np.ndarray) -> None:
    """Evaluate the B-spline at ``points`` (N, d) from a :func:`pad_table` table into ``out`` (N,).

    ``points``, ``padded`` and ``out`` share one dtype (float32 or float64), the arithmetic's; results
    are clipped to ``[lo, hi]``.
    """
    _run(_ckernels.points, (points, padded, order, float(lo), float(hi), out), points.shape[0], GRAIN)


def contract_axis(
    inp: np.ndarray, index: np.ndarray, weight: np.ndarray, out: np.ndarray, lo: float = -np.inf, hi: float = np.inf
) -> None:
    """``out[p, r, q] = sum_j weight[r, j] * inp[p, index[r, j], q]`` clipped to ``[lo, hi]`` (C-contiguous).

    ``index`` (int64) and ``weight`` have 3 (quadratic) or 4 (cubic) taps per output; ``inp``,
    ``weight`` and ``out`` share one dtype.
    """
    index = np.ascontiguousarray(index, dtype=np.int64)
    rows = out.shape[0] * out.shape[1]
    _run(_ckernels.contract, (inp, index, weight, float(lo), float(hi), out), rows, -(-GRAIN // out.shape[2]))
