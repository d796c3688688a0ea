"""``render``'s output formats, one record each.

A record holds the suffixes that choose it, its default dtype, what it refuses, its memory estimate and
its writer (.npy in one piece, PNG block by block into 16-bit pixels, Zarr and tiled TIFF chunk by chunk
on a scheduler).
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
from collections.abc import Callable, Iterable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..._validation import InputError
from ..._version import __version__
from ...io.files import atomic_write, atomic_write_group, check_file_name, check_output
from ...io.images import PNG_MAX_PIXELS, save_png16, to_uint16, write_png16
from ...io.schedulers import LOCAL_SCHEDULERS, check_scheduler, local_workers, open_scheduler
from ...io.schedulers import scheduler_security as load_security
from ...io.tiff import check_tile, write_tiff
from ...io.zarr_store import check_zarr_output, write_zarr
from ...noise import FRACTAL_MODES
from ...noise.base import DEFAULT_CHUNK_SAMPLES, check_chunks
from ..options import check_memory, require_extra
from .source import TABLE_VALUES_PER_ENTRY, estimate_memory, mode_settings, table_memory

if TYPE_CHECKING:
    import dask.array as da
    from distributed.security import Security

    from ...io.schedulers import Scheduler
    from ...noise.base import Noise

#: --dtype choices.
DTYPES = ("float32", "float64", "uint16")
#: TIFF tile size per axis when --chunks is not given (GDAL's and most GIS tools' usual tiles are 256-512).
DEFAULT_TILE = 512
# A PNG keeps its 16-bit pixels (Pillow saves them from the same memory) beside one block in floats.
# Zarr and TIFF hold blocks only: about two per worker (one computing, one being compressed or waiting
# to be written).
PNG_BYTES_PER_PIXEL = 2
BLOCKS_IN_FLIGHT = 2


@dataclasses.dataclass(frozen=True)
class Render:
    """A render whose checks have passed: the noise, where and how it is written."""

    output: Path
    noise: Noise
    size: tuple[int, ...]
    grid: dict
    blocks: tuple[tuple[int, ...], ...]
    dtype: str | None
    mode: str
    description: str
    metadata: dict
    chunks: tuple[int, ...] | None
    scheduler: str | None
    security: Security | None
    overwrite: bool


@dataclasses.dataclass(frozen=True)
class OutputFormat:
    """An output format: how it is chosen, what it refuses, what it costs in memory and how it is written.

    `memory` is ``(samples, block, per_sample, scheduler) -> bytes`` with ``per_sample(n)`` the bytes of
    computing n samples; `write` is ``(render) -> (line, to_stderr)``, the line the command prints.
    """

    name: str
    suffixes: tuple[str, ...]
    default_dtype: str | None
    memory: Callable[[int, int, Callable[[int], float], str | None], float]
    write: Callable[[Render], tuple[str, bool]]
    dims_error: str | None = None  # refusal of a --size of another number of axes than `dims`
    dims: tuple[int, ...] | None = None
    dtype_error: str | None = None  # refusal of a --dtype other than uint16
    chunks_error: str | None = None  # refusal of --chunks
    scheduled: bool = False  # computed on --scheduler
    modules: tuple[str, ...] = ()  # of the ``big`` extra
    title: str = ""  # what needs those modules
    folder: bool = False


def check_options(
    form: OutputFormat,
    dim: int,
    dtype: str | None,
    chunks: tuple[int, ...] | None,
    scheduler: str | None,
) -> str | None:
    """Refuse --dtype, --chunks and --scheduler where `form` cannot use them; return the dtype."""
    if form.dims is not None and dim not in form.dims:
        raise InputError(form.dims_error.format(dim=dim))  # type: ignore[union-attr]  # given with dims
    if form.dtype_error is not None and dtype not in (None, "uint16"):
        raise InputError(form.dtype_error.format(dtype=dtype))
    if form.chunks_error is not None and chunks is not None:
        raise InputError(form.chunks_error)
    if not form.scheduled and scheduler is not None:
        raise InputError(f"--scheduler does not apply to .{form.name}: it is computed here (write .zarr or .tif)")
    if scheduler is not None:
        check_scheduler(scheduler)
    return dtype or form.default_dtype


def check_target(form: OutputFormat, output: Path, dim: int, overwrite: bool) -> None:
    """Refuse an output that exists (unless `overwrite`) or cannot be written; a PNG stack checks its slices."""
    if form.folder:
        check_zarr_output(output, overwrite=overwrite)
    elif form.name != "png" or dim == 2:
        check_output(output, overwrite=overwrite)


def check_resources(
    form: OutputFormat,
    size: Sequence[int],
    scheduler: str | None,
    security_file: str | None,
) -> Security | None:
    """Refuse, before any work, a format whose extra is missing or a PNG too big to open; return the security."""
    if form.modules:
        for module in ("dask.array", *form.modules):
            require_extra(module, extra="big", needed_for=form.title, instead="write .npy or .png")
        if scheduler is not None and check_scheduler(scheduler) not in LOCAL_SCHEDULERS:
            require_extra(
                "distributed",
                extra="big",
                needed_for=f"--scheduler {scheduler}",
                instead="use --scheduler threads or processes",
            )
    security = load_security(scheduler or "threads", security_file)  # checked before any work
    if form.name == "png" and size[0] * size[1] > PNG_MAX_PIXELS:
        raise InputError(
            f"--size {'x'.join(map(str, size))}: a PNG of {size[0] * size[1]:,} pixels is beyond the "
            f"{PNG_MAX_PIXELS:,} a PNG reader opens by default (Pillow's decompression-bomb limit, "
            "MAX_IMAGE_PIXELS); write field.tif (tiled BigTIFF) or field.zarr instead "
            '(pip install "stabnoise[big]"), or .npy'
        )
    return security


def block_sizes(form: OutputFormat, size: Sequence[int], chunks: tuple[int, ...] | None) -> tuple[tuple[int, ...], ...]:
    """The blocks (sizes per axis) a render of `form` computes: --chunks checked against --size, or the default."""
    dim = len(size)
    if chunks is not None and len(chunks) == 1:
        chunks = chunks * dim
    if form.name == "tif":
        rows, cols = tiff_tile(chunks, size)
        # one task: a run of whole tiles of one tile row, about DEFAULT_CHUNK_SAMPLES samples
        run = cols * max(1, min(math.ceil(size[1] / cols), DEFAULT_CHUNK_SAMPLES // (rows * cols)))
        return check_chunks((min(rows, size[0]), min(run, size[1])), size)
    return check_chunks(chunks, size, name="--chunks")


def tiff_tile(chunks: tuple[int, ...] | None, size: Sequence[int]) -> tuple[int, int]:
    """The TIFF tile shape: --chunks (one size or two, multiples of 16, within --size) or the default."""
    if chunks is None:
        return (DEFAULT_TILE, DEFAULT_TILE)
    chunks = chunks * 2 if len(chunks) == 1 else chunks
    check_chunks(chunks, size, name="--chunks")
    return check_tile(chunks, size)


def check_render_memory(
    form: OutputFormat,
    kind: str | None,
    is_table: bool,
    size: Sequence[int],
    blocks: Sequence[Sequence[int]],
    period: int,
    fractal: int,
    scheduler: str | None,
) -> None:
    """Refuse, before any work, a render whose estimated memory exceeds what is available."""

    def per_sample(samples: int) -> float:
        return estimate_memory(kind, is_table, samples, period, fractal)

    needed = form.memory(math.prod(size), math.prod(b[0] for b in blocks), per_sample, scheduler)
    needed += table_memory(kind, period, len(size))
    with_table = f" with --period {period}" if kind in TABLE_VALUES_PER_ENTRY else ""
    check_memory(needed, f"--size {'x'.join(map(str, size))}{with_table}")


def metadata(
    noise: Noise,
    kind: str | None,
    table_text: str,
    description: str,
    mode: str,
    bands: Mapping[str, object],
    spacing: Iterable[float],
    offset: Iterable[float],
    dtype: str | None,
) -> dict:
    """What a PNG, Zarr store or TIFF records about its noise and grid."""
    return {
        "software": f"stabnoise {__version__}",
        "version": __version__,
        "kind": kind or "table",
        "table": table_text,
        "description": description,
        "mode": mode,
        **(bands if mode in FRACTAL_MODES else {}),
        **mode_settings(noise, mode),
        "range": [float(v) for v in noise.range],
        "spacing": [float(v) for v in spacing],
        "offset": [float(v) for v in offset],
        "dtype": dtype,
        "mapping": "value = lo + (hi - lo) * sample / 65535" if dtype == "uint16" else "sample = value",
        "points": "index (i_0, i_1, ...) is the point (offset_0 + i_0*spacing_0, offset_1 + i_1*spacing_1, ...)",
    }


def chunk_bar(output: Path, total: int) -> Any:
    """The progress bar over a render's chunks (on a terminal, once a render passes half a second)."""
    from tqdm import tqdm  # type: ignore[import-untyped]  # no type stubs are installed for tqdm

    return tqdm(total=total, unit="chunk", desc=output.name, delay=0.5, disable=None, leave=False)


