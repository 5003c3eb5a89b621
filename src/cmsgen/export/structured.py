"""Compact CasADi functions of a symbolic model for code generation (method III, ch. IV).

With ξ_i = [v_i; ω_i; η̇_i] = [J_i(q) q̇; S_i q̇] (S_i selects η_i) and the body mass matrix
𝕄_i(η_i) = [[𝕄_rr(η_i), 𝕄_rf(η_i)], [·, M_ff]] of the invariants (eqs. IV-20 … IV-29)

    M(q) = M_c + Σ_i J_iᵀ 𝕄_rr J_i + J_iᵀ 𝕄_rf S_i + S_iᵀ 𝕄_rfᵀ J_i,   M_c = Σ_i S_iᵀ M_ff S_i
    p = M q̇,   h = (∂p/∂q) q̇ − ∂T/∂q + Σ_i [J_i; S_i]ᵀ C̄_i ξ_i,   q̈ = M⁻¹ (Q u − h − B q̇ − K q)

Sizes stay under control: each instance has a kinematics function ``kin_i(q) -> J_i``
(6, n_q; SX, only its ancestors' columns) and a body-mass function ``mass_i(η_i) -> 𝕄_rr,
𝕄_rf`` (MX whose invariants are constant arrays, not unrolled scalars), called from the top
level MX functions; the constant block M_c is kept apart; the sparse pattern of M (an arrow:
sibling instances do not couple) is exploited by a sparse LDLᵀ solve for q̈. Nothing is
expanded into one scalar graph, so the C source grows linearly with the number of instances.
"""

from __future__ import annotations

import casadi as ca
import numpy as np
import scipy.sparse as sp

from cmsgen.errors import ModelError
from cmsgen.symbolic.invariants import Invariants
from cmsgen.symbolic.kinematics import body_motions
from cmsgen.symbolic.lagrange import SymbolicModel

__all__ = ["body_mass_function", "structured_functions"]


def _dm(a: np.ndarray) -> ca.DM:
    """Sparse DM of a numpy array (structural zeros dropped)."""
    return ca.DM(sp.csc_matrix(np.asarray(a, dtype=float)))


def body_mass_function(inv: Invariants, name: str, omega_cross: bool = True) -> ca.Function:
    """``mass_i(η) -> (𝕄_rr (6, 6), 𝕄_rf (6, m))`` of one body (MX, constant arrays).

    ``𝕄_rr = M_rr + E Sᵀ + S Eᵀ + E N Eᵀ``, ``𝕄_rf = M_rf + E H`` with ``E = [0; I₃]``,
    ``S = Σ_j η_j S_j`` (6, 3), ``H = Σ_j η_j H_j`` (3, m), ``N = Wᵀ N₂ W``, ``W = η ⊗ I₃``.

    Examples
    --------
    >>> from cmsgen.symbolic.invariants import compute_invariants
    >>> inv = compute_invariants(sp.identity(12, format="csr"), sp.csr_matrix((12, 12)),
    ...                          np.array([[0.0, 0, 0], [1.0, 0, 0]]), np.eye(12)[:, [1]])
    >>> mrr, mrf = body_mass_function(inv, "b")([0.0])
    >>> float(mrr[5, 5]), mrf.shape            # Σ m r² about z; one mode
    (3.0, (6, 1))
    """
    m = inv.n_modes
    eta = ca.MX.sym("eta", m)
    mrr = ca.MX(ca.DM(inv.mass_rr))
    mrf = ca.MX(ca.DM(inv.coupling))
    if m and omega_cross:
        s_r = inv.s1.transpose(1, 0, 2).reshape(18, m)          # row 6a + i
        s_eta = ca.reshape(ca.mtimes(_dm(s_r), eta), 6, 3)
        h_r = inv.h1.transpose(2, 0, 1).reshape(3 * m, m)        # row 3l + a
        h_eta = ca.reshape(ca.mtimes(_dm(h_r), eta), 3, m)
        w = ca.kron(eta, ca.MX(ca.DM.eye(3)))
        nq = ca.mtimes(w.T, ca.mtimes(_dm(inv.n2), w))
        e = ca.DM(np.vstack([np.zeros((3, 3)), np.eye(3)]))
        se = ca.mtimes(s_eta, e.T)
        mrr = mrr + se + se.T + ca.mtimes(e, ca.mtimes(0.5 * (nq + nq.T), e.T))
        mrf = mrf + ca.mtimes(e, h_eta)
    return ca.Function(f"mass_{name}", [eta], [mrr, mrf], ["eta"], ["Mrr", "Mrf"])


