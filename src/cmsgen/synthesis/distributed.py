"""Component by component on Dask workers: each component's FE model is built, reduced and
projected on one worker, and only its mode set and invariants come back.

The same work as :mod:`cmsgen.synthesis.stream`, as tasks of a
:class:`~cmsgen.runtime.cluster.Runner` with an open cluster, in two rounds:

1. *build and survey*, one task per distinct component: the worker builds the component's
   FE model (generated, or read from its files: a remote worker must see the same paths)
   and keeps it; a second task on it sends back what the placements and the joints need —
   the node tables, each instance's rigid-body mass about its origin
   ``M_0 = Φ_r(0)ᵀ M Φ_r(0)`` (6 × 6) and the content hash of each instance's eigenproblem
   model (:func:`~cmsgen.modes.cache.fe_digest`);
2. here: the placements, the joints of every instance (appended masses from the children's
   ``M_0``) and the mode-set keys (:func:`~cmsgen.modes.cache.mode_set_key`); instances of
   equal key share one reduction (one task), a key found in the cache none (the task only
   projects);
3. *reduce and project*, one task per key, run by Dask on the worker that holds the
   component's model (data locality: the FE model never travels): the checks of
   :func:`~cmsgen.synthesis.modesets.check_mode_count`, the reduction, and the invariants
   of each of its instances (:func:`~cmsgen.synthesis.blocks.instance_blocks`); the mode
   set and the invariants come back, and the workers drop the models.

This process holds no FE model, only node tables, mode sets and invariants: the memory of
the whole tree is that of the components being reduced at the same time (one per worker)
plus the results. The functions run on the same numbers as in one process (the Lanczos
start vectors are fixed), so the results do not depend on the worker count.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from cmsgen.assembly.placement import place_instances
from cmsgen.fe.model import FEModel
from cmsgen.fe.nodes import NodeTable, node_table
from cmsgen.fe.rigid import rigid_body_mass
from cmsgen.model.components import build_component, instance_model_pair
from cmsgen.model.references import check_nodes
from cmsgen.model.structure import Structure
from cmsgen.modes import Interface, ModeSet, ModeSetCache
from cmsgen.modes.cache import fe_digest, mode_set_key
from cmsgen.modes.modeset import reduce_component
from cmsgen.runtime.cluster import Runner
from cmsgen.synthesis.blocks import InstanceBlocks, shared_instance_blocks
from cmsgen.synthesis.modesets import instance_interfaces
from cmsgen.synthesis.reductions import located
from cmsgen.synthesis.stiffness_check import before_reduction

__all__ = ["Survey", "distributed_reductions"]


@dataclass(frozen=True)
class Survey:
    """What this process needs of one component's FE model before any reduction.

    Attributes
    ----------
    table : NodeTable
        The component's node table.
    nodes : mapping instance → NodeTable
        Node tables of the instances whose model differs from the component's (spiders,
        payloads).
    rigid : mapping instance → ndarray (6, 6)
        ``M_0`` of each instance's model about its origin.
    digest : mapping instance → str
        Content hash of each instance's eigenproblem model.
    n_dof : mapping instance → int
        DOFs of each instance's eigenproblem model.
    source : mapping instance → str
        The name of each instance's eigenproblem model (what the warnings of a mode set
        read from the cache name, :func:`~cmsgen.modes.notes.issue_notes`).
    """

    table: NodeTable
    nodes: Mapping[str, NodeTable]
    rigid: Mapping[str, np.ndarray]
    digest: Mapping[str, str]
    n_dof: Mapping[str, int]
    source: Mapping[str, str] = field(default_factory=dict)


def _build(structure: Structure, name: str, fe: FEModel | None) -> FEModel:
    """The component's FE model, built here unless given."""
    return build_component(structure, name) if fe is None else fe


def _instances_of(structure: Structure, name: str) -> list[str]:
    return [i for i in structure.instances if structure.component_of(i).name == name]


def survey(structure: Structure, name: str, fe: FEModel) -> Survey:
    """The :class:`Survey` of component ``name`` from its FE model ``fe`` (a task).

    Examples
    --------
    >>> from pathlib import Path
    >>> from cmsgen.model.loader import load_structure
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "platform_with_panels.toml")
    >>> sv = survey(s, "panel", build_component(s, "panel"))
    >>> sorted(sv.rigid) == sorted(i for i in s.instances if i != "platform"), dict(sv.nodes)
    (True, {})
    """
    table = node_table(fe)
    check_nodes(structure, {name: table}, partial=True)
    nodes, rigid, digest, n_dof, source = {}, {}, {}, {}, {}
    own_m0 = own_digest = None                 # of the component's own model, once
    for inst in _instances_of(structure, name):
        model, eigen = instance_model_pair(structure, {name: fe}, inst)
        if model is fe:
            if own_m0 is None:
                own_m0 = rigid_body_mass(fe.mass, fe.coords, np.zeros(3))
            rigid[inst] = own_m0
        else:
            nodes[inst] = node_table(model)
            rigid[inst] = rigid_body_mass(model.mass, model.coords, np.zeros(3))
        if eigen is fe:
            own_digest = own_digest or fe_digest(fe)
            digest[inst] = own_digest
        else:
            digest[inst] = fe_digest(eigen)
        n_dof[inst] = eigen.n_dof
        source[inst] = str(eigen.source)
    return Survey(table, nodes, rigid, digest, n_dof, source)


