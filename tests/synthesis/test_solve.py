"""The low-order eigen-solve: Jacobi scaling inside the solve, rigid modes at 0, indefinite K."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import scipy.linalg as sla

from cmsgen.errors import IndefiniteError
from cmsgen.model.loader import load_structure
from cmsgen.synthesis.reduced import synthesise
from cmsgen.synthesis.solve import reduced_eigen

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
