"""Per-instance invariants of the synthesis: the instance's basis and its projected matrices.

Instance j moves as ``u_j = Φ_j η_j + Φ_r^(j) a_j`` (6n_j,): Φ_j (6n_j, m_j) its component
mode set (rigid columns for free joint axes or a free root, then normal and static modes,
corrected at the inboard joint, appendix A) and Φ_r^(j) (6n_j, 6) its rigid-body modes about
its junction node J (eq. II-4 layout), driven by the junction motion a_j (6,). With the
basis ``Z_j = [Φ_j | Φ_r^(j)]`` (6n_j, m_j + 6) the invariants are

    M̄_j = Z_jᵀ M_j Z_j,  K̄_j = Z_jᵀ K_j Z_j,  D̄_j = g_j K̄_j  (V-83, V-84),  C̄_j = Z_jᵀ C_j Z_j

(IV-25 … IV-29), each (m_j + 6, m_j + 6). Their lower-right 6 × 6 block of M̄_j is the
rigid-body mass about J (II-4). They depend on the component, its payloads and its mode set,
not on the orientation of any attachment, so a reorientation reuses them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from cmsgen.assembly.global_fe import damper_matrix
from cmsgen.fe.model import FEModel
from cmsgen.fe.nodes import NodeTable, node_table
from cmsgen.fe.rigid import rigid_body_modes
from cmsgen.model.structure import Damping
from cmsgen.modes import ModeSet

__all__ = ["InstanceBlocks", "instance_blocks"]


@dataclass(frozen=True, eq=False)
class InstanceBlocks:
    """Basis and projected matrices of one instance (module docstring).

    Attributes
    ----------
    fe : NodeTable
        The node table of the instance's FE model (payloads included); its matrices are not
        kept (:mod:`cmsgen.synthesis.stream`).
    mode_set : ModeSet
    basis : ndarray, shape (6n, m + 6)
        ``Z = [Φ | Φ_r(J)]``; absent DOF rows are zero.
    mass, stiffness, structural, viscous : ndarray, shape (m + 6, m + 6)
        ``Zᵀ M Z``, ``Zᵀ K Z``, ``g Zᵀ K Z`` and ``Zᵀ C Z``.
    stiffness_abs : ndarray, shape (m + 6, m + 6), optional
        ``|Z|ᵀ |K| |Z|``: what the round-off of the computed ``Zᵀ K Z`` is bounded by (a small
        multiple of ε times it); large on the rigid columns, whose exact energy is zero.
    """

    fe: NodeTable
    mode_set: ModeSet
    basis: np.ndarray
    mass: np.ndarray
    stiffness: np.ndarray
    structural: np.ndarray
    viscous: np.ndarray
    stiffness_abs: np.ndarray | None = None

    @property
    def n_modes(self) -> int:
        """Number m of modal coordinates of the instance."""
        return self.mode_set.n_modes


def _project(a, z: np.ndarray) -> np.ndarray:
    p = z.T @ (a @ z)
    return 0.5 * (p + p.T)


def instance_blocks(fe: FEModel, mode_set: ModeSet, junction_node: int | None,
                    damping: Damping) -> InstanceBlocks:
    """Invariants of one instance (module docstring).

    Parameters
    ----------
    fe : FEModel
        The instance's FE model, payloads included.
    mode_set : ModeSet
        Its component mode set.
    junction_node : int or None
        Its interface node J (None for the root: rigid modes about the origin, unused).
    damping : Damping
        Structural factor g and viscous dampers of its component.

    Examples
    --------
    >>> import scipy.sparse as sp
    >>> from cmsgen.modes import compute_mode_set
    >>> k = sp.csr_matrix(np.kron(np.array([[1.0, -1], [-1, 1]]), np.eye(6)))
    >>> fe = FEModel(k, sp.identity(12, format="csr"), np.array([1, 2]), np.zeros((2, 3)))
    >>> ms = compute_mode_set(fe, [], [1], "fixed", 2)
    >>> b = instance_blocks(fe, ms, 1, Damping(0.1))
    >>> b.basis.shape, np.round(np.diag(b.structural)[:2], 12).tolist()
    ((12, 8), [0.1, 0.1])
    """
    origin = None if junction_node is None else fe.coords[fe.node_index(junction_node)]
    rigid = rigid_body_modes(fe.coords, origin)
    rigid[fe.absent] = 0.0
    z = np.hstack([np.asarray(mode_set.vectors), rigid])
    stiff = _project(fe.stiffness, z)
    visc = (_project(damper_matrix(fe, damping.dampers), z) if damping.dampers
            else np.zeros_like(stiff))
    z.setflags(write=False)
    return InstanceBlocks(fe=node_table(fe), mode_set=mode_set, basis=z, mass=_project(fe.mass, z),
                          stiffness=stiff, structural=damping.structural * stiff,
                          viscous=visc, stiffness_abs=_project(abs(fe.stiffness), np.abs(z)))
