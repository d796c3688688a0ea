"""The :class:`Constraints` value: what the user sets, checked for NaN and shape, and its dict form."""

from __future__ import annotations

import numbers
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any, SupportsIndex

import numpy as np

from .._validation import MAX_COORDINATE, MAX_VALUE, SUPPORTED_DIMS, InputError, check_bounds, check_shape, describe
from ._constants import AXES
from ._system import ConstraintSystem

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = ["Constraints"]

_DIMS = f"{min(SUPPORTED_DIMS)} to {max(SUPPORTED_DIMS)}"  # for the messages


def _real_array(value: object, name: str) -> np.ndarray:
    """`value` as a float64 array, or a refusal naming `name` (text, objects, complex, booleans, ragged lists)."""
    try:
        array = np.asarray(value)
    except (TypeError, ValueError):  # ragged nested lists
        array = None
    if array is None or (array.size and array.dtype.kind not in "iuf"):
        raise InputError(f"{name} must hold real numbers (integers or floats); got {describe(value)}")
    return array.astype(np.float64)


def _label(labels: tuple[str, ...] | None, j: SupportsIndex, default: str) -> str:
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
        self,
        points: ArrayLike | None = None,
        values: ArrayLike | None = None,
        gradients: ArrayLike | None = None,
        *,
        pinned: ArrayLike | None = None,
        pinned_values: ArrayLike | None = None,
        point_labels: Sequence[str] | None = None,
        pin_labels: Sequence[str] | None = None,
    ) -> None:
        dims: set[int] = set()
        self.pinned_shape: tuple[int, ...] | None = None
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
        for labels, count, name in (
            (self.point_labels, len(self.values), "point_labels"),
            (self.pin_labels, len(self.pin_values), "pin_labels"),
        ):
            if labels is not None and len(labels) != count:
                raise InputError(f"{name} has {len(labels)} labels for {count} constraints")
        for array in (self.pins, self.pin_values, self.points, self.values, self.gradients, self.has_gradient):
            array.setflags(write=False)
        self._check_finite()

    @staticmethod
    def _pins(pinned: ArrayLike | None, pinned_values: ArrayLike | None) -> tuple[np.ndarray, np.ndarray]:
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
            raise InputError(
                f"pinned value {j}: index {tuple(index[j].tolist())} is not a lattice point "
                f"(pins need whole-number indices)"
            )
        far = (np.abs(index) > MAX_COORDINATE).any(axis=1)
        if far.any():  # before the cast to int64, which would wrap them
            j = int(np.flatnonzero(far)[0])
            raise InputError(
                f"pinned value {j}: index {tuple(index[j].tolist())} is beyond the coordinate limit "
                f"{MAX_COORDINATE:.3g} (2**50)"
            )
        return index.astype(np.int64), values

    @staticmethod
    def _points(
        points: ArrayLike | None, values: ArrayLike | None, gradients: Any
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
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
        has: np.ndarray = np.zeros(coords.shape[0], dtype=bool)
        grads: np.ndarray = np.zeros(coords.shape)
        if gradients is not None:
            mask: np.ndarray | None = np.ma.getmaskarray(gradients) if np.ma.isMaskedArray(gradients) else None
            data = _real_array(gradients.data if mask is not None else gradients, "gradients")
            if data.ndim == 1 and coords.shape[1] == 1:
                data = data[:, None]
                mask = None if mask is None else mask[:, None]
            if data.shape != coords.shape:
                raise InputError(f"gradients must have the shape of points {coords.shape}; got {describe(gradients)}")
            if mask is not None and (mask.any(axis=1) != mask.all(axis=1)).any():
                j = int(np.flatnonzero(mask.any(axis=1) != mask.all(axis=1))[0])
                raise InputError(f"point constraint {j}: its gradient is partly masked; mask all of it or none")
            # ~mask.all(axis=1) of the 2-D mask is an array, which numpy's stubs do not tell from a scalar
            has = np.ones(coords.shape[0], dtype=bool) if mask is None else ~mask.all(axis=1)  # type: ignore[assignment]
            grads = np.where(has[:, None], data, 0.0)
        return coords, vals, grads, has

    def _check_finite(self) -> None:
        for j in range(len(self.values)):
            point = self.points[j]
            where = f"{self.point_name(j)}"
            if not np.isfinite(point).all():
                raise InputError(f"{where} has coordinates {self._coords(point)}; coordinates must be finite")
            if np.abs(point).max() > MAX_COORDINATE:
                raise InputError(
                    f"{where} is beyond the coordinate limit {MAX_COORDINATE:.3g} (2**50), where a "
                    f"float64 no longer resolves a lattice cell"
                )
            if not np.isfinite(self.values[j]):
                raise InputError(f"{where} has value {float(self.values[j])}; values must be finite numbers")
            if self.has_gradient[j] and not np.isfinite(self.gradients[j]).all():
                raise InputError(f"{where} has gradient {self.gradients[j].tolist()}; gradients must be finite")
        for k in np.flatnonzero(~np.isfinite(self.pin_values)):
            raise InputError(f"{self.pin_name(k)} has value {float(self.pin_values[k])}; values must be finite numbers")

    @staticmethod
    def _coords(point: np.ndarray) -> str:
        return "(" + ", ".join(f"{a}={float(c):g}" for a, c in zip(AXES, point)) + ")"

    def point_name(self, j: SupportsIndex) -> str:
        """How error messages name point constraint `j`: its label and its coordinates."""
        return f"{_label(self.point_labels, j, 'point constraint')} at {self._coords(self.points[j])}"

    def pin_name(self, j: SupportsIndex) -> str:
        """How error messages name pinned value `j`: its label and its lattice index."""
        return f"{_label(self.pin_labels, j, 'pinned value')} at index {tuple(self.pins[j].tolist())}"

    def __len__(self) -> int:
        return len(self.values) + len(self.pin_values)

    def __repr__(self) -> str:
        gradients = int(self.has_gradient.sum())
        return (
            f"Constraints({len(self.values)} points, {gradients} with gradients, "
            f"{len(self.pin_values)} pinned values, dim={self.dim})"
        )

    def as_dict(self) -> dict[str, Any]:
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
    def from_dict(cls, data: object, *, name: str = "constraints") -> Constraints:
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
            gradient_data = np.array(
                [row if row is not None else [0.0] * points.shape[-1] for row in gradient_rows], dtype=np.float64
            ).reshape(points.shape)
        except (TypeError, ValueError) as error:
            raise InputError(f"{name} holds values that are not numbers: {error}") from None
        gradients = np.ma.masked_array(gradient_data, mask=np.repeat(mask[:, None], points.shape[-1], axis=1))
        return cls(
            points if len(points) else None,
            data.get("values") if len(points) else None,
            gradients if len(points) and (~mask).any() else None,
            pinned=pins if len(pins) else None,
            pinned_values=data.get("pinned_values") if len(pins) else None,
        )

    def system(self, shape: object, bounds: object) -> ConstraintSystem:
        """Check the constraints against a table of `shape` within `bounds` and build their equations."""
        return ConstraintSystem(self, check_shape(shape), check_bounds(bounds, within=MAX_VALUE))
