"""Regenerate the shipped tables and their README (run: python scripts/make_default_tables.py).

Each table is stabilized with the default method from its fixed seed (stabnoise.defaults.DEFAULT_TABLE_SEEDS),
once with each preset of stabnoise.defaults.SHIPPED_PRESETS, saved with its metadata as
src/stabnoise/data/<preset>_<d>d.npz, and its measures are listed in src/stabnoise/data/README.md.

A table made with other kernels than this machine's (another processor, other numpy or scipy versions:
stabnoise.defaults.kernels_differ) is kept when the regenerated one reaches its measures, since the
difference is only rounding; it is replaced when the regenerated values are the same bytes (the file then
records this machine's kernels), when the measures differ, or with --force.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from stabnoise.defaults import (
    DEFAULT_TABLE_SEEDS,
    DEFAULT_TABLE_SHAPES,
    FLOAT32_DIMS,
    SHIPPED_PRESETS,
    default_table_path,
    generate_default_table,
    kernels_differ,
    measures_differ,
)
from stabnoise.io.files import atomic_write
from stabnoise.io.tables import load_table, save_table

DATA = Path(__file__).resolve().parent.parent / "src" / "stabnoise" / "data"


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    dims = ",".join(map(str, DEFAULT_TABLE_SHAPES))
    parser.add_argument("--dims", default=dims, help=f"which tables to regenerate (default {dims})")
    parser.add_argument("--force", action="store_true", help="replace tables made with other kernels too")
    args = parser.parse_args()
    for preset in SHIPPED_PRESETS:
        for dim in (int(d) for d in args.dims.split(",")):
            result = generate_default_table(dim, preset)
            path = DATA / default_table_path(dim, preset).name
            values = result.table.astype(np.float32) if dim in FLOAT32_DIMS else result.table
            print(f"{path.name}: {result.nit} iterations, {result.elapsed:.1f} s, {result.message}", flush=True)
            if not args.force and path.exists() and not _replace(path, values, result):
                continue
            save_table(path, values, result.metadata, overwrite=True)
            print(f"  written {path.name}", flush=True)
    write_readme()


def _replace(path: Path, values: np.ndarray, result) -> bool:
    """Whether the regenerated table replaces the shipped one at `path` (which it may only round off)."""
    shipped = load_table(path)
    reason = kernels_differ(shipped.metadata)
    if reason is None or np.array_equal(values, shipped.values):
        return True
    missed = measures_differ(shipped.metadata, result)
    if missed:
        print(f"  replacing it: {reason}, and the measures differ ({', '.join(missed)})")
        return True
    print(f"  kept {path.name}: {reason}; the regenerated table reaches its measures (--force replaces it)")
    return False


def write_readme():
    """List every shipped table's measures (from the metadata in its file) in data/README.md."""
    lines = [
        "# Shipped tables",
        "",
        "Stabilized with the default method from the seeds in `stabnoise.defaults.DEFAULT_TABLE_SEEDS`, by",
        "`python scripts/make_default_tables.py`: `default_<d>d.npz` with the default preset (the radial band",
        "limit, named `default-<d>d`), `separable_<d>d.npz` with the separable one (`separable-<d>d`); both",
        "normalized weights (1, 1, 4), values in [-1, 1], periodic AC. BL is each table's own band limit",
        "(1D tables keep the separable one under every preset: a line has no directions). The 4D files hold",
        "float32 values (4 MiB each instead of 8) and load as float64; their measures are the stabilizer's,",
        "before the rounding to float32.",
        "Measures before → after (after/before):",
        "",
        "| table | seed | band limit | CS | AC | BL | D² (p) |",
        "|---|---:|---|---|---|---|---|",
    ]
    for preset in SHIPPED_PRESETS:
        for dim in DEFAULT_TABLE_SHAPES:
            path = default_table_path(dim, preset)
            loaded = load_table(path)
            b, a = loaded.metadata["before"], loaded.metadata["after"]
            cells = [f"{b[k]:.4g} → {a[k]:.4g} ({a[k] / b[k]:.2g})" for k in ("cs", "ac", "bl")]
            lines.append(
                f"| `{path.name}` {'x'.join(map(str, loaded.values.shape))} | {DEFAULT_TABLE_SEEDS[dim]} | "
                f"{loaded.band_limit} | {' | '.join(cells)} | {a['d2']:.4g} ({a['p_value']:.3g}) |"
            )
    with atomic_write(DATA / "README.md", overwrite=True) as temporary:
        temporary.write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
