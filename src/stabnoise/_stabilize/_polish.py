"""The polish: L-BFGS-B on the exact weighted objective, in stages of decreasing AC smoothing."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ._constants import PATIENCE, POLISH_SMOOTHING, STAGE_GAIN
from ._constrained import constrained_views
from ._objective import Objective
from ._tracker import Stalled, Tracker

if TYPE_CHECKING:
    from ..constraints import ConstraintSystem

__all__ = ["polish"]


def polish(
    x: np.ndarray, objective: Objective, tracker: Tracker, system: ConstraintSystem | None = None
) -> tuple[str, bool]:
    """L-BFGS-B on the weighted objective within the bounds, in stages of decreasing AC smoothing.

    With constraints the variables are the free values (pinned ones are fixed), the objective carries
    the constraints' penalty, and every recorded iterate is projected exactly onto the constraints.
    """
    import scipy.optimize  # most of a second to import: only the optimizers need it

    shape = x.shape
    table, variables, recorded = constrained_views(system, shape)
    message = "converged"
    for smoothing in POLISH_SMOOTHING:
        start = tracker.best_value
        phase = f"polish {smoothing:g}"

        def function(flat: np.ndarray, smoothing: float = smoothing) -> tuple[float, np.ndarray]:
            tracker.evaluation()
            value, grad = objective.value_and_gradient(table(flat), smoothing)
            if system is not None:
                penalty, penalty_grad = system.penalty(table(flat))
                value, grad = value + penalty, grad + penalty_grad
            return value, variables(grad)

        try:
            result = scipy.optimize.minimize(
                function,
                # the method recorded its start: there is a best table
                variables(tracker.best_table.astype(np.float64)),  # type: ignore[union-attr]
                jac=True,
                method="L-BFGS-B",
                bounds=scipy.optimize.Bounds(*objective.bounds),
                callback=lambda flat, phase=phase: _record_until_stalled(tracker, recorded(flat), phase),
                options={"maxiter": 10**9, "maxcor": 10},
            )
            message = f"converged: {result.message}"
        except Stalled as stalled:
            message = str(stalled)
        if tracker.best_value > start * (1.0 - STAGE_GAIN):
            break
    return message, True


def _record_until_stalled(tracker: Tracker, table: np.ndarray, phase: str) -> None:
    tracker.record(table, phase)
    if tracker.stalled(phase):
        raise Stalled(f"converged: the objective stopped improving over {PATIENCE} iterations", success=True)
