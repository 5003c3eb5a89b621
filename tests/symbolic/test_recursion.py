"""One recursive kinematics: numpy, SX and MX evaluations of the same algorithm agree, and it
is what model D, the symbolic model and the generated code call."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest
import scipy.sparse as sp
from hypothesis import given, settings
from hypothesis import strategies as st

import cmsgen.export.dynamics.structured as structured
import cmsgen.symbolic.kinematics as kinematics
import cmsgen.synthesis.reduced as reduced
from cmsgen.geometry.rotations import dcm
from cmsgen.symbolic import BodyData, recursion
from cmsgen.symbolic import jacobians as jp
from cmsgen.symbolic.bodies import Link
from cmsgen.symbolic.kinematics import make_layout
from profiles import examples
from roundoff import EPS


def _body(name, parent, n_nodes, m, rng, joint=None, pmodes=None, axes=("free",) * 3,
          orient=None):
    coords = np.c_[np.linspace(0, 1.5, n_nodes), 0.1 * rng.normal(size=(n_nodes, 2))]
    n = 6 * n_nodes
    mass = sp.diags(1.0 + rng.random(n), format="csr")
    phi = np.linalg.qr(rng.normal(size=(n, m)))[0]
    return BodyData(name, parent, np.zeros(3) if joint is None else joint, pmodes,
                    np.eye(3) if orient is None else orient, axes, mass, mass * 100.0,
                    coords, phi)


def _tree(root_axes):
    """A hub with an arm on two free axes carrying a locked tip, and a rigid stub."""
    rng = np.random.default_rng(9)
    root = _body("hub", None, 5, 4, rng, axes=root_axes)
    arm = _body("arm", 0, 4, 3, rng, joint=root.coords[2], pmodes=root.modes[12:18],
                axes=("free", "locked", "free"), orient=dcm("zyx", [30, 10, -20]))
    stub = _body("stub", 0, 2, 0, rng, joint=root.coords[4], pmodes=None,
                 axes=("locked", "free", "locked"))
    tip = _body("tip", 1, 3, 2, rng, joint=arm.coords[3], pmodes=arm.modes[18:24],
                axes=("locked",) * 3)
    bodies = [root, arm, stub, tip]
    return bodies, make_layout(bodies)


TREES = {"free": _tree(("free",) * 3), "clamped": _tree(("locked",) * 3)}


def _evaluate(bodies, lay, q, qd, fs):
    """(J_i, ξ_i, pieces of Σ J_iᵀ f_i) of the recursion in the scalar type of q."""
    maps = recursion.junctions(bodies, lay, q)
    return (jp.body_jacobians(bodies, lay, maps), jp.body_velocities(bodies, lay, maps, qd),
            jp.project_wrenches(bodies, lay, maps, fs))


def _values(n, jacs, xis, parts, value=np.asarray):
    """Dense J_i (6, n) (zero for None), ξ_i (zero for None) and Σ J_iᵀ f_i, with
    ``value`` turning each block into a float array."""
    dense = []
    for jac in jacs:
        d = np.zeros((6, n))
        if jac is not None:
            d[:, np.concatenate([jac.parent, jac.joint])] = value(jac.full())
        dense.append(d)
    vel = [np.zeros(6) if x is None else np.ravel(value(x)) for x in xis]
    proj = np.zeros(n)
    for idx, v in parts:
        np.add.at(proj, idx, np.ravel(value(v)))
    return dense, vel, proj


def _abs_bound(bodies, lay, qv):
    """Per body, the largest entry of |J_i| computed with the absolute values of every map
    and modal row, as a (6, n) array: the rounding of every entry of J_i is within γ_k of
    it (k ≤ 3 · 6 + m_p terms per product at depth ≤ 2). The bound is normwise, not
    entrywise: the maps are sums of products of sines, cosines and arms whose rounding is
    relative to those products, and entries like (C_iᵀ [r×])_jk cancel to ~1e-3 of them."""
    maps = recursion.junctions(bodies, lay, qv)
    absmaps = [None if m is None else m._replace(
        a=None if m.a is None else np.abs(m.a), b=None if m.b is None else np.abs(m.b),
        e=np.abs(m.e)) for m in maps]
    absb = [Link(b.name, b.parent, b.joint_position, None if b.parent_node_modes is None
                 else np.abs(b.parent_node_modes), b.orientation) for b in bodies]
    out = []
    for jac in jp.body_jacobians(absb, lay, absmaps):
        scale = 0.0 if jac is None else float(np.abs(jac.full()).max())
        out.append(np.full((6, lay.n_q), scale))
    return out


@pytest.mark.parametrize("case", sorted(TREES), ids=sorted(TREES))
@settings(max_examples=examples(6))
@given(seed=st.integers(0, 2**32 - 1), scale=st.sampled_from([0.0, 0.3, 1.0]))
def test_numpy_sx_and_mx_evaluations_agree(case, seed, scale):
    """J_i, ξ_i = J_i q̇ and Σ J_iᵀ f_i at a random configuration: the same algorithm in
    three scalar types, so differences are rounding of differently associated products."""
    bodies, lay = TREES[case]
    n = lay.n_q
    rng = np.random.default_rng(seed)
    qv, qdv = scale * rng.normal(size=n), rng.normal(size=n)
    fv = [rng.normal(size=6) for _ in bodies]
    ref = _values(n, *_evaluate(bodies, lay, qv, qdv, fv))
    bound = _abs_bound(bodies, lay, qv)
    for kind in (ca.SX, ca.MX):
        q, qd = kind.sym("q", n), kind.sym("qd", n)
        out = _evaluate(bodies, lay, q, qd, [kind(ca.DM(f)) for f in fv])

        def value(x, q=q, qd=qd):
            return np.array(ca.Function("v", [q, qd], [x])(qv, qdv))

        jacs, vel, proj = _values(n, *out, value=value)
        for got, want, tol in zip(jacs, ref[0], bound, strict=True):
            np.testing.assert_array_less(np.abs(got - want), 64 * EPS * tol + 1e-300)
        for got, want, tol in zip(vel, ref[1], bound, strict=True):
            # ξ = J q̇ rounds within γ_n |J| |q̇| on top of J's own rounding
            lim = (64 + n) * EPS * (tol @ np.abs(qdv))
            np.testing.assert_array_less(np.abs(got - want), lim + 1e-300)
        lim = 64 * EPS * sum(t.T @ np.abs(f) for t, f in zip(bound, fv, strict=True))
        np.testing.assert_array_less(np.abs(proj - ref[2]), lim + 1e-300)


@pytest.mark.parametrize("case", sorted(TREES), ids=sorted(TREES))
def test_recursion_jacobian_is_the_ad_derivative_of_the_velocities(case):
    """J_i from the forward pass == ∂ξ_i/∂q̇ by CasADi AD of the recursion's ξ_i (SX), and
    Σ J_iᵀ f_i of the backward pass == the dense sum (numpy)."""
    bodies, lay = TREES[case]
    n = lay.n_q
    q, qd = ca.SX.sym("q", n), ca.SX.sym("qd", n)
    maps = recursion.junctions(bodies, lay, q)
    jacs = jp.body_jacobians(bodies, lay, maps)
    xis = jp.body_velocities(bodies, lay, maps, qd)
    rng = np.random.default_rng(3)
    qv = 0.4 * rng.normal(size=n)
    for jac, xi in zip(jacs, xis, strict=True):
        if jac is None:
            assert xi is None
            continue
        f = ca.Function("j", [q], [jp.dense_jacobian(jac, n), ca.jacobian(xi, qd)])
        got, want = (np.array(v) for v in f(qv))
        # ξ is linear in q̇: AD returns the very coefficients, up to the re-association of
        # sums of ≤ 3 terms of size ≤ |J|
        np.testing.assert_allclose(got, want, rtol=0, atol=8 * EPS * np.abs(want).max())
    fs = [rng.normal(size=6) for _ in bodies]
    mapv = recursion.junctions(bodies, lay, qv)
    parts = jp.project_wrenches(bodies, lay, mapv, fs)
    got = np.zeros(n)
    for idx, v in parts:
        np.add.at(got, idx, v)
    dense = [jp.dense_jacobian(j, n, like=qv) for j in jp.body_jacobians(bodies, lay, mapv)]
    want = sum(j.T @ f for j, f in zip(dense, fs, strict=True))
    scale = sum(np.abs(j).T @ np.abs(f) for j, f in zip(dense, fs, strict=True))
    np.testing.assert_array_less(np.abs(got - want), 64 * EPS * scale + 1e-300)


def test_poses_agree_in_numpy_and_sx():
    """r_i, R_i of the forward pass: numpy == SX evaluated at the same q."""
    bodies, lay = TREES["free"]
    n = lay.n_q
    q = ca.SX.sym("q", n)
    qv = 0.5 * np.random.default_rng(5).normal(size=n)
    sx = jp.body_poses(bodies, recursion.junctions(bodies, lay, q), q)
    f = ca.Function("p", [q], [v for pose in sx for v in pose])(qv)
    num = [v for pose in jp.body_poses(bodies, recursion.junctions(bodies, lay, qv), qv)
           for v in pose]
    for got, want in zip(f, num, strict=True):
        # products of ≤ 3 rotations and arms of size ≤ 2 m: a few ε of 2
        np.testing.assert_allclose(np.array(got).reshape(np.shape(want)), want, rtol=0,
                                   atol=32 * EPS * 2.0)


@pytest.mark.parametrize("module, name", [
    (reduced, "junctions"), (reduced, "body_jacobians"),
    (kinematics, "junctions"), (kinematics, "body_jacobians"), (kinematics, "body_velocities"),
    (structured, "junctions"), (structured, "body_jacobians"), (structured, "body_velocities"),
    (structured, "project_wrenches")],
    ids=lambda v: getattr(v, "__name__", v))
def test_the_three_users_call_the_one_recursion(module, name):
    """Model D, the symbolic model and the generated code take their kinematics from
    cmsgen.symbolic.recursion and its passes, cmsgen.symbolic.jacobians (no copy of their
    own)."""
    home = recursion if name == "junctions" else jp
    assert getattr(module, name) is getattr(home, name)
