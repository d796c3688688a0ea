"""The package's shape: data flows one way (no import cycle) and every public name has one home."""

import ast
import importlib
import inspect
import os
import pathlib
import subprocess
import sys

import pytest

import stabnoise

PACKAGE = pathlib.Path(stabnoise.__file__).parent


def _module_name(path: pathlib.Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _modules() -> dict:
    """Python modules of the package by dotted name (compiled extensions included, by their C source)."""
    modules = {_module_name(path): path for path in sorted(PACKAGE.rglob("*.py"))}
    return modules | {_module_name(path.with_suffix(".py")): path for path in PACKAGE.rglob("*.c")}


def _imports(name: str, path: pathlib.Path, modules) -> set:
    """Modules of the package that `name` imports anywhere in its file (inside functions too)."""
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                parts = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join(parts + ([node.module] if node.module else []))
            else:
                base = node.module or ""
            for alias in node.names:  # `from . import x` imports the module x when there is one
                found.add(f"{base}.{alias.name}" if f"{base}.{alias.name}" in modules else base)
        elif isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
    return {target for target in found if target in modules and target != name and target not in _extensions()}


def _extensions() -> set:
    """Compiled modules (their C sources are in the tree): leaves of the import graph."""
    return {_module_name(path.with_suffix(".py")) for path in PACKAGE.rglob("*.c")}


def test_no_import_cycle():
    """The modules form a directed acyclic graph: data flows one way."""
    modules = _modules()
    graph = {name: _imports(name, path, modules) for name, path in modules.items() if path.suffix == ".py"}
    state = {}

    def visit(node, trail):
        state[node] = "open"
        for target in sorted(graph.get(node, ())):
            if state.get(target) == "open":
                pytest.fail("import cycle: " + " -> ".join(trail + [node, target]))
            if target not in state:
                visit(target, trail + [node])
        state[node] = "done"

    for name in sorted(graph):
        if name not in state:
            visit(name, [])


def test_each_public_name_is_defined_in_one_module():
    """Every name a module lists in ``__all__`` is defined (not just imported) in exactly one module."""
    homes = {}
    for name, path in _modules().items():
        if path.suffix != ".py":
            continue
        tree = ast.parse(path.read_text(encoding="utf-8"))
        defined = set()
        for node in tree.body:
            if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
                defined.add(node.name)
            elif isinstance(node, (ast.Assign, ast.AnnAssign)):
                targets = node.targets if isinstance(node, ast.Assign) else [node.target]
                defined.update(t.id for t in targets if isinstance(t, ast.Name))
        module = importlib.import_module(name)
        for public in getattr(module, "__all__", ()):
            assert hasattr(module, public), f"{name}.__all__ lists {public!r}, which it does not have"
            if public in defined:
                homes.setdefault(public, []).append(name)
    twice = {public: where for public, where in homes.items() if len(where) > 1 and public != "__all__"}
    assert not twice, f"public names defined in more than one module: {twice}"


def test_top_level_exports_what_users_call():
    """The top-level namespace holds the user's API, not optimizer plumbing."""
    plumbing = {
        "autocorrelation_jvp",
        "autocorrelation_vjp",
        "lag_products",
        "soft_bucket_counts",
        "Objective",
        "least_squares_problem",
    }
    assert not plumbing & set(stabnoise.__all__)
    for name in stabnoise.__all__:
        assert hasattr(stabnoise, name)


def test_top_level_names_survive_importing_every_module():
    """A submodule import binds its name on the package; none may shadow a public function (stabilize)."""
    for name, path in _modules().items():
        if path.suffix == ".py":
            importlib.import_module(name)
    for name in stabnoise.__all__:
        assert not inspect.ismodule(getattr(stabnoise, name)), name
    assert callable(stabnoise.stabilize)


def test_public_names_are_declared_once_in_the_stub():
    """``__all__``, ``dir()`` and the lazy loading all come from ``__init__.pyi``, its only declaration."""
    stub = ast.parse((PACKAGE / "__init__.pyi").read_text(encoding="utf-8"))
    declared = {
        alias.asname or alias.name for node in stub.body if isinstance(node, ast.ImportFrom) for alias in node.names
    }
    subpackages = {name for name in declared if f"stabnoise.{name}" in _modules()}
    assert subpackages and set(stabnoise.__all__) == declared - subpackages
    assert set(dir(stabnoise)) == declared
    assert sorted(stabnoise.__all__) == stabnoise.__all__


def test_importing_the_package_loads_nothing_heavy():
    """The public names load on first use: ``import stabnoise`` (and the command line's start) loads no numpy."""
    code = "import sys, stabnoise; print(sorted(m for m in ('numpy', 'scipy', 'click') if m in sys.modules))"
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(PACKAGE.parent), os.environ.get("PYTHONPATH", "")])}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, env=env).stdout
    assert out.strip() == "[]"


