"""Noise evaluation speed against pyfastnoiselite and pyfastnoisesimd, side by side in one run.

Run: ``python benchmarks/bench_noise.py`` (writes ``results/noise.md``).

Cases (issue 4): 2D on a 1024x1024 grid and at 1M scattered points, 3D on a 128x128x64 grid and at 1M
scattered points, float32, one and two threads. Ours: quadratic B-spline table noise of a 128^d float32
table (``TableNoise``; a stabilized table costs the same) and of the shipped tables (64^3 in 3D: a table
that fits a core's cache), the grid through the separable ``.grid``.
Goals: on grids at least the fastest peer, at scattered points at least pyfastnoiselite. A section of
its own times cellular noise against pyfastnoiselite's cellular noise (same settings, same run).

4D (issue 15): the shipped 32^4 table (``TableNoise.default(4)``) on a 64^4 grid beside
``opensimplex.noise4array`` on the same grid (opensimplex's 4D noise, compiled by numba when numba is
installed, as its documentation advises); goal at least 10x its speed. 1M scattered 4D points too.

The peers are not project dependencies; a missing one is skipped and the table says so. To install them:
``pip install pyfastnoiselite wheel opensimplex numba && pip install --no-build-isolation pyfastnoisesimd``.

Our thread count is ``STABNOISE_NUM_THREADS``, set here per row (the kernels read it at every call).
"""

from __future__ import annotations

import argparse
import os
import sysconfig

import numpy as np
from _common import best_time, write_results

import stabnoise
from stabnoise.noise import _kernels

vars(np).setdefault("product", np.prod)  # pyfastnoisesimd 0.4.2 calls np.product, gone in numpy 2
try:
    import pyfastnoisesimd as fns
except ImportError:
    fns = None
try:
    from pyfastnoiselite.pyfastnoiselite import FastNoiseLite, NoiseType
except ImportError:
    FastNoiseLite = None
try:
    import opensimplex
except ImportError:
    opensimplex = None

POINTS = 1_000_000
GRIDS = {2: (1024, 1024), 3: (128, 128, 64)}
TABLE = 128


def ours(dim, rng, noise=None):
    if noise is None:
        noise = stabnoise.TableNoise(rng.uniform(-1, 1, (TABLE,) * dim).astype(np.float32))
    points = rng.uniform(0, 4 * TABLE, (POINTS, dim)).astype(np.float32)
    return {
        "grid": lambda: noise.grid(GRIDS[dim], spacing=0.125, dtype=np.float32),
        "points": lambda: noise(points),
    }


def simd(dim, rng, noise_type, threads):
    if fns is None:
        return None
    gen = fns.Noise(seed=1, numWorkers=threads)
    gen.noiseType = noise_type
    gen.frequency = 0.125
    coords = fns.empty_coords(POINTS)
    coords[:] = 0.0
    coords[:dim] = rng.uniform(0, 4 * TABLE, (dim, POINTS))
    shape = GRIDS[dim] if dim == 3 else (1,) + GRIDS[dim]
    return {"grid": lambda: gen.genAsGrid(shape=list(shape)), "points": lambda: gen.genFromCoords(coords)}


def lite(dim, rng, noise_type):
    if FastNoiseLite is None:
        return None
    gen = FastNoiseLite(1)
    gen.noise_type = noise_type
    gen.frequency = 0.125
    coords = np.ascontiguousarray(rng.uniform(0, 4 * TABLE, (dim, POINTS)).astype(np.float32))
    axes = [np.arange(n, dtype=np.float32) for n in GRIDS[dim]]
    grid = np.ascontiguousarray(np.stack([m.ravel() for m in np.meshgrid(*axes, indexing="ij")]))
    return {"grid": lambda: gen.gen_from_coords(grid), "points": lambda: gen.gen_from_coords(coords)}


GRID_4D = (64, 64, 64, 64)
SPACING_4D = 0.125


