"""Constraints: the linear map is the noise, both methods keep the constraints, bad input is refused."""

import numpy as np
import pytest

import stabnoise
from cli_helpers import run
from stabnoise import InputError
from stabnoise._stabilize._constrained import even_histogram
from stabnoise.constraints import Constraints
from stabnoise.io.constraint_files import load_constraints, save_constraints
from stabnoise.io.tables import load_table, save_table

SHAPES = [(32,), (10, 12), (6, 8, 4)]


def _table(shape, seed=0):
    return np.random.default_rng(seed).uniform(-1, 1, shape)


@pytest.mark.parametrize("shape", SHAPES)
def test_matrix_rows_are_the_noise_and_its_gradient(shape):
    """Row j of the system is n(p_j) as TableNoise evaluates it; gradient rows are TableNoise.gradient."""
    rng = np.random.default_rng(1)
    table = _table(shape)
    points = rng.uniform(-20, 30, (7, len(shape)))  # beyond one period both ways: the table wraps
    system = Constraints(points, np.zeros(7), np.zeros((7, len(shape)))).system(shape, (-1, 1))
    noise = stabnoise.TableNoise(table)
    rows = system.matrix @ table.ravel()
    np.testing.assert_allclose(rows[:7], noise(points), rtol=0, atol=1e-13)
    gradient = noise.gradient(points)
    for axis in range(len(shape)):
        np.testing.assert_allclose(rows[7 * (axis + 1) : 7 * (axis + 2)], gradient[:, axis], rtol=0, atol=1e-13)


@pytest.mark.parametrize("shape", SHAPES)
def test_gradient_rows_match_finite_differences(shape):
    """Central differences of the value rows (O(h²) error) agree with the gradient rows."""
    rng = np.random.default_rng(2)
    table = _table(shape, 3)
    points = rng.uniform(0, 8, (5, len(shape)))
    h = 1e-5
    gradient_system = Constraints(points, np.zeros(5), np.zeros((5, len(shape)))).system(shape, (-1, 1))
    analytic = (gradient_system.matrix @ table.ravel())[5:].reshape(len(shape), 5).T
    for axis in range(len(shape)):
        step = np.zeros(len(shape))
        step[axis] = h
        up = Constraints(points + step, np.zeros(5)).system(shape, (-1, 1)).matrix @ table.ravel()
        down = Constraints(points - step, np.zeros(5)).system(shape, (-1, 1)).matrix @ table.ravel()
        np.testing.assert_allclose((up - down) / (2 * h), analytic[:, axis], rtol=0, atol=1e-7)


def test_projection_meets_the_constraints_within_the_bounds_and_is_idempotent():
    rng = np.random.default_rng(4)
    points = rng.uniform(0, 32, (20, 2))
    values = rng.uniform(-0.5, 0.5, 20)
    gradients = np.ma.masked_array(rng.normal(0, 0.05, (20, 2)), mask=np.repeat(np.arange(20)[:, None] % 2, 2, 1))
    constraints = Constraints(points, values, gradients, pinned=[[0, 0], [5, 7]], pinned_values=[1.0, -0.25])
    system = constraints.system((32, 32), (-1, 1))
    for high_pass in (False, True):
        projected = system.project(_table((32, 32), 5), high_pass=high_pass)
        assert projected.min() >= -1 and projected.max() <= 1
        point_residuals, pin_residuals = system.residuals(projected)
        assert point_residuals.max() < 1e-12 and not pin_residuals.any()
        np.testing.assert_allclose(system.project(projected), projected, rtol=0, atol=1e-12)
        noise = stabnoise.TableNoise(projected)
        np.testing.assert_allclose(noise(points), values, rtol=0, atol=1e-12)
        with_gradient = ~gradients.mask[:, 0]
        np.testing.assert_allclose(noise.gradient(points[with_gradient]), gradients.data[with_gradient], atol=1e-12)


def test_free_quantiles_leave_one_per_pin():
    system = Constraints(pinned=[[0], [1], [2], [3]], pinned_values=[1.0, 1.0, 1.0, -1.0]).system((16,), (-1, 1))
    quantiles = -1 + (np.arange(16) + 0.5) / 8
    left = system.free_quantiles(quantiles)
    assert left.size == 12 and np.all(np.diff(left) > 0)
    # the three pins at 1 take the three top quantiles, the one at -1 the lowest
    np.testing.assert_array_equal(left, quantiles[1:13])


