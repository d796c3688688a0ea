"""Big fields on a real dask.distributed cluster, and interrupted renders (a real SIGINT to a real process)."""

import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

import stabnoise
from cli_helpers import run
from stabnoise.noise import FractalNoise

pytest.importorskip("dask.array", reason="the big extra is not installed (pip install 'stabnoise[big]')")
zarr = pytest.importorskip("zarr", minversion="3", reason="zarr 3 (the big extra) is not installed")
distributed = pytest.importorskip("distributed", reason="dask.distributed (the big extra) is not installed")


@pytest.fixture(scope="module")
def cluster():
    """A LocalCluster of 2 worker processes, one thread each, on loopback only."""
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None, host="127.0.0.1"
    ) as local:
        yield local


def test_cluster_render_into_zarr_equals_the_grid_and_keeps_its_attributes(cluster, tmp_path, capsys):
    out = tmp_path / "field.zarr"
    code, stdout, err = run(
        [
            "render",
            "default-2d",
            "--mode",
            "fbm",
            "--octaves",
            "3",
            "--size",
            "256x192",
            "--offset",
            "1.5,-2",
            "--chunks",
            "64",
            "--scheduler",
            cluster.scheduler_address,
            "-o",
            str(out),
        ],
        capsys,
    )
    assert code == 0, err
    assert "in 12 chunks" in stdout
    noise = FractalNoise(stabnoise.TableNoise.default(dim=2), octaves=3)
    array = zarr.open_array(str(out), mode="r")
    assert array[...].tobytes() == noise.grid((256, 192), offset=[1.5, -2], dtype="float32").tobytes()
    attributes = dict(array.attrs)
    assert attributes["complete"] is True and attributes["mode"] == "fbm" and attributes["octaves"] == 3
    assert attributes["offset"] == [1.5, -2.0] and attributes["range"] == list(noise.range)
    assert attributes["spacing"] == [128 / 256, 128 / 192] and attributes["kind"] == "table"
    with distributed.Client(cluster.scheduler_address) as client:  # both workers took part
        assert len(client.scheduler_info()["workers"]) == 2


def test_to_dask_computes_on_the_cluster(cluster):
    noise = stabnoise.TableNoise.default(dim=3)
    field = noise.to_dask((20, 24, 16), chunks=(7, 24, 5), spacing=0.3)
    with distributed.Client(cluster.scheduler_address) as client:
        values = client.compute(field).result()
    assert values.tobytes() == noise.grid((20, 24, 16), spacing=0.3).tobytes()


def _start_render(argv, cwd):
    return subprocess.Popen(
        [sys.executable, "-m", "stabnoise.cli.main", "render", *argv],
        cwd=cwd,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


def _chunk_files(store):
    return [p for p in (store / "c").rglob("*") if p.is_file()] if (store / "c").is_dir() else []


@pytest.mark.parametrize("scheduler", ["threads", pytest.param("processes", marks=pytest.mark.slow)])
def test_interrupted_zarr_render_leaves_finished_chunks_in_a_store_marked_incomplete(scheduler, tmp_path):
    store = tmp_path / "field.zarr"
    total = 32 * 32
    process = _start_render(
        [
            "default-2d",
            "--mode",
            "fbm",
            "--size",
            "2048x2048",
            "--chunks",
            "64",
            "--scheduler",
            scheduler,
            "-o",
            str(store),
        ],
        tmp_path,
    )
    deadline = time.monotonic() + 120
    while len(_chunk_files(store)) < 3 and process.poll() is None and time.monotonic() < deadline:
        time.sleep(0.05)
    assert process.poll() is None, process.communicate()
    os.kill(process.pid, signal.SIGINT)
    _, err = process.communicate(timeout=120)
    assert process.returncode == 130, err
    written = len(_chunk_files(store))
    assert 3 <= written < total
    metadata = json.loads((store / "zarr.json").read_text())
    assert metadata["attributes"]["complete"] is False
    assert "interrupted after" in err and "marked incomplete (attribute complete: false)" in err
    assert err.count("\n") == 1, err
    array = zarr.open_array(str(store), mode="r")
    values = array[...]
    finished = np.isfinite(values)
    assert 0 < finished.mean() < 1  # unfinished chunks read as the fill value, NaN
    expected = FractalNoise(stabnoise.TableNoise.default(dim=2)).grid((2048, 2048), dtype="float32")
    assert np.array_equal(values[finished], expected[finished])


def test_interrupted_tiff_render_leaves_nothing(tmp_path):
    out = tmp_path / "field.tif"
    process = _start_render(
        ["default-2d", "--mode", "fbm", "--size", "4096x4096", "--chunks", "64", "-o", str(out)], tmp_path
    )
    deadline = time.monotonic() + 120
    while not any(p.name.startswith(".field.tif") for p in tmp_path.iterdir()) and time.monotonic() < deadline:
        time.sleep(0.05)
    time.sleep(0.5)
    assert process.poll() is None, process.communicate()
    os.kill(process.pid, signal.SIGINT)
    _, err = process.communicate(timeout=120)
    assert process.returncode == 130 and "Interrupted (SIGINT)." in err, err
    assert not list(tmp_path.iterdir())


@pytest.mark.slow
def test_concurrent_writers_of_one_store_leave_it_complete_with_exactly_one_render(tmp_path):
    """Pairs of processes replace one store at once: one writes it, the other is refused or goes after it."""
    store = tmp_path / "field.zarr"
    offsets = (0, 100)
    noise = stabnoise.TableNoise.default(dim=2)
    renders = {offset: noise.grid((256, 256), offset=offset, dtype="float32").tobytes() for offset in offsets}
    for _ in range(3):
        writers = [
            _start_render(
                [
                    "default-2d",
                    "--size",
                    "256x256",
                    "--chunks",
                    "32",
                    "--offset",
                    str(offset),
                    "--overwrite",
                    "-o",
                    str(store),
                ],
                tmp_path,
            )
            for offset in offsets
        ]
        for writer in writers:
            _, err = writer.communicate(timeout=120)
            assert writer.returncode == 0 or (
                writer.returncode == 2 and err.count("\n") == 1 and "is being written by another render" in err
            ), err
        array = zarr.open_array(str(store), mode="r")
        assert array.attrs["complete"] is True
        assert array[...].tobytes() == renders[array.attrs["offset"][0]]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["field.zarr"]
