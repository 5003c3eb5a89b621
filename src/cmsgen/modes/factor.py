"""One sparse factorisation of a symmetric matrix, reused for many right-hand sides.

``solve(B) = A⁻¹ B`` for ``B`` (n,) or (n, k) from a single sparse LU of ``A`` (scipy
SuperLU in symmetric mode: minimum-degree ordering on Aᵀ + A, diagonal pivots), as used
for the multiple algebraic equation II-5 and for the shift-invert eigen-solve.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from cmsgen.errors import SolverError

__all__ = ["Solver", "factorise"]

Solver = Callable[[np.ndarray], np.ndarray]


def factorise(a: sp.spmatrix, name: str = "K") -> Solver:
    """Factorise the sparse symmetric ``a`` (n, n) once; return ``B ↦ a⁻¹ B``.

    Raises :class:`~cmsgen.errors.SolverError` if ``a`` is singular.

    Examples
    --------
    >>> solve = factorise(sp.csc_matrix(np.array([[2.0, 1.0], [1.0, 3.0]])))
    >>> np.round(solve(np.array([[3.0, 1.0], [4.0, 2.0]])), 12)
    array([[1. , 0.2],
           [1. , 0.6]])
    """
    a = sp.csc_matrix(a, dtype=float)
    if a.shape[0] == 0:
        return lambda b: np.zeros_like(np.asarray(b, dtype=float))
    try:
        lu = spla.splu(a, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                       options={"SymmetricMode": True})
    except RuntimeError as exc:
        raise SolverError(f"{name} ({a.shape[0]} DOFs) is singular: {exc}") from None
    scale = abs(lu.U.diagonal())
    if not np.all(np.isfinite(scale)) or scale.min() <= 1e-14 * scale.max():
        raise SolverError(f"{name} ({a.shape[0]} DOFs) is singular or nearly so "
                          "(a mechanism or an unconstrained rigid-body motion)")

    def solve(b: np.ndarray) -> np.ndarray:
        return lu.solve(np.asarray(b, dtype=float))

    return solve
