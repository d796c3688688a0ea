"""Big fields: blocked grids (``grid_blocks``, ``to_dask``) equal to one-shot grids, and the Zarr/TIFF renders."""

import json
import sys
import time

import numpy as np
import pytest

import stabnoise
from cli_helpers import run
from stabnoise import InputError
from stabnoise.io.images import PNG_MAX_PIXELS, to_uint16
from stabnoise.noise import FractalNoise, builtin_noise
from stabnoise.noise.base import check_chunks

da = pytest.importorskip("dask.array", reason="the big extra is not installed (pip install 'stabnoise[big]')")
zarr = pytest.importorskip("zarr", minversion="3", reason="zarr 3 (the big extra) is not installed")
tifffile = pytest.importorskip("tifffile", reason="tifffile (the big extra) is not installed")


def _noises(dim):
    table = stabnoise.TableNoise.default(dim=dim)
    yield "table", table
    yield "value", builtin_noise("value", dim=dim, rng=3, period=16)
    yield "wavelet", builtin_noise("wavelet", dim=dim, rng=3, period=16)
    yield "perlin", builtin_noise("perlin", dim=dim)
    yield "perlin-classic", builtin_noise("perlin-classic", dim=dim, rng=2)
    yield "fbm", FractalNoise(table, octaves=5)
    yield "turbulence", FractalNoise(builtin_noise("perlin", dim=dim), mode="turbulence", octaves=3, lacunarity=2.5)
    yield "rotated fbm", FractalNoise(table, octaves=3, rotate=True)


UNEVEN = {2: (10, 16), 3: (4, 3, 2)}  # block sizes that do not divide the shape
SHAPES = {2: (37, 50), 3: (9, 8, 5)}


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("dtype", ["float32", "float64"])
def test_assembled_blocks_equal_the_one_shot_grid_bit_for_bit(dim, dtype):
    shape, spacing, offset = SHAPES[dim], [0.37, 0.21, 0.53][:dim], [3.1, -7.25, 100.5][:dim]
    for name, noise in _noises(dim):
        expected = noise.grid(shape, spacing=spacing, offset=offset, dtype=dtype)
        for chunks in (UNEVEN[dim], 4, ((20, 17), (1, 30, 19)) if dim == 2 else ((1, 8), (3, 3, 2), (5,))):
            field = noise.to_dask(shape, chunks=chunks, spacing=spacing, offset=offset, dtype=dtype)
            assert field.dtype == expected.dtype
            values = field.compute(scheduler="threads")
            assert values.tobytes() == expected.tobytes(), (name, chunks)
            pieces = np.full(shape, np.nan, dtype=dtype)
            for region, block in noise.grid_blocks(shape, chunks=chunks, spacing=spacing, offset=offset, dtype=dtype):
                pieces[region] = block
            assert pieces.tobytes() == expected.tobytes(), (name, chunks)


def test_default_spacing_and_chunks_of_to_dask_are_those_of_grid():
    noise = FractalNoise(stabnoise.TableNoise.default(dim=2), octaves=3)
    field = noise.to_dask((300, 2500))
    assert field.chunks == ((300,), (2048, 452))  # about 4 million samples per block, cut to the grid
    assert field.compute().tobytes() == noise.grid((300, 2500)).tobytes()
    assert stabnoise.TableNoise.default(dim=3).to_dask((200, 200, 200)).chunksize == (128, 128, 128)


def test_the_noise_is_one_dependency_of_every_block():
    noise = stabnoise.TableNoise.default(dim=2)
    field = noise.to_dask((64, 64), chunks=16)
    graph = dict(field.__dask_graph__())
    holders = [key for key, value in graph.items() if value is noise]
    assert len(holders) == 1 and len(graph) == 1 + 16