def write_npy(render: Render) -> tuple[str, bool]:
    """Compute the whole grid and save it as one .npy file."""
    dtype = render.dtype
    values = render.noise.grid(render.size, **render.grid, dtype=None if dtype == "uint16" else dtype)
    if dtype == "uint16":
        values = to_uint16(values, render.noise.range)
    with atomic_write(render.output, overwrite=render.overwrite) as temporary:
        with open(temporary, "wb") as stream:
            np.save(stream, values)
    shape_text = "x".join(map(str, render.size))
    return f"{render.output}: {shape_text} {values.dtype} {render.mode} of {render.description}", False


def write_png(render: Render) -> tuple[str, bool]:
    """Compute the grid block by block into 16-bit pixels and write them as a PNG (or a stack for 3D)."""
    output, noise, size, mode, description, meta = (
        render.output,
        render.noise,
        render.size,
        render.mode,
        render.description,
        render.metadata,
    )
    text = {
        "Software": meta["software"],
        "stabnoise:kind": description,
        "stabnoise:mode": mode
        if mode not in FRACTAL_MODES
        else f"{mode}, {meta['octaves']} octaves, lacunarity {meta['lacunarity']}, gain {meta['gain']}"
        + "".join(f", {name.replace('_', ' ')} {meta[name]:g}" for name in mode_settings(noise, mode)),
        "stabnoise:range": json.dumps(meta["range"]),
        "stabnoise:mapping": "value = lo + (hi - lo) * pixel / 65535",
        "stabnoise:spacing": json.dumps(meta["spacing"]),
        "stabnoise:offset": json.dumps(meta["offset"]),
        "stabnoise:axes": "row r = axis 0, column c = axis 1: point (offset_0 + r*spacing_0, offset_1 + c*spacing_1)",
    }
    # only the 16-bit pixels are kept: each block of floats becomes pixels before the next is computed
    pixels = np.empty(size, dtype=np.uint16)
    bar = chunk_bar(output, math.prod(len(b) for b in render.blocks))
    for region, values in noise.grid_blocks(size, chunks=render.blocks, **render.grid):
        to_uint16(values, noise.range, out=pixels[region])
        bar.update(1)
    bar.close()
    if pixels.ndim == 2:
        write_png16(output, pixels, text, overwrite=render.overwrite)
        return f"{output}: {size[0]} rows x {size[1]} columns, 16-bit, {mode} of {description}", False
    paths = [output.with_name(f"{output.stem}_{k:04d}{output.suffix}") for k in range(pixels.shape[2])]
    with atomic_write_group(paths, overwrite=render.overwrite) as temporaries:  # every slice or none
        for k, temporary in enumerate(temporaries):
            save_png16(temporary, pixels[:, :, k], {**text, "stabnoise:slice": f"axis 2 index {k} of {len(paths)}"})
    return (
        f"{paths[0]} .. {paths[-1].name}: {len(paths)} slices of {size[0]}x{size[1]}, 16-bit, {mode} of {description}"
    ), False


