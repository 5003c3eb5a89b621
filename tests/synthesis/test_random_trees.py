"""Property: a tree of components with every mode kept is the global FE model.

Random trees of 2–4 beam components (any of the 12 Euler sequences, any angles, any subset
of free joint axes, any of the five mode sets with ``normal = "all"``, the root clamped or
free in space): the synthesised model D then spans the whole FE space, so ``eig`` and
``fe-eig`` must give the same spectrum to round-off, with as many zero-frequency modes as the
free root (6) and the free joint axes add (chapter II; the thesis's method is exact in this
limit). Either side failing alone — a wrong joint transformation, a lost or doubled rigid
mode, a mode set short of a column — breaks it.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from cmsgen import api
from cmsgen.assembly.global_fe import assemble_global
from cmsgen.model.loader import load_structure
from profiles import examples

SEQUENCES = ("xyz", "xzy", "yxz", "yzx", "zxy", "zyx", "xyx", "xzx", "yxy", "yzy", "zxz", "zyz")
SETS = ("free", "fixed", "loaded", "redundant", "constraint")
#: relative agreement of the flexible frequencies: round-off of two eigen-solutions of
#: pencils with λ_max/λ_1 up to ~1e8 (short stiff beams), far below any modelling error
TOL = 1e-7
#: below this a frequency is a rigid-body or mechanism mode (the beams' first flexible
#: modes are above 1 Hz)
ZERO_HZ = 1e-3

HEAD = """name = "tree"
root = "c0"
[material.al]
E = 7.0e10
rho = 2700.0
nu = 0.3
[section.tube]
type = "circular_tube"
outer_diameter = 0.04
thickness = 0.003
"""


@st.composite
def trees(draw) -> tuple[str, int]:
    """A structure file's text and its number of zero-frequency modes.

    Every interface of an instance is a node of its own (no two joints, nor a joint and the
    clamp, on one node); each holds 3 translations and its locked rotations (the clamp all
    6). A mode set is drawn among those that are complete with every normal mode kept:
    ``free`` and ``loaded`` always; ``constraint`` where an interface holds every rotation or
    a node is left for the imaginary constraints a mechanism needs; ``redundant`` where the
    held DOFs are statically indeterminate for certain — two interfaces or more, one with
    every rotation held (below that it is not defined, Table II-3); ``fixed`` where rigid-body
    motion spans the held DOFs — one interface, on an instance that is not a clamped root
    (elsewhere the set lacks the interfaces' static modes, the thesis's point about it, Table
    VII-27: a smaller model, not an error).
    """
    n = draw(st.integers(2, 4))
    elements = [draw(st.integers(2, 4)) for _ in range(n)]
    clamped = draw(st.booleans())
    used: list[set[int]] = [{1} if clamped else set()] + [set() for _ in range(n - 1)]
    locked: list[list[int]] = [[3] if clamped else []] + [[] for _ in range(n - 1)]
    attach, zero = [], 0 if clamped else 6
    for i in range(1, n):
        open_ = [p for p in range(i) if len(used[p]) <= elements[p]]
        parent = draw(st.sampled_from(open_))
        parent_node = draw(st.sampled_from(sorted(set(range(1, elements[parent] + 2))
                                                  - used[parent])))
        node = draw(st.sampled_from((1, elements[i] + 1)))
        used[parent].add(parent_node)
        used[i].add(node)
        seq = draw(st.sampled_from(SEQUENCES))
        angles = [draw(st.integers(-180, 180)) for _ in range(3)]
        axes = draw(st.lists(st.sampled_from("xyz"), unique=True, max_size=3))
        zero += len(axes)
        locked[parent].append(3 - len(axes))
        locked[i].append(3 - len(axes))
        attach.append(f'[[attach]]\nname = "c{i}"\ncomponent = "c{i}"\nparent = "c{parent}"\n'
                      f"parent_node = {parent_node}\nnode = {node}\n"
                      f'orientation = {{ sequence = "{seq}", angles = {angles} }}\n'
                      "free_axes = [" + ", ".join(f'"{a}"' for a in axes) + "]\n")
    text = [HEAD]
    for i, ne in enumerate(elements):
        redundant_ok = len(locked[i]) >= 2 and 3 in locked[i]
        fixed_ok = len(locked[i]) == 1 and not (clamped and i == 0)
        constraint_ok = 3 in locked[i] or len(used[i]) <= elements[i]
        ok = {"redundant": redundant_ok, "fixed": fixed_ok, "constraint": constraint_ok}
        sets = [m for m in SETS if ok.get(m, True)]
        mode_set = draw(st.sampled_from(sets))
        length = draw(st.sampled_from((0.6, 0.8, 1.0, 1.3)))
        text.append(f'[component.c{i}]\nfe = {{ generator = "beam", length = {length}, '
                    f'elements = {ne}, material = "al", section = "tube" }}\n'
                    f'modes = {{ set = "{mode_set}", normal = "all" }}\n')
    if clamped:
        text.append("[boundary]\nclamped = [1]\n")
    return "".join(text + attach), zero


@settings(max_examples=examples(12))
@given(tree=trees())
def test_every_mode_kept_is_the_global_fe_model(tree: tuple[str, int]) -> None:
    text, zero = tree
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "tree.toml"
        path.write_text(text)
        n = assemble_global(load_structure(path)).n_dof
        rep = api.eig(path, n, compare_fe=True)
    cms, fe = np.asarray(rep.cms_hz), np.asarray(rep.fe_hz)
    assert cms.size == fe.size == n, text
    assert int(np.sum(fe < ZERO_HZ)) == int(np.sum(cms < ZERO_HZ)) == zero, text
    flex = fe >= ZERO_HZ
    assert np.max(np.abs(cms[flex] - fe[flex]) / fe[flex]) < TOL, text
