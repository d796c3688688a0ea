"""Count the parameters and returns of the package without a type annotation (python scripts/count_annotations.py).

Every function and method of ``src/stabnoise`` is read with :mod:`ast` (nothing is imported). A parameter
counts when it has no annotation; ``self`` and ``cls``, the first parameter of a method, are not counted.
A return counts when a function other than ``__init__`` has no return annotation. Prints the total, then
every module with something left, most first; ``--module`` limits the count to paths starting with the
given prefixes (relative to ``src/stabnoise``, e.g. ``analysis/ spectrum.py``).
"""

from __future__ import annotations

import argparse
import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parent.parent / "src" / "stabnoise"


def _arguments(function: ast.FunctionDef | ast.AsyncFunctionDef, method: bool) -> list[ast.arg]:
    """The parameters of `function` that an annotation would describe (``self``/``cls`` of a method left out)."""
    arguments = function.args
    positional = arguments.posonlyargs + arguments.args
    if (
        method
        and positional
        and not any(isinstance(d, ast.Name) and d.id == "staticmethod" for d in function.decorator_list)
    ):
        positional = positional[1:]
    extra = [a for a in (arguments.vararg, arguments.kwarg) if a is not None]
    return positional + arguments.kwonlyargs + extra


def _missing(tree: ast.AST, method: bool = False) -> tuple[int, int]:
    """Unannotated parameters and returns of every function in `tree`, nested ones and methods included."""
    parameters = returns = 0
    for node in ast.iter_child_nodes(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            parameters += sum(1 for a in _arguments(node, method) if a.annotation is None)
            returns += node.returns is None and node.name != "__init__"
            inner = _missing(node)
        else:
            inner = _missing(node, method=isinstance(node, ast.ClassDef))
        parameters += inner[0]
        returns += inner[1]
    return parameters, returns


def count(prefixes: list[str] | None = None) -> dict[str, tuple[int, int]]:
    """``{module path: (unannotated parameters, unannotated returns)}`` over the package's Python files."""
    found = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        relative = path.relative_to(PACKAGE).as_posix()
        if prefixes and not any(relative.startswith(prefix) for prefix in prefixes):
            continue
        found[relative] = _missing(ast.parse(path.read_text(encoding="utf-8")))
    return found


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--module", nargs="*", default=None, help="path prefixes under src/stabnoise")
    options = parser.parse_args()
    found = count(options.module)
    parameters = sum(p for p, _ in found.values())
    returns = sum(r for _, r in found.values())
    print(f"{parameters} parameters and {returns} returns without an annotation in {len(found)} modules")
    for path, (p, r) in sorted(found.items(), key=lambda item: (-sum(item[1]), item[0])):
        if p or r:
            print(f"{p:5d} {r:5d}  {path}")


if __name__ == "__main__":
    main()