def test_even_histogram_moves_only_values_no_constraint_touches():
    """Evening the histogram keeps every constrained value bit for bit and brings CS near 0.

    The projection leaves CS uneven (values held on the bound among them); the moves are a few
    quantile spacings.
    """
    rng = np.random.default_rng(11)
    shape, bounds = (64, 64), (-1.0, 1.0)
    size = 64 * 64
    buckets = size // 5
    quantiles = -1 + (np.arange(size) + 0.5) * (2.0 / size)
    # a smooth field with the exact quantiles (CS near 0), as the spectral method's tables are
    frequency = np.hypot(*np.meshgrid(np.fft.fftfreq(64), np.fft.rfftfreq(64), indexing="ij"))
    smooth = np.fft.irfft2(np.fft.rfft2(rng.normal(size=shape)) * np.exp(-12 * frequency), s=shape)
    uniform = np.empty(size)
    uniform[np.argsort(smooth, axis=None)] = quantiles
    uniform = uniform.reshape(shape)
    points = rng.uniform(0, 64, (40, 2))
    values = np.clip(stabnoise.TableNoise(uniform)(points) + rng.normal(0, 0.15, 40), -0.9, 0.9)
    values[np.argmax(values)] = 0.97  # the projection holds values on the bound there
    constraints = Constraints(points, values, pinned=[[0, 0], [7, 9]], pinned_values=[1.0, -1.0])
    system = constraints.system(shape, bounds)
    projected = system.project(uniform)
    # the projection holds values that leave the bounds one quantile spacing apart inside them
    on_top = np.sort(projected.ravel()[system.support])[::-1][:3]
    np.testing.assert_allclose(on_top, 1 - np.array([0.5, 1.5, 2.5]) * 2.0 / size, rtol=0, atol=1e-15)
    before = stabnoise.measures.cs(projected, bounds=bounds, buckets=buckets)
    evened = even_histogram(system, projected, buckets)
    after = stabnoise.measures.cs(evened, bounds=bounds, buckets=buckets)
    assert before > 100 and after < 0.05
    held = np.zeros(size, dtype=bool)
    held[system.support] = True
    held[system.pinned] = True
    np.testing.assert_array_equal(evened.ravel()[held], projected.ravel()[held])  # bit for bit
    np.testing.assert_array_equal(system.matrix @ evened.ravel(), system.matrix @ projected.ravel())
    assert evened.min() >= -1 and evened.max() <= 1
    assert np.abs(evened - projected).max() < 30 * 2.0 / size  # a few quantile spacings


@pytest.mark.slow  # a 32x32 stabilization and its unconstrained run beside it (about 19 s); CI runs it
def test_constrained_stabilization_keeps_cs_near_the_unconstrained_runs():
    """With 1% of the values constrained, CS, AC and BL stay within 2x of the unconstrained run's.

    The result's histogram is evened (a last "histogram" iterate); goal 2 of the constraints' benchmark.
    """
    rng = np.random.default_rng(100)
    constraints = Constraints(rng.uniform(0, 32, (10, 2)), rng.uniform(-0.5, 0.5, 10))  # 1% of the values
    result = stabnoise.stabilize((32, 32), rng=4, constraints=constraints)
    _check_holds(result, constraints)
    plain = result.constraint_report["unconstrained"]
    assert result.history[-1].phase == "histogram"
    assert result.after.cs <= 2 * plain["cs"] + 1e-9
    assert result.after.ac <= 2 * plain["ac"] and result.after.bl <= 2 * plain["bl"]
    assert result.objective_after == result.history[-1].objective


def _check_holds(result, constraints, atol=1e-9):
    noise = stabnoise.TableNoise(result)
    lo, hi = result.bounds
    if len(constraints.values):
        np.testing.assert_allclose(noise(constraints.points), constraints.values, rtol=0, atol=atol * (hi - lo))
        has = constraints.has_gradient
        np.testing.assert_allclose(
            noise.gradient(constraints.points[has]), constraints.gradients[has], rtol=0, atol=atol * (hi - lo)
        )
    if len(constraints.pin_values):
        pinned = result.table[tuple(constraints.pins.T)]
        np.testing.assert_array_equal(pinned, constraints.pin_values)  # exactly
    assert result.constraint_report["largest_relative"] <= atol


def _example(dim=2, size=16):
    rng = np.random.default_rng(7)
    points = rng.uniform(0, size, (4, dim))
    gradients = np.ma.masked_array(np.zeros((4, dim)), mask=[[False] * dim] + [[True] * dim] * 3)
    pins = [[3] * dim, [size - 2] * dim]
    return Constraints(points, [0.6, -0.5, 0.3, 0.0], gradients, pinned=pins, pinned_values=[0.9, -0.8])


