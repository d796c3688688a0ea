"""Band limitation: the term BL (eq. 6) with its gradient, separable (``||X↓↑||²``) or radial.

BL is the energy of a table's low band about the centre of its value bounds, with the wavelet-noise
filters of :mod:`stabnoise.filters`. Public through :mod:`stabnoise.measures`.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Literal, overload

import numpy as np

from . import filters
from ._measure_inputs import _Bounds, _Gradient, _resolve

__all__ = ["bl"]


@overload
def bl(table: Any, *, bounds: _Bounds = ..., band_limit: str | None = ..., gradient: Literal[False] = ...) -> float: ...
@overload
def bl(table: Any, *, bounds: _Bounds = ..., band_limit: str | None = ..., gradient: Literal[True]) -> _Gradient: ...
def bl(
    table: Any, *, bounds: _Bounds = None, band_limit: str | None = None, gradient: bool = False
) -> float | _Gradient:
    """Band-limitation term BL (Yoon & Lee eq. 6): the energy of the table's low band.

    Parameters
    ----------
    table : array_like of 1 to 4 dimensions
    bounds : (float, float), optional
        BL is measured about their centre ``c``. The low band holds a constant (the mean) almost
        unchanged, so without it a table in [0, 1] would count its offset 0.5 as low band and BL would
        depend on where the bounds sit. Default: the table's declared bounds, else
        :data:`DEFAULT_BOUNDS`; for bounds centred on 0 the separable BL is the paper's ``||X↓↑||²``.
    band_limit : {"separable", "radial"}, optional
        Default: the table's declared band limit, else ``"separable"``.

        ``"separable"``: ``||(X - c)↓↑||²``, the energy the wavelet pyramid of Cook & DeRose removes
        (its filters act along each axis in turn, so its low band is a square).

        ``"radial"``: ``(1/N) sum_f L(|f|) |Y(f)|²`` with ``Y`` the DFT of ``X - c``, ``N`` the table
        size and ``L(|f|)`` the half-band response of the same analysis filter evaluated at the radius
        of every frequency (:func:`stabnoise.filters.radial_half_band_response`): the energy under a
        round low band, ``||M(X - c)||²`` for the spectral weight ``M = sqrt(L(|f|))``. ``L`` is the
        share of power at a frequency that downsampling keeps, so this is the energy a radially
        symmetric downsampling would keep. A white table has the separable expected BL in 1D, about
        4/5 of it in 2D and a little over half in 3D (:func:`expected_terms`). BL is 0 only for tables
        whose energy lies wholly at ``|f| >= 1/2``: a filter, unlike X↓↑ (which discards half the
        samples), has no large null space. In 1D both measure the same band, up to the definition (an
        energy share against the down-up energy, and the filter's half-sample phase); both are accepted.
    gradient : bool
        Also return the gradient ``2 MᵀM (X - c)``, for the down-up operator M (separable) or the
        spectral weight ``sqrt(L(|f|))`` (radial, :func:`stabnoise.filters.radial_low_band`).

    Returns
    -------
    value : float
        Separable: 0 exactly for ``X - c`` in the range of
        :func:`stabnoise.filters.band_limit_projection`.
    grad : ndarray, only if `gradient`
    """
    x, bounds, _, band_limit = _resolve(table, bounds, band_limit=band_limit)
    centred = _about_centre(x.astype(np.float64), bounds)
    low = filters.radial_low_band(centred) if band_limit == "radial" else filters.down_up(centred)
    with np.errstate(over="ignore"):  # beyond the float64 range BL is inf, as it should be
        value = float(np.sum(low * low))
    if not gradient:
        return value
    adjoint = filters.radial_low_band if band_limit == "radial" else filters.down_up_adjoint  # radial: symmetric
    return value, (2.0 * adjoint(low)).astype(x.dtype, copy=False)


def _about_centre(x: np.ndarray, bounds: Sequence[float]) -> np.ndarray:
    """`x` minus the centre of `bounds` (untouched when the bounds are centred on 0)."""
    centre = (bounds[0] + bounds[1]) / 2.0
    return x - centre if centre else x
