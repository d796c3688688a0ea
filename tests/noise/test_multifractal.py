"""Ridged and hybrid multifractals, billow, ping-pong and domain warp over any noise source."""

import warnings

import numpy as np
import pytest

import stabnoise
from stabnoise import InputError
from stabnoise._validation import SUPPORTED_DIMS
from stabnoise.noise.fractal import FractalNoise
from stabnoise.noise.multifractal import MULTIFRACTAL_MODES, MultifractalNoise, _triangle, _triangle_bounds
from stabnoise.noise.warp import DomainWarpNoise, warp_shifts

MODES = (*MULTIFRACTAL_MODES, "warp")
#: Every combinator by name, fBm and turbulence included, for the range and gradient checks.
ALL_MODES = stabnoise.noise.FRACTAL_MODES


def _combinator(mode, source, **options):
    return stabnoise.fractal_noise(mode, source, **options)


def _sources():
    """Several sources with documented ranges: the shipped table, Perlin's noise, value noise, a 3D table."""
    return {
        "default-2d": stabnoise.TableNoise(stabnoise.default_table(2).values),
        "perlin": stabnoise.PerlinNoise(dim=2),
        "value": stabnoise.builtin_noise("value", dim=2, rng=3, period=64),
        "table-3d": stabnoise.TableNoise(np.random.default_rng(4).uniform(-1, 1, (16, 16, 16))),
    }


SOURCES = _sources()
#: Settings beyond the defaults that move the proofs' cases: offsets inside and outside [m, M], a small
#: ridge gain (the tighter S_b), a weak and a strong ping-pong, negative weights.
SETTINGS = {
    "fbm": [{}, {"weights": [1, -0.5, 0.25, 0.1]}],
    "turbulence": [{}, {"weights": [1, -0.5, 0.25, 0.1], "rotate": True}],
    "ridged": [{}, {"offset": 0.4, "ridge_gain": 0.6}, {"offset": -0.5, "weights": [1, -0.6, 0.3, 0.2]}],
    "billow": [{}, {"weights": [1, -0.5, 0.25, -0.125]}],
    "hybrid": [{}, {"offset": -0.2, "gain": 0.8}, {"offset": 1.5, "weights": [0.5, 1.0, -0.7, 0.4]}],
    "pingpong": [{}, {"strength": 0.3}, {"strength": 3.7, "gain": 0.7}],
    "warp": [{}, {"amplitude": 8.0, "octaves": 2}, {"amplitude": -3.0, "lacunarity": 2.5}],
}


def _options(mode, settings):
    octaves = len(settings.get("weights", ())) or 4
    return {"octaves": octaves, **settings} if mode != "warp" else {"octaves": 3, **settings}


def _check_range(mode, source_name, count, settings_list):
    source = SOURCES[source_name]
    points = np.random.default_rng(11).uniform(-500, 500, (count, source.dim))
    for settings in settings_list:
        noise = _combinator(mode, source, **_options(mode, settings))
        values = noise(points)
        lo, hi = noise.range
        assert np.isfinite(lo) and np.isfinite(hi) and lo <= hi
        assert lo <= values.min() and values.max() <= hi, (settings, noise.range, values.min(), values.max())
        # the bounds are not vacuous: the values spread over a good part of them
        assert values.max() - values.min() > 0.2 * (hi - lo), (settings, noise.range, values.min(), values.max())


@pytest.mark.parametrize("mode", ALL_MODES)
def test_documented_range_holds_on_a_million_points(mode):
    _check_range(mode, "default-2d", 10**6, SETTINGS[mode][:1])


@pytest.mark.parametrize("source_name", list(SOURCES))
@pytest.mark.parametrize("mode", ALL_MODES)
def test_documented_range_holds_for_every_source_and_setting(mode, source_name):
    _check_range(mode, source_name, 2 * 10**4, SETTINGS[mode])


@pytest.mark.slow
@pytest.mark.parametrize("source_name", list(SOURCES))
@pytest.mark.parametrize("mode", ALL_MODES)
def test_documented_range_holds_on_a_million_points_for_every_source_and_setting(mode, source_name):
    _check_range(mode, source_name, 10**6, SETTINGS[mode])


