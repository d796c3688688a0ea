"""A scheduler address is trusted code: what answers at a wrong one runs nothing, and tls:// with certificates."""

import contextlib
import json
import os
import pickle
import socket
import struct
import subprocess
import sys
import threading

import msgpack
import pytest

import stabnoise
from cli_helpers import run

pytest.importorskip("dask.array", reason="the big extra is not installed (pip install 'stabnoise[big]')")
zarr = pytest.importorskip("zarr", minversion="3", reason="zarr 3 (the big extra) is not installed")
distributed = pytest.importorskip("distributed", reason="dask.distributed (the big extra) is not installed")
pytest.importorskip("cryptography", reason="certificates are made with cryptography (a dependency of TLS in dask)")


class _CreatesFile:
    """Unpickled, it opens (and so creates) a file: the proof that a reply was deserialized."""

    def __init__(self, path):
        self.path = str(path)

    def __reduce__(self):
        return open, (self.path, "w")


def _message(*frames):
    """Frames as one dask.distributed message on the wire (total size, frame count and sizes, frames)."""
    prelude = struct.pack(f"Q{len(frames)}Q", len(frames), *map(len, frames))
    return struct.pack("Q", len(prelude) + sum(map(len, frames))) + prelude + b"".join(frames)


def _pickled(marker, field="x", **fields):
    """A message whose `field` is dask's form of a pickled object, one that creates `marker` when loaded."""
    header = msgpack.dumps({**fields, field: {"__Pickled__": 1}}, use_bin_type=True)
    sub = msgpack.dumps({"pickled-obj": pickle.dumps(_CreatesFile(marker)), "num-sub-frames": 0}, use_bin_type=True)
    return _message(header, sub)


HANDSHAKE = {"compression": None, "python": [3, 11, 0], "pickle-protocol": 5}
REPLIES = {
    "a pickle in the handshake": lambda marker: [_pickled(marker, **HANDSHAKE)] * 2,
    "a pickle in the identity": lambda marker: [_message(msgpack.dumps(HANDSHAKE)), _pickled(marker, field="type")],
    "a worker": lambda marker: [_message(msgpack.dumps(HANDSHAKE)), _message(msgpack.dumps({"type": "Worker"}))],
    "a web server": lambda marker: [b"HTTP/1.1 400 Bad Request\r\nContent-Length: 0\r\n\r\n"],
}


@pytest.fixture
def listener():
    """Start a listener on 127.0.0.1 that sends `replies` to whoever connects; yields a function of the replies."""
    server = socket.create_server(("127.0.0.1", 0))
    server.settimeout(10)

    def serve(replies):
        def answer():
            with contextlib.suppress(OSError):
                connection, _ = server.accept()
                with connection:
                    for reply in replies:
                        connection.sendall(reply)
                    connection.settimeout(2)
                    with contextlib.suppress(OSError):
                        while connection.recv(65536):
                            pass

        threading.Thread(target=answer, daemon=True).start()
        return f"tcp://127.0.0.1:{server.getsockname()[1]}"

    yield serve
    server.close()


@pytest.mark.parametrize("kind", list(REPLIES))
def test_what_answers_at_a_wrong_address_is_refused_without_running_what_it_sends(kind, listener, tmp_path, capsys):
    marker = tmp_path / "ran"
    address = listener(REPLIES[kind](marker))
    code, _, err = run(
        ["render", "default-2d", "--size", "32x32", "--scheduler", address, "-o", str(tmp_path / "f.zarr")], capsys
    )
    assert not marker.exists(), "the probe deserialized a pickle sent by the listener"
    assert code == 2 and f"--scheduler {address}: what answers there is not a Dask scheduler" in err, err
    assert err.count("\n") == 1
    assert not list(tmp_path.iterdir())


def test_the_probe_reads_a_real_schedulers_identity():
    from stabnoise.io.schedulers import probe_scheduler

    with distributed.LocalCluster(
        n_workers=1, threads_per_worker=1, processes=False, protocol="tcp://", host="127.0.0.1", dashboard_address=":0"
    ) as cluster:
        identity = probe_scheduler(cluster.scheduler_address)
    assert identity["type"] == "Scheduler" and identity["address"] == cluster.scheduler_address


