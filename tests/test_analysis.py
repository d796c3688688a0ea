"""Analysis of tables and noise: analytic checks on fields whose spectrum and statistics are known."""

import numpy as np
import pytest
import scipy.stats

import stabnoise
from stabnoise import analysis, spectrum
from stabnoise.analysis import (
    Estimate,
    Reproducibility,
    analyze_fields,
    analyze_noise,
    analyze_seeds,
    analyze_table,
    sample_tiles,
    separated,
    volume_anisotropy,
    white_noise_level,
)
from stabnoise.filters import down_up, upsample


def gaussian_field(rng, tiles, n, *, width=0.08, stretch=1.0):
    """Periodic Gaussian random fields with spectrum exp(-(fx² + (stretch·fy)²) / (2 width²))."""
    f = np.fft.fftfreq(n)
    fx, fy = np.meshgrid(f, f, indexing="ij")
    amplitude = np.exp(-(fx**2 + (stretch * fy) ** 2) / (4 * width**2))
    white = rng.normal(size=(tiles, n, n))
    return np.real(np.fft.ifft2(np.fft.fft2(white) * amplitude))


def whitened_uniform(table):
    """A table made less periodic exactly: a flat spectrum, then the rank transform onto uniform quantiles.

    The flat spectrum makes the circular autoc(k) = -1/(N-1) for all k != 0; the ranks then place the values
    on the uniform quantiles in (-1, 1).
    """
    spectrum_ = np.fft.fftn(table - table.mean())
    flat = np.real(np.fft.ifftn(spectrum_ / np.abs(spectrum_).clip(1e-300)))
    ranks = scipy.stats.rankdata(flat.ravel(), method="ordinal")
    return ((ranks - 0.5) / ranks.size * 2 - 1).reshape(table.shape)


def wavelet_tiles(rng, tiles, n):
    """Cook & DeRose tiles N = R - R↓↑, refined twice per axis (4 samples per cell, quadratic B-spline)."""
    out = []
    for _ in range(tiles):
        random = rng.normal(size=(n, n))
        tile = random - down_up(random)
        for axis in (0, 1):
            tile = upsample(upsample(tile, axis=axis), axis=axis)
        out.append(tile)
    return np.array(out)


# ------------------------------------------------------------------------------------------- spectrum


