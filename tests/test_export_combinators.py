"""The exports' combinators (ridged, billow, hybrid, ping-pong, warp), compiled, executed and compared with the library.

C here (gcc); the shaders in tests/test_shader_exports.py (Vulkan), tests/test_browser.py (WebGL2) and
tests/test_osl.py (Blender), through :data:`CASES` and :func:`library_values`.
"""

from __future__ import annotations

import shutil
import subprocess

import numpy as np
import pytest

import stabnoise
from stabnoise import TableNoise
from stabnoise.io.export import export_table

GCC = shutil.which("gcc")
SHAPES = [(16,), (8, 6), (4, 6, 8)]

#: Each exported combinator call, as (function, its arguments after the point, the library's noise options).
CASES = [
    ("ridged", "4, 2.0, 0.5, 1.0, 2.0", "ridged", {"octaves": 4}),
    ("ridged", "3, 1.7, 0.8, 0.6, 1.3", "ridged", {"octaves": 3, "lacunarity": 1.7, "gain": 0.8, "offset": 0.6,
                                                   "ridge_gain": 1.3}),
    ("billow", "5, 2.0, 0.5", "billow", {"octaves": 5}),
    ("hybrid", "4, 2.0, 0.6, 0.7", "hybrid", {"octaves": 4, "gain": 0.6}),
    ("pingpong", "4, 2.0, 0.5, 2.0", "pingpong", {"octaves": 4}),
    ("pingpong", "2, 3.0, 0.5, 0.75", "pingpong", {"octaves": 2, "lacunarity": 3.0, "strength": 0.75}),
    ("warp", "1.0, 3, 2.0, 0.5", "warp", {"amplitude": 1.0, "octaves": 3}),
    ("warp", "-4.5, 1, 2.0, 0.5", "warp", {"amplitude": -4.5, "octaves": 1}),
]


def library_values(table, points, case) -> np.ndarray:
    """The library's value of a case of :data:`CASES` at `points`, for the float32 table the exports hold."""
    source = TableNoise(np.asarray(table, dtype=np.float32).astype(np.float64))
    return stabnoise.fractal_noise(case[2], source, **case[3])(points)


_DRIVER = r"""
#include <stdio.h>
#include "table.h"

int main(void)
{
    double p[3];
    while (1) {
        for (int k = 0; k < STABNOISE_DIM; ++k)
            if (scanf("%lf", &p[k]) != 1) return 0;
%CALLS%
    }
}
"""


@pytest.mark.skipif(GCC is None, reason="gcc not found: cannot compile the exported C header")
@pytest.mark.parametrize("shape", SHAPES)
def test_c_combinators_compile_and_match_the_library(tmp_path, rng, shape):
    table = rng.uniform(-1, 1, shape)
    export_table(table, tmp_path / "table.h")
    point = ", ".join(f"p[{k}]" for k in range(len(shape)))
    calls = "\n".join(f'        printf("%.17g\\n", stabnoise_{function}({point}, {arguments}));'
                      for function, arguments, _, _ in CASES)
    (tmp_path / "driver.c").write_text(_DRIVER.replace("%CALLS%", calls))
    program = tmp_path / "driver"
    done = subprocess.run([GCC, "-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-pedantic",
                           str(tmp_path / "driver.c"), "-o", str(program), "-lm"], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    points = rng.uniform(-3.0, 3.0, (200, len(shape))) * np.array(shape)
    points[:20] = np.round(points[:20])  # lattice points
    done = subprocess.run([str(program)], input="\n".join(" ".join(repr(float(v)) for v in p) for p in points),
                          check=True, capture_output=True, text=True)
    from_c = np.array(done.stdout.split(), dtype=np.float64).reshape(len(points), len(CASES))
    for column, case in enumerate(CASES):
        np.testing.assert_allclose(from_c[:, column], library_values(table, points, case), rtol=0, atol=1e-11,
                                   err_msg=f"{case[0]}({case[1]})")


def test_c_header_declares_the_combinators(rng):
    text = stabnoise.io.code.c_header(rng.uniform(-1, 1, (8, 6)), name="tile")
    for declaration in (
        "static inline double tile_ridged(double x0, double x1, int octaves, double lacunarity, double gain, "
        "double offset,",
        "static inline double tile_billow(double x0, double x1, int octaves, double lacunarity, double gain)",
        "static inline double tile_hybrid(double x0, double x1, int octaves, double lacunarity, double gain, "
        "double offset)",
        "static inline double tile_pingpong(double x0, double x1, int octaves, double lacunarity, double gain, "
        "double strength)",
        "static inline double tile_warp(double x0, double x1, double amplitude, int octaves, double lacunarity, "
        "double gain)",
        "#define TILE_RIDGED_OFFSET 1.0", "#define TILE_RIDGE_GAIN 2.0", "#define TILE_HYBRID_OFFSET 0.7",
        "#define TILE_PINGPONG_STRENGTH 2.0", "#define TILE_WARP_AMPLITUDE 1.0",
    ):
        assert declaration in text, declaration
