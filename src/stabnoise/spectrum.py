"""Power spectra of sampled noise and the numbers read from them (Lagae et al. 2010, section 2).

- :func:`power_spectrum` — Bartlett's estimate: the average of the periodograms of independent tiles.
- :func:`radial_profile` — the spectrum averaged over rings of equal frequency magnitude.
- :func:`band_fractions` — the fraction of energy below, inside and above a band (an octave).
- :func:`best_octave` — the octave ``[f, 2f]`` holding the most energy, whatever the noise's scale.
- :func:`wedge_power` / :func:`anisotropy` — angular power in wedges of a 2D spectrum (cells of equal
  solid angle of a 3D one) and one number summarizing how uneven it is.
- :func:`axis_energy_ratio` — energy on the frequency axes compared with the rest of its ring (the
  signature of axis-aligned lattice artefacts).

Frequencies are in cycles per unit of the noise domain: a tile sampled with `spacing` units between
samples has its Nyquist frequency at ``1 / (2 spacing)``.

References
----------
.. [1] A. Lagae, S. Lefebvre, R. Cook, T. DeRose, G. Drettakis, D. S. Ebert, J. P. Lewis, K. Perlin and
   M. Zwicker, "A Survey of Procedural Noise Functions", Computer Graphics Forum 29(8), 2010.
.. [2] M. S. Bartlett, "Periodogram analysis and continuous spectra", Biometrika 37, 1950.
"""

from __future__ import annotations

import dataclasses
import warnings
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from ._validation import MAX_VALUE, InputError, check_choice, check_count, describe

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = [
    "DEFAULT_CELLS_3D",
    "DEFAULT_WEDGES",
    "MIN_TILE_SIZE",
    "PowerSpectrum",
    "anisotropy",
    "axis_energy_ratio",
    "band_fractions",
    "best_octave",
    "power_spectrum",
    "radial_profile",
    "wedge_power",
]

#: Number of angular wedges over [0, π) (a real field's spectrum is point-symmetric).
DEFAULT_WEDGES = 16

#: Number of direction cells of equal solid angle over the half sphere of a 3D spectrum: 3 bands of equal
#: height in cos θ times 6 sectors in φ (``2 b²`` cells for ``b`` bands keeps them about as wide as
#: they are high), close to the 2D default.
DEFAULT_CELLS_3D = 18

#: Smallest tile side that still resolves a spectrum (fewer samples: an error).
MIN_TILE_SIZE = 8

#: Fewer tiles than this give a noisy estimate (relative error 1/sqrt(tiles) per bin): a warning.
MIN_TILES_WARNING = 4

WINDOWS = ("hann", "none")


@dataclasses.dataclass(frozen=True)
class PowerSpectrum:
    """An averaged power spectrum, centred (zero frequency in the middle, as ``numpy.fft.fftshift``).

    Attributes
    ----------
    power : ndarray
        Power per frequency bin, normalized so that its mean over the bins is the mean variance of the
        (windowed) tiles: a white field of variance σ² has ``power ≈ σ²`` everywhere.
    frequencies : tuple of ndarray
        Centred frequency of every index along each axis, in cycles per unit.
    tiles : int
        Number of periodograms averaged.
    spacing : float
        Units between neighbouring samples.
    window : str
        Taper applied to each tile before its transform.
    """

    power: np.ndarray
    frequencies: tuple
    tiles: int
    spacing: float
    window: str

    @property
    def nyquist(self) -> float:
        """Highest frequency resolved along every axis, ``1 / (2 spacing)``."""
        return 0.5 / self.spacing

    @property
    def resolution(self) -> float:
        """Coarsest frequency step over the axes, the width of one ring of :func:`radial_profile`."""
        return max(float(f[1] - f[0]) for f in self.frequencies)

    def grids(self) -> Sequence[np.ndarray]:
        """Frequency of every bin along each axis, broadcast to the spectrum's shape."""
        return np.meshgrid(*self.frequencies, indexing="ij")

    def magnitude(self) -> np.ndarray:
        """Euclidean frequency magnitude ``|f|`` of every bin."""
        return np.sqrt(sum(g * g for g in self.grids()))

    def max_magnitude(self) -> np.ndarray:
        """Largest per-axis frequency ``max_i |f_i|`` of every bin (the lattice's own norm)."""
        return np.max(np.abs(np.stack(self.grids())), axis=0)


