"""The wavelet-noise filters against a direct transcription of Cook & DeRose's loops."""

import numpy as np
import pytest

from stabnoise import InputError, filters


def reference_downsample(x):
    """Cook & DeRose Appendix 1 ``Downsample``, one output at a time (exclusive upper bound)."""
    n = len(x)
    a = filters.ANALYSIS_COEFFS
    return np.array([sum(a[k - 2 * i + 16] * x[k % n] for k in range(2 * i - 16, 2 * i + 16)) for i in range(n // 2)])


def reference_upsample(x):
    """Cook & DeRose Appendix 1 ``Upsample`` with p = (1/4, 3/4, 3/4, 1/4)."""
    n = 2 * len(x)
    p = {-2: 0.25, -1: 0.75, 0: 0.75, 1: 0.25}
    return np.array([sum(p[i - 2 * k] * x[k % (n // 2)] for k in range(i // 2, i // 2 + 2)) for i in range(n)])


def apply_along(function, x, axis):
    return np.apply_along_axis(function, axis, x)


@pytest.mark.parametrize("n", [2, 4, 6, 8, 20, 32, 34, 128])
def test_one_axis_matches_reference(rng, n):
    x = rng.standard_normal(n)
    np.testing.assert_allclose(filters.downsample(x), reference_downsample(x), atol=1e-14)
    np.testing.assert_allclose(filters.upsample(x), reference_upsample(x), atol=1e-14)


@pytest.mark.parametrize("shape", [(8, 12), (4, 6, 10)])
def test_any_axis_matches_reference(rng, shape):
    x = rng.standard_normal(shape)
    for axis in range(x.ndim):
        np.testing.assert_allclose(filters.downsample(x, axis), apply_along(reference_downsample, x, axis), atol=1e-14)
        np.testing.assert_allclose(filters.upsample(x, axis), apply_along(reference_upsample, x, axis), atol=1e-14)


def test_down_up_is_the_per_axis_composition(rng):
    """Downsampling every axis and then upsampling every axis equals down-up along each axis in turn."""
    x = rng.standard_normal((8, 6, 4))
    in_turn = x
    for axis in range(3):
        in_turn = filters.upsample(filters.downsample(in_turn, axis), axis)
    np.testing.assert_allclose(filters.down_up(x), in_turn, atol=1e-14)


@pytest.mark.parametrize("shape", [(16,), (8, 6), (4, 6, 8)])
def test_adjoints_are_transposes(rng, shape):
    """<A x, y> = <x, A^T y> for every operator and its adjoint."""
    x = rng.standard_normal(shape)
    for axis in range(len(shape)):
        half = list(shape)
        half[axis] //= 2
        y = rng.standard_normal(half)
        assert np.vdot(filters.downsample(x, axis), y) == pytest.approx(
            np.vdot(x, filters.downsample_adjoint(y, axis)), abs=1e-12
        )
        assert np.vdot(filters.upsample(y, axis), x) == pytest.approx(
            np.vdot(y, filters.upsample_adjoint(x, axis)), abs=1e-12
        )
    z = rng.standard_normal(shape)
    assert np.vdot(filters.down_up(x), z) == pytest.approx(np.vdot(x, filters.down_up_adjoint(z)), abs=1e-12)


@pytest.mark.parametrize("shape", [(128,), (32, 16), (8, 8, 4)])
def test_band_limit_projection_is_orthogonal_projection(rng, shape):
    x = rng.uniform(-1, 1, shape)
    projected = filters.band_limit_projection(x)
    assert np.sum(filters.down_up(projected) ** 2) < 1e-24 * x.size  # rounding level
    np.testing.assert_allclose(filters.band_limit_projection(projected), projected, atol=1e-13)  # idempotent
    other = filters.band_limit_projection(rng.uniform(-1, 1, shape))
    assert abs(np.vdot(x - projected, other)) < 1e-11  # the removed part is orthogonal to the subspace


def test_preserves_float32(rng):
    x = rng.standard_normal((8, 8)).astype(np.float32)
    assert filters.down_up(x).dtype == np.float32
    assert filters.band_limit_projection(x).dtype == np.float32


def test_odd_axis_is_refused():
    with pytest.raises(InputError, match="even length"):
        filters.downsample(np.zeros(7))


@pytest.mark.parametrize("n", [4, 16, 34, 256])
def test_half_band_response_splits_the_power_of_the_analysis_filter(n):
    """L(ω) + L(ω + π) = 1, and L is |a(ω)|² normalized, a(ω) the DFT of Cook & DeRose's wrapped taps."""
    response = filters.half_band_response(n)
    np.testing.assert_allclose(response + np.roll(response, n // 2), 1.0, atol=1e-15)
    a = filters.ANALYSIS_COEFFS
    taps = np.zeros(n)
    for k, tap in zip(range(-16, 16), a):
        taps[k % n] += tap
    power = np.abs(np.fft.fft(taps)) ** 2
    np.testing.assert_allclose(response, power / (power + np.roll(power, n // 2)), rtol=1e-14)
    assert response[0] > 0.99 and response[n // 2] < 0.01  # low-pass: keeps ω = 0, removes ω = π


@pytest.mark.parametrize("n", [0, 3, 7])
def test_half_band_response_needs_an_even_length(n):
    with pytest.raises(InputError, match="even length"):
        filters.half_band_response(n)


# --- the radial half-band response ------------------------------------------------------------------


@pytest.mark.parametrize("shape", [(64,), (64, 64), (64, 32, 16)])
def test_radial_response_along_an_axis_is_the_one_dimensional_one(shape):
    """On every axis, |f| is the axis frequency: the radial response is the 1D half-band response there.

    The 1D response of a 64-point axis has no folded taps, so the two agree to the interpolation error.
    """
    radial = filters.radial_half_band_response(shape)
    for axis, n in enumerate(shape):
        index = [0] * len(shape)
        index[axis] = slice(0, n // 2 + 1)
        assert radial[tuple(index)] == pytest.approx(filters.half_band_response(n)[: n // 2 + 1], abs=1e-5)


def test_radial_response_depends_on_the_radius_only():
    """Frequencies (3, 4) and (5, 0) (and (0, 5), (-4, 3)) of a 64² grid share the radius 5/64."""
    radial = filters.radial_half_band_response((64, 64))
    values = [radial[3, 4], radial[4, 3], radial[5, 0], radial[0, 5], radial[-4, 3], radial[-3, 4]]
    assert np.ptp(values) <= 1e-12 and 0 < values[0] < 1
    assert radial[32, 32] == 0.0 and radial[32, 20] == 0.0  # beyond the Nyquist radius 1/2
    assert radial[0, 0] == pytest.approx(1.0)


@pytest.mark.parametrize("shape", [(16,), (8, 6), (4, 6, 8)])
def test_radial_low_band_is_symmetric_and_its_energy_is_the_weighted_spectrum(shape, rng):
    x, y = rng.standard_normal(shape), rng.standard_normal(shape)
    low = filters.radial_low_band(x)
    assert np.vdot(low, y) == pytest.approx(np.vdot(x, filters.radial_low_band(y)), rel=1e-12)
    freqs = np.meshgrid(*[np.fft.fftfreq(n) for n in shape], indexing="ij")
    radius = np.sqrt(sum(f * f for f in freqs))
    response = np.where(radius < 0.5, half_band_at(radius), 0.0)
    direct = np.sum(response * np.abs(np.fft.fftn(x)) ** 2) / x.size  # Parseval, on the full grid
    assert np.sum(low * low) == pytest.approx(direct, rel=1e-6)  # the interpolation of the response


def half_band_at(frequency):
    """``|a(f)|² / (|a(f)|² + |a(f + 1/2)|²)`` from the analysis taps at any frequency (cycles per sample)."""
    offsets = np.arange(filters.ANALYSIS_COEFFS.size) - 16

    def power(f):
        return np.abs(np.exp(-2j * np.pi * np.multiply.outer(f, offsets)) @ filters.ANALYSIS_COEFFS) ** 2

    return power(frequency) / (power(frequency) + power(frequency + 0.5))


@pytest.mark.parametrize("shape", [(7,), (4, 5), (), (4, 4, 4, 4, 4)])
def test_radial_response_needs_one_to_four_even_sizes(shape):
    with pytest.raises(InputError, match="1 to 4 even sizes"):
        filters.radial_half_band_response(shape)


@pytest.mark.parametrize(
    "operator",
    [
        filters.downsample,
        filters.upsample,
        filters.down_up,
        filters.down_up_adjoint,
        filters.band_limit_projection,
        filters.radial_low_band,
        filters.downsample_adjoint,
        filters.upsample_adjoint,
    ],
)
@pytest.mark.parametrize(
    "x, message",
    [
        (np.full((4, 4), np.nan), "x contains 16 NaN or infinite value"),
        (None, "x must hold real numbers"),
        ("text", "x must hold real numbers"),
        (np.ones((4, 4), dtype=bool), "x must hold real numbers; got dtype bool"),
        (np.ones((4, 4), dtype=complex), "x must hold real numbers; got dtype complex128"),
        (np.array(2.0), "x has 0 dimensions"),
        (np.zeros((2,) * 5), "x has 5 dimensions"),
        (np.array([]), "x is empty"),
    ],
)
def test_filters_refuse_what_is_not_a_finite_real_table(operator, x, message):
    """NaN passed through, None and text raised raw numpy errors; every public filter checks its input alike."""
    with pytest.raises(InputError, match=message):
        operator(x)


@pytest.mark.parametrize("axis", [None, 2, -3, 1.0, True, 2**64])
def test_filters_refuse_bad_axes(axis):
    with pytest.raises(InputError, match=r"axis must be a whole number from -2 to 1 \(x has 2 dimensions\)"):
        filters.downsample(np.ones((4, 4)), axis=axis)


def test_integer_tables_are_filtered_as_floats():
    """An integer table is filtered in float64 (the result was cast back to integers, truncating it)."""
    x = np.arange(16).reshape(4, 4)
    np.testing.assert_allclose(filters.down_up(x), filters.down_up(x.astype(float)), atol=0)
    assert filters.downsample(x).dtype == np.float64
