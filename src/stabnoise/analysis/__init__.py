"""Measure the properties the paper asks of noise — for tables and for the noise built on them.

Yoon & Lee (section 1) want noise that is reproducible, bounded, band-limited, non-periodic, stationary
and isotropic; their Fig. 4 shows a table's autocorrelation and spectrum before and after stabilization.

- :func:`analyze_table` — one table: its autocorrelation at every offset with the offsets above the
  white-noise 3σ level marked (Fig. 4 a-b), its energy per frequency and the share below half Nyquist
  that the band-limitation term removes (Fig. 4 c-d), its histogram against the uniform target, and the
  three measures.
- :func:`analyze_fields` — tiles of samples (plain arrays): averaged power spectrum, band limitation,
  anisotropy, axis energy, amplitude distribution and stationarity.
- :func:`analyze_noise` — a noise: samples it (through ``.grid``; one whole period when it has one and
  that is affordable, else averaged windowed tiles) and adds what needs the function itself:
  periodicity beyond the correlation length, values at lattice points, reproducibility.
- :func:`analyze_seeds` — :func:`analyze_noise` over independent seeds: every property as a mean and a
  standard deviation (:class:`Estimate`), and :func:`separated` says when two differ beyond their
  uncertainty.
- :func:`analyze_volume` / :func:`volume_anisotropy` — the anisotropy and band limitation of a 2D or 3D
  noise from its full-dimensional spectrum
  over independent seeds (:func:`analyze_noise` sees a 3D or 4D noise on 2D slices only, and a slice of an
  isotropic 3D spectrum is not the spectrum of an isotropic 2D field).

References
----------
.. [1] J.-C. Yoon and I.-K. Lee, "Stabilized Noise", Eurographics 2007 (short papers), Fig. 4.
.. [2] A. Lagae et al., "A Survey of Procedural Noise Functions", Computer Graphics Forum 29(8), 2010.
.. [3] M. S. Bartlett, "On the theoretical specification and sampling properties of autocorrelated
   time-series", J. Royal Statistical Society B 8, 1946 (variance of sample autocorrelations).
"""

# Besides the names of __all__, the settings and seed helpers stay attributes of the module, as
# ``analysis.DEFAULT_TILES`` or ``analysis.seed_sequence``, which callers read.
from ._fields import analyze_fields
from ._lags import white_noise_level
from ._noise import FIXED_SAMPLES, REPRODUCIBILITY_SAMPLES, analysis_samples, analyze_noise  # noqa: F401
from ._results import (
    Amplitude,
    AnalysisSetup,
    Anisotropy,
    BandLimitation,
    LatticeArtefacts,
    NoiseAnalysis,
    Periodicity,
    RadialSpectrum,
    Reproducibility,
    Stationarity,
)
from ._sampling import root_seed, sample_tiles  # noqa: F401
from ._seeds import Estimate, SeededAnalysis, analyze_seeds, seed_sequence, separated  # noqa: F401
from ._settings import (  # noqa: F401
    APERIODIC_OFFSET_SPAN,
    CORRELATED_RING_SHARE,
    CORRELATION_EXCLUSION,
    DEFAULT_PERIODICITY_SIZE,
    DEFAULT_SEEDS,
    DEFAULT_SIGMAS,
    DEFAULT_SPACING,
    DEFAULT_TILE_SIZE,
    DEFAULT_TILES,
    DEFAULT_VOLUME_SIZE,
    EXACT_PERIOD_SAMPLES,
    EXACT_PERIODICITY_CELLS,
    EXACT_VOLUME_SAMPLES,
    HISTOGRAM_BINS,
    LATTICE_POINTS,
    MAD_TO_STD,
    MIN_PERIODICITY_SIZE,
    PERIODICITY_FALSE_ALARM,
    STATIONARITY_WAVELENGTHS,
)
from ._table import TableAnalysis, analyze_table
from ._volume import VolumeAnalysis, analyze_volume, volume_anisotropy

__all__ = [
    "Amplitude",
    "AnalysisSetup",
    "Anisotropy",
    "BandLimitation",
    "DEFAULT_SEEDS",
    "DEFAULT_SIGMAS",
    "DEFAULT_SPACING",
    "DEFAULT_TILES",
    "DEFAULT_TILE_SIZE",
    "Estimate",
    "LatticeArtefacts",
    "NoiseAnalysis",
    "Periodicity",
    "RadialSpectrum",
    "Reproducibility",
    "SeededAnalysis",
    "Stationarity",
    "TableAnalysis",
    "VolumeAnalysis",
    "analyze_fields",
    "analyze_noise",
    "analyze_seeds",
    "analyze_table",
    "analyze_volume",
    "analysis_samples",
    "sample_tiles",
    "separated",
    "volume_anisotropy",
    "white_noise_level",
]
