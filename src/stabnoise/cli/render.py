"""``stabnoise render``: noise from a table or a built-in kind, as 16-bit PNG, ``.npy``, Zarr or tiled TIFF.

Image row ``r``, column ``c`` is grid sample ``(r, c)``: the point ``(offset_0 + r*spacing_0,
offset_1 + c*spacing_1)``, so rows follow axis 0 and columns axis 1; a 3D volume is written as one PNG
per index along axis 2 (``NAME_0000.png``, ...). PNG values map the noise's documented range linearly,
``lo → 0`` and ``hi → 65535``, and the PNG's text chunk states the range, kind, spacing, offset and mode.
A PNG is computed block by block straight into its 16-bit pixels (no float copy of the image).

``.zarr`` and ``.tif`` (the ``big`` extra) hold fields bigger than memory: the grid's blocks
(:meth:`~stabnoise.noise.Noise.to_dask`) are computed on ``--scheduler`` and written chunk by chunk
(:mod:`stabnoise.io.zarr_store`, :mod:`stabnoise.io.tiff`), with the same metadata in the store's
attributes or the TIFF's description.

Looping animation: a TABLE with one axis more than --size renders a :class:`~stabnoise.noise.LoopNoise`:
the last axis of --size is time, running once around a closed circle through the table's last two axes,
and the others tile (``default-4d --size 256x256x64``: 64 frames of a 256x256 texture that tiles and
loops; a PNG then is a sequence of frames). A table of as many axes as --size tiles along every axis,
its last one included: with a 3D table ``--size 256x256x64`` is a looping 2D animation as well, along
the table's third axis.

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

from .._validation import SUPPORTED_DIMS, InputError
from .._version import __version__
from ..defaults import open_table
from ..io.files import atomic_write, atomic_write_group, check_file_name, check_output
from ..io.images import PNG_MAX_PIXELS, save_png16, to_uint16, write_png16
from ..io.schedulers import LOCAL_SCHEDULERS, check_scheduler, local_workers, open_scheduler
from ..io.schedulers import scheduler_security as load_security
from ..io.tiff import check_tile, write_tiff
from ..io.zarr_store import check_zarr_output, write_zarr
from ..noise import FRACTAL_MODES, LoopNoise, TableNoise, fractal_noise, make_noise
from ..noise import KINDS as NOISE_KINDS
from ..noise.base import (
    DEFAULT_CHUNK_SAMPLES,
    MAX_COORDINATE,
    NONPERIODIC_DEFAULT_SPACING,
    check_chunks,
    default_spacing,
    grid_coordinates,
)
from ..noise.cellular import CELL_RETURNS, DEFAULT_JITTER, DISTANCES, CellularNoise
from ..noise.fractal import DEFAULT_GAIN, DEFAULT_LACUNARITY, DEFAULT_OCTAVES, MAX_OCTAVES, octave_offsets
from ..noise.multifractal import (
    DEFAULT_HYBRID_OFFSET,
    DEFAULT_PINGPONG_STRENGTH,
    DEFAULT_RIDGE_GAIN,
    DEFAULT_RIDGED_OFFSET,
)
from ..noise.perlin import PerlinNoise
from ..noise.warp import DEFAULT_WARP_AMPLITUDE
from .options import (
    FLOAT64_BYTES,
    POINTWISE_VALUES_PER_SAMPLE,
    SEED,
    SEPARABLE_VALUES_PER_SAMPLE,
    check_memory,
    parse_numbers,
    require_extra,
)

KINDS = tuple(NOISE_KINDS)
#: What each --mode draws (the option's help lists them).
MODES = {
    "noise": "the single band",
    "fbm": "fractional Brownian motion, the sum of --octaves bands, band b at frequency lacunarity**b "
           "with amplitude gain**b",
    "turbulence": "the same sum of the bands' absolute values (Perlin's turbulence)",
    "ridged": "Musgrave's ridged multifractal of the bands ((offset - |n|)^2, each band weighted by the one "
              "before through --ridge-gain)",
    "billow": "the sum of the bands' 2|n| - 1 (billowy clouds)",
    "hybrid": "Musgrave's hybrid multifractal (smooth valleys, rough peaks; --signal-offset)",
    "pingpong": "the sum of the bands folded by a triangle wave (FastNoiseLite's ping-pong; --pingpong-strength)",
    "warp": "the single band at points displaced by --warp-amplitude times an fBm of the same noise "
            "(--octaves, --lacunarity and --gain set that fBm)",
    "cellular": "cellular (Worley) noise whose feature points and cell values come from TABLE (--cell-return, "
                "--distance, --jitter)",
}
#: The options of the combinators beyond the bands', and the modes that take each.
MODE_OPTIONS = {"--signal-offset": ("ridged", "hybrid"), "--ridge-gain": ("ridged",),
                "--pingpong-strength": ("pingpong",), "--warp-amplitude": ("warp",)}
#: Seed of --kind value and wavelet when --seed is not given (Perlin then uses his own permutation).
DEFAULT_TABLE_SEED = 0
#: Table size per axis of --kind value and wavelet when --period is not given (4D: 32, as default-4d;
#: 128⁴ would be 2 GiB).
DEFAULT_PERIOD = 128
DEFAULT_PERIOD_4D = 32
#: B-spline order of table noise when --order is not given.
DEFAULT_ORDER = 2
#: Output formats by suffix; .zarr and .tif need the ``big`` extra.
FORMATS = {".png": "png", ".npy": "npy", ".zarr": "zarr", ".tif": "tif", ".tiff": "tif"}
BIG_FORMATS = ("zarr", "tif")
#: --dtype choices, and the default of each format (.npy: the noise's own grid dtype).
DTYPES = ("float32", "float64", "uint16")
DEFAULT_DTYPES = {"png": "uint16", "npy": None, "zarr": "float32", "tif": "float32"}
#: TIFF tile size per axis when --chunks is not given (GDAL's and most GIS tools' usual tiles are 256-512).
DEFAULT_TILE = 512

# fbm/turbulence add their running sum; a warp evaluates its source point by point at displaced
# points (the points and the displacement, d values each, and one component's fBm at a time).
# A PNG keeps its 16-bit pixels (Pillow saves them from the same
# memory) beside one block in floats. Zarr and TIFF hold blocks only: about two
# per worker (one computing, one being compressed or waiting to be written).
FRACTAL_VALUES_PER_SAMPLE = 1
WARP_VALUES_PER_SAMPLE = POINTWISE_VALUES_PER_SAMPLE + 12
PNG_BYTES_PER_PIXEL = 2
BLOCKS_IN_FLIGHT = 2
# Building a --kind table, in float64 values per entry (measured the same way on 256^3 tables):
# value noise keeps the random table and its padded copy; the wavelet tile about four copies.
TABLE_VALUES_PER_ENTRY = {"value": 2, "wavelet": 5}


def parse_size(ctx, param, value):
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


def parse_spacing(ctx, param, value):
    """``S`` or ``S0,S1[,S2]`` → tuple of lattice units per sample, each > 0, or None."""
    spacing = parse_numbers(value, param, example="0.25 or 0.25,0.5")
    if spacing is not None and not all(0 < s < math.inf for s in spacing):
        raise click.BadParameter(f"must be finite numbers > 0 (lattice units per sample); got {value!r}", param=param)
    return spacing


def parse_chunks(ctx, param, value):
    """``N`` or ``N0xN1[xN2]`` → tuple of ints, or None (the sizes are checked against --size later)."""
    if value is None:
        return None
    try:
        sizes = tuple(int(part) for part in value.lower().split("x"))
    except ValueError:
        raise click.BadParameter(f"expected sizes like 1024 or 512x512; got {value!r}", param=param) from None
    return sizes


def check_combination(table, kind, seed, period, order, mode, octaves, lacunarity, gain):
    """Refuse options that the chosen source or mode would silently ignore."""
    if table is not None and kind is not None:
        raise InputError("give either TABLE or --kind, not both")
    if table is None and kind is None:
        raise InputError(f"give a TABLE (.npy or .npz, or default-1d/2d/3d/4d) or --kind (one of: {', '.join(KINDS)})")
    ignored = []  # (option, its value, what it does not apply to, why)
    if table is not None:
        ignored += [("--period", period, "a TABLE", "the period of a table is its shape")]
    elif "period" not in NOISE_KINDS[kind].options:  # Perlin's kinds
        ignored += [("--period", period, f"--kind {kind}", "Perlin noise has period 256"),
                    ("--order", order, f"--kind {kind}", "Perlin noise is gradient noise, not a B-spline of a table")]
    if mode == "noise":
        ignored += [(name, value, "--mode noise", f"it needs --mode {' or '.join(FRACTAL_MODES)}")
                    for name, value in (("--octaves", octaves), ("--lacunarity", lacunarity), ("--gain", gain))]
    for name, value, target, reason in ignored:
        if value is not None:
            raise InputError(f"{name} {value} does not apply to {target}: {reason}")


def check_mode_options(mode, given):
    """Refuse the combinators' own options (`given`: option -> value or None) that `mode` does not use."""
    for name, value in given.items():
        if value is not None and mode not in MODE_OPTIONS[name]:
            raise InputError(f"{name} {value} does not apply to --mode {mode}: it is an option of --mode "
                             f"{' and '.join(MODE_OPTIONS[name])}")
    amplitude = given.get("--warp-amplitude")
    if amplitude is not None and not math.isfinite(amplitude):
        raise InputError(f"--warp-amplitude must be a finite number (lattice units); got {amplitude}")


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


