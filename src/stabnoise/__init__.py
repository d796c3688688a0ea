"""stabnoise: stabilized random-number tables and the procedural noise built on them.

A Perlin-style noise interpolates a table of random numbers. stabnoise measures such tables with the
three terms of Yoon & Lee's "Stabilized Noise" (Eurographics 2007) — uniformity (CS), periodicity (AC)
and band limitation (BL) — and optimizes them.

Data flows one way: ``filters`` → ``measures`` → the stabilizer (``_stabilize``) → ``noise`` →
``spectrum``/``analysis``/``report``/``figures`` and ``io`` (files and exports); ``defaults`` serves the
shipped tables.
"""

from __future__ import annotations

import os

#: lazy_loader's ``(__getattr__, __dir__, names)`` for the stub, made on first use (see below).
_lazy: tuple | None = None


def _loader() -> tuple:
    """The lazy loader of the public names declared in the stub beside this file (``__init__.pyi``).

    Made on the first lookup, not at import: ``import stabnoise`` (and so the command line's entry point,
    which installs its signal handlers as its first step) runs no more than this file.
    """
    global _lazy
    if _lazy is None:
        # lazy_loader ships no type information
        import lazy_loader  # type: ignore[import-untyped, import-not-found, unused-ignore]

        _lazy = lazy_loader.attach_stub(__name__, __file__)
    return _lazy


def _is_module(name: str) -> bool:
    """Whether `name` is one of the package's modules (a file or a subpackage beside this one)."""
    here = os.path.dirname(__file__)
    return os.path.isfile(os.path.join(here, name, "__init__.py")) or os.path.isfile(os.path.join(here, f"{name}.py"))


def __getattr__(name: str) -> object:
    # The public names are declared once, in the stub: each is imported on first use. ``__all__`` is the
    # stub's names without the subpackages it also lists (``from stabnoise import *`` loads none of them).
    if name == "__all__":
        value = sorted(entry for entry in _loader()[2] if not _is_module(entry))
        globals()["__all__"] = value
        return value
    return _loader()[0](name)


def __dir__() -> list[str]:
    return _loader()[1]()
