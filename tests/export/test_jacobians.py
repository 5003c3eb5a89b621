"""Recursive body Jacobians and velocities == the SX kinematics of cmsgen.symbolic."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest
import scipy.sparse as sp

from cmsgen.export.jacobians import body_jacobians, body_velocities
from cmsgen.geometry.rotations import dcm
from cmsgen.symbolic import BodyData, build_model
from cmsgen.symbolic.kinematics import body_motions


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
    rng = np.random.default_rng(9)
    root = _body("hub", None, 5, 4, rng, axes=root_axes)
    arm = _body("arm", 0, 4, 3, rng, joint=root.coords[2], pmodes=root.modes[12:18],
                axes=("free", "locked", "free"), orient=dcm("zyx", [30, 10, -20]))
    rigid = _body("stub", 0, 2, 0, rng, joint=root.coords[4], pmodes=None,
                  axes=("locked", "free", "locked"))
    tip = _body("tip", 1, 3, 2, rng, joint=arm.coords[3], pmodes=arm.modes[18:24],
                axes=("locked",) * 3)
    return build_model([root, arm, rigid, tip])


@pytest.mark.parametrize("root_axes", [("free",) * 3, ("locked",) * 3], ids=["free", "clamped"])
def test_jacobians_and_velocities_equal_the_sx_kinematics(root_axes):
    model = _tree(root_axes)
    n = model.n_q
    qs, qds = ca.SX.sym("q", n), ca.SX.sym("qd", n)
    motions = body_motions(list(model.bodies), model.layout, qs, qds, ca.SX(0, 1),
                           ca.SX(0, 1))
    q, qd = ca.MX.sym("q", n), ca.MX.sym("qd", n)
    maps: list = []
    jacs = body_jacobians(model, q, maps)
    xis = body_velocities(model, qd, maps)
    rng = np.random.default_rng(1)
    qv, qdv = 0.3 * rng.normal(size=n), rng.normal(size=n)
    moving = 0
    for mo, jac, xi in zip(motions, jacs, xis, strict=True):
        ref_xi = ca.Function("x", [qs, qds], [ca.vertcat(mo.v, mo.w)])(qv, qdv)
        ref_j = np.array(ca.Function("j", [qs], [ca.densify(
            ca.jacobian(ca.vertcat(mo.v, mo.w), qds))])(qv))
        if jac is None:
            assert xi is None and np.abs(ref_j).max() == 0.0
            continue
        moving += 1
        idx, jd = np.concatenate([jac.parent, jac.joint]), jac.full()
        got_j = np.zeros((6, n))
        got_j[:, idx] = np.array(ca.Function("g", [q], [jd])(qv))
        np.testing.assert_allclose(got_j, ref_j, rtol=0, atol=1e-13 * np.abs(ref_j).max())
        got_xi = np.array(ca.Function("v", [q, qd], [xi])(qv, qdv))
        np.testing.assert_allclose(got_xi, np.array(ref_xi), rtol=1e-13, atol=1e-13)
    assert moving == (4 if root_axes[0] == "free" else 3)
