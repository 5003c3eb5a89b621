"""Numeric description of one component instance in the tree of the symbolic model.

Body ``i`` has a floating frame B_i with its origin at the joint node (node coordinates are
relative to it) and nodal DOFs ``x_i = Φ_i η_i`` (thesis eq. IV-18).  A child is attached to
its parent at ``joint_position`` (parent frame); the joint point moves with the parent's
deformation there (rows ``parent_node_modes`` of the parent's Φ, appendix A).  The child's
orientation in the parent frame is (eq. III-15, ``C_i = C_nom C_rot(t)``)

    C_i = C_def(θ_J) C_nom C_rot(α),   C_rot = R_x(α_x) R_y(α_y) R_z(α_z),

with ``θ_J = Θ_J η_parent`` the parent's rotation at the joint node (C_def its exact
rotation, Euler sequence xyz) and ``α_k`` zero (``"locked"``), a generalised coordinate
(``"free"``) or a prescribed input θ(t) (``"driven"``, rheonomic).  The root's axes are all
``"free"`` (free-floating: 3 positions and 3 Euler angles) or all ``"locked"`` (fixed).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from cmsgen.errors import ModelError
from cmsgen.validation import check_shape

__all__ = ["AXIS_KINDS", "BodyData", "Link", "NodeLoad", "check_tree"]

#: Allowed kinds of a joint axis.
AXIS_KINDS: tuple[str, ...] = ("free", "locked", "driven")


@dataclass(frozen=True, eq=False)
class NodeLoad:
    """Force/torque inputs at one node of a body, components in the body frame (V-68…V-72).

    ``dofs`` lists the loaded nodal DOFs (0–5: fx, fy, fz, mx, my, mz); each is one input u_k.

    Examples
    --------
    >>> NodeLoad(body=1, node=3, dofs=(2,)).dofs
    (2,)
    """

    body: int
    node: int
    dofs: tuple[int, ...] = (0, 1, 2, 3, 4, 5)


@dataclass(frozen=True, eq=False)
class Link:
    """The kinematic part of a :class:`BodyData` (the fields :mod:`cmsgen.symbolic.recursion`
    reads): ``parent_node_modes`` (6, m_p) or None, ``orientation`` C_nom.

    Examples
    --------
    >>> Link("arm", 0, np.zeros(3), None, np.eye(3)).euler_sequence
    'xyz'
    """

    name: str
    parent: int | None
    joint_position: np.ndarray
    parent_node_modes: np.ndarray | None
    orientation: np.ndarray
    euler_sequence: str = "xyz"


@dataclass(frozen=True, eq=False)
class BodyData:
    """One flexible (or rigid: ``modes`` with zero columns) component instance.

    Parameters
    ----------
    name : str
        Instance name, used in coordinate names.
    parent : int or None
        Index of the parent body in the body list (None for the root; parents come first).
    joint_position : (3,) array
        Joint point in the parent frame (ignored for the root).
    parent_node_modes : (6, m_parent) array or None
        Parent's modal translations and rotations at the joint node (None: rigid there).
    orientation : (3, 3) array
        Nominal C_nom, v_parent = C v_child (root: initial attitude offset, normally I).
    axes : tuple of 3 str
        Kind of the joint axes x, y, z in the child frame: see :data:`AXIS_KINDS`.
    mass_matrix, stiffness : sparse (6n, 6n)
        Consistent FE matrices in the body frame.
    coords : (n, 3) array
        Node coordinates relative to the frame origin.
    modes : (6n, m) array
        Mode set Φ (with zero motion of the constrained joint DOFs).
    damping : (m, m) array, optional
        Modal viscous damping matrix Φᵀ B Φ (eq. IV-27); default none.
    euler_sequence : str
        Sequence of the root's Euler angles (free root only).
    viscous : (6 + m, 6 + m) array, optional
        Viscous damping of the body velocities ``ξ = [v; ω; η̇]``: Rayleigh function
        ``½ ξᵀ C̄ ξ`` with ``C̄ = Z̄ᵀ C Z̄``, ``Z̄ = [Φ_r | Φ]`` (eqs. IV-26…IV-29; dampers of
        the FE model, which also resist rigid motion); default none.

    Examples
    --------
    >>> b = BodyData("b", None, np.zeros(3), None, np.eye(3), ("free",) * 3,
    ...              sp.identity(6, format="csr"), sp.csr_matrix((6, 6)),
    ...              np.zeros((1, 3)), np.zeros((6, 0)))
    >>> b.n_modes
    0
    """

    name: str
    parent: int | None
    joint_position: np.ndarray
    parent_node_modes: np.ndarray | None
    orientation: np.ndarray
    axes: tuple[str, str, str]
    mass_matrix: sp.csr_matrix
    stiffness: sp.csr_matrix
    coords: np.ndarray
    modes: np.ndarray
    damping: np.ndarray | None = None
    euler_sequence: str = "xyz"
    viscous: np.ndarray | None = None

    def __post_init__(self) -> None:
        xyz = np.asarray(self.coords, dtype=float)
        check_shape(f"{self.name}.coords", xyz, (None, 3))
        n6 = 6 * xyz.shape[0]
        phi = np.asarray(self.modes, dtype=float)
        check_shape(f"{self.name}.modes", phi, (n6, None))
        check_shape(f"{self.name}.orientation", np.asarray(self.orientation), (3, 3))
        check_shape(f"{self.name}.joint_position", np.asarray(self.joint_position), (3,))
        if len(self.axes) != 3 or any(a not in AXIS_KINDS for a in self.axes):
            raise ModelError(f"{self.name}: axes must be 3 of {AXIS_KINDS}, got {self.axes}")
        object.__setattr__(self, "coords", xyz)
        object.__setattr__(self, "modes", phi)
        object.__setattr__(self, "joint_position", np.asarray(self.joint_position, float))
        object.__setattr__(self, "orientation", np.asarray(self.orientation, float))
        object.__setattr__(self, "mass_matrix", sp.csr_matrix(self.mass_matrix, dtype=float))
        object.__setattr__(self, "stiffness", sp.csr_matrix(self.stiffness, dtype=float))
        if self.parent_node_modes is not None:
            pm = np.asarray(self.parent_node_modes, dtype=float)
            check_shape(f"{self.name}.parent_node_modes", pm, (6, None))
            object.__setattr__(self, "parent_node_modes", pm)
        if self.damping is not None:
            d = np.asarray(self.damping, dtype=float)
            check_shape(f"{self.name}.damping", d, (phi.shape[1], phi.shape[1]))
            object.__setattr__(self, "damping", d)
        if self.viscous is not None:
            c = np.asarray(self.viscous, dtype=float)
            check_shape(f"{self.name}.viscous", c, (6 + phi.shape[1], 6 + phi.shape[1]))
            object.__setattr__(self, "viscous", c)

    @property
    def n_modes(self) -> int:
        """Number m of modal coordinates."""
        return int(self.modes.shape[1])

    @property
    def is_root(self) -> bool:
        """True for the root body."""
        return self.parent is None


def check_tree(bodies: list[BodyData]) -> None:
    """Check that ``bodies`` form a tree: one root first, parents before children.

    Examples
    --------
    >>> check_tree([])
    Traceback (most recent call last):
    ...
    cmsgen.errors.ModelError: the body list is empty
    """
    if not bodies:
        raise ModelError("the body list is empty")
    if bodies[0].parent is not None:
        raise ModelError(f"{bodies[0].name}: the first body must be the root (parent None)")
    root = bodies[0]
    if root.axes not in (("free",) * 3, ("locked",) * 3):
        raise ModelError(f"{root.name}: root axes must be all 'free' or all 'locked'")
    for i, b in enumerate(bodies[1:], start=1):
        if b.parent is None or not 0 <= b.parent < i:
            raise ModelError(f"{b.name}: parent must be an earlier body, got {b.parent}")
        m_p = bodies[b.parent].n_modes
        if b.parent_node_modes is not None and b.parent_node_modes.shape[1] != m_p:
            raise ModelError(f"{b.name}: parent_node_modes must have {m_p} columns, "
                             f"got {b.parent_node_modes.shape[1]}")
