"""Immutable model objects describing a structure: components, attachments, joints, payloads.

These are data only (Pinocchio's *Model*): algorithms are functions over them
(:func:`cmsgen.model.components.build_components`, :func:`cmsgen.assembly.global_fe.
assemble_global`, …), and derived results are returned, never cached here.

A structure is a tree of *instances*. The root instance is named after the ``root`` component;
every ``[[attach]]`` adds one instance of a component, joined at a single point to a node of its
parent. The joint axes are the child's own frame axes; each is ``free``, ``locked`` or ``driven``.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass, field
from enum import StrEnum
from pathlib import Path
from types import MappingProxyType
from typing import TYPE_CHECKING, Any

import numpy as np

from cmsgen.geometry.rotations import dcm, elementary
from cmsgen.model.tables import frozen

if TYPE_CHECKING:
    from cmsgen.model.spiders import Spider

__all__ = [
    "AXES",
    "Attachment",
    "AxisKind",
    "ComponentDef",
    "Damper",
    "Damping",
    "DofAddress",
    "Load",
    "ModeSpec",
    "Orientation",
    "Output",
    "Payload",
    "Structure",
]

AXES: tuple[str, str, str] = ("x", "y", "z")
MODE_SETS: tuple[str, ...] = ("free", "fixed", "loaded", "redundant", "constraint")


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
class ModeSpec:
    """Component mode set request: ``set`` (one of free, fixed, loaded, redundant, constraint),
    ``normal`` modes kept (``None`` = all), optional imaginary-constraint nodes. ``override``:
    the ``mode_sets`` value that made the request (``"fixed:40"``, :mod:`cmsgen.model.overrides`),
    None when the file's ``modes`` table did; messages about the request name its source."""

    set: str = "fixed"
    normal: int | None = 12
    imaginary: tuple[int, ...] | None = None
    override: str | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True)
class Damper:
    """Viscous damper of coefficient ``c`` (N·s/m or N·m·s/rad) between DOFs of two nodes of one
    component (``node_b`` None: to ground in the component frame), along DOF ``dof``."""

    node_a: int
    node_b: int | None
    dof: str
    c: float


@dataclass(frozen=True)
class Damping:
    """Damping of a component: structural factor ``g`` and viscous dampers."""

    structural: float = 0.0
    dampers: tuple[Damper, ...] = ()


@dataclass(frozen=True)
class ComponentDef:
    """A component definition ``[component.NAME]``: its FE source, mode set and damping.

    ``fe`` is the (read-only) table of the file, resolved against ``base_dir``. A continuous
    component (``continuous = { type = "beam", … }``, for the symbolic methods I and II) keeps
    its table in ``continuous``; its ``fe`` is then the equivalent ``beam`` generator table
    (``fe_elements`` elements), which the global FE yardstick and the commands synthesising
    from FE matrices use (``eig`` with method III refuses a continuous component instead).
    """

    name: str
    fe: Mapping[str, Any]
    modes: ModeSpec
    damping: Damping
    base_dir: Path
    continuous: Mapping[str, Any] | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "fe", frozen(self.fe))
        if self.continuous is not None:
            object.__setattr__(self, "continuous", frozen(self.continuous))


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


def _ro(mapping: Mapping[str, Any]) -> Mapping[str, Any]:
    return MappingProxyType(dict(mapping))


@dataclass(frozen=True)
class Structure:
    """A whole structure as read from its TOML file.

    ``instances`` (derived on construction) lists the instance names root first, each parent
    before its children.
    """

    name: str
    root: str
    components: Mapping[str, ComponentDef]
    attachments: tuple[Attachment, ...]
    clamped: tuple[int, ...] = ()
    payloads: tuple[Payload, ...] = ()
    loads: tuple[Load, ...] = ()
    outputs: tuple[Output, ...] = ()
    path: Path | None = None
    materials: Mapping[str, Mapping[str, Any]] = field(default_factory=dict)
    sections: Mapping[str, Mapping[str, Any]] = field(default_factory=dict)
    instances: tuple[str, ...] = field(init=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "components", _ro(self.components))
        object.__setattr__(self, "materials", frozen(self.materials))
        object.__setattr__(self, "sections", frozen(self.sections))
        object.__setattr__(self, "instances",
                           (self.root, *(a.name for a in self.attachments)))

    @property
    def free(self) -> bool:
        """True when the structure floats free in space (no clamped root nodes)."""
        return not self.clamped

    def component_of(self, instance: str) -> ComponentDef:
        """The component definition an instance is made of."""
        if instance == self.root:
            return self.components[self.root]
        return self.components[self.attachment(instance).component]

    def attachment(self, instance: str) -> Attachment:
        """The ``[[attach]]`` that created ``instance`` (KeyError for the root or unknown)."""
        for a in self.attachments:
            if a.name == instance:
                return a
        raise KeyError(instance)

    def attachment_for_option(self, name: str, key: str, prefix: str = "") -> Attachment:
        """The attachment ``name``, or an ``InputError`` on ``key`` listing the attachments.

        Examples
        --------
        >>> Structure("s", "r", {}, ()).attachment_for_option("p", "attach")
        Traceback (most recent call last):
        ...
        cmsgen.errors.InputError: attach: no attachment named 'p' (attachments: none)
        """
        try:
            return self.attachment(name)
        except KeyError:
            from cmsgen.errors import InputError

            names = ", ".join(a.name for a in self.attachments) or "none"
            raise InputError(f"{prefix}no attachment named {name!r} (attachments: {names})",
                             key=key) from None

    def children(self, instance: str) -> tuple[Attachment, ...]:
        """Attachments whose parent is ``instance``."""
        return tuple(a for a in self.attachments if a.parent == instance)

    def payloads_on(self, instance: str) -> tuple[Payload, ...]:
        """Payloads mounted on ``instance``."""
        return tuple(p for p in self.payloads if p.instance == instance)

    def replace_attachment(self, attachment: Attachment) -> Structure:
        """A copy with the attachment of the same name replaced (e.g. re-oriented)."""
        atts = tuple(attachment if a.name == attachment.name else a for a in self.attachments)
        return dataclasses.replace(self, attachments=atts)
