"""Body Jacobians J_i = ∂ξ_i/∂q̇ built recursively from small junction maps (eqs. III-15/16).

For a child i of parent p the kinematics of :mod:`cmsgen.symbolic.kinematics` are linear
in the velocities,

    ξ_i = A_i ξ_p + B_i Φ_J η̇_p + E_i α̇,       Φ_J = [U_J; Θ_J] (6, m_p), constant
    A_i = [[C_iᵀ, −C_iᵀ [r×]], [0, C_nrᵀ C_defᵀ]],   B_i = [[C_iᵀ, 0], [0, C_nrᵀ E_xyz(θ_J)]]
    E_i = [0; E_xyz(α)[:, free axes]],        r = s + U_J η_p,  C_i = C_def C_nr,

so J_i = [A_i J_p, B_i Φ_J, E_i] on the columns (parent's, parent's η, own joint axes).
Only the 6 × 6 maps A_i, B_i and E_i are configuration-dependent scalar (SX) code; the
products with J_p and with the constant modal rows Φ_J are dense matrix products. A free
root has J_0 = blockdiag(R_0ᵀ, C_nomᵀ E(φ)) on its rigid coordinates (eq. IV-3).
"""

from __future__ import annotations

from typing import NamedTuple

import casadi as ca
import numpy as np

from cmsgen.symbolic.rotations import casadi_dcm, casadi_rate_matrix

__all__ = ["BodyJacobian", "body_jacobians", "body_velocities", "project_wrenches"]


class BodyJacobian(NamedTuple):
    """J_i = [J^P, J^E] (6, p + a): columns ``parent`` (parent chain and parent's η) and
    ``joint`` (own free joint axes)."""

    parent: np.ndarray
    jp: ca.MX
    joint: np.ndarray
    je: ca.MX

    def full(self) -> ca.MX:
        """J_i (6, p + a) on the coordinates ``[parent, joint]``."""
        return ca.horzcat(self.jp, self.je) if self.joint.size else self.jp


def _skew(r: ca.SX) -> ca.SX:
    """[r×] (3, 3): [r×] w = r × w."""
    return ca.vertcat(ca.horzcat(0, -r[2], r[1]), ca.horzcat(r[2], 0, -r[0]),
                      ca.horzcat(-r[1], r[0], 0))


def _maps(model, i: int, qs: ca.SX) -> tuple[ca.SX, ca.SX | None, ca.SX, list[int]]:
    """(A_i, B_i or None, E_i, own free joint coordinates) of child i, SX in qs."""
    lay, body = model.layout, model.bodies[i]
    par = body.parent
    p0, p1 = lay.modal[par]
    angles, free = [], []
    for kind, k in lay.joint[i]:
        angles.append(qs[k] if kind == "free" else ca.SX(0))
        if kind == "free":
            free.append(k)
    alpha = ca.vertcat(*angles)
    c_nr = ca.DM(body.orientation) @ casadi_dcm("xyz", alpha)
    arm = ca.SX(ca.DM(body.joint_position))
    c_def, rate_j = ca.SX.eye(3), None
    if body.parent_node_modes is not None and p1 > p0:
        eta_p = qs[p0:p1]
        arm = arm + ca.DM(body.parent_node_modes[:3]) @ eta_p
        th_j = ca.DM(body.parent_node_modes[3:]) @ eta_p
        c_def = casadi_dcm("xyz", th_j)
        rate_j = casadi_rate_matrix("xyz", th_j)
    c_i = c_def @ c_nr
    z3 = ca.SX.zeros(3, 3)
    a = ca.vertcat(ca.horzcat(c_i.T, -c_i.T @ _skew(arm)), ca.horzcat(z3, c_nr.T @ c_def.T))
    b = None
    if rate_j is not None:
        b = ca.vertcat(ca.horzcat(c_i.T, z3), ca.horzcat(z3, c_nr.T @ rate_j))
    rate = casadi_rate_matrix("xyz", alpha)
    cols = [j for j, (kind, _) in enumerate(lay.joint[i]) if kind == "free"]
    e = ca.vertcat(ca.SX.zeros(3, len(cols)), rate[:, cols]) if cols else ca.SX(6, 0)
    return a, b, e, free


