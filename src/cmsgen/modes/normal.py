"""Normal modes of vibration by shift-invert Lanczos (thesis section II-2).

    K φ = λ M φ,   φᵀ M φ = 1,   f = √λ / 2π                        (eigenproblem, n × n)

solved as ``(K − σM)⁻¹ M φ = φ / (λ − σ)`` with scipy ``eigsh`` (σ = 0 reusing the
static factorisation when K is regular, σ < 0 when K is singular), or densely for small
problems and for "all modes". The ``n_zero`` lowest eigenpairs (rigid-body or mechanism
modes, known to be there) are computed and dropped; ``deflate`` (n, z), if given, is a
basis of them, and the kept modes are made exactly M-orthogonal to it.

Each eigenvalue is a property of the structure; its eigenvector's sign, and the basis of a
repeated root's eigenspace (a symmetric component), are not: the solver returns the ones
round-off picks, and they changed from one machine, BLAS or interface frame to another.
Every kept mode is therefore turned to a canonical form fixed by a probe G (n, c) of fixed
pseudo-random numbers on the physical DOFs (``probe``): each root — a run of eigenvalues
that agree to ``SPLIT_RTOL`` — Φ_c (n, c) becomes

    Φ_c ← Φ_c U,   Φ_cᵀ G = U R  (QR, diag R > 0)

which depends on the eigenspace only (Φ_c W for any orthogonal W gives the same Φ_c U);
for a simple root it is the sign that makes φᵀ g > 0. λ stay the solver's, in order: the
eigenvalues; a turned root's directions have Rayleigh quotients within the root's spread
(``SPLIT_RTOL`` at most, round-off for the exact roots of a symmetric component).

One eigenvalue past the last kept one is computed too: when the two agree to
``SPLIT_RTOL`` the count ends inside a repeated root, so the whole root is computed before
it is turned and cut. The kept directions are then one fixed choice of many, not a property
of the structure — a reduced model's upper modes change with that choice (by 1.5 % on a
panel of 12 modes) — and the split is a visible :class:`~cmsgen.errors.NumericalWarning`
naming the root and the counts that keep or drop it whole.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from cmsgen.errors import ModeCountError, ModelError, NumericalWarning
from cmsgen.modes.definite import definite_eigh, refuse_indefinite_mass
from cmsgen.modes.factor import Solver, factorise
from cmsgen.runtime.threads import small_dense

__all__ = ["DENSE_LIMIT", "PROBE_SEED", "SPLIT_RTOL", "Probe", "default_shift", "normal_modes",
           "random_probe"]

#: Problems up to this size are solved densely; "all modes" up to ALL_LIMIT DOFs.
DENSE_LIMIT = 400
ALL_LIMIT = 6000
#: Relative gap below which two neighbouring eigenvalues are one (repeated) root.
SPLIT_RTOL = 1e-6
#: Seed of the probe that fixes the sign and the basis of each root.
PROBE_SEED = 20261225
#: A probe: G (n, c) of the pencil's DOFs for c directions.
Probe = Callable[[int], np.ndarray]


def random_probe(n: int) -> Probe:
    """The default probe G (n, c): fixed pseudo-random numbers in the pencil's own DOFs.

    Examples
    --------
    >>> random_probe(4)(2).shape
    (4, 2)
    """
    return lambda c: np.random.default_rng(PROBE_SEED).standard_normal((n, c))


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


#: Relative size of a negative μ = 1/(λ − σ) of eigh(M, K − σM) beyond round-off: M indefinite.
_NEGATIVE_MU = 1e-9


@small_dense()
def _dense(k: sp.spmatrix, m: sp.spmatrix, shift: float, source: str = ""
           ) -> tuple[np.ndarray, np.ndarray]:
    """All finite eigenpairs: eigh(K, M), or eigh(M, K − σM) when M is singular.

    K − σM (σ ≤ 0) is positive definite for K positive semi-definite and M positive
    semi-definite, and then μ = 1/(λ − σ) ≥ 0; a K − σM that is not, or a μ below
    −``_NEGATIVE_MU`` · max μ, means an indefinite M (or K): a :class:`ModelError`.
    """
    kd, md = k.toarray(), m.toarray()
    try:
        return sla.eigh(0.5 * (kd + kd.T), 0.5 * (md + md.T))
    except sla.LinAlgError:
        pass
    a = kd - shift * md
    hint = "the mass matrix M is not positive semi-definite, or K is indefinite"
    mu, x = definite_eigh(md, 0.5 * (a + a.T), b_name=f"K − σM (σ = {shift:.3g})",
                          source=source, hint=hint)
    mu, x = mu[::-1], x[:, ::-1]
    if mu[-1] < -_NEGATIVE_MU * max(float(mu[0]), 1e-300):
        where = f"{source}: " if source else ""
        raise ModelError(f"{where}(K, M) has {int(np.sum(mu < 0))} negative-mass mode(s) "
                         "(φᵀMφ < 0): the mass matrix M is not positive semi-definite")
    finite = mu > 1e-13 * max(float(mu[0]), 1e-300)
    mu, x = mu[finite], x[:, finite]
    return shift + 1.0 / mu, x / np.sqrt(mu)


def normal_modes(stiffness: sp.spmatrix, mass: sp.spmatrix, count: int | None,
                 n_zero: int = 0, *, solve: Solver | None = None, shift: float = 0.0,
                 deflate: np.ndarray | None = None, source: str = "eigenproblem",
                 probe: Probe | None = None) -> tuple[np.ndarray, np.ndarray]:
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
    probe : callable, optional
        ``probe(c)`` → G (n, c) that fixes each root's sign and basis (module docstring);
        the caller's maps the component's physical DOFs onto the pencil's, so that the
        modes do not depend on the frame the pencil is written in. Default
        :func:`random_probe`.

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
    Hz, agree to 0.0e+00): the kept vector is a fixed direction of its eigenspace, one of
    many; keep 1 normal modes, or more that hold the whole root
    """
    n = stiffness.shape[0]
    k = sp.csr_matrix(stiffness)
    m = sp.csr_matrix(mass)
    available = n - n_zero
    if count is not None and count > available:
        raise ModeCountError(f"{source}: {count} normal modes asked of an eigenproblem with "
                             f"{available} (= {n} DOFs − {n_zero} zero-frequency modes)")
    want = available if count is None else count
    if want == 0:
        return np.zeros(0), np.zeros((n, 0))
    if count is None and n > ALL_LIMIT:
        raise ModeCountError(f"{source}: all normal modes of a {n}-DOF eigenproblem need a "
                             f"dense solve (limit {ALL_LIMIT} DOFs): give a number of modes")
    if n <= DENSE_LIMIT or count is None or want + n_zero >= n // 2:
        lam, phi = _dense(k, m, shift, source)
        if count is None:
            want = lam.size - n_zero
        elif lam.size < want + n_zero:
            raise ModeCountError(f"{source}: {count} normal modes asked of an eigenproblem "
                                 f"with only {lam.size - n_zero} finite-frequency modes")
        after = lam[want + n_zero] if lam.size > want + n_zero else None
        lam, phi = _canonical(lam, phi, n_zero, want + n_zero, probe or random_probe(n),
                              complete=True)
    else:
        refuse_indefinite_mass(m, singular=True, source=source,   # Lanczos: K − σM only
                               name="the mass matrix M")
        if solve is None:
            solve = factorise(k - shift * m, "K - sigma M")
        op = spla.LinearOperator((n, n), matvec=solve, dtype=float)
        v0 = np.random.default_rng(12345).standard_normal(n)
        extra = 1 if want < available else 0          # the first dropped eigenvalue
        while True:
            lam, phi = spla.eigsh(k, k=want + n_zero + extra, M=m, sigma=shift, which="LM",
                                  OPinv=op, v0=v0)
            order = np.argsort(lam)
            lam, phi = lam[order], phi[:, order]
            # a split root: compute it whole, up to the first eigenvalue past it
            grow = min(2 * extra + 1, n - 1 - want - n_zero)       # ARPACK: k < n
            if not extra or not _one_root(lam[want + n_zero - 1], lam[-1]) or grow <= extra:
                break
            extra = grow
        after = lam[want + n_zero] if extra else None
        lam, phi = _canonical(lam, phi, n_zero, want + n_zero, probe or random_probe(n),
                              complete=not extra)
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


