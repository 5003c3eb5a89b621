"""What a clamp holds: a clamped node of the root, and the node of a child joined to one (its
translations, its rotations about locked axes). A force, load, output or damper there acts on
the support, not on the structure, and is refused, for ``check`` and the commands alike."""

from __future__ import annotations

from cmsgen.errors import InputError
from cmsgen.model.structure import Structure
from cmsgen.spec import join

__all__ = ["clamp_refusal", "held_by_clamp", "refuse_clamped_dampers"]


def clamp_refusal(structure: Structure, address, what: str) -> str | None:
    """Why a ``what`` (``"force"``, ``"load"`` or ``"output"``) at the DOF ``address`` is
    refused (:func:`held_by_clamp`), or None where the DOF moves.

    Examples
    --------
    >>> from pathlib import Path
    >>> from cmsgen.model.loader import load_structure, parse_dof_address
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "timoshenko_beam.toml")
    >>> clamp_refusal(s, parse_dof_address(f"{s.root}:{s.clamped[0]}:uz"), "output")
    'beam:1:uz: node 1 is clamped (boundary.clamped): it does not move, so its output is \
zero whatever the model'
    """
    held = held_by_clamp(structure, address)
    if held is None:
        return None
    then = ("it does not move, so its output is zero whatever the model" if what == "output"
            else f"a {what} there acts on the support, not on the structure")
    return f"{address}: {held}: {then}"


def held_by_clamp(structure: Structure, address) -> str | None:
    """Why the DOF ``address`` (INSTANCE:NODE:DOF) cannot move, or None: a clamped node of
    the root, or the node of a child joined to one — its translations, and its rotations
    about locked joint axes, are held there.

    Examples
    --------
    >>> from pathlib import Path
    >>> from cmsgen.model.loader import load_structure, parse_dof_address
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "timoshenko_beam.toml")
    >>> held_by_clamp(s, parse_dof_address(f"{s.root}:{s.clamped[0]}:uz"))
    'node 1 is clamped (boundary.clamped)'
    """
    from cmsgen.model.structure import AxisKind

    if address.instance == structure.root:
        return (f"node {address.node} is clamped (boundary.clamped)"
                if address.node in structure.clamped else None)
    if not structure.clamped or address.instance not in structure.instances:
        return None                         # an unknown instance is told where it is looked up
    a = structure.attachment(address.instance)
    if a.parent != structure.root or a.parent_node not in structure.clamped \
            or address.node != a.node:
        return None
    dof = address.dof or "ux"
    rotation = dof in ("rx", "ry", "rz")
    if rotation and a.axes["xyz".index(dof[1])] is not AxisKind.LOCKED:
        return None
    held = f"its rotation {dof} (a locked axis)" if rotation else "its translations"
    return (f"node {address.node} of {address.instance!r} is joined to the clamped node "
            f"{a.parent_node} of the root, which holds {held}")


def refuse_clamped_dampers(structure: Structure) -> None:
    """Refuse a damper whose every end is held by a clamp (:func:`held_by_clamp`) in every
    instance of its component: node_a to ground, or both nodes, clamped — it would act on the
    support and be dropped without a word. One end clamped, the other moving, is a damper to
    ground: kept."""
    from cmsgen.model.structure import DofAddress

    by_component: dict[str, list[str]] = {}
    for inst in structure.instances:
        by_component.setdefault(structure.component_of(inst).name, []).append(inst)
    for name, insts in by_component.items():
        for k, d in enumerate(structure.components[name].damping.dampers):
            ends = [n for n in (d.node_a, d.node_b) if n is not None]
            held = [[held_by_clamp(structure, DofAddress(i, n, d.dof)) for n in ends]
                    for i in insts]
            if not all(all(h) for h in held):
                continue
            key = join(join(join("component", name), "damping"), join("dampers", k))
            raise InputError(f"{insts[0]}:{ends[0]}:{d.dof}: {held[0][0]}"
                             + ("" if len(ends) == 1 else f", and so is node_b {ends[1]}")
                             + ": the damper acts on the support, not on the structure; "
                             "remove it, or join it (node_b) to a node that moves",
                             file=structure.path, key=join(key, "node_a"))
