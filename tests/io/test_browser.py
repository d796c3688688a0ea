"""The exported GLSL in a real browser matches the library's rendering of the same region.

The page ``stabnoise export --format web`` writes, rendered by headless Chromium (WebGL2, software GL is
fine), must match the library's rendering of the same region within 2/255 after 8-bit quantization: the
library's 8-bit levels of ``stabnoise render`` (or of the noise itself, for the 3D slice and the gradient)
are frozen in tests/data (group ``browser``, with the tables).

The page evaluates the exported snippet on the exported 2D table, reads the pixels back with
``gl.readPixels`` and writes them (base64, row 0 at the top) into the DOM, which Chromium's
``--dump-dom`` prints. Skipped, with the reason, when no Chromium is installed (``.ci/run`` installs
Debian's ``chromium`` so CI always runs it).
"""

from __future__ import annotations

import base64
import functools
import html
import http.server
import re
import subprocess
import threading
from pathlib import Path

import numpy as np
import pytest

import _tools
from stabnoise.cli.main import main
from test_reference_values import frozen

CHROMIUM = _tools.path("chromium")
pytestmark = _tools.needs("chromium")

#: Largest allowed difference in 8-bit levels: one level for each side's rounding to 8 bits (the GPU in
#: float32 and the library in float64 can round a value near a level boundary to neighbouring levels).
MAX_LEVEL_DIFFERENCE = 2
SIZE = (48, 64)  # rows (table axis 0) x columns (table axis 1), as `stabnoise render --size`
SPACING = 0.37  # not a dyadic fraction, so samples fall at generic positions inside the cells


class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, format, *args):  # keep the test output clean
        pass


@pytest.fixture
def site(tmp_path):
    """A folder served over HTTP with two web exports, ``plane/`` and ``volume/``, and the frozen values.

    ``plane/`` holds a 16x12 table (non-square, so that swapped axes cannot pass), ``volume/`` a 6x8x10
    table exported with another ``--name``.
    """
    expected = frozen("browser")
    tables = {"stabnoise": expected["plane"], "volume": expected["volume"]}
    for (name, table), folder, prefix in zip(tables.items(), ("plane", "volume"), ("stabnoise", "volume")):
        np.save(tmp_path / f"{name}.npy", table)
        main(
            [
                "export",
                str(tmp_path / f"{name}.npy"),
                "--format",
                "web",
                "--dim",
                str(table.ndim),
                "--name",
                prefix,
                "--output",
                str(tmp_path / folder),
            ]
        )
    server = http.server.ThreadingHTTPServer(
        ("127.0.0.1", 0), functools.partial(_QuietHandler, directory=str(tmp_path))
    )
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        yield expected, f"http://127.0.0.1:{server.server_address[1]}"
    finally:
        server.shutdown()
        server.server_close()
        thread.join()


def render_in_browser(url: str, profile: Path) -> np.ndarray:
    """The page's pixels as a (height, width) uint8 array, or a failure with the page's status."""
    command = [
        CHROMIUM,
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        f"--user-data-dir={profile}",
        "--virtual-time-budget=30000",
        "--dump-dom",
        url,
    ]
    done = subprocess.run(command, capture_output=True, text=True, timeout=180)
    status = re.search(r'<p id="status">(.*?)</p>', done.stdout, re.S)
    pixels = re.search(r'<pre id="pixels" data-width="(\d+)" data-height="(\d+)">([A-Za-z0-9+/=]*)</pre>', done.stdout)
    if pixels is None:
        reason = html.unescape(status.group(1)) if status else f"no page (exit {done.returncode}): {done.stderr[-800:]}"
        pytest.fail(f"the page did not render: {reason}")
    width, height = int(pixels.group(1)), int(pixels.group(2))
    data = np.frombuffer(base64.b64decode(pixels.group(3)), dtype=np.uint8)
    return data.reshape(height, width)


def test_webgl_noise_matches_library_render(site, tmp_path_factory):
    expected, base = site
    rows, columns = SIZE
    browser = render_in_browser(
        f"{base}/plane/index.html?size={rows}x{columns}&spacing={SPACING}&offset=0,0",
        tmp_path_factory.mktemp("profile"),
    )
    difference = np.abs(browser.astype(np.int64) - expected["value"].astype(np.int64))
    assert difference.max() <= MAX_LEVEL_DIFFERENCE, (
        f"largest difference {difference.max()} levels at {np.unravel_index(difference.argmax(), difference.shape)}"
    )
    print(f"largest difference {difference.max()} of 255, mean {difference.mean():.4f}")
    assert browser.std() > 10  # a real image, not a flat colour that happens to be close


