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
(:meth:`~stabnoise.constraints.ConstraintSystem.even_histogram`); its table is the result. With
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

References
----------
.. [1] J.-C. Yoon and I.-K. Lee, "Stabilized Noise", Eurographics 2007, section 3.4.
.. [2] T. Schreiber and A. Schmitz, "Improved surrogate data for nonlinearity tests", Phys. Rev.
   Lett. 77, 1996.
.. [3] T. F. Coleman and Y. Li, "On the convergence of interior-reflective Newton methods for
   nonlinear minimization subject to bounds", Math. Programming 67, 1994.
"""

from __future__ import annotations

import contextlib
import dataclasses
import math
import time

import numpy as np
from threadpoolctl import threadpool_limits

from . import filters, measures
from ._platform import kernel_identity, load_optimizer_libraries
from ._validation import (
    SUPPORTED_DIMS,
    InputError,
    as_generator,
    available_memory,
    check_bounds,
    check_choice,
    check_table_values,
    check_within_bounds,
    describe,
)
from ._version import __version__
from .constraints import Constraints, constraint_report
from .table import Table, as_table

__all__ = [
    "METHODS",
    "PRESETS",
    "Iterate",
    "Preset",
    "StabilizationResult",
    "stabilize",
]

METHODS = ("spectral", "paper")


@dataclasses.dataclass(frozen=True)
class Preset:
    """Default weights, bounds, kind of AC, whether the terms are normalized, and the band limit."""

    weights: tuple[float, float, float]
    bounds: tuple[float, float]
    periodic: bool
    normalized: bool
    band_limit: str = "separable"


PRESETS = {
    "separable": Preset(weights=(1.0, 1.0, 4.0), bounds=(-1.0, 1.0), periodic=True, normalized=True),
    "isotropic": Preset(
        weights=(1.0, 1.0, 4.0), bounds=(-1.0, 1.0), periodic=True, normalized=True, band_limit="radial"
    ),
    "paper": Preset(weights=(0.1, 1.0, 2.0), bounds=(-0.5, 0.5), periodic=False, normalized=False),
}
PRESETS = {"default": PRESETS["isotropic"], **PRESETS}

#: Over-relaxation of the amplitude step: the imposed amplitude is ``A (A / |X|)^γ``.
SPECTRAL_RELAXATION = 0.5
#: A phase ends when its last `PATIENCE` iterations lowered its best objective by less than
#: `STALL_TOLERANCE` of that objective, or by less than `PROGRESS_TOLERANCE` of what the run has gained
#: since its start: the second rule ends large tables, whose objective keeps creeping down long after
#: the gains have become negligible.
STALL_TOLERANCE = {"projection": 1e-2, "polish": 1e-2}
PROGRESS_TOLERANCE = 5e-5
PATIENCE = 20
#: ε of the smoothed |autocorrelation| in the paper's residuals and in the last stage of the polish:
#: the measures' own default, so the polished objective is the one ``measures.ac`` differentiates.
AC_SMOOTHING = measures.DEFAULT_AC_SMOOTHING
#: The polish follows a continuation in ε: a smoother |r| first (the L1-like sum of |r| is hard for
#: quasi-Newton steps), then sharper ones, each stage starting from the best table so far. It stops
#: at the first stage that gains less than `STAGE_GAIN` of the objective.
POLISH_SMOOTHING = (1e-3, 1e-4, 1e-5, AC_SMOOTHING)
STAGE_GAIN = 1e-3
#: Smallest table size per axis: the wavelet filters halve each axis, and 4 keeps a low band.
MIN_SIZE = 4
#: Widths ``hi - lo`` of the bounds the stabilizer accepts. BL grows with the width squared and the CS
#: gradient with its inverse; inside this range both stay normal float64 numbers for any table size,
#: and the optimizers' absolute tolerances keep their meaning.
WIDTH_RANGE = (1e-100, 1e100)
#: Largest weight. The objective is a weighted sum of terms that, for bounds within :data:`WIDTH_RANGE`,
#: stay within float64's range by far; larger weights would overflow its products and sums (1e308 made it
#: infinite), and scaling all three together changes nothing else.
MAX_WEIGHT = 1e100
#: BLAS threads inside a stabilization run. L-BFGS-B, the trust-region solver and the separable
#: projections do many small vector and matrix operations per iteration, where OpenBLAS threads cost
#: more than they gain (a 2D 128² table stabilized 2-3x faster on one thread on two busy cores;
#: benchmarks/results/stabilize.md). The limit holds only during the run; None leaves the threads as
#: they are. Every BLAS the optimizers use is loaded before the limit starts, so that it reaches them all
#: in a fresh process's first run too.
OPTIMIZER_BLAS_THREADS = 1
#: Bytes per table value the stabilizer holds at its peak, besides the lag grid: the L-BFGS-B history
#: (2 x 10 vectors) and about a dozen working tables, all float64.
_BYTES_PER_VALUE = 8 * (2 * 10 + 12)
#: Bytes per value of the lag grid (the table's size, or 2^d times it zero-padded): its lags, their
#: ratios, the smoothed |r| and the half-size complex spectrum.
_BYTES_PER_LAG = 8 * 4


@dataclasses.dataclass(frozen=True)
class Objective:
    """The weighted objective ``sum_i w_i term_i / scale_i`` for tables of one shape.

    Attributes
    ----------
    weights : (float, float, float)
        w1, w2, w3 for CS, AC and BL.
    scales : (float, float, float)
        Divisors of the terms: their expected values for a uniform random table (normalized), or 1.
    bounds : (float, float)
    periodic : bool
    buckets : int
    band_limit : str
        The band limit BL measures (one of :data:`stabnoise.measures.BAND_LIMITS`).
    """

    weights: tuple[float, float, float]
    scales: tuple[float, float, float]
    bounds: tuple[float, float]
    periodic: bool
    buckets: int
    band_limit: str = "separable"

    @property
    def factors(self) -> np.ndarray:
        """Weight over scale of every term: the objective is ``factors @ (cs, ac, bl)``.

        A term of weight 0 has factor 0 whatever its scale (CS of one bucket has the scale 0).
        """
        weights, scales = np.array(self.weights), np.array(self.scales)
        return np.divide(weights, scales, out=np.zeros(3), where=weights != 0)

    def terms(self, table) -> tuple[float, float, float]:
        """Exact CS, AC and BL of `table`."""
        return (
            measures.cs(table, bounds=self.bounds, buckets=self.buckets),
            measures.ac(table, periodic=self.periodic),
            measures.bl(table, bounds=self.bounds, band_limit=self.band_limit),
        )

    def value(self, terms) -> float:
        return float(self.factors @ np.asarray(terms))

    def value_and_gradient(self, table, smoothing: float = AC_SMOOTHING):
        """Objective with AC smoothed by `smoothing`, and its gradient (zero-weight terms skipped)."""
        total, grad = 0.0, np.zeros(table.shape)
        parts = (
            lambda t: measures.cs(t, bounds=self.bounds, buckets=self.buckets, gradient=True),
            lambda t: measures.ac(t, periodic=self.periodic, gradient=True, smoothing=smoothing),
            lambda t: measures.bl(t, bounds=self.bounds, band_limit=self.band_limit, gradient=True),
        )
        for factor, part in zip(self.factors, parts):
            if factor:
                value, part_grad = part(table)
                total += factor * value
                grad += factor * part_grad
        return total, grad


@dataclasses.dataclass(frozen=True)
class Iterate:
    """One row of the history: the table after `iteration` steps of `phase`."""

    iteration: int
    phase: str
    objective: float
    cs: float
    ac: float
    bl: float
    elapsed: float


@dataclasses.dataclass(frozen=True)
class StabilizationResult:
    """What :func:`stabilize` returns.

    Attributes
    ----------
    table : ndarray
        The best table found (lowest objective), inside the bounds; with constraints, that table with its
        histogram evened (the last iterate of the history, phase "histogram").
    before, after : Measures
        Measures of the initial and the returned table.
    objective_before, objective_after : float
        The weighted objective of both.
    history : list of Iterate
        Every iteration: objective, each term and the elapsed seconds.
    nit, nfev : int
        Iterations and objective evaluations.
    elapsed : float
        Seconds.
    success : bool
        True when the method finished by its own criterion (converged or stalled), False when it was
        stopped by `max_iter`, `max_time`, the callback or an interrupt.
    interrupted : bool
        True when Ctrl-C (KeyboardInterrupt) stopped the run.
    message : str
    parameters : dict
        Every parameter used: shape, seed, weights, scales, bounds, periodic, buckets, method, preset,
        max_iter, max_time, stabnoise version, ``kernels`` (what identifies the numerical kernels the
        run used, :func:`stabnoise._platform.kernel_identity`: the same seed and parameters give the same
        table bit for bit where it is the same), and with constraints ``constraints`` (their
        ``Constraints.as_dict()``).
    constraint_report : dict or None
        With constraints, how well they hold and what they cost
        (:func:`stabnoise.constraints.constraint_report`): the largest residual of every point
        constraint and pinned value, the largest over all (also relative to the bounds' width), and the
        measures and time of the unconstrained run from the same initial table (None when not run).
    """

    table: np.ndarray
    before: measures.Measures
    after: measures.Measures
    objective_before: float
    objective_after: float
    history: list
    nit: int
    nfev: int
    elapsed: float
    success: bool
    interrupted: bool
    message: str
    parameters: dict
    constraint_report: dict | None = None

    @property
    def bounds(self) -> tuple[float, float]:
        """The value bounds the table was stabilized in (so ``measure(result)`` uses them)."""
        return tuple(self.parameters["bounds"])

    @property
    def periodic(self) -> bool:
        """The kind of AC the table was stabilized for (so ``measure(result)`` measures that one)."""
        return self.parameters["periodic"]

    @property
    def band_limit(self) -> str:
        """The band limit the table was stabilized for (one of :data:`stabnoise.measures.BAND_LIMITS`)."""
        return self.parameters["band_limit"]

    @property
    def metadata(self) -> dict:
        """What a table file stores beside the table: every parameter, the measures and the outcome.

        An attribute, as on :class:`~stabnoise.Table`, so exports take either. It holds no
        wall time, so that the same run writes the same bytes: the times are :attr:`elapsed`, the
        history's and ``constraint_report["unconstrained_elapsed"]``.
        """
        report = self.constraint_report
        if report is not None:
            report = {key: value for key, value in report.items() if key != "unconstrained_elapsed"}
        return {
            **self.parameters,
            "before": self.before.as_dict(),
            "after": self.after.as_dict(),
            "objective_before": self.objective_before,
            "objective_after": self.objective_after,
            "iterations": self.nit,
            "success": self.success,
            "interrupted": self.interrupted,
            "message": self.message,
            **({"constraint_report": report} if report is not None else {}),
        }

    @property
    def constraints(self) -> Constraints | None:
        """The constraints the table was stabilized under (so a later run on it keeps them), or None."""
        spec = self.parameters.get("constraints")
        return None if spec is None else Constraints.from_dict(spec)

    def as_table(self) -> Table:
        """The stabilized table as a :class:`~stabnoise.Table`, with what it was made for and its metadata."""
        return Table(self.table, bounds=self.bounds, periodic=self.periodic, band_limit=self.band_limit,
                     constraints=self.constraints, metadata=self.metadata)


class _Stop(Exception):
    """Raised inside an optimizer to end it: a limit was reached or the callback asked to stop."""

    def __init__(self, message: str, success: bool = False):
        super().__init__(message)
        self.success = success


class _Stalled(_Stop):
    """Raised inside an optimizer whose phase stopped improving: the method goes on with its next step."""


class _Tracker:
    """Records every iterate, keeps the best table, enforces the limits and calls the callback."""

    def __init__(self, objective: Objective, max_iter, max_time, callback, dtype):
        self.objective, self.max_iter, self.max_time = objective, max_iter, max_time
        self.callback, self.dtype = callback, dtype
        self.start = time.perf_counter()
        self.history: list[Iterate] = []
        self.best_table, self.best_value = None, np.inf
        self.nit = self.nfev = 0

    def elapsed(self) -> float:
        return time.perf_counter() - self.start

    def record(self, table: np.ndarray, phase: str, terms=None, last: bool = False) -> float:
        """Record `table` as the next iterate; raise _Stop when a limit is reached.

        Its exact terms are computed unless given. The `last` iterate of a run, a final step after its
        method has ended, becomes the run's result whatever its objective, and only goes to the
        callback: there is nothing left to stop.
        """
        terms = self.objective.terms(table) if terms is None else terms
        value = self.objective.value(terms)
        self.nfev += 1
        if value < self.best_value or last:
            self.best_table, self.best_value = np.array(table, dtype=self.dtype), value
        iterate = Iterate(len(self.history), phase, value, *terms, self.elapsed())
        self.history.append(iterate)
        if len(self.history) > 1:
            self.nit += 1
        if last:
            if self.callback is not None:
                self.callback(iterate)
            return value
        if self.callback is not None and self.callback(iterate):
            raise _Stop(f"stopped by the callback after {self.nit} iterations")
        if self.max_iter is not None and self.nit >= self.max_iter:
            raise _Stop(f"reached max_iter={self.max_iter}")
        self.check_time()
        return value

    def evaluation(self) -> None:
        """Count one evaluation inside an optimizer and honour max_time between iterates."""
        self.nfev += 1
        self.check_time()

    def check_time(self) -> None:
        """Raise _Stop once max_time has passed."""
        if self.max_time is not None and self.elapsed() >= self.max_time:
            raise _Stop(f"reached max_time={self.max_time:g} s after {self.nit} iterations")

    def stalled(self, phase: str, without_cs: bool = False) -> bool:
        """Whether the last PATIENCE iterates of `phase` gained too little (see STALL_TOLERANCE).

        `without_cs` judges the objective without its CS term (the projections onto point constraints
        lower CS slowly; the polish settles it in a few iterations).
        """
        cs_factor = self.objective.factors[0]

        def judged(it):
            return it.objective - cs_factor * it.cs if without_cs else it.objective

        values = [judged(it) for it in self.history if it.phase == phase]
        if len(values) <= PATIENCE:
            return False
        earlier = min(values[:-PATIENCE])
        gain = earlier - min(values[-PATIENCE:])
        gained_so_far = judged(self.history[0]) - earlier
        tolerance = STALL_TOLERANCE[phase.split()[0]]  # "polish 1e-05" is a stage of the polish
        # "not greater": no gain at all stalls too (an objective that is 0 or NaN throughout)
        return not gain > max(tolerance * earlier, PROGRESS_TOLERANCE * gained_so_far)


# --- the spectral method -------------------------------------------------------------------------


def _target_amplitude(lag_shape, band_limit) -> np.ndarray:
    """Target amplitude spectrum on the rfft grid of `lag_shape`, zero at frequency 0.

    Separable: the power is ``1 - prod_i L(ω_i)``, the share of white power outside the square low band.
    Radial: ``1 - L(|ω| / s_d)``, a round hole of the square one's volume (:func:`_equal_volume_scale`),
    times :func:`_round_after_interpolation`, so that the *noise* built on the table, not only the
    table, has a round spectrum. Flat for `band_limit` None.
    """
    rfft_shape = (*lag_shape[:-1], lag_shape[-1] // 2 + 1)
    low = np.ones(rfft_shape)
    if band_limit == "radial":
        low = filters.radial_half_band_response(lag_shape, _equal_volume_scale(len(lag_shape)))
        power = (1.0 - low) * _round_after_interpolation(lag_shape)
    elif band_limit is not None:
        for axis, m in enumerate(lag_shape):
            response = filters.half_band_response(m)[: rfft_shape[axis]]
            view = [1] * len(lag_shape)
            view[axis] = rfft_shape[axis]
            low = low * response.reshape(view)
        power = 1.0 - low
    else:
        power = low
    power.flat[0] = 0.0
    return np.sqrt(power)


def _equal_volume_scale(dim: int) -> float:
    """How much wider than ``L(|ω|)`` the radial target's low band is: to the separable band's volume.

    The separable low band is about the cube ``|ω_i| < 1/4`` (a ``2^-d`` share of the frequencies);
    ``L(|ω|)`` is about the ball inscribed in it, which holds 79% of the cube's volume in 2D, 52% in 3D
    and 31% in 4D (``V_4 = π²/2``): a hole that small leaves low-band power in the noise, widening its
    band. The ball of the cube's volume has radius ``(1/4) s_d`` with ``s_d = 2 / V_d^(1/d)``, ``V_d``
    the unit ball's volume: 1 in 1D, 1.128 in 2D, 1.241 in 3D, 1.342 in 4D.
    """
    ball = math.pi ** (dim / 2) / math.gamma(dim / 2 + 1)
    return 2.0 / ball ** (1.0 / dim)


def _round_after_interpolation(lag_shape) -> np.ndarray:
    """``sinc⁶(|ω|) / prod_i sinc⁶(ω_i)`` on the rfft grid: the weight that rounds the noise's spectrum.

    Noise interpolated with the quadratic B-spline has the table's power spectrum times the spline's
    squared transfer function ``prod_i sinc⁶(ω_i)`` (sinc³ per axis), which at one ``|ω|`` passes more
    power along the diagonals than along the axes: a round table spectrum gives a square-ish noise
    spectrum. This ratio (1 on the axes, below 1 off them) cancels that in the table's band, so the
    noise's spectrum there is the round ``(1 - L) sinc⁶(|ω|)``.
    """
    rfft_shape = (*lag_shape[:-1], lag_shape[-1] // 2 + 1)
    spline = np.ones(rfft_shape)
    squared = np.zeros(rfft_shape)
    for axis, m in enumerate(lag_shape):
        frequency = (np.fft.rfftfreq(m) if axis == len(lag_shape) - 1 else np.fft.fftfreq(m))
        view = [1] * len(lag_shape)
        view[axis] = rfft_shape[axis]
        spline = spline * np.sinc(frequency).reshape(view) ** 6
        squared = squared + np.square(frequency).reshape(view)
    return np.minimum(np.sinc(np.sqrt(squared)) ** 6 / spline, 1.0)


def _impose_spectrum(spectrum, target, lag_shape, shape):
    """The table with the target amplitude spectrum (over-relaxed) and the phases of `spectrum`."""
    import scipy.fft  # on first use: most of the package's import time
    magnitude = np.abs(spectrum)
    target = target * np.sqrt(np.sum(magnitude**2) / np.sum(target**2))
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(magnitude > 0, target / magnitude, 0.0)
    # spectrum * ratio has the target amplitude and the old phases; the over-relaxation factor
    # overshoots where the spectrum is far from the target, capped so a tiny magnitude cannot blow up.
    relaxed = spectrum * ratio * np.minimum(ratio, 4.0) ** SPECTRAL_RELAXATION
    out = scipy.fft.irfftn(relaxed, s=lag_shape, axes=tuple(range(len(shape))), workers=-1)
    return out[tuple(slice(0, n) for n in shape)]


def _uniform_by_rank(y, bounds, system=None):
    """The table with exactly uniform values (the quantiles of the bounds) in the order of `y`.

    With constraints (a :class:`~stabnoise.constraints.ConstraintSystem`) the pinned values stay, and
    the others take, in their order, the quantiles the pins leave.
    """
    lo, hi = bounds
    quantiles = lo + (np.arange(y.size) + 0.5) * ((hi - lo) / y.size)
    if system is not None and system.pinned.size:
        out = y.ravel().copy()
        out[system.free[np.argsort(out[system.free])]] = system.free_quantiles(quantiles)
        out[system.pinned] = system.pinned_values
        return out.reshape(y.shape)
    out = np.empty(y.size)
    out[np.argsort(y, axis=None)] = quantiles  # deterministic; ties have probability zero
    return out.reshape(y.shape)


def _fit_into_bounds(y, bounds):
    """Centre `y` in the bounds and shrink it to fit if needed (AC is unchanged by both)."""
    lo, hi = bounds
    middle, half = (lo + hi) / 2.0, (hi - lo) / 2.0
    centred = y - y.mean()
    extent = np.abs(centred).max()
    return middle + centred * (min(1.0, half / extent) if extent > 0 else 0.0)


def _spectral(x0, objective: Objective, tracker: _Tracker, system=None) -> tuple[str, bool]:
    w_cs, w_ac, w_bl = objective.weights
    shape = x0.shape
    lag_shape = shape if objective.periodic else tuple(2 * n for n in shape)
    radial = objective.band_limit == "radial"
    target = _target_amplitude(lag_shape, objective.band_limit if w_bl > 0 else None)
    uniform_cs = None  # every rank-mapped table has the same values, hence the same CS
    centre = (objective.bounds[0] + objective.bounds[1]) / 2.0
    equations = system is not None and system.has_equations
    y, phase = x0, "start"
    while True:
        # One FFT serves both the exact AC of this iterate and the spectral step that follows.
        lags, spectrum = measures.lag_products(y - y.mean(), objective.periodic)
        ac = float(np.abs(lags).sum() / lags.flat[0]) - 1.0
        cs = (
            uniform_cs if uniform_cs is not None else measures.cs(y, bounds=objective.bounds, buckets=objective.buckets)
        )
        if phase == "projection" and w_cs > 0 and not equations:
            uniform_cs = cs  # (a projection onto point constraints moves values off the quantiles)
        tracker.record(y, phase, (cs, ac, measures.bl(y, bounds=objective.bounds, band_limit=objective.band_limit)))
        if phase == "projection" and tracker.stalled(phase, without_cs=equations):
            break
        phase = "projection"
        if w_ac > 0 or (radial and w_bl > 0):
            y = _impose_spectrum(spectrum, target, lag_shape, shape)
        # The radial BL is a spectral weight with no large null space to project onto: its step is the
        # target above (the power the round low band leaves), and the polish weighs it exactly.
        if w_bl > 0 and not radial:  # BL measures the table about the centre of its bounds
            y = _shifted(filters.band_limit_projection(_shifted(y, -centre)), centre)
        y = _uniform_by_rank(y, objective.bounds, system) if w_cs > 0 else _fit_into_bounds(y, objective.bounds)
        if system is not None:  # pins set again, the least-norm correction onto the equations
            y = system.project(y, high_pass=w_bl > 0)
    return _polish(tracker.best_table, objective, tracker, system)


def _shifted(y, by: float):
    """``y + by``; `y` itself when `by` is 0, so that tables on bounds centred on 0 keep every bit."""
    return y + by if by else y


def _blas_limited():
    """Limit BLAS threads to :data:`OPTIMIZER_BLAS_THREADS` for one stabilization run (then restore them)."""
    if OPTIMIZER_BLAS_THREADS is None:
        return contextlib.nullcontext()
    load_optimizer_libraries()  # a limit reaches only the libraries loaded when it starts
    return threadpool_limits(limits=OPTIMIZER_BLAS_THREADS, user_api="blas")


def _polish(x, objective: Objective, tracker: _Tracker, system=None) -> tuple[str, bool]:
    """L-BFGS-B on the weighted objective within the bounds, in stages of decreasing AC smoothing.

    With constraints the variables are the free values (pinned ones are fixed), the objective carries
    the constraints' penalty, and every recorded iterate is projected exactly onto the constraints.
    """
    import scipy.optimize  # most of a second to import: only the optimizers need it
    shape = x.shape
    table, variables, recorded = _constrained_views(system, shape)
    message = "converged"
    for smoothing in POLISH_SMOOTHING:
        start = tracker.best_value
        phase = f"polish {smoothing:g}"

        def function(flat, smoothing=smoothing):
            tracker.evaluation()
            value, grad = objective.value_and_gradient(table(flat), smoothing)
            if system is not None:
                penalty, penalty_grad = system.penalty(table(flat))
                value, grad = value + penalty, grad + penalty_grad
            return value, variables(grad)

        try:
            result = scipy.optimize.minimize(
                function,
                variables(tracker.best_table.astype(np.float64)),
                jac=True,
                method="L-BFGS-B",
                bounds=scipy.optimize.Bounds(*objective.bounds),
                callback=lambda flat, phase=phase: _record_until_stalled(tracker, recorded(flat), phase),
                options={"maxiter": 10**9, "maxcor": 10},
            )
            message = f"converged: {result.message}"
        except _Stalled as stalled:
            message = str(stalled)
        if tracker.best_value > start * (1.0 - STAGE_GAIN):
            break
    return message, True


def _constrained_views(system, shape):
    """Maps between a table and an optimizer's variables: ``(table, variables, recorded)``.

    Without constraints the variables are the flat table. With them they are the free values:
    ``table(flat)`` embeds them beside the pinned values, ``variables(array)`` takes the free part of
    a table or a gradient, and ``recorded(flat)`` is the exactly projected table an iterate records.
    """
    if system is None:
        return (lambda flat: flat.reshape(shape)), (lambda array: array.ravel()), (lambda flat: flat.reshape(shape))
    return system.embed, (lambda array: array.ravel()[system.free]), (lambda flat: system.project(system.embed(flat)))


def _record_until_stalled(tracker: _Tracker, table, phase: str) -> None:
    tracker.record(table, phase)
    if tracker.stalled(phase):
        raise _Stalled(f"converged: the objective stopped improving over {PATIENCE} iterations", success=True)


# --- the paper's method -----------------------------------------------------------------------------


def least_squares_problem(objective: Objective, shape):
    """The paper's objective as residuals whose squares sum to it, with a LinearOperator Jacobian.

    Residuals: ``sqrt(f1) (m_j - N/K)`` for the K soft bucket counts (CS), ``sqrt(f2) sqrt(s(r_k))``
    for every offset of the lag grid with ``s(r) = sqrt(r² + ε²) - ε`` (the smoothed AC), and
    ``sqrt(f3) M(X - c)`` (BL, M the down-up operator or the radial low band), where ``f_i`` are the
    objective's weight/scale factors. The Jacobian-vector products use sparse bucket derivatives, FFTs
    and the filters' transposes: no dense matrix.

    Returns
    -------
    residuals : callable ``flat -> (K + L + N,) ndarray``
    jacobian : callable ``flat -> LinearOperator``
    """
    import scipy.sparse  # imported only when a stabilization runs (start-up time)
    import scipy.sparse.linalg
    size = int(np.prod(shape))
    periodic, bounds, k = objective.periodic, objective.bounds, objective.buckets
    roots = np.sqrt(objective.factors)
    eps = AC_SMOOTHING
    centre = (bounds[0] + bounds[1]) / 2.0  # BL measures the table about it
    # BL = ||M(X - c)||² for both band limits; the radial M is symmetric
    radial = objective.band_limit == "radial"
    low_band, low_band_adjoint = (
        (filters.radial_low_band, filters.radial_low_band) if radial else (filters.down_up, filters.down_up_adjoint)
    )
    cache = {}

    def linearize(flat):
        """Everything the residuals and their Jacobian need at `flat` (kept for the last point).

        A fresh dict per point: a Jacobian built at one point keeps its own state.
        """
        last = cache.get("last")
        if last is not None and np.array_equal(last["x"], flat):
            return last
        x = flat.reshape(shape)
        counts, left, right, slope = measures.soft_bucket_counts(x, bounds, k)
        centred = x - x.mean()
        lags, spectrum = measures.lag_products(centred, periodic)
        energy = lags.flat[0]
        r = lags / energy
        r.flat[0] = 0.0
        hypot = np.sqrt(r * r + eps * eps)
        rho = np.sqrt(hypot - eps)
        with np.errstate(divide="ignore", invalid="ignore"):
            # d rho / d r = s'(r) / (2 rho); 0 where r = 0 (offset 0, padding offsets)
            d_rho = np.where(rho > 0, r / (2.0 * hypot * np.where(rho > 0, rho, 1.0)), 0.0)
        columns = np.arange(size)
        cs_jacobian = scipy.sparse.csr_matrix(
            (np.concatenate([-slope, slope]), (np.concatenate([left, right]), np.concatenate([columns, columns]))),
            shape=(k, size),
        )
        cache["last"] = dict(
            x=flat.copy(), counts=counts, cs_jacobian=cs_jacobian, centred=centred, spectrum=spectrum,
            energy=energy, r=r, rho=rho, d_rho=d_rho, low=low_band(_shifted(x, -centre)),
        )
        return cache["last"]

    def residuals(flat):
        c = linearize(flat)
        return np.concatenate([
            roots[0] * (c["counts"] - size / k),
            roots[1] * c["rho"].ravel(),
            roots[2] * c["low"].ravel(),
        ])

    def jacobian(flat):
        c = linearize(flat)
        n_cs, n_ac = k, c["r"].size

        def matvec(v):
            v = np.asarray(v).reshape(shape)
            d_r = measures.autocorrelation_jvp(c["centred"], c["spectrum"], v, c["r"], c["energy"], periodic)
            return np.concatenate([
                roots[0] * (c["cs_jacobian"] @ v.ravel()),
                roots[1] * (c["d_rho"] * d_r).ravel(),
                roots[2] * low_band(v).ravel(),
            ])

        def rmatvec(u):
            u = np.asarray(u).ravel()
            u_cs, u_ac, u_bl = u[:n_cs], u[n_cs : n_cs + n_ac], u[n_cs + n_ac :]
            weights = c["d_rho"] * u_ac.reshape(c["r"].shape)
            grad = roots[0] * (c["cs_jacobian"].T @ u_cs).reshape(shape)
            grad = grad + roots[1] * measures.autocorrelation_vjp(
                c["centred"], c["spectrum"], weights, c["r"], c["energy"]
            )
            return (grad + roots[2] * low_band_adjoint(u_bl.reshape(shape))).ravel()

        return scipy.sparse.linalg.LinearOperator((n_cs + n_ac + size, size), matvec=matvec, rmatvec=rmatvec)

    return residuals, jacobian


def _paper(x0, objective: Objective, tracker: _Tracker, system=None) -> tuple[str, bool]:
    """Scipy's trust-region reflective least squares (Coleman & Li) on the three terms as residuals.

    With constraints the variables are the free values (pinned ones fixed), the constraints' equations
    join the residuals (:meth:`~stabnoise.constraints.ConstraintSystem.penalty_residuals`), and every
    recorded iterate is projected exactly onto the constraints.
    """
    import scipy.optimize  # most of a second to import: only the optimizers need it
    import scipy.sparse.linalg
    shape = x0.shape
    residuals, jacobian = least_squares_problem(objective, shape)
    if system is not None:
        residuals, jacobian = _with_equations(residuals, jacobian, system)
    _, variables, recorded = _constrained_views(system, shape)
    started = []

    def counted_residuals(flat):
        tracker.evaluation()
        return residuals(flat)

    def recorded_jacobian(flat):
        # trf evaluates the Jacobian once per accepted step: that is where an iteration ends.
        if started:
            tracker.record(recorded(flat), "trf")
        started.append(True)
        operator = jacobian(flat)

        # One trust-region step runs many products in lsmr: max_time is checked in each.
        def timed(product):
            return lambda vector: (tracker.check_time(), product(vector))[1]

        return scipy.sparse.linalg.LinearOperator(
            operator.shape, matvec=timed(operator.matvec), rmatvec=timed(operator.rmatvec)
        )

    tracker.record(x0, "start")
    lo, hi = objective.bounds
    # trf needs a strictly feasible start; uniform tables can touch the bounds only by rounding
    start = np.clip(variables(x0), lo + 1e-12 * (hi - lo), hi - 1e-12 * (hi - lo))
    result = scipy.optimize.least_squares(
        counted_residuals, start, jac=recorded_jacobian, bounds=(lo, hi), method="trf", tr_solver="lsmr"
    )
    return f"converged: {result.message}", True


def _with_equations(residuals, jacobian, system):
    """The paper's residuals and Jacobian over the free values, with the constraints' equations appended."""
    import scipy.sparse.linalg

    equations = system.penalty_jacobian()

    def constrained_residuals(free):
        table = system.embed(free)
        return np.concatenate([residuals(table.ravel()), system.penalty_residuals(table)])

    def constrained_jacobian(free):
        operator = jacobian(system.embed(free).ravel())

        def matvec(v):
            full = np.zeros(system.size)
            full[system.free] = np.asarray(v).ravel()
            return np.concatenate([operator.matvec(full), equations @ np.asarray(v).ravel()])

        def rmatvec(u):
            u = np.asarray(u).ravel()
            head = u[: operator.shape[0]]
            return operator.rmatvec(head)[system.free] + equations.T @ u[operator.shape[0]:]

        rows = operator.shape[0] + equations.shape[0]
        return scipy.sparse.linalg.LinearOperator((rows, system.free.size), matvec=matvec, rmatvec=rmatvec)

    return constrained_residuals, constrained_jacobian


# --- the front door --------------------------------------------------------------------------------


def _check_weights(weights):
    try:
        if isinstance(weights, (str, bytes)):  # "114" would iterate as (1, 1, 4)
            raise TypeError
        values = tuple(float(w) for w in weights)
    except (TypeError, ValueError):
        values = ()
    if len(values) != 3 or not all(np.isfinite(values)):
        raise InputError(f"weights must be three finite numbers (w_cs, w_ac, w_bl); got {describe(weights)}")
    if min(values) < 0:
        raise InputError(f"weights must not be negative; got {values}")
    if not any(values):
        raise InputError(f"weights must not all be zero; got {values}")
    if max(values) > MAX_WEIGHT:
        raise InputError(
            f"weights {values}: each must be at most {MAX_WEIGHT:g} (beyond, the objective's products and sums "
            f"leave float64's range); scale the three together, only their ratios matter"
        )
    return values


def _check_width(bounds):
    low, high = WIDTH_RANGE
    with np.errstate(over="ignore"):
        width = bounds[1] - bounds[0]
    if not low <= width <= high:
        raise InputError(
            f"bounds [{bounds[0]:g}, {bounds[1]:g}] have width {width:g}; the stabilizer needs a width from "
            f"{low:g} to {high:g} (rescale the table into such bounds, and back afterwards)"
        )
    return bounds


def _check_limit(value, name, integer):
    if value is None:
        return None
    kinds = (int, np.integer) if integer else (int, float, np.integer, np.floating)
    if isinstance(value, bool) or not isinstance(value, kinds) or not value > 0 or not np.isfinite(float(value)):
        kind = "a whole number" if integer else "a number of seconds"
        raise InputError(f"{name} must be {kind} greater than 0, or None; got {describe(value)}")
    return int(value) if integer else float(value)


def _is_shape(value) -> bool:
    return isinstance(value, (tuple, list)) and all(
        isinstance(n, (int, np.integer)) and not isinstance(n, bool) for n in value
    )


def _check_shape(shape) -> tuple[int, ...]:
    shape = tuple(int(n) for n in shape)
    if len(shape) not in SUPPORTED_DIMS:
        raise InputError(f"shape must have {min(SUPPORTED_DIMS)} to {max(SUPPORTED_DIMS)} sizes; got {shape}")
    if any(n < MIN_SIZE or n % 2 for n in shape):
        raise InputError(f"shape sizes must be even and at least {MIN_SIZE}; got {shape}")
    return shape


def working_memory(shape, periodic: bool) -> int:
    """Estimated peak bytes of stabilizing a table of `shape` (within a factor of about 1.5)."""
    size = int(np.prod([int(n) for n in shape], dtype=object))
    lag_values = size if periodic else size * 2 ** len(shape)
    return size * _BYTES_PER_VALUE + lag_values * _BYTES_PER_LAG


def _check_memory(shape, periodic: bool) -> None:
    """Refuse, before allocating anything, a table whose stabilization would not fit in memory."""
    needed, available = working_memory(shape, periodic), available_memory()
    if available is not None and needed > available:
        raise InputError(
            f"a table of shape {tuple(shape)} needs about {needed / 2**30:,.1f} GiB to stabilize; "
            f"{available / 2**30:,.1f} GiB of memory are available"
        )


def _initial_table(initial_or_shape, rng, bounds, periodic):
    """The starting table: given, or uniform random in the bounds for a shape. Returns (table, seed)."""
    generator = as_generator(rng)  # checked even when a table is given: a bad rng is a mistake anyway
    if _is_shape(initial_or_shape):
        shape = _check_shape(initial_or_shape)
        _check_memory(shape, periodic)
        seed = int(rng) if isinstance(rng, (int, np.integer)) else None
        return generator.uniform(bounds[0], bounds[1], shape), seed
    table = check_table_values(initial_or_shape, name="initial table")
    if min(table.shape) < MIN_SIZE:
        raise InputError(f"initial table sizes must be at least {MIN_SIZE}; got shape {table.shape}")
    _check_memory(table.shape, periodic)
    check_within_bounds(table, bounds, name="initial table")
    return table, None


def _check_buckets(size: int, buckets, w_cs: float) -> int:
    k = measures.bucket_count(size, buckets)
    if w_cs > 0 and k < 2:
        raise InputError(
            f"CS needs at least 2 buckets, and a table of {size} values gets {k} (buckets={buckets!r}; "
            f"default N // {measures.VALUES_PER_BUCKET}): one bucket holds every value, so CS is always 0. "
            f"Give buckets >= 2, a larger table, or weights with w_cs = 0"
        )
    return k


def _inside_bounds(table: np.ndarray, bounds) -> np.ndarray:
    """`table` clipped to the bounds in its own dtype, to the nearest representable values inside.

    In float32 the bound itself may not be representable (float32(-0.1) < -0.1): clipping to it would
    leave the value outside; the next float32 towards the inside is used instead.
    """
    lo, hi = (np.asarray(bound, dtype=table.dtype) for bound in bounds)
    # compared as Python floats: numpy would round a Python float to float32 before comparing
    if float(lo) < bounds[0]:
        lo = np.nextafter(lo, np.asarray(np.inf, dtype=table.dtype))
    if float(hi) > bounds[1]:
        hi = np.nextafter(hi, np.asarray(-np.inf, dtype=table.dtype))
    return np.clip(table, lo, hi)


def stabilize(
    initial_or_shape,
    *,
    weights=None,
    bounds=None,
    periodic=None,
    band_limit=None,
    preset: str = "default",
    method: str = "spectral",
    rng=None,
    buckets=None,
    max_iter=None,
    max_time=None,
    callback=None,
    constraints=None,
    compare_unconstrained: bool = True,
) -> StabilizationResult:
    """Stabilize a random-number table (Yoon & Lee 2007, eq. 7).

    Parameters
    ----------
    initial_or_shape : tuple of int, array_like, Table or StabilizationResult
        A shape (1 to 4 even sizes, each at least 4) to start from a uniform random table, or the
        initial table itself (inside the bounds). A :class:`~stabnoise.Table` (a table file) or an
        earlier result lends what it declares as defaults: bounds, kind of AC, band limit, constraints.
    weights : (float, float, float), optional
        w1, w2, w3 of CS, AC and BL; from 0 to :data:`MAX_WEIGHT`, not all zero. Default: the preset's.
    bounds : (float, float), optional
        Value bounds of the table (box constraints), of a width within :data:`WIDTH_RANGE`. Default:
        the table's declared bounds, else the preset's.
    periodic : bool, optional
        Circular (True) or zero-padded (False) autocorrelation in AC. Default: the table's declared
        kind, else the preset's.
    band_limit : {"separable", "radial"}, optional
        The band limit of BL (:func:`stabnoise.measures.bl`) and of the spectral target: a square hole
        in the spectrum, or a round one. Default: the table's declared band limit, else the preset's
        (for a 1D table always "separable": it has no directions to be isotropic in, and the paper's
        band limit reaches a lower BL there).
    preset : {"default", "separable", "isotropic", "paper"}
        See the module notes: "default" (= "isotropic", the radial band limit) and "separable" normalize
        the terms, "paper" uses them raw.
    method : {"spectral", "paper"}
        The fast default or the paper's trust-region reflective least squares.
    rng : None, int >= 0, numpy.random.SeedSequence or numpy.random.Generator
        Source of the random initial table when a shape is given.
    buckets : int, optional
        Number of CS buckets (at least 2 when w_cs > 0); default N // 5.
    max_iter : int, optional
        Stop after this many iterations.
    max_time : float, optional
        Stop after this many seconds (checked between function evaluations).
    callback : callable, optional
        ``callback(iterate)`` after every iteration with an :class:`Iterate`; return True to stop.
    constraints : Constraints or dict, optional
        Values the table must hold (:class:`stabnoise.constraints.Constraints`, or its ``as_dict()``):
        pinned lattice values, kept exactly, and values and gradients of the table's quadratic B-spline
        noise at points, kept to rounding. Both methods keep them: the spectral one projects every
        iterate onto them (its rank map leaves pinned values alone), the polish and the paper's
        method fix the pinned values, add the equations as residuals and record each iterate's
        exact projection; the values no constraint touches then even the histogram (CS). They are
        checked before the run (values the bounds cannot reach, two values for one lattice point,
        more equations than values, contradictions, NaN). Default: the
        constraints the table declares (a loaded file, an earlier result), else none; pass
        ``Constraints()`` to drop declared ones.
    compare_unconstrained : bool
        With constraints, also stabilize the same initial table without them and report its measures
        and time beside (``constraint_report``): what the constraints cost.

    Returns
    -------
    StabilizationResult
        The best table found. Ctrl-C (KeyboardInterrupt) during the run stops it cleanly and returns
        the best table so far, with ``success=False``, ``interrupted=True`` and a message saying so;
        during the final measures it measures the table again (a second Ctrl-C then propagates).

    Raises
    ------
    InputError
        For any bad argument, and before any work for a table whose estimated working memory
        (:func:`working_memory`) exceeds the memory available.

    Notes
    -----
    During the run (projections, the polish, the paper's method) BLAS runs on
    :data:`OPTIMIZER_BLAS_THREADS` threads; `callback` runs there too. The caller's own limits apply
    everywhere else and are restored after each call.
    """
    preset_name = check_choice(preset, tuple(PRESETS), name="preset")
    chosen = PRESETS[preset_name]
    method = check_choice(method, METHODS, name="method")
    if not _is_shape(initial_or_shape):
        # a table keeps what it declares (a file, an earlier result): its bounds, kind of AC, band limit, constraints
        declared = as_table(initial_or_shape, name="initial table")
        initial_or_shape = declared.values
        bounds = declared.bounds if bounds is None else bounds
        periodic = declared.periodic if periodic is None else periodic
        band_limit = declared.band_limit if band_limit is None else band_limit
        constraints = declared.constraints if constraints is None else constraints
    weights = _check_weights(chosen.weights if weights is None else weights)
    bounds = _check_width(check_bounds(chosen.bounds if bounds is None else bounds))
    periodic = chosen.periodic if periodic is None else measures.check_periodic(periodic)
    preset_band_limit = band_limit is None
    band_limit = measures.check_band_limit(chosen.band_limit if band_limit is None else band_limit)
    max_iter = _check_limit(max_iter, "max_iter", integer=True)
    max_time = _check_limit(max_time, "max_time", integer=False)
    if callback is not None and not callable(callback):
        raise InputError(f"callback must be callable or None; got {describe(callback)}")

    constraints = _check_constraints(constraints)
    initial, seed = _initial_table(initial_or_shape, rng, bounds, periodic)
    if preset_band_limit and initial.ndim == 1:
        # a 1D table has no directions: the isotropic presets keep the paper's band limit there, whose
        # exact projection reaches a far lower BL (an explicit band_limit="radial" is honoured)
        band_limit = "separable"
    with _blas_limited():  # the constraints' small dense factorizations, too
        system = None if constraints is None else constraints.system(initial.shape, bounds)
        start = initial.astype(np.float64) if system is None else system.project(initial)  # refuses infeasible ones
    k = _check_buckets(initial.size, buckets, weights[0])
    scales = (
        measures.expected_terms(initial.shape, bounds=bounds, periodic=periodic, buckets=k, band_limit=band_limit)
        if chosen.normalized
        else (1.0, 1.0, 1.0)
    )
    objective = Objective(
        weights=weights, scales=tuple(scales), bounds=bounds, periodic=periodic, buckets=k, band_limit=band_limit
    )
    tracker = _Tracker(objective, max_iter, max_time, callback, initial.dtype)
    run = _spectral if method == "spectral" else _paper
    interrupted = False
    try:
        with _blas_limited():  # the whole run: its projections' small matrix products too
            try:
                message, success = run(start, objective, tracker, system)
            except _Stop as stop:
                message, success = str(stop), stop.success
            if system is not None and k >= 2 and weights[0] > 0 and tracker.best_table is not None:
                # The projections leave the histogram uneven near the constraints, and CS weighs too
                # little in the objective for the methods to even it: the values no constraint touches
                # even it (AC and BL change by about 0.1%, so this table is the result even when its
                # objective is a little higher than the best iterate's).
                tracker.record(system.even_histogram(tracker.best_table, k), "histogram", last=True)
    except KeyboardInterrupt:
        message, success = f"interrupted after {tracker.nit} iterations; returning the best table so far", False
        interrupted = True

    def measured():
        """The best table inside the bounds, and the measures of the initial and the best table."""
        best = initial if tracker.best_table is None else tracker.best_table  # None: interrupted at once
        table = _inside_bounds(best, bounds)  # rounding only: every iterate is inside the bounds
        options = {"bounds": bounds, "periodic": periodic, "buckets": k, "band_limit": band_limit}
        return table, measures.measure(initial, **options), measures.measure(table, **options)

    try:
        table, before, after = measured()
    except KeyboardInterrupt:
        # Ctrl-C after the run: the table is there, only its measures were cut short; measure it again.
        if not interrupted:
            message = f"interrupted after {tracker.nit} iterations; returning the best table so far"
        success, interrupted = False, True
        table, before, after = measured()
    parameters = {
        "shape": list(initial.shape),
        "seed": seed,
        "weights": list(weights),
        "scales": list(scales),
        "bounds": list(bounds),
        "periodic": periodic,
        "band_limit": after.band_limit,
        "buckets": k,
        "method": method,
        "preset": preset_name,
        "max_iter": max_iter,
        "max_time": max_time,
        "stabnoise_version": __version__,
        "kernels": kernel_identity(),
    }
    report = None
    if system is not None:
        parameters["constraints"] = constraints.as_dict()
        reference = None
        if compare_unconstrained and not interrupted:
            options = dict(weights=weights, bounds=bounds, periodic=periodic, band_limit=band_limit, preset=preset_name,
                           method=method, buckets=k, max_iter=max_iter, max_time=max_time)
            reference = stabilize(initial, constraints=Constraints(), compare_unconstrained=False, **options)
        beside = (reference.after, reference.elapsed) if reference else (None, None)
        report = constraint_report(system, table, *beside)
    return StabilizationResult(
        table=table,
        before=before,
        after=after,
        objective_before=objective.value((before.cs, before.ac, before.bl)),
        objective_after=objective.value((after.cs, after.ac, after.bl)),
        history=tracker.history,
        nit=tracker.nit,
        nfev=tracker.nfev,
        elapsed=tracker.elapsed(),
        success=success,
        interrupted=interrupted,
        message=message,
        parameters=parameters,
        constraint_report=report,
    )


def _check_constraints(constraints) -> Constraints | None:
    """`constraints` as Constraints, or None when there are none."""
    if isinstance(constraints, dict):
        constraints = Constraints.from_dict(constraints)
    if constraints is not None and not isinstance(constraints, Constraints):
        raise InputError(
            f"constraints must be a stabnoise.constraints.Constraints, its as_dict(), or None; "
            f"got {describe(constraints)}"
        )
    return constraints if constraints is not None and len(constraints) else None
