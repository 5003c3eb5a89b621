"""Recursive kinematics: body velocities are the true time derivatives of the poses."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from cmsgen.fe.rigid import skew
from cmsgen.geometry.rotations import dcm
from cmsgen.symbolic.kinematics import body_motions, make_layout


def _motion_function(bodies):
    layout = make_layout(bodies)
    n, nd = layout.n_q, layout.n_driven
    q, qd = ca.SX.sym("q", n), ca.SX.sym("qd", n)
    th, thd = ca.SX.sym("th", nd), ca.SX.sym("thd", nd)
    mos = body_motions(bodies, layout, q, qd, th, thd)
    outs = []
    for mo in mos:
        outs += [mo.v, mo.w, mo.r, mo.R]
    return layout, ca.Function("mo", [q, qd, th, thd], outs)


@pytest.mark.parametrize("axes", [("free", "locked", "locked"), ("free", "free", "free"),
                                  ("driven", "locked", "free")],
                         ids=["revolute", "spherical", "driven+free"])
def test_velocities_are_pose_derivatives(fe, axes) -> None:
    """v_i = R_iᵀ ṙ_i and [ω_i×] = R_iᵀ Ṙ_i (central differences along q + t q̇, θ + t θ̇)."""
    bodies = fe.platform_and_panel(orientation=dcm("zyx", [30, -20, 50]), panel_axes=axes)
    layout, f = _motion_function(bodies)
    rng = np.random.default_rng(2)
    n, nd = layout.n_q, layout.n_driven
    q, qd = rng.normal(size=n), rng.normal(size=n)
    q[layout.modal[0][0]:] *= 0.3                       # large but finite deformations
    th, thd = rng.normal(size=nd), rng.normal(size=nd)
    h = 1e-6
    plus = f(q + h * qd, qd, th + h * thd, thd)
    minus = f(q - h * qd, qd, th - h * thd, thd)
    now = f(q, qd, th, thd)
    for b in range(len(bodies)):
        v, w, _, rot = (np.array(now[4 * b + k]) for k in range(4))
        rdot = (np.array(plus[4 * b + 2]) - np.array(minus[4 * b + 2])) / (2 * h)
        rotdot = (np.array(plus[4 * b + 3]) - np.array(minus[4 * b + 3])) / (2 * h)
        np.testing.assert_allclose(rot.T @ rot, np.eye(3), atol=1e-13)
        np.testing.assert_allclose(v.ravel(), rot.T @ rdot.ravel(), atol=1e-7)
        np.testing.assert_allclose(skew(w.ravel()), rot.T @ rotdot, atol=1e-7)


def test_layout_names_and_order(fe) -> None:
    bodies = fe.platform_and_panel(panel_axes=("driven", "free", "locked"))
    layout = make_layout(bodies)
    assert layout.names == ("platform:pos_x", "platform:pos_y", "platform:pos_z",
                            "platform:phi1", "platform:phi2", "platform:phi3",
                            "platform:eta1", "platform:eta2", "platform:eta3", "panel:rot_y",
                            "panel:eta1", "panel:eta2")
    assert layout.driven_names == ("panel:rot_x",)
    assert layout.joint[1] == (("driven", 0), ("free", 9), ("locked", -1))
    assert layout.modal == ((6, 9), (10, 12))
