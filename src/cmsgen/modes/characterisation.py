"""Component characterisation (thesis section II-1-3) and the nonredundant set S ⊂ C.

With Φ_B (b, 6) and Φ_C (c, 6) the rigid-body modes restricted to the boundary and
interface DOFs,

    β = rank Φ_B,   n_r = 6 − β,   s = rank(Φ_C N_B),   r = c − s        (eq. II-3, II-8)

where N_B (6, n_r) spans the rigid motions left free by B. S is the set of ``s`` rows of
Φ_C N_B picked by a rank-revealing pivoted QR; R = C − S. The component is statically
indeterminate (s = n_r, r ≥ 1), determinate (s = n_r, r = 0) or underdeterminate (s < n_r).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

__all__ = ["RANK_TOL", "Characterisation", "select_nonredundant"]

#: Relative tolerance of the rank decisions on (scaled) rigid-body modes.
RANK_TOL = 1e-8

INDETERMINATE = "indeterminate"
DETERMINATE = "determinate"
UNDERDETERMINATE = "underdeterminate"


@dataclass(frozen=True)
class Characterisation:
    """Sizes of the constraint sets and the category of a component (Table II-1).

    Attributes
    ----------
    b, beta : int
        Boundary constraints and nonredundant boundary constraints β.
    n_r : int
        Rigid-body degrees of freedom ``6 − β``.
    c, s, r : int
        Interface, nonredundant interface and redundant interface constraints.
    h : int
        Imaginary constraints.
    category : str
        ``"indeterminate"``, ``"determinate"`` or ``"underdeterminate"`` (statically).

    Examples
    --------
    >>> Characterisation.from_counts(b=0, beta=0, c=9, s=6, h=0).category
    'indeterminate'
    """

    b: int
    beta: int
    n_r: int
    c: int
    s: int
    r: int
    h: int
    category: str

    @classmethod
    def from_counts(cls, *, b: int, beta: int, c: int, s: int, h: int) -> Characterisation:
        """Characterisation from b, β, c, s, h: n_r = 6 − β, r = c − s and the category.

        Examples
        --------
        >>> Characterisation.from_counts(b=0, beta=0, c=3, s=3, h=0).category
        'underdeterminate'
        """
        n_r = 6 - beta
        r = c - s
        if s < n_r:
            category = UNDERDETERMINATE
        else:
            category = INDETERMINATE if r >= 1 else DETERMINATE
        return cls(b=b, beta=beta, n_r=n_r, c=c, s=s, r=r, h=h, category=category)

    @property
    def n_mechanism(self) -> int:
        """Rigid-body modes left with C and B fixed, ``n_r − s`` (Table II-2)."""
        return self.n_r - self.s


def _rank(diag: np.ndarray) -> int:
    d = np.abs(diag)
    if d.size == 0 or d[0] == 0.0:
        return 0
    return int(np.count_nonzero(d > RANK_TOL * d[0]))


def select_nonredundant(phi_b: np.ndarray, phi_c: np.ndarray
                        ) -> tuple[int, np.ndarray, np.ndarray]:
    """β, and the positions of S and R within C, by pivoted QR on Φ_C N_B.

    Parameters
    ----------
    phi_b : ndarray, shape (b, 6)
        Rigid-body modes at the boundary DOFs (rotation columns scaled to O(1)).
    phi_c : ndarray, shape (c, 6)
        Rigid-body modes at the interface DOFs, same scaling.

    Returns
    -------
    beta : int
        rank Φ_B.
    s_pos, r_pos : ndarray of int
        Sorted positions (rows of ``phi_c``) of the nonredundant and redundant DOFs.

    Examples
    --------
    >>> phi = np.eye(6)[[0, 1, 2, 0]]          # the last row repeats ux
    >>> beta, s, r = select_nonredundant(np.zeros((0, 6)), phi)
    >>> beta, s.tolist(), r.tolist()
    (0, [0, 1, 2], [3])
    """
    phi_b = np.asarray(phi_b, dtype=float).reshape(-1, 6)
    phi_c = np.asarray(phi_c, dtype=float).reshape(-1, 6)
    if phi_b.shape[0]:
        _, sv, vt = np.linalg.svd(phi_b)
        beta = _rank(sv)
        null_b = vt[beta:].T
    else:
        beta, null_b = 0, np.eye(6)
    c = phi_c.shape[0]
    if c == 0 or null_b.shape[1] == 0:
        return beta, np.zeros(0, dtype=np.int64), np.arange(c, dtype=np.int64)
    a = phi_c @ null_b
    _, rr, piv = sla.qr(a.T, mode="economic", pivoting=True)
    s = _rank(np.diag(rr))
    return (beta, np.sort(piv[:s]).astype(np.int64),
            np.sort(piv[s:]).astype(np.int64))
