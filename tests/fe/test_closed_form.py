"""Beam finite elements against closed-form natural frequencies.

Straight beams along x decouple into axial (ux), torsion (rx) and two bending planes
((uy, rz), (uz, ry)); each is checked on its own DOFs after removing the constrained ones.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg as sl
import scipy.optimize as so

from cmsgen.errors import ModelError
from cmsgen.fe.frame import assemble_frame
from cmsgen.fe.material import Material
from cmsgen.fe.section import Section, circular_tube

STEEL = Material(E=2.1e11, rho=7850.0, nu=0.3)
L = 1.5
#: Euler–Bernoulli cantilever roots of cos(bL) cosh(bL) = -1
BL = [1.875104068711961, 4.694091132974175, 7.854757438237613, 10.99554073487547,
      14.13716839104647]


def _pencil(n_el: int, section: Section, dofs: list[int], clamp: str,
            length: float = L, material: Material = STEEL,
            theory: str = "timoshenko") -> tuple[np.ndarray, np.ndarray]:
    """K, M (dense) on local DOFs ``dofs`` of every node; clamp 'root' or 'pinned'."""
    n = n_el + 1
    coords = np.column_stack([np.linspace(0, length, n), np.zeros(n), np.zeros(n)])
    fe = assemble_frame(coords, np.arange(n), np.column_stack([np.arange(n_el),
                                                               np.arange(1, n)]),
                        material, section, theory=theory)
    keep = (6 * np.arange(n)[:, None] + np.array(dofs)).ravel()
    if clamp == "root":
        keep = keep[len(dofs):]
    else:                              # pinned-pinned: drop translation (first DOF) at both ends
        keep = keep[(keep != dofs[0]) & (keep != 6 * (n - 1) + dofs[0])]
    return fe.stiffness[keep][:, keep].toarray(), fe.mass[keep][:, keep].toarray()


def _frequencies(n_el: int, section: Section, dofs: list[int], clamp: str,
                 length: float = L, material: Material = STEEL,
                 theory: str = "timoshenko") -> np.ndarray:
    """Frequencies (Hz) on local DOFs ``dofs`` of every node; clamp 'root' or 'pinned'."""
    K, M = _pencil(n_el, section, dofs, clamp, length, material, theory)
    return np.sqrt(sl.eigh(K, M, eigvals_only=True)) / (2 * np.pi)


SLENDER = Section(A=1e-4, Iy=2e-12, Iz=8e-12, J=1e-11)  # r/L < 2e-4: rotary, shear negligible


@pytest.mark.parametrize(("dofs", "inertia"), [([1, 5], "Iz"), ([2, 4], "Iy")],
                         ids=["xy-plane", "xz-plane"])
def test_cantilever_bending_first_five(dofs, inertia) -> None:
    f = _frequencies(40, SLENDER, dofs, "root")[:5]
    EI = STEEL.E * getattr(SLENDER, inertia)
    exact = np.array(BL) ** 2 / (2 * np.pi * L**2) * np.sqrt(EI / (STEEL.rho * SLENDER.A))
    np.testing.assert_allclose(f, exact, rtol=5e-4)


def _timoshenko_simply_supported(n: int, section: Section, length: float) -> float:
    """Lower root of (ρAω² − kGAα²)(ρIω² − EIα² − kGA) = (kGAα)², α = nπ/L (Hz)."""
    E, rho = STEEL.E, STEEL.rho
    A, I, kga = section.A, section.Iz, section.ky * STEEL.shear_modulus * section.A
    a = n * np.pi / length
    c2, c1 = rho * A * rho * I, -(rho * A * (E * I * a**2 + kga) + rho * I * kga * a**2)
    c0 = kga * a**2 * (E * I * a**2 + kga) - (kga * a) ** 2
    w2 = (-c1 - np.sqrt(c1**2 - 4 * c2 * c0)) / (2 * c2)
    return float(np.sqrt(w2) / (2 * np.pi))


STOCKY = circular_tube(0.3, 0.15)               # solid, L/D = 5
STOCKY_L = 1.5


def test_timoshenko_correction_on_stocky_beam() -> None:
    f = _frequencies(60, STOCKY, [1, 5], "pinned", STOCKY_L)[:4]
    exact = np.array([_timoshenko_simply_supported(n, STOCKY, STOCKY_L) for n in range(1, 5)])
    np.testing.assert_allclose(f, exact, rtol=1e-3)
    a = np.arange(1, 5) * np.pi / STOCKY_L
    euler = a**2 * np.sqrt(STEEL.E * STOCKY.Iz / (STEEL.rho * STOCKY.A)) / (2 * np.pi)
    assert np.all(f < 0.97 * euler)             # the correction is large and captured
    assert np.all(np.diff(f / euler) < 0)       # and grows with mode number


@pytest.mark.parametrize("dofs", [[1, 5], [2, 4]], ids=["xy-plane", "xz-plane"])
def test_euler_bernoulli_theory_on_the_stocky_beam(dofs) -> None:
    """theory = "euler-bernoulli" on the beam where shear and rotary inertia take > 3 %:
    the Euler–Bernoulli pinned-pinned values α² √(EI/ρA) / 2π, to the O(h⁴) of the
    Hermite element, whose consistent-mass error is (α h)⁴ / 720 in λ, half that in f
    (a large shear coefficient alone keeps the rotary inertia)."""
    f = _frequencies(60, STOCKY, dofs, "pinned", STOCKY_L, theory="euler-bernoulli")[:4]
    a = np.arange(1, 5) * np.pi / STOCKY_L
    euler = a**2 * np.sqrt(STEEL.E * STOCKY.Iz / (STEEL.rho * STOCKY.A)) / (2 * np.pi)
    # (plus the dense solve's round-off, ~1e-9 of the lowest mode)
    np.testing.assert_allclose(f / euler - 1.0, (a * STOCKY_L / 60) ** 4 / 1440, rtol=0.02,
                               atol=2e-9)
    rigid_shear = Section(STOCKY.A, STOCKY.Iy, STOCKY.Iz, STOCKY.J, 1e12, 1e12)
    g = _frequencies(60, rigid_shear, dofs, "pinned", STOCKY_L)[:4]
    assert np.all(g < (1.0 - 1e-3) * euler)     # rotary inertia left: not Euler–Bernoulli


def test_unknown_theory_is_refused() -> None:
    with pytest.raises(ModelError, match="theory must be one of timoshenko, euler-bernoulli"):
        _pencil(2, STOCKY, [1, 5], "root", theory="rayleigh")


def _timoshenko_cantilever_roots(section: Section, length: float, count: int) -> np.ndarray:
    """Cantilever Timoshenko frequencies (Hz): det of the clamped-free 4x4 system = 0."""
    E, G, rho = STEEL.E, STEEL.shear_modulus, STEEL.rho
    A, I, kga = section.A, section.Iz, section.ky * G * section.A

    def det(w: float) -> float:
        # w(x) = Σ c e^{λx}, ψ = Σ c h(λ) e^{λx}, from kGA(w'' − ψ') + ρAω²w = 0,
        # EIψ'' + kGA(w' − ψ) + ρIω²ψ = 0 → quartic in λ
        p4, p2 = E * I * kga, (rho * I * w**2 * kga + E * I * rho * A * w**2)
        p0 = rho * A * w**2 * (rho * I * w**2 - kga)
        lam2 = np.roots([p4, p2, p0]).astype(complex)
        lam = np.concatenate([np.sqrt(lam2), -np.sqrt(lam2)])
        h = (kga * lam**2 + rho * A * w**2) / (kga * lam)    # ψ = h w
        ends = np.exp(lam * length)
        rows = np.array([np.ones(4), h,                        # w(0) = 0, ψ(0) = 0
                         E * I * h * lam * ends,               # M(L) = EI ψ'(L) = 0
                         kga * (lam - h) * ends])              # V(L) = kGA(w' − ψ) = 0
        d = np.linalg.det(rows / np.abs(rows).max(axis=1, keepdims=True))
        return float(d.real if abs(d.real) > abs(d.imag) else d.imag)

    grid = np.linspace(1.0, 2 * np.pi * 6000.0, 6000)
    vals = np.array([det(w) for w in grid])
    roots = [so.brentq(det, grid[i], grid[i + 1]) for i in np.flatnonzero(
        np.sign(vals[:-1]) * np.sign(vals[1:]) < 0)]
    return np.array(roots[:count]) / (2 * np.pi)


def test_timoshenko_cantilever_transcendental() -> None:
    f = _frequencies(60, STOCKY, [1, 5], "root", STOCKY_L)[:3]
    exact = _timoshenko_cantilever_roots(STOCKY, STOCKY_L, 3)
    np.testing.assert_allclose(f, exact, rtol=1e-3)


def test_axial_bar() -> None:
    f = _frequencies(100, SLENDER, [0], "root")[:5]
    n = np.arange(1, 6)
    exact = (2 * n - 1) / (4 * L) * np.sqrt(STEEL.E / STEEL.rho)
    np.testing.assert_allclose(f, exact, rtol=5e-3)
    assert np.all(f > exact)                    # consistent mass: upper bounds


def test_torsion_shaft() -> None:
    tube = circular_tube(0.05, 0.004)
    f = _frequencies(100, tube, [3], "root")[:5]
    n = np.arange(1, 6)
    exact = (2 * n - 1) / (4 * L) * np.sqrt(STEEL.shear_modulus * tube.J /
                                            (STEEL.rho * tube.Ip))
    np.testing.assert_allclose(f, exact, rtol=5e-3)


TINY = Section(A=1e-2, Iy=1e-14, Iz=1e-14, J=2e-14)   # rotary inertia and shear negligible
EPS = np.finfo(float).eps


def _exact_tiny(dofs: list[int], mode: int) -> float:
    if dofs == [1, 5]:
        return BL[mode] ** 2 / (2 * np.pi * L**2) * np.sqrt(STEEL.E * TINY.Iz /
                                                           (STEEL.rho * TINY.A))
    return (2 * mode + 1) / (4 * L) * np.sqrt(
        (STEEL.E if dofs == [0] else STEEL.shear_modulus) / STEEL.rho)


def _lumped_bending(K: np.ndarray, M: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A wrong (lower-order) element: row-sum lumped translational mass, no rotary inertia,
    rotations condensed out of K. Its bending frequencies converge as O(h²), not O(h⁴)."""
    t, r = np.arange(0, K.shape[0], 2), np.arange(1, K.shape[0], 2)
    kc = K[np.ix_(t, t)] - K[np.ix_(t, r)] @ np.linalg.solve(K[np.ix_(r, r)], K[np.ix_(r, t)])
    return kc, np.diag(M[np.ix_(t, t)].sum(axis=1))


