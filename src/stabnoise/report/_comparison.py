"""The comparison itself: :func:`compare` analyses a table and noise kinds, :class:`Comparison` holds the results.

:class:`Comparison` also says what the numbers show (:meth:`Comparison.findings`: "better" or "worse"
only beyond twice the combined uncertainty) and gives every number as plain JSON
(:meth:`Comparison.as_dict`).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any

from .. import analysis
from .._validation import MAX_VALUE, InputError, check_bounds, check_count, describe
from .._version import __version__
from ..measures import check_periodic
from ..noise.registry import FRACTAL_MODES
from ..spectrum import check_spacing
from ..table import as_table
from ._kinds import (
    MAX_SAMPLES,
    MODE_SEPARATOR,
    STABILIZED_PAIRS,
    _kind_list,
    _source,
    check_kinds,
    check_work,
    noise_factory,
)
from ._properties import PROPERTIES, _mean_std

if TYPE_CHECKING:
    from ..analysis._types import Pair
    from ..noise.base import Seed, TableLike

__all__ = ["Comparison", "compare"]


@dataclasses.dataclass(frozen=True)
class Comparison:
    """What :func:`compare` measured: the table before/after (if any) and every noise kind over its seeds."""

    before: analysis.TableAnalysis | None
    after: analysis.TableAnalysis | None
    noises: dict[str, analysis.SeededAnalysis]  # by kind
    settings: dict[str, Any]

    def findings(self) -> list[str]:
        """Plain sentences on what the numbers show, stabilized against unstabilized first.

        Two noises differ on a property only when their mean scores differ by more than twice the
        combined standard error of the means (:func:`stabnoise.analysis.separated`); otherwise they are
        the same within uncertainty.
        """
        lines: list[str] = []
        if self.before is not None and self.after is not None:
            b, a = self.before, self.after
            for label, old, new in (
                ("CS", b.measures.cs, a.measures.cs),
                ("AC", b.measures.ac, a.measures.ac),
                ("BL", b.measures.bl, a.measures.bl),
                ("marked periodic offsets", b.marked_count, a.marked_count),
                ("energy below half Nyquist", b.low_frequency_fraction, a.low_frequency_fraction),
            ):
                lines.append(f"Table {label}: {old:.4g} before, {new:.4g} after — {_table_verdict(old, new)}.")
        combined = [
            (f"{plain}{MODE_SEPARATOR}{mode}", f"{stabilized}{MODE_SEPARATOR}{mode}", f"{mechanism} ({mode})")
            for plain, stabilized, mechanism in STABILIZED_PAIRS
            for mode in FRACTAL_MODES
        ]
        for plain, stabilized, mechanism in (*STABILIZED_PAIRS, *combined):  # before and after, also KIND+MODE
            if plain in self.noises and stabilized in self.noises:
                was, now = self.noises[plain], self.noises[stabilized]
                for prop in PROPERTIES.values():
                    verdict = _verdict(prop.estimate(was), prop.estimate(now))
                    lines.append(
                        f"{mechanism} {prop.label}: stabilized {prop.text(now)} vs table {prop.text(was)} — {verdict}."
                    )
        for key, prop in PROPERTIES.items():
            scores = {name: prop.estimate(result) for name, result in self.noises.items()}
            scores = {name: s for name, s in scores.items() if not math.isnan(s.mean)}
            if len(scores) > 1 and key != "reproducible":
                best = min(scores, key=lambda name: scores[name].mean)
                tied = [name for name in scores if name != best and not analysis.separated(scores[best], scores[name])]
                ties = f", tied within uncertainty with {', '.join(tied)}" if tied else ""
                lines.append(f"Best {prop.label} ({prop.ideal}): {best} ({_mean_std(scores[best])}){ties}.")
        return lines

    def as_dict(self) -> dict[str, Any]:
        """The settings, the table's before and after, every noise's results and the findings, as plain JSON.

        Each noise has ``properties`` (mean, std, standard error and per-seed values of every score of
        :data:`PROPERTIES`), ``seeds``, and ``first_seed`` (every number of the first seed's analysis).
        """
        return {
            "stabnoise_version": __version__,
            "settings": self.settings,
            "table": None
            if self.before is None
            else {"before": self.before.as_dict(), "after": None if self.after is None else self.after.as_dict()},
            "noises": {name: _noise_dict(result) for name, result in self.noises.items()},
            "findings": self.findings(),
        }


def _noise_dict(result: analysis.SeededAnalysis) -> dict[str, Any]:
    return {
        "seeds": result.seeds,
        "seeded": result.seeded,
        "sampling": result.first.setup.sampling,  # type: ignore[union-attr]  # set for every noise analysed
        "properties": {key: prop.estimate(result).as_dict() for key, prop in PROPERTIES.items()},
        "first_seed": result.first.as_dict(),
    }


def _table_verdict(old: float, new: float) -> str:
    """Measures of one table are exact: 'better' when the new one is lower, with a 5% band of 'about the same'."""
    scale = max(abs(old), abs(new))
    if scale == 0 or abs(new - old) <= 0.05 * scale:
        return "about the same"
    return "better after stabilization" if new < old else "WORSE after stabilization"


def _verdict(old: analysis.Estimate, new: analysis.Estimate) -> str:
    """'better'/'WORSE' only when the means are separated beyond twice their combined uncertainty."""
    if math.isnan(old.mean) or math.isnan(new.mean):
        return "not comparable"
    if not analysis.separated(old, new):
        return "same within uncertainty"
    return "better after stabilization" if new.mean < old.mean else "WORSE after stabilization"


def compare(
    kinds: Sequence[str] = (),
    *,
    table: TableLike = None,
    stabilized: TableLike = None,
    periodic: bool = True,
    bounds: Pair | None = None,
    seeds: int = analysis.DEFAULT_SEEDS,
    tiles: int = analysis.DEFAULT_TILES,
    size: int = analysis.DEFAULT_TILE_SIZE,
    spacing: float = analysis.DEFAULT_SPACING,
    rng: Seed = 0,
    progress: Callable[[str, int], object] | None = None,
) -> Comparison:
    """Analyse a table (before and after) and noise kinds with the same settings.

    Parameters
    ----------
    kinds : sequence of str
        Noise kinds (:data:`BASELINE_KINDS`, and the rows of :data:`TABLE_KINDS` when their tables are
        given: ``table-cellular`` over `table`, ``stabilized-cellular`` over `stabilized`, ...), each
        optionally ``KIND+MODE`` (a combinator over it, :func:`split_kind`); each is analysed by
        :func:`stabnoise.analysis.analyze_seeds`.
    table, stabilized : array_like, optional
        The table before and after stabilization (Fig. 4 and the rows over them). For a stabilized
        table compared as it is, `table` is its plain before: the uniform table of its shape, bounds and
        seed, e.g. ``np.random.default_rng(2).uniform(-1, 1, (128, 128))`` for ``default_table(2)``.
    periodic : bool
        Circular (True, tiles that wrap) or zero-padded (False, the paper's) autocorrelation for the tables.
    bounds : (float, float), optional
        Value bounds of the tables.
    seeds : int
        Independent seeds of every property's mean ± standard deviation (at least 1). A seeded kind gets
        a new table or permutation per seed; the table rows keep their one table, so for them the seeds
        only move the sampling origin (see :class:`stabnoise.analysis.SeededAnalysis`).
    tiles, size, spacing, rng
        Sampling of every noise (see :func:`stabnoise.analysis.analyze_noise`).
    progress : callable ``(str, int) -> None``, optional
        Told each analysis as it starts: the kind and the index of the seed (from 0).

    Returns
    -------
    Comparison

    Notes
    -----
    A comparison of more than :data:`MAX_SAMPLES` noise samples is refused before any work
    (:func:`check_work`).
    """
    kinds = _kind_list(kinds)
    check_kinds(kinds)
    if not kinds and table is None:
        raise InputError("nothing to analyse: give a table and/or noise kinds")
    periodic = check_periodic(periodic)
    if bounds is not None:
        bounds = check_bounds(bounds, within=MAX_VALUE)
    spacing = check_spacing(spacing)  # also without kinds: the settings record it
    if progress is not None and not callable(progress):
        raise TypeError(f"progress must be a callable (kind, seed index) -> None, or None; got {describe(progress)}")
    seed = analysis.root_seed(rng)  # one seed for every kind, recorded in the settings
    tables = {"table": table, "stabilized": stabilized}
    check_work(
        kinds, table=table, stabilized=stabilized, bounds=bounds, seeds=seeds, tiles=tiles, size=size, spacing=spacing
    )
    seeds = check_count(seeds, name="seeds", maximum=MAX_SAMPLES)  # without kinds too: a seed is work
    before, after = (
        None if source is None else _analyze_table(source, role, periodic, bounds) for role, source in tables.items()
    )
    noises = {}
    for kind in kinds:
        make, seeded = noise_factory(kind, table=_source(kind, tables), bounds=bounds)
        told = (lambda index, kind=kind: progress(kind, index)) if progress else None
        noises[kind] = analysis.analyze_seeds(
            make,
            seeds=seeds,
            name=kind,
            tiles=tiles,
            size=size,
            spacing=spacing,
            rng=seed,
            seeded=seeded,
            progress=told,
        )
    shape = None if table is None else list(as_table(table).shape)
    settings = {
        "kinds": kinds,
        "periodic": periodic,
        "seeds": seeds,
        "tiles": tiles,
        "size": size,
        "spacing": spacing,
        "seed": seed,
        "table_shape": shape,
    }
    return Comparison(before=before, after=after, noises=noises, settings=settings)


def _analyze_table(table: TableLike, role: str, periodic: bool, bounds: Pair | None) -> analysis.TableAnalysis:
    """:func:`stabnoise.analysis.analyze_table` of the table `role` (table or stabilized); a refusal names it."""
    try:
        return analysis.analyze_table(table, periodic=periodic, bounds=bounds)
    except InputError as error:
        if role in str(error):
            raise
        raise InputError(f"{role}: {error}") from None
