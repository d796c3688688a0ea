"""Frozen reference values of the library, which the tests of the library and of every export read.

Writes ``tests/data/reference_values.npz`` (the tables, the points and the library's values at them) and
``tests/data/reference_values.json`` (provenance: library and numpy versions, the git commit, this
command; per group the exact call behind every array and which ones depend on the C math library).
The shader, C-header, WebGL and OSL tests compare an export with these values rather than with the
library of the moment, so a change that moves the library and its exports together is caught.

Groups (each a dict of input arrays, assignments and outputs, evaluated in that order):

- ``shipped_<preset>_<d>d``: the shipped tables (1D to 4D, both presets) at points on lattice lines,
  on cell boundaries and cell centres, negative and large: value (float64 and float32), gradient, fBm,
  turbulence, every combinator, cellular noise (every return type and distance), loop noise and
  variants (seeds);
- ``shader_<d>d``, ``c_header_<d>d``, ``cellular_c_<d>d``, ``cellular_shader_<d>d``,
  ``combinators_<d>d``, ``browser``, ``osl_<d>d``: the tables and point sets of the export tests
  (near and far points, lattice points, cell boundaries), with what each test compares.

Usage::

    python scripts/make_reference_values.py          # write the files
    python scripts/make_reference_values.py --check  # compare the library of the moment with them
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

import stabnoise
from stabnoise import CellularNoise, FractalNoise, LoopNoise, TableNoise, default_table, fbm, fractal_noise, turbulence
from stabnoise.noise.cellular import CELL_RETURNS, DISTANCES

ROOT = Path(__file__).resolve().parent.parent
VALUES = ROOT / "tests" / "data" / "reference_values.npz"
RECORD = ROOT / "tests" / "data" / "reference_values.json"
#: Seed of every random table and point set below (the tests' fixture seed).
SEED = 20070901
#: Largest relative difference --check allows for a value that depends on the C math library (pow in the
#: fBm band offsets, sin and cos in the loop noise): a last-bit change there moves such a value by a few
#: ulps of the band coordinates times the noise's slope, far below this.
LIBM_TOLERANCE = 1e-12
#: Largest difference, in ulps of an array's largest |value|, that --check allows when table noise runs on
#: the plain-numpy reference kernels (no compiled extension, or STABNOISE_PURE_NUMPY=1): they sum the 3^d
#: weighted table values axis by axis, in another order than the compiled kernels whose values are frozen
#: (measured: at most 6 ulps, in 4D). With the compiled kernels every other value must be equal.
NUMPY_ULPS = 16

#: The combinator calls of the exports, as (function, its arguments after the point, mode, the library's options).
COMBINATOR_CASES = [
    ("ridged", "4, 2.0, 0.5, 1.0, 2.0", "ridged", {"octaves": 4}),
    (
        "ridged",
        "3, 1.7, 0.8, 0.6, 1.3",
        "ridged",
        {"octaves": 3, "lacunarity": 1.7, "gain": 0.8, "signal_offset": 0.6, "ridge_gain": 1.3},
    ),
    ("billow", "5, 2.0, 0.5", "billow", {"octaves": 5}),
    ("hybrid", "4, 2.0, 0.6, 0.7", "hybrid", {"octaves": 4, "gain": 0.6}),
    ("pingpong", "4, 2.0, 0.5, 2.0", "pingpong", {"octaves": 4}),
    ("pingpong", "2, 3.0, 0.5, 0.75", "pingpong", {"octaves": 2, "lacunarity": 3.0, "strength": 0.75}),
    ("warp", "1.0, 3, 2.0, 0.5", "warp", {"amplitude": 1.0, "octaves": 3}),
    ("warp", "-4.5, 1, 2.0, 0.5", "warp", {"amplitude": -4.5, "octaves": 1}),
]
#: The fBm options the shader drivers pass besides the defaults (an odd number of bands, another ratio and gain).
OTHER_FBM = (3, 1.9, 0.6)
#: Every cellular return type and metric at jitter 1 and 0.6 (the C header's test).
CELLULAR_C_CASES = [(r, d, j) for r in CELL_RETURNS for d in DISTANCES for j in (1.0, 0.6)]
#: The return/metric pairs the shader and OSL drivers write.
CELLULAR_SHADER_CASES = [
    ("f1", "euclidean"),
    ("f2", "manhattan"),
    ("f2-f1", "chebyshev"),
    ("value", "euclidean"),
    ("f1", "chebyshev"),
    ("f2", "euclidean"),
]
#: The OSL renders' grids per dimension (origin, column step, row step, resolution): dyadic steps, so that
#: a float32 shader computes the points exactly; negative coordinates and more than one period.
OSL_GRIDS = {
    1: ((-20.0, 0.0, 0.0), (0.03125, 0.0, 0.0), (1.25, 0.0, 0.0)),
    2: ((-6.0, -5.0, 0.0), (0.375, 0.0, 0.0), (0.0, 0.375, 0.0)),
    3: ((-3.0, -2.0, -4.0), (0.375, 0.0, 0.125), (0.0, 0.375, 0.25)),
}
OSL_RESOLUTION = 32
#: The coarser grid (same region, steps twice as long) of the OSL combinator and cellular renders.
OSL_COARSE_RESOLUTION = 16
OSL_SHAPES = {1: (16,), 2: (16, 12), 3: (8, 6, 10)}
#: The WebGL page's region: rows x columns, spacing, as `stabnoise render --size/--spacing`.
BROWSER_SIZE, BROWSER_SPACING = (48, 64), 0.37
BROWSER_MODES = ("ridged", "billow", "hybrid", "pingpong", "warp")


# --- point sets ---------------------------------------------------------------------------------------------


def shipped_points(shape) -> np.ndarray:
    """Lattice points, cell boundaries (t = 0), cell centres of the cellular lattice, random, negative and large."""
    rng = np.random.default_rng(SEED + len(shape))
    n = np.array(shape, dtype=float)
    near = rng.uniform(-2.0, 2.0, (48, len(shape))) * n
    near[:12] = np.round(near[:12])  # lattice points: weights 1/8, 3/4, 1/8
    near[12:24] = np.round(near[12:24]) + 0.5  # table noise's cell boundaries, cellular noise's cell centres
    near[24:30, 0] = np.round(near[24:30, 0])  # on one lattice line only
    far = np.round(rng.uniform(-3.0, 3.0, (16, len(shape))) * n) + 1000.0 * n * rng.choice([-1, 1], (16, 1))
    far[::2] += 0.25
    large = rng.uniform(-1.0, 1.0, (8, len(shape))) * 2.0**30
    return np.concatenate([near, far, large])


def shader_points(shape, rng, near_count: int, far_count: int) -> np.ndarray:
    """Float32 points: near (random in [-2n, 2n], a sixth on lattice points, a sixth on cell boundaries), then far.

    Far: whole and half lattice coordinates about ±1000 periods away (exact in float32).
    """
    size = np.array(shape)
    near = rng.uniform(-2.0, 2.0, (near_count, len(shape))) * size
    sixth = near_count // 6
    near[:sixth] = np.round(near[:sixth])  # lattice points: weights 1/8, 3/4, 1/8
    near[sixth : 2 * sixth] = np.round(near[sixth : 2 * sixth]) + 0.5  # cell boundaries: t = 0
    far = np.round(rng.uniform(-3.0, 3.0, (far_count, len(shape))) * size)
    far += 1000.0 * size * rng.choice([-1, 1], (far_count, 1))
    far[::2] += 0.5
    return np.concatenate([near, far]).astype(np.float32)


def c_header_points(shape, rng) -> np.ndarray:
    """Points inside and far outside the table, on cell boundaries and lattice points, in both signs."""
    points = rng.uniform(-3.0, 3.0, (300, len(shape))) * np.array(shape)
    points[:40] = np.round(points[:40])  # lattice points: weights 1/8, 3/4, 1/8
    points[40:80] = np.round(points[40:80]) + 0.5  # cell boundaries: t = 0
    points[80:90] += 1000.0 * np.array(shape)
    points[90:100] -= 1000.0 * np.array(shape)
    return points


def quarter_step_table(shape, rng) -> np.ndarray:
    """A float32 table whose feature positions (jitter 1 and 1/2) keep away from the 2^-8 grid's rounding edges.

    Every position lies a quarter step or more from a boundary, so float32 and float64 round it alike.
    """
    steps = rng.integers(0, 256, shape)
    return (-1.0 + 2.0 * (steps + 0.25) / 256).astype(np.float32)


def osl_points(dim: int, resolution: int = OSL_RESOLUTION) -> np.ndarray:
    """The OSL grid's points at `resolution` pixels a side, pixel (column, row) at index column * resolution + row.

    A coarser grid spans the same region with its steps scaled by ``OSL_RESOLUTION / resolution``.
    """
    origin, column_step, row_step = (np.array(v) for v in OSL_GRIDS[dim])
    scale = OSL_RESOLUTION // resolution
    columns, rows = np.divmod(np.arange(resolution**2), resolution)
    return (origin + (columns[:, None] * column_step + rows[:, None] * row_step) * scale)[:, :dim]


# --- helpers the calls use ----------------------------------------------------------------------------------


def to_8bit(levels16) -> np.ndarray:
    """16-bit levels quantized to 8 bits the way a display does: round(v * 255 / 65535)."""
    return np.rint(np.asarray(levels16, dtype=np.float64) * 255 / 65535).astype(np.uint8)


def render_8bit(table, *options) -> np.ndarray:
    """``stabnoise render table.npy OPTIONS`` of `table`, its 16-bit PNG quantized to 8 bits."""
    from PIL import Image

    from stabnoise.cli.main import main

    with tempfile.TemporaryDirectory() as folder:
        np.save(Path(folder) / "table.npy", table)
        with contextlib.redirect_stdout(io.StringIO()):  # the command's one line about what it wrote
            main(["render", str(Path(folder) / "table.npy"), *options, "--output", str(Path(folder) / "r.png")])
        with Image.open(Path(folder) / "r.png") as image:
            return to_8bit(np.asarray(image, dtype=np.int64))


def region(offset, z=None) -> np.ndarray:
    """The WebGL page's points: rows x columns from `offset`, BROWSER_SPACING apart (and a third coordinate `z`)."""
    r, c = np.meshgrid(np.arange(BROWSER_SIZE[0]), np.arange(BROWSER_SIZE[1]), indexing="ij")
    axes = [offset[0] + r * BROWSER_SPACING, offset[1] + c * BROWSER_SPACING]
    return np.stack(axes if z is None else [*axes, np.full(r.shape, z)], axis=-1)


