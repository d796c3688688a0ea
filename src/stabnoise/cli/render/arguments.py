"""``render``'s arguments: parsed values, defaults, help and the checks of what would be ignored.

The help of --kind and --mode is generated from the noise-kind registry; the checks refuse options
the chosen noise would silently ignore.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Iterable, Mapping, Sequence
from typing import TYPE_CHECKING

import click
import numpy as np

from ..._validation import SUPPORTED_DIMS, InputError
from ...noise import FRACTAL_MODES
from ...noise import KINDS as NOISE_KINDS
from ...noise.base import MAX_COORDINATE
from ...noise.fractal import octave_offsets
from ...noise.registry import CELLULAR_OPTIONS
from ...noise.registry import MODES as FRACTAL_MODE_RECORDS
from ..options import deprecated, parse_numbers

if TYPE_CHECKING:
    from ...noise.warp import DomainWarpNoise

KINDS = tuple(NOISE_KINDS)
#: The command-line spelling of a registry option where it is not ``--`` and the name with dashes: the
#: combinators' ``strength`` and ``amplitude`` name their mode.
OPTION_NAMES = {"strength": "--pingpong-strength", "amplitude": "--warp-amplitude"}


def option_name(name: str) -> str:
    """The ``render`` option that sets the registry option `name` (``cell_return`` → ``--cell-return``)."""
    return OPTION_NAMES.get(name, "--" + name.replace("_", "-"))


#: What each --mode draws and the options it takes: the single band, every combinator of the registry,
#: and cellular noise over a TABLE.
MODES = {
    "noise": ("the single band", ()),
    **{name: (mode.description, mode.options) for name, mode in FRACTAL_MODE_RECORDS.items()},
    "cellular": ("cellular (Worley) noise whose feature points and cell values come from TABLE", CELLULAR_OPTIONS),
}
#: The options of the combinators beyond the bands', and the modes that take each.
MODE_OPTIONS = {
    option_name(name): tuple(mode for mode in FRACTAL_MODES if name in FRACTAL_MODE_RECORDS[mode].options)
    for name in ("signal_offset", "ridge_gain", "strength", "amplitude")
}
#: Seed of --kind value and wavelet when --seed is not given (Perlin then uses his own permutation).
DEFAULT_TABLE_SEED = 0
#: Table size per axis of --kind value and wavelet when --period is not given (4D: 32, as default-4d;
#: 128⁴ would be 2 GiB).
DEFAULT_PERIOD = 128
DEFAULT_PERIOD_4D = 32
#: B-spline order of table noise when --order is not given.
DEFAULT_ORDER = 2


def _described(name: str, description: str, options: Iterable[str]) -> str:
    takes = f" ({', '.join(map(option_name, options))})" if options else ""
    return f"{name}: {description}{takes}"


def kind_help() -> str:
    """The help of --kind: every registered kind with what it is and the options it takes."""
    kinds = "; ".join(_described(name, kind.description, kind.options) for name, kind in NOISE_KINDS.items())
    return f"Built-in noise instead of a TABLE: {kinds}."


def mode_help() -> str:
    """The help of --mode: every mode with what it draws and the options it takes."""
    return "; ".join(_described(name, *MODES[name]) for name in MODES) + "."


def parse_size(ctx: click.Context, param: click.Parameter, value: str) -> tuple[int, ...]:
    """``N0xN1[xN2[xN3]]`` → tuple of ints (sizes in axis order: rows first)."""
    try:
        sizes = tuple(int(part) for part in value.lower().split("x"))
    except ValueError:
        sizes = ()
    if len(sizes) not in SUPPORTED_DIMS or min(sizes) < 1:
        raise click.BadParameter(
            f"expected sizes like 1024x1024, 128x128x64 or 32x32x32x16 (1 to {max(SUPPORTED_DIMS)} axes); "
            f"got {value!r}",
            param=param,
        )
    return sizes


def parse_spacing(ctx: click.Context, param: click.Parameter, value: str | None) -> tuple[float, ...] | None:
    """``S`` or ``S0,S1[,S2]`` → tuple of lattice units per sample, each > 0, or None."""
    spacing = parse_numbers(value, param, example="0.25 or 0.25,0.5")
    if spacing is not None and not all(0 < s < math.inf for s in spacing):
        raise click.BadParameter(f"must be finite numbers > 0 (lattice units per sample); got {value!r}", param=param)
    return spacing


def parse_offset(ctx: click.Context, param: click.Parameter, value: str) -> tuple[float, ...] | None:
    """``X`` or ``X0,X1[,X2]`` → tuple of coordinates of sample 0."""
    return parse_numbers(value, param, example="3 or 3,5")


def parse_chunks(ctx: click.Context, param: click.Parameter, value: str | None) -> tuple[int, ...] | None:
    """``N`` or ``N0xN1[xN2]`` → tuple of ints, or None (the sizes are checked against --size later)."""
    if value is None:
        return None
    try:
        sizes = tuple(int(part) for part in value.lower().split("x"))
    except ValueError:
        raise click.BadParameter(f"expected sizes like 1024 or 512x512; got {value!r}", param=param) from None
    return sizes


def check_sources(
    table: str | None,
    kind: str | None,
    seed: int | None,
    period: int | None,
    order: str | int | None,
    mode: str,
    bands: Mapping[str, float | int | None],
    cellular: Mapping[str, object],
    modal: Mapping[str, float | None],
) -> None:
    """Refuse what the chosen source and mode would ignore: cellular options, then the sources, then the modes'.

    `bands` maps octaves, lacunarity and gain to their values, `cellular` the cellular options, `modal`
    the combinators' own options (by option name); None means not given.
    """
    # bands holds the three values octaves, lacunarity and gain
    check_cellular(table, kind, mode, period, order, *bands.values(), cellular)  # type: ignore[call-arg, arg-type]
    check_combination(table, kind, seed, period, order, mode, *bands.values())  # type: ignore[arg-type]
    check_mode_options(mode, modal)


def check_variant(table: str | None, kind: str | None, seed: int | None, variant: int | None) -> tuple[int | None, str]:
    """The variant of TABLE asked for (or None) and the option that asked: --seed is its deprecated spelling."""
    if variant is not None and table is None:
        raise InputError(
            f"--variant {variant} does not apply to --kind {kind}: it picks one of a TABLE's variants "
            "(--seed seeds a --kind)"
        )
    if table is None or seed is None:
        return variant, "--variant"
    if variant is not None:
        raise InputError("give either --variant or --seed (its deprecated spelling with a TABLE), not both")
    deprecated("--seed with a TABLE", "--variant")
    return seed, "--seed"


def check_combination(
    table: str | None,
    kind: str | None,
    seed: int | None,
    period: int | None,
    order: str | int | None,
    mode: str,
    octaves: int | None,
    lacunarity: float | None,
    gain: float | None,
) -> None:
    """Refuse options that the chosen source or mode would silently ignore."""
    if table is not None and kind is not None:
        raise InputError("give either TABLE or --kind, not both")
    if table is None and kind is None:
        raise InputError(f"give a TABLE (.npy or .npz, or default-1d/2d/3d/4d) or --kind (one of: {', '.join(KINDS)})")
    ignored: list[tuple[str, object, str, str]] = []  # (option, its value, what it does not apply to, why)
    if table is not None:
        ignored += [("--period", period, "a TABLE", "the period of a table is its shape")]
    elif "period" not in NOISE_KINDS[kind].options:  # type: ignore[index]  # Perlin's kinds (a --kind: no TABLE)
        ignored += [
            ("--period", period, f"--kind {kind}", "Perlin noise has period 256"),
            ("--order", order, f"--kind {kind}", "Perlin noise is gradient noise, not a B-spline of a table"),
        ]
    if mode == "noise":
        ignored += [
            (name, value, "--mode noise", f"it needs --mode {' or '.join(FRACTAL_MODES)}")
            for name, value in (("--octaves", octaves), ("--lacunarity", lacunarity), ("--gain", gain))
        ]
    for name, value, target, reason in ignored:
        if value is not None:
            raise InputError(f"{name} {value} does not apply to {target}: {reason}")


def check_mode_options(mode: str, given: Mapping[str, float | None]) -> None:
    """Refuse the combinators' own options (`given`: option -> value or None) that `mode` does not use."""
    for name, value in given.items():
        if value is not None and mode not in MODE_OPTIONS[name]:
            raise InputError(
                f"{name} {value} does not apply to --mode {mode}: it is an option of --mode "
                f"{' and '.join(MODE_OPTIONS[name])}"
            )
    amplitude = given.get("--warp-amplitude")
    if amplitude is not None and not math.isfinite(amplitude):
        raise InputError(f"--warp-amplitude must be a finite number (lattice units); got {amplitude}")


