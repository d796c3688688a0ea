"""What :func:`~stabnoise.stabilize` returns: the table, its measures, the history and the parameters."""

from __future__ import annotations

import dataclasses
from typing import TYPE_CHECKING, Any

import numpy as np

from .. import measures
from ..constraints import Constraints
from ..table import Table

if TYPE_CHECKING:
    from ._tracker import Iterate

__all__ = ["StabilizationResult"]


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
    history: list[Iterate]
    nit: int
    nfev: int
    elapsed: float
    success: bool
    interrupted: bool
    message: str
    parameters: dict[str, Any]
    constraint_report: dict[str, Any] | None = None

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
    def metadata(self) -> dict[str, Any]:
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
        return Table(
            self.table,
            bounds=self.bounds,
            periodic=self.periodic,
            band_limit=self.band_limit,
            constraints=self.constraints,
            metadata=self.metadata,
        )
