"""Rounding bounds of the synthesised models, for comparisons whose tolerance must follow
from the conditioning of what they compare (model D against the symbolic model, eigenvalues
of pencils with cond(M) up to ~1e12)."""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla

EPS = np.finfo(float).eps
#: Results of the same functions on the same numbers wherever their tasks ran (this process,
#: a local cluster, a scheduler): only the BLAS threads of large dense work may differ (their
#: partitioning of a sum: a few ulps), so 1e-12 (as tests/runtime/test_cluster.py).
WHEREVER_RTOL = 1e-12


def assert_same_wherever(a, b) -> None:
    """``a`` equals ``b`` to ``WHEREVER_RTOL`` of the largest magnitude of ``b`` (a few ulps
    of each sum, which near-zero entries share with the largest ones)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    assert a.shape == b.shape
    scale = max(float(np.abs(b).max(initial=0.0)), np.finfo(float).tiny)
    np.testing.assert_allclose(a, b, rtol=0, atol=WHEREVER_RTOL * scale)


def rigid_coordinates(rm) -> np.ndarray:
    """Mask (n_q,) of model D's rigid-body coordinates (labels ``INST:rigid:k``)."""
    return np.array([":rigid:" in label for label in rm.labels])


def roundoff(rm, name: str) -> np.ndarray:
    """Entrywise rounding bound (n_q, n_q) on model D's ``name`` matrix against the symbolic
    model's: each may differ from the exact Σ_j E_jᵀ Z_jᵀ X_j Z_j E_j by γ_N R, so their
    difference by 2 γ_N R (Higham's worst case, γ_N = Nε / (1 − Nε)).

    R = Σ_j |E_j|ᵀ|Z_j|ᵀ|X_j||Z_j||E_j| is the sum of the magnitudes of the products, and N
    the length of the longest chain of sums one entry goes through: 2 n_fe + m + 6 (X Z, Zᵀ
    (X Z) and E: the rows and columns of the largest basis Z) plus n_q and the instances
    (Σ_j). For K, R is ~1e7 ‖K‖: a smooth mode's strain energy is a cancellation of FE
    entries ~EI/h³, and 30 m lever arms; so K Φ_r = 0 exactly, yet model D's rigid rows are
    ~1e-11 ‖K‖. The symbolic model forms the same products from the same invariants; its
    mass entries are sums over bodies of products u_iᵀ M_j u_k in other groupings, bounded
    by Cauchy–Schwarz in each PSD M_j by √(R_ii R_kk), which is added to R for M.

    An earlier bound, √N ε R (rounding errors adding up as a random walk), is not a bound:
    the errors of these structured sums are correlated, and the tree models of
    tests/symbolic/test_structure.py measured 24 εR on M with N = 61 (3.1 × √N ε R); K
    stays at ≤ 0.13 εR. 2 γ_N R holds whatever the order of the sums (BLAS, threads).
    """
    from cmsgen.model.components import build_components, instance_models

    # the synthesis keeps no FE matrix (cmsgen.synthesis.stream): rebuild them
    models = instance_models(rm.structure, build_components(rm.structure))[0]
    out = np.zeros((rm.n_dof, rm.n_dof))
    chain = 0
    for inst, b in rm.blocks.items():
        z, e = np.abs(b.basis), np.abs(rm.expansion[inst])
        out += e.T @ (z.T @ (abs(getattr(models[inst], name)) @ z)) @ e
        chain = max(chain, 2 * b.basis.shape[0] + b.basis.shape[1])
    if name == "mass":
        d = np.sqrt(np.diag(out))
        out += np.outer(d, d)
    n = chain + rm.n_dof + len(rm.blocks)
    return 2.0 * n * EPS / (1.0 - n * EPS) * out


def clean_rigid(rm) -> tuple[np.ndarray, np.ndarray]:
    """Model D's K with its rigid-coordinate rows zeroed, after checking they are round-off,
    and the rounding bound on it (zero there too: both models then carry exact zeros).

    K Φ_r = 0 in exact arithmetic; model D forms Φ_rᵀ K Φ_r numerically (≈ 1e-11 ‖K‖ with
    30 m lever arms), the symbolic model carries exact zeros."""
    k, dk = rm.stiffness.copy(), roundoff(rm, "stiffness")
    rigid = rigid_coordinates(rm)
    assert np.all(np.abs(k[rigid]) <= dk[rigid])
    for a in (k, dk):
        a[rigid] = 0.0
        a[:, rigid] = 0.0
    return k, dk


