"""How far an FE model resolves its zero-energy modes: the rigid-body modes Φ_r of its node
coordinates (:func:`cmsgen.fe.rigid.rigid_body_modes`, about their centroid) against K and M.

- :func:`rigid_residuals`: ``‖K φ_j‖₂ / (‖K‖₁ ‖φ_j‖₂)``, round-off for a free model with the
  right DOF order and coordinates, O(1e-2 … 1) for permuted rows or swapped DOFs;
- :func:`rigid_ritz_hz`: the Rayleigh–Ritz frequency of their subspace farthest from 0;
- :func:`zero_threshold`: δ = max((2π f_c)², η), η the round-off of their energy;
- :func:`data_zero_bound`: λ_d, what the data's own digits resolve as zero.

``cmsgen check`` (:mod:`cmsgen.fe.checks`) counts eigenvalues within max(δ, λ_d) as zero, and
so does every eigen-analysis of a model built from ``fe`` (the global FE model and model D).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp

from cmsgen.analysis.zero_modes import RIGID_HZ, rigid_eigenvalue
from cmsgen.fe.model import FEModel
from cmsgen.fe.rigid import rigid_body_modes

__all__ = ["RIGID_TOL", "data_zero_bound", "rigid_residuals", "rigid_ritz_hz", "zero_threshold"]


def rigid_residuals(k: sp.csr_matrix, phi: np.ndarray) -> np.ndarray:
    knorm = float(np.asarray(abs(k).sum(axis=0)).max(initial=0.0))
    pnorm = np.linalg.norm(phi, axis=0)
    if knorm == 0.0:
        return np.zeros(6)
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
    a = np.abs(phi[:, ok])
    eta = 10.0 * np.finfo(float).eps * np.einsum("ij,ij->j", a, abs(k) @ a) / mm[ok]
    return max(lam_c, float(eta.max()))


def rigid_ritz_hz(k: sp.csr_matrix, m: sp.csr_matrix, phi: np.ndarray) -> float:
    """Rayleigh–Ritz frequency (Hz) of the subspace of ``phi`` farthest from 0 (negative for a
    negative eigenvalue; nan if M-singular)."""
    mr, kr = phi.T @ (m @ phi), phi.T @ (k @ phi)
    try:
        lam = sla.eigh(0.5 * (kr + kr.T), 0.5 * (mr + mr.T), eigvals_only=True)
    except (np.linalg.LinAlgError, ValueError):
        return float("nan")
    top = float(lam[np.argmax(np.abs(lam))])
    return float(np.sign(top) * np.sqrt(abs(top)) / (2.0 * np.pi))


#: Rigid-body residual ‖K Φ_r‖ / (‖K‖₁ ‖Φ_r‖) up to which a model's rigid-body modes of the
#: coordinates are its zero-energy subspace, resolved only to the digits of its data.
RIGID_TOL = 1e-6


def data_zero_bound(fe: FEModel, rigid_tol: float = RIGID_TOL) -> float:
    """λ_d = (2 · f_R)² (2π)² — the eigenvalue magnitude to which ``fe``'s own data resolve
    its zero-energy modes: f_R the largest |Rayleigh–Ritz frequency| of the rigid-body modes
    Φ_r of its coordinates, when their residual ‖K Φ_r‖ is at most ``rigid_tol`` (else 0).

    A file's limited digits (a single-precision OP4, DMIG in small fields, a Matrix Market
    file of 7 digits) perturb K's null space by ~1e-8 relative: its rigid-body eigenvalues
    come out at ±0.09 rad²/s² on a 462-DOF frame, far above the round-off bound of the
    solve, yet the modes are rigid. Every eigen-analysis counts eigenvalues within λ_d as
    zero, as ``cmsgen check`` does; a computed model's λ_d lies far below the 1e-3 Hz
    cut-off.

    Examples
    --------
    >>> from cmsgen.fe.frame import assemble_frame
    >>> from cmsgen.fe.material import Material
    >>> from cmsgen.fe.section import circular_tube
    >>> xyz = np.array([[0.0, 0, 0], [1, 0, 0], [1, 1, 0]])
    >>> fe = assemble_frame(xyz, np.arange(1, 4), np.array([[0, 1], [1, 2]]),
    ...                     Material(E=7e10, rho=2700.0), circular_tube(0.05, 0.002))
    >>> data_zero_bound(fe) < 1e-12
    True
    """
    act = fe.active_dofs
    k = fe.stiffness[act][:, act].tocsr()
    origin = fe.coords.mean(axis=0) if fe.n_nodes else np.zeros(3)
    phi = rigid_body_modes(fe.coords, origin)[act]
    if not phi.size or float(rigid_residuals(k, phi).max(initial=0.0)) > rigid_tol:
        return 0.0
    f_r = abs(rigid_ritz_hz(k, fe.mass[act][:, act].tocsr(), phi))
    return rigid_eigenvalue(2.0 * f_r) if np.isfinite(f_r) else 0.0
