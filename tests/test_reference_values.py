"""The library against its frozen reference values (tests/data, made by scripts/make_reference_values.py).

The export tests (C header, Vulkan shaders, WebGL, OSL) read their expected values through :func:`frozen`,
so that a change moving the library and its exports together is caught here. Equality is exact for the
compiled kernels, except for values that go through the C math library (pow in the fBm band offsets, sin
and cos in the loop noise), allowed a relative 1e-12, and for the plain-numpy reference kernels, allowed
a few ulps (the script's LIBM_TOLERANCE and NUMPY_ULPS say why).
"""

from __future__ import annotations

import functools
import importlib.util
import json
from pathlib import Path

import numpy as np
import pytest

import stabnoise

DATA = Path(__file__).resolve().parent / "data"
SCRIPT = Path(__file__).resolve().parent.parent / "scripts" / "make_reference_values.py"


@functools.cache
def record() -> dict:
    """The frozen values' record: provenance, the calls per group, and the cases the export tests share."""
    return json.loads((DATA / "reference_values.json").read_text())


@functools.cache
def _arrays() -> dict:
    with np.load(DATA / "reference_values.npz") as data:
        return {key: data[key] for key in data.files}


def frozen(group: str) -> dict:
    """The frozen arrays of `group` (inputs and the library's values), by name."""
    prefix = f"{group}."
    found = {key[len(prefix) :]: value for key, value in _arrays().items() if key.startswith(prefix)}
    assert found, f"no group {group!r} in the frozen reference values"
    return found


@functools.cache
def _script():
    spec = importlib.util.spec_from_file_location("make_reference_values", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize("group", sorted(record()["groups"]))
def test_the_library_computes_the_frozen_values(group):
    """Every array of the group, recomputed by the library of the moment from the frozen inputs."""
    assert _script().differences(group, frozen(group), record()) == []


def test_the_frozen_inputs_are_the_ones_the_script_draws():
    """Tables and point sets in the file are what the script makes, so regenerating moves only the values."""
    for name, group in _script().groups().items():
        stored = frozen(name)
        for key, value in group["inputs"].items():
            assert stored[key].dtype == value.dtype and np.array_equal(stored[key], value), f"{name}.{key}"
    assert sorted(_script().groups()) == sorted(record()["groups"])


def test_the_files_are_small_and_say_where_they_come_from():
    assert sum(path.stat().st_size for path in DATA.iterdir()) < 1_000_000
    provenance = record()["provenance"]
    assert set(provenance) >= {"stabnoise", "git_commit", "numpy", "call"}
    assert provenance["stabnoise"] == stabnoise.__version__
    assert provenance["call"] == "python scripts/make_reference_values.py"


def test_the_shipped_tables_cover_every_dimension_preset_and_combinator():
    groups = record()["groups"]
    for preset in ("default", "separable"):
        for dim in (1, 2, 3, 4):
            outputs = groups[f"shipped_{preset}_{dim}d"]["outputs"]
            assert {"value", "value_float32", "gradient", "variant_1"} <= set(outputs)
            combinators = {"fbm", "turbulence", "ridged", "billow", "hybrid", "pingpong", "warp", "cellular"}
            assert (combinators <= set(outputs)) == (dim <= 3)
            assert ("loop" in outputs) == (dim >= 2)
    values = frozen("shipped_default_2d")
    assert values["cellular"].shape == (len(record()["cellular_c_cases"]), len(values["points"]))


def test_check_mode_finds_a_changed_value(monkeypatch, capsys):
    """``--check`` exits 1 naming the array when the library computes something else."""
    script = _script()
    changed = dict(frozen("c_header_1d"))
    changed["value"] = changed["value"] + 1e-9
    assert script.differences("c_header_1d", changed, record()) == ["c_header_1d.value"]
    one_group = {**record(), "groups": {"c_header_1d": record()["groups"]["c_header_1d"]}}
    monkeypatch.setattr(script, "load", lambda: ({"c_header_1d": changed}, one_group))
    assert script.main(["--check"]) == 1 and capsys.readouterr().out == "c_header_1d.value\n"
