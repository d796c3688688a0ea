"""Big fields: chunked rendering into Zarr and PNG against the in-memory grid, memory and speed, in one run.

Run: ``python benchmarks/bench_big.py`` (writes ``results/big.md``); ``--quick`` runs every case at a
quarter of the sizes per axis (2D) or half (3D), for a check in a minute.

Goals (issue 14):

- 32768² float32 fBm (6 octaves, the shipped 2D table) into Zarr with peak memory at most 1.5 GB and
  throughput at least 70% of the in-memory grid's, measured in the same run;
- 1024³ float32 noise (the shipped 3D table) into Zarr with peak memory at most 2 GB;
- 2 local worker processes against 1 (a ``dask.distributed.LocalCluster``, one thread each and one
  kernel thread each): at least 1.7x on a field of at least 16384²;
- an 8192² 16-bit PNG (``stabnoise render``) with peak memory at most 0.5 GB.

Every case runs in a fresh Python process of its own, so that its peak memory is its own maximum
resident set size (``os.wait4``) from interpreter start to exit, imports included. The in-memory grid
of the throughput comparison is ``FractalNoise.grid`` at 16384² (a 32768² float32 grid is 4 GiB plus the
same again in band temporaries); throughput is samples per second of wall time, the Zarr case's
including compression and writing.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from _common import write_results

HERE = Path(__file__).resolve()


def case_grid(size: int) -> dict:
    import numpy as np

    import stabnoise

    noise = stabnoise.FractalNoise(stabnoise.TableNoise.default(dim=2), octaves=6)
    start = time.perf_counter()
    values = noise.grid((size, size), dtype=np.float32)
    seconds = time.perf_counter() - start
    return {"seconds": seconds, "samples": values.size}


def case_zarr(shape, mode: str, folder: str, scheduler: str = "threads") -> dict:
    import stabnoise
    from stabnoise.io.schedulers import open_scheduler
    from stabnoise.io.zarr_store import write_zarr

    noise = stabnoise.TableNoise.default(dim=len(shape))
    if mode == "fbm":
        noise = stabnoise.FractalNoise(noise, octaves=6)
    field = noise.to_dask(tuple(shape), dtype="float32")
    with open_scheduler(scheduler) as where:
        # a small render first, so that the workers have imported stabnoise and zarr before the clock starts
        write_zarr(
            noise.to_dask((64,) * len(shape), dtype="float32"),
            Path(folder) / "warm.zarr",
            attributes={},
            scheduler=where,
        )
        start = time.perf_counter()
        write_zarr(field, Path(folder) / "field.zarr", attributes={}, scheduler=where)
        seconds = time.perf_counter() - start
    size = sum(f.stat().st_size for f in (Path(folder) / "field.zarr").rglob("*") if f.is_file())
    return {"seconds": seconds, "samples": field.size, "bytes": size, "chunks": field.numblocks}


def _cpu_seconds() -> float:
    import resource

    usage = resource.getrusage(resource.RUSAGE_SELF)
    return usage.ru_utime + usage.ru_stime


def case_cluster(size: int, workers: int, folder: str) -> dict:
    os.environ["STABNOISE_NUM_THREADS"] = "1"  # inherited by the workers: one core each
    from distributed import Client, LocalCluster

    with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with Client(cluster) as client:
            os.makedirs(f"{folder}/warm")
            case_zarr((256, 256), "fbm", f"{folder}/warm", scheduler=cluster.scheduler_address)  # imports
            before = client.run(_cpu_seconds)
            result = case_zarr((size, size), "fbm", folder, scheduler=cluster.scheduler_address)
            after = client.run(_cpu_seconds)
    # CPU seconds of each worker process over the render: what the machine's other load does not change
    result["worker_cpu"] = sorted(after[w] - before[w] for w in after)
    return result


def case_png(size: int, folder: str) -> dict:
    from stabnoise.cli.main import main

    start = time.perf_counter()
    try:
        main(["render", "default-2d", "--mode", "fbm", "--size", f"{size}x{size}", "-o", f"{folder}/field.png"])
    except SystemExit as stop:
        if stop.code:
            raise
    return {"seconds": time.perf_counter() - start, "samples": size * size}


def _seconds(results) -> str:
    return ", ".join(f"{result['seconds']:.1f}" for result in results)


def run_case(*arguments) -> dict:
    """Run one case in a fresh interpreter; its result with ``peak`` (bytes of maximum resident set)."""
    with tempfile.TemporaryDirectory(dir=os.environ.get("BENCH_TMP")) as folder:
        command = [sys.executable, str(HERE), "--case", json.dumps([*arguments, folder])]
        process = subprocess.Popen(command, stdout=subprocess.PIPE, text=True)
        output = process.stdout.read()
        _, status, usage = os.wait4(process.pid, 0)
        if status:
            raise RuntimeError(f"case {arguments} failed with status {status}: {output}")
    result = json.loads(output.strip().splitlines()[-1])
    result["peak"] = usage.ru_maxrss * 1024
    return result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="smaller sizes (a check, not the goals)")
    parser.add_argument("--repeat", type=int, default=2, help="runs of each cluster case, best kept (default 2)")
    parser.add_argument("--case", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.case:
        name, *rest = json.loads(args.case)
        function = {"grid": case_grid, "zarr": case_zarr, "cluster": case_cluster, "png": case_png}[name]
        if name == "grid":
            rest = rest[:-1]
        print(json.dumps(function(*rest)))
        return
    big2d, grid2d, cluster2d, volume, png = 32768, 16384, 16384, 1024, 8192
    if args.quick:
        big2d, grid2d, cluster2d, volume, png = big2d // 4, grid2d // 4, cluster2d // 4, volume // 2, png // 4
    load = os.getloadavg()[0]
    grid = run_case("grid", grid2d)
    zarr2d = run_case("zarr", [big2d, big2d], "fbm")
    zarr3d = run_case("zarr", [volume] * 3, "noise")
    # 1 and 2 workers alternately, best of --repeat each: other work on the machine comes and goes
    ones, twos = [], []
    for _ in range(args.repeat):
        ones.append(run_case("cluster", cluster2d, 1))
        twos.append(run_case("cluster", cluster2d, 2))
    one, two = (min(runs, key=lambda r: r["seconds"]) for runs in (ones, twos))
    image = run_case("png", png)

    def rate(result):
        return result["samples"] / result["seconds"] / 1e6

    gib = 2**30
    ratio = rate(zarr2d) / rate(grid)
    speedup = one["seconds"] / two["seconds"]
    # on two idle cores the 2-worker render takes as long as its busiest worker's CPU time
    cpu_speedup = sum(one["worker_cpu"]) / max(two["worker_cpu"])
    rows = [
        ("in-memory `FractalNoise.grid`, fBm 6 octaves, float32", f"{grid2d}²", grid, "-", "(reference)"),
        (
            "Zarr, fBm 6 octaves, float32, threads",
            f"{big2d}²",
            zarr2d,
            "≤ 1.5 GB, ≥ 70% of the grid's rate",
            f"{ratio:.0%} of the grid's rate",
        ),
        ("Zarr, noise, float32, threads", f"{volume}³", zarr3d, "≤ 2 GB", ""),
        ("Zarr, fBm, LocalCluster 1 worker process", f"{cluster2d}²", one, "-", ""),
        (
            "Zarr, fBm, LocalCluster 2 worker processes",
            f"{cluster2d}²",
            two,
            "≥ 1.7x of 1 worker",
            f"{speedup:.2f}x of 1 worker",
        ),
        ("`stabnoise render --mode fbm`, 16-bit PNG", f"{png}²", image, "≤ 0.5 GB", ""),
    ]
    lines = [
        f"Sizes: {'quick check (--quick), below the goal sizes' if args.quick else 'the goal sizes'}. "
        f"Load average at the start: {load:.1f} (other work on the machine slows every row alike).",
        "",
        "| case | size | seconds | million samples/s | peak memory (GiB) | goal | measured |",
        "|---|---:|---:|---:|---:|---|---|",
    ]
    for name, size, result, goal, measured in rows:
        lines.append(
            f"| {name} | {size} | {result['seconds']:.1f} | {rate(result):.0f} | "
            f"{result['peak'] / gib:.2f} | {goal} | {measured} |"
        )
    lines += [
        "",
        f"Zarr stores: {zarr2d['chunks']} and {zarr3d['chunks']} chunks (the default, about 4 million samples "
        f"each), Blosc zstd level 1 with byte shuffle: {zarr2d['bytes'] / (4 * zarr2d['samples']):.1%} and "
        f"{zarr3d['bytes'] / (4 * zarr3d['samples']):.1%} of the raw float32 bytes. Peak memory: the maximum "
        "resident set of the case's own process (imports included; a LocalCluster's workers are other "
        "processes and not counted). Cluster rows: `STABNOISE_NUM_THREADS=1` and one thread per worker, so "
        "1 worker uses one core and 2 use two; best of "
        f"{args.repeat} alternating runs each ({_seconds(ones)} s against {_seconds(twos)} s). Wall time moves with "
        "the machine's other load; the workers' own CPU time does not: 1 worker used "
        f"{sum(one['worker_cpu']):.1f} CPU s, the 2 workers {', '.join(f'{c:.1f}' for c in two['worker_cpu'])} "
        f"CPU s, so on two idle cores the 2-worker render would take its busiest worker's time: "
        f"{cpu_speedup:.2f}x of 1 worker.",
        "",
        "Run: `python benchmarks/bench_big.py"
        + (" --quick" if args.quick else "")
        + (f" --repeat {args.repeat}" if args.repeat != 2 else "")
        + "`.",
    ]
    write_results("big", "Big fields: chunked rendering into Zarr and PNG", lines)


if __name__ == "__main__":
    main()
