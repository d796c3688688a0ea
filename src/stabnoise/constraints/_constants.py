"""The constraints' constants: the noise they hold for, tolerances of the projection, the penalty."""

#: The B-spline order of the noise the point constraints hold for (TableNoise's default, the paper's).
NOISE_ORDER = 2
#: A constraint holds when its residual is at most this share of the bounds' width. The projection
#: reaches rounding error (about 1e-15); anything above this means the equations cannot all hold.
HOLD_TOLERANCE = 1e-10
#: Up to this many equations the projection factors their Gram matrix densely (an eigendecomposition,
#: which also solves consistent systems with redundant equations); beyond it, a sparse LU.
DENSE_EQUATIONS = 2048
#: The binomial smoothing S of the projection's high-pass filter K = I - S, per axis.
HIGH_PASS_TAPS = (1 / 16, 4 / 16, 6 / 16, 4 / 16, 1 / 16)
#: Rounds of the projection that hold values which left the bounds at the bound and correct again.
PROJECTION_ROUNDS = 50
#: Most Dykstra iterations of the projection onto the equations within the bounds (when the plain
#: least-norm correction leaves the bounds).
DYKSTRA_ITERATIONS = 2000
#: Dykstra stops at this residual (per width): the last least-norm correction is then too small to move
#: more than a few values out of the bounds (about 50 iterations for 160 points on a 128² table).
DYKSTRA_TOLERANCE = 1e-6
#: Weight of the squared residuals (per width²) the optimizers add to the objective: it keeps their
#: iterates near the constraints, whose exact projection is what the run records.
PENALTY = 1e4

AXES = ("x", "y", "z")
