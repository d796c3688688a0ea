"""The README and the documentation's pages run as printed: every command they give, read from the pages themselves.

The README's Python example runs here too; the pages' Python examples are doctests, run by the
documentation build (``python3 -m sphinx -b doctest docs ...``). The commands are those of the shell
blocks (fenced blocks without a language, or ``sh``; not MyST's directives such as ``{doctest}``) and
the inline code spans that give a whole command to run (``stabnoise COMMAND ...`` with no placeholder
such as ``TABLE`` or ``[--seed S]``, ``python benchmarks/...``). Each page's run in the order the page
gives them, all in one temporary folder per page, so that a command may use what an earlier one of its
page made:

- ``stabnoise ...``: the command line's entry point, in this process; it must exit 0;
- ``python benchmarks/X.py``, ``python scripts/X.py`` (too long to run): the file exists and ``--help``
  works;
- a ``dask`` line ending in ``&`` (a scheduler, workers) starts in the background and is waited for
  until it says it is ready (it runs until the last command has); a file written from a here-document
  (``cat > marks.csv <<'EOF'``) runs in ``bash``;
- ``pip install ...`` and ``python3 -m ...`` (the test runner, a web server, the packager) are not run.

A command of another kind fails the test, so that a new one is run deliberately. Commands that take
seconds (stabilizations, analyses, the demo, renders beyond ``QUICK_SAMPLES`` samples) run only in the
slow test; the default test runs the others, except those that read a file only a slow command makes.
"""

from __future__ import annotations

import contextlib
import dataclasses
import glob
import math
import os
import re
import shlex
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest

import _tools
from cli_helpers import run
from stabnoise.cli.main import COMMANDS

ROOT = _tools.ROOT
README = ROOT / "README.md"
#: The pages whose commands run: the README and the documentation's user guide and results pages
#: (those of the benchmarks' outputs only include them).
PAGES = (README, *sorted((ROOT / "docs" / "guide").glob("*.md")), *sorted((ROOT / "docs" / "results").glob("*.md")))
#: Fence languages of the blocks that hold shell commands.
SHELL_FENCES = ("", "sh")
#: The subcommands, as the pages give them.
SUBCOMMANDS = tuple(COMMANDS)
#: Subcommands that take seconds whatever their options.
SLOW_SUBCOMMANDS = ("stabilize", "analyze", "demo")
#: A render of at most this many samples (``--size``, default 1024x1024) is quick.
QUICK_SAMPLES = 2**20
_ASSIGNMENT = re.compile(r"\w+=")  # an environment variable set for one command
_FENCE = re.compile(r"^( *)```(\w*|\{[\w-]+\})\n(.*?)^\1```", re.S | re.M)  # a language, or a MyST directive
_PLACEHOLDER = re.compile(r"\[|\||…|(?<![\w-])[A-Z][A-Z0-9_]*(\.\w+)?(?![\w-])")
_INLINE_COMMAND = re.compile(rf"(stabnoise ({'|'.join(SUBCOMMANDS)}) \S.*|python3? (benchmarks|scripts)/\S+\.py.*)")


@dataclasses.dataclass(frozen=True)
class Command:
    """One command of a page: its text as printed (``line`` is its line on ``page``) and how to run it."""

    text: str
    line: int
    kind: str  # "stabnoise", "script", "background", "bash" or "skip"
    page: str = "README.md"  # where it is printed, from the repository's root

    @property
    def words(self) -> list[str]:
        """The words, as the shell splits them (without a trailing comment)."""
        return shlex.split(self.text, comments=True)

    @property
    def environment(self) -> dict[str, str]:
        """The ``NAME=value`` words before the program."""
        return dict(word.split("=", 1) for word in self.words[: self._program_index()])

    @property
    def argv(self) -> list[str]:
        """The program's arguments (without the program)."""
        return self.words[self._program_index() + 1 :]

    def _program_index(self) -> int:
        return next(k for k, word in enumerate(self.words) if not _ASSIGNMENT.match(word))

    def outputs(self) -> list[str]:
        """The files and folders a ``stabnoise`` command writes (``-o``, ``--output-dir``; the demo: demo)."""
        argv = self.argv
        named = [argv[k + 1] for k, word in enumerate(argv[:-1]) if word in ("-o", "--output", "--output-dir")]
        return named or (["demo"] if argv[:1] == ["demo"] else [])

    def is_slow(self) -> bool:
        """Whether the command takes seconds (see the module docstring)."""
        if self.kind != "stabnoise":
            return self.kind in ("script", "background")  # a Python start each, and services with what they serve
        argv = self.argv
        if argv[0] in SLOW_SUBCOMMANDS:
            return True
        size = argv[argv.index("--size") + 1] if "--size" in argv else "1024x1024"
        return argv[0] == "render" and math.prod(map(int, size.split("x"))) > QUICK_SAMPLES


