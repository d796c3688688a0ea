"""Properties over independent seeds: estimates with their uncertainty, and when two differ."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Iterable
from typing import Any

import numpy as np

from .._validation import check_count
from ._noise import analyze_noise
from ._results import NoiseAnalysis
from ._sampling import root_seed
from ._settings import DEFAULT_SEEDS
from ._types import NoiseFactory, Seed


@dataclasses.dataclass(frozen=True)
class Estimate:
    """A property over independent seeds: its mean, its standard deviation and the value of every seed.

    NaN values (a property that does not apply) make the estimate NaN.
    """

    mean: float
    std: float
    values: tuple

    @classmethod
    def of(cls, values: Iterable[float]) -> Estimate:
        """The estimate of the values of a property over seeds (sample standard deviation, ddof = 1)."""
        array = np.asarray([float(v) for v in values], dtype=np.float64)
        if array.size == 0 or np.isnan(array).any():
            return cls(mean=float("nan"), std=float("nan"), values=tuple(array.tolist()))
        std = float(array.std(ddof=1)) if array.size > 1 else 0.0
        return cls(mean=float(array.mean()), std=std, values=tuple(array.tolist()))

    @property
    def standard_error(self) -> float:
        """The standard deviation of the mean, ``std / sqrt(seeds)``."""
        return self.std / np.sqrt(len(self.values))

    def as_dict(self) -> dict:
        """Mean, standard deviation, standard error of the mean and the per-seed values."""
        return {
            "mean": self.mean,
            "std": self.std,
            "standard_error": float(self.standard_error),
            "values": list(self.values),
        }


def separated(a: Estimate, b: Estimate, *, factor: float = 2.0) -> bool:
    """Whether two means differ by more than `factor` times their combined uncertainty.

    The combined uncertainty of ``mean_a - mean_b`` is ``sqrt(se_a² + se_b²)`` with ``se = std /
    sqrt(seeds)`` the standard error of each mean (independent seeds: the variances add). With the
    default factor 2 two estimates of the same property of the same process are separated by chance in
    about 5% of comparisons (for means close to normal). NaN is never separated.
    """
    if np.isnan(a.mean) or np.isnan(b.mean):
        return False
    combined = float(np.hypot(a.standard_error, b.standard_error))
    return abs(a.mean - b.mean) > factor * combined


@dataclasses.dataclass(frozen=True)
class SeededAnalysis:
    """:func:`analyze_noise` for each of independent seeds (:func:`analyze_seeds`).

    Attributes
    ----------
    name : str
    runs : tuple of NoiseAnalysis
        One per seed, in order; ``runs[0]`` is drawn in the figures.
    seeded : bool
        Whether the noise depends on the seed. If not (a noise on one fixed table), the seeds only
        move the sampling: over a whole period (``setup.sampling == "period"``) they change its
        sub-sample origin alone, so the standard deviation covers the sampling and nothing else — the
        mean is that one table's property, not that of the process the table came from; with
        windowed tiles it also covers which parts of the table were seen.
    """

    name: str
    runs: tuple
    seeded: bool

    @property
    def first(self) -> NoiseAnalysis:
        """The analysis of the first seed."""
        return self.runs[0]

    @property
    def seeds(self) -> list[int]:
        """The seed of every run."""
        return [run.setup.seed for run in self.runs]

    def estimate(self, score: Callable[[NoiseAnalysis], float]) -> Estimate:
        """Mean and standard deviation of ``score(run)`` (a NoiseAnalysis → float) over the runs."""
        return Estimate.of(score(run) for run in self.runs)


def seed_sequence(rng: Seed, seeds: int) -> list[int]:
    """`seeds` independent integer seeds spawned from the root seed of `rng`."""
    seeds = check_count(seeds, name="seeds")
    children = np.random.SeedSequence(root_seed(rng)).spawn(seeds)
    return [int(child.generate_state(1)[0]) for child in children]


def analyze_seeds(
    make_noise: NoiseFactory,
    *,
    seeds: int = DEFAULT_SEEDS,
    name: str = "noise",
    rng: Seed = 0,
    seeded: bool = True,
    progress: Callable[[int], object] | None = None,
    **options: Any,
) -> SeededAnalysis:
    """:func:`analyze_noise` for `seeds` independent seeds spawned from `rng`.

    Parameters
    ----------
    make_noise : callable ``seed -> Noise``
    seeds : int
        Number of independent seeds (at least 1; :data:`DEFAULT_SEEDS`). A seeded noise gets a new
        table or permutation for each; every noise gets new sampling origins.
    name, rng, seeded, **options
        As for :func:`analyze_noise` (`rng` seeds the seeds).
    progress : callable ``int -> None``, optional
        Told the index of each seed (from 0) as its analysis starts.

    Returns
    -------
    SeededAnalysis
        Use :meth:`SeededAnalysis.estimate` for any property's mean ± standard deviation, and
        :func:`separated` to compare two.
    """
    runs = []
    for index, seed in enumerate(seed_sequence(rng, seeds)):
        if progress:
            progress(index)
        runs.append(analyze_noise(make_noise, name=name, rng=seed, seeded=seeded, **options))
    return SeededAnalysis(name=name, runs=tuple(runs), seeded=bool(seeded))
