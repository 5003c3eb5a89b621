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

__all__ = ["connected_parts", "describe_parts"]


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
    n = fe.n_nodes
    k = sp.coo_matrix(fe.stiffness)
    nz = k.data != 0
    rows, cols = k.row[nz] // 6, k.col[nz] // 6
    graph = sp.csr_matrix((np.ones(rows.size), (rows, cols)), shape=(n, n))
    _, labels = connected_components(graph, directed=False)
    present = ~np.all(fe.absent.reshape(-1, 6), axis=1)
    parts = [fe.node_ids[(labels == c) & present] for c in np.unique(labels[present])]
    return sorted(parts, key=lambda p: (-p.size, int(p[0])))


def _ids(ids: np.ndarray) -> str:
    """``nodes 1–10`` for a contiguous run of ids, else the first few, the last and a
    count."""
    ids = np.sort(ids)
    if ids.size == 1:
        return f"node {int(ids[0])}"
    if ids[-1] - ids[0] == ids.size - 1:
        return f"nodes {int(ids[0])}–{int(ids[-1])}"
    head = ", ".join(str(int(i)) for i in ids[:4])
    tail = f", … {int(ids[-1])}" if ids.size > 4 else ""
    return f"nodes {head}{tail} ({ids.size} nodes)"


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
    named = "; ".join(_ids(p) for p in parts[:most])
    more = f"; and {len(parts) - most} more" if len(parts) > most else ""
    return f"K connects its nodes in {len(parts)} parts: {named}{more}"
