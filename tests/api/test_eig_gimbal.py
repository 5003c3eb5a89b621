"""``eig --at`` on joints with two free axes: the symbolic model's x → y → z gimbal, turned,
against the global FE model of the same gimbal (:func:`cmsgen.api.turned.turned`,
:func:`~cmsgen.api.turned.turned_joint_axes`).

Turning a joint's later (inner) axis moves its earlier (outer) free axis in the child frame;
the FE model follows it (``assemble_global(..., joint_axes=...)``), and so must every mode of
the child (appendix A's correction removes its interface rotation about such an axis,
:attr:`~cmsgen.modes.interface.Interface.corrected_axes`). With every mode kept the two then
agree to round-off (measured ≤ 4e-10 on these cases; the gaps they replace were 1e-4 … 1.3)."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
import scipy.linalg as sla

from cmsgen.api.eig import eig
from cmsgen.api.turned import turned, turned_joint_axes
from cmsgen.assembly.global_fe import assemble_global
from cmsgen.errors import InputError, NumericalWarning
from cmsgen.model.loader import load_structure
from cmsgen.modes import ModeSetCache
from cmsgen.modes.interface import Interface
from cmsgen.symbolic.linear import linear_model
from cmsgen.synthesis.reduced import synthesise
from cmsgen.synthesis.solve import reduced_eigen, scaled_eigh

#: Relative gap of the flexible frequencies accepted as round-off: cond(M) of these models is
#: ~1e8 as assembled (5e5 Jacobi-scaled); the measured gaps are ≤ 4e-10.
RTOL = 1e-7

TREE = """
name = "gimbal"
root = "mast"

[component.mast]
modes = {{ set = "free", normal = "all" }}

[component.mast.fe]
generator = "beam"
length = 6.0
elements = 8
direction = [0, 0, 1]
reference = [1, 0, 0]
material = {{ E = 7.0e10, rho = 2700.0, nu = 0.33 }}
section = {{ type = "circular_tube", outer_diameter = 0.08, thickness = 0.003 }}

[component.arm]
modes = {{ set = "{arm_set}", normal = {normal} }}

[component.arm.fe]
generator = "beam"
length = 3.0
elements = 6
material = {{ E = 1.2e11, rho = 1600.0, nu = 0.3 }}
section = {{ type = "rectangular_tube", width = 0.06, height = 0.03, thickness = 0.002 }}

[boundary]
clamped = [1]

[[attach]]
name = "arm1"
component = "arm"
parent = "mast"
parent_node = 9
node = 1
orientation = {{ sequence = "zyx", angles = [20, -10, 35] }}
free_axes = {free}

