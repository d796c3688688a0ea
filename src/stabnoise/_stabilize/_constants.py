"""The stabilizer's constants: the methods, the presets, the tolerances and limits of a run."""

import dataclasses

from .. import measures

__all__ = ["METHODS", "PRESETS", "Preset"]

METHODS = ("spectral", "paper")


@dataclasses.dataclass(frozen=True)
class Preset:
    """Default weights, bounds, kind of AC, whether the terms are normalized, and the band limit."""

    weights: tuple[float, float, float]
    bounds: tuple[float, float]
    periodic: bool
    normalized: bool
    band_limit: str = "separable"


PRESETS = {
    "separable": Preset(weights=(1.0, 1.0, 4.0), bounds=(-1.0, 1.0), periodic=True, normalized=True),
    "isotropic": Preset(
        weights=(1.0, 1.0, 4.0), bounds=(-1.0, 1.0), periodic=True, normalized=True, band_limit="radial"
    ),
    "paper": Preset(weights=(0.1, 1.0, 2.0), bounds=(-0.5, 0.5), periodic=False, normalized=False),
}
PRESETS = {"default": PRESETS["isotropic"], **PRESETS}

#: Over-relaxation of the amplitude step: the imposed amplitude is ``A (A / |X|)^γ``.
SPECTRAL_RELAXATION = 0.5
#: A phase ends when its last `PATIENCE` iterations lowered its best objective by less than
#: `STALL_TOLERANCE` of that objective, or by less than `PROGRESS_TOLERANCE` of what the run has gained
#: since its start: the second rule ends large tables, whose objective keeps creeping down long after
#: the gains have become negligible.
STALL_TOLERANCE = {"projection": 1e-2, "polish": 1e-2}
PROGRESS_TOLERANCE = 5e-5
PATIENCE = 20
#: ε of the smoothed |autocorrelation| in the paper's residuals and in the last stage of the polish:
#: the measures' own default, so the polished objective is the one ``measures.ac`` differentiates.
AC_SMOOTHING = measures.DEFAULT_AC_SMOOTHING
#: The polish follows a continuation in ε: a smoother |r| first (the L1-like sum of |r| is hard for
#: quasi-Newton steps), then sharper ones, each stage starting from the best table so far. It stops
#: at the first stage that gains less than `STAGE_GAIN` of the objective.
POLISH_SMOOTHING = (1e-3, 1e-4, 1e-5, AC_SMOOTHING)
STAGE_GAIN = 1e-3
#: Smallest table size per axis: the wavelet filters halve each axis, and 4 keeps a low band.
MIN_SIZE = 4
#: Widths ``hi - lo`` of the bounds the stabilizer accepts. BL grows with the width squared and the CS
#: gradient with its inverse; inside this range both stay normal float64 numbers for any table size,
#: and the optimizers' absolute tolerances keep their meaning.
WIDTH_RANGE = (1e-100, 1e100)
#: Largest weight. The objective is a weighted sum of terms that, for bounds within :data:`WIDTH_RANGE`,
#: stay within float64's range by far; larger weights would overflow its products and sums (1e308 made it
#: infinite), and scaling all three together changes nothing else.
MAX_WEIGHT = 1e100
#: BLAS threads inside a stabilization run. L-BFGS-B, the trust-region solver and the separable
#: projections do many small vector and matrix operations per iteration, where OpenBLAS threads cost
#: more than they gain (a 2D 128² table stabilized 2-3x faster on one thread on two busy cores;
#: benchmarks/results/stabilize.md). The limit holds only during the run; None leaves the threads as
#: they are. Every BLAS the optimizers use is loaded before the limit starts, so that it reaches them all
#: in a fresh process's first run too.
OPTIMIZER_BLAS_THREADS = 1
#: Bytes per table value the stabilizer holds at its peak, besides the lag grid: the L-BFGS-B history
#: (2 x 10 vectors) and about a dozen working tables, all float64.
BYTES_PER_VALUE = 8 * (2 * 10 + 12)
#: Bytes per value of the lag grid (the table's size, or 2^d times it zero-padded): its lags, their
#: ratios, the smoothed |r| and the half-size complex spectrum.
BYTES_PER_LAG = 8 * 4
#: Most Gauss-Newton rounds of :func:`~._constrained.even_histogram`, which evens a constrained table's
#: histogram (each a tridiagonal solve); it stops earlier once a round no longer lowers CS.
HISTOGRAM_ROUNDS = 20
#: Halvings of a Gauss-Newton step that does not lower CS before the rounds give up.
HISTOGRAM_HALVINGS = 10
#: The rounds stop when one gains less than this share of the CS left.
HISTOGRAM_GAIN = 1e-3
#: The least slope of a CS bucket weight the Gauss-Newton rounds assume, as a share of the largest.
SLOPE_FLOOR = 0.5
