"""FastNoiseLite's OpenSimplex2 and Perlin noise behind the :class:`~stabnoise.noise.base.Noise` interface.

These are the noises users pick instead of ours (OpenSimplex2 above all, for its isotropy), wrapped so
that ``stabnoise analyze`` can measure them with exactly the same code as our own kinds. They come from
the optional package ``pyfastnoiselite`` (``pip install "stabnoise[peers]"``), imported only when such a
noise is made.

FastNoiseLite evaluates in float32 and documents its output range as [-1, 1]; its frequency is set to 1
so that one lattice cell is one unit, as for our kinds. It has no period and no analytic gradient.

References
----------
.. [1] J. Peck (Auburns), "FastNoiseLite", https://github.com/Auburn/FastNoiseLite (MIT licence).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .._validation import InputError, as_generator, check_choice, import_optional
from .base import Noise, Seed

__all__ = [
    "DEFAULT_SEED",
    "EXTRA",
    "FASTNOISELITE_KINDS",
    "MAX_FASTNOISELITE_COORDINATE",
    "FastNoiseLiteNoise",
    "available",
]

#: The optional extra that installs ``pyfastnoiselite``.
EXTRA = "peers"
#: Our kind name → FastNoiseLite's noise type name.
FASTNOISELITE_KINDS = {"opensimplex2": "NoiseType_OpenSimplex2", "fnl-perlin": "NoiseType_Perlin"}
#: FastNoiseLite's own default seed, kept when no `rng` is given.
DEFAULT_SEED = 1337
#: FastNoiseLite takes float32 coordinates: beyond 2**24 a float32 no longer resolves one unit.
MAX_FASTNOISELITE_COORDINATE = 2.0**24


def available() -> bool:
    """Whether ``pyfastnoiselite`` can be imported (without importing it)."""
    import importlib.util

    try:
        return importlib.util.find_spec("pyfastnoiselite") is not None
    except ValueError:  # a module hidden as None in sys.modules
        return False


def _module() -> Any:
    return import_optional(
        "pyfastnoiselite.pyfastnoiselite",
        f'FastNoiseLite noise needs the optional package pyfastnoiselite: pip install "stabnoise[{EXTRA}]"',
        error=InputError,
    )


class FastNoiseLiteNoise(Noise):
    """FastNoiseLite's single-octave OpenSimplex2 or Perlin noise, one lattice cell per unit.

    Parameters
    ----------
    kind : {'opensimplex2', 'fnl-perlin'}
        The FastNoiseLite noise type.
    dim : {2, 3}
    rng : {None, int, numpy.random.Generator}
        Draws FastNoiseLite's 32-bit seed (the same `rng` seed gives the same noise); None keeps
        FastNoiseLite's own default seed, :data:`DEFAULT_SEED`, as Perlin's kinds keep Perlin's permutation.

    Notes
    -----
    :attr:`range` is FastNoiseLite's documented [-1, 1]; :attr:`period` is None. Points farther than
    :data:`MAX_FASTNOISELITE_COORDINATE` from the origin are refused, because FastNoiseLite rounds them to
    float32. :meth:`gradient` is not available.
    """

    def __init__(self, kind: str = "opensimplex2", *, dim: int = 2, rng: Seed = None) -> None:
        kind = check_choice(kind, tuple(FASTNOISELITE_KINDS), name="kind")
        if isinstance(dim, bool) or dim not in (2, 3):
            raise InputError(f"dim must be 2 or 3 for FastNoiseLite noise; got {dim!r}")
        module = _module()
        seed = DEFAULT_SEED if rng is None else int(as_generator(rng).integers(-(2**31), 2**31))
        generator = module.FastNoiseLite(seed)
        generator.noise_type = getattr(module.NoiseType, FASTNOISELITE_KINDS[kind])
        generator.frequency = 1.0
        self._kind, self._seed, self._generator = kind, seed, generator
        self._dim, self._range, self._period = dim, (-1.0, 1.0), None

    kind = property(lambda self: self._kind, doc="The FastNoiseLite noise type, by our kind name.")
    seed = property(lambda self: self._seed, doc="FastNoiseLite's 32-bit seed.")
    grid_dtype = np.dtype(np.float32)

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self._kind!r}, dim={self._dim}, seed={self._seed})"

    def _evaluate(self, flat: np.ndarray) -> np.ndarray:
        if flat.size and float(np.max(np.abs(flat))) > MAX_FASTNOISELITE_COORDINATE:
            raise InputError(
                f"points reach {float(np.max(np.abs(flat))):.3g}; FastNoiseLite noise takes coordinates up to "
                f"{MAX_FASTNOISELITE_COORDINATE:.3g} (it computes in float32)"
            )
        coords = np.ascontiguousarray(flat.T, dtype=np.float32)
        return np.asarray(self._generator.gen_from_coords(coords), dtype=np.float32)

    def _gradient(self, flat: np.ndarray) -> np.ndarray:
        raise NotImplementedError("FastNoiseLite noise has no analytic gradient")
