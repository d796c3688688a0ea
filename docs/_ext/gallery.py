"""The gallery: every noise kind under every mode, drawn with its radial power spectrum at build time.

``.. noise-gallery::`` renders each kind (the shipped stabilized 2D table's table noise, gradient and
cellular noise, and the kinds that need no table) plain and under every combinator of
:data:`stabnoise.noise.FRACTAL_MODES`, plus a looping animation's first frame over the shipped 3D
table, into ``_generated/gallery/`` beside the pages, and places one figure per kind × mode. Every
image comes from a fixed seed and a small grid, so a build draws the same pictures in seconds.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
from docutils import nodes
from docutils.parsers.rst import Directive

#: Samples per axis of every picture, and lattice units per sample (4 samples per cell).
SIZE = 128
SPACING = 0.25
#: The seed of every kind that takes one.
SEED = 1


def _kinds():
    """The noise kinds drawn, by name: a builder of each 2D noise (FastNoiseLite's when it is installed)."""
    import stabnoise
    from stabnoise.noise import KINDS, builtin_noise, table_noise

    table = stabnoise.default_table(2)
    kinds = {name: (lambda name=name: table_noise(name, table)) for name in ("table", "table-gradient", "cellular")}
    peers = importlib.util.find_spec("pyfastnoiselite") is not None
    for name in KINDS:
        if name == "cellular" or (name in ("opensimplex2", "fnl-perlin") and not peers):
            continue  # cellular noise over the shipped table is drawn above
        kinds[name] = lambda name=name: builtin_noise(name, dim=2, rng=SEED)
    return kinds


def _modes():
    from stabnoise.noise import FRACTAL_MODES, fractal_noise

    modes = {"noise": lambda source: source}
    modes.update({mode: (lambda source, mode=mode: fractal_noise(mode, source)) for mode in FRACTAL_MODES})
    return modes


def _radial_spectrum(image):
    import stabnoise

    half = SIZE // 2  # the four quadrants as independent tiles (a spectrum averages tiles)
    tiles = image.reshape(2, half, 2, half).transpose(0, 2, 1, 3).reshape(4, half, half)
    spectrum = stabnoise.power_spectrum(tiles, spacing=SPACING)
    frequency, power, _ = stabnoise.radial_profile(spectrum)
    return frequency[1:], power[1:]


def _draw(path: Path, image, title: str) -> None:
    """One figure: the image (its range mapped to gray) above its radial power spectrum (log10 of the power)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    frequency, power = _radial_spectrum(image)
    figure = plt.figure(figsize=(2.4, 3.4))
    top = figure.add_axes((0.02, 0.36, 0.96, 0.58))
    top.imshow(image, cmap="gray", interpolation="nearest")
    top.set_axis_off()
    figure.text(0.5, 0.965, title, ha="center", va="center", fontsize=7)
    bottom = figure.add_axes((0.2, 0.08, 0.76, 0.24))
    bottom.plot(frequency, np.log10(np.maximum(power, 1e-12)), linewidth=0.8)
    bottom.set_xticks([0, 0.5, 1, 1.5, 2])
    bottom.set_xlabel("cycles per lattice unit", fontsize=6, labelpad=1)
    bottom.set_ylabel("log10 power", fontsize=6, labelpad=1)
    bottom.tick_params(labelsize=5, pad=1)
    figure.savefig(path, dpi=100, metadata={"Software": None})  # no version stamp: the same bytes every build
    plt.close(figure)


def render_gallery(folder: Path) -> list[tuple[str, list[tuple[str, str]]]]:
    """Draw every picture into `folder`; per kind, its (mode, file name) pairs, in order."""
    import stabnoise
    from stabnoise.noise import LoopNoise

    folder.mkdir(parents=True, exist_ok=True)
    sections = []
    for kind, build in _kinds().items():
        pictures = []
        for mode, combine in _modes().items():
            noise = combine(build())
            image = noise.grid((SIZE, SIZE), spacing=SPACING)
            name = f"{kind}-{mode}.png"
            _draw(folder / name, image, f"{kind}, {mode}")
            pictures.append((mode, name))
        sections.append((kind, pictures))
    loop = LoopNoise(stabnoise.FractalNoise(stabnoise.TableNoise(stabnoise.default_table(4))))
    frame = loop.grid((SIZE, SIZE, 1), spacing=(SPACING, SPACING, 1.0))[..., 0]
    _draw(folder / "table-loop.png", frame, "4D table, fbm loop, frame 0")
    sections.append(("looping animation (LoopNoise)", [("loop", "table-loop.png")]))
    return sections


class NoiseGallery(Directive):
    """``.. noise-gallery::``: the pictures of :func:`render_gallery`, one section per kind."""

    has_content = False

    def run(self):
        """The nodes: a heading and the pictures of each kind (none for the doctest builder)."""
        env = self.state.document.settings.env
        if env.app.builder.name == "doctest":
            return []  # the doctest builder runs examples, not pictures
        folder = Path(env.srcdir) / "_generated" / "gallery"
        relative = Path("/") / folder.relative_to(env.srcdir)
        result = []
        for kind, pictures in render_gallery(folder):
            result.append(nodes.rubric(text=kind))
            figures = nodes.container(classes=["noise-gallery"])
            for mode, name in pictures:
                figures += nodes.image(
                    uri=f"{relative}/{name}", alt=f"{kind}, {mode}: noise and radial spectrum", width="240px"
                )
            result.append(figures)
        return result


def setup(app):
    """Register the directive."""
    app.add_directive("noise-gallery", NoiseGallery)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
