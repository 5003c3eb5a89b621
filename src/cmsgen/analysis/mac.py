"""Modal assurance criterion and mode pairing.

    MAC_ij = |a_iᵀ W b_j|² / ((a_iᵀ W a_i)(b_jᵀ W b_j))       a (n, p), b (n, q) → (p, q)

(W = I unless a weighting, e.g. the mass matrix, is given). Modes are paired by the
assignment that maximises the total MAC (Hungarian algorithm), which stays right inside
dense clusters where pairing by order is misleading.

Repeated roots have no unique mode shapes: any rotation of the eigenvectors of a double root
is as right as another, so a mode-by-mode MAC can be anything. :func:`pair_modes` therefore
groups the modes of each set whose frequencies agree within a relative ``rtol`` (default
:data:`REPEATED_RTOL` = 1e-6: consecutive frequencies with ``f_{k+1} − f_k ≤ rtol f_{k+1}``
share a group) and compares groups by the subspace MAC

    S(A, B) = (1/r) Σ_{i ≤ r} cos² θ_i = ‖Q_Aᵀ W Q_B‖_F² / r,     r = min(dim A, dim B)

the mean squared cosine of the principal angles θ_i between the spans (Q W-orthonormal
bases): 1 when the smaller span lies in the larger, whatever basis either set chose.
"""

from __future__ import annotations

import numpy as np

from cmsgen.validation import check_shape

__all__ = ["REPEATED_RTOL", "group_repeated", "mac", "pair_by_mac", "pair_modes",
           "subspace_mac"]

#: Relative frequency difference within which modes count as one repeated root.
REPEATED_RTOL = 1e-6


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
    from scipy.optimize import linear_sum_assignment  # scipy.optimize: 0.2 s to import

    rows, cols = linear_sum_assignment(-np.asarray(matrix))
    idx = np.full(matrix.shape[0], -1)
    val = np.zeros(matrix.shape[0])
    idx[rows] = cols
    val[rows] = matrix[rows, cols]
    return idx, val


def group_repeated(freq: np.ndarray, rtol: float = REPEATED_RTOL) -> np.ndarray:
    """Group label (n,) of ascending frequencies ``freq``: a new group starts where
    ``f_k − f_{k−1} > rtol · |f_k|``.

    Examples
    --------
    >>> group_repeated(np.array([1.0, 1.0 + 1e-9, 2.0, 3.0, 3.0])).tolist()
    [0, 0, 1, 2, 2]
    """
    f = np.asarray(freq, dtype=float)
    if f.size == 0:
        return np.zeros(0, dtype=int)
    new = np.diff(f) > rtol * np.abs(f[1:])
    return np.concatenate([[0], np.cumsum(new)]).astype(int)


def _orthonormal(a: np.ndarray, weight) -> np.ndarray:
    if weight is None:
        q, _ = np.linalg.qr(a)
        return q
    g = a.conj().T @ (weight @ a)
    w, v = np.linalg.eigh(0.5 * (g + g.conj().T))
    return a @ (v / np.sqrt(np.clip(w, np.finfo(float).tiny, None)))


def _group_span(x: np.ndarray, members: np.ndarray, weight, weighted: bool):
    """(slice of the group's columns, its orthonormal basis Q, or W Q if ``weighted``): the
    factors :func:`subspace_mac` computes of the group's columns."""
    cols = np.flatnonzero(members)
    q = _orthonormal(x[:, members], weight)
    if weighted and weight is not None:
        q = weight @ q
    return slice(cols[0], cols[-1] + 1), q


def subspace_mac(a: np.ndarray, b: np.ndarray, weight=None) -> float:
    """Mean squared cosine of the principal angles between span(a) and span(b) (module
    docstring); the MAC when both have one column.

    Examples
    --------
    >>> c, s = np.cos(0.3), np.sin(0.3)
    >>> round(subspace_mac(np.eye(3)[:, :2], np.array([[c, -s], [s, c], [0, 0]])), 12)
    1.0
    >>> round(subspace_mac(np.eye(2)[:, :1], np.array([[1.0], [1.0]])), 12)
    0.5
    """
    a, b = np.asarray(a), np.asarray(b)
    a = a.reshape(a.shape[0], -1)
    b = b.reshape(b.shape[0], -1)
    check_shape("b", b, (a.shape[0], None))
    qa, qb = _orthonormal(a, weight), _orthonormal(b, weight)
    cross = qa.conj().T @ (qb if weight is None else weight @ qb)
    r = min(a.shape[1], b.shape[1])
    return float(min(1.0, np.sum(np.abs(cross) ** 2) / r))


def pair_modes(a: np.ndarray, freq_a: np.ndarray, b: np.ndarray, freq_b: np.ndarray,
               weight=None, rtol: float = REPEATED_RTOL) -> tuple[np.ndarray, np.ndarray]:
    """Pair the modes ``a`` (n, p) with ``b`` (n, q) group by group (module docstring).

    Each mode of ``a`` gets the index of a mode of ``b`` and the subspace MAC of their groups
    of repeated roots (plain MAC for simple roots); the assignment maximises the total
    (Hungarian), ties inside a pair of groups broken by the mode-by-mode MAC.

    Examples
    --------
    A double root whose vectors one set rotated by 45°: the plain MAC is 0.5, the pair 1.

    >>> r = np.array([[1.0, -1.0], [1.0, 1.0]]) / np.sqrt(2)
    >>> a, b = np.eye(3), np.eye(3)
    >>> b[:2, :2] = r
    >>> idx, val = pair_modes(a, np.array([1.0, 1.0, 2.0]), b, np.array([1.0, 1.0, 2.0]))
    >>> idx.tolist(), np.round(val, 12).tolist(), np.round(mac(a, b).diagonal(), 12).tolist()
    ([0, 1, 2], [1.0, 1.0, 1.0], [0.5, 0.5, 1.0])
    """
    a, b = np.asarray(a), np.asarray(b)
    ga, gb = group_repeated(freq_a, rtol), group_repeated(freq_b, rtol)
    check_shape("a", a, (None, ga.size))
    check_shape("b", b, (a.shape[0], gb.size))
    # subspace_mac of every pair of groups, each group's basis orthonormalised once (not once
    # per pair: thousands of modes kept made that quadratic number of QRs the whole cost);
    # the labels are consecutive, so a group is a slice
    groups = np.zeros((ga.size, gb.size))
    spans_a = [_group_span(a, ga == i, weight, False) for i in np.unique(ga)]
    spans_b = [_group_span(b, gb == j, weight, True) for j in np.unique(gb)]
    for rows, qa in spans_a:
        qah = qa.conj().T
        for cols, wqb in spans_b:
            r = min(qa.shape[1], wqb.shape[1])
            groups[rows, cols] = float(min(1.0, np.sum(np.abs(qah @ wqb) ** 2) / r))
    idx, _ = pair_by_mac(groups + 1e-9 * mac(a, b, weight))
    val = np.where(idx >= 0, groups[np.arange(ga.size), np.maximum(idx, 0)], 0.0)
    return idx, val
