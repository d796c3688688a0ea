"""Perlin's improved and classic noise, and gradient noise on tables."""

import math

import numpy as np
import pytest

import stabnoise
from stabnoise.noise.perlin import FADES, PERLIN_PERMUTATION, gradient_noise_bound, improved_gradients


def _finite_difference(noise, points, h=1e-6):
    return np.stack([(noise(points + h * e) - noise(points - h * e)) / (2 * h) for e in np.eye(points.shape[1])], -1)


def test_improved_noise_reference_values():
    """Outputs of Perlin's reference Java ImprovedNoise, to 1e-12.

    K. Perlin, "Improving noise", SIGGRAPH 2002; code at https://mrl.cs.nyu.edu/~perlin/noise/.
    """
    noise = stabnoise.PerlinNoise(dim=3)
    assert float(noise([3.14, 42, 7])) == pytest.approx(0.13691995878400012, abs=1e-12)
    assert float(noise([-4.20, 10, 6])) == pytest.approx(0.14208000000000043, abs=1e-12)


def test_quintic_fade_reference_value():
    """Perlin's fade(0.75) = 0.896484375 (Perlin's reference Java code, ImprovedNoise.fade)."""
    assert FADES["quintic"](0.75)[0] == 0.896484375


def test_perlin_permutation_is_a_permutation():
    assert sorted(PERLIN_PERMUTATION.tolist()) == list(range(256))
    assert PERLIN_PERMUTATION[:6].tolist() == [151, 160, 137, 91, 90, 15]


def test_improved_gradients_are_the_cube_edges():
    g = improved_gradients()
    assert np.all(np.sum(np.abs(g), axis=1) == 2) and np.all(np.count_nonzero(g, axis=1) == 2)
    assert len({tuple(row) for row in g}) == 12  # 12 edges, 4 repeated to pad to 16


@pytest.mark.parametrize("kind", ["improved", "classic"])
@pytest.mark.parametrize("dim", [1, 2, 3])
def test_zero_at_lattice_points_and_periodic(kind, dim, rng):
    noise = stabnoise.PerlinNoise(rng=5, kind=kind, dim=dim)
    lattice = rng.integers(-600, 600, (300, dim)).astype(float)
    np.testing.assert_allclose(noise(lattice), 0.0, atol=1e-15)
    points = rng.uniform(-300, 300, (500, dim))
    np.testing.assert_allclose(noise(points + 256.0), noise(points), atol=1e-10)
    assert noise.period == (256,) * dim


@pytest.mark.parametrize("kind", ["improved", "classic"])
@pytest.mark.parametrize("dim", [1, 2, 3])
def test_gradient_matches_finite_differences(kind, dim, rng):
    noise = stabnoise.PerlinNoise(kind=kind, dim=dim)
    points = rng.uniform(-50, 50, (300, dim))
    np.testing.assert_allclose(noise.gradient(points), _finite_difference(noise, points), atol=1e-6)


@pytest.mark.parametrize("kind", ["improved", "classic"])
@pytest.mark.parametrize("dim", [1, 2, 3])
def test_range_bound_holds(kind, dim, rng):
    noise = stabnoise.PerlinNoise(rng=1, kind=kind, dim=dim)
    values = noise(rng.uniform(0, 256, (200000, dim)))
    lo, hi = noise.range
    assert lo <= values.min() and values.max() <= hi
    assert values.max() > 0.5 * hi  # the bound is not absurdly loose


def test_improved_lower_dimensions_are_slices_of_3d(rng):
    full = stabnoise.PerlinNoise(dim=3)
    for dim in (1, 2):
        points = rng.uniform(-20, 20, (200, dim))
        padded = np.concatenate([points, np.zeros((200, 3 - dim))], axis=1)
        np.testing.assert_allclose(stabnoise.PerlinNoise(dim=dim)(points), full(padded), atol=1e-15)


def test_classic_gradients_are_unit_vectors():
    noise = stabnoise.PerlinNoise(kind="classic", dim=3)
    np.testing.assert_allclose(np.linalg.norm(noise._table, axis=1), 1.0)
    assert noise.range == pytest.approx((-math.sqrt(3) / 2, math.sqrt(3) / 2))