def four_d_section(rng) -> list[str]:
    """The 4D rows: ours on a 64^4 grid and at 1M points, opensimplex.noise4array on the same grid."""
    samples = int(np.prod(GRID_4D))
    noise = stabnoise.TableNoise.default(4)
    points = rng.uniform(0, 4 * noise.period[0], (POINTS, 4)).astype(np.float32)
    lines = [
        "",
        f"4D: million points per second on a {'x'.join(map(str, GRID_4D))} grid (spacing {SPACING_4D} lattice "
        "units) and at 1M uniform points, float32 (ours) and float64 (opensimplex, its only type); ours best of 5, "
        "opensimplex best of 3, after a warm-up (its numba compilation).",
        "",
        "| noise | threads | 4D grid | 4D points | grid speed-up over opensimplex |",
        "|---|---:|---:|---:|---:|",
    ]
    peer = None
    if opensimplex is not None:
        opensimplex.seed(1)
        axis = np.arange(GRID_4D[0], dtype=np.float64) * SPACING_4D
        peer = best_time(lambda: opensimplex.noise4array(axis, axis, axis, axis), 3)
    for threads in (1, 2):
        os.environ["STABNOISE_NUM_THREADS"] = str(threads)
        grid = best_time(lambda: noise.grid(GRID_4D, spacing=SPACING_4D, dtype=np.float32), 5)
        scattered = best_time(lambda: noise(points), 5)
        ratio = f"{peer / grid:.0f}x" if peer is not None else "(opensimplex not installed)"
        lines.append(
            f"| stabnoise TableNoise.default(4) (32^4) | {threads} | {samples / grid / 1e6:.0f} | "
            f"{POINTS / scattered / 1e6:.1f} | {ratio} |"
        )
    if peer is not None:
        compiled = "numba" if opensimplex.internals.njit.__module__.startswith("numba") else "pure Python"
        lines.append(
            f"| opensimplex {opensimplex.__version__ if hasattr(opensimplex, '__version__') else ''} "
            f"noise4array ({compiled}) | 1 | {samples / peer / 1e6:.2f} | | 1x |"
        )
    return lines


def rate(function, samples) -> str:
    return f"{samples / best_time(function, 5) / 1e6:.0f}"


def main():
    argparse.ArgumentParser(description=__doc__.splitlines()[0]).parse_args()  # --help; no options
    rng = np.random.default_rng(0)
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")  # other work on the machine
    lines = [
        "Million points per second (best of 5 after a warm-up), float32. Ours: quadratic B-spline "
        f"of a {TABLE}^d float32 table, and of the shipped stabilized tables (`TableNoise.default`: 128x128 "
        "in 2D, 64x64x64 in 3D; float64, evaluated in float32). Grids: 2D 1024x1024, 3D 128x128x64; "
        "points: 1M uniform.",
        "",
        "| noise | threads | 2D grid | 2D points | 3D grid | 3D points |",
        "|---|---:|---:|---:|---:|---:|",
    ]
    missing = []
    for threads in (1, 2):
        os.environ["STABNOISE_NUM_THREADS"] = str(threads)
        rows = {
            "stabnoise TableNoise (B-spline)": {d: ours(d, rng) for d in (2, 3)},
            "stabnoise TableNoise.default()": {d: ours(d, rng, stabnoise.TableNoise.default(d)) for d in (2, 3)},
        }
        if fns is not None:
            rows["pyfastnoisesimd value"] = {d: simd(d, rng, fns.NoiseType.Value, threads) for d in (2, 3)}
            rows["pyfastnoisesimd Perlin"] = {d: simd(d, rng, fns.NoiseType.Perlin, threads) for d in (2, 3)}
        if FastNoiseLite is not None and threads == 1:  # it holds the GIL: one thread only
            rows["pyfastnoiselite value"] = {d: lite(d, rng, NoiseType.NoiseType_Value) for d in (2, 3)}
            rows["pyfastnoiselite Perlin"] = {d: lite(d, rng, NoiseType.NoiseType_Perlin) for d in (2, 3)}
        for name, cases in rows.items():
            cells = []
            for dim in (2, 3):
                grid_samples = int(np.prod(GRIDS[dim]))
                cells += [rate(cases[dim]["grid"], grid_samples), rate(cases[dim]["points"], POINTS)]
            lines.append(f"| {name} | {threads} | " + " | ".join(cells) + " |")
    if fns is None:
        missing.append("pyfastnoisesimd")
    if FastNoiseLite is None:
        missing.append("pyfastnoiselite")
    lines.append("")
    if missing:
        lines.append(f"Skipped (not installed): {', '.join(missing)}.")
    kernels = "none (the numpy reference)"
    if _kernels.AVAILABLE:
        compiler = sysconfig.get_config_var("CC") or "the platform's C compiler"
        kernels = f"the C extension ({compiler.split()[0]}, flags of setup.py)"
    lines.append(
        f"Compiled kernels: {kernels}; threads set with STABNOISE_NUM_THREADS (ours) and numWorkers "
        f"(pyfastnoisesimd); pyfastnoiselite grid = its scattered call on the grid's points (it has no "
        f"grid call). Timings depend on other load on the machine (load average {load:.1f} at the start): the "
        f"two-thread rows need both cores idle."
    )
    lines += four_d_section(rng)
    lines += cellular_section(rng)
    write_results("noise", "Noise evaluation speed (million points per second)", lines)


