"""The stabilizer: bounds, each term's optimum, the composite, Table 1, determinism, limits, bad input."""

import json
import os
import subprocess
import sys
import time

import numpy as np
import pytest
from threadpoolctl import threadpool_info, threadpool_limits

import stabnoise
from stabnoise import InputError
from stabnoise._stabilize import Objective, least_squares_problem
from stabnoise.measures import expected_terms

HALF = (-0.5, 0.5)


def ratios(result):
    """After / before of CS, AC and BL."""
    return np.array(
        [result.after.cs / result.before.cs, result.after.ac / result.before.ac, result.after.bl / result.before.bl]
    )


@pytest.mark.parametrize(
    "method, shape, bounds",
    [
        # the paper's method in 2D and 3D takes 10 s each: run with -m slow
        pytest.param(method, shape, bounds, marks=[pytest.mark.slow] if method == "paper" and len(shape) > 1 else [])
        for method in ("spectral", "paper")
        for shape, bounds in (((32,), HALF), ((16, 16), (-1, 1)), ((8, 8, 8), (0, 1)))
    ],
)
def test_result_stays_inside_bounds(method, shape, bounds):
    result = stabnoise.stabilize(shape, rng=1, bounds=bounds, method=method, max_iter=30)
    assert result.table.shape == shape
    assert bounds[0] <= result.table.min() and result.table.max() <= bounds[1]
    assert result.objective_after <= result.objective_before


def test_cs_alone_reaches_zero():
    result = stabnoise.stabilize((32, 32), rng=2, weights=(1, 0, 0))
    assert result.after.cs < 1e-6 * result.before.cs


@pytest.mark.parametrize("shape, periodic", [((64,), False), ((64,), True), ((16, 16), True)])
def test_ac_alone_reaches_about_one(shape, periodic):
    """AC >= 1 for every table (the autocorrelations sum to -1); alone it optimizes to about 1."""
    result = stabnoise.stabilize(shape, rng=3, weights=(0, 1, 0), periodic=periodic)
    assert 1.0 - 1e-9 <= result.after.ac < 1.15


def test_bl_alone_reaches_zero():
    result = stabnoise.stabilize((16, 16), rng=4, weights=(0, 0, 1), preset="separable")  # an exact projection
    assert result.after.bl < 1e-12 * result.before.bl


@pytest.mark.parametrize("shape", [(64,), (32, 32), (8, 8, 8)])
def test_composite_improves_every_term(shape):
    result = stabnoise.stabilize(shape, rng=5)
    assert np.all(ratios(result) < 0.5)
    assert result.success and "converged" in result.message


def _table1(seeds, **options):
    return np.mean([ratios(stabnoise.stabilize((128,), rng=seed, **options)) for seed in seeds], axis=0)


def check_table1(seeds):
    """The paper's Table 1 setting: 1D tables of 128 values in [-0.5, 0.5], aperiodic AC.

    Goals (as fractions of "before", mean over seeds): with the paper's weights (0.1, 1, 2), the paper's
    own composite result of Table 1 — CS 25.05 / 102.5 = 0.24, AC 4.67 / 12.25 = 0.38 — with BL 0.05;
    with the default weights every term better than the paper: CS 0.05, AC 0.30, BL 0.01.
    """
    paper = _table1(seeds, preset="paper")
    assert np.all(paper <= [0.24, 0.38, 0.05]), paper
    default = _table1(seeds, bounds=HALF, periodic=False)
    assert np.all(default <= [0.05, 0.30, 0.01]), default


@pytest.mark.slow  # the paper's Table 1 over 10 seeds (about 11 s); CI runs it
def test_table1_ten_seeds():
    check_table1(range(10))


@pytest.mark.slow
def test_table1_hundred_seeds():
    check_table1(range(100))


