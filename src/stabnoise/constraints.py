"""Constraints on a stabilized table: pinned lattice values, and noise values and gradients at points.

A table's quadratic B-spline noise (:class:`stabnoise.TableNoise`, order 2) is linear in the table:

.. math:: n(p) = \\sum_i T[i \\bmod n] \\prod_k B(p_k - i_k), \\qquad
          \\partial_k n(p) = \\sum_i T[i \\bmod n]\\, B'(p_k - i_k) \\prod_{l \\ne k} B(p_l - i_l),

so a noise value ``n(p_j) = v_j`` is one linear equation in the ``3^d`` table values around ``p_j``, and
a gradient ``∇n(p_j) = g_j`` is ``d`` more. A pinned lattice value ``T[i] = v`` fixes one variable.
:class:`Constraints` holds what the user sets (checked for NaN and shape); :meth:`Constraints.system`
checks it against a table's shape and bounds and builds the :class:`ConstraintSystem`: the sparse
equations ``A x = b`` over the free (not pinned) values, the least-norm projection onto them within the
bounds, the residuals, and the pieces the stabilizer's methods use (the quantiles the pins leave to the
rank map, a penalty and its derivatives).

Every refusal is one line naming the constraint: its number (or the label it was given, such as a
line of a CSV file) and its coordinates.
"""

from __future__ import annotations

import numbers

import numpy as np

from . import measures
from ._validation import MAX_COORDINATE, MAX_VALUE, SUPPORTED_DIMS, InputError, check_bounds, check_shape, describe
from .splines import bspline_weights

__all__ = ["Constraints", "ConstraintSystem", "constraint_report"]

_DIMS = f"{min(SUPPORTED_DIMS)} to {max(SUPPORTED_DIMS)}"  # for the messages

#: The B-spline order of the noise the point constraints hold for (TableNoise's default, the paper's).
NOISE_ORDER = 2
#: A constraint holds when its residual is at most this share of the bounds' width. The projection
#: reaches rounding error (about 1e-15); anything above this means the equations cannot all hold.
HOLD_TOLERANCE = 1e-10
#: Up to this many equations the projection factors their Gram matrix densely (an eigendecomposition,
#: which also solves consistent systems with redundant equations); beyond it, a sparse LU.
DENSE_EQUATIONS = 2048
#: The binomial smoothing S of the projection's high-pass filter K = I - S, per axis.
HIGH_PASS_TAPS = (1 / 16, 4 / 16, 6 / 16, 4 / 16, 1 / 16)
#: Rounds of the projection that hold values which left the bounds at the bound and correct again.
PROJECTION_ROUNDS = 50
#: Most Dykstra iterations of the projection onto the equations within the bounds (when the plain
#: least-norm correction leaves the bounds).
DYKSTRA_ITERATIONS = 2000
#: Dykstra stops at this residual (per width): the last least-norm correction is then too small to move
#: more than a few values out of the bounds (about 50 iterations for 160 points on a 128² table).
DYKSTRA_TOLERANCE = 1e-6
#: Most Gauss-Newton rounds of :meth:`ConstraintSystem.even_histogram` (each a tridiagonal solve); it
#: stops earlier once a round no longer lowers CS.
HISTOGRAM_ROUNDS = 20
#: Halvings of a Gauss-Newton step that does not lower CS before the rounds give up.
HISTOGRAM_HALVINGS = 10
#: The rounds stop when one gains less than this share of the CS left.
HISTOGRAM_GAIN = 1e-3
#: The least slope of a CS bucket weight the Gauss-Newton rounds assume, as a share of the largest.
SLOPE_FLOOR = 0.5
#: Weight of the squared residuals (per width²) the optimizers add to the objective: it keeps their
#: iterates near the constraints, whose exact projection is what the run records.
PENALTY = 1e4

AXES = ("x", "y", "z")


