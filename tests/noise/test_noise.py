"""B-spline table noise, value noise and wavelet noise: mathematics, interface and bad input."""

import io
import itertools
import os
import shutil
import stat
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import stabnoise
from stabnoise.noise import _kernels
from stabnoise.noise.base import MAX_COORDINATE, grid_coordinates
from stabnoise.noise.bspline import (
    _SPLINE_AUTOCORRELATION,
    _grid_operator,
    bspline_gradient,
    bspline_value,
    bspline_weights,
    contract_axis_reference,
)
from stabnoise.noise.wavelet import wavelet_tile

# Tolerances: float64 paths agree to rounding; float32 outputs to a few float32 ulps of |values| <= 1.
RTOL64 = 1e-12
ATOL32 = 2e-6
ORDERS = (2, 3)
SHAPES = [(24,), (16, 12), (8, 6, 10)]


def _table(rng, shape, dtype=np.float64):
    return rng.uniform(-1, 1, shape).astype(dtype)


def _points(rng, n, dim, spread=40.0):
    return rng.uniform(-spread, spread, (n, dim))


@pytest.mark.parametrize("order", ORDERS)
def test_weights_partition_of_unity_and_nonnegative(order, rng):
    x = np.concatenate([rng.uniform(-50, 50, 1000), np.arange(-3, 4) * 0.5])
    _, w = bspline_weights(x, order)
    _, dw = bspline_weights(x, order, derivative=True)
    assert np.all(w >= 0)
    np.testing.assert_allclose(w.sum(axis=1), 1.0, rtol=0, atol=1e-15)
    np.testing.assert_allclose(dw.sum(axis=1), 0.0, rtol=0, atol=1e-14)


def test_quadratic_weights_match_cook_derose_formula():
    """Cook & DeRose 2005, appendix (quadratic B-spline evaluation).

    mid = ceil(p - 1/2), t = mid - (p - 1/2), weights t²/2, 1-t²/2-(1-t)²/2, (1-t)²/2.
    """
    p = np.array([0.0, 0.3, 1.7, -2.2])
    base, w = bspline_weights(p, 2)
    mid = np.ceil(p - 0.5)
    t = mid - (p - 0.5)
    np.testing.assert_array_equal(base, mid - 1)
    np.testing.assert_allclose(w, np.stack([t**2 / 2, 1 - t**2 / 2 - (1 - t) ** 2 / 2, (1 - t) ** 2 / 2], -1))
    # A lattice point gets the weights 1/8, 3/4, 1/8 centred on its own cell.
    np.testing.assert_allclose(w[0], [0.125, 0.75, 0.125])


@pytest.mark.parametrize("order", ORDERS)
def test_derivative_weights_match_finite_differences(order, rng):
    x = rng.uniform(-10, 10, 500)
    h = 1e-6
    base, dw = bspline_weights(x, order, derivative=True)
    bp, wp = bspline_weights(x + h, order)
    bm, wm = bspline_weights(x - h, order)
    same_cell = (bp == base) & (bm == base)  # stay inside one cell for the difference
    np.testing.assert_allclose(dw[same_cell], ((wp - wm) / (2 * h))[same_cell], atol=1e-8)


@pytest.mark.parametrize("order", ORDERS)
def test_spline_autocorrelation_constants_by_quadrature(order):
    """A(k) = ∫ B(x) B(x-k) dx, from our own weights by the midpoint rule (exact to ~1e-10 here)."""
    m = 20000
    x = (np.arange(m) + 0.5) / m  # one cell [0, 1): weight j belongs to cell base + j
    base, w = bspline_weights(x, order)
    lags = _SPLINE_AUTOCORRELATION[order]
    half = lags.size // 2
    # ∫ B(x - i) B(x - i - k) dx summed over cells equals Σ_j w_j w_{j+k} integrated over one cell.
    for k in range(half + 1):
        value = np.mean(np.sum(w[:, : w.shape[1] - k] * w[:, k:], axis=1))
        assert value == pytest.approx(lags[half + k], abs=1e-9)


# ------------------------------------------------------------------- compiled kernels and numpy reference
@pytest.fixture(params=["compiled", "numpy"])
def path(request, monkeypatch):
    """Run a test on both of TableNoise's paths: the compiled kernels and the numpy reference."""
    compiled = request.param == "compiled"
    if compiled and not _kernels.BUILT:
        pytest.skip("the C extension is not built: only the numpy path exists")
    monkeypatch.setattr(_kernels, "AVAILABLE", compiled)
    return request.param


def _both_paths(monkeypatch, function):
    """function() on the compiled kernels, then on the numpy reference."""
    if not _kernels.BUILT:
        pytest.skip("the C extension is not built: only the numpy path exists")
    results = []
    for compiled in (True, False):
        monkeypatch.setattr(_kernels, "AVAILABLE", compiled)
        results.append(function())
    return results


def test_extension_is_built():
    """A build without the extension still works on the numpy path, so say loudly when it happened."""
    if os.environ.get("STABNOISE_PURE_NUMPY", "").strip() not in ("", "0"):
        pytest.skip("STABNOISE_PURE_NUMPY is set: the numpy path is what is tested")
    assert _kernels.BUILT, "stabnoise.noise._ckernels was not built (no C compiler at install?)"
    assert _kernels.AVAILABLE


