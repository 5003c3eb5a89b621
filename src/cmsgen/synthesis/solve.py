"""Every eigenpair of the low-order model: ``K x = ω² M x``, dense symmetric-definite.

    K X = M X Λ,   Xᵀ M X = I,   f_k = √λ_k / 2π            (n_q, n_q)

The solve sees the Jacobi-scaled problem ``(D K D) y = λ (D M D) y``, ``D = diag(M)^(-1/2)``,
``x = D y``: the generalised coordinates q keep their physical meaning (the scaling lives
inside the solve only), while the mass matrix the Cholesky reduction of LAPACK ``eigh`` factorises
has unit diagonal (``cond_mass_scaled`` ≤ ``cond_mass``, both 2-norm condition numbers).
``eigh`` resolves λ_i to ε λ_max/λ_i; on an ill-conditioned pencil the pairs below
√(λ_max λ_1) are solved again shift-inverted (:func:`cmsgen.analysis.dense_eigen.shift_inverted`).
Rigid-body modes (|λ| ≤ δ, :mod:`cmsgen.analysis.zero_modes`) are reported at 0 Hz; an eigenvalue
below −δ raises :class:`cmsgen.errors.IndefiniteError`.

The physical mode shapes of any instance follow from X through
:func:`cmsgen.synthesis.dofmap.physical_shapes`.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from cmsgen.analysis.condensed_eigen import condensed_eigh, massless_tol, singular_mass
from cmsgen.analysis.dense_eigen import shift_inverted
from cmsgen.analysis.zero_modes import RIGID_HZ, classify_modes, frequencies_hz, roundoff
from cmsgen.errors import IndefiniteError, ModelError, NumericalWarning, SolverError, file_prefix
from cmsgen.runtime.threads import small_dense
from cmsgen.synthesis.dofmap import physical_shapes
from cmsgen.synthesis.reduced import ReducedModel

__all__ = ["ReducedEigen", "deflated_eigh", "eigen_roundoff", "reduced_eigen", "scaled_eigh",
           "warn_ill_conditioned"]


@dataclass(frozen=True, eq=False)
class ReducedEigen:
    """Eigen-solution of the low-order model.

    Attributes
    ----------
    eigenvalues : ndarray (n_q,)
        λ = ω², ascending.
    vectors : ndarray (n_q, n_q)
        Modal eigenvectors, mass-normalised (Xᵀ M X = I).
    roundoff : ndarray (n_q,)
        What each eigenvalue may be in floating point (:func:`eigen_roundoff`): the rigid-body
        modes are those within it (or the cut-off).
    cond_mass, cond_mass_scaled : float
        2-norm condition numbers of M as assembled and of D M D as the solver sees it.
    rigid_hz : float
        Rigid-body cut-off (Hz).
    """

    model: ReducedModel
    eigenvalues: np.ndarray
    vectors: np.ndarray
    roundoff: np.ndarray
    cond_mass: float = float("nan")
    cond_mass_scaled: float = float("nan")
    rigid_hz: float = RIGID_HZ

    @property
    def frequencies_hz(self) -> np.ndarray:
        """Natural frequencies (Hz); rigid-body modes 0."""
        return frequencies_hz(self.eigenvalues, self.rigid_hz, self.roundoff)

    def shapes(self, instance: str, modes: slice | np.ndarray | None = None) -> np.ndarray:
        """Physical mode shapes (6n_j, k) of ``instance`` (own frame)."""
        x = self.vectors if modes is None else self.vectors[:, modes]
        return physical_shapes(self.model, instance, x)

    def stacked_shapes(self, modes: slice | np.ndarray | None = None) -> np.ndarray:
        """Physical mode shapes of all instances stacked, root first (Σ 6n_j, k)."""
        return np.vstack([self.shapes(i, modes) for i in self.model.structure.instances])


def _jacobi(mass: np.ndarray, what: str) -> np.ndarray:
    """D = diag(M)^(-1/2) (n,), after checking every diagonal entry of M is positive."""
    d = np.diag(mass)
    if not np.all(d > 0):
        raise SolverError(f"{what} eigenproblem: the mass matrix has a diagonal entry <= 0 "
                          "(not positive definite)")
    return 1.0 / np.sqrt(d)


def _scaled_solve(stiffness: np.ndarray, mass: np.ndarray, s: np.ndarray, what: str
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """λ, X = D Y and D M D of ``(D K D) y = λ (D M D) y``, D = diag(s)."""
    ms = s[:, None] * mass * s[None, :]
    ks = s[:, None] * stiffness * s[None, :]
    try:
        lam, y = sla.eigh(ks, ms)
    except np.linalg.LinAlgError as exc:
        raise SolverError(f"{what} eigenproblem failed (mass matrix not positive definite: "
                          f"dependent component modes?): {exc}") from None
    # eigh resolves λ_i to ε λ_max/λ_i: the pairs below √(λ_max λ_1) again, shift-inverted
    # (λ_max ≥ max of diag(D K D), diag(D M D) = 1); where that solve fails, eigh's are kept
    try:
        inv, y_inv = shift_inverted(ks, ms, lam, lam.size,
                                    float(np.max(np.diag(ks), initial=0.0)), y)
    except (np.linalg.LinAlgError, ModelError, SolverError):
        y_inv = None
    if y_inv is not None:
        lam, y = inv, y_inv
    return lam, s[:, None] * y, ms


def scaled_eigh(stiffness: np.ndarray, mass: np.ndarray, what: str = "reduced"
                ) -> tuple[np.ndarray, np.ndarray, float, float]:
    """λ, X (Xᵀ M X = I), cond(M), cond(D M D) of a dense ``K x = λ M x`` (module docstring).

    Examples
    --------
    >>> m = np.diag([1e6, 1.0]); k = np.diag([4e6, 9.0])
    >>> lam, x, c, cs = scaled_eigh(k, m)
    >>> lam.round(12).tolist(), round(c), cs
    ([4.0, 9.0], 1000000, 1.0)
    """
    lam, x, ms = _scaled_solve(stiffness, mass, _jacobi(mass, what), what)
    return lam, x, float(np.linalg.cond(mass)), float(np.linalg.cond(ms))


def deflated_eigh(stiffness: np.ndarray, mass: np.ndarray, what: str = "linearised"
                  ) -> tuple[np.ndarray, np.ndarray, float, float]:
    """:func:`scaled_eigh` with the coordinates r on which K is exactly zero (rows and columns:
    the rigid-body and free-joint coordinates) deflated:

        λ = 0 (n_r modes),   X_r = [L⁻ᵀ; 0]  (M_rr = L Lᵀ),
        K_ff y = λ S y,   S = M_ff − M_fr M_rr⁻¹ M_rf,   x = [−M_rr⁻¹ M_rf y; y]

    which are the modes of ``K x = λ M x`` (the rigid rows give M_rr ẍ_r + M_rf ẍ_f = 0), M-
    orthonormal. The zeros are exact and the flexible modes see the Schur complement S, not
    M_rr's conditioning: a spherical joint 1° from gimbal lock (cond D M D 1.8e10) keeps its
    three joint modes at 0 Hz and its flexible ones within 3.9e-9 of the global FE model
    (0.01° from it, cond 1.8e14: 3.6e-5), where the full pencil called a joint mode
    indefinite, or put one at 0.034 Hz. cond(M), cond(D M D) are of M as a whole. An M with
    massless directions (point masses without rotary inertia) is solved as model D's is: every
    finite pair, those directions condensed (:func:`~cmsgen.analysis.condensed_eigen.
    condensed_eigh`), cond = inf.

    Examples
    --------
    >>> k = np.diag([0.0, 4.0]); m = np.array([[2.0, 1.0], [1.0, 1.0]])
    >>> lam, x, _, _ = deflated_eigh(k, m)
    >>> lam.round(12).tolist(), bool(np.allclose(x.T @ m @ x, np.eye(2)))    # 4 / (1 - 1/2)
    ([0.0, 8.0], True)
    """
    r = ~(np.any(stiffness != 0.0, axis=0) | np.any(stiffness != 0.0, axis=1))
    if not r.any() or r.all():
        if singular_mass(mass):
            lam, vec = _condensed(stiffness, mass, what)
            return lam, vec, float("inf"), float("inf")
        return scaled_eigh(stiffness, mass, what)
    f = ~r
    s = _jacobi(mass[np.ix_(r, r)], what)
    m_rr, m_rf = mass[np.ix_(r, r)], mass[np.ix_(r, f)]
    try:
        low = np.linalg.cholesky(s[:, None] * m_rr * s[None, :])
    except np.linalg.LinAlgError as exc:
        raise SolverError(f"{what} eigenproblem failed (the rigid-body and joint coordinates' "
                          f"mass matrix is not positive definite: a joint locked?): {exc}"
                          ) from None
    coupling = s[:, None] * sla.cho_solve((low, True), s[:, None] * m_rf)     # M_rr⁻¹ M_rf
    schur = mass[np.ix_(f, f)] - m_rf.T @ coupling
    schur = 0.5 * (schur + schur.T)
    massless = singular_mass(schur)
    if massless:     # massless directions (point masses without rotary inertia): condensed
        lam_f, y = _condensed(stiffness[np.ix_(f, f)], schur, what)
    else:
        lam_f, y, _ = _scaled_solve(stiffness[np.ix_(f, f)], schur, _jacobi(schur, what), what)
    n_r = int(r.sum())
    n_c = n_r + lam_f.size
    vec = np.zeros((r.size, n_c))
    vec[np.ix_(r, np.arange(n_r))] = s[:, None] * sla.solve_triangular(
        low, np.eye(n_r), lower=True, trans="T")
    vec[np.ix_(r, np.arange(n_r, n_c))] = -coupling @ y
    vec[np.ix_(f, np.arange(n_r, n_c))] = y
    lam = np.concatenate([np.zeros(n_r), lam_f])
    if massless:
        return lam, vec, float("inf"), float("inf")
    d = _jacobi(mass, what)
    return (lam, vec, float(np.linalg.cond(mass)),
            float(np.linalg.cond(d[:, None] * mass * d[None, :])))


def _condensed(stiffness: np.ndarray, mass: np.ndarray, what: str
               ) -> tuple[np.ndarray, np.ndarray]:
    """Every finite pair of a pencil whose M has massless directions (condensed_eigh)."""
    try:
        return condensed_eigh(stiffness, mass, tol=massless_tol(mass.shape[0]))
    except (np.linalg.LinAlgError, ModelError) as exc:
        raise SolverError(f"{what} eigenproblem failed (mass matrix not positive "
                          f"semi-definite): {exc}") from None


#: Jacobi-scaled cond(M) of the low-order model above which ``reduced_eigen`` warns: its
#: eigenvalues may then carry relative errors up to ~cond ε ≥ 2e-3 (the bundled models, whose
#: frequencies agree with the global FE model to 1e-9, reach 3e10).
COND_WARN = 1e13


def warn_ill_conditioned(what: str, cond_scaled: float, cause: str) -> None:
    """The :class:`NumericalWarning` of a low-order model whose Jacobi-scaled cond(M) exceeds
    :data:`COND_WARN` (the callers' test): its eigenvalues may carry relative errors up to
    ~cond ε.

    Examples
    --------
    >>> import pytest
    >>> with pytest.warns(NumericalWarning, match="relative errors up to ~0.002"):
    ...     warn_ill_conditioned("M", 1e13, "a test")
    """
    warnings.warn(f"{what} is ill-conditioned (cond {cond_scaled:.2g} Jacobi-scaled, "
                  f"{cause}): its eigenvalues may carry relative errors up to "
                  f"~{cond_scaled * np.finfo(float).eps:.1g}; compare with --compare-fe",
                  NumericalWarning, stacklevel=3)


def eigen_roundoff(model: ReducedModel, vectors: np.ndarray, data: bool = True
                   ) -> np.ndarray:
    """η_k (k,): what the energy x_kᵀ K x_k of mass-normalised vectors (n_q, k) may be in
    floating point — the larger of the round-off of the product with K as assembled
    (:func:`~cmsgen.analysis.zero_modes.roundoff`) and that of forming K from the components,

        η_k = 10 ε |x_k|ᵀ (Σ_j |E_j|ᵀ |Z_j|ᵀ |K_j| |Z_j| |E_j|) |x_k|,

    which grows with ‖K_j‖ of the FE models: a stiff or fine component's rigid-body rows
    carry round-off far above ε ‖K‖ of the low-order model; and at least the largest λ_d of
    the components (:attr:`~cmsgen.synthesis.blocks.InstanceBlocks.zero_bound`), to which an
    imported component's own digits resolve its zero-energy modes (``data``; without it the
    round-off alone, what an exactly null vector's energy may be).

    Examples
    --------
    >>> from cmsgen.model.loader import load_structure
    >>> from cmsgen.synthesis.reduced import synthesise
    >>> from pathlib import Path
    >>> rm = synthesise(load_structure(Path(__file__).parents[3] / "models"
    ...                                / "platform_with_panels.toml"))
    >>> x = reduced_eigen(rm).vectors
    >>> bool(np.all(eigen_roundoff(rm, x) >= roundoff(rm.stiffness, x)))
    True
    """
    s = np.zeros_like(model.stiffness)
    for inst, b in model.blocks.items():
        if b.stiffness_abs is not None:
            e = np.abs(model.expansion[inst])
            s += e.T @ b.stiffness_abs @ e
    zero = max((b.zero_bound for b in model.blocks.values()), default=0.0) if data else 0.0
    return np.maximum(np.maximum(roundoff(model.stiffness, vectors), roundoff(s, vectors)),
                      zero)


@small_dense()
def reduced_eigen(model: ReducedModel, rigid_hz: float = RIGID_HZ) -> ReducedEigen:
    """All eigenpairs of the low-order model (Jacobi-scaled LAPACK ``eigh``, module docstring).

    Raises :class:`cmsgen.errors.IndefiniteError` (naming the generalised coordinate with the
    most negative energy x_j (K x)_j of the lowest mode) when K is not positive semi-definite.

    Examples
    --------
    >>> from cmsgen.model.loader import load_structure
    >>> from cmsgen.synthesis.reduced import synthesise
    >>> from pathlib import Path
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "platform_with_panels.toml")
    >>> e = reduced_eigen(synthesise(s))
    >>> int(np.sum(e.frequencies_hz == 0.0)), e.vectors.shape, e.cond_mass > e.cond_mass_scaled
    (6, (84, 84), True)
    """
    if singular_mass(model.mass):
        try:    # massless coordinates (e.g. given components' massless boundary) condensed
            lam, vec = condensed_eigh(model.stiffness, model.mass,
                                      tol=massless_tol(model.n_dof))
        except (np.linalg.LinAlgError, ModelError) as exc:
            raise SolverError(f"reduced eigenproblem failed (mass matrix not positive "
                              f"definite: dependent component modes?): {exc}") from None
        cond = cond_s = float("inf")
    else:
        lam, vec, cond, cond_s = scaled_eigh(model.stiffness, model.mass)
        if cond_s > COND_WARN:
            warn_ill_conditioned(f"{file_prefix(model.structure.path)}"
                                 "the low-order mass matrix", cond_s,
                                 "e.g. a payload far heavier than the structure")
    try:
        lam, vec, _, bound = classify_modes(lam, vec, model.stiffness, model.mass, rigid_hz,
                                            lambda v: eigen_roundoff(model, v))
    except IndefiniteError as exc:
        x = exc.vector
        j = int(np.argmin(x * (model.stiffness @ x)))
        raise IndefiniteError(f"low-order model: {exc.message}",
                              location=f"generalised coordinate {model.labels[j]}",
                              vector=x) from None
    return ReducedEigen(model, lam, vec, bound, cond, cond_s, rigid_hz)