def reduce_group(structure: Structure, fe: FEModel,
                 members: tuple[tuple[str, tuple[Interface, ...], tuple[int, ...]], ...],
                 mode_set: ModeSet | None) -> tuple[ModeSet, dict[str, InstanceBlocks]]:
    """The mode set shared by ``members`` (instance, joints, boundary) of one component,
    reduced from ``fe`` unless given, and the invariants of each member (a task).

    Examples
    --------
    >>> from pathlib import Path
    >>> from cmsgen.model.loader import load_structure
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "platform_with_panels.toml")
    >>> fe = build_component(s, "panel")
    >>> ms, blocks = reduce_group(s, fe, (("panel_left", (), ()), ("panel_right", (), ())),
    ...                           None)       # no joint given: free, 6 rigid + 12 normal
    >>> blocks["panel_left"] is blocks["panel_right"], ms.n_modes
    (True, 18)
    """
    name = structure.component_of(members[0][0]).name
    spec = structure.component_of(members[0][0]).modes
    out: dict[str, InstanceBlocks] = {}
    plain: dict[tuple[str, int | None], InstanceBlocks] = {}   # models that are fe
    for inst, joints, boundary in members:
        model, eigen = instance_model_pair(structure, {name: fe}, inst)
        if mode_set is None:
            before_reduction(structure, inst, eigen, joints, boundary)
            with located(structure, inst):
                mode_set = reduce_component(eigen, list(joints), list(boundary), spec.set,
                                            spec.normal, spec.imaginary)
        out[inst] = shared_instance_blocks(structure, inst, model, fe, mode_set, plain)
    return mode_set, out


def distributed_reductions(structure: Structure, runner: Runner,
                           fes: Mapping[str, FEModel] | None = None,
                           cache: ModeSetCache | None = None) -> dict[str, InstanceBlocks]:
    """The invariants of every instance (parents first), every component built, reduced and
    projected on the workers of ``runner`` (module docstring).

    Parameters
    ----------
    structure : Structure
    runner : Runner
        Its cluster is opened if it is not.
    fes : mapping component → FEModel, optional
        Models to send to the workers instead of building them there.
    cache : ModeSetCache, optional
        Shares the reductions of identical instances (and runs, if on disk).

    Examples
    --------
    >>> from pathlib import Path
    >>> from cmsgen.model.loader import load_structure
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "platform_with_panels.toml")
    >>> with Runner(workers=2) as run:                          # doctest: +SKIP
    ...     blocks = distributed_reductions(s, run)
    >>> blocks["panel_left"].n_modes                            # doctest: +SKIP
    12
    """
    cache = ModeSetCache() if cache is None else cache
    runner.open()
    names = list(dict.fromkeys(structure.component_of(i).name for i in structure.instances))
    given = fes or {}
    built = {n: runner.submit(_build, structure, n, given.get(n)) for n in names}
    surveys = dict(zip(names, runner.gather([runner.submit(survey, structure, n, built[n])
                                             for n in names], "component models"),
                       strict=True))
    tables = {n: sv.table for n, sv in surveys.items()}
    check_nodes(structure, tables)
    nodes, rigid, digest, n_dof, source = {}, {}, {}, {}, {}
    for sv in surveys.values():
        for inst in sv.rigid:
            nodes[inst] = sv.nodes.get(inst, sv.table)
            rigid[inst], digest[inst] = sv.rigid[inst], sv.digest[inst]
            n_dof[inst], source[inst] = sv.n_dof[inst], sv.source.get(inst)
    placements = place_instances(structure, tables)
    groups: dict[str, list] = {}                 # key → members, in instance order
    for inst in structure.instances:
        joints, boundary = instance_interfaces(structure, nodes, placements, inst, rigid)
        spec = structure.component_of(inst).modes
        imaginary = None if spec.imaginary is None else tuple(spec.imaginary)
        key = mode_set_key(digest[inst], joints, boundary, spec.set, spec.normal, imaginary)
        groups.setdefault(key, []).append((inst, tuple(joints), tuple(boundary)))
    found: dict[str, ModeSet | None] = {}
    for key, members in groups.items():
        found[key] = cache.lookup(key, n_dof[members[0][0]], source[members[0][0]])
        cache.reused += len(members) - 1          # identical instances share the set
    pending = [runner.submit(reduce_group, structure,
                             built[structure.component_of(m[0][0]).name], tuple(m), found[k])
               for k, m in groups.items()]
    results = runner.gather(pending, "component reductions")
    for p in built.values():
        p.release()                              # the workers drop the FE models
    out: dict[str, InstanceBlocks] = {}
    for key, (mode_set, blocks) in zip(groups, results, strict=True):
        if found[key] is None:
            cache.add(key, mode_set)
        out.update(blocks)
    return {inst: out[inst] for inst in structure.instances}
