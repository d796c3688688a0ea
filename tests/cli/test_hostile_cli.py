"""Every command under bad and edge input: a valid output, or one line and a non-zero exit; nothing in between.

Each case runs ``stabnoise ARGS`` in-process (click's test runner, in a folder of its own) and checks:

- exit status 0 with every output it names present and readable (tables load, images open, reports
  parse), or exit status 2 with exactly one line on stderr that is neither a traceback nor a raw
  exception (status 1, "unexpected ...", is a bug the group caught);
- no ``RuntimeWarning`` (numpy's overflow and invalid-value warnings reach users' terminals);
- nothing left behind by a refused or failed run (no output, no temporary file);
- work that would take hours is refused up front (a case still running after :data:`HANG_SECONDS`
  fails; every case that works is tiny: 8x8 grids, 8x8 tables, two iterations).
"""

from __future__ import annotations

import io
import json
import math
import os
import re
import signal
import warnings
import zipfile
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from stabnoise.cli.group import cli
from stabnoise.io.files import TEMPORARY_MARK

#: A case still running after this many seconds implies work nobody asked for (a safety net, not a timing).
HANG_SECONDS = 60
HUGE = str(2**64)
#: Exception class names that must never reach a user (a message may name InputError's meaning, not it).
RAW_EXCEPTION = re.compile(r"\b(?:[A-Z][a-z]+)+(?:Error|Exception|Warning)\b|Traceback|^Error: unexpected ")


def ref(name: str) -> str:
    """The placeholder of input file `name` in a case's command line."""
    return "{" + name + "}"


class Hang(BaseException):
    """Raised in a case that runs longer than HANG_SECONDS (not an Exception: nothing may catch it)."""


# ----------------------------------------------------------------------------------------------------------
# Input files: good tables and crafted ones, written once per module.


def _npz(path, members, compression=zipfile.ZIP_DEFLATED):
    with zipfile.ZipFile(path, "w", compression=compression) as archive:
        for name, array in members.items():
            buffer = io.BytesIO()
            np.lib.format.write_array(buffer, np.asarray(array), allow_pickle=True)
            archive.writestr(f"{name}.npy", buffer.getvalue())


def _metadata(**values):
    return np.array(json.dumps(values))


