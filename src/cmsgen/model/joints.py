"""The joints of a structure's tree: attachments, their orientations and joint-axis kinds.

Every ``[[attach]]`` of a structure file (read by :mod:`cmsgen.model.attachments`) becomes an
:class:`Attachment`: one instance of a component joined at a single point to a node of its
parent, with the nominal :class:`Orientation` of its frame in the parent's. The joint axes are
the child's own frame axes; each is ``free``, ``locked`` or ``driven`` (:class:`AxisKind`).
Frozen data only, parts of a :class:`~cmsgen.model.structure.Structure`.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum
from typing import TYPE_CHECKING

import numpy as np

from cmsgen.geometry.rotations import dcm, elementary

if TYPE_CHECKING:
    from cmsgen.model.spiders import Spider

__all__ = ["AXES", "Attachment", "AxisKind", "Orientation"]

AXES: tuple[str, str, str] = ("x", "y", "z")


class AxisKind(StrEnum):
    """Kind of one joint rotation axis."""

    LOCKED = "locked"
    FREE = "free"
    DRIVEN = "driven"


@dataclass(frozen=True)
class Orientation:
    """Nominal rotation C of a child frame in its parent frame, ``v_parent = C v_child``.

    Built from body (intrinsic) rotations in the order of ``sequence`` (eq. B-4).

    Examples
    --------
    >>> np.round(Orientation("zyx", (90.0, 0.0, 0.0)).matrix() @ [1, 0, 0], 12) + 0.0
    array([0., 1., 0.])
    """

    sequence: str = "zyx"
    angles_deg: tuple[float, float, float] = (0.0, 0.0, 0.0)
    turns: tuple[tuple[str, float], ...] = ()

    def matrix(self) -> np.ndarray:
        """The direction-cosine matrix C (3, 3), including any later :attr:`turns`."""
        c = dcm(self.sequence, self.angles_deg, degrees=True, body=True)
        for axis, deg in self.turns:
            c = c @ elementary(axis, np.deg2rad(deg))
        return c

    def then(self, axis: str, degrees: float) -> Orientation:
        """This orientation followed by a turn of ``degrees`` about the child's own ``axis``.

        Examples
        --------
        >>> o = Orientation().then("z", 90.0)
        >>> np.round(o.matrix() @ [1, 0, 0], 12) + 0.0
        array([0., 1., 0.])
        """
        if axis not in AXES:
            raise ValueError(f"axis must be one of x, y, z, got {axis!r}")
        return Orientation(self.sequence, self.angles_deg, (*self.turns, (axis, float(degrees))))


@dataclass(frozen=True)
class Attachment:
    """One ``[[attach]]``: an instance of ``component`` joined to ``parent`` at a node.

    ``axes`` gives the kind of the joint rotation about the child's x, y, z axes. When ``node``
    (``parent_node``) is the centre of a spider built on the child (parent), ``node_spider``
    (``parent_spider``) describes it (:mod:`cmsgen.model.spiders`).
    """

    name: str
    component: str
    parent: str
    parent_node: int
    node: int
    orientation: Orientation
    axes: tuple[AxisKind, AxisKind, AxisKind]
    node_spider: Spider | None = None
    parent_spider: Spider | None = None

    @property
    def free_axes(self) -> tuple[str, ...]:
        """Axes (of ``"x"``, ``"y"``, ``"z"``) that rotate freely."""
        return tuple(a for a, k in zip(AXES, self.axes, strict=True) if k is AxisKind.FREE)

    @property
    def driven_axes(self) -> tuple[str, ...]:
        """Axes that follow a prescribed angle."""
        return tuple(a for a, k in zip(AXES, self.axes, strict=True) if k is AxisKind.DRIVEN)

    @property
    def locked(self) -> tuple[bool, bool, bool]:
        """Rotation about x, y, z constrained to the parent (locked or driven)."""
        return tuple(k is not AxisKind.FREE for k in self.axes)  # type: ignore[return-value]
