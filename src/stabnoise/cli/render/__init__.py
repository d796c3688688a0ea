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

The command parses, checks, builds and writes through one module each: :mod:`.arguments` (parsed
values, the help generated from the noise-kind registry, the checks of what would be ignored),
:mod:`.source` (the noise and its memory) and :mod:`.formats` (one record per output format).
"""

from __future__ import annotations

import dataclasses
from typing import TYPE_CHECKING, Any

import click

from ...noise.base import NONPERIODIC_DEFAULT_SPACING, default_spacing
from ...noise.cellular import CELL_RETURNS, DEFAULT_JITTER, DISTANCES
from ...noise.fractal import DEFAULT_GAIN, DEFAULT_LACUNARITY, DEFAULT_OCTAVES, MAX_OCTAVES
from ...noise.multifractal import (
    DEFAULT_HYBRID_OFFSET,
    DEFAULT_PINGPONG_STRENGTH,
    DEFAULT_RIDGE_GAIN,
    DEFAULT_RIDGED_OFFSET,
)
from ...noise.warp import DEFAULT_WARP_AMPLITUDE
from ..options import SEED, output_option, overwrite_option, seed_option, size_option, table_argument
from .arguments import (
    DEFAULT_ORDER,
    DEFAULT_PERIOD,
    DEFAULT_PERIOD_4D,
    DEFAULT_TABLE_SEED,
    KINDS,
    MODES,
    check_counts,
    check_sources,
    check_variant,
    kind_help,
    mode_help,
    parse_chunks,
    parse_offset,
    parse_size,
    parse_spacing,
)
from .formats import (
    DEFAULT_TILE,
    DTYPES,
    OutputFormat,
    Render,
    block_sizes,
    check_options,
    check_render_memory,
    check_resources,
    check_target,
    metadata,
    output_format,
)
from .source import build_noise, build_source, mode_values

if TYPE_CHECKING:
    from pathlib import Path


@dataclasses.dataclass(frozen=True)
class _Options:
    """The command's options as click parsed them (each None when not given, unless it has a default)."""

    table: str | None
    kind: str | None
    seed: int | None
    variant: int | None
    period: int | None
    order: str | None
    size: tuple[int, ...]
    spacing: tuple[float, ...] | None
    offset: tuple[float, ...]
    mode: str
    octaves: int | None
    lacunarity: float | None
    gain: float | None
    signal_offset: float | None
    ridge_gain: float | None
    pingpong_strength: float | None
    warp_amplitude: float | None
    cell_return: str | None
    distance: str | None
    jitter: float | None
    dtype: str | None
    chunks: tuple[int, ...] | None
    scheduler: str | None
    scheduler_security: str | None
    output: str
    overwrite: bool


@dataclasses.dataclass(frozen=True)
class _Plan:
    """What the checks settle before any noise is computed."""

    form: OutputFormat
    output: Path
    dtype: str | None
    mode: str
    kind: str | None
    cellular: dict[str, Any]
    bands: dict[str, Any]
    variant: int | None
    variant_option: str
    blocks: Any
    security: Any
    period: int
    order: int


