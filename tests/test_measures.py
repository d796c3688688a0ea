"""The measures CS, AC, BL and D² against mathematics and against the paper's Table 1."""

import numpy as np
import pytest
import scipy.stats

import stabnoise
from stabnoise import InputError, filters
from stabnoise.measures import DEFAULT_BOUNDS, expected_terms

SHAPES = [(128,), (16, 12), (8, 6, 4)]
HALF = (-0.5, 0.5)


def structured_table(shape):
    """A smooth, strongly periodic table: sines along every axis plus a ramp, inside [-0.5, 0.5].

    Sines sampled at symmetric points hit values such as exactly 0, which lie on the knots of the CS
    bucket kernel (C¹ but not C² there, so central differences are only first-order accurate); the
    irrational offset keeps every value off the knots.
    """
    grids = np.meshgrid(*[np.arange(n) / n for n in shape], indexing="ij")
    value = sum(np.sin(2 * np.pi * (axis + 1) * g + 0.3) for axis, g in enumerate(grids)) / len(shape)
    return 0.4 * value + 0.05 * grids[0] + 0.001 * np.sqrt(2)


def tables(shape, rng):
    return {"random": rng.uniform(-0.5, 0.5, shape), "structured": structured_table(shape)}


def finite_difference(function, x, indices, step=1e-6):
    out = []
    for i in indices:
        plus, minus = x.copy(), x.copy()
        plus.flat[i] += step
        minus.flat[i] -= step
        out.append((function(plus) - function(minus)) / (2 * step))
    return np.array(out)


def assert_gradient(value_and_gradient, x, rng, count=24):
    """Central differences agree with the analytic gradient to a relative 1e-5 (float64)."""
    _, grad = value_and_gradient(x)
    indices = rng.choice(x.size, size=min(count, x.size), replace=False)
    numeric = finite_difference(lambda t: value_and_gradient(t)[0], x, indices)
    scale = max(np.abs(grad).max(), 1e-12)
    assert np.max(np.abs(grad.flat[indices] - numeric)) / scale <= 1e-5


# --- gradients -------------------------------------------------------------------------------------


@pytest.mark.parametrize("shape", SHAPES)
@pytest.mark.parametrize("kind", ["random", "structured"])
def test_cs_gradient(shape, kind, rng):
    x = tables(shape, rng)[kind]
    assert_gradient(lambda t: stabnoise.cs(t, bounds=HALF, gradient=True), x, rng)


@pytest.mark.parametrize("shape", SHAPES)
@pytest.mark.parametrize("kind", ["random", "structured"])
@pytest.mark.parametrize("periodic", [False, True])
def test_ac_gradient(shape, kind, periodic, rng):
    x = tables(shape, rng)[kind]
    # Structured tables have offsets whose autocorrelation is 0 by symmetry, where the smoothed |r|
    # curves over a width ε: a wider ε keeps the finite differences (step 1e-6) out of that bend.
    smoothing = 1e-6 if kind == "random" else 1e-3
    assert_gradient(lambda t: stabnoise.ac(t, periodic=periodic, gradient=True, smoothing=smoothing), x, rng)


@pytest.mark.parametrize("shape", SHAPES)
@pytest.mark.parametrize("kind", ["random", "structured"])
@pytest.mark.parametrize("band_limit", ["separable", "radial"])
def test_bl_gradient(shape, kind, band_limit, rng):
    x = tables(shape, rng)[kind]
    assert_gradient(lambda t: stabnoise.bl(t, band_limit=band_limit, gradient=True), x, rng)


def test_smoothed_ac_is_close_to_exact(rng):
    x = rng.uniform(-1, 1, (16, 16))
    exact = stabnoise.ac(x, periodic=True)
    smoothed, _ = stabnoise.ac(x, periodic=True, gradient=True, smoothing=1e-6)
    assert exact - x.size * 1e-6 <= smoothed <= exact


# --- the paper's Table 1 ---------------------------------------------------------------------------


