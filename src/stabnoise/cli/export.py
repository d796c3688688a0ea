"""``stabnoise export``: a stored table as .npy, raw float32, PNG, EXR, DDS, C, GLSL, HLSL, WGSL, OSL or a web page."""

from __future__ import annotations

import click

from ..defaults import open_table
from ..io.export import DEFAULT_EXPORT_NAME, EXPORT_FORMATS, export_table
from ..io.export._registry import format_help, writes_folder
from ..io.files import check_file_name
from .options import bounds_option, dim_option, output_option, overwrite_option, table_argument


@click.command("export")
@table_argument()
@click.option(
    "--format",
    "format_",
    metavar="|".join(EXPORT_FORMATS),
    help=format_help(),
)
@output_option("Output file; its sidecar is the same name with .json appended (for --format web: a folder).")
@bounds_option
@dim_option("Refuse a table that does not have this many axes (e.g. 2 for vec2 GLSL).", maximum=3)
@click.option(
    "--name",
    default=DEFAULT_EXPORT_NAME,
    show_default=True,
    help="Prefix of the names in the code (not a keyword or built-in of C, GLSL, HLSL, WGSL or OSL).",
)
@click.option(
    "--group",
    type=int,
    help="wgsl: @group of the table texture; glsl-vulkan: its descriptor set (0-3, default 0).",
)
@click.option("--binding", type=int, help="wgsl, glsl-vulkan: binding of the table texture (0-999, default 0).")
@overwrite_option()
def command(
    table: str,
    format_: str | None,
    output: str,
    bounds: tuple[float, float] | None,
    dim: int | None,
    name: str,
    group: int | None,
    binding: int | None,
    overwrite: bool,
) -> None:
    """Write TABLE (.npy or .npz) for shaders and engines, with a JSON sidecar."""
    if not writes_folder(format_):
        check_file_name(output)
    loaded = open_table(table)
    written = export_table(
        loaded,
        output,
        format=format_,
        bounds=bounds,
        dim=dim,
        name=name,
        group=group,
        binding=binding,
        overwrite=overwrite,
    )
    for path in written:
        click.echo(str(path))
