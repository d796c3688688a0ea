"""Least-norm solutions of one sparse system of equations, factored once."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .._validation import InputError
from ._constants import DENSE_EQUATIONS

if TYPE_CHECKING:
    from scipy.sparse import csr_matrix

__all__ = ["LeastNorm"]


class LeastNorm:
    """Least-norm solutions ``Aᵀ (A Aᵀ)⁺ r`` of ``A c = r`` for one sparse matrix, factored once.

    Small systems use an eigendecomposition of the Gram matrix (a pseudo-inverse: redundant but
    consistent equations are fine); large ones a sparse LU. :meth:`solve` can also hold some
    variables (columns) fixed, by a rank update of the Gram matrix.
    """

    def __init__(self, matrix: csr_matrix) -> None:
        import scipy.sparse.linalg

        self.matrix, self.transposed = matrix, matrix.T.tocsr()
        gram = (matrix @ matrix.T).tocsc()
        self.gram, self.lu, self.dense = gram, None, None
        if gram.shape[0] <= DENSE_EQUATIONS:
            self.dense = matrix.toarray()  # m x (values the equations touch): small, and fast to slice
            self.dense_gram = gram.toarray()
            eigenvalues, vectors = np.linalg.eigh(self.dense_gram)
            keep = eigenvalues > eigenvalues.max(initial=0.0) * 1e-12
            self.vectors, self.inverse = vectors[:, keep], 1.0 / eigenvalues[keep]
        else:
            try:
                self.lu = scipy.sparse.linalg.splu(gram)
            except RuntimeError:
                raise InputError(
                    f"the {gram.shape[0]} constraint equations are linearly dependent; with more than "
                    f"{DENSE_EQUATIONS} of them each must be independent (remove repeated points)"
                ) from None

    def solve(self, residual: np.ndarray, held: np.ndarray | None = None) -> np.ndarray:
        """The least-norm correction ``c`` with ``A c = r`` (and ``c = 0`` on the `held` columns)."""
        if held is not None:
            return self._solve_held(residual, held)
        if self.lu is not None:
            return self.transposed @ self.lu.solve(residual)
        # without an LU the dense factors are set, which the type checker cannot follow
        return self.dense.T @ (self.vectors @ (self.inverse * (self.vectors.T @ residual)))  # type: ignore[union-attr]

    def _solve_held(self, residual: np.ndarray, held: np.ndarray) -> np.ndarray:
        import scipy.sparse.linalg

        if self.dense is not None:
            removed = self.dense[:, held]
            gram = self.dense_gram - removed @ removed.T
            try:
                y = np.linalg.solve(gram, residual)
            except np.linalg.LinAlgError:  # an equation whose values are all held: least squares
                y = np.linalg.lstsq(gram, residual, rcond=None)[0]
            correction = self.dense.T @ y
        else:
            removed = self.matrix.tocsc()[:, np.flatnonzero(held)]
            y = scipy.sparse.linalg.spsolve((self.gram - removed @ removed.T).tocsc(), residual)
            correction = self.transposed @ y
        correction[held] = 0.0
        return correction