def cellular_stack(table, points, cases, jitter=None) -> np.ndarray:
    """Cellular noise of `table` (an array as float64) at `points` for each (return, distance[, jitter]) of `cases`."""
    table = table.astype(np.float64) if isinstance(table, np.ndarray) else table
    rows = []
    for case in cases:
        options = {"cell_return": case[0], "distance": case[1], "jitter": case[2] if jitter is None else jitter}
        rows.append(CellularNoise(table, **options)(points))
    return np.stack(rows)


def cellular_widths(table, cases, jitter=None) -> np.ndarray:
    """The output range's width of each case of :func:`cellular_stack`."""
    return np.array(
        [
            np.ptp(
                CellularNoise(
                    table.astype(np.float64),
                    cell_return=case[0],
                    distance=case[1],
                    jitter=case[2] if jitter is None else jitter,
                ).range
            )
            for case in cases
        ]
    )


def combinators(source) -> list:
    """The noises of :data:`COMBINATOR_CASES` over `source`."""
    return [fractal_noise(mode, source, **options) for _, _, mode, options in COMBINATOR_CASES]


#: What the recorded calls may name.
NAMESPACE = {
    "np": np,
    "CellularNoise": CellularNoise,
    "FractalNoise": FractalNoise,
    "LoopNoise": LoopNoise,
    "TableNoise": TableNoise,
    "default_table": default_table,
    "fbm": fbm,
    "fractal_noise": fractal_noise,
    "turbulence": turbulence,
    "CELLULAR_C_CASES": CELLULAR_C_CASES,
    "CELLULAR_SHADER_CASES": CELLULAR_SHADER_CASES,
    "OSL_COARSE_RESOLUTION": OSL_COARSE_RESOLUTION,
    "cellular_stack": cellular_stack,
    "cellular_widths": cellular_widths,
    "combinators": combinators,
    "osl_points": osl_points,
    "region": region,
    "render_8bit": render_8bit,
    "to_8bit": to_8bit,
}