# -------------------------------------------------------------------------------------------- stalls
def _read_message(connection):
    """The first frame of the next message a client sends, as msgpack (None if it is not plain msgpack)."""

    def exactly(size):
        data = b""
        while len(data) < size:
            chunk = connection.recv(size - len(data))
            if not chunk:
                raise OSError("closed")
            data += chunk
        return data

    (size,) = struct.unpack("Q", exactly(8))
    data = exactly(size)
    count, first = struct.unpack_from("QQ", data)
    with contextlib.suppress(Exception):
        return msgpack.loads(data[8 * (1 + count) : 8 * (1 + count) + first], strict_map_key=False)
    return None


#: How far a fake scheduler goes before it stops answering (and keeps the connections open).
STALLS = ("after the probe", "after the identity", "after the registration")


@pytest.fixture
def stalling_scheduler():
    """A listener on 127.0.0.1 that answers as a scheduler up to a point, then stops; yields a function of the point.

    It answers the probe's handshake and identity request on the first connection. "after the probe":
    later connections are accepted and get nothing; "after the identity": every connection gets the
    handshake and its identity requests answered, nothing else; "after the registration": a client's
    registration is answered too, and then no request (the count of workers) ever is.
    """
    server = socket.create_server(("127.0.0.1", 0))
    address = f"tcp://127.0.0.1:{server.getsockname()[1]}"
    identity = {
        "type": "Scheduler",
        "id": "Scheduler-fake",
        "address": address,
        "services": {},
        "started": 0.0,
        "workers": {},
    }
    stop, connections = threading.Event(), []

    def handle(connection, first, stall):
        with connection, contextlib.suppress(OSError):
            connection.settimeout(60)
            if not first and stall == "after the probe":
                while connection.recv(65536) and not stop.is_set():
                    pass
                return
            connection.sendall(_message(msgpack.dumps(HANDSHAKE)))
            while not stop.is_set():
                message = _read_message(connection)
                op = message.get("op") if isinstance(message, dict) else None
                if op == "identity":
                    connection.sendall(_message(msgpack.dumps(identity)))
                elif op == "register-client" and stall == "after the registration":
                    connection.sendall(_message(msgpack.dumps([{"op": "stream-start"}])))

    def serve(stall):
        def accept():
            first = True
            with contextlib.suppress(OSError):
                while not stop.is_set():
                    connection, _ = server.accept()
                    connections.append(connection)
                    threading.Thread(target=handle, args=(connection, first, stall), daemon=True).start()
                    first = False

        threading.Thread(target=accept, daemon=True).start()
        return address

    yield serve
    stop.set()
    server.close()
    for connection in connections:  # a client given up on, still connecting in its thread, ends at once
        with contextlib.suppress(OSError):
            connection.shutdown(socket.SHUT_RDWR)


def _within(seconds, function):
    """`function()`'s result or exception, failing the test if it has not returned after `seconds` (a hang)."""
    outcome = {}

    def call():
        try:
            outcome["result"] = function()
        except BaseException as error:  # noqa: BLE001 - handed to the test
            outcome["error"] = error

    thread = threading.Thread(target=call, daemon=True)
    thread.start()
    thread.join(seconds)
    assert outcome, f"still waiting after {seconds} s: a hang"
    return outcome


@pytest.mark.parametrize("stall", STALLS)
def test_a_scheduler_that_stalls_after_the_probe_is_an_error_within_the_timeout(stall, stalling_scheduler):
    from stabnoise.io.schedulers import open_scheduler

    address = stalling_scheduler(stall)

    def connect():
        with open_scheduler(address, timeout=1.0):
            raise AssertionError("a client was made")

    error = _within(60, connect).get("error")  # "after the registration" hung for ever
    assert isinstance(error, stabnoise.InputError), repr(error)
    assert str(error).startswith(
        f"--scheduler {address}: the scheduler answered who it is, then did not complete the connection within 1 s"
    ), error


@pytest.mark.slow
def test_a_render_on_a_stalled_scheduler_is_a_one_line_error_and_writes_nothing(stalling_scheduler, tmp_path):
    """The command as its user runs it, with the default timeout (5 s): no hang, a line naming the address."""
    address = stalling_scheduler("after the registration")
    code = "import sys; from stabnoise.cli.main import main; sys.argv[0] = 'stabnoise'; main()"
    argv = [
        sys.executable,
        "-c",
        code,
        "render",
        "default-2d",
        "--size",
        "32x32",
        "--scheduler",
        address,
        "-o",
        str(tmp_path / "f.zarr"),
    ]
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}
    done = subprocess.run(argv, capture_output=True, text=True, env=env, timeout=120)  # it used to hang for ever
    assert done.returncode == 2, (done.stdout, done.stderr)
    assert done.stderr.count("\n") == 1, done.stderr
    assert (
        f"--scheduler {address}: the scheduler answered who it is, then did not complete the connection "
        f"within 5 s" in done.stderr
    )
    assert not list(tmp_path.iterdir())