def mode_settings(noise, mode) -> dict:
    """The combinator's own settings as used (ridged/hybrid offset, ridge gain, ping-pong strength, warp amplitude)."""
    if mode in ("noise", "fbm", "turbulence", "cellular"):
        return {}
    names = ({"warp_amplitude": "amplitude"} if mode == "warp"
             else {"signal_offset": "offset", "ridge_gain": "ridge_gain", "pingpong_strength": "strength"})
    return {key: float(getattr(noise, name)) for key, name in names.items() if getattr(noise, name) is not None}


def check_warp_reach(noise, extent):
    """Refuse a warp whose displaced points can leave the coordinates a float64 resolves."""
    reach = extent + abs(float(noise.amplitude)) * max(abs(float(v)) for v in noise.field.range)  # inf, no warning
    if reach > MAX_COORDINATE:
        raise InputError(
            f"--warp-amplitude {noise.amplitude:g} displaces points up to coordinate {reach:.3g}, beyond "
            f"{MAX_COORDINATE:.3g}, where a float64 cannot resolve a lattice cell; choose a smaller --warp-amplitude"
        )


def check_cellular(table, kind, mode, period, order, octaves, lacunarity, gain, cellular):
    """Refuse the cellular options where no cellular noise is drawn, and what cellular noise does not use."""
    drawn = mode == "cellular" or kind == "cellular"
    given = {name: value for name, value in cellular.items() if value is not None}
    if not drawn and given:
        name, value = next(iter(given.items()))
        raise InputError(f"--{name.replace('_', '-')} {value} does not apply to this noise: it needs --mode cellular "
                         "(with a TABLE) or --kind cellular")
    if mode == "cellular" and table is None:
        raise InputError("--mode cellular reads its feature points from a TABLE (e.g. default-2d); "
                         + ("--kind cellular is cellular noise already (use it with --mode noise, fbm or turbulence)"
                            if kind == "cellular" else f"--kind {kind} has none"))
    unused = [("--order", order, "it is not a B-spline")]
    if kind == "cellular":
        unused.append(("--period", period, "it reads the shipped stabilized table, whose shape is its period"))
    if mode == "cellular":
        unused += [(name, value, "it needs --mode fbm or turbulence")
                   for name, value in (("--octaves", octaves), ("--lacunarity", lacunarity), ("--gain", gain))]
    for name, value, reason in unused:
        if drawn and value is not None:
            raise InputError(f"{name} {value} does not apply to cellular noise: {reason}")


