"""fBm and turbulence over any noise source."""

import numpy as np
import pytest

import stabnoise
from stabnoise.noise.fractal import MAX_OCTAVES, FractalNoise, octave_rotations


def _finite_difference(noise, points, h=1e-6):
    return np.stack([(noise(points + h * e) - noise(points - h * e)) / (2 * h) for e in np.eye(points.shape[1])], -1)


@pytest.fixture
def source(rng):
    return stabnoise.TableNoise(rng.uniform(-1, 1, (32, 32)))


def test_fbm_is_the_weighted_band_sum(source, rng):
    points = rng.uniform(-20, 20, (200, 2))
    fractal = FractalNoise(source, octaves=3, lacunarity=2.0, gain=0.5)
    expected = sum(0.5**b * source(points * 2.0**b + fractal.offsets[b]) for b in range(3))
    np.testing.assert_allclose(stabnoise.fbm(source, points, octaves=3), expected, atol=1e-13)
    turb = sum(0.5**b * np.abs(source(points * 2.0**b + fractal.offsets[b])) for b in range(3))
    np.testing.assert_allclose(stabnoise.turbulence(source, points, octaves=3), turb, atol=1e-13)


@pytest.mark.parametrize("mode", ["fbm", "turbulence"])
@pytest.mark.parametrize("rotate", [False, True])
def test_gradient_matches_finite_differences(mode, rotate, rng):
    source = stabnoise.TableNoise(rng.uniform(-1, 1, (16, 16, 16)))
    fractal = FractalNoise(source, mode=mode, octaves=4, lacunarity=1.9, gain=0.6, rotate=rotate)
    points = rng.uniform(-10, 10, (200, 3))
    np.testing.assert_allclose(fractal.gradient(points), _finite_difference(fractal, points), atol=2e-5)


def test_rotations_are_orthonormal():
    for dim in (2, 3):
        r = octave_rotations(5, dim)
        np.testing.assert_allclose(r @ np.transpose(r, (0, 2, 1)), np.tile(np.eye(dim), (5, 1, 1)), atol=1e-14)
        np.testing.assert_allclose(np.linalg.det(r), 1.0)


@pytest.mark.parametrize("mode", ["fbm", "turbulence"])
def test_grid_equals_points_and_tiles(mode, source):
    fractal = FractalNoise(source, mode=mode, octaves=4)
    image = fractal.grid((64, 64))
    assert fractal.period == (32, 32)
    axes = [np.arange(64) * 0.5] * 2
    points = np.stack(np.meshgrid(*axes, indexing="ij"), -1)
    np.testing.assert_allclose(image, fractal(points), atol=1e-12)
    past = fractal.grid((64, 65), spacing=0.5)
    np.testing.assert_allclose(past[:, 64], image[:, 0], atol=1e-12)


def test_range_holds_and_is_documented(rng):
    source = stabnoise.TableNoise(rng.uniform(-1, 1, (16, 16)), bounds=(-1, 1))
    fbm = FractalNoise(source, octaves=5, gain=0.5)
    assert fbm.range == pytest.approx((-1.9375, 1.9375))
    turb = FractalNoise(source, mode="turbulence", octaves=5, weights=[1, -0.5, 0.25, 0.1, 0.1])
    values = turb(rng.uniform(0, 16, (50000, 2)))
    assert turb.range[0] <= values.min() and values.max() <= turb.range[1]
    assert turb.range == pytest.approx((-0.5, 1.45))


def test_fbm_variance_matches_band_sum():
    """Var(fBm) = σ² Σ w_b² for band-limited bands (Cook & DeRose eq. 9), within sampling error.

    Wavelet noise, 4 octaves, gain 0.5: estimated from 2·10⁵ samples of a 64² tile period; the bands are
    nearly uncorrelated, so a 5% tolerance covers sampling error and residual correlation.
    """
    source = stabnoise.WaveletNoise((64, 64), rng=11)
    fractal = FractalNoise(source, octaves=4, gain=0.5)
    values = fractal.grid((512, 512))
    expected = source.variance * np.sum(0.25 ** np.arange(4))
    assert values.var() == pytest.approx(expected, rel=0.05)
    normalized = FractalNoise(source, octaves=4, gain=0.5, normalize=True).grid((512, 512))
    assert normalized.var() == pytest.approx(1.0, rel=0.05)


def test_float32_is_kept(source, rng):
    points = rng.uniform(-5, 5, (100, 2)).astype(np.float32)
    assert stabnoise.fbm(source, points, octaves=3).dtype == np.float32


def test_non_integer_lacunarity_or_rotation_is_not_periodic(source):
    assert FractalNoise(source, lacunarity=2.5).period is None
    assert FractalNoise(source, rotate=True).period is None
    assert FractalNoise(source, rotate=True).grid((8, 8)).shape == (8, 8)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"octaves": 0}, "octaves must be a whole number from 1"),
        ({"octaves": MAX_OCTAVES + 1}, "octaves must be a whole number from 1"),
        ({"octaves": 2.5}, "octaves must be a whole number"),
        ({"gain": 1e100}, "output range .* is not finite"),
        ({"lacunarity": 0.0}, "lacunarity must be > 0"),
        ({"lacunarity": np.nan}, "lacunarity must be a finite"),
        ({"gain": np.inf}, "gain must be a finite"),
        ({"octaves": 3, "weights": [1, 2]}, "weights must be 3 finite"),
        ({"mode": "ridged"}, "mode must be one of"),
        ({"normalize": True, "variance": -1.0}, "variance must be > 0"),
    ],
)
def test_bad_options_raise(kwargs, match, source):
    with pytest.raises(stabnoise.InputError, match=match):
        FractalNoise(source, **kwargs)


def test_bad_source_and_missing_variance():
    with pytest.raises(TypeError, match="source must be a stabnoise noise"):
        stabnoise.fbm(np.zeros(4), np.zeros((1, 1)))
    with pytest.raises(stabnoise.InputError, match="normalize needs"):
        FractalNoise(stabnoise.PerlinNoise(), normalize=True)


def test_fractal_noise_is_immutable(source):
    """Settings cannot change after construction, so the range derived from them cannot go stale."""
    fractal = FractalNoise(source, octaves=3)
    for name, value in (("octaves", 5), ("gain", 0.9), ("range", (0, 1)), ("dim", 3)):
        with pytest.raises(AttributeError, match="immutable"):
            setattr(fractal, name, value)
    with pytest.raises(ValueError, match="read-only"):
        fractal.weights[0] = 10.0
    assert fractal.range == FractalNoise(source, octaves=3).range
