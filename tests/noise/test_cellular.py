"""Cellular (Worley) noise: the compiled kernel against its numpy reference and both against brute force.

References: the brute-force oracle here computes every feature point of one periodic tile (and its
copies in the neighbouring tiles) and takes the two smallest distances, which is Worley's definition
(Worley 1996) without any search; the gradients are checked against central finite differences; the
output bounds are the ones proved in :mod:`stabnoise.noise.cellular`.
"""

import itertools
import os
import subprocess
import sys

import numpy as np
import pytest

import stabnoise
from cli_helpers import run
from stabnoise import InputError
from stabnoise._validation import SUPPORTED_DIMS
from stabnoise.cli.main import main
from stabnoise.noise import CellularNoise, builtin_noise, table_noise
from stabnoise.noise import cellular as cell

DIMS = [d for d in SUPPORTED_DIMS if d >= 2]  # 4D runs once the core supports it
needs_compiled = pytest.mark.skipif(
    not cell.COMPILED,
    reason="the cellular C extension is not built (or STABNOISE_PURE_NUMPY is set): only the numpy reference runs",
)


@pytest.fixture
def rng():
    return np.random.default_rng(15)


def brute_force(positions, values, period, distance, points):
    """F1, F2 and the nearest cell's value over every feature point of the 3^d tiles around the points' tile."""
    period = np.array(period)
    cells = np.array(list(itertools.product(*[range(n) for n in period])))
    features = cells + positions
    wrapped = np.mod(points, period)
    f1, f2, value = [], [], []
    for p in wrapped:
        distances = []
        for tile in itertools.product((-1, 0, 1), repeat=len(period)):
            x = p - (features + np.array(tile) * period)
            if distance == "euclidean":
                distances.append(np.sqrt(np.sum(x * x, axis=1)))
            elif distance == "manhattan":
                distances.append(np.sum(np.abs(x), axis=1))
            else:
                distances.append(np.max(np.abs(x), axis=1))
        distances = np.concatenate(distances)
        order = np.argsort(distances, kind="stable")
        f1.append(distances[order[0]])
        f2.append(distances[order[1]])
        value.append(values[order[0] % len(values)])
    return np.array(f1), np.array(f2), np.array(value)


def compiled(points, noise_args, cell_return):
    """The compiled kernel on (N, d) float64 points, for any dimension the kernel supports (1 to 4)."""
    positions, values, period, qmin, qmax, metric = noise_args
    out = np.empty(points.shape[0])
    cell._ccellular.points(
        np.ascontiguousarray(points, dtype=np.float64),
        positions,
        values,
        period,
        qmin,
        qmax,
        metric,
        cell.CELL_RETURNS.index(cell_return),
        out,
        0,
        points.shape[0],
    )
    return out


def kernel_arguments(table, distance, jitter=1.0, bounds=(-1.0, 1.0)):
    """What CellularNoise gives the kernels, built from a table of any dimension (4D before the core has it)."""
    codes, values = cell.feature_table(table, bounds, jitter, cell.default_shifts(table.shape))
    positions = codes / cell.POSITION_STEPS
    return (
        codes,
        values,
        np.array(table.shape, dtype=np.int64),
        float(positions.min()),
        float(positions.max()),
        cell.DISTANCES.index(distance),
    ), positions


# ------------------------------------------------------------------------------------------ correctness
@pytest.mark.parametrize("dim", [1, 2, 3])
@pytest.mark.parametrize("distance", cell.DISTANCES)
@pytest.mark.parametrize("jitter", [1.0, 0.6])
def test_reference_matches_brute_force(dim, distance, jitter, rng):
    table = rng.uniform(-1, 1, (5,) * dim)
    noise = CellularNoise(table, distance=distance, jitter=jitter)
    points = rng.uniform(-30, 30, (200, dim))
    expected = brute_force(noise.positions, noise.values, noise.period, distance, points)
    got = cell.cellular_reference(points, noise.positions, noise.values, noise.period, distance)
    for a, b in zip(got, expected):
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-12)