# --- the groups ---------------------------------------------------------------------------------------------


def shipped_groups() -> dict:
    groups = {}
    for preset in ("default", "separable"):
        for dim in (1, 2, 3, 4):
            define = {"table": f"default_table({dim}, preset={preset!r})", "noise": "TableNoise(table)"}
            outputs = {
                "value": "noise(points)",
                "value_float32": "noise(points.astype(np.float32))",
                "gradient_float32": "noise.gradient(points.astype(np.float32))",
                "gradient": "noise.gradient(points)",
            }
            if dim <= 3:
                outputs.update({"fbm": "fbm(noise, points)", "turbulence": "turbulence(noise, points)"})
                outputs.update({mode: f"fractal_noise({mode!r}, noise)(points)" for mode in BROWSER_MODES})
                outputs["cellular"] = "cellular_stack(table, points, CELLULAR_C_CASES)"
            if dim >= 2:
                outputs["loop"] = "LoopNoise(noise)(points[:, :-1])"
            outputs.update({f"variant_{seed}": f"TableNoise(table, rng={seed})(points)" for seed in (1, 2, 12345)})
            libm = ["fbm", "turbulence", *BROWSER_MODES, "loop"]
            shape = stabnoise.defaults.DEFAULT_TABLE_SHAPES[dim]
            groups[f"shipped_{preset}_{dim}d"] = {
                "inputs": {"points": shipped_points(shape)},
                "define": define,
                "outputs": outputs,
                "libm": libm,
            }
    return groups


