"""Where the blocks of a big field are computed: dask's threads or processes, or a dask.distributed cluster.

A :class:`Scheduler` runs the tasks of a dask graph and hands their results back in the order asked
for, counting finished tasks for a progress bar. ``"threads"`` and ``"processes"`` are dask's local
schedulers (a thread pool, or a pool of worker processes that each import stabnoise once); any other
name is the address of a running ``dask.distributed`` scheduler (``tcp://host:8786``, or ``tls://`` with
certificates), reached with a connect timeout so that an address where nothing answers fails in seconds
instead of hanging, and one that answers who it is but then stalls fails within as many seconds again.

What ``--scheduler`` names is checked, and the certificates of a ``tls://`` address found, in
:mod:`~stabnoise.io._scheduler_address` (:func:`~stabnoise.io._scheduler_address.check_scheduler`,
:func:`~stabnoise.io._scheduler_address.scheduler_security`); before a client is made, the address is
asked who it is without running anything it sends, in :mod:`~stabnoise.io._scheduler_probe`
(:func:`~stabnoise.io._scheduler_probe.probe_scheduler`). Their public names are importable from here too.

Interrupting a run (Ctrl-C) or a task that fails stops handing out tasks: local pools drop the tasks
not started, a cluster cancels what it has not finished, and in both the tasks already running are
waited for, so that when :meth:`Scheduler.results` raises no task of its graph runs any more. The
writers decide what the tasks that did finish leave behind.
"""

from __future__ import annotations

import asyncio
import concurrent.futures
import contextlib
import multiprocessing
import os
import ssl
import threading
import time
from collections.abc import Callable, Collection, Iterable, Iterator
from typing import TYPE_CHECKING, Any

from .._validation import InputError
from ._scheduler_address import CONNECT_TIMEOUT as CONNECT_TIMEOUT
from ._scheduler_address import LOCAL_SCHEDULERS as LOCAL_SCHEDULERS
from ._scheduler_address import SECURITY_KEYS as SECURITY_KEYS
from ._scheduler_address import _import_distributed, _one_line
from ._scheduler_address import check_scheduler as check_scheduler
from ._scheduler_address import scheduler_security as scheduler_security
from ._scheduler_probe import probe_scheduler as probe_scheduler

if TYPE_CHECKING:
    import dask.array as da
    from dask.highlevelgraph import HighLevelGraph
    from dask.typing import Key
    from distributed import Client
    from distributed.security import Security

    #: A local scheduler's ``get(graph, keys, progress)``: the results of the tasks `keys`, in their order.
    LocalGet = Callable[[HighLevelGraph, list[Key], Callable[[int], object] | None], Any]

__all__ = ["Scheduler", "block_tasks", "local_workers", "open_scheduler"]

#: Seconds a failed run waits at most for a cluster's running tasks of its graph to end.
SETTLE_TIMEOUT = 120.0


def block_tasks(
    array: da.Array,
    name: str,
    function: Callable[..., Any],
    *args: object,
) -> tuple[HighLevelGraph, list[Key]]:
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
    # a dask Array is a collection; its __dask_scheduler__ is declared otherwise than by dask's protocol
    graph = HighLevelGraph.from_collections(name, layer, dependencies=[array])  # type: ignore[list-item]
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

    _get: Any  # a LocalGet when there is no client, else None
    _client: Any  # a distributed Client, or None for a local pool

    def __init__(
        self,
        name: str,
        workers: int,
        get: LocalGet | None,
        client: Client | None = None,
        pool: _ThreadPool | _ProcessPool | None = None,
    ) -> None:
        self.name, self.workers, self._get, self._client, self._pool = name, workers, get, client, pool

    def results(
        self,
        graph: HighLevelGraph,
        keys: Iterable[Key],
        *,
        window: int | None = None,
        progress: Callable[[int], object] | None = None,
    ) -> Iterator[Any]:
        """Yield the results of the tasks `keys` of `graph`, in the order of `keys`.

        At most `window` results are computed ahead of the one being consumed (default: all of them
        at once, for tasks whose results are small). `progress(n)` is called as ``n`` more tasks finish.
        When a task fails or the run is interrupted, the tasks not started are dropped and those
        running are waited for before the error is raised.
        """
        keys = list(keys)
        window = len(keys) if window is None else max(1, int(window))
        try:
            if self._client is not None:
                yield from self._cluster_results(graph, keys, window, progress)
                return
            for start in range(0, len(keys), window):
                yield from self._get(graph, keys[start : start + window], progress)
        except BaseException:
            self._settle({key[0] if isinstance(key, tuple) else key for key in keys})
            raise

    def _cluster_results(
        self,
        graph: HighLevelGraph,
        keys: list[Key],
        window: int,
        progress: Callable[[int], object] | None,
    ) -> Iterator[Any]:
        pending: list[Any] = []  # futures in the order of keys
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

    def _settle(self, names: Iterable[object]) -> None:
        """Wait for the tasks of the graphs `names` that are still running (local pools: every task handed out)."""
        if self._pool is not None:
            self._pool.wait_started()
        elif self._client is not None:
            with contextlib.suppress(Exception):  # the cluster may be gone: nothing more to wait for
                self._client.run(_wait_for_tasks, sorted(map(str, names)), SETTLE_TIMEOUT)


