"""Shipped tables: stabilized 1D, 2D, 3D and 4D tables, ready without running the optimizer.

Two families, from the same fixed seeds (below) and the default method: ``default`` with the default
preset (``"isotropic"``: the radial band limit) and ``separable`` with the separable preset (the
paper's band limit; these were the shipped defaults before the default preset became isotropic).
``scripts/make_default_tables.py`` makes them and stores them with their metadata (seed, weights,
measures before and after) in ``stabnoise/data/``; ``stabnoise/data/README.md`` lists their measures. A
test regenerates the 1D and 2D tables and checks that they reach the shipped measures, and that they are
the shipped bytes where the kernels the table records (:func:`stabnoise._platform.kernel_identity`) are
this machine's: other processors round FFTs and BLAS products differently in the last bits.

In the command line they are loadable by name wherever a table file is taken: ``default-1d``,
``default-2d``, ``default-3d``, ``default-4d``, ``separable-1d``, ... ``separable-4d`` (for example
``stabnoise render default-2d -o noise.png``).
"""

from __future__ import annotations

import numbers
import os
from collections.abc import Mapping
from importlib import resources
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ._validation import InputError, check_choice, describe
from .io.tables import load_table
from .table import Table

if TYPE_CHECKING:
    from ._stabilize._result import StabilizationResult

__all__ = [
    "DEFAULT_TABLE_SEEDS",
    "DEFAULT_TABLE_SHAPES",
    "FLOAT32_DIMS",
    "SHIPPED_PRESETS",
    "default_table",
    "default_table_path",
    "generate_default_table",
    "kernels_differ",
    "measures_differ",
    "open_table",
]

#: Shapes of the shipped tables: 128 per axis in 1D and 2D; 64³ in 3D and 32⁴ in 4D keep the package
#: small (a 128³ table is 16 MiB; make one with ``stabnoise stabilize --dim 3 --size 128``).
DEFAULT_TABLE_SHAPES = {1: (128,), 2: (128, 128), 3: (64, 64, 64), 4: (32, 32, 32, 32)}
#: Seeds of their random initial tables.
DEFAULT_TABLE_SEEDS = {1: 1, 2: 2, 3: 3, 4: 4}
#: Dimensions whose files hold float32 values (4 MiB for 32⁴ instead of 8); they load as float64, as
#: the others do, so that noise from every shipped table is computed alike.
FLOAT32_DIMS = (4,)
#: Presets of the shipped families; each family's files are ``data/<preset>_<d>d.npz``.
SHIPPED_PRESETS = ("default", "separable")
NAMES = {f"{preset}-{dim}d": (preset, dim) for preset in SHIPPED_PRESETS for dim in DEFAULT_TABLE_SHAPES}
#: A table regenerated with other kernels reaches the shipped measures within this share of them, or within
#: `MEASURE_FLOOR` of the random table's value for terms driven to about zero.
MEASURE_TOLERANCE = 0.05
MEASURE_FLOOR = 1e-4


def _check_dim(dim: object) -> int:
    if isinstance(dim, bool) or not isinstance(dim, numbers.Integral) or dim not in DEFAULT_TABLE_SHAPES:
        raise InputError(f"dim must be 1, 2, 3 or 4 (the shipped default tables); got {describe(dim)}")
    return int(dim)


def _check_preset(preset: object) -> str:
    return check_choice(preset, SHIPPED_PRESETS, name="preset")


def default_table_path(dim: int, preset: str = "default") -> Path:
    """File of the shipped table of `dim` dimensions stabilized with `preset` ('default' or 'separable')."""
    name = f"{_check_preset(preset)}_{_check_dim(dim)}d.npz"
    return Path(str(resources.files("stabnoise") / "data" / name))


def default_table(dim: int = 2, preset: str = "default") -> Table:
    """The shipped stabilized table of `dim` dimensions, with its bounds and metadata.

    Parameters
    ----------
    dim : {1, 2, 3, 4}
    preset : {'default', 'separable'}
        The default preset's table (the radial band limit) or the separable preset's, from one seed.

    Returns
    -------
    Table
        Its values in float64 (``stored_dtype`` says what the file holds), with the bounds, kind of AC,
        band limit and metadata it was made with.

    Examples
    --------
    >>> import stabnoise
    >>> stabnoise.default_table(2).shape
    (128, 128)
    >>> stabnoise.default_table(2, preset="separable").band_limit
    'separable'
    """
    loaded = load_table(default_table_path(dim, preset))
    return loaded.replace(values=loaded.values.astype(np.float64, copy=False))


def generate_default_table(dim: int, preset: str = "default") -> StabilizationResult:
    """Stabilize a shipped table from its fixed seed with the default method (what the file holds)."""
    from ._stabilize import stabilize  # the optimizer is needed only to regenerate

    dim, preset = _check_dim(dim), _check_preset(preset)
    return stabilize(DEFAULT_TABLE_SHAPES[dim], rng=DEFAULT_TABLE_SEEDS[dim], preset=preset)


def kernels_differ(metadata: Mapping[str, Any]) -> str | None:
    """Why a table made with `metadata` is not expected here bit for bit; None when it is.

    It is when the kernels it records (``metadata["kernels"]``) are those of this machine
    (:func:`stabnoise._platform.kernel_identity`): the same versions, instruction sets and BLAS cores.
    """
    from ._platform import kernel_identity  # loads scipy's optimizers: only a regeneration needs it

    recorded, current = metadata.get("kernels"), kernel_identity()
    if recorded is None:
        return "the table records no kernel identity (it was made before tables recorded one)"
    changed = [
        f"{key} {recorded.get(key)} here {value}" for key, value in current.items() if recorded.get(key) != value
    ]
    return f"the table was made with other kernels: {'; '.join(changed)}" if changed else None


def measures_differ(metadata: Mapping[str, Any], result: StabilizationResult) -> list[str]:
    """The terms (CS, AC, BL) in which `result` misses the measures a table's `metadata` records.

    A term matches within :data:`MEASURE_TOLERANCE` of the recorded value, or within :data:`MEASURE_FLOOR`
    of the random table's value for terms driven to about zero. Empty when all match: what a
    regeneration with other kernels must reach.
    """
    missed = []
    for key in ("cs", "ac", "bl"):
        recorded, reached = metadata["after"][key], getattr(result.after, key)
        allowed = max(MEASURE_TOLERANCE * abs(recorded), MEASURE_FLOOR * metadata["before"][key])
        if not abs(reached - recorded) <= allowed:
            missed.append(f"{key.upper()} {reached:.6g} against {recorded:.6g}")
    return missed


def open_table(source: str | os.PathLike[str]) -> Table:
    """A table file (``.npy``/``.npz``), or a shipped table by name (``default-2d``, ``separable-3d``, ...).

    A name is taken as a shipped table only when no file of that name exists.
    """
    path = Path(source)
    if path.suffix == "" and not path.exists():
        if str(path) in NAMES:
            preset, dim = NAMES[str(path)]
            return default_table(dim, preset)
        raise InputError(
            f"TABLE {str(path)!r} must be a .npy or .npz file, or one of {', '.join(NAMES)}; got no suffix"
        )
    return load_table(path)
