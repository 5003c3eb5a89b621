"""The immutable model of a whole structure: its instance tree and what is placed on it.

These are data only (Pinocchio's *Model*): algorithms are functions over them
(:func:`cmsgen.model.components.build_components`, :func:`cmsgen.assembly.global_fe.
assemble_global`, …), and derived results are returned, never cached here.

A structure is a tree of *instances*. The root instance is named after the ``root`` component;
every ``[[attach]]`` adds one instance of a component, joined at a single point to a node of its
parent. Its parts are frozen objects of their own modules: the component definitions
(:mod:`cmsgen.model.component_def`), the attachments and their joints
(:mod:`cmsgen.model.joints`), and the payloads, loads and outputs at nodes
(:mod:`cmsgen.model.node_items`).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Any

from cmsgen.model.component_def import ComponentDef
from cmsgen.model.joints import Attachment
from cmsgen.model.node_items import Load, Output, Payload
from cmsgen.model.tables import frozen

__all__ = ["Structure"]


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
