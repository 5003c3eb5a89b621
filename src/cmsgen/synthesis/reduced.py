"""The low-order model D (method III, eqs. V-53 … V-67, V-73, V-74, V-83, V-84), any tree.

Generalised coordinates ``q`` (n_q,) stack, instance by instance (root first), the modal
coordinates η_j of each instance's mode set: for a free root its 6 rigid-body coordinates
come first, for a child its free-axis joint rotations. The junction motion of a child j at
its node J, from the motion of its parent p at ``parent_node`` P, is

    a_j = P_j (Π_j η_p + Y_j a_p) = A_j q              A_j (6, n_q)
    P_j = diag(C_jᵀ, C_jᵀ)           frame rotation (V-60), C_j the attachment orientation
    Y_j = Φ_r^(p)(J_p)[P]            rigid transport of the parent's junction motion (V-61, V-62)
    Π_j = Φ_p[P]                     the parent's corrected modes at P (V-64)

(A_root = 0). Instance j's DOFs are ``u_j = Z_j E_j q`` with ``E_j = [S_j; A_j]``
((m_j + 6), n_q), S_j selecting η_j, and the global matrices are sums of small blocks

    M = Σ_j E_jᵀ M̄_j E_j,  K = Σ_j E_jᵀ K̄_j E_j,  D = Σ_j E_jᵀ D̄_j E_j,  C = Σ_j E_jᵀ C̄_j E_j

with the per-instance invariants of :mod:`cmsgen.synthesis.blocks`: no transformation over
the mesh is ever formed. A reorientation (section VI-2-5-4) only changes the A_j of the
re-oriented attachment and its descendants (:func:`reorient`), and the mode sets that depend
on its orientation (:mod:`cmsgen.synthesis.reorientation`).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from cmsgen.errors import ModelError
from cmsgen.fe.model import FEModel
from cmsgen.model.components import estimated_dofs
from cmsgen.model.joints import Attachment
from cmsgen.model.overrides import no_coordinates_error
from cmsgen.model.structure import Structure
from cmsgen.modes import ModeSetCache
from cmsgen.runtime.cluster import REDUCTION_WORK, Runner
from cmsgen.symbolic.bodies import Link
from cmsgen.symbolic.jacobians import body_jacobians, dense_jacobian
from cmsgen.symbolic.kinematics import Layout
from cmsgen.symbolic.recursion import junctions
from cmsgen.synthesis.blocks import InstanceBlocks
from cmsgen.synthesis.distributed import distributed_reductions
from cmsgen.synthesis.stream import instance_reductions

__all__ = ["ReducedModel", "expansions", "junction_tree", "reorient", "synthesise"]


@dataclass(frozen=True, eq=False)
class ReducedModel:
    """The synthesised low-order model (module docstring).

    Attributes
    ----------
    structure : Structure
    blocks : mapping instance → InstanceBlocks
    offsets : mapping instance → slice of q holding its η
    expansion : mapping instance → ndarray ((m_j + 6), n_q), ``E_j``
    mass, stiffness, structural, viscous : ndarray (n_q, n_q)
        M, K, the structural damping D (V-83, V-84) and the viscous damping C.
    labels : tuple of str
        ``INSTANCE:KIND:k`` per generalised coordinate.
    """

    structure: Structure
    blocks: Mapping[str, InstanceBlocks]
    offsets: Mapping[str, slice]
    expansion: Mapping[str, np.ndarray]
    mass: np.ndarray
    stiffness: np.ndarray
    structural: np.ndarray
    viscous: np.ndarray
    labels: tuple[str, ...]

    @property
    def n_dof(self) -> int:
        """Number of generalised coordinates n_q."""
        return int(self.mass.shape[0])

    @property
    def n_rigid(self) -> int:
        """Rigid-body coordinates: the free root's and the free joint axes'."""
        return sum(b.mode_set.n_rigid for b in self.blocks.values())


def _layout(structure: Structure, blocks: Mapping[str, InstanceBlocks]
            ) -> tuple[dict[str, slice], tuple[str, ...]]:
    offsets, labels, n = {}, [], 0
    for inst in structure.instances:
        ms = blocks[inst].mode_set
        offsets[inst] = slice(n, n + ms.n_modes)
        labels += [f"{inst}:{kind}:{k}" for k, kind in enumerate(ms.kinds)]
        n += ms.n_modes
    return offsets, tuple(labels)


def expansions(structure: Structure, blocks: Mapping[str, InstanceBlocks],
               offsets: Mapping[str, slice]) -> dict[str, np.ndarray]:
    """``E_j = [S_j; A_j]`` ((m_j + 6), n_q) of every instance (module docstring).

    See Also
    --------
    synthesise

    Examples
    --------
    A free beam ``hub`` (6 rigid + 4 normal modes) carrying ``arm`` on a revolute joint
    (1 joint angle + 4 normal modes): n_q = 15; the root has no junction (A_root = 0).

    >>> from pathlib import Path
    >>> from cmsgen.model.loader import parse_structure
    >>> beam = {"generator": "beam", "length": 2.0, "elements": 2,
    ...         "material": {"E": 7e10, "rho": 1000.0},
    ...         "section": {"type": "general", "A": 1e-3, "Iy": 1e-8, "Iz": 1e-8, "J": 2e-8}}
    >>> s = parse_structure({"name": "demo", "root": "hub",
    ...                      "component": {"hub": {"fe": beam, "modes": {"set": "free",
    ...                                                                  "normal": 4}},
    ...                                    "bar": {"fe": beam, "modes": {"normal": 4}}},
    ...                      "attach": [{"name": "arm", "component": "bar", "parent": "hub",
    ...                                  "parent_node": 3, "node": 1, "free_axes": ["z"],
    ...                                  "orientation": {"angles": [90, 0, 0]}}]}, Path("."))
    >>> rm = synthesise(s)
    >>> e = expansions(s, rm.blocks, rm.offsets)
    >>> {k: v.shape for k, v in e.items()}, bool(np.all(e["hub"][10:] == 0))
    ({'hub': (16, 15), 'arm': (11, 15)}, True)
    >>> all(np.array_equal(e[k], rm.expansion[k]) for k in e)
    True
    """
    n_q = max(s.stop for s in offsets.values())
    links, layout = junction_tree(structure, blocks, offsets)
    jacs = body_jacobians(links, layout, junctions(links, layout, np.zeros(n_q)))
    out: dict[str, np.ndarray] = {}
    for inst, jac in zip(structure.instances, jacs, strict=True):
        b = blocks[inst]
        e = np.zeros((b.n_modes + 6, n_q))
        e[np.arange(b.n_modes), np.arange(offsets[inst].start, offsets[inst].stop)] = 1.0
        e[b.n_modes:] = dense_jacobian(jac, n_q, like=e)
        out[inst] = e
    return out


def junction_tree(structure: Structure, blocks: Mapping[str, InstanceBlocks],
                  offsets: Mapping[str, slice]) -> tuple[list[Link], Layout]:
    """Model D as a tree of :class:`~cmsgen.symbolic.bodies.Link`: the junction motion
    a_j is the velocity of a body whose joints are all locked and whose parent's modal rows
    at P are the full Π_j = Φ_p[P] (rigid columns included: they carry the parent's own
    joint rotation), with joint point s = x_P − x_Jp, so at rest the recursion's maps are
    A_j = P_j Y_j and B_j = P_j (module docstring).

    Examples
    --------
    >>> from cmsgen.model.loader import load_structure
    >>> from pathlib import Path
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "platform_with_panels.toml")
    >>> rm = synthesise(s)
    >>> links, layout = junction_tree(s, rm.blocks, rm.offsets)
    >>> links[1].parent, links[1].parent_node_modes.shape, layout.root_rigid
    (0, (6, 36), None)
    """
    index = {inst: k for k, inst in enumerate(structure.instances)}
    links: list[Link] = []
    origins: dict[str, np.ndarray] = {}
    for inst in structure.instances:
        fe = blocks[inst].fe
        if inst == structure.root:
            origins[inst] = np.zeros(3)
            links.append(Link(inst, None, np.zeros(3), None, np.eye(3)))
            continue
        a = structure.attachment(inst)
        origins[inst] = fe.coords[fe.node_index(a.node)]
        parent = blocks[a.parent]
        pnode = parent.fe.node_index(a.parent_node)
        links.append(Link(inst, index[a.parent], parent.fe.coords[pnode] - origins[a.parent],
                          parent.rows(parent.fe.node_dofs(a.parent_node))[:, :parent.n_modes],
                          a.orientation.matrix()))
    locked = (("locked", -1),) * 3
    labels = _layout(structure, blocks)[1]
    layout = Layout(labels, (), None, (locked,) * len(links),
                    tuple((offsets[i].start, offsets[i].stop) for i in structure.instances))
    return links, layout


def _assemble(structure: Structure, blocks: Mapping[str, InstanceBlocks],
              offsets: Mapping[str, slice], exp: Mapping[str, np.ndarray]) -> ReducedModel:
    n_q = max(s.stop for s in offsets.values())
    if n_q == 0:        # clamped, no free joint axis, no mode kept (normal = 0, or dependent)
        raise no_coordinates_error(structure)
    mats = {name: np.zeros((n_q, n_q)) for name in ("mass", "stiffness", "structural",
                                                     "viscous")}
    for inst in structure.instances:
        b, e = blocks[inst], exp[inst]
        for name, out in mats.items():
            block = getattr(b, name)
            if name in ("structural", "viscous") and not np.any(block):
                continue
            out += e.T @ block @ e
    mats = {k: 0.5 * (v + v.T) for k, v in mats.items()}
    labels = _layout(structure, blocks)[1]
    return ReducedModel(structure, dict(blocks), dict(offsets), dict(exp), labels=labels,
                        **mats)


def synthesise(structure: Structure, fes: Mapping[str, FEModel] | None = None, *,
               cache: ModeSetCache | None = None, runner: Runner | None = None
               ) -> ReducedModel:
    """Reduce every instance and synthesise the low-order model D (module docstring).

    Parameters
    ----------
    structure : Structure
    fes : mapping component → FEModel, optional
        Built one component at a time when not given, each released once its instances are
        reduced (:func:`~cmsgen.synthesis.stream.instance_reductions`).
    cache : ModeSetCache, optional
        Shares the reductions of identical instances (and runs, if on disk).
    runner : Runner, optional
        Where the reductions run (:mod:`cmsgen.runtime.cluster`). When it asks for processes
        (``workers`` ≥ 2 or a scheduler), or is automatic and the distinct components'
        reductions are large enough (their DOFs known before they are built: from the
        generators' layouts; a component read from files keeps them here), each component
        is built, reduced and projected on a worker and this process holds no FE model
        (:func:`~cmsgen.synthesis.distributed.distributed_reductions`); otherwise they run
        here one component at a time, each component's FE model released after its
        reduction. Either way memory follows the largest component (one per worker).

    Examples
    --------
    >>> from cmsgen.model.loader import load_structure
    >>> from pathlib import Path
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "platform_with_panels.toml")
    >>> rm = synthesise(s)
    >>> rm.n_dof, rm.n_rigid, rm.expansion["panel_left"].shape
    (84, 6, (18, 84))
    """
    if runner is None or not runner.wants_processes(_reduction_work(structure, fes)):
        blocks = instance_reductions(structure, fes, cache)   # FE matrices released as it goes
    else:
        blocks = distributed_reductions(structure, runner, fes, cache)   # FE on the workers
    offsets, _ = _layout(structure, blocks)
    return _assemble(structure, blocks, offsets, expansions(structure, blocks, offsets))


def _reduction_work(structure: Structure, fes: Mapping[str, FEModel] | None
                    ) -> list[float] | None:
    """The work of each distinct component's reduction (``REDUCTION_WORK`` × its DOFs,
    :mod:`cmsgen.runtime.cluster`), known before any is built; None if one is not (read
    from files)."""
    names = dict.fromkeys(structure.component_of(i).name for i in structure.instances)
    work = []
    for name in names:
        n = fes[name].n_dof if fes is not None and name in fes else estimated_dofs(structure,
                                                                                  name)
        if n is None:
            return None
        work.append(float(REDUCTION_WORK * n))
    return work


def reorient(model: ReducedModel, *attachments: Attachment) -> ReducedModel:
    """Re-synthesise with attachments re-oriented or moved, reusing every mode set.

    Each new attachment replaces the one of the same name; it must keep its component,
    parent and own ``node`` (its orientation, ``parent_node`` and free axes' angles may
    change). Only the junction maps ``A_j`` are rebuilt (section VI-2-5-4): the component
    mode sets and invariants of the nominal configuration are kept. That is model D of the
    turned structure only where no mode set depends on the orientation (a loaded parent or
    ancestor, or a parent holding the locked rotations of a joint with free axes, do):
    :func:`cmsgen.synthesis.reorientation.resynthesise` recomputes those.

    Examples
    --------
    >>> from cmsgen.model.loader import load_structure
    >>> from pathlib import Path
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "platform_with_panels.toml")
    >>> rm = synthesise(s)
    >>> a = s.attachment("panel_left")
    >>> turned = reorient(rm, dataclasses.replace(a, orientation=a.orientation.then("y", 30)))
    >>> turned.blocks["platform"] is rm.blocks["platform"], turned.n_dof
    (True, 84)
    """
    structure = model.structure
    for att in attachments:
        try:
            old = structure.attachment(att.name)
        except KeyError:
            raise ModelError(f"no attachment named {att.name!r}") from None
        if (att.component, att.parent, att.node) != (old.component, old.parent, old.node):
            raise ModelError(f"{att.name}: a reorientation keeps the component, parent and "
                             "node of the attachment (recompute the model otherwise)")
        structure = structure.replace_attachment(att)
    exp = expansions(structure, model.blocks, model.offsets)
    return _assemble(structure, model.blocks, model.offsets, exp)


_ = dataclasses  # used in the doctest namespace