def _real_array(value, name: str) -> np.ndarray:
    """`value` as a float64 array, or a refusal naming `name` (text, objects, complex, booleans, ragged lists)."""
    try:
        array = np.asarray(value)
    except (TypeError, ValueError):  # ragged nested lists
        array = None
    if array is None or (array.size and array.dtype.kind not in "iuf"):
        raise InputError(f"{name} must hold real numbers (integers or floats); got {describe(value)}")
    return array.astype(np.float64)


def _label(labels, j, default):
    return labels[j] if labels is not None else f"{default} {j}"


class Constraints:
    """What the user sets: pinned lattice values and point constraints (noise values, gradients).

    Parameters
    ----------
    points : (M, d) array_like, optional
        Points in lattice units (table value ``i`` sits at coordinate ``i``; the table wraps).
    values : (M,) array_like, optional
        The noise value at each point (the quadratic B-spline noise, :class:`stabnoise.TableNoise`).
    gradients : (M, d) array_like or masked array, optional
        The noise gradient at each point; in a masked array a point whose row is masked has none.
    pinned : (P, d) int array_like or masked array, optional
        Lattice indices of pinned table values (``(P,)`` in 1D), with `pinned_values`; or a masked array
        of the table's shape whose unmasked entries are the pinned values.
    pinned_values : (P,) array_like, optional
        The values of the pinned indices.
    point_labels, pin_labels : sequence of str, optional
        Names used in error messages (default "point constraint j", "pinned value j").

    Notes
    -----
    The object is immutable; its arrays are read-only. :meth:`system` checks it against a table.
    """

    def __init__(
        self, points=None, values=None, gradients=None, *, pinned=None, pinned_values=None,
        point_labels=None, pin_labels=None,
    ):
        dims = set()
        self.pinned_shape = None
        if np.ma.isMaskedArray(pinned):
            if pinned_values is not None:
                raise InputError("pinned_values must be None when pinned is a masked array (its data are the values)")
            free = np.ma.getmaskarray(pinned)
            self.pinned_shape = tuple(pinned.shape)
            pinned_values = np.asarray(np.ma.getdata(pinned), dtype=np.float64)[~free]
            pinned = np.argwhere(~free)
        self.pins, self.pin_values = self._pins(pinned, pinned_values)
        if self.pins.size:
            dims.add(self.pins.shape[1])
        if self.pinned_shape is not None:
            dims.add(len(self.pinned_shape))
        self.points, self.values, self.gradients, self.has_gradient = self._points(points, values, gradients)
        if self.points.size:
            dims.add(self.points.shape[1])
        if len(dims) > 1:
            raise InputError(f"constraints mix dimensions {sorted(dims)}: points and pinned indices need one")
        self.dim = dims.pop() if dims else None
        self.point_labels = None if point_labels is None else tuple(point_labels)
        self.pin_labels = None if pin_labels is None else tuple(pin_labels)
        for labels, count, name in ((self.point_labels, len(self.values), "point_labels"),
                                    (self.pin_labels, len(self.pin_values), "pin_labels")):
            if labels is not None and len(labels) != count:
                raise InputError(f"{name} has {len(labels)} labels for {count} constraints")
        for array in (self.pins, self.pin_values, self.points, self.values, self.gradients, self.has_gradient):
            array.setflags(write=False)
        self._check_finite()

    @staticmethod
    def _pins(pinned, pinned_values):
        if pinned is None:
            if pinned_values is not None:
                raise InputError("pinned_values were given without pinned (the lattice indices they belong to)")
            return np.zeros((0, 1), dtype=np.int64), np.zeros(0)
        index = _real_array(pinned, "pinned")
        if index.ndim == 1:
            index = index[:, None]
        if index.ndim != 2 or index.shape[1] not in SUPPORTED_DIMS:
            raise InputError(
                f"pinned must be a (P, d) array of lattice indices or a masked array; got {describe(pinned)}"
            )
        if pinned_values is None:
            raise InputError("pinned needs pinned_values (one value per pinned index), or pass a masked array")
        values = _real_array(pinned_values, "pinned_values").reshape(-1)
        if values.size != index.shape[0]:
            raise InputError(f"pinned has {index.shape[0]} indices but pinned_values has {values.size} values")
        bad = ~np.isfinite(index).all(axis=1) | (index != np.round(index)).any(axis=1)
        if bad.any():
            j = int(np.flatnonzero(bad)[0])
            raise InputError(f"pinned value {j}: index {tuple(index[j].tolist())} is not a lattice point "
                             f"(pins need whole-number indices)")
        far = (np.abs(index) > MAX_COORDINATE).any(axis=1)
        if far.any():  # before the cast to int64, which would wrap them
            j = int(np.flatnonzero(far)[0])
            raise InputError(f"pinned value {j}: index {tuple(index[j].tolist())} is beyond the coordinate limit "
                             f"{MAX_COORDINATE:.3g} (2**50)")
        return index.astype(np.int64), values

    @staticmethod
    def _points(points, values, gradients):
        if points is None:
            if values is not None or gradients is not None:
                raise InputError("values or gradients were given without points")
            return np.zeros((0, 1)), np.zeros(0), np.zeros((0, 1)), np.zeros(0, dtype=bool)
        coords = _real_array(points, "points")
        if coords.ndim == 1:
            coords = coords[:, None]
        if coords.ndim != 2 or coords.shape[1] not in SUPPORTED_DIMS:
            raise InputError(f"points must be an (M, d) array with d = {_DIMS}; got {describe(points)}")
        if values is None:
            raise InputError("points need values (the noise value at each point)")
        vals = _real_array(values, "values").reshape(-1)
        if vals.size != coords.shape[0]:
            raise InputError(f"points has {coords.shape[0]} points but values has {vals.size} values")
        has = np.zeros(coords.shape[0], dtype=bool)
        grads = np.zeros(coords.shape)
        if gradients is not None:
            mask = np.ma.getmaskarray(gradients) if np.ma.isMaskedArray(gradients) else None
            data = _real_array(gradients.data if mask is not None else gradients, "gradients")
            if data.ndim == 1 and coords.shape[1] == 1:
                data = data[:, None]
                mask = None if mask is None else mask[:, None]
            if data.shape != coords.shape:
                raise InputError(f"gradients must have the shape of points {coords.shape}; got {describe(gradients)}")
            if mask is not None and (mask.any(axis=1) != mask.all(axis=1)).any():
                j = int(np.flatnonzero(mask.any(axis=1) != mask.all(axis=1))[0])
                raise InputError(f"point constraint {j}: its gradient is partly masked; mask all of it or none")
            has = np.ones(coords.shape[0], dtype=bool) if mask is None else ~mask.all(axis=1)
            grads = np.where(has[:, None], data, 0.0)
        return coords, vals, grads, has

    def _check_finite(self):
        for j in range(len(self.values)):
            point = self.points[j]
            where = f"{self.point_name(j)}"
            if not np.isfinite(point).all():
                raise InputError(f"{where} has coordinates {self._coords(point)}; coordinates must be finite")
            if np.abs(point).max() > MAX_COORDINATE:
                raise InputError(f"{where} is beyond the coordinate limit {MAX_COORDINATE:.3g} (2**50), where a "
                                 f"float64 no longer resolves a lattice cell")
            if not np.isfinite(self.values[j]):
                raise InputError(f"{where} has value {float(self.values[j])}; values must be finite numbers")
            if self.has_gradient[j] and not np.isfinite(self.gradients[j]).all():
                raise InputError(f"{where} has gradient {self.gradients[j].tolist()}; gradients must be finite")
        for j in np.flatnonzero(~np.isfinite(self.pin_values)):
            raise InputError(f"{self.pin_name(j)} has value {float(self.pin_values[j])}; values must be finite numbers")

    @staticmethod
    def _coords(point) -> str:
        return "(" + ", ".join(f"{a}={float(c):g}" for a, c in zip(AXES, point)) + ")"

    def point_name(self, j: int) -> str:
        """How error messages name point constraint `j`: its label and its coordinates."""
        return f"{_label(self.point_labels, j, 'point constraint')} at {self._coords(self.points[j])}"

    def pin_name(self, j: int) -> str:
        """How error messages name pinned value `j`: its label and its lattice index."""
        return f"{_label(self.pin_labels, j, 'pinned value')} at index {tuple(self.pins[j].tolist())}"

    def __len__(self) -> int:
        return len(self.values) + len(self.pin_values)

    def __repr__(self) -> str:
        gradients = int(self.has_gradient.sum())
        return (f"Constraints({len(self.values)} points, {gradients} with gradients, "
                f"{len(self.pin_values)} pinned values, dim={self.dim})")

    def as_dict(self) -> dict:
        """The constraints as JSON-ready lists (the ``constraints`` entry of a table file's metadata)."""
        return {
            "dim": self.dim,
            "points": self.points.tolist(),
            "values": self.values.tolist(),
            "gradients": [g.tolist() if has else None for g, has in zip(self.gradients, self.has_gradient)],
            "pinned": self.pins.tolist(),
            "pinned_values": self.pin_values.tolist(),
        }

    @classmethod
    def from_dict(cls, data, *, name: str = "constraints") -> Constraints:
        """The inverse of :meth:`as_dict` (refuses anything else with one line naming `name`)."""
        keys = {"dim", "points", "values", "gradients", "pinned", "pinned_values"}
        if not isinstance(data, dict) or not set(data) <= keys:
            raise InputError(f"{name} must be an object with the keys {sorted(keys)}; got {describe(data)}")
        dim = data.get("dim")
        if dim is not None and (
            isinstance(dim, bool) or not isinstance(dim, numbers.Integral) or dim not in SUPPORTED_DIMS
        ):
            raise InputError(f"{name}: dim must be {_DIMS}; got {describe(dim)}")
        try:
            points = np.asarray(data.get("points") or np.zeros((0, dim or 1)), dtype=np.float64)
            pins = np.asarray(data.get("pinned") or np.zeros((0, dim or 1)), dtype=np.float64)
            gradient_rows = data.get("gradients") or [None] * len(points)
            mask = np.array([row is None for row in gradient_rows], dtype=bool)
            gradient_data = np.array([row if row is not None else [0.0] * points.shape[-1] for row in gradient_rows],
                                     dtype=np.float64).reshape(points.shape)
        except (TypeError, ValueError) as error:
            raise InputError(f"{name} holds values that are not numbers: {error}") from None
        gradients = np.ma.masked_array(gradient_data, mask=np.repeat(mask[:, None], points.shape[-1], axis=1))
        return cls(
            points if len(points) else None, data.get("values") if len(points) else None,
            gradients if len(points) and (~mask).any() else None,
            pinned=pins if len(pins) else None, pinned_values=data.get("pinned_values") if len(pins) else None,
        )

    def system(self, shape, bounds) -> ConstraintSystem:
        """Check the constraints against a table of `shape` within `bounds` and build their equations."""
        return ConstraintSystem(self, check_shape(shape), check_bounds(bounds, within=MAX_VALUE))


