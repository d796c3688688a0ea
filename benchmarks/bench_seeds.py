"""Seeds that cost nothing: what a seed costs, and whether fBm bands decorrelate better with per-band variants.

1. The cost of a seed: ``TableNoise(table, rng=seed)`` (one of the table's variants) against a new
   stabilization of the same shape.
2. fBm bands, offsets only (``FractalNoise(source)``) against a variant per band
   (``FractalNoise(source, band_variants=True)``), for the shipped tables of both presets and several
   source seeds (each seed a variant of the source, so the offsets meet the table differently). For
   every pair of bands ``b < c`` the correlation of ``N_b(L^b x + o_b)`` and ``N_c(L^c x + o_c)`` over one
   period (integer lacunarity 2: with ``y = 2^b x`` the pair is ``N_b(y + o_b)``, ``N_c(2^(c-b) y + o_c)``
   over one period of ``y``), in units of σ, the sampling error of the correlation of independent
   fields with these spectra (random phases: ``σ² = Σ|A|²|B|² / (Σ|A|² Σ|B|²)``), exact on period grids
   with two samples per cell of the finer band. In 3D only adjacent bands (``c = b + 1``, a 256³ grid;
   bands further apart would need up to 1024³ samples, and their spectra overlap less). From the
   correlations, the fBm variance over ``σ_N² Σ w_b²`` (1 for uncorrelated bands):
   ``1 + 2 Σ_{b<c} w_b w_c ρ_bc / Σ w_b²`` (3D: over adjacent pairs).

Writes ``results/seeds.md``. Usage: ``python3 benchmarks/bench_seeds.py [--seeds 8] [--octaves 4]``.
"""

from __future__ import annotations

import argparse
import itertools
import math
import time

import numpy as np
from _common import best_time, write_results

import stabnoise


def pair_correlation(low, high, ratio, offsets, period):
    """Correlation of ``low(y + o_low)`` and ``high(ratio * y + o_high)`` over one period, and its σ."""
    samples = 2 * ratio
    shape = tuple(samples * n for n in period)
    a = low.grid(shape, spacing=1.0 / samples, offset=offsets[0]).astype(np.float64)
    b = high.grid(shape, spacing=ratio / samples, offset=offsets[1]).astype(np.float64)
    a -= a.mean()
    b -= b.mean()
    rho = float(np.sum(a * b) / math.sqrt(np.sum(a * a) * np.sum(b * b)))
    pa, pb = (np.abs(np.fft.fftn(field)) ** 2 for field in (a, b))
    sigma = math.sqrt(float(np.sum(pa * pb))) / math.sqrt(float(pa.sum() * pb.sum()))
    return rho, sigma


def band_statistics(fractal, furthest):
    """Correlations (in σ) of the pairs of bands at most `furthest` apart, and the fBm variance over σ² Σ w²."""
    sources, offsets, weights = fractal.band_sources, fractal.offsets, fractal.weights
    z, excess = [], 0.0
    for b, c in itertools.combinations(range(fractal.octaves), 2):
        if c - b > furthest:
            continue
        rho, sigma = pair_correlation(sources[b], sources[c], 2 ** (c - b), (offsets[b], offsets[c]), fractal.period)
        z.append(rho / sigma)
        excess += 2.0 * weights[b] * weights[c] * rho
    return np.array(z), 1.0 + excess / float(np.sum(weights**2))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=8, help="source seeds per table (1D and 2D)")
    parser.add_argument("--seeds-3d", type=int, default=3, help="source seeds per 3D table")
    parser.add_argument("--octaves", type=int, default=4)
    args = parser.parse_args()

    lines = [
        "## What a seed costs",
        "",
        "| table | variants offered | `TableNoise(table, rng=seed)` | new stabilization |",
        "|---|---|---|---|",
    ]
    for dim in (1, 2, 3):
        table = stabnoise.default_table(dim)
        variant_time = best_time(lambda t=table: stabnoise.TableNoise(t, rng=12345), repeat=5)
        count = len(stabnoise.TableNoise(table).variants_of())
        shape = "x".join(map(str, table.values.shape))
        if dim < 3:
            start = time.perf_counter()
            stabnoise.stabilize(table.values.shape, rng=1, preset="default")
            stabilize_time = f"{time.perf_counter() - start:.2f} s"
        else:
            stabilize_time = "not run (tens of seconds)"
        lines.append(f"| default {shape} | {count} | {variant_time * 1e3:.2f} ms | {stabilize_time} |")

    lines += [
        "",
        f"## fBm bands: offsets only against a variant per band ({args.octaves} octaves, lacunarity 2, gain 0.5)",
        "",
        "Per table: over the source seeds, the RMS and the largest |correlation| of the pairs of bands (all "
        "pairs in 1D and 2D, adjacent ones in 3D) in units of σ, the sampling error of independent fields "
        "(exact over one period), and the mean |fBm variance / (σ² Σ w²) - 1|.",
        "",
        "| table | seeds | offsets: RMS z | offsets: max z | offsets: var. error | variants: RMS z | "
        "variants: max z | variants: var. error |",
        "|---|---|---|---|---|---|---|---|",
    ]
    totals = {False: [], True: []}
    for preset in ("default", "separable"):
        for dim in (1, 2, 3):
            table = stabnoise.default_table(dim, preset=preset)
            seeds = args.seeds if dim < 3 else args.seeds_3d
            furthest = 1 if dim == 3 else args.octaves
            row = {}
            for variants in (False, True):
                zs, errors = [], []
                for seed in range(seeds):
                    source = stabnoise.TableNoise(table, rng=seed)
                    fractal = stabnoise.FractalNoise(source, octaves=args.octaves, band_variants=variants)
                    z, ratio = band_statistics(fractal, furthest)
                    zs.append(z)
                    errors.append(abs(ratio - 1.0))
                zs = np.concatenate(zs)
                totals[variants].append(zs)
                row[variants] = (float(np.sqrt(np.mean(zs**2))), float(np.max(np.abs(zs))), float(np.mean(errors)))
            shape = "x".join(map(str, table.values.shape))
            cells = " | ".join(f"{r:.2f} | {m:.2f} | {e:.4f}" for r, m, e in (row[False], row[True]))
            lines.append(f"| {preset} {shape} | {seeds} | {cells} |")
            print(lines[-1], flush=True)
    # RMS z of n values of independent fields is 1 with a standard error of about 1/sqrt(2n)
    rms = {key: float(np.sqrt(np.mean(np.concatenate(value) ** 2))) for key, value in totals.items()}
    error = 1.0 / math.sqrt(2 * np.concatenate(totals[True]).size)
    better = rms[True] < rms[False] - 2 * error
    lines += [
        "",
        f"RMS z over every table and seed: offsets only {rms[False]:.2f}, variants per band "
        f"{rms[True]:.2f} (independent fields: 1 ± {error:.2f}). "
        + (
            "Per-band variants decorrelate the bands better."
            if better
            else "Per-band variants do not decorrelate the bands better than the offsets (not by two standard "
            "errors): the default stays offsets only (`band_variants=False`)."
        ),
    ]
    write_results("seeds", "Seeds that cost nothing", lines)


if __name__ == "__main__":
    main()