#: Sample spacings :func:`power_spectrum` accepts (units per sample): within it, the frequencies
#: ``k / (n spacing)``, their squares and the power's scale stay normal float64 numbers.
SPACING_RANGE = (1e-100, 1e100)


def check_spacing(spacing: object) -> float:
    """`spacing` as a float of units per sample, positive and finite; anything else is refused."""
    if isinstance(spacing, bool) or not (
        isinstance(spacing, (int, float, np.integer, np.floating)) and np.isfinite(float(spacing)) and spacing > 0
    ):
        raise InputError(f"spacing must be a positive number of units per sample; got {describe(spacing)}")
    low, high = SPACING_RANGE
    if not low <= spacing <= high:
        raise InputError(
            f"spacing must be from {low:g} to {high:g} units per sample (the frequencies k / (n spacing) and their "
            f"squares stay normal float64 numbers); got {spacing!r}"
        )
    return float(spacing)


def _check_spectrum(spectrum: object) -> PowerSpectrum:
    """The check of the functions that read a spectrum: a :class:`PowerSpectrum`, nothing else."""
    if not isinstance(spectrum, PowerSpectrum):
        raise TypeError(f"spectrum must be a PowerSpectrum (as power_spectrum returns); got {describe(spectrum)}")
    return spectrum


def _window(shape: tuple[int, ...], window: str) -> np.ndarray:
    if window == "none":
        return np.ones(shape)
    taper = np.ones(shape)
    for axis, n in enumerate(shape):
        along = 0.5 - 0.5 * np.cos(2.0 * np.pi * np.arange(n) / n)  # periodic Hann, as for FFTs
        taper = taper * along.reshape([n if a == axis else 1 for a in range(len(shape))])
    return taper


def power_spectrum(fields: ArrayLike, *, spacing: float = 1.0, window: str = "hann") -> PowerSpectrum:
    """Bartlett estimate of the power spectrum: the mean periodogram of independent tiles.

    Parameters
    ----------
    fields : (tiles, n1[, n2[, n3]]) array_like
        Independent tiles of samples on a regular grid, one per leading index.
    spacing : float
        Distance between neighbouring samples, in units of the noise domain.
    window : {'hann', 'none'}
        Taper of every tile. 'hann' (default) keeps the edges of a tile that does not wrap from leaking
        energy onto the frequency axes; 'none' is exact for periodic tiles.

    Returns
    -------
    PowerSpectrum

    Notes
    -----
    Each tile has its mean removed and is multiplied by the window ``w``; its periodogram is

    .. math:: P(f) = |\\mathcal{F}[w (x - \\bar x)](f)|^2 / \\sum w^2,

    so that with ``w = 1`` Parseval's identity reads ``mean_f P(f) = mean_x (x - x̄)²``. For white noise
    of variance σ² every bin has expectation σ² and, averaged over T tiles, a relative standard error of
    about ``1/sqrt(T)``.
    """
    import scipy.fft  # on first use: most of the package's import time

    window = check_choice(window, WINDOWS, name="window")
    spacing = check_spacing(spacing)
    array = np.asarray(fields)
    if array.dtype.kind not in "biuf" or array.ndim not in (2, 3, 4):
        raise InputError(f"fields must be real tiles of shape (tiles, n1[, n2[, n3]]); got {describe(array)}")
    shape = array.shape[1:]
    if min(shape) < MIN_TILE_SIZE:
        raise InputError(
            f"fields have tiles of shape {shape}; a spectrum needs at least {MIN_TILE_SIZE} samples per axis"
        )
    if not np.all(np.isfinite(array)):
        raise InputError("fields contain NaN or infinite values; every sample must be finite")
    top = max(-float(array.min()), float(array.max()))
    if top > MAX_VALUE:  # the power squares the samples' sums
        raise InputError(
            f"fields hold a sample of magnitude {top:.3g}; at most {MAX_VALUE:g} is allowed (the power "
            f"squares sums of the samples)"
        )
    if array.shape[0] < MIN_TILES_WARNING:
        warnings.warn(
            f"averaging only {array.shape[0]} tile(s): each spectrum bin has a relative error of about "
            f"{1 / np.sqrt(array.shape[0]):.0%}; use at least {MIN_TILES_WARNING}",
            stacklevel=2,
        )
    axes = tuple(range(1, array.ndim))
    taper = _window(shape, window)
    centred = array.astype(np.float64) - array.mean(axis=axes, keepdims=True, dtype=np.float64)
    transform = scipy.fft.fftn(centred * taper, axes=axes, workers=-1)
    power = np.mean(np.abs(transform) ** 2, axis=0) / np.sum(taper * taper)
    frequencies = tuple(np.fft.fftshift(np.fft.fftfreq(n, d=float(spacing))) for n in shape)
    return PowerSpectrum(
        power=np.fft.fftshift(power),
        frequencies=frequencies,
        tiles=int(array.shape[0]),
        spacing=float(spacing),
        window=window,
    )


