"""Where the blocks of a big field are computed: dask's threads or processes, or a dask.distributed cluster.

A :class:`Scheduler` runs the tasks of a dask graph and hands their results back in the order asked
for, counting finished tasks for a progress bar. ``"threads"`` and ``"processes"`` are dask's local
schedulers (a thread pool, or a pool of worker processes that each import stabnoise once); any other
name is the address of a running ``dask.distributed`` scheduler (``tcp://host:8786``), reached with a
connect timeout so that an address where nothing answers fails in seconds instead of hanging.

Interrupting a run (Ctrl-C) stops handing out tasks: local pools finish the tasks already running and
drop the rest, a cluster cancels what it has not finished. The writers decide what the tasks that did
finish leave behind.
"""

from __future__ import annotations

import asyncio
import contextlib
import multiprocessing
import os
import re

from .._validation import InputError, import_optional

__all__ = ["CONNECT_TIMEOUT", "LOCAL_SCHEDULERS", "Scheduler", "block_tasks", "check_scheduler", "local_workers",
           "open_scheduler"]

#: dask's local schedulers by name.
LOCAL_SCHEDULERS = ("threads", "processes")
#: Seconds to wait for a distributed scheduler to answer before giving up.
CONNECT_TIMEOUT = 5.0

# protocol://anything (tcp, tls, ws, wss, inproc, ucx) or host:port
_ADDRESS = re.compile(r"^[a-z][a-z0-9+.-]*://\S+$|^[\w.-]+:\d+$")


def check_scheduler(spec: str) -> str:
    """`spec` as ``"threads"``, ``"processes"`` or a scheduler address; anything else is refused."""
    if not isinstance(spec, str) or not spec.strip():
        raise InputError(f"--scheduler must be threads, processes or a scheduler address; got {spec!r}")
    spec = spec.strip()
    if spec.lower() in LOCAL_SCHEDULERS:
        return spec.lower()
    if not _ADDRESS.match(spec):
        raise InputError(
            f"--scheduler must be threads, processes or the address of a dask.distributed scheduler "
            f"(such as tcp://127.0.0.1:8786); got {spec!r}"
        )
    return spec


def block_tasks(array, name: str, function, *args):
    """A graph with one task ``function(block, region, *args)`` per block of the dask `array`, and their keys.

    `region` is the block's place in the array (a tuple of slices); the keys are in C order of the blocks.
    """
    import numpy as np
    from dask.highlevelgraph import HighLevelGraph

    starts = [np.concatenate([[0], np.cumsum(sizes)]).astype(int) for sizes in array.chunks]
    layer = {}
    for index in np.ndindex(*array.numblocks):
        region = tuple(slice(int(s[i]), int(s[i + 1])) for s, i in zip(starts, index))
        layer[(name,) + index] = (function, (array.name,) + index, region, *args)
    graph = HighLevelGraph.from_collections(name, layer, dependencies=[array])
    return graph, list(layer)


