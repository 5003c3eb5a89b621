"""Rank test of a mode basis: detect and drop linearly dependent vectors.

Columns are taken in order; column j is kept when its part orthogonal to the kept ones,

    ‖(I − Q Qᵀ) v_j‖ = |r_jj| > tol s_j        (Q R: QR factorisation of the kept columns),

is not negligible next to its reference size s_j (default ‖v_j‖; pass the norms before
a correction that may have reduced a column to round-off). One Householder QR of the
candidate columns (LAPACK, formed one block of rows at a time; column-wise backward
stable, so |r_jj| is accurate to ε‖v_j‖) gives every residual at once; a dependent column
is dropped and the QR redone over the rest, so a residual is always against the kept
columns only. The first ``n_fixed``
columns (the rigid-body modes) are always kept.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla

__all__ = ["DEPENDENCE_TOL", "independent_columns"]

#: Relative residual below which a column is dependent on the earlier ones.
DEPENDENCE_TOL = 1e-8


#: Rows of the basis taken into one QR step of :func:`_diagonal_of_r`.
ROW_BLOCK = 16384


def _diagonal_of_r(v: np.ndarray, cols: list[int]) -> np.ndarray:
    """|r_jj| (k,) of the Householder QR of ``v[:, cols]`` (zero past the row count).

    Tall-skinny QR: R is updated block of rows by block of rows, ``R ← R([R; V_b])``, each
    step a Householder QR (LAPACK ``dgeqrf``) of at most ``k + ROW_BLOCK`` rows. It is the R
    of the whole (up to the signs of its rows) and as backward stable, and the test needs
    no copy of the basis: a (ROW_BLOCK, k) block at a time.
    """
    k = len(cols)
    r = np.zeros((0, k))
    for lo in range(0, v.shape[0], ROW_BLOCK):
        stacked = np.vstack([r, v[lo:lo + ROW_BLOCK][:, cols]])
        r = sla.qr(stacked, mode="r", overwrite_a=True, check_finite=False)[0][:k]
    res = np.zeros(k)
    d = np.abs(np.diagonal(r))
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
