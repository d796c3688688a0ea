"""The three measures of a random-number table (Yoon & Lee 2007, section 3), with exact gradients.

- :func:`cs` — uniformity: the chi-squared-style sum ``sum_j (m_j - N/K)^2`` over K buckets spanning the
  value bounds, with the counts ``m_j`` taken with a smooth quadratic bucket kernel (eq. 2, Fig. 2b).
- :func:`ac` — periodicity: the sum of ``|autoc(k)|`` over all non-zero offset vectors (eqs. 4-5),
  aperiodic (zero-padded, the paper's) or periodic (circular, for tiles that wrap).
- :func:`bl` — band limitation: ``||X↓↑||²`` with the wavelet-noise filters (eq. 6), or the energy
  under a radially symmetric low band (``band_limit="radial"``).
- :func:`chi_squared` — the plain statistic D² of eq. (1) with hard buckets, and its p-value.
- :func:`measure` — all of them at once, as a :class:`Measures`.

Every measure works on 1D to 4D tables of even sizes in float32 or float64; values are computed in
float64 and gradients returned in the table's dtype. Each costs O(N log N) for N values.

What a table declares
---------------------
CS and D² bucket the values over ``bounds = (lo, hi)``, and BL measures the table about the centre of
its bounds, its zero level: shifting a table and its bounds together changes no measure. A table may
declare its bounds, its kind of AC (``periodic``) and its band limit (``band_limit``, one of
:data:`BAND_LIMITS`): a :class:`~stabnoise.Table` (a table read from a file) and a stabilization result
do. Every measure takes them from
the table when the call does not give them (explicit arguments win), else :data:`DEFAULT_BOUNDS` (the
value range of stabnoise's default tables) and the paper's aperiodic AC. Values outside the bounds are
an error, never clamped.

Where each lives
----------------
This module is the measures' public face, and holds what takes them all together: :func:`measure`,
:class:`Measures` and :func:`expected_terms`. Each term is computed in a private module of its own,
whose names this module re-exports: CS and D² (``_uniformity``), the autocorrelation and AC
(``_autocorrelation``), BL (``_band_limitation``), and what every measure reads off its table
argument (``_measure_inputs``).

References
----------
.. [1] J.-C. Yoon and I.-K. Lee, "Stabilized Noise", Eurographics 2007 (short papers).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import Any

import numpy as np

from . import filters
from ._autocorrelation import (  # noqa: F401 (the stabilizer's plumbing stays an attribute of the module)
    AC_SMOOTHING_RANGE,
    DEFAULT_AC_SMOOTHING,
    ac,
    autocorrelation,
    autocorrelation_jvp,
    autocorrelation_vjp,
    lag_products,
)
from ._band_limitation import bl
from ._measure_inputs import _Bounds, _resolve
from ._uniformity import VALUES_PER_BUCKET, bucket_count, chi_squared, cs, soft_bucket_counts  # noqa: F401
from ._validation import (
    BAND_LIMITS,
    DEFAULT_BOUNDS,
    MAX_VALUE,
    check_band_limit,
    check_bounds,
    check_periodic,
)

__all__ = [
    "BAND_LIMITS",
    "DEFAULT_AC_SMOOTHING",
    "DEFAULT_BOUNDS",
    "Measures",
    "ac",
    "autocorrelation",
    "bl",
    "bucket_count",
    "check_band_limit",
    "check_periodic",
    "chi_squared",
    "cs",
    "expected_terms",
    "measure",
]


@dataclasses.dataclass(frozen=True)
class Measures:
    """The measures of one table.

    Attributes
    ----------
    cs : float
        Smoothed chi-squared uniformity term (eq. 2); 0 for a perfectly uniform histogram.
    ac : float
        Sum of absolute autocorrelations over all non-zero offsets (eq. 5); at least 1.
    bl : float
        Energy of the table's low band (eq. 6) for :attr:`band_limit`; 0 when band-limited.
    d2 : float
        Plain chi-squared statistic with hard buckets (eq. 1).
    p_value : float
        Probability of a D² at least this large for a uniform random table (K - 1 degrees of freedom).
    buckets : int
        Number of buckets K used for CS and D².
    bounds : tuple of float
        Value bounds the buckets span.
    periodic : bool
        Whether AC is circular (True) or zero-padded (False, the paper's).
    band_limit : str
        The band limit BL measures (one of :data:`BAND_LIMITS`).
    """

    cs: float
    ac: float
    bl: float
    d2: float
    p_value: float
    buckets: int
    bounds: tuple[float, float]
    periodic: bool
    band_limit: str = "separable"

    @property
    def ac_kind(self) -> str:
        """``"periodic"`` or ``"aperiodic"``: which AC :attr:`ac` is."""
        return "periodic" if self.periodic else "aperiodic"

    def as_dict(self) -> dict[str, Any]:
        """The five measures as a plain dict, each with the kind it is of.

        ``cs, ac, ac_kind, bl, band_limit, d2, p_value``: a number is never separated from its kind.
        """
        return {
            "cs": self.cs,
            "ac": self.ac,
            "ac_kind": self.ac_kind,
            "bl": self.bl,
            "band_limit": self.band_limit,
            "d2": self.d2,
            "p_value": self.p_value,
        }


def _rfft_multiplicity(shape: Sequence[int]) -> np.ndarray:
    """How many frequencies of the full grid every rfftn entry stands for (1 or 2), last-axis shaped."""
    n = shape[-1]
    counts = np.full(n // 2 + 1, 2.0)
    counts[0] = counts[-1] = 1.0  # frequency 0 and the Nyquist frequency n/2 (n even) have no mirror
    return counts


def measure(
    table: Any,
    *,
    bounds: _Bounds = None,
    periodic: bool | None = None,
    buckets: int | None = None,
    band_limit: str | None = None,
) -> Measures:
    """All measures of a table in one call.

    Parameters
    ----------
    table : array_like, Table or StabilizationResult
        The table (1D to 4D, even sizes, finite values inside the bounds). A :class:`~stabnoise.Table`
        (a table read from a file) or a stabilization result lends what it declares: its bounds, its
        kind of AC and its band limit.
    bounds : (float, float), optional
        Value bounds for CS, D² and BL; default: the table's declared bounds, else
        :data:`DEFAULT_BOUNDS`.
    periodic : bool, optional
        Circular (True) or zero-padded (False, the paper's) autocorrelation for AC; default: the
        table's declared kind, else False.
    buckets : int, optional
        Number of buckets K; default ``N // 5``.
    band_limit : str, optional
        One of :data:`BAND_LIMITS`; default: the table's declared band limit, else ``"separable"``.

    Returns
    -------
    Measures
    """
    x, bounds, periodic, band_limit = _resolve(table, bounds, periodic, band_limit)
    k = bucket_count(x.size, buckets)
    d2, p_value = chi_squared(x, bounds=bounds, buckets=k)
    return Measures(
        cs=cs(x, bounds=bounds, buckets=k),
        ac=ac(x, periodic=periodic),
        bl=bl(x, bounds=bounds, band_limit=band_limit),
        d2=d2,
        p_value=p_value,
        buckets=k,
        bounds=bounds,
        periodic=periodic,
        band_limit=band_limit,
    )


def expected_terms(
    shape: Sequence[int],
    *,
    bounds: Sequence[float] = DEFAULT_BOUNDS,
    periodic: bool = False,
    buckets: int | None = None,
    band_limit: str = "separable",
) -> tuple[float, float, float]:
    """Expected CS, AC and BL of a table of independent values uniform in `bounds`.

    These are the scales that make the terms comparable across sizes (a normalized term is 1 for a
    plain random table).

    Returns
    -------
    cs, ac, bl : float

    Notes
    -----
    - CS: exactly ``N (1 - 1/K) 23/30`` for the smooth bucket kernel (see :func:`cs`).
    - BL: exactly ``σ² tr(MᵀM)`` with ``σ²`` the variance of the uniform distribution and ``M`` the
      down-up operator (a product over the axes); BL is measured about the centre of the bounds, which
      is the distribution's mean, so the mean adds nothing. Radial: exactly ``σ² sum_f L(|f|)``, as
      every DFT coefficient of independent values of variance ``σ²`` (frequency 0 included, the mean
      being the centre) has ``E|Y(f)|² = N σ²``.
    - AC: the large-N value. The autocorrelation at an offset covering ``P_k`` pairs of values is close
      to normal with standard deviation ``sqrt(P_k) / N``, so ``E|autoc(k)| = sqrt(2/π) sqrt(P_k) / N``,
      summed over the offsets ``k != 0``; ``P_k = N`` for every circular offset, and
      ``prod_i (n_i - |k_i|)`` without wrapping. Within 2% of Monte Carlo means from 1D 128 to 3D 16³.
    """
    shape = tuple(int(n) for n in shape)
    lo, hi = check_bounds(bounds, within=MAX_VALUE)
    size = int(np.prod(shape))
    k = bucket_count(size, buckets)
    expected_cs = size * (1.0 - 1.0 / k) * 23.0 / 30.0
    if periodic:
        pair_root_sum = (size - 1) * np.sqrt(size)
    else:
        per_axis = [np.sqrt(n - np.abs(np.arange(-(n - 1), n))) for n in shape]
        pair_root_sum = float(np.prod([axis.sum() for axis in per_axis])) - np.sqrt(size)
    expected_ac = float(np.sqrt(2.0 / np.pi) * pair_root_sum / size)
    variance = (hi - lo) ** 2 / 12.0
    if check_band_limit(band_limit) == "radial":
        response = filters.radial_half_band_response(shape)
        return expected_cs, expected_ac, variance * float(np.sum(_rfft_multiplicity(shape) * response))
    trace = 1.0
    for n in shape:
        matrix = filters.upsample(filters.downsample(np.eye(n), axis=0), axis=0)
        trace *= float(np.sum(matrix * matrix))
    expected_bl = variance * trace
    return expected_cs, expected_ac, expected_bl