def shader_groups() -> dict:
    """tests/test_shader_exports.py: the C header (float64 table) and the shaders (its float32 rounding)."""
    groups = {}
    for shape in [(32,), (16, 24), (8, 12, 16)]:
        rng = np.random.default_rng(SEED + len(shape))
        table = rng.uniform(-1.0, 1.0, shape)
        # the library's noise of the float32-rounded table, which the shaders and the C header store
        define = {
            "p": "points.astype(np.float64)",
            "noise": "TableNoise(table.astype(np.float32).astype(np.float64), bounds=(-1.0, 1.0))",
            "other": "FractalNoise(noise, octaves=3, lacunarity=1.9, gain=0.6)",
        }
        outputs = {
            "value": "noise(p)",
            "fbm": "FractalNoise(noise)(p)",
            "fbm_other": "other(p)",
            "gradient": "noise.gradient(p)",
            "widths": "np.array([2.0, np.ptp(FractalNoise(noise).range), np.ptp(other.range)])",
        }
        groups[f"shader_{len(shape)}d"] = {
            "inputs": {"table": table, "points": shader_points(shape, rng, 450, 75), "far": np.array(75)},
            "define": define,
            "outputs": outputs,
            "libm": [k for k in outputs if k.startswith("fbm")] + ["widths"],
        }
    return groups


def c_groups() -> dict:
    """tests/test_export.py, tests/test_cellular_export.py (C) and tests/test_export_combinators.py (C and shaders)."""
    groups = {}
    for shape in [(16,), (8, 6), (4, 6, 8)]:
        d = len(shape)
        rng = np.random.default_rng(SEED + 10 + d)
        groups[f"c_header_{d}d"] = {
            "inputs": {"table": rng.uniform(-1.0, 1.0, shape), "points": c_header_points(shape, rng)},
            "define": {},
            "libm": [],
            "outputs": {"value": "TableNoise(table.astype(np.float32).astype(np.float64))(points)"},
        }
        table = rng.uniform(-1, 1, shape).astype(np.float32)
        points = rng.uniform(-3.0, 3.0, (100, d)) * np.array(shape)
        points[:20] += 1000.0 * np.array(shape)
        points[20:40] -= 1000.0 * np.array(shape)
        groups[f"cellular_c_{d}d"] = {
            "inputs": {"table": table, "points": points},
            "define": {},
            "libm": [],
            "outputs": {"values": "cellular_stack(table, points, CELLULAR_C_CASES)"},
        }
        table = quarter_step_table(shape, rng)
        near = rng.uniform(-2.0, 2.0, (300, d)) * np.array(shape)
        far = np.round(rng.uniform(-3.0, 3.0, (50, d)) * np.array(shape)) + 0.25 + 1000.0 * np.array(shape)
        points = np.concatenate([near, far]).astype(np.float32)
        groups[f"cellular_shader_{d}d"] = {
            "inputs": {"table": table, "points": points},
            "define": {"p": "points.astype(np.float64)"},
            "libm": [],
            # float32 values: the shaders compute in float32 and the tests allow 1e-5 of the range
            "outputs": {
                f"values_{j}": f"cellular_stack(table, p, CELLULAR_SHADER_CASES, jitter={j}).astype(np.float32)"
                for j in (1.0, 0.5)
            }
            | {
                f"widths_{jitter}": f"cellular_widths(table, CELLULAR_SHADER_CASES, jitter={jitter})"
                for jitter in (1.0, 0.5)
            },
        }
        points = rng.uniform(-2.0, 2.0, (400, d)) * np.array(shape)
        points[:40] = np.round(points[:40])  # lattice points
        groups[f"combinators_{d}d"] = {
            "inputs": {"table": rng.uniform(-1, 1, shape), "points": points.astype(np.float32)},
            "define": {
                "source": "TableNoise(table.astype(np.float32).astype(np.float64))",
                "p": "points.astype(np.float64)",
            },
            "outputs": {
                "values": "np.stack([noise(p) for noise in combinators(source)])",
                "widths": "np.array([np.ptp(noise.range) for noise in combinators(source)])",
            },
            "libm": ["values", "widths"],
        }
    return groups