async def _wait_for_tasks(names: Collection[str], timeout: float, dask_worker: Any = None) -> None:
    """On a worker, in its event loop: wait (at most `timeout` s) until no task of the graphs `names` runs."""
    deadline = time.monotonic() + timeout

    def running() -> bool:
        return any(
            str(task.key[0] if isinstance(task.key, tuple) else task.key) in names
            for task in dask_worker.state.all_running_tasks
        )

    while running() and time.monotonic() < deadline:
        await asyncio.sleep(0.02)  # the loop must run for the worker to see its tasks end


class _Started:
    """An executor that keeps its unfinished futures, so that a failed run can wait for them."""

    _lock: threading.Lock
    _unfinished: set[concurrent.futures.Future[Any]]

    def submit(self, *args: Any, **kwargs: Any) -> concurrent.futures.Future[Any]:
        # a mixin: submit is that of the executor class it is mixed with
        future = super().submit(*args, **kwargs)  # type: ignore[misc]
        with self._lock:
            self._unfinished.add(future)
        future.add_done_callback(self._finished)
        return future

    def _finished(self, future: concurrent.futures.Future[Any]) -> None:
        with self._lock:
            self._unfinished.discard(future)

    def wait_started(self) -> None:
        """Wait for the tasks handed to the pool (dask hands it no more than it has workers, all running)."""
        with self._lock:
            unfinished = list(self._unfinished)
        concurrent.futures.wait(unfinished)


class _ThreadPool(_Started, concurrent.futures.ThreadPoolExecutor):
    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self._lock, self._unfinished = threading.Lock(), set()


class _ProcessPool(_Started, concurrent.futures.ProcessPoolExecutor):
    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self._lock, self._unfinished = threading.Lock(), set()


def _local_get(scheduler: str, pool: _ThreadPool | _ProcessPool, workers: int) -> LocalGet:
    """A ``get(graph, keys, progress)`` on dask's local scheduler `scheduler` over `pool`."""
    from dask.callbacks import Callback

    get: Callable[..., Any]  # dask's threaded or multiprocessing get, whose signatures differ
    if scheduler == "threads":
        from dask.threaded import get
    else:
        from dask.multiprocessing import get

    def run(graph: HighLevelGraph, keys: list[Key], progress: Callable[[int], object] | None) -> Any:
        wanted = set(keys)
        callbacks: tuple[Callback, ...] = ()
        if progress is not None:  # called by dask in this thread as each task's result comes back
            callbacks = (
                Callback(posttask=lambda key, result, dsk, state, worker: progress(1) if key in wanted else None),
            )
        with contextlib.ExitStack() as stack:
            for callback in callbacks:
                stack.enter_context(callback)
            return get(graph, keys, pool=pool, num_workers=workers)

    return run