@pytest.mark.parametrize("order", ORDERS)
@pytest.mark.parametrize("shape", SHAPES)
@pytest.mark.parametrize("spread", [40.0, MAX_COORDINATE])
def test_points_match_numpy_reference(shape, order, spread, path, rng):
    table = _table(rng, shape)
    points = _points(rng, 3000, len(shape), spread)
    noise = stabnoise.TableNoise(table, order=order)
    np.testing.assert_allclose(noise(points), bspline_value(points, table, order=order), rtol=RTOL64, atol=1e-14)


@pytest.mark.parametrize("order", ORDERS)
@pytest.mark.parametrize("shape", SHAPES + [(32, 32, 32)])
def test_float32_points_match_numpy_reference(shape, order, path, rng):
    """float32 table and points are computed in float32; they agree with the float64 reference."""
    table = _table(rng, shape, np.float32)
    points = _points(rng, 5000, len(shape)).astype(np.float32)
    values = stabnoise.TableNoise(table, order=order)(points)
    assert values.dtype == np.float32
    reference = bspline_value(points.astype(np.float64), table.astype(np.float64), order=order)
    np.testing.assert_allclose(values, reference, rtol=0, atol=ATOL32)


@pytest.mark.parametrize("order", ORDERS)
@pytest.mark.parametrize("shape", SHAPES)
@pytest.mark.parametrize("dtype", [np.float32, np.float64])
@pytest.mark.parametrize("spread", [40.0, MAX_COORDINATE])
def test_compiled_path_equals_numpy_path(shape, order, dtype, spread, rng, monkeypatch):
    """TableNoise's compiled and numpy paths agree at points and on grids.

    At points near the origin and at the largest coordinates, and on grids of a whole period and of part of
    one; both compute float32 in float32, so they agree to a few float32 ulps.
    """
    noise = stabnoise.TableNoise(_table(rng, shape), order=order)
    points = _points(rng, 2000, len(shape), spread).astype(dtype)
    offset = rng.uniform(-spread, spread, len(shape))
    compiled, reference = _both_paths(
        monkeypatch,
        lambda: (
            noise(points),
            noise.grid(tuple(n + 5 for n in shape), dtype=dtype),
            noise.grid((15, 7, 9)[: len(shape)], spacing=0.4, offset=offset, dtype=dtype),
        ),
    )
    for fast, slow in zip(compiled, reference):
        assert fast.dtype == slow.dtype == dtype
        if dtype == np.float64:
            np.testing.assert_allclose(fast, slow, rtol=RTOL64, atol=1e-14)
        else:
            np.testing.assert_allclose(fast, slow, rtol=0, atol=ATOL32)


@pytest.mark.parametrize("order", ORDERS)
@pytest.mark.parametrize("after", [5, 1])  # 1: the last axis, a case of its own in the kernel
@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_compiled_contraction_matches_numpy_reference(order, after, dtype, rng):
    if not _kernels.BUILT:
        pytest.skip("the C extension is not built: only the numpy path exists")
    inp = rng.standard_normal((3, 11, after)).astype(dtype)
    _, index, weight = _grid_operator(np.sort(rng.uniform(-20, 20, 17)), order, 11, dtype)
    out = np.empty((3, 17, after), dtype)
    _kernels.contract_axis(inp, index, weight, out)
    atol = 1e-14 if dtype == np.float64 else 4 * ATOL32
    np.testing.assert_allclose(out, contract_axis_reference(inp, index, weight), rtol=0, atol=atol)
    _kernels.contract_axis(inp, index, weight, out, -0.5, 0.25)
    np.testing.assert_array_equal(out, np.clip(out, -0.5, 0.25))
    assert out.min() == np.float32(-0.5) and out.max() == np.float32(0.25)


@pytest.mark.parametrize(
    ("call", "error", "match"),
    [
        (lambda t, p, o: _ckernels().points(p, t, 4, -1, 1, o, 0, 10), ValueError, "order must be 2 or 3"),
        (lambda t, p, o: _ckernels().points(p.astype(np.float32), t, 2, -1, 1, o, 0, 10), TypeError, "points"),
        (lambda t, p, o: _ckernels().points(p[:, :1].copy(), t, 2, -1, 1, o, 0, 10), ValueError, "disagree"),
        (lambda t, p, o: _ckernels().points(p[::2], t, 2, -1, 1, o, 0, 5), ValueError, "not C-contiguous"),
        (lambda t, p, o: _ckernels().points(p, t[:2], 2, -1, 1, o, 0, 10), ValueError, "more than 2 needed"),
        (lambda t, p, o: _ckernels().points(p, t, 2, -1, 1, o, 5, 11), ValueError, "outside"),
        (lambda t, p, o: _ckernels().points(p, t, 2, -1, 1, o.view(np.int64), 0, 10), TypeError, "out"),
        (
            lambda t, p, o: _ckernels().points(p, t, 2, -1, 1, np.empty(10).tobytes(), 0, 10),
            BufferError,
            "not writable",
        ),
        (
            lambda t, p, o: _ckernels().contract(
                t[None], np.array([[0, 1, 9]]), np.ones((1, 3)), -1, 1, np.empty((1, 1, 8)), 0, 1
            ),
            ValueError,
            "index 9 outside",
        ),
        (
            lambda t, p, o: _ckernels().contract(
                t[None], np.array([[0, 1, 2]], np.int32), np.ones((1, 3)), -1, 1, np.empty((1, 1, 8)), 0, 1
            ),
            TypeError,
            "int64",
        ),
        (
            lambda t, p, o: _ckernels().contract(
                t[None], np.array([[0, 1]]), np.ones((1, 2)), -1, 1, np.empty((1, 1, 8)), 0, 1
            ),
            ValueError,
            "shapes disagree",
        ),
    ],
)
def test_extension_refuses_bad_arrays(call, error, match):
    """The extension checks what it reads: wrong arrays raise instead of reading outside memory."""
    table = np.zeros((6, 8))
    with pytest.raises(error, match=match):
        call(table, np.zeros((10, 2)), np.empty(10))