def estimate_memory(kind, is_table, samples, period, fractal) -> float:
    """Peak bytes a grid of `samples` samples is expected to need (see the constants above)."""
    separable = is_table or kind in TABLE_VALUES_PER_ENTRY
    per_sample = SEPARABLE_VALUES_PER_SAMPLE if separable else POINTWISE_VALUES_PER_SAMPLE
    per_sample += fractal  # values per sample the combinator adds
    return per_sample * samples * FLOAT64_BYTES


def table_memory(kind, period, dim) -> float:
    """Bytes of building the table of a --kind (none for a TABLE or Perlin's kinds)."""
    return TABLE_VALUES_PER_ENTRY.get(kind, 0) * period**dim * FLOAT64_BYTES


def build_source(table, kind, seed, period, order, dim, cellular=None):
    """The single-band noise named by the options, its description, and what its table is (for metadata).

    A TABLE may have one axis more than --size: the render is then a looping animation (:class:`LoopNoise`).
    """
    if table is not None:
        loaded = open_table(table)
        if loaded.table.ndim not in (dim, dim + 1):
            raise InputError(
                f"--size has {dim} axes but TABLE {table!r} has {loaded.table.ndim} (shape {loaded.table.shape}); "
                f"give {loaded.table.ndim} sizes, or {loaded.table.ndim - 1} for a looping animation"
            )
        name = Path(table).name
        noise = TableNoise(loaded, order=order)
        if seed is not None:  # a seed picks one of the table's variants that keep its measures
            noise = noise.with_variant(noise.variants_of().choose(seed, name="--seed"))
            name = f"{name}, seed {seed} ({noise.variant})"
        return noise, f"table {name}", name
    if "period" in NOISE_KINDS[kind].options:
        seed = DEFAULT_TABLE_SEED if seed is None else seed
        noise = make_noise(kind, dim=dim, rng=seed, period=period, order=order)
        shape = "x".join(map(str, noise.period))
        return noise, f"{kind} noise, table {shape}, seed {seed}", f"{shape}, seed {seed}"
    if kind == "cellular":
        noise = make_noise(kind, dim=dim, rng=seed, **(cellular or {}))
        seeded = f"seed {seed}" if seed is not None else "the default shifts"
        return noise, f"{cellular_text(noise)} of the shipped {dim}D table, {seeded}", seeded
    noise = make_noise(kind, dim=dim, rng=seed)
    if not isinstance(noise, PerlinNoise):  # FastNoiseLite's kinds
        seeded = f"seed {seed}" if seed is not None else "its default seed"
        return noise, f"{NOISE_KINDS[kind].description}, {seeded}", seeded
    seeded = f"seed {seed}" if seed is not None else "Perlin's permutation"
    return noise, f"{noise.kind} Perlin noise, " + seeded, seeded


