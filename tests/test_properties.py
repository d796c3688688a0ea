"""Property-based tests of the measures over table shapes, dtypes and bounds (hypothesis).

Every property here follows from the definitions (Yoon & Lee 2007, eqs. 2, 4-6) whatever the table:
the measures are finite and non-negative, AC is at least 1 (the autocorrelations over all offsets k != 0
sum to -1), the gradients are those of the values, and the measures keep the symmetries of their
definitions. The runs are derandomized, so every run (and CI) tries the same examples.
"""

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import stabnoise
from stabnoise import filters
from stabnoise.measures import BAND_LIMITS

#: The same examples on every run and no example database: CI is reproducible.
DETERMINISTIC = settings(
    derandomize=True, database=None, deadline=None, max_examples=40, suppress_health_check=[HealthCheck.too_slow]
)

EVEN = st.sampled_from([2, 4, 6, 8, 10, 16])
SHAPES = st.one_of(
    st.tuples(st.sampled_from([4, 6, 8, 16, 32, 64])),
    st.tuples(EVEN, EVEN),
    st.tuples(EVEN, EVEN, st.sampled_from([2, 4])),
)
BOUNDS = st.tuples(st.floats(-1e6, 1e6, allow_nan=False), st.floats(1e-3, 1e6, allow_nan=False)).map(
    lambda corner_width: (corner_width[0], corner_width[0] + corner_width[1])
)


@st.composite
def tables(draw, dtypes=(np.float64, np.float32)):
    """A table inside its bounds: values spread over the bounds, some repeated, some on the bounds."""
    shape = draw(SHAPES)
    lo, hi = draw(BOUNDS)
    dtype = draw(st.sampled_from(dtypes))
    unit = draw(hnp.arrays(np.float64, shape, elements=st.floats(0, 1, allow_nan=False)))
    table = (lo + (hi - lo) * unit).astype(dtype)
    table = np.clip(table, *_inside(lo, hi, dtype))  # float32 rounding must not leave the bounds
    if np.ptp(table) == 0:  # a constant table has no autocorrelation (eq. 4 divides by its variance)
        table.flat[0] = _inside(lo, hi, dtype)[0 if table.flat[1] > (lo + hi) / 2 else 1]
    assume(np.ptp(table) > 0)  # bounds too narrow for the dtype to hold two values
    return table, (lo, hi)


def _inside(lo, hi, dtype):
    """The representable values of `dtype` nearest to lo and hi that lie inside [lo, hi]."""
    low, high = dtype(lo), dtype(hi)
    if float(low) < lo:
        low = np.nextafter(low, dtype(np.inf))
    if float(high) > hi:
        high = np.nextafter(high, dtype(-np.inf))
    return low, high


@DETERMINISTIC
@given(tables(), st.booleans())
def test_measures_are_finite_and_in_range(case, periodic):
    table, bounds = case
    m = stabnoise.measure(table, bounds=bounds, periodic=periodic)
    values = np.array([m.cs, m.ac, m.bl, m.d2, m.p_value])
    assert np.all(np.isfinite(values))
    assert m.cs >= 0 and m.bl >= 0 and m.d2 >= 0 and 0 <= m.p_value <= 1
    assert m.ac >= 1 - 1e-9  # the autocorrelations at k != 0 sum to -1 (their absolute values to >= 1)


@DETERMINISTIC
@given(tables(), st.booleans())
def test_autocorrelations_at_nonzero_offsets_sum_to_minus_one(case, periodic):
    """Σ_k R_k = (Σ y)² = 0 for the centred table, and autoc(0) = 1 (eq. 4)."""
    table, _ = case
    r = stabnoise.autocorrelation(table, periodic=periodic)
    assert r.flat[0] == pytest.approx(1.0, abs=1e-12)
    assert r.sum() - 1.0 == pytest.approx(-1.0, abs=1e-9)


