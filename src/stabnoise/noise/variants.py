"""Variants of a table that keep its measures: seeds that cost no stabilization.

A variant rearranges the table's entries: it permutes axes of equal size, reflects axes and shifts the
table cyclically. Rearranging keeps the histogram (CS); the question is which rearrangements keep AC and
the band limit BL as well. Measured on stabilized tables of both presets (``tests/noise/test_variants.py``
measures every variant and every rejected candidate):

- **axis permutations** among axes of equal size keep every measure (each is symmetric in the axes);
- **reflections** ``i -> n-1-i`` keep CS, both kinds of AC (the autocorrelation at ``-k`` is the one at
  ``k``) and the radial BL (the response depends on ``|f|`` only), but *not* the separable BL: the
  analysis filter of Cook & DeRose is not exactly symmetric as printed (``0.003545`` against
  ``0.003546``), which moves BL by 6e-6 to 1e-4 of its value, far beyond rounding (with the two taps
  averaged the change on the shipped 128² table falls from 1.3e-4 to 5e-14);
- **cyclic shifts** keep the circular AC and the radial BL (the spectrum's magnitude), but change the
  zero-padded AC (which sees where the table's edges are), and the separable BL only for even shifts
  (down-sampling by two is equivariant only under shifts by two): a table with the paper's aperiodic AC
  has no shifts; a periodic one the even shifts;
- the **sign flip** ``x -> lo + hi - x`` keeps every measure (it maps the bounds onto themselves), but
  its noise is the original's mirror image ``lo + hi - N``: correlation -1, so it is not offered.

Why shifts are coarse: the noise of a table shifted by ``s`` cells is the noise shifted by ``s``, and
two such noises correlate as the noise's autocorrelation at lag ``s``. Band-limited noise rings: at lag
2 its autocorrelation is still about -0.2 (2D, 18 times the sampling error of independent fields); at
lags that are multiples of :data:`SHIFT_STEP` = 8 cells it is within 0.2 (1D), 1.1 (2D) and 2.4 (3D)
times that error on the shipped tables. So the offered shifts are multiples of at least 8 cells.

Why not every orientation: seeds choose among the rotations of the lattice whose noises are mutually
uncorrelated (:attr:`VariantGroup.proper`); a reflection or a swap of two axes fixes a hyperplane of the
torus, where the two noises coincide.

The noise of a variant is that of the table at transformed points (:meth:`Variant.source_points`), a
signed permutation and a shift of the lattice, so every variant has the table's period and range.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
from collections.abc import Iterator, Sequence
from typing import TYPE_CHECKING

import numpy as np

from .._validation import InputError, as_generator, check_band_limit, check_periodic, describe

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

    from .base import Seed

__all__ = [
    "SHIFT_STEP",
    "Variant",
    "VariantGroup",
    "spread_variants",
    "variant_group",
]

#: Smallest cyclic shift, in cells, between two variants: at such lags the noise's autocorrelation is
#: within the sampling error of independent fields (measured; see the module notes). Even, so that the
#: shifts keep the separable band limit.
SHIFT_STEP = 8


@dataclasses.dataclass(frozen=True)
class Variant:
    """One rearrangement of a table: ``np.transpose(axes)``, then reflect ``flips``, then roll by ``shift``.

    Attributes
    ----------
    axes : tuple of int
        Variant axis ``k`` is table axis ``axes[k]``.
    flips : tuple of bool
        Reflect variant axis ``k`` (``i -> n-1-i``).
    shift : tuple of int
        Cyclic shift of variant axis ``k``, in cells (``numpy.roll``).
    """

    axes: tuple[int, ...]
    flips: tuple[bool, ...]
    shift: tuple[int, ...]

    @classmethod
    def identity(cls, dim: int) -> Variant:
        """The variant that leaves a table of `dim` axes as it is."""
        return cls(tuple(range(dim)), (False,) * dim, (0,) * dim)

    @property
    def is_identity(self) -> bool:
        """Whether the variant leaves the table as it is."""
        return self == Variant.identity(len(self.axes))

    def apply(self, table: np.ndarray) -> np.ndarray:
        """The rearranged table (a new C-contiguous array of the table's dtype)."""
        out = np.transpose(np.asarray(table), self.axes)
        flipped = tuple(k for k, flip in enumerate(self.flips) if flip)
        if flipped:
            out = np.flip(out, axis=flipped)
        if any(self.shift):
            out = np.roll(out, self.shift, axis=tuple(range(out.ndim)))
        return np.ascontiguousarray(out)

    def source_points(self, points: ArrayLike, shape: Sequence[int]) -> np.ndarray:
        """Where the original table's noise takes the values the variant's noise has at `points`.

        For a B-spline noise ``N`` of the table (a symmetric kernel on the lattice) and ``N'`` of the
        variant, ``N'(p) = N(q)``: with ``p'`` the point before the roll (``p - shift``), the reflected
        coordinates ``n - 1 - p'_k``, and component ``axes[k]`` of ``q`` the variant's component ``k``.
        `shape` is the variant's (equal to the table's for the permutations offered).
        """
        p = np.asarray(points, dtype=np.float64) - np.asarray(self.shift, dtype=np.float64)
        n = np.asarray(shape, dtype=np.float64)
        p = np.where(np.asarray(self.flips), n - 1.0 - p, p)
        q = np.empty_like(p)
        q[..., list(self.axes)] = p
        return q

    def __str__(self) -> str:
        parts = []
        if self.axes != tuple(range(len(self.axes))):
            parts.append(f"axes {self.axes}")
        flipped = tuple(k for k, flip in enumerate(self.flips) if flip)
        if flipped:
            parts.append(f"reflected axes {flipped}")
        if any(self.shift):
            parts.append(f"shift {self.shift}")
        return ", ".join(parts) or "identity"


def _determinant(axes: Sequence[int], flips: Sequence[bool]) -> int:
    """Determinant (+1 or -1) of the signed permutation matrix of an axis order and reflections."""
    inversions = sum(1 for i, j in itertools.combinations(range(len(axes)), 2) if axes[i] > axes[j])
    return (-1) ** (inversions + sum(flips))


def _offered(axes: tuple[int, ...], flips: Sequence[bool]) -> bool:
    """Whether seeds choose this orientation: rotations whose noise is uncorrelated with the others' (measured).

    1D: none but the identity (a reflection fixes two points of a 1D period). 2D: the rotations
    (determinant +1; a reflection or the transpose fixes a line). 3D and more: the cyclic rotations of
    the axis order (``k -> k + j``), without reflections: the other rotations include half-turns about an
    axis, whose fixed lines leave a correlation of 0.013 (5σ) on a 64³ table.
    """
    dim = len(axes)
    if dim <= 2:
        return _determinant(axes, flips) > 0
    return not any(flips) and any(axes == tuple((k + j) % dim for k in range(dim)) for j in range(dim))


def _shift_positions(n: int, periodic: bool) -> tuple[int, ...]:
    """Cyclic shifts offered along an axis of `n` cells: even, and at least :data:`SHIFT_STEP` apart."""
    if not periodic:
        return (0,)
    count = max(1, n // SHIFT_STEP)
    spacing = (n // count) // 2 * 2  # >= SHIFT_STEP (even); the wrap-around gap is at least as large
    return tuple(j * spacing for j in range(count))


@dataclasses.dataclass(frozen=True)
class VariantGroup:
    """The variants a table of `shape` offers that keep its measures (see the module notes).

    Variant 0 is the identity. Indexing is mixed-radix over the axis permutations, the reflections and
    the shifts of every axis, so a large group (196608 variants for a periodic radial 128³ table) is
    never listed.

    Attributes
    ----------
    shape : tuple of int
    periodic : bool
        The table's kind of AC: circular (shifts allowed) or zero-padded (none).
    band_limit : str
        The table's band limit: ``"radial"`` allows reflections, ``"separable"`` does not.
    proper : bool
        Only the variants seeds choose from (default): shifts, and the rotations of the lattice whose
        noises are mutually uncorrelated (see :func:`_offered`); False: every variant that keeps the
        measures. Where a map of the torus has fixed points, its noise and the original coincide: an
        orientation-reversing map (one reflection, one swap of two axes) fixes a whole hyperplane, which
        leaves a correlation of 0.02 to 0.04 (up to 8 times the sampling error of independent fields of
        that size, measured in 2D and 3D); in 3D even a half-turn's fixed lines leave 5 times it. Between
        the rotations offered the fixed points are isolated (2D) or lines along a diagonal (3D), and the
        correlation is within sampling error.
    """

    shape: tuple[int, ...]
    periodic: bool
    band_limit: str
    proper: bool = True

    @property
    def permutations(self) -> tuple[tuple[int, ...], ...]:
        """Axis orders that map every axis to one of the same size (identity first)."""
        dim = len(self.shape)
        return tuple(
            p
            for p in itertools.permutations(range(dim))
            if all(self.shape[a] == self.shape[k] for k, a in enumerate(p))
        )

    @property
    def reflections(self) -> tuple[tuple[bool, ...], ...]:
        """Reflection patterns offered (all False first): every subset of axes for the radial band limit."""
        dim = len(self.shape)
        if self.band_limit != "radial":
            return ((False,) * dim,)
        return tuple(tuple(bool(bit) for bit in bits) for bits in itertools.product((0, 1), repeat=dim))

    @property
    def orientations(self) -> tuple[tuple[tuple[int, ...], tuple[bool, ...]], ...]:
        """The ``(axes, flips)`` pairs offered: every combination, or with :attr:`proper` the rotations only."""
        pairs = itertools.product(self.permutations, self.reflections)
        return tuple((axes, flips) for axes, flips in pairs if not self.proper or _offered(axes, flips))

    @property
    def shifts(self) -> tuple[tuple[int, ...], ...]:
        """The shifts offered along each axis."""
        return tuple(_shift_positions(n, self.periodic) for n in self.shape)

    def __len__(self) -> int:
        return len(self.orientations) * math.prod(len(s) for s in self.shifts)

    def __getitem__(self, index: int | np.integer) -> Variant:
        size = len(self)
        if isinstance(index, bool) or not isinstance(index, (int, np.integer)) or not -size <= index < size:
            raise IndexError(f"variant index must be an integer from 0 to {size - 1}; got {index!r}")
        index = int(index) % size
        shift: list[int] = []
        for positions in reversed(self.shifts):
            index, j = divmod(index, len(positions))
            shift.append(positions[j])
        axes, flips = self.orientations[index]
        return Variant(axes, flips, tuple(reversed(shift)))

    def __contains__(self, variant: object) -> bool:
        return (
            isinstance(variant, Variant)
            and (variant.axes, variant.flips) in self.orientations
            and len(variant.shift) == len(self.shape)
            and all(s in positions for s, positions in zip(variant.shift, self.shifts))
        )

    def __iter__(self) -> Iterator[Variant]:
        return (self[i] for i in range(len(self)))

    def choose(self, rng: Seed, *, name: str = "rng", declared: bool = True) -> Variant:
        """The variant a seed or Generator picks (uniformly; the same seed, the same variant).

        A group with only the identity refuses: a seed would change nothing. `declared`: whether the
        table declared its kind of AC (False for a plain array, whose refusal tells how to declare it).
        """
        generator = as_generator(rng, name=name)
        if len(self) == 1:
            kind = "circular" if self.periodic else "zero-padded"
            how = (
                "shifts need a table that declares a circular AC, as stabilized tables and table files do"
                if declared
                else "a plain array declares no AC kind; pass stabnoise.Table(values, periodic=True, ...) for a table "
                "made for a circular AC, or read its file with stabnoise.io.tables.load_table"
            )
            raise InputError(
                f"{name} {describe(rng)}: a table of shape {self.shape} with {kind} "
                f"AC and the {self.band_limit} band limit has no variant besides itself that keeps its measures and "
                f"gives an uncorrelated noise ({how}); stabilize a new table for another seed"
            )
        return self[int(generator.integers(len(self)))]


def variant_group(shape: Sequence[int], *, periodic: bool, band_limit: str, proper: bool = True) -> VariantGroup:
    """The :class:`VariantGroup` of a table of `shape` with the given kind of AC and band limit."""
    return VariantGroup(
        tuple(int(n) for n in shape), check_periodic(periodic), check_band_limit(band_limit), bool(proper)
    )


def spread_variants(group: VariantGroup, count: int) -> list[Variant]:
    """`count` variants of `group` for the bands of a fractal: the identity first, then ones spread evenly.

    Variant ``b`` is number ``floor(frac(b / φ) · len(group))`` (φ the golden ratio, the additive
    recurrence of :func:`stabnoise.noise.fractal.octave_offsets`), with the identity replaced by variant 1
    after band 0; bands repeat variants only when there are more bands than variants.
    """
    golden = (math.sqrt(5.0) - 1.0) / 2.0
    chosen = [group[0]]
    for b in range(1, count):
        index = int(math.floor(math.fmod(b * golden, 1.0) * len(group))) if len(group) > 1 else 0
        chosen.append(group[index or min(1, len(group) - 1)])
    return chosen
