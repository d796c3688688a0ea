"""Constraints on a stabilized table: pinned lattice values, and noise values and gradients at points.

A table's quadratic B-spline noise (:class:`stabnoise.TableNoise`, order 2) is linear in the table:

.. math:: n(p) = \\sum_i T[i \\bmod n] \\prod_k B(p_k - i_k), \\qquad
          \\partial_k n(p) = \\sum_i T[i \\bmod n]\\, B'(p_k - i_k) \\prod_{l \\ne k} B(p_l - i_l),

so a noise value ``n(p_j) = v_j`` is one linear equation in the ``3^d`` table values around ``p_j``, and
a gradient ``∇n(p_j) = g_j`` is ``d`` more. A pinned lattice value ``T[i] = v`` fixes one variable.
:class:`Constraints` holds what the user sets (checked for NaN and shape); :meth:`Constraints.system`
checks it against a table's shape and bounds and builds the :class:`ConstraintSystem`: the sparse
equations ``A x = b`` over the free (not pinned) values, the least-norm projection onto them within the
bounds, the residuals, and the pieces the stabilizer's methods use (the quantiles the pins leave to the
rank map, a penalty and its derivatives).

Every refusal is one line naming the constraint: its number (or the label it was given, such as a
line of a CSV file) and its coordinates.
"""

from ._constants import AXES
from ._constraints import Constraints
from ._system import ConstraintSystem, constraint_report

__all__ = ["AXES", "Constraints", "ConstraintSystem", "constraint_report"]
