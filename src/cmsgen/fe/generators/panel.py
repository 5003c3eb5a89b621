"""The ``panel`` generator: a planar beam grid standing in for a solar array, or a spine.

The panel lies in the x–y plane of its own frame, ``length`` along +x from the root edge at
``x = 0``, ``width`` along y centred on ``y = 0``. Its interface node (where it is attached to
its parent, the ``node`` of an ``[[attach]]`` table) is the root mid-edge point ``(0, 0, 0)``::

    [component.wing]
    fe = { generator = "panel", layout = "grid", length = 6.0, width = 2.0, nx = 6, ny = 2,
           subdivisions = 2, material = "aluminium", spar_section = "spar",
           rib_section = "rib" }

    [component.boom]                 # a beam-like appendage: a single centre-line spine
    fe = { generator = "panel", layout = "spine", length = 6.1, nx = 24,
           material = "aluminium", section = "boom" }

Layouts:

``grid`` (default)
    ``nx × ny`` cells: ``ny + 1`` *spars* along x and ``nx + 1`` *ribs* along y, rigidly
    jointed at the grid points; every cell edge is divided into ``subdivisions`` beam elements.
    ``ny`` must be even, so that the root mid-edge is a grid point. Grid point ``(i, j)``
    (``x = i L/nx``, ``y = −W/2 + j W/ny``) has id ``1 + i (ny + 1) + j``: the interface node
    is ``ny/2 + 1``, the root edge ``1 … ny + 1``. Interior nodes of subdivided edges follow
    from ``(nx + 1)(ny + 1) + 1``, spar edges first (root to tip, line by line), then ribs.
``spine``
    ``nx`` equal beam elements on the centre line ``y = 0``: node ids ``1 … nx + 1`` from the
    root (interface node 1) to the tip. ``width``, ``ny``, ``subdivisions``, ``spar_section``
    and ``rib_section`` do not apply.

Keys: ``length`` (m, > 0), ``nx`` (≥ 1), ``material`` required; ``layout``; ``width`` (m,
> 0) and ``ny`` (even, ≥ 2) required for a grid; ``section`` (default of both families) or
``spar_section`` / ``rib_section``; ``subdivisions`` (≥ 1, default 1). Member sections have
their local y axis in the panel plane and local z along the panel normal (z), so a
``rectangular_tube``'s ``height`` is the panel thickness direction.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from cmsgen.errors import InputError
from cmsgen.fe.frame import assemble_frame
from cmsgen.fe.generators.frame_layout import FrameLayout, subdivide
from cmsgen.fe.material import material_from_spec
from cmsgen.fe.model import FEModel
from cmsgen.fe.section import Section, section_from_spec
from cmsgen.memory import check_memory, frame_bytes
from cmsgen.spec import MAX_LENGTH, check_keys, get_float, get_int, get_str, join

__all__ = ["KEYS", "RIB", "SPAR", "build", "grid_layout", "interface_node_id", "spine_layout"]

#: Member families of a grid panel.
SPAR, RIB = 0, 1

#: Keys of the ``panel`` generator (besides ``generator``).
KEYS: frozenset[str] = frozenset({"layout", "length", "width", "nx", "ny", "subdivisions",
                                  "material", "section", "spar_section", "rib_section"})

_GRID_ONLY = ("width", "ny", "subdivisions", "spar_section", "rib_section")


def interface_node_id(layout: str, ny: int = 2) -> int:
    """Id of the root mid-edge interface node: ``ny/2 + 1`` (grid) or ``1`` (spine).

    Examples
    --------
    >>> interface_node_id("grid", 4), interface_node_id("spine")
    (3, 1)
    """
    return ny // 2 + 1 if layout == "grid" else 1


def spine_layout(length: float, nx: int) -> FrameLayout:
    """Centre-line beam: nodes ``x_i = i L / nx``, ``i = 0 … nx``, ids ``i + 1``.

    Examples
    --------
    >>> lay = spine_layout(2.0, 4)
    >>> lay.coords[:, 0].tolist(), lay.elements[-1].tolist()
    ([0.0, 0.5, 1.0, 1.5, 2.0], [3, 4])
    """
    n = int(nx)
    coords = np.zeros((n + 1, 3))
    coords[:, 0] = np.linspace(0.0, length, n + 1)
    elements = np.column_stack([np.arange(n), np.arange(1, n + 1)])
    return FrameLayout(coords, np.arange(1, n + 2, dtype=np.int64), elements,
                       np.zeros(n, dtype=np.int64))


def grid_layout(length: float, width: float, nx: int, ny: int,
                subdivisions: int = 1) -> FrameLayout:
    """Grid points ``(i L/nx, −W/2 + j W/ny, 0)``, id ``1 + i(ny+1) + j``; spars and ribs.

    Returns
    -------
    FrameLayout with ``(nx+1)(ny+1) + m(k−1)`` nodes, ``m = nx(ny+1) + ny(nx+1)`` members.

    Examples
    --------
    >>> lay = grid_layout(3.0, 2.0, 3, 2)
    >>> lay.node_ids.size, np.bincount(lay.family).tolist()
    (12, [9, 8])
    >>> lay.coords[lay.node_ids == interface_node_id("grid", 2)].tolist()
    [[0.0, 0.0, 0.0]]
    """
    i, j = np.meshgrid(np.arange(nx + 1), np.arange(ny + 1), indexing="ij")
    coords = np.column_stack([i.ravel() * (length / nx), -0.5 * width + j.ravel() * (width / ny),
                              np.zeros(i.size)])
    index = (i * (ny + 1) + j)                                    # (nx+1, ny+1)
    spars = np.column_stack([index[:-1, :].T.ravel(), index[1:, :].T.ravel()])
    ribs = np.column_stack([index[:, :-1].ravel(), index[:, 1:].ravel()])
    members = np.vstack([spars, ribs])
    family = np.concatenate([np.full(len(spars), SPAR), np.full(len(ribs), RIB)])
    return subdivide(coords, index.ravel() + 1, members, family, subdivisions, i.size + 1)


def _section(spec: Mapping[str, Any], key: str, where: str,
             sections: Mapping[str, Mapping[str, Any]] | None) -> Section:
    if key in spec:
        return section_from_spec(spec[key], join(where, key), sections)
    if "section" in spec:
        return section_from_spec(spec["section"], join(where, "section"), sections)
    raise InputError("required key is missing (no 'section' default given)", key=join(where, key))


def build(spec: Mapping[str, Any], where: str, *,
          materials: Mapping[str, Mapping[str, Any]] | None = None,
          sections: Mapping[str, Mapping[str, Any]] | None = None) -> FEModel:
    """Panel FE model ``K = Σ Kₑ``, ``M = Σ Mₑ`` (6n, 6n) of a grid or spine layout.

    Examples
    --------
    >>> rod = {"type": "circular_tube", "outer_diameter": 0.05, "thickness": 0.025}
    >>> fe = build({"layout": "spine", "length": 6.0, "nx": 6,
    ...             "material": {"E": 7.2e10, "rho": 2700.0}, "section": rod}, "component.p.fe")
    >>> fe.n_nodes, fe.coords[fe.node_index(1)].tolist()
    (7, [0.0, 0.0, 0.0])
    >>> build({"length": 6.0, "nx": 6, "width": 2.0, "ny": 3, "material": "al",
    ...        "section": rod}, "component.p.fe")
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: component.p.fe.ny: must be even (the root mid-edge is the \
interface node), got 3
    """
    check_keys(spec, KEYS | {"generator"}, where, required=("length", "nx", "material"))
    layout = get_str(spec, "layout", where, "grid", choices=("grid", "spine"))
    length, nx = _length_nx(spec, where)
    source = f"{where} (panel generator, {layout})"
    if layout == "spine":
        for key in _GRID_ONLY:
            if key in spec:
                raise InputError("does not apply to layout = \"spine\"", key=join(where, key))
        material = material_from_spec(spec["material"], join(where, "material"), materials)
        section = _section(spec, "section", where, sections)
        lay = spine_layout(length, nx)
        return assemble_frame(lay.coords, lay.node_ids, lay.elements, material, section,
                              source=source)
    check_keys(spec, spec.keys(), where, required=("width", "ny"))
    width, ny, k = _grid_keys(spec, where, nx)
    material = material_from_spec(spec["material"], join(where, "material"), materials)
    secs = np.array([_section(spec, "spar_section", where, sections),
                     _section(spec, "rib_section", where, sections)], dtype=object)
    lay = grid_layout(length, width, nx, ny, k)
    # default element axes: local y in the panel plane, local z along the panel normal
    return assemble_frame(lay.coords, lay.node_ids, lay.elements, material,
                          secs[lay.family].tolist(), source=source)


def count_nodes(spec: Mapping[str, Any], where: str) -> int:
    """Nodes of the panel ``spec`` would build (its layout, no matrices).

    Examples
    --------
    >>> count_nodes({"layout": "spine", "length": 6.0, "nx": 6}, "component.p.fe")
    7
    """
    length, nx = _length_nx(spec, where)
    if get_str(spec, "layout", where, "grid", choices=("grid", "spine")) == "spine":
        return int(spine_layout(length, nx).node_ids.size)
    width, ny, k = _grid_keys(spec, where, nx)
    return int(grid_layout(length, width, nx, ny, k).node_ids.size)


def _length_nx(spec: Mapping[str, Any], where: str) -> tuple[float, int]:
    """``length`` and ``nx`` of ``spec``; ``nx`` refused here when its K and M would not fit
    in memory, before a layout (:func:`count_nodes` builds one) is."""
    length = get_float(spec, "length", where, positive=True, maximum=MAX_LENGTH)
    nx = get_int(spec, "nx", where, minimum=1)
    check_memory(frame_bytes(nx), f"K and M of {nx} elements", key=join(where, "nx"))
    return length, nx


def _grid_keys(spec: Mapping[str, Any], where: str, nx: int) -> tuple[float, int, int]:
    """``width``, ``ny`` and ``subdivisions`` of a grid ``spec``, checked as :func:`_length_nx`
    checks ``nx``."""
    width = get_float(spec, "width", where, positive=True, maximum=MAX_LENGTH)
    ny = get_int(spec, "ny", where, minimum=2)
    if ny % 2:
        raise InputError(f"must be even (the root mid-edge is the interface node), got {ny}",
                         key=join(where, "ny"))
    k = get_int(spec, "subdivisions", where, 1, minimum=1)
    n_el = (nx * (ny + 1) + (nx + 1) * ny) * k          # spars and ribs, each subdivided
    check_memory(frame_bytes(n_el), f"K and M of about {n_el} elements (nx = {nx}, ny = {ny}, "
                 f"subdivisions = {k})", key=where)
    return width, ny, k