def _observed_rates(dofs: list[int], mode: int, element=None) -> np.ndarray:
    """Observed orders log2(e_h / e_h/2) on meshes of 4 … 32 elements, round-off excluded.

    The computed eigenvalue λ of (K, M) carries a rounding error |Δλ|/λ ≲ ε·κ with the
    componentwise condition number κ = xᵀ|K|x / xᵀKx + xᵀ|M|x / xᵀMx (x its mode): entries
    of K and M are known to ε of their size, and a smooth bending mode's strain energy is a
    cancellation of entries ~ EI/h³ (κ grows as h⁻⁴: 4e6 at 32 elements for the first
    bending mode, so ε·κ ≈ 1e-9 against a discretisation error of 7e-9). A mesh counts only
    when its frequency error exceeds 1e3·ε·κ (the frequency's relative error is half the
    eigenvalue's), so the error measured is the discretisation error to 0.1 %; at least two
    rates must remain.
    """
    exact = _exact_tiny(dofs, mode)
    err = []
    for n_el in (4, 8, 16, 32):
        K, M = _pencil(n_el, TINY, dofs, "root")
        if element is not None:
            K, M = element(K, M)
        lam, x = sl.eigh(K, M)
        v = x[:, mode]
        kappa = v @ np.abs(K) @ v / (v @ K @ v) + v @ np.abs(M) @ v / (v @ M @ v)
        e = abs(np.sqrt(lam[mode]) / (2 * np.pi) / exact - 1)
        if e > 1e3 * EPS * kappa:
            err.append(e)
    assert len(err) >= 3, err
    err = np.array(err)
    assert np.all(np.diff(err) < 0)
    return np.log2(err[:-1] / err[1:])


