"""Global FE assembly against independent single-FE models of the same structures."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg as sla
import scipy.sparse as sp

from cmsgen.assembly.global_fe import assemble_global
from cmsgen.fe.frame import assemble_frame
from cmsgen.fe.material import Material
from cmsgen.fe.rigid import rigid_body_mass, skew
from cmsgen.fe.section import circular_tube
from cmsgen.model.loader import load_structure

from structures import two_beam_toml

AL = Material(7.2e10, 2700.0, 0.3)
TUBE = circular_tube(0.1, 0.005)


def _dense_eigs(k, m, n):
    kd = k.toarray() if sp.issparse(k) else k
    md = m.toarray() if sp.issparse(m) else m
    return sla.eigh(kd, md, eigvals_only=True, subset_by_index=[0, n - 1])


def _one_fe(second_leg: np.ndarray):
    """The two-beam structure as ONE FE model: leg 1 along x (nodes 0..10), leg 2 from the tip."""
    x = np.linspace(0.0, 2.0, 11)
    leg1 = np.c_[x, 0 * x, 0 * x]
    leg2 = leg1[-1] + np.linspace(0.0, 2.0, 11)[1:, None] * second_leg[None, :]
    xyz = np.r_[leg1, leg2]
    el = np.c_[np.arange(20), np.arange(1, 21)]
    return assemble_frame(xyz, np.arange(1, 22), el, AL, TUBE)


CASES = [
    ("L-frame", "[90, 0, 0]", np.array([0.0, 1.0, 0.0])),
    ("collinear-rolled-37deg", "[0, 0, 37]", np.array([1.0, 0.0, 0.0])),
    ("out-of-plane", "[0, -90, 0]", np.array([0.0, 0.0, 1.0])),
    ("oblique", "[30, -20, 50]", None),
]


@pytest.mark.parametrize(("angles", "leg"), [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_clamped_two_instances_equal_one_fe_model(write_toml, angles, leg):
    s = load_structure(write_toml(two_beam_toml(angles=angles)))
    g = assemble_global(s)
    if leg is None:
        leg = s.attachment("b1").orientation.matrix()[:, 0]
    fe = _one_fe(leg)
    keep = np.arange(6, fe.n_dof)
    ref = _dense_eigs(fe.stiffness[keep][:, keep], fe.mass[keep][:, keep], 12)
    got = _dense_eigs(g.stiffness, g.mass, 12)
    # identical up to the round-off of dense eigh on matrices of condition ~1e9
    np.testing.assert_allclose(got, ref, rtol=1e-8)
    assert g.n_dof == fe.n_dof - 6


def test_placement_puts_child_node_on_parent_node(write_toml):
    g = assemble_global(load_structure(write_toml(two_beam_toml(angles="[30, -20, 50]"))))
    fe_b = g.instance_models["b1"]
    tip_a = g.placements["a"].to_root(g.instance_models["a"].coords[[10]])
    root_b = g.placements["b1"].to_root(fe_b.coords[[0]])
    np.testing.assert_allclose(root_b, tip_a, atol=1e-14)


@pytest.mark.parametrize(("free", "n_zero"), [("[]", 6), ('["z"]', 7), ('["x", "y"]', 8),
                                              ('["x", "y", "z"]', 9)],
                         ids=["clamped-joint", "revolute", "universal", "spherical"])
def test_free_structure_rigid_body_count(write_toml, free, n_zero):
    s = load_structure(write_toml(two_beam_toml(free_axes=free, clamped="")))
    g = assemble_global(s)
    lam = _dense_eigs(g.stiffness, g.mass, 12)
    scale = lam[-1]
    assert np.sum(np.abs(lam) < 1e-8 * scale) == n_zero
    assert len(g.joint_dofs) == n_zero - 6


def test_revolute_joint_equals_constrained_hinge(write_toml):
    """Free axis z of the child ⇔ a one-FE model with the joint node duplicated and the two
    copies tied in every DOF but rz by linear constraints G u = 0, eliminated with a dense
    null-space basis (an independent algorithm)."""
    s = load_structure(write_toml(two_beam_toml(angles="[90, 0, 0]", free_axes='["z"]')))
    g = assemble_global(s)
    x = np.linspace(0.0, 2.0, 11)
    leg1 = np.c_[x, 0 * x, 0 * x]
    leg2 = leg1[-1] + np.linspace(0.0, 2.0, 11)[:, None] * np.array([0.0, 1.0, 0.0])
    xyz = np.r_[leg1, leg2]                       # node index 11 duplicates node index 10
    el = np.r_[np.c_[np.arange(10), np.arange(1, 11)], np.c_[np.arange(11, 21),
                                                               np.arange(12, 22)]]
    fe = assemble_frame(xyz, np.arange(1, 23), el, AL, TUBE)
    gmat = np.zeros((5 + 6, fe.n_dof))
    for d in range(5):                            # ux uy uz rx ry tied; rz (the hinge) free
        gmat[d, 60 + d], gmat[d, 66 + d] = 1.0, -1.0
    gmat[5:, :6] = np.eye(6)                      # clamped root node
    t = sla.null_space(gmat)
    ref = _dense_eigs(t.T @ fe.stiffness @ t, t.T @ (fe.mass @ t), 10)
    got = _dense_eigs(g.stiffness, g.mass, 10)
    # the in-plane hinge is a mechanism: one zero-frequency mode, then the flexible modes
    assert abs(got[0]) < 1e-6 * got[1] and abs(ref[0]) < 1e-6 * ref[1]
    np.testing.assert_allclose(got[1:], ref[1:], rtol=1e-8)
    assert g.n_dof == t.shape[1]


def test_payload_adds_rigid_body_mass(write_toml):
    extra = """
