"""Compact CasADi functions of a symbolic model for code generation (method III, ch. IV).

With the blocks of :mod:`cmsgen.export.bodyterms` (ξ_i = J_i q̇, 𝕄_i, C_i, own coordinates
o_i):

    M(q) = M_c + Σ_groups J_gᵀ U_g + Σ_i [J_i^Pᵀ C_i (and mirror), J_i^Eᵀ C_i]
    J_g = [J_i^P]_{i ∈ g},  U_g = [𝕄_rr,i J_i^P]_{i ∈ g}  (6|g|, p): bodies with the same
    parent chain P in one product (:mod:`cmsgen.export.cgram`)
    p = M q̇,   h = (∂p/∂q) q̇ − ∂T/∂q + Σ_i [J_i; S_i]ᵀ C̄_i ξ_i,   q̈ = M⁻¹ (Q u − h − B q̇ − K q)

M_c = Σ_i S_iᵀ M_ff S_i is the constant block. In h, ∂T/∂q is reverse-mode AD through
the kinematics with the body masses held at a copy qm of q, plus each body's explicit
η-gradient (:func:`~cmsgen.export.bodyterms.body_mass_gradient`); AD through the masses
would transpose their constant arrays on every call. The solve for q̈ eliminates
every leaf body's own coordinates first (block elimination, an articulated inertia):

    D_i = M[o_i, o_i],   𝕄ᴬ_i = 𝕄_rr,i − C_i D_i⁻¹ C_iᵀ,   S = M_core + Σ_leaves J_i^Pᵀ 𝕄ᴬ_i J_i^P
    q̈_core = S⁻¹ (r_core − Σ_i J_i^Pᵀ C_i D_i⁻¹ r_i),   q̈_i = D_i⁻¹ (r_i − C_iᵀ J_i^P q̈_P)

so only the core (the non-leaf bodies' coordinates) is factorised. Nothing is expanded into
one scalar graph: per-body kinematics ``kin_i`` (SX) and body masses ``mass_i`` (MX over
constant arrays) are nested functions, and the C source grows linearly with the bodies.
"""

from __future__ import annotations

import hashlib
from collections import defaultdict

import casadi as ca
import numpy as np
import scipy.sparse as sp

from cmsgen.errors import ModelError
from cmsgen.export.bodyterms import (
    BodyTerms,
    body_mass_function,
    body_mass_gradient,
    body_terms,
    constant,
    scatter,
    shared_body_function,
)
from cmsgen.export.cgram import gram_function
from cmsgen.export.cscatter import SCATTER_PREFIX
from cmsgen.symbolic.lagrange import SymbolicModel
from cmsgen.symbolic.recursion import body_jacobians, body_velocities, junctions, project_wrenches

__all__ = ["body_mass_function", "structured_functions"]

_SOLVERS: dict[tuple[int, int], ca.Function] = {}


def _spd_solve(a: ca.MX, b: ca.MX) -> ca.MX:
    """X = A⁻¹ B for symmetric positive definite A (n, n): a dense Cholesky A = RᵀR and two
    triangular solves unrolled in SX (n ≤ 24; n³/6 + n² k multiply-adds), else CasADi's
    sparse LDLᵀ (unrolled scalar code is slower than its loops for larger n)."""
    n, k = a.size1(), b.size2()
    if n > 24:
        return ca.solve(a, b, "ldl")
    if (n, k) not in _SOLVERS:
        am, bm = ca.SX.sym("a", n, n), ca.SX.sym("b", n, k)
        r = ca.chol(am)
        inv = [1.0 / r[i, i] for i in range(n)]        # one division per row
        y = []
        for i in range(n):                          # Rᵀ Y = B
            acc = bm[i, :]
            if i:
                acc = acc - ca.mtimes(r[:i, i].T, ca.vertcat(*y))
            y.append(acc * inv[i])
        x = [None] * n
        for i in reversed(range(n)):                # R X = Y
            acc = y[i]
            if i < n - 1:
                acc = acc - ca.mtimes(r[i, i + 1:], ca.vertcat(*x[i + 1:]))
            x[i] = acc * inv[i]
        _SOLVERS[n, k] = ca.Function(f"spd_solve_{n}_{k}", [am, bm], [ca.vertcat(*x)])
    return _SOLVERS[n, k](ca.densify(a), ca.densify(b))


Piece = tuple[ca.MX, np.ndarray, np.ndarray, bool]     # dense block, rows, cols, mirror


