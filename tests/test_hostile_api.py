"""Every public function and class under hostile input: a clean result or a clean refusal, never a crash.

Each case passes one hostile value (wrong types, None, NaN and infinities, huge and tiny numbers, negative
and zero, empty, 0-d and 5D arrays, boolean and object arrays, integers beyond 64 bits) in one parameter
of one public call, every other argument valid. The call must either return a result (finite, of the
documented dtype and shape, inside the noise's documented range) or raise :class:`stabnoise.InputError`
or ``TypeError`` with a message naming the parameter; any other exception, and any warning (the cases run
with warnings as errors), fails. Every case is tiny, so none can hang.
"""

import dataclasses
import functools
import importlib.util
import json
import math
import os
import tempfile
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import stabnoise
from stabnoise import InputError, analysis, figures, filters, spectrum
from stabnoise._validation import MAX_SEED
from stabnoise.io import constraint_files, tables

#: The hostile values, by name. Arrays are built fresh for every case (a call must not see another's).
HOSTILE = {
    "none": lambda: None,
    "text": lambda: "seven",
    "object": lambda: object(),
    "nan": lambda: math.nan,
    "inf": lambda: math.inf,
    "-inf": lambda: -math.inf,
    "huge": lambda: 1e308,
    "-huge": lambda: -1e308,
    "tiny": lambda: 1e-308,
    "negative": lambda: -3.0,
    "zero": lambda: 0,
    "zero-float": lambda: 0.0,
    "true": lambda: True,
    "big-int": lambda: 2**64,
    "negative-int": lambda: -1,
    "bigger-int": lambda: 2**200,
    "complex": lambda: 1 + 2j,
    "empty": lambda: np.array([]),
    "0d": lambda: np.array(2.5),
    "5d": lambda: np.zeros((2, 2, 2, 2, 2)),
    "bool-array": lambda: np.ones((4, 4), dtype=bool),
    "object-array": lambda: np.array([1.0, None], dtype=object),
    "nan-array": lambda: np.full((4, 4), np.nan),
}

TABLE_2D = np.random.default_rng(1).uniform(-1, 1, (8, 8))
POINTS_2D = np.random.default_rng(2).uniform(-20, 20, (5, 2))
FIELD_2D = np.random.default_rng(3).standard_normal((8, 8))
FIELDS = np.random.default_rng(7).standard_normal((4, 16, 16))


def _source():
    return stabnoise.TableNoise(TABLE_2D)


#: Tiny settings of every comparison: one seed of one 16 x 16 tile.
TINY = {"seeds": 1, "tiles": 1, "size": 16}


@functools.cache
def _analysis():
    """A noise analysis of a tiny tile, for the figures."""
    return analysis.analyze_noise(lambda seed: stabnoise.ValueNoise((8, 8), rng=seed), name="value", tiles=1, size=16)


@functools.cache
def _comparison():
    """A comparison of a table alone (no noise kinds, so write_report draws no figure: fast)."""
    return stabnoise.compare(table=TABLE_2D, **TINY)


@functools.cache
def _drawn():
    return figures.samples_figure([_analysis()])


def _hashable(value):
    try:
        hash(value)
    except TypeError:
        return False
    return True


def _strict_sidecar(paths):
    """An export whose sidecar is strict JSON (no NaN or Infinity)."""
    sidecar = next(path for path in paths if path.name.endswith(".json"))
    json.loads(sidecar.read_text(), parse_constant=lambda name: pytest.fail(f"{sidecar.name} holds {name}"))


def _loads_back(path):
    """A table file save_table accepted: load_table reads it back, finite."""
    _finite(tables.load_table(path))


def _noise_kinds():
    """Small noises of every kind, for their methods."""
    source = _source()
    return {
        "table": source,
        "table-3d": stabnoise.TableNoise(np.random.default_rng(4).uniform(-1, 1, (4, 4, 4))),
        "value": stabnoise.ValueNoise((8, 8), rng=0),
        "wavelet": stabnoise.WaveletNoise((8, 8), rng=0),
        "perlin": stabnoise.PerlinNoise(dim=2),
        "cellular": stabnoise.CellularNoise(TABLE_2D),
        "gradient": stabnoise.TableGradientNoise([TABLE_2D, TABLE_2D[::-1]]),
        "fbm": stabnoise.FractalNoise(source, octaves=2),
        "ridged": stabnoise.MultifractalNoise(source, octaves=2),
        "pingpong": stabnoise.MultifractalNoise(source, mode="pingpong", octaves=2),
        "warp": stabnoise.DomainWarpNoise(source, octaves=1),
        "loop": stabnoise.LoopNoise(stabnoise.TableNoise(np.random.default_rng(5).uniform(-1, 1, (4, 4, 4)))),
    }


NOISES = _noise_kinds()


def _check_noise(noise):
    """A noise a constructor accepted: its values at points and on a grid are finite and inside its range."""
    lo, hi = noise.range
    assert math.isfinite(lo) and math.isfinite(hi) and lo <= hi, noise.range
    points = np.random.default_rng(6).uniform(-10, 10, (16, noise.dim))
    for values in (noise(points), noise.grid((4,) * noise.dim), noise.gradient(points)):
        assert np.all(np.isfinite(values))
    values = noise(points)
    assert values.dtype == np.float64 and values.shape == (16,)
    assert lo <= values.min() and values.max() <= hi, (noise.range, values.min(), values.max())


