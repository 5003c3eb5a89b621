"""The low-order eigen-solve: Jacobi scaling inside the solve, rigid modes at 0, indefinite K."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import scipy.linalg as sla
from hypothesis import given, settings
from hypothesis import strategies as st

from cmsgen.errors import IndefiniteError
from cmsgen.model.loader import load_structure
from cmsgen.synthesis.reduced import synthesise
from cmsgen.synthesis.solve import deflated_eigh, reduced_eigen, scaled_eigh
from profiles import examples

from structures import MODELS


@pytest.fixture(scope="module")
def platform():
    return synthesise(load_structure(MODELS / "platform_with_panels.toml"))


def test_scaled_solve_keeps_the_coordinates(platform):
    e = reduced_eigen(platform)
    x, k, m = e.vectors, platform.stiffness, platform.mass
    # the vectors are in the physical coordinates q: mass-normalised to ≈ ε cond(D M D)
    # (cond 2.8e10 here, so ≈ 6e-6)
    bound = np.finfo(float).eps * e.cond_mass_scaled
    np.testing.assert_allclose(x.T @ m @ x, np.eye(platform.n_dof), atol=2 * bound)
    lam = sla.eigh(k, m, eigvals_only=True)           # oracle: the unscaled problem
    flex = slice(6, None)
    # both solves err by ≈ ε cond relative on the flexible eigenvalues (measured 1.1e-6)
    np.testing.assert_allclose(e.eigenvalues[flex], lam[flex], rtol=2 * bound)
    np.testing.assert_array_equal(e.frequencies_hz[:6], 0.0)
    assert e.cond_mass_scaled < e.cond_mass


def test_indefinite_low_order_model_names_a_coordinate(platform):
    j = platform.labels.index("panel_left:normal:3")
    k = platform.stiffness.copy()
    k[j, j] = -10.0 * k[j, j]
    bad = dataclasses.replace(platform, stiffness=k)
    assert sla.eigh(k, platform.mass, eigvals_only=True)[0] < -1.0     # oracle
    with pytest.raises(IndefiniteError, match="low-order model") as info:
        reduced_eigen(bad)
    assert info.value.location == "generalised coordinate panel_left:normal:3"


@pytest.mark.parametrize("e_pa, rho", [(7.2e10, 2700.0), (1e13, 1.0)],
                         ids=["aluminium", "stiff-and-light"])
def test_rigid_modes_of_a_stiff_structure_are_round_off(tmp_path, e_pa, rho):
    """K_j formed from stiff FE models carries round-off ∝ ‖K_j‖ into the rigid-body rows of
    the low-order model (eigen_roundoff): with E/ρ 3.75e5 times aluminium's the six rigid
    modes are still 0 Hz, not an IndefiniteError, and the flexible frequencies follow the
    exact scaling f ∝ √(E/ρ) of the same structure (oracle: the aluminium solve)."""
    text = (MODELS / "platform_with_panels.toml").read_text()
    assert "E = 7.2e10" in text and "rho = 2700.0" in text
    path = tmp_path / "s.toml"
    path.write_text(text.replace("E = 7.2e10", f"E = {e_pa!r}")
                        .replace("rho = 2700.0", f"rho = {rho!r}"))
    e = reduced_eigen(synthesise(load_structure(path)))
    ref = reduced_eigen(synthesise(load_structure(MODELS / "platform_with_panels.toml")))
    f, f_ref = e.frequencies_hz, ref.frequencies_hz
    np.testing.assert_array_equal(f[:6], 0.0)
    assert f[6] > 0.0
    scale = np.sqrt((e_pa / rho) / (7.2e10 / 2700.0))
    # each solve errs by up to c ε cond(D M D) relative, c ≈ 3 (backward errors of LAPACK's
    # Cholesky and tridiagonal reduction); two solves, and the scaling is exact; modes
    # 7-36 (the model's useful band). The top of the low-order spectrum (modes 73-79, its
    # constraint-mode end) moves by up to 1.5 % between the two: not bounded here (see
    # docs/performance.md, issue 18).
    flex = slice(6, 36)
    np.testing.assert_allclose(f[flex], scale * f_ref[flex],
                               rtol=6 * np.finfo(float).eps * ref.cond_mass_scaled)


HEAVY = """
name = "heavy"
root = "mast"

[component.mast]
modes = {{ set = "constraint", normal = 6 }}
fe = {{ generator = "beam", length = 10.0, elements = 10, material = "al", section = "tube" }}

[component.arm]
modes = {{ set = "fixed", normal = 4 }}
fe = {{ generator = "beam", length = 4.0, elements = 8, material = "al", section = "tube" }}

[material.al]
E = 7.2e10
rho = 2700.0

[section.tube]
type = "circular_tube"
outer_diameter = 0.1
thickness = 0.002

[boundary]
clamped = [1]

[[attach]]
name = "arm"
component = "arm"
parent = "mast"
parent_node = 11
node = 1
orientation = {{ sequence = "zyx", angles = [90, 0, 0] }}
free_axes = ["z"]

