"""Recursive floating-frame kinematics of a tree of flexible bodies (eqs. III-13…III-16, A-24/25).

For a child ``i`` of parent ``p`` with joint point ``s`` (parent frame) and parent modal
rows ``[U_J; Θ_J]`` there, all vectors in body-frame components:

    w   = v_p + ω_p × (s + U_J η_p) + U_J η̇_p                 (joint point, parent frame)
    C_i = C_def(Θ_J η_p) C_nom C_rot(α)
    v_i = C_iᵀ w                                               (eq. III-15)
    ω_i = (C_nom C_rot)ᵀ (C_defᵀ ω_p + E_xyz(θ_J) θ̇_J) + E_xyz(α) α̇   (eq. III-16)

with α the joint angles (coordinates, prescribed inputs or zero).  A free root has
``v_0 = R_0ᵀ Ẋ``, ``ω_0 = C_nomᵀ E(φ) φ̇`` and ``R_0 = C(φ) C_nom`` (eq. IV-3); a locked
root is at rest.  Positions: ``r_i = r_p + R_p (s + U_J η_p)``, ``R_i = R_p C_i``.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca

from cmsgen.symbolic.bodies import BodyData, check_tree
from cmsgen.symbolic.rotations import casadi_dcm, casadi_rate_matrix

__all__ = ["BodyMotion", "Layout", "body_motions", "make_layout"]

_AXES = "xyz"


@dataclass(frozen=True)
class Layout:
    """Where each body's variables sit in q (generalised coordinates) and θ (driven angles).

    ``joint[i][k]`` is ``("free", index in q)``, ``("driven", index in θ)`` or
    ``("locked", -1)`` for axis k of body i; ``modal[i]`` is the (start, stop) of η_i in q.

    Examples
    --------
    >>> Layout(("a:eta1",), (), None, ((("locked", -1),) * 3,), ((0, 1),)).n_q
    1
    """

    names: tuple[str, ...]
    driven_names: tuple[str, ...]
    root_rigid: tuple[int, int] | None
    joint: tuple[tuple[tuple[str, int], ...], ...]
    modal: tuple[tuple[int, int], ...]

    @property
    def n_q(self) -> int:
        """Number of generalised coordinates."""
        return len(self.names)

    @property
    def n_driven(self) -> int:
        """Number of driven (rheonomic) joint angles."""
        return len(self.driven_names)


def make_layout(bodies: list[BodyData]) -> Layout:
    """Coordinate layout: root rigid (pos_x…phi3), then joint angles, then modal coordinates.

    Examples
    --------
    >>> import numpy as np, scipy.sparse as sp
    >>> b = BodyData("hub", None, np.zeros(3), None, np.eye(3), ("free",) * 3,
    ...              sp.identity(6, format="csr"), sp.csr_matrix((6, 6)),
    ...              np.zeros((1, 3)), np.zeros((6, 0)))
    >>> make_layout([b]).names
    ('hub:pos_x', 'hub:pos_y', 'hub:pos_z', 'hub:phi1', 'hub:phi2', 'hub:phi3')
    """
    check_tree(bodies)
    names: list[str] = []
    driven: list[str] = []
    root = bodies[0]
    root_rigid = None
    if root.axes[0] == "free":
        names += [f"{root.name}:pos_{a}" for a in _AXES]
        names += [f"{root.name}:phi{k}" for k in (1, 2, 3)]
        root_rigid = (0, 6)
    joint: list[tuple[tuple[str, int], ...]] = [(("locked", -1),) * 3]
    for b in bodies[1:]:
        row = []
        for axis, kind in zip(_AXES, b.axes, strict=True):
            if kind == "free":
                row.append(("free", len(names)))
                names.append(f"{b.name}:rot_{axis}")
            elif kind == "driven":
                row.append(("driven", len(driven)))
                driven.append(f"{b.name}:rot_{axis}")
            else:
                row.append(("locked", -1))
        joint.append(tuple(row))
    modal = []
    for b in bodies:
        start = len(names)
        names += [f"{b.name}:eta{j + 1}" for j in range(b.n_modes)]
        modal.append((start, len(names)))
    return Layout(tuple(names), tuple(driven), root_rigid, tuple(joint), tuple(modal))


@dataclass(frozen=True)
class BodyMotion:
    """Symbolic state of one body frame: velocities in body components, pose in inertial."""

    v: ca.SX            # (3,) origin velocity, body components
    w: ca.SX            # (3,) angular velocity, body components
    eta: ca.SX          # (m,) modal coordinates
    eta_dot: ca.SX      # (m,)
    r: ca.SX            # (3,) origin position, inertial
    R: ca.SX            # (3, 3) v_inertial = R v_body


def _segment(x: ca.SX, start: int, stop: int) -> ca.SX:
    """Column x[start:stop]; empty (0, 1) when stop == start (CasADi slices 1×1 to (1, 0))."""
    return x[start:stop] if stop > start else ca.SX(0, 1)


def _joint_angles(row: tuple[tuple[str, int], ...], q: ca.SX, qd: ca.SX, th: ca.SX,
                  thd: ca.SX) -> tuple[ca.SX, ca.SX]:
    a, ad = [], []
    for kind, k in row:
        if kind == "free":
            a.append(q[k])
            ad.append(qd[k])
        elif kind == "driven":
            a.append(th[k])
            ad.append(thd[k])
        else:
            a.append(ca.SX(0))
            ad.append(ca.SX(0))
    return ca.vertcat(*a), ca.vertcat(*ad)


def body_motions(bodies: list[BodyData], layout: Layout, q: ca.SX, qd: ca.SX,
                 th: ca.SX, thd: ca.SX) -> list[BodyMotion]:
    """Recursive velocities and poses of every body frame (module docstring equations).

    Parameters
    ----------
    bodies : list of BodyData
        The tree, root first.
    layout : Layout
        From :func:`make_layout`.
    q, qd : SX (n_q,)
        Generalised coordinates and rates.
    th, thd : SX (n_driven,)
        Driven joint angles and their rates.

    Examples
    --------
    >>> import numpy as np, scipy.sparse as sp
    >>> b = BodyData("hub", None, np.zeros(3), None, np.eye(3), ("free",) * 3,
    ...              sp.identity(6, format="csr"), sp.csr_matrix((6, 6)),
    ...              np.zeros((1, 3)), np.zeros((6, 0)))
    >>> q, qd = ca.SX.sym("q", 6), ca.SX.sym("qd", 6)
    >>> mo = body_motions([b], make_layout([b]), q, qd, ca.SX(0, 1), ca.SX(0, 1))
    >>> ca.Function("w", [q, qd], [mo[0].w])(np.zeros(6), [0, 0, 0, 1, 2, 3]).T
    DM([[1, 2, 3]])
    """
    out: list[BodyMotion] = []
    for i, b in enumerate(bodies):
        s0, s1 = layout.modal[i]
        eta, eta_d = _segment(q, s0, s1), _segment(qd, s0, s1)
        if b.parent is None:
            c_nom = ca.DM(b.orientation)
            if layout.root_rigid is None:
                zero = ca.SX.zeros(3)
                out.append(BodyMotion(zero, zero, eta, eta_d, zero, ca.SX(c_nom)))
                continue
            phi, phid = q[3:6], qd[3:6]
            rot = casadi_dcm(b.euler_sequence, phi) @ c_nom
            w = c_nom.T @ (casadi_rate_matrix(b.euler_sequence, phi) @ phid)
            v = rot.T @ qd[0:3]
            out.append(BodyMotion(v, w, eta, eta_d, q[0:3], rot))
            continue
        par = out[b.parent]
        s = ca.DM(b.joint_position)
        c_nom = ca.DM(b.orientation)
        alpha, alpha_d = _joint_angles(layout.joint[i], q, qd, th, thd)
        c_rot = casadi_dcm("xyz", alpha)
        w_rot = casadi_rate_matrix("xyz", alpha) @ alpha_d
        arm = s
        w_in = par.w
        v_joint = par.v + ca.cross(par.w, s)
        c_def = ca.SX.eye(3)
        if b.parent_node_modes is not None and par.eta.numel() > 0:
            u_j = ca.DM(b.parent_node_modes[:3]) @ par.eta
            ud_j = ca.DM(b.parent_node_modes[:3]) @ par.eta_dot
            th_j = ca.DM(b.parent_node_modes[3:]) @ par.eta
            thd_j = ca.DM(b.parent_node_modes[3:]) @ par.eta_dot
            arm = s + u_j
            v_joint = par.v + ca.cross(par.w, arm) + ud_j
            c_def = casadi_dcm("xyz", th_j)
            w_in = c_def.T @ par.w + casadi_rate_matrix("xyz", th_j) @ thd_j
        c_nr = c_nom @ c_rot
        c_i = c_def @ c_nr
        v = c_i.T @ v_joint
        w = c_nr.T @ w_in + w_rot
        r = par.r + par.R @ arm
        out.append(BodyMotion(v, w, eta, eta_d, r, par.R @ c_i))
    return out
