"""Types of the analysis's parameters: a noise for a seed, a seed, a pair of bounds, a table."""

from __future__ import annotations

from collections.abc import Callable

from ..noise.base import Noise, Seed, TableLike

__all__ = ["NoiseFactory", "Pair", "Seed", "TableLike"]

#: Builds the noise for a seed (``seed -> Noise``).
NoiseFactory = Callable[[int], Noise]
#: Two floats, ``(low, high)``: value bounds or an octave of frequencies.
Pair = tuple[float, float]