@pytest.mark.parametrize("distance", cell.DISTANCES)
def test_4d_kernels_match_brute_force(distance, rng):
    """The kernels handle 4D whether or not the rest of the library does yet."""
    table = rng.uniform(-1, 1, (4, 4, 4, 4))
    args, positions = kernel_arguments(table, distance)
    values = args[1]
    points = rng.uniform(-10, 10, (60, 4))
    expected = brute_force(positions, values, table.shape, distance, points)
    got = cell.cellular_reference(points, positions, values, table.shape, distance)
    for a, b in zip(got, expected):
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-12)
    if cell.COMPILED:
        for cell_return, column in (("f1", got[0]), ("f2", got[1]), ("value", got[2])):
            np.testing.assert_array_equal(compiled(points, args, cell_return), column)


@needs_compiled
@pytest.mark.parametrize("dim", [1, 2, 3, 4])
@pytest.mark.parametrize("distance", cell.DISTANCES)
@pytest.mark.parametrize("jitter", [1.0, 0.3, 0.0])
def test_compiled_equals_reference(dim, distance, jitter, rng):
    """Same cells, same order, same float64 arithmetic: the same numbers, also at ties (jitter 0 on a grid)."""
    table = rng.uniform(-1, 1, (6, 8, 5, 4)[:dim])
    args, positions = kernel_arguments(table, distance, jitter)
    points = np.concatenate([rng.uniform(-50, 50, (3000, dim)), np.round(rng.uniform(-9, 9, (500, dim)) * 2) / 2])
    f1, f2, value = cell.cellular_reference(points, positions, args[1], table.shape, distance)
    np.testing.assert_array_equal(compiled(points, args, "f1"), f1)
    np.testing.assert_array_equal(compiled(points, args, "f2"), f2)
    np.testing.assert_array_equal(compiled(points, args, "f2-f1"), f2 - f1)
    np.testing.assert_array_equal(compiled(points, args, "value"), value)


@needs_compiled
@pytest.mark.parametrize("cell_return", cell.CELL_RETURNS)
def test_noise_object_compiled_path_equals_numpy_path(cell_return, rng, monkeypatch):
    noise = CellularNoise(stabnoise.default_table(3), cell_return=cell_return, distance="manhattan")
    points = rng.uniform(-100, 100, (20000, 3))
    fast = noise(points)
    grid = noise.grid((12, 10, 9), spacing=0.37, offset=(-3, 2, 5))
    monkeypatch.setattr(cell, "COMPILED", False)
    np.testing.assert_array_equal(noise(points), fast)
    np.testing.assert_array_equal(noise.grid((12, 10, 9), spacing=0.37, offset=(-3, 2, 5)), grid)


def test_extension_is_built():
    """The install builds the kernel; only the pure-numpy CI step runs without it."""
    if os.environ.get("STABNOISE_PURE_NUMPY", "").strip() not in ("", "0"):
        pytest.skip("STABNOISE_PURE_NUMPY is set: this run checks the numpy reference path")
    assert cell.COMPILED


def test_pure_numpy_variable_selects_the_reference(tmp_path):
    code = (
        "import numpy as np; from stabnoise.noise import cellular as c; assert not c.COMPILED; "
        "n = c.CellularNoise(np.linspace(-1, 1, 64).reshape(8, 8)); print(float(n([[1.5, 2.25]])[0]))"
    )
    env = {**os.environ, "STABNOISE_PURE_NUMPY": "1"}
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True).stdout
    table = np.linspace(-1, 1, 64).reshape(8, 8)
    assert float(out) == pytest.approx(float(CellularNoise(table)([[1.5, 2.25]])[0]), abs=1e-15)


@needs_compiled
def test_same_bytes_for_any_thread_count(rng, monkeypatch):
    noise = CellularNoise(stabnoise.default_table(2), cell_return="f2-f1")
    points = rng.uniform(0, 500, (200_000, 2))
    results = []
    for threads in ("1", "2", "3"):
        monkeypatch.setenv("STABNOISE_NUM_THREADS", threads)
        results.append(noise(points).tobytes())
    assert results[0] == results[1] == results[2]