def _ckernels():
    if not _kernels.BUILT:
        pytest.skip("the C extension is not built")
    return _kernels._ckernels


def test_same_bytes_for_any_thread_count(rng, monkeypatch):
    """Each output depends on its own inputs only: any thread count (and split) gives identical bytes."""
    if not _kernels.BUILT:
        pytest.skip("the C extension is not built: only the numpy path exists")
    monkeypatch.setattr(_kernels, "GRAIN", 777)  # many parts, boundaries inside the kernel's blocks
    tables = [_table(rng, (16, 16, 16), np.float32), _table(rng, (24, 20))]
    results = []
    for threads in ("1", "2", "3", "7"):
        monkeypatch.setenv("STABNOISE_NUM_THREADS", threads)
        assert _kernels.num_threads() == int(threads)
        outputs = []
        for table in tables:
            noise = stabnoise.TableNoise(table, order=3)
            points = _points(np.random.default_rng(1), 20_000, table.ndim).astype(table.dtype)
            outputs += [noise(points).tobytes(), noise.grid((40, 30, 20)[: table.ndim], spacing=0.3).tobytes()]
        results.append(outputs)
    assert all(result == results[0] for result in results[1:])


@pytest.mark.parametrize("value", ["0", "-1", "two", "1.5", "1e3"])
def test_bad_thread_count_raises(value, monkeypatch, rng):
    monkeypatch.setenv("STABNOISE_NUM_THREADS", value)
    with pytest.raises(
        stabnoise.InputError, match=rf"^STABNOISE_NUM_THREADS must be a positive integer; got '{value}'$"
    ):
        _kernels.num_threads()


_FIRST_CALLS = """
import sys, time
start = time.perf_counter()
import numpy as np
import stabnoise
from stabnoise.noise import _kernels
imported = time.perf_counter()
points = np.random.default_rng(0).uniform(0, 64, (1000, 3))
noise2, noise3 = stabnoise.TableNoise.default(2), stabnoise.TableNoise.default(3)
values = [noise2(points[:, :2]), noise2(points[:, :2].astype(np.float32)), noise2.grid((64, 64)), noise3(points),
          stabnoise.ValueNoise((16, 16), rng=0)(points[:, :2]), stabnoise.WaveletNoise((16, 16), rng=0)(points[:, :2]),
          stabnoise.FractalNoise(noise2, octaves=3)(points[:, :2])]
stabnoise.PerlinNoise(dim=3)(points)  # timed only: its randomness is not the point here
done = time.perf_counter()
print(stabnoise.__file__, _kernels.AVAILABLE, imported - start, done - imported)
np.save(sys.stdout.buffer, np.concatenate([v.ravel().astype(np.float64) for v in values]))
"""


def _first_calls(package_root, **env):
    """Run _FIRST_CALLS in a fresh interpreter on the package under `package_root`."""
    environment = {k: v for k, v in os.environ.items() if k not in ("HOME", "STABNOISE_PURE_NUMPY")}
    environment.update(PYTHONPATH=str(package_root), PYTHONDONTWRITEBYTECODE="1", **env)
    done = subprocess.run(
        [sys.executable, "-c", _FIRST_CALLS], capture_output=True, env=environment, timeout=120, check=False
    )
    assert done.returncode == 0, done.stderr.decode()
    header, _, data = done.stdout.partition(b"\n")
    where, available, imported, first = header.decode().split()
    return Path(where), available == "True", float(imported), float(first), np.load(io.BytesIO(data))


def _snapshot(root):
    return sorted((str(p), p.stat().st_mtime_ns) for p in root.rglob("*"))


def test_read_only_install_without_home_imports_and_evaluates(tmp_path):
    """A read-only copy of the package and no HOME: it imports, and every noise kind evaluates fast.

    The copy has its built extension. The first evaluation of every noise kind is fast (a loose bound:
    compiling at the first call took 14-30 s), gives the same values as here, and writes nothing into the
    package.
    """
    package = Path(stabnoise.__file__).parent
    copy = tmp_path / "site"
    shutil.copytree(package, copy / "stabnoise", ignore=shutil.ignore_patterns("__pycache__"))
    for path in [copy, *copy.rglob("*")]:
        path.chmod(path.stat().st_mode & ~(stat.S_IWUSR | stat.S_IWGRP | stat.S_IWOTH))
    before = _snapshot(copy)
    try:
        where, available, _, first, values = _first_calls(copy)
        assert _snapshot(copy) == before
    finally:
        for path in [copy, *copy.rglob("*")]:
            path.chmod(path.stat().st_mode | stat.S_IWUSR)
    assert where.is_relative_to(copy)
    assert available == _kernels.BUILT
    assert first < 5.0, f"first evaluations took {first:.1f} s"
    _, _, _, _, here = _first_calls(package.parent)
    np.testing.assert_array_equal(values, here)


