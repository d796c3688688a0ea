"""The properties a comparison scores: the columns of the report, one per property of the paper's section 1.

Each :class:`Property` scores one seed's :class:`stabnoise.analysis.NoiseAnalysis` so that lower is
better, and prints its mean ± standard deviation over the seeds; :data:`PROPERTIES` holds them by key.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from typing import Any

from .. import analysis

__all__ = ["PROPERTIES"]


@dataclasses.dataclass(frozen=True)
class Property:
    """One column of the comparison: its score per seed (lower is better) and what to print beside it."""

    label: str
    ideal: str
    # each of a NoiseAnalysis of a noise (analyze_noise sets every part of it, which its type leaves optional)
    number: Callable[[Any], float]  # the score of one seed, averaged over the seeds
    detail: Callable[[Any], str] | None = None  # more about the first seed, or None

    def estimate(self, result: analysis.SeededAnalysis) -> analysis.Estimate:
        """Mean and standard deviation of the score over the seeds of `result`."""
        return result.estimate(self.number)

    def text(self, result: analysis.SeededAnalysis) -> str:
        """``mean ± std`` of the score, and the detail of the first seed in brackets."""
        value = _mean_std(self.estimate(result))
        return f"{value} ({self.detail(result.first)})" if self.detail else value


def _mean_std(estimate: analysis.Estimate) -> str:
    if math.isnan(estimate.mean):
        return "n/a"
    return f"{estimate.mean:.3g} ± {estimate.std:.2g}"


def _periodicity_detail(n: Any) -> str:
    p = n.periodicity
    where = "over one period" if p.exact else f"over {p.field_samples}² cells"
    return f"peak {p.peak:.3f} at {tuple(p.peak_lag)}, correlation length {p.correlation_length}, {where}"


def _bounded_score(n: Any) -> float:
    return n.amplitude.outside_range_fraction if n.amplitude.range else math.nan


#: The properties of the paper's section 1, each scored so that lower is better.
PROPERTIES = {
    "reproducible": Property(
        "reproducible",
        "same seed, same bytes (score 0)",
        lambda n: 0.0 if n.reproducibility.same_seed_identical else 1.0,
    ),
    "bounded": Property(
        "bounded",
        "no sample outside the documented range",
        _bounded_score,
        lambda n: f"uses {n.amplitude.range_used:.0%} of it" if n.amplitude.range else "no range declared",
    ),
    "band_limited": Property(
        "band-limited",
        "no energy outside the best octave [f, 2f]",
        lambda n: n.band.best_outside,
        lambda n: f"f = {n.band.best_low:.3g}; {n.band.outside:.1%} outside [{n.band.low:g}, {n.band.high:g}]",
    ),
    "non_periodic": Property(
        "non-periodic",
        "no autocorrelation peak beyond the correlation length above the level (score < 1)",
        lambda n: n.periodicity.peak_over_level,
        _periodicity_detail,
    ),
    "stationary": Property(
        "stationary",
        "equal local variance everywhere (CV of block variances)",
        lambda n: n.stationarity.local_variance_cv,
    ),
    "isotropic": Property(
        "isotropic",
        "equal power in every direction (CV of wedge powers)",
        lambda n: n.anisotropy.value,
    ),
    "lattice": Property(
        "lattice-free",
        "lattice points like any other (|log std ratio| + |log axis energy|)",
        lambda n: (
            abs(math.log(max(n.lattice.lattice_std_ratio, 1e-12)))
            + abs(math.log(max(n.lattice.axis_energy_ratio, 1e-12)))
        ),
        lambda n: f"std {n.lattice.lattice_std_ratio:.2f}, axes {n.lattice.axis_energy_ratio:.2f}",
    ),
}
