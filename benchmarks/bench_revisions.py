"""Two source trees of stabnoise side by side, to tell whether a change moved the speed.

Run: ``python benchmarks/bench_revisions.py BASE HEAD [--rounds 7]`` where BASE and HEAD are checkouts
(each with its compiled kernels built in place: ``python setup.py build_ext --inplace``), for example a
``git worktree`` of the commit before a change and the working tree. Writes
``results/revisions.md``.

Each round runs every case once in a fresh process per tree (the order of the two trees alternates from
round to round), one thread, so both trees meet the same load; the table gives each tree's median of the
rounds and the ratio HEAD/BASE of the medians with the spread of the per-round ratios (min–max). The
machine's load average before and after the run is recorded: read the ratios, not the rates.

The cases use only the public API, so that both trees run the same calls: table noise on a grid and at
scattered points (2D, 3D), cellular noise at points, fBm on a grid, a measure of a 128x128 table, a
64x64 stabilization (the spectral method), a GLSL export and importing the package.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

from _common import write_results

#: The cases: name → (statement run once to set up, statement timed, what it does).
CASES = {
    "grid 2D": (
        "n = stabnoise.TableNoise.default(2)",
        "n.grid((1024, 1024), spacing=0.125, dtype=np.float32)",
        "1024² grid of TableNoise.default(2), float32",
    ),
    "points 2D": (
        "n = stabnoise.TableNoise.default(2); p = rng.uniform(0, 512, (10**6, 2)).astype(np.float32)",
        "n(p)",
        "1M scattered 2D points",
    ),
    "points 3D": (
        "n = stabnoise.TableNoise.default(3); p = rng.uniform(0, 256, (10**6, 3)).astype(np.float32)",
        "n(p)",
        "1M scattered 3D points",
    ),
    "cellular 2D": (
        "n = stabnoise.CellularNoise(stabnoise.default_table(2)); "
        "p = rng.uniform(0, 512, (2 * 10**5, 2)).astype(np.float32)",
        "n(p)",
        "200k cellular 2D points",
    ),
    "fBm grid 2D": (
        "n = stabnoise.FractalNoise(stabnoise.TableNoise.default(2))",
        "n.grid((512, 512), spacing=0.125, dtype=np.float32)",
        "512² grid of 6-octave fBm",
    ),
    "measure": ("t = rng.uniform(-1, 1, (128, 128))", "stabnoise.measure(t)", "the three measures of a 128² table"),
    "stabilize": ("", "stabnoise.stabilize((64, 64), rng=1)", "a 64² stabilization (spectral)"),
    "export glsl": (
        "t = stabnoise.default_table(2); d = tempfile.mkdtemp()",
        "stabnoise.export_table(t, os.path.join(d, 'n.glsl'), overwrite=True)",
        "GLSL export of the shipped 2D table",
    ),
}

#: What one fresh process runs for one case: set up, one warm-up call, then the best of `repeat` calls.
WORKER = """
import json, os, sys, tempfile, time
start = time.perf_counter()
import numpy as np
import stabnoise
imported = time.perf_counter() - start
rng = np.random.default_rng(1)
setup, statement, repeat = sys.argv[1], sys.argv[2], int(sys.argv[3])
exec(setup)
code = compile(statement, "<case>", "exec")
exec(code)
times = []
for _ in range(repeat):
    start = time.perf_counter()
    exec(code)
    times.append(time.perf_counter() - start)
print(json.dumps({"best": min(times), "import": imported}))
"""


def run_case(tree: Path, setup: str, statement: str, repeat: int) -> dict:
    """One fresh process of `tree`'s package: the best time of the statement, and the import time."""
    environment = {
        **os.environ,
        "PYTHONPATH": str(tree / "src"),
        "STABNOISE_NUM_THREADS": "1",
        "OMP_NUM_THREADS": "1",
        "OPENBLAS_NUM_THREADS": "1",
    }
    output = subprocess.run(
        [sys.executable, "-c", WORKER, setup, statement, str(repeat)],
        env=environment,
        capture_output=True,
        text=True,
        check=True,
        cwd=tree,
    ).stdout
    return json.loads(output.splitlines()[-1])


def label(tree: Path) -> str:
    """The tree's commit (short hash), with a mark when it has changes not committed; else its folder name."""
    try:
        commit = subprocess.run(
            ["git", "-C", str(tree), "rev-parse", "--short", "HEAD"], capture_output=True, text=True, check=True
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "-C", str(tree), "status", "--porcelain", "--untracked-files=no"],
            capture_output=True,
            text=True,
            check=True,
        ).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return tree.name
    return f"{commit}{' with uncommitted changes' if dirty else ''}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("base", type=Path)
    parser.add_argument("head", type=Path)
    parser.add_argument("--rounds", type=int, default=7)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--case", action="append", choices=list(CASES), help="only these cases (repeatable)")
    arguments = parser.parse_args()
    cases = {name: CASES[name] for name in arguments.case or CASES}
    trees = {"base": arguments.base.resolve(), "head": arguments.head.resolve()}
    load_before = os.getloadavg()
    times = {name: {tree: [] for tree in trees} for name in [*cases, "import"]}
    for round_ in range(arguments.rounds):
        order = list(trees) if round_ % 2 == 0 else list(trees)[::-1]
        for index, (name, (setup, statement, _)) in enumerate(cases.items()):
            for tree in order:
                result = run_case(trees[tree], setup, statement, arguments.repeat)
                times[name][tree].append(result["best"])
                if index == 0:  # one import time per round and tree
                    times["import"][tree].append(result["import"])
    load_after = os.getloadavg()
    lines = [
        f"BASE: `{label(trees['base'])}`, HEAD: `{label(trees['head'])}`. {arguments.rounds} rounds, each case in a "
        f"fresh process per tree (alternating which goes first), best of {arguments.repeat} calls after a "
        "warm-up, one thread; medians over the rounds.",
        f"Load average (1, 5, 15 min) before: {', '.join(f'{x:.2f}' for x in load_before)}; after: "
        f"{', '.join(f'{x:.2f}' for x in load_after)}.",
        "",
        "| case | base (ms) | head (ms) | head/base | per-round ratio range |",
        "|---|---:|---:|---:|---|",
    ]
    descriptions = {name: case[2] for name, case in CASES.items()} | {"import": "import numpy and stabnoise"}
    for name, by_tree in times.items():
        base, head = (statistics.median(by_tree[tree]) for tree in ("base", "head"))
        ratios = [h / b for b, h in zip(by_tree["base"], by_tree["head"])]
        lines.append(
            f"| {descriptions[name]} | {base * 1e3:.2f} | {head * 1e3:.2f} | {head / base:.3f} | "
            f"{min(ratios):.2f}–{max(ratios):.2f} |"
        )
    write_results("revisions", "Two revisions side by side", lines)


if __name__ == "__main__":
    main()