def test_pure_numpy_variable_selects_the_reference(tmp_path):
    """STABNOISE_PURE_NUMPY=1 makes TableNoise run on the numpy reference; both paths agree."""
    package_root = Path(stabnoise.__file__).parent.parent
    _, available, _, _, reference = _first_calls(package_root, STABNOISE_PURE_NUMPY="1")
    assert not available
    _, available, _, _, compiled = _first_calls(package_root)
    assert available == _kernels.BUILT
    np.testing.assert_allclose(reference, compiled, rtol=0, atol=ATOL32)


@pytest.mark.parametrize("order", ORDERS)
def test_grid_of_part_of_a_period_equals_points(order, path, rng):
    """A grid covering a block of the table (cut out first), also across the wrap, equals the points."""
    noise = stabnoise.TableNoise(_table(rng, (32, 24, 16)), order=order)
    for offset in ([3.3, -5.1, 14.2], [-0.5, 0.5, 0.0]):
        grid = noise.grid((20, 9, 7), spacing=0.3, offset=offset)
        axes = grid_coordinates((20, 9, 7), 3, noise.period, spacing=0.3, offset=offset)
        points = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1)
        np.testing.assert_allclose(grid, noise(points), rtol=1e-12, atol=1e-14)


@pytest.mark.parametrize("order", ORDERS)
@pytest.mark.parametrize("shape", SHAPES)
def test_grid_equals_points(shape, order, path, rng):
    noise = stabnoise.TableNoise(_table(rng, shape), order=order)
    grid_shape = tuple(n + 3 for n in shape)
    scale = rng.uniform(0.2, 1.5, len(shape))
    offset = rng.uniform(-30, 30, len(shape))
    axes = grid_coordinates(grid_shape, len(shape), noise.period, spacing=scale, offset=offset)
    points = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1)
    np.testing.assert_allclose(
        noise.grid(grid_shape, spacing=scale, offset=offset), noise(points), rtol=1e-12, atol=1e-14
    )
    # p_k = offset_k + i_k * scale_k, checked at one sample
    index = tuple(n - 1 for n in grid_shape)
    point = offset + np.array(index) * scale
    assert noise.grid(grid_shape, spacing=scale, offset=offset)[index] == pytest.approx(float(noise(point)), abs=1e-12)


@pytest.mark.parametrize("order", ORDERS)
@pytest.mark.parametrize("shape", SHAPES)
def test_gradient_matches_finite_differences(shape, order, rng):
    table = _table(rng, shape)
    noise = stabnoise.TableNoise(table, order=order)
    points = _points(rng, 200, len(shape))
    h = 1e-6
    numeric = np.stack([(noise(points + h * e) - noise(points - h * e)) / (2 * h) for e in np.eye(len(shape))], axis=-1)
    np.testing.assert_allclose(noise.gradient(points), numeric, atol=1e-6)
    np.testing.assert_allclose(noise.gradient(points), bspline_gradient(points, table, order=order), rtol=1e-13)


@pytest.mark.parametrize("order", ORDERS)
def test_continuity_across_cell_boundaries(order, rng):
    """Values and first derivatives agree from both sides of every cell boundary (C^1 for both orders)."""
    noise = stabnoise.TableNoise(_table(rng, (10, 10)), order=order)
    # Quadratic cells end at half-integers, cubic cells at integers.
    boundary = np.arange(-5, 15) + (0.5 if order == 2 else 0.0)
    y = rng.uniform(0, 10, boundary.size)
    eps = 1e-9
    left = np.stack([boundary - eps, y], -1)
    right = np.stack([boundary + eps, y], -1)
    np.testing.assert_allclose(noise(left), noise(right), atol=1e-8)
    np.testing.assert_allclose(noise.gradient(left), noise.gradient(right), atol=1e-7)


@pytest.mark.parametrize("order", ORDERS)
def test_constant_table_is_reproduced_exactly(order, path, rng):
    noise = stabnoise.TableNoise(np.full((6, 8), 0.375), order=order)
    # The weights sum to one up to rounding, so the constant comes back to within a few ulps.
    np.testing.assert_allclose(noise(_points(rng, 1000, 2)), 0.375, rtol=0, atol=4e-16)
    np.testing.assert_allclose(noise.grid((20, 30)), 0.375, rtol=0, atol=4e-16)
    np.testing.assert_allclose(noise.gradient(_points(rng, 50, 2)), 0.0, atol=1e-14)