@click.command("render")
@table_argument(required=False)
@click.option("--kind", type=click.Choice(KINDS, case_sensitive=False), help=kind_help())
@seed_option(
    f"Seed of --kind (value/wavelet default {DEFAULT_TABLE_SEED}; perlin default: Perlin's permutation), "
    "0 to 2**64-1. With a TABLE: the deprecated spelling of --variant."
)
@click.option(
    "--variant",
    type=SEED,
    help="One of TABLE's variants that keep its measures (cyclic shifts and rotations of the lattice; "
    "default: the table as it is), 0 to 2**64-1.",
)
@click.option(
    "--period",
    type=click.IntRange(min=2, max=4096),
    help=f"Table size per axis of --kind value and wavelet (even for wavelet; default {DEFAULT_PERIOD}, "
    f"{DEFAULT_PERIOD_4D} in 4D).",
)
@click.option(
    "--order",
    type=click.Choice(["2", "3"]),
    help=f"B-spline order of table noise: 2 quadratic (the paper's), 3 cubic (default {DEFAULT_ORDER}).",
)
@size_option(
    default="1024x1024",
    show_default=True,
    callback=parse_size,
    help="Samples per axis, axis 0 first: ROWSxCOLS, ROWSxCOLSxSLICES or four sizes (4D). With one "
    "axis fewer than TABLE, a looping animation: the last size is frames, time running once "
    "around a circle through the table's last two axes, the others tiling (default-4d --size "
    "256x256x64: 64 frames of a 256x256 texture that tiles and loops).",
)
@click.option(
    "--spacing",
    callback=parse_spacing,
    metavar="S[,S...]",
    help="Lattice units per sample, one for all axes or one per axis (default: one whole period over the "
    f"image, so it tiles; {NONPERIODIC_DEFAULT_SPACING} for noise without a period).",
)
@click.option(
    "--offset",
    default="0",
    show_default=True,
    callback=parse_offset,
    metavar="X[,X...]",
    help="Coordinate of sample 0, one for all axes or one per axis (e.g. 3,5).",
)
@click.option(
    "--mode", default="noise", show_default=True, type=click.Choice(list(MODES), case_sensitive=False), help=mode_help()
)
@click.option(
    "--octaves",
    type=click.IntRange(1, MAX_OCTAVES),
    help=f"Bands of the fractal modes, 1 to {MAX_OCTAVES} (default {DEFAULT_OCTAVES}).",
)
@click.option(
    "--lacunarity",
    type=click.FloatRange(min=0, min_open=True),
    help=f"Frequency ratio of successive bands (default {DEFAULT_LACUNARITY:g}).",
)
@click.option("--gain", type=float, help=f"Amplitude ratio of successive bands (default {DEFAULT_GAIN:g}).")
@click.option(
    "--signal-offset",
    type=float,
    help=f"Offset c of --mode ridged ((c - |n|)^2, default {DEFAULT_RIDGED_OFFSET:g}) and hybrid (n + c, "
    f"default {DEFAULT_HYBRID_OFFSET:g}).",
)
@click.option(
    "--ridge-gain",
    type=click.FloatRange(min=0),
    help=f"Musgrave's gain of --mode ridged: band b is weighted by clamp(gain * band b-1, 0, 1) "
    f"(default {DEFAULT_RIDGE_GAIN:g}).",
)
@click.option(
    "--pingpong-strength",
    type=click.FloatRange(min=0, min_open=True),
    help=f"Strength k of --mode pingpong: bands folded at k (n + 1) (default {DEFAULT_PINGPONG_STRENGTH:g}).",
)
@click.option(
    "--warp-amplitude",
    type=float,
    help=f"Displacement of --mode warp in lattice units (default {DEFAULT_WARP_AMPLITUDE:g}).",
)
@click.option(
    "--cell-return",
    type=click.Choice(CELL_RETURNS, case_sensitive=False),
    help="What cellular noise returns: f1 (distance to the nearest feature point, default), f2 (the second "
    "nearest), f2-f1, or value (the nearest point's cell value from the table).",
)
@click.option(
    "--distance",
    type=click.Choice(DISTANCES, case_sensitive=False),
    help="Distance metric of cellular noise (default euclidean).",
)
@click.option(
    "--jitter",
    type=click.FloatRange(0, 1),
    help="How far cellular feature points stray from their cell centres, 0 to 1 "
    f"(default {DEFAULT_JITTER:g}: anywhere in the cell).",
)
@click.option(
    "--dtype",
    type=click.Choice(DTYPES, case_sensitive=False),
    help="Sample type: uint16 maps the noise's range to 0..65535 (PNG: the only one); float32 or float64 "
    "keep the values. Default: float32 for .zarr and .tif, the noise's own for .npy.",
)
@click.option(
    "--chunks",
    callback=parse_chunks,
    metavar="N[xN...]",
    help="Block shape, one size for all axes or one per axis (sizes from 1 to --size): the Zarr chunks, "
    f"the TIFF tiles (multiples of 16; default {DEFAULT_TILE}x{DEFAULT_TILE}) or the blocks a PNG is "
    "computed in. Default: about 4 million samples (2048x2048, 128x128x128).",
)
@click.option(
    "--scheduler",
    metavar="threads|processes|ADDRESS",
    help="Where .zarr and .tif blocks are computed: threads (default), processes, or the address of a "
    "running dask.distributed scheduler (tcp://host:8786, tls://host:8786), which is trusted: a "
    "scheduler runs code on its clients.",
)
@click.option(
    "--scheduler-security",
    type=click.Path(dir_okay=False),
    metavar="FILE",
    help="Certificates of a tls:// --scheduler: a YAML or JSON file naming tls_ca_file, tls_client_cert "
    "and tls_client_key (paths from the file's folder). Default: Dask's config "
    "(distributed.comm.tls.*).",
)
@output_option("image.png (16-bit), volume.npy, field.zarr (Zarr v3, chunked) or field.tif (tiled BigTIFF, 2D).")
@overwrite_option()
def command(**options: Any) -> None:
    """Render noise from TABLE or --kind to a 16-bit PNG (a stack for 3D), .npy, Zarr or tiled BigTIFF."""
    given = _Options(**options)
    line, to_stderr = _write(given, _plan(given))
    click.echo(line, err=to_stderr)


