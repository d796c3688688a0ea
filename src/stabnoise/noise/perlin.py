"""Gradient noise: Perlin's improved (2002) and classic (1985) noise, and gradient noise on tables.

All three share one kernel, :func:`gradient_noise`: at a point with lattice cell ``c = floor(p)`` and
fraction ``f = p - c``, each of the :math:`2^d` cell corners ``c + e`` (``e`` in {0, 1}^d) contributes the
dot product of its lattice gradient ``g(c + e)`` with ``f - e``, blended with fade weights:

.. math:: n(p) = \\sum_{e \\in \\{0,1\\}^d} \\Big(\\prod_a F_{e_a}(f_a)\\Big)\\, g(c+e)\\cdot(f - e),
          \\qquad F_1 = F,\\; F_0 = 1 - F.

This is exactly Perlin's nested ``lerp`` expression multiplied out. What differs is where the gradients
come from: a hashed permutation and a fixed gradient set (:class:`PerlinNoise`) or tables, one per
gradient component, so that a stabilized table can feed gradient noise (:class:`TableGradientNoise`).

Output bound (used for :attr:`range`): ``|n| <= min(G_c d/2, G_n sqrt(d)/2)`` with ``G_c`` the largest
gradient component and ``G_n`` the largest gradient norm. Proof: ``|g.(f-e)| <= G_c Σ_a |f_a - e_a|``,
and ``Σ_e w_e |f_a - e_a| = f + F(f)(1 - 2f) <= 1/2`` because ``F`` is increasing with ``F(1/2) = 1/2``;
and by Jensen ``Σ_e w_e |f-e| <= sqrt(Σ_a f_a^2 + F(f_a)(1 - 2f_a)) <= sqrt(d/4)`` because ``F`` is convex
on [0, 1/2] (below its chord, ``F(f) <= f``), and symmetric about 1/2.

References
----------
.. [1] K. Perlin, "An image synthesizer", SIGGRAPH 1985, pp. 287-296.
.. [2] K. Perlin, "Improving noise", SIGGRAPH 2002, pp. 681-682 (reference Java code
       ``ImprovedNoise``, https://mrl.cs.nyu.edu/~perlin/noise/).
.. [3] J.-C. Yoon and I.-K. Lee, "Stabilized noise", Eurographics 2007: "our random number table can
       be used by any other noise mechanism which is based on predefined random numbers".
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from .._validation import (
    InputError,
    as_generator,
    check_choice,
    check_count,
    check_table_values,
    check_within_bounds,
    describe,
)
from ..table import table_and_bounds
from .base import Noise, Seed, TableLike

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = [
    "FADES",
    "PERLIN_PERMUTATION",
    "PerlinNoise",
    "TableGradientNoise",
    "fade_cubic",
    "fade_quintic",
    "gradient_noise",
    "gradient_noise_bound",
    "improved_gradients",
]

#: Perlin's fixed permutation of 0..255 from his reference implementation of improved noise (2002).
PERLIN_PERMUTATION = np.array(
    [
        151,
        160,
        137,
        91,
        90,
        15,
        131,
        13,
        201,
        95,
        96,
        53,
        194,
        233,
        7,
        225,
        140,
        36,
        103,
        30,
        69,
        142,
        8,
        99,
        37,
        240,
        21,
        10,
        23,
        190,
        6,
        148,
        247,
        120,
        234,
        75,
        0,
        26,
        197,
        62,
        94,
        252,
        219,
        203,
        117,
        35,
        11,
        32,
        57,
        177,
        33,
        88,
        237,
        149,
        56,
        87,
        174,
        20,
        125,
        136,
        171,
        168,
        68,
        175,
        74,
        165,
        71,
        134,
        139,
        48,
        27,
        166,
        77,
        146,
        158,
        231,
        83,
        111,
        229,
        122,
        60,
        211,
        133,
        230,
        220,
        105,
        92,
        41,
        55,
        46,
        245,
        40,
        244,
        102,
        143,
        54,
        65,
        25,
        63,
        161,
        1,
        216,
        80,
        73,
        209,
        76,
        132,
        187,
        208,
        89,
        18,
        169,
        200,
        196,
        135,
        130,
        116,
        188,
        159,
        86,
        164,
        100,
        109,
        198,
        173,
        186,
        3,
        64,
        52,
        217,
        226,
        250,
        124,
        123,
        5,
        202,
        38,
        147,
        118,
        126,
        255,
        82,
        85,
        212,
        207,
        206,
        59,
        227,
        47,
        16,
        58,
        17,
        182,
        189,
        28,
        42,
        223,
        183,
        170,
        213,
        119,
        248,
        152,
        2,
        44,
        154,
        163,
        70,
        221,
        153,
        101,
        155,
        167,
        43,
        172,
        9,
        129,
        22,
        39,
        253,
        19,
        98,
        108,
        110,
        79,
        113,
        224,
        232,
        178,
        185,
        112,
        104,
        218,
        246,
        97,
        228,
        251,
        34,
        242,
        193,
        238,
        210,
        144,
        12,
        191,
        179,
        162,
        241,
        81,
        51,
        145,
        235,
        249,
        14,
        239,
        107,
        49,
        192,
        214,
        31,
        181,
        199,
        106,
        157,
        184,
        84,
        204,
        176,
        115,
        121,
        50,
        45,
        127,
        4,
        150,
        254,
        138,
        236,
        205,
        93,
        222,
        114,
        67,
        29,
        24,
        72,
        243,
        141,
        128,
        195,
        78,
        66,
        215,
        61,
        156,
        180,
    ],
    dtype=np.int64,
)
PERLIN_PERMUTATION.setflags(write=False)

#: Hash period of both Perlin noises (the permutation has 256 entries).
PERLIN_PERIOD = 256

#: Seed of the gradient set of classic noise when ``seed=None`` (Perlin's 1985 code draws it from the
#: C library's ``random()``, so there is no canonical set).
CLASSIC_DEFAULT_GRADIENT_SEED = 1985


def fade_cubic(t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Perlin's 1985 fade :math:`3t^2 - 2t^3` and its derivative :math:`6t - 6t^2`."""
    return t * t * (3.0 - 2.0 * t), 6.0 * t * (1.0 - t)


