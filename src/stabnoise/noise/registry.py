"""The one table of noise kinds by name, used by ``render``, ``analyze`` and :func:`stabnoise.compare`.

Two families:

- :data:`KINDS` — noises that need no table (value, wavelet, Perlin's, and FastNoiseLite's OpenSimplex2
  and Perlin from the optional ``peers`` extra): ``builtin_noise(name, dim=..., rng=...)``, with the options
  each takes (table ``period``, B-spline ``order``);
- :data:`TABLE_KINDS` — noises fed by a given table (B-spline table noise, gradient noise with angles
  from the table, cellular noise with its feature points from the table): ``table_noise(name, table)``.

``cellular`` is in both: over a given table, or (``builtin_noise``) over the shipped stabilized table of
the dimension (:func:`stabnoise.default_table`), whose evenly filled cells are the point of it, with
``rng`` drawing the table shifts of the point components (:class:`~stabnoise.noise.CellularNoise`): a
new pattern from the same stabilized table, at no cost.

A kind refuses the options it has no use for, so that no option is silently ignored.

Over any of them, :data:`FRACTAL_MODES` names the combinators (fBm, turbulence, the multifractals and
domain warp): ``fractal_noise(mode, source, **options)``; :data:`MODES` says what each draws and which
options it takes.

The command line's ``render --kind`` and ``--mode`` choices and help, ``analyze --compare`` and
:func:`stabnoise.compare` all read these tables.
"""

from __future__ import annotations

import dataclasses
import inspect
import warnings
from collections.abc import Callable
from typing import Any

from .._validation import SUPPORTED_DIMS, InputError, check_choice, check_count
from .base import Noise, Seed, TableLike
from .bspline import TableNoise, ValueNoise
from .cellular import CellularNoise
from .fastnoiselite import FastNoiseLiteNoise
from .fractal import MODES as SUM_MODES
from .fractal import FractalNoise
from .multifractal import MultifractalNoise
from .perlin import PerlinNoise, TableGradientNoise
from .warp import DomainWarpNoise
from .wavelet import WaveletNoise

__all__ = [
    "BAND_OPTIONS",
    "CELLULAR_OPTIONS",
    "DEFAULT_PERIOD",
    "FRACTAL_MODES",
    "KINDS",
    "MODES",
    "TABLE_KINDS",
    "NoiseKind",
    "NoiseMode",
    "builtin_noise",
    "fractal_noise",
    "make_noise",
    "table_noise",
]

#: Table side of the seeded table kinds (value, wavelet) when no period is given.
DEFAULT_PERIOD = 128


@dataclasses.dataclass(frozen=True)
class NoiseKind:
    """A noise kind: its name, what it is, how to build it and which options it takes."""

    name: str
    description: str
    build: Callable[..., Noise]
    options: tuple[str, ...] = ()


def _value(*, dim: int, rng: Seed, period: int = DEFAULT_PERIOD, order: int = 2) -> ValueNoise:
    return ValueNoise((check_count(period, name="period"),) * dim, rng=rng, order=order)


def _wavelet(*, dim: int, rng: Seed, period: int = DEFAULT_PERIOD, order: int = 2) -> WaveletNoise:
    return WaveletNoise((check_count(period, name="period"),) * dim, rng=rng, order=order)


def _cellular(
    *, dim: int, rng: Seed, cell_return: str = "f1", distance: str = "euclidean", jitter: float = 1.0
) -> CellularNoise:
    from ..defaults import default_table  # the shipped tables are read only when asked for

    return CellularNoise(default_table(dim), cell_return=cell_return, distance=distance, jitter=jitter, rng=rng)


def _perlin(kind: str) -> Callable[..., Noise]:
    return lambda *, dim, rng: PerlinNoise(dim=dim, kind=kind, rng=rng)


def _fastnoiselite(kind: str) -> Callable[..., Noise]:
    # pyfastnoiselite is imported when such a noise is made, and refused then if missing
    return lambda *, dim, rng: FastNoiseLiteNoise(kind, dim=dim, rng=rng)


