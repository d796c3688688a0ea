"""The Table value: frozen, read-only, an array to numpy, and what it declares used by every stage."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

import stabnoise
from stabnoise import InputError, Table, as_table
from stabnoise.constraints import Constraints
from stabnoise.io.tables import load_table, save_table
from stabnoise.noise.variants import variant_group


@pytest.fixture(scope="module")
def result():
    """A small stabilization: periodic AC, the radial band limit and bounds other than the default."""
    return stabnoise.stabilize((16, 16), bounds=(0.0, 1.0), periodic=True, band_limit="radial", rng=5, max_iter=5)


def _declared(rng, **fields):
    values = rng.uniform(0.0, 1.0, (16, 16))
    return Table(values, **{"bounds": (0.0, 1.0), "periodic": True, "band_limit": "radial", **fields})


# --- the value ---------------------------------------------------------------------------------------


def test_a_table_is_frozen(rng):
    table = _declared(rng)
    with pytest.raises(dataclasses.FrozenInstanceError):
        table.bounds = (-1.0, 1.0)
    with pytest.raises(TypeError):
        table.metadata["seed"] = 1  # a read-only mapping
    changed = table.replace(periodic=False)
    assert changed.periodic is False and table.periodic is True and changed.values is not None


def test_values_are_read_only_and_the_array_given_stays_writable(rng):
    values = rng.uniform(-1, 1, (8, 8))
    table = Table(values)
    with pytest.raises(ValueError):
        table.values[0, 0] = 0.5
    assert values.flags.writeable and table.values.dtype == np.float64
    assert Table(values.astype(np.float32)).dtype == np.float32  # float32 stays float32
    integers = Table(np.arange(16).reshape(4, 4))
    assert integers.dtype == np.float64 and integers.stored_dtype == np.int64


def test_numpy_takes_a_table_as_its_values(rng):
    table = Table(rng.uniform(-1, 1, (4, 6)))
    assert np.asarray(table) is table.values or np.shares_memory(np.asarray(table), table.values)
    assert np.array_equal(np.asarray(table), table.values)
    assert np.asarray(table, dtype=np.float32).dtype == np.float32
    copied = np.array(table)  # a copy: writable
    copied[0, 0] = 7.0
    assert table.values[0, 0] != 7.0
    assert table.__array__(copy=True) is not table.values
    with pytest.raises(ValueError):
        table.__array__(np.float32, copy=False)
    assert float(np.sum(table)) == pytest.approx(float(table.values.sum()))
    assert (table.shape, table.ndim, table.size, table.dtype, len(table)) == ((4, 6), 2, 24, np.float64, 4)


def test_the_repr_shows_what_the_table_declares_not_its_values(rng):
    text = repr(_declared(rng))
    assert text == "Table(shape=(16, 16), dtype=float64, bounds=(0.0, 1.0), periodic=True, band_limit='radial')"


@pytest.mark.parametrize(
    ("fields", "message"),
    [
        ({"values": np.full((4, 4), np.nan)}, r"^Table values contains 16 NaN"),
        ({"values": np.zeros((2,) * 5)}, r"^Table values has 5 dimensions"),
        ({"values": np.zeros((4, 4)), "bounds": (1.0, 0.0)}, r"^bounds must satisfy lo < hi"),
        ({"values": np.zeros((4, 4)), "periodic": "yes"}, r"^periodic must be True or False"),
        ({"values": np.zeros((4, 4)), "band_limit": "round"}, r"^band_limit must be one of 'separable', 'radial'"),
        ({"values": np.zeros((4, 4)), "metadata": [1]}, r"^metadata must be a mapping"),
    ],
)
def test_a_table_checks_what_it_declares(fields, message):
    with pytest.raises(InputError, match=message):
        Table(**fields)


# --- as_table ----------------------------------------------------------------------------------------


def test_as_table_returns_a_table_unchanged(rng):
    table = _declared(rng)
    assert as_table(table) is table


def test_a_plain_array_declares_nothing_explicitly(rng):
    values = rng.uniform(-1, 1, (8, 8)).astype(np.float32)
    table = as_table(values)
    assert (table.bounds, table.periodic, table.band_limit, table.constraints, table.path) == (None,) * 5
    assert dict(table.metadata) == {} and table.stored_dtype == np.float32
    assert np.array_equal(table.values, values) and not table.values.flags.writeable
    assert table.resolve() == (stabnoise.DEFAULT_BOUNDS, False, "separable")  # the measures' defaults


def test_as_table_checks_values_naming_the_parameter():
    with pytest.raises(InputError, match=r"^initial table has shape \(3, 4\); every size must be even"):
        as_table(np.zeros((3, 4)), name="initial table")
    assert as_table(np.zeros((3, 4)), even=False).shape == (3, 4)
    with pytest.raises(InputError, match=r"^table has shape \(3, 4\); every size must be even"):
        as_table(Table(np.zeros((3, 4))))  # a Table of odd sizes is fine for noise, not for the measures


def test_a_stabilization_result_gives_its_table(result):
    table = as_table(result)
    assert isinstance(table, Table) and np.array_equal(table.values, result.table)
    assert (table.bounds, table.periodic, table.band_limit) == (result.bounds, True, "radial")
    assert dict(table.metadata) == result.metadata and table.constraints is None


# --- files -------------------------------------------------------------------------------------------


def test_a_loaded_npz_keeps_every_declared_field(tmp_path, rng):
    constraints = Constraints(pinned=[[2, 3]], pinned_values=[0.25])
    values = rng.uniform(0.0, 1.0, (8, 8)).astype(np.float32)
    metadata = {
        "bounds": [0.0, 1.0],
        "periodic": True,
        "band_limit": "radial",
        "seed": 7,
        "constraints": constraints.as_dict(),
    }
    path = save_table(tmp_path / "t.npz", values, metadata)
    loaded = load_table(path)
    assert isinstance(loaded, Table) and loaded.path == path
    assert (loaded.bounds, loaded.periodic, loaded.band_limit) == ((0.0, 1.0), True, "radial")
    assert loaded.constraints.as_dict() == constraints.as_dict() and loaded.stored_dtype == np.float32
    assert json.loads(json.dumps(dict(loaded.metadata))) == metadata
    again = load_table(save_table(tmp_path / "again.npz", loaded))  # a Table saves in its dtype, with its metadata
    assert again.path.read_bytes() == path.read_bytes()


def test_the_shipped_tables_are_tables():
    table = stabnoise.default_table(4)
    assert isinstance(table, Table) and table.dtype == np.float64 and table.stored_dtype == np.float32
    assert table.periodic is True and table.band_limit == "radial" and table.bounds == (-1.0, 1.0)
    assert not hasattr(table, "table")  # one name for the values: .values (.table is a result's, a noise's)


# --- every stage uses what the table declares -------------------------------------------------------


def test_measure_uses_the_declared_fields(rng):
    table = _declared(rng)
    explicit = stabnoise.measure(table.values, bounds=(0.0, 1.0), periodic=True, band_limit="radial")
    assert stabnoise.measure(table) == explicit
    assert stabnoise.measure(table, periodic=False) == stabnoise.measure(
        table.values, bounds=(0.0, 1.0), band_limit="radial"
    )


def test_stabilize_uses_the_declared_fields(rng):
    table = _declared(rng, band_limit="separable", constraints=Constraints(pinned=[[1, 1]], pinned_values=[0.5]))
    options = {"rng": 0, "max_iter": 3, "compare_unconstrained": False}
    declared = stabnoise.stabilize(table, **options)
    explicit = stabnoise.stabilize(
        table.values,
        bounds=(0.0, 1.0),
        periodic=True,
        band_limit="separable",
        constraints=Constraints(pinned=[[1, 1]], pinned_values=[0.5]),
        **options,
    )
    assert np.array_equal(declared.table, explicit.table) and declared.parameters == explicit.parameters
    assert declared.table[1, 1] == 0.5


def test_table_noise_uses_the_declared_fields(rng):
    table = _declared(rng)
    noise = stabnoise.TableNoise(table, rng=1)  # a circular AC declared: shifts and rotations to choose from
    explicit = stabnoise.TableNoise(table.values, bounds=(0.0, 1.0))
    assert noise.range == explicit.range == (0.0, 1.0)
    assert noise.variants_of() == variant_group((16, 16), periodic=True, band_limit="radial")
    assert explicit.variants_of() == variant_group((16, 16), periodic=False, band_limit="separable")
    chosen = noise.variant
    assert chosen is not None and np.array_equal(noise.table, chosen.apply(table.values))
    same = stabnoise.TableNoise(table).with_variant(chosen)  # the variant keeps what the table declares
    assert np.array_equal(same.grid((16, 16)), noise.grid((16, 16))) and same.variants_of() == noise.variants_of()


def test_a_plain_array_refuses_variants_and_says_how_to_declare(rng):
    values = rng.uniform(-1, 1, (16, 16))
    with pytest.raises(
        InputError,
        match=r"a plain array declares no AC kind; pass stabnoise\.Table\(values, "
        r"periodic=True, \.\.\.\) .* stabnoise\.io\.tables\.load_table",
    ):
        stabnoise.TableNoise(values, rng=1)
    assert stabnoise.TableNoise(Table(values, periodic=True), rng=1).variant is not None
    with pytest.raises(InputError, match=r"shifts need a table that declares a circular AC"):
        stabnoise.TableNoise(Table(values, periodic=False), rng=1)  # declared, so no hint about declaring


def test_export_table_uses_the_declared_fields(tmp_path, rng):
    table = _declared(rng, metadata={"seed": 3})
    declared = stabnoise.export_table(table, tmp_path / "declared.h", format="c")
    explicit = stabnoise.export_table(
        table.values, tmp_path / "explicit.h", format="c", bounds=(0.0, 1.0), metadata={"seed": 3}
    )
    for one, other in zip(declared, explicit):
        assert one.read_bytes() == other.read_bytes().replace(b"explicit", b"declared")


def test_export_table_of_a_result_is_that_of_its_table(tmp_path, result):
    first = stabnoise.export_table(result, tmp_path / "result.npy")
    second = stabnoise.export_table(result.as_table(), tmp_path / "table.npy")
    assert first[0].read_bytes() == second[0].read_bytes()
    assert first[1].read_bytes() == second[1].read_bytes().replace(b'"table.npy"', b'"result.npy"')