def fade_quintic(t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Perlin's 2002 fade :math:`6t^5 - 15t^4 + 10t^3` and its derivative :math:`30t^2(t-1)^2`."""
    return t * t * t * (t * (t * 6.0 - 15.0) + 10.0), 30.0 * t * t * (t - 1.0) ** 2


#: Fade functions by name: each returns (F(t), F'(t)).
FADES = {"cubic": fade_cubic, "quintic": fade_quintic}


def improved_gradients() -> np.ndarray:
    """The 16 gradients of improved noise, (16, 3), decoded from Perlin's bit rules for ``h = hash & 15``.

    ``u = x if h < 8 else y``; ``v = y if h < 4 else (x if h in (12, 14) else z)``; the value is
    ``(-u if h & 1 else u) + (-v if h & 2 else v)`` — the 12 cube edges padded to 16.
    """
    gradients = np.zeros((16, 3))
    for h in range(16):
        u = 0 if h < 8 else 1
        v = 1 if h < 4 else (0 if h in (12, 14) else 2)
        gradients[h, u] += -1.0 if h & 1 else 1.0
        gradients[h, v] += -1.0 if h & 2 else 1.0
    return gradients


def gradient_noise(
    points: ArrayLike,
    lattice_gradients: Callable[[np.ndarray], np.ndarray],
    *,
    fade: str = "quintic",
    derivative: bool = False,
) -> Any:
    """Gradient noise at `points` with gradients given by a lookup on integer lattice points.

    Parameters
    ----------
    points : (N, d) array_like
        Points (float64 is used; the cell index is split off exactly with ``floor``).
    lattice_gradients : callable
        ``lattice_gradients(corners)`` maps integer lattice points (N, d) int64 to gradients (N, d).
    fade : {"quintic", "cubic"}
    derivative : bool
        Also return the analytic gradient, (N, d).

    Returns
    -------
    value : (N,) float64 ndarray, or ``(value, gradient)`` when `derivative`.
    """
    p = np.asarray(points, dtype=np.float64)
    cell = np.floor(p)
    f = p - cell
    cell = cell.astype(np.int64)
    dim = p.shape[1]
    weight, slope = FADES[fade](f)
    value = np.zeros(p.shape[0])
    grad: Any = np.zeros_like(p) if derivative else None
    for corner in itertools.product((0, 1), repeat=dim):
        e = np.array(corner)
        g = lattice_gradients(cell + e)
        dot = np.einsum("nd,nd->n", g, f - e)
        per_axis = np.where(e == 1, weight, 1.0 - weight)
        w = np.prod(per_axis, axis=1)
        value += w * dot
        if derivative:
            sign = np.where(e == 1, 1.0, -1.0)
            for a in range(dim):
                others = np.prod(np.delete(per_axis, a, axis=1), axis=1)
                grad[:, a] += sign[a] * slope[:, a] * others * dot + w * g[:, a]
    return (value, grad) if derivative else value


def gradient_noise_bound(gradients: ArrayLike, dim: int) -> float:
    """Bound on ``|n|`` for gradients drawn from `gradients` (rows, first `dim` components used).

    ``min(G_c * d / 2, G_n * sqrt(d) / 2)``, proved in the module notes.
    """
    g = np.asarray(gradients, dtype=np.float64).reshape(-1, dim)
    component = float(np.max(np.abs(g)))
    norm = float(np.max(np.linalg.norm(g, axis=1)))
    return min(component * dim / 2.0, norm * math.sqrt(dim) / 2.0)


class _GradientNoise(Noise):
    """Shared evaluation of the gradient noises; subclasses provide ``_lattice_gradients``."""

    _fade = "quintic"
    _lattice_gradients: Callable[[np.ndarray], np.ndarray]  # integer lattice points (N, d) -> gradients (N, d)

    def _evaluate(self, flat: np.ndarray) -> np.ndarray:
        return gradient_noise(flat, self._lattice_gradients, fade=self._fade)

    def _gradient(self, flat: np.ndarray) -> np.ndarray:
        return gradient_noise(flat, self._lattice_gradients, fade=self._fade, derivative=True)[1]


class PerlinNoise(_GradientNoise):
    """Perlin's gradient noise: improved (2002, default) or classic (1985), in 1 to 3 dimensions.

    Parameters
    ----------
    dim : {1, 2, 3}
        Dimension (default 2, as for every noise kind).
    kind : {"improved", "classic"}
        Improved: quintic fade, the 16 edge gradients of :func:`improved_gradients`, hash
        ``P[P[P[X] + Y] + Z]``; in 1D and 2D it is Perlin's 3D function with the missing coordinates 0.
        Classic: cubic fade, random unit gradients (components ``(random() % 512 - 256) / 256``,
        normalized), hash ``P[P[X] + Y] + Z`` (mod 256) in 3D, ``P[P[X] + Y]`` in 2D, ``P[X]`` in 1D.
    rng : {None, int, numpy.random.Generator}
        None: Perlin's own permutation (:data:`PERLIN_PERMUTATION`), which reproduces his reference
        outputs. Otherwise the permutation is drawn from `rng` (a seed or a Generator); the classic
        kind's gradients are drawn from it too.

    Notes
    -----
    Periodic with period 256 along every axis; zero at every lattice point. :attr:`range` is the
    proved bound of the module notes: improved ±sqrt(3/2) in 3D (the reachable extremes are near ±1.04),
    ±1 in 2D, ±1/2 in 1D; classic ±sqrt(d)/2. The classic noise of Perlin's 1985 code truncates
    ``p + 4096`` to find the cell; here ``floor`` is used, which is the same for ``p > -4096`` and keeps
    negative coordinates valid.
    """

    def __init__(self, *, dim: int = 2, kind: str = "improved", rng: Seed = None) -> None:
        self._kind = check_choice(kind, ("improved", "classic"), name="kind")
        self._dim = check_count(dim, name="dim", minimum=1, maximum=3)
        self._seeded = rng is not None
        # Without rng: Perlin's permutation, and classic gradients from their fixed seed.
        generator = as_generator(CLASSIC_DEFAULT_GRADIENT_SEED if rng is None else rng)
        permutation = generator.permutation(PERLIN_PERIOD) if self._seeded else PERLIN_PERMUTATION
        self._permutation = np.concatenate([permutation, permutation])  # P[k] = p[k mod 256]
        if self._kind == "improved":
            self._fade = "quintic"
            self._table = improved_gradients()
            bound_source = self._table[:, : self.dim]
        else:
            self._fade = "cubic"
            self._table = _classic_gradients(generator, self.dim)
            bound_source = self._table
        bound = gradient_noise_bound(bound_source, self.dim)
        self._range = (-bound, bound)
        self._period = (PERLIN_PERIOD,) * self.dim

    kind = property(lambda self: self._kind, doc="'improved' or 'classic'.")

    def __repr__(self) -> str:
        source = "drawn from rng" if self._seeded else "Perlin's"
        return f"PerlinNoise(dim={self.dim}, kind={self._kind!r}, permutation {source})"

    def _lattice_gradients(self, corners: np.ndarray) -> np.ndarray:
        P = self._permutation
        wrapped = corners & (PERLIN_PERIOD - 1)
        if self._kind == "improved":
            padded = np.zeros((corners.shape[0], 3), dtype=np.int64)
            padded[:, : self.dim] = wrapped
            x, y, z = padded.T
            return self._table[P[P[P[x] + y] + z] & 15][:, : self.dim]
        if self.dim == 1:
            index = P[wrapped[:, 0]]
        elif self.dim == 2:
            index = P[P[wrapped[:, 0]] + wrapped[:, 1]]
        else:
            index = (P[P[wrapped[:, 0]] + wrapped[:, 1]] + wrapped[:, 2]) & (PERLIN_PERIOD - 1)
        return self._table[index]


def _classic_gradients(rng: np.random.Generator, dim: int) -> np.ndarray:
    """Perlin's 1985 gradients: components ``(random() % 512 - 256) / 256``, normalized (not in 1D)."""
    gradients = np.zeros((PERLIN_PERIOD, dim))
    for i in range(PERLIN_PERIOD):
        while True:
            g = (rng.integers(0, 2 * PERLIN_PERIOD, dim) - PERLIN_PERIOD) / PERLIN_PERIOD
            norm = float(np.linalg.norm(g))
            if norm > 0:
                break
        gradients[i] = g if dim == 1 else g / norm
    return gradients


class TableGradientNoise(_GradientNoise):
    """Perlin-style gradient noise whose lattice gradients come from tables (for example stabilized ones).

    Parameters
    ----------
    tables : sequence of d arrays of one shape with d dimensions, or an array of shape (d, n_0, ...)
        ``tables[k][i]`` is component ``k`` of the gradient at lattice point ``i``; the lattice wraps
        with the tables' shape, which is :attr:`period`.
    fade : {"quintic", "cubic"}
        Perlin's 2002 (default) or 1985 fade.

    Notes
    -----
    The value is 0 at every lattice point. :attr:`range` is ``±min(G_c d/2, G_n sqrt(d)/2)`` for the
    gradients actually present (module notes). With each component table uniform in [-1, 1]
    (for example stabilized for uniformity), the bound is ``±sqrt(d)·sqrt(d)/2 = ±d/2`` at worst.
    Use :meth:`from_angles` in 2D to build unit gradients from a single table.
    """

    def __init__(self, tables: Sequence[ArrayLike] | np.ndarray, *, fade: str = "quintic") -> None:
        self._fade = check_choice(fade, tuple(FADES), name="fade")
        if isinstance(tables, np.ndarray):
            tables = list(tables) if tables.ndim >= 2 else [tables]
        try:
            arrays = [check_table_values(t, name=f"tables[{k}]", even=False) for k, t in enumerate(tables)]
        except TypeError as error:
            raise InputError(f"tables must be a sequence of d tables; got {describe(tables)}") from error
        dim = len(arrays)
        if dim not in (1, 2, 3) or any(a.shape != arrays[0].shape or a.ndim != dim for a in arrays):
            shapes = [a.shape for a in arrays]
            raise InputError(
                f"tables must be d tables of one shape with d dimensions (d = 1, 2 or 3); got {dim} "
                f"table(s) of shapes {shapes}"
            )
        self._components = np.stack(arrays, axis=-1).astype(np.float64)  # (n_0, ..., n_{d-1}, d)
        self._components.setflags(write=False)
        self._dim = dim
        self._period = arrays[0].shape
        bound = gradient_noise_bound(self._components, dim)
        self._range = (-bound, bound)

    @classmethod
    def from_angles(
        cls, table: TableLike, *, bounds: tuple[float, float] | None = None, fade: str = "quintic"
    ) -> TableGradientNoise:
        """2D gradient noise with unit gradients at angles ``2π (T - lo) / (hi - lo)`` from one 2D table.

        `table` is an array or a table with bounds (as :class:`TableNoise` takes); `bounds` default to
        the declared ones, else (-1, 1). A table uniform in its bounds gives gradient directions
        uniform on the circle.
        """
        table, (lo, hi) = table_and_bounds(table, bounds, even=False)
        if table.ndim != 2:
            raise InputError(f"table must have 2 dimensions for 2D gradients; got shape {table.shape}")
        check_within_bounds(table, (lo, hi))
        angle = 2.0 * np.pi * (table - lo) / (hi - lo)
        return cls([np.cos(angle), np.sin(angle)], fade=fade)

    gradients = property(lambda self: self._components, doc="Lattice gradients, shape (n_0, ..., d).")

    def __repr__(self) -> str:
        return f"TableGradientNoise(tables of shape {self.period}, fade={self._fade!r})"

    def _lattice_gradients(self, corners: np.ndarray) -> np.ndarray:
        index = tuple((corners[:, k] % n) for k, n in enumerate(self.period))
        return self._components[index]