def assert_same_matrix(sym: np.ndarray, d: np.ndarray, bound: np.ndarray) -> None:
    """The real check: the two models' matrices agree entrywise within their round-off."""
    diff = np.abs(sym - d)
    assert np.all(diff <= bound), float(np.max(diff - bound))


def eigenvalue_bounds(k: np.ndarray, m: np.ndarray, dk: np.ndarray, dm: np.ndarray
                      ) -> tuple[np.ndarray, np.ndarray]:
    """Eigenvalues λ of (k, m) and bounds on |λ − λ'| for any pencil (k', m') with
    |k − k'| ≤ dk and |m − m'| ≤ dm entrywise, both solved by a Cholesky-based solver.

    Two errors bound |Δλ_i|, each counted for both solves:
    - the matrices' disagreement: to first order Δλ_i = x_iᵀ(ΔK − λ_i ΔM)x_i with x_i
      M-normalised, so |Δλ_i| ≤ |x_i|ᵀ(dk + |λ_i| dm)|x_i|; inside a cluster (the panels'
      near-double modes) the eigenvectors mix and the cluster's eigenvalues move by the
      eigenvalues of X_cᵀ(ΔK − λΔM)X_c, so the bound is ‖|X_c|ᵀ(dk + |λ_i| dm)|X_c|‖₂ over
      the eigenvalues within 1e-3 of λ_i;
    - the Cholesky-based solver: |Δλ| ≈ ε‖K‖₂‖M⁻¹‖₂ (Golub & Van Loan §8.7.2); cond(M) is
      ≈ 5e11 on the two-panel model and 8e11 on the four-panel one, so this term alone
      allows ~1e-3 on their lowest flexible modes, ~1e-12 on the highest.
    The bounds run from ~1e-11 (relative; imported frame) to 4e-3 (four-panel model's
    first flexible mode); the measured differences are below 1 % of them.
    """
    b, x = sla.eigh(k, m)
    solver = EPS * np.linalg.norm(k, 2) / np.linalg.eigvalsh(m).min()
    ax = np.abs(x)
    p, q = ax.T @ dk @ ax, ax.T @ dm @ ax
    bound = np.empty_like(b)
    for i, lam in enumerate(b):
        c = np.flatnonzero(np.abs(b - lam) <= 1e-3 * abs(lam))
        bound[i] = 2 * (np.linalg.norm(p[np.ix_(c, c)] + abs(lam) * q[np.ix_(c, c)], 2)
                        + solver)
    return b, bound


def assert_same_eigenvalues(k1, m1, k2, m2, dk: np.ndarray, dm: np.ndarray) -> None:
    """Eigenvalues of (k1, m1) against (k2, m2) within :func:`eigenvalue_bounds`, given
    |k1 − k2| ≤ dk and |m1 − m2| ≤ dm; the same count of rigid-body (zero) eigenvalues."""
    a = sla.eigh(k1, m1, eigvals_only=True)
    b, bound = eigenvalue_bounds(k2, m2, dk, dm)
    top = np.abs(b).max()
    rigid = np.abs(b) < 1e-9 * top
    assert np.count_nonzero(np.abs(a) < 1e-9 * top) == np.count_nonzero(rigid)
    excess = np.abs(a - b)[~rigid] / bound[~rigid]
    assert np.all(excess <= 1.0), float(excess.max())


def _cluster_max(values: np.ndarray, lam: np.ndarray) -> np.ndarray:
    """Largest of ``values`` over the eigenvalues within 1e-3 of each λ (their vectors mix)."""
    near = np.abs(lam[:, None] - lam[None, :]) <= 1e-3 * np.abs(lam)[:, None]
    return np.where(near, values[None, :], 0.0).max(axis=1)


