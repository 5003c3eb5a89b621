"""Small structure files for the tests, as TOML text, and a tree of beams as a Structure."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from cmsgen.model.structure import Structure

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


def small_tree_toml(b_normal: int = 1, joint: str = 'free_axes = ["x"]\ndriven_axes = ["z"]'
                    ) -> str:
    """A clamped 4-element beam ``a`` (2 fixed-interface modes) with a 3-element beam ``b1``
    (``b_normal`` modes) at its tip node 5, turned 90° about z, its joint axes ``joint``."""
    return f"""
name = "small"
root = "a"
{BEAM_LIB}
[component.a]
fe = {{ generator = "beam", length = 2.0, elements = 4, material = "al", section = "tube" }}
modes = {{ set = "fixed", normal = 2 }}
[component.b]
fe = {{ generator = "beam", length = 1.0, elements = 3, material = "al", section = "tube" }}
modes = {{ set = "fixed", normal = {b_normal} }}
[boundary]
clamped = [1]
[[attach]]
name = "b1"
component = "b"
parent = "a"
parent_node = 5
node = 1
orientation = {{ sequence = "zyx", angles = [90, 0, 0] }}
{joint}
"""


def beam_tree_toml(root_set: str = "constraint", child_set: str = "free",
                   free_axes: str = "[]", clamped: bool = False, normal: str = '"all"',
                   dampers: str = "", *, child_normal: str | None = None,
                   root_damping: float = 0.01, payload: bool = False) -> str:
    """Beam ``a`` (7 nodes) carrying ``b1`` at node 4, which carries ``b2`` at its tip.

    ``normal`` (and ``child_normal``, default the same) are the ``modes.normal`` values as TOML
    text; ``payload`` adds a 3 kg offset payload at the tip of ``b2``.
    """
    boundary = "[boundary]\nclamped = [1]\n" if clamped else ""
    child_normal = normal if child_normal is None else child_normal
    extra = ('\n[[payload]]\ninstance = "b2"\nnode = 6\nmass = 3.0\n'
             'offset = [0.1, 0.0, 0.05]\n') if payload else ""
    return f"""
name = "tree"
root = "a"
{BEAM_LIB}
[component.a]
fe = {{ generator = "beam", length = 2.0, elements = 6, material = "al", section = "tube" }}
modes = {{ set = "{root_set}", normal = {normal} }}
damping = {{ structural = {root_damping} }}

[component.b]
fe = {{ generator = "beam", length = 1.5, elements = 5, material = "al", section = "tube" }}
modes = {{ set = "{child_set}", normal = {child_normal} }}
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
{extra}"""


def strut_toml(hub: str = "constraint", arm: str = "free", clamped: bool = False,
               link_axes: str = "[]", arm_axes: str = "[]", arm_turned: bool = True) -> str:
    """Beam ``hub`` (5 nodes, clamped at node 1 if ``clamped``) carrying a one-element
    ``link`` at its tip (both link nodes joints, the link's constraint set formed without
    imaginary constraints) and beam ``arm`` on the link's far node (turned 90° about z if
    ``arm_turned``); every mode kept. ``hub``/``arm``: their mode sets; ``link_axes`` /
    ``arm_axes``: the joints' free axes as TOML lists."""
    boundary = "[boundary]\nclamped = [1]\n" if clamped else ""
    turned = "orientation = { angles = [90, 0, 0] }\n" if arm_turned else ""
    return f"""name = "strut"
root = "hub"
{BEAM_LIB}
[component.hub]
fe = {{ generator = "beam", length = 1.0, elements = 4, material = "al", section = "tube" }}
modes = {{ set = "{hub}", normal = "all" }}
[component.link]
fe = {{ generator = "beam", length = 0.5, elements = 1, material = "al", section = "tube" }}
modes = {{ set = "constraint", normal = "all" }}
[component.arm]
fe = {{ generator = "beam", length = 1.0, elements = 4, material = "al", section = "tube" }}
modes = {{ set = "{arm}", normal = "all" }}
{boundary}
[[attach]]
name = "link"
component = "link"
parent = "hub"
parent_node = 5
node = 1
free_axes = {link_axes}
[[attach]]
name = "arm"
component = "arm"
parent = "link"
parent_node = 2
node = 1
{turned}free_axes = {arm_axes}
"""


