"""Stabilize a random-number table: minimize ``w1 CS + w2 AC + w3 BL`` under box bounds.

Two methods share one objective (:class:`Objective`) and one bookkeeping (the best table, the history,
the limits, the callback, Ctrl-C):

``method="spectral"`` (the default)
    Alternating projections, then a gradient polish. Each iteration imposes a target amplitude spectrum
    on the table (AC depends only on the power spectrum), projects exactly onto the band-limited tables
    (BL = 0, :func:`stabnoise.filters.band_limit_projection`) and maps the values onto the uniform
    quantiles of the bounds by rank (the uniform table nearest in the least-squares sense, CS ≈ 0),
    as in IAAFT surrogates [2]_. The target is the power spectrum of band-limited white noise,
    ``1 - prod_i L_i(ω_i)`` with ``L_i`` the half-band response of the wavelet filter: the flattest
    spectrum BL allows (a round hole for the radial band limit, see Presets). The amplitude step is
    over-relaxed, and the spectrum is taken on the zero-padded grid for the paper's aperiodic AC. When
    the projections stop improving the objective, L-BFGS-B polishes the exact weighted objective within
    the bounds, in stages of decreasing AC smoothing. Terms with zero weight skip their step.

``method="paper"``
    The paper's solver, faithfully: every table value a bounded variable, the weighted sum minimized
    by Coleman & Li's interior/trust-region reflective method [3]_, which is scipy's
    ``least_squares(method="trf")``. CS and BL are sums of squares already; AC's terms are written as
    squares of ``sqrt(sqrt(r² + ε²) - ε)``; the Jacobian is a LinearOperator built from FFTs.

Constraints
-----------
``constraints=`` (:mod:`stabnoise.constraints`) pins table values and sets values and gradients of the
table's quadratic B-spline noise at points. The spectral method's rank map leaves pinned values alone
(the other values take the quantiles they leave), and every iterate is projected onto the point
constraints: a least-norm correction through a compact high-pass filter (little low-band energy, no
reach beyond a few cells), then the plain local one, holding values that would leave the bounds just
inside them. Its projection phase ends when AC and BL stop improving; the polish, and the paper's
method, fix the pinned values, add the equations as residuals (a penalty) and record every iterate's
exact projection, so the table returned always satisfies the constraints. The projections leave the
histogram uneven around the constraints (CS weighs too little in the objective for the methods to
even it), so a last step evens it with the values no constraint touches
(:func:`._constrained.even_histogram`); its table is the result. With
``compare_unconstrained`` the same initial table is also stabilized without them, for the cost in
``constraint_report``.

Presets
-------
``preset="separable"``: weights (1, 1, 4) on *normalized* terms — each divided by its expected value
for a uniform random table of the same shape (:func:`stabnoise.measures.expected_terms`), so that a
weight means the same at every size — values in [-1, 1], periodic (circular) AC for tiles that wrap,
and the paper's separable band limit. BL weighs four times the others because a band-limited table
needs BL far below its random value (noise built on the table shows any low band left), while AC
cannot fall below 1.

``preset="isotropic"``: as ``"separable"``, with the radial band limit (:func:`stabnoise.measures.bl`):
the spectral target becomes a round hole in the spectrum instead of a square one, ``1 - L(|ω| / s_d)``
with the square hole's volume (``s_d`` = 1.128 in 2D, 1.241 in 3D, 1.342 in 4D), weighted so that the noise's
spectrum after the quadratic B-spline, whose transfer function is separable, is round too. The noise
built on the table then has no preferred directions from it, and its band is narrower than the
separable table's. The radial BL has no exact projection (a spectral weight has no large null space);
the target carries the band limit through the projections, and the polish weighs BL exactly.

A 1D table has no directions: there every preset keeps the separable band limit unless the call
asks for ``band_limit="radial"``.

``preset="default"``: exactly ``"isotropic"``. Its noise is at least as good as the separable preset's
on every property `stabnoise.analysis` measures, within the uncertainty, and far better on isotropy
and band limitation (``benchmarks/results/isotropy.md``); its tables keep AC a little higher (0.035
against 0.029 of a random 128² table's).

``preset="paper"``: weights (0.1, 1, 2) on the raw terms, values in [-0.5, 0.5], aperiodic AC — the
setting of the paper's Table 1.

The package
-----------
``stabnoise.stabilize`` is the function; this private package holds it, after ``scipy.optimize``'s
layout, one job per module: the front door (:mod:`._front`: check the arguments, build the objective,
run a method), the objective (:mod:`._objective`), the bookkeeping of a run (:mod:`._tracker`), the
methods (:mod:`._spectral`, its :mod:`._polish`, :mod:`._paper`), the constrained steps
(:mod:`._constrained`), the result (:mod:`._result`), the argument checks (:mod:`._checks`) and the
constants (:mod:`._constants`). The names below are the package's; the public ones are also
``stabnoise``'s.

References
----------
.. [1] J.-C. Yoon and I.-K. Lee, "Stabilized Noise", Eurographics 2007, section 3.4.
.. [2] T. Schreiber and A. Schmitz, "Improved surrogate data for nonlinearity tests", Phys. Rev.
   Lett. 77, 1996.
.. [3] T. F. Coleman and Y. Li, "On the convergence of interior-reflective Newton methods for
   nonlinear minimization subject to bounds", Math. Programming 67, 1994.
"""

from __future__ import annotations

from ._checks import check_memory, check_table_shape, working_memory
from ._constants import (
    AC_SMOOTHING,
    MAX_WEIGHT,
    METHODS,
    MIN_SIZE,
    PATIENCE,
    POLISH_SMOOTHING,
    PRESETS,
    PROGRESS_TOLERANCE,
    SPECTRAL_RELAXATION,
    STAGE_GAIN,
    STALL_TOLERANCE,
    WIDTH_RANGE,
    Preset,
)
from ._front import RUNS, stabilize
from ._objective import Objective, least_squares_problem
from ._result import StabilizationResult
from ._tracker import Iterate

__all__ = [
    "AC_SMOOTHING",
    "MAX_WEIGHT",
    "METHODS",
    "MIN_SIZE",
    "PATIENCE",
    "POLISH_SMOOTHING",
    "PRESETS",
    "PROGRESS_TOLERANCE",
    "RUNS",
    "SPECTRAL_RELAXATION",
    "STAGE_GAIN",
    "STALL_TOLERANCE",
    "WIDTH_RANGE",
    "Iterate",
    "Objective",
    "Preset",
    "StabilizationResult",
    "check_memory",
    "check_table_shape",
    "least_squares_problem",
    "stabilize",
    "working_memory",
]