def _write_inputs(folder: Path) -> dict:
    rng = np.random.default_rng(0)
    t2 = rng.uniform(-1, 1, (8, 8))
    files = {}

    def npy(name, array):
        files[name] = folder / f"{name}.npy"
        np.save(files[name], array, allow_pickle=True)

    npy("t1", rng.uniform(-1, 1, 16))
    npy("t2", t2)
    npy("t3", rng.uniform(-1, 1, (8, 8, 8)))
    npy("t4", rng.uniform(-1, 1, (4, 4, 4, 4)))
    npy("t5", rng.uniform(-1, 1, (2, 2, 2, 2, 2)))
    npy("f32", t2.astype(np.float32))
    npy("ints", rng.integers(-5, 5, (8, 8)))
    npy("bools", rng.integers(0, 2, (8, 8)).astype(bool))
    npy("constant", np.zeros((8, 8)))
    npy("odd", rng.uniform(-1, 1, (7, 8)))
    npy("tiny", np.zeros(1))
    npy("empty", np.zeros((0, 8)))
    npy("scalar", np.float64(0.5))
    npy("nan", np.where(np.eye(8, dtype=bool), np.nan, t2))
    npy("inf", np.where(np.eye(8, dtype=bool), np.inf, t2))
    npy("huge_values", t2 * 1e308)
    npy("complex", t2 + 1j)
    npy("strings", np.array(["a", "b"]))
    npy("objects", np.array([{"a": 1}, None], dtype=object))
    npy("big_endian", t2.astype(">f8"))
    files["fortran"] = folder / "fortran.npy"
    np.save(files["fortran"], np.asfortranarray(t2))
    header = io.BytesIO()
    np.lib.format.write_array(header, np.zeros(8))
    files["lying"] = folder / "lying.npy"
    files["lying"].write_bytes(header.getvalue().replace(b"(8,)", b"(9,)"))
    files["huge_header"] = folder / "huge_header.npy"
    files["huge_header"].write_bytes(header.getvalue().replace(b"(8,)", b"(99999999999,)"))
    files["garbage"] = folder / "garbage.npy"
    files["garbage"].write_bytes(b"\x93NUMPY not really")
    files["text"] = folder / "text.npy"
    files["text"].write_text("1 2 3 4")
    files["empty_file"] = folder / "empty_file.npy"
    files["empty_file"].write_bytes(b"")
    files["wrong_suffix"] = folder / "table.txt"
    files["wrong_suffix"].write_text("1 2")
    files["folder"] = folder / "folder.npy"
    files["folder"].mkdir()
    files["missing"] = folder / "missing.npy"
    files["nul"] = folder / "nul\x00.npy"
    files["fifo"] = folder / "fifo.npy"
    os.mkfifo(files["fifo"])  # reading it would wait forever for a writer
    files["loop"] = folder / "loop.npy"
    files["loop"].symlink_to(files["loop"])
    files["device"] = folder / "device.npy"
    files["device"].symlink_to("/dev/zero")  # endless zeros
    files["unreadable"] = folder / "unreadable.npy"
    np.save(files["unreadable"], t2)
    files["unreadable"].chmod(0)  # unreadable except to root

    def npz(name, members, **options):
        files[name] = folder / f"{name}.npz"
        _npz(files[name], members, **options)

    npz("z2", {"table": t2, "metadata": _metadata(bounds=[-1, 1], periodic=True, band_limit="radial", seed=3)})
    npz("z_bare", {"table": t2})
    npz("z_no_table", {"values": t2})
    npz("z_not_json", {"table": t2, "metadata": np.array("{not json")})
    npz("z_list_metadata", {"table": t2, "metadata": np.array("[1, 2]")})
    npz("z_nested", {"table": t2, "metadata": np.array('{"a": ' + "[" * 50_000 + "]" * 50_000 + "}")})
    npz("z_nan_metadata", {"table": t2, "metadata": np.array('{"bounds": [NaN, 1]}')})
    npz("z_bounds_reversed", {"table": t2, "metadata": _metadata(bounds=[1, -1])})
    npz("z_bounds_text", {"table": t2, "metadata": _metadata(bounds="wide")})
    npz("z_bounds_bools", {"table": t2, "metadata": _metadata(bounds=[False, True])})
    npz("z_bounds_narrow", {"table": t2, "metadata": _metadata(bounds=[0, 0.1])})
    npz("z_bounds_huge", {"table": t2, "metadata": _metadata(bounds=[-1e308, 1e308])})
    npz("z_periodic_text", {"table": t2, "metadata": _metadata(periodic="yes")})
    npz("z_band_limit", {"table": t2, "metadata": _metadata(band_limit="square")})
    npz("z_constraints", {"table": t2, "metadata": _metadata(constraints={"points": "everywhere"})})
    npz("z_constraints_list", {"table": t2, "metadata": _metadata(constraints=[1, 2, 3])})
    npz("z_metadata_array", {"table": t2, "metadata": np.arange(3)})
    npz("z_pickled", {"table": np.array([t2], dtype=object)})
    npz("z_stored", {"table": t2, "metadata": _metadata(bounds=[-1, 1])}, compression=zipfile.ZIP_STORED)
    files["z_lying"] = folder / "z_lying.npz"
    with zipfile.ZipFile(files["z_lying"], "w", compression=zipfile.ZIP_DEFLATED) as archive:
        archive.writestr("table.npy", header.getvalue().replace(b"(8,)", b"(10,)"))
    files["z_bare_npy"] = folder / "z_bare_npy.npz"
    files["z_bare_npy"].write_bytes(files["t2"].read_bytes())
    files["z_garbage"] = folder / "z_garbage.npz"
    files["z_garbage"].write_bytes(b"PK\x03\x04 broken zip")
    files["z_truncated"] = folder / "z_truncated.npz"
    files["z_truncated"].write_bytes(files["z2"].read_bytes()[:200])

    csv = {
        "good": "kind,x,y,value\npoint,2,3,0.25\npin,1,1,-0.5\n",
        "bom": "\ufeffkind,x,y,value\npoint,2,3,0.25\n",
        "nan": "x,y,value\n1,2,nan\n",
        "inf": "x,y,value\ninf,2,0.5\n",
        "huge": "x,y,value\n1e300,2,0.5\n",
        "outside": "x,y,value\n1,2,5\n",
        "header_only": "x,y,value\n",
        "empty": "",
        "binary": "\x00\x01\x02",
        "three_d": "x,y,z,value\n1,2,3,0.5\n",
        "unknown_column": "x,y,height\n1,2,0.5\n",
        "many": "x,y,value\n" + "".join(f"{i % 8},{i // 8},0.1\n" for i in range(64)),
    }
    for name, text in csv.items():
        files[f"csv_{name}"] = folder / f"{name}.csv"
        files[f"csv_{name}"].write_text(text, encoding="utf-8")
    return files


@pytest.fixture(scope="module")
def inputs(tmp_path_factory):
    return _write_inputs(tmp_path_factory.mktemp("inputs"))


@pytest.fixture(scope="module")
def runner():
    try:
        return CliRunner(mix_stderr=False)  # click 8.1; from 8.2 stderr is always apart
    except TypeError:
        return CliRunner()


# ----------------------------------------------------------------------------------------------------------
# The cases: (argv with {placeholders} for input files, the outputs a success must leave, what to expect).

OK, ERROR, EITHER = "ok", "error", "either"