def _beam(length: float, elements: int) -> dict:
    return {"generator": "beam", "length": length, "elements": elements,
            "material": {"E": 7e10, "rho": 2700.0},
            "section": {"type": "general", "A": 1e-3, "Iy": 2e-8, "Iz": 3e-8, "J": 4e-8}}


def tree(order: list[str]):
    """A Structure: root ``hub`` with children of distinct components ``a`` (carrying
    ``c``, which has a payload and the loaded set), ``b``, and a second ``b``; ``order``
    lists the attachments as written (parents before children)."""
    atts = {"a1": {"component": "a", "parent": "hub", "parent_node": 5, "node": 1,
                   "orientation": {"angles": [90, 0, 0]}},
            "b1": {"component": "b", "parent": "hub", "parent_node": 9, "node": 1,
                   "orientation": {"angles": [0, 90, 0]}},
            "c1": {"component": "c", "parent": "a1", "parent_node": 7, "node": 1,
                   "orientation": {"angles": [0, 0, 90]}},
            "b2": {"component": "b", "parent": "hub", "parent_node": 3, "node": 1,
                   "orientation": {"angles": [-90, 0, 0]}}}
    from cmsgen.model.loader import parse_structure

    return parse_structure({
        "name": "tree", "root": "hub",
        "component": {"hub": {"fe": _beam(4.0, 12), "modes": {"set": "constraint",
                                                             "normal": 6}},
                      "a": {"fe": _beam(2.0, 8), "modes": {"set": "constraint", "normal": 4}},
                      "b": {"fe": _beam(1.5, 6), "modes": {"set": "fixed", "normal": 3}},
                      "c": {"fe": _beam(1.0, 5), "modes": {"set": "loaded", "normal": 3}}},
        "payload": [{"instance": "c1", "node": 6, "mass": 0.7}],
        "attach": [{"name": n, **atts[n]} for n in order]}, Path("."))


ORDERS = {"written": ["a1", "b1", "c1", "b2"], "b-apart": ["b1", "a1", "c1", "b2"]}


def _rect_beam(length: float, elements: int, rho: float = 2700.0) -> dict:
    return {"generator": "beam", "length": length, "elements": elements,
            "material": {"E": 7.0e10, "rho": rho, "nu": 0.3},
            "section": {"type": "rectangular_tube", "width": 0.08, "height": 0.04,
                        "thickness": 0.003}}


def arm_on_beam(base: str, arm: str = "fixed", free_axes: tuple[str, ...] = (),
                mid: str | None = None) -> Structure:
    """A clamped 4 m beam ``base`` (set ``base``) carrying a heavy 3 m ``arm`` at its node 5
    (the fault-finder's tS/tF cases), or, with ``mid``, carrying a 2 m beam ``m1`` (set
    ``mid``, clamped to it) that carries the arm at its tip: the arm two levels down."""
    comps = {"base": {"fe": _rect_beam(4.0, 6), "modes": {"set": base, "normal": 6}},
             "arm": {"fe": _rect_beam(3.0, 4, rho=27000.0),
                     "modes": {"set": arm, "normal": 4}}}
    atts = [{"name": "a1", "component": "arm", "parent": "base", "parent_node": 5, "node": 1,
             "free_axes": list(free_axes)}]
    if mid is not None:
        comps["mid"] = {"fe": {**_rect_beam(2.0, 3), "direction": [0, 1, 0]},
                        "modes": {"set": mid, "normal": 4}}
        atts = [{"name": "m1", "component": "mid", "parent": "base", "parent_node": 4,
                 "node": 1},
                {**atts[0], "parent": "m1", "parent_node": 4}]
    from cmsgen.model.loader import parse_structure

    return parse_structure({"name": "sweep", "root": "base", "component": comps,
                            "boundary": {"clamped": [1]}, "attach": atts}, Path("."))


