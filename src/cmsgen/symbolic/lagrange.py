"""Lagrange's equations of a tree of flexible bodies by CasADi algorithmic differentiation.

With ``L = T(q, q̇, θ, θ̇) − V(q)``, the Rayleigh function D and nodal loads (eqs. V-68…V-72)

    M(q) q̈ + h(q, q̇, θ, θ̇, θ̈) + B q̇ + K q = Q(q) u

    M = ∂²T/∂q̇² = Σ J_iᵀ 𝕄_i J_i,    h = (∂p/∂q) q̇ + (∂p/∂θ) θ̇ + (∂p/∂θ̇) θ̈ − ∂T/∂q,   p = ∂T/∂q̇,
    K q = ∂V/∂q,    B q̇ = ∂D/∂q̇,    Q = (∂V_nodes/∂q̇)ᵀ.

θ, θ̇, θ̈ are the driven joint angles, rates and accelerations (rheonomic inputs ``r``).
Bodies with viscous dampers (``BodyData.viscous`` C̄_i) add their Rayleigh forces to h:
``h += Σ J_iᵀ C̄_i ξ_i`` with ``ξ_i = [v_i; ω_i; η̇_i]`` and ``J_i = ∂ξ_i/∂q̇`` (eq. IV-28).
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from cmsgen.symbolic.bodies import BodyData, NodeLoad
from cmsgen.symbolic.energy import body_mass_matrix, kinetic_energy, node_velocity, potential_energy
from cmsgen.symbolic.invariants import Invariants, compute_invariants
from cmsgen.symbolic.kinematics import Layout, body_motions, make_layout

__all__ = ["SymbolicModel", "build_model"]


@dataclass(frozen=True, eq=False)
class SymbolicModel:
    """The CasADi functions of a model (r = [θ; θ̇; θ̈] only if there are driven axes).

    Functions: ``mass_matrix(q[, r]) -> M``, ``bias(q, qd[, r]) -> h``,
    ``input_matrix(q[, r]) -> Q``, ``dynamics(x, u[, r]) -> ẋ``, ``energy(x[, r]) -> [T, V]``,
    ``momentum(x[, r]) -> [p (3), L (3)]`` (inertial components, L about the inertial origin),
    ``frames(q[, r]) -> [r_i (3, nb), R_i (3, 3 nb)]``, ``viscous(q[, r]) -> Σ J_iᵀ C̄_i J_i``
    (the q̇-coefficient of the dampers' forces in h).  ``stiffness`` K and ``damping`` B
    are constant (n_q, n_q) arrays.
    """

    layout: Layout
    bodies: tuple[BodyData, ...]
    invariants: tuple[Invariants, ...]
    mass_matrix: ca.Function
    bias: ca.Function
    input_matrix: ca.Function
    dynamics: ca.Function
    energy: ca.Function
    momentum: ca.Function
    frames: ca.Function
    stiffness: np.ndarray
    damping: np.ndarray
    input_names: tuple[str, ...]
    viscous: ca.Function | None = None

    @property
    def names(self) -> tuple[str, ...]:
        """Names of the generalised coordinates."""
        return self.layout.names

    @property
    def n_q(self) -> int:
        """Number of generalised coordinates."""
        return self.layout.n_q


def _block_diag(n: int, layout: Layout, mats: list[np.ndarray]) -> np.ndarray:
    out = np.zeros((n, n))
    for (s0, s1), m in zip(layout.modal, mats, strict=True):
        out[s0:s1, s0:s1] = m
    return out


def build_model(bodies: list[BodyData], loads: list[NodeLoad] | tuple = (),
                omega_cross: bool = True,
                invariants: list[Invariants] | None = None,
                mass_from_hessian: bool = False) -> SymbolicModel:
    """Build the symbolic equations of motion of a tree of flexible bodies (module docstring).

    Parameters
    ----------
    bodies : list of BodyData
        Root first, parents before children.
    loads : list of NodeLoad
        Nodal force/torque inputs (body-frame components), in the order of u.
    omega_cross : bool
        Keep the ``ω × u`` term (eq. III-6, default) or drop it (eq. III-11).
    invariants : list of Invariants, optional
        Precomputed invariants (default: computed from the bodies).
    mass_from_hessian : bool
        Form M and p by plain AD of T (``∂²T/∂q̇²``) instead of the per-body products
        ``Σ J_iᵀ 𝕄_i J_i`` (same values, about 7× larger graphs; for checks and benchmarks).

    Examples
    --------
    >>> import scipy.sparse as sp
    >>> b = BodyData("hub", None, np.zeros(3), None, np.eye(3), ("free",) * 3,
    ...              sp.diags([2.0] * 3 + [1.0] * 3, format="csr"), sp.csr_matrix((6, 6)),
    ...              np.zeros((1, 3)), np.zeros((6, 0)))
    >>> model = build_model([b])
    >>> np.diag(np.array(model.mass_matrix(np.zeros(6)))).tolist()
    [2.0, 2.0, 2.0, 1.0, 1.0, 1.0]
    """
    bodies = list(bodies)
    layout = make_layout(bodies)
    if invariants is None:
        invariants = [compute_invariants(b.mass_matrix, b.stiffness, b.coords, b.modes)
                      for b in bodies]
    n, nd = layout.n_q, layout.n_driven
    q, qd = ca.SX.sym("q", n), ca.SX.sym("qd", n)
    th, thd, thdd = ca.SX.sym("th", nd), ca.SX.sym("thd", nd), ca.SX.sym("thdd", nd)
    motions = body_motions(bodies, layout, q, qd, th, thd)
    t = ca.SX(0)
    for inv, mo in zip(invariants, motions, strict=True):
        t += kinetic_energy(inv, mo.v, mo.w, mo.eta, mo.eta_dot, omega_cross)
    v_expr = ca.SX(0)
    for inv, mo in zip(invariants, motions, strict=True):
        v_expr += potential_energy(inv, mo.eta)
    # M = Σ J_iᵀ 𝕄_i(η_i) J_i and p = ∂T/∂q̇ = Σ J_iᵀ 𝕄_i ξ_i, ξ_i = [v_i; ω_i; η̇_i]
    mass = ca.SX.zeros(n, n)
    p = ca.SX.zeros(n)
    f_visc = ca.SX.zeros(n)
    b_visc = ca.SX.zeros(n, n)
    for b, inv, mo in zip(bodies, invariants, motions, strict=True):
        xi = ca.vertcat(mo.v, mo.w, mo.eta_dot)
        jac = mo.jacobian                   # ∂ξ_i/∂q̇ of the recursion
        mb = body_mass_matrix(inv, mo.eta, omega_cross)
        mass += jac.T @ (mb @ jac)
        p += jac.T @ (mb @ xi)
        if b.viscous is not None:
            f_visc += jac.T @ (ca.DM(b.viscous) @ xi)
            b_visc += jac.T @ (ca.DM(b.viscous) @ jac)
    if mass_from_hessian:        # plain AD of T: the reference (larger expression graphs)
        p = ca.gradient(t, qd)
        mass = ca.jacobian(p, qd)
    h = ca.jtimes(p, q, qd) - ca.gradient(t, q)
    if nd:
        h += ca.jtimes(p, th, thd) + ca.jtimes(p, thd, thdd)
    h += f_visc
    # generalised forces of nodal loads (virtual power of body-frame loads)
    cols, in_names = [], []
    for ld in loads:
        b, mo = bodies[ld.body], motions[ld.body]
        rows = b.modes[6 * ld.node:6 * ld.node + 6]
        vel = node_velocity(b.coords[ld.node], rows, mo.v, mo.w, mo.eta, mo.eta_dot,
                            omega_cross)
        for d in ld.dofs:
            cols.append(ca.jacobian(vel[d], qd).T)
            in_names.append(f"{b.name}:{ld.node}:{('fx', 'fy', 'fz', 'mx', 'my', 'mz')[d]}")
    qmat = ca.horzcat(*cols) if cols else ca.SX(n, 0)
    stiff = _block_diag(n, layout, [i.modal_stiffness for i in invariants])
    damp = _block_diag(n, layout, [np.zeros((b.n_modes,) * 2) if b.damping is None
                                   else b.damping for b in bodies])
    # momenta from the same invariants: p_i = ∂T_i/∂v_i, h_i = ∂T_i/∂ω_i
    lin, ang = ca.SX.zeros(3), ca.SX.zeros(3)
    for inv, mo in zip(invariants, motions, strict=True):
        vs, ws = ca.SX.sym("v", 3), ca.SX.sym("w", 3)
        ti = kinetic_energy(inv, vs, ws, mo.eta, mo.eta_dot, omega_cross)
        pb, hb = ca.substitute([ca.gradient(ti, vs), ca.gradient(ti, ws)], [vs, ws],
                               [mo.v, mo.w])
        lin += mo.R @ pb
        ang += mo.R @ hb + ca.cross(mo.r, mo.R @ pb)
    r_all = ca.vertcat(th, thd, thdd)
    extra = [r_all] if nd else []
    x = ca.vertcat(q, qd)
    mass_f = ca.Function("mass_matrix", [q, *extra], [mass], ["q", *(["r"] * bool(nd))],
                         ["M"])
    bias_f = ca.Function("bias", [q, qd, *extra], [h])
    inp_f = ca.Function("input_matrix", [q, *extra], [qmat])
    energy_f = ca.Function("energy", [x, *extra], [ca.vertcat(t, v_expr)], ["x", *(["r"] *
                           bool(nd))], ["TV"])
    mom_f = ca.Function("momentum", [x, *extra], [lin, ang])
    frames_f = ca.Function("frames", [q, *extra], [ca.horzcat(*[m.r for m in motions]),
                                                   ca.horzcat(*[m.R for m in motions])])
    # dynamics: MX wrapper with a linear solve (no symbolic inversion of M)
    xm = ca.MX.sym("x", 2 * n)
    um = ca.MX.sym("u", qmat.shape[1])
    rm = ca.MX.sym("r", 3 * nd)
    rx = [rm] if nd else []
    qm, qdm = xm[:n], xm[n:]
    rhs = inp_f(qm, *rx) @ um - bias_f(qm, qdm, *rx) - ca.DM(damp) @ qdm - ca.DM(stiff) @ qm
    acc = ca.solve(mass_f(qm, *rx), rhs, "qr")
    dyn_f = ca.Function("dynamics", [xm, um, *rx], [ca.vertcat(qdm, acc)],
                        ["x", "u", *(["r"] * bool(nd))], ["xdot"])
    visc_f = ca.Function("viscous", [q, *extra], [b_visc])
    return SymbolicModel(layout, tuple(bodies), tuple(invariants), mass_f, bias_f, inp_f,
                         dyn_f, energy_f, mom_f, frames_f, stiff, damp, tuple(in_names),
                         visc_f)
