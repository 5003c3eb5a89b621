"""The passes over a tree of flexible bodies that use its joint maps (eqs. III-15/16, A-24/25).

From the forward maps ξ_i = A_i ξ_p + B_i Φ_J η̇_p + E_i α̇ of every joint
(:func:`cmsgen.symbolic.recursion.junctions`, in the scalar type of ``q``: numpy, CasADi SX
or MX):

- the body Jacobians J_i = ∂ξ_i/∂q̇ = [A_i J_p, B_i Φ_J, E_i] (:func:`body_jacobians`,
  dense: :func:`dense_jacobian`);
- the body velocities ξ_i (:func:`body_velocities`) and poses r_i = r_p + R_p r,
  R_i = R_p C_i (:func:`body_poses`);
- the generalised forces Σ_i J_iᵀ f_i of body wrenches by the backward pass
  f̂_i = f_i + Σ_children A_cᵀ f̂_c (:func:`project_wrenches`).

They loop over bodies only, never over FE nodes or DOFs.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from cmsgen.symbolic.recursion import Junction, Tree
from cmsgen.symbolic.scalars import backend

__all__ = ["BodyJacobian", "body_jacobians", "body_poses", "body_velocities", "dense_jacobian",
           "project_wrenches"]


class BodyJacobian(NamedTuple):
    """J_i = [J^P, J^E] (6, p + a): columns ``parent`` (parent chain and parent's η, q
    indices) and ``joint`` (own free joint axes); a free root's J_0 is its ``jp``."""

    parent: np.ndarray
    jp: Any
    joint: np.ndarray
    je: Any

    def full(self) -> Any:
        """J_i (6, p + a) on the coordinates ``[parent, joint]``."""
        return backend(self.jp).hcat([self.jp, self.je]) if self.joint.size else self.jp


def body_jacobians(bodies: Tree, layout, maps: list[Junction | None]) -> list[BodyJacobian | None]:
    """:class:`BodyJacobian` of every body (None when J_i = 0) from the forward pass ``maps``
    of :func:`~cmsgen.symbolic.recursion.junctions`, in their scalar type (dense blocks).

    Examples
    --------
    >>> from cmsgen.symbolic.bodies import Link
    >>> from cmsgen.symbolic.recursion import junctions
    >>> links = [Link("hub", None, np.zeros(3), None, np.eye(3))]
    >>> from cmsgen.symbolic.kinematics import Layout
    >>> lay = Layout(tuple("abcdef"), (), (0, 6), ((("locked", -1),) * 3,), ((6, 6),))
    >>> import casadi as ca
    >>> jac, = body_jacobians(links, lay, junctions(links, lay, ca.MX.sym("q", 6)))
    >>> jac.parent.tolist(), jac.jp.shape, jac.je.shape
    ([0, 1, 2, 3, 4, 5], (6, 6), (6, 0))
    """
    out: list[BodyJacobian | None] = []
    none = np.zeros(0, dtype=np.int64)
    for body, m in zip(bodies, maps, strict=True):
        if m is None:
            out.append(None)
            continue
        ops = backend(m.e)
        if body.parent is None:
            out.append(BodyJacobian(m.free, m.e, none, ops.zeros(6, 0)))
            continue
        blocks, idx = [], []
        jac_p = out[body.parent]
        if jac_p is not None:
            blocks.append(ops.mm(m.a, jac_p.full()))
            idx.append(np.concatenate([jac_p.parent, jac_p.joint]))
        if m.b is not None:
            p0, p1 = layout.modal[body.parent]
            blocks.append(ops.mm(m.b, ops.const(body.parent_node_modes)))
            idx.append(np.arange(p0, p1, dtype=np.int64))
        if not blocks and not m.free.size:
            out.append(None)
            continue
        jp = ops.hcat(blocks) if blocks else ops.zeros(6, 0)
        out.append(BodyJacobian(np.concatenate(idx) if idx else none, jp, m.free,
                                m.e if m.free.size else ops.zeros(6, 0)))
    return out


def dense_jacobian(jac: BodyJacobian | None, n: int, like: Any = None) -> Any:
    """J_i (6, n) on all n coordinates (zeros where J_i is None; ``like`` then gives the
    scalar type). numpy or SX.

    Examples
    --------
    >>> j = BodyJacobian(np.array([2]), np.ones((6, 1)), np.zeros(0, int), np.zeros((6, 0)))
    >>> dense_jacobian(j, 3)[0].tolist()
    [0.0, 0.0, 1.0]
    """
    ops = backend(like if jac is None else jac.jp)
    out = ops.zeros(6, n)
    if jac is not None:
        idx = np.concatenate([jac.parent, jac.joint])
        if idx.size:
            out[:, [int(k) for k in idx]] = jac.full()
    return out