[[payload]]
instance = "b1"
node = 11
mass = 16.0
offset = [0.1, 0.2, -0.3]
inertia = [[3.0, 0.1, 0.0], [0.1, 4.0, 0.2], [0.0, 0.2, 5.0]]
"""
    s0 = load_structure(write_toml(two_beam_toml(clamped="", extra=""), "a.toml"))
    s1 = load_structure(write_toml(two_beam_toml(clamped="", extra=extra), "b.toml"))
    g0, g1 = assemble_global(s0), assemble_global(s1)
    fe = g1.instance_models["b1"]
    dm = rigid_body_mass(fe.mass - g0.instance_models["b1"].mass, fe.coords, np.zeros(3))
    c = fe.coords[10] + np.array([0.1, 0.2, -0.3])
    jc = np.array([[3.0, 0.1, 0.0], [0.1, 4.0, 0.2], [0.0, 0.2, 5.0]])
    np.testing.assert_allclose(dm[:3, :3], 16.0 * np.eye(3), atol=1e-12)
    np.testing.assert_allclose(dm[3:, :3], 16.0 * skew(c), atol=1e-12)
    np.testing.assert_allclose(dm[3:, 3:], jc - 16.0 * skew(c) @ skew(c), atol=1e-12)
    total0 = rigid_body_mass(g0.instance_models["a"].mass, g0.instance_models["a"].coords)[0, 0]
    assert total0 == pytest.approx(2700.0 * TUBE.A * 2.0, rel=1e-12)


def test_selector_reaches_dependent_interface_dof(write_toml):
    s = load_structure(write_toml(two_beam_toml(angles="[90, 0, 0]")))
    g = assemble_global(s)
    from cmsgen.model.node_items import DofAddress

    row_child = g.selector(DofAddress("b1", 1, "ux"))    # child x = parent y at the joint
    row_parent = g.selector(DofAddress("a", 11, "uy"))
    assert (row_child - row_parent).nnz == 0 or abs(row_child - row_parent).max() < 1e-15
