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
import scipy.linalg as sla

__all__ = ["DEPENDENCE_TOL", "independent_columns"]

#: Relative residual below which a column is dependent on the earlier ones.
DEPENDENCE_TOL = 1e-8


def _diagonal_of_r(v: np.ndarray, cols: list[int]) -> np.ndarray:
    """|r_jj| (k,) of the Householder QR of ``v[:, cols]`` (zero past the row count), from
    LAPACK's ``dgeqrf`` in place on one column-major copy (the peak memory of the test)."""
    a = np.asfortranarray(v[:, cols]) if len(cols) < v.shape[1] else np.array(v, order="F")
    lwork = max(1, a.shape[1] * 64)            # the blocked code's workspace (block size ≤ 64)
    qr, _, _, info = sla.lapack.dgeqrf(a, lwork=lwork, overwrite_a=True)
    if info:                                   # pragma: no cover - LAPACK argument error
        raise ValueError(f"dgeqrf failed (info {info})")
    res = np.zeros(len(cols))
    d = np.abs(np.diagonal(qr))
    res[: d.size] = d
    return res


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
        res = _diagonal_of_r(v, cand)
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