def body_velocities(bodies: Tree, layout, maps: list[Junction | None], qd, thd=None) -> list:
    """ξ_i = A_i ξ_p + B_i (Φ_J η̇_p) + E_i α̇ (6,) of every body (module docstring), in the
    scalar type of ``maps``; None for a body at rest. ``thd`` the driven rates.

    Examples
    --------
    >>> from cmsgen.symbolic.bodies import Link
    >>> from cmsgen.symbolic.recursion import junctions
    >>> links = [Link("hub", None, np.zeros(3), None, np.eye(3))]
    >>> from cmsgen.symbolic.kinematics import Layout
    >>> lay = Layout(tuple("abcdef"), (), (0, 6), ((("locked", -1),) * 3,), ((6, 6),))
    >>> qd = np.arange(1.0, 7.0)
    >>> body_velocities(links, lay, junctions(links, lay, np.zeros(6)), qd)[0].tolist()
    [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
    """
    out: list = []
    for body, m in zip(bodies, maps, strict=True):
        if m is None:
            out.append(None)
            continue
        ops = backend(m.e)
        terms = []
        if body.parent is not None and out[body.parent] is not None:
            terms.append(ops.mm(m.a, out[body.parent]))
        if body.parent is not None and m.b is not None:
            p0, p1 = layout.modal[body.parent]
            terms.append(ops.mm(m.b, ops.mm(ops.const(body.parent_node_modes), qd[p0:p1])))
        if m.free.size:
            terms.append(ops.mm(m.e, ops.take(qd, m.free)))
        if m.driven.size:
            terms.append(ops.mm(m.ed, ops.take(thd, m.driven)))
        out.append(sum(terms[1:], terms[0]) if terms else None)
    return out


def body_poses(bodies: Tree, maps: list[Junction | None], q) -> list[tuple[Any, Any]]:
    """(r_i (3,), R_i (3, 3)) of every body frame, inertial (module docstring), in the
    scalar type of ``q`` (numpy or SX). A locked root sits at the origin, R_0 = C_nom.

    Examples
    --------
    >>> from cmsgen.symbolic.bodies import Link
    >>> from cmsgen.symbolic.recursion import junctions
    >>> links = [Link("hub", None, np.zeros(3), None, np.eye(3)),
    ...          Link("arm", 0, np.array([1.0, 0, 0]), None, np.eye(3))]
    >>> from cmsgen.symbolic.kinematics import Layout
    >>> lay = Layout((), (), None, ((("locked", -1),) * 3,) * 2, ((0, 0), (0, 0)))
    >>> q = np.zeros(0)
    >>> body_poses(links, junctions(links, lay, q), q)[1][0].tolist()
    [1.0, 0.0, 0.0]
    """
    ops = backend(q)
    out: list[tuple[Any, Any]] = []
    for body, m in zip(bodies, maps, strict=True):
        if body.parent is None:
            out.append((ops.vzeros(3), ops.const(body.orientation)) if m is None
                       else (m.arm, m.rotation))
            continue
        r_p, rot_p = out[body.parent]
        out.append((r_p + ops.mm(rot_p, m.arm), ops.mm(rot_p, m.rotation)))
    return out


def project_wrenches(bodies: Tree, layout, maps: list[Junction | None], wrenches: list
                     ) -> list[tuple[np.ndarray, Any]]:
    """Σ_i J_iᵀ f_i by the backward pass f̂_i = f_i + Σ_children A_cᵀ f̂_c, with the pieces
    E_iᵀ f̂_i (own joint axes), Φ_Jᵀ B_iᵀ f̂_i (parent's η) and J_0ᵀ f̂_0 (free root):
    ``(indices, values)`` to scatter-add (6-vector operations only).

    Examples
    --------
    >>> from cmsgen.symbolic.bodies import Link
    >>> from cmsgen.symbolic.recursion import junctions
    >>> links = [Link("hub", None, np.zeros(3), None, np.eye(3))]
    >>> from cmsgen.symbolic.kinematics import Layout
    >>> lay = Layout(tuple("abcdef"), (), (0, 6), ((("locked", -1),) * 3,), ((6, 6),))
    >>> (idx, v), = project_wrenches(links, lay, junctions(links, lay, np.zeros(6)),
    ...                              [np.arange(1.0, 7.0)])
    >>> idx.tolist(), v.tolist()
    ([0, 1, 2, 3, 4, 5], [1.0, 2.0, 3.0, 4.0, 5.0, 6.0])
    """
    acc: list = list(wrenches)
    out: list[tuple[np.ndarray, Any]] = []
    for i in reversed(range(len(bodies))):
        body, f, m = bodies[i], acc[i], maps[i]
        if f is None or m is None:
            continue
        ops = backend(m.e)
        if body.parent is None:
            out.append((m.free, ops.mm(m.e.T, f)))
            continue
        if m.free.size:
            out.append((m.free, ops.mm(m.e.T, f)))
        if m.b is not None:
            p0, p1 = layout.modal[body.parent]
            out.append((np.arange(p0, p1, dtype=np.int64),
                        ops.mm(ops.const(body.parent_node_modes).T, ops.mm(m.b.T, f))))
        if maps[body.parent] is not None:
            up = ops.mm(m.a.T, f)
            acc[body.parent] = up if acc[body.parent] is None else acc[body.parent] + up
    return out
