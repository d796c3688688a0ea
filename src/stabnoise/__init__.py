"""stabnoise: stabilized random-number tables and the procedural noise built on them.

A Perlin-style noise interpolates a table of random numbers. stabnoise measures such tables with the
three terms of Yoon & Lee's "Stabilized Noise" (Eurographics 2007) — uniformity (CS), periodicity (AC)
and band limitation (BL) — and optimizes them.

Data flows one way: ``filters`` → ``measures`` → ``stabilize`` → ``noise`` → ``spectrum``/``analysis``/
``report``/``figures`` and ``io`` (files and exports); ``defaults`` serves the shipped tables.
"""

import sys
import types

from ._version import __version__

# Where each public name lives. They are imported on first use (PEP 562), so ``import stabnoise`` costs
# almost nothing and a command-line run loads only what it needs; ``__all__`` and ``dir()`` list them all.
_HOMES = {
    "_validation": ("DEFAULT_BOUNDS", "InputError"),
    "analysis": ("NoiseAnalysis", "TableAnalysis", "analyze_fields", "analyze_noise", "analyze_table"),
    "constraints": ("Constraints",),
    "defaults": ("default_table",),
    "filters": ("band_limit_projection", "down_up", "downsample", "upsample"),
    "io.export": ("EXPORT_FORMATS", "export_table"),
    "measures": ("Measures", "ac", "autocorrelation", "bl", "chi_squared", "cs", "measure"),
    "noise": ("CellularNoise", "FractalNoise", "LoopNoise", "Noise", "PerlinNoise", "TableGradientNoise", "TableNoise",
              "ValueNoise", "WaveletNoise", "fbm", "make_noise", "turbulence"),
    "noise.multifractal": ("MultifractalNoise", "billow", "hybrid_multifractal", "pingpong", "ridged_multifractal"),
    "noise.warp": ("DomainWarpNoise", "domain_warp"),
    "noise.registry": ("fractal_noise",),
    "report": ("Comparison", "compare", "write_report"),
    "spectrum": ("PowerSpectrum", "power_spectrum", "radial_profile"),
    "stabilize": ("PRESETS", "Iterate", "StabilizationResult"),
    "table": ("Table", "as_table"),
}
_HOME_OF = {name: module for module, names in _HOMES.items() for name in names}
_SUBPACKAGES = ("analysis", "cli", "constraints", "defaults", "figures", "filters", "io", "measures", "noise", "report",
                "spectrum", "stabilize")


def __getattr__(name):
    import importlib

    if name in _HOME_OF:
        value = getattr(importlib.import_module(f".{_HOME_OF[name]}", __name__), name)
        globals()[name] = value  # later lookups skip this function
        return value
    if name in _SUBPACKAGES:
        return importlib.import_module(f".{name}", __name__)
    raise AttributeError(f"module 'stabnoise' has no attribute {name!r}")


class _Package(types.ModuleType):
    """The package: ``stabnoise.stabilize`` is the function, also once its module of the same name is imported.

    Importing that module binds its name on the package; the setter keeps the function there instead,
    and the function is imported on first use like every other name (the command line's entry point
    loads nothing heavy before it installs its signal handlers).
    """

    @property
    def stabilize(self):
        from .stabilize import stabilize

        return stabilize

    @stabilize.setter
    def stabilize(self, value):
        pass


sys.modules[__name__].__class__ = _Package


def __dir__():
    return sorted(set(__all__) | set(_SUBPACKAGES))


__all__ = [
    "CellularNoise",
    "Comparison",
    "Constraints",
    "DEFAULT_BOUNDS",
    "DomainWarpNoise",
    "EXPORT_FORMATS",
    "FractalNoise",
    "InputError",
    "Iterate",
    "LoopNoise",
    "Measures",
    "MultifractalNoise",
    "Noise",
    "NoiseAnalysis",
    "PRESETS",
    "PerlinNoise",
    "PowerSpectrum",
    "StabilizationResult",
    "Table",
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
    "as_table",
    "autocorrelation",
    "band_limit_projection",
    "billow",
    "bl",
    "chi_squared",
    "compare",
    "cs",
    "default_table",
    "domain_warp",
    "down_up",
    "downsample",
    "export_table",
    "fbm",
    "fractal_noise",
    "hybrid_multifractal",
    "make_noise",
    "measure",
    "pingpong",
    "power_spectrum",
    "radial_profile",
    "ridged_multifractal",
    "stabilize",
    "turbulence",
    "upsample",
    "write_report",
]
