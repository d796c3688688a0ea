"""Shipped tables: present, stabilized, reproducible from their seeds, loadable by name."""

import json

import numpy as np
import pytest
import scipy

import stabnoise
from stabnoise.defaults import (
    DEFAULT_TABLE_SEEDS,
    DEFAULT_TABLE_SHAPES,
    FLOAT32_DIMS,
    SHIPPED_PRESETS,
    generate_default_table,
)
from stabnoise.defaults import open_table as load_table
from stabnoise.io.export import export_table

BAND_LIMITS = {"default": "radial", "separable": "separable"}


@pytest.mark.parametrize("preset", SHIPPED_PRESETS)
@pytest.mark.parametrize("dim", [1, 2, 3, 4])
def test_shipped_table_is_stabilized(dim, preset):
    loaded = stabnoise.default_table(dim, preset)
    assert loaded.table.shape == DEFAULT_TABLE_SHAPES[dim] and loaded.bounds == (-1.0, 1.0)
    meta = loaded.metadata
    assert meta["seed"] == DEFAULT_TABLE_SEEDS[dim] and meta["method"] == "spectral" and meta["preset"] == preset
    assert loaded.periodic is True and loaded.band_limit == (BAND_LIMITS[preset] if dim > 1 else "separable")
    measured = stabnoise.measure(loaded)  # the table's declared kind: periodic AC, as it was stabilized
    assert measured.periodic and meta["after"]["ac_kind"] == "periodic"
    # the 4D files hold float32 values: rounding them moves CS (about 0 after stabilization) by a little
    cs_tolerance = 1e-8 * meta["before"]["cs"] if dim in FLOAT32_DIMS else None
    assert measured.cs == pytest.approx(meta["after"]["cs"], abs=cs_tolerance)
    assert measured.ac == pytest.approx(meta["after"]["ac"])
    assert loaded.table.dtype == np.float64
    for key in ("cs", "ac", "bl"):
        assert meta["after"][key] < 0.25 * meta["before"][key]


@pytest.mark.parametrize("preset", SHIPPED_PRESETS)
@pytest.mark.parametrize("dim", [1, 2])
def test_regenerating_gives_the_shipped_table(dim, preset):
    """The shipped 1D and 2D tables are what the default method makes from their seeds.

    With the numpy and scipy the tables were made with, the regenerated table is identical (on any
    number of cores: the optimizers run BLAS on one thread, whose sums do not depend on it). Other
    versions may round FFTs and BLAS products differently in the last bit, which sends the rank steps
    of the optimizer down another path: then the regenerated table must reach the same measures
    (within 5%, or within 1e-4 of the random table's value for terms driven to about zero).
    """
    shipped = stabnoise.default_table(dim, preset)
    regenerated = generate_default_table(dim, preset)
    meta = shipped.metadata
    if (meta["numpy_version"], meta["scipy_version"]) == (np.__version__, scipy.__version__):
        np.testing.assert_array_equal(regenerated.table, shipped.table)
    for key in ("cs", "ac", "bl"):
        floor = 1e-4 * meta["before"][key]
        assert getattr(regenerated.after, key) == pytest.approx(meta["after"][key], rel=0.05, abs=floor)


def test_table_noise_default_and_names():
    noise = stabnoise.TableNoise.default(dim=2)
    assert noise.period == (128, 128) and noise.range == (-1.0, 1.0)
    assert np.array_equal(load_table("default-3d").table, stabnoise.default_table(3).table)
    separable = load_table("separable-2d")
    assert separable.band_limit == "separable"
    assert np.array_equal(separable.table, stabnoise.default_table(2, preset="separable").table)
    assert not np.array_equal(separable.table, stabnoise.default_table(2).table)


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
