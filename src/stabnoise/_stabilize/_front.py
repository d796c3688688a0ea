"""The front door: :func:`stabilize` checks its arguments, builds the objective and runs a method."""

from __future__ import annotations

import contextlib
import dataclasses
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

# threadpoolctl ships no type information
from threadpoolctl import threadpool_limits  # type: ignore[import-untyped, import-not-found, unused-ignore]

from .. import measures
from .._platform import kernel_identity, load_optimizer_libraries
from .._validation import InputError, check_bounds, check_choice, describe
from .._version import __version__
from ..constraints import Constraints, constraint_report
from ..table import as_table
from . import _constants
from ._checks import (
    check_buckets,
    check_constraints,
    check_limit,
    check_weights,
    check_width,
    initial_table,
    is_shape,
)
from ._constants import METHODS, PRESETS
from ._constrained import even_histogram
from ._objective import Objective
from ._paper import paper
from ._result import StabilizationResult
from ._spectral import spectral
from ._tracker import Iterate, Stop, Tracker

if TYPE_CHECKING:
    from ..constraints import ConstraintSystem
    from ..noise.base import Seed

#: A method: from the start table, with the objective, the tracker and the constraints' system (or None),
#: its message and whether it finished by its own criterion.
Method = Callable[[np.ndarray, Objective, Tracker, "ConstraintSystem | None"], tuple[str, bool]]
#: The best table with the measures of the initial one and its own; and the message, success, interrupted.
_Measured = tuple[tuple[np.ndarray, measures.Measures, measures.Measures], tuple[str, bool, bool]]

__all__ = ["RUNS", "stabilize"]

#: The methods (:data:`METHODS`) by name: each runs from the start table and returns its message and
#: whether it finished by its own criterion, or raises :class:`~._tracker.Stop`.
RUNS: dict[str, Method] = {"spectral": spectral, "paper": paper}


@dataclasses.dataclass(frozen=True)
class _Settings:
    """The checked arguments of one run: the preset's defaults filled in, a declared table's kept."""

    preset: str
    normalized: bool
    method: str
    weights: tuple[float, float, float]
    bounds: tuple[float, float]
    periodic: bool
    band_limit: str
    preset_band_limit: bool  # whether the band limit is the preset's (for a 1D table: "separable")
    max_iter: int | None
    max_time: float | None
    callback: Callable[[Iterate], object] | None
    constraints: Constraints | None


