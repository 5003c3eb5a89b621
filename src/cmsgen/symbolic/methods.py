"""Methods I and II (thesis ch. IV, eqs. IV-7 … IV-10, IV-31): small-angle linear models with
the kinetic energy summed over lumped nodal masses (discrete components, IV-6-1-2).

Nodal velocities follow the linearised kinematics of the tree (the same as
method III, :mod:`cmsgen.symbolic.kinematics`, at the configuration q0), body i's velocities
``ξ_i = [v_i; ω_i; η̇_i] = J_i(q0) q̇``; the masses are concentrated at the nodes (IV-31) by
a same-direction row-sum lumping of each component's consistent mass,
``m_ka = Σ_j M[6k+a, 6j+a]`` (exact total mass; the thesis' sum over translational masses is
the a = 0…2 part, here the rotational row sums are kept as nodal rotary inertia so that beam
torsion keeps its inertia); spiders then carry those point masses as they carry the nodes,
and payloads enter as the rigid bodies they are (their full 6 × 6 mass about the node):

    T = ½ Σ_k Σ_a m_ka V_ka² = ½ q̇ᵀ M q̇,   M = Σ_i J_iᵀ Z̄_iᵀ M_L,i Z̄_i J_i,   Z̄_i = [Φ_r | Φ_i]
    K = diag(Φ_iᵀ K_i Φ_i)              (eq. IV-20, as method III)

Method I keeps the hybrid coordinates q (physical rigid coordinates of each floating frame:
root position and small rotation, joint angles; modal η). Method II replaces them by
rigid-body-mode amplitudes, ``q = T q_II``: for a free root X = G q_r with Φ_r G the
lumped-mass-normalised rigid-body modes about the centre of mass on principal axes, and
for a joint angle α = q_r / √I_α (I_α the component's inertia about the joint axis), so
``M_II = Tᵀ M T``, ``K_II = Tᵀ K T``: the same eigenvalues.

Continuous beam components (eq. IV-30) enter as their Gauss-point bodies
(:func:`cmsgen.symbolic.structure.continuous_bodies`): the same sums over points, with the
point masses of the integration rule in place of M_L and their Ritz modal stiffness.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping

import casadi as ca
import numpy as np
import scipy.sparse as sp

from cmsgen.errors import InputError, ModelError
from cmsgen.fe.model import FEModel
from cmsgen.fe.rigid import mass_properties, rigid_body_modes, skew
from cmsgen.model.components import build_components, instance_fe
from cmsgen.model.structure import Structure
from cmsgen.modes import ModeSetCache
from cmsgen.runtime.cluster import Runner
from cmsgen.symbolic.bodies import BodyData
from cmsgen.symbolic.kinematics import body_motions, joint_name, make_layout
from cmsgen.symbolic.linearise import LinearModel
from cmsgen.symbolic.structure import check_continuous, continuous_bodies, structure_bodies

__all__ = ["lumped_linear_model", "lumped_mass", "method_ii_transform"]


def lumped_mass(fe_mass: sp.spmatrix) -> sp.csr_matrix:
    """Diagonal row-sum lumped mass (6n, 6n): ``m_ka = Σ_j M[6k+a, 6j+a]`` for a = 0…5.

    Same-direction row sums of the consistent mass: translations keep the exact total mass,
    rotations a nodal rotary inertia (zero where M has none).

    Examples
    --------
    >>> m = sp.csr_matrix(np.kron([[2.0, 1.0], [1.0, 2.0]], np.diag([1.0] * 3 + [0.1] * 3)))
    >>> np.round(lumped_mass(m).diagonal()[:6], 12).tolist()
    [3.0, 3.0, 3.0, 0.3, 0.3, 0.3]
    """
    n6 = fe_mass.shape[0]
    idx = np.arange(n6)
    ind = np.zeros((n6, 6))
    ind[idx, idx % 6] = 1.0                      # indicator of each DOF direction
    mt = np.asarray(fe_mass @ ind)               # (6n, 6)
    return sp.diags(mt[idx, idx % 6], format="csr")


def _jacobians(bodies: list[BodyData], q0: np.ndarray) -> list[np.ndarray]:
    layout = make_layout(bodies)
    q, qd = ca.SX.sym("q", layout.n_q), ca.SX.sym("qd", layout.n_q)
    th = ca.SX.zeros(layout.n_driven)
    motions = body_motions(bodies, layout, q, qd, th, th)
    jacs = [m.jacobian for m in motions]
    f = ca.Function("J", [q, qd], jacs)
    return [np.array(a) for a in f.call([q0, np.zeros(layout.n_q)])]


def _inverse_sqrt_inertia(values: np.ndarray, what: str) -> np.ndarray:
    if np.any(values <= 1e-12 * max(float(values.max()), 1e-300)):
        raise ModelError(f"{what}: the lumped mass has no inertia about an axis (method II "
                         "needs it to normalise the rigid-body modes; use method I or III)")
    return 1.0 / np.sqrt(values)


def method_ii_transform(bodies: list[BodyData], lumped: list[sp.csr_matrix]) -> np.ndarray:
    """``T`` (n_q, n_q) with ``q = T q_II`` (module docstring): identity on modal coordinates.

    Examples
    --------
    >>> xyz = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]])
    >>> ml = lumped_mass(sp.identity(24, format="csr"))             # 1 kg per node
    >>> b = BodyData("p", None, np.zeros(3), None, np.eye(3), ("free",) * 3, ml,
    ...              sp.csr_matrix((24, 24)), xyz, np.zeros((24, 0)))
    >>> t = method_ii_transform([b], [ml])
    >>> phi = rigid_body_modes(xyz) @ t                 # mass-normalised rigid-body modes
    >>> float(t[0, 0]), bool(np.allclose(phi.T @ ml @ phi, np.eye(6)))
    (0.5, True)
    """
    layout = make_layout(bodies)
    t = np.eye(layout.n_q)
    for i, (b, ml) in enumerate(zip(bodies, lumped, strict=True)):
        phi_r = rigid_body_modes(b.coords)
        mrr = phi_r.T @ (ml @ phi_r)
        if b.parent is None:
            if layout.root_rigid is None:
                continue
            m, c, inertia = mass_properties(mrr)
            lam, axes = np.linalg.eigh(inertia)
            rot = axes * _inverse_sqrt_inertia(lam, b.name)
            g = np.zeros((6, 6))
            g[:3, :3] = np.eye(3) / np.sqrt(m)
            g[:3, 3:] = skew(c) @ rot
            g[3:, 3:] = rot
            t[0:6, 0:6] = g
            continue
        for k, (kind, col) in enumerate(layout.joint[i]):
            if kind == "free":
                t[col, col] = _inverse_sqrt_inertia(np.array([mrr[3 + k, 3 + k]]),
                                                    f"{b.name} about its joint axis {'xyz'[k]}")[0]
    return t


def lumped_linear_model(structure: Structure, method: str, angles: Mapping[str, float],
                        *, cache: ModeSetCache | None = None,
                        runner: Runner | None = None) -> LinearModel:
    """Linear M, D, K of method I or II at the joint angles ``angles`` (module docstring).

    ``angles`` as checked by :func:`cmsgen.symbolic.linear.parse_at` (``{"NAME:AXIS": deg}``).
    Viscous dampers enter as in method III (``D = Σ J_iᵀ C̄_i J_i``); Q has no columns.
    ``runner`` runs the distinct component reductions (:mod:`cmsgen.runtime.cluster`; in this
    process when None).

    Examples
    --------
    >>> from pathlib import Path
    >>> from cmsgen.model.loader import load_structure
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "timoshenko_beam.toml")
    >>> lin = lumped_linear_model(s, "I", {})
    >>> lin.mass.shape, lin.names[0]
    ((40, 40), 'beam:eta1')
    """
    if method not in ("I", "II"):
        raise InputError(f"must be I or II for the lumped-mass models, got {method!r}",
                         key="method")
    check_continuous(structure)                     # refuse before any FE reduction
    refuse_given(structure, method)
    fes = build_components(structure)
    sb = structure_bodies(_without_fe_modes(structure), cache=cache, fes=fes, runner=runner)
    bodies, modal_stiffness = continuous_bodies(structure, sb.bodies)
    layout = make_layout(bodies)
    q0 = np.zeros(layout.n_q)
    for key, deg in angles.items():
        inst, _, axis = key.rpartition(":")
        q0[layout.names.index(joint_name(inst, axis))] = np.deg2rad(deg)
    lumped = _lumped_instances(structure, fes, bodies)
    n = layout.n_q
    mass, damp, stiff = np.zeros((n, n)), np.zeros((n, n)), np.zeros((n, n))
    for i, (b, ml, jac, (s0, s1)) in enumerate(zip(bodies, lumped, _jacobians(bodies, q0),
                                                   layout.modal, strict=True)):
        z = np.hstack([rigid_body_modes(b.coords), b.modes])
        mass += jac.T @ (z.T @ (ml @ z)) @ jac
        if b.viscous is not None:
            damp += jac.T @ b.viscous @ jac
        kff = modal_stiffness.get(i)
        if kff is None:
            kff = b.modes.T @ (b.stiffness @ b.modes)
        stiff[s0:s1, s0:s1] = 0.5 * (kff + kff.T)
    names = layout.names
    if method == "II":
        t = method_ii_transform(bodies, lumped)
        mass, damp, stiff = (t.T @ a @ t for a in (mass, damp, stiff))
        names = tuple(_rigid_name(nm) for nm in names)
    return LinearModel(mass=0.5 * (mass + mass.T), damping=0.5 * (damp + damp.T),
                       stiffness=0.5 * (stiff + stiff.T), input_matrix=np.zeros((n, 0)),
                       names=names)


def _lumped_instances(structure: Structure, fes: Mapping[str, FEModel],
                      bodies: list[BodyData]) -> list[sp.csr_matrix]:
    """Each body's mass with the masses concentrated at the nodes (IV-31): the row sums of
    its component's own consistent mass (:func:`lumped_mass`), then its spiders and
    payloads as the instance model builds them (:func:`cmsgen.model.components.instance_fe`):
    an RBE2 carries its nodes' point masses rigidly onto its centre (TᵀM_L T), a payload
    stays the rigid body it is (its 6 × 6 block about the node, offset and products of
    inertia kept: eq. II-4). Lumping the instance's mass itself would sum the spider's
    transformed rows (negative masses) and the payload's coupling terms away. A continuous
    component's bodies are its Gauss points, already point masses."""
    lumped_fes = {name: fe.with_matrices(mass=lumped_mass(fe.mass)) for name, fe in fes.items()}
    out = []
    for b in bodies:
        if structure.component_of(b.name).continuous is not None:
            out.append(lumped_mass(b.mass_matrix))
            continue
        fe = instance_fe(structure, lumped_fes, b.name)
        ml = sp.csr_matrix(fe.mass)
        if np.any(fe.absent):
            keep = sp.diags((~fe.absent).astype(float))
            ml = sp.csr_matrix(keep @ ml @ keep)
        if ml.shape != b.mass_matrix.shape:
            raise ModelError(f"{b.name}: lumped mass {ml.shape} for a body of "
                             f"{b.mass_matrix.shape} DOFs")
        out.append(ml)
    return out


