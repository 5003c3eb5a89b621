"""Placement of every instance in the structure (root) frame.

The root frame is the root component's own frame. A child with nominal orientation C in its
parent (``v_parent = C v_child``) has ``R_child = R_parent C``; it is placed so that its interface
node ``n_c`` lands on the parent node ``n_p`` (a spider's node: at its ``centre``):

    p_child = p_parent + R_parent x_p(n_p) − R_child x_c(n_c)

and a point ``x`` of the child sits at ``p_child + R_child x`` in the root frame.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from cmsgen.fe.model import FEModel
from cmsgen.model.spiders import node_position
from cmsgen.model.structure import Structure

__all__ = ["Placement", "place_instances"]


@dataclass(frozen=True)
class Placement:
    """Rotation ``rotation`` (3, 3) and origin ``origin`` (3,) of an instance frame in the root
    frame."""

    rotation: np.ndarray
    origin: np.ndarray

    def to_root(self, coords: np.ndarray) -> np.ndarray:
        """Root-frame coordinates (n, 3) of points ``coords`` (n, 3) of the instance."""
        return coords @ self.rotation.T + self.origin


def place_instances(structure: Structure, fes: Mapping[str, FEModel],
                    top: str | None = None) -> dict[str, Placement]:
    """Placement of every instance (root first), see the module docstring.

    Parameters
    ----------
    structure : Structure
    fes : mapping of component name to FEModel (e.g. from ``build_components``)
        (a :class:`~cmsgen.fe.nodes.NodeTable` will do: only node positions are read).
    top : str, optional
        Place only the subtree of this instance, in the frame of ``top`` (the placements
        relative to each other are those of the whole structure; default the root).

    Examples
    --------
    A beam ``arm`` (nodes 1-3 along its own x) turned 90° about z and attached by node 1 to
    node 3 (x = 2 m) of the root beam ``hub`` runs along the root y axis from there:

    >>> from pathlib import Path
    >>> from cmsgen.model.loader import parse_structure
    >>> beam = {"generator": "beam", "length": 2.0, "elements": 2,
    ...         "material": {"E": 7e10, "rho": 1000.0},
    ...         "section": {"type": "general", "A": 1e-3, "Iy": 1e-8, "Iz": 1e-8, "J": 2e-8}}
    >>> s = parse_structure({"name": "demo", "root": "hub",
    ...                      "component": {"hub": {"fe": beam}, "bar": {"fe": beam}},
    ...                      "attach": [{"name": "arm", "component": "bar", "parent": "hub",
    ...                                  "parent_node": 3, "node": 1,
    ...                                  "orientation": {"angles": [90, 0, 0]}}]}, Path("."))
    >>> from cmsgen.model.components import build_components
    >>> fes = build_components(s)
    >>> pl = place_instances(s, fes)
    >>> list(pl), (pl["arm"].to_root(fes["bar"].coords).round(9) + 0.0).tolist()
    (['hub', 'arm'], [[2.0, 0.0, 0.0], [2.0, 1.0, 0.0], [2.0, 2.0, 0.0]])
    >>> list(place_instances(s, fes, top="arm"))
    ['arm']
    """
    out = {structure.root if top is None else top: Placement(np.eye(3), np.zeros(3))}
    for a in structure.attachments:            # parents come before children
        if a.parent not in out:
            continue
        parent = out[a.parent]
        rot = parent.rotation @ a.orientation.matrix()
        xp = parent.to_root(node_position(structure, fes, a.parent, a.parent_node)[None, :])[0]
        origin = xp - rot @ node_position(structure, fes, a.name, a.node)
        out[a.name] = Placement(rot, origin)
    return out