def test_bad_thread_count_raises(rng, monkeypatch):
    monkeypatch.setenv("STABNOISE_NUM_THREADS", "zero")
    noise = CellularNoise(stabnoise.default_table(2))
    if cell.COMPILED:
        with pytest.raises(InputError, match="STABNOISE_NUM_THREADS"):
            noise(rng.uniform(0, 9, (10, 2)))


# ---------------------------------------------------------------------------------------------- properties
@pytest.mark.parametrize("dim", DIMS)
def test_grid_equals_points(dim, rng):
    table = rng.uniform(-1, 1, (6,) * dim)
    noise = CellularNoise(table, cell_return="f2")
    shape, spacing, offset = (7, 5, 4, 3)[:dim], 0.41, -2.3
    grid = noise.grid(shape, spacing=spacing, offset=offset)
    axes = [offset + np.arange(n) * spacing for n in shape]
    points = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1)
    np.testing.assert_array_equal(grid, noise(points))


@pytest.mark.parametrize("dim", DIMS)
@pytest.mark.parametrize("cell_return", cell.CELL_RETURNS)
def test_periodic_with_the_table_shape(dim, cell_return, rng):
    table = rng.uniform(-1, 1, (8, 6, 4, 4)[:dim])
    noise = CellularNoise(table, cell_return=cell_return, distance="chebyshev")
    assert noise.period == table.shape
    points = rng.uniform(-20, 20, (2000, dim))
    shift = np.array(table.shape) * rng.integers(-3, 4, dim)
    np.testing.assert_allclose(noise(points + shift), noise(points), atol=1e-9)
    tile = noise.grid((16,) * dim)  # the default spacing covers one period: it tiles
    assert tile.shape == (16,) * dim


@pytest.mark.parametrize("dim", DIMS)
@pytest.mark.parametrize("distance", cell.DISTANCES)
@pytest.mark.parametrize("jitter", [1.0, 0.5, 0.0])
def test_outputs_stay_within_the_proved_range(dim, distance, jitter, rng):
    table = rng.uniform(-1, 1, (16,) * min(dim, 3) + (8,) * (dim - 3))
    points = rng.uniform(-1000, 1000, (200_000 if dim < 4 else 50_000, dim))
    for cell_return in cell.CELL_RETURNS:
        noise = CellularNoise(table, cell_return=cell_return, distance=distance, jitter=jitter)
        lo, hi = noise.range
        values = noise(points)
        assert lo <= values.min() and values.max() <= hi, (cell_return, values.min(), values.max(), noise.range)
    f1, f2 = cell.cellular_bounds(dim, distance, jitter)
    assert CellularNoise(table, distance=distance, jitter=jitter).range == (0.0, f1)
    assert CellularNoise(table, cell_return="f2-f1", distance=distance, jitter=jitter).range == (0.0, f2)


@pytest.mark.slow
@pytest.mark.parametrize("dim", DIMS)
@pytest.mark.parametrize("distance", cell.DISTANCES)
def test_outputs_stay_within_the_proved_range_on_a_million_points(dim, distance, rng):
    noise = CellularNoise(rng.uniform(-1, 1, (8,) * dim), cell_return="f2", distance=distance)
    values = noise(rng.uniform(-1e4, 1e4, (1_000_000, dim)))
    assert 0 <= values.min() and values.max() <= noise.range[1]


def test_bounds_are_close_to_what_jitter_zero_reaches():
    """Jitter 0 puts the points at the centres: F1 reaches sqrt(d)/2 at a cell corner (the bound A sqrt(d))."""
    noise = CellularNoise(np.zeros((4, 4)), jitter=0.0)
    assert noise([[1.0, 1.0]])[0] == pytest.approx(np.sqrt(2) / 2) == pytest.approx(noise.range[1])


