"""The geometry and topology of the ``spaceframe`` truss: members, families, node numbering.

A truss of ``bays`` equal bays along x, cross-section ``width`` (y) × ``height`` (z), centred
on the x axis, root face at ``x = 0`` (:func:`spaceframe_layout`; the generator reading its
keys and assembling its elements is :mod:`cmsgen.fe.generators.spaceframe`).

Members (families, each with its own section):

- *longerons*: the four corner lines, one member per bay;
- *battens*: the four sides of the frame at every station ``s = 0 … bays``;
- *diagonals*: one diagonal per side face per bay (``diagonal_pattern = "alternating"``: the
  direction flips from bay to bay, ``"parallel"``: the same in every bay), plus, with
  ``section_diagonals = true``, one diagonal (corner 0 to corner 2) in every station frame;
- *cross-members*: with ``centre_nodes`` = ``"root"``, ``"tip"`` or ``"both"``, a node at the
  centre of that end face joined to its four corners (load-supporting cross-members).

Every member is divided into ``subdivisions`` equal beam elements
(:func:`~cmsgen.fe.generators.frame_layout.subdivide`), so that the local bending modes of
the members appear in the spectrum.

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
"""

from __future__ import annotations

import numpy as np

from cmsgen.fe.generators.frame_layout import FrameLayout, subdivide

__all__ = [
    "BATTEN",
    "CROSS_MEMBER",
    "DIAGONAL",
    "FAMILIES",
    "LONGERON",
    "centre_node_id",
    "face_node_ids",
    "spaceframe_layout",
]

#: Member families (index into :data:`FAMILIES`).
LONGERON, BATTEN, DIAGONAL, CROSS_MEMBER = 0, 1, 2, 3
FAMILIES: tuple[str, ...] = ("longeron", "batten", "diagonal", "cross_member")

_CORNERS = np.array([[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]])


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
