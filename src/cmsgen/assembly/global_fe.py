"""The global finite-element model of a whole structure, assembled as one sparse system.

Every instance keeps its DOFs in its own frame. The independent global DOFs ``z`` (N,) are,
instance by instance (root first): the free-axis rotations of its joint (relative angles, one
per free axis), then every DOF it has except absent DOFs, clamped root DOFs and the DOFs of its
interface node. The interface node of a child with orientation C follows the parent node
(non-translating joint):

    u_c = Cᵀ u_p,     θ_c = Cᵀ θ_p + Σ_{a free} g_a φ_a

with g_a the child-frame direction of free axis a: e_a, or the column a of given joint axes
G (the gimbal's axes at a turned configuration, :func:`cmsgen.geometry.rotations.gimbal_axes`)

so the instance DOFs are ``u_i = L_i z`` with sparse ``L_i`` (6n_i, N), and

    K = Σ_i L_iᵀ K_i L_i,   M = Σ_i L_iᵀ M_i L_i,
    K_g = Σ_i g_i L_iᵀ K_i L_i  (structural damping, K (1 + i g) per component),
    C = Σ_i L_iᵀ C_i L_i        (viscous dampers).

Clamped root nodes are fixed in inertial space (all 6 DOFs). Driven axes are held at their
current angle (locked) in this linear model.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from cmsgen.assembly.placement import Placement, place_instances
from cmsgen.errors import InputError, ModelError
from cmsgen.fe.condense import Condensation, massless_condensation
from cmsgen.fe.model import FEModel
from cmsgen.fe.zero_energy import data_zero_bound
from cmsgen.model.components import build_components, instance_fe
from cmsgen.model.joints import AXES
from cmsgen.model.node_items import DofAddress
from cmsgen.model.references import check_dof
from cmsgen.model.structure import Structure
from cmsgen.validation import check_shape

__all__ = ["GlobalFE", "assemble_global", "damper_matrix"]


@dataclass(frozen=True, eq=False)
class GlobalFE:
    """The assembled global model.

    Attributes
    ----------
    stiffness, mass, structural, viscous : csr (N, N)
        K, M, the structural-damping matrix Σ g_i L_iᵀ K_i L_i and the viscous matrix C.
    expansion : mapping instance → csr (6n_i, N)
        ``L_i``: the instance's DOFs (own frame) from the global DOFs.
    instance_models : mapping instance → FEModel (with payloads)
    placements : mapping instance → Placement in the root frame
    joint_dofs : mapping (instance, axis) → index in z of a free-axis relative rotation
    zero_bound : float
        λ_d (rad²/s²): the largest :func:`~cmsgen.fe.zero_energy.data_zero_bound` of the
        instance models, within which an eigenvalue of the model is zero.
    """

    structure: Structure
    stiffness: sp.csr_matrix
    mass: sp.csr_matrix
    structural: sp.csr_matrix
    viscous: sp.csr_matrix
    expansion: Mapping[str, sp.csr_matrix]
    instance_models: Mapping[str, FEModel]
    placements: Mapping[str, Placement]
    joint_dofs: Mapping[tuple[str, str], int]
    zero_bound: float = 0.0

    @property
    def n_dof(self) -> int:
        """Number of independent global DOFs N."""
        return int(self.stiffness.shape[0])

    def selector(self, address: DofAddress, where: str = "") -> sp.csr_matrix:
        """Row (1, N) giving the DOF ``INSTANCE:NODE:DOF`` from the global DOFs.

        A force on that DOF enters the global equations as ``selector.T * f``.
        """
        try:
            fe = self.instance_models[address.instance]
        except KeyError:
            raise InputError(f"unknown instance {address.instance!r}", key=where or None) from None
        if not fe.has_node(address.node):
            raise InputError(f"{address}: node {address.node} is not a node of "
                             f"{address.instance!r}", key=where or None)
        row = check_dof(fe, address, where)
        return self.expansion[address.instance][row]

    def condensation(self) -> Condensation:
        """The massless global DOFs condensed statically (:mod:`cmsgen.fe.condense`).

        The global pencil with massless DOFs (lumped mass without rotary inertia, DMIG
        without rotational mass) is singular in M; ``fe-eig``, ``eig --compare-fe`` and the
        modal ``frf`` solve the condensed pencil, which has exactly its finite eigenvalues
        (:func:`~cmsgen.analysis.condensed_eigen.condensed_eigensolve`).
        """
        return massless_condensation(self.stiffness, self.mass, name="global K")

    def dof_count_by_instance(self) -> dict[str, int]:
        """Physical DOFs (own frame, before constraints) of every instance."""
        return {k: v.n_dof for k, v in self.instance_models.items()}


def damper_matrix(fe: FEModel, dampers: tuple) -> sp.csr_matrix:
    """Viscous matrix C_i (6n, 6n) of a component's dampers (IV-25 … IV-29).

    A damper ``c`` between DOF d of nodes a and b adds ``c [[1, −1], [−1, 1]]``; to ground
    (``node_b`` None) it adds ``c`` on the diagonal.

    Examples
    --------
    >>> from cmsgen.fe.generators import build_generated
    >>> from cmsgen.model.component_def import Damper
    >>> fe = build_generated({"generator": "beam", "length": 2.0, "elements": 2,
    ...                       "material": {"E": 7e10, "rho": 1000.0},
    ...                       "section": {"type": "general", "A": 1e-3, "Iy": 1e-8,
    ...                                   "Iz": 1e-8, "J": 2e-8}}, "fe")
    >>> c = damper_matrix(fe, (Damper(1, 3, "uz", 5.0), Damper(2, None, "ux", 2.0)))
    >>> ij, k = [fe.dof_index(1, "uz"), fe.dof_index(3, "uz")], fe.dof_index(2, "ux")
    >>> c.shape, c.nnz, c[ij][:, ij].toarray().tolist(), float(c[k, k])
    ((18, 18), 5, [[5.0, -5.0], [-5.0, 5.0]], 2.0)
    """
    rows, cols, vals = [], [], []
    for d in dampers:
        ia = fe.dof_index(d.node_a, d.dof)
        if d.node_b is None:
            rows.append(ia)
            cols.append(ia)
            vals.append(d.c)
            continue
        ib = fe.dof_index(d.node_b, d.dof)
        rows += [ia, ib, ia, ib]
        cols += [ia, ib, ib, ia]
        vals += [d.c, d.c, -d.c, -d.c]
    return sp.csr_matrix((vals, (rows, cols)), shape=fe.mass.shape)


def _joint_axes(structure: Structure, given: Mapping[str, np.ndarray] | None
                ) -> dict[str, np.ndarray]:
    """``given`` checked: attachment names of ``structure``, (3, 3) unit columns."""
    out = {}
    names = {a.name for a in structure.attachments}
    for name, g in (given or {}).items():
        if name not in names:
            raise ModelError(f"joint axes: {name!r} is not an attachment of the structure")
        g = np.asarray(g, dtype=float)
        check_shape(f"joint axes of {name!r}", g, (3, 3))
        if not np.allclose(np.linalg.norm(g, axis=0), 1.0, rtol=0.0, atol=1e-12):
            raise ModelError(f"joint axes of {name!r}: the columns must be unit vectors")
        out[name] = g
    return out


def assemble_global(structure: Structure, fes: Mapping[str, FEModel] | None = None, *,
                    joint_axes: Mapping[str, np.ndarray] | None = None) -> GlobalFE:
    """Assemble the global FE model of ``structure`` (see the module docstring).

    Parameters
    ----------
    structure : Structure
    fes : mapping component name → FEModel, optional
        Built with :func:`cmsgen.model.components.build_components` when not given.
    joint_axes : mapping attachment name → (3, 3) array, optional
        Child-frame directions G of the joint axes x, y, z (columns, unit) of the named
        attachments; the others keep G = I, the child's own axes.

    Returns
    -------
    GlobalFE

    Examples
    --------
    A free beam ``hub`` (3 nodes) carrying a beam ``arm`` on a revolute joint about its z axis:
    N = 18 (hub) + 1 (joint angle) + 12 (arm without its interface node), and K has
    6 + 1 zero eigenvalues (rigid body and joint rotation).

    >>> from pathlib import Path
    >>> from cmsgen.model.loader import parse_structure
    >>> beam = {"generator": "beam", "length": 2.0, "elements": 2,
    ...         "material": {"E": 7e10, "rho": 1000.0},
    ...         "section": {"type": "general", "A": 1e-3, "Iy": 1e-8, "Iz": 1e-8, "J": 2e-8}}
    >>> s = parse_structure({"name": "demo", "root": "hub",
    ...                      "component": {"hub": {"fe": beam}, "bar": {"fe": beam}},
    ...                      "attach": [{"name": "arm", "component": "bar", "parent": "hub",
    ...                                  "parent_node": 3, "node": 1, "free_axes": ["z"],
    ...                                  "orientation": {"angles": [90, 0, 0]}}]}, Path("."))
    >>> g = assemble_global(s)
    >>> lam = np.linalg.eigvalsh(g.stiffness.toarray())
    >>> g.n_dof, g.joint_dofs, int(np.sum(np.abs(lam) < 1e-9 * lam.max()))
    (31, {('arm', 'z'): 18}, 7)
    >>> g.expansion["arm"].shape, abs(g.mass - g.mass.T).max() == 0
    ((18, 31), True)
    """
    if fes is None:
        fes = build_components(structure)
    axes = _joint_axes(structure, joint_axes)
    placements = place_instances(structure, fes)
    models = {inst: instance_fe(structure, fes, inst) for inst in structure.instances}
    triplets: dict[str, tuple[list, list, list]] = {}
    joint_dofs: dict[tuple[str, str], int] = {}
    n_z = 0

    def own(inst: str, keep: np.ndarray) -> None:
        nonlocal n_z
        rows = np.flatnonzero(keep)
        cols = n_z + np.arange(rows.size)
        n_z += rows.size
        r, c, v = triplets.setdefault(inst, ([], [], []))
        r.append(rows)
        c.append(cols)
        v.append(np.ones(rows.size))

    root_fe = models[structure.root]
    keep = ~root_fe.absent.copy()
    if structure.clamped:
        keep[(6 * root_fe.node_indices(np.array(structure.clamped))[:, None]
              + np.arange(6)).ravel()] = False
    own(structure.root, keep)

    def rows_of(inst: str, node: int) -> sp.csr_matrix:
        r, c, v = triplets[inst]
        li = sp.csr_matrix((np.concatenate(v), (np.concatenate(r), np.concatenate(c))),
                           shape=(models[inst].n_dof, n_z))
        return li[models[inst].node_dofs(node)]

    for a in structure.attachments:
        fe = models[a.name]
        ct = a.orientation.matrix().T
        t6 = sp.block_diag([ct, ct]).tocsr()
        lp = (t6 @ rows_of(a.parent, a.parent_node)).tocoo()
        iface = fe.node_dofs(a.node)
        r, c, v = triplets.setdefault(a.name, ([], [], []))
        r.append(iface[lp.row])
        c.append(lp.col)
        v.append(lp.data)
        for axis in a.free_axes:
            k = AXES.index(axis)
            joint_dofs[(a.name, axis)] = n_z
            g = axes.get(a.name, np.eye(3))[:, k]
            on = np.flatnonzero(g != 0.0)
            r.append(iface[3 + on])
            c.append(np.full(on.size, n_z))
            v.append(g[on])
            n_z += 1
        keep = ~fe.absent.copy()
        keep[iface] = False
        own(a.name, keep)

    expansion: dict[str, sp.csr_matrix] = {}
    k_tot = sp.csr_matrix((n_z, n_z))
    m_tot = sp.csr_matrix((n_z, n_z))
    g_tot = sp.csr_matrix((n_z, n_z))
    c_tot = sp.csr_matrix((n_z, n_z))
    for inst in structure.instances:
        r, c, v = triplets[inst]
        li = sp.csr_matrix((np.concatenate(v), (np.concatenate(r), np.concatenate(c))),
                           shape=(models[inst].n_dof, n_z))
        expansion[inst] = li
        fe = models[inst]
        comp = structure.component_of(inst)
        kl = (li.T @ fe.stiffness @ li).tocsr()
        k_tot = k_tot + kl
        m_tot = m_tot + (li.T @ fe.mass @ li).tocsr()
        if comp.damping.structural:
            g_tot = g_tot + comp.damping.structural * kl
        if comp.damping.dampers:
            c_tot = c_tot + (li.T @ damper_matrix(fe, comp.damping.dampers) @ li).tocsr()
    sym = [(0.5 * (x + x.T)).tocsr() for x in (k_tot, m_tot, g_tot, c_tot)]
    bound = max((data_zero_bound(fe) for fe in {id(f): f for f in models.values()}.values()),
                default=0.0)
    return GlobalFE(structure, *sym, expansion, models, placements, joint_dofs, bound)