@pytest.mark.parametrize("method", ["spectral", pytest.param("paper", marks=pytest.mark.slow)])
def test_same_seed_same_bytes(method):
    first = stabnoise.stabilize((16, 16), rng=11, method=method, max_iter=20)
    second = stabnoise.stabilize((16, 16), rng=11, method=method, max_iter=20)
    assert first.table.tobytes() == second.table.tobytes()
    assert stabnoise.stabilize((16, 16), rng=12, max_iter=20).table.tobytes() != first.table.tobytes()


def test_history_records_every_iteration():
    result = stabnoise.stabilize((32,), rng=6, preset="paper")
    objective = Objective((0.1, 1.0, 2.0), (1.0, 1.0, 1.0), HALF, False, 6)
    assert len(result.history) == result.nit + 1 and result.nfev >= result.nit
    assert [it.iteration for it in result.history] == list(range(result.nit + 1))
    for it in result.history[::10]:
        assert it.objective == pytest.approx(objective.value((it.cs, it.ac, it.bl)))
    assert result.objective_after == pytest.approx(min(it.objective for it in result.history))
    assert np.all(np.diff([it.elapsed for it in result.history]) >= 0)
    assert result.parameters["weights"] == [0.1, 1.0, 2.0] and result.parameters["bounds"] == [-0.5, 0.5]


def test_callback_sees_every_iteration_and_can_stop():
    seen = []
    result = stabnoise.stabilize((32, 32), rng=7, callback=lambda it: seen.append(it) or len(seen) == 6)
    assert len(seen) == 6 and result.nit == 5 and not result.success
    assert "callback" in result.message
    assert isinstance(seen[0], stabnoise.Iterate) and seen[0].phase == "start"


@pytest.mark.parametrize("method", ["spectral", "paper"])
def test_max_iter_and_max_time_are_honoured(method):
    result = stabnoise.stabilize((32, 32), rng=8, method=method, max_iter=3)
    assert result.nit == 3 and "max_iter" in result.message and not result.success
    # A callback that takes 20 ms per iteration makes the run last longer than max_time on any machine
    # (converging needs more than 20 iterations), so the limit, not convergence, must end it.
    result = stabnoise.stabilize((32, 32), rng=8, method=method, max_time=0.2, callback=lambda it: time.sleep(0.02))
    assert "max_time" in result.message and not result.success
    assert 0.2 <= result.elapsed < 0.2 + 2.0  # checked between evaluations, a few ms each


def test_interrupted_run_returns_best_table():
    def interrupt(iterate):
        if iterate.iteration == 8:
            raise KeyboardInterrupt

    result = stabnoise.stabilize((32, 32), rng=9, callback=interrupt)
    assert not result.success and "interrupted" in result.message
    assert result.nit == 8
    assert result.objective_after == pytest.approx(min(it.objective for it in result.history))
    assert result.objective_after < result.objective_before


def test_initial_table_is_used_and_declared_bounds_follow():
    initial = np.random.default_rng(10).uniform(0, 1, (16, 16))
    result = stabnoise.stabilize(initial, bounds=(0, 1), max_iter=5)
    assert result.before.cs == pytest.approx(stabnoise.cs(initial, bounds=(0, 1)))
    assert stabnoise.measure(result).bounds == (0.0, 1.0)


def test_normalized_default_scales_are_the_expected_terms():
    result = stabnoise.stabilize((32, 32), rng=1, max_iter=2)
    expected = expected_terms((32, 32), bounds=(-1, 1), periodic=True, band_limit="radial")  # the default preset's
    assert result.parameters["scales"] == pytest.approx(list(expected))
    assert result.parameters["weights"] == [1.0, 1.0, 4.0] and result.parameters["periodic"]


