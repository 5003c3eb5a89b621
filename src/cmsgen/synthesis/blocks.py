"""Per-instance invariants of the synthesis: the instance's basis and its projected matrices.

Instance j moves as ``u_j = Φ_j η_j + Φ_r^(j) a_j`` (6n_j,): Φ_j (6n_j, m_j) its component
mode set (rigid columns for free joint axes or a free root, then normal and static modes,
corrected at the inboard joint, appendix A) and Φ_r^(j) (6n_j, 6) its rigid-body modes about
its junction node J (eq. II-4 layout), driven by the junction motion a_j (6,). With the
basis ``Z_j = [Φ_j | Φ_r^(j)]`` (6n_j, m_j + 6) the invariants are

    M̄_j = Z_jᵀ M_j Z_j,  K̄_j = Z_jᵀ K_j Z_j,  D̄_j = g_j K̄_j  (V-83, V-84),  C̄_j = Z_jᵀ C_j Z_j

(IV-25 … IV-29), each (m_j + 6, m_j + 6). Their lower-right 6 × 6 block of M̄_j is the
rigid-body mass about J (II-4). They depend on the component, its payloads and its mode set,
not on the orientation of any attachment, so a reorientation reuses them wherever it reuses
the mode set (:mod:`cmsgen.synthesis.reorientation`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from cmsgen.assembly.global_fe import damper_matrix
from cmsgen.fe.model import FEModel
from cmsgen.fe.nodes import NodeTable, node_table
from cmsgen.fe.rigid import rigid_body_modes
from cmsgen.fe.zero_energy import data_zero_bound
from cmsgen.model.component_def import Damping
from cmsgen.model.structure import Structure
from cmsgen.modes import ModeSet
from cmsgen.runtime.threads import small_dense

__all__ = ["InstanceBlocks", "instance_blocks", "shared_instance_blocks"]


#: Columns of Z projected at a time: the dense temporaries of a projection are (6n, CHUNK)
#: instead of (6n, m + 6), so that forming the invariants needs no more than the mode set.
CHUNK = 32
#: Rows of |Φ| formed at a time for ``|Z|ᵀ |K| |Z|``.
ROWS = 16384


@dataclass(frozen=True, eq=False)
class InstanceBlocks:
    """Basis and projected matrices of one instance (module docstring).

    The basis ``Z = [Φ | Φ_r(J)]`` is not stored: Φ is the (shared) mode set, Φ_r(J) follows
    from the node table, and the synthesis needs Z only at a few rows (:meth:`rows`), so
    what an instance keeps after its reduction is its mode set and its small matrices.

    Attributes
    ----------
    fe : NodeTable
        The node table of the instance's FE model (payloads included); its matrices are not
        kept (:mod:`cmsgen.synthesis.stream`).
    mode_set : ModeSet
    origin : ndarray, shape (3,), or None
        The junction node J of Φ_r(J) (None: the origin, for the root).
    mass, stiffness, structural, viscous : ndarray, shape (m + 6, m + 6)
        ``Zᵀ M Z``, ``Zᵀ K Z``, ``g Zᵀ K Z`` and ``Zᵀ C Z``.
    stiffness_abs : ndarray, shape (m + 6, m + 6), optional
        ``|Z|ᵀ |K| |Z|``: what the round-off of the computed ``Zᵀ K Z`` is bounded by (a small
        multiple of ε times it); large on the rigid columns, whose exact energy is zero.
    zero_bound : float
        λ_d of the instance's FE model (:func:`cmsgen.fe.zero_energy.data_zero_bound`): what
        its data's digits resolve as a zero eigenvalue.
    """

    fe: NodeTable
    mode_set: ModeSet
    origin: np.ndarray | None
    mass: np.ndarray
    stiffness: np.ndarray
    structural: np.ndarray
    viscous: np.ndarray
    stiffness_abs: np.ndarray | None = None
    zero_bound: float = 0.0

    @property
    def n_modes(self) -> int:
        """Number m of modal coordinates of the instance."""
        return self.mode_set.n_modes

    def rows(self, dofs: np.ndarray | slice) -> np.ndarray:
        """Rows ``Z[dofs]`` (k, m + 6) of the basis: ``[Φ[dofs] | Φ_r(J)[dofs]]``.

        Examples
        --------
        >>> import scipy.sparse as sp
        >>> from cmsgen.modes import compute_mode_set
        >>> k = sp.csr_matrix(np.kron(np.array([[1.0, -1], [-1, 1]]), np.eye(6)))
        >>> fe = FEModel(k, sp.identity(12, format="csr"), np.array([1, 2]), np.zeros((2, 3)))
        >>> b = instance_blocks(fe, compute_mode_set(fe, [], [1], "fixed", 2), 1, Damping())
        >>> b.rows(np.array([6, 7])).shape, bool((b.rows(slice(None)) == b.basis).all())
        ((2, 8), True)
        """
        idx = np.arange(self.fe.n_dof)[dofs]
        nodes = np.unique(idx // 6)
        local = np.searchsorted(nodes, idx // 6) * 6 + idx % 6
        rigid = rigid_body_modes(self.fe.coords[nodes], self.origin)[local]
        rigid[self.fe.absent[idx]] = 0.0
        return np.hstack([np.asarray(self.mode_set.vectors[idx]), rigid])

    @property
    def basis(self) -> np.ndarray:
        """The whole basis Z (6n, m + 6), formed on each call (absent DOF rows zero)."""
        return self.rows(slice(None))


def _columns(phi: np.ndarray, rigid: np.ndarray, lo: int, hi: int, absolute: bool
             ) -> np.ndarray:
    """Columns lo:hi of ``Z = [phi | rigid]`` (of |Z| if ``absolute``), contiguous."""
    m1 = phi.shape[1]
    parts = ([phi[:, lo:min(hi, m1)]] if lo < m1 else []) + (
        [rigid[:, max(lo - m1, 0):hi - m1]] if hi > m1 else [])
    c = parts[0] if len(parts) == 1 else np.hstack(parts)
    return np.abs(c) if absolute else np.ascontiguousarray(c)


def _project(a, phi: np.ndarray, rigid: np.ndarray, absolute: bool = False) -> np.ndarray:
    """``Zᵀ A Z`` (symmetrised) for ``Z = [phi | rigid]``, or ``|Z|ᵀ |A| |Z|`` if
    ``absolute``, formed CHUNK columns of Z at a time (and |phi| ROWS rows at a time): the
    temporaries are (6n, CHUNK), never a copy of Z."""
    n, m1 = phi.shape
    m = m1 + rigid.shape[1]
    a = abs(a) if absolute else a
    rig = np.abs(rigid) if absolute else rigid
    p = np.zeros((m, m))
    for lo in range(0, m, CHUNK):
        hi = min(lo + CHUNK, m)
        az = a @ _columns(phi, rigid, lo, hi, absolute)       # (6n, ≤ CHUNK)
        if absolute:
            for r in range(0, n, ROWS):
                p[:m1, lo:hi] += np.abs(phi[r:r + ROWS]).T @ az[r:r + ROWS]
        else:
            p[:m1, lo:hi] = phi.T @ az
        p[m1:, lo:hi] = rig.T @ az
    return 0.5 * (p + p.T)


@small_dense()
def instance_blocks(fe: FEModel, mode_set: ModeSet, junction_node: int | None,
                    damping: Damping) -> InstanceBlocks:
    """Invariants of one instance (module docstring).

    The products run on one BLAS thread: their sums over the 6n rows are then split the
    same way in every process, so the invariants are equal bit for bit wherever they are
    formed (in this process or on a worker of another thread count).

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
    origin = None if junction_node is None else fe.coords[fe.node_index(junction_node)].copy()
    rigid = rigid_body_modes(fe.coords, origin)
    rigid[fe.absent] = 0.0
    phi = np.asarray(mode_set.vectors)
    stiff = _project(fe.stiffness, phi, rigid)
    visc = (_project(damper_matrix(fe, damping.dampers), phi, rigid) if damping.dampers
            else np.zeros_like(stiff))
    return InstanceBlocks(fe=node_table(fe), mode_set=mode_set, origin=origin,
                          mass=_project(fe.mass, phi, rigid), stiffness=stiff,
                          structural=damping.structural * stiff, viscous=visc,
                          stiffness_abs=_project(fe.stiffness, phi, rigid, absolute=True),
                          zero_bound=data_zero_bound(fe))


