"""The symbolic model (method III) of a structure file: one BodyData per instance.

Every instance ``j`` becomes a body whose floating frame has its origin at the junction
node J (the root's at its own origin), with the component mode set of the synthesis
(:func:`cmsgen.synthesis.instance_mode_sets`, the same reduction as model D) minus its
rigid columns, which the frame coordinates replace (ch. IV, eq. IV-11):

    u_j = Φ_r(x − x_J) [v_j; ω_j] + Φ_j[:, n_rigid:] η_j          (6n_j,)

    q = [X, φ (free root) | α (free joint axes) | η_root, η_1, …]   (n_q,)

with the child's frame ``C_j = C_def(θ_J) C_nom C_rot(α)`` (:mod:`cmsgen.symbolic.kinematics`),
``joint_position = x_P − x_Jp`` (the parent node relative to the parent's frame origin) and
``parent_node_modes = Φ_p[P, n_rigid:]``. Payloads come in through
:func:`~cmsgen.model.components.instance_fe`; structural damping g is a frequency-domain
quantity left to the linear exports; viscous dampers enter the Rayleigh function of the
body velocities, ``D_j = ½ ξ_jᵀ Z̄_jᵀ C_j Z̄_j ξ_j`` with ``ξ_j = [v_j; ω_j; η̇_j]`` and
``Z̄_j = [Φ_r(x − x_J) | Φ_j]`` (eqs. IV-26 … IV-29).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from cmsgen.assembly.global_fe import damper_matrix
from cmsgen.assembly.placement import place_instances
from cmsgen.errors import ModelError
from cmsgen.fe.model import FEModel
from cmsgen.fe.rigid import rigid_body_modes
from cmsgen.model.components import build_components, instance_fe
from cmsgen.model.structure import AXES, Structure
from cmsgen.modes import ModeSet, ModeSetCache
from cmsgen.symbolic.bodies import BodyData
from cmsgen.synthesis.modesets import instance_mode_sets

__all__ = ["StructureBodies", "structure_bodies"]


@dataclass(frozen=True, eq=False)
class StructureBodies:
    """The bodies of a structure with the FE models and mode sets they were built from.

    ``order`` maps model-D coordinates onto the symbolic ones: coordinate ``k`` of the
    synthesis (:func:`cmsgen.synthesis.synthesise`) is symbolic coordinate ``order[k]``.
    """

    structure: Structure
    bodies: tuple[BodyData, ...]
    models: Mapping[str, FEModel]
    mode_sets: Mapping[str, ModeSet]
    names: tuple[str, ...]
    order: np.ndarray


def _masked(a: sp.spmatrix, absent: np.ndarray) -> sp.csr_matrix:
    if not np.any(absent):
        return sp.csr_matrix(a)
    keep = sp.diags((~absent).astype(float))
    return sp.csr_matrix(keep @ a @ keep)


def _viscous(fe: FEModel, structure: Structure, inst: str, coords: np.ndarray,
             phi: np.ndarray) -> np.ndarray | None:
    dampers = structure.component_of(inst).damping.dampers
    if not dampers:
        return None
    rigid = rigid_body_modes(coords)
    rigid[fe.absent] = 0.0
    z = np.hstack([rigid, phi])
    c = z.T @ (damper_matrix(fe, dampers) @ z)
    return 0.5 * (c + c.T)


def _names(structure: Structure, sets: Mapping[str, ModeSet]) -> tuple[list[str], list[str]]:
    """Symbolic coordinate names and the same names in model-D order."""
    root = structure.root
    rigid = [f"{root}:pos_{a}" for a in AXES] + [f"{root}:phi{k}" for k in (1, 2, 3)]
    sym = rigid[:sets[root].n_rigid]
    d_order = list(sym)
    joints = []
    for a in structure.attachments:
        joints += [f"{a.name}:rot_{ax}" for ax in a.free_axes]
    sym += joints
    for inst in structure.instances:
        ms = sets[inst]
        modal = [f"{inst}:eta{j + 1}" for j in range(ms.n_modes - ms.n_rigid)]
        sym += modal
        if inst != root:
            d_order += [f"{inst}:rot_{ax}" for ax in structure.attachment(inst).free_axes]
        d_order += modal
    return sym, d_order


def structure_bodies(structure: Structure, *, cache: ModeSetCache | None = None,
                     fes: Mapping[str, FEModel] | None = None) -> StructureBodies:
    """BodyData of every instance of ``structure``, root first (module docstring).

    Parameters
    ----------
    structure : Structure
    cache : ModeSetCache, optional
        Shares reductions between identical instances (as the synthesis does).
    fes : mapping component → FEModel, optional
        From :func:`~cmsgen.model.components.build_components` when not given.

    Examples
    --------
    >>> from pathlib import Path
    >>> from cmsgen.model.loader import load_structure
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "platform_with_panels.toml")
    >>> sb = structure_bodies(s)
    >>> [(b.name, b.parent, b.axes[0], b.n_modes) for b in sb.bodies][:2]
    [('platform', None, 'free', 30), ('panel_left', 0, 'locked', 12)]
    >>> len(sb.names), sb.order[:7].tolist()
    (60, [0, 1, 2, 3, 4, 5, 6])
    """
    if fes is None:
        fes = build_components(structure)
    placements = place_instances(structure, fes)
    models = {inst: instance_fe(structure, fes, inst) for inst in structure.instances}
    sets = instance_mode_sets(structure, models, placements, cache)
    index = {inst: k for k, inst in enumerate(structure.instances)}
    origins: dict[str, np.ndarray] = {}
    bodies: list[BodyData] = []
    for inst in structure.instances:
        fe, ms = models[inst], sets[inst]
        phi = np.asarray(ms.vectors[:, ms.n_rigid:])
        mass = _masked(fe.mass, fe.absent)
        if inst == structure.root:
            want = 6 if structure.free else 0
            if ms.n_rigid != want:
                raise ModelError(f"{inst}: the root mode set has {ms.n_rigid} rigid columns, "
                                 f"expected {want}")
            origins[inst] = np.zeros(3)
            axes = ("free",) * 3 if structure.free else ("locked",) * 3
            bodies.append(BodyData(inst, None, np.zeros(3), None, np.eye(3), axes, mass,
                                   fe.stiffness, fe.coords, phi,
                                   damping=None, viscous=_viscous(fe, structure, inst,
                                                                  fe.coords, phi)))
            continue
        a = structure.attachment(inst)
        if ms.n_rigid != len(a.free_axes):
            raise ModelError(f"{inst}: its mode set has {ms.n_rigid} rigid columns for "
                             f"{len(a.free_axes)} free joint axes")
        origin = fe.coords[fe.node_index(a.node)]
        origins[inst] = origin
        coords = fe.coords - origin
        pfe, pms = models[a.parent], sets[a.parent]
        rows = pfe.node_dofs(a.parent_node)
        joint = pfe.coords[pfe.node_index(a.parent_node)] - origins[a.parent]
        parent_rows = np.asarray(pms.vectors[rows, pms.n_rigid:])
        bodies.append(BodyData(inst, index[a.parent], joint, parent_rows,
                               a.orientation.matrix(), tuple(str(k) for k in a.axes), mass,
                               fe.stiffness, coords, phi,
                               viscous=_viscous(fe, structure, inst, coords, phi)))
    sym, d_order = _names(structure, sets)
    pos = {name: k for k, name in enumerate(sym)}
    order = np.array([pos[name] for name in d_order], dtype=np.int64)
    return StructureBodies(structure, tuple(bodies), models, sets, tuple(sym), order)
