"""Four dimensions through the core: measures, filters, the stabilizer, table noise, fractals, loops, the CLI.

Every measure is checked against its definition written out directly (slow loops over a small table),
every gradient against central differences, the compiled 4D kernel against the plain-numpy reference,
and looping renders for tiling in space and closing in time.
"""

import itertools
import json
import math

import numpy as np
import pytest

import stabnoise
from cli_helpers import run
from stabnoise import InputError, filters
from stabnoise._validation import SUPPORTED_DIMS
from stabnoise.io.tables import load_table
from stabnoise.noise import LoopNoise, _kernels
from stabnoise.noise.bspline import bspline_gradient, bspline_value
from stabnoise.noise.fractal import _PLASTIC, octave_offsets, octave_rotations

SHAPE = (6, 4, 4, 8)  # small, and not a cube: catches axes taken in the wrong order
HALF = (-0.5, 0.5)


def test_four_dimensions_are_supported():
    assert SUPPORTED_DIMS == (1, 2, 3, 4)


# --- measures against their definitions -------------------------------------------------------------


def _direct_autocorrelations(y, periodic):
    """``sum_i y_i y_{i+k} / sum_i y_i²`` at every non-zero offset, by explicit shifts (no FFT)."""
    energy = float(np.sum(y * y))
    ranges = [range(n) if periodic else range(-(n - 1), n) for n in y.shape]
    values = []
    for k in itertools.product(*ranges):
        if not any(k):
            continue
        if periodic:
            shifted = np.roll(y, [-j for j in k], axis=tuple(range(y.ndim)))
            values.append(float(np.sum(y * shifted)) / energy)
        else:  # the products of the values both inside the table
            a = tuple(slice(max(0, -j), n - max(0, j)) for j, n in zip(k, y.shape))
            b = tuple(slice(max(0, j), n - max(0, -j)) for j, n in zip(k, y.shape))
            values.append(float(np.sum(y[a] * y[b])) / energy)
    return np.array(values)


@pytest.mark.parametrize("periodic", [True, False])
def test_ac_matches_direct_sum(periodic, rng):
    x = rng.uniform(-1, 1, (4, 4, 2, 4))
    direct = np.sum(np.abs(_direct_autocorrelations(x - x.mean(), periodic)))
    assert stabnoise.ac(x, periodic=periodic) == pytest.approx(direct, rel=1e-10)