def _finite(value, depth=0):
    """Every number in a result (arrays, floats, dataclasses, dicts, sequences) is finite."""
    if depth > 6:
        return
    if isinstance(value, stabnoise.noise.Noise):
        _check_noise(value)
    elif isinstance(value, np.ndarray):
        if value.dtype.kind in "fc":
            assert np.all(np.isfinite(value)), "result holds NaN or infinite values"
    elif isinstance(value, float):
        assert math.isfinite(value), f"result {value!r} is not finite"
    elif dataclasses.is_dataclass(value) and not isinstance(value, type):
        for field in dataclasses.fields(value):
            _finite(getattr(value, field.name), depth + 1)
    elif isinstance(value, dict):
        for item in value.values():
            _finite(item, depth + 1)
    elif isinstance(value, (list, tuple)):
        for item in value:
            _finite(item, depth + 1)


def _in_range(noise):
    """The check of a noise's evaluation: finite, float32/float64, inside the documented range."""

    def check(values):
        assert isinstance(values, np.ndarray) and values.dtype in (np.float32, np.float64)
        assert np.all(np.isfinite(values))
        if values.size:
            lo, hi = noise.range
            assert lo <= values.min() and values.max() <= hi

    return check


def _finite_gradient(values):
    assert isinstance(values, np.ndarray) and values.dtype in (np.float32, np.float64)
    assert np.all(np.isfinite(values))