def _one_root(last: float, after: float) -> bool:
    """Whether two neighbouring eigenvalues agree to ``SPLIT_RTOL`` (one repeated root)."""
    return last > 0.0 and abs(after - last) <= SPLIT_RTOL * last


def _canonical(lam: np.ndarray, phi: np.ndarray, first: int, cut: int, probe: Probe,
               complete: bool) -> tuple[np.ndarray, np.ndarray]:
    """λ (cut,), Φ (n, cut): columns ``first:cut`` turned to their canonical form (Φ, the
    solver's own array, is turned in place).

    Each root (a run within ``SPLIT_RTOL`` of its neighbour) Φ_c becomes Φ_c U with
    Φ_cᵀ G = U R (QR, diag R > 0), G = ``probe(c)``; λ are kept. A root that ``cut``
    splits must be held whole: ``complete`` (the whole spectrum) or computed past it, else
    a warning and its columns as they are.
    """
    runs: list[tuple[int, int]] = []
    a = first
    while a < cut:
        b = a + 1
        while b < lam.size and _one_root(lam[b - 1], lam[b]):
            b += 1
        runs.append((a, b))
        a = b
    if runs and runs[-1][1] == lam.size and runs[-1][1] > cut and not complete:
        a, _ = runs.pop()
        warnings.warn(f"a repeated root at {np.sqrt(max(lam[a], 0.0)) / (2 * np.pi):.4g} "
                      "Hz reaches past the eigenvalues computed: its kept directions are "
                      "round-off's, not fixed", NumericalWarning, stacklevel=3)
    if runs:
        stop = runs[-1][1]
        g = probe(max(b - a for a, b in runs))
        proj = phi[:, first:stop].T @ g                  # (Φ_cᵀ G) of every root at once
        for a, b in runs:
            u, r = np.linalg.qr(proj[a - first: b - first, : b - a])
            u = u * np.where(np.diag(r) < 0, -1.0, 1.0)
            phi[:, a:b] = phi[:, a:b] @ u
    return lam[:cut], phi[:, :cut]


def _warn_split(kept: np.ndarray, after: float | None, source: str) -> None:
    """Warn when the last kept eigenvalue and the first dropped one are one root."""
    if after is None or not kept.size:
        return
    last = float(kept[-1])
    if not _one_root(last, after):
        return
    first = int(np.searchsorted(kept, last * (1.0 - SPLIT_RTOL)))     # the root's first
    k = kept.size
    warnings.warn(f"{source}: the {k} normal modes kept end inside a repeated root (modes "
                  f"{k} and {k + 1}, {np.sqrt(last) / (2 * np.pi):.4g} Hz, agree to "
                  f"{abs(after - last) / last:.1e}): the kept vector is a fixed direction of its "
                  f"eigenspace, one of many; keep {first} normal modes, or more that hold the "
                  "whole root",
                  NumericalWarning, stacklevel=3)
