"""Responses at a joint node (child and parent side, every DOF) of model D with all modes kept
against the global FE, for a free, a locked and a driven joint axis.

A free root holds beam ``b1`` (at ``a:11``) and a damper on b1 (uy of nodes 3 and 7, in b1's
frame), which rigid rotations work against: the rigid-body motions (and the free axis's
mechanism) are not null vectors of C. Model D (dense) solves them in exact-null coordinates;
the sparse global FE solved the whole system, its K's round-off along them divided by ω² in
the answer: 2.7e-6 of the largest response at 0.01 Hz (b1:1:uy), and on the 17-digit frame
with two arms between collinear free axes −1.7e-6 rad at ``arm:1:rx`` where the response is 0
(no hinge passes a torque about that axis), next to 0.39 rad elsewhere: 1.5e6 times model D's
round-off. It is now solved with them made exactly null too
(analysis.rigid_split.held_extension).
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest

from cmsgen.api.frf import frf

from structures import rounded_box_frame, two_beam_toml, with_damped_arm

FORCES = ["a:6:uz", "b1:11:uy:2:30", "b1:6:rx"]
DOFS = ("ux", "uy", "uz", "rx", "ry", "rz")
RESPONSES = [f"{side}:{d}" for side in ("b1:1", "a:11") for d in DOFS]
JOINTS = {"free": 'free_axes = ["y"]', "locked": "free_axes = []",
          "driven": 'free_axes = ["y"]\ndriven_axes = ["z"]'}
ALL = 'modes = { set = "%s", normal = "all" }'


def _toml(joint: str) -> str:
    text = two_beam_toml(angles="[90, 20, 0]", clamped="")
    text = text.replace('modes = { set = "fixed", normal = 6 }', ALL % "free")
    text = text.replace("free_axes = []", JOINTS[joint])
    fe_b = text.index("\n", text.index("[component.b]\nfe = ") + len("[component.b]\n"))
    damping = ("damping = { structural = 0.02, dampers = [{ node_a = 3, node_b = 7, "
               'dof = "uy", c = 30.0 }] }')
    return f"{text[:fe_b]}\n{ALL % 'fixed'}\n{damping}{text[fe_b:]}"


@pytest.fixture(scope="module", params=list(JOINTS))
def responses(request, tmp_path_factory):
    path = Path(tmp_path_factory.mktemp(request.param)) / "s.toml"
    path.write_text(_toml(request.param))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")          # (was: the damper: not split off)
        return frf(path, FORCES, RESPONSES, 0.01, 1.0, 3, compare_fe=True)


@pytest.mark.parametrize("dof", RESPONSES)
def test_a_joint_node_response_is_the_global_fe_one(responses, dof):
    """Within 1e-12 of the largest response at that frequency (measured ≤ 3.1e-14; b1:1:uy
    was 2.7e-6 off at 0.01 Hz, 2e-9 at 0.5 Hz)."""
    rep = responses
    k = RESPONSES.index(dof)
    scale = np.abs(rep.fe_values).max(axis=0)
    assert np.all(np.abs(rep.values[k] - rep.fe_values[k]) <= 1e-12 * scale), (
        np.abs(rep.values[k] - rep.fe_values[k]) / scale)


#: A second damped arm on the first one's tip, free about y (along the first arm) and z.
ARM2 = """
[[attach]]
name = "arm2"
component = "arm"
parent = "arm"
parent_node = 7
node = 1
orientation = { sequence = "zyx", angles = [90, 0, 0] }
free_axes = ["y", "z"]
"""


def test_a_rotation_no_hinge_drives_is_zero_in_the_global_fe_too(tmp_path):
    """The frame's arm (free about its own axis x) carries arm2 at its tip on free axes
    y, z, y along the arm's axis: no torque about it reaches the arm, whose rotation there is
    0 at every frequency. At 0.05 Hz model D gave 1.1e-12 rad, the global FE −1.7e-6 rad
    (4e-6 of f:1:rx, 0.39 rad); now both within 1e-11 of f:1:rx (measured 2.9e-12)."""
    path = rounded_box_frame(tmp_path / "d17", 17, 0.02)
    path = with_damped_arm(path, ARM2)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        rep = frf(path, ["f:1:uz", "arm:7:uy:2:45", "arm2:7:uz"], ["arm:1:rx", "f:1:rx"],
                  0.05, 0.05, 1, compare_fe=True)
    scale = abs(rep.fe_values[1, 0])
    assert abs(rep.values[0, 0]) <= 1e-11 * scale
    assert abs(rep.fe_values[0, 0]) <= 1e-11 * scale
