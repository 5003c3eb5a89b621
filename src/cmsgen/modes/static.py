"""Static modes: redundant-constraint (II-6/II-7) and constraint modes (II-9 … II-12).

With the DOFs split into the free set ``f`` (solved for), the imposed set ``j`` (a unit
displacement at each in turn) and the fixed rest, equation II-5 gives

    Ψ_f = −K_ff⁻¹ K_fj,   Ψ_j = I_jj,   Ψ_rest = 0                  (II-7, II-10, II-12)

R imposed with f = I (S, B fixed) gives the redundant-constraint modes; C imposed with
f = I (B fixed) the constraint modes; C imposed with f = I − H the constraint modes with
imaginary constraints. One factorisation of K_ff serves all columns.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from cmsgen.modes.factor import Solver, factorise

__all__ = ["static_modes"]


def static_modes(stiffness: sp.spmatrix, free: np.ndarray, imposed: np.ndarray,
                 solve: Solver | None = None) -> np.ndarray:
    """Static modes Ψ (n, j) of ``stiffness`` (n, n) for unit displacements at ``imposed``.

    Parameters
    ----------
    stiffness : sparse matrix, shape (n, n)
        Stiffness in the local (joint-frame) layout.
    free, imposed : ndarray of int
        DOFs solved for and DOFs displaced in turn; all others are held at zero.
    solve : callable, optional
        A factorisation of ``K[free][:, free]`` (:func:`~cmsgen.modes.factor.factorise`),
        made here if not given.

    Examples
    --------
    >>> k = sp.csr_matrix(np.array([[2.0, -1, 0], [-1, 2, -1], [0, -1, 1]]))
    >>> static_modes(k, np.array([1, 2]), np.array([0]))[:, 0].tolist()  # rigid shift
    [1.0, 1.0, 1.0]
    """
    k = sp.csr_matrix(stiffness)
    free = np.asarray(free, dtype=np.int64)
    imposed = np.asarray(imposed, dtype=np.int64)
    psi = np.zeros((k.shape[0], imposed.size))
    psi[imposed, np.arange(imposed.size)] = 1.0
    if imposed.size == 0 or free.size == 0:
        return psi
    if solve is None:
        solve = factorise(k[free][:, free], "K_ii")
    rhs = k[free][:, imposed].toarray()
    psi[free] = -solve(rhs).reshape(free.size, imposed.size)
    return psi