@pytest.mark.parametrize("dim", DIMS)
@pytest.mark.parametrize("distance", cell.DISTANCES)
@pytest.mark.parametrize("cell_return", cell.CELL_RETURNS)
def test_gradient_matches_finite_differences(dim, distance, cell_return, rng):
    noise = CellularNoise(rng.uniform(-1, 1, (6,) * dim), cell_return=cell_return, distance=distance)
    points = rng.uniform(-10, 10, (400, dim))
    h = 1e-6
    numeric = np.stack([(noise(points + h * e) - noise(points - h * e)) / (2 * h) for e in np.eye(dim)], axis=-1)
    analytic = noise.gradient(points)
    # away from ties: where the nearest two points (or, for chebyshev, the two largest components) swap within h
    # the function has a kink and the difference quotient means nothing
    smooth = np.all(np.abs(numeric - analytic) < 1e-4, axis=1)
    assert smooth.mean() > 0.97
    worst = np.abs(numeric - analytic)[smooth].max() if smooth.any() else 0.0
    assert worst < 1e-4
    if cell_return == "value":
        assert not np.any(analytic)


def test_gradient_directions(rng):
    """Euclidean F1's gradient is the unit vector from the nearest point; manhattan's a sign vector."""
    noise = CellularNoise(rng.uniform(-1, 1, (6, 6)))
    points = rng.uniform(0, 6, (100, 2))
    np.testing.assert_allclose(np.linalg.norm(noise.gradient(points), axis=1), 1.0, atol=1e-12)
    manhattan = CellularNoise(rng.uniform(-1, 1, (6, 6)), distance="manhattan").gradient(points)
    assert set(np.unique(np.abs(manhattan))) <= {1.0}
    chebyshev = CellularNoise(rng.uniform(-1, 1, (6, 6)), distance="chebyshev").gradient(points)
    assert np.all(np.sum(np.abs(chebyshev), axis=1) == 1.0)


def test_float32_points_keep_their_dtype(rng):
    noise = CellularNoise(rng.uniform(-1, 1, (8, 8)))
    points = rng.uniform(0, 8, (50, 2)).astype(np.float32)
    assert noise(points).dtype == np.float32 and noise.gradient(points).dtype == np.float32
    np.testing.assert_allclose(noise(points), noise(points.astype(np.float64)), atol=1e-6)


def test_jitter_zero_is_the_regular_lattice():
    noise = CellularNoise(np.random.default_rng(3).uniform(-1, 1, (8, 8)), jitter=0.0)
    np.testing.assert_array_equal(noise.positions, 0.5)
    assert noise([[2.5, 3.5]])[0] == 0.0


def test_feature_points_follow_the_documented_mapping(rng):
    """q_k = 1/2 + jitter (-1)^c_k ((T[c + s_k] - lo)/(hi - lo) - 1/2), to the 2^-8 resolution; value T[c + s_d]."""
    table = rng.uniform(-2, 3, (6, 4))
    noise = CellularNoise(table, bounds=(-2, 3), jitter=0.8)
    s = noise.shifts
    for c in itertools.product(range(6), range(4)):
        row = c[0] * 4 + c[1]
        for k in range(2):
            u = (table[(c[0] + s[k][0]) % 6, (c[1] + s[k][1]) % 4] + 2) / 5
            assert noise.positions[row, k] == pytest.approx(0.5 + 0.8 * (-1) ** c[k] * (u - 0.5), abs=2**-9)
        assert noise.values[row] == table[(c[0] + s[2][0]) % 6, (c[1] + s[2][1]) % 4]
    assert noise.positions.min() >= 0.1 and noise.positions.max() <= 0.9  # within [(1 - j)/2, (1 + j)/2]


def test_cell_value_is_the_nearest_points_table_value(rng):
    table = rng.uniform(-1, 1, (8, 8))
    noise = CellularNoise(table, cell_return="value")
    assert noise.range == (-1.0, 1.0)
    assert set(np.unique(noise(rng.uniform(0, 8, (500, 2))))) <= set(table.ravel())