# ----------------------------------------------------------------------------------------- the slots
# A slot is (label, parameter name the refusal must mention, call of one hostile value, check of a result).
def _slots(tmp):
    T, P, S = TABLE_2D, POINTS_2D, _source()
    slots = [
        # noise constructors
        ("TableNoise.table", "table", lambda v: stabnoise.TableNoise(v), _finite),
        ("TableNoise.order", "order", lambda v: stabnoise.TableNoise(T, order=v), _finite),
        ("TableNoise.bounds", "bounds", lambda v: stabnoise.TableNoise(T, bounds=v), _finite),
        ("TableNoise.bounds-pair", "bounds", lambda v: stabnoise.TableNoise(T, bounds=(-1.0, v)), _finite),
        ("TableNoise.rng", "rng", lambda v: stabnoise.TableNoise(T, rng=v), _finite),
        ("ValueNoise.shape", "shape", lambda v: stabnoise.ValueNoise(v), _finite),
        ("ValueNoise.bounds", "bounds", lambda v: stabnoise.ValueNoise((8, 8), bounds=(v, 1.0)), _finite),
        ("ValueNoise.rng", "rng", lambda v: stabnoise.ValueNoise((8, 8), rng=v), _finite),
        ("WaveletNoise.shape", "shape", lambda v: stabnoise.WaveletNoise(v), _finite),
        ("WaveletNoise.order", "order", lambda v: stabnoise.WaveletNoise((8, 8), order=v), _finite),
        ("PerlinNoise.dim", "dim", lambda v: stabnoise.PerlinNoise(dim=v), _finite),
        ("PerlinNoise.kind", "kind", lambda v: stabnoise.PerlinNoise(kind=v), _finite),
        ("CellularNoise.table", "table", lambda v: stabnoise.CellularNoise(v), _finite),
        ("CellularNoise.jitter", "jitter", lambda v: stabnoise.CellularNoise(T, jitter=v), _finite),
        ("CellularNoise.cell_return", "cell_return", lambda v: stabnoise.CellularNoise(T, cell_return=v), _finite),
        ("CellularNoise.distance", "distance", lambda v: stabnoise.CellularNoise(T, distance=v), _finite),
        ("TableGradientNoise.tables", "table", lambda v: stabnoise.TableGradientNoise([TABLE_2D, v]), _finite),
        ("FractalNoise.source", "source", lambda v: stabnoise.FractalNoise(v), _finite),
        ("FractalNoise.octaves", "octaves", lambda v: stabnoise.FractalNoise(S, octaves=v), _finite),
        (
            "FractalNoise.lacunarity",
            "lacunarity",
            lambda v: stabnoise.FractalNoise(S, octaves=3, lacunarity=v),
            _finite,
        ),
        ("FractalNoise.gain", "gain", lambda v: stabnoise.FractalNoise(S, octaves=3, gain=v), _finite),
        ("FractalNoise.weights", "weights", lambda v: stabnoise.FractalNoise(S, octaves=2, weights=[1.0, v]), _finite),
        ("FractalNoise.weights-array", "weights", lambda v: stabnoise.FractalNoise(S, octaves=2, weights=v), _finite),
        (
            "FractalNoise.variance",
            "variance",
            lambda v: stabnoise.FractalNoise(S, octaves=2, normalize=True, variance=v),
            _finite,
        ),
        ("FractalNoise.mode", "mode", lambda v: stabnoise.FractalNoise(S, mode=v), _finite),
        ("ridged.offset", "offset", lambda v: stabnoise.MultifractalNoise(S, octaves=3, offset=v), _finite),
        ("ridged.ridge_gain", "ridge_gain", lambda v: stabnoise.MultifractalNoise(S, octaves=3, ridge_gain=v), _finite),
        (
            "hybrid.offset",
            "offset",
            lambda v: stabnoise.MultifractalNoise(S, mode="hybrid", octaves=3, offset=v),
            _finite,
        ),
        (
            "pingpong.strength",
            "strength",
            lambda v: stabnoise.MultifractalNoise(S, mode="pingpong", octaves=3, strength=v),
            _finite,
        ),
        ("billow.gain", "gain", lambda v: stabnoise.MultifractalNoise(S, mode="billow", octaves=3, gain=v), _finite),
        (
            "DomainWarpNoise.amplitude",
            "amplitude",
            lambda v: stabnoise.DomainWarpNoise(S, octaves=2, amplitude=v),
            _finite,
        ),
        ("DomainWarpNoise.warp", "warp", lambda v: stabnoise.DomainWarpNoise(S, v if v is not None else 1), _finite),
        ("LoopNoise.source", "source", lambda v: stabnoise.LoopNoise(v), _finite),
        ("LoopNoise.length", "length", lambda v: stabnoise.LoopNoise(NOISES["table-3d"], length=v), _finite),
        # functional forms and the registry
        ("fbm.points", "points", lambda v: stabnoise.fbm(S, v, octaves=2), _in_range(NOISES["fbm"])),
        ("turbulence.octaves", "octaves", lambda v: stabnoise.turbulence(S, P, octaves=v), _finite),
        (
            "ridged_multifractal.points",
            "points",
            lambda v: stabnoise.ridged_multifractal(S, v, octaves=2),
            _in_range(NOISES["ridged"]),
        ),
        ("billow.points", "points", lambda v: stabnoise.billow(S, v, octaves=2), _finite),
        (
            "hybrid_multifractal.offset",
            "offset",
            lambda v: stabnoise.hybrid_multifractal(S, P, octaves=2, offset=v),
            _finite,
        ),
        ("pingpong.points", "points", lambda v: stabnoise.pingpong(S, v, octaves=2), _in_range(NOISES["pingpong"])),
        ("domain_warp.amplitude", "amplitude", lambda v: stabnoise.domain_warp(S, P, octaves=1, amplitude=v), _finite),
        ("builtin_noise.name", "name", lambda v: stabnoise.builtin_noise(v), _finite),
        ("builtin_noise.dim", "dim", lambda v: stabnoise.builtin_noise("value", dim=v, period=8), _finite),
        ("builtin_noise.period", "period", lambda v: stabnoise.builtin_noise("value", period=v), _finite),
        ("builtin_noise.rng", "rng", lambda v: stabnoise.builtin_noise("value", period=8, rng=v), _finite),
        ("fractal_noise.mode", "mode", lambda v: stabnoise.fractal_noise(v, S), _finite),
        ("fractal_noise.source", "source", lambda v: stabnoise.fractal_noise("fbm", v), _finite),
        ("table_noise.table", "table", lambda v: stabnoise.noise.table_noise("table", v), _finite),
        ("default_table.dim", "dim", lambda v: stabnoise.default_table(v), _finite),
        ("default_table.preset", "preset", lambda v: stabnoise.default_table(2, preset=v), _finite),
        # measures
        ("measure.table", "table", lambda v: stabnoise.measure(v), _finite),
        ("measure.bounds", "bounds", lambda v: stabnoise.measure(T, bounds=(-1.0, v)), _finite),
        ("measure.buckets", "buckets", lambda v: stabnoise.measure(T, buckets=v), _finite),
        ("measure.periodic", "periodic", lambda v: stabnoise.measure(T, periodic=v), _finite),
        ("measure.band_limit", "band_limit", lambda v: stabnoise.measure(T, band_limit=v), _finite),
        ("cs.table", "table", lambda v: stabnoise.cs(v), _finite),
        ("ac.table", "table", lambda v: stabnoise.ac(v), _finite),
        ("ac.smoothing", "smoothing", lambda v: stabnoise.ac(T, gradient=True, smoothing=v), _finite),
        ("bl.table", "table", lambda v: stabnoise.bl(v), _finite),
        ("chi_squared.table", "table", lambda v: stabnoise.chi_squared(v), _finite),
        ("autocorrelation.table", "table", lambda v: stabnoise.autocorrelation(v), _finite),
        ("analyze_table.table", "table", lambda v: stabnoise.analyze_table(v), _finite),
        ("analyze_table.sigmas", "sigmas", lambda v: stabnoise.analyze_table(T, sigmas=v), _finite),
        # the stabilizer, on tiny tables with few iterations
        ("stabilize.initial", "initial", lambda v: stabnoise.stabilize(v, max_iter=2, rng=0), _finite),
        ("stabilize.shape", "initial", lambda v: stabnoise.stabilize((16, v), max_iter=2, rng=0), _finite),
        (
            "stabilize.weights",
            "weights",
            lambda v: stabnoise.stabilize((16,), weights=(1.0, 1.0, v), max_iter=2, rng=0),
            _finite,
        ),
        (
            "stabilize.weights-all",
            "weights",
            lambda v: stabnoise.stabilize((16,), weights=(v, v, v), max_iter=2, rng=0),
            _finite,
        ),
        (
            "stabilize.bounds",
            "bounds",
            lambda v: stabnoise.stabilize((16,), bounds=(-1.0, v), max_iter=2, rng=0),
            _finite,
        ),
        ("stabilize.max_iter", "max_iter", lambda v: stabnoise.stabilize((16,), max_iter=v, rng=0), _finite),
        ("stabilize.rng", "rng", lambda v: stabnoise.stabilize((16,), max_iter=2, rng=v), _finite),
        ("stabilize.buckets", "buckets", lambda v: stabnoise.stabilize((16,), max_iter=2, rng=0, buckets=v), _finite),
        ("stabilize.method", "method", lambda v: stabnoise.stabilize((16,), max_iter=2, rng=0, method=v), _finite),
        ("stabilize.preset", "preset", lambda v: stabnoise.stabilize((16,), max_iter=2, rng=0, preset=v), _finite),
        # filters and spectra
        ("downsample.x", "x", lambda v: stabnoise.downsample(v), _finite),
        ("downsample.axis", "axis", lambda v: stabnoise.downsample(FIELD_2D, axis=v), _finite),
        ("upsample.x", "x", lambda v: stabnoise.upsample(v), _finite),
        ("upsample.axis", "axis", lambda v: stabnoise.upsample(FIELD_2D, axis=v), _finite),
        ("down_up.x", "x", lambda v: stabnoise.down_up(v), _finite),
        ("band_limit_projection.x", "x", lambda v: stabnoise.band_limit_projection(v), _finite),
        ("filters.downsample_axis", "x", lambda v: filters.downsample(v, axis=0), _finite),
        ("power_spectrum.fields", "fields", lambda v: stabnoise.power_spectrum(v), _finite),
        ("power_spectrum.spacing", "spacing", lambda v: stabnoise.power_spectrum(FIELD_2D, spacing=v), _finite),
        ("power_spectrum.window", "window", lambda v: stabnoise.power_spectrum(FIELD_2D, window=v), _finite),
        ("radial_profile.spectrum", "spectrum", lambda v: stabnoise.radial_profile(v), _finite),
        ("spectrum.radial_profile", "spectrum", lambda v: spectrum.radial_profile(v), _finite),
        # constraints
        ("Constraints.points", "points", lambda v: stabnoise.Constraints(v, [0.1]), _finite),
        ("Constraints.point-coordinate", "point", lambda v: stabnoise.Constraints([[1.5, v]], [0.1]), _finite),
        ("Constraints.values", "value", lambda v: stabnoise.Constraints([[1.5, 2.5]], v), _finite),
        (
            "Constraints.gradients",
            "gradient",
            lambda v: stabnoise.Constraints([[1.5, 2.5]], [0.1], [[0.0, v]]),
            _finite,
        ),
        ("Constraints.pinned", "pinned", lambda v: stabnoise.Constraints(pinned=v, pinned_values=[0.1]), _finite),
        (
            "Constraints.pinned-index",
            "pinned",
            lambda v: stabnoise.Constraints(pinned=[[1, v]], pinned_values=[0.1]),
            _finite,
        ),
        (
            "Constraints.system",
            "constraints",
            lambda v: stabnoise.Constraints([[1.5, v]], [0.1]).system((8, 8), (-1.0, 1.0)),
            lambda result: None,
        ),
        ("Constraints.from_dict", "constraints", lambda v: stabnoise.Constraints.from_dict(v), _finite),
        # exports and reports
        (
            "export_table.table",
            "table",
            lambda v: stabnoise.export_table(v, tmp / "t.npy", overwrite=True),
            lambda result: None,
        ),
        (
            "export_table.format",
            "format",
            lambda v: stabnoise.export_table(T, tmp / "t.npy", format=v, overwrite=True),
            lambda result: None,
        ),
        (
            "export_table.bounds",
            "bounds",
            lambda v: stabnoise.export_table(T, tmp / "t.npy", bounds=(-1.0, v), overwrite=True),
            lambda result: None,
        ),
        (
            "write_report.comparison",
            "comparison",
            lambda v: stabnoise.write_report(v, tmp / "report"),
            lambda result: None,
        ),
        (
            "export_table.name",
            "name",
            lambda v: stabnoise.export_table(T, tmp / "t.glsl", name=v, overwrite=True),
            lambda result: None,
        ),
        (
            "export_table.binding",
            "binding",
            lambda v: stabnoise.export_table(T, tmp / "t.wgsl", binding=v, overwrite=True),
            lambda result: None,
        ),
        (
            "export_table.output",
            "output",
            lambda v: stabnoise.export_table(T, v, format="npy", overwrite=True),
            lambda result: None,
        ),
        ("load_constraints.path", "constraints", lambda v: constraint_files.load_constraints(v), _finite),
        # analyses, on tiny fields
        ("analyze_fields.fields", "fields", lambda v: stabnoise.analyze_fields(v), _finite),
        ("analyze_fields.spacing", "spacing", lambda v: stabnoise.analyze_fields(FIELDS, spacing=v), _finite),
        ("analyze_fields.band", "band", lambda v: stabnoise.analyze_fields(FIELDS, band=(0.1, v)), _finite),
        ("analyze_fields.bounds", "bounds", lambda v: stabnoise.analyze_fields(FIELDS, bounds=(-5.0, v)), _finite),
        (
            "Constraints.system-shape",
            "shape",
            lambda v: stabnoise.Constraints([[1.5, 2.5]], [0.1]).system((8, v), (-1.0, 1.0)),
            lambda result: None,
        ),
        (
            "Constraints.system-bounds",
            "bounds",
            lambda v: stabnoise.Constraints([[1.5, 2.5]], [0.1]).system((8, 8), (-1.0, v)),
            lambda result: None,
        ),
        ("TableNoise.with_variant", "variant", lambda v: S.with_variant(v), _finite),
        # table files
        ("save_table.path", "path", lambda v: tables.save_table(v, T), _loads_back),
        ("save_table.table", "table", lambda v: tables.save_table(tmp / "t.npz", v, overwrite=True), _loads_back),
        ("save_table.table-npy", "table", lambda v: tables.save_table(tmp / "t.npy", v, overwrite=True), _loads_back),
        (
            "save_table.metadata",
            "metadata",
            lambda v: tables.save_table(tmp / "t.npz", T, v, overwrite=True),
            _loads_back,
        ),
        (
            "save_table.metadata-npy",
            "metadata",
            lambda v: tables.save_table(tmp / "t.npy", T, v, overwrite=True),
            _loads_back,
        ),
        (
            "save_table.metadata-value",
            "metadata",
            lambda v: tables.save_table(tmp / "t.npz", T, {"seed": v}, overwrite=True),
            _loads_back,
        ),
        (
            "save_table.metadata-key",
            "metadata",
            lambda v: tables.save_table(
                tmp / "t.npz", T, {"seed": 1, v: 2} if _hashable(v) else {"x": [v]}, overwrite=True
            ),
            _loads_back,
        ),
        ("save_table.overwrite", "overwrite", lambda v: tables.save_table(tmp / "o.npz", T, overwrite=v), _loads_back),
        ("load_table.path", "path", lambda v: tables.load_table(v), _finite),
        (
            "save_constraints.path",
            "constraints",
            lambda v: constraint_files.save_constraints(v, stabnoise.Constraints([[1.5, 2.5]], [0.1])),
            lambda result: None,
        ),
        (
            "save_constraints.constraints",
            "constraints",
            lambda v: constraint_files.save_constraints(tmp / "c.csv", v, overwrite=True),
            lambda result: None,
        ),
        (
            "save_constraints.overwrite",
            "overwrite",
            lambda v: constraint_files.save_constraints(
                tmp / "o.csv", stabnoise.Constraints([[1.5, 2.5]], [0.1]), overwrite=v
            ),
            lambda result: None,
        ),
        # the other parameters of export_table
        (
            "export_table.metadata",
            "metadata",
            lambda v: stabnoise.export_table(T, tmp / "t.npy", metadata=v, overwrite=True),
            lambda result: None,
        ),
        (
            "export_table.metadata-value",
            "metadata",
            lambda v: stabnoise.export_table(T, tmp / "t.npy", metadata={"seed": v}, overwrite=True),
            _strict_sidecar,
        ),
        (
            "export_table.dim",
            "dim",
            lambda v: stabnoise.export_table(T, tmp / "t.npy", dim=v, overwrite=True),
            lambda result: None,
        ),
        (
            "export_table.group",
            "group",
            lambda v: stabnoise.export_table(T, tmp / "t.wgsl", group=v, overwrite=True),
            lambda result: None,
        ),
        (
            "export_table.group-npy",
            "group",
            lambda v: stabnoise.export_table(T, tmp / "t.npy", group=v, overwrite=True),
            lambda result: None,
        ),
        (
            "export_table.overwrite",
            "overwrite",
            lambda v: stabnoise.export_table(T, tmp / "o.npy", overwrite=v),
            lambda result: None,
        ),
        # comparisons and reports, tiny
        ("compare.kinds", "kinds", lambda v: stabnoise.compare(v, **TINY), _finite),
        ("compare.kind", "kind", lambda v: stabnoise.compare(["value", v], **TINY), _finite),
        ("compare.table", "table", lambda v: stabnoise.compare(table=v, **TINY), _finite),
        (
            "compare.stabilized",
            "stabilized",
            lambda v: stabnoise.compare(["stabilized"], table=T, stabilized=v, **TINY),
            _finite,
        ),
        ("compare.stabilized-table", "stabilized", lambda v: stabnoise.compare(table=T, stabilized=v, **TINY), _finite),
        ("compare.periodic", "periodic", lambda v: stabnoise.compare(table=T, periodic=v, **TINY), _finite),
        ("compare.bounds", "bounds", lambda v: stabnoise.compare(table=T, bounds=(-1.0, v), **TINY), _finite),
        ("compare.seeds", "seeds", lambda v: stabnoise.compare(["value"], seeds=v, tiles=1, size=16), _finite),
        ("compare.seeds-table", "seeds", lambda v: stabnoise.compare(table=T, seeds=v, tiles=1, size=16), _finite),
        ("compare.tiles", "tiles", lambda v: stabnoise.compare(["value"], seeds=1, tiles=v, size=16), _finite),
        ("compare.size", "size", lambda v: stabnoise.compare(["value"], seeds=1, tiles=1, size=v), _finite),
        # 4 tiles: a spacing that does not tile the period samples tiles, and fewer than 4 are warned about
        (
            "compare.spacing",
            "spacing",
            lambda v: stabnoise.compare(["value"], seeds=1, tiles=4, size=16, spacing=v),
            _finite,
        ),
        ("compare.spacing-table", "spacing", lambda v: stabnoise.compare(table=T, spacing=v, **TINY), _finite),
        ("compare.rng", "rng", lambda v: stabnoise.compare(["value"], rng=v, **TINY), _finite),
        ("compare.progress", "progress", lambda v: stabnoise.compare(["value"], progress=v, **TINY), _finite),
        ("check_work.kinds", "kinds", lambda v: stabnoise.report.check_work(v, **TINY), lambda result: None),
        ("check_work.seeds", "seeds", lambda v: stabnoise.report.check_work(["value"], seeds=v), lambda result: None),
        ("check_kinds.kinds", "kinds", lambda v: stabnoise.report.check_kinds(v), lambda result: None),
        ("split_kind.kind", "kind", lambda v: stabnoise.report.split_kind(v), lambda result: None),
        ("noise_factory.kind", "kind", lambda v: stabnoise.report.noise_factory(v), lambda result: None),
        ("noise_factory.table", "table", lambda v: stabnoise.report.noise_factory("table", table=v)[0](0), _finite),
        (
            "prepare_output_dir.output_dir",
            "output_dir",
            lambda v: stabnoise.report.prepare_output_dir(v, overwrite=True),
            lambda result: None,
        ),
        (
            "write_report.output_dir",
            "output_dir",
            lambda v: stabnoise.write_report(_comparison(), v, overwrite=True),
            lambda result: None,
        ),
        (
            "write_report.overwrite",
            "overwrite",
            lambda v: stabnoise.write_report(_comparison(), tmp / "o-report", overwrite=v),
            lambda result: None,
        ),
        (
            "write_report.figures",
            "figures",
            lambda v: stabnoise.write_report(_comparison(), tmp / "report", overwrite=True, figures=v),
            lambda result: None,
        ),
        # figures, of tiny tables and analyses
        ("figure4.before", "before", lambda v: figures.figure4(v, T), lambda result: None),
        ("figure4.after", "after", lambda v: figures.figure4(T, v), lambda result: None),
        ("figure4.path", "path", lambda v: figures.figure4(T, T, v), lambda result: None),
        ("figure4.periodic", "periodic", lambda v: figures.figure4(T, T, periodic=v), lambda result: None),
        ("figure4.bounds", "bounds", lambda v: figures.figure4(T, T, bounds=(-1.0, v)), lambda result: None),
        ("figure4.overwrite", "overwrite", lambda v: figures.figure4(T, T, overwrite=v), lambda result: None),
        ("grid_pixels.count", "count", lambda v: figures.grid_pixels(v), lambda result: None),
        ("write_png.figure", "figure", lambda v: figures.write_png(v, tmp / "f.png"), lambda result: None),
        ("write_png.path", "path", lambda v: figures.write_png(_drawn(), v), lambda result: None),
    ]
    for draw in (figures.spectra_figure, figures.radial_figure, figures.histogram_figure, figures.samples_figure):
        name = draw.__name__
        slots += [
            (f"{name}.analyses", "analyses", lambda v, d=draw: d(v), lambda result: None),
            (f"{name}.analysis", "analyses", lambda v, d=draw: d([_analysis(), v]), lambda result: None),
            (f"{name}.path", "path", lambda v, d=draw: d([_analysis()], v), lambda result: None),
            (f"{name}.overwrite", "overwrite", lambda v, d=draw: d([_analysis()], overwrite=v), lambda result: None),
        ]
    # the methods of every kind of noise
    for kind, noise in NOISES.items():
        slots += [
            (f"{kind}.__call__", "points", lambda v, n=noise: n(v), _in_range(noise)),
            (f"{kind}.gradient", "points", lambda v, n=noise: n.gradient(v), _finite_gradient),
            (f"{kind}.grid.shape", "shape", lambda v, n=noise: n.grid(v), _in_range(noise)),
            (f"{kind}.grid.size", "shape", lambda v, n=noise: n.grid((3,) * (n.dim - 1) + (v,)), _in_range(noise)),
            (
                f"{kind}.__call__.coordinate",
                "points",
                lambda v, n=noise: n([[0.5] * (n.dim - 1) + [v]]),
                _in_range(noise),
            ),
            (f"{kind}.grid.spacing", "spacing", lambda v, n=noise: n.grid((3,) * n.dim, spacing=v), _in_range(noise)),
            (f"{kind}.grid.offset", "offset", lambda v, n=noise: n.grid((3,) * n.dim, offset=v), _in_range(noise)),
            (f"{kind}.grid.dtype", "dtype", lambda v, n=noise: n.grid((3,) * n.dim, dtype=v), _in_range(noise)),
            (
                f"{kind}.grid_blocks.chunks",
                "chunks",
                lambda v, n=noise: np.concatenate([b.ravel() for _, b in n.grid_blocks((3,) * n.dim, chunks=v)]),
                _in_range(noise),
            ),
        ]
    return slots