[[payload]]
instance = "arm1"
node = 7
mass = 4.0
offset = [0.1, 0.05, 0.0]
"""


def _structure(write_toml, free: str, arm_set: str = "free", normal: str = '"all"'):
    return load_structure(write_toml(TREE.format(free=free, arm_set=arm_set, normal=normal)))


def _gap(s, at: dict[str, float], joint_axes=None) -> float:
    """Largest relative gap of the flexible frequencies: --at against the FE gimbal."""
    lin = linear_model(s, at=at, cache=ModeSetCache())
    g = assemble_global(turned(s, at), joint_axes=(turned_joint_axes(at) if joint_axes is None
                                                  else joint_axes))
    lam, *_ = scaled_eigh(lin.stiffness, lin.mass, "linearised")
    lam_fe, *_ = scaled_eigh(g.stiffness.toarray(), g.mass.toarray(), "global")
    assert lam.size == lam_fe.size
    flex = lam_fe > 1e-8 * lam_fe.max()
    return float(np.max(np.abs(np.sqrt(lam[flex] / lam_fe[flex]) - 1.0)))


CASES = [('["x", "y"]', {"arm1:y": 30.0}, "free"),
         ('["x", "y"]', {"arm1:y": 30.0}, "fixed"),
         ('["x", "y"]', {"arm1:y": 30.0}, "constraint"),
         ('["x", "y"]', {"arm1:y": -40.0, "arm1:x": 25.0}, "free"),
         ('["y", "z"]', {"arm1:z": 30.0}, "loaded"),
         ('["x", "z"]', {"arm1:z": 45.0}, "free"),
         ('["x", "y", "z"]', {"arm1:z": 20.0, "arm1:y": 30.0}, "free")]


@pytest.mark.parametrize(("free", "at", "arm_set"), CASES,
                         ids=["xy-inner-free", "xy-inner-fixed", "xy-inner-constraint",
                              "xy-both-reversed", "yz-inner-loaded", "xz-inner",
                              "xyz-two-reversed"])
def test_turned_gimbal_with_every_mode_equals_global_fe(write_toml, free, at, arm_set):
    assert _gap(_structure(write_toml, free, arm_set), at) <= RTOL


def test_the_child_frame_axes_are_not_the_turned_gimbal(write_toml):
    """The oracle sees the difference: the FE joint about the child's own axes (what the
    structure file says at rest) is another structure once the inner axis turns."""
    s = _structure(write_toml, '["x", "y"]')
    assert _gap(s, {"arm1:y": 30.0}, joint_axes={}) > 1e-2


def test_modes_that_keep_the_outer_axis_rotation_miss_the_turned_gimbal(write_toml,
                                                                         monkeypatch):
    """Appendix A's correction about the locked axes only (the torsion of the arm rotates its
    interface about x, the outer axis) leaves a gap far above round-off."""
    s = _structure(write_toml, '["x", "y"]')
    monkeypatch.setattr(Interface, "corrected_axes", property(lambda j: j.locked_axes))
    assert _gap(s, {"arm1:y": 30.0}) > 1e3 * RTOL


@pytest.mark.parametrize(("free", "arm_set"), [('["x", "y"]', "free"), ('["x", "z"]', "fixed"),
                                               ('["y", "z"]', "loaded")],
                         ids=["xy-free", "xz-fixed", "yz-loaded"])
def test_the_outer_axis_correction_leaves_every_eigenvalue_at_rest(write_toml, monkeypatch,
                                                                   free, arm_set):
    """The extra correction subtracts rigid rotations about a free axis, which the joint
    angle carries: a truncated set spans with its joint coordinates what it spanned. Equal
    to the eigensolve's round-off, n ε cond(D M D) (Jacobi-scaled; measured ≤ 7e-10
    against a bound of ~1e-8), where a changed span would move them by ~1e-3."""
    s = _structure(write_toml, free, arm_set, normal="8")
    res = reduced_eigen(synthesise(s, cache=ModeSetCache()))
    monkeypatch.setattr(Interface, "corrected_axes", property(lambda j: j.locked_axes))
    before = reduced_eigen(synthesise(s, cache=ModeSetCache()))
    lam = res.eigenvalues
    flex = lam > 1e-8 * lam.max()
    rtol = lam.size * np.finfo(float).eps * max(res.cond_mass_scaled, before.cond_mass_scaled)
    assert rtol < 1e-6
    np.testing.assert_allclose(lam[flex], before.eigenvalues[flex], rtol=rtol)


def test_at_items_in_any_order_name_one_configuration(write_toml):
    s = _structure(write_toml, '["x", "y", "z"]')
    a = {"arm1:z": 20.0, "arm1:x": -15.0, "arm1:y": 30.0}
    b = dict(reversed(list(a.items())))
    ca, cb = (turned(s, x).attachment("arm1").orientation.matrix() for x in (a, b))
    np.testing.assert_array_equal(ca, cb)
    np.testing.assert_array_equal(turned_joint_axes(a)["arm1"], turned_joint_axes(b)["arm1"])
    assert not np.allclose(sla.expm(np.zeros((3, 3))), ca)        # a real turn


@pytest.mark.parametrize("y", [89.0, 89.99], ids=["1deg", "0.01deg"])
def test_near_gimbal_lock_keeps_every_rigid_mode(write_toml, y):
    """A spherical joint's x and z axes close in on each other as y → 90° (cond of the
    Jacobi-scaled M0 1.8e10 at 89°, 1.8e14 at 89.99°): the joint coordinates are deflated
    (:func:`cmsgen.synthesis.solve.deflated_eigh`), so the three stay at 0 Hz, and at 1° the
    flexible modes follow the FE gimbal within RTOL (measured 3.9e-9), where the full pencil
    called a joint mode a negative eigenvalue. At 0.01° (measured 3.6e-5 from FE) the
    ill-conditioning is said in a warning."""
    s = _structure(write_toml, '["x", "y", "z"]')
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always", NumericalWarning)
        r = eig(s, 20, at=[f"arm1:y={y}", "arm1:z=20"], compare_fe=True)
    assert r.n_rigid == 3 and int(np.sum(r.fe_hz == 0.0)) == 3
    warned = any("ill-conditioned" in str(w.message) for w in seen)
    assert warned is (y != 89.0)
    if y == 89.0:
        flex = r.fe_hz > 0.0
        assert np.max(np.abs(r.cms_hz[flex] / r.fe_hz[flex] - 1.0)) <= RTOL


@pytest.mark.parametrize("y", ["90", "-90", "270", "89.99999999"],
                         ids=["90", "minus-90", "270", "1e-8-off"])
def test_gimbal_lock_is_refused_naming_the_item(write_toml, y):
    s = _structure(write_toml, '["x", "y", "z"]')
    with pytest.raises(InputError, match=f"arm1:y={y}.*gimbal lock") as err:
        eig(s, 10, at=[f"arm1:y={y}"])
    assert err.value.key == "at"


def test_y_at_90_without_free_x_and_z_is_no_lock(write_toml):
    """Only a joint whose x and z are both free locks: with x, y free, y = 90° is a pose."""
    r = eig(_structure(write_toml, '["x", "y"]'), 10, at=["arm1:y=90"], compare_fe=True)
    flex = r.fe_hz > 0.0
    assert r.n_rigid == 2
    assert np.max(np.abs(r.cms_hz[flex] / r.fe_hz[flex] - 1.0)) <= RTOL
