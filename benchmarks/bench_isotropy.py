"""Isotropic against separable stabilization, side by side with the noises users pick for isotropy.

For independent seeds, stabilizes a 2D table with the ``"separable"`` preset (today's default) and with
the ``"isotropic"`` preset (radial band limit), and analyses the noise of each beside value noise,
Perlin's improved noise and, when ``pyfastnoiselite`` is installed, FastNoiseLite's OpenSimplex2, with
:func:`stabnoise.analysis.analyze_seeds` (periodic noises exactly over one period). Reports every
property as mean ± standard deviation over the seeds, the stabilization time and the tables' CS and AC
against a uniform random table of the same seed, then the same for 3D tables (noise analysed on 2D
slices), where the anisotropy is also measured on the full 3D spectrum
(:func:`stabnoise.analysis.volume_anisotropy`: a slice cannot show a 3D noise's isotropy). Writes
``results/isotropy.md``.

Usage: ``python3 benchmarks/bench_isotropy.py [--seeds 8] [--size 128] [--seeds-3d 3] [--size-3d 64]
[--skip-2d]`` (``--skip-2d`` keeps the 2D section of the existing results file).
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np
from _common import RESULTS, write_results

import stabnoise
from stabnoise import analysis
from stabnoise.report import PROPERTIES

PRESETS = ("separable", "isotropic")
#: The properties compared, by their key in :data:`stabnoise.report.PROPERTIES` (lower is better).
COMPARED = ("band_limited", "non_periodic", "stationary", "isotropic", "lattice")


def stabilized_kind(preset: str, shape, record: dict):
    """A ``seed -> TableNoise`` builder stabilizing one table per seed (cached), recording its cost."""
    cache = {}

    def make(seed):
        if seed not in cache:
            start = time.perf_counter()
            result = stabnoise.stabilize(shape, rng=seed, preset=preset)
            record.setdefault("seconds", []).append(time.perf_counter() - start)
            before, after = result.before, result.after
            record.setdefault("cs", []).append(after.cs / before.cs)
            record.setdefault("ac", []).append(after.ac / before.ac)
            cache[seed] = stabnoise.TableNoise(result)
        return cache[seed]

    return make


def peer_kinds(dim: int, size: int) -> dict:
    """The comparison kinds available here: value noise, Perlin's, and OpenSimplex2 if installed."""
    kinds = {
        "value": lambda seed: stabnoise.builtin_noise("value", dim=dim, rng=seed, period=size),
        "perlin": lambda seed: stabnoise.builtin_noise("perlin", dim=dim, rng=seed),
    }
    try:
        import pyfastnoiselite  # noqa: F401 - only to know whether the peer kind can be made
    except ImportError:
        return kinds
    kinds["opensimplex2"] = lambda seed: stabnoise.builtin_noise("opensimplex2", dim=dim, rng=seed)
    return kinds


def run(dim: int, size: int, seeds: int) -> list[str]:
    """Analyse every kind in `dim` dimensions over `seeds` seeds; the results section as lines."""
    shape = (size,) * dim
    records = {preset: {} for preset in PRESETS}
    kinds = {f"stabilized {preset}": stabilized_kind(preset, shape, records[preset]) for preset in PRESETS}
    kinds.update(peer_kinds(dim, size))
    results, volume = {}, {}
    for name, make in kinds.items():
        start = time.perf_counter()
        results[name] = analysis.analyze_seeds(make, seeds=seeds, name=name, rng=dim)
        if dim == 3:
            volume[name] = analysis.analyze_volume(make, seeds=seeds, rng=dim)
        print(f"{dim}D {name}: {time.perf_counter() - start:.1f} s", flush=True)
    lines = [
        f"## {dim}D, {'x'.join(map(str, shape))} tables, {seeds} seeds",
        "",
        "| kind | " + " | ".join(PROPERTIES[key].label for key in COMPARED) + " |",
        "|---" * (len(COMPARED) + 1) + "|",
    ]
    estimates = {name: {key: PROPERTIES[key].estimate(result) for key in COMPARED} for name, result in results.items()}
    for name, row in estimates.items():
        cells = [f"{row[key].mean:.4f} ± {row[key].std:.4f}" for key in COMPARED]
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    iso, sep = estimates["stabilized isotropic"], estimates["stabilized separable"]
    lines += ["", "Isotropic against separable (better/worse only beyond twice the combined standard error):", ""]
    for key in COMPARED:
        a, b = iso[key], sep[key]
        verdict = (
            "same within uncertainty" if not analysis.separated(a, b) else "better" if a.mean < b.mean else "worse"
        )
        ratio = a.mean / b.mean if b.mean else float("nan")
        lines.append(f"- {PROPERTIES[key].label}: {a.mean:.4f} against {b.mean:.4f} ({ratio:.2f}x) — {verdict}")
    if volume:
        lines += volume_lines(volume)
    lines += [
        "",
        "| preset | stabilization time (median) | CS after/before (max) | AC after/before (max) |",
        "|---|---:|---:|---:|",
    ]
    for preset, record in records.items():
        lines.append(
            f"| {preset} | {np.median(record['seconds']):.2f} s | {max(record['cs']):.2g} | {max(record['ac']):.3f} |"
        )
    return lines + [""]


