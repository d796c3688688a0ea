"""The command line: help, output formats, one-line errors with exit status 2, and signals (status 130)."""

import json
import os
import shlex
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import stabnoise
from cli_helpers import run
from stabnoise.cli.main import COMMANDS, cli, main
from stabnoise.defaults import open_table as load_table
from stabnoise.io.tables import save_table


def run_ok(argv, capsys):
    main(argv)
    return capsys.readouterr().out


@pytest.fixture
def table_file(tmp_path, rng):
    path = tmp_path / "table.npy"
    np.save(path, rng.uniform(-1, 1, (32, 32)))
    return path


def test_version(capsys):
    assert stabnoise.__version__ in run_ok(["--version"], capsys)


def test_measure_json_matches_api(table_file, capsys):
    out = run_ok(["measure", str(table_file), "--json", "--autocorrelation", "periodic"], capsys)
    data = json.loads(out)
    assert set(data) == {"cs", "ac", "ac_kind", "bl", "band_limit", "d2", "p_value"}
    expected = stabnoise.measure(np.load(table_file), periodic=True)
    assert data == pytest.approx(expected.as_dict())


def test_measure_text(table_file, capsys):
    out = run_ok(["measure", str(table_file), "--bounds", "-2,2"], capsys)
    assert "bounds [-2, 2]" in out and "aperiodic AC" in out
    for label in ("CS", "AC", "BL", "D²", "p"):
        assert any(line.startswith(label) for line in out.splitlines())


def test_measure_reads_declared_bounds_from_npz(tmp_path, rng, capsys):
    path = tmp_path / "table.npz"
    save_table(path, rng.uniform(0, 1, 64), {"bounds": [0, 1], "seed": 3})
    assert load_table(path).metadata["seed"] == 3
    assert "bounds [0, 1]" in run_ok(["measure", str(path)], capsys)


@pytest.mark.parametrize(
    "argv_tail, message",
    [
        (["--bounds", "1,0"], "lo < hi"),
        (["--bounds", "x"], "LO,HI"),
        (["--bounds", "0,0.5"], "outside bounds"),
    ],
)
def test_measure_bad_options(table_file, argv_tail, message, capsys):
    code, out, err = run(["measure", str(table_file), *argv_tail], capsys)
    assert code == 2 and message in err and len(err.strip().splitlines()) == 1


def test_measure_bad_files(tmp_path, capsys):
    missing = tmp_path / "missing.npy"
    garbage = tmp_path / "garbage.npy"
    garbage.write_text("not a table")
    odd = tmp_path / "odd.npy"
    np.save(odd, np.zeros(5))
    text = tmp_path / "table.txt"
    text.write_text("1 2")
    cases = [(missing, "does not exist"), (garbage, "not a readable"), (odd, "even"), (text, ".npy or .npz")]
    for path, message in cases:
        code, _, err = run(["measure", str(path)], capsys)
        assert code == 2 and message in err and len(err.strip().splitlines()) == 1


def test_save_table_is_atomic_and_refuses_overwrite(tmp_path, rng):
    path = tmp_path / "t.npy"
    save_table(path, rng.uniform(-1, 1, 8))
    with pytest.raises(stabnoise.InputError, match="exists"):
        save_table(path, np.zeros(8))
    save_table(path, np.zeros(8), overwrite=True)
    assert not np.any(np.load(path)) and sorted(p.name for p in tmp_path.iterdir()) == ["t.npy"]


def test_bare_command_prints_help_with_status_2(capsys):
    code, out, err = run([], capsys)
    assert code == 2 and out.startswith("Usage: stabnoise") and not err


def test_unknown_command_is_one_line(capsys):
    code, _, err = run(["simplex"], capsys)
    assert code == 2 and "No such command" in err and err.count("\n") == 1


