"""Compact model functions == the symbolic model's own (one expanded graph), and through C."""

from __future__ import annotations

import re

import casadi as ca
import numpy as np
import pytest
import scipy.sparse as sp

from cmsgen.export.dynamics.structured import structured_functions
from cmsgen.export.emit.codegen import load_function
from cmsgen.geometry.rotations import dcm
from cmsgen.symbolic import BodyData, NodeLoad, build_model
from export.bodies import random_body


def _tree(root_axes):
    rng = np.random.default_rng(4)
    root = random_body("hub", None, 6, 5, rng, axes=root_axes, viscous=True)
    kids = [random_body(f"arm{j}", 0, 4, 3, rng, joint=root.coords[2 + j],
                  pmodes=root.modes[6 * (2 + j):6 * (3 + j)],
                  axes=("free", "locked", "free") if j == 0 else ("locked",) * 3,
                  orient=dcm("zyx", [60 * j, 20, -10])) for j in range(2)]
    tip = random_body("tip", 1, 3, 2, rng, joint=kids[0].coords[3], pmodes=kids[0].modes[18:24],
                axes=("locked", "free", "locked"), viscous=True)
    return build_model([root, *kids, tip], [NodeLoad(1, 2, (1, 5)), NodeLoad(0, 4, (2,))])


CASES = {"free-root": ("free",) * 3, "clamped-root": ("locked",) * 3}


@pytest.fixture(scope="module", params=sorted(CASES), ids=sorted(CASES))
def models(request, tree_functions):
    """(model, structured functions) of a case, built once per session (conftest.py)."""
    return tree_functions(request.param)


def _states(n, seed):
    rng = np.random.default_rng(seed)
    return np.r_[0.4 * rng.normal(size=n), rng.normal(size=n)], rng.normal(size=3)


@pytest.mark.parametrize("seed", [0, 1, 2], ids=["s0", "s1", "s2"])
def test_same_values_as_symbolic_model(models, seed):
    model, f = models
    x, u = _states(model.n_q, seed)
    q = x[:model.n_q]
    for got, ref in ((f["mass_matrix"](q), model.mass_matrix(q)),
                     (f["dynamics"](x, u), model.dynamics(x, u)),
                     (f["energy"](x), model.energy(x))):
        got, ref = np.array(got), np.array(ref)
        assert np.abs(got - ref).max() <= 1e-12 * np.abs(ref).max()


def test_mass_pattern_keeps_siblings_apart(models):
    model, f = models
    pat = np.array(f["mass_matrix"].sparsity_out(0))       # dense 0/1 pattern
    lay = model.layout
    s1, s2 = lay.modal[2], lay.modal[3]                      # arm1 and tip: not related
    assert not pat[s1[0]:s1[1], s2[0]:s2[1]].any()


@pytest.mark.parametrize("case", sorted(CASES), ids=sorted(CASES))
def test_compiled_equals_vm(case, tree_functions, tree_library):
    model, f = tree_functions(case)
    lib = tree_library(case)
    x, u = _states(model.n_q, 7)
    for fn, args in (("mass_matrix", [x[:model.n_q]]), ("dynamics", [x, u]),
                     ("energy", [x])):
        got, ref = np.array(load_function(lib, fn)(*args)), np.array(f[fn](*args))
        assert np.abs(got - ref).max() <= 1e-12 * np.abs(ref).max()


def test_body_without_rotary_inertia():
    """A point-mass child (singular 𝕄_rr, no own coordinates) is handled like any body."""
    rng = np.random.default_rng(11)
    hub = random_body("hub", None, 5, 4, rng)
    point = BodyData("point", 0, hub.coords[3], hub.modes[18:24], np.eye(3),
                     ("locked",) * 3, sp.diags([2.0] * 3 + [0.0] * 3,
                                                            format="csr"),
                     sp.csr_matrix((6, 6)), np.zeros((1, 3)), np.zeros((6, 0)))
    model = build_model([hub, point])
    f = structured_functions(model)
    x = _states(model.n_q, 3)[0]
    q = x[:model.n_q]
    for got, ref in ((f["mass_matrix"](q), model.mass_matrix(q)),
                     (f["dynamics"](x, np.zeros(0)), model.dynamics(x, np.zeros(0)))):
        got, ref = np.array(got), np.array(ref)
        assert np.abs(got - ref).max() <= 1e-12 * np.abs(ref).max()


def test_leaf_with_a_free_axis_and_no_modes():
    """A rigid leaf on a free axis: its own block is the a × a joint block only."""
    rng = np.random.default_rng(12)
    hub = random_body("hub", None, 5, 4, rng)
    stub = random_body("stub", 0, 3, 1, rng, joint=hub.coords[3], pmodes=hub.modes[18:24],
                 axes=("locked", "free", "free"))
    stub = BodyData(stub.name, 0, stub.joint_position, stub.parent_node_modes, np.eye(3),
                    stub.axes, stub.mass_matrix, stub.stiffness, stub.coords, stub.modes[:, :0])
    model = build_model([hub, stub])
    f = structured_functions(model)
    x = _states(model.n_q, 5)[0]
    for got, ref in ((f["mass_matrix"](x[:model.n_q]), model.mass_matrix(x[:model.n_q])),
                     (f["dynamics"](x, np.zeros(0)), model.dynamics(x, np.zeros(0)))):
        got, ref = np.array(got), np.array(ref)
        assert np.abs(got - ref).max() <= 1e-12 * np.abs(ref).max()


