"""Continuous uniform beam components for methods I and II (thesis IV-4-1, IV-6-1-1, IV-30).

A ``continuous = { type = "beam", … }`` component is a uniform beam on 0 ≤ x ≤ L along its
own x axis, clamped at x = 0 (node 1), spatially discretised by the assumed-modes method
with N closed-form admissible functions per family (``functions``):

    axial u = Σ a_k s_k,  torsion θx = Σ b_k s_k,   s_k(x) = sin((2k − 1)πx / 2L)
    bending (x–y: v = uy, θ = rz; x–z: w = uz, θ = −ry)   v = Σ c_k φ_k(x),
    φ_k = cosh β_k x − cos β_k x − σ_k (sinh β_k x − sin β_k x),  1 + cos β_kL cosh β_kL = 0
    Euler–Bernoulli: θ = v';   Timoshenko: θ = Σ d_k ψ_k independent, ψ_k = φ_k' / β_k,
    and the deflections x/L, φ_1 … φ_(N−1) (x/L: the shear deflection, v'(0) = γ(0) ≠ 0)

(φ_k the clamped-free eigenfunctions, σ_k = (cosh β_kL + cos β_kL)/(sinh β_kL + sin β_kL)).
Elastic energy (eq. IV-16), per bending plane ``EIz θ'² + ky G A (v' − θ)²`` (Timoshenko)
or ``EIz v''²`` (Euler–Bernoulli), plus ``EA u'² + GJ θx'²``; kinetic energy (eq. IV-30)
with a P-point Gauss–Legendre rule (``points``), i.e. point masses at the Gauss points
(IV-6-1-3: the integration scheme becomes the summation scheme of IV-31):

    m_p = w_p diag(ρA, ρA, ρA, ρIp, r ρIy, r ρIz),   r = 1 (Timoshenko), 0 (Euler–Bernoulli)

so that methods I and II take the body as ``P`` lumped points: ``T = ½ Σ_p m_p |V_p|²``
and ``K_ηη = Σ_p w_p Bᵀ D B``. The component modes are the ``modes.normal`` lowest
clamped (fixed-interface) Ritz modes ``K x = λ M x`` of the functions, mass-normalised.
Euler–Bernoulli converges to ``ω_k = (β_kL)² √(EI / ρAL⁴)``; Timoshenko carries the same
shear and rotary inertia as the ``beam`` FE element (:mod:`cmsgen.fe.beam`); without
x/L every deflection function has φ_k'(0) = 0 and the shear strain at the clamp is forced
to zero (convergence ∝ 1/N instead of ≈ N⁻³). P ≥ N is required (positive mass); P ≥ 2N
avoids the spurious soft modes of an under-integrated stiffness (docs/convergence.md).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from cmsgen.errors import InputError
from cmsgen.fe.material import Material, material_from_spec
from cmsgen.fe.section import Section, section_from_spec
from cmsgen.model.component_def import ComponentDef
from cmsgen.model.structure import Structure
from cmsgen.spec import join

__all__ = ["ContinuousBeam", "RitzBeam", "beam_modes", "cantilever_roots", "cantilever_shapes",
           "continuous_beam", "ritz_beam"]


@dataclass(frozen=True)
class ContinuousBeam:
    """A uniform continuous beam component: geometry, material, section and discretisation.

    Examples
    --------
    >>> b = ContinuousBeam(2.0, Material(E=7e10, rho=2700.0), Section(1e-4, 1e-9, 1e-9, 2e-9),
    ...                    "timoshenko", 4, 10)
    >>> b.timoshenko
    True
    """

    length: float
    material: Material
    section: Section
    theory: str = "euler-bernoulli"
    functions: int = 6
    points: int = 20

    @property
    def timoshenko(self) -> bool:
        """True for Timoshenko theory (shear deformation and rotary inertia)."""
        return self.theory == "timoshenko"


@dataclass(frozen=True)
class RitzBeam:
    """The admissible functions at the Gauss points and the integrated energies.

    ``x`` (P,) Gauss points, ``point_mass`` (6P,) the diagonal of m_p, ``shapes`` (6P, nf)
    the nodal motions (ux … rz) of every function at every point, ``stiffness`` (nf, nf)
    ``K = Σ_p w_p Bᵀ D B`` (module docstring).
    """

    x: np.ndarray
    point_mass: np.ndarray
    shapes: np.ndarray
    stiffness: np.ndarray


def cantilever_roots(n: int) -> np.ndarray:
    """β_kL, k = 1 … n: roots of ``1 + cos βL cosh βL = 0`` (clamped-free beam), (n,).

    Root k is bracketed by ((k − 1)π, kπ) for ``cos z + 1/cosh z``.

    Examples
    --------
    >>> np.round(cantilever_roots(3), 6).tolist()
    [1.875104, 4.694091, 7.854757]
    """
    def g(z: float) -> float:
        return float(np.cos(z) + 2.0 * np.exp(-z) / (1.0 + np.exp(-2.0 * z)))

    from scipy.optimize import brentq  # on first use (scipy.optimize: 0.2 s to import)

    return np.array([brentq(g, (k - 1) * np.pi, k * np.pi, xtol=1e-15, rtol=1e-15)
                     for k in range(1, n + 1)])


def cantilever_shapes(x: np.ndarray, length: float, n: int
                      ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """φ_k(x), φ_k'(x), φ_k''(x) (each (P, n)) of the clamped-free eigenfunctions.

    Evaluated without cancellation: ``cosh z − σ sinh z = A + B``, ``sinh z − σ cosh z =
    A − B`` with ``A = ½(1 − σ)eᶻ``, ``B = ½(1 + σ)e⁻ᶻ`` and ``1 − σ`` formed in closed
    form; normalised so that ``∫₀ᴸ φ_k² dx = L`` (``φ_k(L) = 2(−1)^(k+1)``).

    Examples
    --------
    >>> f, d1, d2 = cantilever_shapes(np.array([0.0, 1.0]), 1.0, 2)
    >>> np.round(f[1], 9).tolist(), bool(np.allclose(d2[1], 0.0, atol=1e-9))  # tip: no moment
    ([2.0, -2.0], True)
    """
    bl = cantilever_roots(n)
    beta = bl / length
    z = np.outer(np.asarray(x, dtype=float), beta)
    e = np.exp(-bl)
    den = 1.0 - e * e + 2.0 * np.sin(bl) * e                   # 2 sinh(βL) (1 + …) e^(−βL)
    one_m = (np.sin(bl) - np.cos(bl) - e) * 2.0 * e / den      # 1 − σ
    sigma = 1.0 - one_m
    a = 0.5 * one_m * np.exp(z)
    b = 0.5 * (1.0 + sigma) * np.exp(-z)
    s, c = np.sin(z), np.cos(z)
    f = a + b - c + sigma * s
    d1 = beta * (a - b + s + sigma * c)
    d2 = beta**2 * (a + b + c - sigma * s)
    return f, d1, d2


def continuous_beam(component: ComponentDef, structure: Structure) -> ContinuousBeam:
    """The :class:`ContinuousBeam` of a continuous component (its ``continuous`` table).

    Raises :class:`InputError` (key ``component.NAME.continuous.points``) when fewer
    integration points than functions would leave the mass matrix singular.

    Examples
    --------
    >>> from pathlib import Path
    >>> from cmsgen.model.component_def import Damping, ModeSpec
    >>> table = {"type": "beam", "length": 2.0, "material": {"E": 7e10, "rho": 2700.0},
    ...          "section": {"type": "circular_tube", "outer_diameter": 0.05,
    ...                      "thickness": 0.002}, "functions": 4, "points": 3}
    >>> c = ComponentDef("boom", {}, ModeSpec(), Damping(), Path("."), table)
    >>> continuous_beam(c, Structure("s", "boom", {"boom": c}, ()))
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: component.boom.continuous.points: must be >= functions = 4, got 3
    """
    t = component.continuous
    where = join(join("component", component.name), "continuous")
    if t is None:
        raise InputError("is not a continuous component", key=where)
    n, p = int(t.get("functions", 6)), int(t.get("points", 20))
    if p < n:
        raise InputError(f"must be >= functions = {n}, got {p}", key=join(where, "points"))
    return ContinuousBeam(float(t["length"]),
                          material_from_spec(t["material"], join(where, "material"),
                                             structure.materials),
                          section_from_spec(t["section"], join(where, "section"),
                                            structure.sections),
                          str(t.get("theory", "euler-bernoulli")), n, p)


def ritz_beam(beam: ContinuousBeam) -> RitzBeam:
    """Functions at the Gauss points, point masses and stiffness (module docstring).

    Function order: axial, torsion, x–y deflection, x–z deflection (N each), then for
    Timoshenko the x–y and x–z rotation fields (N each): nf = 4N or 6N.

    Examples
    --------
    >>> b = ContinuousBeam(1.0, Material(E=1.0, rho=1.0), Section(1.0, 1.0, 1.0, 1.0), points=8)
    >>> r = ritz_beam(b)
    >>> r.shapes.shape, round(float(r.point_mass[0::6].sum()), 12)       # 6P × 4N, mass ρAL
    ((48, 24), 1.0)
    """
    n, L, mat, sec = beam.functions, beam.length, beam.material, beam.section
    g, w = np.polynomial.legendre.leggauss(beam.points)
    x, w = 0.5 * L * (g + 1.0), 0.5 * L * w
    P = x.size
    gam = (2.0 * np.arange(1, n + 1) - 1.0) * np.pi / (2.0 * L)
    s, ds = np.sin(np.outer(x, gam)), gam * np.cos(np.outer(x, gam))
    f, d1, d2 = cantilever_shapes(x, L, n)
    if beam.timoshenko:                     # the shear deflection x/L, then φ_1 … φ_(N−1)
        psi, dpsi = d1 / (cantilever_roots(n) / L), d2 / (cantilever_roots(n) / L)
        f = np.hstack([x[:, None] / L, f[:, :-1]])
        d1 = np.hstack([np.full((P, 1), 1.0 / L), d1[:, :-1]])
    sizes = [n] * (6 if beam.timoshenko else 4)
    start = np.concatenate([[0], np.cumsum(sizes)])
    blk = [slice(int(start[k]), int(start[k + 1])) for k in range(len(sizes))]
    nf = int(start[-1])
    shapes = np.zeros((6 * P, nf))
    shapes[0::6, blk[0]], shapes[3::6, blk[1]] = s, s
    shapes[1::6, blk[2]], shapes[2::6, blk[3]] = f, f
    E, G, rho = mat.E, mat.shear_modulus, mat.rho
    # strain rows per point: u', θx', and per plane curvature (+ shear strain for Timoshenko)
    strains = [(ds, blk[0], E * sec.A), (ds, blk[1], G * sec.J)]
    if beam.timoshenko:
        shapes[5::6, blk[4]], shapes[4::6, blk[5]] = psi, -psi
        for defl, rot, EI, k in ((blk[2], blk[4], E * sec.Iz, sec.ky),
                                 (blk[3], blk[5], E * sec.Iy, sec.kz)):
            strains.append((dpsi, rot, EI))
            gamma = np.zeros((P, nf))
            gamma[:, defl], gamma[:, rot] = d1, -psi
            strains.append((gamma, slice(None), k * G * sec.A))
    else:
        shapes[5::6, blk[2]], shapes[4::6, blk[3]] = d1, -d1
        strains += [(d2, blk[2], E * sec.Iz), (d2, blk[3], E * sec.Iy)]
    stiff = np.zeros((nf, nf))
    for b, cols, d in strains:
        full = np.zeros((P, nf))
        full[:, cols] = b
        stiff += d * full.T @ (w[:, None] * full)
    r = 1.0 if beam.timoshenko else 0.0
    dens = rho * np.array([sec.A, sec.A, sec.A, sec.Ip, r * sec.Iy, r * sec.Iz])
    return RitzBeam(x, np.outer(w, dens).ravel(), shapes, 0.5 * (stiff + stiff.T))


def beam_modes(ritz: RitzBeam, normal: int | None) -> tuple[np.ndarray, np.ndarray]:
    """Lowest ``normal`` (all: None) clamped Ritz modes: shapes (6P, m) and ω² (m,).

    ``K x = λ M x`` with ``M = Sᵀ diag(m_p) S`` (S = ``ritz.shapes``), ``xᵀ M x = 1``.

    Examples
    --------
    >>> b = ContinuousBeam(1.0, Material(E=1.0, rho=1.0), Section(1.0, 1.0, 1.0, 1.0))
    >>> phi, lam = beam_modes(ritz_beam(b), 6)       # torsion, axial π/2, bending 1.8751²
    >>> phi.shape, np.round(np.sqrt(lam), 4).tolist()
    ((120, 6), [0.6888, 1.5708, 2.0665, 3.4442, 3.516, 3.516])
    """
    s = ritz.shapes
    mass = s.T @ (ritz.point_mass[:, None] * s)
    nf = s.shape[1]
    m = nf if normal is None else min(normal, nf)
    lam, vec = sla.eigh(ritz.stiffness, 0.5 * (mass + mass.T), subset_by_index=[0, m - 1])
    return s @ vec, lam