@pytest.mark.parametrize("order", ORDERS)
def test_output_never_leaves_table_bounds(order, path, rng):
    # A table pushed against its bounds: many values exactly at lo and hi.
    table = np.clip(rng.uniform(-1.5, 1.5, (16, 16)), -1, 1)
    noise = stabnoise.TableNoise(table, order=order, bounds=(-1, 1))
    assert noise.range == (-1.0, 1.0)
    for values in (noise(_points(rng, 100000, 2)), noise.grid((257, 129))):
        assert values.min() >= -1.0 and values.max() <= 1.0
    # Default range: the bounds the table declares, else (-1, 1) — never silently the table's extremes.
    assert stabnoise.TableNoise(table * 0.5).range == stabnoise.DEFAULT_BOUNDS
    declared = stabnoise.Table(table * 0.5, bounds=(-0.5, 0.5))
    assert stabnoise.TableNoise(declared).range == (-0.5, 0.5)
    with pytest.raises(stabnoise.InputError, match="outside bounds"):
        stabnoise.TableNoise(table * 2)


def test_periodicity_and_seamless_tiling(rng):
    table = _table(rng, (12, 8))
    noise = stabnoise.TableNoise(table)
    points = _points(rng, 500, 2)
    shifted = points + np.array([12.0, -16.0])
    np.testing.assert_allclose(noise(points), noise(shifted), atol=1e-12)
    image = noise.grid((48, 32))  # default scale: one period
    assert noise.period == (12, 8)
    # The sample one step past the last column equals the first column: the image tiles.
    past_edge = noise.grid((48, 33), spacing=(12 / 48, 8 / 32))
    np.testing.assert_allclose(past_edge[:, 32], image[:, 0], atol=1e-12)


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_dtype_kept_and_float32_agrees(dtype, rng):
    table = _table(rng, (32, 32))
    points = _points(rng, 2000, 2).astype(dtype)
    noise64 = stabnoise.TableNoise(table)
    noise32 = stabnoise.TableNoise(table.astype(np.float32))
    values = noise32(points)
    assert values.dtype == dtype and noise32.gradient(points).dtype == dtype
    np.testing.assert_allclose(values, noise64(points.astype(np.float64)), atol=ATOL32)
    assert noise32.grid((64, 64)).dtype == np.float32
    assert noise64.grid((64, 64), dtype=np.float32).dtype == np.float32
    np.testing.assert_allclose(noise32.grid((64, 64)), noise64.grid((64, 64)), atol=ATOL32)


def test_float32_points_on_a_float64_table_are_computed_in_float32(path, rng):
    """As on grids, the points' dtype sets the arithmetic: the same values as on a float32 copy."""
    table = _table(rng, (16, 16, 16))
    points = _points(rng, 3000, 3)
    noise64 = stabnoise.TableNoise(table)
    values = noise64(points.astype(np.float32))
    np.testing.assert_array_equal(values, stabnoise.TableNoise(table.astype(np.float32))(points.astype(np.float32)))
    np.testing.assert_allclose(values, noise64(points.astype(np.float32).astype(np.float64)), atol=ATOL32)


def test_shapes_are_kept(rng):
    noise = stabnoise.TableNoise(_table(rng, (8, 8, 8)))
    points = _points(rng, 60, 3).reshape(3, 4, 5, 3)
    assert noise(points).shape == (3, 4, 5)
    assert noise.gradient(points).shape == (3, 4, 5, 3)
    assert noise(np.zeros(3)).shape == ()
    assert noise(np.zeros((0, 3))).shape == (0,)
    assert noise.dim == 3 and noise.period == (8, 8, 8)


def test_large_coordinates_keep_precision(path, rng):
    """The lattice index is split off in float64: far from the origin the noise equals the noise near it."""
    table = _table(rng, (16, 16))
    noise = stabnoise.TableNoise(table)
    near = np.round(rng.uniform(0, 16, (200, 2)) * 256) / 256  # on the float64 grid of 2**44 (step 2**-8)
    far = near + 16.0 * 2**40  # a whole number of periods: exactly the same points, far away
    np.testing.assert_allclose(noise(far), noise(near), rtol=0, atol=1e-13)
    np.testing.assert_allclose(noise.grid((8, 8), offset=16.0 * 2**36), noise.grid((8, 8)), atol=1e-4)


def test_variance_is_the_spatial_variance(rng):
    noise = stabnoise.TableNoise(_table(rng, (16, 24)))
    # Rectangle rule, 16 samples per cell: the integrand is a periodic C^1 piecewise polynomial, so the
    # rule converges fast (relative error ~3e-6 here, ~1e-7 with 32 samples); 2e-5 leaves a margin.
    sampled = noise.grid((16 * 16, 24 * 16)).var()
    assert noise.variance == pytest.approx(sampled, rel=2e-5)


def test_value_noise_is_table_noise_on_uniform_table():
    noise = stabnoise.ValueNoise((32, 32), rng=7, bounds=(-0.5, 0.5))
    expected = np.random.default_rng(7).uniform(-0.5, 0.5, (32, 32))
    np.testing.assert_array_equal(noise.table, expected)
    assert noise.range == (-0.5, 0.5)


def test_same_seed_same_values():
    a = stabnoise.WaveletNoise((16, 16), rng=3).grid((32, 32))
    b = stabnoise.WaveletNoise((16, 16), rng=3).grid((32, 32))
    assert a.tobytes() == b.tobytes()
    assert not np.array_equal(a, stabnoise.WaveletNoise((16, 16), rng=4).grid((32, 32)))


