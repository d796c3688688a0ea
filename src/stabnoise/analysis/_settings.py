"""The analysis's defaults and limits: tiles, spacing, seeds, the sizes sampled exactly, the levels."""

#: Autocorrelations beyond this many standard deviations of white noise are marked as periodic.
DEFAULT_SIGMAS = 3.0
#: Periodograms averaged for a noise spectrum (Lagae et al. averaged 100; more on request).
DEFAULT_TILES = 16
#: Samples per side of each tile.
DEFAULT_TILE_SIZE = 128
#: Units between samples: four samples per lattice cell put the lattice Nyquist frequency (1/2) at a
#: quarter of the sampling Nyquist frequency (2), so the first spectral images above the band show.
DEFAULT_SPACING = 0.25
#: Side of the stationarity score's blocks in wavelengths ``1/f`` of the noise's best octave [f, 2f]:
#: blocks then hold as many features whatever a noise's scale or the size of its tiles (a fixed number
#: of blocks per tile gave a noise measured over a longer period bigger blocks, hence a lower score).
STATIONARITY_WAVELENGTHS = 8.0
#: Independent seeds of every property's mean and standard deviation (:func:`analyze_seeds`).
DEFAULT_SEEDS = 8
#: A periodic noise whose whole period (a 2D slice of it at the analysis spacing) has at most this many
#: samples is measured exactly over it, as one tile without a window.
EXACT_PERIOD_SAMPLES = 2**22
#: A periodic noise whose whole period (in all its dimensions, at the analysis spacing) has at most this
#: many samples is measured exactly over it by :func:`volume_anisotropy` (a 64³ table at 4 samples per
#: cell), as one volume without a window.
EXACT_VOLUME_SAMPLES = 2**24
#: Side in samples of the Hann-windowed cubes :func:`volume_anisotropy` averages for a 3D noise that is
#: not sampled over its period (2D noise: :data:`DEFAULT_TILE_SIZE`).
DEFAULT_VOLUME_SIZE = 64
#: Side of the field sampled at one point per cell to look for periods of an aperiodic noise (lags up
#: to half of it); a periodic noise is searched over one whole period when it has at most
#: ``EXACT_PERIODICITY_CELLS`` cells.
DEFAULT_PERIODICITY_SIZE = 512
EXACT_PERIODICITY_CELLS = 2**20
#: Smallest periodicity field: a correlation length and a few lags beyond it.
MIN_PERIODICITY_SIZE = 16
#: Chance that a noise without any period is flagged anyway: the level of :class:`Periodicity` is the
#: Bonferroni bound for this false-alarm rate over all the lags searched.
PERIODICITY_FALSE_ALARM = 0.01
#: Lags within this many correlation lengths of the origin are the noise's own correlation (the
#: ringing of band-limited noise), not a period.
CORRELATION_EXCLUSION = 2
#: A ring of lags with more than this share above the level is still within the correlation length.
CORRELATED_RING_SHARE = 0.1
#: Median of |x| times this is the standard deviation of a normal x (1 / Φ⁻¹(3/4)).
MAD_TO_STD = 1.482602218505602
#: Bins of the amplitude and table histograms.
HISTOGRAM_BINS = 64
#: Points sampled at the lattice and at random positions to compare their amplitudes.
LATTICE_POINTS = 4096
#: Offsets are drawn in [0, this) when a noise has no period.
APERIODIC_OFFSET_SPAN = 4096.0
