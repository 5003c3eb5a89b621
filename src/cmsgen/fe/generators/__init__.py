"""Built-in finite-element generators, selected by ``fe.generator`` in a structure file.

Each generator module exposes ``KEYS: frozenset[str]`` (its allowed keys besides
``generator``), ``build(spec, where, *, materials=None, sections=None) -> FEModel`` and
``count_nodes(spec, where) -> int`` (the nodes it would build, from its layout alone).
Modules are imported lazily, on first use. The layout modules beside them
(:mod:`~cmsgen.fe.generators.frame_layout`, :mod:`~cmsgen.fe.generators.spaceframe_layout`)
are helpers of the generators, not generators.
"""

from __future__ import annotations

import importlib
from collections.abc import Mapping
from typing import Any

from cmsgen.errors import InputError
from cmsgen.fe.model import FEModel
from cmsgen.spec import check_keys, get_str

__all__ = ["GENERATORS", "build_generated", "count_generated_dofs"]

#: Generator name -> module implementing it.
GENERATORS: dict[str, str] = {
    "beam": "cmsgen.fe.generators.beam",
    "spaceframe": "cmsgen.fe.generators.spaceframe",
    "panel": "cmsgen.fe.generators.panel",
    "solid_block": "cmsgen.fe.generators.solid_block",
}


def build_generated(spec: Mapping[str, Any], where: str, *,
                    materials: Mapping[str, Mapping[str, Any]] | None = None,
                    sections: Mapping[str, Mapping[str, Any]] | None = None) -> FEModel:
    """Build the FE model of a ``fe = {generator = NAME, ...}`` table: ``GENERATORS[NAME]``.

    Parameters
    ----------
    spec : mapping
        The ``fe`` table, with ``generator`` and that generator's keys.
    where : str
        Dotted key of ``spec`` (``"component.boom.fe"``) for messages.
    materials, sections : mapping, optional
        The top-level ``[material.NAME]`` and ``[section.NAME]`` tables.

    Raises
    ------
    InputError
        Unknown generator (naming ``where.generator`` and the known ones) or key.

    Examples
    --------
    >>> fe = build_generated({"generator": "beam", "length": 2.0, "elements": 4,
    ...                       "material": {"E": 7e10, "rho": 2700.0},
    ...                       "section": {"type": "circular_tube", "outer_diameter": 0.05,
    ...                                   "thickness": 0.002}}, "component.boom.fe")
    >>> fe.n_nodes, fe.node_ids.tolist()
    (5, [1, 2, 3, 4, 5])
    >>> build_generated({"generator": "bean"}, "component.boom.fe")
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: component.boom.fe.generator: 'bean' is not one of beam, \
spaceframe, panel, solid_block (did you mean 'beam'?)
    """
    if not isinstance(spec, Mapping):
        raise InputError(f"expected a table, got {spec!r}", key=where)
    name = get_str(spec, "generator", where, choices=list(GENERATORS))
    module = importlib.import_module(GENERATORS[name])
    check_keys(spec, module.KEYS | {"generator"}, where)
    return module.build(spec, where, materials=materials, sections=sections)


def count_generated_dofs(spec: Mapping[str, Any], where: str) -> int | None:
    """DOFs (6 per node) the ``fe = {generator = NAME, ...}`` table would build, from the
    generator's layout without its matrices; None when the table is not valid (its build
    says why).

    Examples
    --------
    >>> count_generated_dofs({"generator": "beam", "elements": 4}, "component.boom.fe")
    30
    >>> count_generated_dofs({"generator": "bean"}, "component.boom.fe") is None
    True
    """
    try:
        name = get_str(spec, "generator", where, choices=tuple(GENERATORS))
        return 6 * int(importlib.import_module(GENERATORS[name]).count_nodes(spec, where))
    except InputError:
        return None
