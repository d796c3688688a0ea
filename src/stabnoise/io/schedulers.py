"""Where the blocks of a big field are computed: dask's threads or processes, or a dask.distributed cluster.

A :class:`Scheduler` runs the tasks of a dask graph and hands their results back in the order asked
for, counting finished tasks for a progress bar. ``"threads"`` and ``"processes"`` are dask's local
schedulers (a thread pool, or a pool of worker processes that each import stabnoise once); any other
name is the address of a running ``dask.distributed`` scheduler (``tcp://host:8786``, or ``tls://`` with
certificates), reached with a connect timeout so that an address where nothing answers fails in seconds
instead of hanging, and one that answers who it is but then stalls fails within as many seconds again.

A scheduler address is trusted code: dask.distributed's scheduler sends its clients pickled results and
functions, which the client runs. Before a client is made, the address is asked who it is
(:func:`probe_scheduler`) over a plain socket, reading the reply as raw frames of msgpack with no pickle
and no extension types, so that whatever answers at a wrong address is refused without running
anything it sends. Only a reply that says it is a Dask scheduler leads to a client.

A ``tls://`` scheduler needs certificates: a file naming them (:func:`scheduler_security`, YAML or JSON
with ``tls_ca_file``, ``tls_client_cert`` and ``tls_client_key``) or Dask's config
(``distributed.comm.tls.ca-file``, ``distributed.comm.tls.client.cert``, ``distributed.comm.tls.client.key``),
made into a ``distributed.security.Security``.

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
import pickle
import re
import ssl
import struct
import sys
import threading
import time
from collections.abc import Callable, Collection, Iterable, Iterator
from pathlib import Path
from types import ModuleType
from typing import TYPE_CHECKING, Any

from .._validation import InputError, import_optional

if TYPE_CHECKING:
    import dask.array as da
    from dask.highlevelgraph import HighLevelGraph
    from dask.typing import Key
    from distributed import Client
    from distributed.security import Security

    #: A local scheduler's ``get(graph, keys, progress)``: the results of the tasks `keys`, in their order.
    LocalGet = Callable[[HighLevelGraph, list[Key], Callable[[int], object] | None], Any]

__all__ = [
    "CONNECT_TIMEOUT",
    "LOCAL_SCHEDULERS",
    "SECURITY_KEYS",
    "Scheduler",
    "block_tasks",
    "check_scheduler",
    "local_workers",
    "open_scheduler",
    "probe_scheduler",
    "scheduler_security",
]

#: dask's local schedulers by name.
LOCAL_SCHEDULERS = ("threads", "processes")
#: Seconds to wait for a distributed scheduler to answer before giving up.
CONNECT_TIMEOUT = 5.0

#: Bytes of a reply the address probe reads at most (a scheduler's identity without its workers is small).
PROBE_LIMIT = 1 << 20
#: What a --scheduler-security file names: the client's settings of ``distributed.security.Security``.
SECURITY_KEYS = ("tls_ca_file", "tls_client_cert", "tls_client_key")
#: Seconds a failed run waits at most for a cluster's running tasks of its graph to end.
SETTLE_TIMEOUT = 120.0

# tcp:// or tls:// and a host:port (an IPv6 host in brackets), or host:port (tcp)
_ADDRESS = re.compile(r"^(?:(?:tcp|tls)://)?(?:\[[0-9a-fA-F:.]+\]|[\w.-]+):\d+$")
_CONFIG_TLS = {
    "tls_ca_file": "distributed.comm.tls.ca-file",
    "tls_client_cert": "distributed.comm.tls.client.cert",
    "tls_client_key": "distributed.comm.tls.client.key",
}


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
            f"(tcp://host:port or tls://host:port, such as tcp://127.0.0.1:8786); got {spec!r}"
        )
    return spec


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


def scheduler_security(spec: str, security: str | os.PathLike[str] | Security | None = None) -> Security | None:
    """The ``distributed.security.Security`` to reach the scheduler `spec` with, or None for a ``tcp://`` one.

    Parameters
    ----------
    spec : str
        The scheduler (see :func:`check_scheduler`).
    security : str, Path or distributed.security.Security, optional
        A ``Security``, or a YAML or JSON file that names the client's certificates by the keys of
        :data:`SECURITY_KEYS` (``tls_client_key`` may be left out when the certificate file holds the
        key; relative paths are taken from the file's folder). Without it, a ``tls://`` scheduler is
        reached with Dask's config (``distributed.comm.tls.*``).

    Raises
    ------
    InputError
        `security` for a scheduler that is not ``tls://``, a file that cannot be read or names other
        keys or missing files, or a ``tls://`` scheduler without certificates.
    """
    address = check_scheduler(spec)
    tls = address.startswith("tls://")
    if security is not None and not tls:
        raise InputError(f"--scheduler-security applies to a tls:// --scheduler address; got --scheduler {spec}")
    if not tls:
        return None
    distributed = _import_distributed(spec)
    if isinstance(security, distributed.security.Security):
        return security
    # a Security has been returned above: what is left is a file name
    settings = None if security is None else _security_file(Path(security))  # type: ignore[arg-type]
    if settings is None:
        import dask

        settings = {key: dask.config.get(name, None) for key, name in _CONFIG_TLS.items()}
        if not (settings["tls_ca_file"] and settings["tls_client_cert"]):
            raise InputError(
                f"--scheduler {spec} needs certificates: give --scheduler-security FILE (naming "
                f"{', '.join(SECURITY_KEYS)}) or set Dask's config {', '.join(_CONFIG_TLS.values())}"
            )
    try:
        return distributed.security.Security(require_encryption=True, **settings)
    except Exception as error:  # a TLS version or cipher of Dask's config that this ssl refuses
        raise InputError(f"--scheduler {spec}: {_one_line(error)}") from None


def _security_file(path: Path) -> dict:
    """The certificate files named by the --scheduler-security file `path`, checked."""
    import yaml  # type: ignore[import-untyped]  # no type stubs are installed for PyYAML

    name = f"--scheduler-security {str(path)!r}"
    try:
        settings = yaml.safe_load(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, yaml.YAMLError) as error:
        raise InputError(f"{name} cannot be read as YAML or JSON ({_one_line(error)})") from None
    if not isinstance(settings, dict) or not {"tls_ca_file", "tls_client_cert"} <= set(settings):
        got = list(settings) if isinstance(settings, dict) else type(settings).__name__
        raise InputError(
            f"{name} must be a mapping naming tls_ca_file and tls_client_cert (and tls_client_key); got {got}"
        )
    unknown = sorted(map(str, set(settings) - set(SECURITY_KEYS)))
    if unknown:
        raise InputError(f"{name} names {', '.join(unknown)}; it may name only {', '.join(SECURITY_KEYS)}")
    files = {}
    for key, value in settings.items():
        file = path.parent / str(value) if isinstance(value, str) and value else None
        if file is None or not file.is_file():
            raise InputError(f"{name}: {key} {value!r} is not a file")
        files[key] = str(file)
    return files


def probe_scheduler(address: str, timeout: float = CONNECT_TIMEOUT, *, security: Security | None = None) -> dict:
    """Ask `address` who it is, all within `timeout` seconds, deserializing nothing it sends.

    The exchange is dask.distributed's handshake and an ``identity`` request, written and read as its
    frames on a plain socket (TLS for ``tls://``); only the first frame of each reply is decoded, as
    msgpack without extension types or object hooks, so no pickle and no code from the other end runs.
    ``distributed.Client`` would also unpickle what answers, and bounds the connection but not the
    handshake after it (a port held by something else or a stuck process would hang it).

    Parameters
    ----------
    address : str
        A ``tcp://`` or ``tls://`` address (see :func:`check_scheduler`).
    timeout : float
        Seconds for the whole exchange.
    security : distributed.security.Security, optional
        The certificates of a ``tls://`` address (see :func:`scheduler_security`).

    Returns
    -------
    dict
        The scheduler's identity (its ``type`` is ``"Scheduler"``).

    Raises
    ------
    TimeoutError
        Nothing answered within `timeout`.
    ssl.SSLError
        The TLS handshake failed (a certificate the other end or this one does not accept).
    ConnectionError
        What answers is not a Dask scheduler (the message says why), or the connection was refused.
    """
    from distributed.comm.addressing import parse_address, parse_host_port

    scheme, location = parse_address(check_scheduler(address))
    host, port = parse_host_port(location)
    context = None
    if scheme == "tls":
        # scheduler_security gives every tls:// address a Security (or refuses it)
        context = (security or scheduler_security(address)).get_connection_args("client")["ssl_context"]  # type: ignore[union-attr]

    async def identify() -> Any:
        reader, writer = await asyncio.open_connection(
            host, port, ssl=context, server_hostname=host if context else None
        )
        try:
            # the handshake a client sends (the pickle protocol is a number it offers; nothing is unpickled)
            writer.write(
                _frames(
                    {
                        "compression": None,
                        "python": list(sys.version_info[:3]),
                        "pickle-protocol": pickle.HIGHEST_PROTOCOL,
                    }
                )
            )
            writer.write(_frames({"op": "identity", "n_workers": 0, "reply": True}))
            await writer.drain()
            handshake = await _read_message(reader)
            if not isinstance(handshake, dict) or "pickle-protocol" not in handshake:
                raise ConnectionError("its first reply is not dask's handshake")
            reply = await _read_message(reader)
            if isinstance(reply, dict) and reply.get("status") == "uncaught-error":
                # an older scheduler takes no n_workers (distributed 2024.8, the lowest the big extra
                # allows): ask again without it (its identity then lists its workers, within PROBE_LIMIT)
                writer.write(_frames({"op": "identity", "reply": True}))
                await writer.drain()
                reply = await _read_message(reader)
            return reply
        except (asyncio.IncompleteReadError, ConnectionResetError, BrokenPipeError):
            if context:  # a TLS 1.3 server checks the client's certificate after the client's handshake ends
                raise ssl.SSLError(
                    "the other end closed the connection after the handshake: it does not accept "
                    "this client's certificate, or it is not a Dask scheduler"
                ) from None
            raise ConnectionError(
                "it closed the connection without answering as a scheduler; a TLS scheduler needs a tls:// address"
            ) from None
        finally:
            writer.transport.abort()

    try:
        reply = asyncio.run(asyncio.wait_for(identify(), timeout))
    except asyncio.TimeoutError:
        raise TimeoutError(f"no answer after {timeout:g} s") from None
    kind = reply.get("type") if isinstance(reply, dict) else None
    if kind != "Scheduler":
        raise ConnectionError(f"it answered as {kind if isinstance(kind, str) else 'something else'}")
    return reply


def _frames(message: object) -> bytes:
    """`message` as one dask.distributed message on the wire: its size, its frame count and size, its msgpack."""
    import msgpack  # type: ignore[import-untyped]  # msgpack ships no type information

    body = msgpack.dumps(message, use_bin_type=True)
    prelude = struct.pack("QQ", 1, len(body))
    return struct.pack("Q", len(prelude) + len(body)) + prelude + body


async def _read_message(reader: asyncio.StreamReader) -> Any:
    """The first frame of the next dask.distributed message from `reader`, decoded as plain msgpack."""
    import msgpack

    (size,) = struct.unpack("Q", await reader.readexactly(8))
    if not 16 <= size <= PROBE_LIMIT:
        raise ConnectionError("its reply is not a dask message")
    data = await reader.readexactly(size)
    (count,) = struct.unpack_from("Q", data)
    if not 1 <= count <= size // 8 - 1:
        raise ConnectionError("its reply is not a dask message")
    first = struct.unpack_from("Q", data, 8)[0]
    start = 8 * (1 + count)
    if start + first > size:
        raise ConnectionError("its reply is not a dask message")
    try:  # no object_hook and no ext_hook: dask's pickled and serialized objects stay inert data
        return msgpack.loads(data[start : start + first], raw=False, strict_map_key=False)
    except Exception:
        raise ConnectionError("its reply is not msgpack") from None


def _import_distributed(spec: str) -> ModuleType:
    return import_optional(
        "distributed",
        f'--scheduler {spec} needs dask.distributed, which is not installed: pip install "stabnoise[big]"',
        error=InputError,
    )


def _one_line(error: BaseException) -> str:
    return f"{type(error).__name__}: {' '.join(str(error).split())[:160]}"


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