def _down_up_matrix(n):
    """Cook & DeRose's down-up operator of one periodic axis, built from the printed loops."""
    down = np.zeros((n // 2, n))
    for i in range(n // 2):
        for k in range(2 * i - 16, 2 * i + 16):
            down[i, k % n] += filters.ANALYSIS_COEFFS[k - 2 * i + 16]
    up = np.zeros((n, n // 2))
    for m in range(n // 2):
        up[2 * m, m] += 0.75
        up[2 * m, (m + 1) % (n // 2)] += 0.25
        up[2 * m + 1, m] += 0.25
        up[2 * m + 1, (m + 1) % (n // 2)] += 0.75
    return up @ down


def test_separable_bl_matches_kronecker_product(rng):
    x = rng.uniform(-0.5, 0.5, SHAPE)
    operator = _down_up_matrix(SHAPE[0])
    for n in SHAPE[1:]:
        operator = np.kron(operator, _down_up_matrix(n))
    direct = float(np.sum((operator @ x.ravel()) ** 2))
    assert stabnoise.bl(x, bounds=HALF, band_limit="separable") == pytest.approx(direct, rel=1e-10)
    np.testing.assert_allclose(filters.down_up(x).ravel(), operator @ x.ravel(), atol=1e-13)


def test_radial_bl_matches_full_spectrum_sum(rng):
    """(1/N) sum_f L(|f|) |X̂(f)|² over the full (not half) spectrum, L interpolated at each radius."""
    x = rng.uniform(-0.5, 0.5, SHAPE)
    spectrum = np.abs(np.fft.fftn(x)) ** 2
    points = filters.RADIAL_RESPONSE_POINTS
    profile = filters.half_band_response(points)[: points // 2 + 1]
    direct = 0.0
    for index in np.ndindex(*SHAPE):
        radius = math.sqrt(sum(np.fft.fftfreq(n)[i] ** 2 for i, n in zip(index, SHAPE)))
        direct += np.interp(radius, np.arange(points // 2 + 1) / points, profile, right=0.0) * spectrum[index]
    assert stabnoise.bl(x, bounds=HALF, band_limit="radial") == pytest.approx(direct / x.size, rel=1e-10)


def test_cs_and_d2_depend_only_on_the_values(rng):
    """CS and D² bucket values: a 4D table measures as its values in a line, and D² is the hard-bucket sum."""
    x = rng.uniform(-1, 1, SHAPE)
    assert stabnoise.cs(x) == pytest.approx(stabnoise.cs(x.ravel()), rel=1e-12)
    k = x.size // 5
    counts = np.histogram(x, bins=k, range=(-1, 1))[0]
    d2, _ = stabnoise.chi_squared(x)
    assert d2 == pytest.approx(np.sum((counts - x.size / k) ** 2) / (x.size / k), rel=1e-12)


def _assert_gradient(value_and_gradient, x, rng, count=20, step=1e-6):
    _, grad = value_and_gradient(x)
    indices = rng.choice(x.size, size=count, replace=False)
    numeric = []
    for i in indices:
        plus, minus = x.copy(), x.copy()
        plus.flat[i] += step
        minus.flat[i] -= step
        numeric.append((value_and_gradient(plus)[0] - value_and_gradient(minus)[0]) / (2 * step))
    assert np.max(np.abs(grad.flat[indices] - np.array(numeric))) <= 1e-5 * max(np.abs(grad).max(), 1e-12)


@pytest.mark.parametrize(
    "term",
    [
        lambda t: stabnoise.cs(t, bounds=HALF, gradient=True),
        lambda t: stabnoise.ac(t, periodic=True, gradient=True),
        lambda t: stabnoise.ac(t, periodic=False, gradient=True),
        lambda t: stabnoise.bl(t, bounds=HALF, band_limit="separable", gradient=True),
        lambda t: stabnoise.bl(t, bounds=HALF, band_limit="radial", gradient=True),
    ],
    ids=["cs", "ac-periodic", "ac-aperiodic", "bl-separable", "bl-radial"],
)
def test_measure_gradients_match_finite_differences(term, rng):
    _assert_gradient(term, rng.uniform(-0.45, 0.45, SHAPE), rng)


def test_band_limit_projection_zeroes_bl(rng):
    projected = filters.band_limit_projection(rng.uniform(-0.5, 0.5, SHAPE))
    assert stabnoise.bl(projected, bounds=HALF) < 1e-24 * projected.size


def test_radial_response_is_the_1d_response_along_an_axis():
    response = filters.radial_half_band_response((16, 8, 8, 16))
    np.testing.assert_allclose(response[:, 0, 0, 0], filters.half_band_response(16), atol=2e-6)
    with pytest.raises(InputError, match="shape must have 1 to 4 even sizes"):
        filters.radial_half_band_response((4, 4, 4, 4, 4))


def test_equal_volume_scale_of_the_4_ball():
    """s_4 = 2 / V_4^(1/4) with V_4 = π²/2: the ball of radius s_4/4 has the volume of the cube |ω_i| < 1/4."""
    from stabnoise._stabilize._spectral import _equal_volume_scale

    s = _equal_volume_scale(4)
    assert s == pytest.approx(2.0 / (math.pi**2 / 2) ** 0.25, rel=1e-15)
    assert math.pi**2 / 2 * (s / 4) ** 4 == pytest.approx(0.5**4, rel=1e-12)


# --- the stabilizer ---------------------------------------------------------------------------------


def test_spectral_stabilization_improves_every_measure():
    result = stabnoise.stabilize((8, 8, 8, 8), rng=3)
    assert result.success and result.band_limit == "radial"
    before, after = result.before, result.after
    assert after.cs < 1e-3 * before.cs and after.ac < 0.25 * before.ac and after.bl < 0.1 * before.bl
    assert result.objective_after < result.objective_before


def test_separable_stabilization_reaches_the_band_limit():
    result = stabnoise.stabilize((8, 8, 8, 8), rng=3, preset="separable")
    assert result.after.bl < 1e-4 * result.before.bl and result.after.ac < 0.25 * result.before.ac


@pytest.mark.slow  # the paper's method in 4D (about 5 s); CI runs it
def test_paper_method_improves_the_objective():
    result = stabnoise.stabilize((4, 4, 4, 4), rng=3, method="paper", max_iter=4)
    assert result.objective_after < 0.8 * result.objective_before
    assert result.table.shape == (4, 4, 4, 4) and result.table.min() >= -1 and result.table.max() <= 1


def test_stabilize_refuses_five_dimensions():
    with pytest.raises(InputError, match=r"^shape must have 1 to 4 sizes; got \(4, 4, 4, 4, 4\)$"):
        stabnoise.stabilize((4, 4, 4, 4, 4))


@pytest.mark.parametrize("call", [stabnoise.cs, stabnoise.ac, stabnoise.bl, stabnoise.TableNoise])
def test_five_dimensional_tables_are_refused(call):
    with pytest.raises(InputError, match="has 5 dimensions .* allowed: 1, 2, 3, 4"):
        call(np.zeros((2, 2, 2, 2, 2)) + np.arange(2))


# --- table noise ------------------------------------------------------------------------------------


def _table(rng, dtype=np.float64):
    return rng.uniform(-1, 1, SHAPE).astype(dtype)


@pytest.fixture(params=["compiled", "numpy"])
def path(request, monkeypatch):
    """Both of TableNoise's paths: the compiled kernels and the numpy reference."""
    if request.param == "compiled" and not _kernels.BUILT:
        pytest.skip("the C extension is not built: only the numpy path exists")
    monkeypatch.setattr(_kernels, "AVAILABLE", request.param == "compiled")
    return request.param


@pytest.mark.parametrize("order", [2, 3])
@pytest.mark.parametrize("spread", [40.0, 2.0**40])
def test_compiled_points_match_numpy_reference(order, spread, rng):
    if not _kernels.AVAILABLE:
        pytest.skip("the compiled kernels are not in use (not built, or STABNOISE_PURE_NUMPY set)")
    table = _table(rng)
    points = rng.uniform(-spread, spread, (5000, 4))
    values = stabnoise.TableNoise(table, order=order)(points)
    np.testing.assert_allclose(values, bspline_value(points, table, order=order), rtol=1e-12, atol=1e-14)
    single = stabnoise.TableNoise(table.astype(np.float32), order=order)(points.astype(np.float32))
    assert single.dtype == np.float32
    reference = bspline_value(points.astype(np.float32).astype(np.float64), table.astype(np.float32), order=order)
    np.testing.assert_allclose(single, reference, rtol=0, atol=2e-6)


@pytest.mark.parametrize("order", [2, 3])
def test_grid_equals_points(order, path, rng):
    noise = stabnoise.TableNoise(_table(rng), order=order)
    shape, spacing, offset = (7, 5, 4, 9), rng.uniform(0.2, 1.5, 4), rng.uniform(-30, 30, 4)
    axes = [o + np.arange(n) * s for n, s, o in zip(shape, spacing, offset)]
    points = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1)
    np.testing.assert_allclose(noise.grid(shape, spacing=spacing, offset=offset), noise(points), rtol=1e-12, atol=1e-14)


def test_grid_of_a_whole_period_tiles(path, rng):
    noise = stabnoise.TableNoise(_table(rng))
    grid = noise.grid(tuple(2 * n for n in SHAPE), spacing=1.0)
    np.testing.assert_allclose(grid[: SHAPE[0]], grid[SHAPE[0] :], atol=1e-14)
    np.testing.assert_allclose(grid[..., : SHAPE[3]], grid[..., SHAPE[3] :], atol=1e-14)


def _numeric_gradient(noise, points, h=1e-6):
    return np.stack([(noise(points + h * e) - noise(points - h * e)) / (2 * h) for e in np.eye(points.shape[1])], -1)


def _noises(rng):
    table = stabnoise.TableNoise(_table(rng))
    return {
        "table quadratic": table,
        "table cubic": stabnoise.TableNoise(_table(rng), order=3),
        "value": stabnoise.ValueNoise(SHAPE, rng=1),
        "fbm": stabnoise.FractalNoise(table, octaves=4),
        "turbulence": stabnoise.FractalNoise(table, mode="turbulence", octaves=3),
        "fbm rotated": stabnoise.FractalNoise(table, octaves=4, rotate=True),
        "loop": LoopNoise(table),
        "loop of fbm": LoopNoise(stabnoise.FractalNoise(table, octaves=3), length=11.0),
    }


@pytest.mark.parametrize("name", list(_noises(np.random.default_rng(0))))
def test_gradient_matches_finite_differences(name, path, rng):
    noise = _noises(rng)[name]
    points = rng.uniform(-20, 20, (150, noise.dim))
    if name == "turbulence":  # |band| has a kink where a band crosses 0: keep points away from it
        band = noise.source(points * 1.0)
        points = points[np.abs(band) > 1e-3]
    np.testing.assert_allclose(noise.gradient(points), _numeric_gradient(noise, points), atol=2e-6)


def test_table_gradient_matches_reference(rng):
    table = _table(rng)
    points = rng.uniform(-20, 20, (300, 4))
    for order in (2, 3):
        gradient = stabnoise.TableNoise(table, order=order).gradient(points)
        np.testing.assert_allclose(gradient, bspline_gradient(points, table, order=order), rtol=1e-12, atol=1e-14)


@pytest.mark.parametrize("name", ["fbm", "turbulence", "value", "loop", "loop of fbm"])
def test_grids_of_other_noises_equal_points(name, path, rng):
    noise = _noises(rng)[name]
    shape = (5, 4, 3, 6)[: noise.dim]
    spacing, offset = rng.uniform(0.3, 1.2, noise.dim), rng.uniform(-10, 10, noise.dim)
    axes = [o + np.arange(n) * s for n, s, o in zip(shape, spacing, offset)]
    points = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1)
    np.testing.assert_allclose(noise.grid(shape, spacing=spacing, offset=offset), noise(points), rtol=1e-12, atol=1e-13)


def test_output_stays_within_the_range(rng):
    for noise in _noises(rng).values():
        values = noise(rng.uniform(-50, 50, (20000, noise.dim)))
        assert noise.range[0] <= values.min() and values.max() <= noise.range[1]


# --- fractal bands in 4D ----------------------------------------------------------------------------


def test_generalized_golden_ratio_of_4d():
    """φ_4 is the positive root of x^5 = x + 1 (Roberts' R_4 sequence)."""
    phi = _PLASTIC[4]
    assert phi**5 == pytest.approx(phi + 1, abs=1e-14)
    offsets = octave_offsets(64, 4)
    assert offsets.shape == (64, 4) and not offsets[0].any()
    # the fractional parts are spread: each quarter of the cell along each axis gets 16 ± 4 of 64 bands
    quarters = np.floor(np.mod(offsets, 1.0) * 4)
    for axis in range(4):
        assert np.all(np.abs(np.bincount(quarters[:, axis].astype(int), minlength=4) - 16) <= 4)


def test_4d_rotations_are_powers_of_one_proper_rotation():
    rotations = octave_rotations(6, 4)
    np.testing.assert_array_equal(rotations[0], np.eye(4))
    for b in range(1, 6):
        np.testing.assert_allclose(rotations[b] @ rotations[b].T, np.eye(4), atol=1e-14)
        assert np.linalg.det(rotations[b]) == pytest.approx(1.0, abs=1e-12)
        np.testing.assert_allclose(rotations[b], np.linalg.matrix_power(rotations[1], b), atol=1e-12)
    # no coordinate axis is kept: every diagonal entry of R_1 is below 1
    assert np.all(np.diag(rotations[1]) < 0.99)


# --- looping animation ------------------------------------------------------------------------------


def test_loop_closes_in_time_and_tiles_in_space(rng):
    table = stabnoise.TableNoise(_table(rng))
    noise = LoopNoise(stabnoise.FractalNoise(table, octaves=3, lacunarity=2.0))
    assert noise.dim == 3 and noise.period == (SHAPE[0], SHAPE[1], SHAPE[3])
    frames = 12
    # one more sample than a period along every axis: the last equals the first
    grid = noise.grid((SHAPE[0] * 4 + 1, SHAPE[1] * 4 + 1, frames + 1), spacing=(0.25, 0.25, noise.length / frames))
    np.testing.assert_allclose(grid[..., -1], grid[..., 0], atol=1e-12)
    np.testing.assert_allclose(grid[-1], grid[0], atol=1e-12)
    np.testing.assert_allclose(grid[:, -1], grid[:, 0], atol=1e-12)
    # and it moves: successive frames differ
    assert np.min(np.abs(np.diff(grid, axis=2)).max(axis=(0, 1))) > 1e-3


def test_loop_follows_a_circle_through_the_last_two_axes(rng):
    table = stabnoise.TableNoise(_table(rng))
    noise = LoopNoise(table, length=10.0)
    tau = np.array([0.0, 2.5, 5.0])
    points = np.column_stack([np.full(3, 1.3), np.full(3, -2.2), tau])
    theta = 2 * np.pi * tau / 10.0
    r = 10.0 / (2 * np.pi)
    expected = table(np.column_stack([points[:, :2], 0.5 + r * np.cos(theta), 0.5 + r * np.sin(theta)]))
    np.testing.assert_allclose(noise(points), expected, rtol=1e-13)


@pytest.mark.parametrize("length", [0, -1.0, math.inf, math.nan, "8", 1e300])
def test_loop_bad_length(length, rng):
    with pytest.raises(InputError, match=r"^length must be (a finite number|> 0|at most 7.07424e\+15)"):
        LoopNoise(stabnoise.TableNoise(_table(rng)), length=length)


@pytest.mark.parametrize("length", [10.0, 32.0, 8.0 / 3.0])
@pytest.mark.parametrize("time", [0.0, 1.75, 5.5])
def test_loop_repeats_at_large_times(rng, length, time):
    """At a time near 2**49 the loop gives the value of the same phase near 0.

    The angle is formed from the time modulo the loop length; formed first, its rounding moved the point
    by up to a tenth of a cell.
    """
    noise = LoopNoise(stabnoise.TableNoise(_table(rng)), length=length)
    turns = np.floor(2.0**49 / length)
    late = time + turns * length  # a float; its exact phase is what fmod recovers
    early = math.fmod(late, length)
    points = np.array([[1.3, -2.2, early], [1.3, -2.2, late]])
    values = noise(points)
    assert values[0] == pytest.approx(values[1], abs=1e-12)
    np.testing.assert_allclose(noise.gradient(points)[0], noise.gradient(points)[1], atol=1e-12)
    grid = noise.grid((1, 1, 2), offset=(1.3, -2.2, early), spacing=(1.0, 1.0, late - early))
    assert grid[0, 0, 0] == pytest.approx(grid[0, 0, 1], abs=1e-12)


# --- the command line -------------------------------------------------------------------------------


def test_issue_command_renders_a_looping_tiling_animation(tmp_path, capsys, monkeypatch):
    """``stabnoise render default-4d --size 256x256x64 --mode fbm -o loop.npy``, exactly as documented."""
    monkeypatch.chdir(tmp_path)
    code, out, err = run(["render", "default-4d", "--size", "256x256x64", "--mode", "fbm", "-o", "loop.npy"], capsys)
    assert code == 0, err
    frames = np.load(tmp_path / "loop.npy")
    assert frames.shape == (256, 256, 64) and frames.dtype == np.float64
    noise = LoopNoise(stabnoise.FractalNoise(stabnoise.TableNoise(stabnoise.default_table(4))))
    np.testing.assert_array_equal(frames[::37, ::41, ::7], noise.grid((256, 256, 64))[::37, ::41, ::7])
    # the next sample after the last, along every axis, is sample 0 again: tiles in x, y and loops in time
    spacing = [32 / 256, 32 / 256, noise.length / 64]
    edge = noise.grid((2, 2, 2), spacing=[s * n for s, n in zip(spacing, (256, 256, 64))])
    np.testing.assert_allclose(edge, np.full((2, 2, 2), frames[0, 0, 0]), atol=1e-12)


def test_looping_png_frames(tmp_path, capsys):
    code, out, err = run(["render", "default-4d", "--size", "16x16x5", "-o", str(tmp_path / "f.png")], capsys)
    assert code == 0, err
    assert sorted(p.name for p in tmp_path.iterdir()) == [f"f_{k:04d}.png" for k in range(5)]


def test_render_measure_stabilize_in_4d(tmp_path, capsys):
    table = tmp_path / "t.npz"
    code, out, err = run(["stabilize", "--dim", "4", "--size", "8", "--seed", "2", "-o", str(table)], capsys)
    assert code == 0, err
    code, out, err = run(["measure", str(table)], capsys)
    assert code == 0 and "8x8x8x8" in out
    saved = load_table(table)
    assert saved.values.shape == (8, 8, 8, 8) and saved.metadata["shape"] == [8, 8, 8, 8]
    volume = tmp_path / "v.npy"
    code, out, err = run(["render", str(table), "--size", "4x4x4x4", "--spacing", "2", "-o", str(volume)], capsys)
    assert code == 0, err
    expected = stabnoise.TableNoise(saved.values, bounds=saved.bounds).grid((4, 4, 4, 4), spacing=2)
    np.testing.assert_array_equal(np.load(volume), expected)


def test_analyze_a_4d_table_on_2d_slices(tmp_path, capsys):
    # 4D noise is analysed on 2D slices, as 3D noise is: the table's measures and its noise's properties
    out_dir = tmp_path / "report"
    code, out, err = run(
        ["analyze", "default-4d", "--stabilized", "default-4d", "--seeds", "2", "--no-figures", "-o", str(out_dir)],
        capsys,
    )
    assert code == 0, err
    report = json.loads((out_dir / "report.json").read_text())
    assert set(report["noises"]) == {"table", "stabilized", "table-cellular", "stabilized-cellular"}
    assert report["noises"]["stabilized"]["first_seed"]["setup"]["dim"] == 4


@pytest.mark.parametrize(
    "argv, message",
    [
        (["render", "default-4d", "--size", "4x4x4x4x4"], "(1 to 4 axes); got '4x4x4x4x4'"),
        (["render", "default-4d", "--size", "16x16"], "--size has 2 axes but TABLE 'default-4d' has 4"),
        (["render", "default-3d", "--size", "4x4x4x4"], "--size has 4 axes but TABLE 'default-3d' has 3"),
        (["render", "default-4d", "--size", "4x4x4x4", "-o", "x.png"], "--size 4D: a PNG needs 2 or 3 axes"),
        (["stabilize", "--dim", "5", "--size", "8"], "--dim': 5 is not in the range 1<=x<=4"),
        (["stabilize", "--shape", "8,8,8,8,8"], "shape must have 1 to 4 sizes"),
        (["stabilize", "--shape", "8,8,8,7"], "shape sizes must be even"),
    ],
)
def test_bad_4d_input_is_one_line_and_exit_2(argv, message, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    if "-o" not in argv:
        argv = [*argv, "-o", "out.npy" if argv[0] == "render" else "out.npz"]
    code, out, err = run(argv, capsys)
    assert code == 2 and message in err and len(err.strip().splitlines()) == 1
    assert list(tmp_path.iterdir()) == []


def test_measure_refuses_a_five_dimensional_file(tmp_path, capsys):
    np.save(tmp_path / "t5.npy", np.random.default_rng(0).uniform(-1, 1, (2, 2, 2, 2, 2)))
    code, out, err = run(["measure", str(tmp_path / "t5.npy")], capsys)
    assert code == 2 and "has 5 dimensions" in err and len(err.strip().splitlines()) == 1


def test_export_keeps_4d_tables_to_npy(tmp_path, capsys):
    code, out, err = run(["export", "default-4d", "--format", "glsl", "-o", str(tmp_path / "n.glsl")], capsys)
    assert code == 2 and "format 'glsl' holds 1D to 3D tables; got a 4D table" in err
    assert list(tmp_path.iterdir()) == []
    code, out, err = run(["export", "default-4d", "-o", str(tmp_path / "t.npy")], capsys)
    assert code == 0, err
    np.testing.assert_array_equal(np.load(tmp_path / "t.npy"), stabnoise.default_table(4).values)


# --- constraints ------------------------------------------------------------------------------------


def test_constraint_rows_are_the_4d_noise_and_its_gradient(rng):
    table = _table(rng)
    points = rng.uniform(-20, 30, (6, 4))
    system = stabnoise.Constraints(points, np.zeros(6), np.zeros((6, 4))).system(SHAPE, (-1, 1))
    rows = system.matrix @ table.ravel()
    noise = stabnoise.TableNoise(table)
    np.testing.assert_allclose(rows[:6], noise(points), atol=1e-13)
    np.testing.assert_allclose(rows[6:].reshape(4, 6).T, noise.gradient(points), atol=1e-13)


@pytest.mark.slow  # a constrained 4D stabilization (about 6 s); CI runs it
def test_stabilization_keeps_4d_constraints():
    point, gradient = [1.5, 2.25, 3.0, 0.5], [0.1, 0.0, -0.1, 0.05]
    constraints = stabnoise.Constraints([point], [0.3], [gradient], pinned=[[0, 0, 0, 0]], pinned_values=[0.7])
    result = stabnoise.stabilize((8, 8, 8, 8), rng=0, constraints=constraints)
    noise = stabnoise.TableNoise(result.table, bounds=result.bounds)
    assert result.table[0, 0, 0, 0] == 0.7
    assert float(noise([point])[0]) == pytest.approx(0.3, abs=1e-12)
    np.testing.assert_allclose(noise.gradient([point])[0], gradient, atol=1e-12)
    assert result.after.ac < result.before.ac