def _store_zarr(render: Render, field: da.Array, where: Scheduler, progress: Callable[[int], object]) -> None:
    write_zarr(
        field, render.output, attributes=render.metadata, scheduler=where, overwrite=render.overwrite, progress=progress
    )


def _store_tiff(render: Render, field: da.Array, where: Scheduler, progress: Callable[[int], object]) -> None:
    write_tiff(
        field,
        render.output,
        tile=tiff_tile(render.chunks, render.size),
        metadata=render.metadata,
        scheduler=where,
        overwrite=render.overwrite,
        progress=progress,
        software=render.metadata["software"],
    )


#: Writes a render's dask field on a scheduler, calling the progress with each count of chunks finished.
Store = Callable[["Render", "da.Array", "Scheduler", Callable[[int], object]], None]


def write_chunked(render: Render, store: Store) -> tuple[str, bool]:
    """Compute the grid's blocks on the scheduler and `store` them chunk by chunk (a Zarr store or a TIFF)."""
    output, noise, dtype = render.output, render.noise, render.dtype
    field = noise.to_dask(render.size, chunks=render.blocks, **render.grid, dtype=None if dtype == "uint16" else dtype)
    if dtype == "uint16":
        field = field.map_blocks(to_uint16, noise.range, dtype=np.uint16)
    bar = chunk_bar(output, math.prod(len(b) for b in render.blocks))
    done = [0]

    def progress(count: int) -> None:
        done[0] += count
        bar.update(count)

    try:
        with open_scheduler(render.scheduler or "threads", security=render.security) as where:
            store(render, field, where, progress)
    except KeyboardInterrupt:
        bar.close()
        if store is not _store_zarr or not (output / "zarr.json").is_file():
            raise
        return (
            f"{output}: interrupted after {done[0]} of {bar.total} chunks; the store is marked incomplete "
            f"(attribute complete: false)"
        ), True
    bar.close()
    shape_text = "x".join(map(str, render.size))
    return f"{output}: {shape_text} {dtype} in {bar.total} chunks, {render.mode} of {render.description}", False


