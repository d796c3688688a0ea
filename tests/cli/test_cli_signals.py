"""SIGINT and SIGTERM at any moment of a command's start: one line naming the signal, status 130, no traceback."""

import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

import stabnoise

#: Moments after the start of the process (seconds) at which the signal is sent: while the interpreter
#: starts, while the entry point, click, numpy and the command load, and once the render runs.
MOMENTS = (0.0, 0.02, 0.05, 0.1, 0.2, 0.35, 0.6, 1.0)


def _start(tmp_path, **popen):
    source = Path(stabnoise.__file__).parents[1]
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(source), os.environ.get("PYTHONPATH", "")])}
    # the console script's own two lines (pip's wrapper), on a render that takes a few seconds
    script = "import sys\nfrom stabnoise.cli.main import main\nsys.exit(main())\n"
    argv = ["render", "--kind", "perlin", "--mode", "fbm", "--octaves", "8", "--size", "1500x1500", "-o", "x.npy"]
    return subprocess.Popen(
        [sys.executable, "-c", script, *argv],
        cwd=tmp_path,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        **popen,
    )


@pytest.mark.slow
@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
@pytest.mark.parametrize("moment", MOMENTS)
def test_a_signal_during_start_up_is_one_line_with_its_name(signum, moment, tmp_path):
    process = _start(tmp_path)
    time.sleep(moment)
    process.send_signal(signum)
    _, err = process.communicate(timeout=120)
    if "Traceback" in err and not _package_frames(err):
        # the signal came before the first line of the package ran (while the interpreter started, site's
        # .pth files, or the import system looked for the package): Python's own KeyboardInterrupt, with no
        # frame of the package in it; it ends the process with the signal's status (or 1)
        assert err.rstrip().endswith("KeyboardInterrupt") and process.returncode in (-signum, 1), err
    elif process.returncode == -signum:
        # the signal came before the interpreter had handlers: the system's default action ended it
        assert err == ""
    else:
        assert process.returncode == 130 and err.strip().splitlines() == [f"Interrupted ({signum.name})."], err
    assert not list(tmp_path.iterdir())


def _package_frames(err: str) -> list[str]:
    """The files of the package that a traceback passes through."""
    return [path for path in re.findall(r'File "([^"]+)"', err) if f"{os.sep}stabnoise{os.sep}" in path]


def _block_stopping_signals():
    signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT, signal.SIGTERM})


@pytest.mark.skipif(not hasattr(signal, "pthread_sigmask"), reason="POSIX signal masks")
@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
@pytest.mark.parametrize("moment", MOMENTS[:5])
def test_a_signal_sent_before_the_handlers_is_reported_once_they_are_in(signum, moment, tmp_path):
    """Started with the signals blocked, the process holds a signal sent at any moment until its handlers are in.

    Whatever the moment (before the interpreter starts, during its imports or during the render), the
    result is the same line: the handlers are the first thing the entry point installs.
    """
    process = _start(tmp_path, preexec_fn=_block_stopping_signals)
    time.sleep(moment)
    process.send_signal(signum)
    _, err = process.communicate(timeout=120)
    assert process.returncode == 130 and err.strip().splitlines() == [f"Interrupted ({signum.name})."], err
    assert not list(tmp_path.iterdir())