#: Parameters a refusal may name instead of the slot's parameter (the same input under another name).
ALIASES = {
    "initial": ("initial", "shape", "table"),
    "point": ("point", "points", "coordinate"),
    "pinned": ("pinned", "index"),
    "value": ("value", "values"),
    "gradient": ("gradient", "gradients"),
    "constraints": ("constraint", "points"),
    "name": ("name", "kind"),
    "period": ("period", "shape"),
    "path": ("path", "table"),
    "output_dir": ("output_dir", "output-dir"),
}

SLOT_NAMES = [slot[0] for slot in _slots(None)]


@pytest.fixture(autouse=True)
def _in_a_temporary_folder():
    """Each case runs in a folder of its own, whatever order the cases run in.

    A hostile text value is a valid relative file name, and what one case leaves under it (a file, a
    folder) must not meet another case.
    """
    before = os.getcwd()
    with tempfile.TemporaryDirectory() as folder:
        os.chdir(folder)
        try:
            yield
        finally:
            os.chdir(before)


@pytest.fixture(scope="module")
def slots(tmp_path_factory):
    return {slot[0]: slot for slot in _slots(tmp_path_factory.mktemp("hostile"))}


def _run_case(slot, value):
    label, parameter, call, check = slot
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a warning is a failure: it reaches the user
        try:
            result = call(value)
        except (InputError, TypeError) as error:
            message = str(error)
            assert "\n" not in message.strip(), f"{label}: a refusal must be one line: {message!r}"
            names = ALIASES.get(parameter, (parameter,))
            assert any(name in message.lower() for name in names), (
                f"{label}: the refusal does not name {parameter!r}: {message!r}"
            )
            return
        check(result)