def _in_one_piece(samples: int, block: int, per_sample: Callable[[int], float], scheduler: str | None) -> float:
    return per_sample(samples)


def _pixels_and_a_block(  # the 16-bit image and one block in floats
    samples: int,
    block: int,
    per_sample: Callable[[int], float],
    scheduler: str | None,
) -> float:
    return PNG_BYTES_PER_PIXEL * samples + per_sample(block)


def _blocks_in_flight(  # on this machine (a cluster's workers have their own)
    samples: int,
    block: int,
    per_sample: Callable[[int], float],
    scheduler: str | None,
) -> float:
    local = scheduler is None or check_scheduler(scheduler) in LOCAL_SCHEDULERS
    return BLOCKS_IN_FLIGHT * (local_workers() if local else 0) * per_sample(block)


_NPY = OutputFormat(
    "npy",
    (".npy",),
    None,
    _in_one_piece,
    write_npy,
    chunks_error="--chunks does not apply to .npy: it is written in one piece (write .zarr for chunks)",
)
_PNG = OutputFormat(
    "png",
    (".png",),
    "uint16",
    _pixels_and_a_block,
    write_png,
    dims=(2, 3),
    dims_error="--size {dim}D: a PNG needs 2 or 3 axes (write .npy or .zarr instead)",
    dtype_error="--dtype {dtype} does not apply to a PNG: it holds 16-bit pixels (write .tif or .zarr)",
)
_ZARR = OutputFormat(
    "zarr",
    (".zarr",),
    "float32",
    _blocks_in_flight,
    lambda render: write_chunked(render, _store_zarr),
    scheduled=True,
    modules=("zarr",),
    title="Zarr output",
    folder=True,
)
_TIF = OutputFormat(
    "tif",
    (".tif", ".tiff"),
    "float32",
    _blocks_in_flight,
    lambda render: write_chunked(render, _store_tiff),
    dims=(2,),
    dims_error="--size has {dim} axes; a TIFF holds a 2D field (write .zarr for {dim}D)",
    scheduled=True,
    modules=("tifffile",),
    title="TIFF output",
)
#: The output formats by name; .zarr and .tif need the ``big`` extra.
OUTPUT_FORMATS = {form.name: form for form in (_PNG, _NPY, _ZARR, _TIF)}
#: The format of each output suffix.
SUFFIXES = {suffix: form for form in OUTPUT_FORMATS.values() for suffix in form.suffixes}


def output_format(output: str | os.PathLike[str]) -> tuple[OutputFormat, Path]:
    """The format `output`'s suffix names, and the output as a path (a store is a folder: r.zarr/ names it)."""
    form = SUFFIXES.get(Path(output).suffix.lower())
    output = Path(output) if form is not None and form.folder else check_file_name(output)
    if form is None:
        raise InputError(f"--output {str(output)!r} must end in {', '.join(SUFFIXES)}; got suffix {output.suffix!r}")
    return form, output
