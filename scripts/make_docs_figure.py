"""Draw docs/plain-vs-stabilized.png, the README's picture (run: python scripts/make_docs_figure.py).

Top: quadratic B-spline noise of a plain uniform random 128x128 table and of the same table stabilized
with the separable preset (the paper's band limit) and with the default, isotropic preset. Bottom:
their power spectra, averaged over 16 tables of each kind (log scale, one color scale for all), with the
octave band of the noise marked: the separable band limit leaves a square hole, the radial one a round
hole.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Circle, Rectangle

import stabnoise
from stabnoise.io.files import atomic_write

OUTPUT = Path(__file__).resolve().parent.parent / "docs" / "plain-vs-stabilized.png"
TABLES = 16
SHAPE = (128, 128)
SAMPLES = (256, 256)  # two samples per lattice cell


def noise_fields(preset):
    """Noise of TABLES plain tables, stabilized with `preset` unless it is None."""
    fields = []
    for seed in range(TABLES):
        table = np.random.default_rng(seed).uniform(-1, 1, SHAPE)
        if preset is not None:
            table = stabnoise.stabilize(table, preset=preset).table
        fields.append(stabnoise.TableNoise(table, bounds=(-1, 1)).grid(SAMPLES))
    return np.array(fields)


def main():
    argparse.ArgumentParser(description=__doc__.splitlines()[0]).parse_args()  # --help; no options
    titles = {None: "plain table", "separable": "separable-stabilized table", "default": "stabilized table (default)"}
    fields = {preset: noise_fields(preset) for preset in titles}
    spectra = {preset: stabnoise.power_spectrum(f, spacing=0.5, window="none") for preset, f in fields.items()}
    top = max(s.power.max() for s in spectra.values())
    figure = Figure(figsize=(15, 10), dpi=100, layout="constrained")
    axes = figure.subplots(2, 3)
    panels = [(titles[preset], fields[preset], spectra[preset], preset) for preset in titles]
    for column, (title, noise, spectrum, preset) in enumerate(panels):
        axes[0, column].imshow(noise[0][:128, :128], cmap="gray", vmin=-1, vmax=1, interpolation="nearest")
        axes[0, column].set_title(f"noise of a {title} (64x64 cells)")
        axes[0, column].axis("off")
        f1, f2 = spectrum.frequencies
        image = axes[1, column].imshow(
            np.log10(spectrum.power / top + 1e-12), extent=(f2[0], f2[-1], f1[-1], f1[0]), vmin=-6, vmax=0, cmap="magma"
        )
        axes[1, column].set_title(f"power spectrum, mean of {TABLES} (log10)")
        axes[1, column].set_xlabel("cycles per lattice cell")
        for edge in (0.25, 0.5):
            mark = (
                Circle((0, 0), edge, fill=False, color="cyan", linewidth=0.8)
                if preset == "default"
                else Rectangle((-edge, -edge), 2 * edge, 2 * edge, fill=False, color="cyan", linewidth=0.8)
            )
            axes[1, column].add_patch(mark)
    figure.colorbar(image, ax=axes[1, :], shrink=0.8)
    with atomic_write(OUTPUT, overwrite=True) as temporary:
        figure.savefig(temporary, format="png")
    print(f"wrote {OUTPUT}")


if __name__ == "__main__":
    main()
