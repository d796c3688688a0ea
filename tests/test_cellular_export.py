"""The exports' cellular noise, compiled and executed, against stabnoise.CellularNoise on the exported table."""

import subprocess

import numpy as np
import pytest

from stabnoise import export_table
from stabnoise.noise import CellularNoise
from stabnoise.noise.cellular import CELL_RETURNS, DISTANCES
from test_export import GCC, SHAPES, compile_c

_C_CELLULAR_DRIVER = r"""
#include <stdio.h>
#include "table.h"
int main(void)
{
    double p[3], jitter;
    int cell_return, distance;
    while (1) {
        if (scanf("%d %d %lf", &cell_return, &distance, &jitter) != 3) return 0;
        for (int k = 0; k < STABNOISE_DIM; ++k)
            if (scanf("%lf", &p[k]) != 1) return 0;
        printf("%.17g\n", stabnoise_cellular(%ARGS%, cell_return, distance, jitter));
    }
}
"""


@pytest.fixture
def rng():
    return np.random.default_rng(1515)


@pytest.mark.skipif(GCC is None, reason="gcc not found: cannot compile the exported C header")
@pytest.mark.parametrize("shape", SHAPES)
def test_c_header_cellular_matches_the_library(tmp_path, rng, shape):
    """Every return type and metric at jitter 1 and 0.6, inside and far outside the table: to 1e-12.

    The header reads the float32 table it stores, so the library is given the same float32 values.
    """
    table = rng.uniform(-1, 1, shape).astype(np.float32)
    export_table(table, tmp_path / "table.h")
    arguments = ", ".join(f"p[{k}]" for k in range(len(shape)))
    program = compile_c(tmp_path, _C_CELLULAR_DRIVER.replace("%ARGS%", arguments))
    points = rng.uniform(-3.0, 3.0, (150, len(shape))) * np.array(shape)
    points[:20] += 1000.0 * np.array(shape)
    points[20:40] -= 1000.0 * np.array(shape)
    cases = [(r, d, j) for r in range(len(CELL_RETURNS)) for d in range(len(DISTANCES)) for j in (1.0, 0.6)]
    lines = [f"{r} {d} {j!r} " + " ".join(repr(float(v)) for v in p) for r, d, j in cases for p in points]
    done = subprocess.run([str(program)], input="\n".join(lines), check=True, capture_output=True, text=True)
    from_c = np.array(done.stdout.split(), dtype=np.float64).reshape(len(cases), len(points))
    for row, (r, d, j) in zip(from_c, cases):
        noise = CellularNoise(table.astype(np.float64), cell_return=CELL_RETURNS[r], distance=DISTANCES[d], jitter=j)
        np.testing.assert_allclose(row, noise(points), rtol=0, atol=1e-12, err_msg=f"{noise!r}")