[[payload]]
instance = "arm"
node = 9
mass = {mass}
"""


@pytest.mark.parametrize("mass", [1.0, 1e7, 1e11], ids=["1kg", "1e7kg", "1e11kg"])
def test_a_heavy_payload_keeps_every_coordinate(tmp_path, recwarn, mass):
    """A payload 1e11 kg on a 20 kg structure: unit-mass modal coordinates beside 1.6e12 kg m²
    of arm rotation (cond(M) 2.6e25 as assembled, 1.4e14 Jacobi-scaled) carry mass — none is
    condensed as massless (they were, silently, at MASSLESS_TOL 1e-12 of the largest), every
    mode of the low-order model is there, and its flexible frequencies follow the Ritz bound
    of the global FE model (to the solve's ~cond ε, for which a warning is shown)."""
    from cmsgen.api.fe import solve_global
    from cmsgen.assembly.global_fe import assemble_global

    path = tmp_path / "s.toml"
    path.write_text(HEAVY.format(mass=mass))
    s = load_structure(path)
    rm = synthesise(s)
    e = reduced_eigen(rm)
    assert e.eigenvalues.size == rm.n_dof
    fe = solve_global(assemble_global(s), 8).frequencies_hz
    f = e.frequencies_hz[:8]
    flex = fe > 0.0
    rtol = max(1e-9, 10 * e.cond_mass_scaled * np.finfo(float).eps)
    assert np.all(f[flex] >= fe[flex] * (1 - rtol))
    np.testing.assert_allclose(f[flex], fe[flex], rtol=5e-3)      # 4 + 6 modes, the 8 lowest
    warned = [w for w in recwarn if "ill-conditioned" in str(w.message)]
    assert bool(warned) == (e.cond_mass_scaled > 1e13)


@settings(max_examples=examples(40))
@given(n=st.integers(3, 12), n_r=st.integers(1, 6), seed=st.integers(0, 2**32 - 1))
def test_deflated_solve_is_the_full_solve_of_a_well_conditioned_pencil(n, n_r, seed):
    """K zero on n_r scattered coordinates (rigid-body and joint coordinates): the deflated
    modes satisfy K X = M X Λ and Xᵀ M X = I to round-off, the zeros are exact, and the
    flexible eigenvalues are the full pencil's (cond M ≤ ~1e3 here)."""
    rng = np.random.default_rng(seed)
    n_r = min(n_r, n - 1)
    a = rng.standard_normal((n, n))
    m = a @ a.T + n * np.eye(n)
    b = rng.standard_normal((n - n_r, n - n_r))
    r = rng.permutation(n)[:n_r]
    f = np.setdiff1d(np.arange(n), r)
    k = np.zeros((n, n))
    k[np.ix_(f, f)] = b @ b.T + np.eye(n - n_r)
    lam, x, cond, _ = deflated_eigh(k, m)
    assert np.all(lam[:n_r] == 0.0) and np.all(lam[n_r:] > 0.0)
    scale = np.abs(k).max() + np.abs(m).max() * lam.max()
    tol = 100 * n * np.finfo(float).eps * cond
    assert np.abs(k @ x - m @ x * lam).max() <= tol * scale
    np.testing.assert_allclose(x.T @ m @ x, np.eye(n), atol=tol)
    full, *_ = scaled_eigh(k, m)
    np.testing.assert_allclose(lam[n_r:], full[n_r:], rtol=tol)


BOOM = """name = "boom"
root = "boom"
[component.boom]
fe = {{ generator = "beam", length = 6.0, elements = {n}, theory = "euler-bernoulli", \
material = {{ E = 7.2e10, rho = 2700.0 }}, \
section = {{ type = "circular_tube", outer_diameter = 0.05, thickness = 0.002 }} }}
modes = {{ set = "fixed", normal = "all" }}
[boundary]
clamped = [1]
"""


@pytest.mark.parametrize(("elements", "before"), [(80, 4.3e-8), (160, 4.0e-6)],
                         ids=["80-elements", "160-elements"])
def test_every_mode_kept_gives_the_global_fe_low_modes(tmp_path, elements, before):
    """A clamped Euler–Bernoulli boom with every fixed-interface mode kept: model D is the FE
    model in another basis, λ_max/λ_1 ≈ 1e10 … 2e11. Its eigh resolved λ_1 only to
    ε λ_max: the first bending pair ``before`` off fe-eig's (shift-inverted) pairs and split
    by as much (160 elements: 1.36340743 and 1.36341287 Hz); its pairs below √(λ_max λ_1)
    are now solved shift-inverted too (1.4e-8; fe-eig's own floor is about 1e-8)."""
    from cmsgen import api

    path = tmp_path / "boom.toml"
    path.write_text(BOOM.format(n=elements))
    ref = api.fe_eig(path, 4).result.frequencies_hz
    e = reduced_eigen(synthesise(load_structure(path)))
    got = e.frequencies_hz[:4]
    assert np.abs(got / ref - 1.0).max() < min(before / 2, 3e-8)
    x, m = e.vectors, e.model.mass
    assert np.abs(x.T @ m @ x - np.eye(x.shape[1])).max() < 1e-10
