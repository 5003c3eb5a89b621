"""Modal assurance criterion and mode pairing.

    MAC_ij = |a_iᵀ W b_j|² / ((a_iᵀ W a_i)(b_jᵀ W b_j))       a (n, p), b (n, q) → (p, q)

(W = I unless a weighting, e.g. the mass matrix, is given). Modes are paired by the
assignment that maximises the total MAC (Hungarian algorithm), which stays right inside
dense clusters where pairing by order is misleading.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import linear_sum_assignment

from cmsgen.validation import check_shape

__all__ = ["mac", "pair_by_mac"]


def mac(a: np.ndarray, b: np.ndarray, weight=None) -> np.ndarray:
    """MAC matrix (p, q) of the columns of ``a`` (n, p) and ``b`` (n, q).

    Examples
    --------
    >>> np.round(mac(np.eye(2), np.array([[1.0], [1.0]])), 12).tolist()
    [[0.5], [0.5]]
    """
    a = np.asarray(a)
    b = np.asarray(b)
    check_shape("b", b, (a.shape[0], None))
    wb = b if weight is None else weight @ b
    wa = a if weight is None else weight @ a
    cross = np.abs(a.conj().T @ wb) ** 2
    na = np.real(np.einsum("ij,ij->j", a.conj(), wa))
    nb = np.real(np.einsum("ij,ij->j", b.conj(), wb))
    denom = np.outer(na, nb)
    with np.errstate(invalid="ignore", divide="ignore"):
        out = np.where(denom > 0, cross / np.where(denom > 0, denom, 1.0), 0.0)
    return out


def pair_by_mac(matrix: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For each row mode, the column mode paired with it and their MAC, (p,) each.

    Rows beyond the number of columns get index −1 and MAC 0.

    Examples
    --------
    >>> m = np.array([[0.1, 0.9], [0.8, 0.2]])
    >>> idx, val = pair_by_mac(m)
    >>> idx.tolist(), val.tolist()
    ([1, 0], [0.9, 0.8])
    """
    rows, cols = linear_sum_assignment(-np.asarray(matrix))
    idx = np.full(matrix.shape[0], -1)
    val = np.zeros(matrix.shape[0])
    idx[rows] = cols
    val[rows] = matrix[rows, cols]
    return idx, val
