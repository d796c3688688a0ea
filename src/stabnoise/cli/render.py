"""``stabnoise render``: noise from a table file or a built-in kind, as a 16-bit PNG (or stack) or ``.npy``.

Image row ``r``, column ``c`` is grid sample ``(r, c)``: the point ``(offset_0 + r*spacing_0,
offset_1 + c*spacing_1)``, so rows follow axis 0 and columns axis 1; a 3D volume is written as one PNG
per index along axis 2 (``NAME_0000.png``, ...). PNG values map the noise's documented range linearly,
``lo → 0`` and ``hi → 65535``, and the PNG's text chunk states the range, kind, spacing, offset and mode.

Every check runs before any noise is computed: options that would be ignored, fractal settings whose
range overflows, and sizes whose estimated memory exceeds what the machine has available.
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import click
import numpy as np

from .._validation import InputError
from .._version import __version__
from ..defaults import open_table
from ..io.files import atomic_write, atomic_write_group, check_output
from ..io.images import save_png16, to_uint16, write_png16
from ..noise import KINDS as NOISE_KINDS
from ..noise import TableNoise, make_noise
from ..noise.base import MAX_COORDINATE, NONPERIODIC_DEFAULT_SPACING, default_spacing, grid_coordinates
from ..noise.fractal import DEFAULT_GAIN, DEFAULT_LACUNARITY, DEFAULT_OCTAVES, FractalNoise, octave_offsets
from ..noise.perlin import PerlinNoise
from .options import (
    FLOAT64_BYTES,
    POINTWISE_VALUES_PER_SAMPLE,
    SEPARABLE_VALUES_PER_SAMPLE,
    check_memory,
    parse_numbers,
)

KINDS = tuple(NOISE_KINDS)
#: What each --mode draws (the option's help lists them).
MODES = {
    "noise": "the single band",
    "fbm": "fractional Brownian motion, the sum of --octaves bands, band b at frequency lacunarity**b "
           "with amplitude gain**b",
    "turbulence": "the same sum of the bands' absolute values (Perlin's turbulence)",
}
#: Seed of --kind value and wavelet when --seed is not given (Perlin then uses his own permutation).
DEFAULT_TABLE_SEED = 0
#: Table size per axis of --kind value and wavelet when --period is not given.
DEFAULT_PERIOD = 128
#: B-spline order of table noise when --order is not given.
DEFAULT_ORDER = 2
OUTPUT_SUFFIXES = (".png", ".npy")

# fbm/turbulence add their running sum; a PNG adds the 16-bit pixels and their float64 scaling.
FRACTAL_VALUES_PER_SAMPLE = 1
PNG_VALUES_PER_SAMPLE = 1.25
# Building a --kind table, in float64 values per entry (measured the same way on 256^3 tables):
# value noise keeps the random table and its padded copy; the wavelet tile about four copies.
TABLE_VALUES_PER_ENTRY = {"value": 2, "wavelet": 5}


def parse_size(ctx, param, value):
    """``N0xN1[xN2]`` → tuple of ints (sizes in axis order: rows first)."""
    try:
        sizes = tuple(int(part) for part in value.lower().split("x"))
    except ValueError:
        sizes = ()
    if not 1 <= len(sizes) <= 3 or min(sizes) < 1:
        raise click.BadParameter(f"expected sizes like 1024x1024 or 128x128x64; got {value!r}", param=param)
    return sizes


def parse_spacing(ctx, param, value):
    """``S`` or ``S0,S1[,S2]`` → tuple of lattice units per sample, each > 0, or None."""
    spacing = parse_numbers(value, param, example="0.25 or 0.25,0.5")
    if spacing is not None and not all(0 < s < math.inf for s in spacing):
        raise click.BadParameter(f"must be finite numbers > 0 (lattice units per sample); got {value!r}", param=param)
    return spacing


def check_combination(table, kind, seed, period, order, mode, octaves, lacunarity, gain):
    """Refuse options that the chosen source or mode would silently ignore."""
    if table is not None and kind is not None:
        raise InputError("give either TABLE or --kind, not both")
    if table is None and kind is None:
        raise InputError(f"give a TABLE (.npy or .npz, or default-1d/2d/3d) or --kind (one of: {', '.join(KINDS)})")
    ignored = []  # (option, its value, what it does not apply to, why)
    if table is not None:
        ignored += [("--seed", seed, "a TABLE", "the table is fixed (stabnoise stabilize --seed makes a new one)"),
                    ("--period", period, "a TABLE", "the period of a table is its shape")]
    elif "period" not in NOISE_KINDS[kind].options:  # Perlin's kinds
        ignored += [("--period", period, f"--kind {kind}", "Perlin noise has period 256"),
                    ("--order", order, f"--kind {kind}", "Perlin noise is gradient noise, not a B-spline of a table")]
    if mode == "noise":
        ignored += [(name, value, "--mode noise", "it needs --mode fbm or turbulence")
                    for name, value in (("--octaves", octaves), ("--lacunarity", lacunarity), ("--gain", gain))]
    for name, value, target, reason in ignored:
        if value is not None:
            raise InputError(f"{name} {value} does not apply to {target}: {reason}")


def check_fractal(octaves, lacunarity, gain, source_range, extent, dim):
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


def estimate_memory(kind, is_table, size, period, fractal, png) -> float:
    """Peak bytes a render of `size` samples is expected to need (see the constants above)."""
    separable = is_table or kind in TABLE_VALUES_PER_ENTRY
    per_sample = SEPARABLE_VALUES_PER_SAMPLE if separable else POINTWISE_VALUES_PER_SAMPLE
    per_sample += FRACTAL_VALUES_PER_SAMPLE * fractal + PNG_VALUES_PER_SAMPLE * png
    needed = per_sample * math.prod(size)
    if kind in TABLE_VALUES_PER_ENTRY:
        needed += TABLE_VALUES_PER_ENTRY[kind] * period ** len(size)
    return needed * FLOAT64_BYTES


def build_source(table, kind, seed, period, order, dim):
    """Return the single-band noise named by the options (a table file or a kind) and its description."""
    if table is not None:
        loaded = open_table(table)
        if loaded.table.ndim != dim:
            raise InputError(
                f"--size has {dim} axes but TABLE {table!r} has {loaded.table.ndim} (shape {loaded.table.shape})"
            )
        return TableNoise(loaded.table, order=order, bounds=loaded.bounds), f"table {Path(table).name}"
    if "period" in NOISE_KINDS[kind].options:
        seed = DEFAULT_TABLE_SEED if seed is None else seed
        noise = make_noise(kind, dim=dim, rng=seed, period=period, order=order)
        return noise, f"{kind} noise, table {'x'.join(map(str, noise.period))}, seed {seed}"
    noise = make_noise(kind, dim=dim, rng=seed)
    if not isinstance(noise, PerlinNoise):  # FastNoiseLite's kinds
        seeded = f"seed {seed}" if seed is not None else "its default seed"
        return noise, f"{NOISE_KINDS[kind].description}, {seeded}"
    return noise, f"{noise.kind} Perlin noise, " + (f"seed {seed}" if seed is not None else "Perlin's permutation")


def _mode_help() -> str:
    return "; ".join(f"{name}: {what}" for name, what in MODES.items()) + "."


@click.command("render")
@click.argument("table", required=False, type=click.Path(dir_okay=False))
@click.option("--kind", type=click.Choice(KINDS, case_sensitive=False),
              help="Built-in noise instead of a TABLE: value (B-spline of a random table), wavelet (Cook & DeRose), "
                   "perlin (Perlin's improved noise, 2002), perlin-classic (his 1985 gradients).")
@click.option("--seed", type=click.IntRange(min=0),
              help=f"Seed of --kind (value/wavelet default {DEFAULT_TABLE_SEED}; "
                   "perlin default: Perlin's permutation).")
@click.option("--period", type=click.IntRange(min=2, max=4096),
              help=f"Table size per axis of --kind value and wavelet (even for wavelet; default {DEFAULT_PERIOD}).")
@click.option("--order", type=click.Choice(["2", "3"]),
              help=f"B-spline order of table noise: 2 quadratic (the paper's), 3 cubic (default {DEFAULT_ORDER}).")
@click.option("--size", default="1024x1024", show_default=True, callback=parse_size,
              help="Samples per axis, axis 0 first: ROWSxCOLS or ROWSxCOLSxSLICES.")
@click.option("--spacing", callback=parse_spacing, metavar="S[,S...]",
              help="Lattice units per sample, one for all axes or one per axis (default: one whole period over the "
                   f"image, so it tiles; {NONPERIODIC_DEFAULT_SPACING} for noise without a period).")
@click.option("--offset", default="0", show_default=True,
              callback=lambda c, p, v: parse_numbers(v, p, example="3 or 3,5"),
              metavar="X[,X...]", help="Coordinate of sample 0, one for all axes or one per axis (e.g. 3,5).")
@click.option("--mode", default="noise", show_default=True, type=click.Choice(list(MODES), case_sensitive=False),
              help=_mode_help())
@click.option("--octaves", type=click.IntRange(min=1), help=f"Bands of fbm/turbulence (default {DEFAULT_OCTAVES}).")
@click.option("--lacunarity", type=click.FloatRange(min=0, min_open=True),
              help=f"Frequency ratio of successive bands (default {DEFAULT_LACUNARITY:g}).")
@click.option("--gain", type=float, help=f"Amplitude ratio of successive bands (default {DEFAULT_GAIN:g}).")
@click.option("--output", "-o", required=True, type=click.Path(dir_okay=False),
              help="image.png (16-bit) or volume.npy.")
@click.option("--overwrite", is_flag=True, help="Replace existing output files.")
def command(table, kind, seed, period, order, size, spacing, offset, mode, octaves, lacunarity, gain, output,
            overwrite):
    """Render noise from TABLE or --kind to a 16-bit PNG (a stack of PNGs for 3D) or .npy."""
    output = Path(output)
    if output.suffix.lower() not in OUTPUT_SUFFIXES:
        raise InputError(f"--output {str(output)!r} must end in .png or .npy; got suffix {output.suffix!r}")
    if output.suffix.lower() == ".png" and len(size) == 1:
        raise InputError(f"--size {size[0]} is 1D; a PNG needs 2 or 3 axes (write .npy instead)")
    if output.suffix.lower() == ".npy" or len(size) == 2:  # (a stack checks its slices itself)
        check_output(output, overwrite=overwrite)
    mode, kind = mode.lower(), kind and kind.lower()
    check_combination(table, kind, seed, period, order, mode, octaves, lacunarity, gain)
    dim = len(size)
    for name, values in (("--spacing", spacing), ("--offset", offset)):
        if values is not None and len(values) not in (1, dim):
            raise InputError(
                f"{name} has {len(values)} values; give one for all axes or {dim} (one per axis of --size)"
            )
    period = DEFAULT_PERIOD if period is None else period
    order = DEFAULT_ORDER if order is None else int(order)
    octaves = DEFAULT_OCTAVES if octaves is None else octaves
    lacunarity = DEFAULT_LACUNARITY if lacunarity is None else lacunarity
    gain = DEFAULT_GAIN if gain is None else gain
    needed = estimate_memory(kind, table is not None, size, period, mode != "noise", output.suffix.lower() == ".png")
    with_table = f" with --period {period}" if kind in TABLE_VALUES_PER_ENTRY else ""
    check_memory(needed, f"--size {'x'.join(map(str, size))}{with_table}")

    source, description = build_source(table, kind, seed, period, order, dim)
    spacing = None if spacing is None else (spacing * dim if len(spacing) == 1 else spacing)
    offset = offset * dim if len(offset) == 1 else offset
    axes = grid_coordinates(size, dim, source.period, spacing=spacing, offset=offset)  # checks them before any work
    noise = source
    if mode != "noise":
        check_fractal(octaves, lacunarity, gain, source.range, max(float(np.max(np.abs(a))) for a in axes), dim)
        noise = FractalNoise(source, mode=mode, octaves=octaves, lacunarity=lacunarity, gain=gain)
    values = noise.grid(size, spacing=spacing, offset=offset)
    spacing_used = default_spacing(noise.period, size) if spacing is None else list(spacing)
    if output.suffix.lower() == ".npy":
        with atomic_write(output, overwrite=overwrite) as temporary:
            with open(temporary, "wb") as stream:
                np.save(stream, values)
        click.echo(f"{output}: {'x'.join(map(str, size))} {values.dtype} {mode} of {description}")
        return
    text = {
        "Software": f"stabnoise {__version__}",
        "stabnoise:kind": description,
        "stabnoise:mode": mode if mode == "noise"
        else f"{mode}, {noise.octaves} octaves, lacunarity {lacunarity}, gain {gain}",
        "stabnoise:range": json.dumps(list(noise.range)),
        "stabnoise:mapping": "value = lo + (hi - lo) * pixel / 65535",
        "stabnoise:spacing": json.dumps(spacing_used),
        "stabnoise:offset": json.dumps(list(offset)),
        "stabnoise:axes": "row r = axis 0, column c = axis 1: point (offset_0 + r*spacing_0, offset_1 + c*spacing_1)",
    }
    pixels = to_uint16(values, noise.range)
    if pixels.ndim == 2:
        write_png16(output, pixels, text, overwrite=overwrite)
        click.echo(f"{output}: {size[0]} rows x {size[1]} columns, 16-bit, {mode} of {description}")
        return
    paths = [output.with_name(f"{output.stem}_{k:04d}{output.suffix}") for k in range(pixels.shape[2])]
    with atomic_write_group(paths, overwrite=overwrite) as temporaries:  # every slice or none
        for k, temporary in enumerate(temporaries):
            save_png16(temporary, pixels[:, :, k], {**text, "stabnoise:slice": f"axis 2 index {k} of {len(paths)}"})
    click.echo(
        f"{paths[0]} .. {paths[-1].name}: {len(paths)} slices of {size[0]}x{size[1]}, 16-bit, {mode} of {description}"
    )
