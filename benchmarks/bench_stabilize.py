"""Stabilization quality and speed against the paper (run: python benchmarks/bench_stabilize.py).

Reproduces the paper's Table 1 (1D tables of 128 values in [-0.5, 0.5], aperiodic AC; separate and
composite optimization, both methods) and Table 2 (time per table in 1D, 2D and 3D, with the peak
memory of the 3D run, for the default and the separable preset), and runs the default method and the
paper's side by side on one objective.
Writes benchmarks/results/stabilize.md; a line on stderr as each row is done (the whole run takes about
20 minutes).

Options: ``--seeds N`` (Table 1 seeds for the default method, 100), ``--paper-seeds N`` (for the
paper's method, 5), ``--paper-time S`` (time limit of one run of the paper's method, 60 s),
``--skip-3d``, ``--skip-4d``; ``--4d-only [--4d-runs N]`` runs only the 4D 32⁴ rows (both presets, N
runs each, goal <= 30 s for the default preset) and appends them to the results; ``--blas-only
[--blas-runs N]`` runs only the BLAS-threads comparison (2D 128², default method, with and without
the optimizers' one-thread limit, alternating, N runs each) and appends it to the results.
"""

from __future__ import annotations

import argparse
import datetime
import importlib
import json
import os
import resource
import subprocess
import sys
import time

import numpy as np
from _common import RESULTS, machine, write_results
from threadpoolctl import threadpool_info

import stabnoise

#: The stabilizer's constants (the BLAS thread limit of a run is read there when the run starts).
STABILIZER = importlib.import_module("stabnoise._stabilize._constants")

HALF = (-0.5, 0.5)
PAPER_TABLE1 = {  # Yoon & Lee 2007, Table 1 (mean of 100 tables)
    "before": (102.5153, 12.2456, 5.7672),
    "separate": (23.0342, 3.7643, None),  # the separate BL value is lost in the paper's text
    "composite": (25.0466, 4.6672, 0.0),
}
PAPER_TABLE2 = {"1D 128": 12.0, "2D 128x128": 243.0, "3D 128x128x128": 183 * 60.0}  # seconds, Core2 2.13 GHz
#: The 4D table (issue 15; the paper has no 4D): the shipped size, and its goal for the default preset.
SHAPE_4D = (32, 32, 32, 32)
GOAL_4D = 30.0
SEPARATE = {"CS": (1, 0, 0), "AC": (0, 1, 0), "BL": (0, 0, 1)}
#: Table 2 runs both shipped presets: the default (isotropic) and the separable one.
TABLE2_PRESETS = ("default", "separable")
#: After/before goals of CS, AC, BL per preset: the separable preset's BL has an exact projection
#: (goal 1e-4); the isotropic one keeps CS <= 1e-3 and AC <= 0.04 of a random table's, with no BL goal.
QUALITY_GOALS = {"separable": (0.001, 0.03, 1e-4), "default": (0.001, 0.04, float("inf"))}
_START = time.perf_counter()


def progress(row: str) -> None:
    """Say on stderr that `row` is done, with the minutes since the start."""
    print(f"[{(time.perf_counter() - _START) / 60:5.1f} min] {row}", file=sys.stderr, flush=True)


def ratios(result):
    return np.array(
        [result.after.cs / result.before.cs, result.after.ac / result.before.ac, result.after.bl / result.before.bl]
    )


def table1(seeds, method, max_time=None):
    """Mean before/after of every setting of Table 1 (raw terms: the paper preset's bounds and AC)."""
    rows = {}
    options = {"preset": "paper", "method": method, "max_time": max_time}
    for term, weights in SEPARATE.items():
        results = [stabnoise.stabilize((128,), rng=seed, weights=weights, **options) for seed in seeds]
        progress(f"Table 1, method {method}: {term} alone, {len(results)} seeds")
        index = "CS AC BL".split().index(term)
        rows[f"separate {term}"] = (
            np.mean([[r.before.cs, r.before.ac, r.before.bl][index] for r in results]),
            np.mean([[r.after.cs, r.after.ac, r.after.bl][index] for r in results]),
            np.mean([r.elapsed for r in results]),
        )
    composites = (
        ("composite, paper weights", {}),
        # the paper's band limit, so that BL compares with its Table 1
        (
            "composite, default weights",
            {"weights": (1, 1, 4), "preset": "separable", "bounds": HALF, "periodic": False},
        ),
    )
    for label, extra in composites:
        merged = {**options, **extra}
        results = [stabnoise.stabilize((128,), rng=seed, **merged) for seed in seeds]
        progress(f"Table 1, method {method}: {label}, {len(results)} seeds")
        rows[label] = (
            np.mean([[r.before.cs, r.before.ac, r.before.bl] for r in results], axis=0),
            np.mean([[r.after.cs, r.after.ac, r.after.bl] for r in results], axis=0),
            np.mean([ratios(r) for r in results], axis=0),
            np.mean([r.elapsed for r in results]),
        )
    return rows


