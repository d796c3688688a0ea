"""Table variants (seeds that cost nothing): which rearrangements keep the measures, measured on every one.

The group offered (``stabnoise.noise.variants``) is proved by measuring CS, AC and BL of every variant
of small stabilized tables of both presets, and the rearrangements left out by measuring that they
change a measure. That the noises of two variants are uncorrelated is measured over the whole group:
the noise of variant ``v`` on a grid of whole periods is the table's noise at points ``v`` maps onto
the same grid, so the correlation of variants ``v`` and ``w`` is that of the identity and ``v⁻¹w``;
comparing the identity with every other variant covers every pair.
"""

import dataclasses
import itertools
import math

import numpy as np
import pytest
import scipy.special

import stabnoise
from stabnoise import measures
from stabnoise._validation import InputError
from stabnoise.noise.variants import SHIFT_STEP, Variant, VariantGroup, spread_variants, variant_group

SHAPES = [(64,), (32, 32), (16, 16, 16), (16, 32, 16)]
PRESETS = ["default", "separable"]


@pytest.fixture(scope="module")
def small_tables():
    """Small stabilized tables, by (shape, preset) (few iterations: the measures need not be optimal)."""
    return {
        (shape, preset): stabnoise.stabilize(shape, rng=0, preset=preset, max_iter=30, compare_unconstrained=False)
        for shape in SHAPES
        for preset in PRESETS
    }


def declared_terms(table, result):
    """CS, AC (the declared kind) and BL (the declared band limit) of `table` measured as `result` declares."""
    return np.array(
        [
            measures.cs(table, bounds=result.bounds),
            measures.ac(table, periodic=result.periodic),
            measures.bl(table, bounds=result.bounds, band_limit=result.band_limit),
            measures.chi_squared(table, bounds=result.bounds)[0],
        ]
    )


def assert_same_to_rounding(actual, expected, what):
    # values are sums of N squared terms of size up to ~N: rounding error is ~1e-16 relative, times N
    tolerance = 1e-10 * np.maximum(np.abs(expected), 1e-3)
    assert np.all(np.abs(actual - expected) <= tolerance), f"{what}: {actual} != {expected}"


@pytest.mark.parametrize("preset", PRESETS)
@pytest.mark.parametrize("shape", SHAPES, ids=lambda s: "x".join(map(str, s)))
def test_every_variant_keeps_the_measures_to_rounding(small_tables, shape, preset):
    result = small_tables[shape, preset]
    assert result.periodic  # the stabilizer's tables wrap: the even shifts are offered
    group = stabnoise.TableNoise(result).variants_of(proper=False)  # every variant, rotations or not
    expected = declared_terms(result.table, result)
    assert len(group) > 1
    seen = set()
    for variant in group:
        table = variant.apply(result.table)
        assert table.shape == result.table.shape
        assert_same_to_rounding(declared_terms(table, result), expected, f"{preset} {shape} variant {variant}")
        seen.add(table.tobytes())
    assert len(seen) == len(group)  # every variant is a different table


@pytest.mark.slow
@pytest.mark.parametrize("preset", PRESETS)
@pytest.mark.parametrize("dim", [1, 2])
def test_every_variant_of_the_shipped_tables_keeps_the_measures(dim, preset):
    table = stabnoise.default_table(dim, preset=preset)
    expected = declared_terms(table.values, table)
    for variant in stabnoise.TableNoise(table).variants_of(proper=False):
        assert_same_to_rounding(declared_terms(variant.apply(table.values), table), expected, f"variant {variant}")