def cellular_text(noise) -> str:
    """What a cellular noise draws, for the output's description."""
    return f"cellular noise ({noise.cell_return}, {noise.distance}, jitter {noise.jitter:g})"


def _mode_help() -> str:
    return "; ".join(f"{name}: {what}" for name, what in MODES.items()) + "."


@click.command("render")
@click.argument("table", required=False, type=click.Path(dir_okay=False))
@click.option("--kind", type=click.Choice(KINDS, case_sensitive=False),
              help="Built-in noise instead of a TABLE: value (B-spline of a random table), wavelet (Cook & DeRose), "
                   "perlin (Perlin's improved noise, 2002), perlin-classic (his 1985 gradients).")
@click.option("--seed", type=SEED,
              help=f"Seed of --kind (value/wavelet default {DEFAULT_TABLE_SEED}; "
                   "perlin default: Perlin's permutation), or of a TABLE: one of the table's variants that keep its "
                   "measures (cyclic shifts and rotations of the lattice; default: the table as it is). "
                   "0 to 2**64-1.")
@click.option("--period", type=click.IntRange(min=2, max=4096),
              help=f"Table size per axis of --kind value and wavelet (even for wavelet; default {DEFAULT_PERIOD}, "
                   f"{DEFAULT_PERIOD_4D} in 4D).")
@click.option("--order", type=click.Choice(["2", "3"]),
              help=f"B-spline order of table noise: 2 quadratic (the paper's), 3 cubic (default {DEFAULT_ORDER}).")
@click.option("--size", default="1024x1024", show_default=True, callback=parse_size,
              help="Samples per axis, axis 0 first: ROWSxCOLS, ROWSxCOLSxSLICES or four sizes (4D). With one "
                   "axis fewer than TABLE, a looping animation: the last size is frames, time running once "
                   "around a circle through the table's last two axes, the others tiling (default-4d --size "
                   "256x256x64: 64 frames of a 256x256 texture that tiles and loops).")
@click.option("--spacing", callback=parse_spacing, metavar="S[,S...]",
              help="Lattice units per sample, one for all axes or one per axis (default: one whole period over the "
                   f"image, so it tiles; {NONPERIODIC_DEFAULT_SPACING} for noise without a period).")
@click.option("--offset", default="0", show_default=True,
              callback=lambda c, p, v: parse_numbers(v, p, example="3 or 3,5"),
              metavar="X[,X...]", help="Coordinate of sample 0, one for all axes or one per axis (e.g. 3,5).")