@pytest.mark.parametrize(
    ("chunks", "message"),
    [
        (0, "chunks 0 on axis 0 must be from 1 to 40"),
        (-3, "chunks -3 on axis 0 must be from 1 to 40"),
        ((10, 61), "chunks 61 on axis 1 must be from 1 to 60"),
        ((10,), "must give 2 axes"),
        (((20, 19), 10), "chunks on axis 0 must be a block size from 1 to 40 or positive block sizes summing to 40"),
        (((40,), (30, 0, 30)), "summing to 60"),
        (True, "chunks must be an int, 2 ints (one per axis) or 2 sequences of block sizes"),
        ("big", "must give 2 axes"),
    ],
)
def test_bad_chunks_are_refused_naming_the_value_and_what_is_allowed(chunks, message):
    with pytest.raises(InputError, match=message.replace("(", r"\(").replace(")", r"\)")):
        check_chunks(chunks, (40, 60))
    with pytest.raises(InputError):
        stabnoise.TableNoise.default(dim=2).to_dask((40, 60), chunks=chunks)


def test_to_dask_without_dask_names_the_extra(monkeypatch):
    monkeypatch.setitem(sys.modules, "dask.array", None)
    monkeypatch.delitem(sys.modules, "stabnoise.noise.dask_grid", raising=False)
    with pytest.raises(ImportError, match=r'pip install "stabnoise\[big\]"'):
        stabnoise.TableNoise.default(dim=2).to_dask((8, 8))


# ------------------------------------------------------------------------------------------ render CLI
def test_render_zarr_equals_the_grid_and_carries_its_metadata(tmp_path, capsys):
    out = tmp_path / "field.zarr"
    code, stdout, err = run(
        [
            "render",
            "default-2d",
            "--mode",
            "fbm",
            "--octaves",
            "4",
            "--size",
            "300x200",
            "--spacing",
            "0.25,0.5",
            "--offset",
            "3,-5",
            "--chunks",
            "64x50",
            "-o",
            str(out),
        ],
        capsys,
    )
    assert code == 0, err
    assert "field.zarr: 300x200 float32 in 20 chunks, fbm" in stdout
    noise = FractalNoise(stabnoise.TableNoise.default(dim=2), octaves=4)
    array = zarr.open_array(str(out), mode="r")
    assert array.metadata.zarr_format == 3 and array.chunks == (64, 50) and array.dtype == np.float32
    assert array.compressors, "the chunks are compressed"
    expected = noise.grid((300, 200), spacing=[0.25, 0.5], offset=[3, -5], dtype="float32")
    assert array[...].tobytes() == expected.tobytes()
    attributes = dict(array.attrs)
    assert attributes["complete"] is True
    assert attributes["kind"] == "table" and attributes["table"] == "default-2d" and attributes["mode"] == "fbm"
    assert attributes["octaves"] == 4 and attributes["range"] == list(noise.range)
    assert attributes["spacing"] == [0.25, 0.5] and attributes["offset"] == [3.0, -5.0]
    assert attributes["version"] == stabnoise.__version__ and attributes["dtype"] == "float32"
    json.dumps(attributes)  # plain JSON


def test_render_zarr_3d_uint16_maps_the_range(tmp_path, capsys):
    out = tmp_path / "volume.zarr"
    code, _, err = run(
        [
            "render",
            "--kind",
            "value",
            "--period",
            "16",
            "--size",
            "20x18x10",
            "--chunks",
            "8",
            "--dtype",
            "uint16",
            "-o",
            str(out),
        ],
        capsys,
    )
    assert code == 0, err
    noise = builtin_noise("value", dim=3, rng=0, period=16)
    array = zarr.open_array(str(out), mode="r")
    assert array.dtype == np.uint16 and array.chunks == (8, 8, 8)
    np.testing.assert_array_equal(array[...], to_uint16(noise.grid((20, 18, 10)), noise.range))
    assert array.attrs["mapping"] == "value = lo + (hi - lo) * sample / 65535"
    assert array.attrs["kind"] == "value" and array.attrs["table"] == "16x16x16, seed 0"


