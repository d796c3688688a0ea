"""What every measure reads off its table argument: the values, and the bounds, AC kind and band limit.

A measure takes a :class:`~stabnoise.Table`, a stabilization result or a plain array; an argument the
call gives wins over what the table declares, which wins over the defaults (:mod:`stabnoise.measures`).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from .table import as_table

#: Bounds a measure is given (``(lo, hi)``, or None: the table's own); a measure with its gradient (table-shaped).
_Bounds = Sequence[float] | None
_Gradient = tuple[float, np.ndarray]


def _resolve(
    table: Any, bounds: object = None, periodic: object = None, band_limit: object = None
) -> tuple[np.ndarray, tuple[float, float], bool, str]:
    """The values of `table` (a :class:`~stabnoise.Table` or an array), and its bounds, AC kind and band limit.

    Each is the argument when given, else what the table declares, else the default
    (:meth:`stabnoise.Table.resolve`).
    """
    declared = as_table(table)
    return (declared.values, *declared.resolve(bounds, periodic, band_limit))
