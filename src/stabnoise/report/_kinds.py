"""The noise kinds a comparison names: which kinds there are, the builder of each, and the work limit.

A comparison (:func:`stabnoise.report.compare`) analyses noise kinds by name: the baselines that need no
table (:data:`BASELINE_KINDS`), the rows built over the user's table and its stabilized version
(:data:`TABLE_ROWS`, :data:`TABLE_KINDS`), each optionally ``KIND+MODE`` (:func:`split_kind`).
:func:`noise_factory` builds a kind, :func:`check_kinds` refuses unknown ones before any work, and
:func:`check_work` refuses a comparison of more than :data:`MAX_SAMPLES` noise samples.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING

import numpy as np

from .. import analysis
from .._validation import InputError, check_count, describe
from ..noise import registry
from ..noise.registry import FRACTAL_MODES, KINDS, builtin_noise, fractal_noise, table_noise
from ..table import as_table

if TYPE_CHECKING:
    from ..analysis._types import NoiseFactory, Pair
    from ..noise.base import Noise, TableLike

__all__ = [
    "BASELINE_KINDS",
    "MAX_SAMPLES",
    "check_kinds",
    "check_work",
    "noise_factory",
    "split_kind",
]

#: Noise kinds that need no table (:data:`stabnoise.noise.KINDS`), with what they are.
BASELINE_KINDS = {name: kind.description for name, kind in KINDS.items()}
#: Rows made from the user's table and its stabilized version: the registry's table kind
#: (:data:`stabnoise.noise.TABLE_KINDS`) and the table it is fed with. A row is always built over the
#: table it names, never over a shipped one (``cellular`` is also a baseline, over the shipped table).
TABLE_ROWS = {
    "table": ("table", "table"),
    "stabilized": ("table", "stabilized"),
    "table-gradient": ("table-gradient", "table"),
    "stabilized-gradient": ("table-gradient", "stabilized"),
    "table-cellular": ("cellular", "table"),
    "stabilized-cellular": ("cellular", "stabilized"),
}
#: What each table row is.
TABLE_KINDS = {
    "table": "quadratic B-spline of the given table",
    "stabilized": "the given table, stabilized",
    "table-gradient": "gradient noise with lattice gradient angles from the given 2D table",
    "stabilized-gradient": "gradient noise with lattice gradient angles from the stabilized table",
    "table-cellular": "cellular (Worley) noise, F1, with feature points from the given table",
    "stabilized-cellular": "cellular (Worley) noise, F1, with feature points from the stabilized table",
}
#: Pairs compared in the findings: before and after stabilization, for each mechanism.
STABILIZED_PAIRS = (
    ("table", "stabilized", "Noise"),
    ("table-gradient", "stabilized-gradient", "Gradient noise"),
    ("table-cellular", "stabilized-cellular", "Cellular noise"),
)

#: A kind ``KIND+MODE`` is the combinator MODE of :data:`stabnoise.noise.FRACTAL_MODES` (ridged, warp, ...)
#: with its default settings over the noise KIND (a baseline or a table row): ``value+ridged``,
#: ``stabilized+warp``.
MODE_SEPARATOR = "+"

#: Table side of the seeded baselines.
BASELINE_TABLE_SIZE = 128

#: Most noise samples one comparison evaluates (:func:`check_work`): 2**30, about a billion, which at
#: the one to three microseconds per sample that an analysis takes (sampling, FFTs and statistics) is a
#: quarter of an hour to an hour; the default comparison of every kind over 8 seeds is about 5e7.
MAX_SAMPLES = 2**30


def split_kind(kind: str) -> tuple[str, str | None]:
    """``"KIND+MODE"`` → ``("KIND", "MODE")``; a plain kind → ``(kind, None)`` (neither part is checked here)."""
    if not isinstance(kind, str):
        raise TypeError(f"noise kind must be a name (text), e.g. 'value' or 'value+ridged'; got {describe(kind)}")
    base, _, mode = kind.partition(MODE_SEPARATOR)
    return base, (mode if mode else None) if MODE_SEPARATOR in kind else None


def noise_factory(kind: str, *, table: TableLike = None, bounds: Pair | None = None) -> tuple[NoiseFactory, bool]:
    """A ``seed -> noise`` builder for a kind, and whether the noise depends on the seed.

    One rule: with `table` given the kind is built over that table, without it the kind is a baseline.

    Parameters
    ----------
    kind : str
        Without `table`: one of :data:`BASELINE_KINDS` (2D, a 128 x 128 table for the table-based ones).
        With `table`: a row of :data:`TABLE_KINDS` (``table-cellular`` and ``stabilized-cellular`` are
        cellular noise over `table`) or a table kind of :data:`stabnoise.noise.TABLE_KINDS`. Either may
        be followed by ``+MODE``, a combinator of :data:`stabnoise.noise.FRACTAL_MODES` with its defaults.
    table : ndarray, Table or StabilizationResult, optional
        The table of a table kind.
    bounds : (float, float), optional
        Its value bounds (default: declared, else (-1, 1)).

    Returns
    -------
    (callable, bool)
    """
    base, mode = split_kind(kind)
    if mode is not None and mode not in FRACTAL_MODES:
        raise InputError(f"unknown mode {mode!r} in noise kind {kind!r}; choose from {', '.join(FRACTAL_MODES)}")

    def combined(noise: Noise) -> Noise:
        return noise if mode is None else fractal_noise(mode, noise)

    if table is not None:
        name = TABLE_ROWS[base][0] if base in TABLE_ROWS else base
        if name not in registry.TABLE_KINDS:
            choices = ", ".join(map(repr, [*TABLE_KINDS, *registry.TABLE_KINDS]))
            raise InputError(f"noise kind {kind!r} is not built over a table; with a table choose from {choices}")
        fixed = combined(table_noise(name, table, bounds=bounds))
        return (lambda seed: fixed), False
    if base in KINDS:
        return (lambda seed: combined(builtin_noise(base, dim=2, rng=seed))), True
    if base in TABLE_ROWS:
        raise InputError(f"noise kind {kind!r} needs {_needed_table(TABLE_ROWS[base][1])}")
    choices = ", ".join(map(repr, [*BASELINE_KINDS, *TABLE_KINDS]))
    raise InputError(f"unknown noise kind {kind!r}; choose from {choices} (each optionally +MODE)")


def _needed_table(role: str) -> str:
    """What a table row needs, and the ways to give it."""
    if role == "table":
        return "a table: pass table= to compare (stabnoise analyze: TABLE, or no TABLE for the shipped default-2d)"
    return (
        "a stabilized table: pass stabilized= to compare, e.g. stabnoise.default_table(2) or "
        "stabnoise.stabilize(table) (stabnoise analyze: --stabilized FILE, a TABLE it stabilizes or "
        "that was stabilized, or no TABLE for the shipped default-2d)"
    )


def check_kinds(kinds: Sequence[str]) -> None:
    """Refuse, before any long work, unknown kinds and kinds whose optional package is missing."""
    for kind in _kind_list(kinds):
        base, mode = split_kind(kind)
        if mode is not None and mode not in FRACTAL_MODES:
            raise InputError(f"unknown mode {mode!r} in noise kind {kind!r}; choose from {', '.join(FRACTAL_MODES)}")
        if base not in TABLE_ROWS:
            make, _ = noise_factory(kind)
            make(0)  # FastNoiseLite's kinds without pyfastnoiselite: a one-line error naming the extra


def _source(kind: str, tables: Mapping[str, TableLike]) -> TableLike:
    """The table a kind is built over (None for a baseline); a table row without a table it can use is refused."""
    base, _ = split_kind(kind)
    if base not in TABLE_ROWS:
        return None
    name, role = TABLE_ROWS[base]
    source = tables.get(role)
    if source is None:
        raise InputError(f"noise kind {kind!r} needs {_needed_table(role)}")
    ndim = as_table(source, name=role).ndim
    if ndim == 1:
        raise InputError(f"noise kind {kind!r}: a 1D table makes 1D noise; noise analysis needs 2D, 3D or 4D")
    if name == "table-gradient" and ndim != 2:
        raise InputError(f"noise kind {kind!r} needs a 2D table; got {ndim} dimensions")
    return source


def check_work(
    kinds: Sequence[str],
    *,
    table: TableLike = None,
    stabilized: TableLike = None,
    bounds: Pair | None = None,
    seeds: int = analysis.DEFAULT_SEEDS,
    tiles: int = analysis.DEFAULT_TILES,
    size: int = analysis.DEFAULT_TILE_SIZE,
    spacing: float = analysis.DEFAULT_SPACING,
) -> int:
    """Refuse, before any work, a comparison of more than :data:`MAX_SAMPLES` noise samples; return its count.

    Parameters
    ----------
    kinds, table, stabilized, bounds, seeds, tiles, size, spacing
        As for :func:`compare`; `stabilized` may be any table of its shape (its values do not matter).

    Returns
    -------
    int
        The noise samples the comparison evaluates (:func:`stabnoise.analysis.analysis_samples` of every
        kind, times the seeds).
    """
    kinds = _kind_list(kinds)
    seeds = check_count(seeds, name="seeds")
    tiles = check_count(tiles, name="tiles")
    size = check_count(size, name="size")
    tables = {"table": table, "stabilized": stabilized}
    per_seed = 0
    for kind in kinds:
        make, _ = noise_factory(kind, table=_source(kind, tables), bounds=bounds)
        per_seed += analysis.analysis_samples(make(0), tiles=tiles, size=size, spacing=spacing)
    if per_seed * seeds > MAX_SAMPLES:
        allowed = MAX_SAMPLES // per_seed
        instead = f"use at most {allowed} seeds, or" if allowed else "use"
        raise InputError(
            f"seeds (--seeds) = {seeds} means about {per_seed * seeds:.2g} noise samples for {len(kinds)} noise "
            f"kinds ({per_seed:.2g} per seed), more than the most one comparison evaluates, {MAX_SAMPLES:.2g} "
            f"(2**30, a quarter of an hour to an hour of work): {instead} fewer kinds or smaller tiles "
            "(--tiles, --size)"
        )
    return per_seed * seeds


def _kind_list(kinds: object) -> list[str]:
    """`kinds` (a sequence of names) as a list without repeats; text alone and other items are refused."""
    if not isinstance(kinds, (list, tuple, np.ndarray)) or (isinstance(kinds, np.ndarray) and kinds.ndim != 1):
        raise TypeError(f"kinds must be a sequence of noise kind names, e.g. ['value']; got {describe(kinds)}")
    for kind in kinds:
        if not isinstance(kind, str):
            raise TypeError(f"kinds must hold noise kind names (text); got {describe(kind)} in {describe(kinds)}")
    return list(dict.fromkeys(str(kind) for kind in kinds))
