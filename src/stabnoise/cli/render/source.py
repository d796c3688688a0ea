"""``render``'s noise: the source a TABLE or a --kind names, the mode over it, and their memory.

The source comes from the noise-kind registry; a source with one axis more than --size is looped.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..._validation import InputError
from ...defaults import open_table
from ...noise import KINDS as NOISE_KINDS
from ...noise import LoopNoise, TableNoise, builtin_noise, fractal_noise
from ...noise.base import grid_coordinates
from ...noise.cellular import CellularNoise
from ...noise.perlin import PerlinNoise
from ..options import FLOAT64_BYTES, POINTWISE_VALUES_PER_SAMPLE, SEPARABLE_VALUES_PER_SAMPLE
from .arguments import DEFAULT_TABLE_SEED, check_fractal, check_warp_reach

if TYPE_CHECKING:
    from ...noise.base import Noise

# fbm/turbulence add their running sum; a warp evaluates its source point by point at displaced
# points (the points and the displacement, d values each, and one component's fBm at a time).
FRACTAL_VALUES_PER_SAMPLE = 1
WARP_VALUES_PER_SAMPLE = POINTWISE_VALUES_PER_SAMPLE + 12
# Building a --kind table, in float64 values per entry (measured the same way on 256^3 tables):
# value noise keeps the random table and its padded copy; the wavelet tile about four copies.
TABLE_VALUES_PER_ENTRY: dict[str | None, int] = {"value": 2, "wavelet": 5}


def mode_values(mode: str) -> int:
    """Float64 values per sample that `mode` adds to its source's."""
    if mode in ("noise", "cellular"):
        return 0
    return WARP_VALUES_PER_SAMPLE if mode == "warp" else FRACTAL_VALUES_PER_SAMPLE


def estimate_memory(kind: str | None, is_table: bool, samples: int, period: int, fractal: int) -> float:
    """Peak bytes a grid of `samples` samples is expected to need (see the constants above)."""
    separable = is_table or kind in TABLE_VALUES_PER_ENTRY
    per_sample = SEPARABLE_VALUES_PER_SAMPLE if separable else POINTWISE_VALUES_PER_SAMPLE
    per_sample += fractal  # values per sample the combinator adds
    return per_sample * samples * FLOAT64_BYTES


def table_memory(kind: str | None, period: int, dim: int) -> float:
    """Bytes of building the table of a --kind (none for a TABLE or Perlin's kinds)."""
    return TABLE_VALUES_PER_ENTRY.get(kind, 0) * period**dim * FLOAT64_BYTES


def build_source(
    table: str | None,
    kind: str | None,
    seed: int | None,
    period: int,
    order: int,
    dim: int,
    cellular: Mapping[str, Any] | None = None,
    variant: int | None = None,
    variant_option: str = "--variant",
) -> tuple[Noise, str, str]:
    """The single-band noise named by the options, its description, and what its table is (for metadata).

    A TABLE may have one axis more than --size: the render is then a looping animation (:class:`LoopNoise`).
    `variant` picks one of a TABLE's variants (`variant_option` names the option that gave it), `seed`
    seeds a --kind.
    """
    noise: Noise
    if table is not None:
        loaded = open_table(table)
        if loaded.values.ndim not in (dim, dim + 1):
            raise InputError(
                f"--size has {dim} axes but TABLE {table!r} has {loaded.values.ndim} (shape {loaded.values.shape}); "
                f"give {loaded.values.ndim} sizes, or {loaded.values.ndim - 1} for a looping animation"
            )
        name = Path(table).name
        noise = TableNoise(loaded, order=order)
        if variant is not None:  # one of the table's variants that keep its measures
            noise = noise.with_variant(noise.variants_of().choose(variant, name=variant_option))
            name = f"{name}, variant {variant} ({noise.variant})"
        return noise, f"table {name}", name
    # without a TABLE there is a --kind (check_combination refuses neither)
    if "period" in NOISE_KINDS[kind].options:  # type: ignore[index]
        seed = DEFAULT_TABLE_SEED if seed is None else seed
        noise = builtin_noise(kind, dim=dim, rng=seed, period=period, order=order)  # type: ignore[arg-type]
        shape = "x".join(map(str, noise.period))
        return noise, f"{kind} noise, table {shape}, seed {seed}", f"{shape}, seed {seed}"
    if kind == "cellular":
        noise = builtin_noise(kind, dim=dim, rng=seed, **(cellular or {}))
        seeded = f"seed {seed}" if seed is not None else "the default shifts"
        # --kind cellular is a CellularNoise
        return noise, f"{cellular_text(noise)} of the shipped {dim}D table, {seeded}", seeded  # type: ignore[arg-type]
    noise = builtin_noise(kind, dim=dim, rng=seed)  # type: ignore[arg-type]
    if not isinstance(noise, PerlinNoise):  # FastNoiseLite's kinds
        seeded = f"seed {seed}" if seed is not None else "its default seed"
        return noise, f"{NOISE_KINDS[kind].description}, {seeded}", seeded  # type: ignore[index]
    seeded = f"seed {seed}" if seed is not None else "Perlin's permutation"
    return noise, f"{noise.kind} Perlin noise, " + seeded, seeded


