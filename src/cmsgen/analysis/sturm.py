"""Sturm-sequence counts: how many eigenvalues lie below a shift.

By Sylvester's law of inertia, the number of eigenvalues λ of ``K φ = λ M φ`` (M positive
definite) below σ equals the number of negative pivots ``d_i`` of a symmetric factorisation

    P (K − σ M) Pᵀ = L D Lᵀ.

Sparse matrices are factorised by MUMPS (python-mumps): a symmetric indefinite LDLᵀ with
threshold pivoting (1×1 and 2×2 pivots) that counts its negative and null pivots
(:func:`cmsgen.fe.solvers.ldlt_inertia`), so the count holds whatever the shift. Without
python-mumps (a warning says so, once) SuperLU is run in symmetric mode with a symmetric
fill-reducing ordering and no numerical pivoting (``diag_pivot_thresh = 0``): then
``U = D Lᵀ`` and the signs of ``diag(U)`` are the inertia as long as no pivot breaks down
(nothing bounds their growth). If SuperLU had to leave the diagonal (``perm_r ≠ perm_c``)
the count is not used; the shift is then nudged and the factorisation repeated. Small or
dense matrices use the Bunch–Kaufman LDLᵀ of LAPACK. :func:`sturm_method` names the one a
matrix gets.

A pivot counts as zero when it is below the round-off of the cancellation that produced it,
``|d_i| ≤ 8 ε (|L| |D| |L|ᵀ)_ii`` (the magnitude of the terms of ``a_ii = Σ_k l_ik² d_k``), not
below a fraction of the largest pivot: the pivots of near-rigid-body modes at a small shift
are tiny next to those of stiff DOFs, but their signs are exact.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from cmsgen.errors import SolverError
from cmsgen.fe import solvers

__all__ = ["METHODS", "count_resolution", "counts_about_zero", "definite_inertia", "inertia",
           "sturm_count", "sturm_method"]

_DENSE_LIMIT = 600

#: The names :func:`sturm_method` gives.
METHODS = ("LAPACK Bunch-Kaufman LDLt", "MUMPS pivoted LDLt", "SuperLU LU without pivoting")


def sturm_method(a: sp.spmatrix | np.ndarray) -> str:
    """The factorisation :func:`inertia` uses for ``a`` (n, n): one of :data:`METHODS`.

    Examples
    --------
    >>> sturm_method(np.eye(3))
    'LAPACK Bunch-Kaufman LDLt'
    """
    if not sp.issparse(a) or a.shape[0] <= _DENSE_LIMIT:
        return METHODS[0]
    if solvers.available("mumps"):
        return METHODS[1]
    solvers.warn_once("mumps-missing", "python-mumps (MUMPS, Debian libmumps-seq-dev) is not "
                      "installed: Sturm counts come from SuperLU without pivoting, whose "
                      "inertia is not guaranteed")
    return METHODS[2]


def inertia(a: sp.spmatrix | np.ndarray) -> tuple[int, int, int]:
    """Inertia (n_negative, n_zero, n_positive) of a symmetric matrix ``a`` (n, n).

    The factorisation of :func:`sturm_method` (module docstring): MUMPS's pivoted LDLᵀ, or
    SuperLU without pivoting; small or dense matrices use the Bunch–Kaufman factorisation of
    :func:`scipy.linalg.ldl`.

    Examples
    --------
    >>> inertia(sp.diags([-2.0, 1.0, 3.0]).tocsc())
    (1, 0, 2)
    """
    n = a.shape[0]
    eps8 = 8.0 * np.finfo(float).eps
    method = sturm_method(a)
    if method == METHODS[1]:
        return solvers.ldlt_inertia(a)
    if method == METHODS[0]:
        dense = _dense(a)
        low, d, perm = sla.ldl(dense)
        scale = np.einsum("ij,ij->i", np.abs(low), np.abs(low) @ np.abs(d))[perm]
        ev, tol = [], []
        i = 0
        while i < n:                        # D is block diagonal with 1×1 and 2×2 blocks
            k = 2 if i + 1 < n and d[i + 1, i] != 0.0 else 1
            ev.extend(np.linalg.eigvalsh(d[i:i + k, i:i + k]))
            tol.extend([eps8 * float(scale[i:i + k].max())] * k)
            i += k
        e, t = np.array(ev), np.array(tol)
        return (int(np.sum(e < -t)), int(np.sum(np.abs(e) <= t)), int(np.sum(e > t)))
    lu = spla.splu(sp.csc_matrix(a), permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                   options={"SymmetricMode": True})
    if not np.array_equal(lu.perm_r, lu.perm_c):
        raise SolverError("Sturm count: SuperLU pivoted off the diagonal; inertia not reliable")
    d = lu.U.diagonal()
    tol = eps8 * np.asarray(abs(lu.L).multiply(abs(lu.U).T).sum(axis=1)).ravel()
    return (int(np.sum(d < -tol)), int(np.sum(np.abs(d) <= tol)), int(np.sum(d > tol)))


def definite_inertia(a: sp.spmatrix) -> tuple[int, int, int]:
    """:func:`inertia` of the sparse symmetric ``a`` (n, n), a Cholesky factorisation first.

    A positive definite ``a`` (a mass matrix, the usual case) costs one CHOLMOD ``L Lᵀ`` and
    gives ``(0, 0, n)``; only an ``a`` that CHOLMOD cannot factorise (or a size it does not
    handle, :func:`cmsgen.fe.solvers.choose`) pays the LDLᵀ of :func:`inertia`, about 4 × the
    Cholesky's time at 91,434 DOFs.

    Examples
    --------
    >>> definite_inertia(sp.diags([-2.0, 1.0, 3.0]).tocsc())
    (1, 0, 2)
    >>> definite_inertia(sp.identity(3, format="csc"))
    (0, 0, 3)
    """
    n = a.shape[0]
    if solvers.choose(n) == "cholmod":
        with np.errstate(all="ignore"):
            if solvers.cholmod_factor(sp.csc_matrix(a, dtype=float), "M", False) is not None:
                return (0, 0, n)
    return inertia(a)


def sturm_count(stiffness: sp.spmatrix | np.ndarray, mass: sp.spmatrix | np.ndarray,
                sigma: float) -> int:
    """Number of eigenvalues λ of ``K φ = λ M φ`` strictly below ``sigma``.

    ``K`` and ``M`` are (n, n), symmetric, ``M`` positive definite. If ``K − σM`` is singular or
    SuperLU pivots, the shift is nudged by a relative 1e-9 and the count repeated (up to 5
    times), which changes the count only for an eigenvalue within that distance of σ.
    :func:`sturm_method` names the factorisation that counts.

    Examples
    --------
    >>> K = sp.diags([0.0, 1.0, 4.0, 9.0]).tocsc(); M = sp.identity(4, format="csc")
    >>> sturm_count(K, M, 5.0)
    3
    """
    a_k = sp.csc_matrix(stiffness, dtype=float) if sp.issparse(stiffness) else np.asarray(
        stiffness, dtype=float)
    a_m = sp.csc_matrix(mass, dtype=float) if sp.issparse(mass) else np.asarray(mass, float)
    shift = float(sigma)
    for _ in range(5):
        try:
            neg, zero, _ = inertia(a_k - shift * a_m)
        except (SolverError, RuntimeError):
            zero = 1
        else:
            if zero == 0:
                return neg
        shift += 1e-9 * max(abs(shift), 1e-6)
    raise SolverError(f"Sturm count at sigma={sigma:g}: no reliable factorisation of K - sigma M")


#: Resolution of a Sturm count near 0, relative to λ_max: 100 ε (the factorisation's backward
#: error is a small multiple of ε ‖K‖, and ‖K‖ / ‖M‖ ≈ λ_max).
STURM_RESOLUTION = 100.0 * np.finfo(float).eps


def count_resolution(stiffness: sp.spmatrix, mass: sp.spmatrix) -> float:
    """The smallest |σ| (rad²/s²) at which an LDLᵀ of ``K − σM`` resolves the eigenvalues
    near 0: :data:`STURM_RESOLUTION` × max_i K_ii / M_ii (a lower bound of λ_max) over the
    DOFs with mass. Closer to 0, the pivots of zero-energy modes (δ M next to ε ‖K‖) are
    round-off: the count fails (a null pivot) or is arbitrary.

    Examples
    --------
    >>> float(count_resolution(sp.diags([0.0, 4.0]), sp.diags([1.0, 2.0]))) == 200 * 2.0 ** -52
    True
    """
    dk, dm = stiffness.diagonal(), mass.diagonal()
    ok = dm > 0
    ratio = float(np.max(dk[ok] / dm[ok], initial=0.0)) if np.any(ok) else 0.0
    return STURM_RESOLUTION * ratio


def counts_about_zero(stiffness: sp.spmatrix, mass: sp.spmatrix, delta: float,
                      dense_limit: int = 1500) -> tuple[int, int, str]:
    """(negative, zero, how): the eigenvalues of ``K φ = λ M φ`` (n, n) below −δ and within
    [−δ, δ], by two Sturm counts; where K ± δM has no reliable LDLᵀ (numerically singular:
    a K whose entries span 1e16) and n ≤ ``dense_limit``, from the Rayleigh quotients
    xᵀ K x / xᵀ M x of the eigenvectors of a dense ``eigh(K, M)`` (``how`` says so; its
    eigenvalues near 0 err by up to ε ‖K‖ ‖M⁻¹‖, their quotients by ε |x|ᵀ|K||x|);
    (−1, −1, …) when neither can count (M not positive definite, or too large to solve
    dense).

    Examples
    --------
    >>> counts_about_zero(sp.diags([0.0, -2.0, 3.0]).tocsc(), sp.identity(3, format="csc"),
    ...                   1e-6)
    (1, 1, 'Sturm counts')
    """
    try:
        neg = sturm_count(stiffness, mass, -delta)
        return neg, sturm_count(stiffness, mass, delta) - neg, "Sturm counts"
    except SolverError:
        pass
    if stiffness.shape[0] > dense_limit:
        return -1, -1, "no reliable factorisation"
    k, m = _dense(stiffness), _dense(mass)
    try:
        x = sla.eigh(k, m)[1]
    except (np.linalg.LinAlgError, ValueError):
        return -1, -1, "no reliable factorisation, and M not positive definite"
    # near 0 the eigenvalues of the Cholesky-reduced problem carry an error up to
    # ε ‖K‖ ‖M⁻¹‖ (4e-2 rad²/s² for a reduced beam with ‖K‖ = 5e9 and λ_min(M) = 3e-5; a
    # null mode came out at −1.1e-4, below δ = 8.5e-5); the Rayleigh quotients of their
    # vectors, xᵀ K x / xᵀ M x, are accurate to ε |x|ᵀ|K||x| / xᵀ M x, which δ covers
    rq = np.einsum("ij,ij->j", x, k @ x) / np.einsum("ij,ij->j", x, m @ x)
    # but within a cluster about 0 (a true negative among null modes, all within eigh's
    # error) the vectors are mixed, and each quotient is an average: a -0.06 rad²/s² beside
    # five null modes gave 2 to 5 quotients below −δ = −1e-3. The Ritz values on the span of
    # the vectors whose quotients lie below δ / (1000 ε) (an invariant subspace to the
    # accuracy of its quotients; its projected pencil solved to ε ‖Xᵀ K X‖ ≤ δ / 1000) are
    # the eigenvalues of the cluster, each to the accuracy of a quotient.
    near = np.abs(rq) <= delta / (1e3 * np.finfo(float).eps)
    if np.count_nonzero(near) > 1:
        xc = x[:, near]
        a, b = xc.T @ k @ xc, xc.T @ m @ xc
        try:
            rq = np.r_[sla.eigh(0.5 * (a + a.T), 0.5 * (b + b.T), eigvals_only=True),
                       rq[~near]]
        except (np.linalg.LinAlgError, ValueError):
            pass
    return (int(np.sum(rq < -delta)), int(np.sum(np.abs(rq) <= delta)),
            "dense eigenvalues (K ± δM has no reliable LDLᵀ)")


def _dense(a: sp.spmatrix | np.ndarray) -> np.ndarray:
    return a.toarray() if sp.issparse(a) else np.asarray(a, dtype=float)