@pytest.mark.parametrize("dim, margin", [(2, 0.02), pytest.param(3, 0.004, marks=pytest.mark.slow)])
def test_stabilized_table_fills_cells_evenly(dim, margin):
    """Measured: the shipped stabilized table's feature points keep their distance better than random tables'.

    The mean distance from a feature point to its nearest neighbour (one period, periodic) is larger for
    the stabilized table than for each of five uniform random tables of its shape: fewer close pairs
    (0.672 against about 0.633 in 2D, 0.644 against 0.635 in 3D; the standard error of such a mean is
    0.211/128 = 0.0016 in 2D and 0.176/512 = 0.0003 in 3D).
    """
    from scipy.spatial import cKDTree

    stabilized = stabnoise.default_table(dim)

    def nearest(noise):
        cells = np.stack(np.meshgrid(*[np.arange(n) for n in noise.period], indexing="ij"), -1).reshape(-1, dim)
        points = np.mod(cells + noise.positions, noise.period)
        distances, _ = cKDTree(points, boxsize=noise.period).query(points, k=2)
        return float(distances[:, 1].mean())

    ours = nearest(CellularNoise(stabilized))
    randoms = [
        nearest(CellularNoise(np.random.default_rng(seed).uniform(-1, 1, stabilized.values.shape))) for seed in range(5)
    ]
    assert ours > max(randoms) + margin, (ours, randoms)


def test_seeds_give_new_patterns_and_same_seed_same_bytes(rng):
    table = stabnoise.default_table(2)
    points = rng.uniform(0, 128, (2000, 2))
    a, b, c = (CellularNoise(table, rng=seed)(points) for seed in (1, 1, 2))
    assert a.tobytes() == b.tobytes()
    assert abs(np.corrcoef(a, c)[0, 1]) < 0.2
    assert not np.array_equal(CellularNoise(table, rng=3).shifts, cell.default_shifts((128, 128)))


# ------------------------------------------------------------------------------------------ registry
def test_registry_kinds_and_their_options():
    noise = builtin_noise("cellular", dim=3, rng=7, cell_return="f2", distance="chebyshev", jitter=0.5)
    assert isinstance(noise, CellularNoise) and noise.period == (64, 64, 64) and noise.cell_return == "f2"
    assert builtin_noise("cellular").period == stabnoise.default_table(2).values.shape
    over = table_noise("cellular", stabnoise.default_table(2), distance="manhattan")
    assert over.distance == "manhattan"
    with pytest.raises(InputError, match="period does not apply to cellular noise"):
        builtin_noise("cellular", period=16)
    with pytest.raises(InputError, match="distance does not apply to value noise"):
        builtin_noise("value", distance="manhattan")
    with pytest.raises(InputError, match="jitter does not apply to table noise"):
        table_noise("table", stabnoise.default_table(2), jitter=0.5)


def test_analysis_compares_cellular_noise_before_and_after_stabilization(rng):
    before = rng.uniform(-1, 1, (32, 32))
    comparison = stabnoise.compare(
        ["table-cellular", "stabilized-cellular", "cellular"],
        table=before,
        stabilized=stabnoise.default_table(2).values[:32, :32],
        seeds=2,
        size=64,
        tiles=1,
    )
    assert set(comparison.noises) == {"table-cellular", "stabilized-cellular", "cellular"}
    assert any(line.startswith("Cellular noise") for line in comparison.findings())


# ------------------------------------------------------------------------------------------ bad input
@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"cell_return": "f3"}, "cell_return must be one of 'f1', 'f2', 'f2-f1', 'value'; got 'f3'"),
        ({"distance": "minkowski"}, "distance must be one of 'euclidean', 'manhattan', 'chebyshev'"),
        ({"jitter": 1.5}, "jitter must be a number from 0 .* got 1.5"),
        ({"jitter": float("nan")}, "jitter must be a number from 0"),
        ({"jitter": True}, "jitter must be a number from 0"),
        ({"rng": -1}, "rng must be a seed >= 0"),
        ({"rng": "seed"}, "rng must be None, an integer seed"),
        ({"bounds": (0, 0.5)}, "outside bounds"),
    ],
)
def test_bad_parameters_raise(kwargs, match, rng):
    with pytest.raises(InputError, match=match):
        CellularNoise(rng.uniform(-1, 1, (8, 8)), **kwargs)


def test_bad_tables_and_points_raise(rng):
    with pytest.raises(InputError, match="dimensions"):
        CellularNoise(np.zeros((2,) * (max(SUPPORTED_DIMS) + 1)))
    with pytest.raises(InputError, match="NaN or infinite"):
        CellularNoise(np.array([[0.0, np.nan], [0.0, 0.0]]))
    noise = CellularNoise(rng.uniform(-1, 1, (8, 8)))
    with pytest.raises(InputError, match=r"shape \(\.\.\., 2\)"):
        noise(np.zeros((4, 3)))
    with pytest.raises(InputError, match="NaN or infinite"):
        noise([[np.inf, 0.0]])