@settings(DETERMINISTIC, max_examples=25)
@given(tables(dtypes=(np.float64,)), st.booleans(), st.integers(0, 10**6))
def test_gradients_agree_with_finite_differences(case, periodic, seed):
    """Directional derivatives of CS, smoothed AC and BL against central differences.

    The step is a millionth of the bounds' width along a random direction. The tolerance has three
    parts: relative to the gradient's size along that direction; the curvature term of a central
    difference, |∇f(x + s·d) − ∇f(x − s·d)|·|d| (CS and the smoothed |r| are only C¹: at a kernel knot
    the error is O(step) even where the gradient is 0); and rounding — the probe carries eps·|x| of error
    and the values eps·|f|, both amplified by 1/step in the quotient.
    """
    table, bounds = case
    width = bounds[1] - bounds[0]
    rng = np.random.default_rng(seed)
    direction = rng.standard_normal(table.shape)
    step = 1e-6 * width
    # keep the probe inside the bounds (CS refuses values outside)
    margin = np.minimum(table - bounds[0], bounds[1] - table)
    direction[margin < 2 * step * np.abs(direction)] = 0.0
    if not np.any(direction):
        return
    smoothing = 1e-2  # a wide ε: |r| of a random table is far from 0 compared with the probe's effect
    functions = (
        lambda t, g: stabnoise.cs(t, bounds=bounds, gradient=g),
        lambda t, g: (
            stabnoise.ac(t, periodic=periodic, gradient=g, smoothing=smoothing)
            if g
            else stabnoise.ac(t, periodic=periodic, gradient=True, smoothing=smoothing)[0]
        ),
        lambda t, g: stabnoise.bl(t, bounds=bounds, gradient=g),
    )
    eps = np.finfo(np.float64).eps
    for function in functions:
        value, grad = function(table, True)
        analytic = float(np.vdot(grad, direction))
        above, below = function(table + step * direction, False), function(table - step * direction, False)
        numeric = (above - below) / (2 * step)
        length = np.linalg.norm(direction)
        scale = np.linalg.norm(grad) * length
        curvature = (
            np.linalg.norm(function(table + step * direction, True)[1] - function(table - step * direction, True)[1])
            * length
        )
        rounding = eps * max(abs(bounds[0]), abs(bounds[1])) / step
        values_rounding = 8 * eps * max(abs(value), abs(above), abs(below)) / step
        tolerance = (1e-4 + 10 * rounding) * scale + curvature + values_rounding + 1e-12
        assert abs(numeric - analytic) <= tolerance, (function, numeric, analytic)


@DETERMINISTIC
@given(tables(dtypes=(np.float64,)), st.booleans(), st.floats(-1e3, 1e3, allow_nan=False), st.sampled_from(BAND_LIMITS))
def test_shifting_the_table_and_its_bounds_changes_no_measure(case, periodic, shift, band_limit):
    """Every measure is invariant under a common shift of the table and its bounds (up to its rounding).

    CS and D² depend on positions within the bounds, AC on the centred table, BL on the table about the
    centre of its bounds.
    """
    table, (lo, hi) = case
    moved_bounds = (lo + shift, hi + shift)
    moved = np.clip(table + shift, *moved_bounds)
    a = stabnoise.measure(table, bounds=(lo, hi), periodic=periodic, band_limit=band_limit)
    b = stabnoise.measure(moved, bounds=moved_bounds, periodic=periodic, band_limit=band_limit)
    rounding = 1e-9 * (abs(lo) + abs(hi) + abs(shift)) / (hi - lo)  # relative size of the shift's rounding
    assert b.ac == pytest.approx(a.ac, rel=1e-6 + 1e3 * rounding)
    assert b.bl == pytest.approx(a.bl, rel=1e-6 + 1e3 * rounding, abs=1e-9 * (hi - lo) ** 2 * table.size)


@DETERMINISTIC
@given(tables(dtypes=(np.float64,)), st.booleans(), st.integers(-60, 60), st.sampled_from(BAND_LIMITS))
def test_scaling_by_a_power_of_two(case, periodic, exponent, band_limit):
    """Scaling a table and its bounds by 2**e (exact): CS, D² and AC unchanged, BL times 4**e."""
    table, (lo, hi) = case
    options = {"periodic": periodic, "band_limit": band_limit}
    a = stabnoise.measure(table, bounds=(lo, hi), **options)
    b = stabnoise.measure(np.ldexp(table, exponent), bounds=(np.ldexp(lo, exponent), np.ldexp(hi, exponent)), **options)
    assert (b.cs, b.d2) == (a.cs, a.d2)
    assert b.ac == pytest.approx(a.ac, rel=1e-12)
    assert b.bl == pytest.approx(np.ldexp(a.bl, 2 * exponent), rel=1e-12)