# ------------------------------------------------------------------------------------ cellular noise
def cellular_ours(dim, rng):
    """Cellular F1, euclidean, jitter 1 on the shipped stabilized table: 1M float32 points."""
    noise = stabnoise.CellularNoise(stabnoise.default_table(dim))
    points = rng.uniform(0, 4 * noise.period[0], (POINTS, dim)).astype(np.float32)
    return lambda: noise(points)


def cellular_lite(dim, rng):
    """FastNoiseLite's cellular noise with the same settings: unit cells, euclidean F1 (its "Distance")."""
    from pyfastnoiselite.pyfastnoiselite import CellularDistanceFunction, CellularReturnType

    gen = FastNoiseLite(1)
    gen.noise_type = NoiseType.NoiseType_Cellular
    gen.frequency = 1.0  # one feature point per unit cell, as ours
    gen.cellular_distance_function = CellularDistanceFunction.CellularDistanceFunction_Euclidean
    gen.cellular_return_type = CellularReturnType.CellularReturnType_Distance  # F1 (minus 1), square-rooted
    gen.cellular_jitter = 1.0
    coords = np.ascontiguousarray(rng.uniform(0, 4 * TABLE, (dim, POINTS)).astype(np.float32))
    return lambda: gen.gen_from_coords(coords)


def cellular_section(rng) -> list[str]:
    """Cellular noise against pyfastnoiselite's, same run (issue 15's goal: at least its speed)."""
    lines = [
        "",
        "## Cellular noise",
        "",
        "F1 with the euclidean distance (the square root taken, as FastNoiseLite's Distance return, which is "
        "F1 - 1), feature points with jitter 1, unit cells, 1M uniform float32 points, best of 5. Ours: "
        "`CellularNoise` on the shipped stabilized tables (128x128, 64x64x64), exact search (every cell that "
        "can hold F1 or F2); FastNoiseLite searches the 3^d block of cells around the point.",
        "",
        "| noise | threads | 2D points | 3D points | ratio 2D | ratio 3D |",
        "|---|---:|---:|---:|---:|---:|",
    ]
    lite_rates = None
    if FastNoiseLite is not None:  # it holds the GIL: one thread only
        lite_rates = {d: POINTS / best_time(cellular_lite(d, rng), 5) / 1e6 for d in (2, 3)}
        lines.append(f"| pyfastnoiselite cellular | 1 | {lite_rates[2]:.1f} | {lite_rates[3]:.1f} | 1 | 1 |")
    for threads in (1, 2):
        os.environ["STABNOISE_NUM_THREADS"] = str(threads)
        ours = {d: POINTS / best_time(cellular_ours(d, rng), 5) / 1e6 for d in (2, 3)}
        ratios = [f"{ours[d] / lite_rates[d]:.2f}" if lite_rates else "-" for d in (2, 3)]
        lines.append(
            f"| stabnoise CellularNoise | {threads} | {ours[2]:.1f} | {ours[3]:.1f} | " + " | ".join(ratios) + " |"
        )
    if lite_rates is None:
        lines.append('pyfastnoiselite is not installed (`pip install "stabnoise[peers]"`): no ratio.')
    lines += ["", "Ratio: our rate / pyfastnoiselite's in this run. Command: `python benchmarks/bench_noise.py`."]
    return lines


if __name__ == "__main__":
    main()
