"""stabnoise: stabilized random-number tables and the procedural noise built on them.

A Perlin-style noise interpolates a table of random numbers. stabnoise measures such tables with the
three terms of Yoon & Lee's "Stabilized Noise" (Eurographics 2007) — uniformity (CS), periodicity (AC)
and band limitation (BL) — and optimizes them.

Data flows one way: ``filters`` → ``measures`` → ``stabilize`` → ``noise`` → ``spectrum``/``analysis``/
``report``/``figures`` and ``io`` (files and exports); ``defaults`` serves the shipped tables.
"""

from ._validation import DEFAULT_BOUNDS, InputError
from ._version import __version__
from .analysis import NoiseAnalysis, TableAnalysis, analyze_fields, analyze_noise, analyze_table
from .defaults import default_table
from .io.export import EXPORT_FORMATS, export_table
from .filters import band_limit_projection, down_up, downsample, upsample
from .measures import Measures, ac, autocorrelation, bl, chi_squared, cs, measure
from .noise import (
    FractalNoise,
    Noise,
    PerlinNoise,
    TableGradientNoise,
    TableNoise,
    ValueNoise,
    WaveletNoise,
    fbm,
    make_noise,
    turbulence,
)
from .report import Comparison, compare, write_report
from .spectrum import PowerSpectrum, power_spectrum, radial_profile
from .stabilize import PRESETS, Iterate, StabilizationResult, stabilize

__all__ = [
    "Comparison",
    "DEFAULT_BOUNDS",
    "EXPORT_FORMATS",
    "FractalNoise",
    "InputError",
    "Iterate",
    "Measures",
    "Noise",
    "NoiseAnalysis",
    "PRESETS",
    "PerlinNoise",
    "PowerSpectrum",
    "StabilizationResult",
    "TableAnalysis",
    "TableGradientNoise",
    "TableNoise",
    "ValueNoise",
    "WaveletNoise",
    "__version__",
    "ac",
    "analyze_fields",
    "analyze_noise",
    "analyze_table",
    "autocorrelation",
    "band_limit_projection",
    "bl",
    "chi_squared",
    "compare",
    "cs",
    "default_table",
    "down_up",
    "downsample",
    "export_table",
    "fbm",
    "make_noise",
    "measure",
    "power_spectrum",
    "radial_profile",
    "stabilize",
    "turbulence",
    "upsample",
    "write_report",
]