def stabilize(
    initial_or_shape: Any,
    *,
    weights: Sequence[float] | None = None,
    bounds: Sequence[float] | None = None,
    periodic: bool | None = None,
    band_limit: str | None = None,
    preset: str = "default",
    method: str = "spectral",
    rng: Seed = None,
    buckets: int | None = None,
    max_iter: int | None = None,
    max_time: float | None = None,
    callback: Callable[[Iterate], object] | None = None,
    constraints: Constraints | dict[str, Any] | None = None,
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
    settings, initial_or_shape = _settings(
        initial_or_shape,
        weights=weights,
        bounds=bounds,
        periodic=periodic,
        band_limit=band_limit,
        preset=preset,
        method=method,
        max_iter=max_iter,
        max_time=max_time,
        callback=callback,
        constraints=constraints,
    )
    initial, seed = initial_table(initial_or_shape, rng, settings.bounds, settings.periodic)
    if settings.preset_band_limit and initial.ndim == 1:
        # a 1D table has no directions: the isotropic presets keep the paper's band limit there, whose
        # exact projection reaches a far lower BL (an explicit band_limit="radial" is honoured)
        settings = dataclasses.replace(settings, band_limit="separable")
    with _blas_limited():  # the constraints' small dense factorizations, too
        system = None if settings.constraints is None else settings.constraints.system(initial.shape, settings.bounds)
        start = initial.astype(np.float64) if system is None else system.project(initial)  # refuses infeasible ones
    objective = _objective(settings, initial.shape, check_buckets(initial.size, buckets, settings.weights[0]))
    tracker = Tracker(objective, settings.max_iter, settings.max_time, settings.callback, initial.dtype)
    outcome = _run(RUNS[settings.method], start, objective, tracker, system)
    (table, before, after), (message, success, interrupted) = _measured(initial, objective, tracker, outcome)
    parameters = _parameters(settings, objective, initial.shape, seed, after)
    report = None
    if system is not None:
        # a system is built only from constraints
        parameters["constraints"] = settings.constraints.as_dict()  # type: ignore[union-attr]
        reference = None
        if compare_unconstrained and not interrupted:
            reference = _unconstrained(initial, settings, objective)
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


def _settings(
    initial_or_shape: Any,
    *,
    weights: object,
    bounds: object,
    periodic: object,
    band_limit: object,
    preset: object,
    method: object,
    max_iter: object,
    max_time: object,
    callback: object,
    constraints: object,
) -> tuple[_Settings, Any]:
    """The checked arguments of :func:`stabilize`, and the table or shape to start from.

    A table that declares its bounds, kind of AC, band limit and constraints lends them as defaults;
    its values are then the start.
    """
    preset_name = check_choice(preset, tuple(PRESETS), name="preset")
    chosen = PRESETS[preset_name]
    method = check_choice(method, METHODS, name="method")
    if not is_shape(initial_or_shape):
        # a table keeps what it declares (a file, an earlier result): its bounds, kind of AC, band limit, constraints
        declared = as_table(initial_or_shape, name="initial table")
        initial_or_shape = declared.values
        bounds = declared.bounds if bounds is None else bounds
        periodic = declared.periodic if periodic is None else periodic
        band_limit = declared.band_limit if band_limit is None else band_limit
        constraints = declared.constraints if constraints is None else constraints
    weights = check_weights(chosen.weights if weights is None else weights)
    bounds = check_width(check_bounds(chosen.bounds if bounds is None else bounds))
    periodic = chosen.periodic if periodic is None else measures.check_periodic(periodic)
    preset_band_limit = band_limit is None
    band_limit = measures.check_band_limit(chosen.band_limit if band_limit is None else band_limit)
    max_iter = check_limit(max_iter, "max_iter", integer=True)
    max_time = check_limit(max_time, "max_time", integer=False)
    if callback is not None and not callable(callback):
        raise InputError(f"callback must be callable or None; got {describe(callback)}")

    settings = _Settings(
        preset=preset_name,
        normalized=chosen.normalized,
        method=method,
        weights=weights,
        bounds=bounds,
        periodic=periodic,
        band_limit=band_limit,
        preset_band_limit=preset_band_limit,
        max_iter=max_iter,
        max_time=max_time,
        callback=callback,
        constraints=check_constraints(constraints),
    )
    return settings, initial_or_shape


def _objective(settings: _Settings, shape: tuple[int, ...], buckets: int) -> Objective:
    """The run's objective for tables of `shape`: the terms normalized by their random values, or raw."""
    scales = (
        measures.expected_terms(
            shape, bounds=settings.bounds, periodic=settings.periodic, buckets=buckets, band_limit=settings.band_limit
        )
        if settings.normalized
        else (1.0, 1.0, 1.0)
    )
    return Objective(
        weights=settings.weights,
        scales=scales,
        bounds=settings.bounds,
        periodic=settings.periodic,
        buckets=buckets,
        band_limit=settings.band_limit,
    )


def _run(
    method: Method, start: np.ndarray, objective: Objective, tracker: Tracker, system: ConstraintSystem | None
) -> tuple[str, bool, bool]:
    """Run `method` (a row of :data:`RUNS`) from `start`: ``(message, success, interrupted)``.

    With constraints, the best table's histogram is evened last. Ctrl-C stops the run; the tracker
    keeps the best table so far.
    """
    k, w_cs = objective.buckets, objective.weights[0]
    interrupted = False
    try:
        with _blas_limited():  # the whole run: its projections' small matrix products too
            try:
                message, success = method(start, objective, tracker, system)
            except Stop as stop:
                message, success = str(stop), stop.success
            if system is not None and k >= 2 and w_cs > 0 and tracker.best_table is not None:
                # The projections leave the histogram uneven near the constraints, and CS weighs too
                # little in the objective for the methods to even it: the values no constraint touches
                # even it (AC and BL change by about 0.1%, so this table is the result even when its
                # objective is a little higher than the best iterate's).
                tracker.record(even_histogram(system, tracker.best_table, k), "histogram", last=True)
    except KeyboardInterrupt:
        message, success = f"interrupted after {tracker.nit} iterations; returning the best table so far", False
        interrupted = True
    return message, success, interrupted


def _measured(
    initial: np.ndarray, objective: Objective, tracker: Tracker, outcome: tuple[str, bool, bool]
) -> _Measured:
    """``((table, before, after), outcome)``: the best table inside the bounds and the measures of both.

    Ctrl-C while measuring marks the run interrupted and measures again (a second one propagates).
    """
    message, success, interrupted = outcome

    def measured() -> tuple[np.ndarray, measures.Measures, measures.Measures]:
        """The best table inside the bounds, and the measures of the initial and the best table."""
        best = initial if tracker.best_table is None else tracker.best_table  # None: interrupted at once
        table = _inside_bounds(best, objective.bounds)  # rounding only: every iterate is inside the bounds
        options: dict[str, Any] = {
            "bounds": objective.bounds,
            "periodic": objective.periodic,
            "buckets": objective.buckets,
            "band_limit": objective.band_limit,
        }
        return table, measures.measure(initial, **options), measures.measure(table, **options)

    try:
        return measured(), outcome
    except KeyboardInterrupt:
        # Ctrl-C after the run: the table is there, only its measures were cut short; measure it again.
        if not interrupted:
            message = f"interrupted after {tracker.nit} iterations; returning the best table so far"
        return measured(), (message, False, True)


def _parameters(
    settings: _Settings, objective: Objective, shape: tuple[int, ...], seed: int | None, after: measures.Measures
) -> dict[str, Any]:
    """Every parameter of the run, as :attr:`StabilizationResult.parameters` holds them."""
    return {
        "shape": list(shape),
        "seed": seed,
        "weights": list(settings.weights),
        "scales": list(objective.scales),
        "bounds": list(settings.bounds),
        "periodic": settings.periodic,
        "band_limit": after.band_limit,
        "buckets": objective.buckets,
        "method": settings.method,
        "preset": settings.preset,
        "max_iter": settings.max_iter,
        "max_time": settings.max_time,
        "stabnoise_version": __version__,
        "kernels": kernel_identity(),
    }


def _unconstrained(initial: np.ndarray, settings: _Settings, objective: Objective) -> StabilizationResult:
    """The same run from the same initial table without the constraints (what they cost)."""
    options: dict[str, Any] = dict(
        weights=settings.weights,
        bounds=settings.bounds,
        periodic=settings.periodic,
        band_limit=settings.band_limit,
        preset=settings.preset,
        method=settings.method,
        buckets=objective.buckets,
        max_iter=settings.max_iter,
        max_time=settings.max_time,
    )
    return stabilize(initial, constraints=Constraints(), compare_unconstrained=False, **options)


def _blas_limited() -> contextlib.AbstractContextManager[object]:
    """Limit BLAS threads to :data:`OPTIMIZER_BLAS_THREADS` for one stabilization run (then restore them).

    The limit is read from the constants' module when the run starts, so that a change there (a
    benchmark of the thread count) takes effect.
    """
    if _constants.OPTIMIZER_BLAS_THREADS is None:
        return contextlib.nullcontext()
    load_optimizer_libraries()  # a limit reaches only the libraries loaded when it starts
    return threadpool_limits(limits=_constants.OPTIMIZER_BLAS_THREADS, user_api="blas")


def _inside_bounds(table: np.ndarray, bounds: Sequence[float]) -> np.ndarray:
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