class Case:
    """One invocation: `argv` ({name} → an input file), the `outputs` a success writes, the expected outcome."""

    def __init__(self, argv, outputs=(), expect=EITHER, *, slow=False):
        self.argv, self.outputs, self.expect, self.slow = list(argv), tuple(outputs), expect, slow

    def param(self):
        """The case as a pytest parameter, marked slow where it takes seconds."""
        return pytest.param(self, marks=[pytest.mark.slow] if self.slow else [], id=_case_id(self.argv))


def _case_id(argv) -> str:
    text = " ".join(argv)
    return re.sub(r"\s+", " ", text)[:110] or "(no arguments)"


#: Values of no sense for a number option, with the ones of every number option.
NOT_NUMBERS = ["", "abc", "1,2", "0x10", "1e", "--", " ", "\x00"]
#: Digits of other scripts, which Python (and so click) reads as numbers: accepted or refused, never a traceback.
OTHER_DIGITS = ["１", "٣"]
FLOAT_EDGES = ["nan", "-nan", "inf", "-inf", "1e308", "-1e308", "1e-308", "5e-324", "0", "-0", "-1", HUGE]
INT_EDGES = ["0", "-1", "1.5", "1e3", HUGE, str(2**63), "nan", "inf", *OTHER_DIGITS]
FILES = [
    "nul",
    "fifo",
    "loop",
    "device",
    "unreadable",
    "t1",
    "t3",
    "t4",
    "t5",
    "f32",
    "ints",
    "bools",
    "constant",
    "odd",
    "tiny",
    "empty",
    "scalar",
    "nan",
    "inf",
    "huge_values",
    "complex",
    "strings",
    "objects",
    "big_endian",
    "fortran",
    "lying",
    "huge_header",
    "garbage",
    "text",
    "empty_file",
    "wrong_suffix",
    "folder",
    "missing",
    "z2",
    "z_bare",
    "z_no_table",
    "z_not_json",
    "z_list_metadata",
    "z_nested",
    "z_nan_metadata",
    "z_bounds_reversed",
    "z_bounds_text",
    "z_bounds_bools",
    "z_bounds_narrow",
    "z_bounds_huge",
    "z_periodic_text",
    "z_band_limit",
    "z_constraints",
    "z_constraints_list",
    "z_metadata_array",
    "z_pickled",
    "z_stored",
    "z_lying",
    "z_bare_npy",
    "z_garbage",
    "z_truncated",
]
#: Files whose table is fine (with a dimension each command may or may not take).
GOOD_FILES = {"t1", "t2", "t3", "t4", "f32", "big_endian", "fortran", "z2", "z_bare", "z_stored"}
#: Input files that are tables of nothing but are valid (a constant table, say): the outcome may go either way.
MAYBE_FILES = {"unreadable", "bools", "huge_values", "z_bounds_narrow", "z_bounds_huge", "t5", "ints", "constant"}
BAD_OUTPUTS = [
    "",
    "\x00.npy",
    "out\x00/x.npy",
    "/",
    ".",
    "..",
    "out/",
    "missing/folder/out.npy",
    "/proc/out.npy",
    "exists.npy",
    "exists.png",
    "a" * 300 + ".npy",
    "out.NPY",
    "out",
    "out.npy.npz",
    "folder.npy",
]


def _measure_cases():
    cases = [Case(["measure", "{t2}"], expect=OK), Case(["measure", "{t2}", "--json"], expect=OK)]
    for name in FILES:
        expect = OK if name in GOOD_FILES else EITHER if name in MAYBE_FILES else ERROR
        cases.append(Case(["measure", ref(name)], expect=expect))
        cases.append(Case(["measure", ref(name), "--json", "--periodic"], expect=expect))
    for value in (
        NOT_NUMBERS
        + FLOAT_EDGES
        + ["1,0", "0,0", "-1,1", "-2,2", "nan,1", "-inf,inf", "-1e308,1e308", "0,1e-300", "1,2,3", "0.5,1"]
    ):
        cases.append(Case(["measure", "{t2}", f"--bounds={value}"]))
    for value in NOT_NUMBERS + INT_EDGES + ["1", "2", "64", "65", "100000"]:
        cases.append(Case(["measure", "{t2}", f"--buckets={value}"]))
    for value in ["", "radial", "separable", "RADIAL", "square", "none"]:
        cases.append(Case(["measure", "{t2}", f"--band-limit={value}"]))
    cases += [
        Case(["measure"], expect=ERROR),
        Case(["measure", "{t2}", "{t2}"], expect=ERROR),
        Case(["measure", "{t2}", "--periodic", "--aperiodic"]),
        Case(["measure", "default-2d", "--json"]),
        Case(["measure", "default-9d"], expect=ERROR),
        Case(["measure", ""], expect=ERROR),
        Case(["measure", "{t2}", "--unknown"], expect=ERROR),
        Case(["measure", "-"], expect=ERROR),
    ]
    return cases


STABILIZE = ["--max-iter", "2", "-q", "--no-compare"]


