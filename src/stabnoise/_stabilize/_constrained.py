"""The constrained steps: the optimizers' variables (the free values), the paper's equations, the even histogram."""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np

from .. import measures
from ..constraints._system import slots_left
from ._constants import HISTOGRAM_GAIN, HISTOGRAM_HALVINGS, HISTOGRAM_ROUNDS, SLOPE_FLOOR

if TYPE_CHECKING:
    from numpy.typing import ArrayLike
    from scipy.sparse.linalg import LinearOperator

    from ..constraints import ConstraintSystem
    from ._objective import Jacobian, Residuals

#: An array to an array: a table from an optimizer's variables, or the variables of a table or gradient.
_Map = Callable[[np.ndarray], np.ndarray]

__all__ = ["constrained_views", "even_histogram", "with_equations"]


def constrained_views(system: ConstraintSystem | None, shape: tuple[int, ...]) -> tuple[_Map, _Map, _Map]:
    """Maps between a table and an optimizer's variables: ``(table, variables, recorded)``.

    Without constraints the variables are the flat table. With them they are the free values:
    ``table(flat)`` embeds them beside the pinned values, ``variables(array)`` takes the free part of
    a table or a gradient, and ``recorded(flat)`` is the exactly projected table an iterate records.
    """
    if system is None:
        return (lambda flat: flat.reshape(shape)), (lambda array: array.ravel()), (lambda flat: flat.reshape(shape))
    return system.embed, (lambda array: array.ravel()[system.free]), (lambda flat: system.project(system.embed(flat)))


def with_equations(residuals: Residuals, jacobian: Jacobian, system: ConstraintSystem) -> tuple[Residuals, Jacobian]:
    """The paper's residuals and Jacobian over the free values, with the constraints' equations appended."""
    import scipy.sparse.linalg

    equations = system.penalty_jacobian()

    def constrained_residuals(free: np.ndarray) -> np.ndarray:
        table = system.embed(free)
        return np.concatenate([residuals(table.ravel()), system.penalty_residuals(table)])

    def constrained_jacobian(free: np.ndarray) -> LinearOperator:
        operator = jacobian(system.embed(free).ravel())

        def matvec(v: ArrayLike) -> np.ndarray:
            full = np.zeros(system.size)
            full[system.free] = np.asarray(v).ravel()
            return np.concatenate([operator.matvec(full), equations @ np.asarray(v).ravel()])

        def rmatvec(u: ArrayLike) -> np.ndarray:
            u = np.asarray(u).ravel()
            head = u[: operator.shape[0]]
            return operator.rmatvec(head)[system.free] + equations.T @ u[operator.shape[0] :]

        rows = operator.shape[0] + equations.shape[0]
        return scipy.sparse.linalg.LinearOperator((rows, system.free.size), matvec=matvec, rmatvec=rmatvec)

    return constrained_residuals, constrained_jacobian