def body_jacobians(model, q: ca.MX, maps: list | None = None) -> list[BodyJacobian | None]:
    """:class:`BodyJacobian` of every body (None when J_i = 0), dense MX blocks.

    ``maps``, if given, receives per body the MX values ``[J_0]`` (root) or ``[A_i, (B_i,)
    E_i]`` for :func:`body_velocities`.

    Examples
    --------
    >>> import scipy.sparse as sp
    >>> from cmsgen.symbolic import BodyData, build_model
    >>> b = BodyData("hub", None, np.zeros(3), None, np.eye(3), ("free",) * 3,
    ...              sp.identity(6, format="csr"), sp.csr_matrix((6, 6)),
    ...              np.zeros((1, 3)), np.zeros((6, 0)))
    >>> jac = body_jacobians(build_model([b]), ca.MX.sym("q", 6))[0]
    >>> jac.parent.tolist(), jac.jp.shape, jac.je.shape
    ([0, 1, 2, 3, 4, 5], (6, 6), (6, 0))
    """
    lay = model.layout
    n = lay.n_q
    qs = ca.SX.sym("q", n)
    out: list[BodyJacobian | None] = []
    none = np.zeros(0, dtype=np.int64)
    for i, body in enumerate(model.bodies):
        if body.parent is None:
            if lay.root_rigid is None:
                out.append(None)
                if maps is not None:
                    maps.append(None)
                continue
            c_nom = ca.DM(body.orientation)
            phi = qs[3:6]
            rot = casadi_dcm(body.euler_sequence, phi) @ c_nom
            w = c_nom.T @ casadi_rate_matrix(body.euler_sequence, phi)
            j0 = ca.diagcat(rot.T, w)
            jac = ca.Function(f"jmap_{body.name}", [qs], [ca.densify(j0)])(q)
            out.append(BodyJacobian(np.arange(6, dtype=np.int64), jac, none, ca.MX(6, 0)))
            if maps is not None:
                maps.append([jac])
            continue
        a, b, e, free = _maps(model, i, qs)
        p0, p1 = lay.modal[body.parent]
        outs = [ca.densify(a)] + ([ca.densify(b)] if b is not None else []) + [ca.densify(e)]
        vals = ca.Function(f"jmap_{body.name}", [qs], outs)(q)
        if maps is not None:
            maps.append(vals)
        blocks, idx = [], []
        if out[body.parent] is not None:
            jac_p = out[body.parent]
            blocks.append(ca.mtimes(vals[0], jac_p.full()))
            idx.append(np.concatenate([jac_p.parent, jac_p.joint]))
        if b is not None:
            blocks.append(ca.mtimes(vals[1], ca.DM(body.parent_node_modes)))
            idx.append(np.arange(p0, p1, dtype=np.int64))
        if not blocks and not free:
            out.append(None)
            continue
        jp = ca.horzcat(*blocks) if blocks else ca.MX(6, 0)
        par = np.concatenate(idx) if idx else none
        joint = np.array(free, dtype=np.int64)
        out.append(BodyJacobian(par, jp, joint, vals[-1] if free else ca.MX(6, 0)))
    return out