def _stabilize_cases():
    out = ["-o", "s.npz"]
    base = ["stabilize", "--shape", "8,8", *STABILIZE]
    cases = [Case([*base, *out], ["s.npz"], OK), Case([*base, "-o", "s.npy"], ["s.npy"], OK)]
    for value in NOT_NUMBERS + [
        "0",
        "1",
        "3",
        "7,8",
        "8,0",
        "-8,8",
        "8.5,8",
        "8,8,8,8,8",
        "2**64",
        HUGE,
        "100000,100000",
        "1e9,1e9",
        "nan,8",
        "inf",
        "8,8,",
        ",8",
        "2",
        "4,4,4,4",
        "1e308",
    ]:
        cases.append(Case(["stabilize", f"--shape={value}", *STABILIZE, *out], ["s.npz"]))
    for dim, size in [
        ("0", "8"),
        ("5", "4"),
        ("1", "0"),
        ("1", "-8"),
        ("2", HUGE),
        ("3", "100000"),
        ("1", "8"),
        ("nan", "8"),
        ("2", "7"),
        ("2", ""),
    ]:
        cases.append(Case(["stabilize", f"--dim={dim}", f"--size={size}", *STABILIZE, *out], ["s.npz"]))
    cases += [
        Case(["stabilize", "--dim=2", *STABILIZE, *out], expect=ERROR),
        Case(["stabilize", "--size=8", *STABILIZE, *out], expect=ERROR),
        Case(["stabilize", *STABILIZE, *out], expect=ERROR),
        Case(["stabilize", "--shape=8,8", "--dim=2", "--size=8", *STABILIZE, *out], expect=ERROR),
    ]
    for value in NOT_NUMBERS + INT_EDGES + [str(2**64 - 1), "00", "+3"]:
        cases.append(Case([*base, f"--seed={value}", *out], ["s.npz"]))
    for value in NOT_NUMBERS + [
        "1,1,1",
        "0,0,0",
        "-1,1,1",
        "nan,1,1",
        "inf,1,1",
        "1e308,1e308,1e308",
        "1e-308,1,1",
        "1,1",
        "1,1,1,1",
        HUGE + ",1,1",
        "5e-324,0,0",
    ]:
        cases.append(Case([*base, f"--weights={value}", *out], ["s.npz"]))
    for value in NOT_NUMBERS + [
        "1,0",
        "0,0",
        "-1,1",
        "0,1",
        "-1e308,1e308",
        "nan,1",
        "-inf,0",
        "0,1e-300",
        "1e300,1e301",
    ]:
        cases.append(Case([*base, f"--bounds={value}", *out], ["s.npz"]))
    for value in NOT_NUMBERS + INT_EDGES + ["1", "1000000000"]:
        cases.append(
            Case(["stabilize", "--shape", "8,8", "-q", "--no-compare", f"--max-iter={value}", *out], ["s.npz"])
        )
    for value in NOT_NUMBERS + FLOAT_EDGES + ["1e-9", "0.001"]:
        cases.append(Case([*base, f"--max-time={value}", *out], ["s.npz"]))
    for option, values in (
        ("--preset", ["", "fast", "paper", "separable", "DEFAULT"]),
        ("--method", ["", "newton", "paper", "spectral"]),
        ("--autocorrelation", ["", "both", "periodic", "aperiodic"]),
        ("--band-limit", ["", "square", "radial", "separable"]),
    ):
        for value in values:
            cases.append(Case([*base, f"{option}={value}", *out], ["s.npz"]))
    for name in FILES:
        expect = EITHER if name in GOOD_FILES | MAYBE_FILES else ERROR
        cases.append(Case(["stabilize", "--initial", ref(name), *STABILIZE, *out], ["s.npz"], expect))
    for name in [
        "csv_good",
        "csv_bom",
        "csv_nan",
        "csv_inf",
        "csv_huge",
        "csv_outside",
        "csv_header_only",
        "csv_empty",
        "csv_binary",
        "csv_three_d",
        "csv_unknown_column",
        "csv_many",
        "missing",
        "t2",
        "folder",
    ]:
        expect = OK if name == "csv_good" else EITHER
        cases.append(Case([*base, "--constraints", ref(name), *out], ["s.npz"], expect))
    for value in BAD_OUTPUTS + ["s.npy/", "s.npz/", "s.png"]:
        cases.append(Case([*base, "-o", value], [value]))
    cases += [
        Case([*base, "-o", "exists.npy", "--overwrite"], ["exists.npy"], OK),
        Case([*base], expect=ERROR),
        Case([*base, "-o"], expect=ERROR),
    ]
    return cases