# ------------------------------------------------------------------------------------------ sizes and names
# A module holds one job and a function one step: past these sizes a reader loses the thread.

MAX_MODULE_LINES = 600
MAX_FUNCTION_LINES = 80


def _python_modules() -> dict:
    """The package's Python modules by dotted name (compiled extensions left out)."""
    return {name: path for name, path in _modules().items() if path.suffix == ".py"}


def test_no_module_over_the_size_limit():
    """Every Python module of the package has at most ``MAX_MODULE_LINES`` lines."""
    sizes = {name: len(path.read_text(encoding="utf-8").splitlines()) for name, path in _python_modules().items()}
    over = {name: lines for name, lines in sorted(sizes.items()) if lines > MAX_MODULE_LINES}
    assert not over, f"modules over {MAX_MODULE_LINES} lines: {over}"


def _functions(tree: ast.AST, prefix: str = ""):
    """``(qualified name, lines)`` of every function and method, nested ones too, from ``def`` to its end.

    The docstring is not counted: a public function documents every parameter (numpydoc), and that text
    is the reader's help, not code to follow.
    """
    for node in ast.iter_child_nodes(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            lines = node.end_lineno - node.lineno + 1
            first = node.body[0]
            if isinstance(first, ast.Expr) and isinstance(getattr(first.value, "value", None), str):
                lines -= first.end_lineno - first.lineno + 1
            yield f"{prefix}{node.name}", lines
            yield from _functions(node, f"{prefix}{node.name}.")
        elif isinstance(node, ast.ClassDef):
            yield from _functions(node, f"{prefix}{node.name}.")
        else:
            yield from _functions(node, prefix)


def test_no_function_over_the_size_limit():
    """Every function and method of the package has at most ``MAX_FUNCTION_LINES`` lines."""
    over = {}
    for name, path in sorted(_python_modules().items()):
        for function, lines in _functions(ast.parse(path.read_text(encoding="utf-8"))):
            if lines > MAX_FUNCTION_LINES:
                over[f"{name}.{function}"] = lines
    assert not over, f"functions over {MAX_FUNCTION_LINES} lines: {over}"


def test_top_level_names_are_declared_once():
    """``__all__``, ``dir(stabnoise)`` and the lazy imports agree: each declared name imports, none is extra."""
    declared = set(stabnoise.__all__)
    assert len(declared) == len(stabnoise.__all__), "__all__ lists a name twice"
    listed = set(dir(stabnoise))
    assert declared <= listed, f"in __all__ but not in dir(stabnoise): {sorted(declared - listed)}"
    for name in sorted(listed - declared):
        value = getattr(stabnoise, name)
        assert name.startswith("_") or (inspect.ismodule(value) and value.__name__ == f"stabnoise.{name}"), (
            f"dir(stabnoise) lists {name!r}, which __all__ does not declare"
        )
    for name in sorted(declared):
        namespace = {}
        exec(f"from stabnoise import {name}", namespace)  # as a user imports it
        assert namespace[name] is getattr(stabnoise, name), name
    star = {}
    exec("from stabnoise import *", star)
    assert set(star) - {"__builtins__"} == declared
    stub = PACKAGE / "__init__.pyi"
    if stub.exists():  # a stub declaring the lazy imports: exactly the names of __all__
        names = set()
        for node in ast.parse(stub.read_text(encoding="utf-8")).body:
            if isinstance(node, ast.ImportFrom) and node.module != "__future__":
                names.update(alias.asname or alias.name for alias in node.names)
        submodules = {name for name in names - declared if inspect.ismodule(getattr(stabnoise, name, None))}
        differ = (names - submodules) ^ declared
        assert differ <= {"__version__"}, f"the stub and __all__ differ: {sorted(differ)}"
