"""The ``solid_block`` generator: a rectangular block of equal 8-node hexahedra (solid).

Its nodes carry ux, uy, uz only (rotations absent); join it to a joint with a spider
(``node = { spider = "rbe2", … }`` in ``[[attach]]``)::

    [component.block]
    fe = { generator = "solid_block", size = [1.0, 0.2, 0.2], elements = [10, 2, 2],
           material = { E = 7e10, rho = 2700.0, nu = 0.33 }, origin = [0, 0, 0], first_node = 1 }

Keys: ``size`` (m, three > 0) and ``elements`` (three ≥ 1) along x, y, z, ``material``
(inline or named; ``nu`` used, ``G`` ignored), all required; ``origin`` (default
``[0, 0, 0]``, the corner of least x, y, z) and ``first_node`` (default 1). Node
``first_node + i + (nx+1)(j + (ny+1)k)`` is at ``origin + (i, j, k) · size / elements``
(see :func:`cmsgen.fe.hexa.solid_block`).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from cmsgen.errors import InputError
from cmsgen.fe.hexa import solid_block
from cmsgen.fe.material import material_from_spec
from cmsgen.fe.model import FEModel
from cmsgen.memory import check_memory, solid_bytes
from cmsgen.spec import check_keys, get_int, get_vector, join

__all__ = ["KEYS", "build"]

#: Keys of the ``solid_block`` generator (besides ``generator``).
KEYS: frozenset[str] = frozenset({"size", "elements", "material", "origin", "first_node"})


def build(spec: Mapping[str, Any], where: str, *,
          materials: Mapping[str, Mapping[str, Any]] | None = None,
          sections: Mapping[str, Mapping[str, Any]] | None = None) -> FEModel:
    """A block of ``elements`` hexahedra filling ``size`` (module docstring).

    Examples
    --------
    >>> fe = build({"size": [2.0, 1.0, 1.0], "elements": [2, 1, 1],
    ...             "material": {"E": 1e6, "rho": 10.0}}, "component.block.fe")
    >>> fe.n_nodes, fe.source
    (12, 'component.block.fe (solid_block generator)')
    """
    check_keys(spec, KEYS | {"generator"}, where, required=("size", "elements", "material"))
    size = get_vector(spec, "size", where)
    if min(size) <= 0.0:
        raise InputError(f"every edge must be positive, got {list(size)}",
                         key=join(where, "size"))
    raw = spec["elements"]
    if (not isinstance(raw, list | tuple) or len(raw) != 3
            or not all(isinstance(v, int) and not isinstance(v, bool) and v >= 1 for v in raw)):
        shown = list(raw) if isinstance(raw, tuple) else raw     # as the file wrote it
        raise InputError(f"expected three integers ≥ 1 such as [10, 2, 2], got {shown!r}",
                         key=join(where, "elements"))
    n_el = raw[0] * raw[1] * raw[2]
    check_memory(solid_bytes(n_el), f"K and M of {n_el} hexahedra", key=join(where, "elements"))
    material = material_from_spec(spec["material"], join(where, "material"), materials)
    origin = get_vector(spec, "origin", where, (0.0, 0.0, 0.0))
    first = get_int(spec, "first_node", where, 1)
    return solid_block(tuple(size), tuple(raw), material.E, material.nu, material.rho,
                       tuple(origin), first, source=f"{where} (solid_block generator)")


def count_nodes(spec: Mapping[str, Any], where: str) -> int:
    """Nodes of the block ``spec`` would build, ``Π (n_i + 1)``, without building it.

    Examples
    --------
    >>> count_nodes({"elements": [2, 1, 1]}, "component.block.fe")
    12
    """
    raw = spec.get("elements")
    if (not isinstance(raw, list | tuple) or len(raw) != 3
            or not all(isinstance(v, int) and not isinstance(v, bool) and v >= 1 for v in raw)):
        shown = list(raw) if isinstance(raw, tuple) else raw     # as the file wrote it
        raise InputError(f"expected three integers ≥ 1 such as [10, 2, 2], got {shown!r}",
                         key=join(where, "elements"))
    return int(np.prod([v + 1 for v in raw]))