def _plan(o: _Options) -> _Plan:
    """Every check, in the order the messages are pinned, before any noise is computed."""
    form, output = output_format(o.output)
    dim = len(o.size)
    dtype = check_options(form, dim, o.dtype and o.dtype.lower(), o.chunks, o.scheduler)
    check_target(form, output, dim, o.overwrite)
    mode, kind = o.mode.lower(), o.kind and o.kind.lower()
    cellular = {
        "cell_return": o.cell_return and o.cell_return.lower(),
        "distance": o.distance and o.distance.lower(),
        "jitter": o.jitter,
    }
    bands = {"octaves": o.octaves, "lacunarity": o.lacunarity, "gain": o.gain}
    modal = {
        "--signal-offset": o.signal_offset,
        "--ridge-gain": o.ridge_gain,
        "--pingpong-strength": o.pingpong_strength,
        "--warp-amplitude": o.warp_amplitude,
    }
    check_sources(o.table, kind, o.seed, o.period, o.order, mode, bands, cellular, modal)
    variant, variant_option = check_variant(o.table, kind, o.seed, o.variant)
    check_counts(dim, spacing=o.spacing, offset=o.offset, chunks=o.chunks)
    blocks = block_sizes(form, o.size, o.chunks)
    security = check_resources(form, o.size, o.scheduler, o.scheduler_security)
    period = (DEFAULT_PERIOD if dim < 4 else DEFAULT_PERIOD_4D) if o.period is None else o.period
    order = DEFAULT_ORDER if o.order is None else int(o.order)
    bands = {
        "octaves": DEFAULT_OCTAVES if o.octaves is None else o.octaves,
        "lacunarity": DEFAULT_LACUNARITY if o.lacunarity is None else o.lacunarity,
        "gain": DEFAULT_GAIN if o.gain is None else o.gain,
    }
    check_render_memory(form, kind, o.table is not None, o.size, blocks, period, mode_values(mode), o.scheduler)
    cellular = {name: value for name, value in cellular.items() if value is not None}
    return _Plan(
        form, output, dtype, mode, kind, cellular, bands, variant, variant_option, blocks, security, period, order
    )


def _write(o: _Options, plan: _Plan) -> tuple[str, bool]:
    """Build the noise of a checked plan and write it; the line to print and whether it goes to stderr."""
    dim = len(o.size)
    source, description, table_text = build_source(
        o.table, plan.kind, o.seed, plan.period, plan.order, dim, plan.cellular, plan.variant, plan.variant_option
    )
    spacing = None if o.spacing is None else (o.spacing * dim if len(o.spacing) == 1 else o.spacing)
    offset = o.offset * dim if len(o.offset) == 1 else o.offset
    modal = {
        "signal_offset": o.signal_offset,
        "ridge_gain": o.ridge_gain,
        "strength": o.pingpong_strength,
        "amplitude": o.warp_amplitude,
    }
    noise, description = build_noise(
        source, description, plan.mode, o.size, spacing, offset, plan.cellular, plan.bands, modal
    )
    spacing_used = default_spacing(noise.period, o.size) if spacing is None else list(spacing)
    settings = metadata(
        noise, plan.kind, table_text, description, plan.mode, plan.bands, spacing_used, offset, plan.dtype
    )
    render = Render(
        plan.output,
        noise,
        o.size,
        {"spacing": spacing, "offset": offset},
        plan.blocks,
        plan.dtype,
        plan.mode,
        description,
        settings,
        o.chunks,
        o.scheduler,
        plan.security,
        o.overwrite,
    )
    return plan.form.write(render)