@click.option("--mode", default="noise", show_default=True, type=click.Choice(list(MODES), case_sensitive=False),
              help=_mode_help())
@click.option("--octaves", type=click.IntRange(1, MAX_OCTAVES),
              help=f"Bands of the fractal modes, 1 to {MAX_OCTAVES} (default {DEFAULT_OCTAVES}).")
@click.option("--lacunarity", type=click.FloatRange(min=0, min_open=True),
              help=f"Frequency ratio of successive bands (default {DEFAULT_LACUNARITY:g}).")
@click.option("--gain", type=float, help=f"Amplitude ratio of successive bands (default {DEFAULT_GAIN:g}).")
@click.option("--signal-offset", type=float,
              help=f"Offset c of --mode ridged ((c - |n|)^2, default {DEFAULT_RIDGED_OFFSET:g}) and hybrid (n + c, "
                   f"default {DEFAULT_HYBRID_OFFSET:g}).")
@click.option("--ridge-gain", type=click.FloatRange(min=0),
              help=f"Musgrave's gain of --mode ridged: band b is weighted by clamp(gain * band b-1, 0, 1) "
                   f"(default {DEFAULT_RIDGE_GAIN:g}).")
@click.option("--pingpong-strength", type=click.FloatRange(min=0, min_open=True),
              help=f"Strength k of --mode pingpong: bands folded at k (n + 1) (default {DEFAULT_PINGPONG_STRENGTH:g}).")
@click.option("--warp-amplitude", type=float,
              help=f"Displacement of --mode warp in lattice units (default {DEFAULT_WARP_AMPLITUDE:g}).")
@click.option("--cell-return", type=click.Choice(CELL_RETURNS, case_sensitive=False),
              help="What cellular noise returns: f1 (distance to the nearest feature point, default), f2 (the second "
                   "nearest), f2-f1, or value (the nearest point's cell value from the table).")
@click.option("--distance", type=click.Choice(DISTANCES, case_sensitive=False),
              help="Distance metric of cellular noise (default euclidean).")
@click.option("--jitter", type=click.FloatRange(0, 1),
              help="How far cellular feature points stray from their cell centres, 0 to 1 "
                   f"(default {DEFAULT_JITTER:g}: anywhere in the cell).")
@click.option("--dtype", type=click.Choice(DTYPES, case_sensitive=False),
              help="Sample type: uint16 maps the noise's range to 0..65535 (PNG: the only one); float32 or float64 "
                   "keep the values. Default: float32 for .zarr and .tif, the noise's own for .npy.")
@click.option("--chunks", callback=parse_chunks, metavar="N[xN...]",
              help="Block shape, one size for all axes or one per axis (sizes from 1 to --size): the Zarr chunks, "
                   f"the TIFF tiles (multiples of 16; default {DEFAULT_TILE}x{DEFAULT_TILE}) or the blocks a PNG is "
                   "computed in. Default: about 4 million samples (2048x2048, 128x128x128).")
@click.option("--scheduler", metavar="threads|processes|ADDRESS",
              help="Where .zarr and .tif blocks are computed: threads (default), processes, or the address of a "
                   "running dask.distributed scheduler (tcp://host:8786, tls://host:8786), which is trusted: a "
                   "scheduler runs code on its clients.")
@click.option("--scheduler-security", type=click.Path(dir_okay=False), metavar="FILE",
              help="Certificates of a tls:// --scheduler: a YAML or JSON file naming tls_ca_file, tls_client_cert "
                   "and tls_client_key (paths from the file's folder). Default: Dask's config "
                   "(distributed.comm.tls.*).")
@click.option("--output", "-o", required=True, type=click.Path(),
              help="image.png (16-bit), volume.npy, field.zarr (Zarr v3, chunked) or field.tif (tiled BigTIFF, 2D).")
