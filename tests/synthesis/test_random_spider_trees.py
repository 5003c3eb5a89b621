"""Property: a solid component with appendages on RBE2 / RBE3 spiders, every mode kept, is the
global FE model.

A 2 × 2 × 1 hexahedral slab (3-DOF nodes), clamped at its four bottom corners or free in
space, carries one or two beams on spiders of its top-face nodes (RBE2 or RBE3, disjoint
node groups), each beam perhaps carrying another; orientations in any of the 12 Euler
sequences, any free joint axes, and mode sets complete with ``normal = "all"``
(:func:`random_structures.complete_sets`). The spider is an exact constraint, so the
synthesis with every mode must give the global FE spectrum to round-off, with 6 (free slab)
+ free-axis zero modes on both sides.
"""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from profiles import examples
from random_structures import (
    LIB,
    Attach,
    Drawn,
    assert_every_mode_kept_is_fe,
    complete_sets,
    draw_axes,
    draw_joint,
)

HEAD = f"""name = "spidertree"
root = "slab"
{LIB}"""
#: disjoint groups of the slab's top-face nodes (z = 0.1 m), none collinear
GROUPS = ((10, 11, 13, 14), (15, 17, 18))


@st.composite
def spider_trees(draw) -> Drawn:
    """A random slab with beams on spiders, and its zero-frequency modes."""
    clamped = draw(st.booleans())
    groups = draw(st.sampled_from(((0,), (1,), (0, 1))))
    zero = 0 if clamped else 6
    slab_locked = [3] if clamped else []
    attach, comps = [], []
    for k, g in enumerate(groups):
        nodes = GROUPS[g]
        centre = np.mean([[((n - 10) % 3) * 0.2, ((n - 10) // 3) * 0.2] for n in nodes], 0)
        kind = draw(st.sampled_from(("rbe2", "rbe3")))
        chain = draw(st.integers(1, 2))             # the beam, and perhaps one on its tip
        parent, parent_node = "slab", (f'{{ spider = "{kind}", id = {100 + k}, centre = '
                                       f"[{centre[0]:.3f}, {centre[1]:.3f}, 0.1], "
                                       f"nodes = {list(nodes)} }}")
        axes = [draw_axes(draw) for _ in range(chain)]
        slab_locked.append(3 - len(axes[0]))
        for j in range(chain):
            name = f"b{k}{j}"
            elements = draw(st.integers(1, 3))
            zero += len(axes[j])
            seq, angles = draw_joint(draw)
            locked = [3 - len(a) for a in axes[j:j + 2]]     # its joint, and its child's
            comps.append((name, elements, locked))
            attach.append(Attach(name, parent, parent_node, 1, seq, angles, axes[j]))
            parent, parent_node = name, elements + 1
    slab_sets = complete_sets(slab_locked, clamped, True)
    text = [HEAD, '[component.slab]\nfe = { generator = "solid_block", size = [0.4, 0.4, '
            '0.1], elements = [2, 2, 1], material = "al" }\n'
            f'modes = {{ set = "{draw(st.sampled_from(slab_sets))}", normal = "all" }}\n']
    for name, elements, locked in comps:
        sets = complete_sets(locked, False, elements + 1 > len(locked))
        text.append(f'[component.{name}]\nfe = {{ generator = "beam", length = 0.5, '
                    f'elements = {elements}, material = "al", section = "tube" }}\n'
                    f'modes = {{ set = "{draw(st.sampled_from(sets))}", normal = "all" }}\n')
    if clamped:
        text.append("[boundary]\nclamped = [1, 3, 7, 9]\n")
    return Drawn("".join(text), tuple(attach), zero, {n: e for n, e, _ in comps})


@settings(max_examples=examples(8))
@given(tree=spider_trees())
def test_every_mode_kept_through_spiders_is_the_global_fe_model(tree: Drawn) -> None:
    assert_every_mode_kept_is_fe(tree)
