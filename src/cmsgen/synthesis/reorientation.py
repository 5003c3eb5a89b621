"""Model D at a new orientation of one attachment, with the mode sets that depend on it
recomputed (thesis II-5, VI-2-5-4).

Turning attachment ``c`` (parent ``p``) changes two inputs of the component mode sets
(Table II-3), and no other:

- the frame ``F = C_c`` of ``p``'s outboard joint at ``c.parent_node``: the rotations the joint
  locks turn with the child, so the interface constraint set C of ``p`` at that node turns
  too, unless the joint locks all three rotations or none (its locked span is then that of
  the frame axes whatever they are) or the turn is about an axis that keeps the locked span;
- the appended rigid-body mass (eq. II-4) of every joint on the path from ``c`` up to the
  root: the subtree of ``c`` turned in the frame of each ancestor.

``c`` and its descendants see their joints in their own frames, and the other branches do not
move relative to their parents, so their mode sets are unchanged. Instance ``i``'s mode set is
therefore recomputed exactly when

- ``i = p``, its set ``fixed`` or ``constraint``, and the span of the rotations locked at
  ``c.parent_node`` (by all of ``p``'s joints there, :func:`~cmsgen.modes.dofsets.
  joint_frames`) moved: these sets hold C (and the constraint set has a static mode for
  each of its DOFs), and only C's span enters them;
- ``i = p``, its set ``redundant``, and the locked joint axes there moved: its choice of
  the redundant constraints R among the C DOFs is of the DOFs themselves, not of their span;
- ``i = p`` or an ancestor of ``p``, its set ``loaded``, and the appended mass of its joint
  toward ``c``, truncated for the joint's free axes (section II-2), changed: "the analyst
  would have to derive the loaded-interface mode set at each configuration of interest"
  (section II-5);

never for a ``free`` or ``given`` set. "Moved" and "changed" are against the nominal
configuration, to ``CHANGE`` relative: a turn by 0° or 360°, or one that leaves an
axisymmetric subtree's mass as it was, recomputes nothing, and :func:`resynthesise` is then
:func:`~cmsgen.synthesis.reduced.reorient`, the synthesis alone.

The joints are formed as :mod:`cmsgen.synthesis.stream` forms them, from the instances' node
tables and their rigid-body masses about their origins, ``M_0``, here read off the
invariants (the lower-right 6 × 6 of ``M̄_j`` is the rigid-body mass about ``J``): no FE model
is needed to decide, only to recompute.
"""

from __future__ import annotations

from collections.abc import Mapping
from functools import partial

import numpy as np

from cmsgen.assembly.placement import place_instances
from cmsgen.errors import ModelError
from cmsgen.fe.model import FEModel
from cmsgen.fe.nodes import NodeTable
from cmsgen.model.components import build_component, instance_model_pair
from cmsgen.model.joints import Attachment
from cmsgen.model.structure import Structure
from cmsgen.modes import Interface, ModeSetCache, compute_mode_set
from cmsgen.modes.dofsets import joint_frames
from cmsgen.modes.rigid_columns import shift_origin
from cmsgen.synthesis.blocks import instance_blocks
from cmsgen.synthesis.modesets import appended_mass, check_mode_count, instance_interfaces
from cmsgen.synthesis.reduced import ReducedModel, _assemble, _layout, expansions, reorient

__all__ = ["CHANGE", "dependent_mode_sets", "resynthesise", "rigid_masses"]

#: Relative change of a locked span (its projector) or of a truncated appended mass (to its
#: largest entry) below which a mode set's input counts as unchanged: round-off of a turn.
CHANGE = 1e-12

#: Sets that hold the interface constraint set C (or have static modes of it).
_HOLD_C = ("fixed", "constraint", "redundant")


def rigid_masses(model: ReducedModel) -> dict[str, np.ndarray]:
    """Each instance's rigid-body mass about its own origin, ``M_0`` (6, 6), from its
    invariants: ``M̄_j``'s lower-right block is ``Φ_r(J)ᵀ M Φ_r(J)`` and
    ``Φ_r(0) = Φ_r(J) T(−x_J)`` (:func:`~cmsgen.modes.rigid_columns.shift_origin`).

    Examples
    --------
    >>> from pathlib import Path
    >>> from cmsgen.fe.rigid import rigid_body_mass
    >>> from cmsgen.model.loader import load_structure
    >>> from cmsgen.model.components import build_components, instance_fe
    >>> from cmsgen.synthesis.reduced import synthesise
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "platform_with_panels.toml")
    >>> m0 = rigid_masses(synthesise(s))["panel_left"]
    >>> fe = instance_fe(s, build_components(s), "panel_left")
    >>> ref = rigid_body_mass(fe.mass, fe.coords, np.zeros(3))
    >>> bool(np.allclose(m0, ref, rtol=0, atol=1e-12 * abs(ref).max()))
    True
    """
    out = {}
    for inst, b in model.blocks.items():
        m = b.mass[-6:, -6:]
        if b.origin is not None:
            t = shift_origin(-np.asarray(b.origin))
            m = t.T @ m @ t
        out[inst] = 0.5 * (m + m.T)
    return out