def test_command_list_shows_whole_summaries(capsys):
    code, out, _ = run(["--help"], capsys)
    shipped = "default-1d/2d/3d/4d (the default, isotropic preset) and separable-1d/2d/3d/4d"
    assert code == 0 and shipped in " ".join(out.split())
    for name, (summary, _) in COMMANDS.items():
        assert f"  {name}  " in out and summary in out, name  # not cut with "..."


@pytest.mark.parametrize("name", list(COMMANDS))
def test_every_help_ends_with_an_example_that_parses(name, capsys):
    code, out, _ = run([name, "--help"], capsys)
    _, example = COMMANDS[name]
    assert code == 0 and "Example:" in out and example in out
    command = cli.get_command(None, name)
    command.make_context(name, shlex.split(example)[2:])  # raises if an option or value is wrong
    if any(param.name == "table" for param in command.params):
        assert "default-1d/2d/3d/4d or separable-1d/2d/3d/4d" in " ".join(out.split())


def test_render_modes_and_export_formats_are_described(capsys):
    out = " ".join(run(["render", "--help"], capsys)[1].split())
    for mode in ("noise:", "fbm:", "turbulence:"):
        assert mode in out
    out = " ".join(run(["export", "--help"], capsys)[1].split())
    for format_ in stabnoise.EXPORT_FORMATS:
        assert f"{format_}:" in out


def _stabnoise(args, cwd, **popen):
    """Start ``python -m stabnoise.cli.main ARGS`` on this source tree."""
    source = Path(stabnoise.__file__).parents[1]
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(source), os.environ.get("PYTHONPATH", "")])}
    return subprocess.Popen(
        [sys.executable, *args], cwd=cwd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **popen
    )


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
def test_signal_stops_with_status_130_and_one_line(signum, tmp_path):
    # a run of several seconds that says on stderr when its long part starts
    process = _stabnoise(
        [
            "-m",
            "stabnoise.cli.main",
            "analyze",
            "--compare",
            "perlin",
            "--tiles",
            "64",
            "--size",
            "256",
            "--no-figures",
            "-o",
            "r",
        ],
        tmp_path,
    )
    assert process.stderr.readline().startswith("analysing perlin")
    process.send_signal(signum)
    _, err = process.communicate(timeout=120)
    assert process.returncode == 130 and err.strip().splitlines() == [f"Interrupted ({signum.name})."], err
    assert not (tmp_path / "r" / "report.json").exists()


def test_interrupt_while_commands_are_imported_is_one_line(tmp_path):
    """Ctrl-C while ``render`` is still being imported: status 130 and one line, not a traceback."""
    script = (
        "import sys\n"
        "class InterruptImport:\n"
        "    def find_spec(self, name, path=None, target=None):\n"
        "        if name == 'stabnoise.cli.render':\n"
        "            raise KeyboardInterrupt\n"
        "sys.meta_path.insert(0, InterruptImport())\n"
        "from stabnoise.cli.main import main\n"
        "main(['render', '--kind', 'perlin', '--size', '8x8', '-o', 'x.png'])\n"
    )
    process = _stabnoise(["-c", script], tmp_path)
    _, err = process.communicate(timeout=120)
    assert process.returncode == 130 and err.strip().splitlines() == ["Interrupted (SIGINT)."], err
    assert not list(tmp_path.iterdir())


def _npz(path, members):
    """Write an .npz archive of raw members (name -> array), compressed, as a crafted file would be."""
    import io
    import zipfile

    with zipfile.ZipFile(path, "w", compression=zipfile.ZIP_DEFLATED) as archive:
        for name, array in members.items():
            buffer = io.BytesIO()
            np.lib.format.write_array(buffer, np.asarray(array), allow_pickle=False)
            archive.writestr(f"{name}.npy", buffer.getvalue())
    return path