def browser_group() -> dict:
    """tests/test_browser.py and the WebGL test of tests/test_cellular_export.py: the 8-bit levels compared."""
    rng = np.random.default_rng(SEED + 20)
    size = ("--size", f"{BROWSER_SIZE[0]}x{BROWSER_SIZE[1]}", "--spacing", str(BROWSER_SPACING))
    inputs = {
        "plane": rng.uniform(-1, 1, (16, 12)),
        "volume": rng.uniform(-1, 1, (6, 8, 10)),
        "cells": rng.uniform(-1, 1, (16, 12)),
    }
    define = {
        "plane_noise": "TableNoise(plane)",
        "volume_noise": "TableNoise(volume)",
        "width": "np.ptp(plane_noise.range)",
    }
    outputs = {
        "value": f"render_8bit(plane, *{size})",
        "fbm": f"render_8bit(plane, *{size}, '--offset', '-9.3', '--mode', 'fbm')",
        "slice": "to_8bit(np.rint((volume_noise(region((0.2, 1.7), z=-3.3)) - volume_noise.range[0])"
        " / np.ptp(volume_noise.range) * 65535))",
        "cellular": f"render_8bit(cells, *{size}, '--offset', '-3,2', '--mode', 'cellular')",
    }
    for axis in (0, 1):
        outputs[f"gradient_{axis}"] = (
            f"np.rint((plane_noise.gradient(region((-2.6, 5.1)))[..., {axis}] + width)"
            " / (2 * width) * 255).astype(np.uint8)"
        )
    for mode in BROWSER_MODES:
        outputs[mode] = f"render_8bit(plane, *{size}, '--offset', '-4.1,2.3', '--mode', {mode!r})"
        outputs[f"range_{mode}"] = (
            f"np.array(fractal_noise({mode!r}, TableNoise(plane.astype(np.float32).astype(np.float64))).range)"
        )
    return {
        "browser": {
            "inputs": inputs,
            "define": define,
            "outputs": outputs,
            "libm": ["fbm", *BROWSER_MODES, *(f"range_{mode}" for mode in BROWSER_MODES)],
        }
    }


def osl_groups() -> dict:
    """tests/test_osl.py and the OSL tests of tests/test_cellular_export.py and tests/test_export_combinators.py."""
    groups = {}
    for dim in (1, 2, 3):
        table = np.random.default_rng(SEED + dim).uniform(-1, 1, OSL_SHAPES[dim]).astype(np.float32)
        inputs = {"table": table, "cells": quarter_step_table(OSL_SHAPES[dim], np.random.default_rng(dim))}
        # float32 values: Cycles computes in float32 and the tests allow 1e-5 of the range (rounding: 6e-8)
        outputs = {
            "value": "noise(points)",
            "gradient": "noise.gradient(points)",
            "fbm": "fbm(noise, points, octaves=5, lacunarity=1.875, gain=0.6)",
            "fbm_default": "fbm(noise, points)",
            "combinators": "np.stack([c(coarse) for c in combinators(TableNoise(table.astype(np.float64)))])",
            "cellular": "cellular_stack(cells, coarse, CELLULAR_SHADER_CASES, jitter=1.0)",
        }
        outputs = {name: f"({expression}).astype(np.float32)" for name, expression in outputs.items()}
        outputs.update(
            {
                "range": "np.array(noise.range)",
                "combinator_widths": "np.array([np.ptp(c.range) for c in combinators(noise)])",
                "cellular_widths": "cellular_widths(cells, CELLULAR_SHADER_CASES, jitter=1.0)",
            }
        )
        define = {
            "noise": "TableNoise(table)",
            "points": f"osl_points({dim})",
            "coarse": f"osl_points({dim}, OSL_COARSE_RESOLUTION)",
        }
        groups[f"osl_{dim}d"] = {
            "inputs": inputs,
            "define": define,
            "outputs": outputs,
            "libm": ["fbm", "fbm_default", "combinators"],
        }
    return groups


