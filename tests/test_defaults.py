"""Shipped tables: present, stabilized, reproducible from their seeds, loadable by name."""

import functools
import json

import numpy as np
import pytest

import stabnoise
from stabnoise._platform import kernel_identity
from stabnoise.defaults import (
    DEFAULT_TABLE_SEEDS,
    DEFAULT_TABLE_SHAPES,
    FLOAT32_DIMS,
    SHIPPED_PRESETS,
    generate_default_table,
    kernels_differ,
    measures_differ,
)
from stabnoise.defaults import open_table as load_table
from stabnoise.io.export import export_table

BAND_LIMITS = {"default": "radial", "separable": "separable"}


@pytest.mark.parametrize("preset", SHIPPED_PRESETS)
@pytest.mark.parametrize("dim", [1, 2, 3, 4])
def test_shipped_table_is_stabilized(dim, preset):
    loaded = stabnoise.default_table(dim, preset)
    assert loaded.values.shape == DEFAULT_TABLE_SHAPES[dim] and loaded.bounds == (-1.0, 1.0)
    meta = loaded.metadata
    assert meta["seed"] == DEFAULT_TABLE_SEEDS[dim] and meta["method"] == "spectral" and meta["preset"] == preset
    assert loaded.periodic is True and loaded.band_limit == (BAND_LIMITS[preset] if dim > 1 else "separable")
    measured = stabnoise.measure(loaded)  # the table's declared kind: periodic AC, as it was stabilized
    assert measured.periodic and meta["after"]["ac_kind"] == "periodic"
    # the 4D files hold float32 values: rounding them moves CS (about 0 after stabilization) by a little
    cs_tolerance = 1e-8 * meta["before"]["cs"] if dim in FLOAT32_DIMS else None
    assert measured.cs == pytest.approx(meta["after"]["cs"], abs=cs_tolerance)
    assert measured.ac == pytest.approx(meta["after"]["ac"])
    assert loaded.values.dtype == np.float64
    for key in ("cs", "ac", "bl"):
        assert meta["after"][key] < 0.25 * meta["before"][key]


@functools.cache
def regenerated(dim, preset):
    """The shipped table of `dim` and `preset` made again from its seed (once per test session)."""
    return generate_default_table(dim, preset)


@pytest.mark.parametrize("preset", SHIPPED_PRESETS)
@pytest.mark.parametrize("dim", [1, 2])
def test_regenerated_table_reaches_the_shipped_measures(dim, preset):
    """On any machine the default method makes, from the seed, a table of the shipped measures.

    Other processors, and other numpy and scipy versions, round FFTs and BLAS products differently in the
    last bit, which sends the rank steps of the optimizer down another path: the table differs, its
    measures do not (within 5%, or within 1e-4 of the random table's value for terms driven to about zero).
    """
    shipped = stabnoise.default_table(dim, preset)
    assert measures_differ(shipped.metadata, regenerated(dim, preset)) == []


@pytest.mark.parametrize("preset", SHIPPED_PRESETS)
@pytest.mark.parametrize("dim", [1, 2, *(pytest.param(dim, marks=pytest.mark.slow) for dim in (3, 4))])
def test_regenerating_gives_the_shipped_table(dim, preset):
    """Where the kernels the table records are this machine's, the regenerated table is the shipped one.

    On any number of cores: the optimizers run BLAS on one thread, and the measures sum in an order that
    does not depend on it. Elsewhere the bytes are not compared (the 1D and 2D measures are, above), and
    the skip says why; the 3D and 4D tables (half a minute to a minute each) are made only to compare.
    """
    shipped = stabnoise.default_table(dim, preset)
    reason = kernels_differ(shipped.metadata)
    if reason is not None:
        pytest.skip(f"bytes not compared: {reason}")
    values = regenerated(dim, preset).table
    np.testing.assert_array_equal(values.astype(np.float32) if dim in FLOAT32_DIMS else values, shipped.values)


def test_measures_differ_names_the_terms_a_regeneration_misses():
    meta = stabnoise.default_table(1).metadata
    doubled = {**meta, "after": {**meta["after"], "ac": 2 * meta["after"]["ac"]}}
    assert [text.split()[0] for text in measures_differ(doubled, regenerated(1, "default"))] == ["AC"]


def test_kernels_of_a_result_are_this_machines():
    """A stabilization records the kernels it ran on; they are compared key by key."""
    result = stabnoise.stabilize((16,), rng=0, max_iter=2)
    assert kernels_differ(result.metadata) is None
    identity = result.metadata["kernels"]
    assert identity == kernel_identity() and identity["numpy"] == np.__version__
    assert identity["blas"] and all(
        set(core) == {"internal_api", "version", "architecture"} for core in identity["blas"]
    )
    assert "no kernel identity" in kernels_differ({})
    other = {**identity, "numpy_simd": {"baseline": [], "dispatched": []}}
    assert kernels_differ({"kernels": other}).startswith("the table was made with other kernels: numpy_simd ")


def test_table_noise_default_and_names():
    noise = stabnoise.TableNoise.default(dim=2)
    assert noise.period == (128, 128) and noise.range == (-1.0, 1.0)
    assert np.array_equal(load_table("default-3d").values, stabnoise.default_table(3).values)
    separable = load_table("separable-2d")
    assert separable.band_limit == "separable"
    assert np.array_equal(separable.values, stabnoise.default_table(2, preset="separable").values)
    assert not np.array_equal(separable.values, stabnoise.default_table(2).values)


def test_bad_dimension_or_preset():
    with pytest.raises(stabnoise.InputError, match="dim must be 1, 2, 3 or 4"):
        stabnoise.default_table(5)
    with pytest.raises(stabnoise.InputError, match="^preset must be one of 'default', 'separable'; got 'paper'$"):
        stabnoise.default_table(2, preset="paper")


def test_export_sidecar_measures_the_table_as_it_was_stabilized(tmp_path):
    """The sidecar's measures use the table's declared kind of AC: the same AC as its own metadata."""
    loaded = stabnoise.default_table(2)
    _, sidecar_path = export_table(loaded, tmp_path / "t.raw")
    sidecar = json.loads(sidecar_path.read_text())
    assert sidecar["measures"]["ac_kind"] == "periodic" and sidecar["measures"]["band_limit"] == loaded.band_limit
    assert sidecar["measures"]["ac"] == pytest.approx(sidecar["source"]["after"]["ac"])