def _rank_updates(terms: list[BodyTerms], weights: list[ca.MX] | None,
                  couple: bool) -> list[Piece]:
    """Σ_i J_i^Pᵀ X_i J_i^P per parent chain, one nested Gram function per group of bodies
    with the same parent chain (X_i = 𝕄_rr,i, or ``weights[i]``), with the couplings
    J_i^Pᵀ C_i (mirrored) when ``couple``."""
    groups: dict[tuple, list[int]] = defaultdict(list)
    for k, t in enumerate(terms):
        if t.parent.size:
            groups[tuple(t.parent.tolist())].append(k)
    out = []
    for key, ks in groups.items():
        rows = np.array(key, dtype=np.int64)
        xs = [terms[k].mrr if weights is None else weights[k] for k in ks]
        cs = [terms[k].c if couple and terms[k].own.size else ca.MX(6, 0) for k in ks]
        gram = gram_function(rows.size, tuple(c.size2() for c in cs))
        res = gram(*[ca.densify(terms[k].jp) for k in ks], *map(ca.densify, xs),
                   *map(ca.densify, cs))
        out.append((res[0], rows, rows, False))
        out += [(b, rows, terms[k].own, True) for k, b, c in zip(ks, res[1:], cs, strict=True)
                if c.size2()]
    return out


def _own_pieces(t: BodyTerms) -> list[Piece]:
    """J^Eᵀ 𝕄_rr J^E and J^Eᵀ 𝕄_rf (mirrored) of one body (its coupling to the parent
    chain comes with the rank updates)."""
    out: list[Piece] = []
    if t.joint.size:
        out.append((ca.mtimes(t.je.T, t.c[:, :t.joint.size]), t.joint, t.joint, False))
        if t.modal.size:
            out.append((ca.mtimes(t.je.T, t.mrf), t.joint, t.modal, True))
    return out


def _assemble(n: int, const: np.ndarray, pieces: list[Piece]) -> ca.MX:
    """M (n, n) sparse = const + scatter-add of the dense pieces (and their mirrors) onto the
    union pattern: ``nz(M) = v[g₁]``, then ``nz[o_ℓ] += v[g_ℓ]`` on the entries o_ℓ with an
    ℓ-th contribution; v stacks the piece entries and the nonzeros of const, g_ℓ index it
    (index gathers only, no sparse product). One nested ``scatter_…`` function of the
    pieces, whose generated C writes the nonzeros directly (:mod:`cmsgen.export.cscatter`)."""
    rows, cols, slots, vals, off = [], [], [], [], 0
    for block, r, c, mirror in pieces:
        rr, cc = np.tile(r, c.size), np.repeat(c, r.size)
        ix = off + np.arange(rr.size)
        rows += [rr, cc] if mirror else [rr]
        cols += [cc, rr] if mirror else [cc]
        slots += [ix, ix] if mirror else [ix]
        vals.append(ca.vec(block))
        off += rr.size
    r_c, c_c = np.nonzero(const)
    rows.append(r_c)
    cols.append(c_c)
    slots.append(off + np.arange(r_c.size))             # the constant entries, as a piece
    vals.append(ca.MX(ca.DM(const[r_c, c_c])))
    off += r_c.size
    r_b, c_b, s_b = (np.concatenate(v) for v in (rows, cols, slots))
    pattern = sp.csc_matrix((np.ones(r_b.size), (r_b, c_b)), shape=(n, n))
    pattern.sum_duplicates()
    pattern.sort_indices()
    pos = sp.csc_matrix((np.arange(pattern.nnz, dtype=float), pattern.indices,
                         pattern.indptr), shape=(n, n))
    p_b = np.asarray(pos[r_b, c_b], dtype=np.int64).ravel() if r_b.size else r_b
    if pattern.nnz == 0:
        return ca.MX(n, n)
    order = np.argsort(p_b, kind="stable")
    p_s, s_s = p_b[order], s_b[order]
    count = np.bincount(p_s, minlength=pattern.nnz)
    first = np.cumsum(count) - count
    args = [ca.densify(x) for x in vals[:-1]]
    syms = [ca.MX.sym(f"p{k}", x.numel()) for k, x in enumerate(args)]
    v = ca.vertcat(*syms, vals[-1])
    nz = v[s_s[first].tolist()]                          # first contribution of every entry
    for layer in range(1, int(count.max())):            # further ones, where entries overlap
        at = np.flatnonzero(count > layer)
        nz[at.tolist()] = nz[at.tolist()] + v[s_s[first[at] + layer].tolist()]
    spars = ca.Sparsity(n, n, pattern.indptr.tolist(), pattern.indices.tolist())
    key = hashlib.sha1(b"".join(np.ascontiguousarray(a).tobytes() for a in (
        pattern.indptr, pattern.indices, s_s, count, const[r_c, c_c],
        [x.numel() for x in args]))).hexdigest()[:16]
    scatter = ca.Function(f"{SCATTER_PREFIX}{n}_{key}", syms, [ca.MX(spars, nz)])
    return scatter.call(args)[0]                        # one nested call: direct C body


def _remap(pieces: list[Piece], where: np.ndarray) -> list[Piece]:
    return [(b, where[r], where[c], m) for b, r, c, m in pieces]