def test_table1_before_row():
    """Table 1 "before" row of Yoon & Lee 2007: AC 12.2456, BL 5.7672 (mean of 100 tables).

    Provenance: Yoon & Lee, Table 1, for 1D tables of 128 values uniform in [-0.5, 0.5] (section 4),
    AC by eqs. (4)-(5) (the aperiodic autocorrelation over offsets ±1..±127) and BL by eq. (6) with
    Cook & DeRose's filters. Their tables are unknown, so we average 100 seeded tables of our own. Both
    numbers are then means of 100 random tables, which differ by sampling error alone with a standard
    deviation of sqrt(2) s / sqrt(100), s the spread of one table's value (estimated from ours): the
    band is 4 of those (a correct implementation fails it about once in 15,000).
    """
    rng = np.random.default_rng(128)
    rows = [stabnoise.measure(rng.uniform(-0.5, 0.5, 128), bounds=HALF) for _ in range(100)]
    for key, paper in (("ac", 12.2456), ("bl", 5.7672)):
        values = np.array([getattr(r, key) for r in rows])
        band = 4 * np.sqrt(2) * values.std(ddof=1) / np.sqrt(values.size)
        assert abs(values.mean() - paper) <= band, (key, values.mean(), band)


# --- mathematical checks -----------------------------------------------------------------------------


@pytest.mark.parametrize("shape", [(128,), (32, 32), (8, 8, 8), (2,)])
@pytest.mark.parametrize("periodic", [False, True])
def test_autocorrelations_sum_to_minus_one(shape, periodic, rng):
    """Over all offsets k != 0, autoc(k) sums to -1, so AC >= 1 for any table."""
    x = rng.uniform(-1, 1, shape)
    r = stabnoise.autocorrelation(x, periodic=periodic)
    assert r.flat[0] == pytest.approx(1.0)
    assert r.sum() - 1.0 == pytest.approx(-1.0, abs=1e-10)
    assert stabnoise.ac(x, periodic=periodic) >= 1.0 - 1e-12


def test_aperiodic_autocorrelation_matches_direct_sum(rng):
    x = rng.uniform(-1, 1, 10)
    y = x - x.mean()
    r = stabnoise.autocorrelation(x)
    for k in range(-9, 10):
        direct = sum(y[i] * y[i + k] for i in range(10) if 0 <= i + k < 10) / np.dot(y, y)
        assert r[k % 20] == pytest.approx(direct, abs=1e-12)
    assert r[10] == 0.0


def test_periodic_autocorrelation_matches_direct_sum(rng):
    x = rng.uniform(-1, 1, (6, 4))
    y = x - x.mean()
    r = stabnoise.autocorrelation(x, periodic=True)
    for k in np.ndindex(6, 4):
        direct = np.sum(y * np.roll(y, (-k[0], -k[1]), axis=(0, 1))) / np.sum(y * y)
        assert r[k] == pytest.approx(direct, abs=1e-12)


@pytest.mark.parametrize("shape", [(128,), (64, 32), (16, 8, 8)])
def test_band_limited_table_has_zero_bl(shape, rng):
    projected = filters.band_limit_projection(rng.uniform(-0.5, 0.5, shape))
    assert stabnoise.bl(projected) < 1e-24 * projected.size