def _tables(model: ReducedModel) -> tuple[dict[str, NodeTable], dict[str, NodeTable]]:
    """(component → node table, for the placements; instance → its node table)."""
    s = model.structure
    nodes = {inst: model.blocks[inst].fe for inst in s.instances}
    tables: dict[str, NodeTable] = {}
    for inst in s.instances:
        tables.setdefault(s.component_of(inst).name, nodes[inst])
    return tables, nodes


def _joints(structure: Structure, tables: Mapping[str, NodeTable],
            nodes: Mapping[str, NodeTable], rigid: Mapping[str, np.ndarray], inst: str
            ) -> tuple[list[Interface], list[int]]:
    """All the joints and the boundary of ``inst``, as the synthesis forms them."""
    placements = place_instances(structure, tables, top=inst)
    return instance_interfaces(structure, nodes, placements, inst, rigid)


def _toward(structure: Structure, tables: Mapping[str, NodeTable],
            nodes: Mapping[str, NodeTable], rigid: Mapping[str, np.ndarray], inst: str,
            child: str) -> Interface:
    """The joint of ``inst`` where ``child`` attaches, with its appended mass."""
    c = structure.attachment(child)
    placements = place_instances(structure, tables, top=inst)
    return Interface(c.parent_node, c.orientation.matrix(), c.locked, inboard=False,
                     appended_mass=appended_mass(structure, nodes, placements, inst, child,
                                                 rigid))


def _locked_at(structure: Structure, inst: str, node: int) -> np.ndarray:
    """The locked rotation axes (3, k) of all the joints of ``inst`` at ``node``, combined
    (:func:`~cmsgen.modes.dofsets.joint_frames`; no appended mass needed)."""
    joints = [Interface(c.parent_node, c.orientation.matrix(), c.locked, inboard=False)
              for c in structure.children(inst) if c.parent_node == node]
    if inst != structure.root and structure.attachment(inst).node == node:
        a = structure.attachment(inst)
        joints.append(Interface(a.node, np.eye(3), a.locked, inboard=True))
    frame, locked = joint_frames(joints)[node]
    return frame[:, locked]


def _mass_changed(before: Interface, after: Interface) -> bool:
    """Whether the appended mass truncated for the free axes changed (module docstring)."""
    m0, m1 = before.truncated_mass(), after.truncated_mass()
    scale = max(float(np.abs(m0).max()), float(np.abs(m1).max()), 1e-300)
    return float(np.abs(m1 - m0).max()) > CHANGE * scale


def _axes_changed(set_: str, a0: np.ndarray, a1: np.ndarray) -> bool:
    """Whether the locked axes (redundant set) or their span (fixed, constraint) moved."""
    if a0.shape != a1.shape:
        return True
    if set_ == "redundant":
        return float(np.abs(a1 - a0).max(initial=0.0)) > CHANGE
    return float(np.abs(a1 @ a1.T - a0 @ a0.T).max(initial=0.0)) > CHANGE


