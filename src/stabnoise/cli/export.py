"""``stabnoise export``: a stored table as .npy, raw float32, 16-bit PNG, EXR, a C header or GLSL."""

from __future__ import annotations

import click

from ..io.export import DEFAULT_EXPORT_NAME, EXPORT_FORMATS, export_table
from ..defaults import open_table
from .options import bounds_option


@click.command("export")
@click.argument("table", type=click.Path(dir_okay=False))
@click.option(
    "--format", "format_", metavar="|".join(EXPORT_FORMATS),
    help="npy: the table in its own dtype; raw: little-endian float32, C order; png: 16-bit grayscale (3D as "
    'an atlas of slices); exr: the same image as float32 (pip install "stabnoise[exr]"); c: a C header with a '
    "reference function; glsl: a GLSL ES 3.00/3.30 snippet and its .raw texture (default: from the output's "
    "suffix: .npy .raw .png .exr .h .glsl).",
)
@click.option("--output", "-o", required=True, type=click.Path(dir_okay=False), help="Output file; a .json sidecar is written beside it.")
@bounds_option
@click.option("--dims", type=click.IntRange(1, 3), help="Refuse a table that does not have this many axes (e.g. 2 for vec2 GLSL).")
@click.option("--name", default=DEFAULT_EXPORT_NAME, show_default=True, help="Prefix of the C/GLSL names.")
@click.option("--overwrite", is_flag=True, help="Replace existing output files.")
def command(table, format_, output, bounds, dims, name, overwrite):
    """Write TABLE (.npy or .npz) for shaders and engines, with a JSON sidecar."""
    loaded = open_table(table)
    written = export_table(
        loaded, output, format=format_, bounds=bounds, dims=dims, name=name, overwrite=overwrite
    )
    for path in written:
        click.echo(str(path))
