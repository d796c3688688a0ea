"""``stabnoise render``: noise from a table file or a built-in kind, as a 16-bit PNG (or stack) or ``.npy``.

Image row ``r``, column ``c`` is grid sample ``(r, c)``: the point ``(offset + r*scale, offset + c*scale)``,
so rows follow axis 0 and columns axis 1; a 3D volume is written as one PNG per index along axis 2
(``NAME_0000.png``, ...). PNG values map the noise's documented range linearly, ``lo → 0`` and
``hi → 65535``, and the PNG's text chunk states the range, kind, scale, offset and mode.
"""

from __future__ import annotations

import json
from pathlib import Path

import click
import numpy as np

from .._validation import InputError
from .._version import __version__
from ..io.images import save_png16, to_uint16, write_png16
from ..noise.fractal import DEFAULT_GAIN, DEFAULT_LACUNARITY, DEFAULT_OCTAVES, FractalNoise
from ..noise import NONPERIODIC_DEFAULT_SCALE, TableNoise, ValueNoise, WaveletNoise
from ..noise import PerlinNoise
from ..defaults import open_table
from ..io.files import atomic_write, atomic_write_group

KINDS = ("value", "wavelet", "perlin", "perlin-classic")
MODES = ("noise", "fbm", "turbulence")
#: Seed of --kind value and wavelet when --seed is not given (Perlin then uses his own permutation).
DEFAULT_TABLE_SEED = 0
OUTPUT_SUFFIXES = (".png", ".npy")


def parse_size(ctx, param, value):
    """``N0xN1[xN2]`` → tuple of ints (sizes in axis order: rows first)."""
    try:
        sizes = tuple(int(part) for part in value.lower().split("x"))
    except ValueError:
        sizes = ()
    if not 1 <= len(sizes) <= 3 or min(sizes) < 1:
        raise click.BadParameter(f"expected sizes like 1024x1024 or 128x128x64; got {value!r}", param=param)
    return sizes


def build_source(table, kind, seed, period, order, dim):
    """The single-band noise named by the options (a table file or a kind) and its description."""
    if table is not None:
        if kind is not None:
            raise InputError("give either TABLE or --kind, not both")
        loaded = open_table(table)
        if loaded.table.ndim != dim:
            raise InputError(
                f"--size has {dim} axes but TABLE {table!r} has {loaded.table.ndim} (shape {loaded.table.shape})"
            )
        return TableNoise(loaded.table, order=order, bounds=loaded.bounds), f"table {Path(table).name}"
    if kind is None:
        raise InputError("give a TABLE (.npy or .npz) or --kind (one of: " + ", ".join(KINDS) + ")")
    if kind in ("value", "wavelet"):
        seed = DEFAULT_TABLE_SEED if seed is None else seed
        shape = (period,) * dim
        noise = ValueNoise(shape, rng=seed, order=order) if kind == "value" else WaveletNoise(shape, rng=seed, order=order)
        return noise, f"{kind} noise, table {'x'.join(map(str, shape))}, seed {seed}"
    noise = PerlinNoise(seed, kind="improved" if kind == "perlin" else "classic", dim=dim)
    return noise, f"{noise.kind} Perlin noise, " + (f"seed {seed}" if seed is not None else "Perlin's permutation")


@click.command("render")
@click.argument("table", required=False, type=click.Path(dir_okay=False))
@click.option("--kind", type=click.Choice(KINDS, case_sensitive=False), help="Built-in noise instead of a TABLE.")
@click.option("--seed", type=click.IntRange(min=0), help=f"Seed of --kind (value/wavelet default {DEFAULT_TABLE_SEED}; perlin default: Perlin's permutation).")
@click.option("--period", default=128, show_default=True, type=click.IntRange(min=2, max=4096), help="Table size per axis for --kind value and wavelet (even for wavelet).")
@click.option("--order", default=2, show_default=True, type=click.Choice(["2", "3"]), help="B-spline order of table noise.")
@click.option("--size", default="1024x1024", show_default=True, callback=parse_size, help="Samples per axis, axis 0 first: ROWSxCOLS or ROWSxCOLSxSLICES.")
@click.option("--scale", type=float, help="Lattice units per pixel (default: one whole period over the image, so it tiles).")
@click.option("--offset", default=0.0, show_default=True, type=float, help="Coordinate of pixel 0 on every axis.")
@click.option("--mode", default="noise", show_default=True, type=click.Choice(MODES, case_sensitive=False))
@click.option("--octaves", type=click.IntRange(min=1), help=f"Bands of fbm/turbulence (default {DEFAULT_OCTAVES}).")
@click.option("--lacunarity", default=DEFAULT_LACUNARITY, show_default=True, type=float, help="Frequency ratio of bands.")
@click.option("--gain", default=DEFAULT_GAIN, show_default=True, type=float, help="Amplitude ratio of bands.")
@click.option("--output", "-o", required=True, type=click.Path(dir_okay=False), help="image.png (16-bit) or volume.npy.")
@click.option("--overwrite", is_flag=True, help="Replace existing output files.")
def command(table, kind, seed, period, order, size, scale, offset, mode, octaves, lacunarity, gain, output, overwrite):
    """Render noise from TABLE (.npy/.npz) or --kind to a 16-bit PNG (a stack for 3D) or .npy."""
    output = Path(output)
    if output.suffix.lower() not in OUTPUT_SUFFIXES:
        raise InputError(f"--output {str(output)!r} must end in .png or .npy; got suffix {output.suffix!r}")
    if output.suffix.lower() == ".png" and len(size) == 1:
        raise InputError(f"--size {size[0]} is 1D; a PNG needs 2 or 3 axes (write .npy instead)")
    mode = mode.lower()
    if octaves is not None and mode == "noise":
        raise InputError("--octaves needs --mode fbm or turbulence")
    source, description = build_source(table, kind and kind.lower(), seed, period, int(order), len(size))
    noise = source
    if mode != "noise":
        noise = FractalNoise(source, mode=mode, octaves=octaves or DEFAULT_OCTAVES, lacunarity=lacunarity, gain=gain)
    values = noise.grid(size, scale=scale, offset=offset)
    if scale is None:
        scale_used = [p / n for p, n in zip(noise.period, size)] if noise.period else [NONPERIODIC_DEFAULT_SCALE] * len(size)
    else:
        scale_used = [scale] * len(size)
    if output.suffix.lower() == ".npy":
        with atomic_write(output, overwrite=overwrite) as temporary:
            with open(temporary, "wb") as stream:
                np.save(stream, values)
        click.echo(f"{output}: {'x'.join(map(str, size))} {values.dtype} {mode} of {description}")
        return
    text = {
        "Software": f"stabnoise {__version__}",
        "stabnoise:kind": description,
        "stabnoise:mode": mode if mode == "noise" else f"{mode}, {noise.octaves} octaves, lacunarity {lacunarity}, gain {gain}",
        "stabnoise:range": json.dumps(list(noise.range)),
        "stabnoise:mapping": "value = lo + (hi - lo) * pixel / 65535",
        "stabnoise:scale": json.dumps(scale_used),
        "stabnoise:offset": json.dumps([offset] * len(size)),
        "stabnoise:axes": "row r = axis 0, column c = axis 1: point (offset + r*scale, offset + c*scale)",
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
    click.echo(f"{paths[0]} .. {paths[-1].name}: {len(paths)} slices of {size[0]}x{size[1]}, 16-bit, {mode} of {description}")