def _ring_index(spectrum: PowerSpectrum) -> np.ndarray:
    return np.rint(spectrum.magnitude() / spectrum.resolution).astype(np.int64)


def radial_profile(spectrum: PowerSpectrum) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Radially averaged power: the mean power over rings of width :attr:`PowerSpectrum.resolution`.

    Returns
    -------
    frequency : ndarray
        Centre of every ring in cycles per unit (ring 0 is the zero frequency), up to the Nyquist
        frequency (rings beyond it are only partly inside the sampled square and are left out).
    power : ndarray
        Mean power of the bins in each ring.
    count : ndarray of int
        Number of bins in each ring.
    """
    spectrum = _check_spectrum(spectrum)
    ring = _ring_index(spectrum).ravel()
    count = np.bincount(ring)
    total = np.bincount(ring, spectrum.power.ravel())
    rings = int(np.floor(spectrum.nyquist / spectrum.resolution + 1e-9)) + 1
    count, total = count[:rings], total[:rings]
    power = np.divide(total, count, out=np.zeros(rings), where=count > 0)
    return np.arange(rings) * spectrum.resolution, power, count


def _ring_power_at_bins(spectrum: PowerSpectrum) -> np.ndarray:
    """The ring-averaged power at the ring of every bin (over all rings, also beyond Nyquist)."""
    ring = _ring_index(spectrum)
    count = np.bincount(ring.ravel())
    total = np.bincount(ring.ravel(), spectrum.power.ravel())
    mean = np.divide(total, count, out=np.zeros(count.size), where=count > 0)
    return mean[ring]


def band_fractions(spectrum: PowerSpectrum, band: tuple[float, float] = (0.25, 0.5)) -> dict[str, float]:
    """Fractions of the spectral energy below, inside and above a band of frequencies.

    Parameters
    ----------
    spectrum : PowerSpectrum
    band : (float, float)
        ``(low, high)`` in cycles per unit. The default is the octave of a noise with one lattice cell
        per unit: from half its Nyquist frequency (1/4) to its Nyquist frequency (1/2).

    Returns
    -------
    dict
        ``below``, ``inside``, ``above`` (summing to 1) and ``outside = below + above``.

    Notes
    -----
    A bin is placed by its largest per-axis frequency ``max_i |f_i|``: the lattice band of a separable
    noise (wavelet noise removes the tiles' content where *every* axis is below half Nyquist) is a
    square annulus, not a round one.
    """
    spectrum = _check_spectrum(spectrum)
    try:
        low, high = (float(b) for b in band)
    except (TypeError, ValueError):
        low = high = float("nan")
    if not (np.isfinite(low) and np.isfinite(high) and 0 <= low < high):
        raise InputError(f"band must be a pair (low, high) with 0 <= low < high; got {describe(band)}")
    norm = spectrum.max_magnitude()
    total = float(spectrum.power.sum())
    if total <= 0:
        raise InputError("the spectrum has no energy (constant tiles); band fractions are undefined")
    below = float(spectrum.power[norm < low].sum()) / total
    above = float(spectrum.power[norm > high].sum()) / total
    return {"below": below, "inside": 1.0 - below - above, "above": above, "outside": below + above}


def best_octave(spectrum: PowerSpectrum) -> tuple[float, float]:
    """The octave ``[f, 2f]`` of frequency magnitudes that holds the largest share of the energy.

    A scale-free band limitation: noise of any feature size can be compared by the share it leaves
    outside its own best octave (``1 - inside``), where :func:`band_fractions` needs the octave given.

    Returns
    -------
    low : float
        ``f`` in cycles per unit, scanned over the ring frequencies of :func:`radial_profile`
        (multiples of :attr:`PowerSpectrum.resolution`) with ``2 f`` at most the Nyquist frequency.
    inside : float
        Share of the whole spectrum's energy with ``f <= |k| < 2 f`` (Euclidean magnitude: a round annulus).
    """
    spectrum = _check_spectrum(spectrum)
    magnitude = spectrum.magnitude().ravel()
    order = np.argsort(magnitude, kind="stable")
    magnitude = magnitude[order]
    cumulative = np.concatenate([[0.0], np.cumsum(spectrum.power.ravel()[order])])
    total = float(cumulative[-1])
    if total <= 0:
        raise InputError("the spectrum has no energy (constant tiles); its best octave is undefined")
    steps = int(np.floor(spectrum.nyquist / (2 * spectrum.resolution) + 1e-9))
    if steps < 1:
        raise InputError("the spectrum is too coarse for an octave below its Nyquist frequency")
    lows = np.arange(1, steps + 1) * spectrum.resolution
    below = cumulative[np.searchsorted(magnitude, lows - 1e-12)]  # energy with |k| < f
    inside = cumulative[np.searchsorted(magnitude, 2 * lows - 1e-12)] - below
    best = int(np.argmax(inside))
    return float(lows[best]), float(inside[best]) / total


def wedge_power(spectrum: PowerSpectrum, *, wedges: int | None = None) -> np.ndarray:
    """Relative power per direction: in angular wedges of a 2D spectrum, cells of a 3D one.

    The bins with ``0 < |f| <= Nyquist`` (the disc or ball inscribed in the sampled square or cube, so
    that no direction sees more of it than another) are split by direction into `wedges` cells. The
    power of each cell is divided by what an isotropic spectrum with the same radial profile would put
    there, so an isotropic spectrum gives 1 in every cell whatever its radial shape.

    Parameters
    ----------
    spectrum : PowerSpectrum
        A 2D or 3D spectrum.
    wedges : int, optional
        2D: equal wedges over [0, π), at least 2 (default :data:`DEFAULT_WEDGES`). 3D: ``2 b²`` cells
        for ``b`` bands (2, 8, 18, 32, ...; default :data:`DEFAULT_CELLS_3D`).

    Returns
    -------
    (wedges,) ndarray
        2D: the ratio for wedges starting at angles ``0, π/wedges, ...`` from the first axis.
        3D: band-major — band ``i`` holds the directions with ``i/b <= |cos θ| < (i+1)/b`` (θ from the
        third axis), sector ``j`` those with azimuth ``φ`` (from the first axis towards the second) in
        ``[j, j+1) · 2π/(2b)``, a direction and its opposite counted as one (a real field's spectrum
        is point-symmetric): every cell covers the same solid angle.
    """
    spectrum = _check_spectrum(spectrum)
    dim = spectrum.power.ndim
    if dim not in (2, 3):
        raise InputError(f"wedge power needs a 2D or 3D spectrum; got one of shape {spectrum.power.shape}")
    if dim == 2:
        wedges = check_count(DEFAULT_WEDGES if wedges is None else wedges, name="wedges", minimum=2, maximum=360)
        f0, f1 = spectrum.grids()
        radius = np.hypot(f0, f1)
        inside = (radius > 0) & (radius <= spectrum.nyquist)
        angle = np.mod(np.arctan2(f1, f0), np.pi)
        index = np.minimum((angle / (np.pi / wedges)).astype(np.int64), wedges - 1)[inside]
    else:
        wedges = check_count(
            DEFAULT_CELLS_3D if wedges is None else wedges, name="wedges", minimum=2, maximum=2 * 64**2
        )
        bands = int(round(np.sqrt(wedges / 2)))
        if 2 * bands * bands != wedges:
            raise InputError(f"wedges of a 3D spectrum must be 2 b² for b bands (2, 8, 18, 32, ...); got {wedges}")
        index, inside = _sphere_cells(spectrum, bands)
    observed = np.bincount(index, spectrum.power[inside], minlength=wedges)
    expected = np.bincount(index, _ring_power_at_bins(spectrum)[inside], minlength=wedges)
    return np.divide(observed, expected, out=np.ones(wedges), where=expected > 0)


def _sphere_cells(spectrum: PowerSpectrum, bands: int) -> tuple[np.ndarray, np.ndarray]:
    """Cell of every bin inside the Nyquist ball, and the mask of those bins (see :func:`wedge_power`).

    Archimedes: the zone of a sphere between two heights has an area proportional to its height, so
    bands of equal height in ``|cos θ|`` cut into equal sectors of ``φ`` have equal solid angles.
    """
    f0, f1, f2 = spectrum.grids()
    radius = np.sqrt(f0 * f0 + f1 * f1 + f2 * f2)
    inside = (radius > 0) & (radius <= spectrum.nyquist)
    f0, f1, f2, radius = f0[inside], f1[inside], f2[inside], radius[inside]
    flip = np.where(f2 < 0, -1.0, 1.0)  # the opposite direction, on the upper half sphere
    band = np.minimum((np.abs(f2) / radius * bands).astype(np.int64), bands - 1)
    sectors = 2 * bands
    azimuth = np.mod(np.arctan2(flip * f1, flip * f0), 2 * np.pi)
    sector = np.minimum((azimuth / (2 * np.pi / sectors)).astype(np.int64), sectors - 1)
    return band * sectors + sector, inside


def anisotropy(spectrum: PowerSpectrum, *, wedges: int | None = None) -> float:
    """One number for how unevenly a 2D or 3D spectrum spreads over directions.

    The coefficient of variation (standard deviation over mean) of :func:`wedge_power`: 0 for a
    perfectly isotropic spectrum; of the order of the sampling error ``1/sqrt(bins per cell · tiles)``
    for an estimate of an isotropic field; large when power concentrates in some directions.
    """
    spectrum = _check_spectrum(spectrum)
    ratios = wedge_power(spectrum, wedges=wedges)
    return float(np.std(ratios) / np.mean(ratios))


def axis_energy_ratio(spectrum: PowerSpectrum) -> float:
    """Energy on the frequency axes relative to an isotropic spectrum with the same radial profile.

    Sums the power of the bins with some ``f_i = 0`` (the zero frequency excluded) and divides by the
    ring-averaged power at the same bins. About 1 for an isotropic field; above 1 when the lattice puts
    axis-aligned streaks in the noise.
    """
    spectrum = _check_spectrum(spectrum)
    grids = spectrum.grids()
    on_axis = np.zeros(spectrum.power.shape, dtype=bool)
    for grid in grids:
        on_axis |= grid == 0
    on_axis &= spectrum.magnitude() > 0
    expected = float(_ring_power_at_bins(spectrum)[on_axis].sum())
    if expected <= 0:
        return float("nan")
    return float(spectrum.power[on_axis].sum()) / expected
