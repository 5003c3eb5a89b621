"""The ``spaceframe`` generator: a rectangular-section truss of rigidly jointed beams.

A truss of ``bays`` equal bays along x, cross-section ``width`` (y) × ``height`` (z), centred
on the x axis, root face at ``x = 0``::

    [component.platform]
    fe = { generator = "spaceframe", length = 30.0, width = 1.5, height = 1.5, bays = 20,
           subdivisions = 3, material = "aluminium", section = "tube",
           diagonal_section = "thin_tube", section_diagonals = true,
           diagonal_pattern = "alternating", centre_nodes = "tip",
           cross_member_section = "tube", cross_member_stiffness = 1.0 }

Members (families, each with its own section):

- *longerons*: the four corner lines, one member per bay;
- *battens*: the four sides of the frame at every station ``s = 0 … bays``;
- *diagonals*: one diagonal per side face per bay (``diagonal_pattern = "alternating"``: the
  direction flips from bay to bay, ``"parallel"``: the same in every bay), plus, with
  ``section_diagonals = true``, one diagonal (corner 0 to corner 2) in every station frame;
- *cross-members*: with ``centre_nodes`` = ``"root"``, ``"tip"`` or ``"both"``, a node at the
  centre of that end face joined to its four corners (load-supporting cross-members; their
  ``E`` and ``G`` are multiplied by ``cross_member_stiffness``, e.g. 1e3 for "rigid" ones).

Every member is divided into ``subdivisions`` equal beam elements, so that the local bending
modes of the members appear in the spectrum.

Node numbering (stable; ``B = bays``, corners ``c = 0 … 3`` at ``(y, z) = (−w/2, −h/2)``,
``(+w/2, −h/2)``, ``(+w/2, +h/2)``, ``(−w/2, +h/2)``):

- corner ``c`` of station ``s`` (``x = s · length / B``): id ``4 s + c + 1`` — the root face
  is ``1 2 3 4``, the tip face ``4B+1 … 4B+4``;
- root-face centre: id ``4B + 5``; tip-face centre: id ``4B + 6`` (when present);
- the interior nodes of subdivided members: ids from ``4B + 7`` upward, member by member in
  the order longerons, battens, face diagonals, section diagonals, cross-members (within a
  family bay by bay — station by station for battens and section diagonals — and corner
  ``c = 0 … 3`` within it, whichever end an alternating diagonal starts from), each from the
  member's first to its second end (a flipped diagonal starts at corner ``(c + 1) mod 4``).

Keys: ``length``, ``width``, ``height`` (m, > 0), ``bays`` (≥ 1), ``material`` required;
``section`` (default of every family) or ``longeron_section``, ``batten_section``,
``diagonal_section``, ``cross_member_section`` (default: the batten section); ``subdivisions``
(default 1), ``diagonal_pattern`` (default ``"alternating"``), ``section_diagonals`` (default
false), ``centre_nodes`` (``"none"`` default), ``cross_member_stiffness`` (> 0, default 1).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from cmsgen.errors import InputError
from cmsgen.fe.frame import assemble_frame
from cmsgen.fe.material import material_from_spec
from cmsgen.fe.model import FEModel
from cmsgen.fe.section import section_from_spec
from cmsgen.memory import check_memory, frame_bytes
from cmsgen.spec import (
    MAX_LENGTH,
    check_keys,
    get_bool,
    get_float,
    get_int,
    get_str,
    join,
)

__all__ = [
    "BATTEN",
    "CROSS_MEMBER",
    "DIAGONAL",
    "FAMILIES",
    "KEYS",
    "LONGERON",
    "FrameLayout",
    "build",
    "centre_node_id",
    "face_node_ids",
    "spaceframe_layout",
    "subdivide",
]

#: Member families (index into :data:`FAMILIES`).
LONGERON, BATTEN, DIAGONAL, CROSS_MEMBER = 0, 1, 2, 3
FAMILIES: tuple[str, ...] = ("longeron", "batten", "diagonal", "cross_member")

#: Keys of the ``spaceframe`` generator (besides ``generator``).
KEYS: frozenset[str] = frozenset({
    "length", "width", "height", "bays", "subdivisions", "material", "section",
    "longeron_section", "batten_section", "diagonal_section", "cross_member_section",
    "diagonal_pattern", "section_diagonals", "centre_nodes", "cross_member_stiffness"})

_CORNERS = np.array([[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]])


@dataclass(frozen=True)
class FrameLayout:
    """Geometry and connectivity of a beam frame, before assembly.

    Attributes
    ----------
    coords : (n, 3) node coordinates
    node_ids : (n,) int node ids
    elements : (ne, 2) int node indices (rows of ``coords``) of each element
    family : (ne,) int member family of each element
    """

    coords: np.ndarray
    node_ids: np.ndarray
    elements: np.ndarray
    family: np.ndarray


def subdivide(coords: np.ndarray, node_ids: np.ndarray, members: np.ndarray,
              family: np.ndarray, subdivisions: int, first_id: int) -> FrameLayout:
    """Split every member into ``k`` equal elements: ``x = x₁ + (j/k)(x₂ − x₁)``, j = 1…k−1.

    Parameters
    ----------
    coords : (n, 3); node_ids : (n,); members : (m, 2) node indices; family : (m,)
    subdivisions : int, k ≥ 1
    first_id : int, id of the first interior node (the rest follow member by member).

    Returns
    -------
    FrameLayout with ``n + m (k − 1)`` nodes and ``m k`` elements.

    Examples
    --------
    >>> lay = subdivide(np.array([[0.0, 0, 0], [3.0, 0, 0]]), np.array([1, 2]),
    ...                 np.array([[0, 1]]), np.array([0]), 3, 10)
    >>> lay.node_ids.tolist(), lay.coords[:, 0].tolist(), lay.elements.tolist()
    ([1, 2, 10, 11], [0.0, 3.0, 1.0, 2.0], [[0, 2], [2, 3], [3, 1]])
    """
    xyz = np.asarray(coords, dtype=float)
    mem = np.asarray(members, dtype=np.int64).reshape(-1, 2)
    fam = np.asarray(family, dtype=np.int64).reshape(-1)
    n, m, k = xyz.shape[0], mem.shape[0], int(subdivisions)
    t = np.arange(1, k) / k                                          # (k-1,)
    a, b = xyz[mem[:, 0]], xyz[mem[:, 1]]                            # (m, 3)
    inner = a[:, None, :] + t[None, :, None] * (b - a)[:, None, :]   # (m, k-1, 3)
    inner_idx = n + np.arange(m * (k - 1)).reshape(m, k - 1)
    chain = np.column_stack([mem[:, :1], inner_idx, mem[:, 1:]])     # (m, k+1)
    elements = np.stack([chain[:, :-1], chain[:, 1:]], axis=2).reshape(-1, 2)
    return FrameLayout(
        coords=np.vstack([xyz, inner.reshape(-1, 3)]),
        node_ids=np.concatenate([np.asarray(node_ids, np.int64),
                                 first_id + np.arange(m * (k - 1), dtype=np.int64)]),
        elements=elements,
        family=np.repeat(fam, k))


def face_node_ids(bays: int, station: int) -> np.ndarray:
    """Ids ``4 s + c + 1`` (c = 0…3) of the corner nodes of station ``s`` (0 = root face).

    Examples
    --------
    >>> face_node_ids(20, 0).tolist(), face_node_ids(20, 20).tolist()
    ([1, 2, 3, 4], [81, 82, 83, 84])
    """
    if not 0 <= station <= bays:
        raise ValueError(f"station must lie in 0..{bays}, got {station}")
    return 4 * station + np.arange(1, 5)


def centre_node_id(bays: int, end: str) -> int:
    """Id of the centre node of the ``"root"`` (``4B + 5``) or ``"tip"`` (``4B + 6``) face.

    Examples
    --------
    >>> centre_node_id(20, "root"), centre_node_id(20, "tip")
    (85, 86)
    """
    return 4 * bays + {"root": 5, "tip": 6}[end]


def spaceframe_layout(length: float, width: float, height: float, bays: int, *,
                      subdivisions: int = 1, diagonal_pattern: str = "alternating",
                      section_diagonals: bool = False, centre_nodes: str = "none"
                      ) -> FrameLayout:
    """Truss geometry: corners ``(x, y, z) = (s L/B, ±w/2, ±h/2)``, members split in k.

    Members per bay: 4 longerons, 4 face diagonals; per station: 4 battens (+1 section
    diagonal); per centre node: 4 cross-members. See the module docstring for numbering.

    Returns
    -------
    FrameLayout with ``4(B+1) + c + m(k−1)`` nodes (c centre nodes, m members).

    Examples
    --------
    >>> lay = spaceframe_layout(3.0, 1.0, 1.0, 2, centre_nodes="tip")
    >>> lay.node_ids.size, lay.elements.shape[0], np.bincount(lay.family).tolist()
    (13, 32, [8, 12, 8, 4])
    >>> lay.coords[lay.node_ids == 14].tolist()
    [[3.0, 0.0, 0.0]]
    """
    B = int(bays)
    s = np.arange(B + 1)
    corner_yz = _CORNERS * np.array([width, height])                    # (4, 2)
    corners = np.column_stack([np.repeat(s * (length / B), 4),
                               np.tile(corner_yz, (B + 1, 1))])         # (4(B+1), 3)
    ids = np.arange(1, 4 * B + 5, dtype=np.int64)
    c = np.arange(4)
    sb = np.arange(B)[:, None]                                          # bays (B, 1)
    longerons = np.stack([4 * sb + c, 4 * (sb + 1) + c], axis=-1).reshape(-1, 2)
    st = s[:, None]
    battens = np.stack([4 * st + c, 4 * st + (c + 1) % 4], axis=-1).reshape(-1, 2)
    flip = (sb % 2 == 1) if diagonal_pattern == "alternating" else np.zeros((B, 1), bool)
    flip = np.broadcast_to(flip, (B, 4))
    d0 = np.where(flip, 4 * sb + (c + 1) % 4, 4 * sb + c)
    d1 = np.where(flip, 4 * (sb + 1) + c, 4 * (sb + 1) + (c + 1) % 4)
    diagonals = np.stack([d0, d1], axis=-1).reshape(-1, 2)
    groups = [(longerons, LONGERON), (battens, BATTEN), (diagonals, DIAGONAL)]
    if section_diagonals:
        groups.append((np.column_stack([4 * s, 4 * s + 2]), DIAGONAL))
    coords, node_ids = [corners], [ids]
    ends = {"none": (), "root": ("root",), "tip": ("tip",), "both": ("root", "tip")}
    for end in ends[centre_nodes]:
        station = 0 if end == "root" else B
        centre_idx = sum(len(x) for x in node_ids)
        coords.append(np.array([[station * length / B, 0.0, 0.0]]))
        node_ids.append(np.array([centre_node_id(B, end)]))
        groups.append((np.column_stack([np.full(4, centre_idx), 4 * station + c]),
                       CROSS_MEMBER))
    members = np.vstack([g for g, _ in groups])
    family = np.concatenate([np.full(len(g), f) for g, f in groups])
    return subdivide(np.vstack(coords), np.concatenate(node_ids), members, family,
                     subdivisions, 4 * B + 7)


def build(spec: Mapping[str, Any], where: str, *,
          materials: Mapping[str, Mapping[str, Any]] | None = None,
          sections: Mapping[str, Mapping[str, Any]] | None = None) -> FEModel:
    """Truss FE model ``K = Σ Kₑ``, ``M = Σ Mₑ`` (6n, 6n) of :func:`spaceframe_layout`.

    Examples
    --------
    >>> tube = {"type": "circular_tube", "outer_diameter": 0.05, "thickness": 0.002}
    >>> fe = build({"length": 6.0, "width": 1.0, "height": 1.0, "bays": 4,
    ...             "material": {"E": 7.2e10, "rho": 2700.0}, "section": tube,
    ...             "centre_nodes": "both"}, "component.truss.fe")
    >>> fe.n_nodes, fe.node_ids[-2:].tolist()
    (22, [21, 22])
    >>> build({"length": 6.0, "width": 1.0, "height": 1.0, "bays": 0, "material": "x",
    ...        "section": tube}, "component.truss.fe")
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: component.truss.fe.bays: must be at least 1, got 0
    """
    check_keys(spec, KEYS | {"generator"}, where,
               required=("length", "width", "height", "bays", "material"))
    args, kw = _layout_keys(spec, where)
    centre = kw["centre_nodes"]
    factor = get_float(spec, "cross_member_stiffness", where, 1.0, positive=True,
                       maximum=1e6)
    for key in ("cross_member_stiffness", "cross_member_section"):
        if centre == "none" and key in spec:
            raise InputError("applies to the cross-members, which centre_nodes = \"none\" "
                             "does not build (root, tip or both)", key=join(where, key))
    material = material_from_spec(spec["material"], join(where, "material"), materials)
    secs = []
    for name in FAMILIES:
        key = f"{name}_section"
        if key in spec:
            secs.append(section_from_spec(spec[key], join(where, key), sections))
        elif name == "cross_member":
            secs.append(secs[BATTEN])
        elif "section" in spec:
            secs.append(section_from_spec(spec["section"], join(where, "section"), sections))
        else:
            raise InputError("required key is missing (no 'section' default given)",
                             key=join(where, key))
    stiff = replace(material, E=material.E * factor, G=material.shear_modulus * factor)
    lay = spaceframe_layout(*args, **kw)
    mats = np.array([material, material, material, stiff], dtype=object)[lay.family]
    per_elem = np.array(secs, dtype=object)[lay.family]
    return assemble_frame(lay.coords, lay.node_ids, lay.elements, mats.tolist(),
                          per_elem.tolist(), source=f"{where} (spaceframe generator)")


def count_nodes(spec: Mapping[str, Any], where: str) -> int:
    """Nodes of the truss ``spec`` would build (its :func:`spaceframe_layout`, no matrices).

    Examples
    --------
    >>> count_nodes({"length": 6.0, "width": 1.0, "height": 1.0, "bays": 4,
    ...              "centre_nodes": "both"}, "component.truss.fe")
    22
    """
    args, kw = _layout_keys(spec, where)
    return int(spaceframe_layout(*args, **kw).node_ids.size)


def _layout_keys(spec: Mapping[str, Any], where: str) -> tuple[tuple, dict[str, Any]]:
    """The arguments of :func:`spaceframe_layout` from ``spec``; a truss whose K and M would
    not fit in memory is refused here, before its layout (:func:`count_nodes` builds one)."""
    length, width, height = (get_float(spec, k, where, positive=True, maximum=MAX_LENGTH)
                             for k in ("length", "width", "height"))
    bays = get_int(spec, "bays", where, minimum=1)
    k = get_int(spec, "subdivisions", where, 1, minimum=1)
    n_el = 16 * (bays + 1) * k          # at most 4 longerons, 4 battens, 8 diagonals per bay
    check_memory(frame_bytes(n_el), f"K and M of about {n_el} elements (bays = {bays}, "
                 f"subdivisions = {k})", key=where)
    return (length, width, height, bays), dict(
        subdivisions=k, diagonal_pattern=get_str(spec, "diagonal_pattern", where, "alternating",
                                                 choices=("alternating", "parallel")),
        section_diagonals=get_bool(spec, "section_diagonals", where, False),
        centre_nodes=get_str(spec, "centre_nodes", where, "none",
                             choices=("none", "root", "tip", "both")))
