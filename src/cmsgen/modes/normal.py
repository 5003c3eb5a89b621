"""Normal modes of vibration by shift-invert Lanczos (thesis section II-2).

    K φ = λ M φ,   φᵀ M φ = 1,   f = √λ / 2π                        (eigenproblem, n × n)

solved as ``(K − σM)⁻¹ M φ = φ / (λ − σ)`` with scipy ``eigsh`` (σ = 0 reusing the
static factorisation when K is regular, σ < 0 when K is singular), or densely for small
problems and for "all modes". The ``n_zero`` lowest eigenpairs (rigid-body or mechanism
modes, known to be there) are computed and dropped; ``deflate`` (n, z), if given, is a
basis of them, and the kept modes are made exactly M-orthogonal to it.

One eigenvalue past the last kept one is computed too: when the two agree to
``SPLIT_RTOL`` the count ends inside a repeated root (a symmetric component), whose kept
vector is any direction of the root's eigenspace — the one round-off picks — and the
reduced model's upper modes then change with it (by 1.5 % on a panel of 12 modes). That is
a visible :class:`~cmsgen.errors.NumericalWarning` naming the root and the counts that keep
or drop it whole.
"""

from __future__ import annotations

import warnings

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from cmsgen.errors import ModeSetError, NumericalWarning
from cmsgen.modes.factor import Solver, factorise

__all__ = ["DENSE_LIMIT", "SPLIT_RTOL", "default_shift", "normal_modes"]

#: Problems up to this size are solved densely; "all modes" up to ALL_LIMIT DOFs.
DENSE_LIMIT = 400
ALL_LIMIT = 6000
#: Relative gap below which the last kept and the first dropped eigenvalue are one root.
SPLIT_RTOL = 1e-6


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
                 deflate: np.ndarray | None = None, source: str = "eigenproblem"
                 ) -> tuple[np.ndarray, np.ndarray]:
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
    source : str
        What the eigenproblem is, for the warning of a split repeated root.

    Examples
    --------
    >>> k = sp.csr_matrix(np.array([[1.0, -1.0], [-1.0, 1.0]]))   # free 2-mass chain
    >>> lam, phi = normal_modes(k, sp.identity(2, format="csr"), 1, n_zero=1, shift=-0.1)
    >>> np.round(lam, 12).tolist()
    [2.0]
    >>> with warnings.catch_warnings(record=True) as w:     # a repeated root, split
    ...     warnings.simplefilter("always")
    ...     _ = normal_modes(sp.diags([1.0, 4.0, 4.0, 9.0]), sp.identity(4), 2)
    >>> print(w[0].message)  # doctest: +NORMALIZE_WHITESPACE
    eigenproblem: the 2 normal modes kept end inside a repeated root (modes 2 and 3, 0.3183
    Hz, agree to 0.0e+00): the kept vector is whichever of its eigenspace round-off picks;
    keep 1 normal modes, or more that hold the whole root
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
        after = lam[want + n_zero] if lam.size > want + n_zero else None
        lam, phi = lam[: want + n_zero], phi[:, : want + n_zero]
    else:
        if solve is None:
            solve = factorise(k - shift * m, "K - sigma M")
        op = spla.LinearOperator((n, n), matvec=solve, dtype=float)
        v0 = np.random.default_rng(12345).standard_normal(n)
        extra = 1 if want < available else 0          # the first dropped eigenvalue
        lam, phi = spla.eigsh(k, k=want + n_zero + extra, M=m, sigma=shift, which="LM",
                              OPinv=op, v0=v0)
        order = np.argsort(lam)
        lam, phi = lam[order], phi[:, order]
        after = lam[-1] if extra else None
        lam, phi = lam[: want + n_zero], phi[:, : want + n_zero]
    kept_lam, kept = lam[n_zero:], phi[:, n_zero:]
    _warn_split(kept_lam, after, source)
    if n_zero and abs(lam[n_zero - 1]) > 1e-4 * max(abs(kept_lam[0]), 1e-300):
        warnings.warn(f"expected {n_zero} zero-frequency modes, but eigenvalue "
                      f"{lam[n_zero - 1]:.3e} is not small next to {kept_lam[0]:.3e}",
                      NumericalWarning, stacklevel=2)
    if deflate is not None and deflate.shape[1]:
        md = m @ deflate
        kept = kept - deflate @ np.linalg.solve(deflate.T @ md, md.T @ kept)
    return kept_lam, _m_normalise(kept, m)


def _warn_split(kept: np.ndarray, after: float | None, source: str) -> None:
    """Warn when the last kept eigenvalue and the first dropped one are one root."""
    if after is None or not kept.size:
        return
    last = float(kept[-1])
    if last <= 0.0 or abs(after - last) > SPLIT_RTOL * last:
        return
    first = int(np.searchsorted(kept, last * (1.0 - SPLIT_RTOL)))     # the root's first
    k = kept.size
    warnings.warn(f"{source}: the {k} normal modes kept end inside a repeated root (modes "
                  f"{k} and {k + 1}, {np.sqrt(last) / (2 * np.pi):.4g} Hz, agree to "
                  f"{abs(after - last) / last:.1e}): the kept vector is whichever of its "
                  f"eigenspace round-off picks; keep {first} normal modes, or more that hold the "
                  "whole root",
                  NumericalWarning, stacklevel=3)