def refuse_given(structure: Structure, method: str) -> None:
    """Methods I and II lump each component's consistent FE mass at its nodes: refuse a
    component supplied already reduced (``modes.set = "given"``), whose K and M are over
    boundary DOFs and modal coordinates, not nodes (row sums of its pseudo-nodes mix modal
    and boundary masses: a negative or zero lumped mass).

    Examples
    --------
    >>> from pathlib import Path
    >>> from cmsgen.model.loader import load_structure
    >>> refuse_given(load_structure(Path(__file__).parents[3] / "models" /
    ...                             "timoshenko_beam.toml"), "I")
    """
    used = {structure.component_of(i).name for i in structure.instances}
    for name in sorted(used):
        if structure.components[name].modes.set == "given":
            raise InputError(f"a component supplied already reduced (boundary DOFs + modal "
                             f"coordinates): method {method} lumps an FE model's mass at its "
                             "nodes, and it has none; use method III",
                             file=structure.path, key=f"component.{name}.modes.set")


def _without_fe_modes(structure: Structure) -> Structure:
    """Continuous components with no FE normal modes: their bodies are replaced anyway."""
    comps = {k: dataclasses.replace(c, modes=dataclasses.replace(c.modes, normal=0))
             if c.continuous is not None else c for k, c in structure.components.items()}
    return dataclasses.replace(structure, components=comps)


def _rigid_name(name: str) -> str:
    inst, _, tail = name.rpartition(":")
    if tail.startswith(("pos_", "phi")):
        k = ("pos_x", "pos_y", "pos_z", "phi1", "phi2", "phi3").index(tail)
        return f"{inst}:rigid{k + 1}"
    if tail.startswith("rot_"):
        return f"{inst}:rigid_{tail[4:]}"
    return name


