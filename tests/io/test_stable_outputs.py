"""Written files are stable: the same input gives the same bytes, whatever the clock and the BLAS threads."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

import stabnoise
from cli_helpers import run
from stabnoise.io.tables import load_table

#: Two point constraints and a pinned value on a 16x16 table.
CONSTRAINTS = "kind,x,y,value\npoint,3.5,4.5,0.2\npoint,9.25,2.5,-0.4\npin,12,7,0.5\n"


def test_stabilize_with_constraints_writes_the_same_bytes_twice(tmp_path, capsys):
    """The unconstrained run beside a constrained one is timed for the console, not for the file."""
    csv_path = tmp_path / "c.csv"
    csv_path.write_text(CONSTRAINTS)
    outputs = [tmp_path / f"t{run_number}.npz" for run_number in (1, 2)]
    for output in outputs:
        code, out, _ = run(
            [
                "stabilize",
                "--shape",
                "16,16",
                "--seed",
                "3",
                "--max-iter",
                "30",
                "--constraints",
                str(csv_path),
                "-o",
                str(output),
            ],
            capsys,
        )
        assert code == 0 and "\nseconds " in out  # the times are on the console
    assert outputs[0].read_bytes() == outputs[1].read_bytes()
    report = load_table(outputs[0]).metadata["constraint_report"]
    assert "unconstrained_elapsed" not in report and report["unconstrained"] is not None


def test_result_metadata_holds_no_wall_time():
    constraints = stabnoise.Constraints([[3.5, 4.5]], [0.2])
    first, second = (stabnoise.stabilize((16, 16), rng=3, max_iter=20, constraints=constraints) for _ in range(2))
    assert first.constraint_report["unconstrained_elapsed"] > 0  # the API still has it
    assert json.dumps(first.metadata, sort_keys=True) == json.dumps(second.metadata, sort_keys=True)
    np.testing.assert_array_equal(first.table, second.table)


@pytest.mark.slow  # two fresh processes that measure a 64³ table
def test_export_sidecar_of_a_3d_table_does_not_depend_on_the_blas_threads(tmp_path):
    """CS of a 64³ table sums 52 428 buckets, which a BLAS dot product would split between its threads.

    Each export is a fresh process started with one BLAS thread or two.
    """
    sidecars = []
    for threads in ("1", "2"):
        folder = tmp_path / threads
        folder.mkdir()
        environment = {
            **os.environ,
            "OPENBLAS_NUM_THREADS": threads,
            "MKL_NUM_THREADS": threads,
            "OMP_NUM_THREADS": threads,
        }
        subprocess.run(
            [sys.executable, "-m", "stabnoise.cli.main", "export", "default-3d", "-o", "t.raw"],
            cwd=folder,
            env=environment,
            capture_output=True,
            check=True,
        )
        sidecars.append((folder / "t.raw.json").read_bytes())
    assert sidecars[0] == sidecars[1]
    assert json.loads(sidecars[0])["measures"]["cs"] > 0
