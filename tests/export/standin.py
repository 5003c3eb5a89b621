"""Stand-in model for the export tests: a cart with a double pendulum and springs (3 DOF).

Point masses m_c (cart, at x), m_1 and m_2 (pendulum bobs at p_1 = (x + l_1 sin θ_1,
−l_1 cos θ_1), p_2 = p_1 + l_2 (sin θ_2, −cos θ_2)); springs V = ½ qᵀ K q; inputs: a force
on the cart and a torque on θ_1. The CasADi side forms T and the equations by algorithmic
differentiation; the numpy oracle uses closed-form Jacobians and centripetal accelerations.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

MASSES = (2.0, 0.7, 0.4)
LENGTHS = (1.3, 0.8)
K = np.array([[50.0, -5.0, 0.0], [-5.0, 30.0, -4.0], [0.0, -4.0, 12.0]])
B = np.array([[1.0, 0.0], [0.0, 1.0], [0.0, 0.0]])
DAMP = np.diag([0.3, 0.05, 0.02])


def _jac_acc(q: np.ndarray, qd: np.ndarray) -> list[tuple[float, np.ndarray, np.ndarray]]:
    """(mass, J (2, 3), velocity-dependent acceleration J̇ q̇ (2,)) of the three masses."""
    _, t1, t2 = q
    l1, l2 = LENGTHS
    j_c = np.array([[1.0, 0, 0], [0, 0, 0]])
    j_1 = np.array([[1.0, l1 * np.cos(t1), 0], [0, l1 * np.sin(t1), 0]])
    j_2 = j_1 + np.array([[0, 0, l2 * np.cos(t2)], [0, 0, l2 * np.sin(t2)]])
    a_1 = l1 * qd[1] ** 2 * np.array([-np.sin(t1), np.cos(t1)])
    a_2 = a_1 + l2 * qd[2] ** 2 * np.array([-np.sin(t2), np.cos(t2)])
    return [(MASSES[0], j_c, np.zeros(2)), (MASSES[1], j_1, a_1), (MASSES[2], j_2, a_2)]


def mass_np(q: np.ndarray) -> np.ndarray:
    """M(q) = Σ m_k J_kᵀ J_k (3, 3)."""
    return sum(m * j.T @ j for m, j, _ in _jac_acc(q, np.zeros(3)))


def dynamics_np(x: np.ndarray, u: np.ndarray) -> np.ndarray:
    """ẋ = [q̇; M⁻¹(B u − Σ m_k J_kᵀ J̇_k q̇ − C q̇ − K q)]."""
    q, qd = x[:3], x[3:]
    terms = _jac_acc(q, qd)
    h = sum(m * j.T @ a for m, j, a in terms)
    return np.r_[qd, np.linalg.solve(mass_np(q), B @ u - h - DAMP @ qd - K @ q)]


def energy_np(x: np.ndarray) -> np.ndarray:
    """[T, V]."""
    q, qd = x[:3], x[3:]
    t = 0.5 * qd @ mass_np(q) @ qd
    return np.array([t, 0.5 * q @ K @ q])


def casadi_functions() -> dict[str, ca.Function]:
    """``mass_matrix``, ``dynamics``, ``energy`` by CasADi AD of T (SX and MX mixed)."""
    q, qd = ca.SX.sym("q", 3), ca.SX.sym("qd", 3)
    l1, l2 = LENGTHS
    p = [ca.vertcat(q[0], 0),
         ca.vertcat(q[0] + l1 * ca.sin(q[1]), -l1 * ca.cos(q[1]))]
    p.append(p[1] + ca.vertcat(l2 * ca.sin(q[2]), -l2 * ca.cos(q[2])))
    t = 0
    for m, pk in zip(MASSES, p, strict=True):
        v = ca.jtimes(pk, q, qd)
        t += 0.5 * m * ca.dot(v, v)
    mass = ca.hessian(t, qd)[0]
    mom = ca.gradient(t, qd)
    h = ca.jtimes(mom, q, qd) - ca.gradient(t, q)
    v_pot = 0.5 * ca.dot(q, ca.DM(K) @ q)
    x, u = ca.vertcat(q, qd), ca.SX.sym("u", 2)
    rhs = ca.DM(B) @ u - h - ca.DM(DAMP) @ qd - ca.DM(K) @ q
    mass_f = ca.Function("M", [q], [mass], ["q"], ["M"])
    xm, um = ca.MX.sym("x", 6), ca.MX.sym("u", 2)
    rhs_f = ca.Function("rhs", [x, u], [rhs])
    acc = ca.solve(mass_f(xm[:3]), rhs_f(xm, um), "ldl")
    return {"mass_matrix": mass_f,
            "dynamics": ca.Function("f", [xm, um], [ca.vertcat(xm[3:], acc)], ["x", "u"],
                                    ["xdot"]),
            "energy": ca.Function("E", [x], [ca.vertcat(t, v_pot)], ["x"], ["TV"])}


def random_state(rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """A random state x (6,) and input u (2,)."""
    return np.r_[rng.uniform(-1, 1, 3), rng.normal(size=3)], rng.normal(size=2)