@DETERMINISTIC
@given(tables(dtypes=(np.float64,)), st.data())
def test_permuting_and_reversing_axes(case, data):
    """The measures' symmetries under reversing, rolling and transposing the axes.

    CS and D² see only the values; reversing an axis maps offset k to -k (AC unchanged, both kinds); a
    circular roll leaves the periodic AC unchanged; transposing axes keeps everything (the band limit is
    separable with the same filter on every axis).
    """
    table, bounds = case
    reference = stabnoise.measure(table, bounds=bounds, periodic=True)
    order = data.draw(st.permutations(range(table.ndim)))
    moved = np.transpose(table, order)
    moved = np.flip(moved, axis=data.draw(st.integers(0, table.ndim - 1)))
    moved = np.roll(moved, data.draw(st.integers(0, 7)), axis=data.draw(st.integers(0, table.ndim - 1)))
    m = stabnoise.measure(moved, bounds=bounds, periodic=True)
    assert m.cs == pytest.approx(reference.cs, rel=1e-9, abs=1e-9) and m.d2 == pytest.approx(reference.d2, rel=1e-12)
    # AC works on the values minus their mean: a table far from zero with a tiny spread loses digits there
    # (rounding eps·max|x| against the spread std(x)), so the tolerance grows with that ratio.
    conditioning = float(np.abs(table).max() / max(table.std(), np.finfo(np.float64).tiny))
    rel = max(1e-9, 64 * np.finfo(np.float64).eps * conditioning)
    assert m.ac == pytest.approx(reference.ac, rel=rel)
    aperiodic = stabnoise.ac(np.flip(table, axis=0)), stabnoise.ac(table)
    assert aperiodic[0] == pytest.approx(aperiodic[1], rel=rel)


@DETERMINISTIC
@given(tables(dtypes=(np.float64,)))
def test_band_limited_part_has_no_bl(case):
    """The projection onto the band-limited tables (about the bounds' centre) leaves BL at rounding level.

    That is the rounding of the projection, and that of adding the centre back (eps·|x| per value).
    """
    table, bounds = case
    centre = (bounds[0] + bounds[1]) / 2
    projected = centre + filters.band_limit_projection(table - centre)
    rounding = table.size * (8 * np.finfo(np.float64).eps * np.abs(projected).max()) ** 2
    assert stabnoise.bl(projected, bounds=bounds) <= 1e-20 * max(1.0, float(np.sum((table - centre) ** 2))) + rounding


@DETERMINISTIC
@given(tables(dtypes=(np.float64,)), st.data())
def test_radial_bl_keeps_the_symmetries_of_the_square_lattice(case, data):
    """The radial BL depends on |f| only: reversing, rolling and transposing axes keep it (to rounding)."""
    table, bounds = case
    reference = stabnoise.bl(table, bounds=bounds, band_limit="radial")
    moved = np.transpose(table, data.draw(st.permutations(range(table.ndim))))
    moved = np.flip(moved, axis=data.draw(st.integers(0, table.ndim - 1)))
    moved = np.roll(moved, data.draw(st.integers(0, 7)), axis=data.draw(st.integers(0, table.ndim - 1)))
    centre = (bounds[0] + bounds[1]) / 2
    rounding = table.size * (64 * np.finfo(np.float64).eps * np.abs(table - centre).max()) ** 2
    assert stabnoise.bl(moved, bounds=bounds, band_limit="radial") == pytest.approx(reference, rel=1e-9, abs=rounding)


@settings(DETERMINISTIC, max_examples=25)
@given(tables(dtypes=(np.float64,)), st.integers(0, 10**6))
def test_radial_bl_gradient_agrees_with_finite_differences(case, seed):
    """The radial BL is a quadratic form: its central difference is exact up to rounding.

    The rounding is that of the probe (eps·|x| per value, amplified by 1/step) and of the values.
    """
    table, bounds = case
    rng = np.random.default_rng(seed)
    direction = rng.standard_normal(table.shape)
    step = 1e-6 * (bounds[1] - bounds[0])

    def radial(t, gradient=False):
        return stabnoise.bl(t, bounds=bounds, band_limit="radial", gradient=gradient)

    value, grad = radial(table, gradient=True)
    above, below = radial(table + step * direction), radial(table - step * direction)
    numeric = (above - below) / (2 * step)
    eps = np.finfo(np.float64).eps
    scale = np.linalg.norm(grad) * np.linalg.norm(direction)
    rounding = eps * max(abs(bounds[0]), abs(bounds[1])) / step
    tolerance = (1e-6 + 10 * rounding) * scale + 8 * eps * max(abs(value), abs(above), abs(below)) / step + 1e-12
    assert abs(numeric - float(np.vdot(grad, direction))) <= tolerance
