"""The weighted objective of a run, and the paper's objective as least-squares residuals."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from .. import filters, measures
from ._constants import AC_SMOOTHING

if TYPE_CHECKING:
    from numpy.typing import ArrayLike
    from scipy.sparse.linalg import LinearOperator

__all__ = ["Objective", "least_squares_problem", "shifted"]

#: The residuals of a least-squares problem at a flat table, and their Jacobian there.
Residuals = Callable[[np.ndarray], np.ndarray]
Jacobian = Callable[[np.ndarray], "LinearOperator"]
#: A linear operator on tables (a low band) and everything a Jacobian needs at one point.
_Operator = Callable[[np.ndarray], np.ndarray]
_Point = dict[str, Any]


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

    def terms(self, table: ArrayLike) -> tuple[float, float, float]:
        """Exact CS, AC and BL of `table`."""
        return (
            measures.cs(table, bounds=self.bounds, buckets=self.buckets),
            measures.ac(table, periodic=self.periodic),
            measures.bl(table, bounds=self.bounds, band_limit=self.band_limit),
        )

    def value(self, terms: Sequence[float]) -> float:
        return float(self.factors @ np.asarray(terms))

    def value_and_gradient(self, table: np.ndarray, smoothing: float = AC_SMOOTHING) -> tuple[float, np.ndarray]:
        """Objective with AC smoothed by `smoothing`, and its gradient (zero-weight terms skipped)."""
        total, grad = 0.0, np.zeros(table.shape)
        parts: tuple[Callable[[np.ndarray], tuple[float, np.ndarray]], ...] = (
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


def shifted(y: np.ndarray, by: float) -> np.ndarray:
    """``y + by``; `y` itself when `by` is 0, so that tables on bounds centred on 0 keep every bit."""
    return y + by if by else y


def least_squares_problem(objective: Objective, shape: tuple[int, ...]) -> tuple[Residuals, Jacobian]:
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
    size = int(np.prod(shape))
    k = objective.buckets
    roots = np.sqrt(objective.factors)
    low_band, low_band_adjoint = _low_band(objective.band_limit)
    linearize = _linearization(objective, shape, low_band)

    def residuals(flat: np.ndarray) -> np.ndarray:
        c = linearize(flat)
        return np.concatenate(
            [
                roots[0] * (c["counts"] - size / k),
                roots[1] * c["rho"].ravel(),
                roots[2] * c["low"].ravel(),
            ]
        )

    def jacobian(flat: np.ndarray) -> LinearOperator:
        return _jacobian(linearize(flat), roots, shape, objective.periodic, low_band, low_band_adjoint)

    return residuals, jacobian


def _low_band(band_limit: str) -> tuple[_Operator, _Operator]:
    """The operator ``M`` of ``BL = ||M(X - c)||²`` and its adjoint, for both band limits."""
    # BL = ||M(X - c)||² for both band limits; the radial M is symmetric
    radial = band_limit == "radial"
    return (filters.radial_low_band, filters.radial_low_band) if radial else (filters.down_up, filters.down_up_adjoint)


def _linearization(objective: Objective, shape: tuple[int, ...], low_band: _Operator) -> Callable[[np.ndarray], _Point]:
    """``linearize(flat)``: everything the residuals and their Jacobian need at a point, as a dict."""
    import scipy.sparse  # imported only when a stabilization runs (start-up time)

    size = int(np.prod(shape))
    periodic, bounds, k = objective.periodic, objective.bounds, objective.buckets
    eps = AC_SMOOTHING
    centre = (bounds[0] + bounds[1]) / 2.0  # BL measures the table about it
    cache: dict[str, _Point] = {}

    def linearize(flat: np.ndarray) -> _Point:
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
            x=flat.copy(),
            counts=counts,
            cs_jacobian=cs_jacobian,
            centred=centred,
            spectrum=spectrum,
            energy=energy,
            r=r,
            rho=rho,
            d_rho=d_rho,
            low=low_band(shifted(x, -centre)),
        )
        return cache["last"]

    return linearize


def _jacobian(
    c: _Point,
    roots: np.ndarray,
    shape: tuple[int, ...],
    periodic: bool,
    low_band: _Operator,
    low_band_adjoint: _Operator,
) -> LinearOperator:
    """The residuals' Jacobian at the point `c` linearizes, as a LinearOperator."""
    import scipy.sparse.linalg

    size = int(np.prod(shape))
    n_cs, n_ac = c["cs_jacobian"].shape[0], c["r"].size

    def matvec(v: ArrayLike) -> np.ndarray:
        v = np.asarray(v).reshape(shape)
        d_r = measures.autocorrelation_jvp(c["centred"], c["spectrum"], v, c["r"], c["energy"], periodic)
        return np.concatenate(
            [
                roots[0] * (c["cs_jacobian"] @ v.ravel()),
                roots[1] * (c["d_rho"] * d_r).ravel(),
                roots[2] * low_band(v).ravel(),
            ]
        )

    def rmatvec(u: ArrayLike) -> np.ndarray:
        u = np.asarray(u).ravel()
        u_cs, u_ac, u_bl = u[:n_cs], u[n_cs : n_cs + n_ac], u[n_cs + n_ac :]
        weights = c["d_rho"] * u_ac.reshape(c["r"].shape)
        grad = roots[0] * (c["cs_jacobian"].T @ u_cs).reshape(shape)
        grad = grad + roots[1] * measures.autocorrelation_vjp(c["centred"], c["spectrum"], weights, c["r"], c["energy"])
        return (grad + roots[2] * low_band_adjoint(u_bl.reshape(shape))).ravel()

    return scipy.sparse.linalg.LinearOperator((n_cs + n_ac + size, size), matvec=matvec, rmatvec=rmatvec)
