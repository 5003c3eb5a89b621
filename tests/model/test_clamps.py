"""What a clamp holds: a damper held by clamps at every end is refused (tests/cli rows); one
from a moving node to a clamped one is a damper to ground, kept."""

from __future__ import annotations

import numpy as np
import pytest

from cli.test_bad_input import BASE
from cmsgen.api.frf import frf

DAMPED = BASE.replace("normal = 6 }", "normal = 6 }\ndamping = { dampers = [{ ENDS, "
                      'dof = "uz", c = 50.0 }] }', 1)


@pytest.mark.parametrize("ends", ["node_a = 2, node_b = 1", "node_a = 1, node_b = 2"],
                         ids=["node_b-clamped", "node_a-clamped"])
def test_damper_from_a_moving_node_to_a_clamped_one_acts(tmp_path, ends):
    plain, damped = tmp_path / "plain.toml", tmp_path / "damped.toml"
    plain.write_text(BASE)
    damped.write_text(DAMPED.replace("ENDS", ends))
    args = (["hub:2:uz"], ["hub:2:uz"], 1.0, 2.0, 2)
    with_damper, without = frf(damped, *args).values, frf(plain, *args).values
    assert np.all(np.abs(without.imag) < 1e-30 * np.abs(without))          # undamped
    assert np.all(np.abs(with_damper.imag) > 1e-4 * np.abs(with_damper))   # damped


CHAIN = """\
name = "chain"
root = "b"
[material.al]
E = 7.0e10
rho = 2700.0
[section.tube]
type = "circular_tube"
outer_diameter = 0.1
thickness = 0.005
[component.b]
fe = { generator = "beam", length = 2.0, elements = 2, material = "al", section = "tube" }
modes = { set = "constraint", normal = 2 }
[component.c]
fe = { generator = "beam", length = 1.0, elements = 2, material = "al", section = "tube" }
modes = { set = "fixed", normal = 2 }
[component.g]
fe = { generator = "beam", length = 1.0, elements = 2, material = "al", section = "tube" }
modes = { set = "fixed", normal = 2 }
DAMPER
[boundary]
clamped = [1]
[[attach]]
name = "c"
component = "c"
parent = "b"
parent_node = 1
node = 1
orientation = { sequence = "zyx", angles = [90, 0, 0] }
C_AXES
[[attach]]
name = "g"
component = "g"
parent = "c"
parent_node = 1
node = 1
orientation = { sequence = "zyx", angles = [0, 90, 0] }
G_AXES
[[attach]]
name = "h"
component = "g"
parent = "g"
parent_node = 1
node = 1
"""
FREE_Z = 'free_axes = ["z"]'
FREE_X = 'free_axes = ["x"]'


def _chain(tmp_path, c_axes="", g_axes="", damper=""):
    p = tmp_path / "chain.toml"
    p.write_text(CHAIN.replace("C_AXES", c_axes).replace("G_AXES", g_axes)
                 .replace("DAMPER", damper))
    return p


@pytest.mark.parametrize("c_axes, g_axes, dof, held", [
    ("", "", "g:1:uz", True), ("", "", "g:1:rx", True), ("", "", "h:1:uy", True),
    ("", "", "h:1:rz", True), ("", "", "g:2:uz", False),
    # c turns about its z: g's x (= c's -z) turns with it, g's y and z (c's y, x) do not
    (FREE_Z, "", "g:1:uz", True), (FREE_Z, "", "g:1:rx", False),
    (FREE_Z, "", "g:1:ry", True), (FREE_Z, "", "g:1:rz", True),
    (FREE_Z, "", "h:1:rx", False), (FREE_Z, "", "h:1:ry", True),
    (FREE_Z, "", "c:1:rz", False), (FREE_Z, "", "c:1:ry", True),
    ("", FREE_X, "g:1:rx", False), ("", FREE_X, "g:1:ry", True), ("", FREE_X, "h:1:rx", False),
    ("", FREE_X, "h:1:ux", True),
], ids=["locked-g-uz", "locked-g-rx", "locked-h-uy", "locked-h-rz", "locked-g-node2",
        "cz-g-uz", "cz-g-rx", "cz-g-ry", "cz-g-rz", "cz-h-rx", "cz-h-ry", "cz-c-rz", "cz-c-ry",
        "gx-g-rx", "gx-g-ry", "gx-h-rx", "gx-h-ux"])
def test_clamp_holds_down_the_tree(tmp_path, c_axes, g_axes, dof, held):
    from cmsgen.model.clamps import held_by_clamp
    from cmsgen.model.loader import load_structure, parse_dof_address

    s = load_structure(_chain(tmp_path, c_axes, g_axes))
    assert (held_by_clamp(s, parse_dof_address(dof)) is not None) is held


@pytest.mark.parametrize("damper, args, expect", [
    ('damping = { dampers = [{ node_a = 1, dof = "uz", c = 1e6 }] }', ("g:2:uz", "g:2:uz"),
     "component.g.damping.dampers[0].node_a"),
    ("", ("g:1:uz", "g:2:uz"), "force"),
    ("", ("h:1:ry", "g:2:uz"), "force"),
    ("", ("g:2:uz", "h:1:ry"), "its response is zero"),
], ids=["damper-grandchild", "force-grandchild", "force-great-grandchild",
        "response-great-grandchild"])
def test_held_grandchild_dof_is_refused(tmp_path, damper, args, expect):
    from cmsgen.errors import InputError

    with pytest.raises(InputError, match="held through 'c'") as e:
        frf(_chain(tmp_path, damper=damper), [args[0]], [args[1]], 1.0, 2.0, 2)
    assert expect in str(e.value)


def test_free_axis_in_the_chain_keeps_the_moving_dofs(tmp_path):
    # c turns about its z = g's -x: g:1:rx moves (a force there is accepted and answered)
    rep = frf(_chain(tmp_path, FREE_Z), ["g:1:rx"], ["g:1:rx"], 1.0, 2.0, 2)
    assert np.all(np.abs(rep.values) > 0)


def test_held_response_address_is_refused_by_the_api(tmp_path):
    # a DofAddress object, not only the CLI's text: was a row of zeros
    from cmsgen.errors import InputError
    from cmsgen.model.node_items import DofAddress

    with pytest.raises(InputError, match="responses: b:1:uz: node 1 is clamped") as e:
        frf(_chain(tmp_path), ["g:2:uz"], ["g:2:uz", DofAddress("b", 1, "uz")], 1.0, 2.0, 2)
    assert e.value.key == "responses"


def test_free_axis_response_of_a_held_joint_node_is_kept(tmp_path):
    # c turns about its z = g's -x: the response g:1:rx to a force turning c is accepted
    # and answered (rotations of order 1e-3 rad, beside the 1e-3 m of c's tip)
    rep = frf(_chain(tmp_path, FREE_Z), ["c:2:uy"], ["g:1:rx", "c:2:uy"], 1.0, 2.0, 2)
    assert np.all(np.abs(rep.values[0]) > 0.1 * np.abs(rep.values[1]))