@pytest.mark.parametrize("value_name", list(HOSTILE))
@pytest.mark.parametrize("label", SLOT_NAMES)
def test_hostile_value(slots, label, value_name):
    _run_case(slots[label], HOSTILE[value_name]())


# ------------------------------------------------------------------------------------------ hypothesis
_PROPERTY = settings(
    max_examples=60, deadline=None, derandomize=True, database=None, suppress_health_check=[HealthCheck.too_slow]
)


@_PROPERTY
@given(
    points=st.sampled_from([np.float32, np.float64, np.int64, np.uint64]).flatmap(
        lambda dtype: hnp.arrays(
            dtype, hnp.array_shapes(min_dims=1, max_dims=3, min_side=0, max_side=3).map(lambda shape: (*shape, 2))
        )
    ),
    kind=st.sampled_from(sorted(k for k, n in NOISES.items() if n.dim == 2)),
)
def test_noise_at_any_points(points, kind):
    """Any array of points of the right width: values of the points' shape in range, or a refusal."""
    noise = NOISES[kind]
    _run_case((kind, "points", noise, _in_range(noise)), points)


@_PROPERTY
@given(
    mode=st.sampled_from(["ridged", "hybrid", "pingpong"]),
    value=st.floats(allow_nan=True, allow_infinity=True),
)
def test_multifractal_parameters(mode, value):
    """Any float for a multifractal's offset or strength: a noise whose values stay in range, or a refusal."""
    parameter = "strength" if mode == "pingpong" else "offset"
    slot = (
        mode,
        parameter,
        lambda v: stabnoise.MultifractalNoise(_source(), mode=mode, octaves=3, **{parameter: v}),
        _finite,
    )
    _run_case(slot, value)


