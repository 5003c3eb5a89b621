"""The spiders of each instance: joint nodes built by an RBE2 or RBE3 element on its nodes.

An ``[[attach]]`` whose ``node`` (or ``parent_node``) is a table
``{ spider = "rbe2"|"rbe3", id, centre, nodes | radius, weights }`` asks for a new 6-DOF node
``id`` at ``centre`` of the child (or parent) instance, joined to the listed nodes (or to every
node of the component within ``radius`` of the centre) by :func:`cmsgen.fe.spider.rbe2` or
:func:`cmsgen.fe.spider.rbe3`. Spiders belong to instances, not to components: a component
shared by several instances keeps one spider-free model (``build_components``) and each
instance applies its own spiders in :func:`cmsgen.model.components.instance_fe` — its own
``node`` spider, then the ``parent_node`` spiders of its children in file order. After that
the centre is a node like any other (joints, payloads, ``INSTANCE:ID:DOF`` addresses), and
the mode-set cache, keyed by the instance model's content, shares the reductions of
instances with equal spiders.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from cmsgen.errors import InputError, ModelError
from cmsgen.fe.model import FEModel
from cmsgen.fe.spider import rbe2, rbe3

__all__ = [
    "Spider",
    "apply_spiders",
    "dofs_per_node",
    "instance_spiders",
    "node_position",
    "spider_ids",
    "spider_nodes",
    "spider_summary",
]


@dataclass(frozen=True)
class Spider:
    """One spider request: ``kind`` (``"rbe2"``/``"rbe3"``), centre node ``id`` at ``centre``,
    its ``nodes`` or a ``radius``, RBE3 ``weights`` (None: equal), ``key`` for messages."""

    kind: str
    id: int
    centre: tuple[float, float, float]
    nodes: tuple[int, ...] | None = None
    radius: float | None = None
    weights: tuple[float, ...] | None = None
    key: str = ""


def instance_spiders(structure, instance: str) -> tuple[Spider, ...]:
    """The spiders built on ``instance``: its own ``node`` spider, then its children's
    ``parent_node`` spiders (file order).

    Examples
    --------
    >>> from cmsgen.model.structure import Structure
    >>> instance_spiders(Structure("s", "r", {}, ()), "r")
    ()
    """
    out: list[Spider] = []
    if instance != structure.root:
        own = getattr(structure.attachment(instance), "node_spider", None)
        if own is not None:
            out.append(own)
    for a in structure.children(instance):
        sp_ = getattr(a, "parent_spider", None)
        if sp_ is not None:
            out.append(sp_)
    return tuple(out)


def spider_ids(structure, instance: str) -> set[int]:
    """Centre ids of the spiders of ``instance``."""
    return {s.id for s in instance_spiders(structure, instance)}


def spider_nodes(fe: FEModel, spider: Spider, file=None) -> np.ndarray:
    """The node ids a spider joins: its ``nodes``, or every node within ``radius`` of the
    centre (ascending id). Raises :class:`InputError` on unknown nodes or an empty catch.

    Examples
    --------
    >>> from cmsgen.fe.hexa import solid_block
    >>> fe = solid_block((1.0, 1.0, 1.0), (1, 1, 1), 1e6, 0.3, 1.0)
    >>> spider_nodes(fe, Spider("rbe2", 9, (0.0, 0.0, 0.0), radius=1.1)).tolist()
    [1, 2, 3, 5]
    """
    centre = np.asarray(spider.centre, dtype=float)
    if spider.nodes is not None:
        ids = np.asarray(spider.nodes, dtype=np.int64)
        for n in ids:
            if not fe.has_node(int(n)):
                raise InputError(f"spider node {int(n)} is not a node of {fe.source}",
                                 file=file, key=f"{spider.key}.nodes")
        return ids
    dist = np.linalg.norm(fe.coords - centre, axis=1)
    caught = fe.node_ids[dist <= spider.radius]
    if caught.size == 0:
        k = int(np.argmin(dist))
        raise InputError(f"radius {spider.radius:g} m catches no node (the nearest, node "
                         f"{int(fe.node_ids[k])}, is {dist[k]:.6g} m from the centre): "
                         "enlarge the radius or list the nodes", file=file,
                         key=f"{spider.key}.radius")
    return np.sort(caught)


def apply_spiders(fe: FEModel, spiders: tuple[Spider, ...], file=None) -> FEModel:
    """``fe`` with every spider of ``spiders`` built in turn (exact eliminations).

    Raises :class:`InputError` naming the spider's key when a spider's nodes overlap another
    spider's, its centre id exists, its weights do not match its nodes, or its nodes do not
    determine the centre's motion (collinear).

    Examples
    --------
    >>> from cmsgen.fe.hexa import solid_block
    >>> fe = solid_block((1.0, 1.0, 1.0), (1, 1, 1), 1e6, 0.3, 1.0)
    >>> out = apply_spiders(fe, (Spider("rbe3", 9, (0.5, 0.5, 0.0), radius=0.8),))
    >>> out.n_nodes, out.node_dofs(9).tolist()
    (9, [48, 49, 50, 51, 52, 53])
    >>> apply_spiders(fe, (Spider("rbe2", 9, (0, 0, 0), (1, 2), key="attach[0].node"),))
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: attach[0].node: rbe2: the centre's motion is not determined \
by the nodes (they are collinear, coincident or too few, or the centre is far from them; \
smallest/largest eigenvalue of the rigid fit 0.0e+00)
    """
    used: dict[int, str] = {}
    for s in spiders:
        nodes = spider_nodes(fe, s, file)
        twice = [int(n) for n in nodes if int(n) in used]
        if twice:
            raise InputError(f"node {twice[0]} is already a node of the spider at {used[twice[0]]}"
                             "; one node belongs to one spider", file=file, key=s.key)
        used.update({int(n): s.key for n in nodes})
        if s.weights is not None and len(s.weights) != nodes.size:
            raise InputError(f"{len(s.weights)} weights for {nodes.size} nodes",
                             file=file, key=f"{s.key}.weights")
        try:
            if s.kind == "rbe2":
                fe = rbe2(fe, s.id, np.asarray(s.centre), nodes)
            else:
                w = None if s.weights is None else np.asarray(s.weights)
                fe = rbe3(fe, s.id, np.asarray(s.centre), nodes, w)
        except ModelError as exc:
            raise InputError(str(exc), file=file, key=s.key) from None
    return fe


def node_position(structure, fes: Mapping[str, FEModel], instance: str, node: int
                  ) -> np.ndarray:
    """Coordinates (3,) of ``node`` of ``instance`` in its own frame: a spider centre's
    ``centre`` or the component's node table.

    Examples
    --------
    A unit cube ``b1`` stacked on a unit cube ``a``, joined by a spider on each face:

    >>> from pathlib import Path
    >>> from cmsgen.model.loader import parse_structure
    >>> from cmsgen.model.components import build_components
    >>> cube = {"generator": "solid_block", "size": [1.0, 1.0, 1.0], "elements": [1, 1, 1],
    ...         "material": {"E": 1e6, "rho": 1.0}}
    >>> top = {"spider": "rbe2", "id": 100, "centre": [0.5, 0.5, 1.0], "radius": 0.8}
    >>> bottom = {"spider": "rbe3", "id": 100, "centre": [0.5, 0.5, 0.0], "radius": 0.8}
    >>> s = parse_structure({"name": "d", "root": "a", "component": {"a": {"fe": cube}},
    ...                      "attach": [{"name": "b1", "component": "a", "parent": "a",
    ...                                  "parent_node": top, "node": bottom}]}, Path("."))
    >>> fes = build_components(s)
    >>> node_position(s, fes, "a", 100).tolist(), node_position(s, fes, "b1", 2).tolist()
    ([0.5, 0.5, 1.0], [1.0, 0.0, 0.0])
    """
    for s in instance_spiders(structure, instance):
        if s.id == node:
            return np.asarray(s.centre, dtype=float)
    fe = fes[structure.component_of(instance).name]
    return fe.coords[fe.node_index(node)]


def dofs_per_node(fe: FEModel) -> str:
    """``"6"``, ``"3 (ux uy uz)"`` or ``"mixed"``: the DOFs the nodes of ``fe`` carry (nodes
    without any DOF, e.g. held by the file, not counted).

    Examples
    --------
    >>> from cmsgen.fe.hexa import solid_block
    >>> dofs_per_node(solid_block((1.0, 1, 1), (1, 1, 1), 1e6, 0.3, 1.0))
    '3 (ux uy uz)'
    """
    present = ~fe.absent.reshape(-1, 6)
    used = present[present.any(axis=1)]
    if used.size and used.all():
        return "6"
    if used.size and np.array_equal(used, np.tile([True] * 3 + [False] * 3, (len(used), 1))):
        return "3 (ux uy uz)"
    return "mixed"


def spider_summary(structure, fes: Mapping[str, FEModel]) -> list[dict]:
    """One entry per spider: instance, centre id, kind, number of nodes, what the nodes carry.

    Examples
    --------
    >>> from pathlib import Path
    >>> from cmsgen.model.loader import parse_structure
    >>> from cmsgen.model.components import build_components
    >>> cube = {"generator": "solid_block", "size": [1.0, 1.0, 1.0], "elements": [1, 1, 1],
    ...         "material": {"E": 1e6, "rho": 1.0}}
    >>> top = {"spider": "rbe2", "id": 100, "centre": [0.5, 0.5, 1.0], "radius": 0.8}
    >>> bottom = {"spider": "rbe3", "id": 100, "centre": [0.5, 0.5, 0.0], "radius": 0.8}
    >>> s = parse_structure({"name": "d", "root": "a", "component": {"a": {"fe": cube}},
    ...                      "attach": [{"name": "b1", "component": "a", "parent": "a",
    ...                                  "parent_node": top, "node": bottom}]}, Path("."))
    >>> [(x["instance"], x["id"], x["kind"], x["nodes"], x["key"])
    ...  for x in spider_summary(s, build_components(s))]
    [('a', 100, 'rbe2', 4, 'attach[0].parent_node'), ('b1', 100, 'rbe3', 4, 'attach[0].node')]
    """
    out = []
    for inst in structure.instances:
        fe = fes[structure.component_of(inst).name]
        for s in instance_spiders(structure, inst):
            nodes = spider_nodes(fe, s, structure.path)
            rows = fe.absent.reshape(-1, 6)[fe.node_indices(nodes)]
            if rows.all():
                note = "nodes held by the file: their dropped stiffness recovered exactly, " \
                       "their mass lost"
            elif not rows.any():
                note = ("6-DOF nodes: rotations tied too" if s.kind == "rbe2" else
                        "6-DOF nodes: translations interpolated, rotations left free")
            else:
                note = "3-DOF nodes (ux uy uz)"
            out.append({"instance": inst, "id": s.id, "kind": s.kind, "nodes": int(nodes.size),
                        "centre": list(s.centre), "key": s.key, "note": note})
    return out