@pytest.mark.parametrize("dtype", ["float32", "uint16"])
def test_render_tiff_is_a_tiled_bigtiff_equal_to_the_grid(tmp_path, capsys, dtype):
    out = tmp_path / "field.tif"
    code, _, err = run(
        [
            "render",
            "--kind",
            "perlin",
            "--size",
            "100x300",
            "--spacing",
            "0.05",
            "--chunks",
            "32x64",
            "--dtype",
            dtype,
            "-o",
            str(out),
        ],
        capsys,
    )
    assert code == 0, err
    noise = builtin_noise("perlin", dim=2)
    expected = noise.grid((100, 300), spacing=0.05, dtype="float32" if dtype == "float32" else None)
    if dtype == "uint16":
        expected = to_uint16(expected, noise.range)
    with tifffile.TiffFile(out) as tif:
        page = tif.pages[0]
        assert tif.is_bigtiff and page.is_tiled and (page.tilelength, page.tilewidth) == (32, 64)
        metadata = tif.shaped_metadata[0]
        values = tif.asarray()
    assert values.dtype == np.dtype(dtype) and values.tobytes() == expected.tobytes()
    assert metadata["kind"] == "perlin" and metadata["range"] == list(noise.range) and metadata["spacing"] == [0.05] * 2
    assert [p.name for p in tmp_path.iterdir()] == ["field.tif"]


def test_render_zarr_on_dask_processes(tmp_path, capsys):
    out = tmp_path / "field.zarr"
    code, _, err = run(
        ["render", "default-2d", "--size", "64x80", "--chunks", "32", "--scheduler", "processes", "-o", str(out)],
        capsys,
    )
    assert code == 0, err
    expected = stabnoise.TableNoise.default(dim=2).grid((64, 80), dtype="float32")
    assert zarr.open_array(str(out), mode="r")[...].tobytes() == expected.tobytes()


def test_progress_counts_every_chunk(tmp_path):
    from stabnoise.io.schedulers import open_scheduler
    from stabnoise.io.zarr_store import write_zarr

    field = stabnoise.TableNoise.default(dim=2).to_dask((100, 90), chunks=(30, 40), dtype="float32")
    counted = []
    with open_scheduler("threads") as where:
        write_zarr(field, tmp_path / "f.zarr", attributes={"a": 1}, scheduler=where, progress=counted.append)
    assert sum(counted) == 12 == field.npartitions


def test_overwrite_replaces_a_store_and_only_a_store(tmp_path, capsys):
    out = tmp_path / "field.zarr"
    argv = ["render", "default-2d", "--size", "40x40", "-o", str(out)]
    assert run(argv, capsys)[0] == 0
    code, _, err = run(argv, capsys)
    assert code == 2 and "exists; pass overwrite (--overwrite)" in err and err.count("\n") == 1
    assert run([*argv[:-2], "--offset", "5", "-o", str(out), "--overwrite"], capsys)[0] == 0
    assert zarr.open_array(str(out), mode="r").attrs["offset"] == [5.0, 5.0]
    folder = tmp_path / "photos.zarr"
    folder.mkdir()
    (folder / "keep.txt").write_text("mine")
    code, _, err = run(["render", "default-2d", "--size", "40x40", "-o", str(folder), "--overwrite"], capsys)
    assert code == 2 and "is a folder that is not a Zarr store" in err
    assert (folder / "keep.txt").read_text() == "mine"


