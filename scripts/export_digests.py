"""SHA-256 of every export of the shipped tables (run: python scripts/export_digests.py [FOLDER]).

Each shipped table (1D to 3D, both presets; the 4D ones in the formats that hold them) is exported in
every format of :data:`stabnoise.EXPORT_FORMATS` with the option combinations the tests use: none, a
name, bounds, metadata (a seed, and a seed that must be escaped in a comment), group and binding, the
expected number of axes, and the table as a plain array (no bounds or metadata of its own). The code
generators are also called directly (with texture file names and the Vulkan layout). One line is printed
per file written, ``<sha256>  <file>``, sorted by file name, so that two versions of the library can be
compared with ``diff``: the exports are byte-identical when the two lists are.

EXR needs the optional OpenEXR package; without it those exports are listed as ``missing``.
"""

from __future__ import annotations

import argparse
import hashlib
import sys
import tempfile
from pathlib import Path

import numpy as np

import stabnoise
from stabnoise.defaults import SHIPPED_PRESETS
from stabnoise.io.export import EXPORT_FORMATS, c_header, export_table, glsl_source, hlsl_source, wgsl_source
from stabnoise.io.osl import osl_source

#: Usual suffix of each format's output (``web`` writes a folder).
SUFFIXES = {
    "npy": ".npy",
    "raw": ".raw",
    "png": ".png",
    "exr": ".exr",
    "c": ".h",
    "glsl": ".glsl",
    "glsl-vulkan": ".glsl",
    "hlsl": ".hlsl",
    "wgsl": ".wgsl",
    "osl": ".osl",
    "dds": ".dds",
    "web": "",
}
CODE_FORMATS = ("c", "glsl", "glsl-vulkan", "hlsl", "wgsl", "osl", "web")
BOUND_FORMATS = ("glsl-vulkan", "wgsl")


def option_sets(format: str, dim: int) -> dict:
    """Label → keyword arguments of :func:`~stabnoise.export_table` for `format` and a `dim`-D table."""
    options = {
        "plain": {},
        "bounds": {"bounds": (-3.0, 5.0)},
        "seed": {"metadata": {"seed": 3}},
        "comment-seed": {"metadata": {"seed": "a */ b\n\u00e9"}},
        "dim": {"dim": dim},
    }
    if format in CODE_FORMATS:
        options["name"] = {"name": "rock"}
        options["name-bounds"] = {"name": "tile", "bounds": (-1.5, 1.5)}
    if format in BOUND_FORMATS:
        options["binding"] = {"group": 2, "binding": 7}
        options["group"] = {"group": 3}
        options["binding-only"] = {"binding": 999, "name": "rock"}
    return options


def accepts(format: str, dim: int) -> bool:
    """Whether `format` exports a `dim`-D table (``npy`` holds any; ``web`` shows 2D and 3D tables)."""
    if dim == 4:
        return format == "npy"
    return not (format == "web" and dim == 1)


def has_openexr() -> bool:
    try:
        import OpenEXR  # noqa: F401
    except ImportError:
        return False
    return True


def export_all(folder: Path) -> list[str]:
    """Write every export under `folder`; the lines ``<digest>  <file>`` (``missing`` for skipped EXR)."""
    lines = []
    exr = has_openexr()
    for preset in SHIPPED_PRESETS:
        for dim in (1, 2, 3, 4):
            loaded = stabnoise.default_table(dim, preset)
            plain = np.array(loaded.values)
            for format in EXPORT_FORMATS:
                if not accepts(format, dim):
                    continue
                for label, options in option_sets(format, dim).items():
                    stem = f"{preset}{dim}d-{format}-{label}"
                    if format == "exr" and not exr:
                        lines.append(f"missing  {stem}{SUFFIXES[format]}")
                        continue
                    for source, tag in ((loaded, ""), (plain, "-array")):
                        if tag and label not in ("plain", "name"):
                            continue
                        target = folder / f"{stem}{tag}{SUFFIXES[format]}"
                        export_table(source, target, format=format, **options)
            if dim < 4:
                lines += generated_sources(loaded, folder, f"{preset}{dim}d")
    for path in sorted(p for p in folder.rglob("*") if p.is_file()):
        digest = hashlib.sha256(path.read_bytes()).hexdigest()
        lines.append(f"{digest}  {path.relative_to(folder).as_posix()}")
    return sorted(lines, key=lambda line: line.split("  ", 1)[1])


def generated_sources(loaded, folder: Path, stem: str) -> list[str]:
    """The code generators called directly on `loaded` (written under `folder`); no lines of their own."""
    sources = {
        "c-direct.h": c_header(loaded, name="tile", metadata={"seed": 9}),
        "glsl-direct.glsl": glsl_source(loaded, texture_file="t.raw"),
        "glsl-vulkan-direct.glsl": glsl_source(loaded, vulkan=True, group=1, binding=5, name="rock"),
        "hlsl-direct.hlsl": hlsl_source(loaded, bounds=(-2.0, 2.0), texture_file="t.raw"),
        "wgsl-direct.wgsl": wgsl_source(loaded, group=3, binding=12, metadata={"seed": "x*/y"}),
        "osl-direct.osl": osl_source(loaded, name="rock", texture_file="rock.tif"),
    }
    for file_name, text in sources.items():
        (folder / f"{stem}-{file_name}").write_text(text, encoding="utf-8", newline="\n")
    return []


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folder", nargs="?", type=Path, help="where to write the exports (default: a temporary folder)")
    args = parser.parse_args(argv)
    if args.folder is not None:
        args.folder.mkdir(parents=True, exist_ok=False)
        lines = export_all(args.folder)
    else:
        with tempfile.TemporaryDirectory() as temporary:
            lines = export_all(Path(temporary))
    sys.stdout.write("".join(line + "\n" for line in lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
