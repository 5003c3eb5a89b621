"""Energies of one flexible body in terms of its invariants (eqs. IV-15…IV-29).

With ``v̂ = [v; ω]`` (origin velocity and angular velocity, body components)

    T = ½ v̂ᵀ M_rr v̂ + v̂ᵀ S(η) ω + ½ ωᵀ N(η) ω + v̂ᵀ M_rf η̇ + ωᵀ H(η) η̇ + ½ η̇ᵀ M_ff η̇
    V = ½ ηᵀ K_ff η                    (eqs. IV-19…IV-23)
    D = ½ η̇ᵀ B_ff η̇                    (Rayleigh, eqs. IV-26…IV-29)

(see :mod:`cmsgen.symbolic.invariants`).  ``omega_cross=False`` drops the S, H, N terms:
the ``ω × u`` term of eq. III-6 is neglected (eq. III-11, zeroth-order form).
The velocity of node k (translation and rotation rows, eq. V-70) is
``[v + ω × (x_k + u_k) + U_k η̇;  ω + Ψ_k η̇]``.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from cmsgen.symbolic.invariants import Invariants

__all__ = [
    "body_mass_matrix",
    "dissipation",
    "kinetic_energy",
    "node_velocity",
    "potential_energy",
]


def kinetic_energy(inv: Invariants, v: ca.SX, w: ca.SX, eta: ca.SX, eta_d: ca.SX,
                   omega_cross: bool = True) -> ca.SX:
    """Kinetic energy T (scalar SX) of a body from its invariants (module docstring).

    Examples
    --------
    >>> import scipy.sparse as sp
    >>> from cmsgen.symbolic.invariants import compute_invariants
    >>> inv = compute_invariants(sp.diags([2.0] * 3 + [0.0] * 3, format="csr"),
    ...                          sp.csr_matrix((6, 6)), np.array([[1.0, 0, 0]]),
    ...                          np.zeros((6, 0)))
    >>> z = ca.SX.zeros(0)
    >>> float(ca.evalf(kinetic_energy(inv, ca.SX.zeros(3), ca.SX([0, 0, 3]), z, z)))
    9.0
    """
    vh = ca.vertcat(v, w)
    t = 0.5 * ca.dot(vh, ca.DM(inv.mass_rr) @ vh)
    m = inv.n_modes
    if m == 0:
        return t
    t += ca.dot(vh, ca.DM(inv.coupling) @ eta_d)
    t += 0.5 * ca.dot(eta_d, ca.DM(inv.modal_mass) @ eta_d)
    if omega_cross:
        # S(η) ω = Σ_j η_j S1[:, :, j] ω ;  (6, 3m) @ kron(η, ω)
        ew = ca.vec(w @ eta.T)                          # (3m,) = η ⊗ ω, index 3j + a
        s_flat = inv.s1.transpose(0, 2, 1).reshape(6, 3 * m)
        t += ca.dot(vh, ca.DM(s_flat) @ ew)
        h_flat = inv.h1.transpose(1, 0, 2).reshape(3 * m, m)    # row 3j + a
        t += ca.dot(ew, ca.DM(h_flat) @ eta_d)
        t += 0.5 * ca.dot(ew, ca.DM(inv.n2) @ ew)
    return t


def body_mass_matrix(inv: Invariants, eta: ca.SX, omega_cross: bool = True) -> ca.SX:
    """Body mass matrix 𝕄(η) (6+m, 6+m) with T = ½ ξᵀ 𝕄 ξ, ξ = [v; ω; η̇].

    ``𝕄 = [[M_rr + E Sᵀ + S Eᵀ + E N Eᵀ, M_rf + E H], [·, M_ff]]``, ``E = [0; I₃]`` (6, 3).

    Examples
    --------
    >>> import scipy.sparse as sp
    >>> from cmsgen.symbolic.invariants import compute_invariants
    >>> inv = compute_invariants(sp.identity(6, format="csr"), sp.csr_matrix((6, 6)),
    ...                          np.zeros((1, 3)), np.zeros((6, 0)))
    >>> ca.evalf(body_mass_matrix(inv, ca.SX.zeros(0))).shape
    (6, 6)
    """
    m = inv.n_modes
    mm = ca.SX(ca.DM(np.block([[inv.mass_rr, inv.coupling],
                               [inv.coupling.T, inv.modal_mass]])))
    if m == 0 or not omega_cross:
        return mm
    s_eta = ca.SX.zeros(6, 3)
    h_eta = ca.SX.zeros(3, m)
    for j in range(m):           # loop over modes (not nodes): m terms
        s_eta += eta[j] * ca.DM(inv.s1[:, :, j])
        h_eta += eta[j] * ca.DM(inv.h1[:, j, :])
    n4 = inv.n2.reshape(m, 3, m, 3)
    nq = ca.SX.zeros(3, 3)
    for a in range(3):
        for b in range(3):
            nq[a, b] = ca.dot(eta, ca.DM(n4[:, a, :, b]) @ eta)
    add = ca.SX.zeros(6 + m, 6 + m)
    add[0:6, 3:6] = s_eta
    add = add + add.T
    add[3:6, 6:] += h_eta
    add[6:, 3:6] += h_eta.T
    add[3:6, 3:6] += 0.5 * (nq + nq.T)
    return mm + add


def potential_energy(inv: Invariants, eta: ca.SX) -> ca.SX:
    """Elastic potential energy V = ½ ηᵀ K_ff η (eq. IV-19).

    Examples
    --------
    >>> import scipy.sparse as sp
    >>> from cmsgen.symbolic.invariants import compute_invariants
    >>> inv = compute_invariants(sp.identity(6, format="csr"), 4 * sp.identity(6, format="csr"),
    ...                          np.zeros((1, 3)), np.eye(6)[:, :1])
    >>> float(ca.evalf(potential_energy(inv, ca.SX([0.5]))))
    0.5
    """
    if inv.n_modes == 0:
        return ca.SX(0)
    return 0.5 * ca.dot(eta, ca.DM(inv.modal_stiffness) @ eta)


def dissipation(damping: np.ndarray | None, eta_d: ca.SX) -> ca.SX:
    """Rayleigh dissipation function D = ½ η̇ᵀ B_ff η̇ (eq. IV-26); 0 without damping.

    Examples
    --------
    >>> float(ca.evalf(dissipation(np.eye(1) * 2.0, ca.SX([3.0]))))
    9.0
    """
    if damping is None or damping.size == 0:
        return ca.SX(0)
    return 0.5 * ca.dot(eta_d, ca.DM(damping) @ eta_d)


def node_velocity(x: np.ndarray, rows: np.ndarray, v: ca.SX, w: ca.SX, eta: ca.SX,
                  eta_d: ca.SX, omega_cross: bool = True) -> ca.SX:
    """Nodal velocity (6,) in body components of a node at ``x`` (3,) with mode rows (6, m).

    ``[v + ω × (x + u) + U η̇; ω + Ψ η̇]`` with ``u = U η`` (dropped if not omega_cross).

    Examples
    --------
    >>> z = ca.SX.zeros(0)
    >>> ca.evalf(node_velocity(np.array([1.0, 0, 0]), np.zeros((6, 0)), ca.SX.zeros(3),
    ...                        ca.SX([0, 0, 2]), z, z)).T
    DM([[0, 2, 0, 0, 0, 2]])
    """
    pos = ca.DM(x)
    lin = v
    ang = w
    if rows.shape[1] > 0:
        u_rows, p_rows = ca.DM(rows[:3]), ca.DM(rows[3:])
        if omega_cross:
            pos = pos + u_rows @ eta
        lin = lin + u_rows @ eta_d
        ang = ang + p_rows @ eta_d
    return ca.vertcat(lin + ca.cross(w, pos), ang)