def cellular_text(noise: CellularNoise) -> str:
    """What a cellular noise draws, for the output's description."""
    return f"cellular noise ({noise.cell_return}, {noise.distance}, jitter {noise.jitter:g})"


def mode_settings(noise: Noise, mode: str) -> dict:
    """The combinator's own settings as used (ridged/hybrid offset, ridge gain, ping-pong strength, warp amplitude)."""
    if mode in ("noise", "fbm", "turbulence", "cellular"):
        return {}
    if isinstance(noise, LoopNoise):  # a looping animation: the settings are the looped combinator's
        noise = noise.source
    names = (
        {"warp_amplitude": "amplitude"}
        if mode == "warp"
        else {"signal_offset": "offset", "ridge_gain": "ridge_gain", "pingpong_strength": "strength"}
    )
    return {key: float(getattr(noise, name)) for key, name in names.items() if getattr(noise, name) is not None}


def build_noise(
    source: Noise,
    description: str,
    mode: str,
    size: Sequence[int],
    spacing: Sequence[float] | None,
    offset: Sequence[float],
    cellular: Mapping[str, Any],
    bands: Mapping[str, Any],
    modal: Mapping[str, Any],
) -> tuple[Noise, str]:
    """The noise `mode` draws over `source` on the grid of `size`, and its description.

    `bands` holds octaves, lacunarity and gain, `modal` the combinator's own options by their registry
    names (None meaning the default), `cellular` the cellular options given. A `source` with one axis more
    than `size` is looped through its last two axes. The grid's coordinates and the combinator's reach are
    checked before any noise is computed.
    """
    dim = len(size)
    loop = LoopNoise(source) if source.dim == dim + 1 else None  # a looping animation: time is the last axis
    period = source.period if loop is None else loop.period
    axes = grid_coordinates(size, dim, period, spacing=spacing, offset=offset)  # checks them before any work
    noise = source
    if mode == "cellular":
        # --mode cellular draws over a TABLE, whose noise is a TableNoise
        noise = CellularNoise(source.table, bounds=source.range, **cellular)  # type: ignore[attr-defined]
        description = f"{cellular_text(noise)} of {description}"
    elif mode != "noise":
        space = axes if loop is None else axes[:-1]
        # a loop's time axis reaches no further than its circle (centre 0.5, radius r) in the table's axes
        reach = [float(np.max(np.abs(a))) for a in space] + ([] if loop is None else [loop.radius + 1.0])
        extent = max(reach)
        # bands holds the three values octaves, lacunarity and gain
        check_fractal(*bands.values(), source.range, extent, source.dim)  # type: ignore[call-arg]
        noise = fractal_noise(mode, source, **bands, **modal)
        if mode == "warp":
            check_warp_reach(noise, extent)  # type: ignore[arg-type]  # --mode warp is a DomainWarpNoise
    if loop is not None:
        noise = LoopNoise(noise, length=loop.length)
        description = f"a loop through the last two axes of {description}"
    return noise, description
