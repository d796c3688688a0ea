"""``stabnoise measure``: the three measures (and D², p-value) of a stored table."""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from typing import TYPE_CHECKING

import click

from ..defaults import open_table
from ..measures import BAND_LIMITS, measure

if TYPE_CHECKING:
    from ..measures import Measures

from .options import autocorrelation_option, bounds_option, json_option, periodic_flag, periodic_from, table_argument


def measures_table(rows: Mapping[str, Measures]) -> str:
    """Text table with one line per measure; `rows` maps a column title to a Measures."""
    names = list(rows)
    lines = ["term  " + "".join(f"{name:>14}" for name in names)]
    for label, key in (("CS", "cs"), ("AC", "ac"), ("BL", "bl"), ("D²", "d2"), ("p", "p_value")):
        lines.append(f"{label:<6}" + "".join(f"{getattr(rows[name], key):>14.6g}" for name in names))
    return "\n".join(lines)


def _json_number(value: object) -> object:
    """JSON has no NaN or infinity: a measure beyond the float range is written as null."""
    return value if not isinstance(value, float) or math.isfinite(value) else None


@click.command("measure")
@table_argument()
@autocorrelation_option(
    "Kind of AC: periodic, circular (for wrapping tiles), or aperiodic, the paper's zero-padded "
    "one (default: the kind the table declares, else aperiodic)."
)
@periodic_flag
@click.option(
    "--band-limit",
    type=click.Choice(BAND_LIMITS),
    help="Band limit of BL: separable (the paper's X↓↑) or radial (default: the table's declared one, else separable).",
)
@bounds_option
@click.option("--buckets", type=click.IntRange(min=1), help="Number of buckets K for CS and D² (default N/5).")
@json_option
def command(
    table: str,
    autocorrelation: str | None,
    periodic: bool | None,
    band_limit: str | None,
    bounds: tuple[float, float] | None,
    buckets: int | None,
    as_json: bool,
) -> None:
    """Print the measures CS, AC, BL, D² and its p-value of TABLE (.npy or .npz, or a shipped table such as default-2d).

    Bounds, the kind of AC and the band limit default to those the table file declares; every number is printed with
    its kind (``ac_kind``, ``band_limit`` in the JSON).
    """
    periodic = periodic_from(autocorrelation, periodic)
    loaded = open_table(table)
    result = measure(loaded, bounds=bounds, periodic=periodic, buckets=buckets, band_limit=band_limit)
    if as_json:
        click.echo(json.dumps({key: _json_number(value) for key, value in result.as_dict().items()}, allow_nan=False))
        return
    shape = "x".join(map(str, loaded.values.shape))
    click.echo(
        f"{table}: {shape} {loaded.values.dtype}, bounds [{result.bounds[0]:g}, {result.bounds[1]:g}], "
        f"K = {result.buckets} buckets, {result.ac_kind} AC, {result.band_limit} band limit"
    )
    click.echo(measures_table({"value": result}))