def table1_lines(rows, method, count):
    lines = [
        f"**method={method!r}**, mean of {count} seeds:",
        "",
        "| setting | CS | AC | BL | time |",
        "|---|---:|---:|---:|---:|",
    ]
    for term in SEPARATE:
        before, after, seconds = rows[f"separate {term}"]
        cells = ["" for _ in range(3)]
        cells["CS AC BL".split().index(term)] = f"{before:.4g} → {after:.4g} ({after / before:.3f})"
        lines.append(f"| {term} alone | {' | '.join(cells)} | {seconds:.3f} s |")
    for label in ("composite, paper weights", "composite, default weights"):
        before, after, ratio, seconds = rows[label]
        cells = [f"{b:.4g} → {a:.4g} ({q:.3g})" for b, a, q in zip(before, after, ratio)]
        lines.append(f"| {label} | {' | '.join(cells)} | {seconds:.3f} s |")
    return lines


def timing(shape, seeds, **options):
    results = [stabnoise.stabilize(shape, rng=seed, **options) for seed in seeds]
    return results, float(np.mean([r.elapsed for r in results]))


def run_in_child(preset: str, shape=(128, 128, 128), seed: int = 0):
    """One stabilization (3D 128³ unless told) in a fresh process, so that its peak resident memory is its own."""
    code = (
        "import json, resource, stabnoise\n"
        "usage = lambda: resource.getrusage(resource.RUSAGE_SELF)\n"
        f"r = stabnoise.stabilize({tuple(shape)!r}, rng={seed}, preset={preset!r})\n"
        "print(json.dumps({'elapsed': r.elapsed, 'nit': r.nit, 'message': r.message,"
        " 'ratios': [r.after.cs / r.before.cs, r.after.ac / r.before.ac, r.after.bl / r.before.bl],"
        " 'peak_mib': usage().ru_maxrss / 1024, 'cpu': usage().ru_utime + usage().ru_stime}))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    progress(f"{'x'.join(map(str, shape))} {preset}, seed {seed}, in a fresh process")
    return json.loads(out.strip().splitlines()[-1])


def side_by_side(shape, preset, paper_time):
    """The default method; the paper's given 50 times its time; the paper's given `paper_time`."""
    fast = stabnoise.stabilize(shape, rng=0, preset=preset)
    given = stabnoise.stabilize(shape, rng=0, preset=preset, method="paper", max_time=50 * fast.elapsed)
    longer = stabnoise.stabilize(shape, rng=0, preset=preset, method="paper", max_time=paper_time)
    return fast, given, longer


def blas_threads(runs: int):
    """2D 128² default stabilizations, alternately with and without the optimizers' BLAS limit.

    Alternating runs in one process see the same load on the machine; both rows make the same table.
    """
    limit = STABILIZER.OPTIMIZER_BLAS_THREADS
    times = {"one thread": [], "unlimited": []}
    tables = {}
    try:
        for _ in range(runs):
            for label, threads in (("unlimited", None), ("one thread", limit)):
                STABILIZER.OPTIMIZER_BLAS_THREADS = threads
                start = time.perf_counter()
                result = stabnoise.stabilize((128, 128), rng=0)
                times[label].append(time.perf_counter() - start)
                tables[label] = result
                progress(f"BLAS threads: {label}, run {len(times[label])} of {runs}")
    finally:
        STABILIZER.OPTIMIZER_BLAS_THREADS = limit
    return times, tables


def blas_lines(runs: int):
    threads = sorted({info["num_threads"] for info in threadpool_info() if info["user_api"] == "blas"})
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    times, tables = blas_threads(runs)
    lines = [
        f"## BLAS threads in a stabilization run: 2D 128², default method and preset, seed 0 ({datetime.date.today()})",
        "",
        f"{machine()}; BLAS threads by default {threads}; load average {load:.2f} at the start. {runs} runs of"
        " each, alternating, in one process (`python benchmarks/bench_stabilize.py --blas-only`).",
        "",
        "| BLAS during the run | best | median | worst | iterations | objective after |",
        "|---|---:|---:|---:|---:|---:|",
    ]
    for label, values in times.items():
        result = tables[label]
        lines.append(
            f"| {label} | {min(values):.2f} s | {float(np.median(values)):.2f} s | {max(values):.2f} s | "
            f"{result.nit} | {result.objective_after:.6g} |"
        )
    speedup = float(np.median(times["unlimited"]) / np.median(times["one thread"]))
    lines += ["", f"Median speed-up of the limit: {speedup:.2f}x.", ""]
    return lines


def append_section(name: str, lines: list[str]) -> None:
    """Append a section to ``results/<name>.md`` (atomically), keeping what is there."""
    path = RESULTS / f"{name}.md"
    text = path.read_text().rstrip("\n") + "\n\n" + "\n".join(lines)
    temporary = path.with_suffix(".md.tmp")
    temporary.write_text(text)
    temporary.replace(path)
    print("\n".join(lines))


def four_d_rows(preset: str, runs: int) -> list[str]:
    """Table 2 rows of the 4D 32⁴ table: `runs` runs in child processes (seeds 0, 1, ...), mean and slowest."""
    done = [run_in_child(preset, SHAPE_4D, seed) for seed in range(runs)]
    seconds = [run["elapsed"] for run in done]
    q = np.mean([run["ratios"] for run in done], axis=0)
    goal = f"<= {GOAL_4D:g} s" if preset == "default" else ""
    peak = max(run["peak_mib"] for run in done)
    cpu = np.mean([run["cpu"] for run in done])  # the process's own CPU time, imports included: moves less with load
    return [
        f"| 4D 32x32x32x32 (mean of {runs}, slowest {max(seconds):.1f} s, CPU {cpu:.1f} s, peak memory {peak:.0f} "
        f"MiB) | {preset} | - | {np.mean(seconds):.1f} s | - | {goal} | {q[0]:.3g} | {q[1]:.3g} | {q[2]:.3g} |"
    ]


def four_d_lines(runs: int) -> list[str]:
    load = os.getloadavg()[0]
    lines = [
        "## 4D 32x32x32x32 (default method, both presets)",
        "",
        f"`python benchmarks/bench_stabilize.py --4d-only --4d-runs {runs}`, each run in a fresh process; "
        f"load average {load:.1f} at the start (the machine is shared: other work slows the runs).",
        "",
        "| table | preset | paper (2007 Core2) | stabnoise | speed-up | goal | CS | AC | BL |",
        "|---|---|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for preset in TABLE2_PRESETS:
        lines += four_d_rows(preset, runs)
    lines += ["", f"Load average at the end: {os.getloadavg()[0]:.1f}.", ""]
    return lines


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seeds", type=int, default=100)
    parser.add_argument("--paper-seeds", type=int, default=5)
    parser.add_argument("--paper-time", type=float, default=60.0)
    parser.add_argument("--skip-3d", action="store_true")
    parser.add_argument("--skip-4d", action="store_true")
    parser.add_argument("--4d-only", dest="four_d_only", action="store_true", help="only the 4D rows, appended")
    parser.add_argument("--4d-runs", dest="four_d_runs", type=int, default=3)
    parser.add_argument("--blas-only", action="store_true", help="only the BLAS-threads comparison, appended")
    parser.add_argument("--blas-runs", type=int, default=5)
    args = parser.parse_args()
    if args.four_d_only:
        append_section("stabilize", four_d_lines(args.four_d_runs))
        return
    if args.blas_only:
        append_section("stabilize", blas_lines(args.blas_runs))
        return

    lines = ["## Table 1: 1D tables of 128 values in [-0.5, 0.5], aperiodic AC", ""]
    lines += [
        "Paper (mean of 100): before CS 102.5153, AC 12.2456, BL 5.7672; separate after CS 23.0342,"
        " AC 3.7643; composite after CS 25.0466, AC 4.6672, BL 0 — as fractions of before CS 0.24,"
        " AC 0.38. Each cell: before → after (after/before). Raw terms (the paper preset) for the separate"
        " rows and the paper-weights row; normalized terms with weights (1, 1, 4) for the last row.",
        "",
    ]
    spectral_rows = table1(range(args.seeds), "spectral")
    lines += table1_lines(spectral_rows, "spectral", args.seeds) + [""]
    paper_rows = table1(range(args.paper_seeds), "paper", max_time=args.paper_time)
    lines += table1_lines(paper_rows, "paper", args.paper_seeds)
    lines += [
        "",
        f"(the paper's method is stopped after {args.paper_time:g} s per table where it has not converged)",
        "",
    ]

    goals = [
        ("1D paper weights", spectral_rows["composite, paper weights"][2], (0.24, 0.38, 0.05)),
        ("1D default weights", spectral_rows["composite, default weights"][2], (0.05, 0.30, 0.01)),
    ]

    lines += [
        "## Table 2: time per table (default method; the default preset and the separable one)",
        "",
        "| table | preset | paper (2007 Core2) | stabnoise | speed-up | goal | CS | AC | BL |",
        "|---|---|---:|---:|---:|---:|---:|---:|---:|",
    ]
    runs = [("1D 128", (128,), range(20), 0.1), ("2D 128x128", (128, 128), range(5), 2.4)]
    seconds_of = {}
    for preset in TABLE2_PRESETS:
        for label, shape, seeds, goal in runs:
            results, seconds = timing(shape, seeds, preset=preset)
            progress(f"Table 2: {label} {preset}, {len(seeds)} seeds")
            quality = np.mean([ratios(r) for r in results], axis=0)
            seconds_of[label, preset] = seconds
            if shape == (128, 128):
                goals.append((f"2D 128x128 {preset}", quality, QUALITY_GOALS[preset]))
            lines.append(
                f"| {label} (mean of {len(seeds)}) | {preset} | {PAPER_TABLE2[label]:g} s | {seconds:.3f} s | "
                f"{PAPER_TABLE2[label] / seconds:.0f}x | <= {goal:g} s | "
                f"{quality[0]:.3g} | {quality[1]:.3g} | {quality[2]:.3g} |"
            )
        if not args.skip_3d:
            run = run_in_child(preset)
            seconds_of["3D 128x128x128", preset] = run["elapsed"]
            goals.append((f"3D 128^3 {preset}", np.array(run["ratios"]), QUALITY_GOALS[preset]))
            q = run["ratios"]
            lines.append(
                f"| 3D 128x128x128 (one run, peak memory {run['peak_mib']:.0f} MiB, goal <= 2048) | {preset} | "
                f"{PAPER_TABLE2['3D 128x128x128']:g} s | {run['elapsed']:.1f} s | "
                f"{PAPER_TABLE2['3D 128x128x128'] / run['elapsed']:.0f}x | <= 110 s | "
                f"{q[0]:.3g} | {q[1]:.3g} | {q[2]:.3g} |"
            )
        if not args.skip_4d:
            lines += four_d_rows(preset, 1)
    lines += [
        "",
        "CS, AC, BL: after/before, mean over the runs; BL under each preset's own band limit (the "
        "radial one cannot fall near 0: a spectrum that fills the band keeps energy where the round "
        "low band's response is between 0 and 1).",
        "",
    ]
    lines += ["Time of the default (isotropic) preset against the separable one, same seeds (goal <= 1.5x):", ""]
    lines += [
        f"- {label}: {seconds_of[label, 'default'] / seconds_of[label, 'separable']:.2f}x"
        for label in PAPER_TABLE2
        if (label, "separable") in seconds_of
    ]
    lines.append("")

    lines += [
        "## Quality goals (after/before, mean over seeds)",
        "",
        "| setting | CS | AC | BL | goal CS / AC / BL | met |",
        "|---|---:|---:|---:|---|---|",
    ]
    for label, values, goal in goals:
        met = all(v <= g for v, g in zip(values, goal))
        lines.append(
            f"| {label} | {values[0]:.3g} | {values[1]:.3g} | {values[2]:.3g} | "
            f"{' / '.join(f'{g:g}' for g in goal)} | {'yes' if met else 'NO'} |"
        )

    lines += [
        "",
        "## Side by side: the default method against the paper's, same objective and seed",
        "",
        "The paper's method runs twice: with 50 times the default method's time, and with a long limit.",
        "",
        "| table, preset | default: objective, time | paper's in 50x the time | paper's, long run "
        "| goal met (lower than the paper's in 50x the time) |",
        "|---|---|---|---|---|",
    ]
    for label, shape, preset in (
        ("1D 128", (128,), "paper"),
        ("1D 128", (128,), "default"),
        ("2D 128x128", (128, 128), "default"),
    ):
        fast, given, longer = side_by_side(shape, preset, args.paper_time * (5 if len(shape) > 1 else 2))
        progress(f"side by side: {label}, {preset}")
        lines.append(
            f"| {label}, {preset} | {fast.objective_after:.5g}, {fast.elapsed:.3f} s | "
            f"{given.objective_after:.5g}, {given.elapsed:.2f} s, {given.nit} it. | "
            f"{longer.objective_after:.5g}, {longer.elapsed:.1f} s, {longer.nit} it. ({longer.message}) | "
            f"{'yes' if fast.objective_after < given.objective_after else 'NO'} |"
        )
    peak_mib = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    lines += ["", f"Peak resident memory of this whole run: {peak_mib:.0f} MiB.", ""]
    lines += blas_lines(args.blas_runs)
    write_results("stabilize", "Stabilization against the paper's Tables 1 and 2", lines)


if __name__ == "__main__":
    main()