@pytest.mark.parametrize("depth", [33, 1000, 200_000])
def test_measure_refuses_deeply_nested_metadata(depth, tmp_path, capsys):
    text = '{"bounds": [-1, 1], "notes": ' + "[" * depth + "]" * depth + "}"
    path = _npz(tmp_path / "nested.npz", {"table": np.zeros((8, 8)), "metadata": np.array(text)})
    code, _, err = run(["measure", str(path)], capsys)
    assert code == 2 and err.count("\n") == 1 and f"metadata nested {depth + 1} deep; at most 32" in err, err


def test_metadata_brackets_inside_strings_do_not_count(tmp_path):
    text = '{"bounds": [-1, 1], "notes": "' + "[" * 100 + '\\" {"}'
    path = _npz(tmp_path / "strings.npz", {"table": np.zeros((8, 8)), "metadata": np.array(text)})
    assert load_table(path).metadata["notes"] == "[" * 100 + '" {'


def test_measure_refuses_an_npz_that_inflates_beyond_the_limit(tmp_path, capsys, monkeypatch):
    """A zip bomb: 64 MiB of zeros in about 64 KiB, refused from the zip directory before decompressing."""
    from stabnoise.io import tables

    monkeypatch.setattr(tables, "MAX_TABLE_BYTES", 2**20)
    path = _npz(tmp_path / "bomb.npz", {"table": np.zeros((2048, 4096))})
    assert path.stat().st_size < 2**18
    inflated = []
    monkeypatch.setattr(tables.np.lib.npyio.NpzFile, "__getitem__", lambda self, key: inflated.append(key))
    code, _, err = run(["measure", str(path)], capsys)
    assert code == 2 and err.count("\n") == 1 and not inflated
    assert "shape (2048, 4096) and dtype float64 (67,108,864 bytes); at most 1,048,576 bytes" in err


def test_an_array_smaller_than_its_header_says_is_refused(tmp_path, capsys):
    import io

    buffer = io.BytesIO()
    np.lib.format.write_array(buffer, np.zeros(8))
    lying = buffer.getvalue().replace(b"(8,)", b"(10000000000,)".ljust(4))  # header says 80 GB, data is 64 bytes
    path = tmp_path / "lying.npy"
    path.write_bytes(lying)
    code, _, err = run(["measure", str(path)], capsys)
    assert code == 2 and err.count("\n") == 1 and "bytes are allowed" in err, err
    path.write_bytes(buffer.getvalue().replace(b"(8,)", b"(9,)"))
    code, _, err = run(["measure", str(path)], capsys)
    assert code == 2 and err.count("\n") == 1 and "damaged or crafted" in err, err


@pytest.mark.parametrize(
    "argv",
    [
        ["export", "default-2d", "--format", "glsl", "-o", "noise.glsl"],
        ["stabilize", "--shape", "8,8", "--max-iter", "2", "-q", "-o", "t.npz"],
        ["render", "--kind", "perlin", "--size", "8x8", "-o", "n.npy"],
    ],
)
def test_a_full_disk_is_one_line_and_leaves_nothing(argv, tmp_path, capsys, monkeypatch):
    """ENOSPC on the first data written: the export's group (shader, texture, sidecar) and single files alike."""
    import builtins
    import errno
    import io

    real_open = builtins.open

    def full_disk(file, mode="r", *args, **kwargs):
        stream = real_open(file, mode, *args, **kwargs)
        if "w" in mode and ".stabnoise-tmp-" in Path(file).name:
            stream.close()
            raise OSError(errno.ENOSPC, "No space left on device", str(file))
        return stream

    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(builtins, "open", full_disk)
    monkeypatch.setattr(io, "open", full_disk)  # zipfile's (an .npz table)
    code, _, err = run(argv, capsys)
    monkeypatch.undo()
    assert code == 2 and err.count("\n") == 1 and "the disk is full" in err and "were removed" in err, err
    assert "Errno" not in err and list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    "error",
    [
        RecursionError("maximum recursion depth exceeded"),
        OverflowError("(34, 'x')"),
        TypeError("bad operand"),
        KeyError("k"),
        ZeroDivisionError("division by zero"),
    ],
)
def test_an_unforeseen_error_is_one_line_with_status_1(error, table_file, capsys, monkeypatch):
    """No exception a check did not foresee escapes as a traceback; the line names it for a report."""
    from stabnoise.cli import measure

    def fail(*args, **kwargs):
        raise error

    monkeypatch.setattr(measure, "measure", fail)
    code, out, err = run(["measure", str(table_file)], capsys)
    assert code == 1 and err.count("\n") == 1 and "Traceback" not in err
    assert err.startswith(f"Error: unexpected {type(error).__name__} (") and "please report" in err