def test_wavelet_tile_is_band_limited_before_the_offset_fix(rng):
    tile = wavelet_tile((32, 32), rng=rng)
    # The tile is N + shift(N) with N = R - R↓↑; X↓↑ of it is small but N itself satisfies N↓↑ ≈ 0 only
    # approximately (the filters are not exact projections), so check the energy ratio.
    assert np.sum(stabnoise.down_up(tile) ** 2) < 0.05 * np.sum(tile**2)


def test_wavelet_variance_2d_matches_cook_derose():
    """Cook & DeRose 2005 (section 5): single-band variance 0.265 for 2D noise from unit Gaussian input.

    Mean over 8 seeded 128² tiles of the exact spatial variance; required within 5%.
    """
    values = [stabnoise.WaveletNoise((128, 128), rng=seed).variance for seed in range(8)]
    assert np.mean(values) == pytest.approx(0.265, rel=0.05)


def test_wavelet_variance_3d_value_measured():
    """3D single-band variance for unit Gaussian input: 0.195 ± 0.003 over the whole period (32³ tiles).

    Cook & DeRose 2005 (section 5) publish 0.210; the Limitations page of the documentation
    (docs/results/limitations.md) says why we believe our tile is faithful (it equals a loop-by-loop
    transcription of their appendix, and the same tiles reproduce their 2D 0.265 and projected 0.296).
    Random points agree with the exact period average.
    """
    values = [stabnoise.WaveletNoise((32, 32, 32), rng=seed).variance for seed in range(3)]
    # Seed-to-seed spread of the exact variance on 32³ is about 0.003: 2σ tolerance.
    assert np.mean(values) == pytest.approx(0.195, abs=0.006)
    noise = stabnoise.WaveletNoise((32, 32, 32), rng=0)
    points = np.random.default_rng(5).uniform(0, 32, (200_000, 3))
    # 200k random points: the sample variance's relative standard error is ~1% for this correlated field.
    assert noise(points).var() == pytest.approx(noise.variance, rel=0.04)


def _plane_variance(tile, fraction):
    """Mean exact variance of the axis-2 planes at z + `fraction` of a 3D tile's quadratic B-spline noise."""
    base, weights = bspline_weights(np.array([fraction]))
    variances = []
    for z in range(tile.shape[2]):
        plane = sum(weights[0, j] * tile[:, :, (z + base[0] + j) % tile.shape[2]] for j in range(3))
        variances.append(stabnoise.TableNoise(plane, bounds=(plane.min(), plane.max())).variance)
    return float(np.mean(variances))


def test_wavelet_variance_3d_depends_on_where_slices_are_cut():
    """Planes at integer z give 0.221, at z + 1/4 0.197, at z + 1/2 0.167 (64³ tile, exact per plane).

    A figure read off axis-aligned slices depends on where they are cut; the published 0.210 lies inside
    this spread, and the paper does not say how it was sampled.
    """
    tile = stabnoise.WaveletNoise((64, 64, 64), rng=0).table
    # Seed-to-seed spread on 64³ is below 3e-4 (measured over 3 seeds); 0.003 leaves room for rounding.
    assert _plane_variance(tile, 0.0) == pytest.approx(0.221, abs=0.003)
    assert _plane_variance(tile, 0.25) == pytest.approx(0.197, abs=0.003)
    assert _plane_variance(tile, 0.5) == pytest.approx(0.167, abs=0.003)


def _projected_by_appendix_loops(table, point, normal):
    """Cook & DeRose's WProjectedNoise, loop by loop (their support box and piecewise basis)."""
    n = table.shape[0]
    box = [3 * abs(normal[i]) + 3 * np.sqrt((1 - normal[i] ** 2) / 2) for i in range(3)]
    ranges = [range(int(np.ceil(point[i] - box[i])), int(np.floor(point[i] + box[i])) + 1) for i in range(3)]
    result = 0.0
    for c in itertools.product(*ranges):
        dot = sum(normal[i] * (point[i] - c[i]) for i in range(3))
        weight = 1.0
        for i in range(3):
            t = (c[i] + normal[i] * dot / 2) - (point[i] - 1.5)
            t1, t2, t3 = t - 1, 2 - t, 3 - t
            weight *= (
                0
                if (t <= 0 or t >= 3)
                else t * t / 2
                if t < 1
                else 1 - (t1 * t1 + t2 * t2) / 2
                if t < 2
                else t3 * t3 / 2
            )
        result += weight * table[c[0] % n, c[1] % n, c[2] % n]
    return result


@pytest.mark.parametrize("normal", [(0.0, 0.0, 1.0), (1.0, 1.0, 1.0), (0.3, -0.5, 0.8)])
def test_projected_matches_appendix_loops(normal, rng):
    noise = stabnoise.WaveletNoise((16, 16, 16), rng=rng)
    points = _points(rng, 40, 3)
    unit = np.asarray(normal) / np.linalg.norm(normal)
    expected = [_projected_by_appendix_loops(noise.table, p, unit) for p in points]
    np.testing.assert_allclose(noise.projected(points, normal), expected, rtol=RTOL64, atol=1e-13)
    # One normal per point gives the same as one for all.
    np.testing.assert_allclose(noise.projected(points, np.tile(normal, (40, 1))), expected, rtol=RTOL64, atol=1e-13)