def _own_solve(t: BodyTerms, m_ff: np.ndarray, r: ca.MX) -> ca.MX:
    """X = D⁻¹ R for the own block D = [[D_ee, D_em], [D_me, M_ff]] of a body (joint axes e,
    modes m): M_ff is constant, so with K = M_ff⁻¹ (computed once) and the a × a Schur
    complement Σ = D_ee − D_em K D_me,

        X_e = Σ⁻¹ (R_e − D_em K R_m),   X_m = K (R_m − D_me X_e).
    """
    a, m = t.joint.size, t.modal.size
    k = constant(np.linalg.inv(m_ff)) if m else None
    if not a:
        return ca.mtimes(k, r)
    d_ee = ca.mtimes(t.je.T, t.c[:, :a])
    if not m:
        return _spd_solve(d_ee, r)
    d_em = ca.mtimes(t.je.T, t.mrf)
    kd = ca.mtimes(k, d_em.T)                       # K D_me (m, a)
    x_e = _spd_solve(d_ee - ca.mtimes(d_em, kd), r[:a, :] - ca.mtimes(kd.T, r[a:, :]))
    return ca.vertcat(x_e, ca.mtimes(k, r[a:, :]) - ca.mtimes(kd, x_e))


def _solve(n: int, mass_c: np.ndarray, moving: list[BodyTerms], leaf: set[int],
           rhs: ca.MX) -> ca.MX:
    """q̈ = M⁻¹ rhs by elimination of the leaves' own coordinates (module docstring)."""
    leaves = [t for t in moving if t.body in leaf and t.own.size]
    owned = np.concatenate([t.own for t in leaves]) if leaves else np.zeros(0, np.int64)
    core = np.setdiff1d(np.arange(n), owned)
    where = np.full(n, -1, dtype=np.int64)
    where[core] = np.arange(core.size)
    inner = [t for t in moving if t.body not in leaf or not t.own.size]
    pieces = _rank_updates(inner, None, couple=True)
    for t in moving:
        pieces += _own_pieces(t)
    core_pieces = [p for p in pieces if (where[p[1]] >= 0).all() and (where[p[2]] >= 0).all()]
    weights, parts, sols = [], [], []
    for t in leaves:
        x = _own_solve(t, mass_c[np.ix_(t.modal, t.modal)],
                       ca.horzcat(t.c.T, rhs[t.own.tolist()]))
        weights.append(t.mrr - ca.mtimes(t.c, x[:, :6]))
        parts.append((t.parent, -ca.mtimes(t.jpt, ca.mtimes(t.c, x[:, 6]))))
        sols.append(x)
    upd = _rank_updates(leaves, weights, couple=False) if leaves else []
    s = _assemble(core.size, mass_c[np.ix_(core, core)], _remap(core_pieces + upd, where))
    r_core = rhs[core.tolist()] + (scatter(n, parts)[core.tolist()] if parts else 0)
    acc_core = _spd_solve(s, r_core)
    out = [acc_core]
    for t, x in zip(leaves, sols, strict=True):
        acc_p = acc_core[where[t.parent].tolist()]
        out.append(x[:, 6] - ca.mtimes(x[:, :6], ca.mtimes(t.jp, acc_p)))
    order = np.concatenate([core, owned])
    inv = np.empty(n, dtype=np.int64)
    inv[order] = np.arange(n)
    return ca.vertcat(*out)[inv.tolist()]


def structured_functions(model: SymbolicModel, *, omega_cross: bool = True,
                         extra_inputs: np.ndarray | None = None) -> dict[str, ca.Function]:
    """``mass_matrix``, ``dynamics``, ``energy`` of ``model`` in the compact form above.

    Same values as the model's own functions (one expanded graph each) to round-off; the
    model must have no driven axes. ``extra_inputs`` (n_q, k) are constant generalised-force
    columns (e.g. joint torques) appended to the model's nodal inputs ``Q(q)``.

    Examples
    --------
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
    pieces = _rank_updates(moving, None, couple=True)
    for t in moving:
        pieces += _own_pieces(t)
    mass = _assemble(n, mass_c, pieces)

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
                                            model.bodies[t.body].name, body_mass_gradient)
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
    k_dm, b_dm = constant(model.stiffness), constant(model.damping)
    v_el = 0.5 * ca.dot(q, ca.mtimes(k_dm, q))
    forces = ca.mtimes(model.input_matrix(q), u[:n_u]) if n_u else ca.MX(n, 1)
    if extra.shape[1]:
        forces = forces + ca.mtimes(constant(extra), u[n_u:])
    rhs = forces - h - ca.mtimes(b_dm, qd) - ca.mtimes(k_dm, q)
    parents = {b.parent for b in model.bodies if b.parent is not None}
    leaf = {t.body for t in moving if t.body != 0 and t.body not in parents}
    acc = _solve(n, mass_c, moving, leaf, rhs)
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
