"""Consistency checks of a component's FE model, aimed at silent DOF-ordering mistakes.

On the active DOFs (absent DOFs removed) of K, M (N, N):

- symmetry: ``max|A − Aᵀ| / max|A|`` for A = K, M;
- rigid-body residual: ``‖K φ_j‖₂ / (‖K‖₁ ‖φ_j‖₂)`` for the six rigid-body modes φ_j of the
  node coordinates about their centroid (:func:`cmsgen.fe.rigid.rigid_body_modes`). A free
  model with the right DOF order and coordinates gives round-off; node rows permuted or
  rotations and translations swapped give O(1e-2 … 1) — while the spectrum, invariant under a
  permutation, stays unchanged;
- Sturm counts (:func:`cmsgen.analysis.sturm.sturm_count`) of the eigenvalues of (K, M) below
  −δ (negative: K not positive semi-definite) and in [−δ, δ) (zero: rigid-body modes and
  mechanisms) with the physical cut-off of :mod:`cmsgen.analysis.zero_modes`,
  δ = max((2π f_c)², η), f_c = ``rigid_hz`` (default 1e-3 Hz) and η = max_j 10 ε |φ_j|ᵀ|K||φ_j|
  the round-off of the energy of the mass-normalised rigid-body modes φ_j of the coordinates —
  a bound that stays below the first flexible mode on fine meshes, where a fraction of
  max K_ii / M_ii does not (a 100,686-DOF panel has max K_ii / M_ii ≈ 2.6e12, first flexible
  λ ≈ 208);
- the rigid-body modes of the coordinates must span the near-null space: their Rayleigh–Ritz
  frequencies (``rigid_body_hz``, the largest) lie below the cut-off in a free model;
- rigid-body mass ``M_rr = Φ_rᵀ M Φ_r`` (thesis eq. II-4) about the component origin: mass,
  centre of mass, inertia about it, and the isotropy ``max|M_tt − m I| / m`` of its translation
  block (≠ 0 when translations and rotations are mixed up); M positive definite (Sturm count
  of the eigenvalues of M below 1e-13 · max M_ii).

Findings that make the model unusable are ``errors`` (``cmsgen check`` exits with status 2):
K not positive semi-definite, more than 6 zero-energy modes (disconnected parts, named by
:mod:`cmsgen.fe.connectivity`, or a mechanism, located by :mod:`cmsgen.fe.mechanisms`), total
mass ≤ 0, a negative mass diagonal entry, or M not positive definite once its massless DOFs
are condensed. Others are ``warnings``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from cmsgen.analysis.sturm import counts_about_zero, sturm_count
from cmsgen.analysis.zero_modes import RIGID_HZ
from cmsgen.errors import ModelError, SolverError
from cmsgen.fe.condense import Condensation
from cmsgen.fe.connectivity import connected_parts, describe_parts
from cmsgen.fe.count_pencil import count_pencil
from cmsgen.fe.mechanisms import locate_mechanisms
from cmsgen.fe.model import FEModel
from cmsgen.fe.rigid import mass_properties, rigid_body_mass
from cmsgen.fe.zero_energy import (
    RIGID_TOL,
    rigid_residuals,
    rigid_ritz_hz,
    zero_threshold,
)

__all__ = ["FECheck", "check_fe", "format_check", "zero_threshold"]


@dataclass(frozen=True, eq=False)
class FECheck:
    """Findings of :func:`check_fe` on one FE model (counts are −1 when not computable).

    Attributes
    ----------
    source : str
        The model's source (file name or generator).
    n_dof, n_absent : int
        Active and absent DOFs.
    symmetry_residual_k, symmetry_residual_m : float
        ``max|A − Aᵀ| / max|A|``.
    rigid_residuals : ndarray, shape (6,)
        ``‖K φ_j‖ / (‖K‖₁ ‖φ_j‖)`` for translations x, y, z and rotations x, y, z.
    rigid_residual : float
        Their maximum.
    n_negative, n_zero : int
        Eigenvalues of (K, M) below −δ and in [−δ, δ).
    zero_threshold : float
        δ (rad²/s²).
    rigid_body_hz : float
        Largest Rayleigh–Ritz frequency of the coordinates' rigid-body modes (Hz).
    n_negative_mass : int
        Negative diagonal entries of M.
    mass : float
        Total mass m from M_rr.
    centre_of_mass : ndarray, shape (3,)
        In the component frame.
    inertia : ndarray, shape (3, 3)
        Inertia tensor about the centre of mass.
    mass_isotropy_residual : float
        ``max|M_rr[:3, :3] − m I| / m``.
    mass_positive_definite : bool
        M (active DOFs) positive definite.
    warnings : tuple of str
        Human-readable findings; empty if the model looks right.
    errors : tuple of str
        Findings that make the model unusable (module docstring).
    kinds : tuple of str
        The kind of each error: ``"indefinite"``, ``"mechanism"`` or ``"mass"``.
    """

    source: str
    n_dof: int
    n_absent: int
    symmetry_residual_k: float
    symmetry_residual_m: float
    rigid_residuals: np.ndarray
    rigid_residual: float
    n_negative: int
    n_zero: int
    zero_threshold: float
    rigid_body_hz: float
    n_negative_mass: int
    mass: float
    centre_of_mass: np.ndarray
    inertia: np.ndarray
    mass_isotropy_residual: float
    mass_positive_definite: bool
    warnings: tuple[str, ...]
    errors: tuple[str, ...] = ()
    kinds: tuple[str, ...] = ()

    @property
    def ok(self) -> bool:
        """True if neither an error nor a warning was raised."""
        return not self.warnings and not self.errors


def _asymmetry(a: sp.csr_matrix) -> float:
    scale = float(np.abs(a.data).max(initial=0.0))
    diff = (a - a.T).tocsr()
    return float(np.abs(diff.data).max(initial=0.0)) / scale if scale > 0 else 0.0


def _counts(k: sp.csc_matrix, m: sp.csc_matrix, delta: float) -> tuple[int, int, str]:
    if not (m.diagonal() > 0).any():
        return -1, -1, "no mass"
    return counts_about_zero(k, m, delta)


def _mass_pd(m: sp.csc_matrix) -> bool:
    scale = float(np.abs(m.diagonal()).max(initial=0.0))
    if scale == 0.0:
        return False
    try:
        return sturm_count(m, sp.identity(m.shape[0], format="csc"), 1e-13 * scale) == 0
    except SolverError:
        return False


def _mechanism_error(fe: FEModel, k: sp.csr_matrix, m: sp.csr_matrix, n_zero: int,
                     delta: float, cond: Condensation | None) -> str:
    """The error for ``n_zero`` > 6 zero-energy modes: the disconnected parts, and the
    mechanisms within them (:func:`~cmsgen.fe.mechanisms.locate_mechanisms`)."""
    parts, n_parts = describe_parts(fe), len(connected_parts(fe))
    mech = "a mechanism or unrestrained massless DOFs"
    if n_zero > 6 * n_parts:
        try:
            found = locate_mechanisms(fe, k, m, n_zero, delta, cond)
        except (ModelError, SolverError, np.linalg.LinAlgError) as exc:
            found = f"not located ({exc})"
    else:
        found = ""
    found = f": {found}" if found else ""
    where = (f"disconnected parts ({parts})" + (f", and {mech}{found}" if n_zero > 6 * n_parts
                                                 else "")
             if parts else f"{mech} (K connects all its nodes){found}")
    return (f"{n_zero} zero-energy modes (> 6 rigid-body modes; "
            f"|f| <= {np.sqrt(delta) / (2 * np.pi):.2g} Hz): {where}")


def check_fe(fe: FEModel, *, rigid_tol: float = RIGID_TOL, rigid_hz: float = RIGID_HZ,
             symmetry_tol: float = 1e-8) -> FECheck:
    """Symmetry, rigid-body residual ``‖K Φ_r‖``, Sturm counts and M_rr (eq. II-4) of ``fe``.

    Parameters
    ----------
    fe : FEModel
        K, M (6n, 6n); absent DOFs are removed first.
    rigid_tol : float
        Rigid-body residual above which a free model is reported as wrongly ordered.
    rigid_hz : float
        Rigid-body cut-off f_c (Hz) of the zero-eigenvalue count (module docstring).
    symmetry_tol : float
        Relative asymmetry above which K or M is reported.

    Examples
    --------
    >>> from cmsgen.fe.frame import assemble_frame
    >>> from cmsgen.fe.material import Material
    >>> from cmsgen.fe.section import circular_tube
    >>> xyz = np.array([[0.0, 0, 0], [1, 0, 0], [1, 1, 0], [1, 1, 1]])
    >>> fe = assemble_frame(xyz, np.arange(1, 5), np.array([[0, 1], [1, 2], [2, 3]]),
    ...                     Material(E=7e10, rho=2700.0), circular_tube(0.05, 0.002))
    >>> c = check_fe(fe)
    >>> c.n_zero, c.n_negative, c.rigid_residual < 1e-12, c.warnings, c.errors
    (6, 0, True, (), ())
    """
    p = count_pencil(fe, rigid_hz)
    act, k, m, phi, cond, delta = p.rows, p.stiffness, p.mass, p.rigid, p.condensation, p.delta
    k_c, m_c = p.stiffness_c, p.mass_c
    sk, sm = _asymmetry(k), _asymmetry(m)
    rig = rigid_residuals(k, phi)
    worst = float(rig.max(initial=0.0))
    f_rigid = rigid_ritz_hz(k, m, phi)
    n_neg, n_zero, how = _counts(k_c.tocsc(), m_c.tocsc(), delta)
    n_neg_mass = int(np.sum(m.diagonal() < 0))
    mass, centre, inertia = mass_properties(rigid_body_mass(fe.mass, fe.coords))
    mrr_t = rigid_body_mass(fe.mass, fe.coords)[:3, :3]
    axes = ~np.all(fe.absent.reshape(-1, 6)[:, :3], axis=0)     # translations the model has
    if axes.any() and not axes.all():   # e.g. DMIG with ux only: the mass of those axes
        mass = float(np.mean(np.diag(mrr_t)[axes]))
    iso = (float(np.abs(mrr_t - mass * np.eye(3))[np.ix_(axes, axes)].max() / mass)
           if mass > 0 else float("inf"))
    m_pd = _mass_pd(m_c.tocsc())

    notes: list[str] = []
    errors: list[tuple[str, str]] = []
    if sk > symmetry_tol or sm > symmetry_tol:
        notes.append(f"K or M not symmetric (relative {max(sk, sm):.1e})")
    if n_neg > 0:
        errors.append(("indefinite", f"K not positive semi-definite: {n_neg} eigenvalue(s) of "
                       f"(K, M) below -{delta:.2g} rad²/s² (the rigid-body cut-off)"))
    if n_neg < 0:        # dense counts (Rayleigh quotients: as exact as Sturm's) are no fault
        notes.append(f"eigenvalue counts not computed ({how})")
    if worst > rigid_tol:
        res = f"K Φ_r residual {worst:.1e}"
        if n_neg != 0:          # indefinite, or no counts (no reliable factorisation)
            notes.append(f"{res}: rigid-body motions of the nodes strain the model")
        elif n_zero == 0:
            notes.append(f"no zero eigenvalue: the component is grounded (constrained DOFs) in "
                         f"its own matrices, so the {res} is no DOF-order test")
        elif n_zero < 6:
            notes.append(f"only {n_zero} zero eigenvalue(s) and {res}: the model is partly "
                         "constrained, or its DOF order or node coordinates are wrong")
        else:
            notes.append(f"{res}: DOF order or node coordinates probably wrong (rigid-body "
                         "motions of the nodes strain the model)")
    elif n_zero >= 6 and not f_rigid <= np.sqrt(delta) / (2 * np.pi):
        notes.append(f"{n_zero} zero eigenvalues but the rigid-body modes of the coordinates "
                     f"reach {f_rigid:.3g} Hz: they do not span the near-null space")
    if n_zero > 6 and n_neg == 0:    # an indefinite K's zeros are no diagnosis: it comes first
        errors.append(("mechanism", _mechanism_error(fe, k_c.tocsr(), m_c.tocsr(), n_zero,
                                                     delta, cond)))
    if n_neg_mass:
        errors.append(("mass", f"{n_neg_mass} negative diagonal entr"
                       f"{'y' if n_neg_mass == 1 else 'ies'} of M"))
    if not mass > 0:
        errors.append(("mass", f"total mass {mass:.3g} is not positive"))
    elif iso > 1e-6:
        notes.append(f"translational mass block is not m·I (relative {iso:.1e}): translations "
                     "and rotations probably mixed up")
    if not m_pd and mass > 0 and not n_neg_mass:
        errors.append(("mass", "M is not positive definite once its massless DOFs are "
                       "condensed (a massless combination of DOFs or a wrong mass matrix: "
                       "every eigen-solve refuses it)"))
    return FECheck(fe.source, int(act.size), int(fe.absent.sum()), sk, sm, rig, worst,
                   n_neg, n_zero, delta, f_rigid, n_neg_mass, mass, centre, inertia, iso, m_pd,
                   tuple(notes), tuple(e for _, e in errors), tuple(k for k, _ in errors))


def format_check(check: FECheck) -> list[str]:
    """A few summary lines of ``check`` for ``cmsgen check`` (errors, then warnings, last).

    Examples
    --------
    >>> import scipy.sparse as sp
    >>> fe = FEModel(sp.csr_matrix((6, 6)), sp.identity(6, format="csr"), np.array([1]),
    ...              np.zeros((1, 3)), source="point")
    >>> format_check(check_fe(fe))[2]
    'eigenvalues of (K, M): 6 zero, 0 negative (|f| <= 0.001 Hz); rigid-body residual K Φ_r 0.0e+00'
    """
    c = check
    principal = np.linalg.eigvalsh(c.inertia)
    lines = [
        f"{c.source}: {c.n_dof} DOFs"
        + (f" ({c.n_absent} slots of the 6-per-node layout hold none)" if c.n_absent else "")
        + f"; asymmetry K {c.symmetry_residual_k:.1e}, M {c.symmetry_residual_m:.1e}",
        f"mass {c.mass:.6g} kg, centre ({', '.join(f'{x:.4g}' for x in c.centre_of_mass)}) m, "
        f"principal inertias {', '.join(f'{x:.4g}' for x in principal)} kg m²",
        f"eigenvalues of (K, M): {c.n_zero} zero, {c.n_negative} negative (|f| <= "
        f"{np.sqrt(c.zero_threshold) / (2 * np.pi):.2g} Hz); rigid-body residual "
        f"K Φ_r {c.rigid_residual:.1e}",
    ]
    return lines + [f"error: {e}" for e in c.errors] + [f"warning: {w}" for w in c.warnings]
