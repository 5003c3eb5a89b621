"""Method III linearisation about any configuration (chapter IV, ``--at NAME:AXIS=DEG``)."""

from __future__ import annotations

from dataclasses import replace

import casadi as ca
import numpy as np
import pytest
import scipy.linalg as sla

from cmsgen.errors import ModelError
from cmsgen.geometry.rotations import dcm, elementary
from cmsgen.symbolic import build_model
from cmsgen.symbolic.linearise import configuration, linearise

N_RIGID = 7          # 6 free-floating + 1 free joint axis


def _elastic_eigs(m: np.ndarray, k: np.ndarray) -> np.ndarray:
    return sla.eigh(k, m, eigvals_only=True)[N_RIGID:]


@pytest.mark.parametrize("deg", [90.0, -37.0], ids=["90deg", "-37deg"])
def test_turned_joint_equals_turned_nominal_orientation(fe, deg: float) -> None:
    c_nom = dcm("zyx", [30, -20, 50])
    bodies = fe.platform_and_panel(orientation=c_nom)
    model = build_model(bodies)
    lin = linearise(model, configuration(model, {"panel:x": deg}))
    turned = fe.platform_and_panel(orientation=c_nom @ elementary("x", np.deg2rad(deg)))
    lin_t = linearise(build_model(turned))
    lam = _elastic_eigs(lin.mass, lin.stiffness)
    lam_t = _elastic_eigs(lin_t.mass, lin_t.stiffness)
    np.testing.assert_allclose(lam, lam_t, rtol=1e-8)
    lam0 = _elastic_eigs(*(lambda x: (x.mass, x.stiffness))(linearise(model)))
    assert np.abs(lam / lam0 - 1.0).max() > 1e-4          # the turn does change the model
    # and both equal the independent numpy assembly Φᵀ M Φ, blockdiag(Φᵢᵀ K Φᵢ)
    m_ref = fe.numpy_mass_matrix(bodies, np.deg2rad(deg))
    np.testing.assert_allclose(_elastic_eigs(m_ref, model.stiffness), lam, rtol=1e-9)


def test_rest_linearisation_is_model_d(fe) -> None:
    """At rest: M0 = Φ_totalᵀ M Φ_total, K0 = blockdiag(K_ff), D0 = B; A = jacobian of f."""
    bodies = fe.platform_and_panel()
    panel = replace(bodies[1], damping=np.diag([0.2, 0.5]))
    model = build_model([bodies[0], panel])
    lin = linearise(model)
    m_ref = fe.numpy_mass_matrix(bodies, 0.0)
    assert np.abs(lin.mass - m_ref).max() <= 1e-10 * np.abs(m_ref).max()
    np.testing.assert_allclose(lin.stiffness, model.stiffness, rtol=0, atol=1e-9)
    np.testing.assert_allclose(lin.damping, model.damping, rtol=0, atol=1e-12)
    x = ca.MX.sym("x", 2 * model.n_q)
    a_fun = ca.Function("A", [x], [ca.jacobian(model.dynamics(x, np.zeros(0)), x)])
    a = np.array(a_fun(np.zeros(2 * model.n_q)))
    n = model.n_q
    minv = np.linalg.inv(lin.mass)
    a_ref = np.block([[np.zeros((n, n)), np.eye(n)],
                      [-minv @ lin.stiffness, -minv @ lin.damping]])
    np.testing.assert_allclose(a, a_ref, rtol=0, atol=1e-8 * np.abs(a_ref).max())


def test_configuration_rejects_unknown_axis(fe) -> None:
    model = build_model(fe.platform_and_panel())
    with pytest.raises(ModelError, match="not a free joint axis"):
        configuration(model, {"panel:y": 10.0})


@pytest.mark.parametrize("moving", [True, False], ids=["moving", "deformed-at-rest"])
def test_linearisation_away_from_rest_equals_finite_differences(fe, moving: bool) -> None:
    """About a state that accelerates (rates, or modal displacements held at rest: K q0 ≠ 0),
    A = [[0, I], [−M0⁻¹K0, −M0⁻¹D0]] is the Jacobian of the nonlinear right-hand side, with
    K0 holding ∂(M(q) q̈0)/∂q; central differences (step 1e-6, error ~1e-12 ‖f‖) are the
    oracle, and leaving the term out is off by > 1e-3."""
    model = build_model(fe.platform_and_panel(orientation=dcm("zyx", [30, -20, 50])))
    n = model.n_q
    rng = np.random.default_rng(7)
    flexible = np.array([":eta" in name or "eta_" in name for name in model.names])
    assert flexible.any()
    q0 = np.where(flexible, 0.05, 0.6) * rng.uniform(-1, 1, n)
    qd0 = 0.3 * rng.uniform(-1, 1, n) if moving else np.zeros(n)
    x0 = np.concatenate([q0, qd0])
    f = ca.Function("f", [x := ca.MX.sym("x", 2 * n)], [model.dynamics(x, np.zeros(0))])
    step = 1e-6
    jac = np.column_stack([(np.array(f(x0 + d)) - np.array(f(x0 - d))).ravel() / (2 * step)
                           for d in step * np.eye(2 * n)])
    lin = linearise(model, q0, qd0)
    minv = np.linalg.inv(lin.mass)

    def a_of(k: np.ndarray) -> np.ndarray:
        return np.block([[np.zeros((n, n)), np.eye(n)], [-minv @ k, -minv @ lin.damping]])

    scale = np.abs(jac).max()
    assert np.abs(a_of(lin.stiffness) - jac).max() <= 1e-7 * scale
    q = ca.SX.sym("q", n)
    qdd0 = np.array(f(x0)).ravel()[n:]
    inertia = np.array(ca.Function("g", [q], [ca.jacobian(
        ca.mtimes(model.mass_matrix(q), ca.DM(qdd0)), q)])(q0))
    assert np.abs(a_of(lin.stiffness - inertia) - jac).max() > 1e-3 * scale
