"""The symbolic model (method III) of a structure file: one BodyData per instance.

Every instance ``j`` becomes a body whose floating frame has its origin at the junction
node J (the root's at its own origin), with the component mode set of the synthesis
(:func:`cmsgen.synthesis.instance_mode_sets`, the same reduction as model D) minus its
rigid columns, which the frame coordinates replace (ch. IV, eq. IV-11):

    u_j = Φ_r(x − x_J) [v_j; ω_j] + Φ_j[:, n_rigid:] η_j          (6n_j,)

    q = [X, φ (free root) | η_root | α_1 (free joint axes), η_1 | …]   (n_q,)

the coordinates of model D in its order (:mod:`cmsgen.symbolic.kinematics`), with the
child's frame ``C_j = C_def(θ_J) C_nom C_rot(α)`` (:mod:`cmsgen.symbolic.recursion`),
``joint_position = x_P − x_Jp`` (the parent node relative to the parent's frame origin) and
``parent_node_modes = Φ_p[P, n_rigid:]``. Payloads come in through
:func:`~cmsgen.model.components.instance_fe`; structural damping g is a frequency-domain
quantity left to the linear exports; viscous dampers enter the Rayleigh function of the
body velocities, ``D_j = ½ ξ_jᵀ Z̄_jᵀ C_j Z̄_j ξ_j`` with ``ξ_j = [v_j; ω_j; η̇_j]`` and
``Z̄_j = [Φ_r(x − x_J) | Φ_j]`` (eqs. IV-26 … IV-29).

For methods I and II, :func:`continuous_bodies` swaps the body of every continuous beam
component (:mod:`cmsgen.symbolic.continuous`) for its Gauss-point body: coordinates the
integration points, mass the point masses m_p, modes the clamped Ritz modes, modal
stiffness ``diag(ω²)``. It must be a cantilevered leaf attached at its node 1, or the root
of a structure clamped at node 1 only (anything else: :class:`InputError` naming the key).
"""

from __future__ import annotations

import dataclasses
import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from cmsgen.assembly.global_fe import damper_matrix
from cmsgen.assembly.placement import place_instances
from cmsgen.errors import InputError, ModelError
from cmsgen.fe.model import FEModel
from cmsgen.fe.rigid import rigid_body_modes
from cmsgen.model.components import build_components, instance_models
from cmsgen.model.structure import Structure
from cmsgen.modes import ModeSet, ModeSetCache
from cmsgen.runtime.cluster import Runner
from cmsgen.spec import join
from cmsgen.symbolic.bodies import BodyData
from cmsgen.symbolic.continuous import beam_modes, continuous_beam, ritz_beam
from cmsgen.symbolic.kinematics import Coordinates, Layout, coordinate_layout
from cmsgen.synthesis.modesets import instance_mode_sets

__all__ = ["StructureBodies", "check_continuous", "continuous_bodies", "structure_bodies",
           "structure_layout"]


@dataclass(frozen=True, eq=False)
class StructureBodies:
    """The bodies of a structure with the FE models and mode sets they were built from;
    ``names`` of the coordinates, which are model D's (:func:`cmsgen.synthesis.synthesise`)
    in the same order."""

    structure: Structure
    bodies: tuple[BodyData, ...]
    models: Mapping[str, FEModel]
    mode_sets: Mapping[str, ModeSet]
    names: tuple[str, ...]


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


