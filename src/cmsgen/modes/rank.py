"""Rank test of a mode basis: detect and drop linearly dependent vectors.

Columns are taken in order; column j is kept when its part orthogonal to the kept ones,

    ‖(I − Q Qᵀ) v_j‖ > tol s_j        (Q: orthonormal basis of the kept columns),

is not negligible next to its reference size s_j (default ‖v_j‖; pass the norms before
a correction that may have reduced a column to round-off); modified Gram-Schmidt, twice.
The first ``n_fixed`` columns (the rigid-body modes) are always kept.
"""

from __future__ import annotations

import numpy as np

__all__ = ["DEPENDENCE_TOL", "independent_columns"]

#: Relative residual below which a column is dependent on the earlier ones.
DEPENDENCE_TOL = 1e-8


def independent_columns(vectors: np.ndarray, n_fixed: int = 0,
                        tol: float = DEPENDENCE_TOL,
                        scale: np.ndarray | None = None) -> np.ndarray:
    """Mask (m,) of the columns of ``vectors`` (N, m) to keep, earliest first.

    Examples
    --------
    >>> v = np.array([[1.0, 0.0, 1.0], [0.0, 1.0, 1.0], [0.0, 0.0, 0.0]])
    >>> independent_columns(v).tolist()
    [True, True, False]
    >>> independent_columns(np.array([[1.0, 1e-15]]), scale=np.array([1.0, 1.0])).tolist()
    [True, False]
    """
    n, m = vectors.shape
    keep = np.zeros(m, dtype=bool)
    basis = np.zeros((n, min(n, m)))
    rank = 0
    for j in range(m):
        v = vectors[:, j].astype(float)
        norm = float(np.linalg.norm(v)) if scale is None else float(scale[j])
        for _ in range(2):
            if rank:
                q = basis[:, :rank]
                v = v - q @ (q.T @ v)
        res = float(np.linalg.norm(v))
        if j < n_fixed or (norm > 0.0 and res > tol * norm and rank < n):
            keep[j] = True
            if res > 0.0:
                basis[:, rank] = v / res
                rank += 1
    return keep
