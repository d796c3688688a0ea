"""Regenerate the shipped default tables and their README (run: python scripts/make_default_tables.py).

Each table is stabilized with the default method and preset from its fixed seed
(stabnoise.defaults.DEFAULT_TABLE_SEEDS), saved with its metadata as src/stabnoise/data/default_<d>d.npz,
and its measures are listed in src/stabnoise/data/README.md.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import scipy

from stabnoise.defaults import DEFAULT_TABLE_SEEDS, generate_default_table
from stabnoise.io.files import atomic_write
from stabnoise.io.tables import save_table

DATA = Path(__file__).resolve().parent.parent / "src" / "stabnoise" / "data"


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--dims", default="1,2,3", help="which tables to regenerate (default 1,2,3)")
    args = parser.parse_args()
    rows = []
    for dim in (int(d) for d in args.dims.split(",")):
        result = generate_default_table(dim)
        metadata = {
            **result.metadata,
            # the optimizer's path depends on the last bits of FFTs and BLAS: the versions it ran with
            "numpy_version": np.__version__,
            "scipy_version": scipy.__version__,
        }
        save_table(DATA / f"default_{dim}d.npz", result.table, metadata, overwrite=True)
        rows.append((dim, result))
        print(f"{dim}D {result.table.shape}: {result.nit} iterations, {result.elapsed:.1f} s, {result.message}")
    if args.dims == "1,2,3":
        lines = [
            "# Shipped default tables",
            "",
            "Stabilized with the default method and preset (normalized weights (1, 1, 4), values in [-1, 1],",
            "periodic AC) from the seeds in `stabnoise.defaults.DEFAULT_TABLE_SEEDS`, by",
            "`python scripts/make_default_tables.py`. Measures before → after (after/before):",
            "",
            "| table | seed | CS | AC | BL | D² (p) |",
            "|---|---:|---|---|---|---|",
        ]
        for dim, r in rows:
            b, a = r.before, r.after
            cells = [
                f"{getattr(b, k):.4g} → {getattr(a, k):.4g} ({getattr(a, k) / getattr(b, k):.2g})"
                for k in ("cs", "ac", "bl")
            ]
            lines.append(
                f"| `default_{dim}d.npz` {'x'.join(map(str, r.table.shape))} | {DEFAULT_TABLE_SEEDS[dim]} | "
                f"{' | '.join(cells)} | {a.d2:.4g} ({a.p_value:.3g}) |"
            )
        with atomic_write(DATA / "README.md", overwrite=True) as temporary:
            temporary.write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
