"""Types of the analysis's parameters: a noise for a seed, a seed, a pair of bounds, a table."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from ..noise.base import Noise

#: Builds the noise for a seed (``seed -> Noise``).
NoiseFactory = Callable[[int], Noise]
#: An integer seed, a SeedSequence or a Generator to draw one from, or None for a fresh one.
Seed = int | np.integer | np.random.SeedSequence | np.random.Generator | None
#: Two floats, ``(low, high)``: value bounds or an octave of frequencies.
Pair = tuple[float, float]
#: A table: an array, or an object with ``.table`` and ``.bounds`` (a stabilization result, a loaded table).
TableLike = Any
