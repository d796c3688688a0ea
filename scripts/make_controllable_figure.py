"""Draw docs/controllable.png, the constraints page's picture (run: python scripts/make_controllable_figure.py).

A 2D 128x128 table stabilized from seed 3 without constraints and with four set by hand — three peaks
(noise value 0.8, gradient 0) and a valley (-0.8, gradient 0) — as height fields of its quadratic
B-spline noise over the 48x48 cells around them (8 samples per cell), with the measures of both whole
tables above them. Prints the numbers it draws.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

import stabnoise
from stabnoise.constraints import Constraints
from stabnoise.io.files import atomic_write

OUTPUT = Path(__file__).resolve().parent.parent / "docs" / "controllable.png"
SHAPE = (128, 128)
SEED = 3
#: (row, column) in lattice units, and the height set there
PEAKS = [((10.0, 12.0), 0.8), ((13.5, 34.0), 0.8), ((35.0, 15.5), 0.8)]
VALLEY = ((31.0, 36.5), -0.8)
WINDOW = 48  # cells shown per axis, from the origin
SAMPLES = 8  # per lattice cell


def constraints() -> Constraints:
    marks = [*PEAKS, VALLEY]
    return Constraints([p for p, _ in marks], [v for _, v in marks], np.zeros((len(marks), 2)))


def numbers(result) -> str:
    m = result.after
    return f"CS {m.cs:.3g}   AC {m.ac:.4g}   BL {m.bl:.3g}"


def main():
    argparse.ArgumentParser(description=__doc__.splitlines()[0]).parse_args()  # --help; no options
    marks = constraints()
    constrained = stabnoise.stabilize(SHAPE, rng=SEED, constraints=marks)
    plain = stabnoise.stabilize(SHAPE, rng=SEED)
    report = constrained.constraint_report
    assert report["unconstrained"] == plain.after.as_dict()  # the same seed, without the constraints
    size = (WINDOW * SAMPLES, WINDOW * SAMPLES)
    figure = Figure(figsize=(13, 6.8), dpi=100, layout="constrained")
    axes = figure.subplots(1, 2)
    panels = [(plain, "unconstrained, seed 3"), (constrained, "three peaks and a valley set, seed 3")]
    for axis, (result, title) in zip(axes, panels):
        field = stabnoise.TableNoise(result).grid(size, spacing=1 / SAMPLES)
        image = axis.imshow(field, cmap="terrain", vmin=-1, vmax=1, extent=(0, WINDOW, WINDOW, 0))
        axis.set_title(f"{title}\n{numbers(result)}")
        axis.set_xlabel(f"lattice cells ({WINDOW} of the {SHAPE[1]} of one period)")
    for (row, column), value in [*PEAKS, VALLEY]:
        axes[1].plot(column, row, marker="^" if value > 0 else "v", color="red", markersize=9, fillstyle="none")
    figure.colorbar(image, ax=axes, shrink=0.8, label="noise value")
    figure.suptitle(
        f"Point constraints n(p) = v, ∇n(p) = 0 hold to {report['largest_relative']:.1g} of the range; "
        f"{constrained.elapsed:.1f} s against {report['unconstrained_elapsed']:.1f} s unconstrained"
    )
    with atomic_write(OUTPUT, overwrite=True) as temporary:
        figure.savefig(temporary, format="png")
    print(f"unconstrained: {numbers(plain)}")
    print(f"constrained:   {numbers(constrained)}; largest residual {report['largest_relative']:.2g} of the range")
    print(f"wrote {OUTPUT}")


if __name__ == "__main__":
    main()