def volume_lines(volume: dict) -> list[str]:
    """Anisotropy and band limitation on the full 3D spectrum per kind, and isotropic against separable."""
    lines = [
        "",
        "On the full 3D spectrum (`stabnoise.analysis.analyze_volume`: anisotropy over 18 cells of equal "
        "solid angle, and the share of energy outside the best octave [f, 2f]; periodic noises exactly "
        "over one period at 4 samples per cell, others from 16 Hann-windowed 64³ cubes), mean ± standard "
        "deviation over the seeds:",
        "",
        "| kind | 3D anisotropy | 3D energy outside the best octave | its f (cycles per unit) |",
        "|---|---:|---:|---:|",
    ]
    lines += [
        f"| {name} | {v.anisotropy.mean:.4f} ± {v.anisotropy.std:.4f} | "
        f"{v.band_outside.mean:.4f} ± {v.band_outside.std:.4f} | {v.best_low.mean:.3f} |"
        for name, v in volume.items()
    ]
    lines.append("")
    for label, attribute in (("3D anisotropy", "anisotropy"), ("3D energy outside the best octave", "band_outside")):
        iso = getattr(volume["stabilized isotropic"], attribute)
        sep = getattr(volume["stabilized separable"], attribute)
        verdict = (
            "same within uncertainty"
            if not analysis.separated(iso, sep)
            else "better"
            if iso.mean < sep.mean
            else "worse"
        )
        lines.append(
            f"- {label}, isotropic against separable: {iso.mean:.4f} against {sep.mean:.4f} "
            f"({iso.mean / sep.mean:.2f}x, {100 * (iso.mean - sep.mean):+.1f} points) — {verdict}"
        )
    return lines


def previous_section(dim: int) -> list[str]:
    """The `dim`-D section of the existing results file, as it was measured."""
    path = Path(RESULTS) / "isotropy.md"
    lines = path.read_text().splitlines() if path.exists() else []
    start = next((i for i, line in enumerate(lines) if line.startswith(f"## {dim}D")), None)
    if start is None:
        raise SystemExit(f"--skip-2d needs a {dim}D section in {path.name}; run without it first")
    end = next((i for i in range(start + 1, len(lines)) if lines[i].startswith("## ")), len(lines))
    return lines[start:end]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=8)
    parser.add_argument("--size", type=int, default=128)
    parser.add_argument("--seeds-3d", type=int, default=3)
    parser.add_argument("--size-3d", type=int, default=64)
    parser.add_argument("--skip-2d", action="store_true", help="keep the 2D section of the existing results")
    args = parser.parse_args()
    lines = [
        "Anisotropy and the other noise properties of `stabnoise.report.PROPERTIES` (lower is better), "
        "mean ± standard deviation over independent seeds (`stabnoise.analysis.analyze_seeds`; "
        "periodic noises exactly over one period at 4 samples per cell, others from averaged tiles). "
        f"Command: `python3 benchmarks/bench_isotropy.py --seeds {args.seeds} --size {args.size} "
        f"--seeds-3d {args.seeds_3d} --size-3d {args.size_3d}`.",
        "",
    ]
    lines += previous_section(2) if args.skip_2d else run(2, args.size, args.seeds)
    if args.seeds_3d > 0:
        lines += run(3, args.size_3d, args.seeds_3d)
    write_results("isotropy", "Isotropic stabilization", lines)


if __name__ == "__main__":
    main()
