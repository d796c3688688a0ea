"""Shipped default tables: stabilized 1D, 2D and 3D tables, ready without running the optimizer.

They are made by ``scripts/make_default_tables.py`` with the default method and preset from the fixed
seeds below, and stored with their metadata (seed, weights, measures before and after) in
``stabnoise/data/``; ``stabnoise/data/README.md`` lists their measures. A test regenerates the 1D and
2D tables and checks that they match the shipped ones.

In the command line they are loadable by name wherever a table file is taken: ``default-1d``,
``default-2d``, ``default-3d`` (for example ``stabnoise render default-2d -o noise.png``).
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from ._validation import InputError
from .io.tables import LoadedTable, load_table

__all__ = [
    "DEFAULT_TABLE_SEEDS",
    "DEFAULT_TABLE_SHAPES",
    "default_table",
    "default_table_path",
    "generate_default_table",
    "open_table",
]

#: Shapes of the shipped tables: 128 per axis in 1D and 2D; 64³ in 3D keeps the package small
#: (a 128³ table is 16 MiB; make one with ``stabnoise stabilize --dim 3 --size 128``).
DEFAULT_TABLE_SHAPES = {1: (128,), 2: (128, 128), 3: (64, 64, 64)}
#: Seeds of their random initial tables.
DEFAULT_TABLE_SEEDS = {1: 1, 2: 2, 3: 3}
NAMES = {f"default-{dim}d": dim for dim in DEFAULT_TABLE_SHAPES}


def _check_dim(dim) -> int:
    if dim not in DEFAULT_TABLE_SHAPES or isinstance(dim, bool):
        raise InputError(f"dim must be 1, 2 or 3 (the shipped default tables); got {dim!r}")
    return int(dim)


def default_table_path(dim: int) -> Path:
    """File of the shipped table of `dim` dimensions."""
    return Path(str(resources.files("stabnoise") / "data" / f"default_{_check_dim(dim)}d.npz"))


def default_table(dim: int = 2) -> LoadedTable:
    """The shipped stabilized table of `dim` dimensions, with its bounds and metadata.

    Examples
    --------
    >>> import stabnoise
    >>> stabnoise.default_table(2).table.shape
    (128, 128)
    """
    return load_table(default_table_path(dim))


def generate_default_table(dim: int):
    """Stabilize the default table of `dim` dimensions from its fixed seed (what the shipped file holds)."""
    from .stabilize import stabilize  # the optimizer is needed only to regenerate

    dim = _check_dim(dim)
    return stabilize(DEFAULT_TABLE_SHAPES[dim], rng=DEFAULT_TABLE_SEEDS[dim])


def open_table(source) -> LoadedTable:
    """A table file (``.npy``/``.npz``), or a shipped table by name (``default-1d``, ``-2d``, ``-3d``).

    A name is taken as a shipped table only when no file of that name exists.
    """
    path = Path(source)
    if path.suffix == "" and not path.exists():
        if str(path) in NAMES:
            return default_table(NAMES[str(path)])
        raise InputError(
            f"TABLE {str(path)!r} must be a .npy or .npz file, or one of {', '.join(NAMES)}; got no suffix"
        )
    return load_table(path)
