"""Static condensation of massless DOFs (Guyan reduction on those DOFs only, exact for them).

With the DOFs split into the kept set ``a`` and the massless set ``b`` (rows of M that vanish,
max_j |M_bj| ≤ ``MASSLESS_TOL`` · max_i |M_ii|), the equations of motion of ``b`` carry no
inertia, ``K_ba u_a + K_bb u_b = 0``, so ``u_b`` follows ``u_a`` statically:

    u_b = −K_bb⁻¹ K_ba u_a = R u_a,                        T = [I; R]       (n, n_a)
    K_c = Tᵀ K T = K_aa − K_ab K_bb⁻¹ K_ba,   M_c = Tᵀ M T (= M_aa when M_b· = 0)

The pencil (K_c, M_c) has exactly the finite eigenvalues of (K, M): an eigenpair of (K, M)
with a finite λ satisfies the b rows without inertia, so u_b = R u_a and λ is an eigenvalue
of (K_c, M_c); conversely T φ_c is an eigenvector of (K, M). The massless DOFs only add
infinite eigenvalues, which is why a Sturm count on (K_c, M_c) counts the finite spectrum
of (K, M) (Sylvester's law applied to K_c − σM_c, the Schur complement of K_bb in K − σM).
K_bb is factorised once; the recovery reuses it. The eigen-solutions of such pencils are in
:mod:`cmsgen.analysis.condensed_eigen`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from cmsgen.errors import ModelError, SolverError
from cmsgen.fe.model import DOF_NAMES, FEModel

__all__ = ["MASSLESS_TOL", "Condensation", "component_massless", "describe_massless",
           "massless_condensation", "massless_dofs"]

#: A DOF is massless when every entry of its row of M is at most this fraction of max |M_ii|.
MASSLESS_TOL = 1e-12


def massless_dofs(mass: sp.spmatrix | np.ndarray, tol: float = MASSLESS_TOL) -> np.ndarray:
    """Indices (sorted) of the rows of M (n, n) with max_j |M_ij| ≤ tol · max_i |M_ii|.

    Examples
    --------
    >>> massless_dofs(np.diag([2.0, 0.0, 1e-14, 1.0])).tolist()
    [1, 2]
    """
    m = sp.csr_matrix(mass, dtype=float)
    scale = float(np.abs(m.diagonal()).max(initial=0.0))
    row_max = np.zeros(m.shape[0])
    if m.nnz:
        np.maximum.at(row_max, np.repeat(np.arange(m.shape[0]), np.diff(m.indptr)),
                      np.abs(m.data))
    return np.flatnonzero(row_max <= tol * scale)


@dataclass(frozen=True, eq=False)
class Condensation:
    """The massless DOFs of (K, M) condensed out (module docstring).

    Attributes
    ----------
    kept, dropped : ndarray of int
        The DOFs a (kept, ascending) and b (condensed, ascending) of the original order.
    stiffness, mass : csr (n_a, n_a)
        K_c and M_c.
    n : int
        Order of the original pencil.
    n_null : int
        Directions of the massless DOFs with neither mass nor stiffness (null space of K_bb,
        hence of the pencil), dropped (see :func:`_null_regularised`).
    """

    kept: np.ndarray
    dropped: np.ndarray
    stiffness: sp.csr_matrix
    mass: sp.csr_matrix
    n: int
    _solve: Callable[[np.ndarray], np.ndarray]
    _k_ba: sp.csr_matrix
    n_null: int = 0

    def recovery(self, u_kept: np.ndarray) -> np.ndarray:
        """u_b = −K_bb⁻¹ K_ba u_a for u_a (n_a,) or (n_a, k), from the one factorisation."""
        u = np.asarray(u_kept, dtype=float)
        if self.dropped.size == 0:
            return np.zeros((0, *u.shape[1:]))
        rhs = self._k_ba @ u
        return -np.asarray(self._solve(rhs)).reshape(rhs.shape)

    def expand(self, u_kept: np.ndarray) -> np.ndarray:
        """T u_a (n,) or (n, k): the kept values and the recovered massless ones."""
        u = np.asarray(u_kept, dtype=float)
        out = np.zeros((self.n, *u.shape[1:]))
        out[self.kept] = u
        out[self.dropped] = self.recovery(u)
        return out


def massless_condensation(stiffness: sp.spmatrix | np.ndarray, mass: sp.spmatrix | np.ndarray,
                          keep: np.ndarray | None = None, tol: float = MASSLESS_TOL,
                          name: str = "K") -> Condensation:
    """Condense the massless DOFs of (K, M) (n, n), except those listed in ``keep``.

    Parameters
    ----------
    stiffness, mass : sparse or dense (n, n)
        Symmetric K and M.
    keep : array of int, optional
        DOFs never condensed (interface DOFs), massless or not.
    tol : float
        Massless threshold (:func:`massless_dofs`).
    name : str
        What K is, for the message when K_bb is singular.

    Raises
    ------
    ModelError
        K not positive semi-definite on the massless DOFs, or K_bb singular on a massless set
        larger than ``NULL_LIMIT`` (a singular K_bb of a smaller set is resolved: its null
        directions carry neither mass nor stiffness and are dropped, ``n_null``).

    Examples
    --------
    Two springs k = 1 in series, the middle DOF massless, the end mass 1: the series
    spring 1/2 remains, and the middle DOF moves half as much as the end.

    >>> k = np.array([[2.0, -1.0], [-1.0, 1.0]]); m = np.diag([0.0, 1.0])
    >>> c = massless_condensation(k, m)
    >>> c.dropped.tolist(), c.stiffness.toarray().tolist(), c.expand(np.array([1.0])).tolist()
    ([0], [[0.5]], [0.5, 1.0])
    """
    from cmsgen.modes.factor import factorise  # cmsgen.modes imports this module

    k = sp.csr_matrix(stiffness, dtype=float)
    m = sp.csr_matrix(mass, dtype=float)
    n = k.shape[0]
    b = massless_dofs(m, tol)
    if keep is not None and b.size:
        b = np.setdiff1d(b, np.asarray(keep, dtype=np.int64))
    a = np.setdiff1d(np.arange(n), b)
    if b.size == 0:
        return Condensation(a, b, k, m, n, lambda x: x, sp.csr_matrix((0, n)))
    k_bb = k[b][:, b]
    k_ba = k[b][:, a].tocsr()
    n_null = 0
    try:
        solve = factorise(k_bb, f"{name} of the massless DOFs")
    except SolverError as exc:
        solve, n_null = _null_regularised(k_bb, f"{exc}")
    cols = np.unique(k_ba.indices)              # kept DOFs coupled to massless ones
    x = np.asarray(solve(k_ba[:, cols].toarray())).reshape(b.size, cols.size)
    k_c = k[a][:, a].tolil()
    k_c[np.ix_(cols, cols)] = k_c[np.ix_(cols, cols)].toarray() - k_ba[:, cols].T @ x
    m_c = m[a][:, a]
    m_b = m[b]
    if m_b.nnz:                                 # round-off mass below the threshold: Guyan
        t = sp.lil_matrix((n, a.size))
        t[a, np.arange(a.size)] = 1.0
        t[np.ix_(b, cols)] = -x
        t = t.tocsr()
        m_c = (t.T @ m @ t).tocsr()
    k_c = sp.csr_matrix(k_c)
    return Condensation(a, b, (0.5 * (k_c + k_c.T)).tocsr(), (0.5 * (m_c + m_c.T)).tocsr(), n,
                        solve, k_ba, n_null)


#: Largest massless set whose singular K_bb is resolved densely (null space by eigh).
NULL_LIMIT = 6000


def _null_regularised(k_bb: sp.csr_matrix, why: str
                      ) -> tuple[Callable[[np.ndarray], np.ndarray], int]:
    """Solver of K_bb on the complement of its null space Z, and dim Z.

    A vector z with K_bb z = 0 is a motion of massless DOFs only without strain energy; K
    positive semi-definite then gives K [0; z] = 0 as well: a direction in which the pencil
    is 0 − λ·0 for every λ (e.g. the spin of a straight lumped-mass beam about its own axis).
    It carries no eigenvalue and no load (K_ba u_a ⟂ Z), so it is dropped: the recovery
    solves (K_bb + s Z Zᵀ) u_b = −K_ba u_a, whose solution is the one orthogonal to Z.
    """
    import scipy.linalg as sla

    nb = k_bb.shape[0]
    if nb > NULL_LIMIT:
        raise ModelError(f"{why}: a massless DOF without stiffness has no defined motion "
                         "(give it mass or remove it)")
    kd = k_bb.toarray()
    kd = 0.5 * (kd + kd.T)
    lam, vec = np.linalg.eigh(kd)
    scale = max(float(np.abs(lam).max(initial=0.0)), 1e-300)
    null = np.abs(lam) <= 1e-10 * scale
    if np.any(lam < -1e-10 * scale):
        raise ModelError(f"{why}: K is not positive semi-definite on its massless DOFs")
    z = vec[:, null]
    factor = sla.cho_factor(kd + scale * (z @ z.T))

    def solve(rhs: np.ndarray) -> np.ndarray:
        return sla.cho_solve(factor, np.asarray(rhs, dtype=float))

    return solve, int(z.shape[1])


def component_massless(fe: FEModel) -> np.ndarray:
    """The massless DOFs (layout rows, sorted) of a component that every analysis condenses.

    Absent DOFs are not counted.

    Examples
    --------
    >>> fe = FEModel(sp.identity(6, format="csr"), sp.diags([1.0] * 3 + [0.0] * 3),
    ...              np.array([4]), np.zeros((1, 3)))
    >>> [f"{fe.node_ids[i // 6]}:{DOF_NAMES[i % 6]}" for i in component_massless(fe)]
    ['4:rx', '4:ry', '4:rz']
    """
    present = np.flatnonzero(~fe.absent)
    return present[massless_dofs(fe.mass[present][:, present])]


def describe_massless(fe: FEModel, limit: int = 6) -> str:
    """One line naming the massless DOFs of ``fe`` (count, by DOF name, the first few).

    Examples
    --------
    >>> fe = FEModel(sp.identity(12, format="csr"), sp.diags(([1.0] * 3 + [0.0] * 3) * 2),
    ...              np.array([4, 5]), np.zeros((2, 3)))
    >>> describe_massless(fe, limit=2)
    '6 massless DOF(s) condensed statically (rx 2, ry 2, rz 2): 4:rx, 4:ry, …'
    """
    rows = component_massless(fe)
    if rows.size == 0:
        return "no massless DOF"
    names = [DOF_NAMES[i % 6] for i in rows]
    by = ", ".join(f"{d} {names.count(d)}" for d in DOF_NAMES if d in names)
    first = ", ".join(f"{fe.node_ids[i // 6]}:{DOF_NAMES[i % 6]}" for i in rows[:limit])
    more = ", …" if rows.size > limit else ""
    return f"{rows.size} massless DOF(s) condensed statically ({by}): {first}{more}"