def test_ranges_are_reached_by_constant_sources():
    """Constant tables at the bounds reach the proved bounds of billow and ridged exactly."""
    top = stabnoise.TableNoise(np.ones((8, 8)), bounds=(-1, 1))
    zero = stabnoise.TableNoise(np.zeros((8, 8)), bounds=(-1, 1))
    points = np.random.default_rng(0).uniform(-9, 9, (50, 2))
    billow = MultifractalNoise(top, mode="billow", octaves=4)
    np.testing.assert_allclose(billow(points), billow.range[1])
    np.testing.assert_allclose(MultifractalNoise(zero, mode="billow", octaves=4)(points), billow.range[0])
    ridged = MultifractalNoise(zero, mode="ridged", octaves=4)  # (1 - 0)^2 in every band, weights clamp at 1
    np.testing.assert_allclose(ridged(points), ridged.range[1])
    assert ridged.range == pytest.approx((0.0, 1.875))
    assert MultifractalNoise(zero, mode="ridged", octaves=4, ridge_gain=0.5).range == pytest.approx(
        (0.0, 1 + 0.5 * 0.5 + 0.25 * 0.25 + 0.125 * 0.125)
    )


def test_triangle_bounds_are_exact():
    rng = np.random.default_rng(2)
    for _ in range(500):
        t0 = rng.uniform(-5, 5)
        t1 = t0 + rng.exponential(0.7)
        dense = _triangle(np.linspace(t0, t1, 20001))
        lo, hi = _triangle_bounds(t0, t1)
        assert lo <= dense.min() + 1e-12 and dense.max() - 1e-12 <= hi
        assert dense.min() - lo < 1e-3 and hi - dense.max() < 1e-3


def test_definitions_band_by_band(rng):
    """Each rule on the bands of FractalNoise, written out as Musgrave's and FastNoiseLite's loops."""
    source = stabnoise.TableNoise(rng.uniform(-1, 1, (32, 32)))
    points = rng.uniform(-20, 20, (300, 2))
    plain = FractalNoise(source, octaves=4, gain=0.6)
    bands = [source(points * 2.0**b + plain.offsets[b]) for b in range(4)]
    w = 0.6 ** np.arange(4)
    expected = {"billow": sum(w[b] * (2 * np.abs(bands[b]) - 1) for b in range(4))}
    tri = [1 - np.abs(np.mod(1.5 * (n + 1), 2) - 1) for n in bands]
    expected["pingpong"] = sum(w[b] * (2 * tri[b] - 1) for b in range(4))
    signal = (0.9 - np.abs(bands[0])) ** 2
    ridged = signal.copy()
    for b in range(1, 4):
        weight = np.clip(signal * 1.7, 0, 1)
        signal = weight * (0.9 - np.abs(bands[b])) ** 2
        ridged += w[b] * signal
    expected["ridged"] = ridged
    hybrid = (bands[0] + 0.6) * w[0]
    weight = hybrid.copy()
    for b in range(1, 4):
        weight = np.minimum(weight, 1.0)
        signal = (bands[b] + 0.6) * w[b]
        hybrid += weight * signal
        weight *= signal
    expected["hybrid"] = hybrid
    extra = {
        "ridged": {"offset": 0.9, "ridge_gain": 1.7},
        "hybrid": {"offset": 0.6},
        "pingpong": {"strength": 1.5},
        "billow": {},
    }
    for mode, values in expected.items():
        noise = MultifractalNoise(source, mode=mode, octaves=4, gain=0.6, **extra[mode])
        np.testing.assert_allclose(noise(points), values, atol=1e-13, err_msg=mode)
        assert noise.period == (32, 32)


def _one_sided(noise, points, h):
    """Forward and backward difference quotients along each axis, shape (N, d) each."""
    centre = noise(points)
    forward = np.stack([(noise(points + h * e) - centre) / h for e in np.eye(points.shape[1])], -1)
    backward = np.stack([(centre - noise(points - h * e)) / h for e in np.eye(points.shape[1])], -1)
    return forward, backward


