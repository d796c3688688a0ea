"""The constraints of one table: sparse equations, their least-norm projection within the bounds, the report."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Protocol, SupportsIndex

import numpy as np

from .._validation import InputError
from ..splines import bspline_weights
from ._constants import (
    AXES,
    DYKSTRA_ITERATIONS,
    DYKSTRA_TOLERANCE,
    HIGH_PASS_TAPS,
    HOLD_TOLERANCE,
    NOISE_ORDER,
    PENALTY,
    PROJECTION_ROUNDS,
)
from ._least_norm import LeastNorm

if TYPE_CHECKING:
    from numpy.typing import ArrayLike
    from scipy.sparse import csr_matrix, spmatrix

    from ..measures import Measures

__all__ = ["ConstraintSystem", "constraint_report", "slots_left"]


class _Constraints(Protocol):
    """What a system reads of the :class:`~stabnoise.constraints.Constraints` it is built from."""

    dim: int | None
    pinned_shape: tuple[int, ...] | None
    pins: np.ndarray
    pin_values: np.ndarray
    points: np.ndarray
    values: np.ndarray
    gradients: np.ndarray
    has_gradient: np.ndarray

    def point_name(self, j: SupportsIndex) -> str: ...
    def pin_name(self, j: SupportsIndex) -> str: ...


def _point_matrix(points: np.ndarray, shape: tuple[int, ...], derivative_axis: int | None = None) -> csr_matrix:
    """Sparse ``(M, N)`` matrix of the noise (or its derivative along an axis) at `points`, in the table.

    Row ``j`` holds the ``3^d`` products of the per-axis B-spline weights of point ``j`` at the flat
    indices of its wrapped neighbours: ``matrix @ table.ravel()`` is the noise at the points.
    """
    import scipy.sparse  # imported only when constraints are built (start-up time)

    dim, count = len(shape), len(points)
    taps = [bspline_weights(points[:, k], NOISE_ORDER, derivative=(k == derivative_axis)) for k in range(dim)]
    columns, weights = [], []
    for combination in np.ndindex(*(NOISE_ORDER + 1,) * dim):
        index = tuple((taps[k][0] + j) % shape[k] for k, j in enumerate(combination))
        columns.append(np.ravel_multi_index(index, shape))
        weights.append(np.prod([taps[k][1][:, j] for k, j in enumerate(combination)], axis=0))
    rows = np.repeat(np.arange(count), len(columns))
    matrix = scipy.sparse.coo_matrix(
        (np.stack(weights, axis=1).ravel(), (rows, np.stack(columns, axis=1).ravel())),
        shape=(count, int(np.prod(shape))),
    )
    return matrix.tocsr()  # sums the weights of a neighbour met twice (a table of size < 3 per axis)


class ConstraintSystem:
    """The constraints of one table shape and bounds: checked, as sparse equations, with their projection.

    Attributes
    ----------
    constraints : Constraints
        What the user set (:class:`~stabnoise.constraints.Constraints`), checked against the table.
    shape : tuple of int
    bounds : (float, float)
    pinned : (P,) int ndarray
        Flat indices of the pinned values (each once), with :attr:`pinned_values`.
    free : (N - P,) int ndarray
        Flat indices of the other values, the optimizers' variables.
    matrix : (m, N) scipy.sparse.csr_matrix
        One row per equation of the point constraints (a value, then one per gradient component), over
        the whole flat table; :attr:`rhs` the values they set, :attr:`owner` the point of each row.
    """

    def __init__(self, constraints: _Constraints, shape: tuple[int, ...], bounds: tuple[float, float]) -> None:
        self.constraints, self.shape, self.bounds = constraints, shape, bounds
        self.size = int(np.prod(shape))
        self.width = bounds[1] - bounds[0]
        self.tolerance = HOLD_TOLERANCE * self.width
        if constraints.dim is not None and constraints.dim != len(shape):
            raise InputError(f"constraints are {constraints.dim}D but the table has shape {shape} ({len(shape)}D)")
        if constraints.pinned_shape is not None and constraints.pinned_shape != shape:
            raise InputError(f"the pinned masked array has shape {constraints.pinned_shape}; the table has {shape}")
        self._check_pins()
        self._build_equations()
        count = len(self.pinned) + self.matrix.shape[0]
        if count > self.size:
            raise InputError(
                f"constraints set {count} equations ({len(self.pinned)} pinned values, {self.matrix.shape[0]} "
                f"from points and gradients) for a table of {self.size} values; at most {self.size} can hold"
            )
        self._check_reach()
        self._prepare_projection()
        self._check_consistent()

    # --- checks ------------------------------------------------------------------------------------

    def _check_pins(self) -> None:
        c, (lo, hi) = self.constraints, self.bounds
        first: dict[int, int] = {}
        for j, (index, value) in enumerate(zip(c.pins, c.pin_values)):
            if len(index) != len(self.shape) or any(not 0 <= i < n for i, n in zip(index, self.shape)):
                raise InputError(
                    f"{c.pin_name(j)} lies outside a table of shape {self.shape} (indices 0 to n - 1 per axis)"
                )
            if not lo <= value <= hi:
                raise InputError(f"{c.pin_name(j)} sets {value:g}, outside the bounds [{lo:g}, {hi:g}]")
            flat = int(np.ravel_multi_index(tuple(index), self.shape))
            if flat in first and c.pin_values[first[flat]] != value:
                k = first[flat]
                raise InputError(
                    f"{c.pin_name(j)} sets {value:g} but {c.pin_name(k)} sets "
                    f"{c.pin_values[k]:g} for the same lattice point"
                )
            first.setdefault(flat, j)
        self.pinned = np.array(sorted(first), dtype=np.int64)
        self.pinned_values = np.array([c.pin_values[first[i]] for i in self.pinned.tolist()])
        is_free = np.ones(self.size, dtype=bool)
        is_free[self.pinned] = False
        self.free = np.flatnonzero(is_free)
        self._is_free = is_free

    def _build_equations(self) -> None:
        import scipy.sparse

        c = self.constraints
        blocks: list[csr_matrix] = []
        rhs: list[np.ndarray] = []
        owner: list[np.ndarray] = []
        component: list[np.ndarray] = []
        if len(c.values):
            blocks.append(_point_matrix(c.points, self.shape))
            rhs.append(c.values)
            owner.append(np.arange(len(c.values)))
            component.append(np.full(len(c.values), -1))
            with_gradient = np.flatnonzero(c.has_gradient)
            for axis in range(len(self.shape)):
                if with_gradient.size:
                    blocks.append(_point_matrix(c.points[with_gradient], self.shape, derivative_axis=axis))
                    rhs.append(c.gradients[with_gradient, axis])
                    owner.append(with_gradient)
                    component.append(np.full(with_gradient.size, axis))
        if blocks:
            self.matrix = scipy.sparse.vstack(blocks, format="csr")
            self.rhs, self.owner = np.concatenate(rhs), np.concatenate(owner)
            self.component = np.concatenate(component)
        else:
            self.matrix = scipy.sparse.csr_matrix((0, self.size))
            self.rhs, self.owner, self.component = np.zeros(0), np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64)

    def _row_name(self, row: SupportsIndex) -> str:
        axis = self.component[row]
        what = "value" if axis < 0 else f"gradient component g{AXES[axis]}"
        return f"{self.constraints.point_name(self.owner[row])} ({what} {self.rhs[row]:g})"

    def _check_reach(self) -> None:
        """Each equation alone must be reachable by a table within the bounds, given the pins.

        Over the box, a row ``w`` reaches ``[Σ min(w lo, w hi), Σ max(w lo, w hi)]`` on its free values
        plus its pinned part: this is exact for one equation, and covers values outside the bounds and
        points whose weights lie only on pinned values that disagree.
        """
        lo, hi = self.bounds
        pinned_full = np.zeros(self.size)
        pinned_full[self.pinned] = self.pinned_values
        pinned_part = self.matrix @ pinned_full
        free_matrix = self.matrix @ _diagonal(self._is_free.astype(float))
        positive = np.asarray(free_matrix.maximum(0).sum(axis=1)).ravel()
        negative = np.asarray(free_matrix.minimum(0).sum(axis=1)).ravel()
        low = pinned_part + lo * positive + hi * negative
        high = pinned_part + hi * positive + lo * negative
        slack = self.tolerance
        for row in np.flatnonzero((self.rhs < low - slack) | (self.rhs > high + slack)):
            value, axis = self.rhs[row], self.component[row]
            if axis < 0 and not lo <= value <= hi:
                why = f"outside the bounds [{lo:g}, {hi:g}] (noise of a table within them stays within them)"
            elif positive[row] == 0 and negative[row] == 0:
                why = f"but its B-spline weights fall only on pinned values, which give {pinned_part[row]:.6g}"
            else:
                why = (
                    f"but a table within the bounds [{lo:g}, {hi:g}] reaches only [{low[row]:.6g}, "
                    f"{high[row]:.6g}] there"
                )
                why += " with the pinned values around it" if pinned_part[row] else ""
            raise InputError(f"{self._row_name(row)} cannot hold: {why}")
        # equations on pinned values only hold already (checked above): they drop out of the projection
        self._active = np.flatnonzero((positive != 0) | (negative != 0))
        self.offset = self.rhs - pinned_part  # what the free values must give

    def _prepare_projection(self) -> None:
        """The free values the equations touch (their support) and the factored Gram matrix there."""
        free_matrix = self.matrix[self._active] @ _diagonal(self._is_free.astype(float))
        self.support = np.unique(free_matrix.indices)
        self._local = free_matrix.tocsc()[:, self.support].tocsr()
        self._local_rhs = self.offset[self._active]
        self._solver = LeastNorm(self._local)

    def _check_consistent(self) -> None:
        """Refuse equations that contradict each other (ignoring the bounds: the projection tests those)."""
        if not len(self._active):
            return
        correction = self._solver.solve(self._local_rhs)
        residual = np.abs(self._local @ correction - self._local_rhs)
        if residual.max() > self.tolerance:
            row = self._active[int(np.argmax(residual))]
            raise InputError(
                f"{self._row_name(row)} contradicts the other constraints: no table satisfies them all "
                f"(the nearest misses it by {residual.max():.3g}; two values for one point, or more equations "
                f"than the values around them can meet)"
            )

    # --- use -----------------------------------------------------------------------------------------

    @property
    def has_equations(self) -> bool:
        """Whether any point constraint acts on free values (pins alone need no projection)."""
        return len(self._active) > 0

    def embed(self, free_values: ArrayLike) -> np.ndarray:
        """The table with `free_values` at :attr:`free` and the pinned values at :attr:`pinned`."""
        out = np.empty(self.size)
        out[self.free] = free_values
        out[self.pinned] = self.pinned_values
        return out.reshape(self.shape)

    def _high_pass_solver(self) -> tuple[csr_matrix, np.ndarray, np.ndarray]:
        """Least-norm corrections with little low-band energy, local: ``c = K Aᵀ (A K Aᵀ)⁺ r``.

        ``K = I - S``, ``S`` the separable binomial smoothing ``[1, 4, 6, 4, 1] / 16`` along every axis
        (periodic): a compact high-pass filter whose response is 0 at frequency 0 and rises to 1 at the
        Nyquist frequency. The correction stays within two cells of the values the equations touch
        (it does not leak into the rest of the table) and adds far less to BL than the plain one.
        """
        if "_high_pass" not in self.__dict__:
            import scipy.sparse

            smoothing = scipy.sparse.identity(1, format="csr")
            taps = np.asarray(HIGH_PASS_TAPS, dtype=np.float64)
            reach = taps.size // 2
            for n in self.shape:
                rows = np.repeat(np.arange(n), taps.size)
                columns = (rows + np.tile(np.arange(-reach, reach + 1), n)) % n
                axis = scipy.sparse.csr_matrix((np.tile(taps, n), (rows, columns)), shape=(n, n))
                smoothing = scipy.sparse.kron(smoothing, axis, format="csr")
            rows = self.matrix[self._active]
            spread = (rows.T - smoothing @ rows.T).tocsr()  # K Aᵀ: N x m, sparse
            gram = (rows @ spread).toarray()
            eigenvalues, vectors = np.linalg.eigh((gram + gram.T) / 2.0)
            keep = eigenvalues > eigenvalues.max(initial=0.0) * 1e-12
            self._high_pass = (spread, vectors[:, keep], 1.0 / eigenvalues[keep])
        return self._high_pass

    def project(self, table: ArrayLike, *, high_pass: bool = False) -> np.ndarray:
        """A table near `table` (float64) that satisfies every constraint within the bounds.

        Pinned values are set. With `high_pass`, a first least-norm correction through a compact
        high-pass filter (:meth:`_high_pass_solver`) makes the change with little low-band energy (BL),
        and the table is clipped to the bounds. Then the free values the equations touch get the local
        least-norm correction onto the equations; values it moves out of the bounds are held at the
        bound and the others corrected again, until every value is inside (an active-set loop that
        ends: the held set only grows). Should that leave a residual, Dykstra's alternating
        projections between the equations and the box approach the nearest table meeting both and the
        loop runs again from there.

        Raises
        ------
        InputError
            When the constraints cannot all hold within the bounds (naming the one missed most).
        """
        x = np.array(table, dtype=np.float64).reshape(-1)
        x[self.pinned] = self.pinned_values
        if not self.has_equations:
            return x.reshape(self.shape)
        lo, hi = self.bounds
        solver = self._high_pass_solver() if high_pass else None
        held = None
        if solver is not None:  # first a correction with no low band, spread over the whole table
            spread, vectors, inverse = solver
            residual = self._local_rhs - self._local @ x[self.support]
            x = x + spread @ (vectors @ (inverse * (vectors.T @ residual)))
            x[self.pinned] = self.pinned_values
            # values it takes out of the bounds would mostly be pushed out again: held from the start
            held = (x[self.support] <= lo) | (x[self.support] >= hi)
            start = self._apart_at_bounds(x[self.support], held, np.zeros_like(held))
            x = np.clip(x, lo, hi)
        else:
            start = np.clip(x[self.support], lo, hi)
        values = self._hold_at_bounds(start, held=held)
        if self._misses(values).max() > self.tolerance:
            values = self._hold_at_bounds(self._dykstra(start))
        misses = self._misses(values)
        if misses.max() > self.tolerance:
            row = self._active[int(np.argmax(misses))]
            raise InputError(
                f"{self._row_name(row)} cannot hold together with the other constraints within the bounds "
                f"[{lo:g}, {hi:g}] (missed by {misses.max():.3g}); set fewer or gentler values near it"
            )
        x[self.support] = values
        return x.reshape(self.shape)

    def _misses(self, values: np.ndarray) -> np.ndarray:
        return np.abs(self._local @ values - self._local_rhs)

    def _dykstra(self, values: np.ndarray) -> np.ndarray:
        """Dykstra's alternating projections between the equations and the box, from `values`.

        They converge to the nearest point of the intersection; stopped once the residual is small,
        the remaining correction is small enough for :meth:`_hold_at_bounds`.
        """
        lo, hi = self.bounds
        p, q = np.zeros_like(values), np.zeros_like(values)
        for _ in range(DYKSTRA_ITERATIONS):
            y = values + p
            y = y + self._solver.solve(self._local_rhs - self._local @ y)
            p = values + p - y
            values = np.clip(y + q, lo, hi)
            q = y + q - values
            if self._misses(values).max() <= DYKSTRA_TOLERANCE * self.width:
                break
        return values

    def _hold_at_bounds(self, values: np.ndarray, held: np.ndarray | None = None) -> np.ndarray:
        """Least-norm corrections that hold the values leaving the bounds at the bound, until none does.

        The held set only grows, so the loop ends; it leaves a residual only when the values not held
        cannot meet the equations. Returns values within the bounds.
        """
        lo, hi = self.bounds
        held = np.zeros(values.size, dtype=bool) if held is None else held
        for _ in range(PROJECTION_ROUNDS):
            residual = self._local_rhs - self._local @ values
            values = values + self._solver.solve(residual, held if held.any() else None)
            outside = ((values < lo) | (values > hi)) & ~held
            if not outside.any():
                break
            values = self._apart_at_bounds(values, outside, held)
            held |= outside
        return np.clip(values, lo, hi)  # rounding only, once the loop has ended inside

    def _apart_at_bounds(self, values: np.ndarray, fresh: np.ndarray, held: np.ndarray) -> np.ndarray:
        """`values` with the `fresh` ones (on or past a bound) held apart inside it, the others clipped.

        Values held all on the bound would fill the outermost CS bucket beyond its share, which no
        move of the other values can undo; held one quantile spacing apart (``hi - (j + 1/2) w / N``
        for the j-th held at the upper bound, below those `held` there already) they take the
        outermost quantiles instead, and the stabilizer's last step (evening the histogram) can fill in
        around them.
        """
        lo, hi = self.bounds
        spacing = self.width / self.size
        out = np.clip(values, lo, hi)
        for bound, side, past in ((hi, -1.0, values >= hi), (lo, 1.0, values <= lo)):
            new = np.flatnonzero(fresh & past)
            if not new.size:
                continue
            taken = int(np.sum(held & (side * (bound - values) > -self.width / 2)))  # held near this bound
            farthest_first = new[np.argsort(side * values[new], kind="stable")]
            out[farthest_first] = bound + side * (taken + np.arange(new.size) + 0.5) * spacing
        return out

    def free_quantiles(self, quantiles: ArrayLike) -> np.ndarray:
        """The sorted `quantiles` without the nearest free one to each pinned value, for the rank map.

        A rank-mapped table then holds the pinned values and the remaining quantiles: its histogram is
        as uniform as the pins allow.
        """
        quantiles = np.asarray(quantiles)
        pins = np.sort(self.pinned_values)
        if not pins.size:
            return quantiles
        return quantiles[slots_left(quantiles.size, np.searchsorted(quantiles, pins))]

    def residuals(self, table: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """Largest |residual| of every point constraint (over its value and gradient), and of every pin.

        Returns ``(point_residuals (M,), pin_residuals (P,))`` in the table's units, computed in float64
        from the table as stored (its own dtype's rounding included).
        """
        flat = np.asarray(table, dtype=np.float64).reshape(-1)
        rows = np.abs(self.matrix @ flat - self.rhs)
        points = np.zeros(len(self.constraints.values))
        np.maximum.at(points, self.owner, rows)
        pins = np.abs(flat[self.constraints_pins_flat()] - self.constraints.pin_values)
        return points, pins

    def constraints_pins_flat(self) -> np.ndarray:
        """Flat index of every pinned value as given (duplicates included)."""
        c = self.constraints
        if not len(c.pin_values):
            return np.zeros(0, dtype=np.int64)
        return np.ravel_multi_index(tuple(c.pins.T), self.shape)

    def penalty(self, table: ArrayLike) -> tuple[float, np.ndarray]:
        """``PENALTY · Σ ((A x - b) / width)²`` and its gradient over the whole table (shape of `table`)."""
        residual = self.penalty_residuals(table)
        gradient = (2.0 * np.sqrt(PENALTY) / self.width) * (self.matrix.T @ residual)
        return float(residual @ residual), gradient.reshape(np.shape(table))

    def penalty_residuals(self, table: ArrayLike) -> np.ndarray:
        """``sqrt(PENALTY) (A x - b) / width``: the optimizers' equality residuals."""
        return (np.sqrt(PENALTY) / self.width) * (self.matrix @ np.asarray(table).reshape(-1) - self.rhs)

    def penalty_jacobian(self) -> csr_matrix:
        """The Jacobian of :meth:`penalty_residuals` over the free values (sparse)."""
        return (np.sqrt(PENALTY) / self.width) * self.matrix[:, self.free]


def slots_left(count: int, wanted: ArrayLike) -> np.ndarray:
    """Mask of the `count` slots left free when sorted held values take the slots `wanted` (increasing).

    Each held value takes a distinct slot: collisions are pushed up, then back down from the top end.
    """
    wanted = np.clip(np.asarray(wanted, dtype=np.int64), 0, count - 1)
    steps = np.arange(wanted.size)
    taken_at = np.maximum.accumulate(wanted - steps) + steps if wanted.size else wanted
    taken_at = np.minimum(taken_at, count - wanted.size + steps)
    keep = np.ones(count, dtype=bool)
    keep[taken_at] = False
    return keep


def _diagonal(values: np.ndarray) -> spmatrix:
    import scipy.sparse

    return scipy.sparse.diags(values)


def constraint_report(
    system: ConstraintSystem,
    table: ArrayLike,
    unconstrained: Measures | None = None,
    unconstrained_elapsed: float | None = None,
) -> dict[str, Any]:
    """How well every constraint holds on `table`, and the unconstrained run's measures beside.

    Returns a JSON-ready dict: ``points`` and ``pins`` (counts), ``point_residuals`` and
    ``pin_residuals`` (the largest residual of each constraint, table units), ``largest_residual`` and
    ``largest_relative`` (over the bounds' width), ``unconstrained`` (a Measures dict, or None) and
    ``unconstrained_elapsed`` (seconds).
    """
    points, pins = system.residuals(table)
    largest = float(max(points.max(initial=0.0), pins.max(initial=0.0)))
    return {
        "points": int(points.size),
        "gradients": int(system.constraints.has_gradient.sum()),
        "pins": int(pins.size),
        "point_residuals": points.tolist(),
        "pin_residuals": pins.tolist(),
        "largest_residual": largest,
        "largest_relative": largest / system.width,
        "unconstrained": None if unconstrained is None else unconstrained.as_dict(),
        "unconstrained_elapsed": unconstrained_elapsed,
    }