@pytest.mark.parametrize("shape", SHAPES, ids=lambda s: "x".join(map(str, s)))
def test_the_group_is_the_one_described(small_tables, shape):
    radial = stabnoise.TableNoise(small_tables[shape, "default"]).variants_of(proper=False)
    separable = stabnoise.TableNoise(small_tables[shape, "separable"]).variants_of(proper=False)
    dim = len(shape)
    equal = {(16, 32, 16): 2}.get(shape, math.factorial(dim))  # permutations among equal sizes
    shifts = math.prod(n // SHIFT_STEP for n in shape)
    reflections = 2**dim if radial.band_limit == "radial" else 1  # (the 1D default preset is separable)
    assert len(separable) == equal * shifts  # the separable band limit: no reflections
    assert len(radial) == equal * shifts * reflections
    assert radial[0].is_identity and all(s % 2 == 0 for v in radial for s in v.shift)
    assert list(radial) == [radial[i] for i in range(len(radial))] and len(set(radial)) == len(radial)
    for group in (radial, separable):
        assert all(variant in group for variant in group)
        # seeds choose among rotations: 2D those of determinant +1, 3D the cyclic axis orders, 1D none
        proper = dataclasses.replace(group, proper=True)
        assert set(proper) <= set(group)
        orientations = {1: 1, 2: len(group) // shifts // 2 or 1, 3: 3 if equal == 6 else 1}[dim]
        assert len(proper) == orientations * shifts
        for variant in proper:
            matrix = np.zeros((dim, dim))
            matrix[np.arange(dim), variant.axes] = np.where(variant.flips, -1, 1)
            assert round(np.linalg.det(matrix)) == 1
    if shape == (16, 32, 16):  # axis 1 never moves: only axes 0 and 2 (of size 16) are swapped
        assert {v.axes for v in radial} == {(0, 1, 2), (2, 1, 0)}


@pytest.mark.parametrize("preset", PRESETS)
@pytest.mark.parametrize("shape", SHAPES[:3], ids=lambda s: "x".join(map(str, s)))
def test_the_rearrangements_left_out_change_a_measure(small_tables, shape, preset):
    """Rearrangements left out: each changes a measure, or (the sign flip) negates the noise.

    Odd shifts and (separable) reflections change BL; shifts change the zero-padded AC.
    """
    result = small_tables[shape, preset]
    x = result.table
    lo, hi = result.bounds
    expected = declared_terms(x, result)

    def relative_change(table, **declared):
        kinds = {"periodic": result.periodic, "band_limit": result.band_limit} | declared
        terms = [
            measures.cs(table, bounds=result.bounds),
            measures.ac(table, periodic=kinds["periodic"]),
            measures.bl(table, bounds=result.bounds, band_limit=kinds["band_limit"]),
        ]
        before = [
            expected[0],
            measures.ac(x, periodic=kinds["periodic"]),
            measures.bl(x, bounds=result.bounds, band_limit=kinds["band_limit"]),
        ]
        return np.abs(np.array(terms) - before) / np.abs(before)

    odd = np.roll(x, 1, axis=0)
    reflected = np.flip(x, axis=0)
    # the separable band limit sees odd shifts (a large change) and reflections (the printed filter's
    # asymmetry, 0.003545 against 0.003546: a change of 1e-6 to 1e-4, far beyond rounding)
    assert relative_change(odd, band_limit="separable")[2] > 1e-2
    assert relative_change(reflected, band_limit="separable")[2] > 1e-7
    # the radial band limit sees neither
    assert np.all(relative_change(odd, band_limit="radial") < 1e-10)
    assert np.all(relative_change(reflected, band_limit="radial") < 1e-10)
    # the zero-padded AC sees where the edges are (shifts), not reflections
    assert relative_change(np.roll(x, 2, axis=0), periodic=False)[1] > 1e-4
    assert relative_change(reflected, periodic=False)[1] < 1e-10
    # the sign flip keeps every measure (symmetric bounds) ...
    assert_same_to_rounding(declared_terms(lo + hi - x, result), expected, "sign flip")
    # ... but its noise is the mirror image lo + hi - N: correlation -1, so it is not offered
    grid = stabnoise.TableNoise(result).grid(tuple(2 * n for n in shape))
    flipped = stabnoise.TableNoise(lo + hi - x, bounds=result.bounds).grid(grid.shape)
    np.testing.assert_allclose(flipped, lo + hi - grid, atol=1e-12)


def test_a_table_without_periodic_ac_offers_no_shifts():
    rng = np.random.default_rng(0)
    plain = stabnoise.TableNoise(rng.uniform(-1, 1, (16, 16)))  # a plain array: the measures' defaults
    group = plain.variants_of(proper=False)
    assert (group.periodic, group.band_limit) == (False, "separable")
    assert [v.axes for v in group] == [(0, 1), (1, 0)]
    aperiodic_radial = variant_group((16, 16), periodic=False, band_limit="radial")
    assert len(aperiodic_radial) == 4 and all(not any(v.shift) for v in aperiodic_radial)  # the 4 rotations
    for table in (rng.uniform(-1, 1, 16), rng.uniform(-1, 1, (8, 8))):  # the transpose is not a rotation
        with pytest.raises(InputError, match=r"^rng 3: a table of shape .* no variant besides itself"):
            stabnoise.TableNoise(table, rng=3)


@pytest.mark.parametrize("preset", PRESETS)
@pytest.mark.parametrize("dim", [1, 2])
@pytest.mark.parametrize("order", [2, 3])
def test_variant_noise_is_the_table_noise_at_mapped_points(dim, preset, order, rng):
    table = stabnoise.default_table(dim, preset=preset)
    base = stabnoise.TableNoise(table, order=order)
    points = rng.uniform(-300, 300, (2000, dim))
    for seed in range(5):
        noise = stabnoise.TableNoise(table, order=order, rng=seed)
        assert noise.period == base.period and noise.range == base.range
        np.testing.assert_allclose(noise(points), base(noise.variant.source_points(points, noise.period)), atol=1e-12)
        # the compiled grid agrees with the points (the table itself is rearranged, so every path sees it)
        grid = noise.grid((32,) * dim, spacing=0.75, offset=-5.0)
        axes = np.meshgrid(*[-5.0 + 0.75 * np.arange(32)] * dim, indexing="ij")
        np.testing.assert_allclose(grid, noise(np.stack(axes, axis=-1)), atol=1e-12)


def random_phase_sigma(power_a, power_b):
    """Standard deviation of the correlation of two independent fields with these power spectra.

    For zero-mean periodic fields with independent uniform Fourier phases, the sample correlation
    ``sum_f A(f) conj(B(f)) / (|A| |B|)`` has variance ``sum_f |A|²|B|² / (sum |A|² sum |B|²)``.
    """
    return math.sqrt(float(np.sum(power_a * power_b))) / math.sqrt(float(power_a.sum() * power_b.sum()))


def group_correlations(table, order=2, samples_per_cell=2, proper=True):
    """Correlation (over a grid of one period) of the identity's noise with every other variant's.

    Returns the group, ``{variant: (correlation, sigma)}`` for every variant but the identity, and the σ
    of the identity's own spectrum.
    """
    base = stabnoise.TableNoise(table, order=order)
    group = base.variants_of(proper=proper)
    shape = tuple(samples_per_cell * n for n in base.period)
    reference = base.grid(shape).astype(np.float64)
    reference -= reference.mean()
    spectrum = np.fft.fftn(reference)
    power = np.abs(spectrum) ** 2
    lattice = np.ix_(*[samples_per_cell * np.array(s) for s in group.shifts])  # grid lags of the shifts
    found = {}
    for axes, flips in group.orientations:
        # the variant's own noise, evaluated (not re-indexed): each of its shifts is a roll of this grid
        unshifted = base.with_variant(Variant(axes, flips, (0,) * base.dim)).grid(shape).astype(np.float64)
        unshifted -= unshifted.mean()
        other = np.fft.fftn(unshifted)
        # sum_p N(p) N_v(p - m) for every lag m, over the norms: corr(N, N_v rolled by m)
        cross = np.fft.ifftn(spectrum * np.conj(other)).real
        rho = cross[lattice] / math.sqrt(float(np.sum(reference**2) * np.sum(unshifted**2)))
        sigma = random_phase_sigma(power, np.abs(other) ** 2)
        for shift, value in zip(itertools.product(*group.shifts), rho.ravel()):
            found[Variant(axes, flips, shift)] = (float(value), sigma)
    del found[group[0]]
    return group, found, random_phase_sigma(power, power)


def check_uncorrelated(table, order):
    group, found, _ = group_correlations(table, order)
    assert len(found) == len(group) - 1
    z = np.array([rho / sigma for rho, sigma in found.values()])
    # every pair within the sampling error of independent fields: Bonferroni over the group at 1%
    bound = float(scipy.special.ndtri(1.0 - 0.01 / (2 * z.size)))
    assert np.max(np.abs(z)) < bound, (np.max(np.abs(z)), bound)
    # and not merely the largest: their spread is that of independent fields, or smaller
    assert np.sqrt(np.mean(z**2)) < 1.2, np.sqrt(np.mean(z**2))
    return group, found


@pytest.mark.parametrize("preset", PRESETS)
@pytest.mark.parametrize("dim", [1, 2])
@pytest.mark.parametrize("order", [2, 3])
def test_noises_of_all_variants_are_mutually_uncorrelated(dim, preset, order):
    table = stabnoise.default_table(dim, preset=preset)
    group, found = check_uncorrelated(table, order)
    # the correlations are those of the noises themselves: a few variants measured directly on the grid
    base = stabnoise.TableNoise(table, order=order)
    shape = tuple(2 * n for n in base.period)
    reference = base.grid(shape).ravel()
    for index in (1, len(group) // 3, len(group) - 1):
        other = stabnoise.TableNoise(table, order=order).with_variant(group[index]).grid(shape).ravel()
        direct = np.corrcoef(reference, other)[0, 1]
        assert abs(direct - found[group[index]][0]) < 1e-9


@pytest.mark.slow
@pytest.mark.parametrize("preset", PRESETS)
def test_noises_of_all_3d_variants_are_mutually_uncorrelated(preset):
    check_uncorrelated(stabnoise.default_table(3, preset=preset), 2)


@pytest.mark.parametrize("preset", PRESETS)
def test_orientation_reversing_variants_would_be_correlated(preset):
    """Why seeds choose rotations only: a swap of two axes fixes a plane, where the two noises coincide."""
    base = stabnoise.TableNoise(stabnoise.default_table(3, preset=preset))
    swapped = base.with_variant(Variant((0, 2, 1), (False, False, False), (0, 0, 0)))
    shape = tuple(2 * n for n in base.period)
    grids = [noise.grid(shape).astype(np.float64) for noise in (base, swapped)]
    power = [np.abs(np.fft.fftn(g - g.mean())) ** 2 for g in grids]
    rho = np.corrcoef(grids[0].ravel(), grids[1].ravel())[0, 1]
    assert rho > 4 * random_phase_sigma(*power)  # measured 0.013, 5σ (the 3-cycles offered stay within 3.6σ)
    # and so does a half-turn about an axis, though a rotation
    if preset == "default":  # (reflections need the radial band limit)
        half_turn = base.with_variant(Variant((0, 1, 2), (True, False, True), (16, 0, 16))).grid(shape).ravel()
        assert abs(np.corrcoef(grids[0].ravel(), half_turn)[0, 1]) > 4 * random_phase_sigma(power[0], power[0])


def test_small_shifts_would_be_correlated():
    """Why the shifts are coarse: a shift by 2 cells gives a noise correlated far beyond sampling error."""
    table = stabnoise.default_table(2)
    base = stabnoise.TableNoise(table)
    shape = tuple(2 * n for n in base.period)
    grid = base.grid(shape)
    near = stabnoise.TableNoise(np.roll(table.values, 2, axis=0)).grid(shape)
    power = np.abs(np.fft.fftn(grid - grid.mean())) ** 2
    assert abs(np.corrcoef(grid.ravel(), near.ravel())[0, 1]) > 10 * random_phase_sigma(power, power)


# ----------------------------------------------------------------------------------------- the seed API
def test_seeds_choose_variants_deterministically():
    table = stabnoise.default_table(2)
    plain = stabnoise.TableNoise(table)
    assert plain.variant is None and np.array_equal(plain.table, table.values)  # rng=None: the table as given
    a, b, c = (stabnoise.TableNoise(table, rng=seed) for seed in (7, 7, 8))
    assert a.variant == b.variant and a.grid((64, 64)).tobytes() == b.grid((64, 64)).tobytes()
    assert a.variant != c.variant and f"variant {a.variant}" in repr(a)
    generator = np.random.default_rng(7)
    assert stabnoise.TableNoise(table, rng=generator).variant == a.variant  # a Generator is drawn from
    assert generator.bit_generator.state != np.random.default_rng(7).bit_generator.state  # and advances
    assert stabnoise.TableNoise.default(2, rng=7).variant == a.variant
    variants = {stabnoise.TableNoise(table, rng=seed).variant for seed in range(200)}
    assert len(variants) > 165  # 1024 variants: 200 uniform draws give 182 distinct ones on average


@pytest.mark.parametrize("bad", ["3", 1.5, -1, True, [1, 2]])
def test_seeds_that_are_not_integers_or_generators_are_refused(bad):
    with pytest.raises(InputError, match=r"^rng must be"):
        stabnoise.TableNoise(stabnoise.default_table(2), rng=bad)


def test_variants_of_a_group_are_indexed_and_checked():
    group = VariantGroup((16, 16), True, "radial")
    assert len(group) == 4 * 2 * 2 and group[-1] == group[len(group) - 1]
    for bad in (len(group), 1.0, True):
        with pytest.raises(IndexError, match="variant index"):
            group[bad]
    noise = stabnoise.TableNoise(stabnoise.stabilize((16, 16), rng=0, max_iter=5, compare_unconstrained=False))
    with pytest.raises(InputError, match="is not one of this table's variants"):
        noise.with_variant(Variant((0, 1), (False, False), (1, 0)))  # an odd shift
    assert str(Variant.identity(2)) == "identity"


# ---------------------------------------------------------------------------------------- fBm per band
def test_fbm_band_variants_give_each_band_its_own_variant(rng):
    source = stabnoise.TableNoise(stabnoise.default_table(2))
    fractal = stabnoise.FractalNoise(source, octaves=5, band_variants=True)
    bands = fractal.band_sources
    assert bands[0] is source and fractal.band_variants and "band_variants=True" in repr(fractal)
    assert [b.variant for b in bands[1:]] == spread_variants(source.variants_of(), 5)[1:]
    assert len({b.variant for b in bands[1:]}) == 4 and fractal.period == source.period
    points = rng.uniform(-50, 50, (500, 2))
    expected = sum(
        w * band(points * f + o) for w, band, f, o in zip(fractal.weights, bands, fractal.frequencies, fractal.offsets)
    )
    np.testing.assert_allclose(fractal(points), expected, atol=1e-12)
    axes = np.meshgrid(*[0.37 * np.arange(24)] * 2, indexing="ij")
    np.testing.assert_allclose(fractal.grid((24, 24), spacing=0.37), fractal(np.stack(axes, -1)), atol=1e-12)
    plain = stabnoise.FractalNoise(source, octaves=5)
    assert not plain.band_variants and all(b is source for b in plain.band_sources)


def test_fbm_band_variants_need_table_noise():
    with pytest.raises(InputError, match="band_variants needs table noise"):
        stabnoise.FractalNoise(stabnoise.PerlinNoise(dim=2), band_variants=True)
    with pytest.raises(InputError, match="band_variants must be True or False"):
        stabnoise.FractalNoise(stabnoise.TableNoise.default(2), band_variants="yes")