def test_projected_variance_matches_cook_derose():
    """Cook & DeRose 2005: single-band variance 0.296 for 3D noise projected onto 2D (unit Gaussian input).

    Mean over five normals (axes, diagonals, a general one) of the variance at 20k random points of a
    seeded 64³ tile; per normal it is 0.29-0.31 (axis normals highest). Required within 5%.
    """
    noise = stabnoise.WaveletNoise((64, 64, 64), rng=1)
    points = np.random.default_rng(2).uniform(0, 64, (20_000, 3))
    normals = [(0, 0, 1), (1, 0, 0), (1, 1, 1), (1, -2, 3), (0, 1, 1)]
    assert np.mean([noise.projected(points, n).var() for n in normals]) == pytest.approx(0.296, rel=0.05)


def test_projected_noise_stays_band_limited_on_its_plane():
    """Why projection exists (Cook & DeRose Fig. 7): a slice of 3D noise has low frequencies; projected not.

    Four planes z = const, each one 64x64 period of a 64³ tile: the share of energy below the octave
    (1/4 cycle per cell) is 0.18-0.26 for the slice and 0.07 projected along the plane's normal.
    """
    noise = stabnoise.WaveletNoise((64, 64, 64), rng=3)
    plane = np.stack(np.meshgrid(np.arange(64.0), np.arange(64.0), indexing="ij"), axis=-1)
    points = [np.concatenate([plane, np.full((64, 64, 1), z)], axis=-1) for z in (3.0, 10.25, 21.5, 40.7)]
    sliced = stabnoise.spectrum.power_spectrum([noise(p) for p in points], window="none")
    projected = stabnoise.spectrum.power_spectrum([noise.projected(p, (0, 0, 1)) for p in points], window="none")
    below_sliced = stabnoise.spectrum.band_fractions(sliced)["below"]
    below_projected = stabnoise.spectrum.band_fractions(projected)["below"]
    assert below_projected < 0.1 < 0.15 < below_sliced


@pytest.mark.parametrize(
    ("normal", "match"),
    [
        ((0.0, 0.0, 0.0), "finite and nonzero"),
        ((np.nan, 0.0, 1.0), "finite and nonzero"),
        ((0.0, 1.0), r"shape \(3,\)"),
        ("up", "3 numbers"),
    ],
)
def test_projected_bad_normals_raise(normal, match, rng):
    noise = stabnoise.WaveletNoise((8, 8, 8), rng=rng)
    with pytest.raises(stabnoise.InputError, match=match):
        noise.projected(np.zeros((5, 3)), normal)


def test_projected_needs_a_3d_tile(rng):
    with pytest.raises(stabnoise.InputError, match="needs a 3D tile"):
        stabnoise.WaveletNoise((8, 8), rng=rng).projected(np.zeros((2, 2)), (0, 1))


# ----------------------------------------------------------------------------------------- bad input
@pytest.mark.parametrize(
    ("points", "match"),
    [
        (np.zeros((4, 3)), r"shape \(\.\.\., 2\)"),
        (np.array([[0.0, np.nan]]), "NaN or infinite"),
        (np.array([[0.0, np.inf]]), "NaN or infinite"),
        (np.array([["a", "b"]]), "real numbers"),
        (np.array([[0.0, 2.0**60]]), "magnitude"),
        ([[0.0, 1.0], [2.0]], "numeric array"),
    ],
)
def test_bad_points_raise(points, match, rng):
    noise = stabnoise.TableNoise(_table(rng, (8, 8)))
    with pytest.raises(stabnoise.InputError, match=match):
        noise(points)
    with pytest.raises(stabnoise.InputError, match=match):
        noise.gradient(points)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"shape": (8,)}, "shape must be 2"),
        ({"shape": (8, 0)}, "shape must be 2"),
        ({"shape": (8, 8), "spacing": 0.0}, "spacing must be > 0"),
        ({"shape": (8, 8), "spacing": (1.0, 2.0, 3.0)}, "spacing must be a number or 2"),
        ({"shape": (8, 8), "offset": np.nan}, "offset must be finite"),
        ({"shape": (8, 8), "offset": 2.0**55}, "grid reaches"),
        ({"shape": (8, 8), "dtype": np.int32}, "dtype must be"),
    ],
)
def test_bad_grid_raises(kwargs, match, rng):
    noise = stabnoise.TableNoise(_table(rng, (8, 8)))
    shape = kwargs.pop("shape")
    with pytest.raises(stabnoise.InputError, match=match):
        noise.grid(shape, **kwargs)