def structure_layout(structure: Structure, sets: Mapping[str, ModeSet]) -> Layout:
    """The coordinate layout and names of ``structure`` with the mode sets ``sets`` (instance →
    ModeSet): :func:`~cmsgen.symbolic.kinematics.coordinate_layout` of its instances, the
    symbolic model's and model D's order (:func:`cmsgen.synthesis.synthesise`). A mode set
    whose rigid columns are not the root's six (free) or none (clamped), or a child's free
    joint axes, is a :class:`ModelError`.

    Examples
    --------
    >>> from pathlib import Path
    >>> from cmsgen.model.loader import load_structure
    >>> from cmsgen.synthesis.reduced import synthesise
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "platform_with_panels.toml")
    >>> rm = synthesise(s)
    >>> names = structure_layout(s, {i: b.mode_set for i, b in rm.blocks.items()}).names
    >>> len(names) == rm.n_dof, names[5:7], rm.labels[5:7]
    (True, ('platform:phi3', 'platform:eta1'), ('platform:rigid:5', 'platform:normal:6'))
    """
    bodies = []
    for inst in structure.instances:                # as structure_bodies builds them
        ms = sets[inst]
        if inst == structure.root:
            want = 6 if structure.free else 0
            if ms.n_rigid != want:
                raise ModelError(f"{inst}: the root mode set has {ms.n_rigid} rigid columns, "
                                 f"expected {want}")
            axes = ("free" if structure.free else "locked",) * 3
        else:
            a = structure.attachment(inst)
            if ms.n_rigid != len(a.free_axes):
                raise ModelError(f"{inst}: its mode set has {ms.n_rigid} rigid columns for "
                                 f"{len(a.free_axes)} free joint axes")
            axes = tuple(str(k) for k in a.axes)
        bodies.append(Coordinates(inst, axes, ms.n_modes - ms.n_rigid))
    return coordinate_layout(bodies)


def structure_bodies(structure: Structure, *, cache: ModeSetCache | None = None,
                     fes: Mapping[str, FEModel] | None = None,
                     runner: Runner | None = None) -> StructureBodies:
    """BodyData of every instance of ``structure``, root first (module docstring).

    Parameters
    ----------
    structure : Structure
    cache : ModeSetCache, optional
        Shares reductions between identical instances (as the synthesis does).
    fes : mapping component → FEModel, optional
        From :func:`~cmsgen.model.components.build_components` when not given.
    runner : Runner, optional
        Runs the distinct component reductions (:mod:`cmsgen.runtime.cluster`; in this
        process when None), with the same mode sets wherever they run.

    Examples
    --------
    >>> from pathlib import Path
    >>> from cmsgen.model.loader import load_structure
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "platform_with_panels.toml")
    >>> sb = structure_bodies(s)
    >>> [(b.name, b.parent, b.axes[0], b.n_modes) for b in sb.bodies][:2]
    [('platform', None, 'free', 30), ('panel_left', 0, 'locked', 12)]
    >>> len(sb.names), sb.names[6]
    (84, 'platform:eta1')
    """
    if fes is None:
        fes = build_components(structure)
    placements = place_instances(structure, fes)
    models, eigen = instance_models(structure, fes)   # spiders applied once per instance
    sets = instance_mode_sets(structure, models, placements, cache, eigen_models=eigen,
                              runner=runner)
    layout = structure_layout(structure, sets)       # checks the rigid columns
    index = {inst: k for k, inst in enumerate(structure.instances)}
    origins: dict[str, np.ndarray] = {}
    bodies: list[BodyData] = []
    for inst in structure.instances:
        fe, ms = models[inst], sets[inst]
        phi = np.asarray(ms.vectors[:, ms.n_rigid:])
        mass = _masked(fe.mass, fe.absent)
        if inst == structure.root:
            origins[inst] = np.zeros(3)
            axes = ("free",) * 3 if structure.free else ("locked",) * 3
            bodies.append(BodyData(inst, None, np.zeros(3), None, np.eye(3), axes, mass,
                                   fe.stiffness, fe.coords, phi,
                                   damping=None, viscous=_viscous(fe, structure, inst,
                                                                  fe.coords, phi)))
            continue
        a = structure.attachment(inst)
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
    return StructureBodies(structure, tuple(bodies), models, sets, layout.names)