@pytest.mark.parametrize("source_name", ["default-2d", "perlin", "table-3d"])
@pytest.mark.parametrize("mode", ALL_MODES)
def test_gradient_matches_finite_differences_away_from_kinks(mode, source_name, rng):
    source = SOURCES[source_name]
    points = rng.uniform(-60, 60, (400, source.dim))
    for settings in SETTINGS[mode]:
        noise = _combinator(mode, source, **_options(mode, settings))
        h = 1e-6
        forward, backward = _one_sided(noise, points, h)
        smooth = np.all(np.abs(forward - backward) < 1e-3 * (1 + np.abs(forward)), axis=1)  # no kink within h
        assert smooth.mean() > 0.9, (settings, smooth.mean())  # the test compares most points
        central = (forward + backward) / 2
        np.testing.assert_allclose(
            noise.gradient(points)[smooth], central[smooth], atol=5e-5, rtol=1e-4, err_msg=str(settings)
        )


def test_gradient_at_kinks_takes_the_documented_side():
    """Perlin's noise is 0 at lattice points: the kinks of |n| and the ping-pong fold at t = 1 lie there."""
    perlin = stabnoise.PerlinNoise(dim=2)
    points = np.array([[3.0, 7.0], [-4.0, 10.0], [12.0, -2.0]])
    assert np.all(perlin(points) == 0)
    slope = perlin.gradient(points)
    one = {"octaves": 1, "offset_octaves": False}
    billow = MultifractalNoise(perlin, mode="billow", **one)
    np.testing.assert_array_equal(billow.gradient(points), 0.0)  # sign(0) = 0: mean of the two sides
    ridged = MultifractalNoise(perlin, mode="ridged", **one)
    np.testing.assert_array_equal(ridged.gradient(points), 0.0)
    pingpong = MultifractalNoise(perlin, mode="pingpong", strength=1.0, **one)  # t = 1: the falling side
    np.testing.assert_allclose(pingpong.gradient(points), -2.0 * slope)
    rising = MultifractalNoise(perlin, mode="pingpong", strength=2.0, **one)  # t = 2: the rising side
    np.testing.assert_allclose(rising.gradient(points), 4.0 * slope)


@pytest.mark.parametrize("mode", MODES)
def test_grid_equals_points_blocks_and_tiles(mode):
    source = SOURCES["value"]
    noise = _combinator(mode, source, octaves=3)
    assert noise.period == (64, 64)
    axes = [0.25 + np.arange(48) * 0.7, -3 + np.arange(40) * 0.55]
    image = noise.grid((48, 40), spacing=(0.7, 0.55), offset=(0.25, -3))
    points = np.stack(np.meshgrid(*axes, indexing="ij"), -1)
    np.testing.assert_allclose(image, noise(points), atol=1e-12)
    blocks = np.empty_like(image)
    for region, values in noise.grid_blocks((48, 40), chunks=(17, 13), spacing=(0.7, 0.55), offset=(0.25, -3)):
        blocks[region] = values
    np.testing.assert_array_equal(blocks, image)
    whole = noise.grid((32, 33), spacing=2.0)  # one period is 32 samples
    np.testing.assert_allclose(whole[:, 32], whole[:, 0], atol=1e-12)
    assert noise.grid((8, 8), dtype=np.float32).dtype == np.float32


def test_rotated_bands_have_no_period_and_evaluate_point_by_point(rng):
    source = SOURCES["value"]
    noise = MultifractalNoise(source, mode="ridged", octaves=3, rotate=True)
    assert noise.period is None
    points = rng.uniform(-9, 9, (200, 2))
    forward, backward = _one_sided(noise, points, 1e-6)
    smooth = np.all(np.abs(forward - backward) < 1e-3, axis=1)
    np.testing.assert_allclose(noise.gradient(points)[smooth], ((forward + backward) / 2)[smooth], atol=5e-5)
    grid = noise.grid((9, 7), spacing=0.3)
    axes = np.stack(np.meshgrid(np.arange(9) * 0.3, np.arange(7) * 0.3, indexing="ij"), -1)
    np.testing.assert_allclose(grid, noise(axes), atol=1e-12)


