"""``stabnoise demo``: every file it promises, a README pointing at them, no silent overwrite."""

import sys

import numpy as np
import pytest
from PIL import Image

from cli_helpers import run
from stabnoise import InputError
from stabnoise.cli.demo import FILES
from stabnoise.cli.main import main


def test_demo_writes_everything(tmp_path, capsys):
    folder = tmp_path / "demo"
    main(["demo", "--output-dir", str(folder)])
    out = capsys.readouterr().out
    assert "paper before" in out and "after/before" in out
    for name in FILES:
        assert (folder / name).stat().st_size > 0, name
        assert f"({name})" in (folder / "README.md").read_text()
    for name in ("noise-plain.png", "noise-stabilized.png", "fbm-plain.png", "fbm-stabilized.png"):
        header = (folder / name).read_bytes()[:26]
        assert header[24] == 16 and header[25] == 0, "not a 16-bit grayscale PNG"
        image = np.array(Image.open(folder / name))  # Pillow before 10 reads it as 32-bit integers
        assert image.shape == (512, 512) and image.std() > 1000
    with pytest.raises(SystemExit) as stop:
        main(["demo", "--output-dir", str(folder)])
    assert stop.value.code == 2 and "--overwrite" in capsys.readouterr().err


def test_without_matplotlib_demo_refuses_before_writing(tmp_path, capsys, monkeypatch):
    from stabnoise.cli import demo

    folder = tmp_path / "demo"
    monkeypatch.setitem(sys.modules, "matplotlib", None)  # import matplotlib now raises ImportError
    code, _, err = run(["demo", "--output-dir", str(folder)], capsys)
    assert code == 2 and err.count("\n") == 1
    assert 'pip install "stabnoise[plot]"' in err and "--no-figures" in err
    assert not folder.exists()

    # --no-figures gets past the check without matplotlib (stopped at the stabilization to stay fast)
    def stop(*args, **kwargs):
        raise InputError("reached the stabilization")

    monkeypatch.setattr(demo, "stabilize", stop)
    code, _, err = run(["demo", "--output-dir", str(folder), "--no-figures"], capsys)
    assert code == 2 and "reached the stabilization" in err


@pytest.fixture
def quick_demo(monkeypatch):
    """The demo with a two-iteration stabilization and no Table 1 runs (its files are the same set)."""
    from stabnoise.cli import demo

    real = demo.stabilize
    monkeypatch.setattr(demo, "stabilize", lambda table, **options: real(table, max_iter=2, **options))
    monkeypatch.setattr(demo, "_table1_lines", lambda: [])
    return demo


def test_a_full_disk_leaves_none_of_the_demo_files(tmp_path, capsys, monkeypatch, quick_demo):
    """ENOSPC while the third image is written: no file under a final name, no temporary, one line."""
    import errno

    written = []

    def full_disk(path, image, text):
        written.append(path)
        if len(written) == 3:
            raise OSError(errno.ENOSPC, "No space left on device", str(path))

    monkeypatch.setattr(quick_demo, "save_png16", full_disk)
    folder = tmp_path / "demo"
    code, _, err = run(["demo", "--output-dir", str(folder), "--no-figures"], capsys)
    lines = err.strip().splitlines()
    assert code == 2 and len(lines) == 1, err
    assert "disk is full" in lines[0] and "noise-stabilized.png" in lines[0]
    assert "temporary files were removed" in lines[0]
    assert "Traceback" not in err and "Errno" not in err
    assert list(folder.iterdir()) == []


def test_the_demo_files_appear_together(tmp_path, capsys, quick_demo):
    folder = tmp_path / "demo"
    code, _, _ = run(["demo", "--output-dir", str(folder), "--no-figures"], capsys)
    expected = {name for name in FILES if name != "figure4.png"} | {"README.md"}
    assert code == 0 and {p.name for p in folder.iterdir()} == expected