def _kind(text: str) -> str:
    words = shlex.split(text, comments=True)
    program = [word for word in words if not _ASSIGNMENT.match(word)]
    if text.rstrip().endswith("&") and program[0] == "dask":
        return "background"
    if re.match(r"cat > [\w.-]+ <<\s*'?\w+'?\n", text):
        return "bash"
    if program[0] == "stabnoise":
        return "stabnoise"
    if program[0] in ("python", "python3") and re.match(r"(benchmarks|scripts)/", program[1]):
        return "script"
    if program[0] == "pip" or program[:2] in (["python", "-m"], ["python3", "-m"]):
        return "skip"
    raise AssertionError(f"no rule to run {text!r}; add one to {Path(__file__).name}")


def _block_commands(block: str, first_line: int, page: str) -> list[Command]:
    """The commands of a shell block: lines (joined at a trailing backslash, here-documents whole), split at &&."""
    commands, lines, k = [], block.splitlines(), 0
    while k < len(lines):
        start, text = k, lines[k]
        while text.endswith("\\") and k + 1 < len(lines):
            k += 1
            text = text[:-1] + " " + lines[k].strip()
        heredoc = re.search(r"<<\s*'?(\w+)'?", text)
        if heredoc:
            end = lines.index(heredoc[1], k + 1)
            text, k = "\n".join([text, *lines[k + 1 : end + 1]]), end
        k += 1
        if not text.strip() or text.lstrip().startswith("#"):
            continue
        text = text if heredoc else re.sub(r"\s+#\s.*", "", text)  # a trailing comment
        parts = [text] if heredoc else [part.strip() for part in re.split(r"\s&&\s", text)]
        commands += [Command(part, first_line + start, _kind(part), page) for part in parts]
    return commands


def _page_name(path: Path) -> str:
    return str(path.relative_to(ROOT))


def readme_commands(text: str | None = None, page: Path = README) -> list[Command]:
    """Every command a page gives (the README's by default), in its order: its shell blocks', its inline code's."""
    text = page.read_text() if text is None else text
    name, found = _page_name(page), []
    for fence in _FENCE.finditer(text):
        if fence[2] in SHELL_FENCES:
            first_line = text.count("\n", 0, fence.start(3)) + 1
            found += [(fence.start(), c) for c in _block_commands(fence[3], first_line, name)]
    prose = _FENCE.sub(lambda fence: " " * len(fence[0]), text)
    for span in re.finditer(r"`([^`\n]+(?:\n[^`\n]+)?)`", prose):
        command = " ".join(span[1].split())
        if _INLINE_COMMAND.fullmatch(command) and not _PLACEHOLDER.search(command):
            line = text.count("\n", 0, span.start()) + 1
            found.append((span.start(), Command(command, line, _kind(command), name)))
    return [command for _, command in sorted(found, key=lambda item: item[0])]


def _script_paths(command: Command) -> list[Path]:
    pattern = command.argv[0]
    paths = [Path(p) for p in sorted(glob.glob(str(ROOT / pattern)))]
    assert paths, f"{command.page} line {command.line}: {pattern} does not exist"
    return paths


def _run_commands(commands, folder, capsys, monkeypatch):
    """Run `commands` in `folder` in order; the failures, one line each (page and line, command, why)."""
    monkeypatch.chdir(folder)
    failures, services, checked = [], [], set()
    try:
        for command in commands:
            if command.kind == "stabnoise":
                with monkeypatch.context() as patch:
                    for name, value in command.environment.items():
                        patch.setenv(name, value)
                    code, out, err = run(command.argv, capsys)
                if code != 0:
                    failures.append(
                        f"{command.page} line {command.line}: {command.text!r} exited {code}: {err.strip()[-500:]}"
                    )
            elif command.kind == "script":
                for path in set(_script_paths(command)) - checked:
                    checked.add(path)
                    done = subprocess.run(
                        [sys.executable, str(path), "--help"], capture_output=True, text=True, timeout=300, check=False
                    )
                    if done.returncode != 0 or not done.stdout.startswith("usage:"):
                        failures.append(
                            f"{command.page} line {command.line}: {path.name} --help exited "
                            f"{done.returncode}: {(done.stdout + done.stderr).strip()[-500:]}"
                        )
            elif command.kind == "background":
                services.append(_start_service(command))
            elif command.kind == "bash":
                done = subprocess.run(["bash", "-c", command.text], capture_output=True, text=True, check=False)
                if done.returncode != 0:
                    failures.append(
                        f"{command.page} line {command.line}: {command.text.splitlines()[0]!r}: {done.stderr.strip()}"
                    )
    finally:
        for service in services:
            with contextlib.suppress(ProcessLookupError):
                os.killpg(service.pid, signal.SIGTERM)
            try:
                service.wait(timeout=30)
            except subprocess.TimeoutExpired:
                os.killpg(service.pid, signal.SIGKILL)
                service.wait()
    return failures