def test_bands_are_read_through_band_source(rng):
    """Every rule reads band b through _band_source(b), so per-band sources apply to every mode."""
    sources = [stabnoise.TableNoise(rng.uniform(-1, 1, (16, 16))) for _ in range(3)]

    class PerBand(MultifractalNoise):
        def _band_source(self, b):
            return sources[b]

    points = rng.uniform(-9, 9, (100, 2))
    for mode in MULTIFRACTAL_MODES:
        noise = PerBand(sources[0], mode=mode, octaves=3)
        bands = [sources[b](noise._band_points(points, b)) for b in range(3)]
        expected = noise._combine(iter(bands))
        np.testing.assert_allclose(noise(points), expected, atol=1e-14)
        np.testing.assert_allclose(
            noise.grid((8, 8)),
            noise(np.stack(np.meshgrid(np.arange(8) * 2.0, np.arange(8) * 2.0, indexing="ij"), -1)),
            atol=1e-12,
        )


def test_warp_is_the_source_at_displaced_points(rng):
    source = SOURCES["default-2d"]
    warp = SOURCES["value"]
    noise = DomainWarpNoise(source, warp, amplitude=2.5, octaves=3, lacunarity=2.0, gain=0.5)
    points = rng.uniform(-30, 30, (500, 2))
    field = FractalNoise(warp, octaves=3)
    shifts = warp_shifts(2)
    displaced = points + 2.5 * np.stack([field(points + shifts[k]) for k in range(2)], -1)
    np.testing.assert_allclose(noise(points), source(displaced), atol=1e-14)
    np.testing.assert_allclose(noise.displacement(points), displaced - points, atol=1e-14)
    assert noise.range == source.range
    assert noise.period == (128, 128)  # lcm of 128 and 64
    assert DomainWarpNoise(source, amplitude=0.0)(points) == pytest.approx(source(points), abs=1e-15)
    assert DomainWarpNoise(SOURCES["perlin"], warp, amplitude=1.0).period == (256, 256)
    assert DomainWarpNoise(source, FractalNoise(warp, rotate=True), octaves=1).period is None


def test_warp_components_are_decorrelated():
    """The displacement's d components and the field at the point itself are uncorrelated (10^5 points)."""
    for dim in SUPPORTED_DIMS:
        source = stabnoise.TableNoise(stabnoise.default_table(dim).values)
        noise = DomainWarpNoise(source, octaves=3)
        points = np.random.default_rng(dim).uniform(-1000, 1000, (10**5, dim))
        columns = np.column_stack([noise.displacement(points), noise.field(points)])
        correlation = np.corrcoef(columns.T)
        off = np.abs(correlation[~np.eye(dim + 1, dtype=bool)])
        assert off.max() < 0.03, (dim, correlation)


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda s: MultifractalNoise(s, mode="fbm"), "mode"),
        (lambda s: MultifractalNoise(s, mode="billow", offset=1.0), "offset does not apply to billow"),
        (lambda s: MultifractalNoise(s, mode="hybrid", ridge_gain=1.0), "ridge_gain does not apply to hybrid"),
        (lambda s: MultifractalNoise(s, mode="ridged", strength=1.0), "strength does not apply to ridged"),
        (lambda s: MultifractalNoise(s, mode="ridged", ridge_gain=-1.0), "ridge_gain must be >= 0"),
        (lambda s: MultifractalNoise(s, mode="ridged", offset=float("nan")), "offset must be a finite number"),
        (lambda s: MultifractalNoise(s, mode="pingpong", strength=0.0), "strength must be > 0"),
        (lambda s: MultifractalNoise(s, mode="billow", gain=1e300, octaves=8), "not finite"),
        (lambda s: MultifractalNoise(s, mode="billow", octaves=0), "octaves"),
        (lambda s: DomainWarpNoise(s, amplitude=float("nan")), "amplitude must be a finite number; got nan"),
        (lambda s: DomainWarpNoise(s, amplitude=float("inf")), "amplitude must be a finite number; got inf"),
        (lambda s: DomainWarpNoise(s, amplitude="2"), "amplitude must be a finite number"),
        (lambda s: DomainWarpNoise(s, SOURCES["table-3d"]), "warp must have the dimension of the source (2)"),
        (lambda s: stabnoise.fractal_noise("wibble", s), "mode"),
        (lambda s: stabnoise.fractal_noise("warp", s, offset=1.0), "offset does not apply to warp (it takes amplitude"),
        (lambda s: stabnoise.fractal_noise("fbm", s, strength=2.0), "strength does not apply to fbm"),
    ],
)
def test_bad_input_is_refused_naming_the_parameter(make, message):
    with pytest.raises((InputError, TypeError), match=None) as error:
        make(SOURCES["value"])
    assert message in str(error.value)


