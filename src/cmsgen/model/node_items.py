"""Items placed at nodes of a structure's instances: payloads, loads, outputs, DOF addresses.

The ``[[payload]]``, ``[[load]]`` and ``[[output]]`` tables of a structure file (read by
:mod:`cmsgen.model.items`): a :class:`Payload` is a rigid body at a node of an instance; a
:class:`Load` (harmonic force or torque) and an :class:`Output` (a response of interest) each
act at one DOF, named by a :class:`DofAddress` (``INSTANCE:NODE:DOF``). Frozen data
only, parts of a :class:`~cmsgen.model.structure.Structure`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["DofAddress", "Load", "Output", "Payload"]


@dataclass(frozen=True)
class Payload:
    """A rigid body at a node of an instance: mass, centre-of-mass offset from the node and
    inertia tensor about its centre of mass, both in the instance frame.

    ``in_modes`` True: folded into the instance's FE model before its component modes are
    computed; False: appended in the synthesis only (the thesis's way, chapter VII-2), its
    mass seen by the projected invariants, the global FE model and the loaded-interface set,
    not by the free-, fixed-interface or constraint eigenproblems of its instance.
    """

    instance: str
    node: int
    mass: float
    offset: tuple[float, float, float] = (0.0, 0.0, 0.0)
    inertia: tuple[tuple[float, float, float], ...] = ((0.0,) * 3,) * 3
    name: str = ""
    in_modes: bool = True

    def mass_matrix(self) -> np.ndarray:
        """Its 6×6 rigid-body mass matrix about the node (eq. II-4).

        ``[[m I, −m[c×]], [m[c×], J_c − m[c×]²]]`` with ``c`` the offset.

        Examples
        --------
        >>> Payload("b", 1, 2.0, (1.0, 0.0, 0.0)).mass_matrix()[5, 5]
        2.0
        """
        from cmsgen.fe.rigid import skew

        c = skew(np.asarray(self.offset, dtype=float))
        m = self.mass
        out = np.zeros((6, 6))
        out[:3, :3] = m * np.eye(3)
        out[:3, 3:] = -m * c
        out[3:, :3] = m * c
        out[3:, 3:] = np.asarray(self.inertia, dtype=float) - m * c @ c
        return out


@dataclass(frozen=True)
class DofAddress:
    """``INSTANCE:NODE:DOF`` (DOF one of ux uy uz rx ry rz), or ``INSTANCE:NODE`` (dof None)."""

    instance: str
    node: int
    dof: str | None = None

    def __str__(self) -> str:
        tail = f":{self.dof}" if self.dof else ""
        return f"{self.instance}:{self.node}{tail}"


@dataclass(frozen=True)
class Load:
    """Harmonic nodal force or torque: ``amplitude · cos(ωt + phase)`` on one DOF."""

    dof: DofAddress
    amplitude: float = 1.0
    phase_deg: float = 0.0


@dataclass(frozen=True)
class Output:
    """A response of interest at one DOF (``quantity``: displacement, velocity, acceleration)."""

    dof: DofAddress
    quantity: str = "displacement"