def _start_service(command: Command, timeout: float = 120.0) -> subprocess.Popen:
    """Start a ``dask`` service in the background and wait until it says it is ready, as its user would.

    A scheduler is ready when it prints where it listens, workers when each has registered with it.
    """
    log = tempfile.TemporaryFile()
    service = subprocess.Popen(
        ["bash", "-c", command.text.rstrip().rstrip("&")], stdout=log, stderr=log, start_new_session=True
    )
    argv = command.argv
    ready, count = (
        ("Scheduler at:", 1)
        if argv[0] == "scheduler"
        else ("Registered to:", int(argv[argv.index("--nworkers") + 1]) if "--nworkers" in argv else 1)
    )
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline and service.poll() is None:
        log.seek(0)
        if log.read().decode(errors="replace").count(ready) >= count:
            return service
        time.sleep(0.2)
    log.seek(0)
    raise AssertionError(
        f"{command.page} line {command.line}: {command.text!r} did not get ready: {log.read()[-500:]!r}"
    )


def quick_commands(commands: list[Command]) -> list[Command]:
    """The commands that are not slow and read nothing only a slow command makes."""
    made_slowly = {name for c in commands if c.kind == "stabnoise" and c.is_slow() for name in c.outputs()}
    return [c for c in commands if not c.is_slow() and not (made_slowly & set(c.words))]


def page_commands() -> list[Command]:
    """The commands of every page of :data:`PAGES`, page by page, each page's in its order."""
    return [command for page in PAGES for command in readme_commands(page=page)]


def test_readme_commands_are_found_with_their_kinds():
    """The parser sees the pages' blocks and inline commands, and none of the synopses in their tables."""
    commands = page_commands()
    texts = [command.text for command in commands]
    assert "stabnoise export default-2d --format glsl -o noise.glsl" in texts  # a block, after its comment
    assert "stabnoise demo" in texts and 'pip install ".[plot]"' in texts  # a block's && chain
    assert any(text.startswith("stabnoise render default-2d --mode cellular") for text in texts)  # inline, 2 lines
    assert not any("TABLE" in c.text or "[" in c.text for c in commands if c.kind == "stabnoise")  # nor synopses
    kinds = {command.kind for command in commands}
    assert {"stabnoise", "script", "skip"} <= kinds
    assert quick_commands(commands), "no quick command to run in the default test"
    assert {command.page for command in commands} >= {"README.md", "docs/guide/exports.md"}


def test_synthetic_readme_is_parsed_into_its_commands():
    text = "\n".join(
        [
            "Run `stabnoise measure default-2d --json`, not `stabnoise render TABLE -o x.png`.",
            "",
            "```sh",
            "# a comment",
            "stabnoise render default-2d \\",
            "  --size 8x8 -o a.png   # the same",
            "cat > marks.csv <<'EOF'",
            "x,value",
            "EOF",
            "dask scheduler --port 1 &",
            "pip install x && stabnoise export a.npy -o b.h",
            "```",
            "",
            "```python",
            "stabnoise render x -o python.png",
            "```",
        ]
    )
    commands = readme_commands(text)
    assert [(c.kind, c.line) for c in commands] == [
        ("stabnoise", 1),
        ("stabnoise", 5),
        ("bash", 7),
        ("background", 10),
        ("skip", 11),
        ("stabnoise", 11),
    ]
    assert commands[1].argv == ["render", "default-2d", "--size", "8x8", "-o", "a.png"]
    assert commands[2].text == "cat > marks.csv <<'EOF'\nx,value\nEOF"
    with pytest.raises(AssertionError, match="no rule to run 'cargo build'"):
        readme_commands("```\ncargo build\n```\n")


_LINK = re.compile(r"\]\(([^)\s]+)\)")


def _anchor(heading: str) -> str:
    """The anchor a Markdown renderer gives a heading (GitHub's and MyST's rule: lower case, words by hyphens)."""
    return re.sub(r"[^\w\- ]", "", heading.strip().lower()).replace(" ", "-")


