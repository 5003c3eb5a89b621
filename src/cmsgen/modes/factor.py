"""One sparse factorisation of a symmetric matrix, reused for many right-hand sides.

``solve(B) = A⁻¹ B`` for ``B`` (n,) or (n, k) from a single factorisation of ``A``, as used for
the multiple algebraic equation II-5 and for the shift-invert eigen-solve: CHOLMOD's
``A = L Lᵀ`` or a SuperLU LU in symmetric mode (minimum-degree ordering on Aᵀ + A, diagonal
pivots), chosen by :func:`cmsgen.fe.solvers.choose`. A matrix that is not positive definite
cannot have a Cholesky factor: SuperLU factorises it, with a warning (or an error when CHOLMOD
was asked for by name).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from cmsgen.errors import SolverError
from cmsgen.fe import solvers

__all__ = ["Solver", "factorise"]

Solver = Callable[[np.ndarray], np.ndarray]


def _superlu(a: sp.csc_matrix, name: str, definite: bool) -> Solver:
    try:
        lu = (spla.splu(a, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                        options={"SymmetricMode": True}) if definite else spla.splu(a))
    except RuntimeError as exc:
        raise SolverError(f"{name} ({a.shape[0]} DOFs) is singular: {exc}") from None
    scale = abs(lu.U.diagonal())
    if definite and (not np.all(np.isfinite(scale)) or scale.min() <= 1e-14 * scale.max()):
        raise SolverError(f"{name} ({a.shape[0]} DOFs) is singular or nearly so "
                          "(a mechanism or an unconstrained rigid-body motion)")

    def solve(b: np.ndarray) -> np.ndarray:
        return lu.solve(np.asarray(b, dtype=float))

    return solve


def factorise(a: sp.spmatrix, name: str = "K", *, solver: str | None = None,
              definite: bool = True) -> Solver:
    """Factorise the sparse symmetric ``a`` (n, n) once; return ``B ↦ a⁻¹ B``.

    ``solver`` is ``"auto"``, ``"cholmod"`` or ``"superlu"`` (default: ``$CMSGEN_SOLVER``, else
    auto; :mod:`cmsgen.fe.solvers`). ``definite``: ``a`` must be positive definite (a near-zero
    pivot is an error, SuperLU keeps to the diagonal); False where an indefinite ``a`` is a
    result to report later (the shift-invert of :func:`cmsgen.analysis.eigen.eigensolve`, whose
    Sturm count finds negative eigenvalues): SuperLU then pivots by rows, and only a failed
    factorisation is an error. Raises :class:`~cmsgen.errors.SolverError` if ``a`` is singular,
    or not positive definite when ``solver = "cholmod"``; :class:`~cmsgen.errors.InputError`
    if the solver asked for is not installed.

    Examples
    --------
    >>> solve = factorise(sp.csc_matrix(np.array([[2.0, 1.0], [1.0, 3.0]])))
    >>> np.round(solve(np.array([[3.0, 1.0], [4.0, 2.0]])), 12)
    array([[1. , 0.2],
           [1. , 0.6]])
    """
    a = sp.csc_matrix(a, dtype=float)
    n = a.shape[0]
    if n == 0:
        return lambda b: np.zeros_like(np.asarray(b, dtype=float))
    asked = solvers.requested(solver)
    if solvers.choose(n, asked) == "superlu":
        return _superlu(a, name, definite)
    factor = solvers.cholmod_factor(a, name, definite)
    if factor is not None:
        return lambda b: factor(np.asarray(b, dtype=float))
    if asked == "cholmod":
        raise SolverError(f"{name} ({n} DOFs) is not positive definite: CHOLMOD (solver = "
                          "cholmod) cannot factorise it; solver = auto or superlu can")
    solvers.warn_once(f"not-pd:{name}", f"{name} ({n} DOFs) is not positive definite, so "
                      "CHOLMOD cannot factorise it: SuperLU does")
    return _superlu(a, name, definite)