def check_cellular(
    table: str | None,
    kind: str | None,
    mode: str,
    period: int | None,
    order: str | int | None,
    octaves: int | None,
    lacunarity: float | None,
    gain: float | None,
    cellular: Mapping[str, object],
) -> None:
    """Refuse the cellular options where no cellular noise is drawn, and what cellular noise does not use."""
    drawn = mode == "cellular" or kind == "cellular"
    given = {name: value for name, value in cellular.items() if value is not None}
    if not drawn and given:
        name, value = next(iter(given.items()))
        raise InputError(
            f"--{name.replace('_', '-')} {value} does not apply to this noise: it needs --mode cellular "
            "(with a TABLE) or --kind cellular"
        )
    if mode == "cellular" and table is None:
        raise InputError(
            "--mode cellular reads its feature points from a TABLE (e.g. default-2d); "
            + (
                "--kind cellular is cellular noise already (use it with --mode noise, fbm or turbulence)"
                if kind == "cellular"
                else f"--kind {kind} has none"
            )
        )
    unused: list[tuple[str, object, str]] = [("--order", order, "it is not a B-spline")]
    if kind == "cellular":
        unused.append(("--period", period, "it reads the shipped stabilized table, whose shape is its period"))
    if mode == "cellular":
        unused += [
            (name, value, "it needs --mode fbm or turbulence")
            for name, value in (("--octaves", octaves), ("--lacunarity", lacunarity), ("--gain", gain))
        ]
    for name, value, reason in unused:
        if drawn and value is not None:
            raise InputError(f"{name} {value} does not apply to cellular noise: {reason}")