def _render_cases():
    png = ["-o", "r.png"]
    base = ["render", "{t2}", "--size", "8x8"]
    kind = ["render", "--kind", "value", "--period", "8", "--size", "8x8"]
    cases = [Case([*base, *png], ["r.png"], OK), Case([*base, "-o", "r.npy"], ["r.npy"], OK)]
    for name in FILES:
        expect = EITHER if name in GOOD_FILES | MAYBE_FILES else ERROR
        cases.append(Case(["render", ref(name), "--size", "8x8", "-o", "r.npy"], ["r.npy"], expect))
    for name in [
        "value",
        "wavelet",
        "perlin",
        "perlin-classic",
        "opensimplex2",
        "fnl-perlin",
        "cellular",
        "VALUE",
        "",
        "simplex",
    ]:
        cases.append(Case(["render", "--kind", name, "--size", "8x8", "-o", "r.npy"], ["r.npy"]))
    for value in NOT_NUMBERS + [
        "0x0",
        "0x8",
        "8x0",
        "-8x8",
        "8",
        "8x8x8",
        "8x8x8x8",
        "8x8x8x8x8",
        "1e9x1e9",
        "100000x100000",
        HUGE + "x8",
        "8x8x",
        "x8",
        "8X8",
        "8 x 8",
        "8.5x8",
        "1x1",
        "2x1",
        "10000000x10000000x10000000",
    ]:
        cases.append(Case(["render", "--kind", "perlin", f"--size={value}", "-o", "r.npy"], ["r.npy"]))
    for value in NOT_NUMBERS + FLOAT_EDGES + ["0.25", "0.25,0.5", "1,2,3", "0,1", "1e-300", "1e15", "0.5,nan"]:
        cases.append(Case([*base, f"--spacing={value}", *png], ["r.png"]))
        cases.append(
            Case(["render", "--kind", "perlin", "--size", "8x8", f"--spacing={value}", "-o", "r.npy"], ["r.npy"])
        )
    for value in NOT_NUMBERS + FLOAT_EDGES + ["3,5", "1,2,3", "1e15", "1e16", "-1e15,1e15", "4503599627370496"]:
        cases.append(Case([*base, f"--offset={value}", *png], ["r.png"]))
        cases.append(
            Case(["render", "--kind", "perlin", "--size", "8x8", f"--offset={value}", "-o", "r.npy"], ["r.npy"])
        )
    for mode in [
        "noise",
        "fbm",
        "turbulence",
        "ridged",
        "billow",
        "hybrid",
        "pingpong",
        "warp",
        "cellular",
        "FBM",
        "",
        "simplex",
    ]:
        cases.append(Case([*base, f"--mode={mode}", *png], ["r.png"]))
    for option, values in (
        ("--octaves", NOT_NUMBERS + INT_EDGES + ["1", "64", "1000", "100000"]),
        ("--lacunarity", NOT_NUMBERS + FLOAT_EDGES + ["1", "2", "1e10", "0.5"]),
        ("--gain", NOT_NUMBERS + FLOAT_EDGES + ["1", "2", "1e10", "-2"]),
    ):
        for value in values:
            cases.append(Case([*base, "--mode", "fbm", f"{option}={value}", *png], ["r.png"]))
    for mode in ("ridged", "hybrid"):
        for value in NOT_NUMBERS + FLOAT_EDGES + ["1e155", "-1e155", "1e200", "1e100", "2"]:
            cases.append(Case([*base, "--mode", mode, f"--signal-offset={value}", *png], ["r.png"]))
    for value in NOT_NUMBERS + FLOAT_EDGES + ["1.5", "1e10"]:
        cases.append(Case([*base, "--mode", "ridged", f"--ridge-gain={value}", *png], ["r.png"]))
    for value in NOT_NUMBERS + FLOAT_EDGES + ["1e300", "1e100", "1e20", "3"]:
        cases.append(Case([*base, "--mode", "pingpong", f"--pingpong-strength={value}", *png], ["r.png"]))
    for value in NOT_NUMBERS + FLOAT_EDGES + ["1e14", "1e15", "1e16", "-3"]:
        cases.append(Case([*base, "--mode", "warp", f"--warp-amplitude={value}", *png], ["r.png"]))
    for option, values in (
        ("--cell-return", ["", "f1", "f2", "f2-f1", "value", "F1", "f3"]),
        ("--distance", ["", "euclidean", "manhattan", "chebyshev", "hyperbolic"]),
        ("--jitter", NOT_NUMBERS + FLOAT_EDGES + ["0.5", "1", "1.0000001"]),
    ):
        for value in values:
            cases.append(Case([*base, "--mode", "cellular", f"{option}={value}", *png], ["r.png"]))
            cases.append(
                Case(["render", "--kind", "cellular", "--size", "8x8", f"{option}={value}", "-o", "r.npy"], ["r.npy"])
            )
        cases.append(Case([*base, f"{option}={values[1]}", *png], expect=ERROR))  # no cellular noise drawn
    for value in NOT_NUMBERS + INT_EDGES + ["2", "3", "4096", "4097", "8", "65536"]:
        cases.append(
            Case(["render", "--kind", "value", f"--period={value}", "--size", "8x8", "-o", "r.npy"], ["r.npy"])
        )
        cases.append(
            Case(["render", "--kind", "wavelet", f"--period={value}", "--size", "8x8", "-o", "r.npy"], ["r.npy"])
        )
    cases += [
        Case(["render", "--kind", "value", "--period", "4096", "--size", "8x8x8", "-o", "r.npy"], ["r.npy"]),
        Case(["render", "--kind", "value", "--period", "4096", "--size", "8x8x8x8", "-o", "r.npy"], ["r.npy"]),
        Case([*base, "--period", "8", *png], expect=ERROR),
    ]
    for value in ["", "1", "2", "3", "4", "0", "2.0"]:
        cases.append(Case([*kind, f"--order={value}", "-o", "r.npy"], ["r.npy"]))
    for value in NOT_NUMBERS + INT_EDGES + [str(2**64 - 1)]:
        cases.append(Case([*kind, f"--seed={value}", "-o", "r.npy"], ["r.npy"]))
        cases.append(Case([*base, f"--seed={value}", *png], ["r.png"]))
    for dtype in ["", "float32", "float64", "uint16", "int8", "FLOAT32", "float16"]:
        for output in ["r.png", "r.npy", "r.tif"]:
            cases.append(Case([*base, f"--dtype={dtype}", "-o", output], [output]))
    for value in NOT_NUMBERS + ["0", "-1", "1", "8", "9", "16", "8x8", "4x4x4", "1x1", HUGE, "16x16", "32x32"]:
        for output in ["r.png", "r.npy", "r.tif", "r.zarr"]:
            cases.append(Case([*base, f"--chunks={value}", "-o", output], [output]))
    for value in ["", "threads", "processes", "synchronous", "tcp://", "tls://", "file:///etc/passwd", "localhost"]:
        for output in ["r.npy", "r.tif"]:
            cases.append(Case([*base, f"--scheduler={value}", "-o", output], [output]))
    for value in BAD_OUTPUTS + ["r.jpg", "r.png/", "r.tif/", "r.TIFF", "r.zarr/", "exists.zarr"]:
        cases.append(Case([*base, "-o", value], [value]))
    cases += [
        Case([*base, "-o", "exists.png", "--overwrite"], ["exists.png"], OK),
        Case([*base, "-o", "r.tif"], ["r.tif"], OK),
        Case([*base, "-o", "r.zarr"], ["r.zarr"], OK),
        Case([*base, "--size", "8x8x8", "-o", "r.png"], expect=ERROR),
        Case(["render", "{t3}", "--size", "8x8x8", "-o", "r.png"], [f"r_{k:04d}.png" for k in range(8)], OK),
        Case(["render", "{t3}", "--size", "8x8", "-o", "r.png"], ["r.png"], OK),
        Case(["render", "{t4}", "--size", "4x4x4", "-o", "r.npy"], ["r.npy"], OK),
        Case(["render", "{t2}", "--kind", "value", "--size", "8x8", "-o", "r.npy"], expect=ERROR),
        Case(["render", "--size", "8x8", "-o", "r.npy"], expect=ERROR),
        Case(["render", "--kind", "perlin", "--size", "8x8"], expect=ERROR),
        Case(["render", "--kind", "perlin", "--mode", "cellular", "--size", "8x8", "-o", "r.npy"], expect=ERROR),
        Case(["render", "--kind", "perlin", "--octaves", "3", "--size", "8x8", "-o", "r.npy"], expect=ERROR),
    ]
    return cases


