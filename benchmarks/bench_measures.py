"""Cost of the three measures with their gradients, 1D to 3D (run: python benchmarks/bench_measures.py).

Goal (foundation issue): all three with gradients on a 128³ table in well under a second.
"""

from __future__ import annotations

import argparse
import functools

import numpy as np
from _common import best_time, write_results

import stabnoise

SHAPES = [(128,), (128, 128), (64, 64, 64), (128, 128, 128)]


def all_three(table, periodic):
    stabnoise.cs(table, gradient=True)
    stabnoise.ac(table, periodic=periodic, gradient=True)
    stabnoise.bl(table, gradient=True)


def main():
    argparse.ArgumentParser(description=__doc__.splitlines()[0]).parse_args()  # --help; no options
    rng = np.random.default_rng(0)
    lines = [
        "| shape | dtype | AC kind | CS | AC | BL | all three |",
        "|---|---|---|---:|---:|---:|---:|",
    ]
    for shape in SHAPES:
        for dtype in (np.float64, np.float32):
            table = rng.uniform(-1, 1, shape).astype(dtype)
            for periodic in (True, False):
                repeat = 3 if table.size > 1e6 else 10
                times = [
                    best_time(functools.partial(stabnoise.cs, table, gradient=True), repeat),
                    best_time(functools.partial(stabnoise.ac, table, periodic=periodic, gradient=True), repeat),
                    best_time(functools.partial(stabnoise.bl, table, gradient=True), repeat),
                    best_time(functools.partial(all_three, table, periodic), repeat),
                ]
                cells = " | ".join(f"{1e3 * t:.1f} ms" for t in times)
                kind = "periodic" if periodic else "aperiodic"
                lines.append(f"| {'x'.join(map(str, shape))} | {np.dtype(dtype).name} | {kind} | {cells} |")
    lines += ["", "Each value and gradient; best of several runs after a warm-up call."]
    write_results("measures", "Measures with gradients: time per call", lines)


if __name__ == "__main__":
    main()