@needs_compiled
def test_extension_refuses_bad_arrays(rng):
    noise = CellularNoise(rng.uniform(-1, 1, (8, 8)))
    args = noise._kernel_args()
    with pytest.raises(TypeError, match="points: expected a C-contiguous float64"):
        cell._ccellular.points(np.zeros((4, 2), np.float32), *args, np.empty(4), 0, 4)
    with pytest.raises(ValueError, match="disagree"):
        cell._ccellular.points(np.zeros((4, 3)), *args, np.empty(4), 0, 4)
    with pytest.raises(ValueError, match="outside"):
        cell._ccellular.points(np.zeros((4, 2)), *args, np.empty(4), 0, 5)
    with pytest.raises(ValueError, match="rows"):
        cell._ccellular.points(np.zeros((4, 2)), args[0][:10], args[1][:10], *args[2:], np.empty(4), 0, 4)


# ------------------------------------------------------------------------------------------ command line
def test_render_mode_cellular_writes_the_noise(tmp_path):
    out = tmp_path / "c.npy"
    main(
        [
            "render",
            "default-2d",
            "--mode",
            "cellular",
            "--cell-return",
            "f2-f1",
            "--distance",
            "manhattan",
            "--jitter",
            "0.7",
            "--size",
            "32x24",
            "-o",
            str(out),
        ]
    )
    expected = CellularNoise(stabnoise.default_table(2), cell_return="f2-f1", distance="manhattan", jitter=0.7)
    np.testing.assert_array_equal(np.load(out), expected.grid((32, 24)))


def test_render_kind_cellular_with_fbm_and_png(tmp_path):
    main(
        [
            "render",
            "--kind",
            "cellular",
            "--seed",
            "4",
            "--mode",
            "fbm",
            "--octaves",
            "2",
            "--size",
            "16x16",
            "-o",
            str(tmp_path / "f.npy"),
        ]
    )
    noise = stabnoise.FractalNoise(builtin_noise("cellular", rng=4), mode="fbm", octaves=2)
    np.testing.assert_allclose(np.load(tmp_path / "f.npy"), noise.grid((16, 16)), atol=1e-12)
    main(["render", "default-2d", "--mode", "cellular", "--size", "16x16", "-o", str(tmp_path / "c.png")])
    from PIL import Image

    with Image.open(tmp_path / "c.png") as image:
        assert image.text["stabnoise:mode"] == "cellular" and "cellular noise (f1" in image.text["stabnoise:kind"]


@pytest.mark.parametrize(
    "args, message",
    [
        (["default-2d", "--distance", "manhattan"], "--distance manhattan does not apply to this noise"),
        (["--kind", "value", "--jitter", "0.5"], "--jitter 0.5 does not apply to this noise"),
        (["--kind", "value", "--mode", "cellular"], "--mode cellular reads its feature points from a TABLE"),
        (["--kind", "cellular", "--mode", "cellular"], "--kind cellular is cellular noise already"),
        (["default-2d", "--mode", "cellular", "--octaves", "3"], "--octaves 3 does not apply to cellular noise"),
        (["default-2d", "--mode", "cellular", "--order", "3"], "--order 3 does not apply to cellular noise"),
        (["--kind", "cellular", "--period", "16"], "--period 16 does not apply to cellular noise"),
        (["default-2d", "--mode", "cellular", "--cell-return", "f3"], "Invalid value for '--cell-return'"),
        (["default-2d", "--mode", "cellular", "--jitter", "2"], "Invalid value for '--jitter'"),
    ],
)
def test_render_refuses_cellular_options_that_do_not_apply(args, message, tmp_path, capsys):
    out = tmp_path / "x.npy"
    code, _, err = run(["render", *args, "--size", "8x8", "-o", str(out)], capsys)
    assert code == 2 and message in err and not out.exists()
    assert len([line for line in err.strip().splitlines() if line.strip()]) <= 3  # click's usage lines for choices
