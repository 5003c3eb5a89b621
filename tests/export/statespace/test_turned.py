"""``ss --at`` at a turned gimbal: B and C are the linearisation of the model's own nonlinear
dynamics and node motion, whatever the order of the angles (export/statespace/turned.py)."""

from __future__ import annotations

from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from cmsgen.export.statespace.structure_ss import joint_index, linear_system
from cmsgen.model.loader import parse_dof_address, parse_structure
from cmsgen.modes import ModeSetCache
from cmsgen.symbolic.kinematics import body_motions, make_layout
from cmsgen.symbolic.linear import symbolic_model
from cmsgen.symbolic.linearise import configuration
from cmsgen.symbolic.structure import structure_bodies

TUBE = {"type": "circular_tube", "outer_diameter": 0.1, "thickness": 0.005}
AL = {"E": 7e10, "rho": 2700.0, "nu": 0.3}
PAYLOAD = {"node": 5, "mass": 3.0, "offset": [0.1, 0.05, 0.0],
           "inertia": [[0.2, 0.01, 0.0], [0.01, 0.25, 0.0], [0.0, 0.0, 0.1]]}


def _beam(length: float, elements: int = 4) -> dict:
    return {"generator": "beam", "length": length, "elements": elements, "material": AL,
            "section": TUBE}


def _arm_on_platform() -> dict:
    """A free 2 m platform, a 1.5 m arm (free x, z, tilted zyx [30, 20, 10]) with a payload."""
    return {"name": "m1", "root": "plat",
            "component": {"plat": {"fe": _beam(2.0), "modes": {"set": "constraint",
                                                              "normal": 2}},
                          "arm": {"fe": _beam(1.5), "modes": {"set": "fixed", "normal": 2}}},
            "attach": [{"name": "arm", "component": "arm", "parent": "plat", "parent_node": 5,
                        "node": 1, "free_axes": ["x", "z"],
                        "orientation": {"sequence": "zyx", "angles": [30, 20, 10]}}],
            "payload": [{"instance": "arm", **PAYLOAD}]}


def _two_arms() -> dict:
    """A clamped platform, an arm free in x, y, z and a second arm free in y beyond it."""
    return {"name": "m3", "root": "plat", "boundary": {"clamped": [1]},
            "component": {"plat": {"fe": _beam(2.0), "modes": {"set": "constraint",
                                                              "normal": 2}},
                          "arm": {"fe": _beam(1.5), "modes": {"set": "fixed", "normal": 1}}},
            "attach": [{"name": "arm", "component": "arm", "parent": "plat", "parent_node": 5,
                        "node": 1, "free_axes": ["x", "y", "z"],
                        "orientation": {"sequence": "zxz", "angles": [30, 50, 10]}},
                       {"name": "arm2", "component": "arm", "parent": "arm", "parent_node": 5,
                        "node": 1, "free_axes": ["y"],
                        "orientation": {"sequence": "yzy", "angles": [40, 30, -20]}}],
            "payload": [{"instance": "arm2", **PAYLOAD, "mass": 2.0}]}


STRUCTURES = {"arm": _arm_on_platform, "two-arms": _two_arms}
# (structure, inputs, outputs, angles in the order given)
CASES = {
    "z-turned": ("arm", ["arm:1:rx", "plat:3:uy", "arm:z"], ["arm:5:uz", "arm:3:uy:velocity"],
                 {"arm:z": -25.0}),
    "y-then-x": ("two-arms", ["arm2:3:rz", "arm:x"], ["arm2:5:uz", "arm:z:rate"],
                 {"arm:y": 30.0, "arm:x": -50.0, "arm2:y": 45.0}),
    "x-then-y": ("two-arms", ["arm2:3:rz", "arm:x"], ["arm2:5:uz", "arm:z:rate"],
                 {"arm:x": -50.0, "arm:y": 30.0, "arm2:y": 45.0}),
}


@pytest.fixture(scope="module")
def built():
    """``built(case)``: (structure, ss system, model D, cache), each case built once."""
    seen: dict[str, tuple] = {}

    def get(case: str):
        if case not in seen:
            name, inputs, outputs, angles = CASES[case]
            s = parse_structure(STRUCTURES[name](), Path("."))
            cache = ModeSetCache()
            sys, model, _ = linear_system(s, inputs, outputs, angles, cache=cache)
            seen[case] = (s, sys, model, cache)
        return seen[case]
    return get


