"""The README's Python example runs as printed (slow: it stabilizes, draws Fig. 4 and compares noises)."""

import re
from pathlib import Path

import pytest

README = Path(__file__).resolve().parents[1] / "README.md"


@pytest.mark.slow
def test_readme_python_example_runs(tmp_path, monkeypatch):
    blocks = re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)
    assert blocks, "the README has no Python example"
    monkeypatch.chdir(tmp_path)  # the example writes fig4.png and noise.* into the working folder
    for block in blocks:
        exec(compile(block, str(README), "exec"), {})
    assert {"fig4.png", "noise.glsl", "noise.glsl.json", "noise.glsl.raw"} <= {p.name for p in tmp_path.iterdir()}
