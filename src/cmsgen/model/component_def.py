"""Component definitions of a structure: the FE source, mode-set request and damping.

One ``[component.NAME]`` table of a structure file (read by
:mod:`cmsgen.model.component_table`) becomes a :class:`ComponentDef`: the (read-only) table
of its FE source, the :class:`ModeSpec` of the component modes it asks for (one of
:data:`MODE_SETS`) and its :class:`Damping` (a structural factor and viscous
:class:`Damper` objects). Frozen data only, parts of a
:class:`~cmsgen.model.structure.Structure`.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from cmsgen.model.tables import frozen

__all__ = ["MODE_SETS", "ComponentDef", "Damper", "Damping", "ModeSpec"]

MODE_SETS: tuple[str, ...] = ("free", "fixed", "loaded", "redundant", "constraint")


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