def test_source_must_be_a_noise():
    with pytest.raises(TypeError, match="source must be a stabnoise noise"):
        DomainWarpNoise(np.zeros((4, 4)))
    with pytest.raises(TypeError, match="source must be a stabnoise noise"):
        MultifractalNoise("table")


def test_functions_and_names(rng):
    source = SOURCES["default-2d"]
    points = rng.uniform(-9, 9, (20, 2))
    for function, mode in (
        (stabnoise.ridged_multifractal, "ridged"),
        (stabnoise.billow, "billow"),
        (stabnoise.hybrid_multifractal, "hybrid"),
        (stabnoise.pingpong, "pingpong"),
    ):
        np.testing.assert_array_equal(
            function(source, points, octaves=3), MultifractalNoise(source, mode=mode, octaves=3)(points)
        )
    np.testing.assert_array_equal(
        stabnoise.domain_warp(source, points, amplitude=2.0), DomainWarpNoise(source, amplitude=2.0)(points)
    )
    assert set(MODES) <= set(stabnoise.noise.FRACTAL_MODES)
    noise = MultifractalNoise(source, mode="ridged")
    assert noise.mode == "ridged" and noise.offset == 1.0 and noise.ridge_gain == 2.0 and noise.strength is None
    with pytest.raises(AttributeError, match="immutable"):
        noise.offset = 3


@pytest.mark.parametrize(
    ("make", "message"),
    [
        # Python's float power raised OverflowError for these (the range's (c - |n|)^2)
        (lambda s: MultifractalNoise(s, offset=1e308), r"offset must be at most 8.79609e\+12 \(in magnitude 2\*\*42"),
        (lambda s: MultifractalNoise(s, offset=1e155), r"offset must be at most"),
        (lambda s: MultifractalNoise(s, offset=-1e155), r"offset must be >= -8.79609e\+12"),
        # math.ceil of an infinite fold count: "cannot convert float infinity to integer"
        (lambda s: MultifractalNoise(s, mode="pingpong", strength=1e308), r"strength must be at most 2.19902e\+12"),
        # accepted before, and every value was the same meaningless number
        (lambda s: MultifractalNoise(s, mode="pingpong", strength=1e300), r"strength must be at most"),
        (lambda s: MultifractalNoise(s, mode="hybrid", offset=1e200), r"offset must be at most"),
        (lambda s: DomainWarpNoise(s, amplitude=1e14), r"amplitude must be at most 2.2\d+e\+12 \(in magnitude 2\*\*42"),
        (lambda s: DomainWarpNoise(s, amplitude=-1e14), r"amplitude must be >= -2.2"),
        (lambda s: MultifractalNoise(s, ridge_gain=1e308), r"ridge_gain must be at most 1e\+100"),
    ],
)
def test_parameters_beyond_where_float64_resolves_them(make, message):
    """Offsets, strengths, gains and amplitudes beyond 2**42 resolved units are refused with their limit."""
    with pytest.raises(InputError, match=message):
        make(SOURCES["default-2d"])


@pytest.mark.parametrize(
    "make",
    [
        lambda s: MultifractalNoise(s, offset=8e12),
        lambda s: MultifractalNoise(s, mode="hybrid", offset=-8e12),
        lambda s: MultifractalNoise(s, mode="pingpong", strength=2e12),
        lambda s: MultifractalNoise(s, ridge_gain=1e99),
        lambda s: MultifractalNoise(s, offset=-8e12, ridge_gain=1e70),
        lambda s: DomainWarpNoise(s, amplitude=2e12, octaves=2),
    ],
)
def test_parameters_just_inside_their_range_give_finite_values_in_range(make, rng):
    noise = make(SOURCES["default-2d"])
    points = rng.uniform(-50, 50, (200, 2))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        values, gradients = noise(points), noise.gradient(points)
    assert np.all(np.isfinite(values)) and np.all(np.isfinite(gradients))
    lo, hi = noise.range
    assert lo <= values.min() and values.max() <= hi