def test_white_noise_spectrum_is_flat_within_sampling_error(rng):
    """Each bin of T averaged periodograms of white noise is σ²·Gamma(T, 1/T): mean σ², rel. std 1/sqrt(T)."""
    tiles, n, variance = 16, 64, 4.0
    power = spectrum.power_spectrum(rng.normal(0, 2.0, (tiles, n, n)), window="none").power
    bins = power[power.shape[0] // 2 + 1 :]  # half the plane: the other half mirrors it
    assert abs(bins.mean() / variance - 1) < 4 / np.sqrt(tiles * bins.size)
    assert bins.std() / variance == pytest.approx(1 / np.sqrt(tiles), rel=0.1)
    frequency, radial, count = spectrum.radial_profile(spectrum.power_spectrum(rng.normal(0, 2.0, (tiles, n, n))))
    # Hann-windowed bins are correlated with their neighbours, roughly doubling the variance of a ring mean.
    rings = slice(2, None)
    error = np.abs(radial[rings] / variance - 1) * np.sqrt(count[rings] * tiles / 2.0)
    assert np.all(error < 5), error.max()
    assert frequency[-1] == pytest.approx(0.5)


@pytest.mark.parametrize("spacing", [1.0, 0.25])
def test_sinusoid_energy_lands_in_its_bin(spacing):
    n, kx, ky = 64, 3, 5
    x, y = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    field = np.cos(2 * np.pi * (kx * x + ky * y) / n)[None]
    with pytest.warns(UserWarning, match="only 1 tile"):
        result = spectrum.power_spectrum(field, spacing=spacing, window="none")
    peak = np.unravel_index(np.argmax(result.power), result.power.shape)
    f0, f1 = result.frequencies[0][peak[0]], result.frequencies[1][peak[1]]
    assert abs(f0) == pytest.approx(kx / (n * spacing)) and abs(f1) == pytest.approx(ky / (n * spacing))
    top_two = np.sort(result.power.ravel())[-2:].sum()
    assert top_two / result.power.sum() == pytest.approx(1.0, abs=1e-12)


@pytest.mark.parametrize("shape", [(5, 32), (4, 16, 24), (2, 8, 8, 10)])
def test_parseval(rng, shape):
    """Without a window, the mean periodogram over the bins is the mean variance of the tiles."""
    fields = rng.normal(size=shape) * 3 + 1
    with pytest.warns(UserWarning, match="tile"):
        warned = spectrum.power_spectrum(fields[:2], window="none")
    assert warned.tiles == 2
    result = spectrum.power_spectrum(fields, window="none") if shape[0] >= 4 else warned
    used = fields if shape[0] >= 4 else fields[:2]
    axes = tuple(range(1, used.ndim))
    assert result.power.mean() == pytest.approx(used.var(axis=axes).mean(), rel=1e-12)


def test_isotropic_field_scores_near_zero_anisotropy_and_stretched_does_not(rng):
    # A spectrum only a few bins wide is blurred along the axes by the Hann window's separable kernel
    # (width 0.08 scores 0.06); at width 0.15 what remains is sampling error, about 0.03.
    isotropic = spectrum.power_spectrum(gaussian_field(rng, 16, 128, width=0.15))
    stretched = spectrum.power_spectrum(gaussian_field(rng, 16, 128, width=0.15, stretch=2.0))
    assert spectrum.anisotropy(isotropic) < 0.05
    assert spectrum.anisotropy(stretched) > 0.3
    assert spectrum.axis_energy_ratio(isotropic) == pytest.approx(1.0, abs=0.1)
    wedges = spectrum.wedge_power(stretched, wedges=8)
    assert wedges[0] > 1.5 * wedges[4]  # power along the first axis, where the field varies fastest


def test_axis_streaks_raise_the_axis_energy_ratio(rng):
    fields = gaussian_field(rng, 8, 64)
    fields += fields.std() * rng.normal(size=(8, 64, 1))  # one random offset per row: streaks
    assert spectrum.axis_energy_ratio(spectrum.power_spectrum(fields)) > 3


def test_band_fractions_of_white_and_wavelet_noise(rng):
    """White noise spreads its energy by bin count; wavelet tiles keep it inside the octave."""
    white = spectrum.power_spectrum(rng.normal(size=(16, 128, 128)), spacing=0.25)
    fractions = spectrum.band_fractions(white)
    norm = white.max_magnitude()
    assert fractions["below"] == pytest.approx(np.mean(norm < 0.25), rel=0.1)
    assert fractions["above"] == pytest.approx(np.mean(norm > 0.5), rel=0.02)
    assert sum(fractions[k] for k in ("below", "inside", "above")) == pytest.approx(1.0)
    wavelet = spectrum.band_fractions(spectrum.power_spectrum(wavelet_tiles(rng, 16, 32), spacing=0.25))
    assert wavelet["outside"] < 0.2 * fractions["outside"]
    assert wavelet["below"] < 0.06


def test_spectrum_rejects_bad_input(rng):
    with pytest.raises(stabnoise.InputError, match="at least 8 samples"):
        spectrum.power_spectrum(np.zeros((4, 4, 4)))
    with pytest.raises(stabnoise.InputError, match="window must be one of"):
        spectrum.power_spectrum(np.zeros((4, 8, 8)), window="kaiser")
    with pytest.raises(stabnoise.InputError, match="spacing"):
        spectrum.power_spectrum(np.zeros((4, 8, 8)), spacing=0)
    with pytest.raises(stabnoise.InputError, match="NaN"):
        spectrum.power_spectrum(np.full((4, 8, 8), np.nan))
    with pytest.raises(stabnoise.InputError, match="tiles of shape"):
        spectrum.power_spectrum(np.zeros(16))
    with pytest.raises(stabnoise.InputError, match="2D or 3D spectrum"):
        spectrum.wedge_power(spectrum.power_spectrum(rng.normal(size=(4, 16))))
    with pytest.raises(stabnoise.InputError, match="band"):
        spectrum.band_fractions(spectrum.power_spectrum(rng.normal(size=(4, 16))), band=(0.5, 0.25))
    with pytest.raises(stabnoise.InputError, match="no energy"):
        spectrum.band_fractions(spectrum.power_spectrum(np.ones((4, 8, 8))))


# ---------------------------------------------------------------------------------------------- tables


@pytest.mark.parametrize("periodic", [False, True])
def test_white_noise_level_matches_monte_carlo(rng, periodic):
    """The std of autoc(k) over many white tables is level/3 (aperiodic lags with few pairs included)."""
    shape = (16, 16)
    samples = np.array(
        [np.fft.fftshift(stabnoise.autocorrelation(rng.normal(size=shape), periodic=periodic)) for _ in range(3000)]
    )
    if not periodic:
        samples = samples[:, 1:, 1:]
    level = white_noise_level(shape, periodic=periodic)
    lags = [(1, 0), (3, 5), (-8, -8), (0, -8)] if periodic else [(1, 0), (7, 9), (12, 3)]
    centre = np.array(level.shape) // 2
    for lag in lags:
        index = tuple(centre + np.array(lag))
        assert samples[(slice(None), *index)].std() == pytest.approx(level[index] / 3, rel=0.1), lag
    assert level[tuple(centre)] == 0


def test_white_table_marks_about_the_chance_count(rng):
    table = rng.uniform(-1, 1, (64, 64))
    result = analyze_table(table)
    expected = result.expected_white_marks
    assert expected == pytest.approx((127 * 127 - 1) * 2 * scipy.stats.norm.sf(3))
    assert abs(result.marked_count - expected) < 5 * np.sqrt(expected) + 10
    assert result.autocorrelation.shape == (127, 127)
    assert result.autocorrelation[63, 63] == pytest.approx(1.0)
    assert result.low_frequency_fraction == pytest.approx(0.25, abs=0.04)
    assert result.histogram.sum() == 64 * 64
    assert result.measures == stabnoise.measure(table)


def test_less_periodic_table_has_fewer_marks(rng):
    table = rng.uniform(-1, 1, (64, 64))
    before, after = analyze_table(table, periodic=True), analyze_table(whitened_uniform(table), periodic=True)
    assert before.marked_count > 5
    assert after.marked_count < before.marked_count / 3
    assert after.measures.ac < before.measures.ac
    assert after.peak < before.peak


def test_band_limited_table_has_little_low_frequency_energy(rng):
    table = stabnoise.band_limit_projection(rng.uniform(-1, 1, (64, 64)))
    reach = float(np.abs(table).max())  # BL is measured about the bounds' centre: centre them on 0
    result = analyze_table(table, bounds=(-reach, reach))
    assert result.low_frequency_fraction < 0.05
    assert result.measures.bl == pytest.approx(0, abs=1e-18)


@pytest.mark.parametrize("shape", [(128,), (16, 8, 12)])
def test_table_analysis_in_1d_and_3d(rng, shape):
    table = rng.uniform(-0.5, 0.5, shape)
    result = analyze_table(table, bounds=(-0.5, 0.5), periodic=True)
    assert result.autocorrelation.shape == shape
    assert result.energy.mean() == pytest.approx(table.var(), rel=1e-12)  # Parseval
    data = result.as_dict()
    assert data["measures"]["ac"] == pytest.approx(stabnoise.ac(table, periodic=True))
    assert len(data["marked"]) == result.marked_count


def test_table_analysis_rejects_bad_tables():
    with pytest.raises(stabnoise.InputError, match="constant"):
        analyze_table(np.zeros((8, 8)))
    with pytest.raises(stabnoise.InputError, match="even"):
        analyze_table(np.ones((7, 8)))
    with pytest.raises(stabnoise.InputError, match="dimensions"):
        analyze_table(np.ones((2, 2, 2, 2, 2)))
    with pytest.raises(stabnoise.InputError, match="sigmas"):
        analyze_table(np.arange(8.0) / 8, sigmas=-1)


# ----------------------------------------------------------------------------------------------- noise


class BilinearTableNoise(stabnoise.Noise):
    """A noise of known properties: bilinear interpolation of a periodic random table.

    Optionally multiplied by |sin(πx) sin(πy)| so that it vanishes at every lattice point.
    """

    def __init__(self, seed, period=64, zero_on_lattice=False):
        self._table = np.random.default_rng(seed).uniform(-1, 1, (period, period))
        self._dim = 2
        self._range = (-1.0, 1.0)
        self._period = (period, period)
        self._zero_on_lattice = zero_on_lattice

    def _evaluate(self, points):
        cell = np.floor(points).astype(np.int64)
        t = points - cell
        n = self._table.shape[0]
        value = 0.0
        for dx in (0, 1):
            for dy in (0, 1):
                weight = (t[..., 0] if dx else 1 - t[..., 0]) * (t[..., 1] if dy else 1 - t[..., 1])
                value = value + weight * self._table[(cell[..., 0] + dx) % n, (cell[..., 1] + dy) % n]
        if self._zero_on_lattice:
            value = value * np.abs(np.sin(np.pi * points[..., 0]) * np.sin(np.pi * points[..., 1]))
        return value


class CountingNoise(BilinearTableNoise):
    """The bilinear noise, counting in ``evaluated`` every sample any instance computes."""

    evaluated = []

    def _evaluate(self, points):
        self.evaluated.append(points.size // 2)
        return super()._evaluate(points)


class CountingAperiodic(CountingNoise):
    """The counting noise with its period hidden: sampled on tiles, its periodicity on a square field."""

    def __init__(self, seed):
        super().__init__(seed, period=16)
        self._period = None


@pytest.mark.filterwarnings("ignore:tiles=1 gives a noisy spectrum")  # the tiny tile is the point
@pytest.mark.parametrize(("make", "tiles", "size"), [(CountingNoise, 4, 32), (CountingAperiodic, 1, 8)])
def test_the_work_of_an_analysis_is_the_samples_it_evaluates(make, tiles, size):
    # what check_work counts, so a run of tiny tiles is not taken for a short one
    CountingNoise.evaluated.clear()
    numbers = analyze_noise(make, tiles=tiles, size=size, periodicity_size=64)
    expected = analysis.analysis_samples(make(0), tiles=tiles, size=size, periodicity_size=64)
    assert sum(CountingNoise.evaluated) == expected
    assert expected > 64**2  # never below the periodicity field and the fixed checks
    assert "seconds" not in numbers.as_dict()["setup"] and numbers.setup.seconds >= 0  # no wall time in the numbers


def test_sample_tiles_is_deterministic_and_shaped():
    make = BilinearTableNoise
    first = sample_tiles(make, tiles=3, size=16, rng=5)
    assert first.shape == (3, 16, 16)
    assert first.tobytes() == sample_tiles(make, tiles=3, size=16, rng=5).tobytes()
    assert not np.array_equal(first, sample_tiles(make, tiles=3, size=16, rng=6))


class UndeclaredPeriod(BilinearTableNoise):
    """The same periodic noise with its period hidden: analysed as an aperiodic noise."""

    def __init__(self, seed, period=64):
        super().__init__(seed, period)
        self._period = None


def test_noise_analysis_finds_the_period_and_lattice_zeros():
    numbers = analyze_noise(lambda seed: BilinearTableNoise(seed, period=64), tiles=4, size=32, periodicity_size=256)
    # a declared period is measured exactly: one whole period, no window; its periodicity over it
    assert numbers.setup.sampling == "period" and numbers.setup.tiles == 1 and numbers.setup.size == 256
    assert numbers.radial.window == "none" and numbers.periodicity.exact
    assert numbers.periodicity.period_peak == pytest.approx(1.0, abs=1e-9)
    assert numbers.periodicity.peak_over_level < 1.0  # a random table has no period shorter than its own
    hidden = analyze_noise(UndeclaredPeriod, tiles=4, size=32, periodicity_size=256)
    assert hidden.setup.sampling == "tiles" and hidden.setup.tiles == 4 and hidden.radial.window == "hann"
    assert hidden.periodicity.peak == pytest.approx(1.0, abs=1e-9)
    assert max(abs(k) for k in hidden.periodicity.peak_lag) == 64
    assert hidden.periodicity.peak_over_level > 10
    assert numbers.reproducibility == Reproducibility(same_seed_identical=True, other_seed_differs=True)
    assert numbers.amplitude.outside_range_fraction == 0
    # bilinear: variance at the lattice σ² against (4/9)σ² on average over a cell → std ratio 1.5
    assert numbers.lattice.lattice_std_ratio == pytest.approx(1.5, rel=0.1)
    zero = analyze_noise(
        lambda seed: BilinearTableNoise(seed, zero_on_lattice=True), tiles=4, size=32, periodicity_size=64
    )
    assert zero.lattice.lattice_std_ratio < 1e-9


def test_field_analysis_of_white_and_gaussian_fields(rng):
    white = analyze_fields(rng.normal(size=(16, 64, 64)), spacing=0.25)
    assert white.band.outside > 0.9
    assert white.amplitude.gaussian_ks_distance < 0.01
    assert white.amplitude.variance == pytest.approx(1.0, rel=0.02)
    assert white.stationarity.local_variance_cv < 0.2
    assert white.periodicity is None  # needs the noise function, not just tiles
    assert set(white.as_dict()) == {
        "name",
        "spectrum",
        "band",
        "anisotropy",
        "axis_energy_ratio",
        "amplitude",
        "stationarity",
    }
    uniform = analyze_fields(rng.uniform(-1, 1, (16, 64, 64)), bounds=(-1, 1))
    assert uniform.amplitude.excess_kurtosis == pytest.approx(-1.2, abs=0.05)
    assert uniform.amplitude.outside_range_fraction == 0
    ramp = rng.normal(size=(4, 64, 64)) * np.linspace(0.1, 2, 64)  # variance grows across the tile
    assert analyze_fields(ramp).stationarity.local_variance_cv > 0.5


def test_noise_analysis_rejects_bad_input():
    with pytest.raises(stabnoise.InputError, match="tiles"):
        sample_tiles(BilinearTableNoise, tiles=0)
    with pytest.raises(stabnoise.InputError, match="size"):
        sample_tiles(BilinearTableNoise, size=4)

    class OneD(BilinearTableNoise):
        def __init__(self, seed):
            super().__init__(seed)
            self._dim = 1

    with pytest.raises(stabnoise.InputError, match="2D, 3D or 4D"):
        sample_tiles(OneD, tiles=1, size=16)
    with pytest.raises(stabnoise.InputError, match="square tiles"):
        analyze_fields(np.zeros((2, 8, 16)))
    with pytest.warns(UserWarning, match="tiles=1"):
        analyze_noise(UndeclaredPeriod, tiles=1, size=16, periodicity_size=64)
    with pytest.raises(stabnoise.InputError, match="periodicity_size must be even"):
        analyze_noise(UndeclaredPeriod, periodicity_size=65)


def test_table_analysis_inherits_the_declared_kind_of_autocorrelation():
    loaded = stabnoise.default_table(2)  # declares periodic: true
    assert loaded.periodic is True
    assert analyze_table(loaded).periodic is True
    assert analyze_table(loaded).measures.ac == pytest.approx(stabnoise.ac(loaded.values, periodic=True))
    assert analyze_table(loaded, periodic=False).periodic is False


# ------------------------------------------------------------------------ scale-free band limitation


def annulus_field(rng, tiles, n, low, high):
    """Periodic fields whose whole spectrum lies in the round annulus low <= |f| < high (cycles per sample)."""
    f = np.fft.fftfreq(n)
    radius = np.hypot(*np.meshgrid(f, f, indexing="ij"))
    keep = (radius >= low) & (radius < high)
    return np.real(np.fft.ifft2(np.fft.fft2(rng.normal(size=(tiles, n, n))) * keep))


@pytest.mark.parametrize("low", [1 / 16, 1 / 8])
def test_best_octave_finds_the_octave_of_any_scale(rng, low):
    """A field with all its energy in [f, 2f] has its best octave at f with nothing outside, whatever f."""
    power = spectrum.power_spectrum(annulus_field(rng, 4, 64, low, 2 * low), window="none")
    found, inside = spectrum.best_octave(power)
    assert found == pytest.approx(low) and inside == pytest.approx(1.0, abs=1e-12)
    result = analyze_fields(annulus_field(rng, 4, 64, low, 2 * low), spacing=1.0, window="none")
    assert result.band.best_low == pytest.approx(low) and result.band.best_outside < 1e-12


def test_best_octave_of_white_noise_holds_its_share_of_the_bins(rng):
    """White noise spreads energy by bin count: the best octave is the outermost one below Nyquist, [1/4, 1/2]."""
    power = spectrum.power_spectrum(rng.normal(size=(8, 64, 64)), window="none")
    found, inside = spectrum.best_octave(power)
    share = np.mean((power.magnitude() >= 0.25) & (power.magnitude() < 0.5))
    assert found == pytest.approx(0.25) and inside == pytest.approx(share, rel=0.05)
    with pytest.raises(stabnoise.InputError, match="no energy"):
        spectrum.best_octave(spectrum.power_spectrum(np.ones((4, 8, 8))))


# ------------------------------------------------------------------- periodicity beyond correlation


def test_table_of_repeated_tiles_is_flagged_as_periodic(rng):
    """A 128² table made of 2×2 copies of a 64² tile repeats every 64 cells, half its declared period."""
    table = np.tile(rng.uniform(-1, 1, (64, 64)), (2, 2))
    result = analyze_noise(lambda seed: stabnoise.TableNoise(table), rng=1, seeded=False)
    assert result.periodicity.exact and result.periodicity.peak == pytest.approx(1.0, abs=1e-9)
    assert sorted(abs(k) for k in result.periodicity.peak_lag) in ([0, 64], [64, 64])
    assert result.periodicity.peak_over_level > 5  # measured 9.6 to 10.6 over seeds and tiles


@pytest.mark.parametrize(
    "make_table",
    [
        pytest.param(lambda: np.random.default_rng(5).uniform(-1, 1, (128, 128)), id="white table"),
        pytest.param(lambda: stabnoise.default_table(2), id="stabilized default table"),
    ],
)
def test_noise_without_a_period_is_not_flagged(make_table):
    """Neither white-table noise nor band-limited stabilized noise (ringing within its correlation) is flagged."""
    table = make_table()
    for seed in range(3):
        result = analyze_noise(lambda _: stabnoise.TableNoise(table), rng=seed, seeded=False)
        assert result.periodicity.peak_over_level < 1.0, (seed, result.periodicity)
        assert 1 <= result.periodicity.correlation_length <= 8


def test_ringing_of_stabilized_noise_sets_its_correlation_length():
    """The band limit rings beyond the 3-cell support of the B-spline: the measured length exceeds white noise's."""
    white = analyze_noise(lambda _: stabnoise.TableNoise(np.random.default_rng(5).uniform(-1, 1, (128, 128))))
    stabilized = analyze_noise(lambda _: stabnoise.TableNoise.default(2))
    assert stabilized.periodicity.correlation_length > white.periodicity.correlation_length


# ------------------------------------------------------------------------------- estimates over seeds


@pytest.mark.parametrize(
    ("a", "b", "expected"),
    [
        ((1.0, 1.1, 0.9, 1.0), (1.0, 1.1, 0.9, 1.0), False),  # equal
        ((1.0, 1.1, 0.9, 1.0), (2.0, 2.1, 1.9, 2.0), True),  # 1 apart, standard errors 0.04
        ((1.0, 2.0, 0.0, 1.0), (1.5, 2.5, 0.5, 1.5), False),  # 0.5 apart, combined error 0.58
        ((1.0, 1.0), (1.0 + 1e-12, 1.0 + 1e-12), True),  # no spread: any difference counts
        ((float("nan"), 1.0), (5.0, 5.0), False),  # does not apply
    ],
)
def test_separated_beyond_twice_the_combined_standard_error(a, b, expected):
    assert separated(Estimate.of(a), Estimate.of(b)) is expected


def test_estimate_is_mean_and_sample_std():
    estimate = Estimate.of([1.0, 2.0, 3.0, 6.0])
    assert estimate.mean == 3.0 and estimate.std == pytest.approx(np.std([1, 2, 3, 6], ddof=1))
    assert estimate.standard_error == pytest.approx(estimate.std / 2)
    assert Estimate.of([4.0]).std == 0.0


@pytest.mark.parametrize(("seeds", "message"), [(0, "seeds must be"), (-3, "seeds must be"), (2.5, "whole number")])
def test_bad_seed_counts_are_refused(seeds, message):
    with pytest.raises(stabnoise.InputError, match=message):
        analyze_seeds(BilinearTableNoise, seeds=seeds)


def test_seeded_analysis_is_reproducible_and_independent():
    first = analyze_seeds(BilinearTableNoise, seeds=3, rng=4, tiles=4, size=32, periodicity_size=64)
    again = analyze_seeds(BilinearTableNoise, seeds=3, rng=4, tiles=4, size=32, periodicity_size=64)
    assert first.seeds == again.seeds and len(set(first.seeds)) == 3
    assert [r.sample.tobytes() for r in first.runs] == [r.sample.tobytes() for r in again.runs]
    values = first.estimate(lambda n: n.anisotropy.value).values
    assert len(set(values)) == 3  # a new table for every seed


def _anisotropy_over_seeds(fields_of_seed, seeds=8):
    return Estimate.of(analyze_fields(fields_of_seed(seed), window="none").anisotropy.value for seed in range(seeds))


def test_isotropy_separates_a_field_stretched_by_a_fifth():
    """An isotropic Gaussian spectrum and the same stretched 1.2× along one axis differ beyond the uncertainty."""
    isotropic = _anisotropy_over_seeds(lambda s: gaussian_field(np.random.default_rng(s), 4, 128, width=0.15))
    stretched = _anisotropy_over_seeds(
        lambda s: gaussian_field(np.random.default_rng(100 + s), 4, 128, width=0.15, stretch=1.2)
    )
    assert stretched.mean > isotropic.mean
    assert separated(isotropic, stretched, factor=4.0)  # clearly: beyond twice the factor the report uses


@pytest.mark.slow  # two seeded analyses of value noise (about 5 s); CI runs it
def test_two_independent_white_tables_agree_within_the_uncertainty():
    """Value noise (a white table per seed) from two root seeds: the same anisotropy within the reported uncertainty."""
    runs = [analyze_seeds(lambda seed: stabnoise.builtin_noise("value", rng=seed), rng=root) for root in (1, 2)]
    first, second = (run.estimate(lambda n: n.anisotropy.value) for run in runs)
    assert first.std > 0 and second.std > 0
    assert not separated(first, second)
    assert all(run.first.setup.sampling == "period" for run in runs)


# ------------------------------------------------------------------------------ full-dimensional isotropy


def gaussian_volume(rng, n, *, width=0.15, stretch=1.0):
    """A periodic 3D Gaussian random field with spectrum exp(-((stretch·fx)² + fy² + fz²) / (2 width²))."""
    f = np.fft.fftfreq(n)
    fx, fy, fz = np.meshgrid(f, f, f, indexing="ij")
    amplitude = np.exp(-((stretch * fx) ** 2 + fy**2 + fz**2) / (4 * width**2))
    return np.real(np.fft.ifftn(np.fft.fftn(rng.normal(size=(n, n, n))) * amplitude))


class SampledField(stabnoise.Noise):
    """A periodic field given by its samples every `step` units (nearest sample): exact on a grid of that step."""

    def __init__(self, samples, step):
        self._samples = samples
        self._step = step
        self._dim = samples.ndim
        self._range = (float(samples.min()), float(samples.max()))
        self._period = tuple(n * step for n in samples.shape)

    def _evaluate(self, points):
        index = np.rint(points / self._step).astype(np.int64) % np.array(self._samples.shape)
        return self._samples[tuple(index.T)]


def test_spectrum_cells_of_a_3d_spectrum_share_the_half_sphere_equally(rng):
    """White noise in 3D: every cell holds power in proportion to its isotropic share, whatever the cell count."""
    white = spectrum.power_spectrum(rng.normal(size=(4, 32, 32, 32)), window="none")  # independent bins
    bins = 4 / 3 * np.pi * 16**3 / 2 * 4  # independent bins over the half ball and the tiles
    for wedges in (2, 8, 18):
        cells = spectrum.wedge_power(white, wedges=wedges)
        assert cells.shape == (wedges,)
        assert cells == pytest.approx(1.0, abs=4 / np.sqrt(bins / wedges))  # 4 standard errors
    assert spectrum.anisotropy(white) < 2 / np.sqrt(bins / 18)


def test_spectrum_cells_find_the_direction_of_a_stretched_volume(rng):
    """Stretched along the third axis (the cells' pole): power leaves the polar band for the equator."""
    fields = np.stack([np.moveaxis(gaussian_volume(rng, 24, stretch=2.0), 0, 2) for _ in range(4)])
    cells = spectrum.wedge_power(spectrum.power_spectrum(fields, window="none")).reshape(3, 6)
    assert cells[0].mean() > 1.5 * cells[2].mean()  # |cos θ| < 1/3: near the equator, where the field varies
    assert np.ptp(cells[0]) < 0.3 * cells[0].mean()  # and evenly around the pole


@pytest.mark.parametrize(
    "wedges, message",
    [(17, "2 b² for b bands"), (1, "wedges must be a whole number from 2"), (2.0, "wedges must be a whole number")],
)
def test_3d_cells_refuse_bad_counts(rng, wedges, message):
    white = spectrum.power_spectrum(rng.normal(size=(4, 8, 8, 8)))
    with pytest.raises(stabnoise.InputError, match=message):
        spectrum.wedge_power(white, wedges=wedges)


def _volume_over_seeds(stretch, root):
    return volume_anisotropy(
        lambda seed: SampledField(gaussian_volume(np.random.default_rng(seed), 32, stretch=stretch), 0.25),
        seeds=6,
        rng=root,
    )


def test_volume_anisotropy_separates_a_3d_field_stretched_by_a_fifth():
    """An isotropic 3D Gaussian spectrum and the same stretched 1.2× along one axis differ beyond the uncertainty."""
    isotropic, stretched = _volume_over_seeds(1.0, 1), _volume_over_seeds(1.2, 2)
    assert stretched.mean > isotropic.mean
    assert separated(isotropic, stretched, factor=4.0)  # clearly: beyond twice the factor the report uses


def test_volume_anisotropy_of_two_independent_white_tables_agrees_within_the_uncertainty():
    """3D value noise on a new white 16³ table per seed, from two root seeds: the same within the uncertainty."""

    def make(seed):
        return stabnoise.builtin_noise("value", dim=3, rng=seed, period=16)

    first, second = (volume_anisotropy(make, seeds=6, rng=root) for root in (1, 2))
    assert first.std > 0 and second.std > 0
    assert not separated(first, second)


@pytest.mark.parametrize("options", [{}, {"tiles": 4, "size": 32}])
def test_volume_anisotropy_of_2d_noise_is_that_of_its_2d_spectrum(options):
    """2D noise: over one exact period, or on tiles (the period hidden), the anisotropy of analyze_noise's spectrum."""
    make = BilinearTableNoise if not options else UndeclaredPeriod
    volume = volume_anisotropy(make, seeds=3, rng=7, **options)
    planar = analyze_seeds(make, seeds=3, rng=7, periodicity_size=64, **options)
    assert volume.values == planar.estimate(lambda run: spectrum.anisotropy(run.spectrum)).values
    assert {run.setup.sampling for run in planar.runs} == {"tiles" if options else "period"}


@pytest.mark.parametrize(
    "options, message",
    [
        ({"spacing": 0}, "spacing must be a positive number"),
        ({"spacing": "1"}, "spacing must be a positive number"),
        ({"seeds": 0}, "seeds must be"),
        ({"tiles": 0}, "tiles must be"),
        ({"size": 4}, "size must be"),
        ({"wedges": 5}, "2 b² for b bands"),
    ],
)
def test_volume_anisotropy_refuses_bad_input(options, message):
    def make(seed):
        return stabnoise.builtin_noise("value", dim=3, rng=seed, period=8)

    with pytest.raises(stabnoise.InputError, match=message):
        volume_anisotropy(make, **options)


def test_volume_band_limitation_sees_what_slices_cannot():
    """Wavelet noise is band-limited in 3D; its best octave holds more of the 3D energy than value noise's.

    In 2D the volume measure is the slice measure itself (the same samples, the same best octave).
    """
    from stabnoise.analysis import analyze_volume

    def wavelet(seed):
        return stabnoise.WaveletNoise((16, 16, 16), rng=seed)

    def value(seed):
        return stabnoise.ValueNoise((16, 16, 16), rng=seed)

    band_limited = analyze_volume(wavelet, seeds=3, rng=1).band_outside
    plain = analyze_volume(value, seeds=3, rng=1).band_outside
    assert stabnoise.analysis.separated(band_limited, plain) and band_limited.mean < plain.mean

    def value_2d(seed):
        return stabnoise.ValueNoise((32, 32), rng=seed)

    volume = analyze_volume(value_2d, seeds=2, rng=4)
    slices = analyze_seeds(value_2d, seeds=2, rng=4, periodicity_size=64)
    np.testing.assert_allclose(volume.band_outside.values, slices.estimate(lambda run: run.band.best_outside).values)
    np.testing.assert_allclose(volume.anisotropy.values, slices.estimate(lambda run: run.anisotropy.value).values)


@pytest.mark.filterwarnings("ignore:averaging only 1 tile")  # one exact period: nothing to average
def test_stationarity_blocks_follow_the_noise_scale_not_the_tile():
    """Blocks are STATIONARITY_WAVELENGTHS wavelengths wide, whatever the tile.

    One period of a noise and the same period tiled 2×2 (the same noise, a tile twice as wide) get the
    same blocks and score.
    """
    from stabnoise.analysis import STATIONARITY_WAVELENGTHS

    period = stabnoise.TableNoise.default(dim=2).grid((512, 512), spacing=0.25)
    one, tiled = (analyze_fields(f[None], spacing=0.25, window="none") for f in (period, np.tile(period, (2, 2))))
    assert one.stationarity.block_samples == tiled.stationarity.block_samples
    wavelength = 1 / (one.band.best_low * 0.25)
    assert one.stationarity.block_samples == pytest.approx(STATIONARITY_WAVELENGTHS * wavelength, abs=1)
    assert tiled.stationarity.local_variance_cv == pytest.approx(one.stationarity.local_variance_cv, rel=0.3)
    with pytest.raises(stabnoise.InputError, match="^block_wavelengths must be a positive number; got 0"):
        analyze_fields(period[None], block_wavelengths=0)
