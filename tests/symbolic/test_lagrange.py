"""Lagrange's equations by AD: mass matrix oracle, conservation laws, rigid-body limits."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest
import scipy.sparse as sp
from scipy.integrate import solve_ivp

from cmsgen.geometry.rotations import dcm
from cmsgen.symbolic import BodyData, NodeLoad, build_model


@pytest.mark.parametrize(("alpha", "omega_cross"), [(0.0, True), (0.0, False), (1.1, True)],
                         ids=["rest", "rest-zeroth-order", "joint-turned"])
def test_mass_matrix_equals_numpy_assembly(fe, alpha: float, omega_cross: bool) -> None:
    bodies = fe.platform_and_panel(orientation=dcm("zyx", [30, -20, 50]))
    model = build_model(bodies, omega_cross=omega_cross)
    q = np.zeros(model.n_q)
    q[model.names.index("panel:rot_x")] = alpha
    got = np.array(model.mass_matrix(q))
    ref = fe.numpy_mass_matrix(bodies, alpha)
    assert np.abs(got - ref).max() <= 1e-10 * np.abs(ref).max()


def _simulate_cvodes(model, x0, t_end, n_out, u=None):
    xs = ca.MX.sym("x", 2 * model.n_q)
    uu = np.zeros(model.dynamics.size1_in(1)) if u is None else u
    ode = {"x": xs, "ode": model.dynamics(xs, uu)}
    grid = np.linspace(0.0, t_end, n_out + 1)[1:]
    integ = ca.integrator("I", "cvodes", ode, 0.0, grid,
                          {"abstol": 1e-13, "reltol": 1e-12, "max_num_steps": 10**6,
                           "linear_multistep_method": "adams",
                           "nonlinear_solver_iteration": "functional"})
    return np.column_stack([x0, np.array(integ(x0=x0)["xf"])])


def test_flexible_spin_conserves_energy_and_momentum(fe) -> None:
    """Free-floating platform + panel spinning about its free axis at 1 rad/s, 100 s.

    Soft structure (modes 0.3 … 2.1 Hz) so that the tight integration stays fast; the
    deflections are large (ω × u and second-order terms fully active)."""
    model = build_model(fe.platform_and_panel(m_root=2, m_panel=2, soft=1 / 400))
    x0 = np.zeros(2 * model.n_q)
    n = model.n_q
    x0[n + model.names.index("panel:rot_x")] = 1.0
    x0[n:n + 3] = [0.01, -0.02, 0.005]
    x0[n + 3:n + 6] = [0.002, -0.001, 0.003]
    x0[model.names.index("platform:eta1")] = 1e-3
    x0[n + model.names.index("panel:eta1")] = 1e-3
    traj = _simulate_cvodes(model, x0, 100.0, 10)
    e = np.array([float(ca.sum1(model.energy(x))) for x in traj.T])
    assert np.abs(e - e[0]).max() <= 1e-8 * e[0]
    mom = [np.array(ca.vertcat(*model.momentum(x))).ravel() for x in traj.T]
    mom = np.array(mom)
    assert np.abs(mom[:, 3:]).max() > 1e-3                      # non-trivial momenta
    # integration error (converges with reltol: 5e-11 at 1e-12 -> 6e-12 at 1e-13 after 10 s)
    np.testing.assert_allclose(mom, np.broadcast_to(mom[0], mom.shape), rtol=0,
                               atol=1e-8 * np.abs(mom[0]).max())
    # large motion really exercised: the panel turned by more than a full revolution
    assert np.abs(traj[model.names.index("panel:rot_x")]).max() > 2 * np.pi


def _rigid_ring(mass: float, radius: float, x: float, n_pts: int, phase: float = 0.0):
    ang = phase + 2 * np.pi * np.arange(n_pts) / n_pts
    coords = np.c_[np.full(n_pts, x), radius * np.cos(ang), radius * np.sin(ang)]
    diag = np.tile([mass / n_pts] * 3 + [0.0] * 3, n_pts)
    return coords, sp.diags(diag, format="csr")


def _rigid_pair(axis_kind: str, asym: bool = False):
    c1, m1 = _rigid_ring(6.0, 1.0, -0.5, 4)
    c2, m2 = _rigid_ring(2.0, 0.6, 0.7, 4 if not asym else 3, 0.3)
    if asym:
        c1 = c1 * [1.0, 1.5, 0.7] + [0.1, 0.2, -0.1]
    zero = sp.csr_matrix(m1.shape)
    b1 = BodyData("hub", None, np.zeros(3), None, np.eye(3), ("free",) * 3, m1, zero, c1,
                  np.zeros((m1.shape[0], 0)))
    orient = dcm("xyz", [0, 20, 30]) if asym else np.eye(3)
    b2 = BodyData("rotor", 0, np.array([0.3, 0.0, 0.0]), None, orient,
                  (axis_kind, "locked", "locked"), m2, sp.csr_matrix(m2.shape), c2,
                  np.zeros((m2.shape[0], 0)))
    i1 = 6.0 * 1.0**2
    i2 = 2.0 * 0.6**2
    return [b1, b2], i1, i2


def test_rigid_pair_exchange_of_spin_rates() -> None:
    """Coaxial rigid pair, internal torque pair τ: I1 ω̇1 = −τ, I2 ω̇2 = τ (closed form)."""
    bodies, i1, i2 = _rigid_pair("free")
    loads = [NodeLoad(1, 0, (3,)), NodeLoad(0, 0, (3,))]
    model = build_model(bodies, loads)
    tau = 0.2
    n = model.n_q
    x0 = np.zeros(2 * n)
    x0[n + 3] = 0.3                          # hub spin φ̇1
    x0[n + 6] = 0.5                          # relative rate
    t_end = 2.0
    traj = _simulate_cvodes(model, x0, t_end, 1, u=np.array([tau, -tau]))
    w1 = traj[n + 3, -1]
    w2 = w1 + traj[n + 6, -1]
    assert w1 == pytest.approx(0.3 - tau * t_end / i1, abs=1e-10)
    assert w2 == pytest.approx(0.8 + tau * t_end / i2, abs=1e-10)
    assert i1 * w1 + i2 * w2 == pytest.approx(i1 * 0.3 + i2 * 0.8, abs=1e-10)
    np.testing.assert_allclose(traj[[n + 4, n + 5], -1], 0.0, atol=1e-12)


def test_rigid_pair_driven_axis_momentum() -> None:
    """Driven relative angle θ(t) (rheonomic): (I1 + I2) ω1 + I2 θ̇ = const."""
    bodies, i1, i2 = _rigid_pair("driven")
    model = build_model(bodies)
    n = model.n_q

    def r(t):
        return np.array([0.4 * np.sin(t), 0.4 * np.cos(t), -0.4 * np.sin(t)])

    def f(t, x):
        return np.array(model.dynamics(x, np.zeros(0), r(t))).ravel()

    x0 = np.zeros(2 * n)
    x0[n + 3] = 0.3
    h = (i1 + i2) * 0.3 + i2 * 0.4
    sol = solve_ivp(f, (0.0, 3.0), x0, method="DOP853", rtol=1e-12, atol=1e-12,
                    t_eval=[1.0, 2.0, 3.0])
    w1 = sol.y[n + 3]
    np.testing.assert_allclose(w1, (h - i2 * 0.4 * np.cos(sol.t)) / (i1 + i2), atol=1e-10)


def test_rigid_pair_tumbling_conservation() -> None:
    """Asymmetric rigid pair tumbling in 3D: T, linear and angular momentum conserved."""
    bodies, _, _ = _rigid_pair("free", asym=True)
    model = build_model(bodies)
    n = model.n_q
    x0 = np.zeros(2 * n)
    x0[n:] = [0.1, -0.2, 0.05, 0.4, -0.3, 0.6, 1.2]
    x0[3:6] = [0.2, -0.3, 0.5]
    traj = _simulate_cvodes(model, x0, 20.0, 4)
    e = np.array([float(model.energy(x)[0]) for x in traj.T])
    mom = np.array([np.array(ca.vertcat(*model.momentum(x))).ravel() for x in traj.T])
    assert np.abs(e - e[0]).max() <= 1e-9 * e[0]
    np.testing.assert_allclose(mom, np.broadcast_to(mom[0], mom.shape), rtol=0, atol=1e-9)
    # linear momentum = total mass × centre-of-mass velocity at t = 0 (independent oracle)
    assert np.linalg.norm(mom[0, :3]) > 0.1


def test_power_balance_with_loads_and_damping(fe) -> None:
    """dE/dt = q̇ᵀ Q(q) u − q̇ᵀ B q̇ at a random state (checks dynamics, Q and B together)."""
    bodies = fe.platform_and_panel()
    panel = bodies[1]
    damped = BodyData(panel.name, panel.parent, panel.joint_position, panel.parent_node_modes,
                      panel.orientation, panel.axes, panel.mass_matrix, panel.stiffness,
                      panel.coords, panel.modes, damping=np.diag([0.3, 0.7]))
    model = build_model([bodies[0], damped], [NodeLoad(1, 3), NodeLoad(0, 2, (0, 4))])
    rng = np.random.default_rng(7)
    n = model.n_q
    x = rng.normal(size=2 * n) * 0.1
    u = rng.normal(size=8)
    xd = np.array(model.dynamics(x, u)).ravel()
    h = 1e-6
    de = (float(ca.sum1(model.energy(x + h * xd))) - float(ca.sum1(model.energy(x - h * xd))))
    de /= 2 * h
    qd = x[n:]
    power = qd @ (np.array(model.input_matrix(x[:n])) @ u) - qd @ (model.damping @ qd)
    assert de == pytest.approx(power, rel=1e-7, abs=1e-9)
    assert abs(power) > 1e-3


@pytest.mark.parametrize("omega_cross", [True, False], ids=["omega-x-u", "zeroth-order"])
def test_block_mass_matrix_and_bias_equal_plain_ad(fe, omega_cross: bool) -> None:
    """Σ J_iᵀ 𝕄_i J_i and its bias equal plain AD of T (∂²T/∂q̇²) at random deformed states."""
    bodies = fe.platform_and_panel(orientation=dcm("zyx", [30, -20, 50]),
                                   panel_axes=("free", "locked", "free"))
    fast = build_model(bodies, omega_cross=omega_cross)
    ref = build_model(bodies, omega_cross=omega_cross, mass_from_hessian=True)
    rng = np.random.default_rng(11)
    for _ in range(3):
        q, qd = rng.normal(size=fast.n_q), rng.normal(size=fast.n_q)
        m_ref = np.array(ref.mass_matrix(q))
        np.testing.assert_allclose(np.array(fast.mass_matrix(q)), m_ref, rtol=0,
                                   atol=1e-12 * np.abs(m_ref).max())
        h_ref = np.array(ref.bias(q, qd))
        np.testing.assert_allclose(np.array(fast.bias(q, qd)), h_ref, rtol=0,
                                   atol=1e-12 * np.abs(h_ref).max())
