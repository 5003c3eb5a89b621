"""Normal modes of vibration by shift-invert Lanczos (thesis section II-2).

    K φ = λ M φ,   φᵀ M φ = 1,   f = √λ / 2π                        (eigenproblem, n × n)

solved as ``(K − σM)⁻¹ M φ = φ / (λ − σ)`` with scipy ``eigsh`` (σ = 0 reusing the
static factorisation when K is regular, σ < 0 when K is singular), or densely for small
problems and for "all modes". The ``n_zero`` lowest eigenpairs (rigid-body or mechanism
modes, known to be there) are computed and dropped; ``deflate`` (n, z), if given, is a
basis of them, and the kept modes are made exactly M-orthogonal to it.
"""

from __future__ import annotations

import warnings

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from cmsgen.errors import ModeSetError, NumericalWarning
from cmsgen.modes.factor import Solver, factorise

__all__ = ["DENSE_LIMIT", "default_shift", "normal_modes"]

#: Problems up to this size are solved densely; "all modes" up to ALL_LIMIT DOFs.
DENSE_LIMIT = 400
ALL_LIMIT = 6000


def default_shift(stiffness: sp.spmatrix, mass: sp.spmatrix) -> float:
    """Negative shift σ = −10⁻⁸ tr K / tr M for a singular K (below every eigenvalue).

    Examples
    --------
    >>> default_shift(sp.identity(3), sp.identity(3))
    -1e-08
    """
    tm = float(mass.diagonal().sum())
    ratio = float(stiffness.diagonal().sum()) / tm if tm > 0 else 1.0
    return -1e-8 * (ratio if ratio > 0 else 1.0)


def _m_normalise(phi: np.ndarray, mass: sp.spmatrix) -> np.ndarray:
    norm = np.sqrt(np.einsum("ij,ij->j", phi, mass @ phi))
    return phi / np.where(norm > 0, norm, 1.0)


def _dense(k: sp.spmatrix, m: sp.spmatrix, shift: float) -> tuple[np.ndarray, np.ndarray]:
    """All finite eigenpairs: eigh(K, M), or eigh(M, K − σM) when M is singular."""
    kd, md = k.toarray(), m.toarray()
    try:
        return sla.eigh(0.5 * (kd + kd.T), 0.5 * (md + md.T))
    except sla.LinAlgError:
        pass
    a = kd - shift * md
    mu, x = sla.eigh(md, 0.5 * (a + a.T))
    mu, x = mu[::-1], x[:, ::-1]
    finite = mu > 1e-13 * max(float(mu[0]), 1e-300)
    mu, x = mu[finite], x[:, finite]
    return shift + 1.0 / mu, x / np.sqrt(mu)


def normal_modes(stiffness: sp.spmatrix, mass: sp.spmatrix, count: int | None,
                 n_zero: int = 0, *, solve: Solver | None = None, shift: float = 0.0,
                 deflate: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Lowest ``count`` eigenpairs above the ``n_zero`` zero ones: λ (count,), Φ (n, count).

    Parameters
    ----------
    stiffness, mass : sparse matrix, shape (n, n)
        K and M of the free DOFs of the eigenproblem.
    count : int or None
        Modes wanted (None: all finite ones).
    n_zero : int
        Known zero-frequency modes to drop.
    solve : callable, optional
        Factorisation of ``K − shift·M`` to reuse.
    shift : float
        σ ≤ 0 (must be < 0 when K is singular).
    deflate : ndarray, shape (n, n_zero), optional
        Basis of the zero modes.

    Examples
    --------
    >>> k = sp.csr_matrix(np.array([[1.0, -1.0], [-1.0, 1.0]]))   # free 2-mass chain
    >>> lam, phi = normal_modes(k, sp.identity(2, format="csr"), 1, n_zero=1, shift=-0.1)
    >>> np.round(lam, 12).tolist()
    [2.0]
    """
    n = stiffness.shape[0]
    k = sp.csr_matrix(stiffness)
    m = sp.csr_matrix(mass)
    available = n - n_zero
    if count is not None and count > available:
        raise ModeSetError(f"{count} normal modes asked of an eigenproblem with "
                           f"{available} (= {n} DOFs − {n_zero} zero-frequency modes)")
    want = available if count is None else count
    if want == 0:
        return np.zeros(0), np.zeros((n, 0))
    if count is None and n > ALL_LIMIT:
        raise ModeSetError(f"all normal modes of a {n}-DOF eigenproblem need a dense "
                           f"solve (limit {ALL_LIMIT} DOFs): give a number of modes")
    if n <= DENSE_LIMIT or count is None or want + n_zero >= n // 2:
        lam, phi = _dense(k, m, shift)
        if count is None:
            want = lam.size - n_zero
        elif lam.size < want + n_zero:
            raise ModeSetError(f"{count} normal modes asked of an eigenproblem with only "
                               f"{lam.size - n_zero} finite-frequency modes")
        lam, phi = lam[: want + n_zero], phi[:, : want + n_zero]
    else:
        if solve is None:
            solve = factorise(k - shift * m, "K - sigma M")
        op = spla.LinearOperator((n, n), matvec=solve, dtype=float)
        v0 = np.random.default_rng(12345).standard_normal(n)
        lam, phi = spla.eigsh(k, k=want + n_zero, M=m, sigma=shift, which="LM",
                              OPinv=op, v0=v0)
        order = np.argsort(lam)
        lam, phi = lam[order], phi[:, order]
    kept_lam, kept = lam[n_zero:], phi[:, n_zero:]
    if n_zero and abs(lam[n_zero - 1]) > 1e-4 * max(abs(kept_lam[0]), 1e-300):
        warnings.warn(f"expected {n_zero} zero-frequency modes, but eigenvalue "
                      f"{lam[n_zero - 1]:.3e} is not small next to {kept_lam[0]:.3e}",
                      NumericalWarning, stacklevel=2)
    if deflate is not None and deflate.shape[1]:
        md = m @ deflate
        kept = kept - deflate @ np.linalg.solve(deflate.T @ md, md.T @ kept)
    return kept_lam, _m_normalise(kept, m)
