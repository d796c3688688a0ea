"""The paper's method: trust-region reflective least squares (Coleman & Li) on the three terms."""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np

from ._constrained import constrained_views, with_equations
from ._objective import Objective, least_squares_problem
from ._tracker import Tracker

if TYPE_CHECKING:
    from scipy.sparse.linalg import LinearOperator

    from ..constraints import ConstraintSystem

__all__ = ["paper"]


def paper(
    x0: np.ndarray, objective: Objective, tracker: Tracker, system: ConstraintSystem | None = None
) -> tuple[str, bool]:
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
        residuals, jacobian = with_equations(residuals, jacobian, system)
    _, variables, recorded = constrained_views(system, shape)
    started: list[bool] = []

    def counted_residuals(flat: np.ndarray) -> np.ndarray:
        tracker.evaluation()
        return residuals(flat)

    def recorded_jacobian(flat: np.ndarray) -> LinearOperator:
        # trf evaluates the Jacobian once per accepted step: that is where an iteration ends.
        if started:
            tracker.record(recorded(flat), "trf")
        started.append(True)
        operator = jacobian(flat)

        # One trust-region step runs many products in lsmr: max_time is checked in each.
        def timed(product: Callable[[np.ndarray], np.ndarray]) -> Callable[[np.ndarray], np.ndarray]:
            # (the tuple runs the check, which returns nothing, before the product)
            return lambda vector: (tracker.check_time(), product(vector))[1]  # type: ignore[func-returns-value]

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