def _dynamics(s, cache, model, inputs) -> tuple[ca.Function, object]:
    """ẋ = f(x, u) of the nonlinear model, as ``<name>_dynamics`` is (same graph to round-off:
    export/dynamics/test_structured.py): q̈ = M(q)⁻¹ (Q(q) u_n + E u_j − h(q, q̇) − B q̇ − K q),
    E the unit columns of the joint torques."""
    nodal = [t for t in inputs if t.split(":")[1] not in "xyz"]
    joints = [t for t in inputs if t.split(":")[1] in "xyz"]
    sym = symbolic_model(s, cache=cache, inputs=[parse_dof_address(t) for t in nodal])
    n = sym.n_q
    e = np.zeros((n, len(joints)))
    for j, t in enumerate(joints):
        e[joint_index(model, *t.split(":"), "inputs"), j] = 1.0
    x, u = ca.MX.sym("x", 2 * n), ca.MX.sym("u", len(inputs))
    q, qd = x[:n], x[n:]
    rhs = (ca.mtimes(sym.input_matrix(q), u[:len(nodal)]) + ca.mtimes(ca.DM(e), u[len(nodal):])
           - sym.bias(q, qd) - ca.mtimes(ca.DM(sym.damping), qd)
           - ca.mtimes(ca.DM(sym.stiffness), q))
    xdot = ca.vertcat(qd, ca.solve(sym.mass_matrix(q), rhs))
    return ca.Function("f", [x, u], [ca.jacobian(xdot, x), ca.jacobian(xdot, u)]), sym


@pytest.mark.parametrize("case", list(CASES), ids=list(CASES))
def test_a_and_b_are_the_jacobians_of_the_nonlinear_dynamics(built, case):
    """The oracle: CasADi's Jacobian of ẋ = f(x, u) at the turned configuration, u = 0."""
    s, sys, model, cache = built(case)
    _, inputs, _, angles = CASES[case]
    jac, sym = _dynamics(s, cache, model, inputs)
    x0 = np.r_[configuration(sym, angles), np.zeros(sym.n_q)]
    a, b = (np.array(m) for m in jac(x0, np.zeros(len(inputs))))
    assert np.allclose(sys.A, a, rtol=0, atol=1e-9 * np.abs(a).max())
    assert np.allclose(sys.B, b, rtol=0, atol=1e-9 * np.abs(b).max())


def _node_motion(s, cache, angles, item: str) -> np.ndarray:
    """∂y/∂q at q0 of a nodal translation in its instance's own frame from the poses of the
    nonlinear model: p = r_i + R_i (x_node + Φ_node η_i), δy = R_i(q0)ᵀ δp."""
    addr = parse_dof_address(item)
    sb = structure_bodies(s, cache=cache)
    bodies = list(sb.bodies)
    layout = make_layout(bodies)
    q = ca.SX.sym("q", layout.n_q)
    k = list(s.instances).index(addr.instance)
    mo = body_motions(bodies, layout, q, ca.SX.zeros(layout.n_q), ca.SX(0, 1), ca.SX(0, 1))[k]
    fe, body = sb.models[addr.instance], bodies[k]
    i = fe.node_index(addr.node)
    rows = body.modes[6 * i:6 * i + 3]
    p = mo.r + ca.mtimes(mo.R, ca.DM(body.coords[i]) + ca.mtimes(ca.DM(rows), mo.eta))
    q0 = configuration(symbolic_model(s, cache=cache), angles)
    f = ca.Function("f", [q], [mo.R, ca.jacobian(p, q)])
    rot, dp = (np.array(m) for m in f(q0))
    return (rot.T @ dp)["xyz".index(addr.dof[1])]


@pytest.mark.parametrize("case", list(CASES), ids=list(CASES))
def test_c_of_a_nodal_output_is_the_jacobian_of_the_node_position(built, case):
    s, sys, model, cache = built(case)
    _, _, outputs, angles = CASES[case]
    n = model.n_dof
    for i, item in enumerate(outputs):
        if item.split(":")[1] in "xyz":
            continue
        row = _node_motion(s, cache, angles, ":".join(item.split(":")[:3]))
        got = sys.C[i, n:] if item.endswith(":velocity") else sys.C[i, :n]
        assert np.allclose(got, row, rtol=0, atol=1e-12 * np.abs(row).max()), item


def test_gimbal_values_of_the_turned_joint(built):
    """A torque about the arm's own x does the work τ cos α_z α̇_x (x stays with the
    parent); the payload node, 1.5 m along the arm's x, rises 1.5 sin α_z per radian of α_x.
    A re-oriented model D gave 1 and 0."""
    s, sys, model, cache = built("z-turned")
    n, k = model.n_dof, joint_index(model, "arm", "x", "inputs")
    sym = symbolic_model(s, cache=cache)
    m0 = np.array(sym.mass_matrix(configuration(sym, CASES["z-turned"][3])))
    q_force = m0 @ sys.B[n:, 0]                  # the generalised force M(q0) q̈ of u = 1
    assert q_force[k] == pytest.approx(np.cos(np.radians(25.0)), abs=1e-12)
    assert sys.C[0, k] == pytest.approx(1.5 * np.sin(np.radians(-25.0)), abs=1e-12)


def test_the_order_of_the_angles_does_not_matter(built):
    _, a, _, _ = built("y-then-x")
    _, b, _, _ = built("x-then-y")
    for m in "ABCD":
        assert np.array_equal(getattr(a, m), getattr(b, m)), m
