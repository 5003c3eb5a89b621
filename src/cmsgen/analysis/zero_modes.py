"""Zero-energy (rigid-body) eigenvalues, told apart from round-off and from indefiniteness.

A mode is a rigid-body (zero-energy) mode when

    |λ_i| ≤ δ_i = max(λ_c, η_i),   λ_c = (2π f_c)²,   η_i = 10 ε |φ_i|ᵀ |K| |φ_i|

with the physical cut-off ``f_c`` (default :data:`RIGID_HZ` = 1e-3 Hz) and η_i the round-off
of the energy φ_iᵀ K φ_i of a mass-normalised mode (its value for an exact rigid-body mode
evaluated in floating point, a factor 10 for the growth of the factorisation). Its frequency
is reported as 0. An eigenvalue below −δ is no round-off: K is not positive semi-definite and
:class:`cmsgen.errors.IndefiniteError` is raised, after a Sturm count at −δ.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

import numpy as np
import scipy.sparse as sp

from cmsgen.errors import IndefiniteError, ModelError

__all__ = ["RIGID_HZ", "Spectrum", "classify_modes", "cutoff_zeros", "frequencies_hz",
           "indefinite_error", "resolve_zeros", "rigid_eigenvalue", "roundoff", "zero_bounds"]

#: Frequency (Hz) below which a mode is a rigid-body (zero-energy) mode: the physical cut-off
#: f_c of the module docstring, shared by every command (``--rigid-cutoff``).
RIGID_HZ = 1e-3

#: Factor of the round-off bound η = c ε |φ|ᵀ|K||φ| (module docstring).
_ROUNDOFF_FACTOR = 10.0


def rigid_eigenvalue(rigid_hz: float = RIGID_HZ) -> float:
    """λ_c = (2π f_c)²: the eigenvalue of the rigid-body cut-off ``rigid_hz`` (Hz).

    Examples
    --------
    >>> round(rigid_eigenvalue(1.0 / (2 * np.pi)), 12)
    1.0
    """
    if not rigid_hz >= 0.0:
        raise ModelError(f"rigid-body cut-off: expected a frequency >= 0 Hz, got {rigid_hz}")
    return float((2.0 * np.pi * rigid_hz) ** 2)


def resolve_zeros(lam: np.ndarray, vec: np.ndarray, k: sp.spmatrix | np.ndarray,
                  m: sp.spmatrix | np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """λ (k,) with the eigenvalues that are mostly solver error replaced by the Rayleigh
    quotients ρ = φᵀKφ / φᵀMφ of their vectors φ (N, k); re-sorted.

    A factorisation-based solver returns eigenvalues with an absolute error of about
    ε ‖K‖ ‖M⁻¹‖, which can put zero eigenvalues at ±0.35 rad²/s² (a solid mesh in lbf, in,
    ‖K‖ ≈ 4e15), while the Rayleigh quotient of the same vector is known to the round-off η of
    its energy (second order in the vector's error). Where |λ − ρ| > |λ| / 2 the solver's
    value is mostly its error and ρ is used; elsewhere the solver's value is kept (it is the
    more accurate one for the higher modes of an ill-conditioned pencil).

    Examples
    --------
    >>> k = np.diag([1e-30, 4.0]); m = np.eye(2)
    >>> resolve_zeros(np.array([-0.3, 4.0 + 1e-15]), np.eye(2), k, m)[0].tolist()
    [1e-30, 4.000000000000001]
    """
    rq = np.einsum("ij,ij->j", vec, k @ vec) / np.einsum("ij,ij->j", vec, m @ vec)
    bad = np.abs(lam - rq) > 0.5 * np.abs(lam)
    if not bad.any():
        return lam, vec
    lam = np.where(bad, rq, lam)
    order = np.argsort(lam, kind="stable")
    return lam[order], vec[:, order]


def roundoff(stiffness: sp.spmatrix | np.ndarray, vectors: np.ndarray) -> np.ndarray:
    """η_i = 10 ε |φ_i|ᵀ |K| |φ_i| (k,) for mass-normalised vectors φ_i (N, k).

    The round-off of the energy φᵀKφ (module docstring): what a zero-energy mode's eigenvalue
    may be computed as in floating point.

    Examples
    --------
    >>> k = np.array([[1.0, -1.0], [-1.0, 1.0]])
    >>> float(roundoff(k, np.array([[1.0], [1.0]]))[0] / np.finfo(float).eps)
    40.0
    """
    ak = abs(stiffness) if sp.issparse(stiffness) else np.abs(np.asarray(stiffness, float))
    av = np.abs(np.asarray(vectors, dtype=float))
    return _ROUNDOFF_FACTOR * np.finfo(float).eps * np.einsum("ij,ij->j", av, ak @ av)


def frequencies_hz(eigenvalues: np.ndarray, rigid_hz: float = RIGID_HZ,
                   bound: np.ndarray | None = None) -> np.ndarray:
    """f = √λ / 2π (Hz) for eigenvalues λ (n,); 0 for rigid-body modes |λ| ≤ δ.

    δ = max(λ_c, ``bound``) with λ_c = (2π ``rigid_hz``)² and ``bound`` the round-off η of each
    eigenvalue (module docstring; default none). An eigenvalue below −δ raises
    :class:`cmsgen.errors.IndefiniteError`: it is never clipped to 0.

    Examples
    --------
    >>> frequencies_hz(np.array([-1e-9, (2 * np.pi) ** 2]))
    array([0., 1.])
    >>> frequencies_hz(np.array([-1.0, 4.0]))    # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    cmsgen.errors.IndefiniteError: 1 eigenvalue(s) of (K, M) below ... the lowest -1 rad²/s²...
    """
    lam = np.asarray(eigenvalues, dtype=float)
    delta = zero_bounds(lam, rigid_hz, bound)
    bad = lam < -delta
    if np.any(bad):
        raise indefinite_error(int(bad.sum()), float(lam[bad].min()), rigid_hz)
    return np.where(np.abs(lam) <= delta, 0.0, np.sqrt(np.abs(lam)) / (2.0 * np.pi))


def zero_bounds(eigenvalues: np.ndarray, rigid_hz: float = RIGID_HZ,
                bound: np.ndarray | None = None) -> np.ndarray:
    """δ_i = max(λ_c, η_i) (k,) of eigenvalues (or Rayleigh quotients) λ (k,): |λ_i| ≤ δ_i is
    a zero-frequency (rigid-body) mode (module docstring), λ_c = (2π ``rigid_hz``)², η_i
    ``bound`` (default none).

    Examples
    --------
    >>> zero_bounds(np.zeros(2), 1e-3, np.array([0.0, 1.0])).round(8).tolist()
    [3.948e-05, 1.0]
    """
    lam = np.asarray(eigenvalues, dtype=float)
    return np.maximum(np.full(lam.shape, rigid_eigenvalue(rigid_hz)),
                      0.0 if bound is None else bound)


def cutoff_zeros(eigenvalues: np.ndarray, rigid_hz: float = RIGID_HZ,
                 bound: np.ndarray | None = None) -> tuple[int, str | None]:
    """(zeros, note): the modes of eigenvalues λ (k,) that are zero-frequency modes by the
    physical bound, |λ_i| ≤ max((2π :data:`RIGID_HZ`)², η_i), and a note naming the others a
    cut-off ``rigid_hz`` above :data:`RIGID_HZ` classes as zero (shown as 0 Hz), with their
    frequencies √λ / 2π; None when there are none.

    Examples
    --------
    >>> lam = (2 * np.pi * np.array([0.0, 34.33, 83.9, 120.0])) ** 2
    >>> cutoff_zeros(lam, 100.0)
    (1, '2 mode(s) at 34.33 … 83.9 Hz are below the rigid-body cut-off 100 Hz asked for \
(default 0.001 Hz) and shown as 0 Hz')
    """
    lam = np.abs(np.asarray(eigenvalues, dtype=float))
    zero = lam <= zero_bounds(lam, RIGID_HZ, bound)
    cut = (lam <= zero_bounds(lam, rigid_hz, bound)) & ~zero
    if not cut.any():
        return int(zero.sum()), None
    hz = np.sqrt(lam[cut]) / (2.0 * np.pi)
    at = f"{hz[0]:.4g} Hz" if hz.size == 1 else f"{hz.min():.4g} … {hz.max():.4g} Hz"
    return int(zero.sum()), (f"{int(cut.sum())} mode(s) at {at} are below the rigid-body "
                             f"cut-off {rigid_hz:g} Hz asked for (default {RIGID_HZ:g} Hz) and "
                             "shown as 0 Hz")


def indefinite_error(count: int, lowest: float, rigid_hz: float = RIGID_HZ) -> IndefiniteError:
    """The error for ``count`` eigenvalues below −λ_c, the lowest ``lowest`` (rad²/s²).

    Examples
    --------
    >>> str(indefinite_error(2, -3.0))
    '2 eigenvalue(s) of (K, M) below the rigid-body cut-off -(2π·0.001 Hz)², the lowest -3 \
rad²/s²: the stiffness is not positive semi-definite'
    """
    low = f", the lowest {lowest:.3g} rad²/s²" if np.isfinite(lowest) else ""
    return IndefiniteError(f"{count} eigenvalue(s) of (K, M) below the rigid-body cut-off "
                           f"-(2π·{rigid_hz:g} Hz)²{low}: the stiffness is not positive "
                           "semi-definite")


class Spectrum(NamedTuple):
    """Eigenpairs with their zeros resolved: λ (k,), mass-normalised Φ (N, k), f (k,) in Hz
    (0 for the rigid-body modes) and the round-off bound η (k,) that classified them."""

    eigenvalues: np.ndarray
    vectors: np.ndarray
    hz: np.ndarray
    bound: np.ndarray


def classify_modes(lam: np.ndarray, vec: np.ndarray, k: sp.spmatrix | np.ndarray,
                   m: sp.spmatrix | np.ndarray, rigid_hz: float = RIGID_HZ,
                   bound: Callable[[np.ndarray], np.ndarray] | None = None) -> Spectrum:
    """The rigid-body classification every eigen-analysis of a low-order model shares:
    :func:`resolve_zeros`, the round-off bound η of the resolved vectors (:func:`roundoff`,
    or ``bound(Φ)``, e.g. model D's own), then :func:`frequencies_hz` with |λ| ≤ max(λ_c, η)
    a rigid-body mode.

    Parameters
    ----------
    lam, vec : ndarray (k,), (N, k)
        Ascending eigenvalues and mass-normalised vectors of ``K φ = λ M φ``.
    k, m : sparse or dense (N, N)
        K and M.
    rigid_hz : float
        Rigid-body cut-off f_c (Hz).
    bound : callable, optional
        Φ (N, k) → η (k,), in place of :func:`roundoff`.

    Raises
    ------
    IndefiniteError
        An eigenvalue below −δ; its ``vector`` is the lowest resolved mode.

    Examples
    --------
    >>> k = np.array([[1.0, -1.0], [-1.0, 1.0]]); m = np.eye(2)
    >>> lam, vec = np.linalg.eigh(k)
    >>> classify_modes(lam, vec, k, m).hz.round(6).tolist()
    [0.0, 0.225079]
    """
    lam, vec = resolve_zeros(lam, vec, k, m)
    eta = roundoff(k, vec) if bound is None else bound(vec)
    try:
        hz = frequencies_hz(lam, rigid_hz, eta)
    except IndefiniteError as exc:
        exc.vector = vec[:, 0]
        raise
    return Spectrum(lam, vec, hz, eta)