def arm_with_payload(in_modes: bool) -> dict:
    """A clamped beam carrying an arm whose tip holds a 3 kg payload (``in_modes`` as given),
    a structure table (the F2 case of export-component)."""
    tube = {"type": "circular_tube", "outer_diameter": 0.1, "thickness": 0.003}
    al = {"E": 7.0e10, "rho": 2700.0, "nu": 0.3}
    return {"name": "arm_payload", "root": "base",
            "component": {
                "base": {"fe": {"generator": "beam", "length": 4.0, "elements": 4,
                                "material": al, "section": tube},
                         "modes": {"set": "constraint", "normal": 4}},
                "arm": {"fe": {"generator": "beam", "length": 2.0, "elements": 4,
                               "material": al, "section": tube, "direction": [0, 1, 0]},
                        "modes": {"set": "constraint", "normal": 4}}},
            "boundary": {"clamped": [1]},
            "attach": [{"name": "a1", "component": "arm", "parent": "base", "parent_node": 5,
                        "node": 3, "orientation": {"sequence": "zyx",
                                                   "angles": [30, 20, 10]}}],
            "payload": [{"instance": "a1", "node": 5, "mass": 3.0, "in_modes": in_modes}]}


def rounded_box_frame(folder: Path, digits: int, structural: float = 0.0) -> Path:
    """A free 2 m box frame of 12 nodes (72 DOFs: longerons, rings, diagonals) imported from
    Matrix Market files of ``digits`` significant digits in ``folder`` (created; K.mtx, M.mtx,
    n.csv), every free mode kept: the structure file ``s.toml``, component and root ``f``."""
    import numpy as np
    import scipy.io as sio
    import scipy.sparse as sp

    from cmsgen.fe.frame import assemble_frame
    from cmsgen.fe.io import write_nodes
    from cmsgen.fe.material import Material
    from cmsgen.fe.section import circular_tube

    corners = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    xyz = np.column_stack([np.repeat([0.0, 1.0, 2.0], 4), np.tile(corners, (3, 1))])
    k = np.arange(12).reshape(3, 4)
    el = np.vstack([np.column_stack([k[:-1].ravel(), k[1:].ravel()]),
                    np.column_stack([k.ravel(), np.roll(k, -1, axis=1).ravel()]),
                    np.column_stack([k[:-1].ravel(), np.roll(k[1:], -1, axis=1).ravel()])])
    fe = assemble_frame(xyz, 1 + np.arange(12), el, Material(E=7e10, rho=2700.0),
                        circular_tube(0.05, 0.002))
    folder.mkdir(parents=True)
    for name, a in (("K", fe.stiffness), ("M", fe.mass)):
        sio.mmwrite(folder / f"{name}.mtx", sp.csr_matrix(a), symmetry="symmetric",
                    precision=digits)
    write_nodes(folder / "n.csv", fe.node_ids, fe.coords)
    path = folder / "s.toml"
    path.write_text('name = "s"\nroot = "f"\n[component.f]\nfe = { stiffness = "K.mtx", '
                    'mass = "M.mtx", nodes = "n.csv" }\nmodes = { set = "free", normal = '
                    f'"all" }}\ndamping = {{ structural = {structural} }}\n')
    return path


#: A damped beam ``arm`` (6 elements, 4 fixed-interface modes, a damper between its nodes 3 and
#: 7 on uy) on node 12 of :func:`rounded_box_frame`'s ``f``, free about its own axis x.
DAMPED_ARM = """
[material.al]
E = 7.0e10
rho = 2700.0
nu = 0.3
[section.tube]
type = "circular_tube"
outer_diameter = 0.05
thickness = 0.002
[component.arm]
fe = { generator = "beam", length = 1.5, elements = 6, material = "al", section = "tube" }
modes = { set = "fixed", normal = 4 }
damping = { structural = 0.05, dampers = [{ node_a = 3, node_b = 7, dof = "uy", c = 30.0 }] }
[[attach]]
name = "arm"
component = "arm"
parent = "f"
parent_node = 12
node = 1
orientation = { sequence = "zyx", angles = [0, -90, 0] }
free_axes = ["x"]
"""


def with_damped_arm(path: Path, extra: str = "") -> Path:
    """:func:`rounded_box_frame`'s structure file ``path`` with 20 of the frame's modes kept
    and :data:`DAMPED_ARM` (and ``extra``) appended, written back."""
    path.write_text(path.read_text().replace('normal = "all"', "normal = 20") + DAMPED_ARM
                    + extra)
    return path
