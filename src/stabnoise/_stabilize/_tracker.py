"""The bookkeeping of a run: every iterate, the best table, the limits, the callback."""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable

import numpy as np

from ._constants import PATIENCE, PROGRESS_TOLERANCE, STALL_TOLERANCE
from ._objective import Objective

__all__ = ["Iterate", "Stalled", "Stop", "Tracker"]

#: CS, AC and BL of one table.
_Terms = tuple[float, float, float]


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


class Stop(Exception):
    """Raised inside an optimizer to end it: a limit was reached or the callback asked to stop."""

    def __init__(self, message: str, success: bool = False) -> None:
        super().__init__(message)
        self.success = success


class Stalled(Stop):
    """Raised inside an optimizer whose phase stopped improving: the method goes on with its next step."""


class Tracker:
    """Records every iterate, keeps the best table, enforces the limits and calls the callback."""

    def __init__(
        self,
        objective: Objective,
        max_iter: int | None,
        max_time: float | None,
        callback: Callable[[Iterate], object] | None,
        dtype: np.dtype,
    ) -> None:
        self.objective, self.max_iter, self.max_time = objective, max_iter, max_time
        self.callback, self.dtype = callback, dtype
        self.start = time.perf_counter()
        self.history: list[Iterate] = []
        self.best_table: np.ndarray | None = None
        self.best_value = np.inf
        self.nit = self.nfev = 0

    def elapsed(self) -> float:
        return time.perf_counter() - self.start

    def record(self, table: np.ndarray, phase: str, terms: _Terms | None = None, last: bool = False) -> float:
        """Record `table` as the next iterate; raise Stop when a limit is reached.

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
            raise Stop(f"stopped by the callback after {self.nit} iterations")
        if self.max_iter is not None and self.nit >= self.max_iter:
            raise Stop(f"reached max_iter={self.max_iter}")
        self.check_time()
        return value

    def evaluation(self) -> None:
        """Count one evaluation inside an optimizer and honour max_time between iterates."""
        self.nfev += 1
        self.check_time()

    def check_time(self) -> None:
        """Raise Stop once max_time has passed."""
        if self.max_time is not None and self.elapsed() >= self.max_time:
            raise Stop(f"reached max_time={self.max_time:g} s after {self.nit} iterations")

    def stalled(self, phase: str, without_cs: bool = False) -> bool:
        """Whether the last PATIENCE iterates of `phase` gained too little (see STALL_TOLERANCE).

        `without_cs` judges the objective without its CS term (the projections onto point constraints
        lower CS slowly; the polish settles it in a few iterations).
        """
        cs_factor = self.objective.factors[0]

        def judged(it: Iterate) -> float:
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