@pytest.mark.parametrize("band_limit", ["separable", "radial"])
@pytest.mark.parametrize("shape, periodic", [((16,), False), ((8, 6), True), ((4, 4, 6), False)])
def test_paper_jacobian_matches_finite_differences(shape, periodic, band_limit, rng):
    """The LinearOperator Jacobian of the least-squares residuals matches central differences.

    Its transpose satisfies the adjoint identity <J v, u> = <v, J^T u>.
    """
    bounds = (-1.0, 1.0)
    size = int(np.prod(shape))
    objective = Objective((0.3, 1.0, 2.0), (1.0, 1.0, 1.0), bounds, periodic, max(1, size // 5), band_limit)
    residuals, jacobian = least_squares_problem(objective, shape)
    x = rng.uniform(-0.9, 0.9, size)
    operator = jacobian(x)
    v = rng.standard_normal(size)
    step = 1e-6
    numeric = (residuals(x + step * v) - residuals(x - step * v)) / (2 * step)
    analytic = operator.matvec(v)
    assert np.max(np.abs(numeric - analytic)) <= 1e-5 * np.max(np.abs(analytic))
    u = rng.standard_normal(operator.shape[0])
    assert np.vdot(operator.matvec(v), u) == pytest.approx(np.vdot(v, operator.rmatvec(u)), rel=1e-9)
    total = residuals(x) @ residuals(x)
    value, _ = objective.value_and_gradient(x.reshape(shape))
    assert total == pytest.approx(value, rel=1e-9)  # the squares sum to the smoothed objective


@pytest.mark.parametrize(
    "arguments, message",
    [
        ({"initial_or_shape": (7,)}, "even"),
        ({"initial_or_shape": (2, 2)}, "at least 4"),
        ({"initial_or_shape": (4, 4, 4, 4, 4)}, "1 to 4 sizes"),
        ({"initial_or_shape": (16,), "weights": (1, -1, 1)}, "negative"),
        ({"initial_or_shape": (16,), "weights": (0, 0, 0)}, "all be zero"),
        ({"initial_or_shape": (16,), "weights": (1, 1)}, "three finite"),
        ({"initial_or_shape": (16,), "bounds": (1, 0)}, "lo < hi"),
        ({"initial_or_shape": np.array([0.1, np.nan, 0.2, 0.3]), "bounds": (0, 1)}, "NaN"),
        ({"initial_or_shape": np.linspace(-2, 2, 16)}, "outside bounds"),
        ({"initial_or_shape": (16,), "method": "newton"}, "method"),
        ({"initial_or_shape": (16,), "preset": "fast"}, "preset"),
        (
            {"initial_or_shape": (16,), "preset": "round"},
            "^preset must be one of 'default', 'separable', 'isotropic', 'paper'; got 'round'$",
        ),
        ({"initial_or_shape": (16,), "band_limit": "round"}, "^band_limit must be one of 'separable', 'radial'; got"),
        ({"initial_or_shape": (16,), "band_limit": True}, "^band_limit must be one of"),
        ({"initial_or_shape": (16,), "max_iter": 0}, "max_iter"),
        ({"initial_or_shape": (16,), "max_time": -1.0}, "max_time"),
        ({"initial_or_shape": (16,), "callback": 3}, "callback"),
        ({"initial_or_shape": (16,), "rng": "abc"}, "rng must be None, an integer seed >= 0"),
        ({"initial_or_shape": (16,), "rng": -1}, "rng must be a seed >= 0"),
        ({"initial_or_shape": (16,), "rng": 1.5}, "rng must be None"),
        ({"initial_or_shape": (16,), "weights": "114"}, "three finite numbers"),
        ({"initial_or_shape": (16,), "periodic": "no"}, "periodic must be True or False"),
        ({"initial_or_shape": (16,), "bounds": (False, True)}, "pair of finite numbers"),
        ({"initial_or_shape": (16,), "bounds": (-1e308, 1e308)}, "width inf"),
        ({"initial_or_shape": (16,), "bounds": (1e-300, 2e-300)}, "width 1e-300"),
        ({"initial_or_shape": (16,), "buckets": 1}, "CS needs at least 2 buckets"),
        ({"initial_or_shape": (4,)}, "CS needs at least 2 buckets, and a table of 4 values gets 1"),
        ({"initial_or_shape": (6,)}, "CS needs at least 2 buckets"),
        ({"initial_or_shape": (8,), "preset": "paper", "weights": (1, 0, 0)}, "CS needs at least 2 buckets"),
        ({"initial_or_shape": np.ma.masked_array(np.zeros(8), mask=[1] + [0] * 7)}, "masked array"),
        ({"initial_or_shape": (100000, 100000)}, r"needs about [\d,.]+ GiB to stabilize"),
    ],
)
def test_bad_input_is_refused(arguments, message):
    with pytest.raises(InputError, match=message):
        stabnoise.stabilize(**arguments)


def test_one_bucket_without_cs_is_fine():
    """With w_cs = 0 the number of buckets does not matter, even if it is 1 (and CS's scale is 0)."""
    result = stabnoise.stabilize((8,), rng=1, weights=(0, 1, 1), max_iter=50)
    assert result.after.buckets == 1 and np.isfinite(result.objective_after)
    assert result.objective_after <= result.objective_before


def test_a_huge_shape_is_refused_before_any_work():
    start = time.perf_counter()
    with pytest.raises(InputError, match="needs about"):
        stabnoise.stabilize((100000, 100000))
    assert time.perf_counter() - start < 1.0


def test_tiny_weights_end_by_their_own_criterion():
    """A weight of 1e-320 (subnormal) makes the objective 0 throughout; the run must still stall."""
    result = stabnoise.stabilize((16, 16), rng=1, weights=(1e-320, 0, 0), max_iter=5000)
    assert result.success and "converged" in result.message


@pytest.mark.parametrize("bounds", [(1e-100, 2e-100), (-5e99, 5e99)])
def test_extreme_but_accepted_widths_stabilize(bounds):
    result = stabnoise.stabilize((16, 16), rng=1, bounds=bounds, max_iter=5000)
    assert result.success and np.all(ratios(result) < 0.5)


def test_float32_table_keeps_inside_bounds_that_float32_cannot_represent():
    """float32(-0.1) < -0.1: clipping in float32 to the bound itself would leave the table outside."""
    initial = np.random.default_rng(2).uniform(-0.1, 0.1, (16, 16)).astype(np.float32)
    initial = np.clip(initial, np.nextafter(np.float32(-0.1), 0), np.nextafter(np.float32(0.1), 0))
    result = stabnoise.stabilize(initial, bounds=(-0.1, 0.1))
    assert result.table.dtype == np.float32
    assert -0.1 <= float(result.table.min()) and float(result.table.max()) <= 0.1
    assert result.after.cs < 0.5 * result.before.cs


@pytest.mark.parametrize(
    "shape, preset", [((128,), "default"), ((128,), "paper"), pytest.param((32, 32), "default", marks=pytest.mark.slow)]
)
def test_shifted_bounds_stabilize_as_well_as_centred_ones(shape, preset):
    """The same run on [0, 1] and on [-0.5, 0.5] does as well: where the bounds sit does not matter.

    The band limit does not depend on where the bounds sit, so neither does the result (before BL was
    measured about the centre, [0, 1] was 27x worse in CS).
    """
    centred = stabnoise.stabilize(shape, rng=3, bounds=(-0.5, 0.5), preset=preset)
    shifted = stabnoise.stabilize(shape, rng=3, bounds=(0.0, 1.0), preset=preset)
    assert shifted.before.bl == pytest.approx(centred.before.bl, rel=1e-9)
    assert np.all(ratios(shifted) <= 1.5 * ratios(centred)), (ratios(shifted), ratios(centred))
    assert shifted.objective_after <= 1.1 * centred.objective_after


def test_declared_bounds_and_kind_are_inherited():
    """A table that declares its bounds and kind of AC (a file, an earlier result) keeps them."""
    first = stabnoise.stabilize((16, 16), rng=2, bounds=(0, 1), periodic=False, max_iter=5)
    again = stabnoise.stabilize(first, max_iter=5)
    assert again.bounds == (0.0, 1.0) and again.periodic is False
    assert again.before.cs == pytest.approx(first.after.cs)
    assert stabnoise.stabilize(first, periodic=True, bounds=(-1, 1), max_iter=2).periodic is True


def blas_threads():
    return [info["num_threads"] for info in threadpool_info() if info["user_api"] == "blas"]


def test_blas_threads_are_limited_inside_the_optimizer_only():
    """L-BFGS-B runs on one BLAS thread; the caller's setting is back after the call."""
    before = blas_threads()
    seen = []
    result = stabnoise.stabilize(
        (16, 16), rng=1, callback=lambda it: it.phase.startswith("polish") and seen.append(blas_threads())
    )
    assert "polish" in result.history[-1].phase and seen
    assert all(threads == [1] * len(before) for threads in seen)
    assert blas_threads() == before


#: A first stabilization in a fresh process: the BLAS threads of every library at the start, at every
#: iterate of the optimizer's own phase (from the callback, inside it) and after the run.
FRESH_PROCESS_RUN = """
import json, sys
import numpy  # loads numpy's BLAS, as any caller has (importing stabnoise alone loads nothing heavy)
from threadpoolctl import threadpool_info
import stabnoise

def threads():
    return [info["num_threads"] for info in threadpool_info() if info["user_api"] == "blas"]

method, phase, max_iter = sys.argv[1:]
start, during = threads(), []
stabnoise.stabilize((16, 16), rng=1, method=method, max_iter=int(max_iter),
                    callback=lambda it: it.phase.startswith(phase) and during.append(threads()))
print(json.dumps({"start": start, "during": during, "after": threads()}))
"""


@pytest.mark.parametrize("method, phase, max_iter", [("spectral", "polish", 40), ("paper", "trf", 4)])
def test_blas_threads_are_limited_in_a_fresh_processs_first_run(method, phase, max_iter):
    """The limit reaches scipy's BLAS too, which the optimizers' first import loads, and is undone after.

    Each run is a fresh process (a test in this one would find every library loaded already), started
    with two BLAS threads by default so that the limit to one can be seen.
    """
    environment = {
        **os.environ,
        **{name: "2" for name in ("OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "BLIS_NUM_THREADS", "OMP_NUM_THREADS")},
    }
    done = subprocess.run(
        [sys.executable, "-c", FRESH_PROCESS_RUN, method, phase, str(max_iter)],
        env=environment,
        capture_output=True,
        text=True,
        check=True,
    )
    seen = json.loads(done.stdout)
    default = max(seen["start"], default=0)  # numpy's BLAS, which importing numpy loads
    if default < 2:
        pytest.skip(
            f"BLAS starts with {default} threads here (one core, or none threadpoolctl sees): a limit to "
            "one thread cannot be told apart"
        )
    assert seen["during"], f"no iterate of the {phase} phase"
    loaded = len(seen["after"])  # numpy's BLAS and scipy's (one library when they share it)
    assert all(threads == [1] * loaded for threads in seen["during"]), seen
    assert seen["after"] == [default] * loaded, seen


def test_a_callers_blas_limit_is_respected():
    with threadpool_limits(limits=1, user_api="blas"):
        limited = blas_threads()
        stabnoise.stabilize((16, 16), rng=1, method="paper", max_iter=3)
        assert blas_threads() == limited


def test_interrupt_while_measuring_the_result_keeps_the_table(monkeypatch):
    """Ctrl-C during the final measures: the run is over, so the table is measured again and returned."""
    real = stabnoise.measures.measure
    calls = []

    def interrupted_once(*args, **kwargs):
        calls.append(1)
        if len(calls) == 2:  # the measures of the best table, after those of the initial one
            raise KeyboardInterrupt
        return real(*args, **kwargs)

    monkeypatch.setattr(stabnoise.measures, "measure", interrupted_once)
    result = stabnoise.stabilize((16, 16), rng=1)
    assert result.interrupted and not result.success and "interrupted" in result.message
    assert result.after == real(result.table, bounds=result.bounds, periodic=True, band_limit=result.band_limit)


# --- presets and band limits -----------------------------------------------------------------------


@pytest.mark.slow  # two full stabilizations compared (about 7 s); CI runs it
def test_isotropic_preset_is_the_default_bit_for_bit():
    default, isotropic = (stabnoise.stabilize((16, 16), rng=3, preset=name) for name in ("default", "isotropic"))
    assert default.table.tobytes() == isotropic.table.tobytes()
    assert {**default.parameters, "preset": "isotropic"} == isotropic.parameters
    assert default.band_limit == "radial"
    assert stabnoise.stabilize((16, 16), rng=3, preset="separable").band_limit == "separable"


def test_a_1d_table_keeps_the_separable_band_limit_unless_asked():
    """A line has no directions: the isotropic presets stabilize 1D tables with the paper's band limit."""
    default, separable = (stabnoise.stabilize((32,), rng=1, preset=name) for name in ("default", "separable"))
    assert default.band_limit == "separable" and default.table.tobytes() == separable.table.tobytes()
    assert stabnoise.stabilize((32,), rng=1, band_limit="radial", max_iter=3).band_limit == "radial"


@pytest.mark.parametrize("shape", [(32, 32), (8, 8, 8)])
def test_each_preset_wins_on_its_own_band_limit(shape):
    """The isotropic preset takes the low band out of a round region, the separable one out of a square.

    Each preset's table has the lower BL under its own band limit, and the isotropic table keeps CS and
    AC far below a random table's (the stabilizer's aims are unchanged).
    """
    separable, isotropic = (stabnoise.stabilize(shape, rng=0, preset=name) for name in ("separable", "isotropic"))
    assert isotropic.band_limit == isotropic.after.band_limit == isotropic.parameters["band_limit"] == "radial"

    def bl(result, band_limit):
        return stabnoise.bl(result.table, bounds=(-1, 1), band_limit=band_limit)

    assert bl(isotropic, "radial") < 0.7 * bl(separable, "radial")
    assert bl(separable, "separable") < 0.01 * bl(isotropic, "separable")
    assert isotropic.after.cs < 1e-2 * isotropic.before.cs and isotropic.after.ac < 0.2 * isotropic.before.ac


def test_isotropic_scales_are_the_radial_expected_terms():
    result = stabnoise.stabilize((16, 16), rng=1, preset="isotropic", max_iter=2)
    expected = expected_terms((16, 16), bounds=(-1, 1), periodic=True, band_limit="radial")
    assert result.parameters["scales"] == pytest.approx(list(expected))
    assert result.parameters["scales"][2] != pytest.approx(expected_terms((16, 16), bounds=(-1, 1), periodic=True)[2])


def test_band_limit_argument_and_declared_band_limit():
    """The argument beats the preset; a table that declares its band limit lends it, as it does its bounds."""
    radial = stabnoise.stabilize((16, 16), rng=2, band_limit="radial", max_iter=3)
    assert radial.band_limit == "radial" and radial.parameters["preset"] == "default"
    assert stabnoise.stabilize(radial, max_iter=2).band_limit == "radial"
    assert stabnoise.stabilize(radial, band_limit="separable", max_iter=2).band_limit == "separable"


@pytest.mark.parametrize("method", ["spectral", "paper"])
def test_radial_band_limit_with_bl_alone(method):
    """BL alone under the radial band limit: the table keeps little of its low band, inside its bounds."""
    result = stabnoise.stabilize((16, 16), rng=4, weights=(0, 0, 1), band_limit="radial", method=method, max_time=20)
    assert result.after.bl < 0.25 * result.before.bl
    assert -1 <= result.table.min() and result.table.max() <= 1


# --- the radial target ------------------------------------------------------------------------------


def _target_power(shape, band_limit):
    from stabnoise._stabilize._spectral import _target_amplitude

    return _target_amplitude(shape, band_limit) ** 2


@pytest.mark.parametrize("shape", [(64, 64), (32, 32, 32)])
def test_radial_target_hole_has_the_volume_of_the_separable_one(shape):
    """The round hole (radius s/4, where L(|f| / s) is 1/2) holds as many frequencies as the square |f_i| < 1/4."""
    from stabnoise._stabilize._spectral import _equal_volume_scale

    assert [_equal_volume_scale(d) for d in (1, 2, 3)] == pytest.approx([1.0, 2 / np.sqrt(np.pi), 1.2407], abs=1e-4)
    scale = _equal_volume_scale(len(shape))
    grids = np.meshgrid(*[np.fft.fftfreq(n) for n in shape], indexing="ij")
    radius = np.sqrt(sum(g * g for g in grids))
    square = np.prod(shape) / 2 ** len(shape)  # the frequencies of the cube |f_i| < 1/4
    assert np.count_nonzero(radius < scale / 4) == pytest.approx(square, rel=0.02)
    low = stabnoise.filters.radial_half_band_response((4096,), scale)
    assert low[round(4096 * scale / 4)] == pytest.approx(0.5, abs=3e-3)  # within one bin of 1/4096


@pytest.mark.parametrize(
    ("shape", "same_radius"),
    [
        ((64, 64), [(3, 4), (4, 3), (5, 0), (0, 5), (-4, 3)]),
        ((32, 32, 32), [(2, 3, 6), (6, 2, 3), (-3, 6, 2), (7, 0, 0), (0, 0, 7)]),
    ],
)
def test_radial_target_makes_the_interpolated_noise_spectrum_round(shape, same_radius):
    """Target power times the B-spline's transfer prod sinc⁶(f_i) depends on |f| only: a round noise spectrum.

    The weight is 1 on the axes (there the target is 1 - L(|f| / s) itself) and below 1 off them.
    """
    from stabnoise._stabilize._spectral import _equal_volume_scale, _round_after_interpolation

    power = _target_power(shape, "radial")
    weight = _round_after_interpolation(shape)
    noise = [power[index] * np.prod([np.sinc(k / n) ** 6 for k, n in zip(index, shape)]) for index in same_radius]
    assert noise == pytest.approx([noise[0]] * len(noise), rel=1e-9)
    axis = tuple([5] + [0] * (len(shape) - 1))
    low = stabnoise.filters.radial_half_band_response(shape, _equal_volume_scale(len(shape)))
    assert weight[axis] == 1.0 and power[axis] == pytest.approx(1 - low[axis])
    assert weight.max() <= 1.0 and weight[tuple(n // 2 for n in shape)] < 0.5  # the Nyquist corner
    assert _target_power((16,), "radial") == pytest.approx(_target_power((16,), "separable"))  # 1D: the same


@pytest.mark.filterwarnings("ignore:averaging only 1 tile")  # one exact period: nothing to average
def test_isotropic_preset_noise_is_rounder_than_the_separable_one():
    """Over one exact period, the isotropic table's noise has a small fraction of the separable anisotropy."""
    from stabnoise import spectrum

    def anisotropy(preset):
        noise = stabnoise.TableNoise(stabnoise.stabilize((32, 32), rng=5, preset=preset))
        period = noise.grid((128, 128), spacing=0.25)[None]
        return spectrum.anisotropy(spectrum.power_spectrum(period, spacing=0.25, window="none"))

    assert anisotropy("isotropic") < 0.25 * anisotropy("separable")


def test_every_method_is_a_row_of_the_registry():
    from stabnoise._stabilize import METHODS, RUNS

    assert tuple(RUNS) == METHODS and all(callable(run) for run in RUNS.values())
