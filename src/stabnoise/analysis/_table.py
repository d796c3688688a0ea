"""One table's autocorrelation, spectrum, histogram and measures (the paper's Fig. 4)."""

from __future__ import annotations

import dataclasses

import numpy as np

from ..measures import Measures, autocorrelation, measure
from ..table import as_table
from ._lags import _centred_lags, _lag_vectors, white_noise_level
from ._settings import DEFAULT_SIGMAS, HISTOGRAM_BINS
from ._types import Pair, TableLike


@dataclasses.dataclass(frozen=True)
class TableAnalysis:
    """What :func:`analyze_table` measured on one table. Arrays are centred (offset/frequency 0 in the middle).

    Attributes
    ----------
    autocorrelation : ndarray
        ``autoc(k)`` (eq. 4) at every offset; aperiodic: offsets ``-(n-1) .. n-1`` per axis.
    lags : tuple of ndarray
        The integer offset along each axis.
    level : ndarray
        The white-noise `sigmas` level at every offset (:func:`white_noise_level`).
    marked : ndarray of bool
        Offsets with ``|autoc(k)| > level`` — the paper's "unstable periodic points".
    energy : ndarray
        ``|F[x - mean](f)|² / N`` at every frequency (its mean is the table's variance).
    frequencies : tuple of ndarray
        Frequency along each axis in cycles per table cell.
    low_frequency_fraction : float
        Share of the energy with every ``|f_i| < 1/4`` (below half Nyquist): the band that the
        down-up operator of BL keeps, ≈ 2^-d for a white table, ≈ 0 for a band-limited one.
    histogram, edges : ndarray
        Counts of the values in `HISTOGRAM_BINS` equal bins spanning the bounds, and the bin edges.
    measures : Measures
        CS, AC, BL, D² and its p-value (AC periodic or not as `periodic`).
    periodic, sigmas : bool, float
        The settings used.
    """

    autocorrelation: np.ndarray
    lags: tuple
    level: np.ndarray
    marked: np.ndarray
    energy: np.ndarray
    frequencies: tuple
    low_frequency_fraction: float
    histogram: np.ndarray
    edges: np.ndarray
    measures: Measures
    periodic: bool
    sigmas: float

    @property
    def marked_count(self) -> int:
        """Number of marked offsets (k and -k counted separately, as the map shows them)."""
        return int(np.count_nonzero(self.marked))

    @property
    def expected_white_marks(self) -> float:
        """Marks expected for white noise by chance: the Gaussian tail beyond `sigmas` at every lag."""
        import scipy.special  # a tenth of a second to import: only this tail needs it

        lags = int(np.count_nonzero(self.level > 0))
        return float(lags * scipy.special.erfc(self.sigmas / np.sqrt(2.0)))  # two-sided normal tail

    @property
    def peak(self) -> float:
        """Largest ``|autoc(k)|`` over the offsets ``k != 0``."""
        values = np.abs(self.autocorrelation[self.level > 0])
        return float(values.max()) if values.size else 0.0

    def as_dict(self) -> dict:
        """Every scalar, the histogram, and the marked offsets as a list of lag vectors."""
        grids = np.meshgrid(*self.lags, indexing="ij")
        where = np.nonzero(self.marked)
        offsets = np.stack([g[where] for g in grids], axis=-1) if where[0].size else np.zeros((0, len(grids)))
        lo, hi = self.measures.bounds
        expected = float(self.energy.size) / HISTOGRAM_BINS
        return {
            "shape": list(self.energy.shape),
            "periodic": self.periodic,
            "sigmas": self.sigmas,
            "measures": {**self.measures.as_dict(), "buckets": self.measures.buckets, "bounds": [lo, hi]},
            "marked_offsets": self.marked_count,
            "expected_white_marks": self.expected_white_marks,
            "peak_autocorrelation": self.peak,
            "marked": offsets.astype(int).tolist(),
            "low_frequency_fraction": self.low_frequency_fraction,
            "histogram": {
                "counts": self.histogram.astype(int).tolist(),
                "edges": self.edges.tolist(),
                "expected_per_bin": expected,
            },
        }


def analyze_table(
    table: TableLike, *, periodic: bool | None = None, bounds: Pair | None = None, sigmas: float = DEFAULT_SIGMAS
) -> TableAnalysis:
    """Autocorrelation, spectrum, histogram and measures of a table (the paper's Fig. 4).

    Parameters
    ----------
    table : (n,) or (n, m) or (n, m, l) array_like, Table or StabilizationResult
        A non-constant table of even sizes (a :class:`~stabnoise.Table` or a result lends what it
        declares).
    periodic : bool, optional
        Circular offsets (for tables used as wrapping tiles) instead of the paper's zero-padded ones.
        Default: the kind the table declares (a stabilization result, a loaded file), else False.
    bounds : (float, float), optional
        Value bounds for the histogram and CS; default: the table's declared bounds, else (-1, 1).
    sigmas : float
        Mark offsets whose autocorrelation exceeds this many white-noise standard deviations.

    Returns
    -------
    TableAnalysis

    Notes
    -----
    For a white table about ``2 Φ(-sigmas)`` of all offsets are marked by chance (0.27% at 3σ);
    :attr:`TableAnalysis.expected_white_marks` gives that count, so a figure can say how many marks
    a table has beyond chance.
    """
    result = measure(table, bounds=bounds, periodic=periodic)
    periodic = result.periodic  # as given, else as the table declares
    x = as_table(table).values
    r = _centred_lags(autocorrelation(x, periodic=periodic), periodic)
    level = white_noise_level(x.shape, periodic=periodic, sigmas=sigmas)
    marked = (np.abs(r) > level) & (level > 0)
    centred = x.astype(np.float64) - x.mean(dtype=np.float64)
    energy = np.fft.fftshift(np.abs(np.fft.fftn(centred)) ** 2) / x.size
    frequencies = tuple(np.fft.fftshift(np.fft.fftfreq(n)) for n in x.shape)
    grids = np.meshgrid(*frequencies, indexing="ij")
    low = np.ones(x.shape, dtype=bool)
    for grid in grids:
        low &= np.abs(grid) < 0.25
    total = float(energy.sum())
    histogram, edges = np.histogram(x, bins=HISTOGRAM_BINS, range=result.bounds)
    return TableAnalysis(
        autocorrelation=r,
        lags=tuple(_lag_vectors(x.shape, periodic)),
        level=level,
        marked=marked,
        energy=energy,
        frequencies=frequencies,
        low_frequency_fraction=float(energy[low].sum()) / total,
        histogram=histogram,
        edges=edges,
        measures=result,
        periodic=bool(periodic),
        sigmas=float(sigmas),
    )
