"""Small structure files for the tests, as TOML text."""

from __future__ import annotations

from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
MODELS = ROOT / "models"
BEAM_LIB = """
[material.al]
E = 7.2e10
rho = 2700.0
nu = 0.3

[section.tube]
type = "circular_tube"
outer_diameter = 0.1
thickness = 0.005
"""


def two_beam_toml(angles: str = "[90, 0, 0]", free_axes: str = "[]",
                  clamped: str = "[1]", extra: str = "") -> str:
    """A clamped beam ``a`` (nodes 1–11) with beam ``b1`` attached at its tip node 11."""
    boundary = f"[boundary]\nclamped = {clamped}\n" if clamped else ""
    return f"""
name = "two_beams"
root = "a"
{BEAM_LIB}
[component.a]
fe = {{ generator = "beam", length = 2.0, elements = 10, material = "al", section = "tube" }}
modes = {{ set = "fixed", normal = 6 }}

[component.b]
fe = {{ generator = "beam", length = 2.0, elements = 10, material = "al", section = "tube" }}

{boundary}
[[attach]]
name = "b1"
component = "b"
parent = "a"
parent_node = 11
node = 1
orientation = {{ sequence = "zyx", angles = {angles} }}
free_axes = {free_axes}
{extra}
"""