def _export_cases():
    cases = []
    for format_, suffix in [
        ("npy", ".npy"),
        ("raw", ".raw"),
        ("png", ".png"),
        ("c", ".h"),
        ("glsl", ".glsl"),
        ("glsl-vulkan", ".glsl"),
        ("hlsl", ".hlsl"),
        ("wgsl", ".wgsl"),
        ("osl", ".osl"),
        ("dds", ".dds"),
        ("exr", ".exr"),
    ]:
        cases.append(Case(["export", "{t2}", "--format", format_, "-o", f"e{suffix}"], [f"e{suffix}"]))
        cases.append(Case(["export", "{t3}", "--format", format_, "-o", f"e{suffix}"], [f"e{suffix}"]))
        cases.append(Case(["export", "{t1}", "-o", f"e{suffix}"], [f"e{suffix}"]))
        cases.append(Case(["export", "{t4}", "--format", format_, "-o", f"e{suffix}"], [f"e{suffix}"]))
    cases.append(Case(["export", "{t2}", "--format", "web", "-o", "page"], ["page"]))
    cases.append(Case(["export", "{t2}", "--format", "web", "-o", "page/"], ["page"]))
    for value in ["", "jpeg", "GLSL", "web", "h"]:
        cases.append(Case(["export", "{t2}", f"--format={value}", "-o", "e.h"], ["e.h"]))
    for name in FILES:
        expect = EITHER if name in GOOD_FILES | MAYBE_FILES else ERROR
        cases.append(Case(["export", ref(name), "-o", "e.h"], ["e.h"], expect))
    for value in BAD_OUTPUTS + ["e.h/", "e.unknown", "e.glsl/", "exists.h"]:
        cases.append(Case(["export", "{t2}", "-o", value], [value]))
    for value in NOT_NUMBERS + FLOAT_EDGES + ["1,0", "-1,1", "0,0.1", "-1e308,1e308", "nan,1", "0,1e-300"]:
        cases.append(Case(["export", "{t2}", f"--bounds={value}", "-o", "e.h"], ["e.h"]))
    for value in NOT_NUMBERS + INT_EDGES + ["1", "2", "3", "4"]:
        cases.append(Case(["export", "{t2}", f"--dim={value}", "-o", "e.glsl"], ["e.glsl"]))
    for value in [
        "",
        "int",
        "float",
        "main",
        "texture",
        "1abc",
        "a-b",
        "é",
        "a" * 300,
        "__reserved",
        "noise",
        "my_table",
        " ",
        "a b",
        "fn",
        "var",
        "shader",
    ]:
        cases.append(Case(["export", "{t2}", f"--name={value}", "-o", "e.h"], ["e.h"]))
        cases.append(Case(["export", "{t2}", f"--name={value}", "-o", "e.wgsl"], ["e.wgsl"]))
    for option in ("--group", "--binding"):
        for value in NOT_NUMBERS + INT_EDGES + ["3", "4", "999", "1000"]:
            cases.append(Case(["export", "{t2}", f"{option}={value}", "-o", "e.wgsl"], ["e.wgsl"]))
            cases.append(
                Case(["export", "{t2}", "--format", "glsl-vulkan", f"{option}={value}", "-o", "e.glsl"], ["e.glsl"])
            )
        cases.append(Case(["export", "{t2}", f"{option}=1", "-o", "e.h"], expect=ERROR))  # C has no bindings
    cases += [
        Case(["export", "{t2}", "-o", "exists.h", "--overwrite"], ["exists.h"], OK),
        Case(["export", "{t2}"], expect=ERROR),
        Case(["export", "-o", "e.h"], expect=ERROR),
    ]
    return cases


