"""Asking an address who it is before a client is made, deserializing nothing it sends.

A scheduler address is trusted code: dask.distributed's scheduler sends its clients pickled results and
functions, which the client runs. Before a client is made, the address is asked who it is
(:func:`probe_scheduler`) over a plain socket, reading the reply as raw frames of msgpack with no pickle
and no extension types, so that whatever answers at a wrong address is refused without running
anything it sends. Only a reply that says it is a Dask scheduler leads to a client.
"""

from __future__ import annotations

import asyncio
import pickle
import ssl
import struct
import sys
from typing import TYPE_CHECKING, Any

from ._scheduler_address import CONNECT_TIMEOUT, check_scheduler, scheduler_security

if TYPE_CHECKING:
    from distributed.security import Security

__all__ = ["probe_scheduler"]

#: Bytes of a reply the address probe reads at most (a scheduler's identity without its workers is small).
PROBE_LIMIT = 1 << 20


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