@pytest.mark.parametrize(("dofs", "mode", "order"), [
    ([1, 5], 0, 4.0), ([1, 5], 2, 4.0), ([0], 0, 2.0), ([3], 1, 2.0),
], ids=["bending-1", "bending-3", "axial-1", "torsion-2"])
def test_h_convergence(dofs, mode, order) -> None:
    rates = _observed_rates(dofs, mode)
    assert np.all(np.abs(rates - order) < 0.35), rates


@pytest.mark.parametrize("mode", [0, 2], ids=["bending-1", "bending-3"])
def test_h_convergence_rejects_a_lower_order_element(mode) -> None:
    """The rate check can fail: a lumped-mass beam element gives O(h²), outside 4 ± 0.35."""
    rates = _observed_rates([1, 5], mode, _lumped_bending)
    assert np.all(np.abs(rates - 4.0) > 0.35), rates
    assert abs(rates[-1] - 2.0) < 0.35, rates


def test_h_convergence_shear_dominated() -> None:
    """Elements much shorter than the depth: the interdependent element tends to O(h²)."""
    exact = _timoshenko_simply_supported(2, STOCKY, STOCKY_L)
    err = np.array([abs(_frequencies(m, STOCKY, [1, 5], "pinned", STOCKY_L)[1] / exact - 1)
                    for m in (15, 30, 60)])
    rates = np.log2(err[:-1] / err[1:])
    assert np.all(np.abs(rates - 2.0) < 0.1), rates
