"""What a structure's mode sets ask for, judged before any reduction runs: a low-order model
with no generalised coordinates at all (refused by every computing command), and mode sets
that run but represent the structure poorly (advice printed by ``cmsgen check``).

A ``fixed`` set (fixed-interface normal modes only, no static modes, Table II-3) on an
instance that carries appendages holds the nodes they join still in every mode: the joints
then move only with the instance's rigid-body motion, which the thesis's Table VII-27 shows
(172 % on case study III) and the ``constraint`` and ``redundant`` sets avoid.
"""

from __future__ import annotations

from collections.abc import Mapping

from cmsgen.model.structure import Structure
from cmsgen.modes.eigenproblem import EigenCounts

__all__ = ["asks_no_coordinates", "mode_set_advice"]


def asks_no_coordinates(structure: Structure,
                        counts: Mapping[str, EigenCounts | None]) -> bool:
    """Whether the mode sets ask for a low-order model without generalised coordinates: a
    clamped root, no free joint axis, and no instance keeping a normal or static mode
    (``counts`` from :func:`check_mode_counts`; a ``given`` component, None, keeps its modal
    coordinates and is taken to have some). Modes the reduction finds dependent are not
    foreseen: the synthesis refuses that case itself.

    Examples
    --------
    >>> from cmsgen.model.loader import load_structure
    >>> from pathlib import Path
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "timoshenko_beam.toml")
    >>> asks_no_coordinates(s, {"beam": EigenCounts(order=246, normal=240, static=0)})
    False
    """
    if not structure.clamped or any(a.free_axes for a in structure.attachments):
        return False
    for inst, c in counts.items():
        spec = structure.component_of(inst).modes
        if c is None or c.static > 0 or (c.normal if spec.normal is None else spec.normal) > 0:
            return False
    return True


def mode_set_advice(structure: Structure) -> tuple[str, ...]:
    """Advice on mode sets that run but represent the structure poorly: a ``fixed`` set on
    an instance with appendages holds the nodes they join still in every mode (no static
    modes, Table II-3), so their joints move only with its rigid-body motion — the thesis's
    Table VII-27 (172 % on case study III) — where ``constraint`` or ``redundant`` add them.

    Examples
    --------
    >>> from cmsgen.model.loader import load_structure
    >>> from pathlib import Path
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "platform_with_panels.toml")
    >>> mode_set_advice(s)
    ()
    """
    out = []
    for inst in structure.instances:
        children = structure.children(inst)
        comp = structure.component_of(inst)
        if comp.modes.set == "fixed" and children:
            at = ", ".join(f"{c.name} at node {c.parent_node}" for c in children)
            out.append(f"component.{comp.name}.modes: the fixed set of instance {inst!r} holds "
                       f"the nodes its appendages join ({at}) still in every mode, so their "
                       "joints move only with its rigid-body motion; set = \"constraint\" or "
                       "\"redundant\" adds static modes there (Table II-3, VII-27)")
    return tuple(out)