@click.option("--overwrite", is_flag=True, help="Replace existing output files.")
def command(table, kind, seed, period, order, size, spacing, offset, mode, octaves, lacunarity, gain, signal_offset,
            ridge_gain, pingpong_strength, warp_amplitude, cell_return, distance, jitter, dtype, chunks, scheduler,
            scheduler_security, output, overwrite):
    """Render noise from TABLE or --kind to a 16-bit PNG (a stack for 3D), .npy, Zarr or tiled BigTIFF."""
    form = FORMATS.get(Path(output).suffix.lower())
    output = Path(output) if form == "zarr" else check_file_name(output)  # a store is a folder: r.zarr/ names it
    if form is None:
        raise InputError(
            f"--output {str(output)!r} must end in {', '.join(FORMATS)}; got suffix {output.suffix!r}"
        )
    dim = len(size)
    dtype = check_output_options(form, dim, dtype and dtype.lower(), chunks, scheduler)
    if form == "zarr":
        check_zarr_output(output, overwrite=overwrite)
    elif form != "png" or dim == 2:  # (a stack checks its slices itself)
        check_output(output, overwrite=overwrite)
    mode, kind = mode.lower(), kind and kind.lower()
    cellular = {"cell_return": cell_return and cell_return.lower(), "distance": distance and distance.lower(),
                "jitter": jitter}
    check_cellular(table, kind, mode, period, order, octaves, lacunarity, gain, cellular)
    check_combination(table, kind, seed, period, order, mode, octaves, lacunarity, gain)
    mode_options = {"--signal-offset": signal_offset, "--ridge-gain": ridge_gain,
                    "--pingpong-strength": pingpong_strength, "--warp-amplitude": warp_amplitude}
    check_mode_options(mode, mode_options)
    for name, values in (("--spacing", spacing), ("--offset", offset)):
        if values is not None and len(values) not in (1, dim):
            raise InputError(
                f"{name} has {len(values)} values; give one for all axes or {dim} (one per axis of --size)"
            )
    if chunks is not None and len(chunks) not in (1, dim):
        raise InputError(f"--chunks has {len(chunks)} sizes; give one for all axes or {dim} (one per axis of --size)")
    blocks = block_sizes(form, size, chunks)
    if form in BIG_FORMATS:
        require_big(form, scheduler)
    security = load_security(scheduler or "threads", scheduler_security)  # checked before any work
    if form == "png" and size[0] * size[1] > PNG_MAX_PIXELS:
        raise InputError(
            f"--size {'x'.join(map(str, size))}: a PNG of {size[0] * size[1]:,} pixels is beyond the "
            f"{PNG_MAX_PIXELS:,} a PNG reader opens by default (Pillow's decompression-bomb limit, "
            "MAX_IMAGE_PIXELS); write field.tif (tiled BigTIFF) or field.zarr instead "
            '(pip install "stabnoise[big]"), or .npy'
        )
    period = (DEFAULT_PERIOD if dim < 4 else DEFAULT_PERIOD_4D) if period is None else period
    order = DEFAULT_ORDER if order is None else int(order)
    octaves = DEFAULT_OCTAVES if octaves is None else octaves
    lacunarity = DEFAULT_LACUNARITY if lacunarity is None else lacunarity
    gain = DEFAULT_GAIN if gain is None else gain
    fractal = (0 if mode in ("noise", "cellular") else WARP_VALUES_PER_SAMPLE if mode == "warp"
               else FRACTAL_VALUES_PER_SAMPLE)
    check_render_memory(form, kind, table is not None, size, blocks, period, fractal, scheduler)

    cellular = {name: value for name, value in cellular.items() if value is not None}
    source, description, table_text = build_source(table, kind, seed, period, order, dim, cellular)
    spacing = None if spacing is None else (spacing * dim if len(spacing) == 1 else spacing)
    offset = offset * dim if len(offset) == 1 else offset
    loop = LoopNoise(source) if source.dim == dim + 1 else None  # a looping animation: time is the last axis
    period = source.period if loop is None else loop.period
    axes = grid_coordinates(size, dim, period, spacing=spacing, offset=offset)  # checks them before any work
    noise = source
    if mode == "cellular":
        noise = CellularNoise(source.table, bounds=source.range, **cellular)
        description = f"{cellular_text(noise)} of {description}"
    elif mode != "noise":
        space = axes if loop is None else axes[:-1]
        # a loop's time axis reaches no further than its circle (centre 0.5, radius r) in the table's axes
        reach = [float(np.max(np.abs(a))) for a in space] + ([] if loop is None else [loop.radius + 1.0])
        extent = max(reach)
        check_fractal(octaves, lacunarity, gain, source.range, extent, source.dim)
        noise = fractal_noise(mode, source, octaves=octaves, lacunarity=lacunarity, gain=gain, offset=signal_offset,
                              ridge_gain=ridge_gain, strength=pingpong_strength, amplitude=warp_amplitude)
        if mode == "warp":
            check_warp_reach(noise, extent)
    if loop is not None:
        noise = LoopNoise(noise, length=loop.length)
        description = f"a loop through the last two axes of {description}"
    spacing_used = default_spacing(noise.period, size) if spacing is None else list(spacing)
    grid = {"spacing": spacing, "offset": offset}
    shape_text = "x".join(map(str, size))
    if form == "npy":
        values = noise.grid(size, **grid, dtype=None if dtype == "uint16" else dtype)
        if dtype == "uint16":
            values = to_uint16(values, noise.range)
        with atomic_write(output, overwrite=overwrite) as temporary:
            with open(temporary, "wb") as stream:
                np.save(stream, values)
        click.echo(f"{output}: {shape_text} {values.dtype} {mode} of {description}")
        return
    metadata = {
        "software": f"stabnoise {__version__}",
        "version": __version__,
        "kind": kind or "table",
        "table": table_text,
        "description": description,
        "mode": mode,
        **({"octaves": octaves, "lacunarity": lacunarity, "gain": gain} if mode in FRACTAL_MODES else {}),
        **mode_settings(noise, mode),
        "range": [float(v) for v in noise.range],
        "spacing": [float(v) for v in spacing_used],
        "offset": [float(v) for v in offset],
        "dtype": dtype,
        "mapping": "value = lo + (hi - lo) * sample / 65535" if dtype == "uint16" else "sample = value",
        "points": "index (i_0, i_1, ...) is the point (offset_0 + i_0*spacing_0, offset_1 + i_1*spacing_1, ...)",
    }
    if form == "png":
        write_png(output, noise, size, grid, blocks, metadata, description, mode, overwrite)
        return
    field = noise.to_dask(size, chunks=blocks, **grid, dtype=None if dtype == "uint16" else dtype)
    if dtype == "uint16":
        field = field.map_blocks(to_uint16, noise.range, dtype=np.uint16)
    bar = chunk_bar(output, math.prod(len(b) for b in blocks))
    done = [0]

    def progress(count):
        done[0] += count
        bar.update(count)

    try:
        with open_scheduler(scheduler or "threads", security=security) as where:
            if form == "zarr":
                write_zarr(field, output, attributes=metadata, scheduler=where, overwrite=overwrite, progress=progress)
            else:
                write_tiff(field, output, tile=tiff_tile(chunks, size), metadata=metadata, scheduler=where,
                           overwrite=overwrite, progress=progress, software=metadata["software"])
    except KeyboardInterrupt:
        bar.close()
        if form != "zarr" or not (output / "zarr.json").is_file():
            raise
        click.echo(
            f"{output}: interrupted after {done[0]} of {bar.total} chunks; the store is marked incomplete "
            f"(attribute complete: false)", err=True,
        )
        return
    bar.close()
    click.echo(f"{output}: {shape_text} {dtype} in {bar.total} chunks, {mode} of {description}")