@pytest.mark.parametrize("page", PAGES, ids=_page_name)
def test_page_links_resolve(page):
    """Every relative link of a page names a file that exists, and every #anchor a heading of its target."""
    broken = []
    for target in _LINK.findall(_FENCE.sub("", page.read_text())):
        if re.match(r"\w+://", target):
            continue
        path, _, anchor = target.partition("#")
        linked = (page.parent / path).resolve() if path else page
        if not linked.exists():
            broken.append(target)
        elif anchor and linked.suffix == ".md":
            headings = re.findall(r"^#+ (.+)$", _FENCE.sub("", linked.read_text()), flags=re.M)
            if anchor not in {_anchor(heading) for heading in headings}:
                broken.append(target)
    assert not broken, f"{_page_name(page)}: broken links {broken}"


@pytest.mark.parametrize("page", PAGES, ids=_page_name)
def test_readme_quick_commands_run_as_printed(page, tmp_path, capsys, monkeypatch):
    failures = _run_commands(quick_commands(readme_commands(page=page)), tmp_path, capsys, monkeypatch)
    assert not failures, "\n".join(failures)


@pytest.mark.slow
@pytest.mark.parametrize("page", PAGES, ids=_page_name)
def test_readme_commands_all_run_as_printed(page, tmp_path, capsys, monkeypatch):
    """Every command of a page, in its order (minutes: stabilizations, a 3D one among them, and big fields)."""
    try:
        failures = _run_commands(readme_commands(page=page), tmp_path, capsys, monkeypatch)
    finally:
        shutil.rmtree(tmp_path, ignore_errors=True)  # gigabytes of big fields, which pytest would keep
    assert not failures, "\n".join(failures)


@pytest.mark.slow
def test_readme_python_example_runs(tmp_path, monkeypatch):
    """The README's Python blocks run as printed (they stabilize, make noise and export it)."""
    blocks = re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)
    assert blocks, "the README has no Python example"
    monkeypatch.chdir(tmp_path)  # the example writes noise.* into the working folder
    for block in blocks:
        exec(compile(block, str(README), "exec"), {})
    assert {"noise.glsl", "noise.glsl.json", "noise.glsl.raw"} <= {p.name for p in tmp_path.iterdir()}


GLSLANG = _tools.path("glslang")


@_tools.needs("glslang")
def test_readme_hlsl_snippet_compiles_with_the_file_its_command_writes(tmp_path, capsys, monkeypatch):
    """Each ``hlsl`` block of the pages compiles as a pixel shader (glslang's HLSL front end) with its include.

    The include is made by the command of the block's page that writes it; the block's declarations stay global and
    its statements go into the entry point, at a point ``p`` of the texture's dimension.
    """
    blocks = [
        (page, block) for page in PAGES for block in re.findall(r"^```hlsl\n(.*?)^```", page.read_text(), re.S | re.M)
    ]
    assert blocks, "the pages have no HLSL example"
    for k, (page, block) in enumerate(blocks):
        included = re.findall(r'#include "(.+?)"', block)
        makers = [c for c in readme_commands(page=page) if c.kind == "stabnoise" and set(included) & set(c.outputs())]
        assert makers, f"no command of {_page_name(page)} writes {included}"
        folder = tmp_path / str(k)
        folder.mkdir()
        assert not _run_commands(makers, folder, capsys, monkeypatch)
        lines = block.splitlines()
        declarations = [line for line in lines if line.startswith("#") or re.fullmatch(r"[\w<>]+ \w+;", line)]
        statements = [line for line in lines if line not in declarations]
        point = "float3" if "Texture3D" in block else "float2"
        (folder / "shader.hlsl").write_text(
            "\n".join(
                [
                    *declarations,
                    "float4 main(float4 position : SV_Position) : SV_Target",
                    "{",
                    f"    {point} p = position.{'xyz' if point == 'float3' else 'xy'};",
                    *statements,
                    "    return float4(0.0, 0.0, 0.0, 1.0);",
                    "}",
                    "",
                ]
            )
        )
        done = subprocess.run(
            [
                GLSLANG,
                "-D",
                "-V",
                "-S",
                "frag",
                "-e",
                "main",
                "--auto-map-bindings",
                "-o",
                str(folder / "shader.spv"),
                str(folder / "shader.hlsl"),
            ],
            capture_output=True,
            text=True,
            check=False,
        )
        assert done.returncode == 0, done.stdout + done.stderr