def test_spectral_method_keeps_the_constraints_and_reports_the_cost():
    constraints = _example()
    result = stabnoise.stabilize((16, 16), rng=3, constraints=constraints)
    _check_holds(result, constraints)
    report = result.constraint_report
    unconstrained = stabnoise.stabilize((16, 16), rng=3)
    assert report["unconstrained"] == unconstrained.after.as_dict()  # the same seed, without constraints
    assert result.metadata["constraint_report"] == {k: v for k, v in report.items() if k != "unconstrained_elapsed"}
    assert Constraints.from_dict(result.metadata["constraints"]).as_dict() == constraints.as_dict()
    assert result.after.ac < result.before.ac and result.after.bl < result.before.bl


def test_paper_method_keeps_the_constraints():
    constraints = _example(dim=1, size=32)
    result = stabnoise.stabilize(
        (32,),
        rng=2,
        preset="paper",
        bounds=(-1, 1),
        method="paper",
        constraints=constraints,
        max_iter=15,
        compare_unconstrained=False,
    )
    _check_holds(result, constraints)
    assert result.constraint_report["unconstrained"] is None
    assert result.objective_after < result.objective_before


def test_pins_alone_with_either_method():
    pinned = np.ma.masked_all((16, 16))
    pinned[2, 3], pinned[9, 9] = 0.75, -1.0  # a value on the bound is allowed
    constraints = Constraints(pinned=pinned)
    for method in ("spectral", "paper"):
        result = stabnoise.stabilize(
            (16, 16), rng=1, method=method, constraints=constraints, max_iter=8, compare_unconstrained=False
        )
        assert result.table[2, 3] == 0.75 and result.table[9, 9] == -1.0
    without_cs = stabnoise.stabilize(
        (16, 16), rng=1, weights=(0, 1, 1), constraints=constraints, max_iter=8, compare_unconstrained=False
    )  # no rank map: the pins are set again
    assert without_cs.table[2, 3] == 0.75 and without_cs.table[9, 9] == -1.0


def test_same_seed_same_bytes_and_empty_constraints_change_nothing():
    constraints = _example()
    first = stabnoise.stabilize((16, 16), rng=5, constraints=constraints, compare_unconstrained=False)
    second = stabnoise.stabilize((16, 16), rng=5, constraints=constraints, compare_unconstrained=False)
    assert first.table.tobytes() == second.table.tobytes()
    plain = stabnoise.stabilize((16, 16), rng=5, max_iter=30)
    empty = stabnoise.stabilize((16, 16), rng=5, max_iter=30, constraints=Constraints())
    assert plain.table.tobytes() == empty.table.tobytes() and "constraints" not in empty.parameters


def test_a_table_file_carries_its_constraints_into_the_next_run(tmp_path):
    constraints = _example()
    result = stabnoise.stabilize((16, 16), rng=3, constraints=constraints, max_iter=10, compare_unconstrained=False)
    path = save_table(tmp_path / "t.npz", result.table, result.metadata)
    loaded = load_table(path)
    assert loaded.constraints.as_dict() == constraints.as_dict()
    again = stabnoise.stabilize(loaded, max_iter=10, compare_unconstrained=False)  # inherits them
    _check_holds(again, constraints)
    dropped = stabnoise.stabilize(loaded, max_iter=3, constraints=Constraints())
    assert dropped.constraint_report is None


