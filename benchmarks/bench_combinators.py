"""Ranges and speed of the combinators over the shipped 2D table: fBm, ridged, billow, hybrid, ping-pong, warp.

For each mode with its defaults (6 octaves, lacunarity 2, gain 1/2) over ``TableNoise`` of the shipped
default 2D table: the documented range (``.range``, the proved bound), the extremes of 10⁶ random
points in [-500, 500]² (always inside the range: tests/noise/test_multifractal.py checks it) and the share of
the range they span, and the grid speed of a 1024² float32 grid (best of ``--repeat``), side by side in
one run with fBm's. Writes ``results/combinators.md``.

Usage: ``python3 benchmarks/bench_combinators.py [--repeat 3] [--points 1000000]``
"""

from __future__ import annotations

import argparse

import numpy as np
from _common import best_time, write_results

import stabnoise

MODES = ("fbm", "ridged", "billow", "hybrid", "pingpong", "warp")
GRID = (1024, 1024)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3, help="timed runs per grid (best is kept)")
    parser.add_argument("--points", type=int, default=10**6, help="random points for the extremes")
    args = parser.parse_args()
    source = stabnoise.TableNoise(stabnoise.default_table(2).values)
    points = np.random.default_rng(11).uniform(-500, 500, (args.points, 2))
    lines = [
        f"Over `TableNoise(default_table(2))`, defaults of each mode; extremes of {args.points:,} random points in "
        f"[-500, 500]²; grid {GRID[0]}x{GRID[1]} float32, best of {args.repeat}.",
        "",
        "| mode | documented range | observed min, max | share of the range | grid, M samples/s |",
        "|---|---|---|---:|---:|",
    ]
    for mode in MODES:
        noise = stabnoise.fractal_noise(mode, source)
        values = noise(points)
        lo, hi = noise.range
        seconds = best_time(lambda noise=noise: noise.grid(GRID, dtype=np.float32), repeat=args.repeat)
        lines.append(
            f"| {mode} | [{lo:.4g}, {hi:.4g}] | {values.min():.4f}, {values.max():.4f} | "
            f"{(values.max() - values.min()) / (hi - lo):.0%} | {GRID[0] * GRID[1] / seconds / 1e6:.1f} |"
        )
    write_results("combinators", "Combinators: documented ranges and grid speed", lines)


if __name__ == "__main__":
    main()
