"""Tests of the ``spaceframe`` generator and its layout: topology, numbering, mass, rigid modes,
input errors."""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.sparse.linalg as spla
from hypothesis import given, settings
from hypothesis import strategies as st

from cmsgen.errors import InputError
from cmsgen.fe.generators import build_generated
from cmsgen.fe.generators.spaceframe import build
from cmsgen.fe.generators.spaceframe_layout import (
    BATTEN,
    CROSS_MEMBER,
    DIAGONAL,
    LONGERON,
    centre_node_id,
    face_node_ids,
    spaceframe_layout,
)
from cmsgen.fe.rigid import rigid_body_mass, rigid_body_modes
from cmsgen.fe.section import circular_tube
from profiles import examples

AL = {"E": 7.2e10, "rho": 2700.0}
TUBE = {"type": "circular_tube", "outer_diameter": 0.05, "thickness": 0.002}
THIN = {"type": "circular_tube", "outer_diameter": 0.03, "thickness": 0.001}


def spec(**kw):
    base = {"length": 6.0, "width": 1.0, "height": 0.8, "bays": 4, "material": AL,
            "section": TUBE}
    return {**base, **kw}


CASES = [  # bays, k, section diagonals, centre nodes
    (1, 1, False, "none"),
    (4, 1, True, "tip"),
    (5, 3, False, "both"),
    (3, 2, True, "root"),
]


@pytest.mark.parametrize(("bays", "k", "sdiag", "centre"), CASES,
                         ids=[f"B{b}-k{k}-{'sd' if s else 'nosd'}-{c}" for b, k, s, c in CASES])
def test_counts_follow_closed_form(bays, k, sdiag, centre):
    lay = spaceframe_layout(6.0, 1.0, 0.8, bays, subdivisions=k, section_diagonals=sdiag,
                            centre_nodes=centre)
    n_centre = {"none": 0, "root": 1, "tip": 1, "both": 2}[centre]
    members = {LONGERON: 4 * bays, BATTEN: 4 * (bays + 1),
               DIAGONAL: 4 * bays + (bays + 1) * sdiag, CROSS_MEMBER: 4 * n_centre}
    m = sum(members.values())
    assert lay.node_ids.size == 4 * (bays + 1) + n_centre + m * (k - 1)
    assert np.unique(lay.node_ids).size == lay.node_ids.size
    counts = np.bincount(lay.family, minlength=4)
    assert counts.tolist() == [k * members[f] for f in range(4)]
    # every element is a segment of length (member length)/k: no zero-length element
    seg = np.linalg.norm(lay.coords[lay.elements[:, 1]] - lay.coords[lay.elements[:, 0]], axis=1)
    assert seg.min() > 0
    # every node is used by some element (no dangling node)
    assert np.unique(lay.elements).size == lay.node_ids.size


def test_numbering_of_faces_and_centres():
    bays, L, w, h = 5, 7.5, 1.2, 0.9
    lay = spaceframe_layout(L, w, h, bays, subdivisions=2, centre_nodes="both")
    pos = {int(i): lay.coords[k] for k, i in enumerate(lay.node_ids)}
    expected_corners = np.array([[-w / 2, -h / 2], [w / 2, -h / 2], [w / 2, h / 2],
                                 [-w / 2, h / 2]])
    for s in (0, 2, bays):
        xyz = np.array([pos[i] for i in face_node_ids(bays, s)])
        np.testing.assert_allclose(xyz[:, 0], s * L / bays, rtol=0, atol=1e-15)
        np.testing.assert_allclose(xyz[:, 1:], expected_corners, rtol=0, atol=1e-15)
    np.testing.assert_allclose(pos[centre_node_id(bays, "root")], [0, 0, 0], atol=1e-15)
    np.testing.assert_allclose(pos[centre_node_id(bays, "tip")], [L, 0, 0], atol=1e-15)
    assert face_node_ids(bays, 0).tolist() == [1, 2, 3, 4]
    assert lay.node_ids[lay.node_ids > 4 * bays + 6].min() == 4 * bays + 7


def test_members_run_along_their_families():
    lay = spaceframe_layout(6.0, 1.0, 0.8, 4, subdivisions=2, section_diagonals=True)
    d = lay.coords[lay.elements[:, 1]] - lay.coords[lay.elements[:, 0]]
    lon, bat = d[lay.family == LONGERON], d[lay.family == BATTEN]
    np.testing.assert_allclose(np.abs(lon[:, 0]), 6.0 / 4 / 2)          # along x
    np.testing.assert_allclose(lon[:, 1:], 0.0, atol=1e-15)
    np.testing.assert_allclose(bat[:, 0], 0.0, atol=1e-15)              # in station planes


@pytest.mark.parametrize("pattern", ["alternating", "parallel"], ids=["alternating", "parallel"])
def test_diagonal_pattern(pattern):
    lay = spaceframe_layout(4.0, 1.0, 1.0, 2, diagonal_pattern=pattern)
    diag = lay.elements[lay.family == DIAGONAL]
    # face 0 (corners 0-1, y from -0.5 to +0.5) in bays 0 and 1: direction of dy vs dx
    a, b = lay.coords[diag[[0, 4]]].transpose(1, 0, 2)
    slope = np.sign((b - a)[:, 1] * (b - a)[:, 0])
    assert (slope[0] == slope[1]) == (pattern == "parallel")