def check_counts(dim: int, **given: Sequence[object] | None) -> None:
    """Refuse --spacing, --offset or --chunks (`given`: name -> values or None) with neither one nor `dim` values."""
    for name, values in given.items():
        if values is not None and len(values) not in (1, dim):
            noun = "sizes" if name == "chunks" else "values"
            raise InputError(
                f"--{name} has {len(values)} {noun}; give one for all axes or {dim} (one per axis of --size)"
            )


def check_fractal(
    octaves: int,
    lacunarity: float,
    gain: float,
    source_range: Iterable[float],
    extent: float,
    dim: int,
) -> None:
    """Refuse fBm/turbulence settings whose range or band coordinates overflow, before building them.

    The range of the sum is at most ``octaves * |gain|**(octaves-1) * max(|lo|, |hi|)`` and the top band
    samples coordinates up to ``extent * lacunarity**(octaves-1)`` (plus the band offsets); compared in
    logarithms so that the check itself cannot overflow.
    """
    top = octaves - 1
    if top == 0:
        return
    reach = max(abs(v) for v in source_range)
    largest = math.log(sys.float_info.max)
    if gain != 0 and reach > 0 and top * math.log(abs(gain)) + math.log(octaves * reach) >= largest:
        raise InputError(
            f"--gain {gain:g} with {octaves} octaves makes the range of the noise overflow (gain**{top} * {reach:g} "
            f"is not a finite number); choose a smaller --gain or fewer --octaves"
        )
    shift = float(np.max(octave_offsets(octaves, dim)))
    furthest = math.log(MAX_COORDINATE - shift)
    if lacunarity > 1 and extent > 0 and math.log(extent) + top * math.log(lacunarity) > furthest:
        raise InputError(
            f"--lacunarity {lacunarity:g} with {octaves} octaves samples the top band (frequency lacunarity**{top}) "
            f"beyond coordinate {MAX_COORDINATE:.3g}, where a float64 cannot resolve a lattice cell; choose a smaller "
            f"--lacunarity or fewer --octaves"
        )


def check_warp_reach(noise: DomainWarpNoise, extent: float) -> None:
    """Refuse a warp whose displaced points can leave the coordinates a float64 resolves."""
    reach = extent + abs(float(noise.amplitude)) * max(abs(float(v)) for v in noise.field.range)  # inf, no warning
    if reach > MAX_COORDINATE:
        raise InputError(
            f"--warp-amplitude {noise.amplitude:g} displaces points up to coordinate {reach:.3g}, beyond "
            f"{MAX_COORDINATE:.3g}, where a float64 cannot resolve a lattice cell; choose a smaller --warp-amplitude"
        )
