"""Where mechanism modes turn: the hinges between the rigid groups of nodes a zero-energy mode
moves (:mod:`cmsgen.fe.mechanisms`).

A zero-energy mode strains nothing, so the nodes K couples move together rigidly — same
rotation θ — except across a hinge. For the mechanism modes W (6n, q) (rigid-body motions of
the part removed, which change no relative rotation), an edge (a, b) of the node graph of K
(K couples a DOF of a with one of b) is a *jump* when its relative rotation

    J_ab = Σ_modes Σ_c (θ_a,c − θ_b,c)²      (c over the rotations both nodes have)

exceeds 1 % of the largest (a tenth of the relative rotation), in the basis of the modes in
which Σ_ab J_ab counts each mechanism once (the relative rotations whitened: a torsion
mechanism of little inertia weighs as much as a heavy bending one); J is independent of the
basis of the mechanism modes. The rigid groups are the parts of the node graph without the
jumps; a hinge is a cluster of jump edges, named by its node of largest Σ J over its jumps and
the axes it turns about: those with ≥ 10 % of a principal direction of Σ d dᵀ, d = θ_a − θ_b
over the cluster's edges (one axis for a pin, three for a ball joint). Nodes without rotations
(solids, trusses) tell no rotation: :func:`describe_hinges` returns ``""`` and
:func:`kinetic_share` names the nodes carrying most of the modes' kinetic energy instead.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from cmsgen.fe.connectivity import edge_labels, name_nodes, node_edges
from cmsgen.fe.model import DOF_NAMES, FEModel

__all__ = ["JUMP", "describe_hinges", "kinetic_share"]

#: J_ab / max J above which an edge is a jump (module docstring).
JUMP = 1e-2


def _hinge_names(fe: FEModel, edges: np.ndarray, d: np.ndarray, most: int) -> str:
    """``node 6 (rz)``: each cluster of jump ``edges`` (e, 2) with their whitened relative
    rotations ``d`` (e, 3, q) (module docstring)."""
    n = fe.n_nodes
    cluster = edge_labels(n, edges)[edges[:, 0]]
    weight = np.bincount(edges.ravel(), np.repeat((d ** 2).sum(axis=(1, 2)), 2), minlength=n)
    ids, inverse = np.unique(cluster, return_inverse=True)
    axes_j = np.zeros((ids.size, 3, 3))
    np.add.at(axes_j, inverse, np.einsum("eiq,ejq->eij", d, d))
    ends = np.column_stack([edges.ravel(), np.repeat(inverse, 2)])
    order = np.lexsort((-weight[ends[:, 0]], ends[:, 1]))
    first = order[np.unique(ends[order, 1], return_index=True)[1]]
    hinge = ends[first, 0]                                 # per cluster: its heaviest node
    rank = np.argsort(-np.trace(axes_j, axis1=1, axis2=2), kind="stable")
    said = []
    for c in rank[:most]:
        lam, vec = np.linalg.eigh(axes_j[c])
        turn = (vec[:, lam > 1e-3 * lam.max()] ** 2).max(axis=1)   # the axes it turns about
        axes = [DOF_NAMES[3 + a] for a in range(3) if turn[a] >= 0.1]
        said.append(f"node {int(fe.node_ids[hinge[c]])} ({', '.join(axes)})")
    more = f" and {ids.size - most} more hinges" if ids.size > most else ""
    return ", ".join(said) + more


def _whitened(d: np.ndarray) -> np.ndarray:
    """Relative rotations d (e, 3, q) in the basis of the modes in which Σ_e d_eᵀ d_e = I
    (each mechanism with a jump counts once, whatever its mass)."""
    flat = d.reshape(-1, d.shape[2])
    s, v = np.linalg.eigh(flat.T @ flat)
    keep = s > 1e-12 * s.max()
    return (flat @ (v[:, keep] / np.sqrt(s[keep]))).reshape(d.shape[0], 3, -1)


def describe_hinges(fe: FEModel, modes: np.ndarray, present: np.ndarray,
                    labels: np.ndarray, most: int = 3) -> str:
    """``nodes 1–6 turn against nodes 7–11 about node 6 (rz)`` for mechanism ``modes``
    (6n, q) on the DOFs ``present`` (6n,) of nodes in parts ``labels`` (n,); ``""`` if no
    relative rotation tells where they turn (module docstring).

    Examples
    --------
    Three nodes on x, node 2's rz split in two (node 12, the right bar's side of the hinge):
    the bars turn against each other about it.

    >>> k = sp.lil_matrix((24, 24))
    >>> for a, b in [(5, 11), (23, 17), (6, 18)]:  # rz 1–2, rz 12–3, ux of 2 and 12
    ...     k[a, a] = k[b, b] = 1.0; k[a, b] = k[b, a] = -1.0
    >>> fe = FEModel(k.tocsr(), sp.identity(24), np.array([1, 2, 3, 12]),
    ...              np.array([[0.0, 0, 0], [1, 0, 0], [2, 0, 0], [1, 0, 0]]))
    >>> w = np.zeros((24, 1)); w[[5, 11], 0] = -1.0; w[[17, 23], 0] = 1.0
    >>> describe_hinges(fe, w, np.ones(24, bool), np.zeros(4, int))
    'nodes 1–2 turn against nodes 3, 12 about node 2 (rz)'
    """
    n, q = fe.n_nodes, modes.shape[1]
    theta = modes.reshape(n, 6, q)[:, 3:, :]
    has = present.reshape(n, 6)[:, 3:]
    edges = node_edges(fe)
    both = has[edges[:, 0]] & has[edges[:, 1]]
    d = (theta[edges[:, 0]] - theta[edges[:, 1]]) * both[:, :, None]
    scale = float((theta ** 2 * has[:, :, None]).sum(axis=(1, 2)).max(initial=0.0))
    if not d.size or scale == 0.0 or (d ** 2).sum(axis=(1, 2)).max() <= 1e-12 * scale:
        return ""
    d = _whitened(d)
    je = (d ** 2).sum(axis=(1, 2))
    cut = je > JUMP * je.max()
    groups = edge_labels(n, edges[~cut])
    moved = np.isin(labels, labels[edges[cut, 0]]) & present.reshape(n, 6).any(axis=1)
    ids, size = np.unique(groups[moved], return_counts=True)
    ids = ids[np.argsort(-size, kind="stable")]
    named = [name_nodes(fe.node_ids[moved & (groups == g)]) for g in ids[:most]]
    about = _hinge_names(fe, edges[cut], d[cut], most)
    if ids.size == 2:
        return f"{named[0]} turn against {named[1]} about {about}"
    if ids.size < 2:
        return f"they turn about {about}"
    more = f"; and {ids.size - most} more" if ids.size > most else ""
    return f"{ids.size} groups ({'; '.join(named)}{more}) turn against each other about {about}"


def kinetic_share(fe: FEModel, modes: np.ndarray, m: sp.csr_matrix, rows: np.ndarray,
                  most: int = 4) -> str:
    """``node 5 (40 %), node 6 (35 %)``: the nodes carrying most (≥ 80 %, at most ``most``)
    of the kinetic energy Σ_q wᵀ M w of ``modes`` (N, q) on the DOFs ``rows`` of 6n; when
    more are needed, ``spread over nodes 1–6`` (those with ≥ 20 % of the largest share).

    Examples
    --------
    >>> fe = FEModel(sp.csr_matrix((12, 12)), sp.identity(12), np.array([1, 2]),
    ...              np.zeros((2, 3)))
    >>> w = np.zeros((12, 1)); w[0], w[6] = 0.6, 0.8
    >>> kinetic_share(fe, w, sp.identity(12, format="csr"), np.arange(12))
    'node 2 (64 %), node 1 (36 %)'
    """
    e = np.clip(np.bincount(rows // 6, (modes * (m @ modes)).sum(axis=1),
                            minlength=fe.n_nodes), 0.0, None)
    share = e / e.sum()
    order = np.argsort(-share, kind="stable")
    count = int(np.searchsorted(np.cumsum(share[order]), 0.8)) + 1
    if count > most:
        return f"spread over {name_nodes(fe.node_ids[share >= 0.2 * share.max()])}"
    return ", ".join(f"node {int(fe.node_ids[i])} ({100 * share[i]:.0f} %)"
                     for i in order[:count])
