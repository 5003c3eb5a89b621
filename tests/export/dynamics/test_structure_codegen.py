"""The generated functions of a structure (export/dynamics/structure_codegen.py): structural
damping is in the nonlinear dynamics as it is in ``linear_ss`` (its viscous equivalent,
ζ = g/2 on the modes of rest), and it only dissipates energy."""

from __future__ import annotations

import contextlib
from pathlib import Path

import numpy as np
import pytest

from cmsgen.errors import FastPathWarning
from cmsgen.export.dynamics.structure_codegen import model_functions
from cmsgen.export.statespace.structure_ss import linear_system
from cmsgen.model.loader import parse_structure
from cmsgen.modes import ModeSetCache
from cmsgen.symbolic.linear import symbolic_model
from cmsgen.symbolic.linearise import configuration

G = 0.05
TUBE = {"type": "circular_tube", "outer_diameter": 0.1, "thickness": 0.005}
AL = {"E": 7e10, "rho": 2700.0, "nu": 0.3}
INPUTS, OUTPUTS = ["arm:1:rx", "plat:3:uy"], ["arm:5:uz"]


def _file(arm_damping: dict, joint: dict) -> dict:
    """A free 2 m platform and a 1.5 m arm with a payload, both of structural damping G."""
    beam = {"generator": "beam", "elements": 4, "material": AL, "section": TUBE}
    return {"name": "m1d", "root": "plat",
            "component": {"plat": {"fe": {**beam, "length": 2.0},
                                   "modes": {"set": "constraint", "normal": 2},
                                   "damping": {"structural": G}},
                          "arm": {"fe": {**beam, "length": 1.5},
                                  "modes": {"set": "fixed", "normal": 2},
                                  "damping": {"structural": G, **arm_damping}}},
            "attach": [{"name": "arm", "component": "arm", "parent": "plat", "parent_node": 5,
                        "node": 1, "orientation": {"sequence": "zyx", "angles": [30, 20, 10]},
                        **joint}],
            "payload": [{"instance": "arm", "node": 5, "mass": 3.0, "offset": [0.1, 0.05, 0.0],
                         "inertia": [[0.2, 0.01, 0.0], [0.01, 0.25, 0.0], [0.0, 0.0, 0.1]]}]}


# (arm's damping besides G, its joint)
CASES = {
    "structural": ({}, {"free_axes": ["x", "z"]}),
    "with-dampers": ({"dampers": [{"node_a": 2, "node_b": 5, "dof": "uy", "c": 30.0}]},
                     {"free_axes": ["x", "z"]}),
    "driven-axis": ({}, {"free_axes": ["x"], "driven_axes": ["z"]}),
}


@pytest.fixture(scope="module")
def built():
    """``built(case)``: (structure, functions, cache), each case built once."""
    seen: dict[str, tuple] = {}

    def get(case: str):
        if case not in seen:
            s = parse_structure(_file(*CASES[case]), Path("."))
            cache = ModeSetCache()
            driven = "driven_axes" in CASES[case][1]
            with (pytest.warns(FastPathWarning, match="driven axes") if driven
                  else contextlib.nullcontext()):
                funcs, _ = model_functions(s, INPUTS, OUTPUTS, cache=cache)
            seen[case] = (s, funcs, cache)
        return seen[case]
    return get


def _jacobian(f, x0: np.ndarray, u0: np.ndarray, r: list, h: float = 1e-6):
    """Central differences of ẋ = f(x, u[, r]) in x and u."""
    def d(dx, du):
        return (np.array(f(x0 + dx, u0 + du, *r)) - np.array(f(x0 - dx, u0 - du, *r))
                ).ravel() / (2 * h)
    a = np.column_stack([d(h * e, 0 * u0) for e in np.eye(x0.size)])
    b = np.column_stack([d(0 * x0, h * e) for e in np.eye(u0.size)])
    return a, b


