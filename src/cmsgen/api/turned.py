"""The structure at a configuration ``--at`` names: its free joint axes turned.

``{"NAME:AXIS": DEG}`` turns the joint of attachment NAME about its free AXIS, as the gimbal
of the symbolic model does (x, then y, then z: eq. III-13 with the sequence ``"xyz"``):
:func:`turned` gives the structure with those nominal orientations, for the global FE model
and the mode sets at that configuration; :func:`turned_joint_axes` the joint axes there.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping

import numpy as np

from cmsgen.geometry.rotations import gimbal_axes
from cmsgen.model.joints import AXES
from cmsgen.model.structure import Structure

__all__ = ["turned", "turned_joint_axes"]


def _turns(angles: Mapping[str, float]) -> dict[str, np.ndarray]:
    """``{"NAME:AXIS": DEG}`` as ``{NAME: (α_x, α_y, α_z)}`` (degrees, 0 for axes not named)."""
    out: dict[str, np.ndarray] = {}
    for key, deg in angles.items():
        name, _, axis = key.rpartition(":")
        out.setdefault(name, np.zeros(3))[AXES.index(axis)] = float(deg)
    return out


def turned(structure: Structure, angles: Mapping[str, float]) -> Structure:
    """``structure`` with the free axes of its joints turned (``{"NAME:AXIS": DEG}``): the
    configuration ``--at`` names, its nominal orientations C → C R_x(α_x) R_y(α_y) R_z(α_z).

    A joint turns as the gimbal of the symbolic model (x, then y, then z: eq. III-13 with the
    sequence ``"xyz"``), whatever the order of ``angles``; turning a later axis moves the
    earlier free axes in the child frame, which :func:`turned_joint_axes` gives.

    Examples
    --------
    >>> from pathlib import Path
    >>> from cmsgen.model.loader import load_structure
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "timoshenko_beam.toml")
    >>> turned(s, {}) is s
    True
    """
    for name, alpha in _turns(angles).items():
        att = structure.attachment(name)
        o = att.orientation
        for axis, deg in zip(AXES, alpha, strict=True):
            if deg:
                o = o.then(axis, deg)
        structure = structure.replace_attachment(dataclasses.replace(att, orientation=o))
    return structure


def turned_joint_axes(angles: Mapping[str, float]) -> dict[str, np.ndarray]:
    """Child-frame joint axes G (3, 3) of every joint ``angles`` turns: the gimbal's
    (:func:`cmsgen.geometry.rotations.gimbal_axes`), for
    :func:`~cmsgen.assembly.global_fe.assemble_global` of :func:`turned`.

    Examples
    --------
    >>> g = turned_joint_axes({"arm:y": 90.0})["arm"]
    >>> (g[:, 0].round(12) + 0.0).tolist()          # x stays in the parent: the child's z
    [0.0, 0.0, 1.0]
    """
    return {name: gimbal_axes(alpha) for name, alpha in _turns(angles).items()}