@_PROPERTY
@given(value=st.floats(allow_nan=True, allow_infinity=True))
def test_warp_amplitude(value):
    """Any float amplitude: a warp whose values stay in the source's range, or a refusal."""
    _run_case(
        ("warp", "amplitude", lambda v: stabnoise.DomainWarpNoise(_source(), octaves=1, amplitude=v), _finite), value
    )


# ------------------------------------------------------------------------------------ named regressions
@pytest.mark.parametrize(
    "format, name",
    [
        ("npy", "t.npy"),
        ("raw", "t.raw"),
        ("png", "t.png"),
        ("c", "t.h"),
        ("glsl", "t.glsl"),
        ("hlsl", "t.hlsl"),
        ("wgsl", "t.wgsl"),
        ("osl", "t.osl"),
        ("dds", "t.dds"),
        ("web", "web"),
    ],
)
def test_constant_tables_can_be_exported(tmp_path, format, name):
    """A constant table is a table (a flat noise); its sidecar has no measures, as its AC is undefined (0/0)."""
    import json

    written = stabnoise.export_table(np.full((8, 8), 0.25), tmp_path / name, format=format)
    sidecar = next(path for path in written if path.name.endswith(".json"))
    assert json.loads(sidecar.read_text())["measures"] is None


@pytest.mark.parametrize(
    "value", [2**1100, -(2**1100), 2**20000, (8, 2**20000)], ids=["2**1100", "-2**1100", "2**20000", "shape-2**20000"]
)
@pytest.mark.parametrize("check", ["count", "real", "shape", "seed"])
def test_integers_beyond_float64_and_beyond_printing_are_refused_in_one_line(check, value):
    """Integers beyond float64 overflowed in the checks; one of over 4300 digits could not be printed."""
    from stabnoise import _validation

    call = {
        "count": lambda v: _validation.check_count(v, name="octaves", maximum=64),
        "real": lambda v: _validation.check_real(v, name="gain"),
        "shape": lambda v: _validation.check_shape(v),
        "seed": lambda v: _validation.as_generator(v),
    }[check]
    with pytest.raises(InputError) as refusal:
        call(value)
    message = str(refusal.value)
    assert "\n" not in message and len(message) < 300, message


