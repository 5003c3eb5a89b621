"""The parts a component's stiffness connects: where ``cmsgen check`` places the extra
zero-energy modes of disconnected parts.

Nodes a and b are connected when K couples a DOF of a with a DOF of b (K_{ij} ≠ 0); the parts
are the connected components of that node graph (nodes whose DOFs are all absent are left
out). Each part that nothing holds has its own 6 rigid-body modes, so a free model of p parts
has 6 p zero-energy modes.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components

from cmsgen.fe.model import FEModel

__all__ = ["connected_parts", "describe_parts", "edge_labels", "name_nodes", "node_edges",
           "part_labels"]


def node_edges(fe: FEModel) -> np.ndarray:
    """The node pairs (e, 2) K couples, a < b, as rows of the node table.

    Examples
    --------
    >>> k = sp.csr_matrix(np.kron(np.array([[1.0, -1.0], [-1.0, 1.0]]), np.eye(6)))
    >>> node_edges(FEModel(k, sp.identity(12), np.array([4, 9]), np.zeros((2, 3)))).tolist()
    [[0, 1]]
    """
    k = sp.coo_matrix(fe.stiffness)
    a, b = k.row[k.data != 0] // 6, k.col[k.data != 0] // 6
    pairs = np.column_stack([a, b])[a < b]
    return np.unique(pairs, axis=0) if pairs.size else np.zeros((0, 2), dtype=np.int64)


def edge_labels(n: int, edges: np.ndarray) -> np.ndarray:
    """The connected component (n,) of each of ``n`` nodes joined by ``edges`` (e, 2).

    Examples
    --------
    >>> edge_labels(4, np.array([[0, 2]])).tolist()
    [0, 1, 0, 2]
    """
    graph = sp.csr_matrix((np.ones(len(edges)), (edges[:, 0], edges[:, 1])), shape=(n, n))
    return connected_components(graph, directed=False)[1]


def part_labels(fe: FEModel) -> np.ndarray:
    """The part (n,) of each node: nodes K couples, directly or not, share a label.

    Examples
    --------
    >>> k = sp.block_diag([np.eye(6), np.eye(6)]).tocsr()
    >>> fe = FEModel(k, sp.identity(12, format="csr"), np.array([1, 2]), np.zeros((2, 3)))
    >>> part_labels(fe).tolist()
    [0, 1]
    """
    return edge_labels(fe.n_nodes, node_edges(fe))


def connected_parts(fe: FEModel) -> list[np.ndarray]:
    """Node ids of each part K connects (module docstring), largest part first.

    Examples
    --------
    Two 1-node blocks with no coupling: two parts.

    >>> k = sp.block_diag([np.eye(6), np.eye(6)]).tocsr()
    >>> fe = FEModel(k, sp.identity(12, format="csr"), np.array([1, 2]), np.zeros((2, 3)))
    >>> [p.tolist() for p in connected_parts(fe)]
    [[1], [2]]
    """
    labels = part_labels(fe)
    present = ~np.all(fe.absent.reshape(-1, 6), axis=1)
    parts = [fe.node_ids[(labels == c) & present] for c in np.unique(labels[present])]
    return sorted(parts, key=lambda p: (-p.size, int(p[0])))


def name_nodes(ids: np.ndarray, runs: int = 3) -> str:
    """``nodes 1–10`` for a contiguous run of ids, ``nodes 1–5, 9, 12–14`` for a few runs,
    else the first ``runs`` runs, the last id and a count.

    Examples
    --------
    >>> name_nodes(np.array([7, 8, 9, 106])), name_nodes(np.array([3]))
    ('nodes 7–9, 106', 'node 3')
    >>> name_nodes(np.array([1, 3, 5, 7, 9]))
    'nodes 1, 3, 5, … 9 (5 nodes)'
    """
    ids = np.unique(np.asarray(ids, dtype=np.int64))
    if ids.size == 1:
        return f"node {int(ids[0])}"
    starts = np.flatnonzero(np.r_[True, np.diff(ids) != 1])
    ends = np.r_[starts[1:], ids.size] - 1
    said = [f"{ids[a]}" if a == b else f"{ids[a]}–{ids[b]}"
            for a, b in zip(starts[:runs + 1], ends[:runs + 1], strict=True)]
    if starts.size <= runs + 1:
        return f"nodes {', '.join(said)}"
    return f"nodes {', '.join(said[:runs])}, … {int(ids[-1])} ({ids.size} nodes)"


def describe_parts(fe: FEModel, most: int = 4) -> str:
    """``""`` for a connected model, else where its parts are (at most ``most`` named).

    Examples
    --------
    >>> k = sp.block_diag([np.eye(6), np.eye(6)]).tocsr()
    >>> fe = FEModel(k, sp.identity(12, format="csr"), np.array([1, 2]), np.zeros((2, 3)))
    >>> describe_parts(fe)
    'K connects its nodes in 2 parts: node 1; node 2'
    """
    parts = connected_parts(fe)
    if len(parts) < 2:
        return ""
    named = "; ".join(name_nodes(p) for p in parts[:most])
    more = f"; and {len(parts) - most} more" if len(parts) > most else ""
    return f"K connects its nodes in {len(parts)} parts: {named}{more}"
