"""Inertia invariants of a flexible component, computed once from M^FEM, nodes and modes.

The nodal velocities of a body (translations and rotations, body-frame components) are
(thesis eqs. III-6, III-10, III-17, III-18 with ``x_i = Φ η``)

    V = Φ_r(x + u) v̂ + Φ η̇ = (Φ_r + A(η) P) v̂ + Φ η̇,   v̂ = [v_O; ω],  P v̂ = ω,

where ``Φ_r(x+u)`` are the rigid-body modes about the deformed nodes and
``A(η) = Σ_j η_j A_j`` (6n, 3) carries the ``ω × u`` term: node rows ``−[u_kj×]`` in
translation, zero in rotation.  With the consistent mass matrix the kinetic energy
``T = ½ Vᵀ M V`` is (eqs. IV-20…IV-29, V-65…V-67 in this general nonlinear form)

    T = ½ v̂ᵀ M_rr v̂ + v̂ᵀ S(η) ω + ½ ωᵀ N(η) ω + v̂ᵀ M_rf η̇ + ωᵀ H(η) η̇ + ½ η̇ᵀ M_ff η̇

    M_rr = Φ_rᵀ M Φ_r (6, 6)        M_rf = Φ_rᵀ M Φ (6, m)        M_ff = Φᵀ M Φ (m, m)
    S(η) = Σ_j η_j Φ_rᵀ M A_j  (6, 3, m)
    H(η) = Σ_j η_j A_jᵀ M Φ    (3, m, m)
    N(η) = Σ_jl η_j η_l A_jᵀ M A_l  (3m, 3m)

and ``V = ½ ηᵀ K_ff η`` with ``K_ff = Φᵀ K Φ`` (eq. IV-20).  All are computed with sparse
products and vectorised numpy; nothing here depends on the symbolic code, whose size
therefore does not grow with the FE mesh.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from cmsgen.fe.rigid import rigid_body_modes, skew
from cmsgen.validation import check_shape

__all__ = ["Invariants", "compute_invariants", "omega_cross_modes", "structural_zeros"]


@dataclass(frozen=True, eq=False)
class Invariants:
    """Inertia and stiffness invariants of one body (see the module docstring).

    Examples
    --------
    >>> inv = compute_invariants(sp.identity(6, format="csr"), sp.csr_matrix((6, 6)),
    ...                          np.zeros((1, 3)), np.zeros((6, 0)))
    >>> inv.mass, inv.n_modes
    (1.0, 0)
    """

    mass_rr: np.ndarray        # (6, 6)
    coupling: np.ndarray       # (6, m)
    modal_mass: np.ndarray     # (m, m)
    modal_stiffness: np.ndarray  # (m, m)
    s1: np.ndarray             # (6, 3, m)
    h1: np.ndarray             # (3, m, m)
    n2: np.ndarray             # (3m, 3m)

    @property
    def n_modes(self) -> int:
        """Number of modal coordinates m."""
        return int(self.coupling.shape[1])

    @property
    def mass(self) -> float:
        """Total mass (trace of the translational block / 3)."""
        return float(np.trace(self.mass_rr[:3, :3]) / 3.0)


def omega_cross_modes(coords: np.ndarray, modes: np.ndarray) -> np.ndarray:
    """Matrix G = [A_1 … A_m] (6n, 3m) of the ω × u term: ``A(η) ω = G (η ⊗ ω)``.

    Node k's translation rows of ``A_j`` are ``−[u_kj×]`` (u_kj: mode j's translation at
    node k); rotation rows are zero.

    Examples
    --------
    >>> g = omega_cross_modes(np.zeros((1, 3)), np.eye(6)[:, :1])   # mode: ux = 1
    >>> g[:3, :] @ [0.0, 0.0, 1.0]                                   # ez × ex = ey
    array([0., 1., 0.])
    """
    n = coords.shape[0]
    m = modes.shape[1]
    u = modes.reshape(n, 6, m)[:, :3, :]                 # (n, 3, m)
    sk = -skew(np.transpose(u, (0, 2, 1)))               # (n, m, 3, 3)
    g = np.zeros((n, 6, m, 3))
    g[:, :3, :, :] = np.transpose(sk, (0, 2, 1, 3))
    return g.reshape(6 * n, 3 * m)


def structural_zeros(a: np.ndarray, tol: float = 1e-12) -> np.ndarray:
    """``a`` (m, m), symmetric, with the off-diagonal round-off of an orthogonal basis made
    exact zeros: a_ij = 0 where |a_ij| ≤ tol √|a_ii a_jj| (i ≠ j).

    Mass-normalised normal modes give Φᵀ M Φ = I up to round-off (≈ 1e-16); with exact
    zeros the generated code keeps such blocks diagonal (fewer nonzeros in M(q)). (Φᵀ K Φ is
    left alone: its round-off, ≈ ε ‖K‖, is far above ε of its small diagonal entries.)
    The change is below ``tol`` of the energy of the two coordinates
    (|a_ij x_i x_j| ≤ tol (a_ii x_i² + a_jj x_j²) / 2), and coupled bases (constraint
    modes) keep their entries.

    Examples
    --------
    >>> structural_zeros(np.array([[1.0, 3e-17], [3e-17, 4.0]])).tolist()
    [[1.0, 0.0], [0.0, 4.0]]
    >>> structural_zeros(np.array([[1.0, 0.2], [0.2, 4.0]])).tolist()
    [[1.0, 0.2], [0.2, 4.0]]
    """
    a = np.array(a, dtype=float)
    d = np.sqrt(np.abs(np.diag(a)))
    small = np.abs(a) <= tol * np.outer(d, d)
    np.fill_diagonal(small, False)
    a[small] = 0.0
    return a


def compute_invariants(mass_matrix: sp.spmatrix, stiffness: sp.spmatrix, coords: np.ndarray,
                       modes: np.ndarray) -> Invariants:
    """Invariants (M_rr, M_rf, M_ff, K_ff, S, H, N) of a body, frame origin at coords = 0.

    Parameters
    ----------
    mass_matrix, stiffness : sparse (6n, 6n)
        Consistent FE matrices in the body frame.
    coords : (n, 3)
        Node coordinates relative to the frame origin.
    modes : (6n, m)
        Mode set Φ.

    Examples
    --------
    >>> M = sp.diags([2.0] * 3 + [0.0] * 3, format="csr")
    >>> inv = compute_invariants(M, M * 0, np.array([[1.0, 0.0, 0.0]]), np.zeros((6, 0)))
    >>> float(inv.mass_rr[5, 5])           # m r² about z
    2.0
    """
    xyz = np.asarray(coords, dtype=float)
    check_shape("coords", xyz, (None, 3))
    phi = np.asarray(modes, dtype=float)
    check_shape("modes", phi, (6 * xyz.shape[0], None))
    m_fe = sp.csr_matrix(mass_matrix)
    k_fe = sp.csr_matrix(stiffness)
    m = phi.shape[1]
    phi_r = rigid_body_modes(xyz)
    g = omega_cross_modes(xyz, phi)
    basis = np.hstack([phi_r, phi, g])                   # (6n, 6 + m + 3m)
    mb = basis.T @ (m_fe @ basis)
    mb = 0.5 * (mb + mb.T)
    r, f, w = slice(0, 6), slice(6, 6 + m), slice(6 + m, 6 + 4 * m)
    kff = phi.T @ (k_fe @ phi)
    s1 = mb[r, w].reshape(6, m, 3).transpose(0, 2, 1)    # [:, a, j] = (Φ_rᵀ M A_j)[:, a]
    h1 = mb[w, f].reshape(m, 3, m).transpose(1, 0, 2)    # [a, j, l] = (A_jᵀ M Φ)[a, l]
    return Invariants(
        mass_rr=mb[r, r], coupling=mb[r, f], modal_mass=structural_zeros(mb[f, f]),
        modal_stiffness=0.5 * (kff + kff.T), s1=np.ascontiguousarray(s1),
        h1=np.ascontiguousarray(h1), n2=mb[w, w],
    )
