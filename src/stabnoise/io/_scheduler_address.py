"""What ``--scheduler`` names, checked: a local scheduler or an address, and the certificates to reach it with.

:func:`check_scheduler` takes ``"threads"``, ``"processes"`` (dask's local schedulers) or the address of
a running ``dask.distributed`` scheduler (``tcp://host:8786``, or ``tls://`` with certificates) and
refuses anything else.

A ``tls://`` scheduler needs certificates: a file naming them (:func:`scheduler_security`, YAML or JSON
with ``tls_ca_file``, ``tls_client_cert`` and ``tls_client_key``) or Dask's config
(``distributed.comm.tls.ca-file``, ``distributed.comm.tls.client.cert``, ``distributed.comm.tls.client.key``),
made into a ``distributed.security.Security``.
"""

from __future__ import annotations

import os
import re
from pathlib import Path
from types import ModuleType
from typing import TYPE_CHECKING

from .._validation import InputError, import_optional

if TYPE_CHECKING:
    from distributed.security import Security

__all__ = ["CONNECT_TIMEOUT", "LOCAL_SCHEDULERS", "SECURITY_KEYS", "check_scheduler", "scheduler_security"]

#: dask's local schedulers by name.
LOCAL_SCHEDULERS = ("threads", "processes")
#: Seconds to wait for a distributed scheduler to answer before giving up.
CONNECT_TIMEOUT = 5.0

#: What a --scheduler-security file names: the client's settings of ``distributed.security.Security``.
SECURITY_KEYS = ("tls_ca_file", "tls_client_cert", "tls_client_key")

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


def _import_distributed(spec: str) -> ModuleType:
    return import_optional(
        "distributed",
        f'--scheduler {spec} needs dask.distributed, which is not installed: pip install "stabnoise[big]"',
        error=InputError,
    )


def _one_line(error: BaseException) -> str:
    return f"{type(error).__name__}: {' '.join(str(error).split())[:160]}"