def test_existing_tiff_is_not_overwritten(tmp_path, capsys):
    out = tmp_path / "field.tif"
    out.write_bytes(b"old")
    code, _, err = run(["render", "default-2d", "--size", "40x40", "-o", str(out)], capsys)
    assert code == 2 and "exists" in err and out.read_bytes() == b"old"


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--chunks", "0", "-o", "f.zarr"], "--chunks 0 on axis 0 must be from 1 to 100"),
        (["--chunks", "-4", "-o", "f.zarr"], "--chunks -4 on axis 0 must be from 1 to 100"),
        (["--chunks", "50x121", "-o", "f.zarr"], "--chunks 121 on axis 1 must be from 1 to 120"),
        (["--chunks", "200", "-o", "f.tif"], "--chunks 200 on axis 0 must be from 1 to 100"),
        (["--chunks", "50", "-o", "f.tif"], "TIFF tiles must be 2 sizes, each a multiple of 16"),
        (["--chunks", "8x8x8", "-o", "f.zarr"], "--chunks has 3 sizes"),
        (["--chunks", "a", "-o", "f.zarr"], "expected sizes like 1024 or 512x512"),
        (["--chunks", "16", "-o", "f.npy"], "--chunks does not apply to .npy"),
        (["--scheduler", "fast", "-o", "f.zarr"], "--scheduler must be threads, processes or the address"),
        (["--scheduler", "ws://127.0.0.1:8786", "-o", "f.zarr"], "(tcp://host:port or tls://host:port"),
        (["--scheduler-security", "s.yaml", "-o", "f.zarr"], "--scheduler-security applies to a tls:// --scheduler"),
        (["--scheduler", "threads", "-o", "f.png"], "--scheduler does not apply to .png"),
        (["--dtype", "float32", "-o", "f.png"], "--dtype float32 does not apply to a PNG"),
        (["-o", "f.exr"], "must end in .png, .npy, .zarr, .tif, .tiff"),
    ],
)
def test_bad_render_options_are_one_line_errors_and_write_nothing(argv, message, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, _, err = run(["render", "default-2d", "--size", "100x120", *argv], capsys)
    assert code == 2 and message in err and err.count("\n") == 1, err
    assert not list(tmp_path.iterdir())


def test_3d_tiff_is_refused_for_zarr(tmp_path, capsys):
    code, _, err = run(["render", "default-3d", "--size", "16x16x16", "-o", str(tmp_path / "v.tif")], capsys)
    assert code == 2 and "a TIFF holds a 2D field (write .zarr for 3D)" in err


@pytest.mark.parametrize("listening", [False, pytest.param(True, marks=pytest.mark.slow)])
def test_unreachable_scheduler_is_a_clear_error_within_seconds(listening, tmp_path, capsys):
    """A port nobody listens on, and one held by a socket that accepts and never answers (no hang)."""
    import socket

    holder = socket.socket()
    holder.bind(("127.0.0.1", 0))
    port = holder.getsockname()[1]
    if listening:
        holder.listen(4)
    else:
        holder.close()
    try:
        start = time.monotonic()
        code, _, err = run(
            [
                "render",
                "default-2d",
                "--size",
                "32x32",
                "--scheduler",
                f"tcp://127.0.0.1:{port}",
                "-o",
                str(tmp_path / "f.zarr"),
            ],
            capsys,
        )
        elapsed = time.monotonic() - start
    finally:
        holder.close()
    assert code == 2 and f"--scheduler tcp://127.0.0.1:{port}: no dask scheduler answered within 5 s" in err, err
    assert err.count("\n") == 1 and elapsed < 15
    assert not list(tmp_path.iterdir())


def test_missing_extra_is_named_before_anything_is_written(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "zarr", None)
    code, _, err = run(["render", "default-2d", "--size", "32x32", "-o", str(tmp_path / "f.zarr")], capsys)
    assert code == 2 and err.count("\n") == 1 and 'pip install "stabnoise[big]"' in err and "zarr" in err, err
    monkeypatch.setitem(sys.modules, "tifffile", None)
    code, _, err = run(["render", "default-2d", "--size", "32x32", "-o", str(tmp_path / "f.tif")], capsys)
    assert code == 2 and 'TIFF output needs tifffile, which is not installed: pip install "stabnoise[big]"' in err
    assert not list(tmp_path.iterdir())


# ------------------------------------------------------------------------------------------------- PNG
def test_png_beyond_the_pixel_limit_is_refused_with_the_alternatives(tmp_path, capsys):
    side = int(PNG_MAX_PIXELS**0.5) + 1
    code, _, err = run(["render", "default-2d", "--size", f"{side}x{side}", "-o", str(tmp_path / "big.png")], capsys)
    assert code == 2 and err.count("\n") == 1
    assert "89,478,485" in err and "MAX_IMAGE_PIXELS" in err and "field.tif" in err and "field.zarr" in err
    assert not list(tmp_path.iterdir())


def test_png_pixels_are_the_mapped_grid_whatever_the_blocks(tmp_path, capsys):
    from PIL import Image

    for chunks in (None, "7x300"):
        out = tmp_path / f"image-{chunks}.png"
        argv = ["render", "default-2d", "--mode", "turbulence", "--size", "60x90", "-o", str(out)]
        code, _, err = run(argv + (["--chunks", chunks] if chunks else []), capsys)
        assert code != 0 if chunks else code == 0, err
        if chunks:
            assert "--chunks 300 on axis 1 must be from 1 to 90" in err
            continue
        noise = FractalNoise(stabnoise.TableNoise.default(dim=2), mode="turbulence")
        np.testing.assert_array_equal(np.asarray(Image.open(out)), to_uint16(noise.grid((60, 90)), noise.range))
    out = tmp_path / "blocks.png"
    assert run(["render", "default-2d", "--size", "60x90", "--chunks", "7x13", "-o", str(out)], capsys)[0] == 0
    noise = stabnoise.TableNoise.default(dim=2)
    np.testing.assert_array_equal(np.asarray(Image.open(out)), to_uint16(noise.grid((60, 90)), noise.range))


def test_to_uint16_works_in_pieces_and_into_a_region():
    rng = np.random.default_rng(5)
    values = rng.uniform(-2, 2, (700, 900))  # more than one piece
    reference = np.clip(np.rint((values - -2.0) * (65535 / 4.0)), 0, 65535).astype(np.uint16)
    np.testing.assert_array_equal(to_uint16(values, (-2.0, 2.0)), reference)
    np.testing.assert_array_equal(to_uint16(values.T, (-2.0, 2.0)), reference.T)
    image = np.zeros((700, 1800), dtype=np.uint16)
    to_uint16(values.astype(np.float32), (-2.0, 2.0), out=image[:, ::2])
    single = values.astype(np.float32).astype(np.float64)  # float32 values, mapped in float64
    expected = np.clip(np.rint((single - -2.0) * (65535 / 4.0)), 0, 65535).astype(np.uint16)
    np.testing.assert_array_equal(image[:, ::2], expected)
    assert not image[:, 1::2].any()


# ------------------------------------------------------------------------------- locks and failed writes
@pytest.mark.parametrize(("output", "lock"), [("f.npy", ".stabnoise.lock"), ("f.zarr", ".f.zarr.lock")])
def test_a_symlink_planted_at_the_lock_name_is_refused_and_not_followed(output, lock, tmp_path, capsys):
    target = tmp_path / "elsewhere" / "created"
    target.parent.mkdir()
    (tmp_path / lock).symlink_to(target)
    code, _, err = run(["render", "default-2d", "--size", "32x32", "-o", str(tmp_path / output)], capsys)
    assert code == 2 and err.count("\n") == 1, err
    assert f"lock file {str(tmp_path / lock)!r} is a symbolic link, which is not followed; remove it" in err
    assert not target.exists() and not list(target.parent.iterdir())
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(["elsewhere", lock])


def test_a_store_being_written_by_another_render_is_refused_and_left_alone(tmp_path, capsys):
    from stabnoise.io.files import held_lock

    out = tmp_path / "field.zarr"
    argv = ["render", "default-2d", "--size", "40x40", "-o", str(out), "--overwrite"]
    assert run(argv, capsys)[0] == 0
    before = zarr.open_array(str(out), mode="r")[...].tobytes()
    with held_lock(tmp_path / ".field.zarr.lock"):  # as another render holds it while it writes
        code, _, err = run([*argv, "--offset", "7"], capsys)
    assert code == 2 and err.count("\n") == 1, err
    assert f"output {str(out)!r} is being written by another render; try again when it has finished" in err
    array = zarr.open_array(str(out), mode="r")
    assert array[...].tobytes() == before and array.attrs["complete"] is True and array.attrs["offset"] == [0.0, 0.0]
    assert [p.name for p in tmp_path.iterdir()] == ["field.zarr"]


def _full_disk_after(monkeypatch, chunks):
    """Make the Zarr writer's file writes fail with ENOSPC once `chunks` chunks have been written."""
    import errno

    from zarr.storage import _local

    put, written = _local._put, []

    def put_until_full(path, value, *args, **kwargs):  # zarr's own arguments vary across versions
        if "c" in path.parts:
            if len(written) >= chunks:
                raise OSError(errno.ENOSPC, "No space left on device", str(path))
            written.append(path)
        return put(path, value, *args, **kwargs)

    monkeypatch.setattr(_local, "_put", put_until_full)
    return written


@pytest.fixture
def scheduler(request):
    """``threads``, or the address of a cluster of one worker with 2 threads in this process."""
    if request.param == "threads":
        yield "threads"
        return
    distributed = pytest.importorskip("distributed", reason="dask.distributed (the big extra) is not installed")
    with distributed.LocalCluster(
        n_workers=1, threads_per_worker=2, processes=False, protocol="tcp://", host="127.0.0.1", dashboard_address=":0"
    ) as cluster:
        yield cluster.scheduler_address


@pytest.mark.parametrize(
    ("existing", "scheduler"), [(False, "threads"), (True, "threads"), (False, "cluster")], indirect=["scheduler"]
)
def test_a_full_disk_during_chunk_writes_leaves_no_store(existing, scheduler, tmp_path, capsys, monkeypatch):
    out = tmp_path / "field.zarr"
    argv = [
        "render",
        "default-2d",
        "--size",
        "64x64",
        "--chunks",
        "16",
        "--scheduler",
        scheduler,
        "-o",
        str(out),
        "--overwrite",
    ]
    if existing:
        assert run(argv, capsys)[0] == 0
    written = _full_disk_after(monkeypatch, 3)
    code, _, err = run(argv, capsys)
    assert code == 2 and err.count("\n") == 1 and "No space left on device" in err, err
    assert f"the store {str(out)!r} could not be completed and was removed" in err
    assert len(written) >= 3
    assert not list(tmp_path.iterdir()), "a store that could not complete is removed (no lock file left either)"


def _finish_late(folder):
    (folder / "started").touch()
    time.sleep(0.5)
    (folder / "finished").touch()


def _fail_once_started(folder):
    while not (folder / "started").exists():
        time.sleep(0.01)
    raise OSError(28, "No space left on device")


@pytest.mark.parametrize("scheduler", ["threads", "cluster"], indirect=True)
def test_a_failed_run_raises_only_once_its_running_tasks_have_ended(scheduler, tmp_path):
    """What a writer cleans up after a failure cannot be written again by a task of the same run."""
    from stabnoise.io.schedulers import open_scheduler

    # the failing task first: its error comes back while the other one is still running
    graph = {("run", 0): (_fail_once_started, tmp_path), ("run", 1): (_finish_late, tmp_path)}
    with open_scheduler(scheduler) as where:
        if where.workers < 2:
            pytest.skip("two tasks must run at once")
        with pytest.raises(OSError, match="No space left on device"):
            list(where.results(graph, list(graph)))
        assert (tmp_path / "finished").exists()
