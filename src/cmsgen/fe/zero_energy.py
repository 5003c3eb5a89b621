"""How far an FE model resolves its zero-energy modes: the rigid-body modes Φ_r of its node
coordinates (:func:`cmsgen.fe.rigid.rigid_body_modes`, about their centroid) against K and M.

- :func:`rigid_residuals`: ``‖K φ_j‖₂ / (‖K‖₁ ‖φ_j‖₂)``, round-off for a free model with the
  right DOF order and coordinates, O(1e-2 … 1) for permuted rows or swapped DOFs;
- :func:`rigid_ritz_hz`: the Rayleigh–Ritz frequency of their subspace farthest from 0;
- :func:`zero_threshold`: δ = max((2π f_c)², η), η the round-off of their energy;
- :func:`data_precision`: u guessed from the stored values (float32, or few decimal digits),
  for formats whose reader does not know the digits it read;
- :func:`data_zero_bound`: λ_d, what the data's own digits (``FEModel.precision``: a text
  file's written digits, :mod:`cmsgen.fe.io.digits`; 2⁻⁵³ for a generated model) resolve as
  zero (from the Rayleigh–Ritz pairs on Φ_r whose residual those digits explain).

Precision is a property of the file, not of the values: a full-precision K of round numbers
(E = 70e9 on a 2 m beam: 2.1e8, 6.804e6, written with 17 digits) read as 5-digit text took a
100 N/m spring to ground (0.68 Hz) for a rigid-body mode.

``cmsgen check`` (:mod:`cmsgen.fe.checks`) counts eigenvalues within max(δ, λ_d) as zero, and
so does every eigen-analysis of a model built from ``fe`` (the global FE model and model D).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp

from cmsgen.analysis.zero_modes import RIGID_HZ, rigid_eigenvalue, roundoff
from cmsgen.fe.model import FEModel
from cmsgen.fe.rigid import rigid_body_modes

__all__ = ["COMPUTED", "DOUBLE", "RIGID_TOL", "SINGLE", "binary_precision", "data_precision",
           "data_zero_bound", "rigid_residuals", "rigid_ritz", "rigid_ritz_hz", "zero_bound",
           "zero_threshold"]

#: Unit round-offs of double and single precision (2⁻⁵³, 2⁻²⁴).
DOUBLE, SINGLE = 2.0 ** -53, 2.0 ** -24

#: Largest rigid-body residual ‖K y‖ / (‖K‖₁ ‖y‖) of data stored in double precision that
#: counts as the computation's own error (a Nastran superelement written in full digits:
#: 1.5e-12); a real soft spring to ground is above it (50 N/m on a beam of ‖K‖₁ 6.7e8:
#: 7.5e-8, which the single-precision floor this replaced called rounding).
COMPUTED = 1e-10


def rigid_residuals(k: sp.csr_matrix, phi: np.ndarray) -> np.ndarray:
    """``‖K φ_j‖₂ / (‖K‖₁ ‖φ_j‖₂)`` (k,) of vectors φ (N, k): 0 for a zero vector or K.

    Examples
    --------
    >>> k = sp.csr_matrix(np.array([[1.0, -1.0], [-1.0, 1.0]]))
    >>> rigid_residuals(k, np.array([[1.0, 1.0], [1.0, -1.0]])).round(6).tolist()
    [0.0, 1.0]
    """
    knorm = float(np.asarray(abs(k).sum(axis=0)).max(initial=0.0))
    pnorm = np.linalg.norm(phi, axis=0)
    if knorm == 0.0:
        return np.zeros(phi.shape[1])
    res = np.linalg.norm(k @ phi, axis=0)
    return np.where(pnorm > 0, res / (knorm * np.where(pnorm > 0, pnorm, 1.0)), 0.0)


def zero_threshold(k: sp.spmatrix, m: sp.spmatrix, phi: np.ndarray,
                   rigid_hz: float = RIGID_HZ) -> float:
    """δ = max((2π f_c)², max_j 10 ε |φ_j|ᵀ|K||φ_j| / φ_jᵀ M φ_j) for rigid-body modes φ (N, 6).

    Examples
    --------
    >>> k = sp.csr_matrix(np.array([[1.0, -1.0], [-1.0, 1.0]]))
    >>> zero_threshold(k, sp.identity(2), np.ones((2, 1))) == (2 * np.pi * 1e-3) ** 2
    True
    """
    lam_c = rigid_eigenvalue(rigid_hz)
    mm = np.einsum("ij,ij->j", phi, m @ phi)
    ok = mm > 0
    if not ok.any():
        return lam_c
    eta = roundoff(k, phi[:, ok]) / mm[ok]      # η of the mass-normalised modes
    return max(lam_c, float(eta.max()))


def rigid_ritz(k: sp.csr_matrix, m: sp.csr_matrix, phi: np.ndarray
               ) -> tuple[np.ndarray, np.ndarray] | None:
    """θ (r,), Y = Φ C (N, r): the Rayleigh–Ritz pairs of (K, M) on the span of ``phi``
    (None if M is singular on it).

    Examples
    --------
    >>> k = sp.csr_matrix(np.diag([0.0, 4.0])); m = sp.identity(2, format="csr")
    >>> rigid_ritz(k, m, np.eye(2))[0].tolist()
    [0.0, 4.0]
    """
    mr, kr = phi.T @ (m @ phi), phi.T @ (k @ phi)
    try:
        theta, c = sla.eigh(0.5 * (kr + kr.T), 0.5 * (mr + mr.T))
    except (np.linalg.LinAlgError, ValueError):
        return None
    return theta, phi @ c


def rigid_ritz_hz(k: sp.csr_matrix, m: sp.csr_matrix, phi: np.ndarray) -> float:
    """Rayleigh–Ritz frequency (Hz) of the subspace of ``phi`` farthest from 0 (negative for a
    negative eigenvalue; nan if M-singular)."""
    ritz = rigid_ritz(k, m, phi)
    if ritz is None:
        return float("nan")
    lam = ritz[0]
    top = float(lam[np.argmax(np.abs(lam))])
    return float(np.sign(top) * np.sqrt(abs(top)) / (2.0 * np.pi))


#: Rigid-body residual ‖K Φ_r‖ / (‖K‖₁ ‖Φ_r‖) above which ``cmsgen check`` reports a free
#: model's DOF order or node coordinates as wrong (:func:`cmsgen.fe.checks.check_fe`).
RIGID_TOL = 1e-6


def binary_precision(values: np.ndarray) -> float:
    """2⁻²⁴ when every nonzero finite value is a float32 and one at least is not a short
    decimal (data once stored in single precision, whatever digits they were written with
    later; :func:`_short_decimal`), else 2⁻⁵³.

    Examples
    --------
    >>> binary_precision(np.float32([0.1, 2.0 / 3.0]).astype(float)) == SINGLE
    True
    >>> binary_precision(np.array([0.1, 2.1e8])) == DOUBLE
    True
    >>> binary_precision(np.array([2.1e8, 6.804e6, 42000.0])) == DOUBLE   # round doubles
    True
    """
    v = np.asarray(values, dtype=float)
    v = v[(v != 0.0) & np.isfinite(v)]
    with np.errstate(over="ignore"):          # above 3.4e38: inf, not a float32
        single = bool(v.size) and np.array_equal(v.astype(np.float32).astype(float), v)
    return SINGLE if single and np.any(~_short_decimal(v)) else DOUBLE


def _short_decimal(v: np.ndarray) -> np.ndarray:
    """Whether each nonzero finite value is a decimal of at most 9 significant digits (to
    1e-12): round engineering values (2.1e8, 6.804e6, 42000) are float32 numbers too, so
    only a value that is not short (0.1 stored in single precision: 0.10000000149011612)
    shows data once stored as float32."""
    e = np.floor(np.log10(np.abs(v)))
    scale = 10.0 ** (8.0 - e)
    return np.abs(np.round(v * scale) / scale - v) <= 1e-12 * np.abs(v)


def data_precision(values: np.ndarray) -> float:
    """u: the relative rounding of stored ``values`` — 2⁻²⁴ when every one is a float32 (a
    single-precision OP4), else 0.5·10^(1−d) for the fewest significant decimal digits d ≤ 12
    that write every one (a text file of d digits), else 2⁻⁵³ (double precision: beyond 12
    digits the test, made in floating point, cannot tell a digit from round-off).

    Examples
    --------
    >>> data_precision(np.array([0.1, 2.0 / 3.0]))                  # full double precision
    1.1102230246251565e-16
    >>> data_precision(np.array([1.234567e3, -2.5e-7]))             # written with 7 digits
    5e-07
    >>> float(data_precision(np.float32([0.1, 2.0 / 3.0]).astype(float)))  # stored as float32
    5.960464477539063e-08
    """
    v = np.asarray(values, dtype=float)
    v = v[(v != 0.0) & np.isfinite(v)]
    if not v.size:
        return DOUBLE
    if binary_precision(v) == SINGLE:
        return SINGLE
    e = np.floor(np.log10(np.abs(v)))

    def written_with(d: int) -> bool:
        scaled = v / 10.0 ** (e - d + 1)
        return bool(np.all(np.abs(scaled - np.round(scaled)) <= 8 * DOUBLE * np.abs(scaled)))

    low, high = 1, 13                  # written_with is monotone in d: bisect the fewest
    if not written_with(high - 1):
        return DOUBLE
    while low < high - 1:
        mid = (low + high) // 2
        if written_with(mid):
            high = mid
        else:
            low = mid
    d = low if written_with(low) else high
    return 0.5 * 10.0 ** (1 - d)


def data_zero_bound(fe: FEModel) -> float:
    """λ_d = 4 max |θ_i| — the eigenvalue magnitude to which ``fe``'s own data resolve its
    zero-energy modes: θ_i, y_i the Rayleigh–Ritz pairs of (K, M) on the rigid-body modes Φ_r
    of its coordinates, over those whose residual ‖K y_i‖ / (‖K‖₁ ‖y_i‖) is at most
    max(1e-10, 2u), u = ``fe.precision`` (the digits K was read with): rigid motions whose
    energy the data's digits (or a double computation's own error, up to :data:`COMPUTED`)
    explain.

    A file's limited digits (a single-precision OP4, DMIG in small fields, a Matrix Market
    file of 7 digits) perturb K's null space: a 462-DOF frame stored in single precision
    (residual 3.4e-9) has its rigid-body eigenvalues at ±0.09 rad²/s², far above the
    round-off bound of a double solve, yet the modes are rigid; so has a Nastran
    superelement written in full digits (residual 1.5e-12). Every eigen-analysis counts
    eigenvalues within λ_d as zero, as ``cmsgen check`` does. A soft spring to ground is no
    rounding: its Ritz vector's residual (9e-7 for a 0.83 Hz spring on that frame) is far
    above, and its mode stays flexible.

    Examples
    --------
    >>> from cmsgen.fe.frame import assemble_frame
    >>> from cmsgen.fe.material import Material
    >>> from cmsgen.fe.section import circular_tube
    >>> xyz = np.array([[0.0, 0, 0], [1, 0, 0], [1, 1, 0]])
    >>> fe = assemble_frame(xyz, np.arange(1, 4), np.array([[0, 1], [1, 2]]),
    ...                     Material(E=7e10, rho=2700.0), circular_tube(0.05, 0.002))
    >>> bool(data_zero_bound(fe) < rigid_eigenvalue(RIGID_HZ))     # below the 1e-3 Hz cut-off
    True
    """
    act = fe.active_dofs
    origin = fe.coords.mean(axis=0) if fe.n_nodes else np.zeros(3)
    return zero_bound(fe.stiffness[act][:, act].tocsr(), fe.mass[act][:, act].tocsr(),
                      rigid_body_modes(fe.coords, origin)[act], fe.precision)


def zero_bound(k: sp.csr_matrix, m: sp.csr_matrix, phi: np.ndarray,
               precision: float = DOUBLE) -> float:
    """:func:`data_zero_bound` of K, M (N, N) on their active DOFs and the rigid-body modes
    ``phi`` (N, 6) of their coordinates, K stored to a relative ``precision`` u.

    Examples
    --------
    >>> k = sp.csr_matrix(np.array([[1.0, -1.0], [-1.0, 1.0]]) * (1 + 1e-9 * np.eye(2)))
    >>> f"{zero_bound(k, sp.identity(2, format='csr'), np.ones((2, 1)), 5e-7):.3g}"  # 4 θ
    '4e-09'
    """
    phi = phi[:, np.linalg.norm(phi, axis=0) > 0]
    ritz = rigid_ritz(k, m, phi) if phi.size else None
    if ritz is None:                    # no rigid motion, or massless ones: no bound
        return 0.0
    theta, y = ritz
    res = rigid_residuals(k, y)
    tol = COMPUTED
    if np.any(res > tol):               # the stored digits matter only above that
        tol = max(tol, 2.0 * precision)
    return 4.0 * float(np.abs(theta[res <= tol]).max(initial=0.0))
