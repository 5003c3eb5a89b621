"""Table II-1: characterisation of the components of Figures II-2, II-3, II-4."""

from __future__ import annotations

import numpy as np
import pytest

from cmsgen.geometry.rotations import dcm
from cmsgen.modes.characterisation import Characterisation, select_nonredundant
from cmsgen.modes.dofsets import build_dof_sets
from cmsgen.modes.interface import Interface

CL, RX, UX, UZ, SP = ((True, True, True), (False, True, True), (True, False, False),
                      (False, False, True), (False, False, False))

# Nodes 1 (origin) and 6 (x = 2) lie on the x axis, node 12 off it (see conftest.ladder).
# (case, [(node, locked)], c, s, r, category)   -- Table II-1, b = 0, n_r = 6
TABLE_II_1 = [
    ("II-2(a)", [(1, CL)], 6, 6, 0, "determinate"),
    ("II-3(a)", [(1, CL), (6, CL)], 12, 6, 6, "indeterminate"),
    ("II-3(b)", [(1, SP), (6, CL)], 9, 6, 3, "indeterminate"),
    ("II-3(c)", [(1, SP), (6, SP), (12, SP)], 9, 6, 3, "indeterminate"),
    ("II-3(d)", [(1, UX), (6, SP)], 7, 6, 1, "indeterminate"),
    ("II-3(e)", [(1, UX), (6, UZ)], 8, 6, 2, "indeterminate"),
    ("II-4(a)", [(1, SP)], 3, 3, 0, "underdeterminate"),
    ("II-4(b)", [(1, RX), (3, RX), (6, RX)], 15, 5, 10, "underdeterminate"),
    ("II-4(c)", [(1, SP), (6, SP)], 6, 5, 1, "underdeterminate"),
]


@pytest.mark.parametrize(("case", "joints", "c", "s", "r", "category"), TABLE_II_1,
                         ids=[row[0] for row in TABLE_II_1])
@pytest.mark.parametrize("angles", [(0, 0, 0), (30, -40, 70)], ids=["aligned", "rotated"])
def test_table_ii_1(make_ladder, case, joints, c, s, r, category, angles):
    fe = make_ladder()
    # rotate the whole component (coordinates and joint frames): counts are invariant
    rot = dcm("zyx", angles)
    from cmsgen.fe.model import FEModel
    fe = FEModel(fe.stiffness, fe.mass, fe.node_ids, fe.coords @ rot.T)
    js = [Interface(n, rot, lk, inboard=(k == 0)) for k, (n, lk) in enumerate(joints)]
    dof, ch = build_dof_sets(fe, js, [])
    assert (ch.c, ch.s, ch.r, ch.n_r, ch.beta, ch.category) == (c, s, r, 6, 0, category)
    assert dof.interface.size == c and dof.nonredundant.size == s
    assert np.intersect1d(dof.nonredundant, dof.redundant).size == 0
    assert np.array_equal(np.union1d(dof.nonredundant, dof.redundant), dof.interface)


def test_boundary_removes_rigid_body_freedom(make_ladder):
    fe = make_ladder()
    _, ch = build_dof_sets(fe, [Interface(6, np.eye(3), CL, inboard=False)], [1])
    assert (ch.b, ch.beta, ch.n_r, ch.s, ch.r, ch.category) == (6, 6, 0, 0, 6,
                                                                 "indeterminate")


@pytest.mark.parametrize(("s", "c", "n_r", "category"), [
    (6, 6, 6, "determinate"), (6, 7, 6, "indeterminate"), (5, 9, 6, "underdeterminate"),
    (0, 0, 0, "determinate"), (0, 4, 0, "indeterminate")],
    ids=["s=n_r,r=0", "s=n_r,r=1", "s<n_r", "clamped-alone", "clamped-with-joint"])
def test_category_definitions(s, c, n_r, category):
    ch = Characterisation.from_counts(b=0 if n_r else 6, beta=6 - n_r, c=c, s=s, h=0)
    assert ch.category == category and ch.r == c - s and ch.n_mechanism == n_r - s


def test_select_nonredundant_prefers_independent_rows():
    rows = np.vstack([np.eye(6)[:3], np.eye(6)[:3], np.eye(6)[3:5]])
    beta, s_pos, r_pos = select_nonredundant(np.zeros((0, 6)), rows)
    assert beta == 0 and s_pos.size == 5 and r_pos.size == 3
    assert np.linalg.matrix_rank(rows[s_pos]) == 5
