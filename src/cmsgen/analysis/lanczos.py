"""Shift-invert Lanczos about a shift σ, with deflation of the pairs already found.

ARPACK (:func:`scipy.sparse.linalg.eigsh`) on ``(K − σM)⁻¹ M``, factorised once (CHOLMOD or
SuperLU: :mod:`cmsgen.modes.factor`) and reused by every run about σ; a fixed pseudo-random
start vector, so that the same input gives the same output. A run deflated of pairs Φ_f found
already uses ``P (K − σM)⁻¹ M``, ``P = I − Φ_f Φ_fᵀ M``, and returns the next pairs: the
copies of a many-fold root ARPACK dropped, which the Sturm count of
:func:`cmsgen.analysis.eigen.eigensolve` says are missing.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from cmsgen.analysis.sturm import sturm_count
from cmsgen.errors import SolverError
from cmsgen.modes.factor import factorise

__all__ = ["lanczos", "lowest_pair", "merged", "shift_solver"]

#: Seed of the fixed Lanczos start vector.
_V0_SEED = 20240611


def shift_solver(k: sp.csc_matrix, m: sp.csc_matrix, sigma: float,
                 solver: str | None = None) -> spla.LinearOperator:
    """``b ↦ (K − σM)⁻¹ b`` (N, N), factorised once for every Lanczos run about σ.

    Examples
    --------
    >>> k, m = sp.diags([0.0, 1.0, 4.0]).tocsc(), sp.identity(3, format="csc")
    >>> shift_solver(k, m, -1.0).matvec(np.ones(3)).round(3).tolist()
    [1.0, 0.5, 0.2]
    """
    a = (k - sigma * m).tocsc()
    try:    # K − σM is positive definite (σ < 0, K semi-definite): a symmetric factorisation
        solve = factorise(a, "K - sigma M", solver=solver)
    except SolverError:     # K indefinite (the Sturm count reports it): any LU that works
        solve = factorise(a, "K - sigma M", solver=solver, definite=False)
    return spla.LinearOperator(k.shape, matvec=solve, dtype=float)


def lanczos(k: sp.csc_matrix, m: sp.csc_matrix, n: int, sigma: float,
            op: spla.LinearOperator, found: np.ndarray | None = None
            ) -> tuple[np.ndarray, np.ndarray]:
    """The ``n`` eigenpairs nearest σ that are not in ``found`` (N, f), M-orthonormal.

    With ``found``, the operator is P (K − σM)⁻¹ M, P = I − Φ_f Φ_fᵀ M: the pairs found are
    sent to the null space of the operator, so ARPACK returns the next ones, copies of a
    repeated root that it dropped included. P commutes with (K − σM)⁻¹ M (Φ_f are its
    eigenvectors) and is M-self-adjoint, so the operator stays M-symmetric.

    Examples
    --------
    A triple root at 1 beside 4 … 9; deflated of the pairs found, the run returns the others:

    >>> k = sp.diags([1.0, 1.0, 1.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]).tocsc()
    >>> m = sp.identity(9, format="csc")
    >>> op = shift_solver(k, m, -1.0)
    >>> lam, vec = lanczos(k, m, 2, -1.0, op)
    >>> more, _ = lanczos(k, m, 2, -1.0, op, found=vec)
    >>> lam.round(9).tolist(), more.round(9).tolist()
    ([1.0, 1.0], [1.0, 4.0])
    """
    size = k.shape[0]
    v0 = np.random.default_rng(_V0_SEED).uniform(0.5, 1.5, size)   # deterministic start
    if found is not None and found.shape[1]:
        phi, mf, solve = found, (m @ found).T, op.matvec              # mf: (f, N)

        def deflated(b: np.ndarray) -> np.ndarray:
            x = solve(b)
            return x - phi @ (mf @ x)

        op = spla.LinearOperator(k.shape, matvec=deflated, dtype=float)
        v0 = v0 - phi @ (mf @ v0)
    ncv = min(size - 1, max(2 * n + 1, n + 40))
    lam, vec = spla.eigsh(k, k=n, M=m, sigma=sigma, which="LM", OPinv=op, ncv=ncv, v0=v0,
                          tol=1e-13, maxiter=max(1000, 20 * n))
    order = np.argsort(lam)
    return lam[order], vec[:, order]


def merged(lam: np.ndarray, vec: np.ndarray, more: tuple[np.ndarray, np.ndarray]
           ) -> tuple[np.ndarray, np.ndarray]:
    """Two sets of eigenpairs (f,), (N, f) and (g,), (N, g) as one, ascending.

    Examples
    --------
    >>> lam, vec = merged(np.array([2.0]), np.eye(2)[:, :1], (np.array([1.0]), np.eye(2)[:, 1:]))
    >>> lam.tolist(), vec.tolist()
    ([1.0, 2.0], [[0.0, 1.0], [1.0, 0.0]])
    """
    lam, vec = np.concatenate([lam, more[0]]), np.hstack([vec, more[1]])
    order = np.argsort(lam, kind="stable")
    return lam[order], vec[:, order]


def lowest_pair(k: sp.csc_matrix, m: sp.csc_matrix, below: float, solver: str | None
                ) -> tuple[float, np.ndarray | None]:
    """The lowest eigenpair when some eigenvalue lies below ``below`` < 0: a shift σ with no
    eigenvalue under it (Sturm counts, decades down), then the eigenvalue nearest σ; −∞ and
    None when none is found (no such σ down to 1e40 ``below``, or N ≤ 2).

    Examples
    --------
    >>> k = sp.diags([-3.0, 1.0, 2.0, 5.0]).tocsc()
    >>> lam, vec = lowest_pair(k, sp.identity(4, format="csc"), -1e-6, None)
    >>> round(lam, 9), np.abs(vec).round(9).tolist()
    (-3.0, [1.0, 0.0, 0.0, 0.0])
    """
    sigma = 2.0 * below
    for _ in range(40):
        if sturm_count(k, m, sigma) == 0:
            break
        sigma *= 10.0
    else:
        return -np.inf, None
    if k.shape[0] <= 2:
        return -np.inf, None
    lam, vec = lanczos(k, m, 1, sigma, shift_solver(k, m, sigma, solver))
    return float(lam[0]), vec[:, 0]
