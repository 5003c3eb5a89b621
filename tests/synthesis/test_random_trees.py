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

import dataclasses

import numpy as np
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from cmsgen import api
from cmsgen.assembly.global_fe import assemble_global
from cmsgen.model.loader import load_structure
from profiles import examples
from random_structures import (
    LIB,
    TOL,
    ZERO_HZ,
    Attach,
    Drawn,
    assert_every_mode_kept_is_fe,
    complete_sets,
    draw_axes,
    draw_joint,
    structure_files,
)

HEAD = f"""name = "tree"
root = "c0"
{LIB}"""


@st.composite
def trees(draw, damped: bool = False) -> Drawn:
    """A random tree of beams with its zero-frequency modes (``damped``: every component
    with structural damping g = 0.01 … 0.05).

    Every interface of an instance is a node of its own (no two joints, nor a joint and the
    clamp, on one node); the mode sets drawn are the complete ones
    (:func:`random_structures.complete_sets`).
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
        seq, angles = draw_joint(draw)
        axes = draw_axes(draw)
        zero += len(axes)
        locked[parent].append(3 - len(axes))
        locked[i].append(3 - len(axes))
        attach.append(Attach(f"c{i}", f"c{parent}", parent_node, node, seq, angles, axes))
    text = [HEAD]
    for i, ne in enumerate(elements):
        sets = complete_sets(locked[i], clamped and i == 0, len(used[i]) <= elements[i])
        mode_set = draw(st.sampled_from(sets))
        length = draw(st.sampled_from((0.6, 0.8, 1.0, 1.3)))
        text.append(f'[component.c{i}]\nfe = {{ generator = "beam", length = {length}, '
                    f'elements = {ne}, material = "al", section = "tube" }}\n'
                    f'modes = {{ set = "{mode_set}", normal = "all" }}\n')
        if damped:
            g = draw(st.sampled_from((0.01, 0.02, 0.05)))
            text.append(f"damping = {{ structural = {g} }}\n")
    if clamped:
        text.append("[boundary]\nclamped = [1]\n")
    return Drawn("".join(text), tuple(attach), zero,
                 {f"c{i}": ne for i, ne in enumerate(elements)})


@settings(max_examples=examples(12))
@given(tree=trees())
def test_every_mode_kept_is_the_global_fe_model(tree: Drawn) -> None:
    assert_every_mode_kept_is_fe(tree)


@settings(max_examples=examples(6))
@given(tree=trees(damped=True))
def test_every_mode_kept_responds_as_the_global_fe_model(tree: Drawn) -> None:
    """The direct frequency response (eq. V-82) with every mode kept and structural damping
    on every component is the global FE model's, at a force on the last instance's free end
    and there and on the root: to 1e-7 of the largest response, over 0.5–200 Hz (a
    response the configuration leaves unexcited is zero, to round-off, on both sides)."""
    text, last = tree.text, tree.attach[-1]
    tip = tree.elements[last.name] + 1 if last.node == 1 else 1
    force = f"{last.name}:{tip}:uz"
    with structure_files(text) as (path,):
        rep = api.frf(path, [force], [force, "c0:2:uy"], 0.5, 200.0, 9, compare_fe=True)
    cms, fe = np.asarray(rep.values), np.asarray(rep.fe_values)
    assert cms.shape == fe.shape == (2, 9), text
    assert np.max(np.abs(cms - fe)) <= 1e-7 * np.max(np.abs(fe)), text


@settings(max_examples=examples(6))
@given(tree=trees())
def test_every_mode_kept_state_space_has_the_global_fe_spectrum(tree: Drawn) -> None:
    """The state-space export (x = [q; q̇], undamped) with every mode kept: A's eigenvalues
    are ±iω of the global FE model's flexible modes, to 1e-7 (the rigid-body and joint modes
    are A's zero Jordan blocks, left out: an eigen-solver resolves them only to √ε)."""
    text, zero = tree.text, tree.zero
    with structure_files(text) as (path,):
        n = assemble_global(load_structure(path)).n_dof
        fe = np.asarray(api.fe_eig(path, n).result.frequencies_hz)
        rep = api.state_space(path, [f"{tree.attach[-1].name}:1:uz"], ["c0:2:uy"])
    lam = np.linalg.eigvals(np.asarray(rep.system.A))
    assert lam.size == 2 * n, text
    flex_fe = np.sort(fe[fe >= ZERO_HZ])
    order = np.argsort(np.abs(lam))
    flex = lam[order[2 * zero:]]
    assert np.max(np.abs(flex.real)) <= 1e-7 * np.max(np.abs(flex)), text
    hz = np.sort(flex.imag[flex.imag > 0]) / (2 * np.pi)
    assert hz.size == flex_fe.size, text
    assert np.max(np.abs(hz - flex_fe) / flex_fe) < TOL, text


@settings(max_examples=examples(4))
@given(tree=trees(), angle=st.sampled_from((-60, 25, 90)), data=st.data())
def test_every_mode_kept_turned_joint_is_the_turned_structure(tree: Drawn, angle: int,
                                                              data) -> None:
    """The nonlinear symbolic model (chapter III) linearised with a free joint axis turned
    (``eig --at NAME:AXIS=DEG``), every mode kept, is the global FE model of the structure
    file with that attachment's orientation turned, C' = C R_axis(DEG) (the child's own
    axis), written in another Euler sequence: the same spectrum to round-off. The axis turned
    is the joint's first free axis in the gimbal order x, y, z: turning a later one leaves the
    earlier axes in the parent (:func:`cmsgen.api.turned.turned_joint_axes`), which a file's
    ``free_axes`` (the child's axes) cannot say, and ``cmsgen sweep`` (which re-synthesises
    with the orientation turned) is then the other structure."""
    from scipy.spatial.transform import Rotation

    free = [k for k, a in enumerate(tree.attach) if a.axes]
    assume(free)
    k = data.draw(st.sampled_from(free))
    a = tree.attach[k]
    axis = min(a.axes, key="xyz".index)      # the gimbal's first: no earlier axis stays behind
    c = Rotation.from_euler(a.sequence.upper(), a.angles, degrees=True)
    turned = (c * Rotation.from_euler(axis.upper(), angle, degrees=True)).as_euler(
        "ZXY", degrees=True)
    text, zero, name = tree.text, tree.zero, a.name
    turned_text = tree.with_attach(k, dataclasses.replace(
        a, sequence="zxy", angles=tuple(float(v) for v in turned))).text
    with structure_files(text, turned_text) as (path, path_turned):
        n = assemble_global(load_structure(path)).n_dof
        cms = np.asarray(api.eig(path, n, at=[f"{name}:{axis}={angle}"]).cms_hz)
        fe = np.asarray(api.fe_eig(path_turned, n).result.frequencies_hz)
    assert cms.size == fe.size == n, text
    assert int(np.sum(fe < ZERO_HZ)) == int(np.sum(cms < ZERO_HZ)) == zero, text
    flex = fe >= ZERO_HZ
    assert np.max(np.abs(cms[flex] - fe[flex]) / fe[flex]) < TOL, (text, name, axis, angle)
