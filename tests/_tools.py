"""The external programs the tests run: one registry of how each is found and why a test skips without it.

A test names the programs it needs with the ``tools`` marker (``@pytest.mark.tools("gcc", "glslang")``,
or :func:`needs`), takes a program's path from :func:`path`, or calls :func:`require` inside the test.
Where a program is missing the test skips with the registry's reason, which always says "not found":
``tests/conftest.py`` turns such skips into failures when ``STABNOISE_REQUIRE_TOOLS=1`` (CI installs every
program, so a broken install cannot pass).

This module imports nothing beyond the standard library at import time: ``blender_osl.py`` reads it from
Blender's Python too.
"""

from __future__ import annotations

import functools
import importlib.util
import os
import shutil
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

#: The tests folder, and the project's root above it (README.md, pyproject.toml).
TESTS = Path(__file__).resolve().parent
ROOT = TESTS.parent
#: The DDS reader the texture tests build with cargo (a crate of its own, its build output in its target/).
DDS_READER = TESTS / "dds_reader"


@dataclass(frozen=True)
class Tool:
    """An external program: how it is found, and the reason a test that needs it skips without it.

    Parameters
    ----------
    find : callable
        Returns the program's path (or command), or None where it is missing.
    missing : str
        The skip reason; it says "not found", which ``STABNOISE_REQUIRE_TOOLS=1`` turns into a failure.
    """

    find: Callable[[], str | None]
    missing: str


def _which(*names: str, variable: str | None = None) -> Callable[[], str | None]:
    """A finder: the environment `variable` when it is set, else the first of `names` on PATH."""

    def find() -> str | None:
        if variable and os.environ.get(variable):
            return os.environ[variable]
        return next((found for found in map(shutil.which, names) if found), None)

    return find


def _blender_python() -> str | None:
    """A Python that can import ``bpy``: ``$STABNOISE_BLENDER_PYTHON``, else this one if it has bpy."""
    configured = os.environ.get("STABNOISE_BLENDER_PYTHON")
    if configured:
        return configured
    return sys.executable if importlib.util.find_spec("bpy") is not None else None


_C_HEADER = "not found: cannot compile the exported C header"

#: Every external program a test runs, by the name tests use for it.
TOOLS = {
    "gcc": Tool(_which("gcc"), f"gcc {_C_HEADER}"),
    "g++": Tool(_which("g++"), f"g++ {_C_HEADER}"),
    "glslang": Tool(_which("glslangValidator"), "glslangValidator not found (Debian package glslang-tools)"),
    "naga": Tool(_which("naga"), "naga not found (cargo install naga-cli)"),
    "chromium": Tool(
        _which("chromium", "chromium-browser", variable="STABNOISE_CHROMIUM"),
        "headless Chromium not found (install Debian's chromium package, or set STABNOISE_CHROMIUM)",
    ),
    "cargo": Tool(_which("cargo"), "cargo not found (Debian package cargo): the DDS reader is the ddsfile crate"),
    "blender-python": Tool(
        _blender_python,
        "a Python with bpy (Blender as a module) not found: pip install bpy (Python 3.11) and set "
        "STABNOISE_BLENDER_PYTHON to that Python (.ci/run does)",
    ),
}


@functools.cache
def path(name: str) -> str | None:
    """The path of the program `name` (a key of :data:`TOOLS`), or None where it is not found."""
    return TOOLS[name].find()


def missing(*names: str) -> str | None:
    """The skip reason of the first of `names` that is not found, or None when all are."""
    return next((TOOLS[name].missing for name in names if path(name) is None), None)


def require(name: str) -> str:
    """The path of the program `name`; skips the calling test, with the registry's reason, without it."""
    import pytest

    found = path(name)
    if found is None:
        pytest.skip(TOOLS[name].missing)
    return found


def needs(*names: str):
    """The ``tools`` marker for `names`: the test skips, saying which is not found, where one is missing."""
    import pytest

    unknown = set(names) - set(TOOLS)
    if unknown:
        raise KeyError(f"no such tool in tests/_tools.py: {sorted(unknown)}")
    return pytest.mark.tools(*names)