@contextlib.contextmanager
def open_scheduler(
    spec: str,
    *,
    timeout: float = CONNECT_TIMEOUT,
    security: str | os.PathLike[str] | Security | None = None,
) -> Iterator[Scheduler]:
    """Yield a :class:`Scheduler` for `spec` (see :func:`check_scheduler`); its pool or client is closed after.

    A distributed address needs ``dask.distributed`` (the ``big`` extra) and is trusted code: a
    scheduler runs code on its clients. It is first asked who it is without deserializing anything
    (:func:`probe_scheduler`); an address where no scheduler answers within `timeout` seconds, or where
    something else answers, raises :class:`~stabnoise.InputError`, and so does one whose client connection
    (the registration and the count of its workers) is not complete within `timeout` seconds more: at most
    twice `timeout` in all. `security` is that of :func:`scheduler_security` (for ``tls://``).
    """
    spec = check_scheduler(spec)
    security = scheduler_security(spec, security)
    if spec in LOCAL_SCHEDULERS:
        workers = local_workers()
        pool: _ThreadPool | _ProcessPool
        if spec == "threads":
            pool = _ThreadPool(workers)
        else:  # spawn: a fresh interpreter per worker, never a fork of a process holding threads and locks
            pool = _ProcessPool(workers, mp_context=multiprocessing.get_context("spawn"))
        try:
            yield Scheduler(spec, workers, _local_get(spec, pool, workers), pool=pool)
        finally:
            pool.shutdown(wait=True, cancel_futures=True)
        return
    Client = _import_distributed(spec).Client
    try:
        probe_scheduler(spec, timeout, security=security)
    except ssl.SSLError as error:
        raise InputError(
            f"--scheduler {spec}: the TLS handshake failed ({_one_line(error)}); check the certificates "
            f"(--scheduler-security or Dask's config distributed.comm.tls.*)"
        ) from None
    except ConnectionRefusedError as error:
        raise _no_answer(spec, timeout, error) from None
    except ConnectionError as error:
        raise InputError(
            f"--scheduler {spec}: what answers there is not a Dask scheduler ({error}); "
            f"give the address of a dask scheduler, or use threads or processes"
        ) from None
    except OSError as error:  # unreachable, timed out
        raise _no_answer(spec, timeout, error) from None
    try:
        client, workers = _connect(Client, spec, timeout, security)
    except TimeoutError:  # it answered who it is, then stopped answering: a stalled process or a port taken over
        raise InputError(
            f"--scheduler {spec}: the scheduler answered who it is, then did not complete the connection within "
            f"{timeout:g} s; check that it runs (dask scheduler) or use threads or processes"
        ) from None
    except Exception as error:  # it closed the connection between the probe and the client
        raise _no_answer(spec, timeout, error) from None
    try:
        if workers == 0:
            raise InputError(f"--scheduler {spec}: the scheduler has no workers; start some (dask worker {spec})")
        yield Scheduler(spec, workers, None, client)
    finally:
        client.close()


def _connect(Client: type[Client], spec: str, timeout: float, security: Security | None) -> tuple[Client, int]:
    """A client of the scheduler `spec` and its workers' thread count, all within `timeout` seconds.

    ``Client(timeout=)`` bounds each step of its connection (the connect, the scheduler's identity, the
    registration) on its own, and the worker count is a request without any bound: a scheduler that
    answers who it is and then stops answering would hang it. The client is made in a thread of its
    own and waited for at most `timeout` seconds in all; a client that is made after that is closed
    by that thread, which the caller does not wait for.

    Raises
    ------
    TimeoutError
        The connection was not complete within `timeout` seconds.
    """
    outcome: concurrent.futures.Future[tuple[Any, int]]  # the client (`Client` is the class given) and its workers
    abandoned: list[bool]
    lock, outcome, abandoned = threading.Lock(), concurrent.futures.Future(), []

    def connect() -> None:
        try:
            client = Client(spec, timeout=f"{timeout}s", set_as_default=False, security=security)
        except BaseException as error:
            outcome.set_exception(error)
            return
        try:
            workers = sum(client.nthreads(callback_timeout=timeout).values())
        except BaseException as error:
            with contextlib.suppress(Exception):
                client.close()
            outcome.set_exception(error)
            return
        with lock:
            if not abandoned:
                outcome.set_result((client, workers))
                return
        with contextlib.suppress(Exception):  # the caller has given up on it
            client.close()

    threading.Thread(target=connect, name=f"connect to {spec}", daemon=True).start()
    try:
        return outcome.result(timeout)
    except BaseException as error:  # the time is up, or Ctrl-C while waiting
        with lock:
            abandoned.append(True)
            if outcome.done() and outcome.exception() is None:  # made just now: the caller has it after all
                if isinstance(error, concurrent.futures.TimeoutError):
                    return outcome.result()
                outcome.result()[0].close()
        if isinstance(error, concurrent.futures.TimeoutError):
            raise TimeoutError(f"no complete connection after {timeout:g} s") from None
        raise


def _no_answer(spec: str, timeout: float, error: BaseException) -> InputError:
    return InputError(
        f"--scheduler {spec}: no dask scheduler answered within {timeout:g} s ({_one_line(error)}); "
        f"start one (dask scheduler) or use threads or processes"
    )