#: Options of the cellular kinds (what it returns, the metric, how far points stray from the centres).
CELLULAR_OPTIONS = ("cell_return", "distance", "jitter")

#: Kinds that need no table, by name.
KINDS = {
    kind.name: kind
    for kind in (
        NoiseKind(
            "value",
            "value noise: quadratic B-spline of a uniform random table (the paper's before)",
            _value,
            ("period", "order"),
        ),
        NoiseKind("wavelet", "wavelet noise (Cook & DeRose 2005)", _wavelet, ("period", "order")),
        NoiseKind("perlin", "Perlin's improved noise (2002)", _perlin("improved")),
        NoiseKind("perlin-classic", "Perlin's classic noise (1985)", _perlin("classic")),
        NoiseKind(
            "opensimplex2", "FastNoiseLite's OpenSimplex2 (needs the peers extra)", _fastnoiselite("opensimplex2")
        ),
        NoiseKind("fnl-perlin", "FastNoiseLite's Perlin noise (needs the peers extra)", _fastnoiselite("fnl-perlin")),
        NoiseKind(
            "cellular",
            "cellular (Worley) noise, feature points from the shipped stabilized table",
            _cellular,
            CELLULAR_OPTIONS,
        ),
    )
}

#: Kinds fed by a given table, by name.
TABLE_KINDS = {
    kind.name: kind
    for kind in (
        NoiseKind(
            "table",
            "quadratic B-spline of the table",
            lambda table, *, bounds=None, order=2: TableNoise(table, bounds=bounds, order=order),
            ("bounds", "order"),
        ),
        NoiseKind(
            "table-gradient",
            "gradient noise with lattice gradient angles from the 2D table",
            lambda table, *, bounds=None: TableGradientNoise.from_angles(table, bounds=bounds),
            ("bounds",),
        ),
        NoiseKind(
            "cellular",
            "cellular (Worley) noise with feature points and cell values from the table",
            lambda table, *, bounds=None, **options: CellularNoise(table, bounds=bounds, **options),
            ("bounds", *CELLULAR_OPTIONS),
        ),
    )
}


def _options(kind: NoiseKind, options: dict[str, Any]) -> dict[str, Any]:
    """The options given (None means not given), refusing those the kind does not take."""
    given = {name: value for name, value in options.items() if value is not None}
    unused = [name for name in given if name not in kind.options]
    if unused:
        takes = ", ".join(kind.options) or "no options"
        raise InputError(f"{unused[0]} does not apply to {kind.name} noise (it takes {takes})")
    return given


def builtin_noise(name: str, *, dim: int = 2, rng: Seed = None, **options: Any) -> Noise:
    """The noise kind `name` of :data:`KINDS` (a kind that needs no table) in `dim` dimensions.

    Parameters
    ----------
    name : str
        A key of :data:`KINDS` (case-insensitive).
    dim : {1, 2, 3}
    rng : {None, int, numpy.random.Generator}
        Table values or permutation (Perlin's kinds with None use Perlin's own permutation).
    **options
        ``period`` (table side) and ``order`` (B-spline order) for the table-based kinds;
        ``cell_return``, ``distance`` and ``jitter`` for ``cellular``; None means the default. An
        option the kind does not take is refused.
    """
    kind = KINDS[check_choice(name, tuple(KINDS), name="kind")]
    dim = check_count(dim, name="dim", minimum=min(SUPPORTED_DIMS), maximum=max(SUPPORTED_DIMS))
    return kind.build(dim=dim, rng=rng, **_options(kind, options))


def make_noise(name: str, *, dim: int = 2, rng: Seed = None, **options: Any) -> Noise:
    """Deprecated spelling of :func:`builtin_noise` (0.2.x); it warns and returns the same noise."""
    warnings.warn(
        "make_noise is deprecated and will be removed after 0.2.x: call builtin_noise (the same noise)",
        DeprecationWarning,
        stacklevel=2,
    )
    return builtin_noise(name, dim=dim, rng=rng, **options)


def table_noise(name: str, table: TableLike, **options: Any) -> Noise:
    """The table-fed kind `name` of :data:`TABLE_KINDS` on `table` (an array or a table with bounds)."""
    kind = TABLE_KINDS[check_choice(name, tuple(TABLE_KINDS), name="kind")]
    return kind.build(table, **_options(kind, options))


