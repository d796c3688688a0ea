"""The centered B-spline weights of table noise: the one rule for where table values sit.

Table noise (:class:`stabnoise.TableNoise`) and the stabilizer's point constraints
(:mod:`stabnoise.constraints`, which write noise values as linear equations in the table) both use
:func:`bspline_weights`, so a constrained table's noise passes exactly through the values set.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = ["bspline_weights"]


def bspline_weights(coords: ArrayLike, order: int = 2, *, derivative: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """First cell and weights of the centered B-spline at coordinates `coords` (one axis).

    Parameters
    ----------
    coords : (N,) array_like
        Coordinates in lattice units (float64 is used for the split of the cell index).
    order : {2, 3}
        Quadratic or cubic B-spline.
    derivative : bool
        Return the weights of the derivative ``d/dp`` instead.

    Returns
    -------
    base : (N,) int64 ndarray
        Cell index of the first weight (not wrapped); weight ``j`` belongs to cell ``base + j``.
    weights : (N, order + 1) float64 ndarray

    Notes
    -----
    Quadratic (Cook & DeRose's evaluation): ``mid = ceil(p - 1/2)``, ``t = mid - (p - 1/2)``,

    .. math:: w = (t^2/2,\\; 1 - t^2/2 - (1-t)^2/2,\\; (1-t)^2/2) \\text{ on } mid-1, mid, mid+1,

    with derivative weights :math:`(-t, 2t - 1, 1 - t)`. Cubic: ``c = floor(p)``, ``f = p - c``,
    :math:`w = ((1-f)^3, 3f^3 - 6f^2 + 4, -3f^3 + 3f^2 + 3f + 1, f^3)/6` on ``c-1 .. c+2``, derivative
    :math:`(-(1-f)^2, 3f^2 - 4f, -3f^2 + 2f + 1, f^2)/2`. Both are nonnegative and sum to 1 (derivative
    weights sum to 0), and place table value ``i`` at lattice coordinate ``i``.
    """
    p = np.asarray(coords, dtype=np.float64)
    if order == 2:
        mid = np.ceil(p - 0.5)
        t = mid - (p - 0.5)
        u = 1.0 - t
        if derivative:
            weights = np.stack([-t, 2.0 * t - 1.0, u], axis=-1)
        else:
            weights = np.stack([0.5 * t * t, 1.0 - 0.5 * t * t - 0.5 * u * u, 0.5 * u * u], axis=-1)
        return mid.astype(np.int64) - 1, weights
    cell = np.floor(p)
    f = p - cell
    u = 1.0 - f
    if derivative:
        weights = np.stack([-u * u, 3 * f * f - 4 * f, -3 * f * f + 2 * f + 1, f * f], axis=-1) / 2.0
    else:
        weights = np.stack([u**3, 3 * f**3 - 6 * f * f + 4, -3 * f**3 + 3 * f * f + 3 * f + 1, f**3], axis=-1) / 6.0
    return cell.astype(np.int64) - 1, weights
