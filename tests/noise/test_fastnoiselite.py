"""FastNoiseLite's OpenSimplex2 and Perlin as noise kinds: the interface, the range, and the missing extra."""

import subprocess
import sys

import numpy as np
import pytest

import stabnoise
from stabnoise.noise.fastnoiselite import FastNoiseLiteNoise
from stabnoise.noise.registry import KINDS, builtin_noise

pytest.importorskip("pyfastnoiselite")


@pytest.mark.parametrize("kind", ["opensimplex2", "fnl-perlin"])
@pytest.mark.parametrize("dim", [2, 3])
def test_kind_follows_the_noise_interface(kind, dim):
    noise = builtin_noise(kind, dim=dim, rng=7)
    assert isinstance(noise, stabnoise.Noise) and noise.dim == dim and noise.period is None
    points = np.random.default_rng(1).uniform(-50, 50, (5, 7, dim))
    values = noise(points)
    assert values.shape == (5, 7) and values.dtype == np.float64
    assert noise.grid((16,) * dim, spacing=0.25).shape == (16,) * dim
    # same seed, same bytes; another seed, other values
    assert builtin_noise(kind, dim=dim, rng=7)(points).tobytes() == values.tobytes()
    assert not np.array_equal(builtin_noise(kind, dim=dim, rng=8)(points), values)
    assert builtin_noise(kind, dim=dim).seed == 1337  # no rng: FastNoiseLite's own default seed, every time


@pytest.mark.parametrize("kind", ["opensimplex2", "fnl-perlin"])
@pytest.mark.parametrize("dim", [2, 3])
def test_values_stay_in_the_documented_range(kind, dim):
    """FastNoiseLite documents [-1, 1]; a million random points never leave it and use most of it."""
    noise = builtin_noise(kind, dim=dim, rng=3)
    values = noise(np.random.default_rng(2).uniform(-1000, 1000, (10**6, dim)))
    lo, hi = noise.range
    assert (lo, hi) == (-1.0, 1.0)
    assert lo <= values.min() and values.max() <= hi
    assert values.max() - values.min() > 1.5  # measured: 1.7 to 2.0 of the 2 allowed


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        ({"kind": "simplex"}, "kind must be one of"),
        ({"dim": 1}, "dim must be 2 or 3"),
        ({"dim": True}, "dim must be 2 or 3"),
    ],
)
def test_bad_arguments_are_refused_in_one_line(arguments, message):
    with pytest.raises(stabnoise.InputError, match=message) as error:
        FastNoiseLiteNoise(**arguments)
    assert "\n" not in str(error.value)


def test_far_points_and_gradients_are_refused():
    noise = builtin_noise("opensimplex2", rng=0)
    with pytest.raises(stabnoise.InputError, match="float32"):
        noise([[2.0**25, 0.0]])
    with pytest.raises(NotImplementedError, match="no analytic gradient"):
        noise.gradient([[0.5, 0.5]])


def test_missing_package_is_refused_naming_the_extra(monkeypatch):
    monkeypatch.setitem(sys.modules, "pyfastnoiselite", None)  # import pyfastnoiselite now raises ImportError
    for kind in ("opensimplex2", "fnl-perlin"):
        with pytest.raises(stabnoise.InputError, match=r'pip install "stabnoise\[peers\]"') as error:
            builtin_noise(kind, rng=0)
        assert "\n" not in str(error.value)
    assert builtin_noise("perlin", rng=0).dim == 2  # the other kinds do not need it


def test_registry_does_not_import_the_package():
    code = "import sys, stabnoise.noise.registry as r; print('pyfastnoiselite' in sys.modules)"
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert result.stdout.strip() == "False"
    assert {"opensimplex2", "fnl-perlin"} <= set(KINDS)