# -------------------------------------------------------------------------------------------- TLS
def _write_certificates(security, folder):
    """The PEM texts of a ``Security.temporary()`` as the files a --scheduler-security file names."""
    folder.mkdir()
    names = {"tls_ca_file": "ca.pem", "tls_client_cert": "client.pem", "tls_client_key": "client.key"}
    for key, name in names.items():
        (folder / name).write_text(getattr(security, key))
    return names


@pytest.fixture(scope="module")
def tls_cluster(tmp_path_factory):
    """A TLS LocalCluster (one in-process worker, a throwaway self-signed certificate) and a security file for it."""
    security = distributed.Security.temporary()
    folder = tmp_path_factory.mktemp("tls") / "certificates"
    names = _write_certificates(security, folder)
    (folder / "security.yaml").write_text("".join(f"{key}: {name}\n" for key, name in names.items()))
    with distributed.LocalCluster(
        n_workers=1,
        threads_per_worker=2,
        processes=False,
        protocol="tls://",
        security=security,
        host="127.0.0.1",
        dashboard_address=":0",
    ) as cluster:
        yield cluster.scheduler_address, folder


def _render(capsys, out, *options):
    return run(
        [
            "render",
            "default-2d",
            "--mode",
            "fbm",
            "--octaves",
            "3",
            "--size",
            "96x80",
            "--chunks",
            "32",
            "-o",
            str(out),
            *options,
        ],
        capsys,
    )


def _same_store(first, second):
    a, b = zarr.open_array(str(first), mode="r"), zarr.open_array(str(second), mode="r")
    return a[...].tobytes() == b[...].tobytes() and dict(a.attrs) == dict(b.attrs)


def test_tls_render_with_a_security_file_equals_the_render_here(tls_cluster, tmp_path, capsys):
    address, folder = tls_cluster
    assert address.startswith("tls://")
    code, stdout, err = _render(
        capsys, tmp_path / "tls.zarr", "--scheduler", address, "--scheduler-security", str(folder / "security.yaml")
    )
    assert code == 0, err
    assert "in 9 chunks" in stdout
    assert _render(capsys, tmp_path / "here.zarr")[0] == 0
    assert _same_store(tmp_path / "tls.zarr", tmp_path / "here.zarr")
    noise = stabnoise.FractalNoise(stabnoise.TableNoise.default(dim=2), octaves=3)
    values = zarr.open_array(str(tmp_path / "tls.zarr"), mode="r")[...]
    assert values.tobytes() == noise.grid((96, 80), dtype="float32").tobytes()


def test_tls_render_with_the_dask_config_and_a_json_file(tls_cluster, tmp_path, capsys):
    import dask

    address, folder = tls_cluster
    config = {
        "distributed.comm.tls.ca-file": str(folder / "ca.pem"),
        "distributed.comm.tls.client.cert": str(folder / "client.pem"),
        "distributed.comm.tls.client.key": str(folder / "client.key"),
    }
    with dask.config.set(config):
        code, _, err = _render(capsys, tmp_path / "config.zarr", "--scheduler", address)
    assert code == 0, err
    settings = tmp_path / "security.json"
    settings.write_text(
        json.dumps(
            {
                key: str(folder / name)
                for key, name in [
                    ("tls_ca_file", "ca.pem"),
                    ("tls_client_cert", "client.pem"),
                    ("tls_client_key", "client.key"),
                ]
            }
        )
    )
    code, _, err = _render(
        capsys, tmp_path / "json.zarr", "--scheduler", address, "--scheduler-security", str(settings)
    )
    assert code == 0, err
    assert _same_store(tmp_path / "config.zarr", tmp_path / "json.zarr")


def test_tls_without_certificates_is_a_one_line_error(tls_cluster, tmp_path, capsys):
    address, _ = tls_cluster
    code, _, err = _render(capsys, tmp_path / "f.zarr", "--scheduler", address)
    assert code == 2 and err.count("\n") == 1, err
    assert f"--scheduler {address} needs certificates: give --scheduler-security FILE" in err
    assert "distributed.comm.tls.ca-file" in err
    assert not list(tmp_path.iterdir())


