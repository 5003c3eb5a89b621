"""Compact CasADi functions of a symbolic model for code generation (method III, ch. IV).

With the blocks of :mod:`cmsgen.export.dynamics.bodyterms` (ξ_i = J_i q̇, 𝕄_i, C_i, own coordinates
o_i):

    M(q) = M_c + Σ_groups J_gᵀ U_g + Σ_i [J_i^Pᵀ C_i (and mirror), J_i^Eᵀ C_i]
    J_g = [J_i^P]_{i ∈ g},  U_g = [𝕄_rr,i J_i^P]_{i ∈ g}  (6|g|, p): bodies with the same
    parent chain P in one product (the assembly kernel, :mod:`cmsgen.export.emit.kernel_plans`)
    p = M q̇,   h = (∂p/∂q) q̇ − ∂T/∂q + Σ_i [J_i; S_i]ᵀ C̄_i ξ_i,   q̈ = M⁻¹ (Q u − h − B q̇ − K q)

M_c = Σ_i S_iᵀ M_ff S_i is the constant block. In h, ∂T/∂q is reverse-mode AD through
the kinematics with the body masses held at a copy qm of q, plus each body's explicit
η-gradient (:func:`~cmsgen.export.dynamics.body_mass.body_mass_gradient`, in C:
:func:`~cmsgen.export.dynamics.body_mass.body_gradient_kernel`); AD through the masses
would transpose their constant arrays on every call. The solve for q̈ eliminates
every leaf body's own coordinates first (block elimination, an articulated inertia):

    D_i = M[o_i, o_i],   𝕄ᴬ_i = 𝕄_rr,i − C_i D_i⁻¹ C_iᵀ,   S = M_core + Σ_leaves J_i^Pᵀ 𝕄ᴬ_i J_i^P
    q̈_core = S⁻¹ (r_core − Σ_i J_i^Pᵀ C_i D_i⁻¹ r_i),   q̈_i = D_i⁻¹ (r_i − C_iᵀ J_i^P q̈_P)

so only the core (the non-leaf bodies' coordinates) is factorised. Nothing is expanded into
one scalar graph: per-body kinematics are nested functions; the body masses, their energy
gradients, the assembly of M and the solve for q̈ are cmsgen's C kernels, called as
external functions (:mod:`cmsgen.export.emit.kernel_plans`); the C source grows linearly with the
bodies.
"""

from __future__ import annotations

import warnings

import casadi as ca
import numpy as np

from cmsgen.errors import FastPathWarning, ModelError
from cmsgen.export.dynamics.body_mass import (
    body_gradient_kernel,
    body_mass_function,
    constant,
    shared_body_function,
)
from cmsgen.export.dynamics.bodyterms import BodyTerms, body_terms, scatter
from cmsgen.export.emit.kernel_plans import assembly_plan, block_solve_plan
from cmsgen.export.emit.kernels import external
from cmsgen.symbolic.jacobians import body_jacobians, body_velocities, project_wrenches
from cmsgen.symbolic.lagrange import SymbolicModel
from cmsgen.symbolic.recursion import junctions
from cmsgen.symbolic.scalars import body_tag

__all__ = ["body_mass_function", "structured_functions"]

def _mass(n: int, mass_c: np.ndarray, moving: list[BodyTerms], model: SymbolicModel,
          maps: list) -> ca.MX:
    """M (n, n) by the assembly kernel (:func:`~cmsgen.export.emit.kernel_plans.assembly_plan`:
    the bodies' Jacobians J_i = [A_i J_p, B_i Φ_J, E_i] from their junction maps, the dense
    products and their scatter into M, in C)."""
    if not moving:                      # every body at rest: M is its constant part
        return ca.MX(constant(mass_c))
    where = {t.body: k for k, t in enumerate(moving)}
    links, args = [], []
    for t in moving:
        body, jn = model.bodies[t.body], maps[t.body]
        parent = -1 if body.parent is None else where.get(body.parent, -1)
        phi = None if body.parent is None or jn.b is None else body.parent_node_modes
        links.append((parent, phi))
        args += [jn.a if parent >= 0 else ca.MX(0, 0), jn.b if phi is not None else ca.MX(0, 0),
                 ca.densify(jn.e), ca.densify(t.mrr), ca.densify(t.mrf)]
    plan = assembly_plan(n, mass_c, [(t.parent, t.joint, t.modal) for t in moving], links)
    return external(plan).call(args)[0]


