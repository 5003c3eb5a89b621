"""One joint of a component: the interface node, the joint frame and its locked axes.

A non-translating joint at node ``J`` constrains the three translations of ``J`` and the
rotations about its locked axes (thesis Figure II-1, Table II-1):

    c_J = 3 + Σ_k locked_k      clamped 6, revolute 5, universal 4, spherical 3

expressed in the joint frame ``F`` (3, 3) whose columns are the joint axes in the
component frame, so that the joint rotations are ``θ_joint = Fᵀ θ``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from cmsgen.errors import ModelError
from cmsgen.validation import check_finite, check_shape

__all__ = ["JOINT_CONSTRAINTS", "Interface"]

#: Number of constraints c of each joint type (thesis Table II-1).
JOINT_CONSTRAINTS: dict[str, int] = {"clamped": 6, "revolute": 5, "universal": 4,
                                     "spherical": 3}


@dataclass(frozen=True, eq=False)
class Interface:
    """A joint of this component (data only; immutable).

    The joint constrains ``c = 3 + sum(locked)`` DOFs of ``node``: the three translations
    and the rotations about the locked joint axes (columns of ``frame``).

    Parameters
    ----------
    node : int
        Node id of the interface node in the component.
    frame : ndarray, shape (3, 3)
        Joint frame in the component frame, columns the joint x, y, z axes (orthonormal).
    locked : tuple of 3 bool
        Rotations about joint x, y, z locked.
    inboard : bool
        True for the component's own junction to its parent, False for a joint where an
        appended (outboard) component attaches.
    appended_mass : ndarray, shape (6, 6), optional
        Rigid-body mass (eq. II-4) of everything appended through this interface, about
        the node and in this component's frame (used by the loaded-interface set).
    driven : tuple of 3 bool, optional
        Rotations about joint x, y, z that follow a prescribed angle (locked in ``locked``
        too); they decide, with the free ones, :attr:`corrected_axes`.

    Examples
    --------
    >>> j = Interface(5, np.eye(3), (True, True, False), inboard=True)   # revolute about z
    >>> j.n_constraints, j.joint_type
    (5, 'revolute')
    """

    node: int
    frame: np.ndarray
    locked: tuple[bool, bool, bool]
    inboard: bool
    appended_mass: np.ndarray | None = None
    driven: tuple[bool, bool, bool] = (False, False, False)

    def __post_init__(self) -> None:
        frame = np.array(self.frame, dtype=float)
        check_shape("Interface.frame", frame, (3, 3))
        check_finite("Interface.frame", frame)
        if not np.allclose(frame.T @ frame, np.eye(3), atol=1e-9):
            raise ModelError(f"Interface at node {self.node}: frame is not orthonormal")
        frame.setflags(write=False)
        object.__setattr__(self, "frame", frame)
        locked = tuple(bool(v) for v in self.locked)
        if len(locked) != 3:
            raise ModelError(f"Interface at node {self.node}: locked needs 3 flags")
        object.__setattr__(self, "locked", locked)
        driven = tuple(bool(v) for v in self.driven)
        if len(driven) != 3 or any(d and not lk for d, lk in zip(driven, locked, strict=True)):
            raise ModelError(f"Interface at node {self.node}: driven needs 3 flags, each "
                             "driven axis also locked")
        object.__setattr__(self, "driven", driven)
        object.__setattr__(self, "node", int(self.node))
        object.__setattr__(self, "inboard", bool(self.inboard))
        if self.appended_mass is not None:
            mass = np.array(self.appended_mass, dtype=float)
            check_shape("Interface.appended_mass", mass, (6, 6))
            check_finite("Interface.appended_mass", mass)
            mass = 0.5 * (mass + mass.T)
            mass.setflags(write=False)
            object.__setattr__(self, "appended_mass", mass)

    @property
    def n_constraints(self) -> int:
        """Number c of constraints of the joint: 3 translations + locked rotations."""
        return 3 + sum(self.locked)

    @property
    def joint_type(self) -> str:
        """``"clamped"``, ``"revolute"``, ``"universal"`` or ``"spherical"``."""
        return {6: "clamped", 5: "revolute", 4: "universal", 3: "spherical"}[
            self.n_constraints]

    @property
    def locked_axes(self) -> np.ndarray:
        """Locked joint axes in the component frame, shape (3, k)."""
        return self.frame[:, np.asarray(self.locked)]

    @property
    def corrected_axes(self) -> np.ndarray:
        """Joint axes (3, k) about which appendix A's correction removes a mode's rotation at
        an inboard joint: the locked axes and, unless all three are free, every free axis
        that a later axis (free or driven) of the x → y → z joint turns.

        The joint turns as C(α) = R_x(α_x) R_y(α_y) R_z(α_z), so free axis k stays fixed in
        the component frame only when every later axis is locked
        (:func:`cmsgen.geometry.rotations.gimbal_axes`). A mode that rotated the interface
        about a free axis that moves would, once a later axis turns, rotate it about a
        direction the joint locks; removing that rotation removes only a rigid rotation about
        a free axis, which the joint angle carries, so the span of the mode set with its
        joint coordinates — and every eigenvalue at rest — is unchanged. A spherical joint
        (nothing locked) keeps every rotation (eqs. A-15 … A-21).

        Examples
        --------
        >>> Interface(1, np.eye(3), (True, False, False), True).corrected_axes.T.tolist()
        [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]
        >>> Interface(1, np.eye(3), (False, True, True), True,
        ...           driven=(False, False, True)).corrected_axes.shape   # x moves with z
        (3, 3)
        >>> Interface(1, np.eye(3), (False, False, False), True).corrected_axes.shape
        (3, 0)
        """
        free = ~np.asarray(self.locked)
        if free.all():
            return self.frame[:, :0]
        moving = free | np.asarray(self.driven)
        later = np.array([moving[k + 1:].any() for k in range(3)])
        return self.frame[:, ~free | later]

    def truncated_mass(self) -> np.ndarray:
        """Appended rigid mass (6, 6) truncated for the free axes (section II-2).

        ``M' = Tᵀ M T`` with ``T = diag(I, F)`` (joint frame), rows and columns of the
        rotations about free axes set to zero, then transformed back; zero if absent.

        Examples
        --------
        >>> j = Interface(1, np.eye(3), (False, False, False), False, np.eye(6))
        >>> np.diag(j.truncated_mass()).tolist()
        [1.0, 1.0, 1.0, 0.0, 0.0, 0.0]
        """
        if self.appended_mass is None:
            return np.zeros((6, 6))
        t = np.eye(6)
        t[3:, 3:] = self.frame
        keep = np.array([True, True, True, *self.locked])
        local = t.T @ self.appended_mass @ t
        local[~keep, :] = 0.0
        local[:, ~keep] = 0.0
        return t @ local @ t.T
