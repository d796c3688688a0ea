"""Noise kinds behind one interface (:class:`Noise`): table noise, value, wavelet and gradient noise, fractals.

- :mod:`~stabnoise.noise.base` — the :class:`Noise` interface and the checks of points and grids;
- :mod:`~stabnoise.noise.bspline` — B-spline table noise (the paper's) and value noise, with the
  plain-numpy reference kernels; :mod:`~stabnoise.noise._kernels` holds the compiled fast paths;
- :mod:`~stabnoise.noise.wavelet` — Cook & DeRose's wavelet noise;
- :mod:`~stabnoise.noise.perlin` — Perlin's gradient noise and gradient noise fed by tables;
- :mod:`~stabnoise.noise.cellular` — cellular (Worley) noise with feature points placed by a table,
  with its numpy reference kernel (the compiled one is ``_ccellular.c``);
- :mod:`~stabnoise.noise.fractal` — fBm and turbulence over any of them;
- :mod:`~stabnoise.noise.multifractal` — ridged and hybrid multifractals, billow and ping-pong;
- :mod:`~stabnoise.noise.warp` — domain warp, a noise displaced by a vector noise;
- :mod:`~stabnoise.noise.loop` — looping animation: time on a closed circle through a noise's last two axes;
- :mod:`~stabnoise.noise.registry` — the kinds by name, for the command line and comparisons.
"""

from .base import Noise
from .bspline import TableNoise, ValueNoise
from .cellular import CellularNoise
from .fractal import FractalNoise, fbm, turbulence
from .loop import LoopNoise
from .multifractal import MultifractalNoise, billow, hybrid_multifractal, pingpong, ridged_multifractal
from .perlin import PerlinNoise, TableGradientNoise
from .registry import FRACTAL_MODES, KINDS, TABLE_KINDS, builtin_noise, fractal_noise, make_noise, table_noise
from .warp import DomainWarpNoise, domain_warp
from .wavelet import WaveletNoise

__all__ = [
    "FRACTAL_MODES",
    "KINDS",
    "TABLE_KINDS",
    "CellularNoise",
    "DomainWarpNoise",
    "FractalNoise",
    "LoopNoise",
    "MultifractalNoise",
    "Noise",
    "PerlinNoise",
    "TableGradientNoise",
    "TableNoise",
    "ValueNoise",
    "WaveletNoise",
    "billow",
    "builtin_noise",
    "domain_warp",
    "fbm",
    "fractal_noise",
    "hybrid_multifractal",
    "make_noise",
    "pingpong",
    "ridged_multifractal",
    "table_noise",
    "turbulence",
]