def member_lengths(L, w, h, bays, sdiag, n_centre):
    a = L / bays
    return {
        LONGERON: 4 * L,
        BATTEN: (bays + 1) * 2 * (w + h),
        DIAGONAL: bays * 2 * (math.hypot(a, w) + math.hypot(a, h)) + sdiag * (bays + 1)
        * math.hypot(w, h),
        CROSS_MEMBER: n_centre * 2 * math.hypot(w, h),
    }


def test_total_mass_is_density_times_member_volume():
    L, w, h, bays = 6.0, 1.0, 0.8, 4
    sp_ = spec(section_diagonals=True, centre_nodes="both", subdivisions=3,
               diagonal_section=THIN, cross_member_section=THIN)
    fe = build(sp_, "c.fe")
    lengths = member_lengths(L, w, h, bays, True, 2)
    A = {LONGERON: circular_tube(0.05, 0.002).A, BATTEN: circular_tube(0.05, 0.002).A,
         DIAGONAL: circular_tube(0.03, 0.001).A, CROSS_MEMBER: circular_tube(0.03, 0.001).A}
    expected = 2700.0 * sum(A[f] * lengths[f] for f in lengths)
    mrr = rigid_body_mass(fe.mass, fe.coords)
    assert mrr[0, 0] == pytest.approx(expected, rel=1e-12)
    # centre of mass on the x axis at mid-length (the truss is doubly symmetric)
    np.testing.assert_allclose(mrr[1:3, 3], 0, atol=1e-9 * expected)


@settings(max_examples=examples(8))
@given(bays=st.integers(1, 4), k=st.integers(1, 3), w=st.floats(0.5, 2.0),
       h=st.floats(0.5, 2.0), sdiag=st.booleans())
def test_rigid_body_motions_are_strain_free(bays, k, w, h, sdiag):
    fe = build(spec(bays=bays, subdivisions=k, width=w, height=h, section_diagonals=sdiag,
                    centre_nodes="tip"), "c.fe")
    phi = rigid_body_modes(fe.coords, np.zeros(3))
    scale = abs(fe.stiffness).max() * np.abs(phi).max()
    assert np.abs(fe.stiffness @ phi).max() < 1e-9 * scale


def test_free_truss_has_exactly_six_rigid_modes():
    fe = build(spec(subdivisions=2), "c.fe")
    w = spla.eigsh(fe.stiffness.tocsc(), 8, fe.mass.tocsc(), sigma=-1.0,
                   return_eigenvectors=False)
    w = np.sort(w)
    assert np.all(np.abs(w[:6]) < 1e-6 * w[6]) and w[6] > 1.0


def test_cross_member_stiffness_scales_only_cross_members():
    base = build(spec(centre_nodes="tip"), "c.fe")
    stiff = build(spec(centre_nodes="tip", cross_member_stiffness=11.0), "c.fe")
    diff = (stiff.stiffness - base.stiffness).tocoo()
    # mass unchanged (the shear parameter 12EI/(kGAL^2) keeps its value): round-off only
    assert abs(stiff.mass - base.mass).max() <= 1e-14 * abs(base.mass).max()
    # changed rows are the tip centre node, the tip corners, and cross-member interior nodes
    tip_dofs = np.concatenate([base.node_dofs(i) for i in [*face_node_ids(4, 4),
                                                           centre_node_id(4, "tip")]])
    assert set(np.unique(diff.row)) <= set(tip_dofs.tolist())
    assert abs(diff).max() > 0


BAD = [
    ({"bays": 0}, "c.fe.bays"),
    ({"length": -1.0}, "c.fe.length"),
    ({"subdivisions": 1.5}, "c.fe.subdivisions"),
    ({"diagonal_pattern": "zigzag"}, "c.fe.diagonal_pattern"),
    ({"centre_nodes": "middle"}, "c.fe.centre_nodes"),
    ({"cross_member_stiffness": 0.0}, "c.fe.cross_member_stiffness"),
    ({"section_diagonals": "yes"}, "c.fe.section_diagonals"),
    ({"baysx": 3}, "c.fe.baysx"),
    ({"section": "nope"}, "c.fe.section"),
]


@pytest.mark.parametrize(("change", "key"), BAD, ids=[k for _, k in BAD])
def test_bad_input_names_the_key(change, key):
    with pytest.raises(InputError) as err:
        build(spec(**change), "c.fe")
    assert err.value.key == key


def test_missing_family_section_names_the_family_key():
    s = spec()
    del s["section"]
    with pytest.raises(InputError) as err:
        build({**s, "longeron_section": TUBE}, "c.fe")
    assert err.value.key == "c.fe.batten_section"


def test_dispatch_through_build_generated_and_named_tables():
    fe = build_generated({"generator": "spaceframe", **spec(material="al", section="t")},
                         "component.p.fe", materials={"al": AL}, sections={"t": TUBE})
    assert fe.n_nodes == 20
