"""The spectral method: alternating projections (target spectrum, band limit, quantiles), then the polish."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from .. import filters, measures
from ._constants import SPECTRAL_RELAXATION
from ._objective import Objective, shifted
from ._polish import polish
from ._tracker import Tracker

if TYPE_CHECKING:
    from ..constraints import ConstraintSystem

__all__ = ["spectral"]


def _target_amplitude(lag_shape: tuple[int, ...], band_limit: str | None) -> np.ndarray:
    """Target amplitude spectrum on the rfft grid of `lag_shape`, zero at frequency 0.

    Separable: the power is ``1 - prod_i L(ω_i)``, the share of white power outside the square low band.
    Radial: ``1 - L(|ω| / s_d)``, a round hole of the square one's volume (:func:`_equal_volume_scale`),
    times :func:`_round_after_interpolation`, so that the *noise* built on the table, not only the
    table, has a round spectrum. Flat for `band_limit` None.
    """
    rfft_shape = (*lag_shape[:-1], lag_shape[-1] // 2 + 1)
    low = np.ones(rfft_shape)
    if band_limit == "radial":
        low = filters.radial_half_band_response(lag_shape, _equal_volume_scale(len(lag_shape)))
        power = (1.0 - low) * _round_after_interpolation(lag_shape)
    elif band_limit is not None:
        for axis, m in enumerate(lag_shape):
            response = filters.half_band_response(m)[: rfft_shape[axis]]
            view = [1] * len(lag_shape)
            view[axis] = rfft_shape[axis]
            low = low * response.reshape(view)
        power = 1.0 - low
    else:
        power = low
    power.flat[0] = 0.0
    return np.sqrt(power)


def _equal_volume_scale(dim: int) -> float:
    """How much wider than ``L(|ω|)`` the radial target's low band is: to the separable band's volume.

    The separable low band is about the cube ``|ω_i| < 1/4`` (a ``2^-d`` share of the frequencies);
    ``L(|ω|)`` is about the ball inscribed in it, which holds 79% of the cube's volume in 2D, 52% in 3D
    and 31% in 4D (``V_4 = π²/2``): a hole that small leaves low-band power in the noise, widening its
    band. The ball of the cube's volume has radius ``(1/4) s_d`` with ``s_d = 2 / V_d^(1/d)``, ``V_d``
    the unit ball's volume: 1 in 1D, 1.128 in 2D, 1.241 in 3D, 1.342 in 4D.
    """
    ball = math.pi ** (dim / 2) / math.gamma(dim / 2 + 1)
    return 2.0 / ball ** (1.0 / dim)


def _round_after_interpolation(lag_shape: tuple[int, ...]) -> np.ndarray:
    """``sinc⁶(|ω|) / prod_i sinc⁶(ω_i)`` on the rfft grid: the weight that rounds the noise's spectrum.

    Noise interpolated with the quadratic B-spline has the table's power spectrum times the spline's
    squared transfer function ``prod_i sinc⁶(ω_i)`` (sinc³ per axis), which at one ``|ω|`` passes more
    power along the diagonals than along the axes: a round table spectrum gives a square-ish noise
    spectrum. This ratio (1 on the axes, below 1 off them) cancels that in the table's band, so the
    noise's spectrum there is the round ``(1 - L) sinc⁶(|ω|)``.
    """
    rfft_shape = (*lag_shape[:-1], lag_shape[-1] // 2 + 1)
    spline = np.ones(rfft_shape)
    squared = np.zeros(rfft_shape)
    for axis, m in enumerate(lag_shape):
        frequency = np.fft.rfftfreq(m) if axis == len(lag_shape) - 1 else np.fft.fftfreq(m)
        view = [1] * len(lag_shape)
        view[axis] = rfft_shape[axis]
        spline = spline * np.sinc(frequency).reshape(view) ** 6
        squared = squared + np.square(frequency).reshape(view)
    return np.minimum(np.sinc(np.sqrt(squared)) ** 6 / spline, 1.0)


def _impose_spectrum(
    spectrum: np.ndarray, target: np.ndarray, lag_shape: tuple[int, ...], shape: tuple[int, ...]
) -> np.ndarray:
    """The table with the target amplitude spectrum (over-relaxed) and the phases of `spectrum`."""
    import scipy.fft  # on first use: most of the package's import time

    magnitude = np.abs(spectrum)
    target = target * np.sqrt(np.sum(magnitude**2) / np.sum(target**2))
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(magnitude > 0, target / magnitude, 0.0)
    # spectrum * ratio has the target amplitude and the old phases; the over-relaxation factor
    # overshoots where the spectrum is far from the target, capped so a tiny magnitude cannot blow up.
    relaxed = spectrum * ratio * np.minimum(ratio, 4.0) ** SPECTRAL_RELAXATION
    out = scipy.fft.irfftn(relaxed, s=lag_shape, axes=tuple(range(len(shape))), workers=-1)
    return out[tuple(slice(0, n) for n in shape)]


def _uniform_by_rank(y: np.ndarray, bounds: Sequence[float], system: ConstraintSystem | None = None) -> np.ndarray:
    """The table with exactly uniform values (the quantiles of the bounds) in the order of `y`.

    With constraints (a :class:`~stabnoise.constraints.ConstraintSystem`) the pinned values stay, and
    the others take, in their order, the quantiles the pins leave.
    """
    lo, hi = bounds
    quantiles = lo + (np.arange(y.size) + 0.5) * ((hi - lo) / y.size)
    if system is not None and system.pinned.size:
        out = y.ravel().copy()
        out[system.free[np.argsort(out[system.free])]] = system.free_quantiles(quantiles)
        out[system.pinned] = system.pinned_values
        return out.reshape(y.shape)
    out = np.empty(y.size)
    out[np.argsort(y, axis=None)] = quantiles  # deterministic; ties have probability zero
    return out.reshape(y.shape)


def _fit_into_bounds(y: np.ndarray, bounds: Sequence[float]) -> np.ndarray:
    """Centre `y` in the bounds and shrink it to fit if needed (AC is unchanged by both)."""
    lo, hi = bounds
    middle, half = (lo + hi) / 2.0, (hi - lo) / 2.0
    centred = y - y.mean()
    extent = np.abs(centred).max()
    return middle + centred * (min(1.0, half / extent) if extent > 0 else 0.0)


def spectral(
    x0: np.ndarray, objective: Objective, tracker: Tracker, system: ConstraintSystem | None = None
) -> tuple[str, bool]:
    """The spectral method from `x0`: projections until they stop improving, then :func:`~._polish.polish`.

    Every iterate is recorded in `tracker`; with constraints (`system`) each is projected onto them.
    Returns the polish's message and success (a limit raises :class:`~._tracker.Stop` instead).
    """
    w_cs, w_ac, w_bl = objective.weights
    shape = x0.shape
    lag_shape = shape if objective.periodic else tuple(2 * n for n in shape)
    radial = objective.band_limit == "radial"
    target = _target_amplitude(lag_shape, objective.band_limit if w_bl > 0 else None)
    uniform_cs = None  # every rank-mapped table has the same values, hence the same CS
    centre = (objective.bounds[0] + objective.bounds[1]) / 2.0
    equations = system is not None and system.has_equations
    y, phase = x0, "start"
    while True:
        # One FFT serves both the exact AC of this iterate and the spectral step that follows.
        lags, spectrum = measures.lag_products(y - y.mean(), objective.periodic)
        ac = float(np.abs(lags).sum() / lags.flat[0]) - 1.0
        cs = (
            uniform_cs if uniform_cs is not None else measures.cs(y, bounds=objective.bounds, buckets=objective.buckets)
        )
        if phase == "projection" and w_cs > 0 and not equations:
            uniform_cs = cs  # (a projection onto point constraints moves values off the quantiles)
        tracker.record(y, phase, (cs, ac, measures.bl(y, bounds=objective.bounds, band_limit=objective.band_limit)))
        if phase == "projection" and tracker.stalled(phase, without_cs=equations):
            break
        phase = "projection"
        if w_ac > 0 or (radial and w_bl > 0):
            y = _impose_spectrum(spectrum, target, lag_shape, shape)
        # The radial BL is a spectral weight with no large null space to project onto: its step is the
        # target above (the power the round low band leaves), and the polish weighs it exactly.
        if w_bl > 0 and not radial:  # BL measures the table about the centre of its bounds
            y = shifted(filters.band_limit_projection(shifted(y, -centre)), centre)
        y = _uniform_by_rank(y, objective.bounds, system) if w_cs > 0 else _fit_into_bounds(y, objective.bounds)
        if system is not None:  # pins set again, the least-norm correction onto the equations
            y = system.project(y, high_pass=w_bl > 0)
    # the start was recorded: there is a best table
    return polish(tracker.best_table, objective, tracker, system)  # type: ignore[arg-type]
