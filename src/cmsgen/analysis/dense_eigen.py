"""Dense generalised symmetric eigen-solutions (LAPACK), accurate on ill-conditioned pencils.

``K φ = λ M φ`` for the n lowest pairs by ``eigh(K, M)`` (:func:`dense_pairs`; M must be
positive definite: :func:`~cmsgen.modes.definite.definite_eigh` says why not), repeated in
shift-inverted form ``M x = μ (K − σM) x`` when λ_max / λ_1 is large, where ``eigh``
resolves λ only to ε λ_max (:func:`shift_inverted`).
"""

from __future__ import annotations

import numpy as np

from cmsgen.modes.definite import definite_eigh

__all__ = ["MASS_HINT", "dense_pairs", "shift_inverted"]

#: The likely cause of a mass matrix that is not positive definite, for the message.
MASS_HINT = ("an indefinite mass matrix, e.g. a consistent mass with terms left out, or a "
              "massless DOF coupled to others")


def dense_pairs(k: np.ndarray, m: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
    """The ``n`` lowest pairs (n,), (N, n) of ``K φ = λ M φ``, M-orthonormal.

    Examples
    --------
    >>> lam, vec = dense_pairs(np.diag([4.0, 1.0, 9.0]), np.eye(3), 2)
    >>> lam.tolist(), np.abs(vec[:, 0]).tolist()
    ([1.0, 4.0], [0.0, 1.0, 0.0])
    """
    return definite_eigh(k, m, subset=[0, min(n, k.shape[0]) - 1], hint=MASS_HINT)


#: λ_max / λ_1 (estimated by max K_ii / M_ii) above which the dense solve is repeated in
#: shift-inverted form: LAPACK's eigh(K, M) resolves λ to ε λ_max, 2e-10 relative at 1e6.
_ILL_CONDITIONED = 1e6


def shift_inverted(k: np.ndarray, m: np.ndarray, lam: np.ndarray, n: int, ratio: float,
                   vec: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray | None]:
    """The ``n`` lowest pairs again from ``M x = μ (K − σM) x``, μ = 1/(λ − σ), when the
    pencil is ill-conditioned: eigh(K, M) (``lam``, its first solve) resolves each λ only to
    ε λ_max — 1.6e-6 relative on the first mode of a 160-element Euler–Bernoulli boom
    (λ_max/λ_1 = 1.9e11) — while the largest μ are resolved to ε μ_max, i.e. λ_1 to a few ε
    (λ_1 − σ)/|σ| with σ = −λ_1 (the first solve's estimate of the lowest flexible
    eigenvalue). No second solve (``None``) when the pencil is well conditioned, all rigid or
    has a negative eigenvalue beyond round-off. Where the pairs asked reach above
    √(λ_max λ_1), eigh's own are the more accurate there (a 1,300-mode request of a
    1,400-DOF boom, all inverted: 4e-7 off M-orthogonality): given eigh's vectors ``vec``,
    the pairs below √(λ_max λ_1) are the inverted ones (M-orthonormalised) and those above
    eigh's, made M-orthogonal to them (a 923-DOF truss asked for 306 pairs: its first mode
    3e-7 off with eigh's alone, 3e-12 so); without ``vec``, ``None``.

    Examples
    --------
    >>> k, m = np.diag([1.0, 2e7, 3e7]), np.eye(3)
    >>> lam, vec = shift_inverted(k, m, np.array([1.0]), 1, 3e7)
    >>> lam.round(12).tolist(), vec is not None
    ([1.0], True)
    >>> shift_inverted(k, m, np.array([1.0]), 1, 10.0)[1] is None    # well conditioned
    True
    """
    flexible = lam[lam > 1e-9 * ratio]
    if (not flexible.size or ratio < _ILL_CONDITIONED * flexible[0]
            or lam[0] < -1e-9 * ratio):     # K indefinite: the Sturm count reports it
        return lam, None
    # the inverted form resolves λ_i to ε λ_i/λ_1, eigh(K, M) to ε λ_max/λ_i: it is the
    # better one only below √(λ_max λ_1); above, eigh's pairs are kept
    low = n if lam[-1] ** 2 <= ratio * flexible[0] else int(np.sum(lam ** 2 <= ratio
                                                                    * flexible[0]))
    if low < n and (vec is None or low == 0):
        return lam, None
    sigma = -float(flexible[0])
    order = k.shape[0]
    mu, x = definite_eigh(m, k - sigma * m, subset=[order - low, order - 1], b_name="K − σM",
                          hint="K is not positive semi-definite")
    mu, x = mu[::-1], x[:, ::-1]
    inv, x = sigma + 1.0 / mu, x / np.sqrt(mu)
    if low == n:
        return inv, x
    x = _orthonormal(x, m)
    high = vec[:, low:n] - x @ (x.T @ (m @ vec[:, low:n]))
    return np.r_[inv, lam[low:n]], np.hstack([x, _orthonormal(high, m)])


def _orthonormal(x: np.ndarray, m: np.ndarray) -> np.ndarray:
    """``x`` (n, k), nearly M-orthonormal, made so: X L⁻ᵀ with Xᵀ M X = L Lᵀ."""
    return x @ np.linalg.inv(np.linalg.cholesky(x.T @ (m @ x))).T
