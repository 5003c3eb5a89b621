"""Where the coordinates of a tree of flexible bodies sit, and its motion in SX.

The layout (:func:`make_layout`) is the one coordinate order of the package, instance by
instance, root first:

    q = [X, φ (free root) | η_root | α_1 (free axes of child 1) | η_1 | α_2 | η_2 | …]

the order of model D (:mod:`cmsgen.synthesis.reduced`), so the symbolic model, model D, the
linear models and the generated code index q alike. :func:`body_motions` evaluates the
recursive kinematics of :mod:`cmsgen.symbolic.recursion` (eqs. III-13…III-16, A-24/25) in
SX: velocities v_i, ω_i in body components, poses r_i, R_i (inertial) and the Jacobians
∂[v_i; ω_i; η̇_i]/∂q̇.

The layout also names the coordinates (:func:`coordinate_layout`, the one naming of every
export: ``cmsgen ss``, ``cmsgen codegen``'s ``<name>.json``, the FMU's variables):
``ROOT:pos_x`` … ``ROOT:phi3`` (a free root), ``INSTANCE:rot_AXIS`` (a free joint axis),
``INSTANCE:eta1`` … (its elastic coordinates); the states x = [q; q̇] add ``NAME_dot``. A driven
axis is no coordinate: its prescribed angle, rate and acceleration are ``INSTANCE:rot_AXIS``,
``…:rate`` and ``…:acc`` (:func:`rheonomic_names`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

import casadi as ca
import numpy as np
import scipy.sparse as sp

from cmsgen.symbolic.bodies import BodyData, check_tree
from cmsgen.symbolic.jacobians import (
    body_jacobians,
    body_poses,
    body_velocities,
    dense_jacobian,
)
from cmsgen.symbolic.recursion import junctions

__all__ = ["BodyMotion", "Coordinates", "Layout", "body_motions", "coordinate_layout",
           "joint_name", "make_layout", "rheonomic_names"]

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


class Coordinates(NamedTuple):
    """What the layout reads of a body: its ``name``, the kinds of its joint ``axes`` x, y, z
    (``"free"``, ``"driven"``, ``"locked"``; the root's ``"free"`` or ``"locked"``) and its
    number of elastic coordinates ``n_modes`` (:class:`~cmsgen.symbolic.bodies.BodyData`
    has the same three)."""

    name: str
    axes: tuple[str, ...]
    n_modes: int


def joint_name(instance: str, axis: str) -> str:
    """The name of the joint angle about ``axis`` of ``instance`` (a coordinate if free, a
    prescribed angle if driven).

    Examples
    --------
    >>> joint_name("panel", "z")
    'panel:rot_z'
    """
    return f"{instance}:rot_{axis}"


def rheonomic_names(driven: Sequence[str]) -> tuple[str, ...]:
    """Names of r = [θ; θ̇; θ̈] of the driven angles ``driven`` (their :func:`joint_name`).

    Examples
    --------
    >>> rheonomic_names(["arm:rot_z"])
    ('arm:rot_z', 'arm:rot_z:rate', 'arm:rot_z:acc')
    """
    return (*driven, *(f"{a}:rate" for a in driven), *(f"{a}:acc" for a in driven))


def coordinate_layout(bodies: Sequence[Coordinates] | Sequence[BodyData]) -> Layout:
    """Coordinate layout and names of ``bodies`` (root first; module docstring), reading
    only their name, axes and number of modes: the one order and naming of every model
    (model D's, the symbolic model's, the exports').

    Examples
    --------
    >>> coordinate_layout([Coordinates("a", ("locked",) * 3, 1),
    ...                    Coordinates("b", ("free", "locked", "driven"), 2)]).names
    ('a:eta1', 'b:rot_x', 'b:eta1', 'b:eta2')
    """
    names: list[str] = []
    driven: list[str] = []
    root = bodies[0]
    root_rigid = None
    if root.axes[0] == "free":
        names += [f"{root.name}:pos_{a}" for a in _AXES]
        names += [f"{root.name}:phi{k}" for k in (1, 2, 3)]
        root_rigid = (0, 6)
    joint: list[tuple[tuple[str, int], ...]] = []
    modal = []
    for i, b in enumerate(bodies):
        row = []
        for axis, kind in zip(_AXES, b.axes, strict=True):
            if i and kind == "free":
                row.append(("free", len(names)))
                names.append(joint_name(b.name, axis))
            elif i and kind == "driven":
                row.append(("driven", len(driven)))
                driven.append(joint_name(b.name, axis))
            else:
                row.append(("locked", -1))
        joint.append(tuple(row))
        start = len(names)
        names += [f"{b.name}:eta{j + 1}" for j in range(b.n_modes)]
        modal.append((start, len(names)))
    return Layout(tuple(names), tuple(driven), root_rigid, tuple(joint), tuple(modal))


def make_layout(bodies: list[BodyData]) -> Layout:
    """Coordinate layout of a checked tree (:func:`~cmsgen.symbolic.bodies.check_tree`),
    the one order of every model (model D's too): instance by instance, root first, each
    its frame coordinates (the root: pos_x…phi3 if free; a child: its free joint axes, x
    before y before z) followed by its modal coordinates (:func:`coordinate_layout`).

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
    return coordinate_layout(bodies)


@dataclass(frozen=True)
class BodyMotion:
    """Symbolic state of one body frame: velocities in body components, pose in inertial,
    and ``jacobian`` ∂[v; ω; η̇]/∂q̇ (6 + m, n_q)."""

    v: ca.SX            # (3,) origin velocity, body components
    w: ca.SX            # (3,) angular velocity, body components
    eta: ca.SX          # (m,) modal coordinates
    eta_dot: ca.SX      # (m,)
    r: ca.SX            # (3,) origin position, inertial
    R: ca.SX            # (3, 3) v_inertial = R v_body
    jacobian: ca.SX     # (6 + m, n_q)


def _segment(x: ca.SX, start: int, stop: int) -> ca.SX:
    """Column x[start:stop]; empty (0, 1) when stop == start (CasADi slices 1×1 to (1, 0))."""
    return x[start:stop] if stop > start else ca.SX(0, 1)


def body_motions(bodies: list[BodyData], layout: Layout, q: ca.SX, qd: ca.SX,
                 th: ca.SX, thd: ca.SX) -> list[BodyMotion]:
    """Velocities, poses and Jacobians of every body frame: the recursion of
    :mod:`cmsgen.symbolic.recursion` in SX (module docstring equations).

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
    n = layout.n_q
    maps = junctions(bodies, layout, q, th)
    jacs = body_jacobians(bodies, layout, maps)
    xis = body_velocities(bodies, layout, maps, qd, thd)
    poses = body_poses(bodies, maps, q)
    out: list[BodyMotion] = []
    for i, (jac, xi, (r, rot)) in enumerate(zip(jacs, xis, poses, strict=True)):
        s0, s1 = layout.modal[i]
        xi = ca.SX.zeros(6) if xi is None else xi
        sel = np.zeros((s1 - s0, n))
        sel[np.arange(s1 - s0), np.arange(s0, s1)] = 1.0
        j_full = ca.vertcat(dense_jacobian(jac, n, like=q), ca.SX(ca.DM(sp.csr_matrix(sel))))
        out.append(BodyMotion(xi[:3], xi[3:], _segment(q, s0, s1), _segment(qd, s0, s1),
                              r, ca.SX(rot), j_full))
    return out
