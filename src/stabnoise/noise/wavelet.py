"""Wavelet noise (Cook & DeRose 2005): the band-limited tile, its noise and its projection onto surfaces.

References
----------
.. [1] R. L. Cook and T. DeRose, "Wavelet noise", ACM SIGGRAPH 2005, pp. 803-811.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from .._validation import InputError, as_generator, check_shape, describe
from ..filters import down_up
from .base import Seed, as_points
from .bspline import TableNoise

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = ["WaveletNoise", "projected_bspline_value", "wavelet_tile"]


# ---------------------------------------------------------------------------------------- wavelet noise
def wavelet_tile(shape: int | Sequence[int], *, rng: Seed = None) -> np.ndarray:
    """Cook & DeRose's wavelet-noise tile: band-limited, periodic, from Gaussian random numbers.

    Parameters
    ----------
    shape : int or sequence of int
        Tile shape, 1 to 4 axes, each even (>= 2).
    rng : {None, int, numpy.random.Generator}

    Returns
    -------
    ndarray (float64) of `shape`

    Notes
    -----
    :math:`R \\sim \\mathcal N(0, 1)`, :math:`N = R - R^{\\downarrow\\uparrow}` (the down-up operator of
    :func:`stabnoise.down_up`), then :math:`N \\leftarrow N + N(\\cdot + o)` with the offset
    :math:`o_k = n_k/2`, made odd, along every axis — the paper's fix for the variance difference of
    even and odd cells.
    """
    shape = check_shape(shape, even=True)
    random = as_generator(rng).standard_normal(shape)
    tile = random - down_up(random)
    offsets = [(n // 2 + 1 if (n // 2) % 2 == 0 else n // 2) % n for n in shape]
    return tile + np.roll(tile, [-o for o in offsets], axis=tuple(range(len(shape))))


def projected_bspline_value(points: ArrayLike, normals: ArrayLike, table: np.ndarray) -> np.ndarray:
    """Cook & DeRose's 3D noise projected onto 2D: the quadratic B-spline of `table` flattened along `normals`.

    Parameters
    ----------
    points : (N, 3) array_like
    normals : (N, 3) or (3,) array_like
        Unit normals of the surface the noise is drawn on (one per point, or one for all).
    table : ndarray with 3 dimensions
        Periodic coefficients (a :func:`wavelet_tile`).

    Returns
    -------
    (N,) float64 ndarray

    Notes
    -----
    Cook & DeRose ([2]_, section 3.7 and appendix 2): coefficient ``c`` contributes
    :math:`T[c]\\prod_k B(x_k)` with :math:`x = d - n\\,(n\\cdot d)/2`, :math:`d = c - p` — its basis
    function moved halfway to ``p`` along the normal, which approximates integrating the 3D noise along
    the normal, so noise drawn on a surface stays band-limited in 2D (a plain slice does not). ``B`` is
    the centered quadratic B-spline, nonzero on (-3/2, 3/2). Since :math:`d = e + n\\,(n\\cdot e)` for
    :math:`e = x`, a contributing coefficient lies within :math:`\\tfrac32(1 + |n_k|\\,\\|n\\|_1)` of ``p``
    along axis ``k``; the loop covers that box around every point (plain numpy: 96 offsets per point for
    an axis normal, 216 for a diagonal one).
    """
    table = np.asarray(table)
    flat = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    normals = np.broadcast_to(np.asarray(normals, dtype=np.float64), flat.shape)
    cell = np.floor(flat)
    fraction = flat - cell
    cell = cell.astype(np.int64)
    magnitude = np.abs(normals)
    reach = 1.5 * (1 + magnitude.max(axis=0, initial=0) * magnitude.sum(axis=1).max(initial=0)) * (1 + 1e-12)
    # d = offset - fraction with 0 <= fraction < 1 must lie in (-reach, reach).
    offsets = [np.arange(math.floor(-r) + 1, math.ceil(r + 1)) for r in reach]
    total = np.zeros(flat.shape[0])
    for offset in itertools.product(*offsets):
        d = np.asarray(offset) - fraction
        x = d - normals * (0.5 * np.einsum("ij,ij->i", normals, d))[:, None]
        weight = np.prod(_quadratic_bspline(x), axis=1)
        used = weight > 0
        if used.any():
            index = tuple(((cell[used, k] + offset[k]) % table.shape[k]) for k in range(3))
            total[used] += weight[used] * table[index]
    return total


def _quadratic_bspline(x: np.ndarray) -> np.ndarray:
    """The centered quadratic B-spline: 3/4 - x^2 for |x| < 1/2, (3/2 - |x|)^2 / 2 up to 3/2, else 0."""
    a = np.abs(x)
    return np.where(a < 0.5, 0.75 - a * a, np.where(a < 1.5, 0.5 * (1.5 - a) ** 2, 0.0))


class WaveletNoise(TableNoise):
    """Wavelet noise (Cook & DeRose 2005): quadratic B-spline of a :func:`wavelet_tile`.

    Parameters
    ----------
    shape : int or sequence of int
        Tile shape (1 to 4 even sizes); default 128 x 128.
    rng : {None, int, numpy.random.Generator}
    order : {2, 3}
        2 (quadratic, as published) or 3.

    Notes
    -----
    Single-band spatial variance (:attr:`variance`) for this Gaussian input: 0.267 in 2D (Cook & DeRose
    publish 0.265) and 0.195 in 3D (they publish 0.210; the tests say why we believe ours is faithful);
    :meth:`projected` (3D noise drawn on a surface) about 0.30 (published 0.296). :attr:`range` is the
    tile's min and max (the output never leaves it); for a 128 x 128 tile that is typically about ±2.3.
    """

    def __init__(self, shape: int | Sequence[int] = (128, 128), *, rng: Seed = None, order: int = 2) -> None:
        tile = wavelet_tile(shape, rng=rng)
        super().__init__(tile, order=order, bounds=(float(tile.min()), float(tile.max())))

    def projected(self, points: ArrayLike, normal: ArrayLike) -> np.ndarray:
        """3D noise projected onto the surface with `normal` at `points` (Cook & DeRose's 3D-on-2D noise).

        Parameters
        ----------
        points : array_like of shape (..., 3)
        normal : array_like of shape (3,) or (..., 3)
            Surface normals, one for all points or one per point; normalized here (nonzero, finite).

        Returns
        -------
        ndarray of shape (...), in the points' dtype

        Notes
        -----
        See :func:`projected_bspline_value` (plain numpy: meant for analysis and images, not for speed).
        Single-band variance about 0.30 for axis normals and 0.29 for diagonal ones (Cook & DeRose
        publish 0.296). The tile's quadratic B-spline is used whatever `order` is.
        """
        if self.dim != 3:
            raise InputError(f"projected noise needs a 3D tile; this WaveletNoise is {self.dim}D")
        flat, lead = as_points(points, 3)
        normals = _unit_normals(normal, lead)
        values = projected_bspline_value(flat, normals, self._table)
        return values.astype(flat.dtype, copy=False).reshape(lead)


def _unit_normals(normal: ArrayLike, lead: tuple[int, ...]) -> np.ndarray:
    """`normal` of shape (3,) or lead + (3,), checked and scaled to unit length, as (N, 3) or (3,)."""
    try:
        array = np.asarray(normal, dtype=np.float64)
    except (TypeError, ValueError) as error:
        raise InputError(f"normal must be 3 numbers or one triple per point; got {describe(normal)}") from error
    if array.shape not in ((3,), tuple(lead) + (3,)):
        raise InputError(f"normal must have shape (3,) or {tuple(lead) + (3,)}; got shape {array.shape}")
    length = np.linalg.norm(array, axis=-1, keepdims=True)
    if not (np.all(np.isfinite(array)) and np.all(length > 0)):
        raise InputError(f"normal must be finite and nonzero; got {describe(normal)}")
    return (array / length).reshape(-1, 3) if array.ndim > 1 else array / length