def test_instances_of_one_component_share_their_mass_functions():
    """Two identical arms at different joints: one body-mass kernel plan (cmsgen_quadratic_…)
    and one gradient kernel plan (cmsgen_gradient_…) for both in the C (the hub has its own
    plans), and the values of the symbolic model (oracle) with their different joint
    kinematics."""
    rng = np.random.default_rng(13)
    hub = random_body("hub", None, 6, 5, rng)
    arms = []
    for j, node in enumerate((2, 4)):
        arm = random_body(f"arm{j}", 0, 4, 3, np.random.default_rng(99), joint=hub.coords[node],
                    pmodes=hub.modes[6 * node:6 * node + 6], axes=("free", "locked", "locked"),
                    orient=dcm("zyx", [90 * j, 0, 0]))
        arms.append(arm)
    model = build_model([hub, *arms])
    f = structured_functions(model)
    x = _states(model.n_q, 8)[0]
    for got, ref in ((f["mass_matrix"](x[:model.n_q]), model.mass_matrix(x[:model.n_q])),
                     (f["dynamics"](x, np.zeros(0)), model.dynamics(x, np.zeros(0)))):
        got, ref = np.array(got), np.array(ref)
        assert np.abs(got - ref).max() <= 1e-12 * np.abs(ref).max()
    gen = ca.CodeGenerator("dyn.c")
    gen.add(f["dynamics"])
    text = gen.dump()
    assert not re.findall(r"/\* ((?:mass|mgrad)_arm\d+):", text)   # no MX functions left
    assert len(set(re.findall(r"/\* (cmsgen_quadratic_[0-9a-f]+):", text))) == 2
    assert len(set(re.findall(r"/\* (cmsgen_gradient_[0-9a-f]+):", text))) == 2


@pytest.mark.parametrize("normalised", [True, False], ids=["mass-normalised", "orthonormal"])
def test_modal_block_of_a_leaf_is_diagonal_for_mass_normalised_modes(normalised):
    """A leaf's own modal block of M(q) is the constant Φᵀ M Φ: diagonal in the pattern
    when the modes are M-orthonormal (the invariants' structural zeros), full otherwise;
    the values are the symbolic model's either way."""
    rng = np.random.default_rng(21)
    hub = random_body("hub", None, 5, 4, rng)
    arm = random_body("arm", 0, 4, 5, rng, joint=hub.coords[3], pmodes=hub.modes[18:24],
                      axes=("free", "locked", "locked"))
    phi = arm.modes
    if normalised:
        chol = np.linalg.cholesky(phi.T @ (arm.mass_matrix @ phi))
        phi = np.linalg.solve(chol, phi.T).T
    arm = BodyData(arm.name, 0, arm.joint_position, arm.parent_node_modes, np.eye(3),
                   arm.axes, arm.mass_matrix, arm.stiffness, arm.coords, phi)
    model = build_model([hub, arm])
    f = structured_functions(model)
    s0, s1 = model.layout.modal[1]
    pat = np.array(f["mass_matrix"].sparsity_out(0))[s0:s1, s0:s1]
    m = s1 - s0
    assert int(pat.sum()) == (m if normalised else m * m)
    q = _states(model.n_q, 2)[0][:model.n_q]
    got, ref = np.array(f["mass_matrix"](q)), np.array(model.mass_matrix(q))
    assert np.abs(got - ref).max() <= 1e-12 * np.abs(ref).max()


@pytest.mark.parametrize("offset", [0.0, 1e-10, -1e-9], ids=["lock", "1e-10-off", "1e-9-off"])
def test_compiled_dynamics_refuse_a_singular_mass_matrix(tree_functions, tree_library, offset):
    """At the gimbal lock of the free root's Euler angles (φ2 = π/2, within ~1e-8 rad) M is
    singular to working precision: the C dynamics return an error (the Cholesky pivot test,
    n ε of the pivot's own diagonal), not an arbitrary split of the coinciding axes' rates;
    1e-3 rad from it they solve, equal to the CasADi functions within the conditioning."""
    model, f = tree_functions("free-root")
    lib = tree_library("free-root")
    dynamics = load_function(lib, "dynamics")
    x, u = _states(model.n_q, 3)
    j = model.names.index("hub:phi2")
    x[j] = np.pi / 2 + offset
    with pytest.raises(RuntimeError, match="Evaluation failed"):
        dynamics(x, u)
    x[j] = np.pi / 2 - 1e-3
    m = np.array(f["mass_matrix"](x[:model.n_q]))
    got, ref = np.array(dynamics(x, u)), np.array(f["dynamics"](x, u))
    assert np.all(np.isfinite(got))
    assert np.abs(got - ref).max() <= 1e-12 * np.linalg.cond(m) * np.abs(ref).max()