def local_workers() -> int:
    """Tasks the local schedulers run at once: the CPUs this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


class Scheduler:
    """Runs dask graphs on one of the schedulers; made by :func:`open_scheduler`.

    Attributes
    ----------
    name : str
        ``"threads"``, ``"processes"`` or the address.
    workers : int
        Tasks that run at once (threads, processes or the cluster's worker threads).
    """

    def __init__(self, name, workers, get, client=None):
        self.name, self.workers, self._get, self._client = name, workers, get, client

    def results(self, graph, keys, *, window=None, progress=None):
        """Yield the results of the tasks `keys` of `graph`, in the order of `keys`.

        At most `window` results are computed ahead of the one being consumed (default: all of them
        at once, for tasks whose results are small). `progress(n)` is called as ``n`` more tasks finish.
        """
        keys = list(keys)
        window = len(keys) if window is None else max(1, int(window))
        if self._client is not None:
            yield from self._cluster_results(graph, keys, window, progress)
            return
        for start in range(0, len(keys), window):
            yield from self._get(graph, keys[start : start + window], progress)

    def _cluster_results(self, graph, keys, window, progress):
        pending = []  # futures in the order of keys
        submitted = 0
        try:
            while submitted < len(keys) or pending:
                if submitted < len(keys) and len(pending) < window:
                    batch = keys[submitted : submitted + window - len(pending)]
                    futures = self._client.get(graph, batch, sync=False)
                    for future in futures:
                        if progress is not None:
                            future.add_done_callback(lambda _: progress(1))
                    pending.extend(futures)
                    submitted += len(batch)
                    continue
                first = pending.pop(0)
                yield first.result()
                first.release()
        except BaseException:
            with contextlib.suppress(Exception):
                self._client.cancel(pending)
            raise


def _local_get(scheduler: str, pool, workers: int):
    """A ``get(graph, keys, progress)`` on dask's local scheduler `scheduler` over `pool`."""
    from dask.callbacks import Callback

    if scheduler == "threads":
        from dask.threaded import get
    else:
        from dask.multiprocessing import get

    def run(graph, keys, progress):
        wanted = set(keys)
        callbacks = ()
        if progress is not None:  # called by dask in this thread as each task's result comes back
            callbacks = (Callback(posttask=lambda key, result, dsk, state, worker: progress(1) if key in wanted
                                  else None),)
        with contextlib.ExitStack() as stack:
            for callback in callbacks:
                stack.enter_context(callback)
            return get(graph, keys, pool=pool, num_workers=workers)

    return run


def _probe(address: str, timeout: float) -> None:
    """Ask `address` who it is, all within `timeout` seconds; OSError unless a dask scheduler answers.

    ``distributed.Client`` bounds the connection but not the handshake after it, so a port held by
    something else (or a stuck process) would hang it; this bounds the whole exchange.
    """
    from distributed.comm import connect

    async def identify():
        comm = await connect(address, timeout=timeout)
        try:
            await comm.write({"op": "identity", "reply": True})
            return await comm.read()
        finally:
            comm.abort()

    try:
        reply = asyncio.run(asyncio.wait_for(identify(), timeout))
    except asyncio.TimeoutError:
        raise TimeoutError(f"no answer after {timeout:g} s") from None
    kind = reply.get("type") if isinstance(reply, dict) else None
    if kind != "Scheduler":
        raise OSError(f"it answered as {kind or 'something else'}, not as a dask scheduler")


@contextlib.contextmanager
def open_scheduler(spec: str, *, timeout: float = CONNECT_TIMEOUT):
    """Yield a :class:`Scheduler` for `spec` (see :func:`check_scheduler`); its pool or client is closed after.

    A distributed address needs ``dask.distributed`` (the ``big`` extra). An address where no scheduler
    answers within `timeout` seconds raises :class:`~stabnoise.InputError`.
    """
    spec = check_scheduler(spec)
    if spec == "threads":
        from concurrent.futures import ThreadPoolExecutor

        workers = local_workers()
        with ThreadPoolExecutor(workers) as pool:
            yield Scheduler(spec, workers, _local_get(spec, pool, workers))
        return
    if spec == "processes":
        from concurrent.futures import ProcessPoolExecutor

        workers = local_workers()
        # spawn: a fresh interpreter per worker, never a fork of a process holding threads and locks
        pool = ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn"))
        try:
            yield Scheduler(spec, workers, _local_get(spec, pool, workers))
        finally:
            pool.shutdown(wait=True, cancel_futures=True)
        return
    Client = import_optional(
        "distributed",
        f'--scheduler {spec} needs dask.distributed, which is not installed: pip install "stabnoise[big]"',
        error=InputError,
    ).Client
    try:
        _probe(spec, timeout)
        client = Client(spec, timeout=f"{timeout}s", set_as_default=False)
    except Exception as error:  # refused, timed out, or something that is not a dask scheduler answered
        raise InputError(
            f"--scheduler {spec}: no dask scheduler answered within {timeout:g} s ({type(error).__name__}: "
            f"{' '.join(str(error).split())[:160]}); start one (dask scheduler) or use threads or processes"
        ) from None
    try:
        workers = sum(client.nthreads().values())
        if workers == 0:
            raise InputError(f"--scheduler {spec}: the scheduler has no workers; start some (dask worker {spec})")
        yield Scheduler(spec, workers, None, client)
    finally:
        client.close()
