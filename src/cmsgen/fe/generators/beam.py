"""The ``beam`` generator: a straight, uniform beam of equal elements (Timoshenko by default).

Nodes ``first_node … first_node + elements`` run from ``origin`` to the tip
``origin + length · direction/|direction|``::

    [component.boom]
    fe = { generator = "beam", length = 5.0, elements = 20, material = "aluminium",
           section = { type = "circular_tube", outer_diameter = 0.05, thickness = 0.002 },
           direction = [1, 0, 0], origin = [0, 0, 0], reference = [0, 1, 0], first_node = 1 }

Keys:

``length`` (m, > 0), ``elements`` (≥ 1)
    required.
``material``, ``section``
    required: an inline table or the name of a ``[material.NAME]`` / ``[section.NAME]`` table
    (see :mod:`cmsgen.fe.material`, :mod:`cmsgen.fe.section`).
``direction`` (default ``[1, 0, 0]``), ``origin`` (default ``[0, 0, 0]``)
    beam axis and position of the first node, in the component frame.
``reference``
    a vector in the local x–y plane (fixes the local y axis of the section; default as in
    :func:`cmsgen.fe.beam.element_rotations`).
``first_node`` (default 1)
    id of the node at ``origin``.
``theory`` (default ``"timoshenko"``)
    ``"euler-bernoulli"``: shear-rigid elements without the rotary inertia of bending
    (:func:`cmsgen.fe.frame.assemble_frame`).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from cmsgen.errors import InputError
from cmsgen.fe.frame import THEORIES, assemble_frame
from cmsgen.fe.material import material_from_spec
from cmsgen.fe.model import FEModel
from cmsgen.fe.section import section_from_spec
from cmsgen.memory import check_memory, frame_bytes
from cmsgen.spec import MAX_LENGTH, check_keys, get_float, get_int, get_str, get_vector, join

__all__ = ["KEYS", "build"]

#: Keys of the ``beam`` generator (besides ``generator``).
KEYS: frozenset[str] = frozenset({"length", "elements", "material", "section", "direction",
                                  "origin", "reference", "first_node", "theory"})


def build(spec: Mapping[str, Any], where: str, *,
          materials: Mapping[str, Mapping[str, Any]] | None = None,
          sections: Mapping[str, Mapping[str, Any]] | None = None) -> FEModel:
    """Straight beam: nodes ``x_k = origin + (k L / n) d̂``, ``k = 0 … n``, ids ``first_node + k``.

    Examples
    --------
    >>> fe = build({"length": 3.0, "elements": 3, "direction": [0, 0, 2],
    ...             "material": {"E": 7e10, "rho": 2700.0},
    ...             "section": {"type": "general", "A": 1e-4, "Iy": 1e-9, "Iz": 1e-9,
    ...                         "J": 2e-9}, "first_node": 10}, "component.mast.fe")
    >>> fe.node_ids.tolist(), fe.coords[:, 2].tolist()
    ([10, 11, 12, 13], [0.0, 1.0, 2.0, 3.0])
    """
    check_keys(spec, KEYS | {"generator"}, where,
               required=("length", "elements", "material", "section"))
    length = get_float(spec, "length", where, positive=True, maximum=MAX_LENGTH)
    n = get_int(spec, "elements", where, minimum=1)
    check_memory(frame_bytes(n), f"K and M of {n} elements", key=join(where, "elements"))
    material = material_from_spec(spec["material"], join(where, "material"), materials)
    section = section_from_spec(spec["section"], join(where, "section"), sections)
    direction = np.array(get_vector(spec, "direction", where, (1.0, 0.0, 0.0)))
    norm = float(np.linalg.norm(direction))
    if norm == 0.0:
        raise InputError("must not be the zero vector", key=join(where, "direction"))
    axis = direction / norm
    origin = np.array(get_vector(spec, "origin", where, (0.0, 0.0, 0.0)))
    reference = spec.get("reference")
    if reference is not None:
        reference = np.array(get_vector(spec, "reference", where))
        rn = float(np.linalg.norm(reference))
        if rn == 0.0 or np.linalg.norm(np.cross(axis, reference / rn)) < 1e-6:
            raise InputError("must not be zero or parallel to the beam direction",
                             key=join(where, "reference"))
    theory = get_str(spec, "theory", where, default=THEORIES[0], choices=THEORIES)
    first = get_int(spec, "first_node", where, 1)
    coords = origin + np.outer(np.linspace(0.0, length, n + 1), axis)
    elements = np.column_stack([np.arange(n), np.arange(1, n + 1)])
    return assemble_frame(coords, first + np.arange(n + 1), elements, material, section,
                          reference=reference, source=f"{where} (beam generator)",
                          theory=theory)


def count_nodes(spec: Mapping[str, Any], where: str) -> int:
    """Nodes of the beam ``spec`` would build (``elements + 1``), without building it.

    Examples
    --------
    >>> count_nodes({"elements": 12}, "component.mast.fe")
    13
    """
    return get_int(spec, "elements", where, minimum=1) + 1