@pytest.mark.parametrize(
    "make, message",
    [
        (lambda: Constraints([[1.0, 2.0]], [1.5]), "point constraint 0 at (x=1, y=2) (value 1.5) cannot hold: outside"),
        (
            lambda: Constraints(pinned=[[1, 1]], pinned_values=[-1.2]),
            "pinned value 0 at index (1, 1) sets -1.2, outside",
        ),
        (lambda: Constraints(pinned=[[1, 1], [1, 1]], pinned_values=[0.5, 0.6]), "same lattice point"),
        (lambda: Constraints(pinned=[[16, 0]], pinned_values=[0.5]), "lies outside a table of shape (16, 16)"),
        (
            lambda: Constraints([[1.0, 2.0], [1.0, 2.0]], [0.5, 0.6]),
            "point constraint 1 at (x=1, y=2) (value 0.6) contradicts the other constraints",
        ),
        (lambda: Constraints([[np.nan, 2.0]], [0.5]), "point constraint 0 at (x=nan, y=2) has coordinates"),
        (lambda: Constraints([[1.0, 2.0]], [np.nan]), "point constraint 0 at (x=1, y=2) has value nan"),
        (lambda: Constraints([[1.0, 2.0]], [0.5], [[np.nan, 0.0]]), "has gradient [nan, 0.0]"),
        (lambda: Constraints(pinned=[[1, 1]], pinned_values=[np.nan]), "pinned value 0 at index (1, 1) has value nan"),
        (
            lambda: Constraints([[1.0, 2.0]], [0.5], [[5.0, 0.0]]),
            "gradient component gx 5) cannot hold: but a table within the bounds [-1, 1] reaches only",
        ),
        (lambda: Constraints([[3.0]], [0.5]), "constraints are 1D but the table has shape (16, 16)"),
        (
            lambda: Constraints(
                [[2.0, 2.0]], [0.5], pinned=[[i, j] for i in (1, 2, 3) for j in (1, 2, 3)], pinned_values=[0.0] * 9
            ),
            "its B-spline weights fall only on pinned values, which give 0",
        ),
        (
            lambda: Constraints(np.random.default_rng(0).uniform(0, 16, (200, 2)), np.zeros(200), np.zeros((200, 2))),
            "600 equations",
        ),
    ],
)
def test_bad_constraints_are_refused_before_the_run(make, message):
    calls = []
    with pytest.raises(InputError) as error:
        stabnoise.stabilize((16, 16), rng=0, constraints=make(), callback=lambda it: calls.append(it))
    assert message in str(error.value) and "\n" not in str(error.value)
    assert not calls  # nothing ran


def test_constraints_that_cannot_hold_within_the_bounds_together_are_refused():
    # four points around one lattice value, each alone reachable, together asking for a steep spike
    points = [[4.0, 4.0], [4.5, 4.0], [4.0, 4.5], [3.5, 4.0], [4.0, 3.5]]
    constraints = Constraints(points, [0.99, -0.99, -0.99, -0.99, -0.99])
    with pytest.raises(InputError, match="cannot hold|contradicts"):
        stabnoise.stabilize((16, 16), rng=0, constraints=constraints)


def test_redundant_but_consistent_constraints_are_accepted():
    constraints = Constraints([[3.25, 4.5], [3.25, 4.5]], [0.4, 0.4])
    result = stabnoise.stabilize((16, 16), rng=0, constraints=constraints, max_iter=10, compare_unconstrained=False)
    _check_holds(result, constraints)


def test_bad_arguments():
    with pytest.raises(InputError, match="constraints must be"):
        stabnoise.stabilize((16, 16), constraints="points.csv")
    with pytest.raises(InputError, match="pinned_values were given without pinned"):
        Constraints(pinned_values=[1.0])
    with pytest.raises(InputError, match="points has 2 points but values has 1"):
        Constraints([[1.0], [2.0]], [0.5])
    with pytest.raises(InputError, match="partly masked"):
        Constraints([[1.0, 2.0]], [0.5], np.ma.masked_array([[0.0, 0.0]], mask=[[True, False]]))


# --- files and the command line -------------------------------------------------------------------------


CSV = """# two peaks, a valley and a pin
kind,x,y,value,gx,gy
point,4.5,4.5,0.7,0,0
point,10,3,0.6,,
point,8,12,-0.7,,
pin,2,14,-0.9,,
"""


def test_csv_round_trip(tmp_path):
    path = tmp_path / "c.csv"
    path.write_text(CSV)
    constraints = load_constraints(path)
    assert constraints.dim == 2 and len(constraints) == 4 and constraints.has_gradient.tolist() == [True, False, False]
    assert constraints.point_name(1) == f"{path} line 4 at (x=10, y=3)"
    copy = save_constraints(tmp_path / "copy.csv", constraints)
    assert load_constraints(copy).as_dict() == constraints.as_dict()