def _point_matrix(points, shape, derivative_axis=None):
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

    def __init__(self, constraints: Constraints, shape, bounds):
        self.constraints, self.shape, self.bounds = constraints, shape, bounds
        self.size = int(np.prod(shape))
        self.width = bounds[1] - bounds[0]
        self.tolerance = HOLD_TOLERANCE * self.width
        if constraints.dim is not None and constraints.dim != len(shape):
            raise InputError(
                f"constraints are {constraints.dim}D but the table has shape {shape} ({len(shape)}D)"
            )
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

    def _check_pins(self):
        c, (lo, hi) = self.constraints, self.bounds
        first = {}
        for j, (index, value) in enumerate(zip(c.pins, c.pin_values)):
            if len(index) != len(self.shape) or any(not 0 <= i < n for i, n in zip(index, self.shape)):
                raise InputError(f"{c.pin_name(j)} lies outside a table of shape {self.shape} "
                                 f"(indices 0 to n - 1 per axis)")
            if not lo <= value <= hi:
                raise InputError(f"{c.pin_name(j)} sets {value:g}, outside the bounds [{lo:g}, {hi:g}]")
            flat = int(np.ravel_multi_index(tuple(index), self.shape))
            if flat in first and c.pin_values[first[flat]] != value:
                k = first[flat]
                raise InputError(f"{c.pin_name(j)} sets {value:g} but {c.pin_name(k)} sets "
                                 f"{c.pin_values[k]:g} for the same lattice point")
            first.setdefault(flat, j)
        self.pinned = np.array(sorted(first), dtype=np.int64)
        self.pinned_values = np.array([c.pin_values[first[i]] for i in self.pinned.tolist()])
        is_free = np.ones(self.size, dtype=bool)
        is_free[self.pinned] = False
        self.free = np.flatnonzero(is_free)
        self._is_free = is_free

    def _build_equations(self):
        import scipy.sparse

        c = self.constraints
        blocks, rhs, owner, component = [], [], [], []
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

    def _row_name(self, row: int) -> str:
        axis = self.component[row]
        what = "value" if axis < 0 else f"gradient component g{AXES[axis]}"
        return f"{self.constraints.point_name(self.owner[row])} ({what} {self.rhs[row]:g})"

    def _check_reach(self):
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
                why = f"but a table within the bounds [{lo:g}, {hi:g}] reaches only [{low[row]:.6g}, " \
                      f"{high[row]:.6g}] there"
                why += " with the pinned values around it" if pinned_part[row] else ""
            raise InputError(f"{self._row_name(row)} cannot hold: {why}")
        # equations on pinned values only hold already (checked above): they drop out of the projection
        self._active = np.flatnonzero((positive != 0) | (negative != 0))
        self.offset = self.rhs - pinned_part  # what the free values must give

    def _prepare_projection(self):
        """The free values the equations touch (their support) and the factored Gram matrix there."""
        free_matrix = self.matrix[self._active] @ _diagonal(self._is_free.astype(float))
        self.support = np.unique(free_matrix.indices)
        self._local = free_matrix.tocsc()[:, self.support].tocsr()
        self._local_rhs = self.offset[self._active]
        self._solver = _LeastNorm(self._local)

    def _check_consistent(self):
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

    def embed(self, free_values) -> np.ndarray:
        """The table with `free_values` at :attr:`free` and the pinned values at :attr:`pinned`."""
        out = np.empty(self.size)
        out[self.free] = free_values
        out[self.pinned] = self.pinned_values
        return out.reshape(self.shape)

    def _high_pass_solver(self):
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

    def project(self, table, *, high_pass: bool = False) -> np.ndarray:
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

    def _misses(self, values) -> np.ndarray:
        return np.abs(self._local @ values - self._local_rhs)

    def _dykstra(self, values) -> np.ndarray:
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

    def _hold_at_bounds(self, values, held=None) -> np.ndarray:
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

    def _apart_at_bounds(self, values, fresh, held) -> np.ndarray:
        """`values` with the `fresh` ones (on or past a bound) held apart inside it, the others clipped.

        Values held all on the bound would fill the outermost CS bucket beyond its share, which no
        move of the other values can undo; held one quantile spacing apart (``hi - (j + 1/2) w / N``
        for the j-th held at the upper bound, below those `held` there already) they take the
        outermost quantiles instead, and :meth:`even_histogram` can fill in around them.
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

    def even_histogram(self, table, buckets: int) -> np.ndarray:
        """`table` with an even histogram again (CS near 0), moving only values no constraint touches.

        The projection onto the point constraints moves the values around them off the uniform
        quantiles (and holds some at a bound), which leaves some CS buckets a value or two too full
        and others too empty; the optimizers weigh CS too little to undo that. The values neither
        pinned nor in an equation (not in :attr:`support`) can move without changing any constraint's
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
        movable = np.ones(self.size, dtype=bool)
        movable[self.pinned] = False
        if self.has_equations:
            movable[self.support] = False
        if not movable.any() or buckets < 2:
            return x.reshape(self.shape)
        lo, hi = self.bounds
        spacing = self.width / self.size
        quantiles = lo + (np.arange(self.size) + 0.5) * spacing
        held = np.sort(x[~movable])
        nearest = np.clip(np.rint((held - lo) / spacing - 0.5).astype(np.int64), 0, self.size - 1)
        ranked = x.copy()
        indices = np.flatnonzero(movable)
        ranked[indices[np.argsort(x[indices], kind="stable")]] = quantiles[_slots_left(self.size, nearest)]
        ranked = self._gauss_newton_cs(ranked, movable, buckets)
        before, after = (measures.cs(t, bounds=self.bounds, buckets=buckets) for t in (x, ranked))
        return (ranked if after < before else x).reshape(self.shape)

    def _gauss_newton_cs(self, x, movable, buckets) -> np.ndarray:
        """Gauss-Newton rounds on CS over the `movable` values (see :meth:`even_histogram`)."""
        from scipy.linalg import solveh_banded  # imported only when constraints are used (start-up time)

        target = self.size / buckets
        best = measures.cs(x, bounds=self.bounds, buckets=buckets)
        # Past the outer bucket centres the kernel is reflected and a value has no slope: one moved
        # there could never move back. Values inside stay inside (those already there do not move).
        lo, hi = self.bounds
        half = 0.5 * self.width / buckets
        inner = (lo + half, hi - half)
        limits = np.where(x < inner[0], x, inner[0]), np.where(x > inner[1], x, inner[1])
        for _ in range(HISTOGRAM_ROUNDS):
            counts, left, right, slope = measures.soft_bucket_counts(x, self.bounds, buckets)
            left, right, slope = left[movable], right[movable], slope[movable]
            # The kernel's slope is 0 at a bucket's centre, so a value there looks unmovable to the
            # linear model; a floor (the mean slope over a bucket, SLOPE_FLOOR of the largest) lets it
            # move, and the halving below keeps only steps that lower CS. A value past an outer
            # bucket centre has no slope at all (the kernel is reflected there).
            slope = np.maximum(slope, SLOPE_FLOOR * 2.0 * buckets / self.width)
            weight = np.where(left != right, slope * slope, 0.0)
            diagonal = np.bincount(left, weight, buckets) + np.bincount(right, weight, buckets)
            coupling = -np.bincount(left, weight, buckets)[:-1]  # (j, j + 1): the values between them
            # J Jᵀ is singular along the constant vector, which the excess (summing to 0) leaves alone
            ridge = 1e-12 * diagonal.max(initial=0.0) + np.finfo(float).tiny
            y = solveh_banded(np.stack([np.concatenate([[0.0], coupling]), diagonal + ridge]), target - counts)
            step = np.zeros(self.size)
            step[movable] = np.where(left != right, slope * (y[right] - y[left]), 0.0)
            for _halving in range(HISTOGRAM_HALVINGS):
                candidate = np.clip(x + step, *limits)
                value = measures.cs(candidate, bounds=self.bounds, buckets=buckets)
                if value < best:
                    break
                step *= 0.5
            else:
                break
            gain, x, best = best - value, candidate, value
            if gain <= HISTOGRAM_GAIN * best:
                break
        return x

    def free_quantiles(self, quantiles) -> np.ndarray:
        """The sorted `quantiles` without the nearest free one to each pinned value, for the rank map.

        A rank-mapped table then holds the pinned values and the remaining quantiles: its histogram is
        as uniform as the pins allow.
        """
        quantiles = np.asarray(quantiles)
        pins = np.sort(self.pinned_values)
        if not pins.size:
            return quantiles
        return quantiles[_slots_left(quantiles.size, np.searchsorted(quantiles, pins))]

    def residuals(self, table) -> tuple[np.ndarray, np.ndarray]:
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

    def penalty(self, table) -> tuple[float, np.ndarray]:
        """``PENALTY · Σ ((A x - b) / width)²`` and its gradient over the whole table (shape of `table`)."""
        residual = self.penalty_residuals(table)
        gradient = (2.0 * np.sqrt(PENALTY) / self.width) * (self.matrix.T @ residual)
        return float(residual @ residual), gradient.reshape(np.shape(table))

    def penalty_residuals(self, table) -> np.ndarray:
        """``sqrt(PENALTY) (A x - b) / width``: the optimizers' equality residuals."""
        return (np.sqrt(PENALTY) / self.width) * (self.matrix @ np.asarray(table).reshape(-1) - self.rhs)

    def penalty_jacobian(self):
        """The Jacobian of :meth:`penalty_residuals` over the free values (sparse)."""
        return (np.sqrt(PENALTY) / self.width) * self.matrix[:, self.free]