def state_matrix_bounds(a: np.ndarray, m: np.ndarray, k: np.ndarray
                        ) -> tuple[np.ndarray, np.ndarray]:
    """Oscillatory eigenvalues λ of the state matrix ``a`` (imaginary part > 0, ascending) of
    the pencil (k, m), and a bound on |Δλ|/|λ| for each: on ω relative and on ζ absolute.

    Two errors:
    - forming A = [[0, I], [−M⁻¹K, −M⁻¹D]] solves with M: backward stable, so the computed
      M⁻¹K is exact for M + ΔM with ‖ΔM‖ ≲ √n ε ‖M‖ (random-walk accumulation, as in
      :func:`roundoff`); to first order ω² moves by ω² x_iᵀΔM x_i, ≤ ω² ‖x_i‖²‖ΔM‖ with x_i
      M-normalised (largest over a cluster), and λ by half that relatively. ‖x_i‖² reaches
      ‖M⁻¹‖ on the highest modes: with cond(M) ≈ 8e11 this is what makes the
      non-symmetric route lose digits there (measured 2.2e-8 at 1,249 Hz);
    - the eigensolver of A (balanced, as LAPACK's dgeev): |Δλ_i| ≈ ε‖Â‖_F / s_i with s_i
      = |y_iᴴx_i| / (‖y_i‖‖x_i‖) the reciprocal condition number of λ_i (LAPACK Users'
      Guide §4.8).
    """
    n = m.shape[0]
    lam_k, x = sla.eigh(k, m)
    flex = lam_k > 1e-9 * lam_k.max()
    x2 = _cluster_max(np.sum(x**2, axis=0), lam_k)[flex]
    formation = 0.5 * np.sqrt(n) * EPS * np.linalg.norm(m, 2) * x2
    ab, _ = sla.matrix_balance(a)
    lam, yl, xr = sla.eig(ab, left=True, right=True)
    s = np.abs(np.sum(yl.conj() * xr, axis=0)) / (np.linalg.norm(yl, axis=0)
                                                   * np.linalg.norm(xr, axis=0))
    osc = lam.imag > 1e-9 * np.abs(lam).max()
    order = np.argsort(lam.imag[osc])
    lam, s = lam[osc][order], s[osc][order]
    assert lam.size == formation.size, (lam.size, formation.size)
    return lam, formation + EPS * np.linalg.norm(ab, "fro") / (s * np.abs(lam))


def shift_invert_bound(k, m, lam: np.ndarray, sigma: float, tol: float) -> np.ndarray:
    """Bound (n,) on |λ − λ'| between two shift-invert Lanczos solves of (k, m) about σ whose
    factorisations of K − σM differ (CHOLMOD's L Lᵀ against SuperLU's LU), each to ``tol``.

    Two errors, counted for both solves:
    - the factorisation: each solve is exact for K − σM + ΔA with |ΔA| ≤ γ₃ₙ |L̂||Û|
      (Higham, Accuracy and Stability, Thm 9.4; 10.4 for Cholesky), so ‖ΔA‖₂ ≲ 3n ε ‖K − σM‖₂
      when the factors do not grow (Cholesky; LU of a definite matrix), which moves λ by
      |x_iᵀ ΔA x_i| ≤ ‖ΔA‖₂ ‖M⁻¹‖₂ (x_i M-normalised). The worst case is needed: SuperLU's
      row-pivoted LU was measured 28 × 10 ε ‖A‖‖M⁻¹‖ off on the bundled beam (246 DOFs);
    - ARPACK stops when the residual of ν = 1/(λ − σ) is below ``tol`` |ν|, so
      |Δλ| = |Δν| / ν² ≤ tol |λ − σ|.
    """
    kd = k.toarray() if hasattr(k, "toarray") else np.asarray(k)
    md = m.toarray() if hasattr(m, "toarray") else np.asarray(m)
    a_norm = np.linalg.norm(kd - sigma * md, 2)
    m_inv = 1.0 / np.linalg.eigvalsh(md).min()
    gamma = 3 * kd.shape[0] * EPS
    return 2.0 * (gamma * a_norm * m_inv + tol * np.abs(np.asarray(lam) - sigma))
