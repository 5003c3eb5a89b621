"""Generated benchmark structures (written to a temporary folder, never committed)."""

from __future__ import annotations

from pathlib import Path

HEADER = """
name = "{name}"
root = "platform"

[material.aluminium]
E = 7.2e10
rho = 2700.0
nu = 0.3

[section.longeron]
type = "circular_tube"
outer_diameter = 0.057
thickness = 0.00115

[section.batten]
type = "circular_tube"
outer_diameter = 0.036
thickness = 0.00075

[section.diagonal]
type = "circular_tube"
outer_diameter = 0.048
thickness = 0.00155

[section.spar]
type = "rectangular_tube"
width = 0.06
height = 0.03
thickness = 0.002

[component.platform]
modes = {{ set = "constraint", normal = 18 }}
damping = {{ structural = 0.02 }}

[component.platform.fe]
generator = "spaceframe"
length = 30.0
width = 1.5
height = 1.5
bays = {bays}
subdivisions = {subdivisions}
material = "aluminium"
longeron_section = "longeron"
batten_section = "batten"
diagonal_section = "diagonal"
section_diagonals = true

[component.panel]
modes = {{ set = "fixed", normal = 12 }}
damping = {{ structural = 0.02 }}

[component.panel.fe]
generator = "panel"
layout = "grid"
length = 6.0
width = 2.0
nx = {panel_nx}
ny = {panel_ny}
subdivisions = {panel_sub}
material = "aluminium"
section = "spar"
"""

ATTACH = """
[[attach]]
name = "panel_{i}"
component = "panel"
parent = "platform"
parent_node = {node}
node = {iface}
orientation = {{ sequence = "zyx", angles = [{yaw}, 0, 0] }}
"""


def platform_with_panels(folder: Path, *, bays: int, subdivisions: int, panels: int,
                         panel_nx: int = 12, panel_ny: int = 4, panel_sub: int = 4,
                         name: str = "bench", distinct: bool = False) -> Path:
    """A free spaceframe platform with ``panels`` identical grid panels along its two sides
    (``distinct``: each panel its own component, 1 mm longer than the previous one, so that
    every panel is generated and reduced)."""
    text = HEADER.format(name=name, bays=bays, subdivisions=subdivisions, panel_nx=panel_nx,
                         panel_ny=panel_ny, panel_sub=panel_sub)
    iface = panel_ny // 2 + 1
    per_side = (panels + 1) // 2
    for i in range(panels):
        side = i % 2                     # 0: corner 0 (y = -w/2) / 1: corner 1 (y = +w/2)
        station = max(1, round((i // 2 + 1) * bays / (per_side + 1)))
        node = 4 * station + side + 1
        att = ATTACH.format(i=i, node=node, iface=iface, yaw=-90 if side == 0 else 90)
        if distinct:
            comp = HEADER[HEADER.index("[component.panel]"):].format(
                panel_nx=panel_nx, panel_ny=panel_ny, panel_sub=panel_sub)
            text += comp.replace("component.panel", f"component.panel{i}").replace(
                "length = 6.0", f"length = {6.0 + 0.001 * i}")
            att = att.replace('component = "panel"', f'component = "panel{i}"')
        text += att
    path = Path(folder) / f"{name}.toml"
    path.write_text(text)
    return path
