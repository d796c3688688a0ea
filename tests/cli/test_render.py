"""``stabnoise render``: PNG and .npy output, tiling, metadata, determinism and one-line errors."""

import json
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import stabnoise
from cli_helpers import run
from stabnoise.cli.main import main
from stabnoise.io.images import to_uint16


def read_png(path):
    """Pixels and text chunks of a PNG that must be 16-bit grayscale (checked in its IHDR header)."""
    header = path.read_bytes()[:26]
    assert header[12:16] == b"IHDR" and header[24] == 16 and header[25] == 0, "not a 16-bit grayscale PNG"
    with Image.open(path) as image:  # Pillow before 10 reads such PNGs as 32-bit integers
        return np.array(image).astype(np.uint16), dict(image.text)


def test_png_is_16_bit_mapped_from_the_range_with_metadata(tmp_path, rng):
    table = rng.uniform(-1, 1, (32, 32))
    np.save(tmp_path / "t.npy", table)
    out = tmp_path / "n.png"
    main(["render", str(tmp_path / "t.npy"), "--size", "64x48", "--output", str(out)])
    pixels, text = read_png(out)
    assert pixels.dtype == np.uint16 and pixels.shape == (64, 48)  # rows = axis 0
    noise = stabnoise.TableNoise(table)
    lo, hi = json.loads(text["stabnoise:range"])
    assert (lo, hi) == noise.range
    assert json.loads(text["stabnoise:spacing"]) == [0.5, 32 / 48]
    assert json.loads(text["stabnoise:offset"]) == [0.0, 0.0]
    assert text["stabnoise:mode"] == "noise" and "table t.npy" in text["stabnoise:kind"]
    expected = noise.grid((64, 48))
    np.testing.assert_allclose(lo + (hi - lo) * pixels / 65535.0, expected, atol=(hi - lo) / 65535)


def test_to_uint16_maps_ends():
    np.testing.assert_array_equal(to_uint16(np.array([-2.0, 0.0, 2.0]), (-2.0, 2.0)), [0, 32768, 65535])


@pytest.mark.parametrize("kind", ["value", "wavelet", "perlin", "perlin-classic"])
def test_whole_periods_tile_seamlessly(kind, tmp_path):
    """Opposite edges continue each other: the column after the last equals the first one."""
    out = tmp_path / "n.npy"
    period = ["--period", "16"] if kind in ("value", "wavelet") else []
    main(["render", "--kind", kind, "--seed", "3", *period, "--size", "64x64", "--output", str(out)])
    image = np.load(out)
    period = 16 if kind in ("value", "wavelet") else 256
    step = period / 64
    # Continuing one sample past the right edge (and the bottom edge) wraps to the first column (row).
    source = {
        "value": lambda: stabnoise.ValueNoise((16, 16), rng=3),
        "wavelet": lambda: stabnoise.WaveletNoise((16, 16), rng=3),
        "perlin": lambda: stabnoise.PerlinNoise(rng=3, dim=2),
        "perlin-classic": lambda: stabnoise.PerlinNoise(rng=3, kind="classic", dim=2),
    }[kind]()
    wider = source.grid((65, 65), spacing=step)
    np.testing.assert_allclose(wider[:64, :64], image, atol=1e-12)
    np.testing.assert_allclose(wider[:64, 64], image[:, 0], atol=1e-12)
    np.testing.assert_allclose(wider[64, :64], image[0, :], atol=1e-12)


def test_same_seed_same_bytes(tmp_path):
    a, b = tmp_path / "a.png", tmp_path / "b.png"
    for path in (a, b):
        main(
            [
                "render",
                "--kind",
                "wavelet",
                "--seed",
                "5",
                "--period",
                "16",
                "--size",
                "32x32",
                "--mode",
                "fbm",
                "--octaves",
                "3",
                "-o",
                str(path),
            ]
        )
    assert a.read_bytes() == b.read_bytes()


