"""Modal frequency response (thesis V-86, V-87) with the k lowest modes, P (n, k), q = P p:

    (Λ + i PᵀDP + iω PᵀCP − ω² I) p = PᵀQ

solved as a k × k system by :func:`~cmsgen.analysis.frf.frf_direct`. The count k holds whole
roots (:func:`~cmsgen.analysis.mode_cut.check_mode_cut`: never part of a repeated root, the
rigid-body modes one root); the rigid-body modes are taken at λ = 0 exactly (the exact
rigid-body motions when given, not the eigensolver's vectors), their rows and
columns of PᵀDP and PᵀCP (round-off, where D and C are null on them) set to 0, and their
response split off exactly as in the direct solve (``rigid``), so that the solve is
Λ-conditioned rather than ∝ 1/ω² at low frequency.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp

from cmsgen.analysis.condensed_eigen import (
    condensed_eigensolve,
    condensed_eigh,
    massless_tol,
    singular_mass,
)
from cmsgen.analysis.frf import RIGID_NULL, _zero_like, frf_direct, m_orthonormal, null_residual
from cmsgen.analysis.mode_cut import check_mode_cut, root_of
from cmsgen.analysis.rigid_energy import NullPrecision, rigid_part
from cmsgen.analysis.rigid_split import null_correction
from cmsgen.analysis.zero_modes import frequencies_hz, roundoff
from cmsgen.errors import ModelError
from cmsgen.fe.condense import massless_condensation
from cmsgen.runtime import threads
from cmsgen.runtime.cluster import Runner

__all__ = ["frf_modal"]


def frf_modal(stiffness, mass, force: np.ndarray, outputs, freq_hz: np.ndarray,
              n_modes: int, *, structural=None, viscous=None,
              quantity: str = "displacement", rigid: np.ndarray | None = None,
              precision: NullPrecision | None = None, runner: Runner | None = None,
              key: str = "n_modes") -> np.ndarray:
    """Modal response (V-87) with the ``n_modes`` lowest modes: outputs (p, n_f) complex.

    The modes come from :func:`cmsgen.analysis.eigen.eigensolve` (Sturm-checked), one more
    than kept, so that a count ending inside a repeated root (the rigid-body modes one root)
    is refused (:func:`~cmsgen.analysis.mode_cut.check_mode_cut`, keyed ``key``). The
    rigid-body ones (:mod:`cmsgen.analysis.zero_modes`) are taken at λ = 0 exactly, not at
    their round-off (±1e-7 rad²/s² would err by λ / ω² at low ω); the damping is projected,
    not diagonalised, and its rows and columns of the rigid-body modes, round-off of
    Φᵀ D Φ where D is null on them (:func:`~cmsgen.analysis.frf.rigid_split`'s test), are
    set to 0. The rigid-body modes (unit columns of the modal coordinates) are then split
    off exactly as in :func:`~cmsgen.analysis.frf.frf_direct`: the modal solve is
    Λ-conditioned, not 1 / ω².

    ``rigid`` (n, r): the exact rigid-body motions
    (:func:`~cmsgen.synthesis.rigid_motion.rigid_columns`). Given, they replace the r lowest
    modes, M-orthonormalised, the flexible modes made M-orthogonal to them
    (:func:`_exact_rigid_block`): the eigensolver's λ ≈ 0 vectors are the null space to
    round-off only, and their projection of the force, divided by ω², swamped the response at
    low frequency. With every mode kept the modal response is then the direct one at every
    frequency.

    ``precision``: what the data resolve as zero energy on ``rigid``
    (:class:`~cmsgen.analysis.rigid_energy.NullPrecision`): only the motions rigid on their
    energies are taken as rigid-body modes (a soft spring's direction is a flexible mode, as
    in ``eig`` and the direct solve), and a dense K and D null on them only to it (limited
    digits) are first made exactly null, Pᵀ X P (:func:`_exact_null`), as the direct solve
    makes them, so that the modes are those of the same K.

    Examples
    --------
    >>> k, m = np.diag([1.0, 4.0, 100.0]), np.eye(3)
    >>> r = frf_modal(k, m, np.ones(3), np.eye(3), np.array([0.0]), 2)
    >>> np.round(r.real[:, 0], 12).tolist()
    [1.0, 0.25, 0.0]
    """
    order = stiffness.shape[0]
    if not 1 <= n_modes <= order:
        raise ModelError(f"modal response: modes must be between 1 and {order}, got {n_modes}")
    if precision is not None and rigid is not None and np.size(rigid):
        stiffness, structural, rigid = _exact_null(stiffness, mass, structural, rigid,
                                                   precision)
    wanted = min(n_modes + 1, order)       # one more: does the count end inside a root?
    lam, p, hz = _lowest_modes(stiffness, mass, wanted, n_modes)
    while lam.size == wanted < order and root_of(lam, n_modes - 1)[1] == lam.size:
        wanted = min(2 * wanted, order)    # the root goes on past the modes computed
        lam, p, hz = _lowest_modes(stiffness, mass, wanted, n_modes)
    check_mode_cut(lam, n_modes, key)
    lam, p, hz = lam[:n_modes], p[:, :n_modes], hz[:n_modes]
    if rigid is not None and 0 < np.shape(rigid)[1] <= n_modes:
        lam, p, hz = _exact_rigid_block(lam, p, hz, np.asarray(rigid, dtype=float), mass)
    is_rigid = hz == 0.0
    d = _rigid_free(_zero_like(stiffness, structural), p, is_rigid)
    c = _rigid_free(_zero_like(stiffness, viscous), p, is_rigid)
    y = np.asarray(outputs @ p)
    return frf_direct(np.diag(lam), np.eye(lam.size), p.T @ force, y, freq_hz,
                      structural=d, viscous=c, quantity=quantity, runner=runner,
                      rigid=np.eye(lam.size)[:, is_rigid] if is_rigid.any() else None)


def _exact_null(stiffness, mass, structural, rigid: np.ndarray, precision: NullPrecision):
    """K, D and the rigid-body motions: those of ``rigid`` that are rigid on their energies
    (:func:`~cmsgen.analysis.rigid_energy.rigid_part`, as the direct solve and ``eig``
    count them: a soft spring's direction is a flexible mode), K and D made exactly null on
    them where they are null only to the data's precision (dense only: a sparse K is left to
    the checks, which refuse it), else as they are."""
    rigid, rounded = rigid_part(stiffness, structural, mass, rigid, precision)
    if sp.issparse(stiffness) or not rounded:
        return stiffness, structural, rigid
    s = m_orthonormal(rigid, mass)
    ms = np.asarray(mass @ s)

    def project(x):
        u, g = null_correction(x, ms, s)
        y = np.asarray(x) + u @ g @ u.T
        return 0.5 * (y + y.T)

    return project(stiffness), None if structural is None else project(structural), rigid


def _exact_rigid_block(lam: np.ndarray, p: np.ndarray, hz: np.ndarray, rigid: np.ndarray,
                       mass) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The modes with the r lowest (the rigid-body ones) replaced by the exact motions
    ``rigid`` (n, r), M-orthonormalised (S), λ = 0, and the flexible ones made M-orthogonal
    to them, Φ_f − S Sᵀ M Φ_f.

    The eigensolver's λ ≈ 0 vectors are the null space to round-off only: their projection
    of a force the exact motions see as 0 (on a joint coordinate), divided by ω², was the
    response at low frequency (m1c.toml, every mode: −1.8e9 at 1e-12 Hz for −7.6e-5)."""
    r = rigid.shape[1]
    s = m_orthonormal(rigid, mass)
    flex = p[:, r:]
    flex = flex - s @ (s.T @ np.asarray(mass @ flex))
    lam, hz = lam.copy(), hz.copy()
    lam[:r], hz[:r] = 0.0, 0.0
    return lam, np.hstack([s, flex]), hz


def _lowest_modes(stiffness, mass, wanted: int, least: int
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """λ, Φ, f (Hz) of the ``wanted`` lowest modes — or of every finite one (at least
    ``least``) where the pencil has fewer finite eigenvalues (massless coordinates), so that a
    root going on past ``least`` is still seen — λ = 0 exactly for the rigid-body ones (their
    round-off is not a frequency)."""
    n = stiffness.shape[0]
    if not sp.issparse(stiffness) and singular_mass(mass):
        # massless rows or combinations of coordinates (a low-order model of lumped-mass
        # components): every finite pair, as eig finds them (Lanczos on the row-condensed
        # pencil met M's null combinations: "M is not positive definite")
        with threads.for_size(n):
            lam, p = condensed_eigh(stiffness, mass, tol=massless_tol(n))
        if lam.size < min(wanted, least):
            raise ModelError(f"modal response: {least} modes asked, the model has "
                             f"{lam.size} of finite frequency (massless coordinates)")
        lam, p = lam[:wanted], p[:, :wanted]
        hz = frequencies_hz(lam, bound=roundoff(stiffness, p))
        return np.where(hz == 0.0, 0.0, lam), p, hz
    if wanted == n and not sp.issparse(stiffness):
        with threads.for_size(wanted):
            lam, p = sla.eigh(stiffness, mass)
        hz = frequencies_hz(lam, bound=roundoff(stiffness, p))
        return np.where(hz == 0.0, 0.0, lam), p, hz
    try:
        res = condensed_eigensolve(stiffness, mass, wanted)
    except ModelError:
        if wanted <= least:
            raise
        finite = massless_condensation(stiffness, mass).kept.size
        # every finite mode, the one past ``least`` included when it exists: a root going on
        # past the count is still seen (the twin massless chains: 3 of 2 double roots)
        res = condensed_eigensolve(stiffness, mass, max(min(wanted, finite), least))
    lam, p, hz = res.eigenvalues, res.vectors, res.frequencies_hz
    return np.where(hz == 0.0, 0.0, lam), p, hz


def _rigid_free(x, p: np.ndarray, rigid: np.ndarray) -> np.ndarray:
    """Pᵀ X P (k, k) with the rows and columns of the ``rigid`` modes set to 0 when X is null
    on them (‖X φ_r‖ ≤ RIGID_NULL ‖X‖ ‖φ_r‖, the test of :func:`~cmsgen.analysis.frf.rigid_split`:
    those entries are round-off), else as it is (a damper on a rigid-body motion: the modal
    solve is whole, in :func:`~cmsgen.analysis.rigid_split.rigid_coordinates`)."""
    x_m = np.asarray(p.T @ np.asarray(x @ p), dtype=float)
    if not rigid.any() or null_residual(x, p[:, rigid]) > RIGID_NULL:
        return x_m
    x_m[rigid] = 0.0
    x_m[:, rigid] = 0.0
    return x_m
