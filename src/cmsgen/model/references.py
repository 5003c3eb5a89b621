"""Node references of a structure file, checked against the components' FE models.

Every node the file names — clamps, joint nodes on either side, payloads, dampers, imaginary
constraints, loads and outputs — must be a node of the model it names, and a joint's nodes
must carry the six DOFs a single-point joint needs. ``check_nodes`` refuses the first that is
not, with the file and the key; ``check_dof`` turns one DOF address into a matrix row.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from cmsgen.errors import InputError, ModelError
from cmsgen.fe.model import DOF_NAMES, FEModel
from cmsgen.model.clamps import (
    clamp_refusal,
    held_by_clamp,
    refuse_clamped_dampers,
    refuse_clamped_payloads,
)
from cmsgen.model.structure import Structure
from cmsgen.spec import join

__all__ = ["check_dof", "check_nodes", "clamp_refusal", "held_by_clamp", "present_dofs"]


def _need(fe: FEModel, node: int, what: str, key: str, structure: Structure) -> None:
    if not fe.has_node(node):
        raise InputError(f"node {node} is not a node of {what}", file=structure.path, key=key)


def check_nodes(structure: Structure, fes: Mapping[str, FEModel], *,
                partial: bool = False) -> None:
    """Refuse node ids that the FE models do not have (clamps, joints, payloads, DOFs).

    Also refuses a joint whose interface nodes lack rotational DOFs and two children attached
    with the same ``node`` at the same ``parent_node``… only the first check is essential;
    the others guard against silently wrong models.

    With ``partial`` only the components in ``fes`` are checked (the node references into
    the others wait for their models, :func:`cmsgen.synthesis.stream.instance_reductions`);
    otherwise every used component must be there. Node tables
    (:class:`~cmsgen.fe.nodes.NodeTable`) will do.

    Examples
    --------
    >>> from pathlib import Path
    >>> from cmsgen.model.components import build_component
    >>> from cmsgen.model.loader import parse_structure
    >>> beam = {"generator": "beam", "length": 2.0, "elements": 2,
    ...         "material": {"E": 7e10, "rho": 1000.0},
    ...         "section": {"type": "general", "A": 1e-3, "Iy": 1e-8, "Iz": 1e-8, "J": 2e-8}}
    >>> s = parse_structure({"name": "demo", "root": "hub", "component": {"hub": {"fe": beam}},
    ...                      "boundary": {"clamped": [1, 9]}}, Path("."))
    >>> fes = {"hub": build_component(s, "hub")}          # nodes 1, 2, 3
    >>> check_nodes(s, fes)
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: boundary.clamped[1]: node 9 is not a node of the root 'hub'
    """
    from cmsgen.model.spiders import spider_ids

    def fe_of(inst: str) -> FEModel | None:
        name = structure.component_of(inst).name
        return fes.get(name) if partial else fes[name]

    centres = {inst: spider_ids(structure, inst) for inst in structure.instances}
    for inst in structure.instances:
        for c in sorted(centres[inst]):
            if fe_of(inst) is not None and fe_of(inst).has_node(c):
                a = next(x for x in structure.attachments
                         if (x.name == inst and x.node_spider and x.node_spider.id == c)
                         or (x.parent == inst and x.parent_spider and x.parent_spider.id == c))
                key = (a.node_spider if a.name == inst and a.node_spider
                       and a.node_spider.id == c else a.parent_spider).key
                raise InputError(f"spider id {c} is already a node of "
                                 f"{structure.component_of(inst).name!r}: give the centre a "
                                 "new id", file=structure.path, key=join(key, "id"))

    def need(inst: str, node: int, what: str, key: str) -> None:
        if node not in centres[inst] and fe_of(inst) is not None:
            _need(fe_of(inst), node, what, key, structure)

    for i, n in enumerate(structure.clamped):
        need(structure.root, n, f"the root {structure.root!r}", f"boundary.clamped[{i}]")
    for i, a in enumerate(structure.attachments):
        w = join("attach", i)
        need(a.parent, a.parent_node, f"parent {a.parent!r}", join(w, "parent_node"))
        need(a.name, a.node, f"component {a.component!r}", join(w, "node"))
        for inst, node, key in ((a.parent, a.parent_node, "parent_node"),
                                (a.name, a.node, "node")):
            fe = fe_of(inst)
            if node in centres[inst] or fe is None:
                continue
            if np.any(fe.absent[fe.node_dofs(node)]):
                raise InputError(f"node {node} lacks some of the 6 DOFs a joint needs (its "
                                 f"DOFs: {' '.join(present_dofs(fe, node)) or 'none'}); join "
                                 "a solid with a spider: " + key + " = { spider = \"rbe2\", "
                                 "id = NEW_ID, centre = [x, y, z], nodes = [ids] }",
                                 file=structure.path, key=join(w, key))
    used = {structure.component_of(i).name for i in structure.instances}
    if partial:
        used &= set(fes)
    for name in used:
        for k, d in enumerate(structure.components[name].damping.dampers):
            w = join(join(join("component", name), "damping"), join("dampers", k))
            fe = fes[name]
            for key, node in (("node_a", d.node_a), ("node_b", d.node_b)):
                if node is not None:
                    _need(fe, node, f"component {name!r}", join(w, key), structure)
    for name in used:
        for k, node in enumerate(structure.components[name].modes.imaginary or ()):
            _need(fes[name], node, f"component {name!r}",
                  join(join(join("component", name), "modes"), join("imaginary", k)), structure)
    for i, p in enumerate(structure.payloads):
        need(p.instance, p.node, f"instance {p.instance!r}", join(join("payload", i), "node"))
        fe = fe_of(p.instance)
        if fe is not None and p.node not in centres[p.instance]:
            _payload_dofs(fe, p, join("payload", i), structure)
    for kind, items in (("load", structure.loads), ("output", structure.outputs)):
        for i, item in enumerate(items):
            need(item.dof.instance, item.dof.node, f"instance {item.dof.instance!r}",
                 join(join(kind, i), "dof"))
            refusal = clamp_refusal(structure, item.dof, kind)
            if refusal is not None:
                raise InputError(refusal, file=structure.path, key=join(join(kind, i), "dof"))
    refuse_clamped_dampers(structure)
    refuse_clamped_payloads(structure)
    _refuse_tied(structure, fe_of)


def _payload_dofs(fe: FEModel, payload, key: str, structure: Structure) -> None:
    """A payload's mass needs its node's translations, its offset and inertia the rotations:
    on rows a node does not have they would vanish from the model."""
    absent = fe.absent[fe.node_dofs(payload.node)]
    rotary = np.any(payload.offset) or np.any(payload.inertia)
    if absent[:3].any() or (rotary and absent[3:].any()):
        have = " ".join(present_dofs(fe, payload.node)) or "no DOFs"
        need = "an offset or inertia needs rx ry rz" if not absent[:3].any() else \
            "its mass needs ux uy uz"
        raise InputError(f"node {payload.node} of {payload.instance!r} carries {have} only: "
                         f"{need}; put the payload on a spider centre (a 6-DOF node)",
                         file=structure.path, key=join(key, "node"))


def _refuse_tied(structure: Structure, fe_of) -> None:
    """Refuse clamps, payloads, dampers, imaginary constraints, loads and outputs on a node
    whose DOFs a spider eliminates — every node of an RBE2, the nodes of the six translations
    an RBE3 solves for its centre (:func:`cmsgen.fe.spider.rbe3_eliminated`): what was put on
    them would vanish from the model without a word."""
    from cmsgen.fe.spider import rbe3_eliminated, rbe3_fit
    from cmsgen.model.spiders import instance_spiders, spider_nodes

    tied: dict[str, dict[int, object]] = {}
    for inst in structure.instances:
        fe = fe_of(inst)
        if fe is None:
            continue
        tied[inst] = {}
        for sp_ in instance_spiders(structure, inst):
            nodes = spider_nodes(fe, sp_, structure.path)
            if sp_.kind == "rbe2":
                tied[inst].update({int(n): (sp_, set(range(6))) for n in nodes})
                continue
            # an RBE3 eliminates six of its nodes' translations
            if sp_.weights is not None and len(sp_.weights) != nodes.size:
                continue                    # the spider's build says what is wrong
            w = np.ones(nodes.size) if sp_.weights is None else np.asarray(sp_.weights)
            xyz = fe.coords[fe.node_indices(nodes)] - np.asarray(sp_.centre)
            try:
                g = rbe3_fit(xyz, w)
            except ModelError as exc:       # as the spider's own build says it
                raise InputError(str(exc), file=structure.path, key=sp_.key) from None
            for col in rbe3_eliminated(g):
                tied[inst].setdefault(int(nodes[col // 3]), (sp_, set()))[1].add(int(col % 3))

    def refuse(inst: str, node: int, key: str, advice: str, dof: str | None = None,
               on_centre: bool = True) -> None:
        spider, dofs = tied.get(inst, {}).get(int(node), (None, set()))
        if dof is not None and DOF_NAMES.index(dof) not in dofs:
            spider = None                   # that DOF of the node stays
        if spider is None:
            return
        what = "DOFs" if spider.kind == "rbe2" else " ".join(DOF_NAMES[d] for d in sorted(dofs))
        keeps = " (or a DOF the spider keeps)" if spider.kind == "rbe3" else ""
        if on_centre:
            where = f"the centre {spider.id}{keeps}"
        else:                               # a component's table names the component's nodes
            where = (f"a node the spider does not tie{keeps}; the centre {spider.id} is "
                     f"{spider.key}'s, not a node of component "
                     f"{structure.component_of(inst).name!r}")
        raise InputError(f"node {node} of {inst!r} is tied to the centre {spider.id} of the "
                         f"{spider.kind.upper()} spider {spider.key}, which eliminates its "
                         f"{what}: {advice} {where}", file=structure.path, key=key)

    for i, n in enumerate(structure.clamped):
        refuse(structure.root, n, f"boundary.clamped[{i}]", "clamp")
    for i, p in enumerate(structure.payloads):
        refuse(p.instance, p.node, join(join("payload", i), "node"),
               "put the payload (with the offset of its centre of mass) on")
    for kind, items in (("load", structure.loads), ("output", structure.outputs)):
        for i, item in enumerate(items):
            refuse(item.dof.instance, item.dof.node, join(join(kind, i), "dof"), "address",
                   item.dof.dof or "ux")
    for inst in tied:
        comp = structure.component_of(inst)
        base = join("component", comp.name)
        for k, d in enumerate(comp.damping.dampers):
            for key, node in (("node_a", d.node_a), ("node_b", d.node_b)):
                if node is not None:
                    refuse(inst, node, join(join(join(base, "damping"), join("dampers", k)),
                                            key), "attach the damper to", d.dof,
                           on_centre=False)
        for k, node in enumerate(comp.modes.imaginary or ()):
            refuse(inst, node, join(join(base, "modes"), join("imaginary", k)),
                   "constrain", on_centre=False)


def present_dofs(fe: FEModel, node: int) -> tuple[str, ...]:
    """Names of the DOFs node ``node`` has in ``fe`` (``ux uy uz`` for a solid's node).

    Examples
    --------
    >>> from cmsgen.fe.hexa import solid_block
    >>> present_dofs(solid_block((1.0, 1, 1), (1, 1, 1), 1e6, 0.3, 1.0), 1)
    ('ux', 'uy', 'uz')
    """
    from cmsgen.fe.model import DOF_NAMES

    mask = fe.absent[fe.node_dofs(node)]
    return tuple(n for n, a in zip(DOF_NAMES, mask, strict=True) if not a)


def check_dof(fe: FEModel, address, where: str = "") -> int:
    """Matrix row of the DOF ``address`` (INSTANCE:NODE:DOF) of ``fe``; an :class:`InputError`
    if the node does not carry that DOF (a rotation of a solid's node, a DOF held by its file
    or tied to a spider centre).

    Examples
    --------
    >>> from cmsgen.fe.hexa import solid_block
    >>> from cmsgen.model.node_items import DofAddress
    >>> fe = solid_block((1.0, 1, 1), (1, 1, 1), 1e6, 0.3, 1.0)
    >>> check_dof(fe, DofAddress("block", 2, "uy"))
    7
    >>> check_dof(fe, DofAddress("block", 2, "rx"), "outputs")
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: outputs: block:2:rx: node 2 of 'block' carries ux uy uz only \
(a solid's node has no rotations); address one of those
    """
    row = fe.dof_index(address.node, address.dof or "ux")
    if fe.absent[row]:
        have = present_dofs(fe, address.node)
        if have:
            why = (" (a solid's node has no rotations)" if have == ("ux", "uy", "uz") else
                   " (the others eliminated by a spider or absent in its file)")
            msg = f"carries {' '.join(have)} only{why}; address one of those"
        else:
            msg = ("has no DOFs of its own (held by its file, or tied to a spider: address "
                   "the spider's centre)")
        raise InputError(f"{address}: node {address.node} of {address.instance!r} {msg}",
                         key=where or None)
    return row
