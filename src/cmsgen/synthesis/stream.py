"""Component by component: build, reduce, release, so that memory follows the largest component.

The synthesis never assembles global matrices, and it needs a component's FE matrices only
to form its mode set and its invariants (:mod:`cmsgen.synthesis.blocks`). The instances are
therefore taken children first (the reverse of the structure's parents-first order), and for
each one

1. its component's FE model is built (once per definition, kept only until the last
   instance that uses it is reduced), with its spiders and payloads (the instance models);
2. what its ancestors will need of it is kept: its node table and its rigid-body mass about
   its own origin, ``M_0 = Φ_r(0)ᵀ M Φ_r(0)`` (6 × 6; the appended masses of
   :mod:`cmsgen.synthesis.modesets` are formed from these);
3. its joints are formed (the appended masses of its children from their ``M_0``, the
   placements relative to it from the node tables), its mode set computed (through the
   cache), and its invariants projected;
4. the FE matrices are released: nothing of the run refers to them any more, and the
   freed memory is handed back to the OS (:func:`cmsgen.memory.release_freed`).

Peak memory is then that of the largest component's FE model and reduction (plus the
components still awaiting another instance, and the mode sets of all, which are the
result), not that of the structure. Node references of a component are checked when its
model is built (:func:`~cmsgen.model.references.check_nodes` with ``partial``), so an error
in a parent's node may come after its children's reductions.
"""

from __future__ import annotations

from collections.abc import Mapping
from functools import partial

import numpy as np

from cmsgen.assembly.placement import place_instances
from cmsgen.fe.model import FEModel
from cmsgen.fe.nodes import NodeTable, node_table
from cmsgen.fe.rigid import rigid_body_mass
from cmsgen.memory import release_freed
from cmsgen.model.components import build_component, instance_model_pair
from cmsgen.model.references import check_nodes
from cmsgen.model.structure import Structure
from cmsgen.modes import ModeSetCache, compute_mode_set
from cmsgen.runtime.progress import progress
from cmsgen.synthesis.blocks import InstanceBlocks, shared_instance_blocks
from cmsgen.synthesis.modesets import check_mode_count, instance_interfaces
from cmsgen.synthesis.reductions import located
from cmsgen.synthesis.stiffness_check import before_reduction

__all__ = ["instance_reductions"]


def instance_reductions(structure: Structure, fes: Mapping[str, FEModel] | None = None,
                        cache: ModeSetCache | None = None) -> dict[str, InstanceBlocks]:
    """The invariants of every instance (parents first), each component's FE model released
    once its instances are reduced (module docstring).

    Parameters
    ----------
    structure : Structure
    fes : mapping component → FEModel, optional
        Models to use instead of building them (then the caller holds them).
    cache : ModeSetCache, optional
        Shares the reductions of identical instances.

    Examples
    --------
    >>> from pathlib import Path
    >>> from cmsgen.model.loader import load_structure
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "platform_with_panels.toml")
    >>> cache = ModeSetCache()
    >>> blocks = instance_reductions(s, cache=cache)
    >>> list(blocks) == list(s.instances), cache.summary()
    (True, '2 reduction(s) done, 3 reused')
    >>> type(blocks["platform"].fe).__name__, blocks["panel_left"].n_modes
    ('NodeTable', 12)
    """
    cache = ModeSetCache() if cache is None else cache
    order = tuple(reversed(structure.instances))          # children before their parents
    name_of = {inst: structure.component_of(inst).name for inst in order}
    last_use = {name_of[inst]: k for k, inst in enumerate(order)}
    live: dict[str, FEModel] = dict(fes) if fes is not None else {}
    tables: dict[str, NodeTable] = {}      # component → node table (node positions)
    nodes: dict[str, NodeTable] = {}       # instance → node table of its instance model
    rigid: dict[str, np.ndarray] = {}      # instance → M_0 about its origin
    blocks: dict[str, InstanceBlocks] = {}
    plain: dict[tuple[str, int | None], InstanceBlocks] = {}   # instances = their component
    plain_m0: dict[str, np.ndarray] = {}
    for k, inst in enumerate(progress(order, "component reductions", len(order))):
        name = name_of[inst]
        if name not in live:
            live[name] = build_component(structure, name)
        if name not in tables:
            tables[name] = node_table(live[name])
            check_nodes(structure, tables, partial=True)
        component = live[name]
        model, eigen = instance_model_pair(structure, {name: component}, inst)
        if fes is None and last_use[name] == k:
            del live[name]                 # the component's last instance
        nodes[inst] = tables[name] if model is component else node_table(model)
        if model is component and name in plain_m0:
            rigid[inst] = plain_m0[name]
        else:
            rigid[inst] = rigid_body_mass(model.mass, model.coords, np.zeros(3))
            if model is component:
                plain_m0[name] = rigid[inst]
        placements = place_instances(structure, tables, top=inst)
        joints, boundary = instance_interfaces(structure, nodes, placements, inst, rigid)
        spec = structure.component_of(inst).modes
        with located(structure, inst):
            mode_set = compute_mode_set(
                eigen, joints, boundary, spec.set, spec.normal, imaginary=spec.imaginary,
                cache=cache, before=partial(before_reduction, structure, inst, eigen, joints,
                                            boundary, check_mode_count))
        blocks[inst] = shared_instance_blocks(structure, inst, model, component, mode_set,
                                              plain)
        del model, eigen, component        # the instance's FE matrices end here
        release_freed()                    # and leave the resident set
    return {inst: blocks[inst] for inst in structure.instances}