ANALYZE_BASE = ["--seeds", "1", "--tiles", "1", "--size", "8", "--no-figures", "-o", "report"]


def _analyze_cases():
    cases = []
    for value in [
        "",
        "value",
        "simplex",
        "value,value",
        "value+ridged",
        "value+simplex",
        "table",
        "stabilized",
        ",",
        "perlin,",
        "VALUE",
        "cellular",
    ]:
        cases.append(
            Case(
                ["analyze", f"--compare={value}", *ANALYZE_BASE],
                ["report"],
                slow=value in ("value", "value,value", "value+ridged", "perlin,", "VALUE", "cellular"),
            )
        )
    for option, values in (
        ("--seeds", NOT_NUMBERS + OTHER_DIGITS + ["0", "-1", HUGE, "1.5"]),
        ("--tiles", NOT_NUMBERS + OTHER_DIGITS + ["0", "-1", HUGE, "1.5"]),
        ("--size", NOT_NUMBERS + OTHER_DIGITS + ["0", "7", "-8", HUGE, "1.5"]),
        ("--seed", NOT_NUMBERS + OTHER_DIGITS + ["-1", "1.5", HUGE]),
    ):
        for value in values:
            argv = ["analyze", "--compare", "value", *ANALYZE_BASE, f"{option}={value}"]
            cases.append(Case(argv, expect=EITHER if value in OTHER_DIGITS else ERROR))
    for value in NOT_NUMBERS + ["1,0", "nan,1", "-inf,inf"]:
        cases.append(Case(["analyze", "{t2}", f"--bounds={value}", *ANALYZE_BASE], expect=ERROR))
    for name in FILES:
        if name not in GOOD_FILES | MAYBE_FILES:
            cases.append(Case(["analyze", ref(name), *ANALYZE_BASE], expect=ERROR))
            cases.append(Case(["analyze", "{t2}", "--stabilized", ref(name), *ANALYZE_BASE], expect=ERROR))
    for value in ["", "exists.npy", "report/", "missing/folder/report", "/proc/report"]:
        cases.append(Case(["analyze", "--compare", "value", *ANALYZE_BASE[:-2], "-o", value]))
    cases += [
        Case(["analyze", "--compare", "value", "--seeds", "1000000000", *ANALYZE_BASE[2:]], expect=ERROR, slow=True),
        Case(["analyze", "--compare", "value", *ANALYZE_BASE[:-2]], expect=ERROR),
    ]
    return cases


