"""A grid of noise as a lazy ``dask.array``: one task per block, the noise a shared dependency.

The graph holds the noise object once, under its own key, and one task per block that calls the
blocked-grid rule (:func:`stabnoise.noise.base.grid_block`) on the slices of the grid's coordinate
vectors. A process pool or a cluster therefore ships the noise (its table) once per worker rather than
once per block, and every block is computed exactly as the same samples of a one-shot grid are.
"""

from __future__ import annotations

import uuid
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from .._validation import import_optional

__all__ = ["MISSING_DASK", "dask_grid", "import_dask_array"]

#: The one-line message of a missing optional dependency of big fields.
MISSING_DASK = 'chunked grids need dask, which is not installed: pip install "stabnoise[big]"'


def import_dask_array() -> Any:
    """``dask.array``, or an ImportError naming the extra that installs it."""
    return import_optional("dask.array", MISSING_DASK)


def dask_grid(
    block: Callable[..., np.ndarray],
    noise: object,
    axes: Sequence[np.ndarray],
    dtype: np.dtype,
    blocks: tuple[tuple[int, ...], ...],
) -> Any:
    """The dask array whose block ``index`` is ``block(noise, dtype, *slices of axes)``.

    Parameters
    ----------
    block : callable
        The blocked-grid rule, a module-level function (picklable by name).
    noise : Noise
        The noise, stored once in the graph.
    axes : list of ndarray
        The whole grid's coordinate vectors, one per axis.
    dtype : numpy.dtype
        The blocks' dtype.
    blocks : tuple of tuple of int
        Block sizes per axis (checked).
    """
    da = import_dask_array()
    from dask.highlevelgraph import HighLevelGraph

    token = uuid.uuid4().hex
    name, source = f"stabnoise-grid-{token}", f"stabnoise-noise-{token}"
    starts = [np.concatenate([[0], np.cumsum(sizes)]).astype(int) for sizes in blocks]
    layer = {}
    for index in np.ndindex(*(len(sizes) for sizes in blocks)):
        pieces = [axis[s[i] : s[i + 1]].copy() for axis, s, i in zip(axes, starts, index)]
        layer[(name,) + index] = (block, source, dtype.str, *pieces)
    graph = HighLevelGraph({source: {source: noise}, name: layer}, {source: set(), name: {source}})
    return da.Array(graph, name, chunks=blocks, dtype=dtype, meta=np.empty((0,) * len(blocks), dtype=dtype))
