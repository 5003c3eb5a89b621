"""One recursive kinematics of a tree of flexible bodies for numpy, CasADi SX and CasADi MX.

For a child i of parent p with joint point s (parent frame), parent modal rows
Φ_J = [U_J; Θ_J] (6, m_p) there and joint angles α (free coordinates, driven inputs θ or
zero), all vectors in body components (eqs. III-15/16, A-24/25):

    ξ_i = A_i ξ_p + B_i Φ_J η̇_p + E_i α̇                          (forward pass)
    A_i = [[C_iᵀ, −C_iᵀ [r×]], [0, C_nrᵀ C_defᵀ]],   B_i = [[C_iᵀ, 0], [0, C_nrᵀ E_xyz(θ_J)]]
    E_i = [0; E_xyz(α)],   r = s + U_J η_p,   C_nr = C_nom C_rot(α),   C_i = C_def(θ_J) C_nr

so J_i = ∂ξ_i/∂q̇ = [A_i J_p, B_i Φ_J, E_i] on the columns (parent's, parent's η, own free
axes; those passes — Jacobians, velocities, poses, wrenches — are
:mod:`cmsgen.symbolic.jacobians`). A free root has ξ_0 = J_0 q̇[0:6],
J_0 = blockdiag(R_0ᵀ, C_nomᵀ E(φ)),
R_0 = C(φ) C_nom (eq. IV-3); a locked root is at rest. Poses: r_i = r_p + R_p r,
R_i = R_p C_i. Generalised forces of body wrenches f_i come from the backward pass

    Σ_i J_iᵀ f_i:   f̂_i = f_i + Σ_children A_cᵀ f̂_c,   pieces E_iᵀ f̂_i, Φ_Jᵀ B_iᵀ f̂_i, J_0ᵀ f̂_0.

``bodies`` are :class:`~cmsgen.symbolic.BodyData` or their kinematic part,
:class:`~cmsgen.symbolic.bodies.Link`. The algorithm is written once over the operations of
:mod:`cmsgen.symbolic.scalars`; the scalar type of ``q`` picks them: numpy float arrays
(model D and the linear models: :mod:`cmsgen.synthesis.reduced`), CasADi SX (the symbolic
model: :mod:`cmsgen.symbolic.kinematics`) or CasADi MX (generated code:
:mod:`cmsgen.export.dynamics.structured`; there the maps of each body are one nested SX function
``jmap_b<index>``, and the products J_i = [A_i J_p, B_i Φ_J, E_i] of M are formed in the
assembly kernel of :mod:`cmsgen.export.emit.kernel_plans`). The numpy path loops over
bodies only, never over FE nodes or DOFs.

Coordinates: every model of the package uses one order, instance by instance, root first
(:func:`cmsgen.symbolic.kinematics.make_layout`): the root's rigid coordinates (a free
root: X, φ), its η, then for each child its free joint axes followed by its η. Where a
body's coordinates sit is the ``layout`` (``root_rigid``, ``joint``, ``modal``); the
recursion itself never assumes an order.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, NamedTuple

import casadi as ca
import numpy as np

from cmsgen.errors import ModelError
from cmsgen.symbolic.bodies import BodyData, Link
from cmsgen.symbolic.scalars import backend, body_function_name, skew

Tree = Sequence[Link] | Sequence[BodyData]

__all__ = ["Junction", "Tree", "junctions"]


class Junction(NamedTuple):
    """The forward-pass maps of one moving body (module docstring).

    ``a`` A_i (None for the root), ``b`` B_i (None where the parent is rigid at the joint),
    ``e`` (6, k) on its free coordinates ``free`` (q indices; the root: J_0 on its rigid
    coordinates), ``ed`` (6, d) on its driven axes ``driven`` (θ indices), ``rotation`` C_i
    (root: R_0) and ``arm`` r (root: X); the last two are None in the MX form.
    """

    a: Any
    b: Any
    e: Any
    free: np.ndarray
    ed: Any
    driven: np.ndarray
    rotation: Any
    arm: Any


def _angles(ops, row, q, th):
    """α (3,): the joint angles of one body (free: q, driven: θ, locked: 0)."""
    return ops.vector([q[k] if kind == "free" else th[k] if kind == "driven" else 0.0
                       for kind, k in row])


def _child(ops, layout, body, i: int, q, th) -> Junction:
    """A_i, B_i, E_i, C_i and r of child i (module docstring)."""
    p0, p1 = layout.modal[body.parent]
    row = layout.joint[i]
    alpha = _angles(ops, row, q, th)
    c_nr = ops.mm(ops.const(body.orientation), ops.dcm("xyz", alpha))
    arm = ops.const(body.joint_position)
    c_def = rate_j = None
    if body.parent_node_modes is not None and p1 > p0:
        eta_p = q[p0:p1]
        arm = arm + ops.mm(ops.const(body.parent_node_modes[:3]), eta_p)
        th_j = ops.mm(ops.const(body.parent_node_modes[3:]), eta_p)
        c_def = ops.dcm("xyz", th_j)
        rate_j = ops.rate("xyz", th_j)
    c_i = c_nr if c_def is None else ops.mm(c_def, c_nr)
    w_p = c_nr.T if c_def is None else ops.mm(c_nr.T, c_def.T)
    z3 = ops.zeros(3, 3)
    a = ops.block([[c_i.T, ops.mm(-c_i.T, skew(ops, arm))], [z3, w_p]])
    b = None if rate_j is None else ops.block([[c_i.T, z3], [z3, ops.mm(c_nr.T, rate_j)]])
    rate = ops.rate("xyz", alpha)
    cols = {kind: [j for j, (kd, _) in enumerate(row) if kd == kind] for kind in
            ("free", "driven")}
    e = {kind: ops.block([[ops.zeros(3, len(c))], [rate[:, c]]]) if c else ops.zeros(6, 0)
         for kind, c in cols.items()}
    idx = {kind: np.array([row[j][1] for j in c], dtype=np.int64) for kind, c in cols.items()}
    return Junction(a, b, e["free"], idx["free"], e["driven"], idx["driven"], c_i, arm)


def _root(ops, layout, body, q) -> Junction | None:
    """J_0 = blockdiag(R_0ᵀ, C_nomᵀ E(φ)) of a free root (None: locked)."""
    if layout.root_rigid is None:
        return None
    c_nom = ops.const(body.orientation)
    phi = q[3:6]
    rot = ops.mm(ops.dcm(body.euler_sequence, phi), c_nom)
    w = ops.mm(c_nom.T, ops.rate(body.euler_sequence, phi))
    z3 = ops.zeros(3, 3)
    j0 = ops.block([[rot.T, z3], [z3, w]])
    return Junction(None, None, j0, np.arange(6, dtype=np.int64), ops.zeros(6, 0),
                    np.zeros(0, dtype=np.int64), rot, q[0:3])


def junctions(bodies: Tree, layout, q, th=None) -> list[Junction | None]:
    """Forward pass: the :class:`Junction` of every body (None for a locked root), in the
    scalar type of ``q`` (module docstring). ``th`` are the driven angles (not for MX).

    Examples
    --------
    >>> links = [Link("hub", None, np.zeros(3), None, np.eye(3)),
    ...          Link("arm", 0, np.array([1.0, 0, 0]), None, np.eye(3))]
    >>> from cmsgen.symbolic.kinematics import Layout
    >>> lay = Layout(("hub:rot_z",), (), None, ((("locked", -1),) * 3,
    ...              (("locked", -1), ("locked", -1), ("free", 0))), ((1, 1), (1, 1)))
    >>> jn = junctions(links, lay, np.zeros(1))
    >>> jn[0] is None, jn[1].a[1, 5], jn[1].e[:, 0].tolist()   # v_y = −(r × ω)_y = ω_z
    (True, 1.0, [0.0, 0.0, 0.0, 0.0, 0.0, 1.0])
    """
    if isinstance(q, ca.MX):
        return _mx_junctions(bodies, layout, q)
    ops = backend(q)
    if not isinstance(q, ca.SX):
        q = np.asarray(q, dtype=float)
    out: list[Junction | None] = []
    for i, body in enumerate(bodies):
        out.append(_root(ops, layout, body, q) if body.parent is None
                   else _child(ops, layout, body, i, q, th))
    return out


def _mx_junctions(bodies: Tree, layout, q: ca.MX) -> list[Junction | None]:
    """The SX maps of every body as one nested function ``jmap_b<index>`` of q, called on q
    (named by the body's index: any instance name the loader accepts, ``c-2`` or ``arm__x``,
    would not be a valid CasADi function name)."""
    if layout.n_driven:
        raise ModelError("the MX kinematics takes no driven axes (driven: "
                         f"{', '.join(layout.driven_names)})")
    qs = ca.SX.sym("q", layout.n_q)
    out: list[Junction | None] = []
    for i, jn in enumerate(junctions(bodies, layout, qs, ca.SX(0, 1))):
        if jn is None:
            out.append(None)
            continue
        mats = [m for m in (jn.a, jn.b, jn.e) if m is not None]
        f = ca.Function(body_function_name("jmap", i), [qs], [ca.densify(m) for m in mats])
        vals = iter(f.call([q]))
        a, b = (None if m is None else next(vals) for m in (jn.a, jn.b))
        out.append(Junction(a, b, next(vals), jn.free, ca.MX(6, 0), jn.driven, None, None))
    return out