@pytest.mark.parametrize("weights", [(1e308, 1e308, 1e308), (1e101, 0.0, 0.0), (1.0, 1.0, 2e100)])
def test_stabilizer_weights_beyond_their_range_are_refused(weights):
    """Weights of 1e308 made the objective infinite and wrote Infinity (not JSON) into the table's metadata."""
    with pytest.raises(InputError, match=r"weights .*: each must be at most 1e\+100"):
        stabnoise.stabilize((16,), weights=weights, max_iter=2, rng=0)


@pytest.mark.parametrize("weights", [(1e100, 1e100, 1e100), (1e-100, 0.0, 1e-100), (1e-320, 0.0, 0.0)])
def test_stabilizer_weights_at_their_limits_give_strict_json(weights):
    import json

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        result = stabnoise.stabilize((16,), weights=weights, max_iter=2, rng=0)
    json.dumps(
        {"parameters": result.parameters, "objective": [result.objective_before, result.objective_after]},
        allow_nan=False,
    )


@_PROPERTY
@given(
    x=hnp.arrays(
        np.float64,
        hnp.array_shapes(min_dims=0, max_dims=5, min_side=0, max_side=6),
        elements=st.floats(allow_nan=True, allow_infinity=True) | st.sampled_from([1e308, -1e308, 1e-308]),
    ),
    operator=st.sampled_from(["down_up", "band_limit_projection", "downsample", "upsample", "radial_low_band"]),
)
def test_filters_on_any_array(x, operator):
    """Any float64 array, NaN and infinities included: a finite result of the input's dtype, or a refusal."""
    _run_case((operator, "x", getattr(filters, operator), _finite_gradient), x)


@_PROPERTY
@given(
    fields=hnp.arrays(
        np.float64,
        st.tuples(st.integers(4, 5), st.integers(7, 9), st.integers(7, 9)),
        elements=st.floats(allow_nan=True, allow_infinity=True) | st.sampled_from([1e308, -1e308, 1e-308]),
    )
)
def test_power_spectrum_of_any_fields(fields):
    """Any float64 tiles (at least 4, so that no warning about the average is due): finite power, or a refusal."""
    _run_case(("power_spectrum", "fields", stabnoise.power_spectrum, _finite), fields)