def test_bad_tables_raise(rng):
    with pytest.raises(stabnoise.InputError, match="NaN"):
        stabnoise.TableNoise(np.array([[0.0, np.nan], [1.0, 2.0]]))
    with pytest.raises(stabnoise.InputError, match="order must be 2"):
        stabnoise.TableNoise(_table(rng, (4, 4)), order=1)
    with pytest.raises(stabnoise.InputError, match="outside bounds"):
        stabnoise.TableNoise(_table(rng, (4, 4)), bounds=(0, 0.5))
    with pytest.raises(stabnoise.InputError, match="dimensions"):
        stabnoise.TableNoise(np.zeros((2, 2, 2, 2, 2)))
    with pytest.raises(stabnoise.InputError, match="even"):
        stabnoise.WaveletNoise((9, 8))
    with pytest.raises(stabnoise.InputError, match="shape must be"):
        stabnoise.ValueNoise((4, -1))


@pytest.mark.parametrize(
    ("build", "error", "match"),
    [
        (lambda: stabnoise.PerlinNoise(rng=-1), stabnoise.InputError, "rng must be a seed >= 0"),
        (lambda: stabnoise.PerlinNoise(rng="abc"), stabnoise.InputError, "rng must be None, an integer seed"),
        (lambda: stabnoise.PerlinNoise(3), TypeError, "positional"),
        (lambda: stabnoise.PerlinNoise(dim=True), stabnoise.InputError, "dim must be a whole number"),
        (lambda: stabnoise.ValueNoise((8, 8), rng=1.5), stabnoise.InputError, "rng must be None"),
        (lambda: stabnoise.ValueNoise((4, 4, 4, 4, 4)), stabnoise.InputError, "shape must be 1 to 4"),
        (lambda: stabnoise.ValueNoise((8, 8), bounds=(1, 0)), stabnoise.InputError, "lo < hi"),
        (lambda: stabnoise.WaveletNoise((8, 7)), stabnoise.InputError, "even integers"),
        (lambda: stabnoise.WaveletNoise((8, 8), rng=True), stabnoise.InputError, "rng must be None"),
        (lambda: stabnoise.TableGradientNoise.from_angles(np.zeros((4, 4, 4))), stabnoise.InputError, "2 dimensions"),
        (
            lambda: stabnoise.TableGradientNoise.from_angles(np.full((4, 4), 3.0)),
            stabnoise.InputError,
            "outside bounds",
        ),
        (lambda: stabnoise.builtin_noise("simplex"), stabnoise.InputError, "kind must be one of"),
        (lambda: stabnoise.builtin_noise("perlin", order=3), stabnoise.InputError, "order does not apply to perlin"),
    ],
)
def test_bad_noise_arguments_give_one_line_errors(build, error, match):
    with pytest.raises(error, match=match) as raised:
        build()
    assert "\n" not in str(raised.value)


@pytest.mark.parametrize(
    "noise",
    [
        lambda: stabnoise.TableNoise(np.zeros((4, 4))),
        lambda: stabnoise.ValueNoise((8, 8), rng=0),
        lambda: stabnoise.WaveletNoise((8, 8), rng=0),
        lambda: stabnoise.PerlinNoise(),
        lambda: stabnoise.TableGradientNoise.from_angles(np.zeros((4, 4))),
    ],
)
def test_every_noise_is_2d_by_default_and_immutable(noise):
    noise = noise()
    assert noise.dim == 2
    for name in ("dim", "range", "period", "table", "order", "kind"):
        with pytest.raises(AttributeError):
            setattr(noise, name, None)


def test_registry_builds_each_kind_and_refuses_unused_options():
    for name in stabnoise.noise.KINDS:
        noise = stabnoise.builtin_noise(name, dim=3, rng=1)
        assert isinstance(noise, stabnoise.Noise) and noise.dim == 3
    assert stabnoise.builtin_noise("value", rng=0, period=16).period == (16, 16)
    assert stabnoise.builtin_noise("value", rng=0, period=None).period == (128, 128)  # None: the default
    assert np.array_equal(stabnoise.builtin_noise("value", rng=4).table, stabnoise.ValueNoise((128, 128), rng=4).table)


@pytest.mark.parametrize(
    "call", [lambda n, p: n(p), lambda n, p: n.gradient(p), lambda n, p: n.grid((2, 2), dtype=np.float32)]
)
def test_float32_is_refused_for_a_range_float32_cannot_hold(call):
    """A table of values beyond float32's largest: float32 points or grids overflowed to inf and NaN."""
    table = np.random.default_rng(0).uniform(-1, 1, (8, 8)) * 1e39
    noise = stabnoise.TableNoise(table, bounds=(-1e39, 1e39))
    points = np.random.default_rng(1).uniform(0, 8, (4, 2))
    with pytest.raises(stabnoise.InputError, match=r"dtype float32 cannot hold this noise's range"):
        call(noise, points.astype(np.float32))
    assert np.all(np.isfinite(noise(points)))  # float64 holds it


@pytest.mark.parametrize("spacing, offset", [(1e308, 0.0), (1.0, 1e300), (2.0**49, 2.0**49)])
def test_grids_beyond_the_coordinate_limit_are_refused_before_any_overflow(spacing, offset):
    """A huge spacing overflowed in offset + i * spacing (a RuntimeWarning) before the reach was checked."""
    import warnings

    noise = stabnoise.TableNoise(np.random.default_rng(0).uniform(-1, 1, (8, 8)))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(stabnoise.InputError, match=r"grid reaches coordinate .*; at most 1.13e\+15"):
            noise.grid((4, 4), spacing=spacing, offset=offset)
