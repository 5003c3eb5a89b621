"""What a clamp holds: a clamped node of the root, and the joint node of a child joined to a
held node, to any depth (its translations, its rotations about locked axes). A force, load,
output, damper or payload there acts on the support, not on the structure, and is refused,
for ``check`` and the commands alike."""

from __future__ import annotations

from cmsgen.errors import InputError
from cmsgen.model.joints import AxisKind
from cmsgen.model.structure import Structure
from cmsgen.spec import join

__all__ = ["clamp_refusal", "held_by_clamp", "held_dofs", "refuse_clamped_dampers",
           "refuse_clamped_payloads"]


def clamp_refusal(structure: Structure, address, what: str, *, driven: bool = False
                  ) -> str | None:
    """Why a ``what`` (``"force"``, ``"load"``, ``"output"`` or ``"response"``) at the DOF
    ``address`` is
    refused (:func:`held_by_clamp`; ``driven``: a driven axis held as a locked one), or None
    where the DOF moves.

    Examples
    --------
    >>> from pathlib import Path
    >>> from cmsgen.model.loader import load_structure, parse_dof_address
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "timoshenko_beam.toml")
    >>> clamp_refusal(s, parse_dof_address(f"{s.root}:{s.clamped[0]}:uz"), "output")
    'beam:1:uz: node 1 is clamped (boundary.clamped): it does not move, so its output is \
zero whatever the model'
    """
    held = held_by_clamp(structure, address, driven=driven)
    if held is None:
        return None
    then = (f"it does not move, so its {what} is zero whatever the model"
            if what in ("output", "response")
            else f"a {what} there acts on the support, not on the structure")
    return f"{address}: {held}: {then}"


def held_by_clamp(structure: Structure, address, *, driven: bool = False) -> str | None:
    """Why the DOF ``address`` (INSTANCE:NODE:DOF) cannot move, or None: a clamped node of
    the root, or the joint node of a child whose parent node is held (:func:`held_dofs`,
    down the tree to any depth). ``driven``: a driven axis holds its rotation as a locked one
    does (the linear models of ``frf``, where it stays at its angle).

    Examples
    --------
    >>> from pathlib import Path
    >>> from cmsgen.model.loader import load_structure, parse_dof_address
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "timoshenko_beam.toml")
    >>> held_by_clamp(s, parse_dof_address(f"{s.root}:{s.clamped[0]}:uz"))
    'node 1 is clamped (boundary.clamped)'
    """
    if address.instance not in structure.instances:
        return None                         # an unknown instance is told where it is looked up
    found = held_dofs(structure, address.instance, address.node, driven=driven)
    dof = address.dof or "ux"
    if found is None or dof not in found[0]:
        return None
    if address.instance == structure.root:
        return f"node {address.node} is clamped (boundary.clamped)"
    a = structure.attachment(address.instance)
    rotation = dof in ("rx", "ry", "rz")
    kind = ("a driven axis, at its angle in the linear model"
            if rotation and a.axes["xyz".index(dof[1])] is AxisKind.DRIVEN else "a locked axis")
    held = f"its rotation {dof} ({kind})" if rotation else "its translations"
    path = found[1]
    if a.parent == structure.root:
        return (f"node {address.node} of {address.instance!r} is joined to the clamped node "
                f"{a.parent_node} of the root, which holds {held}")
    return (f"node {address.node} of {address.instance!r} is joined to node {a.parent_node} "
            f"of {a.parent!r}, held through {' -> '.join(map(repr, path))} by the clamped "
            f"node {found[2]} of the root, which holds {held}")


def held_dofs(structure: Structure, instance: str, node: int, *, driven: bool = False
              ) -> tuple[frozenset[str], tuple[str, ...], int] | None:
    """The DOFs a clamp certainly holds at ``node`` of ``instance``, the instances between
    it and the root, and the clamped root node; None where it holds none.

    A clamped root node holds all six. A joint does not translate, so a child's joint node
    has its translations held wherever its parent node's are; its rotation about its own
    axis e is held where the joint locks that axis and the parent node holds its rotation
    about C e (C the joint orientation): about every parent axis C e has a part along —
    only what is certainly held, never a DOF that moves. ``driven``: a driven axis counts as
    locked (it stays at its angle in a linear model without its acceleration as an input).

    Examples
    --------
    >>> from pathlib import Path
    >>> from cmsgen.model.loader import load_structure
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "timoshenko_beam.toml")
    >>> sorted(held_dofs(s, s.root, s.clamped[0])[0])
    ['rx', 'ry', 'rz', 'ux', 'uy', 'uz']
    """
    if instance == structure.root:
        if node in structure.clamped:
            return frozenset(("ux", "uy", "uz", "rx", "ry", "rz")), (), node
        return None
    a = structure.attachment(instance)
    if node != a.node:
        return None
    parent = held_dofs(structure, a.parent, a.parent_node, driven=driven)
    if parent is None:
        return None
    up, path, root_node = parent
    held = {"ux", "uy", "uz"} if {"ux", "uy", "uz"} <= up else set()
    c = a.orientation.matrix()
    for i, axis in enumerate("xyz"):
        parts = [f"r{k}" for k, v in zip("xyz", c[:, i], strict=True) if abs(v) > 1e-9]
        kind = a.axes[i]
        if (kind is AxisKind.LOCKED or (driven and kind is AxisKind.DRIVEN)) \
                and all(r in up for r in parts):
            held.add(f"r{axis}")
    if not held:
        return None
    via = path if a.parent == structure.root else (*path, a.parent)
    return frozenset(held), via, root_node


def refuse_clamped_dampers(structure: Structure) -> None:
    """Refuse a damper whose every end is held by a clamp (:func:`held_by_clamp`) in every
    instance of its component: node_a to ground, or both nodes, clamped — it would act on the
    support and be dropped without a word. One end clamped, the other moving, is a damper to
    ground: kept."""
    from cmsgen.model.node_items import DofAddress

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


def refuse_clamped_payloads(structure: Structure) -> None:
    """Refuse a payload on a node whose every DOF its mass acts on is held by a clamp
    (:func:`held_dofs`): the translations, and the rotations too when it has an offset or
    an inertia. Its mass would sit on the support and be dropped from every model without a
    word (a point mass on the joint node of a child turning about a free axis is such a
    payload; with an inertia about that axis it is not)."""
    for k, p in enumerate(structure.payloads):
        found = held_dofs(structure, p.instance, p.node)
        if found is None:
            continue
        acts = {"ux", "uy", "uz"}
        if any(p.offset) or any(v for row in p.inertia for v in row):
            acts |= {"rx", "ry", "rz"}
        if not acts <= found[0]:
            continue
        from cmsgen.model.node_items import DofAddress

        why = held_by_clamp(structure, DofAddress(p.instance, p.node, "ux"))
        raise InputError(f"{p.instance}:{p.node}: {why}: the payload's mass sits on the support "
                         "and would be dropped from every model; put it on a node that moves",
                         file=structure.path, key=join(join("payload", k), "node"))