def check_output_options(form, dim, dtype, chunks, scheduler):
    """Refuse --dtype, --chunks and --scheduler where the output format cannot use them; return the dtype."""
    if form == "png":
        if dim not in (2, 3):
            raise InputError(f"--size {dim}D: a PNG needs 2 or 3 axes (write .npy or .zarr instead)")
        if dtype not in (None, "uint16"):
            raise InputError(f"--dtype {dtype} does not apply to a PNG: it holds 16-bit pixels (write .tif or .zarr)")
    if form == "tif":
        if dim != 2:
            raise InputError(f"--size has {dim} axes; a TIFF holds a 2D field (write .zarr for {dim}D)")
    if form == "npy" and chunks is not None:
        raise InputError("--chunks does not apply to .npy: it is written in one piece (write .zarr for chunks)")
    if form in ("png", "npy") and scheduler is not None:
        raise InputError(f"--scheduler does not apply to .{form}: it is computed here (write .zarr or .tif)")
    if scheduler is not None:
        check_scheduler(scheduler)
    return dtype or DEFAULT_DTYPES[form]


def require_big(form, scheduler):
    """Refuse a Zarr or TIFF render, before any work, when the ``big`` extra is not installed."""
    what = {"zarr": "Zarr output", "tif": "TIFF output"}[form]
    require_extra("dask.array", extra="big", needed_for=what, instead="write .npy or .png")
    require_extra({"zarr": "zarr", "tif": "tifffile"}[form], extra="big", needed_for=what,
                  instead="write .npy or .png")
    if scheduler is not None and check_scheduler(scheduler) not in LOCAL_SCHEDULERS:
        require_extra("distributed", extra="big", needed_for=f"--scheduler {scheduler}",
                      instead="use --scheduler threads or processes")