def _assemble(n: int, mass_c: np.ndarray, pieces: list[ca.MX], rows: list[np.ndarray],
              cols: list[np.ndarray], slots: list[np.ndarray]) -> ca.MX:
    """M = M_c + scatter-add of the dense blocks onto the nonzeros of M's pattern (the union
    of the blocks and of M_c): ``nz(M) = nz(M_c) + v[g₁] + [Σ_ℓ v[g_ℓ]; 0][h]`` with v the
    stacked block entries plus one zero slot, g₁ the first contribution of every nonzero and
    g_ℓ (ℓ ≥ 2) the further ones on the overlap set only (index gathers, no sparse product)."""
    r_c, c_c = np.nonzero(mass_c)
    r_all = np.concatenate([*rows, r_c]) if rows else r_c
    c_all = np.concatenate([*cols, c_c]) if cols else c_c
    pattern = sp.csc_matrix((np.ones(r_all.size), (r_all, c_all)), shape=(n, n))
    pattern.sum_duplicates()
    pattern.sort_indices()
    pos = pattern.copy()
    pos.data = np.arange(pattern.nnz, dtype=float)
    def where(r, c):
        if r.size == 0:
            return np.zeros(0, dtype=np.int64)
        return np.asarray(pos[r, c], dtype=np.int64).ravel()
    const = np.zeros(pattern.nnz)
    const[where(r_c, c_c)] = mass_c[r_c, c_c]
    nz = ca.MX(ca.DM(const))
    if pieces:
        r_b, c_b, s_b = (np.concatenate(v) for v in (rows, cols, slots))
        zero = int(max(s.max() for s in slots)) + 1          # index of the zero slot
        v = ca.vertcat(*pieces, ca.MX(ca.DM.zeros(1, 1)))
        p_b = where(r_b, c_b)
        order = np.argsort(p_b, kind="stable")
        p_s, s_s = p_b[order], s_b[order]
        count = np.bincount(p_s, minlength=pattern.nnz)
        first = np.cumsum(count) - count                    # start of each position's run
        rank = np.arange(p_s.size) - first[p_s]
        table = np.full((pattern.nnz, int(count.max())), zero, dtype=np.int64)
        table[p_s, rank] = s_s
        nz = nz + v[table[:, 0].tolist()]
        over = np.flatnonzero(count > 1)
        if over.size:
            extra = v[table[over, 1].tolist()]
            for layer in range(2, table.shape[1]):
                extra = extra + v[table[over, layer].tolist()]
            h = np.full(pattern.nnz, over.size, dtype=np.int64)
            h[over] = np.arange(over.size)
            nz = nz + ca.vertcat(extra, ca.MX(ca.DM.zeros(1, 1)))[h.tolist()]
    spars = ca.Sparsity(n, n, pattern.indptr.tolist(), pattern.indices.tolist())
    return ca.MX(spars, nz)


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
    qs, qds = ca.SX.sym("q", n), ca.SX.sym("qd", n)
    motions = body_motions(list(model.bodies), lay, qs, qds, ca.SX(0, 1), ca.SX(0, 1))
    extra = np.zeros((n, 0)) if extra_inputs is None else np.asarray(extra_inputs, float)
    n_u = len(model.input_names)
    q, qd, u = ca.MX.sym("q", n), ca.MX.sym("qd", n), ca.MX.sym("u", n_u + extra.shape[1])
    mass_c = np.zeros((n, n))
    p, t, f_visc = ca.MX(n, 1), ca.MX(0), ca.MX(n, 1)
    pieces, rows, cols, slots = [], [], [], []      # dense blocks of M and where they go
    offset = 0

    def place(block: ca.MX, r: np.ndarray, c: np.ndarray, mirror: bool) -> None:
        nonlocal offset
        k = r.size * c.size
        rr, cc, ix = np.tile(r, c.size), np.repeat(c, r.size), offset + np.arange(k)
        pieces.append(ca.vec(block))
        rows.extend([rr, cc] if mirror else [rr])
        cols.extend([cc, rr] if mirror else [cc])
        slots.extend([ix, ix] if mirror else [ix])
        offset += k

    for body, inv, mo, (s0, s1) in zip(model.bodies, model.invariants, motions, lay.modal,
                                       strict=True):
        m = s1 - s0
        mass_c[s0:s1, s0:s1] = inv.modal_mass
        eta, eta_d = q[s0:s1], qd[s0:s1]
        jac_sx = ca.jacobian(ca.vertcat(mo.v, mo.w), qds)
        visc = getattr(body, "viscous", None)
        sel = ca.DM(sp.csc_matrix((np.ones(m), (np.arange(m), np.arange(s0, s1))),
                                  shape=(m, n)))
        if jac_sx.nnz() == 0:                       # body at rest: only the constant block
            t += 0.5 * ca.dot(eta_d, ca.mtimes(ca.DM(inv.modal_mass), eta_d)) if m else 0
            if visc is not None and m:
                f_visc += ca.mtimes(sel.T, ca.mtimes(_dm(visc[6:, 6:]), eta_d))
            continue
        idx = np.unique(np.asarray(jac_sx.sparsity().get_col(), dtype=np.int64))
        k = idx.size                                # the ancestors' coordinates J_i acts on
        sel_c = ca.DM(sp.csc_matrix((np.ones(k), (np.arange(k), idx)), shape=(k, n)))
        jd = ca.Function(f"kin_{body.name}", [qs], [ca.densify(jac_sx[:, idx.tolist()])],
                         ["q"], ["J"])(q)           # (6, k) dense
        mrr, mrf = body_mass_function(inv, body.name, omega_cross)(eta)
        place(ca.mtimes(jd.T, ca.mtimes(mrr, jd)), idx, idx, False)
        if m:
            place(ca.mtimes(jd.T, mrf), idx, np.arange(s0, s1), True)
        vr = ca.mtimes(jd, ca.mtimes(sel_c, qd))
        a = ca.mtimes(mrr, vr) + ca.mtimes(mrf, eta_d)
        p += ca.mtimes(sel_c.T, ca.mtimes(jd.T, a)) + ca.mtimes(sel.T, ca.mtimes(mrf.T, vr))
        t += 0.5 * ca.dot(vr, ca.mtimes(mrr, vr)) + ca.dot(vr, ca.mtimes(mrf, eta_d))
        if m:
            t += 0.5 * ca.dot(eta_d, ca.mtimes(ca.DM(inv.modal_mass), eta_d))
        if visc is not None:                        # Rayleigh forces Jᵀ C̄ ξ (eq. IV-28)
            xi = ca.vertcat(vr, eta_d)
            f_visc += ca.mtimes(sel_c.T, ca.mtimes(jd.T, ca.mtimes(_dm(visc[:6]), xi)))
            if m:
                f_visc += ca.mtimes(sel.T, ca.mtimes(_dm(visc[6:]), xi))
    mass = _assemble(n, mass_c, pieces, rows, cols, slots)
    mc = _dm(mass_c)
    p = p + ca.mtimes(mc, qd)
    h = ca.jtimes(p, q, qd) - ca.gradient(t, q) + f_visc
    k_dm, b_dm = _dm(model.stiffness), _dm(model.damping)
    v = 0.5 * ca.dot(q, ca.mtimes(k_dm, q))
    forces = ca.mtimes(model.input_matrix(q), u[:n_u]) if n_u else ca.MX(n, 1)
    if extra.shape[1]:
        forces = forces + ca.mtimes(_dm(extra), u[n_u:])
    rhs = forces - h - ca.mtimes(b_dm, qd) - ca.mtimes(k_dm, q)
    acc = ca.solve(mass, rhs, "ldl")
    xs = ca.MX.sym("x", 2 * n)
    qx, qdx = xs[:n], xs[n:]
    mass_f = ca.Function("mass_matrix", [q], [mass], ["q"], ["M"])
    dyn = ca.Function("dyn_q", [q, qd, u], [ca.vertcat(qd, acc)])
    eng = ca.Function("energy_q", [q, qd], [ca.vertcat(t, v)])
    return {
        "mass_matrix": mass_f,
        "dynamics": ca.Function("dynamics", [xs, u], [dyn(qx, qdx, u)], ["x", "u"], ["xdot"]),
        "energy": ca.Function("energy", [xs], [eng(qx, qdx)], ["x"], ["TV"]),
    }