def test_the_entry_point_loads_nothing_heavy_before_its_signal_handlers():
    """``import stabnoise.cli.main`` (the console script's first line) loads neither click nor numpy."""
    code = "import sys, stabnoise.cli.main; print(sorted({'click', 'numpy', 'scipy'} & set(sys.modules)))"
    source = Path(stabnoise.__file__).parents[1]
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(source), os.environ.get("PYTHONPATH", "")])}
    assert (
        subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True).stdout.strip()
        == "[]"
    )


def test_render_help_lists_every_registered_kind_and_mode(capsys):
    """--kind and --mode help come from the noise-kind registry: every kind and mode, with what it is."""
    from stabnoise.noise.registry import MODES

    code, out, _ = run(["render", "--help"], capsys)
    words = set(out.replace("(", " ").replace(")", " ").split())
    helps = {
        param.name: (param.help, param.type.choices)
        for param in cli.get_command(None, "render").params
        if param.name in ("kind", "mode")
    }
    for name, kind in stabnoise.noise.KINDS.items():
        assert f"{name}: {kind.description}" in helps["kind"][0] and name in helps["kind"][1], name
        for option in kind.options:
            assert f"--{option.replace('_', '-')}" in helps["kind"][0]
    for name, mode in MODES.items():
        assert f"{name}: {mode.description}" in helps["mode"][0] and name in helps["mode"][1], name
    for name in ("noise", "cellular"):
        assert f"{name}: " in helps["mode"][0]
    assert code == 0 and {"value:", "wavelet:", "perlin:", "fbm:", "warp:", "cellular:"} <= words


def test_make_noise_is_the_deprecated_spelling_of_builtin_noise():
    with pytest.warns(DeprecationWarning, match="builtin_noise"):
        old = stabnoise.make_noise("value", dim=2, rng=3)
    points = np.random.default_rng(0).uniform(0, 8, (16, 2))
    np.testing.assert_array_equal(old(points), stabnoise.builtin_noise("value", dim=2, rng=3)(points))


@pytest.mark.parametrize("command", ["measure", "analyze"])
def test_periodic_flag_is_the_deprecated_spelling_of_autocorrelation(command, table_file, tmp_path, capsys):
    """--periodic/--aperiodic still work through 0.2.x, with one note on stderr once the command succeeds."""
    if command == "measure":
        argv = ["measure", str(table_file), "--json"]
    else:
        argv = ["analyze", "default-1d", "--no-figures", "--seeds", "1", "-o", str(tmp_path / "r")]
    code, new, err = run([*argv, "--autocorrelation", "aperiodic"], capsys)
    assert code == 0 and not err, err
    code, old, err = run([*argv, "--aperiodic", *(["--overwrite"] if command == "analyze" else [])], capsys)
    assert code == 0 and err.endswith(
        "note: --periodic/--aperiodic is deprecated and will be removed after 0.2.x; "
        "use --autocorrelation periodic|aperiodic\n"
    ), err
    if command == "measure":
        assert json.loads(old) == json.loads(new) and json.loads(new)["ac_kind"] == "aperiodic"
    code, _, err = run([*argv, "--aperiodic", "--autocorrelation", "periodic"], capsys)
    assert code == 2 and err.count("\n") == 1 and "give either --autocorrelation or --periodic" in err