def _slots_left(count: int, wanted) -> np.ndarray:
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


def _diagonal(values):
    import scipy.sparse

    return scipy.sparse.diags(values)


class _LeastNorm:
    """Least-norm solutions ``Aᵀ (A Aᵀ)⁺ r`` of ``A c = r`` for one sparse matrix, factored once.

    Small systems use an eigendecomposition of the Gram matrix (a pseudo-inverse: redundant but
    consistent equations are fine); large ones a sparse LU. :meth:`solve` can also hold some
    variables (columns) fixed, by a rank update of the Gram matrix.
    """

    def __init__(self, matrix):
        import scipy.sparse.linalg

        self.matrix, self.transposed = matrix, matrix.T.tocsr()
        gram = (matrix @ matrix.T).tocsc()
        self.gram, self.lu, self.dense = gram, None, None
        if gram.shape[0] <= DENSE_EQUATIONS:
            self.dense = matrix.toarray()  # m x (values the equations touch): small, and fast to slice
            self.dense_gram = gram.toarray()
            eigenvalues, vectors = np.linalg.eigh(self.dense_gram)
            keep = eigenvalues > eigenvalues.max(initial=0.0) * 1e-12
            self.vectors, self.inverse = vectors[:, keep], 1.0 / eigenvalues[keep]
        else:
            try:
                self.lu = scipy.sparse.linalg.splu(gram)
            except RuntimeError:
                raise InputError(
                    f"the {gram.shape[0]} constraint equations are linearly dependent; with more than "
                    f"{DENSE_EQUATIONS} of them each must be independent (remove repeated points)"
                ) from None

    def solve(self, residual, held=None) -> np.ndarray:
        """The least-norm correction ``c`` with ``A c = r`` (and ``c = 0`` on the `held` columns)."""
        if held is not None:
            return self._solve_held(residual, held)
        if self.lu is not None:
            return self.transposed @ self.lu.solve(residual)
        return self.dense.T @ (self.vectors @ (self.inverse * (self.vectors.T @ residual)))

    def _solve_held(self, residual, held):
        import scipy.sparse.linalg

        if self.dense is not None:
            removed = self.dense[:, held]
            gram = self.dense_gram - removed @ removed.T
            try:
                y = np.linalg.solve(gram, residual)
            except np.linalg.LinAlgError:  # an equation whose values are all held: least squares
                y = np.linalg.lstsq(gram, residual, rcond=None)[0]
            correction = self.dense.T @ y
        else:
            removed = self.matrix.tocsc()[:, np.flatnonzero(held)]
            y = scipy.sparse.linalg.spsolve((self.gram - removed @ removed.T).tocsc(), residual)
            correction = self.transposed @ y
        correction[held] = 0.0
        return correction


def constraint_report(system: ConstraintSystem, table, unconstrained=None, unconstrained_elapsed=None) -> dict:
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