def _demo_cases():
    cases = []
    for value in ["", "exists.npy", "demo/../exists.npy", "/proc/demo", "missing/\x00", "a" * 300]:
        cases.append(Case(["demo", "--output-dir", value, "--no-figures"], expect=ERROR))
    cases += [
        Case(["demo", "--output-dir", "filled", "--no-figures"], expect=ERROR),
        Case(["demo", "--no-figures", "--unknown"], expect=ERROR),
        Case(
            ["demo", "--output-dir", "demo", "--no-figures"],
            ["demo/plain.npy", "demo/stabilized.npz", "demo/README.md"],
            OK,
            slow=True,
        ),
    ]
    return cases


def _help_cases():
    cases = [
        Case(["--help"], expect=OK),
        Case(["-h"], expect=OK),
        Case(["--version"], expect=OK),
        Case([], expect=ERROR),
        Case(["simplex"], expect=ERROR),
        Case(["--bogus"], expect=ERROR),
        Case(["--version", "render"], expect=OK),
        Case([""], expect=ERROR),
    ]
    for name in ("measure", "stabilize", "render", "export", "analyze", "demo"):
        cases += [
            Case([name, "--help"], expect=OK),
            Case([name, "-h"], expect=OK),
            Case([name, "--help", "--bogus"]),
            Case([name, "--bogus"], expect=ERROR),
        ]
    return cases


CASES = (
    _measure_cases()
    + _stabilize_cases()
    + _render_cases()
    + _export_cases()
    + _analyze_cases()
    + _demo_cases()
    + _help_cases()
)


# ----------------------------------------------------------------------------------------------------------
# Running and checking one case.


def _listing(folder: Path) -> set:
    return {str(path.relative_to(folder)) for path in folder.rglob("*")}


def _prepare(folder: Path) -> None:
    """Outputs that exist before the run (the cases about existing outputs name them)."""
    for name in ("exists.npy", "exists.png", "exists.h"):
        (folder / name).write_bytes(b"an earlier output")
    (folder / "exists.zarr").mkdir()
    (folder / "filled").mkdir()
    (folder / "filled" / "plain.npy").write_bytes(b"an earlier demo")


def _check_output(path: Path) -> None:
    """A written output is complete and readable."""
    assert path.exists(), f"{path.name} was not written"
    if path.is_dir():
        assert any(path.iterdir()), f"{path.name} is an empty folder"
        return
    assert path.stat().st_size > 0, f"{path.name} is empty"
    if path.suffix == ".npy" and path.read_bytes() != b"an earlier output":
        values = np.load(path, allow_pickle=False)
        assert values.dtype.kind != "f" or np.all(np.isfinite(values)), f"{path.name} holds NaN or infinity"
    elif path.suffix == ".npz":
        from stabnoise.io.tables import load_table

        load_table(path)
    elif path.suffix == ".png" and path.read_bytes() != b"an earlier output":
        from PIL import Image

        with Image.open(path) as image:
            image.load()
    sidecar = path.with_name(path.name + ".json")
    if sidecar.exists():
        json.loads(sidecar.read_text(), parse_constant=lambda name: pytest.fail(f"{sidecar.name} holds {name}"))


def _on_alarm(signum, frame):
    raise Hang(f"still running after {HANG_SECONDS} s")


@pytest.mark.parametrize("case", [case.param() for case in CASES])
def test_hostile_invocation(case, inputs, runner, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    _prepare(tmp_path)
    argv = [
        part.format(**{name: str(path) for name, path in inputs.items()}) if "{" in part else part for part in case.argv
    ]
    before = _listing(tmp_path)
    previous = signal.signal(signal.SIGALRM, _on_alarm)
    signal.alarm(HANG_SECONDS)
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            result = runner.invoke(cli, argv, prog_name="stabnoise", catch_exceptions=True)
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)
    out, err = result.stdout, result.stderr
    if not argv:  # bare `stabnoise`: the help on stdout, as a usage error
        assert result.exit_code == 2 and out.startswith("Usage: stabnoise") and not err
        return
    assert result.exception is None or isinstance(result.exception, SystemExit), repr(result.exception)
    assert "Traceback" not in out + err
    runtime = [str(w.message) for w in caught if issubclass(w.category, RuntimeWarning)]
    assert not runtime and "RuntimeWarning" not in err, runtime or err
    after = _listing(tmp_path)
    assert not [name for name in after if TEMPORARY_MARK in Path(name).name], after - before
    if result.exit_code == 0:
        assert case.expect != ERROR, f"accepted: {out}"
        for name in case.outputs:
            if name and not name.endswith("/") and name not in ("/", ".", ".."):
                _check_output(tmp_path / name)
    else:
        assert case.expect != OK, err
        lines = err.strip().splitlines()
        assert result.exit_code == 2, err
        assert len(lines) == 1 and lines[0].startswith("Error: "), err
        assert not RAW_EXCEPTION.search(lines[0]), lines[0]
        assert after == before, f"left behind: {sorted(after - before)}"


def test_the_battery_has_enough_cases():
    assert len(CASES) >= 800
    assert len({_case_id(case.argv) for case in CASES}) > 0.95 * len(CASES)
    assert not [case for case in CASES if math.isnan(len(case.argv))]