@pytest.mark.parametrize(
    "text, message",
    [
        ("x,y,height\n1,2,0.5\n", "unknown column 'height'"),
        ("x,value\n1,2,3\n", "line 2: 3 cells"),
        ("y,value\n1,0.5\n", "coordinate columns must be x, x,y or x,y,z"),
        ("x,y\n1,2\n", "a column 'value' is needed"),
        ("x,y,value,gx\n1,2,0.5,0\n", "gradient columns must be gx, gy"),
        ("x,y,value\n1,two,0.5\n", "line 2: y 'two' is not a number"),
        ("kind,x,value\nbump,1,0.5\n", "kind 'bump' must be one of point, pin"),
        ("kind,x,value\npin,1.5,0.5\n", "whole-number lattice indices"),
        ("x,y,value,gx,gy\n1,2,0.5,0,\n", "give all of gx, gy or none"),
        ("x,value\n", "has a header but no constraints"),
        ("", "is empty"),
    ],
)
def test_bad_csv_files(tmp_path, text, message):
    path = tmp_path / "c.csv"
    path.write_text(text)
    with pytest.raises(InputError, match=message.replace("(", r"\(").replace(")", r"\)")):
        load_constraints(path)


def test_cli_round_trip(tmp_path, capsys):
    csv_path, output = tmp_path / "c.csv", tmp_path / "t.npz"
    csv_path.write_text(CSV)
    code, out, _ = run(
        ["stabilize", "--shape", "16,16", "--seed", "3", "--constraints", str(csv_path), "-o", str(output)], capsys
    )
    assert code == 0
    assert "largest residual" in out and "unconstrained" in out and f"{csv_path} line 3 at (x=4.5, y=4.5)" in out
    loaded = load_table(output)
    constraints = load_constraints(csv_path)
    assert loaded.constraints.as_dict() == constraints.as_dict()
    noise = stabnoise.TableNoise(loaded)
    np.testing.assert_allclose(noise(constraints.points), constraints.values, rtol=0, atol=1e-12)
    assert loaded.values[2, 14] == -0.9
    report = loaded.metadata["constraint_report"]
    assert report["largest_relative"] < 1e-12 and report["unconstrained"]["ac"] > 0


def test_cli_refuses_bad_constraints_with_one_line_and_writes_nothing(tmp_path, capsys):
    csv_path, output = tmp_path / "c.csv", tmp_path / "t.npz"
    csv_path.write_text("kind,x,y,value\npin,1,2,0.5\npin,1,2,0.6\n")
    code, _, err = run(["stabilize", "--shape", "16,16", "--constraints", str(csv_path), "-o", str(output)], capsys)
    assert code == 2 and len(err.strip().splitlines()) == 1 and "line 3 at index (1, 2) sets 0.6" in err
    assert not output.exists()
    code, _, err = run(
        ["stabilize", "--shape", "16,16", "--constraints", str(tmp_path / "no.csv"), "-o", str(output)], capsys
    )
    assert code == 2 and "does not exist" in err and not output.exists()


def test_csv_with_a_byte_order_mark(tmp_path):
    """A CSV file as spreadsheet programs write it (UTF-8 with a byte-order mark) reads as without one."""
    plain, marked = tmp_path / "plain.csv", tmp_path / "marked.csv"
    plain.write_text(CSV, encoding="utf-8")
    marked.write_text(CSV, encoding="utf-8-sig")
    assert marked.read_bytes().startswith(b"\xef\xbb\xbf")
    assert load_constraints(marked).as_dict() == load_constraints(plain).as_dict()


@pytest.mark.parametrize("coordinate", [2.0**50 + 2**3, 1e300, -(2.0**60)])
def test_points_beyond_the_coordinate_limit_are_refused(coordinate):
    """A point beyond 2**50 (where its B-spline cell index overflowed int64 and the constraint looked held)."""
    with pytest.raises(InputError, match=r"point constraint 0 at .* beyond the coordinate limit 1.13e\+15"):
        Constraints([[1.5, coordinate]], [0.25])


@pytest.mark.parametrize("index", [2.0**63, 1e300, 2**64 - 1])
def test_pinned_indices_beyond_the_coordinate_limit_are_refused(index):
    """A pinned index too large for int64 is refused before the cast, which would wrap it into the table."""
    with pytest.raises(InputError, match=r"pinned value 0: index .* beyond the coordinate limit"):
        Constraints(
            pinned=np.array([[1, index]], dtype=np.uint64 if isinstance(index, int) else float), pinned_values=[0.25]
        )


@pytest.mark.parametrize(
    "points, values",
    [
        ([["a", 1.0]], [0.1]),
        ([[1.5, 2.5]], ["high"]),
        ([[1.5, 1j]], [0.1]),
        ([[1.5, [2.0]]], [0.1]),
        ([[True, False]], [0.1]),
    ],
)
def test_points_and_values_that_are_not_numbers(points, values):
    with pytest.raises(InputError, match=r"(points|values) must hold real numbers"):
        Constraints(points, values)
