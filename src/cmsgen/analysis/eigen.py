"""Generalised symmetric eigen-solutions with a Sturm-sequence proof of completeness.

Solves ``K φ = λ M φ``, ``λ = ω² = (2π f)²``, for the ``n`` lowest eigenpairs of sparse symmetric
``K`` (positive semi-definite: rigid-body modes allowed) and ``M`` (positive definite):

- shift-invert Lanczos (:mod:`cmsgen.analysis.lanczos`) about a shift σ < 0, so that a
  singular ``K`` (free structure, free joint axes) is factorised safely, once for every run;
- a few more pairs than asked are computed so the check shift can sit in a gap of the spectrum,
  then a Sturm count (:func:`cmsgen.analysis.sturm.sturm_count`) at that shift proves that no
  eigenvalue below it was missed; missed pairs (ARPACK drops copies of a many-fold root) are
  sought by a Lanczos run deflated of the pairs found, with the same factorisation;
- small problems (≤ ``dense_limit`` DOFs) use dense LAPACK ``eigh`` (and the same count).
Eigenvectors are mass-normalised: ``Φᵀ M Φ = I``.

Zero and negative eigenvalues are classified by :mod:`cmsgen.analysis.zero_modes`.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from cmsgen.analysis.dense_eigen import MASS_HINT, dense_pairs, shift_inverted
from cmsgen.analysis.lanczos import lanczos, lowest_pair, merged, shift_solver
from cmsgen.analysis.sturm import count_resolution, sturm_count, sturm_method
from cmsgen.analysis.zero_modes import (
    RIGID_HZ,
    frequencies_hz,
    indefinite_error,
    resolve_zeros,
    rigid_eigenvalue,
    roundoff,
)
from cmsgen.errors import ModelError, SolverError
from cmsgen.modes.definite import refuse_indefinite_mass
from cmsgen.runtime.progress import stage
from cmsgen.validation import check_square

__all__ = ["DENSE_LIMIT", "DENSE_MAX", "EXTRA_PAIRS", "LANCZOS_SHARE", "EigenResult",
           "SturmCheck", "eigensolve", "mode_capacity"]

#: Relative eigenvalue gap needed to place the Sturm check shift between two eigenvalues.
_GAP = 1e-6

#: Problems of at most this order are solved with dense LAPACK (``eigensolve``'s default);
#: above it, shift-invert Lanczos, for at most N // ``LANCZOS_SHARE`` pairs (extra included).
DENSE_LIMIT = 1500

#: Lanczos is asked for at most N // LANCZOS_SHARE pairs: a larger share of the spectrum is
#: solved dense (ARPACK failed with "no shifts could be applied" at N − 2 of 3,460).
LANCZOS_SHARE = 3

#: The largest order solved dense when Lanczos cannot take the share asked (K, M and the
#: eigenvectors dense: 1.5 GB at 8,000); above, such a request is refused.
DENSE_MAX = 8000

#: Pairs computed past the ones asked, so that the Sturm check shift can sit in a gap.
EXTRA_PAIRS = 6

#: Deflated Lanczos runs after the first, for a gap or for pairs the Sturm count says missed.
_ATTEMPTS = 8


@dataclass(frozen=True)
class SturmCheck:
    """Result of the completeness check: ``count`` eigenvalues below ``sigma``, ``expected``
    of them computed; ``ok`` when equal. ``negative`` eigenvalues lie below ``-zero_bound``
    (always 0 in a returned result: :func:`eigensolve` raises on them). ``method`` names the
    factorisation that counted (:func:`cmsgen.analysis.sturm.sturm_method`)."""

    sigma: float
    count: int
    expected: int
    negative: int = 0
    zero_bound: float = 0.0
    method: str = ""

    @property
    def ok(self) -> bool:
        """True when no eigenvalue below ``sigma`` was missed."""
        return self.count == self.expected

    @property
    def sigma_hz(self) -> float:
        """The check shift as a frequency (Hz)."""
        return float(np.sqrt(max(self.sigma, 0.0)) / (2 * np.pi))


@dataclass(frozen=True)
class EigenResult:
    """Lowest eigenpairs of ``K φ = λ M φ``.

    Attributes
    ----------
    eigenvalues : (n,) ascending λ = ω² (rad²/s²)
    vectors : (N, n) mass-normalised eigenvectors
    sturm : SturmCheck
    timing_s : dict of wall times of the stages
    """

    eigenvalues: np.ndarray
    vectors: np.ndarray
    sturm: SturmCheck
    timing_s: dict[str, float]
    rigid_hz: float = RIGID_HZ
    roundoff: np.ndarray | None = None

    @property
    def frequencies_hz(self) -> np.ndarray:
        """Natural frequencies f = √λ / 2π (Hz); rigid-body modes (|λ| ≤ δ) are 0."""
        return frequencies_hz(self.eigenvalues, self.rigid_hz, self.roundoff)

    def n_rigid(self) -> int:
        """Number of rigid-body (zero-energy) modes, |λ| ≤ δ (module docstring)."""
        return int(np.sum(self.frequencies_hz == 0.0))


def _diagonal_ratio(k: sp.spmatrix, m: sp.spmatrix) -> float:
    """max_i K_ii / M_ii over the DOFs with mass: a lower bound of λ_max."""
    dk, dm = k.diagonal(), m.diagonal()
    ok = dm > 0
    return float(np.max(dk[ok] / dm[ok], initial=0.0)) if np.any(ok) else 0.0


def _check_shift(lam: np.ndarray, n: int) -> tuple[float, int] | None:
    """A shift in the first clear gap at or after eigenvalue n, and how many lie below it."""
    scale = max(abs(float(lam[-1])), 1.0)
    for k in range(n, lam.size):
        lo, hi = float(lam[k - 1]), float(lam[k])
        if hi - lo > _GAP * scale:
            return 0.5 * (lo + hi), k
    return None


def _default_shift(k: sp.spmatrix, m: sp.spmatrix) -> float:
    """σ < 0 just below the spectrum: −1e-9 of the median diagonal ratio K_ii / M_ii.

    Close enough to 0 that the wanted eigenvalues stay well separated after the spectral
    transformation 1/(λ − σ), far enough that K − σM is safely non-singular.
    """
    dk, dm = np.abs(k.diagonal()), np.abs(m.diagonal())
    ok = (dm > 0) & (dk > 0)
    ratio = float(np.median(dk[ok] / dm[ok])) if np.any(ok) else 1.0
    return -1e-9 * ratio


def mode_capacity(order: int, dense_limit: int = DENSE_LIMIT, extra: int = EXTRA_PAIRS
                  ) -> int:
    """The most pairs :func:`eigensolve` gives of an order-N pencil: all N when it is solved
    dense (N ≤ ``DENSE_MAX``), N // ``LANCZOS_SHARE`` − ``extra`` above.

    Examples
    --------
    >>> mode_capacity(240), mode_capacity(9000)
    (240, 2994)
    """
    return order if order <= max(dense_limit, DENSE_MAX) else order // LANCZOS_SHARE - extra


@stage("eigen-solve (shift-invert Lanczos, Sturm check)")
def eigensolve(stiffness: sp.spmatrix | np.ndarray, mass: sp.spmatrix | np.ndarray,
               n_modes: int, *, sigma: float | None = None, dense_limit: int = DENSE_LIMIT,
               extra: int = EXTRA_PAIRS, rigid_hz: float = RIGID_HZ, solver: str | None = None,
               zero_bound: float = 0.0) -> EigenResult:
    """The ``n_modes`` lowest eigenpairs of ``K φ = λ M φ`` with a Sturm-sequence check.

    Parameters
    ----------
    stiffness, mass : sparse or dense (N, N)
        Symmetric K (positive semi-definite) and M (positive definite).
    n_modes : int
        Number of eigenpairs wanted (1 ≤ n_modes < N).
    sigma : float, optional
        Lanczos shift (rad²/s²); default a small negative multiple of the K/M scale.
    dense_limit : int
        Problems of at most this order are solved with dense LAPACK.
    extra : int
        Pairs computed beyond ``n_modes`` so the check shift can be put in a spectral gap.
    rigid_hz : float
        Rigid-body cut-off f_c (Hz, module docstring).
    solver : {"auto", "cholmod", "superlu"}, optional
        Factorisation of K − σM (:mod:`cmsgen.fe.solvers`; default ``$CMSGEN_SOLVER`` or auto).
    zero_bound : float
        λ_d (rad²/s²): eigenvalues within it are zero whatever their round-off bound — what
        the data resolve (:func:`cmsgen.fe.zero_energy.data_zero_bound`).

    Returns
    -------
    EigenResult
        ``n_modes`` ascending eigenpairs; ``sturm.ok`` proves none below ``sturm.sigma`` missed.

    Raises
    ------
    IndefiniteError
        When eigenvalues lie below −δ (K not positive semi-definite); ``vector`` holds the
        eigenvector of the lowest one.

    Examples
    --------
    >>> K = sp.diags([0.0, 1.0, 4.0, 4.0, 9.0, 16.0, 25.0, 36.0]).tocsc()
    >>> r = eigensolve(K, sp.identity(8, format="csc"), 4)
    >>> np.round(r.eigenvalues, 10).tolist(), r.sturm.ok
    ([0.0, 1.0, 4.0, 4.0], True)
    """
    order = check_square("K", stiffness)
    check_square("M", mass, order)
    if not 1 <= n_modes <= mode_capacity(order, dense_limit, extra):
        raise ModelError(f"n_modes: expected 1 … {mode_capacity(order, dense_limit, extra)} "
                         f"(of {order} DOFs), got {n_modes}")
    t0 = time.perf_counter()
    timing: dict[str, float] = {}
    if order <= dense_limit or n_modes + extra > order // LANCZOS_SHARE:
        kd = stiffness.toarray() if sp.issparse(stiffness) else np.asarray(stiffness, float)
        md = mass.toarray() if sp.issparse(mass) else np.asarray(mass, float)
        want = min(order, n_modes + extra)
        lam, vec = dense_pairs(kd, md, want)
        # the gap is sought among the resolved values: LAPACK's zeros are its error (±7e-7
        # on a free frame), whose spread put a "gap" inside the rigid-body cluster
        while want < order and _check_shift(resolve_zeros(lam, vec, kd, md)[0],
                                            n_modes) is None:
            want = min(order, 2 * want)         # a cluster longer than ``extra``: take more
            lam, vec = dense_pairs(kd, md, want)
        inv, inv_vec = shift_inverted(kd, md, lam, want, _diagonal_ratio(kd, md), vec)
        if inv_vec is not None:
            lam, vec = inv, inv_vec
        timing["solve"] = time.perf_counter() - t0
        k_s, m_s = sp.csc_matrix(kd), sp.csc_matrix(md)
    else:
        k_s, m_s = sp.csc_matrix(stiffness, dtype=float), sp.csc_matrix(mass, dtype=float)
        refuse_indefinite_mass(m_s, hint=MASS_HINT)     # Lanczos factorises K − σM only
        shift = _default_shift(k_s, m_s) if sigma is None else float(sigma)
        op = shift_solver(k_s, m_s, shift, solver)
        limit = order - 2                               # ARPACK: k < N − 1
        lam, vec = lanczos(k_s, m_s, min(limit, n_modes + extra), shift, op)
        for _attempt in range(_ATTEMPTS):
            found = _check_shift(lam, n_modes)
            if found is None:                           # no gap yet: the next pairs up
                more = max(extra, lam.size // 2)
            else:
                sig, below = found
                more = sturm_count(k_s, m_s, sig) - below + extra  # the pairs ARPACK dropped
                if more == extra:
                    break
            more = min(more, limit - lam.size)
            if more <= 0:
                break
            lam, vec = merged(lam, vec, lanczos(k_s, m_s, more, shift, op, found=vec))
        timing["solve"] = time.perf_counter() - t0
    t1 = time.perf_counter()
    lam, vec = resolve_zeros(lam, vec, k_s, m_s)
    found = _check_shift(lam, n_modes)
    if found is None:
        sig = float(lam[-1]) * (1 + 1e-9) + 1e-12
        below = lam.size
        if lam.size < order:
            raise SolverError("no spectral gap found after the requested modes; "
                              "ask for a different number of modes")
    else:
        sig, below = found
    count = sturm_count(k_s, m_s, sig)
    eta = np.maximum(roundoff(k_s, vec), zero_bound)
    delta = max(rigid_eigenvalue(rigid_hz), float(eta.max(initial=0.0)))
    # an LDLᵀ of K + δM resolves eigenvalues near 0 only to its backward error ≈ ε λ_max: the
    # count of negative ones is taken below that too (λ_max ≥ max K_ii / M_ii)
    delta_neg = max(delta, count_resolution(k_s, m_s))
    negative = sturm_count(k_s, m_s, -delta_neg)
    if negative:
        if count == below and lam[0] < -delta_neg:  # complete below sig: lam[0] is the lowest
            low, low_vec = float(lam[0]), vec[:, 0]
        else:
            low, low_vec = lowest_pair(k_s, m_s, -delta_neg, solver)
        err = indefinite_error(negative, low, rigid_hz)
        err.vector = low_vec
        raise err
    check = SturmCheck(sig, count, below, negative, delta, sturm_method(k_s))
    timing["sturm"] = time.perf_counter() - t1
    lam, vec = lam[:n_modes], vec[:, :n_modes]
    return EigenResult(lam, vec, check, timing, rigid_hz, eta[:n_modes])