def dependent_mode_sets(model: ReducedModel, attachment: Attachment
                        ) -> dict[str, tuple[list[Interface], list[int]]]:
    """The instances whose mode set changes when ``attachment`` replaces its namesake
    (module docstring), parents first, each with its joints and boundary there.

    The attachment must keep its component, parent and own node (as for
    :func:`~cmsgen.synthesis.reduced.reorient`); moved to another ``parent_node``, the
    parent's set (unless free or given) is recomputed too, and its loaded ancestors' if the
    appended masses changed.

    Examples
    --------
    The bundled platform (constraint set) with clamped panels: turning a panel changes no
    mode set; with a loaded platform, the platform's.

    >>> import dataclasses
    >>> from pathlib import Path
    >>> from cmsgen.model.loader import load_structure
    >>> from cmsgen.synthesis.reduced import synthesise
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "platform_with_panels.toml")
    >>> a = s.attachment("panel_left")
    >>> turned = dataclasses.replace(a, orientation=a.orientation.then("y", 30))
    >>> list(dependent_mode_sets(synthesise(s), turned))
    []
    >>> c = s.components["platform"]
    >>> loaded = dataclasses.replace(c, modes=dataclasses.replace(c.modes, set="loaded"))
    >>> s2 = dataclasses.replace(s, components={**s.components, "platform": loaded})
    >>> list(dependent_mode_sets(synthesise(s2), turned))
    ['platform']
    """
    s0 = model.structure
    try:
        old = s0.attachment(attachment.name)
    except KeyError:
        raise ModelError(f"no attachment named {attachment.name!r}") from None
    if (attachment.component, attachment.parent, attachment.node) != (
            old.component, old.parent, old.node):
        raise ModelError(f"{attachment.name}: a reorientation keeps the component, parent and "
                         "node of the attachment (recompute the model otherwise)")
    s1 = s0.replace_attachment(attachment)
    moved = attachment.parent_node != old.parent_node
    tables, nodes = _tables(model)
    rigid: dict[str, np.ndarray] | None = None
    changed: list[str] = []
    child, inst = attachment.name, attachment.parent
    while True:
        set_ = s0.component_of(inst).modes.set
        if child == attachment.name and moved and set_ in ("loaded", *_HOLD_C):
            changed.append(inst)            # the joint itself moved to another node
        elif set_ == "loaded":
            rigid = rigid_masses(model) if rigid is None else rigid
            if _mass_changed(_toward(s0, tables, nodes, rigid, inst, child),
                             _toward(s1, tables, nodes, rigid, inst, child)):
                changed.append(inst)
        elif child == attachment.name and set_ in _HOLD_C:
            node = attachment.parent_node
            if _axes_changed(set_, _locked_at(s0, inst, node), _locked_at(s1, inst, node)):
                changed.append(inst)
        if inst == s0.root:
            break
        child, inst = inst, s0.attachment(inst).parent
    if changed and rigid is None:
        rigid = rigid_masses(model)
    out = {i: _joints(s1, tables, nodes, rigid, i) for i in changed}
    return {i: out[i] for i in s0.instances if i in out}


def resynthesise(model: ReducedModel, attachment: Attachment, *,
                 fes: dict[str, FEModel] | None = None, cache: ModeSetCache | None = None,
                 dependent: Mapping[str, tuple[list[Interface], list[int]]] | None = None
                 ) -> ReducedModel:
    """Model D with ``attachment`` replacing its namesake: the mode sets that depend on its
    orientation (:func:`dependent_mode_sets`, or ``dependent`` if given) recomputed as a
    fresh synthesis of the turned structure computes them, every other mode set and
    invariant reused (:func:`~cmsgen.synthesis.reduced.reorient` when none depends).

    ``fes`` (component → FE model) holds the components built for a recomputation, kept
    for the next call; ``cache`` shares the reductions.

    Examples
    --------
    >>> import dataclasses
    >>> from pathlib import Path
    >>> from cmsgen.model.loader import load_structure
    >>> from cmsgen.synthesis.reduced import synthesise
    >>> from cmsgen.synthesis.solve import reduced_eigen
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "platform_with_panels.toml")
    >>> c = s.components["platform"]
    >>> loaded = dataclasses.replace(c, modes=dataclasses.replace(c.modes, set="loaded"))
    >>> s = dataclasses.replace(s, components={**s.components, "platform": loaded})
    >>> a = s.attachment("panel_left")
    >>> turned = dataclasses.replace(a, orientation=a.orientation.then("y", 30))
    >>> rm = resynthesise(synthesise(s), turned)
    >>> fresh = synthesise(s.replace_attachment(turned))
    >>> f, g = reduced_eigen(rm).frequencies_hz[6:], reduced_eigen(fresh).frequencies_hz[6:]
    >>> bool(np.allclose(f, g, rtol=1e-9, atol=0))
    True
    """
    deps = dependent_mode_sets(model, attachment) if dependent is None else dependent
    if not deps:
        return reorient(model, attachment)
    fes = {} if fes is None else fes
    cache = ModeSetCache() if cache is None else cache
    structure = model.structure.replace_attachment(attachment)
    blocks = dict(model.blocks)
    for inst, (joints, boundary) in deps.items():
        comp = structure.component_of(inst)
        if comp.name not in fes:
            fes[comp.name] = build_component(structure, comp.name)
        fe, eigen = instance_model_pair(structure, {comp.name: fes[comp.name]}, inst)
        spec = comp.modes
        mode_set = compute_mode_set(
            eigen, joints, boundary, spec.set, spec.normal, imaginary=spec.imaginary,
            cache=cache, before=partial(check_mode_count, structure, inst, fe, joints,
                                        boundary))
        node = None if inst == structure.root else structure.attachment(inst).node
        blocks[inst] = instance_blocks(fe, mode_set, node, comp.damping)
    offsets, _ = _layout(structure, blocks)
    return _assemble(structure, blocks, offsets, expansions(structure, blocks, offsets))