def shared_instance_blocks(structure: Structure, inst: str, model: FEModel,
                           component: FEModel, mode_set: ModeSet,
                           done: dict[tuple[str, int | None], InstanceBlocks]
                           ) -> InstanceBlocks:
    """:func:`instance_blocks` of ``inst``, or the very object of an earlier identical
    instance: both models their component's own (``model is component``: no spider, no
    payload), the same junction node and the same mode set. ``done`` keeps those, by
    component and junction node.

    Examples
    --------
    >>> from pathlib import Path
    >>> from cmsgen.model.loader import load_structure
    >>> from cmsgen.model.components import build_component
    >>> from cmsgen.modes import compute_mode_set
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "platform_with_panels.toml")
    >>> fe, done = build_component(s, "panel"), {}
    >>> ms = compute_mode_set(fe, [], [1], "fixed", 2)
    >>> a = shared_instance_blocks(s, "panel_left", fe, fe, ms, done)
    >>> shared_instance_blocks(s, "panel_right", fe, fe, ms, done) is a
    True
    """
    node = None if inst == structure.root else structure.attachment(inst).node
    key = (structure.component_of(inst).name, node)
    same = done.get(key) if model is component else None
    if same is not None and same.mode_set is mode_set:
        return same
    out = instance_blocks(model, mode_set, node, structure.component_of(inst).damping)
    if model is component:
        done[key] = out
    return out