@_PROPERTY
@given(
    table=hnp.arrays(
        st.sampled_from([np.float32, np.float64]), hnp.array_shapes(min_dims=0, max_dims=5, min_side=0, max_side=6)
    ),
    term=st.sampled_from(["ac", "ac-gradient", "autocorrelation", "measure-own-bounds"]),
)
def test_measures_of_any_table(table, term):
    """Any float table (NaN, infinities, float32's extremes, constant, empty): finite measures, or a refusal."""

    def call(t):
        if term == "ac":
            return stabnoise.ac(t)
        if term == "ac-gradient":
            return stabnoise.ac(t, gradient=True)
        if term == "autocorrelation":
            return stabnoise.autocorrelation(t)
        finite = np.asarray(t, dtype=np.float64)
        lo, hi = (float(finite.min()) - 1.0, float(finite.max()) + 1.0) if finite.size else (-1.0, 1.0)
        return stabnoise.measure(t, bounds=(lo, hi))

    _run_case((term, "table", call, _finite), table)


# --------------------------------------------------------------------------------------------- rng=
# One rule for every rng= (as_generator, check_seed): None, a SeedSequence, a Generator, or an integer seed from
# 0 to 2**64-1, the range of every --seed; a larger integer is refused, never reduced.
def _value_noise(seed):
    return stabnoise.ValueNoise((8, 8), rng=seed)


RNG_CALLS = {
    "TableNoise": lambda rng: stabnoise.TableNoise(stabnoise.default_table(2), rng=rng),
    "TableNoise.default": lambda rng: stabnoise.TableNoise.default(2, rng=rng),
    "ValueNoise": lambda rng: stabnoise.ValueNoise((8, 8), rng=rng),
    "WaveletNoise": lambda rng: stabnoise.WaveletNoise((8, 8), rng=rng),
    "PerlinNoise": lambda rng: stabnoise.PerlinNoise(rng=rng),
    "PerlinNoise.classic": lambda rng: stabnoise.PerlinNoise(kind="classic", rng=rng),
    "CellularNoise": lambda rng: stabnoise.CellularNoise(TABLE_2D, rng=rng),
    "builtin_noise": lambda rng: stabnoise.builtin_noise("wavelet", period=8, rng=rng),
    "stabilize": lambda rng: stabnoise.stabilize((16,), max_iter=2, rng=rng),
    "sample_tiles": lambda rng: analysis.sample_tiles(_value_noise, tiles=1, size=8, rng=rng),
    "analyze_noise": lambda rng: stabnoise.analyze_noise(_value_noise, tiles=1, size=16, rng=rng),
    "analyze_seeds": lambda rng: analysis.analyze_seeds(_value_noise, seeds=1, tiles=1, size=16, rng=rng),
    "seed_sequence": lambda rng: analysis.seed_sequence(rng, 2),
    "analyze_volume": lambda rng: analysis.analyze_volume(_value_noise, seeds=1, rng=rng),
    "compare": lambda rng: stabnoise.compare(["value"], rng=rng, **TINY),
}
if importlib.util.find_spec("pyfastnoiselite") is not None:  # the optional FastNoiseLite kinds
    RNG_CALLS["builtin_noise.fastnoiselite"] = lambda rng: stabnoise.builtin_noise("opensimplex2", rng=rng)

#: Seeds beyond the range, and values that are not seeds.
BAD_SEEDS = {
    "2**64": 2**64,
    "2**200": 2**200,
    "2**20000": 2**20000,
    "-1": -1,
    "-2**64": -(2**64),
    "int8 -1": np.int8(-1),
    "1.5": 1.5,
    "2.0": 2.0,
    "float64": np.float64(3.0),
    "nan": math.nan,
    "True": True,
    "numpy True": np.True_,
    "text": "3",
    "0-d array": np.array(3),
    "list": [1, 2],
}


def _fingerprint(result):
    """Bytes that differ when a result drawn from a seed differs."""
    if isinstance(result, stabnoise.noise.Noise):
        points = np.random.default_rng(6).uniform(-10, 10, (16, result.dim))
        return result(points).tobytes() + result.grid((4,) * result.dim).tobytes()
    if isinstance(result, np.ndarray):
        return result.tobytes()
    if isinstance(result, analysis.SeededAnalysis):
        return b"".join(_fingerprint(run) for run in result.runs)
    if hasattr(result, "as_dict"):
        return json.dumps(result.as_dict(), sort_keys=True, default=repr).encode()
    if hasattr(result, "table"):
        return np.asarray(result.table).tobytes()
    return repr(result).encode()


@pytest.mark.parametrize("call", list(RNG_CALLS))
def test_every_seed_of_64_bits_is_taken_and_deterministic(call):
    """The largest seed works everywhere and gives the same bytes each time, as a Python or a NumPy integer."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        first = _fingerprint(RNG_CALLS[call](MAX_SEED))
        assert _fingerprint(RNG_CALLS[call](MAX_SEED)) == first
        assert _fingerprint(RNG_CALLS[call](np.uint64(MAX_SEED))) == first


@pytest.mark.parametrize("value", list(BAD_SEEDS))
@pytest.mark.parametrize("call", list(RNG_CALLS))
def test_seeds_beyond_64_bits_and_non_seeds_are_refused(call, value):
    """2**64 and beyond, negative integers, floats, booleans, text and arrays: one line naming rng (and the range)."""
    seed = BAD_SEEDS[value]
    with pytest.raises(InputError) as refusal:
        RNG_CALLS[call](seed)
    message = str(refusal.value)
    assert "\n" not in message and "rng" in message and "2**64-1" in message, message


def test_the_library_and_the_command_line_take_the_same_seeds():
    from stabnoise.cli import options

    assert options.MAX_SEED == MAX_SEED == 2**64 - 1
    assert stabnoise._validation.as_generator(MAX_SEED).integers(2**63, size=4).tolist() == (
        np.random.default_rng(MAX_SEED).integers(2**63, size=4).tolist()
    )  # the seed is used whole, not reduced
