"""Reading the ``[[attach]]`` tables: instances, joints, orientations, the tree order.

Each attachment names its component and parent, the parent node and its own interface node
(each a node id or a spider table, :data:`SPIDER_KEYS`, whose centre id is then the node), the
nominal orientation (an Euler sequence of body rotations, eq. B-4) and the kind of each
joint axis (free, driven, or locked by default). Attachments may come in any order: they are
sorted parent first; unknown parents and cycles are refused.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from typing import Any

from cmsgen.errors import InputError
from cmsgen.geometry.rotations import SEQUENCES
from cmsgen.model.component_def import ComponentDef
from cmsgen.model.joints import AXES, Attachment, AxisKind, Orientation
from cmsgen.model.spiders import Spider
from cmsgen.spec import check_keys, get_float, get_int, get_str, get_table, get_vector, join

__all__ = ["ATTACH_KEYS", "NAME_PATTERN", "ORIENTATION_KEYS", "SPIDER_KEYS", "SPIDER_KINDS",
           "read_attachments", "read_spider"]

#: Keys of one ``[[attach]]`` table.
ATTACH_KEYS = ("name", "component", "parent", "parent_node", "node", "orientation",
               "free_axes", "driven_axes")
#: Keys of an attachment's ``orientation`` table.
ORIENTATION_KEYS = ("sequence", "angles")
#: Keys of a spider table given as an attachment's ``node`` or ``parent_node``.
SPIDER_KEYS = ("spider", "id", "centre", "nodes", "radius", "weights")
#: Spider element kinds.
SPIDER_KINDS = ("rbe2", "rbe3")

#: What an instance or component may be called: it appears in DOF addresses (INSTANCE:NODE:DOF)
#: and options (--set COMPONENT=SET, --at NAME:AXIS=DEG), so no ':', '=' or space.
NAME_PATTERN = re.compile(r"^[A-Za-z_][A-Za-z0-9_\-]*\Z")


def _axes_list(table: Mapping[str, Any], key: str, where: str) -> tuple[str, ...]:
    value = table.get(key, [])
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
        raise InputError('expected a list such as ["x", "z"]', key=join(where, key))
    for v in value:
        if v not in AXES:
            raise InputError(f"unknown axis {v!r}; axes are x, y, z", key=join(where, key))
    if len(set(value)) != len(value):
        raise InputError("an axis is listed twice", key=join(where, key))
    return tuple(value)


def _orientation(table: Mapping[str, Any], where: str) -> Orientation:
    t = get_table(table, "orientation", where, default={})
    w = join(where, "orientation")
    check_keys(t, ORIENTATION_KEYS, w)
    seq = get_str(t, "sequence", w, default="zyx", choices=SEQUENCES)
    angles = get_vector(t, "angles", w, default=(0.0, 0.0, 0.0))
    return Orientation(seq, angles)


def _int_list(t: Mapping[str, Any], key: str, where: str) -> tuple[int, ...]:
    value = t[key]
    if (not isinstance(value, list) or not value
            or not all(isinstance(v, int) and not isinstance(v, bool) for v in value)):
        raise InputError(f"expected a non-empty list of node ids, got {value!r}",
                         key=join(where, key))
    if len(set(value)) != len(value):
        raise InputError("a node is listed twice", key=join(where, key))
    return tuple(value)


def read_spider(t: Mapping[str, Any], where: str) -> Spider:
    """A spider table ``{ spider, id, centre, nodes | radius, weights }`` (see
    :mod:`cmsgen.model.spiders`).

    Examples
    --------
    >>> read_spider({"spider": "rbe3", "id": 900, "centre": [0, 0, 1], "radius": 0.2},
    ...             "attach[0].node").radius
    0.2
    >>> read_spider({"spider": "rbe2", "id": 900, "centre": [0, 0, 1]}, "attach[0].node")
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: attach[0].node: give the spider's nodes: 'nodes = [ids]' or \
'radius = r' (m, every node within r of the centre)
    """
    check_keys(t, SPIDER_KEYS, where, required=("spider", "id", "centre"))
    kind = get_str(t, "spider", where, choices=SPIDER_KINDS)
    if ("nodes" in t) == ("radius" in t):
        raise InputError("give the spider's nodes: 'nodes = [ids]' or 'radius = r' (m, every "
                         "node within r of the centre)" if "nodes" not in t else
                         "give 'nodes' or 'radius', not both", key=where)
    nodes = _int_list(t, "nodes", where) if "nodes" in t else None
    radius = get_float(t, "radius", where, positive=True) if "radius" in t else None
    weights = None
    if "weights" in t:
        if kind != "rbe3":
            raise InputError("weights are for rbe3 spiders (an rbe2 is rigid)",
                             key=join(where, "weights"))
        if nodes is None:
            raise InputError("weights need the nodes listed ('nodes = [ids]'), not a radius",
                             key=join(where, "weights"))
        raw = t["weights"]
        ok = isinstance(raw, list) and all(isinstance(v, int | float) and not isinstance(v, bool)
                                           and v > 0 for v in raw)
        if not ok or len(raw) != len(nodes):
            raise InputError(f"expected {len(nodes)} positive numbers (one per node), got "
                             f"{raw!r}", key=join(where, "weights"))
        weights = tuple(float(v) for v in raw)
    return Spider(kind, get_int(t, "id", where), get_vector(t, "centre", where),  # type: ignore
                  nodes, radius, weights, where)


def _joint_node(t: Mapping[str, Any], key: str, where: str) -> tuple[int, Spider | None]:
    if isinstance(t.get(key), Mapping):
        spider = read_spider(t[key], join(where, key))
        return spider.id, spider
    return get_int(t, key, where), None


def read_attachments(raw: Any, components: Mapping[str, ComponentDef],
                     root: str) -> tuple[Attachment, ...]:
    """The ``[[attach]]`` array (list of tables) as attachments, parents first.

    Examples
    --------
    >>> comps = {"p": None, "b": None}
    >>> atts = read_attachments([{"name": "b1", "component": "b", "parent": "p",
    ...                           "parent_node": 3, "node": 1, "free_axes": ["z"]}], comps, "p")
    >>> atts[0].free_axes, atts[0].orientation.sequence
    (('z',), 'zyx')
    """
    if not isinstance(raw, list) or not all(isinstance(v, Mapping) for v in raw):
        raise InputError("expected an array of tables ([[attach]])", key="attach")
    atts: list[Attachment] = []
    names = {root: "root"}
    for i, t in enumerate(raw):
        w = join("attach", i)
        check_keys(t, ATTACH_KEYS, w,
                   required=("name", "component", "parent", "parent_node", "node"))
        name = get_str(t, "name", w)
        if not NAME_PATTERN.match(name):
            raise InputError(f"{name!r}: use letters, digits, _ and -, a letter or _ first",
                             key=join(w, "name"))
        if name in names:
            raise InputError(f"duplicate instance name {name!r} (also {names[name]})",
                             key=join(w, "name"))
        names[name] = w
        free = _axes_list(t, "free_axes", w)
        driven = _axes_list(t, "driven_axes", w)
        both = set(free) & set(driven)
        if both:
            raise InputError(f"axis {sorted(both)[0]!r} cannot be both free and driven",
                             key=join(w, "driven_axes"))
        kinds = tuple(AxisKind.FREE if a in free else AxisKind.DRIVEN if a in driven
                      else AxisKind.LOCKED for a in AXES)
        parent_node, parent_spider = _joint_node(t, "parent_node", w)
        node, node_spider = _joint_node(t, "node", w)
        atts.append(Attachment(
            name, get_str(t, "component", w, choices=sorted(components)),
            get_str(t, "parent", w), parent_node, node,
            _orientation(t, w), kinds, node_spider, parent_spider))  # type: ignore[arg-type]
    return _tree_order(atts, root)


def _tree_order(atts: list[Attachment], root: str) -> tuple[Attachment, ...]:
    """Order attachments parent first; refuse unknown parents and cycles."""
    by_name = {a.name: (i, a) for i, a in enumerate(atts)}
    for i, a in enumerate(atts):
        if a.parent != root and a.parent not in by_name:
            raise InputError(f"unknown parent {a.parent!r} (the root is {root!r})",
                             key=join(join("attach", i), "parent"))
    for i, a in enumerate(atts):
        seen, p = [a.name], a.parent
        while p != root:
            if p in seen:
                cycle = " -> ".join([*seen[seen.index(p):], p])
                raise InputError(f"attachment cycle {cycle}", key=join(join("attach", i),
                                                                         "parent"))
            seen.append(p)
            p = by_name[p][1].parent
    order: list[Attachment] = []
    placed = {root}
    while len(order) < len(atts):
        for a in atts:
            if a.name not in placed and a.parent in placed:
                order.append(a)
                placed.add(a.name)
    return tuple(order)
