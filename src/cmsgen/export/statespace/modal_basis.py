"""The modal basis of the low-order model: exact rigid-body motions, then the flexible modes.

    q = Φ η,   Φ = [R | Φ_f],   Rᵀ M Φ_f = 0,   Φ_fᵀ M Φ_f = I,   K Φ_f = M Φ_f Ω²       (n_q, n_q)

The rigid-body subspace is not taken from an eigensolver (whose zero eigenvalues come out at
±√ε ‖M⁻¹K‖) but written down: its dimension is ``ReducedModel.n_rigid`` (the free root's
rigid coordinates plus one per free joint axis), confirmed by two cut-offs (the basis must be
strain-free, ‖K r‖ ≤ 1e-8 ‖K‖ ‖r‖ as for the component mode sets, and the count of
rigid-body eigenvalues of ``K x = λ M x`` as ``cmsgen eig`` classifies them, |λ| ≤
max((2π f_c)², η) with the absolute cut-off f_c = ``RIGID_HZ`` and the round-off η of each
mode's energy (:mod:`cmsgen.analysis.zero_modes`), must equal it) — never by clipping.

The columns of R and their names are those of :mod:`cmsgen.synthesis.rigid_motion`
(translations, rotations about the centre of mass, free joint axes). The rigid mass
``M_r = Rᵀ M R`` is block-diagonal by construction, ``diag(M_tt, J_c, M_mm)``: the
coupling blocks are zero by the definition of the centre of mass and of the
M-orthogonalisation, and are checked to be round-off (≤ 1e-9 ‖M_r‖) before they are set to
exactly 0. The flexible modes solve the eigenproblem restricted to the M-orthogonal
complement of R: with N an orthonormal basis of the null space of (M R)ᵀ,
``(Nᵀ K N) y = ω² (Nᵀ M N) y`` and ``Φ_f = N Y``, refined by one Rayleigh-Ritz pass on
span(Φ_f) (well conditioned: Φ_fᵀ M Φ_f ≈ I); ω_k² are the Rayleigh quotients of the final
vectors.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from cmsgen.analysis.zero_modes import (
    RIGID_HZ,
    classify_modes,
    frequencies_hz,
    roundoff,
    zero_bounds,
)
from cmsgen.errors import ModelError
from cmsgen.synthesis.reduced import ReducedModel
from cmsgen.synthesis.rigid_motion import rigid_columns
from cmsgen.synthesis.solve import eigen_roundoff, scaled_eigh

__all__ = ["STRAIN_FREE", "ModalBasis", "modal_basis"]

#: ‖K r‖ ≤ STRAIN_FREE ‖K‖ ‖r‖: a rigid-body column is strain-free (as in the mode sets).
STRAIN_FREE = 1e-8
#: Relative size of the rigid mass coupling blocks accepted as rounding: a construction fault
#: gives O(1); the rounding of M's stored values gives 6e-9 for 7 significant digits, 1e-7
#: for 6.
_COUPLING = 1e-6


@dataclass(frozen=True, eq=False)
class ModalBasis:
    """Φ = [R | Φ_f] of a low-order model (module docstring).

    Attributes
    ----------
    rigid : ndarray (n_q, r)
        R, exact rigid-body motions (unit translations, rotations, joint angles).
    rigid_names : tuple of str
    rigid_mass : ndarray (r, r)
        ``Rᵀ M R``, block-diagonal ``diag(M_tt, J_c, M_mm)``.
    rigid_blocks : tuple of int
        Sizes of the diagonal blocks of ``rigid_mass`` (zeros between them are exact).
    flexible : ndarray (n_q, f)
        Φ_f, mass-normalised, ascending frequency.
    omega2 : ndarray (f,)
        ω_k² of the flexible modes.
    """

    rigid: np.ndarray
    rigid_names: tuple[str, ...]
    rigid_mass: np.ndarray
    rigid_blocks: tuple[int, ...]
    flexible: np.ndarray
    omega2: np.ndarray

    @property
    def n_rigid(self) -> int:
        """Number of rigid-body columns r."""
        return int(self.rigid.shape[1])

    @property
    def vectors(self) -> np.ndarray:
        """Φ = [R | Φ_f] (n_q, n_q)."""
        return np.hstack([self.rigid, self.flexible])

    @property
    def frequencies_hz(self) -> np.ndarray:
        """Flexible natural frequencies ω_k / 2π (Hz)."""
        return np.sqrt(self.omega2) / (2.0 * np.pi)


def _block_diagonal(m_r: np.ndarray, sizes: list[int]) -> np.ndarray:
    """``m_r`` with its off-diagonal blocks (checked to be round-off) set to exactly 0."""
    out, start = np.zeros_like(m_r), 0
    for size in sizes:
        sl = slice(start, start + size)
        out[sl, sl] = m_r[sl, sl]
        start += size
    scale = max(float(np.abs(m_r).max(initial=0.0)), 1e-300)
    if np.abs(m_r - out).max(initial=0.0) > _COUPLING * scale:
        raise ModelError("the rigid-body basis is not M-orthogonal (coupling "
                         f"{np.abs(m_r - out).max():.3e} of {scale:.3e})")
    return 0.5 * (out + out.T)


def modal_basis(model: ReducedModel, mass: np.ndarray | None = None,
                stiffness: np.ndarray | None = None) -> ModalBasis:
    """The modal basis (module docstring) of ``model`` (or of M, K on its coordinates).

    Parameters
    ----------
    model : ReducedModel
        Gives the coordinates (which are rigid) and, by default, M and K.
    mass, stiffness : ndarray (n_q, n_q), optional
        M and K on the coordinates of ``model`` (e.g. linearised at a turned configuration).

    Examples
    --------
    The translations are unit vectors of q; the rotations are about the centre of mass, so
    the rigid mass is diag(m I, J_c) with no coupling:

    >>> from pathlib import Path
    >>> from cmsgen.model.loader import load_structure
    >>> from cmsgen.synthesis.reduced import synthesise
    >>> rm = synthesise(load_structure(Path(__file__).parents[4] / "models"
    ...                                / "platform_with_panels.toml"))
    >>> mb = modal_basis(rm)
    >>> mb.rigid_names
    ('rigid:tx', 'rigid:ty', 'rigid:tz', 'rigid:rx', 'rigid:ry', 'rigid:rz')
    >>> bool(np.all(mb.rigid_mass[:3, 3:] == 0)), round(float(mb.rigid_mass[0, 0]), 1)
    (True, 1076.2)
    >>> mb.flexible.shape, bool(np.allclose(mb.flexible.T @ rm.mass @ mb.flexible, np.eye(78)))
    ((84, 78), True)
    >>> mb.frequencies_hz[:2].round(3).tolist()
    [0.377, 0.62]
    """
    m_ = np.asarray(model.mass if mass is None else mass, dtype=float)
    k_ = np.asarray(model.stiffness if stiffness is None else stiffness, dtype=float)
    n = model.n_dof
    if m_.shape != (n, n) or k_.shape != (n, n):
        raise ModelError(f"mass and stiffness must be ({n}, {n}), got {m_.shape}, {k_.shape}")
    rig, names = rigid_columns(model, m_)
    n6 = model.blocks[model.structure.root].mode_set.n_rigid
    names6, names_m = list(names[:n6]), list(names[n6:])
    r6, mech = rig[:, :n6], rig[:, n6:]
    # model D's own K (not one linearised elsewhere): eig's round-off and data bound
    own = ((mass is None or mass is model.mass)
           and (stiffness is None or stiffness is model.stiffness))

    def bound(v: np.ndarray) -> np.ndarray:
        return eigen_roundoff(model, v) if own else roundoff(k_, v)

    k_norm = max(float(np.linalg.norm(k_, 2)), 1e-300)
    strain = np.linalg.norm(k_ @ rig, axis=0) / (k_norm * np.linalg.norm(rig, axis=0))
    # or a zero-frequency motion as eig classifies one: its Rayleigh quotient within the
    # cut-off and the round-off (or data) bound — a file of 7 digits leaves 2.7e-8 ‖K‖ in
    # K Φ_r, which model D's much smaller ‖K‖ sees as a strain of 1.9e-3
    mr = np.einsum("ij,ij->j", rig, m_ @ rig)
    unit = rig / np.sqrt(np.where(mr > 0, mr, 1.0))
    rho = np.einsum("ij,ij->j", unit, k_ @ unit)
    zero = np.abs(rho) <= zero_bounds(rho, RIGID_HZ, bound(unit))
    bad_cols = (strain > STRAIN_FREE) & ~zero
    if bad_cols.any():
        i = int(np.argmax(np.where(bad_cols, strain, -1.0)))
        raise ModelError(f"{(names6 + names_m)[i]} is not a zero-frequency motion of the "
                         f"model (‖K r‖ / ‖K‖ ‖r‖ = {strain[i]:.2e} > {STRAIN_FREE:g}, and "
                         f"its energy rᵀKr / rᵀMr = {rho[i]:.3g} rad²/s² is above the zero "
                         "bound)")
    lam, vec, _, _ = scaled_eigh(k_, m_, "modal basis")    # as eig (reduced_eigen)

    lam, vec, hz, _ = classify_modes(lam, vec, k_, m_, RIGID_HZ, bound)
    n_zero = int(np.count_nonzero(hz == 0.0))
    if n_zero != rig.shape[1]:
        raise ModelError(f"the model has {n_zero} zero-frequency modes (|λ| ≤ max((2π·"
                         f"{RIGID_HZ:g} Hz)², round-off), as eig counts them) but "
                         f"{rig.shape[1]} rigid-body coordinates (n_rigid): a mechanism or "
                         "constraint the coordinates do not describe")
    sizes = ([3, 3] if r6.shape[1] == 6 else [r6.shape[1]]) + [mech.shape[1]]
    m_r = _block_diagonal(rig.T @ m_ @ rig, sizes)
    q, _ = np.linalg.qr(m_ @ rig, mode="complete") if rig.shape[1] else (np.eye(n), None)
    null = q[:, rig.shape[1]:]
    kn, mn = null.T @ k_ @ null, null.T @ m_ @ null
    w2, y = sla.eigh(0.5 * (kn + kn.T), 0.5 * (mn + mn.T))
    # One Rayleigh-Ritz pass on span(Φ_f) itself (the same subspace): Φ_fᵀ M Φ_f ≈ I is
    # well conditioned where M is not (cond ≈ 8e11 for the platform), so the refined Φ_f is
    # M-orthonormal to ~1e-8 instead of ~1e-6.
    phi = null @ y
    m2, k2 = phi.T @ m_ @ phi, phi.T @ k_ @ phi
    _, z = sla.eigh(0.5 * (k2 + k2.T), 0.5 * (m2 + m2.T))
    # The dense solver resolves ω² only to ~n ε ω²_max absolutely (1e-7 relative for the
    # 0.38 Hz modes here); the Rayleigh quotients of its vectors are accurate to second order.
    phi = phi @ z
    mk = np.einsum("ik,ij,jk->k", phi, m_, phi)
    w2 = np.einsum("ik,ij,jk->k", phi, k_, phi) / mk
    order = np.argsort(w2, kind="stable")
    low = frequencies_hz(w2[order], RIGID_HZ, bound(phi[:, order] / np.sqrt(mk[order]))) == 0.0
    if low.any():
        raise ModelError(f"a zero-frequency mode outside the rigid-body basis (ω² = "
                         f"{w2[order][0]:.3e})")
    return ModalBasis(rig, tuple(names6 + names_m), m_r, tuple(s for s in sizes if s),
                      phi[:, order] / np.sqrt(mk[order]), w2[order])