def _blocks_close(got: np.ndarray, want: np.ndarray, n: int, rel: float) -> None:
    """Each n × n block of the first-order matrices to ``rel`` of its own largest entry."""
    for rows in (slice(0, n), slice(n, 2 * n)):
        for cols in (slice(0, n), slice(n, 2 * n)):
            w = want[rows, cols]
            assert np.allclose(got[rows, cols], w, rtol=0, atol=rel * max(np.abs(w).max(), 1.0))


@pytest.mark.parametrize("case", list(CASES), ids=list(CASES))
def test_dynamics_linearised_at_rest_are_linear_ss(built, case):
    _, funcs, _ = built(case)
    lin = funcs["linear_ss"]()
    a_ss, b_ss = np.array(lin["A"]), np.array(lin["B"])
    n = a_ss.shape[0] // 2
    r = [np.zeros(3)] if "driven_axes" in CASES[case][1] else []
    a, b = _jacobian(funcs["dynamics"], np.zeros(2 * n), np.zeros(len(INPUTS)), r)
    _blocks_close(a, a_ss, n, 1e-7)
    assert np.allclose(b, b_ss, rtol=0, atol=1e-7 * np.abs(b_ss).max())
    if case == "structural":                 # ζ = g/2 on every flexible mode, none on rigid
        lam = np.linalg.eigvals(a)
        osc = lam[lam.imag > 1e-3]
        assert osc.size == 8
        assert np.allclose(-osc.real / np.abs(osc), G / 2, rtol=1e-6)


@pytest.mark.parametrize("case", ["structural", "with-dampers"])
def test_structural_damping_only_dissipates(built, case):
    """dE/dt along ẋ = f(x, 0) is −q̇ᵀ C q̇ ≤ 0 (central differences of the energy, small
    states where they are accurate), C the constant damping of linear_ss (−M₀ A_vv), which
    is structural only in the first case; dampers add their q-dependent part."""
    _, funcs, _ = built(case)
    a_ss = np.array(funcs["linear_ss"]()["A"])
    n = a_ss.shape[0] // 2
    m0 = np.array(funcs["mass_matrix"](np.zeros(n)))
    c = -m0 @ a_ss[n:, n:]
    assert np.allclose(c, c.T, rtol=0, atol=1e-9 * np.abs(c).max())
    assert np.linalg.eigvalsh(0.5 * (c + c.T)).min() > -1e-9 * np.abs(c).max()
    rng = np.random.default_rng(0)
    h = 1e-7
    for _ in range(4):
        x = 0.01 * np.r_[0.3 * rng.normal(size=n), rng.normal(size=n)]
        xd = np.array(funcs["dynamics"](x, np.zeros(len(INPUTS)))).ravel()
        p = (np.array(funcs["energy"](x + h * xd)).sum()
             - np.array(funcs["energy"](x - h * xd)).sum()) / (2 * h)
        loss = x[n:] @ c @ x[n:]
        assert loss > 0
        if case == "structural":
            assert p == pytest.approx(-loss, rel=1e-3)
        else:
            assert p < 0


def test_ss_at_a_turned_joint_is_the_linearised_dynamics(built):
    """ss --at with structural damping: the Jacobian of the same dynamics (their constant
    C_s of rest), not ζ = g/2 re-imposed on the turned modes."""
    s, funcs, cache = built("structural")
    angles = {"arm:z": -25.0, "arm:x": 40.0}
    sys, model, _ = linear_system(s, INPUTS, OUTPUTS, angles, cache=cache)
    n = model.n_dof
    x0 = np.r_[configuration(symbolic_model(s, cache=cache), angles), np.zeros(n)]
    a, b = _jacobian(funcs["dynamics"], x0, np.zeros(len(INPUTS)), [])
    _blocks_close(sys.A, a, n, 1e-7)
    assert np.allclose(sys.B, b, rtol=0, atol=1e-7 * np.abs(b).max())