@pytest.mark.parametrize("shape", [(128,), (50, 40), (10, 10, 10)])
def test_uniform_quantiles_have_cs_near_zero(shape, rng):
    n = int(np.prod(shape))
    quantiles = -0.5 + (np.arange(n) + 0.5) / n
    table = rng.permutation(quantiles).reshape(shape)
    expected_random = n * (1 - 1 / (n // 5)) * 23 / 30
    assert stabnoise.cs(table, bounds=HALF) < 1e-3 * expected_random


def test_cs_of_random_tables_matches_its_expectation():
    """E[CS] = N (1 - 1/K) 23/30 for uniform values (module docstring); 400 tables, 3-sigma band."""
    rng = np.random.default_rng(5)
    values = np.array([stabnoise.cs(rng.uniform(-1, 1, 500)) for _ in range(400)])
    expected = 500 * (1 - 1 / 100) * 23 / 30
    assert abs(values.mean() - expected) < 3 * values.std() / np.sqrt(values.size)


@pytest.mark.parametrize("buckets", [2, 7, 20])
def test_cs_counts_every_value_once(rng, buckets):
    """Every value, wherever it lies (bucket centres, edges, the bounds themselves), adds exactly 1 to the counts.

    The smooth kernel is a partition of unity with its edge weight reflected.
    """
    values = np.concatenate([rng.uniform(-1, 1, 94), [-1.0, 1.0, -1 + 1 / buckets, 0.0, 1 - 1e-12, 0.5]])
    for value in values:
        counts, *_ = stabnoise.measures.soft_bucket_counts(np.array([value]), (-1.0, 1.0), buckets)
        assert counts.sum() == pytest.approx(1.0, abs=1e-12) and counts.min() >= 0.0


def test_cs_bucket_kernel_is_the_rounded_boxcar():
    """The bucket kernel is the rounded boxcar phi(t) = 1 - 2t² for |t| <= 1/2 and 2(1 - |t|)² beyond.

    As in the cs docstring: a value at a bucket's centre counts fully there, a quarter bucket off it counts
    7/8, half a bucket off 1/2 in each.
    """
    bounds, k = (0.0, 10.0), 10  # bucket j spans [j, j + 1], its centre at j + 0.5
    for position, expected in ((4.5, 1.0), (4.75, 0.875), (5.0, 0.5), (5.25, 0.125)):
        counts, *_ = stabnoise.measures.soft_bucket_counts(np.array([position]), bounds, k)
        assert counts[4] == pytest.approx(expected, abs=1e-12)


def test_d2_follows_chi_squared_distribution():
    """Kolmogorov-Smirnov: D² of uniform tables (N = 1000, K = 200) against chi2(199), 500 seeds."""
    rng = np.random.default_rng(1985)
    d2 = [stabnoise.chi_squared(rng.uniform(-1, 1, 1000))[0] for _ in range(500)]
    assert scipy.stats.kstest(d2, scipy.stats.chi2(199).cdf).pvalue > 0.01


def test_d2_and_p_value_match_scipy(rng):
    x = rng.uniform(0, 1, 300)
    counts, _ = np.histogram(x, bins=60, range=(0, 1))
    reference = scipy.stats.chisquare(counts)
    d2, p = stabnoise.chi_squared(x, bounds=(0, 1))
    assert d2 == pytest.approx(reference.statistic)
    assert p == pytest.approx(reference.pvalue)


@pytest.mark.parametrize("periodic", [False, True])
def test_float32_gives_float32_accuracy(periodic, rng):
    x64 = rng.uniform(-1, 1, (32, 32))
    x32 = x64.astype(np.float32)
    m64 = stabnoise.measure(x32.astype(np.float64), periodic=periodic)
    m32 = stabnoise.measure(x32, periodic=periodic)
    for key in ("cs", "ac", "bl", "d2"):
        assert getattr(m32, key) == pytest.approx(getattr(m64, key), rel=1e-6)
    for function in (stabnoise.cs, stabnoise.bl):
        _, g32 = function(x32, gradient=True)
        _, g64 = function(x32.astype(np.float64), gradient=True)
        assert g32.dtype == np.float32
        np.testing.assert_allclose(g32, g64, rtol=1e-5, atol=1e-6 * np.abs(g64).max())


def test_measure_returns_all_fields(rng):
    m = stabnoise.measure(rng.uniform(-1, 1, (16, 16)), periodic=True)
    assert m.as_dict() == {
        "cs": m.cs,
        "ac": m.ac,
        "ac_kind": "periodic",
        "bl": m.bl,
        "band_limit": "separable",
        "d2": m.d2,
        "p_value": m.p_value,
    }
    assert m.bounds == DEFAULT_BOUNDS and m.buckets == 51 and m.periodic
    assert 0.0 <= m.p_value <= 1.0


def test_measure_uses_declared_bounds(rng):
    assert stabnoise.measure(stabnoise.Table(rng.uniform(0, 1, 64), bounds=(0.0, 1.0))).bounds == (0.0, 1.0)


# --- bad input ---------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "table, message",
    [
        (np.array([0.1, np.nan, 0.2, 0.3]), "NaN or infinite"),
        (np.array([0.1, np.inf, 0.2, 0.3]), "NaN or infinite"),
        (np.zeros(7), "even"),
        (np.zeros((4, 3)), "even"),
        (np.zeros(0), "empty"),
        (np.zeros((2, 2, 2, 2, 2)), "dimensions"),
        (np.array(["a", "b"]), "real numbers"),
        (np.zeros(4, dtype=complex), "real numbers"),
        ([[1.0, 2.0], [3.0]], "numeric array"),
        (np.ma.masked_array(np.zeros(4), mask=[0, 1, 0, 0]), "masked array with 1 masked value"),
    ],
)
@pytest.mark.parametrize("function", [stabnoise.cs, stabnoise.ac, stabnoise.bl, stabnoise.measure])
def test_bad_tables_are_refused(table, message, function):
    with pytest.raises(InputError, match=message):
        function(table)


def test_values_outside_bounds_are_refused(rng):
    with pytest.raises(InputError, match=r"outside bounds \[-0.5, 0.5\]"):
        stabnoise.cs(rng.uniform(-1, 1, 64), bounds=HALF)


@pytest.mark.parametrize("bounds", [(1, 0), (0, 0), (0, np.inf), (0,), "ab", (False, True)])
def test_bad_bounds_are_refused(bounds, rng):
    with pytest.raises(InputError, match="bounds"):
        stabnoise.cs(rng.uniform(0, 0.5, 64), bounds=bounds)


@pytest.mark.parametrize("buckets", [0, 65, 2.5, True])
def test_bad_bucket_counts_are_refused(buckets, rng):
    with pytest.raises(InputError, match="buckets"):
        stabnoise.measure(rng.uniform(-1, 1, 64), buckets=buckets)


def test_constant_table_has_no_autocorrelation():
    with pytest.raises(InputError, match="constant"):
        stabnoise.ac(np.full(16, 0.25))


def test_bad_smoothing_is_refused(rng):
    with pytest.raises(InputError, match="smoothing"):
        stabnoise.ac(rng.uniform(-1, 1, 16), gradient=True, smoothing=0.0)


@pytest.mark.parametrize("periodic", ["no", "yes", 1, 0.0])
def test_periodic_must_be_a_bool(periodic, rng):
    """Text such as "no" is truthy: reading it as a flag would silently measure the wrong AC."""
    with pytest.raises(InputError, match="periodic must be True or False"):
        stabnoise.measure(rng.uniform(-1, 1, 16), periodic=periodic)


@pytest.mark.parametrize("function", [stabnoise.measure, stabnoise.bl])
@pytest.mark.parametrize("band_limit", ["round", "", 3, ("radial",)])
def test_unknown_band_limit_is_refused(function, band_limit, rng):
    with pytest.raises(InputError, match="^band_limit must be one of 'separable', 'radial'; got"):
        function(rng.uniform(-1, 1, 16), band_limit=band_limit)


def test_masked_array_without_masked_values_is_a_table(rng):
    x = rng.uniform(-1, 1, 16)
    assert stabnoise.measure(np.ma.masked_array(x)) == stabnoise.measure(x)


# --- what a table declares -------------------------------------------------------------------------


@pytest.mark.parametrize("periodic", [True, False])
def test_measure_inherits_the_declared_kind_of_ac(periodic, rng):
    x = rng.uniform(-1, 1, (16, 16))
    declared = stabnoise.Table(x, bounds=(-1, 1), periodic=periodic)
    m = stabnoise.measure(declared)
    assert m.periodic is periodic and m.as_dict()["ac_kind"] == ("periodic" if periodic else "aperiodic")
    assert m.ac == stabnoise.ac(x, periodic=periodic) == stabnoise.ac(declared)
    assert stabnoise.measure(declared, periodic=not periodic).periodic is (not periodic)
    assert stabnoise.measure(stabnoise.Table(x, bounds=(-1, 1))).periodic is False  # nothing declared: the paper's


def test_a_stabilization_result_is_measured_as_it_was_stabilized():
    """measure(result) gives result.after: the same bounds, kind of AC and buckets."""
    result = stabnoise.stabilize((32, 32), rng=0, max_iter=10)
    assert result.periodic is True and result.band_limit == "radial"  # the default preset's
    assert stabnoise.measure(result, buckets=result.after.buckets) == result.after
    assert result.metadata["after"]["ac_kind"] == "periodic"


# --- extreme magnitudes and shifted bounds -------------------------------------------------------------


@pytest.mark.parametrize("exponent", [-1000, -700, -200, 200, 700, 1000])
def test_ac_is_exact_at_extreme_magnitudes(exponent, rng):
    """AC is exact at extreme magnitudes: a table times 2**e has the same AC and its gradient scaled by 2**-e.

    AC is scale-invariant (eq. 4 divides by the variance); near 1e-300 the squared sums alone would
    underflow to 0/0.
    """
    x = rng.uniform(-1, 1, (8, 8))
    scaled = np.ldexp(x, exponent)
    for periodic in (False, True):
        assert stabnoise.ac(scaled, periodic=periodic) == pytest.approx(stabnoise.ac(x, periodic=periodic), rel=1e-12)
        value, grad = stabnoise.ac(scaled, periodic=periodic, gradient=True)
        reference, reference_grad = stabnoise.ac(x, periodic=periodic, gradient=True)
        assert value == pytest.approx(reference, rel=1e-12)
        np.testing.assert_allclose(
            np.ldexp(grad, exponent), reference_grad, rtol=1e-10, atol=1e-12 * np.abs(reference_grad).max()
        )


def test_tiny_table_has_finite_measures(rng):
    x = rng.uniform(-1, 1, (16, 16)) * 1e-200
    m = stabnoise.measure(x, bounds=(-1e-200, 1e-200))
    assert all(np.isfinite(v) for v in (m.cs, m.ac, m.bl, m.d2, m.p_value)) and m.ac > 1


@pytest.mark.parametrize("shape", SHAPES)
def test_measures_do_not_depend_on_where_the_bounds_sit(shape, rng):
    """Shifting a table and its bounds together changes no measure.

    BL is measured about the centre of the bounds, so a table in [0, 1] is not charged for its offset 0.5.
    """
    x = rng.uniform(-0.5, 0.5, shape)
    centred, shifted = stabnoise.measure(x, bounds=HALF), stabnoise.measure(x + 0.5, bounds=(0.0, 1.0))
    for key in ("cs", "ac", "bl", "d2"):
        assert getattr(shifted, key) == pytest.approx(getattr(centred, key), rel=1e-9)
    _, grad = stabnoise.bl(x, bounds=HALF, gradient=True)
    _, shifted_grad = stabnoise.bl(x + 0.5, bounds=(0.0, 1.0), gradient=True)
    np.testing.assert_allclose(shifted_grad, grad, atol=1e-12)


def test_bl_on_bounds_centred_on_zero_is_the_papers():
    """For bounds centred on 0, BL is ||X↓↑||² itself (eq. 6), bit for bit."""
    x = structured_table((16, 8))
    assert stabnoise.bl(x, bounds=(-3.0, 3.0)) == float(np.sum(filters.down_up(x) ** 2))


# --- the radial band limit ----------------------------------------------------------------------------


def plane_wave(shape, frequency):
    """``cos(2π k·i / n)`` for the integer frequency vector k: all its energy at ±k / n."""
    grids = np.meshgrid(*[np.arange(n) / n for n in shape], indexing="ij")
    return np.cos(2 * np.pi * sum(k * g for k, g in zip(frequency, grids)))


def test_radial_bl_sees_the_radius_of_a_wave_only():
    """Waves with frequencies (18, 24)/128 and (30, 0)/128 share the radius 0.23 and so their radial BL.

    That is the wave's energy N/2 times the half-band response at the radius, in the transition band
    (about 0.7). The separable BL tells the directions apart: its low band is a square, which holds
    the diagonal wave (0.14, 0.19) almost wholly.
    """
    shape = (128, 128)
    diagonal, axial = plane_wave(shape, (18, 24)), plane_wave(shape, (30, 0))
    radial = [stabnoise.bl(x, band_limit="radial") for x in (diagonal, axial)]
    assert radial[0] == pytest.approx(radial[1], rel=1e-12)
    assert radial[0] == pytest.approx(diagonal.size / 2 * filters.half_band_response(128)[30], rel=1e-5)
    separable = [stabnoise.bl(x) for x in (diagonal, axial)]
    assert separable[0] > 1.2 * separable[1]


def test_radial_bl_is_zero_beyond_the_nyquist_radius():
    """A wave at frequency (1/2, 1/2) (radius 0.71, a corner of the spectrum) lies wholly in the high band."""
    checker = plane_wave((16, 16), (8, 8))
    # Zero weight on its one frequency; the FFT's rounding elsewhere (eps² times its energy of 256) is
    # all that may remain — exactly 0 with some FFT builds, 1e-31 with others.
    assert stabnoise.bl(checker, band_limit="radial") <= 256 * np.finfo(np.float64).eps ** 2
    assert stabnoise.bl(plane_wave((16, 16), (0, 8)), band_limit="radial") <= 1e-9  # L(1/2) = 1e-12


@pytest.mark.parametrize("shape", [(16, 16), (8, 8, 8)])
def test_expected_radial_bl_matches_random_tables(shape):
    """Mean radial BL of 400 uniform tables against expected_terms (sampling error under 1%)."""
    rng = np.random.default_rng(5)
    mean = np.mean([stabnoise.bl(rng.uniform(-1, 1, shape), band_limit="radial") for _ in range(400)])
    expected = expected_terms(shape, bounds=(-1, 1), band_limit="radial")[2]
    assert mean == pytest.approx(expected, rel=0.03)


def test_radial_and_separable_expected_bl_agree_in_one_dimension():
    """In 1D both band limits measure the same band: their white-table expectations agree within 1%."""
    separable, radial = (expected_terms((128,), band_limit=kind)[2] for kind in ("separable", "radial"))
    assert radial == pytest.approx(separable, rel=0.01)


def test_radial_band_limit_flows_through_the_measures(rng):
    table = rng.uniform(-1, 1, (16, 16))
    m = stabnoise.measure(table, band_limit="RADIAL")
    assert m.band_limit == "radial" and m.as_dict()["band_limit"] == "radial"
    assert m.bl == stabnoise.bl(table, band_limit="radial") != stabnoise.bl(table)
    declared = stabnoise.Table(table, bounds=(-1.0, 1.0), band_limit="radial")
    assert stabnoise.measure(declared).band_limit == "radial"
    assert stabnoise.bl(declared) == m.bl  # bl takes the declared band limit too
    assert stabnoise.measure(declared, band_limit="separable").bl == stabnoise.bl(table)  # the argument wins


@pytest.mark.parametrize(
    "measure",
    [stabnoise.measure, stabnoise.cs, stabnoise.ac, stabnoise.bl, stabnoise.chi_squared, stabnoise.TableNoise],
)
def test_boolean_tables_are_refused(measure):
    """A boolean array is a mask, not a table of values (it was measured as 0.0 and 1.0)."""
    table = np.random.default_rng(0).uniform(size=(8, 8)) > 0.5
    with pytest.raises(InputError, match=r"table must hold real numbers; got dtype bool \(allowed: integer or float"):
        measure(table)


@pytest.mark.parametrize(
    "smoothing, message",
    [
        (1e-308, "smoothing must be >= 1e-150"),
        (1e308, "at most 1"),
        (2.0, "at most 1"),
        (np.ones(2), "a finite number"),
        ("small", "a finite number"),
        (2**64, "at most 1"),
    ],
)
def test_ac_smoothing_range(smoothing, message):
    """ε below 1e-150 gave 0/0 (a RuntimeWarning and NaN), above 1e154 an overflow; both are refused."""
    table = np.random.default_rng(1).uniform(-1, 1, (8, 8))
    with pytest.raises(InputError, match=message):
        stabnoise.ac(table, gradient=True, smoothing=smoothing)


@pytest.mark.parametrize("bounds", [(-1.0, 1e308), (-1e101, 1.0)])
def test_bounds_beyond_the_value_limit_are_refused(bounds):
    """Bounds of 1e308 overflowed the BL normalization (a RuntimeWarning and NaN); beyond ±1e100 they are refused."""
    with pytest.raises(InputError, match=r"bounds .* must lie within ±1e\+100"):
        stabnoise.measure(np.zeros((8, 8)) + np.arange(8), bounds=bounds)


@pytest.mark.parametrize("scale", [1.7e308, -1e308])
def test_ac_of_values_near_the_float64_limit(scale):
    """AC is scale-invariant; the mean of values near 1.7e308 overflowed (a RuntimeWarning) before the rescale."""
    import warnings

    table = np.random.default_rng(0).uniform(-1, 1, (8, 8))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert stabnoise.ac(table * scale) == pytest.approx(stabnoise.ac(table), rel=1e-12)
        assert np.all(np.isfinite(stabnoise.autocorrelation(table * scale)))
