"""The modal response (``frf --modal K``): a count of modes that ends inside a repeated root
is refused (the rigid-body modes one root), and with rigid-body modes and structural damping
the modal response is the direct one down to very low frequency."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from cmsgen.api.frf import frf
from cmsgen.errors import InputError

#: A tube (equal bending stiffness in y and z: every bending root a pair), every normal mode
#: of its component kept; SET and BOUNDARY filled in.
TUBE = """\
name = "tube"
root = "b"
[material.al]
E = 7.0e10
rho = 2700.0
nu = 0.3
[section.tube]
type = "circular_tube"
outer_diameter = 0.1
thickness = 0.005
[component.b]
fe = {{ generator = "beam", length = 2.0, elements = 10, material = "al", section = "tube", \
theory = "euler-bernoulli" }}
modes = {{ set = "{set}", normal = "all" }}
damping = {{ structural = 0.03 }}
{boundary}
"""
CLAMPED = TUBE.format(set="fixed", boundary="[boundary]\nclamped = [1]")
FREE = TUBE.format(set="free", boundary="")   # 6 rigid-body modes, 66 in all


@pytest.fixture
def tube(tmp_path):
    def write(text: str):
        p = tmp_path / "tube.toml"
        p.write_text(text)
        return p
    return write


@pytest.mark.parametrize(("text", "modal", "expect"), [
    pytest.param(CLAMPED, 1, r"modal: 1 modes end inside a repeated root \(modes 1 to 2, "
                 r"23\.96 Hz.*keep 2 modes", id="clamped-first-bending-pair"),
    pytest.param(FREE, 2, r"modal: 2 modes end inside the 6 rigid-body modes.*keep 6 modes",
                 id="free-rigid-modes"),
    pytest.param(FREE, 7, r"modal: 7 modes end inside a repeated root \(modes 7 to 8.*keep 6 "
                 r"or 8 modes", id="free-first-bending-pair"),
])
def test_a_count_inside_a_repeated_root_is_refused(tube, text, modal, expect):
    """The clamped tube's --modal 1 gave |x| 2.5e-6 for a z force (the y mode of the pair,
    the one-mode oracle 2.19e-5); the free tube's --modal 2 gave −0.0598 at 0.1 Hz, 4 gave
    −1.063, 6 and direct −1.2574."""
    with pytest.raises(InputError, match=expect):
        frf(tube(text), ["b:11:uz"], ["b:11:uz"], 0.5, 400.0, 2, modal=modal)


@pytest.mark.parametrize(("text", "modal"), [
    pytest.param(CLAMPED, 2, id="clamped-pair-whole"),
    pytest.param(FREE, 6, id="free-rigid-whole"),
    pytest.param(FREE, 8, id="free-pair-whole"),
])
def test_a_count_of_whole_roots_is_accepted(tube, text, modal):
    rep = frf(tube(text), ["b:11:uz"], ["b:11:uz"], 0.5, 1.0, 2, modal=modal)
    assert np.all(np.isfinite(rep.values))


@pytest.mark.parametrize("f_hz", [1e-6, 1e-5, 1e-4, 1.0],
                         ids=["1e-6Hz", "1e-5Hz", "1e-4Hz", "1Hz"])
def test_modal_with_rigid_modes_and_structural_damping_equals_direct(tube, f_hz):
    """Every mode of the free tube, g = 0.03: the modal response is the direct one to
    round-off, and no solve is ill-conditioned (it was 97 % off at 1e-6 Hz, 7 % at 1e-5,
    7e-4 at 1e-4: Φᵀ D Φ's round-off coupled the rigid and flexible modes, solved whole,
    with scipy's "ill-conditioned matrix" warning)."""
    p = tube(FREE)
    args = (["b:11:uz:2:30", "b:6:ry:-3:-45"], ["b:11:uz", "b:3:ry"], f_hz, 2 * f_hz, 2)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        direct = frf(p, *args).values
        modal = frf(p, *args, modal=66).values
    np.testing.assert_allclose(modal, direct, rtol=1e-9)


#: A clamped platform with an arm on a free joint axis x (one rigid-body mode, the joint
#: coordinate), structural damping 0.05 / 0.01: 10 coordinates in all.
M1C = """\
name = "m1c"
root = "plat"
[material.al]
E = 7.0e10
rho = 2700.0
nu = 0.3
[section.tube]
type = "circular_tube"
outer_diameter = 0.1
thickness = 0.005
[component.plat]
fe = { generator = "beam", length = 2.0, elements = 4, material = "al", section = "tube" }
modes = { set = "constraint", normal = 2 }
damping = { structural = 0.05 }
[component.arm]
fe = { generator = "beam", length = 1.5, elements = 4, material = "al", section = "tube" }
modes = { set = "fixed", normal = 2 }
damping = { structural = 0.01 }
[[attach]]
name = "arm"
component = "arm"
parent = "plat"
parent_node = 5
node = 1
orientation = { sequence = "zyx", angles = [30, 20, 10] }
free_axes = ["x"]
[[payload]]
instance = "arm"
node = 5
mass = 3.0
offset = [0.1, 0.05, 0.0]
inertia = [[0.2, 0.01, 0.0], [0.01, 0.25, 0.0], [0.0, 0.0, 0.1]]
[boundary]
clamped = [1]
"""


@pytest.mark.parametrize("f_hz", [1e-100, 1e-12, 1e-6, 1.0],
                         ids=["1e-100Hz", "1e-12Hz", "1e-6Hz", "1Hz"])
def test_modal_with_every_mode_equals_direct_on_a_free_joint(tube, f_hz):
    """Every mode of m1c: the modal response is the direct one (= an 80-digit solve,
    −7.5994e-5 for arm:3:rx) at every frequency. The rigid block was eigh's λ ≈ 0 vector,
    whose round-off projection of the force (0 on the joint coordinate) was divided by ω²:
    −0.00188 at 1e-6 Hz, −1.8e9 at 1e-12 Hz, −1.8e185 at 1e-100 Hz, without a warning."""
    p = tube(M1C)
    args = (["arm:5:uz"], ["arm:5:uz", "arm:3:rx"], f_hz, f_hz, 1)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        direct = frf(p, *args).values
        modal = frf(p, *args, modal=10).values
    np.testing.assert_allclose(modal, direct, rtol=1e-9)


@pytest.mark.parametrize("f_hz", [1e-6, 1e-4, 1e-3], ids=["1e-6Hz", "1e-4Hz", "1e-3Hz"])
def test_a_damper_on_a_rigid_motion_direct_and_modal(tube, f_hz):
    """The free tube with a damper to ground at its tip (uz, c = 50), every mode: direct and
    modal agree, without a warning; the force and moment in the x-z plane leave rx
    unexcited, and the tip's uz is the damped rigid response ∝ 1/ω (−795.77j at 1e-6 Hz).
    Solved whole in the original coordinates the direct one was K's null-space round-off
    over ω² (−6964j at 1e-6 Hz, flagged "singular to round-off"), the modal one took the
    λ ≈ 0 vectors' round-off (b:3:rx 2.86)."""
    p = tube(FREE.replace("structural = 0.03", 'structural = 0.03, dampers = [{ node_a = 11, '
                          'dof = "uz", c = 50.0 }]'))
    args = (["b:11:uz", "b:6:ry"], ["b:11:uz", "b:3:rx"], f_hz, f_hz, 1)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        direct = frf(p, *args).values[:, 0]
        modal = frf(p, *args, modal=66).values[:, 0]
    np.testing.assert_allclose(modal, direct, rtol=0, atol=1e-9 * abs(direct[0]))
    assert abs(direct[1]) < 1e-15 * abs(direct[0])
    np.testing.assert_allclose(direct[0].imag * f_hz, -795.774715e-6, rtol=1e-6)