def _solve(mass: ca.MX, moving: list[BodyTerms], leaf: set[int], rhs: ca.MX) -> ca.MX:
    """q̈ = M⁻¹ rhs by the block-solve kernel, the leaves' own coordinates eliminated first
    (module docstring); CasADi's LDLᵀ, with a :class:`~cmsgen.errors.FastPathWarning`,
    where the coupling does not allow it."""
    leaves = [(t.own, t.parent) for t in moving if t.body in leaf and t.own.size]
    plan = block_solve_plan(mass.sparsity(), leaves)
    if plan is None:
        warnings.warn("the mass matrix does not split into leaf blocks: q̈ solved by "
                      "CasADi's LDLᵀ, not cmsgen's block-solve kernel", FastPathWarning,
                      stacklevel=3)
        return ca.solve(mass, rhs, "ldl")
    return external(plan).call([mass, rhs])[0]


def structured_functions(model: SymbolicModel, *, omega_cross: bool = True,
                         extra_inputs: np.ndarray | None = None,
                         damping: np.ndarray | None = None) -> dict[str, ca.Function]:
    """``mass_matrix``, ``dynamics``, ``energy`` of ``model`` in the compact form above.

    Same values as the model's own functions (one expanded graph each) to round-off; the
    model must have no driven axes. ``extra_inputs`` (n_q, k) are constant generalised-force
    columns (e.g. joint torques) appended to the model's nodal inputs ``Q(q)``; ``damping``
    (n_q, n_q) is a constant generalised damping added to the model's B (e.g. structural
    damping as its viscous equivalent,
    :func:`~cmsgen.export.statespace.first_order.structural_viscous`).

    Examples
    --------
    >>> import scipy.sparse as sp
    >>> from cmsgen.symbolic import BodyData, build_model
    >>> b = BodyData("hub", None, np.zeros(3), None, np.eye(3), ("free",) * 3,
    ...              sp.diags([2.0] * 3 + [1.0] * 3, format="csr"), sp.csr_matrix((6, 6)),
    ...              np.zeros((1, 3)), np.zeros((6, 0)))
    >>> f = structured_functions(build_model([b]))
    >>> np.diag(np.array(f["mass_matrix"](np.zeros(6)))).tolist()
    [2.0, 2.0, 2.0, 1.0, 1.0, 1.0]
    """
    lay = model.layout
    if lay.n_driven:
        raise ModelError("structured code generation needs a model without driven axes "
                         f"(driven: {', '.join(lay.driven_names)})")
    n = lay.n_q
    extra = np.zeros((n, 0)) if extra_inputs is None else np.asarray(extra_inputs, float)
    n_u = len(model.input_names)
    q, qd, u = ca.MX.sym("q", n), ca.MX.sym("qd", n), ca.MX.sym("u", n_u + extra.shape[1])
    qm = ca.MX.sym("qm", n)             # q as the argument of the body masses (qm = q)
    mass_c = np.zeros((n, n))
    for inv, (s0, s1) in zip(model.invariants, lay.modal, strict=True):
        mass_c[s0:s1, s0:s1] = inv.modal_mass
    shared: dict = {}                   # per-component functions, shared by its instances
    maps = junctions(model.bodies, lay, q)
    terms = body_terms(model, q, body_jacobians(model.bodies, lay, maps), omega_cross,
                       q_mass=qm, functions=shared)
    xis = body_velocities(model.bodies, lay, maps, qd)
    moving = [t for t in terms if t is not None]
    mass = _mass(n, mass_c, moving, model, maps)

    mc = constant(mass_c)
    t_kin = 0.5 * ca.dot(qd, ca.mtimes(mc, qd))
    p_parts, v_parts, g_parts = [(np.arange(n), ca.mtimes(mc, qd))], [], []
    moms: list[ca.MX | None] = [None] * len(terms)   # body momenta, to be projected by Jᵀ
    visc_f: list[ca.MX | None] = [None] * len(terms)
    for t in moving:
        vr = xis[t.body]
        eta_d = qd[t.modal.tolist()] if t.modal.size else ca.MX(0, 1)
        a = ca.mtimes(t.mrr, vr) + (ca.mtimes(t.mrf, eta_d) if t.modal.size else 0)
        moms[t.body] = a
        p_parts.append((t.modal, ca.mtimes(t.mrf.T, vr)))
        t_kin += 0.5 * ca.dot(vr, ca.mtimes(t.mrr, vr))
        if t.modal.size:
            t_kin += ca.dot(vr, ca.mtimes(t.mrf, eta_d))
            if omega_cross:
                grad = shared_body_function(shared, "mgrad", model.invariants[t.body],
                                            body_tag(t.body), body_gradient_kernel)
                g_parts.append((t.modal, grad(qm[t.modal.tolist()], vr, eta_d)))
        visc = getattr(model.bodies[t.body], "viscous", None)
        if visc is not None:                        # Rayleigh forces Jᵀ C̄ ξ (eq. IV-28)
            xi = ca.vertcat(vr, eta_d)
            visc_f[t.body] = ca.mtimes(constant(visc[:6]), xi)
            v_parts.append((t.modal, ca.mtimes(constant(visc[6:]), xi)))
    for i, (body, (s0, s1)) in enumerate(zip(model.bodies, lay.modal, strict=True)):
        visc = getattr(body, "viscous", None)
        if terms[i] is None and visc is not None and s1 > s0:   # body at rest
            v_parts.append((np.arange(s0, s1), ca.mtimes(constant(visc[6:, 6:]), qd[s0:s1])))
    p = scatter(n, p_parts + project_wrenches(model.bodies, lay, maps, moms))
    v_parts += project_wrenches(model.bodies, lay, maps, visc_f)
    # ∂T/∂q = ∂T/∂q|_{qm} + Σ_i ∂T_i/∂η_i|_ξ (explicit gradients, no run-time transposes)
    h = (ca.jtimes(p, ca.vertcat(q, qm), ca.vertcat(qd, qd)) - ca.gradient(t_kin, q)
         - scatter(n, g_parts) + scatter(n, v_parts))
    b_all = model.damping if damping is None else model.damping + np.asarray(damping, float)
    k_dm, b_dm = constant(model.stiffness), constant(b_all)
    v_el = 0.5 * ca.dot(q, ca.mtimes(k_dm, q))
    forces = ca.mtimes(model.input_matrix(q), u[:n_u]) if n_u else ca.MX(n, 1)
    if extra.shape[1]:
        forces = forces + ca.mtimes(constant(extra), u[n_u:])
    rhs = forces - h - ca.mtimes(b_dm, qd) - ca.mtimes(k_dm, q)
    parents = {b.parent for b in model.bodies if b.parent is not None}
    leaf = {t.body for t in moving if t.body != 0 and t.body not in parents}
    acc = _solve(mass, moving, leaf, rhs)
    xs = ca.MX.sym("x", 2 * n)
    qx, qdx = xs[:n], xs[n:]
    dyn = ca.Function("dyn_q", [q, qm, qd, u], [ca.vertcat(qd, acc)])
    eng = ca.Function("energy_q", [q, qm, qd], [ca.vertcat(t_kin, v_el)])
    return {
        "mass_matrix": ca.Function("mass_matrix", [q], [ca.substitute(mass, qm, q)], ["q"],
                                   ["M"]),
        "dynamics": ca.Function("dynamics", [xs, u], [dyn(qx, qx, qdx, u)], ["x", "u"],
                                ["xdot"]),
        "energy": ca.Function("energy", [xs], [eng(qx, qx, qdx)], ["x"], ["TV"]),
    }