@pytest.mark.parametrize("wrong", ["the certificate authority", "the client certificate"])
def test_tls_with_a_wrong_certificate_is_a_one_line_error(wrong, tls_cluster, tmp_path, capsys):
    address, folder = tls_cluster
    other = _write_certificates(distributed.Security.temporary(), tmp_path / "other")
    right = {
        "tls_ca_file": folder / "ca.pem",
        "tls_client_cert": folder / "client.pem",
        "tls_client_key": folder / "client.key",
    }
    files = dict(right)
    for key in ["tls_ca_file"] if wrong == "the certificate authority" else ["tls_client_cert", "tls_client_key"]:
        files[key] = tmp_path / "other" / other[key]
    settings = tmp_path / "security.yaml"
    settings.write_text("".join(f"{key}: {value}\n" for key, value in files.items()))
    code, _, err = _render(capsys, tmp_path / "f.zarr", "--scheduler", address, "--scheduler-security", str(settings))
    assert code == 2 and err.count("\n") == 1, err
    assert f"--scheduler {address}: the TLS handshake failed" in err and "check the certificates" in err, err
    assert not (tmp_path / "f.zarr").exists()


@pytest.mark.parametrize(
    ("text", "scheduler", "message"),
    [
        (
            "tls_ca_file: ca.pem\ntls_client_cert: client.pem\n",
            "tcp://127.0.0.1:8786",
            "--scheduler-security applies to a tls:// --scheduler address; got --scheduler tcp://127.0.0.1:8786",
        ),
        (
            "tls_ca_file: ca.pem\ntls_client_cert: client.pem\n",
            None,
            "--scheduler-security applies to a tls:// --scheduler address; got --scheduler threads",
        ),
        ("- ca.pem\n", "tls://127.0.0.1:8786", "must be a mapping naming tls_ca_file and tls_client_cert"),
        ("tls_ca_file: [unclosed\n", "tls://127.0.0.1:8786", "cannot be read as YAML or JSON"),
        (
            "tls_ca_file: ca.pem\ntls_client_cert: client.pem\ntls_worker_key: k\n",
            "tls://127.0.0.1:8786",
            "names tls_worker_key; it may name only tls_ca_file, tls_client_cert, tls_client_key",
        ),
        (
            "tls_ca_file: ca.pem\ntls_client_cert: missing.pem\n",
            "tls://127.0.0.1:8786",
            "tls_client_cert 'missing.pem' is not a file",
        ),
    ],
)
def test_bad_security_files_are_one_line_errors(text, scheduler, message, tmp_path, capsys):
    (tmp_path / "ca.pem").write_text("x")
    (tmp_path / "client.pem").write_text("x")
    settings = tmp_path / "security.yaml"
    settings.write_text(text)
    code, _, err = run(
        [
            "render",
            "default-2d",
            "--size",
            "32x32",
            *(["--scheduler", scheduler] if scheduler else []),
            "--scheduler-security",
            str(settings),
            "-o",
            str(tmp_path / "f.zarr"),
        ],
        capsys,
    )
    assert code == 2 and message in err and err.count("\n") == 1, err
    assert not (tmp_path / "f.zarr").exists()


def test_a_missing_security_file_is_a_one_line_error(tmp_path, capsys):
    code, _, err = run(
        [
            "render",
            "default-2d",
            "--size",
            "32x32",
            "--scheduler",
            "tls://127.0.0.1:8786",
            "--scheduler-security",
            str(tmp_path / "none.yaml"),
            "-o",
            str(tmp_path / "f.zarr"),
        ],
        capsys,
    )
    assert code == 2 and "none.yaml' cannot be read as YAML or JSON (FileNotFoundError" in err, err
    assert err.count("\n") == 1


def test_a_tls_scheduler_at_a_tcp_address_is_named(tls_cluster, tmp_path, capsys):
    address, _ = tls_cluster
    plain = address.replace("tls://", "tcp://")
    code, _, err = _render(capsys, tmp_path / "f.zarr", "--scheduler", plain)
    assert code == 2 and err.count("\n") == 1, err
    assert f"--scheduler {plain}: what answers there is not a Dask scheduler" in err
    assert "a TLS scheduler needs a tls:// address" in err
