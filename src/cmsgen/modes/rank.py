"""Rank test of a mode basis: detect and drop linearly dependent vectors.

Columns are taken in order; column j is kept when its part orthogonal to the kept ones,

    ‖(I − Q Qᵀ) v_j‖ = |r_jj| > tol s_j        (Q R: QR factorisation of the kept columns),

is not negligible next to its reference size s_j (default ‖v_j‖; pass the norms before
a correction that may have reduced a column to round-off). One Householder QR of the
candidate columns (LAPACK, blocked; column-wise backward stable, so |r_jj| is accurate to
ε‖v_j‖) gives every residual at once; a dependent column is dropped and the QR redone over
the rest, so a residual is always against the kept columns only. The first ``n_fixed``
columns (the rigid-body modes) are always kept.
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
    v = np.asarray(vectors, dtype=float)
    n, m = v.shape
    size = np.linalg.norm(v, axis=0) if scale is None else np.asarray(scale, dtype=float)
    keep = np.zeros(m, dtype=bool)
    cand = list(range(m))           # the columns still in the basis, in order
    start = 0                       # cand[:start] are decided (kept)
    while start < len(cand):
        r = np.linalg.qr(v[:, cand], mode="r")            # (min(n, k), k)
        res = np.zeros(len(cand))
        res[: r.shape[0]] = np.abs(np.diagonal(r))
        drop = next((p for p in range(start, len(cand))
                     if not (cand[p] < n_fixed
                             or (size[cand[p]] > 0.0 and res[p] > tol * size[cand[p]]
                                 and p < n))), None)
        if drop is None:
            break
        cand = cand[:drop] + cand[drop + 1:]
        start = drop
    keep[cand] = True
    return keep