def body_velocities(model, qd: ca.MX, maps: list) -> list[ca.MX | None]:
    """ξ_i = A_i ξ_p + B_i (Φ_J η̇_p) + E_i α̇ (6,) of every body, recursively (module
    docstring), from the ``maps`` filled by :func:`body_jacobians`; None for a body at rest.

    Examples
    --------
    >>> import scipy.sparse as sp
    >>> from cmsgen.symbolic import BodyData, build_model
    >>> b = BodyData("hub", None, np.zeros(3), None, np.eye(3), ("free",) * 3,
    ...              sp.identity(6, format="csr"), sp.csr_matrix((6, 6)),
    ...              np.zeros((1, 3)), np.zeros((6, 0)))
    >>> model, maps = build_model([b]), []
    >>> _ = body_jacobians(model, ca.DM.zeros(6), maps)
    >>> np.array(ca.evalf(body_velocities(model, ca.DM([1, 2, 3, 4, 5, 6]), maps)[0])).ravel()
    array([1., 2., 3., 4., 5., 6.])
    """
    lay = model.layout
    out: list[ca.MX | None] = []
    for i, body in enumerate(model.bodies):
        m = maps[i]
        if body.parent is None:
            out.append(None if m is None else ca.mtimes(m[0], qd[0:6]))
            continue
        p0, p1 = lay.modal[body.parent]
        free = [k for kind, k in lay.joint[i] if kind == "free"]
        has_b = body.parent_node_modes is not None and p1 > p0
        terms = []
        if out[body.parent] is not None:
            terms.append(ca.mtimes(m[0], out[body.parent]))
        if has_b:
            terms.append(ca.mtimes(m[1], ca.mtimes(ca.DM(body.parent_node_modes),
                                                   qd[p0:p1])))
        if free:
            terms.append(ca.mtimes(m[-1], qd[free]))
        out.append(sum(terms[1:], terms[0]) if terms else None)
    return out


def project_wrenches(model, maps: list, wrenches: list[ca.MX | None]
                     ) -> list[tuple[np.ndarray, ca.MX]]:
    """Σ_i J_iᵀ f_i by the backward recursion f̂_i = f_i + Σ_children A_cᵀ f̂_c, with the
    pieces E_iᵀ f̂_i (own joint axes), Φ_Jᵀ B_iᵀ f̂_i (parent's η) and J_0ᵀ f̂_0 (free root):
    ``(indices, values)`` to scatter-add (6-vector operations only).

    Examples
    --------
    >>> import scipy.sparse as sp
    >>> from cmsgen.symbolic import BodyData, build_model
    >>> b = BodyData("hub", None, np.zeros(3), None, np.eye(3), ("free",) * 3,
    ...              sp.identity(6, format="csr"), sp.csr_matrix((6, 6)),
    ...              np.zeros((1, 3)), np.zeros((6, 0)))
    >>> model, maps = build_model([b]), []
    >>> _ = body_jacobians(model, ca.DM.zeros(6), maps)
    >>> (idx, v), = project_wrenches(model, maps, [ca.DM([1, 2, 3, 4, 5, 6])])
    >>> idx.tolist(), np.array(ca.evalf(v)).ravel().tolist()
    ([0, 1, 2, 3, 4, 5], [1.0, 2.0, 3.0, 4.0, 5.0, 6.0])
    """
    lay = model.layout
    acc: list[ca.MX | None] = list(wrenches)
    out: list[tuple[np.ndarray, ca.MX]] = []
    for i in reversed(range(len(model.bodies))):
        body, f, m = model.bodies[i], acc[i], maps[i]
        if f is None or m is None:
            continue
        if body.parent is None:
            out.append((np.arange(6, dtype=np.int64), ca.mtimes(m[0].T, f)))
            continue
        p0, p1 = lay.modal[body.parent]
        free = np.array([k for kind, k in lay.joint[i] if kind == "free"], dtype=np.int64)
        if free.size:
            out.append((free, ca.mtimes(m[-1].T, f)))
        if body.parent_node_modes is not None and p1 > p0:
            out.append((np.arange(p0, p1, dtype=np.int64),
                        ca.mtimes(ca.DM(body.parent_node_modes).T, ca.mtimes(m[1].T, f))))
        if maps[body.parent] is not None:
            up = ca.mtimes(m[0].T, f)
            acc[body.parent] = up if acc[body.parent] is None else acc[body.parent] + up
    return out
