"""Where and how a noise is sampled: seeds, random origins, 2D slices, tiles and whole periods."""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np

from .. import spectrum as _spectrum
from .._validation import InputError, as_generator, check_count, check_seed, describe
from ..noise.base import Noise
from ._settings import APERIODIC_OFFSET_SPAN, DEFAULT_SPACING, DEFAULT_TILE_SIZE, DEFAULT_TILES, EXACT_PERIOD_SAMPLES
from ._types import NoiseFactory, Seed


def _noise_dim(noise: object) -> int:
    if not isinstance(noise, Noise):
        raise TypeError(f"noise analysis needs a stabnoise noise (a Noise); got {describe(noise)}")
    if noise.dim not in (2, 3, 4):
        raise InputError(
            f"noise analysis needs a 2D, 3D or 4D noise (3D and 4D noise are analysed on 2D slices); "
            f"got dim={noise.dim!r}"
        )
    return noise.dim


def root_seed(rng: Seed) -> int:
    """The integer every sample is derived from: a seed as given, else one drawn from `rng`."""
    if isinstance(rng, (int, np.integer)) and not isinstance(rng, bool):
        return check_seed(rng)
    return int(as_generator(rng).integers(2**63))


def _offset(noise: Noise, rng: np.random.Generator) -> np.ndarray:
    """A random sampling origin: anywhere in the period, or far out in an aperiodic noise."""
    dim = noise.dim
    span = (
        np.asarray(noise.period, dtype=np.float64) if noise.period is not None else np.full(dim, APERIODIC_OFFSET_SPAN)
    )
    return rng.uniform(0.0, 1.0, dim) * np.broadcast_to(span, (dim,))


def _grid_slice(noise: Noise, size: int, spacing: float, offset: Iterable[float]) -> np.ndarray:
    """A size × size grid of samples in the plane of the first two axes (the others fixed at `offset`)."""
    dim = noise.dim
    shape = (size, size) + (1,) * (dim - 2)
    values = noise.grid(shape, spacing=(spacing,) * dim, offset=tuple(float(o) for o in offset))
    return np.asarray(values, dtype=np.float64).reshape(size, size)


def sample_tiles(
    make_noise: NoiseFactory,
    *,
    tiles: int = DEFAULT_TILES,
    size: int = DEFAULT_TILE_SIZE,
    spacing: float = DEFAULT_SPACING,
    rng: Seed = 0,
) -> np.ndarray:
    """Sample `tiles` independent square tiles of a noise.

    Parameters
    ----------
    make_noise : callable ``rng -> Noise``
        Builds the noise for a seed. Tile ``t`` uses its own seed (spawned from `rng`) and a random
        origin, so a seeded noise gives independent tiles; a noise that ignores the seed (one fixed
        table) gives tiles at independent random places of its period.
    tiles, size : int
        Number of tiles and samples per side.
    spacing : float
        Units between samples.
    rng : {int, None, numpy.random.Generator}
        Seeds the tile seeds and origins: the same seed gives the same samples (default 0).

    Returns
    -------
    (tiles, size, size) ndarray of float64
    """
    tiles = check_count(tiles, name="tiles")
    size = check_count(size, name="size", minimum=_spectrum.MIN_TILE_SIZE)
    children = np.random.SeedSequence(root_seed(rng)).spawn(tiles)
    out = np.empty((tiles, size, size))
    for index, child in enumerate(children):
        tile_seed = int(child.generate_state(1)[0])
        noise = make_noise(tile_seed)
        _noise_dim(noise)
        out[index] = _grid_slice(noise, size, spacing, _offset(noise, np.random.default_rng(child)))
    return out


def _whole_period(noise: Noise, limit: int, step: float = 1.0) -> int | None:
    """Samples per side of one whole period of the first two axes at `step` units, if square and within `limit`."""
    period = noise.period
    if period is None or float(period[0]) != float(period[1]):
        return None
    samples = float(period[0]) / step
    side = int(round(samples))
    if side < _spectrum.MIN_TILE_SIZE or abs(samples - side) > 1e-9 * samples or side * side > limit:
        return None
    return side


def _exact_tile(noise: Noise, spacing: float, rng: np.random.Generator) -> np.ndarray | None:
    """One whole period of the first two axes at `spacing`, from a random origin; None when unaffordable."""
    side = _whole_period(noise, EXACT_PERIOD_SAMPLES, spacing)
    if side is None:
        return None
    return _grid_slice(noise, side, spacing, _offset(noise, rng))[None]