#: Options every combinator takes: the bands (how many, their frequency ratio, their amplitude ratio).
BAND_OPTIONS = ("octaves", "lacunarity", "gain")


@dataclasses.dataclass(frozen=True)
class NoiseMode:
    """A combinator over a source noise: its name, what it draws and the options it takes."""

    name: str
    description: str
    options: tuple[str, ...] = BAND_OPTIONS


#: Combinators over a source, by name: the sums of :class:`FractalNoise`, the rules of
#: :class:`MultifractalNoise` and the domain warp :class:`DomainWarpNoise`.
MODES = {
    mode.name: mode
    for mode in (
        NoiseMode(
            "fbm",
            "fractional Brownian motion, the sum of the bands, band b at frequency lacunarity**b "
            "with amplitude gain**b",
        ),
        NoiseMode("turbulence", "the same sum of the bands' absolute values (Perlin's turbulence)"),
        NoiseMode(
            "ridged",
            "Musgrave's ridged multifractal of the bands ((offset - |n|)^2, each band weighted by "
            "the one before through the ridge gain)",
            (*BAND_OPTIONS, "signal_offset", "ridge_gain"),
        ),
        NoiseMode("billow", "the sum of the bands' 2|n| - 1 (billowy clouds)"),
        NoiseMode(
            "hybrid",
            "Musgrave's hybrid multifractal (smooth valleys, rough peaks; n + offset)",
            (*BAND_OPTIONS, "signal_offset"),
        ),
        NoiseMode(
            "pingpong",
            "the sum of the bands folded by a triangle wave (FastNoiseLite's ping-pong)",
            (*BAND_OPTIONS, "strength"),
        ),
        NoiseMode(
            "warp",
            "the single band at points displaced by amplitude times an fBm of the same noise (the bands set that fBm)",
            ("amplitude", *BAND_OPTIONS),
        ),
    )
}

#: The combinators' names, in the order of :data:`MODES`.
FRACTAL_MODES = tuple(MODES)


def fractal_noise(mode: str, source: Noise, **options: Any) -> Noise:
    """The combinator `mode` of :data:`FRACTAL_MODES` over `source`; options as its class, None meaning the default.

    ``fbm``/``turbulence``: :class:`FractalNoise`; ``ridged``/``billow``/``hybrid``/``pingpong``:
    :class:`MultifractalNoise`; ``warp``: :class:`DomainWarpNoise` (the source warped by an fBm of itself,
    ``octaves``/``lacunarity``/``gain`` setting the warp field). ``signal_offset`` is the multifractals'
    ``offset`` (``offset`` alone is the first point of a grid); ``offset=`` here is its deprecated spelling
    (0.2.x). An option the combinator does not take is refused.
    """
    mode = check_choice(mode, FRACTAL_MODES, name="mode")
    options = {name: value for name, value in options.items() if value is not None}
    if "offset" in options:
        warnings.warn(
            "fractal_noise(offset=) is deprecated and will be removed after 0.2.x: pass signal_offset= "
            "(offset is the first point of a grid)",
            DeprecationWarning,
            stacklevel=2,
        )
    kind: Callable[..., Noise] = (
        DomainWarpNoise if mode == "warp" else FractalNoise if mode in SUM_MODES else MultifractalNoise
    )
    takes = [
        _SPELLINGS.get(name, name)
        for name in inspect.signature(kind).parameters
        if name not in ("source", "warp", "mode")
    ]
    unused = [name for name in options if _SPELLINGS.get(name, name) not in takes]
    if unused:
        raise InputError(f"{unused[0]} does not apply to {mode} (it takes {', '.join(takes)})")
    options = {_CLASS_NAMES.get(name, name): value for name, value in options.items()}
    return kind(source, **options) if mode == "warp" else kind(source, mode=mode, **options)


#: The registry's name of a combinator class's keyword where they differ, and the way back.
_SPELLINGS = {"offset": "signal_offset"}
_CLASS_NAMES = {"signal_offset": "offset"}