def test_webgl_fbm_at_negative_coordinates_matches_library(site, tmp_path_factory):
    """The snippet's fBm helper equals ``stabnoise render --mode fbm``, here at negative coordinates.

    That is stabnoise.fbm with its defaults (6 octaves, lacunarity 2, gain 1/2, per-band offsets); a region
    with negative coordinates exercises the shader's floor-based wrap.
    """
    expected, base = site
    rows, columns = SIZE
    offset = -9.3
    browser = render_in_browser(
        f"{base}/plane/index.html?shader=stabnoise.glsl&size={rows}x{columns}&spacing={SPACING}"
        f"&offset={offset},{offset}&mode=fbm",
        tmp_path_factory.mktemp("profile"),
    )
    difference = np.abs(browser.astype(np.int64) - expected["fbm"].astype(np.int64))
    assert difference.max() <= MAX_LEVEL_DIFFERENCE, f"largest difference {difference.max()} levels"
    print(f"largest difference {difference.max()} of 255, mean {difference.mean():.4f}")


def test_webgl_3d_noise_slice_matches_library(site, tmp_path_factory):
    """A slice z = const of the 3D snippet, whose names have the prefix ``volume``.

    The snippet reads a sampler3D with texelFetch(ivec3(x2, x1, x0)); its prefix is the one given with
    ``--name``, which the page takes from the sidecar.
    """
    expected, base = site
    height, width = SIZE
    z = -3.3
    browser = render_in_browser(
        f"{base}/volume/index.html?size={height}x{width}&spacing={SPACING}&offset=0.2,1.7&z={z}",
        tmp_path_factory.mktemp("profile"),
    )
    difference = np.abs(browser.astype(np.int64) - expected["slice"].astype(np.int64))
    assert difference.max() <= MAX_LEVEL_DIFFERENCE, f"largest difference {difference.max()} levels"
    print(f"largest difference {difference.max()} of 255, mean {difference.mean():.4f}")


@pytest.mark.parametrize("axis", [0, 1])
def test_webgl_gradient_matches_the_librarys_analytic_gradient(site, tmp_path_factory, axis):
    """The snippet's ``stabnoise_gradient`` equals ``TableNoise.gradient``, one component per render.

    The page maps a component from ±(hi - lo), its bound for the quadratic B-spline.
    """
    expected, base = site
    rows, columns = SIZE
    offset = (-2.6, 5.1)
    browser = render_in_browser(
        f"{base}/plane/index.html?size={rows}x{columns}&spacing={SPACING}&offset={offset[0]},{offset[1]}"
        f"&mode=gradient&axis={axis}",
        tmp_path_factory.mktemp("profile"),
    )
    difference = np.abs(browser.astype(np.int64) - expected[f"gradient_{axis}"].astype(np.int64))
    assert difference.max() <= MAX_LEVEL_DIFFERENCE, f"largest difference {difference.max()} levels"
    print(f"largest difference {difference.max()} of 255, mean {difference.mean():.4f}")
    assert browser.std() > 10


SLOW_COMBINATORS = ("billow", "hybrid", "pingpong", "warp")  # about 3 s each in Chromium; CI runs them


@pytest.mark.parametrize("mode", ["ridged", *(pytest.param(mode, marks=pytest.mark.slow) for mode in SLOW_COMBINATORS)])
def test_webgl_combinators_match_library_render(site, tmp_path_factory, mode):
    """The snippet's ridged, billow, hybrid, ping-pong and warp with their defaults equal ``stabnoise render --mode``.

    The page maps the value from the library's range (``range=LO,HI``), as the PNG does.
    """
    expected, base = site
    rows, columns = SIZE
    offset = (-4.1, 2.3)
    lo, hi = (float(v) for v in expected[f"range_{mode}"])
    browser = render_in_browser(
        f"{base}/plane/index.html?size={rows}x{columns}&spacing={SPACING}&offset={offset[0]},{offset[1]}"
        f"&mode={mode}&range={lo!r},{hi!r}",
        tmp_path_factory.mktemp("profile"),
    )
    difference = np.abs(browser.astype(np.int64) - expected[mode].astype(np.int64))
    assert difference.max() <= MAX_LEVEL_DIFFERENCE, f"largest difference {difference.max()} levels"
    print(f"{mode}: largest difference {difference.max()} of 255, mean {difference.mean():.4f}")
    assert browser.std() > 3
