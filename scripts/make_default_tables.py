"""Regenerate the shipped tables and their README (run: python scripts/make_default_tables.py).

Each table is stabilized with the default method from its fixed seed (stabnoise.defaults.DEFAULT_TABLE_SEEDS),
once with each preset of stabnoise.defaults.SHIPPED_PRESETS, saved with its metadata as
src/stabnoise/data/<preset>_<d>d.npz, and its measures are listed in src/stabnoise/data/README.md.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import scipy

from stabnoise.defaults import (
    DEFAULT_TABLE_SEEDS,
    DEFAULT_TABLE_SHAPES,
    FLOAT32_DIMS,
    SHIPPED_PRESETS,
    default_table_path,
    generate_default_table,
)
from stabnoise.io.files import atomic_write
from stabnoise.io.tables import load_table, save_table

DATA = Path(__file__).resolve().parent.parent / "src" / "stabnoise" / "data"


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    dims = ",".join(map(str, DEFAULT_TABLE_SHAPES))
    parser.add_argument("--dims", default=dims, help=f"which tables to regenerate (default {dims})")
    args = parser.parse_args()
    for preset in SHIPPED_PRESETS:
        for dim in (int(d) for d in args.dims.split(",")):
            result = generate_default_table(dim, preset)
            metadata = {
                **result.metadata,
                # the optimizer's path depends on the last bits of FFTs and BLAS: the versions it ran with
                "numpy_version": np.__version__,
                "scipy_version": scipy.__version__,
            }
            path = default_table_path(dim, preset)
            values = result.table.astype(np.float32) if dim in FLOAT32_DIMS else result.table
            save_table(DATA / path.name, values, metadata, overwrite=True)
            print(f"{path.name}: {result.nit} iterations, {result.elapsed:.1f} s, {result.message}")
    write_readme()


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
                f"| `{path.name}` {'x'.join(map(str, loaded.table.shape))} | {DEFAULT_TABLE_SEEDS[dim]} | "
                f"{loaded.band_limit} | {' | '.join(cells)} | {a['d2']:.4g} ({a['p_value']:.3g}) |"
            )
    with atomic_write(DATA / "README.md", overwrite=True) as temporary:
        temporary.write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