def even_histogram(system: ConstraintSystem, table: ArrayLike, buckets: int) -> np.ndarray:
    """`table` with an even histogram again (CS near 0), moving only values no constraint touches.

    `system` is the table's :class:`~stabnoise.constraints.ConstraintSystem` and `buckets` the number
    of CS buckets.

    The projection onto the point constraints moves the values around them off the uniform
    quantiles (and holds some at a bound), which leaves some CS buckets a value or two too full
    and others too empty; the optimizers weigh CS too little to undo that. The values neither
    pinned nor in an equation (not in ``system.support``) can move without changing any constraint's
    residual, by one bit even. Two steps move them:

    1. A rank map with the others held: every held value takes the quantile slot nearest to it,
       and the movable values, in their order, the quantiles left (the counts are then right to
       within the held values' offsets from their slots, a fraction of a bucket each).
    2. Gauss-Newton rounds on CS over the movable values. Moving value ``i`` by ``d_i`` moves
       ``s_i d_i`` of its weight between the two buckets it lies in (``s_i`` the slope of
       :func:`stabnoise.measures.cs`'s kernel there), so the least-norm moves that cancel the
       buckets' excess ``r`` solve a weighted path Laplacian ``J Jᵀ y = -r``, tridiagonal (one
       solve carries an excess across any number of buckets), with ``d = Jᵀ y``; a step that does
       not lower CS is halved.

    The moves are a few quantile spacings at most: AC and BL change by about 0.1%.

    Returns the table (float64, the shape of `table`) with the lower CS of the two steps' result
    and `table` itself.
    """
    x = np.array(table, dtype=np.float64).reshape(-1)
    movable = np.ones(system.size, dtype=bool)
    movable[system.pinned] = False
    if system.has_equations:
        movable[system.support] = False
    if not movable.any() or buckets < 2:
        return x.reshape(system.shape)
    lo, hi = system.bounds
    spacing = system.width / system.size
    quantiles = lo + (np.arange(system.size) + 0.5) * spacing
    held = np.sort(x[~movable])
    nearest = np.clip(np.rint((held - lo) / spacing - 0.5).astype(np.int64), 0, system.size - 1)
    ranked = x.copy()
    indices = np.flatnonzero(movable)
    ranked[indices[np.argsort(x[indices], kind="stable")]] = quantiles[slots_left(system.size, nearest)]
    ranked = _gauss_newton_cs(system, ranked, movable, buckets)
    before, after = (measures.cs(t, bounds=system.bounds, buckets=buckets) for t in (x, ranked))
    return (ranked if after < before else x).reshape(system.shape)


def _gauss_newton_cs(system: ConstraintSystem, x: np.ndarray, movable: np.ndarray, buckets: int) -> np.ndarray:
    """Gauss-Newton rounds on CS over the `movable` values (see :func:`even_histogram`)."""
    from scipy.linalg import solveh_banded  # imported only when constraints are used (start-up time)

    target = system.size / buckets
    best = measures.cs(x, bounds=system.bounds, buckets=buckets)
    # Past the outer bucket centres the kernel is reflected and a value has no slope: one moved
    # there could never move back. Values inside stay inside (those already there do not move).
    lo, hi = system.bounds
    half = 0.5 * system.width / buckets
    inner = (lo + half, hi - half)
    limits = np.where(x < inner[0], x, inner[0]), np.where(x > inner[1], x, inner[1])
    for _ in range(HISTOGRAM_ROUNDS):
        counts, left, right, slope = measures.soft_bucket_counts(x, system.bounds, buckets)
        left, right, slope = left[movable], right[movable], slope[movable]
        # The kernel's slope is 0 at a bucket's centre, so a value there looks unmovable to the
        # linear model; a floor (the mean slope over a bucket, SLOPE_FLOOR of the largest) lets it
        # move, and the halving below keeps only steps that lower CS. A value past an outer
        # bucket centre has no slope at all (the kernel is reflected there).
        slope = np.maximum(slope, SLOPE_FLOOR * 2.0 * buckets / system.width)
        weight = np.where(left != right, slope * slope, 0.0)
        diagonal = np.bincount(left, weight, buckets) + np.bincount(right, weight, buckets)
        coupling = -np.bincount(left, weight, buckets)[:-1]  # (j, j + 1): the values between them
        # J Jᵀ is singular along the constant vector, which the excess (summing to 0) leaves alone
        ridge = 1e-12 * diagonal.max(initial=0.0) + np.finfo(float).tiny
        y = solveh_banded(np.stack([np.concatenate([[0.0], coupling]), diagonal + ridge]), target - counts)
        step = np.zeros(system.size)
        step[movable] = np.where(left != right, slope * (y[right] - y[left]), 0.0)
        for _halving in range(HISTOGRAM_HALVINGS):
            candidate = np.clip(x + step, *limits)
            value = measures.cs(candidate, bounds=system.bounds, buckets=buckets)
            if value < best:
                break
            step *= 0.5
        else:
            break
        gain, x, best = best - value, candidate, value
        if gain <= HISTOGRAM_GAIN * best:
            break
    return x
