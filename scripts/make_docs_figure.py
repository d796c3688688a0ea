"""Draw docs/plain-vs-stabilized.png, the README's picture (run: python scripts/make_docs_figure.py).

Top: quadratic B-spline noise of a plain uniform random 128x128 table and of the same table stabilized
(default method). Bottom: their power spectra, averaged over 16 tables of each kind (log scale, the
same color scale for both), with the octave band of the noise marked.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Rectangle

import stabnoise
from stabnoise.io.files import atomic_write

OUTPUT = Path(__file__).resolve().parent.parent / "docs" / "plain-vs-stabilized.png"
TABLES = 16
SHAPE = (128, 128)
SAMPLES = (256, 256)  # two samples per lattice cell


def noise_fields(stabilized: bool):
    fields = []
    for seed in range(TABLES):
        table = np.random.default_rng(seed).uniform(-1, 1, SHAPE)
        if stabilized:
            table = stabnoise.stabilize(table).table
        fields.append(stabnoise.TableNoise(table, bounds=(-1, 1)).grid(SAMPLES))
    return np.array(fields)


def main():
    plain, stable = noise_fields(False), noise_fields(True)
    spectra = [stabnoise.power_spectrum(f, spacing=0.5, window="none") for f in (plain, stable)]
    top = max(s.power.max() for s in spectra)
    figure = Figure(figsize=(10, 10), dpi=100)
    axes = figure.subplots(2, 2)
    panels = (("plain table", plain, spectra[0]), ("stabilized table", stable, spectra[1]))
    for column, (title, fields, spectrum) in enumerate(panels):
        axes[0, column].imshow(fields[0][:128, :128], cmap="gray", vmin=-1, vmax=1, interpolation="nearest")
        axes[0, column].set_title(f"noise of a {title} (64x64 cells)")
        axes[0, column].axis("off")
        f1, f2 = spectrum.frequencies
        image = axes[1, column].imshow(
            np.log10(spectrum.power / top + 1e-12), extent=(f2[0], f2[-1], f1[-1], f1[0]), vmin=-6, vmax=0, cmap="magma"
        )
        axes[1, column].set_title(f"power spectrum, mean of {TABLES} (log10)")
        axes[1, column].set_xlabel("cycles per lattice cell")
        for edge in (0.25, 0.5):
            axes[1, column].add_patch(
                Rectangle((-edge, -edge), 2 * edge, 2 * edge, fill=False, color="cyan", linewidth=0.8)
            )
    figure.colorbar(image, ax=axes[1, :], shrink=0.8)
    with atomic_write(OUTPUT, overwrite=True) as temporary:
        figure.savefig(temporary, format="png")
    print(f"wrote {OUTPUT}")


if __name__ == "__main__":
    main()