def block_sizes(form, size, chunks):
    """The blocks (sizes per axis) a render of `form` computes: --chunks checked against --size, or the default."""
    dim = len(size)
    if chunks is not None and len(chunks) == 1:
        chunks = chunks * dim
    if form == "tif":
        rows, cols = tiff_tile(chunks, size)
        # one task: a run of whole tiles of one tile row, about DEFAULT_CHUNK_SAMPLES samples
        run = cols * max(1, min(math.ceil(size[1] / cols), DEFAULT_CHUNK_SAMPLES // (rows * cols)))
        return check_chunks((min(rows, size[0]), min(run, size[1])), size)
    return check_chunks(chunks, size, name="--chunks")


def tiff_tile(chunks, size):
    """The TIFF tile shape: --chunks (one size or two, multiples of 16, within --size) or the default."""
    if chunks is None:
        return (DEFAULT_TILE, DEFAULT_TILE)
    chunks = chunks * 2 if len(chunks) == 1 else chunks
    check_chunks(chunks, size, name="--chunks")
    return check_tile(chunks, size)


def check_render_memory(form, kind, is_table, size, blocks, period, fractal, scheduler):
    """Refuse, before any work, a render whose estimated memory exceeds what is available."""
    samples = math.prod(size)
    block = math.prod(b[0] for b in blocks)
    if form == "npy":
        needed = estimate_memory(kind, is_table, samples, period, fractal)
    elif form == "png":  # the 16-bit image and one block in floats
        needed = PNG_BYTES_PER_PIXEL * samples + estimate_memory(kind, is_table, block, period, fractal)
    else:  # blocks in flight on this machine (a cluster's workers have their own memory)
        local = scheduler is None or check_scheduler(scheduler) in LOCAL_SCHEDULERS
        workers = local_workers() if local else 0
        needed = BLOCKS_IN_FLIGHT * workers * estimate_memory(kind, is_table, block, period, fractal)
    needed += table_memory(kind, period, len(size))
    with_table = f" with --period {period}" if kind in TABLE_VALUES_PER_ENTRY else ""
    check_memory(needed, f"--size {'x'.join(map(str, size))}{with_table}")


def chunk_bar(output, total):
    """The progress bar over a render's chunks (on a terminal, once a render passes half a second)."""
    from tqdm import tqdm

    return tqdm(total=total, unit="chunk", desc=output.name, delay=0.5, disable=None, leave=False)


def write_png(output, noise, size, grid, blocks, metadata, description, mode, overwrite):
    """Compute the grid block by block into 16-bit pixels and write them as a PNG (or a stack for 3D)."""
    text = {
        "Software": metadata["software"],
        "stabnoise:kind": description,
        "stabnoise:mode": mode if mode not in FRACTAL_MODES
        else f"{mode}, {metadata['octaves']} octaves, lacunarity {metadata['lacunarity']}, gain {metadata['gain']}"
        + "".join(f", {name.replace('_', ' ')} {metadata[name]:g}" for name in mode_settings(noise, mode)),
        "stabnoise:range": json.dumps(metadata["range"]),
        "stabnoise:mapping": "value = lo + (hi - lo) * pixel / 65535",
        "stabnoise:spacing": json.dumps(metadata["spacing"]),
        "stabnoise:offset": json.dumps(metadata["offset"]),
        "stabnoise:axes": "row r = axis 0, column c = axis 1: point (offset_0 + r*spacing_0, offset_1 + c*spacing_1)",
    }
    # only the 16-bit pixels are kept: each block of floats becomes pixels before the next is computed
    pixels = np.empty(size, dtype=np.uint16)
    bar = chunk_bar(output, math.prod(len(b) for b in blocks))
    for region, values in noise.grid_blocks(size, chunks=blocks, **grid):
        to_uint16(values, noise.range, out=pixels[region])
        bar.update(1)
    bar.close()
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
