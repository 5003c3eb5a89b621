"""Small generated trees of beams for the synthesis tests."""

from __future__ import annotations

import pytest

from structures import BEAM_LIB


def beam_tree_toml(root_set: str = "constraint", child_set: str = "free",
                   free_axes: str = "[]", clamped: bool = False, normal: str = '"all"',
                   dampers: str = "") -> str:
    """Beam ``a`` (7 nodes) carrying ``b1`` at node 4, which carries ``b2`` at its tip."""
    boundary = "[boundary]\nclamped = [1]\n" if clamped else ""
    return f"""
name = "tree"
root = "a"
{BEAM_LIB}
[component.a]
fe = {{ generator = "beam", length = 2.0, elements = 6, material = "al", section = "tube" }}
modes = {{ set = "{root_set}", normal = {normal} }}
damping = {{ structural = 0.01 }}

[component.b]
fe = {{ generator = "beam", length = 1.5, elements = 5, material = "al", section = "tube" }}
modes = {{ set = "{child_set}", normal = {normal} }}
damping = {{ structural = 0.03 {dampers} }}

{boundary}
[[attach]]
name = "b1"
component = "b"
parent = "a"
parent_node = 4
node = 1
orientation = {{ sequence = "zyx", angles = [90, 20, 0] }}
free_axes = {free_axes}

[[attach]]
name = "b2"
component = "b"
parent = "b1"
parent_node = 6
node = 1
orientation = {{ sequence = "zyx", angles = [0, 0, 45] }}
"""


@pytest.fixture
def tree(write_toml):
    """Write :func:`beam_tree_toml` (keyword arguments passed on) and return its path."""
    return lambda **kw: write_toml(beam_tree_toml(**kw))