def _attach_key(structure: Structure, name: str, field: str) -> str:
    """``attach[k].field`` with k the position of attachment ``name`` in the file."""
    names = [a.name for a in structure.attachments]
    try:
        with open(structure.path, "rb") as fh:          # type: ignore[arg-type]
            names = [str(t.get("name")) for t in tomllib.load(fh).get("attach", [])]
    except (OSError, TypeError, tomllib.TOMLDecodeError, AttributeError):
        pass
    k = names.index(name) if name in names else 0
    return join(join("attach", k), field)


def check_continuous(structure: Structure) -> tuple[str, ...]:
    """The instances of continuous components, refusing every use but a cantilevered one.

    Raises :class:`InputError` naming the key: ``modes.set`` not ``"fixed"``, viscous
    dampers, a root not clamped at node 1 only, an attachment at another node than 1,
    children attached to it, payloads on it.

    Examples
    --------
    >>> from pathlib import Path
    >>> from cmsgen.model.loader import load_structure
    >>> check_continuous(load_structure(Path(__file__).parents[3] / "models" /
    ...                                 "timoshenko_beam.toml"))
    ()
    """
    out = tuple(i for i in structure.instances
                if structure.component_of(i).continuous is not None)
    for inst in out:
        comp = structure.component_of(inst)
        cw = join("component", comp.name)
        what = f"{inst!r} is a continuous beam (clamped admissible functions at node 1)"
        if comp.modes.set != "fixed":
            raise InputError(f'{what}: only modes.set = "fixed" applies, got '
                             f"{comp.modes.set!r}", key=join(join(cw, "modes"), "set"),
                             file=structure.path)
        if comp.damping.dampers:
            raise InputError(f"{what}: viscous dampers need FE nodes; not supported",
                             key=join(join(cw, "damping"), "dampers"), file=structure.path)
        if inst == structure.root and structure.clamped != (1,):
            raise InputError(f"{what}: as the root it must be clamped at node 1 only "
                             f"(boundary.clamped = [1]), got {list(structure.clamped)}",
                             key="boundary.clamped" if structure.clamped else "root",
                             file=structure.path)
        if inst != structure.root and structure.attachment(inst).node != 1:
            raise InputError(f"{what}: it must be attached by its node 1, got node "
                             f"{structure.attachment(inst).node}",
                             key=_attach_key(structure, inst, "node"), file=structure.path)
        for child in structure.children(inst):
            raise InputError(f"{what}: nothing can be attached to it ({child.name!r})",
                             key=_attach_key(structure, child.name, "parent"),
                             file=structure.path)
        for k, p in enumerate(structure.payloads):
            if p.instance == inst:
                raise InputError(f"{what}: payloads on it are not supported",
                                 key=join(join("payload", k), "instance"),
                                 file=structure.path)
    return out


def continuous_bodies(structure: Structure, bodies: Sequence[BodyData]
                      ) -> tuple[list[BodyData], dict[int, np.ndarray]]:
    """``bodies`` with every continuous instance swapped for its Gauss-point body.

    Returns the bodies and ``{body index: modal stiffness (m, m)}`` of the swapped ones
    (module docstring); the joint data of the FE body are kept.

    Examples
    --------
    >>> from pathlib import Path
    >>> from cmsgen.model.loader import load_structure
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "timoshenko_beam.toml")
    >>> continuous_bodies(s, structure_bodies(s).bodies)[1]
    {}
    """
    out, stiff = list(bodies), {}
    for inst in check_continuous(structure):
        i = structure.instances.index(inst)
        comp = structure.component_of(inst)
        ritz = ritz_beam(continuous_beam(comp, structure))
        phi, lam = beam_modes(ritz, comp.modes.normal)
        coords = np.column_stack([ritz.x, np.zeros((ritz.x.size, 2))])
        n6 = phi.shape[0]
        out[i] = dataclasses.replace(out[i], mass_matrix=sp.diags(ritz.point_mass, format="csr"),
                                     stiffness=sp.csr_matrix((n6, n6)), coords=coords,
                                     modes=phi, damping=None, viscous=None)
        stiff[i] = np.diag(lam)
    return out, stiff