def groups() -> dict:
    """Every group: name -> {"inputs": arrays, "define": name -> expression, "outputs": name -> expression, "libm"}."""
    return shipped_groups() | shader_groups() | c_groups() | browser_group() | osl_groups()


# --- evaluation, files and the check ------------------------------------------------------------------------


def evaluate(group: dict, inputs: dict) -> dict:
    """The outputs of `group` computed by the library of the moment from `inputs`."""
    namespace = {**NAMESPACE, **inputs}
    for name, expression in group["define"].items():
        namespace[name] = eval(expression, namespace)  # the recorded calls, constants of this script
    return {name: np.asarray(eval(expression, namespace)) for name, expression in group["outputs"].items()}


def provenance() -> dict:
    try:
        commit = subprocess.run(
            ["git", "rev-parse", "HEAD"], cwd=ROOT, capture_output=True, text=True, check=True
        ).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        commit = None
    return {
        "stabnoise": stabnoise.__version__,
        "git_commit": commit,
        "numpy": np.__version__,
        "python": sys.version.split()[0],
        "call": "python scripts/make_reference_values.py",
        "seed": SEED,
    }


def write() -> None:
    arrays, record = (
        {},
        {
            "provenance": provenance(),
            "libm_tolerance": LIBM_TOLERANCE,
            "combinator_cases": COMBINATOR_CASES,
            "other_fbm": OTHER_FBM,
            "cellular_c_cases": CELLULAR_C_CASES,
            "cellular_shader_cases": CELLULAR_SHADER_CASES,
            "osl_grids": OSL_GRIDS,
            "osl_resolution": OSL_RESOLUTION,
            "osl_coarse_resolution": OSL_COARSE_RESOLUTION,
            "groups": {},
        },
    )
    for name, group in groups().items():
        outputs = evaluate(group, group["inputs"])
        for key, value in {**group["inputs"], **outputs}.items():
            arrays[f"{name}.{key}"] = value
        record["groups"][name] = {
            "inputs": sorted(group["inputs"]),
            "define": group["define"],
            "outputs": group["outputs"],
            "libm": [k for k in group["libm"] if k in outputs],
        }
    VALUES.parent.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(VALUES, **arrays)
    RECORD.write_text(json.dumps(record, indent=1) + "\n")
    print(f"wrote {VALUES.name} ({VALUES.stat().st_size} bytes) and {RECORD.name}: {len(arrays)} arrays")


def load() -> tuple[dict, dict]:
    """The frozen arrays (group -> name -> array) and the record."""
    record = json.loads(RECORD.read_text())
    arrays = {name: {} for name in record["groups"]}
    with np.load(VALUES) as data:
        for key in data.files:
            name, _, item = key.partition(".")
            arrays[name][item] = data[key]
    return arrays, record


def tolerance(expected: np.ndarray, *, libm: bool) -> float:
    """The largest difference from `expected` allowed (see LIBM_TOLERANCE and NUMPY_ULPS); 0 means equal."""
    from stabnoise.noise import _kernels

    largest = float(np.abs(expected).max(initial=0.0))
    if libm:
        return LIBM_TOLERANCE * max(1.0, largest)
    if (_kernels._ckernels is not None and not _kernels.PURE_NUMPY) or expected.dtype.kind != "f":
        return 0.0
    return NUMPY_ULPS * float(np.spacing(expected.dtype.type(largest)))


def differences(name: str, frozen: dict, record: dict) -> list[str]:
    """What the library of the moment computes differently from the frozen arrays of group `name`."""
    entry = record["groups"][name]
    computed = evaluate(entry, {key: frozen[key] for key in entry["inputs"]})
    found = []
    for key, value in computed.items():
        expected = frozen[key]
        allowed = tolerance(expected, libm=key in entry["libm"])
        same = value.dtype == expected.dtype and value.shape == expected.shape
        if not same or np.abs(value.astype(np.float64) - expected.astype(np.float64)).max(initial=0.0) > allowed:
            found.append(f"{name}.{key}")
    return found


def check() -> int:
    arrays, record = load()
    changed = [key for name in record["groups"] for key in differences(name, arrays[name], record)]
    print("\n".join(changed) if changed else f"the library matches {VALUES.name} ({len(record['groups'])} groups)")
    return 1 if changed else 0


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="compare the library with the files instead")
    args = parser.parse_args(argv)
    if args.check:
        return check()
    write()
    return 0


if __name__ == "__main__":
    sys.exit(main())