def test_3d_volume_npy_and_png_stack(tmp_path):
    value = ["render", "--kind", "value", "--seed", "1", "--period", "8", "--size", "16x8x3"]
    main([*value, "-o", str(tmp_path / "v.npy")])
    volume = np.load(tmp_path / "v.npy")
    assert volume.shape == (16, 8, 3)
    main([*value, "-o", str(tmp_path / "v.png")])
    for k in range(3):
        pixels, text = read_png(tmp_path / f"v_{k:04d}.png")
        assert pixels.shape == (16, 8) and text["stabnoise:slice"].startswith(f"axis 2 index {k}")
        lo, hi = json.loads(text["stabnoise:range"])
        np.testing.assert_allclose(lo + (hi - lo) * pixels / 65535.0, volume[:, :, k], atol=(hi - lo) / 65535)


def test_turbulence_mode_and_scale(tmp_path):
    out = tmp_path / "t.npy"
    main(
        [
            "render",
            "--kind",
            "perlin",
            "--size",
            "8x8",
            "--spacing",
            "0.3",
            "--offset",
            "2",
            "--mode",
            "turbulence",
            "--octaves",
            "2",
            "-o",
            str(out),
        ]
    )
    turbulence = stabnoise.FractalNoise(stabnoise.PerlinNoise(dim=2), mode="turbulence", octaves=2)
    expected = turbulence.grid((8, 8), spacing=0.3, offset=2.0)
    np.testing.assert_allclose(np.load(out), expected)


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--size", "8x8", "-o", "x.png"], "give a TABLE"),
        (["--kind", "perlin", "--size", "8x8", "-o", "x.jpg"], "must end in .png, .npy, .zarr, .tif"),
        (["--kind", "perlin", "--size", "8", "-o", "x.png"], "1D"),
        (["--kind", "perlin", "--size", "8xA", "-o", "x.png"], "expected sizes"),
        (["--kind", "perlin", "--size", "8x8", "--octaves", "3", "-o", "x.png"], "--octaves 3 does not apply"),
        (["--kind", "perlin", "--size", "8x8", "--spacing", "-1", "-o", "x.png"], "--spacing"),
        (["--kind", "wavelet", "--period", "9", "--size", "8x8", "-o", "x.png"], "even"),
        (["--kind", "perlin", "--size", "8x8", "--mode", "fbm", "--lacunarity", "0", "-o", "x.png"], "lacunarity"),
        (["missing.npy", "--size", "8x8", "-o", "x.png"], "does not exist"),
    ],
)
def test_errors_are_one_line_with_status_2(argv, message, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, _, err = run(["render", *argv], capsys)
    assert code == 2 and message in err and err.count("\n") == 1
    assert not list(tmp_path.glob("x.*"))


def test_existing_output_needs_overwrite(tmp_path, capsys):
    out = tmp_path / "x.png"
    argv = ["render", "--kind", "perlin", "--size", "8x8", "-o", str(out)]
    main(argv)
    code, _, err = run(argv, capsys)
    assert code == 2 and "--overwrite" in err
    main([*argv, "--overwrite"])


def test_table_dimension_must_match_size(tmp_path, capsys, rng):
    np.save(tmp_path / "t.npy", rng.uniform(-1, 1, (8, 8)))
    code, _, err = run(["render", str(tmp_path / "t.npy"), "--size", "8x8x8", "-o", str(tmp_path / "x.npy")], capsys)
    assert code == 2 and "3 axes" in err


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        # options the chosen source or mode would silently ignore
        (["default-2d", "--period", "16"], "--period 16 does not apply to a TABLE"),
        (["--kind", "perlin", "--order", "3"], "--order 3 does not apply to --kind perlin"),
        (["--kind", "perlin-classic", "--period", "64"], "--period 64 does not apply to --kind perlin-classic"),
        (["--kind", "value", "--gain", "0.7"], "--gain 0.7 does not apply to --mode noise"),
        (["--kind", "value", "--lacunarity", "3"], "--lacunarity 3.0 does not apply to --mode noise"),
        # fractal settings whose range or band coordinates overflow
        (["--kind", "value", "--mode", "fbm", "--gain", "1e100"], "--gain 1e+100 with 6 octaves makes the range"),
        (["--kind", "perlin", "--mode", "turbulence", "--octaves", "8", "--gain", "-1e50"], "range of the noise"),
        (["--kind", "value", "--mode", "fbm", "--octaves", "3", "--lacunarity", "1e300"], "--lacunarity 1e+300 with 3"),
        (["--kind", "value", "--mode", "fbm", "--octaves", "32", "--lacunarity", "4"], "beyond coordinate"),
        # per-axis values
        (["--kind", "value", "--offset", "1,2,3"], "--offset has 3 values"),
        (["--kind", "value", "--spacing", "0.5,0.5,0.5"], "--spacing has 3 values"),
        (["--kind", "value", "--spacing", "0"], "--spacing"),
        (["--kind", "value", "--spacing", "inf"], "--spacing"),
        (["--kind", "value", "--offset", "nan"], "offset must be finite"),
        (["--kind", "value", "--offset", "1e300"], "at most"),
    ],
)
def test_ignored_or_overflowing_options_are_refused(argv, message, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, _, err = run(["render", *argv, "--size", "8x8", "-o", "x.png"], capsys)
    assert code == 2 and message in err and err.count("\n") == 1, err
    assert not list(tmp_path.iterdir())


@pytest.mark.parametrize(
    "argv",
    [
        ["default-2d", "--size", "40000x40000"],  # 1.6e9 float64 samples
        ["--kind", "value", "--period", "1290", "--size", "4x4x4"],  # a 1290^3 random table
        ["--kind", "wavelet", "--period", "600", "--size", "4x4x4"],
        ["--kind", "perlin", "--size", "2000x2000"],  # evaluated point by point
    ],
)
def test_sizes_beyond_available_memory_are_refused_before_any_work(argv, tmp_path, capsys, monkeypatch):
    from stabnoise.cli import options

    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(options, "available_memory", lambda: 2**30)  # a machine with 1 GiB free
    code, _, err = run(["render", *argv, "-o", "x.npy"], capsys)
    assert code == 2 and "GiB of memory; this machine has 1 GiB available" in err and err.count("\n") == 1, err
    assert not list(tmp_path.iterdir())


def test_memory_limit_leaves_ordinary_sizes_alone(tmp_path, capsys, monkeypatch):
    from stabnoise.cli import options

    monkeypatch.setattr(options, "available_memory", lambda: 2**30)
    ordinary = (["--kind", "perlin", "--size", "256x256"], ["--kind", "value", "--period", "64", "--size", "32x32x32"])
    for argv in ordinary:
        code, _, err = run(["render", *argv, "-o", str(tmp_path / "x.npy"), "--overwrite"], capsys)
        assert code == 0, err


def test_available_memory_is_read_from_the_machine():
    import os

    from stabnoise.cli.options import available_memory

    available = available_memory()
    assert available is not None and 0 < available <= os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")


def test_offset_and_spacing_per_axis(tmp_path):
    out = tmp_path / "n.png"
    main(
        [
            "render",
            "--kind",
            "value",
            "--seed",
            "1",
            "--period",
            "8",
            "--size",
            "8x6",
            "--offset",
            "3,5",
            "--spacing",
            "0.5,0.25",
            "-o",
            str(out),
        ]
    )
    pixels, text = read_png(out)
    assert json.loads(text["stabnoise:offset"]) == [3.0, 5.0] and json.loads(text["stabnoise:spacing"]) == [0.5, 0.25]
    noise = stabnoise.ValueNoise((8, 8), rng=1)
    lo, hi = noise.range
    expected = noise.grid((8, 6), spacing=(0.5, 0.25), offset=(3.0, 5.0))
    np.testing.assert_allclose(lo + (hi - lo) * pixels / 65535.0, expected, atol=(hi - lo) / 65535)


def test_png_range_is_finite_for_a_large_finite_gain(tmp_path):
    """A gain whose sum stays finite is accepted, and the PNG states a finite range (not ±Infinity)."""
    out = tmp_path / "n.png"
    main(
        [
            "render",
            "--kind",
            "value",
            "--period",
            "8",
            "--size",
            "8x8",
            "--mode",
            "fbm",
            "--octaves",
            "3",
            "--gain",
            "1e100",
            "-o",
            str(out),
        ]
    )
    _, text = read_png(out)
    assert all(np.isfinite(json.loads(text["stabnoise:range"])))


def test_variant_picks_a_variant_of_a_table(tmp_path):
    """--variant with a TABLE: one of its variants that keep its measures; same variant, same bytes."""
    paths = [tmp_path / f"{name}.npy" for name in ("a", "b", "c")]
    for path, variant in zip(paths, (4, 4, 5)):
        main(["render", "default-2d", "--variant", str(variant), "--size", "64x64", "--mode", "fbm", "-o", str(path)])
    a, b, c = (path.read_bytes() for path in paths)
    assert a == b and a != c
    noise = stabnoise.TableNoise(stabnoise.default_table(2), rng=4)
    expected = stabnoise.FractalNoise(noise).grid((64, 64))
    np.testing.assert_array_equal(np.load(paths[0]), expected)


def test_seed_with_a_table_is_the_deprecated_spelling_of_variant(tmp_path, capsys):
    """--seed with a TABLE still picks the variant (0.2.x), with one note on stderr once the render is written."""
    for option in ("--seed", "--variant"):
        output = str(tmp_path / f"{option}.npy")
        code, out, err = run(["render", "default-2d", option, "4", "--size", "16x16", "-o", output], capsys)
        assert code == 0 and "variant 4" in out, err
        assert err == (
            "note: --seed with a TABLE is deprecated and will be removed after 0.2.x; use --variant\n"
            if option == "--seed"
            else ""
        )
    assert (tmp_path / "--seed.npy").read_bytes() == (tmp_path / "--variant.npy").read_bytes()
    code, _, err = run(
        ["render", "default-2d", "--seed", "4", "--variant", "4", "--size", "16x16", "-o", str(tmp_path / "x.npy")],
        capsys,
    )
    assert code == 2 and err.count("\n") == 1 and "give either --variant or --seed" in err
    code, _, err = run(
        ["render", "--kind", "value", "--variant", "4", "--size", "16x16", "-o", str(tmp_path / "x.npy")], capsys
    )
    assert code == 2 and err.count("\n") == 1 and "--variant 4 does not apply to --kind value" in err


@pytest.mark.parametrize(
    ("option", "value", "message"),
    [
        ("--variant", "x", "'--variant'"),
        ("--variant", "-1", "'--variant'"),
        ("--variant", "3", "--variant 3: a table of shape (16,)"),
        ("--seed", "3", "--seed 3: a table of shape (16,)"),
    ],
)
def test_a_variant_a_table_cannot_have_is_refused(option, value, message, tmp_path, capsys, rng):
    np.save(tmp_path / "t.npy", rng.uniform(-1, 1, 16))  # a plain 1D array: no variant keeps its measures
    code, _, err = run(
        ["render", str(tmp_path / "t.npy"), option, value, "--size", "16", "-o", str(tmp_path / "x.npy")], capsys
    )
    assert code == 2 and message in err and err.count("\n") == 1, err
    assert not (tmp_path / "x.npy").exists()


@pytest.mark.parametrize("output", ["r.npy/", "r.png/", "r.tif/"])
def test_an_output_ending_in_a_slash_is_refused(output, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, _, err = run(["render", "--kind", "perlin", "--size", "8x8", "-o", output], capsys)
    assert code == 2 and "ends in a slash, which names a folder" in err and err.count("\n") == 1
    assert not list(tmp_path.iterdir())


def test_a_full_disk_leaves_no_slice_of_a_png_stack(tmp_path, capsys, monkeypatch):
    """ENOSPC on the fifth of eight slices: no slice under its name, no temporary, one line saying so."""
    import errno

    from stabnoise.cli import render

    saved = []

    def full_disk(path, image, text):
        saved.append(path)
        if len(saved) == 5:
            raise OSError(errno.ENOSPC, "No space left on device", str(path))
        path.write_bytes(b"partial")

    monkeypatch.setattr(render.formats, "save_png16", full_disk)
    code, _, err = run(["render", "--kind", "perlin", "--size", "8x8x8", "-o", str(tmp_path / "v.png")], capsys)
    assert code == 2 and err.count("\n") == 1 and "disk is full" in err and "v_0004.png" in err, err
    assert "none of the 8 outputs" in err and "temporary files were removed" in err
    assert not list(tmp_path.iterdir())


def test_a_later_write_removes_the_temporaries_of_a_killed_writer(tmp_path, capsys):
    """A process SIGKILLed while it writes a 3D PNG stack leaves its temporary slices; the next write cleans up."""
    import os
    import signal
    import subprocess
    import sys

    from stabnoise.io.files import _HOST, TEMPORARY_MARK

    script = (
        "import os, signal, sys\n"
        "from stabnoise.cli import render\n"
        "def killed(path, image, text):\n"
        "    path.write_bytes(b'slice')\n"
        "    if '" + TEMPORARY_MARK + "' in path.name and '_0005' in path.name:\n"
        "        os.kill(os.getpid(), signal.SIGKILL)\n"
        "render.formats.save_png16 = killed\n"
        "from stabnoise.cli.main import main\n"
        "main(['render', '--kind', 'perlin', '--size', '8x8x8', '-o', sys.argv[1]])\n"
    )
    env = {
        **os.environ,
        "PYTHONPATH": os.pathsep.join([str(Path(stabnoise.__file__).parents[1]), os.environ.get("PYTHONPATH", "")]),
    }
    killed = subprocess.Popen([sys.executable, "-c", script, str(tmp_path / "v.png")], env=env)
    assert killed.wait(timeout=120) == -signal.SIGKILL
    left = sorted(p.name for p in tmp_path.iterdir())
    assert len(left) == 8 and all(
        name.startswith(".v_") and f"{TEMPORARY_MARK}{killed.pid}-{_HOST}." in name for name in left
    )
    # a temporary of a running writer (this process) and one of the dead pid on another host stay
    running = tmp_path / f".w.npy{TEMPORARY_MARK}{os.getpid()}-{_HOST}.1.npy"
    elsewhere = tmp_path / f".w.npy{TEMPORARY_MARK}{killed.pid}-another_host.2.npy"
    for path in (running, elsewhere):
        path.write_bytes(b"")
    code, _, _ = run(["render", "--kind", "perlin", "--size", "8x8", "-o", str(tmp_path / "n.png")], capsys)
    assert code == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(["n.png", running.name, elsewhere.name])


def test_a_tiff_render_reads_back_without_warnings(tmp_path, capsys):
    """The shaped metadata tifffile reads (its ``axes`` and ``shape``) agrees with the pages."""
    import warnings

    tifffile = pytest.importorskip("tifffile")
    pytest.importorskip("dask.array")
    out = tmp_path / "t.tif"
    code, _, err = run(["render", "--kind", "perlin", "--size", "40x40", "--chunks", "16x16", "-o", str(out)], capsys)
    assert code == 0, err
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with tifffile.TiffFile(out) as tiff:
            series = tiff.series[0]
            assert series.shape == (40, 40) and series.axes == "YX"
            (metadata,) = tiff.shaped_metadata
            assert metadata["axes"] == "YX" and metadata["points"].startswith("index (i_0, i_1, ...)")
            assert series.asarray().shape == (40, 40)


def test_an_output_name_near_the_file_system_limit_is_written(tmp_path, capsys):
    """The temporary beside it (prefix, pid, host) stays within 255 characters as well."""
    out = tmp_path / ("n" * 240 + ".png")
    code, _, err = run(["render", "--kind", "perlin", "--size", "8x8", "-o", str(out)], capsys)
    assert code == 0 and [p.name for p in tmp_path.iterdir()] == [out.name], err
