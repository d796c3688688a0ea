"""stabnoise: stabilized random-number tables and the procedural noise built on them.

A Perlin-style noise interpolates a table of random numbers. stabnoise measures such tables with the
three terms of Yoon & Lee's "Stabilized Noise" (Eurographics 2007) — uniformity (CS), periodicity (AC)
and band limitation (BL) — and optimizes them.

Data flows one way: ``filters`` → ``measures`` → the stabilizer (``_stabilize``) → ``noise`` →
``spectrum``/``analysis``/``report``/``figures`` and ``io`` (files and exports); ``defaults`` serves the
shipped tables.
"""

import os

# lazy_loader ships no type information
import lazy_loader  # type: ignore[import-untyped, import-not-found, unused-ignore]

# The public names are declared once, in the stub beside this file (__init__.pyi): each is imported on
# first use, so ``import stabnoise`` costs almost nothing and a command-line run loads only what it needs
# (the entry point installs its signal handlers before numpy loads); ``dir()`` lists them all.
__getattr__, __dir__, _names = lazy_loader.attach_stub(__name__, __file__)


def _is_module(name: str) -> bool:
    """Whether `name` is one of the package's modules (a file or a subpackage beside this one)."""
    here = os.path.dirname(__file__)
    return os.path.isfile(os.path.join(here, name, "__init__.py")) or os.path.isfile(os.path.join(here, f"{name}.py"))


#: The stub's names without the subpackages it also lists (``from stabnoise import *`` loads none of them).
__all__ = sorted(name for name in _names if not _is_module(name))
