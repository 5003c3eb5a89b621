"""The ``spaceframe`` generator: a rectangular-section truss of rigidly jointed beams.

A truss of ``bays`` equal bays along x, cross-section ``width`` (y) × ``height`` (z), centred
on the x axis, root face at ``x = 0``::

    [component.platform]
    fe = { generator = "spaceframe", length = 30.0, width = 1.5, height = 1.5, bays = 20,
           subdivisions = 3, material = "aluminium", section = "tube",
           diagonal_section = "thin_tube", section_diagonals = true,
           diagonal_pattern = "alternating", centre_nodes = "tip",
           cross_member_section = "tube", cross_member_stiffness = 1.0 }

Its members (longerons, battens, diagonals, cross-members), their subdivision into beam
elements and the node numbering are the truss's layout
(:mod:`cmsgen.fe.generators.spaceframe_layout`); this module reads the keys, gives every
member family its section and assembles the elements (:func:`cmsgen.fe.frame.assemble_frame`).
The cross-members' ``E`` and ``G`` are multiplied by ``cross_member_stiffness`` (e.g. 1e3 for
"rigid" ones).

Keys: ``length``, ``width``, ``height`` (m, > 0), ``bays`` (≥ 1), ``material`` required;
``section`` (default of every family) or ``longeron_section``, ``batten_section``,
``diagonal_section``, ``cross_member_section`` (default: the batten section); ``subdivisions``
(default 1), ``diagonal_pattern`` (default ``"alternating"``), ``section_diagonals`` (default
false), ``centre_nodes`` (``"none"`` default), ``cross_member_stiffness`` (> 0, default 1).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import replace
from typing import Any

import numpy as np

from cmsgen.errors import InputError
from cmsgen.fe.frame import assemble_frame
from cmsgen.fe.generators.spaceframe_layout import BATTEN, FAMILIES, spaceframe_layout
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

__all__ = ["KEYS", "build"]

#: Keys of the ``spaceframe`` generator (besides ``generator``).
KEYS: frozenset[str] = frozenset({
    "length", "width", "height", "bays", "subdivisions", "material", "section",
    "longeron_section", "batten_section", "diagonal_section", "cross_member_section",
    "diagonal_pattern", "section_diagonals", "centre_nodes", "cross_member_stiffness"})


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