def test_fade_bound_lemmas():
    """The two inequalities behind gradient_noise_bound, for both fades on a fine grid of [0, 1]."""
    f = np.linspace(0, 1, 100001)
    for fade in FADES.values():
        F, _ = fade(f)
        assert np.all(f + F * (1 - 2 * f) <= 0.5 + 1e-15)
        assert np.all(f * f + F * (1 - 2 * f) <= 0.25 + 1e-15)


def test_seed_changes_permutation_and_is_deterministic(rng):
    points = rng.uniform(-10, 10, (100, 3))
    a, b = stabnoise.PerlinNoise(dim=3, rng=3)(points), stabnoise.PerlinNoise(dim=3, rng=3)(points)
    assert a.tobytes() == b.tobytes()
    assert not np.allclose(a, stabnoise.PerlinNoise(dim=3, rng=4)(points))


@pytest.mark.parametrize("dim", [1, 2, 3])
@pytest.mark.parametrize("fade", ["quintic", "cubic"])
def test_table_gradient_noise(dim, fade, rng):
    shape = (8, 6, 4)[:dim]
    tables = [rng.uniform(-1, 1, shape) for _ in range(dim)]
    noise = stabnoise.TableGradientNoise(tables, fade=fade)
    points = rng.uniform(-30, 30, (400, dim))
    np.testing.assert_allclose(noise.gradient(points), _finite_difference(noise, points), atol=1e-6)
    # Zero at lattice points, the lattice gradient there is the table's gradient (Perlin's property).
    lattice = rng.integers(-20, 20, (50, dim))
    np.testing.assert_allclose(noise(lattice.astype(float)), 0.0, atol=1e-15)
    index = tuple((lattice[:, k] % shape[k]) for k in range(dim))
    np.testing.assert_allclose(
        noise.gradient(lattice.astype(float)), np.stack([t[index] for t in tables], -1), atol=1e-12
    )
    # Periodic with the tables' shape; range bound holds.
    np.testing.assert_allclose(noise(points + np.array(shape)), noise(points), atol=1e-10)
    values = noise(rng.uniform(0, 8, (50000, dim)))
    assert noise.range[0] <= values.min() and values.max() <= noise.range[1]


def test_table_gradient_noise_from_angles(rng):
    table = rng.uniform(-1, 1, (16, 16))
    noise = stabnoise.TableGradientNoise.from_angles(table, bounds=(-1, 1))
    np.testing.assert_allclose(np.linalg.norm(noise.gradients, axis=-1), 1.0)
    assert noise.range == pytest.approx((-math.sqrt(2) / 2, math.sqrt(2) / 2))
    assert gradient_noise_bound(noise.gradients, 2) == pytest.approx(math.sqrt(2) / 2)


def test_grid_of_gradient_noise_equals_points(rng):
    noise = stabnoise.PerlinNoise(dim=2)
    image = noise.grid((16, 8), spacing=0.3, offset=(1.0, -2.0))
    np.testing.assert_allclose(image[3, 5], noise([1.0 + 3 * 0.3, -2.0 + 5 * 0.3]), atol=1e-15)


def test_bad_input():
    with pytest.raises(stabnoise.InputError, match="kind must be one of"):
        stabnoise.PerlinNoise(kind="simplex")
    with pytest.raises(stabnoise.InputError, match="dim must be"):
        stabnoise.PerlinNoise(dim=4)
    with pytest.raises(stabnoise.InputError, match="d tables of one shape"):
        stabnoise.TableGradientNoise([np.zeros((4, 4)), np.zeros((4, 5))])
    with pytest.raises(stabnoise.InputError, match="NaN"):
        stabnoise.TableGradientNoise([np.array([0.0, np.nan])])
    with pytest.raises(stabnoise.InputError, match="fade must be one of"):
        stabnoise.TableGradientNoise([np.zeros(4)], fade="linear")
    with pytest.raises(stabnoise.InputError, match="NaN or infinite"):
        stabnoise.PerlinNoise(dim=3)([[np.nan, 0, 0]])
