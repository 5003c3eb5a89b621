"""``cmsgen check`` locates a mechanism inside one connected part (cmsgen.fe.mechanisms,
cmsgen.fe.hinges): a released hinge names the groups that turn and the hinge node and axes, a
node whose rotations have no stiffness is named, disconnected parts read as before."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

from cmsgen.fe.checks import check_fe
from cmsgen.fe.frame import assemble_frame
from cmsgen.fe.material import Material
from cmsgen.fe.model import FEModel
from cmsgen.fe.section import circular_tube

MAT, SECTION = Material(E=7e10, rho=2700.0), circular_tube(0.05, 0.002)


def beam(start: np.ndarray, step: np.ndarray, ids: list[int]) -> FEModel:
    xyz = np.asarray(start, float) + np.arange(len(ids))[:, None] * np.asarray(step, float)
    el = np.c_[np.arange(len(ids) - 1), np.arange(1, len(ids))]
    return assemble_frame(xyz, np.array(ids), el, MAT, SECTION)


def hinged(released: tuple[int, ...], step: tuple[float, ...] = (1.0, 0.0, 0.0)) -> FEModel:
    """Beam 1–6 and beam 106, 7–11 from node 6 along ``step``: the second shares node 6's
    DOFs but its ``released`` ones (3 = rx … 5 = rz), which node 106 holds (a hinge)."""
    a = beam(np.zeros(3), np.array([1.0, 0, 0]), [1, 2, 3, 4, 5, 6])
    b = beam(np.array([5.0, 0, 0]), np.array(step), [106, 7, 8, 9, 10, 11])
    ids = np.r_[1:7, 106, 7:12]
    to_a = np.arange(36)
    to_b = np.r_[30:36, 42:72]                 # node 106's row is 6; node 7's starts at 42
    to_b[list(released)] = 36 + np.array(released, dtype=int)
    absent = np.ones(6 * ids.size, bool)
    absent[to_a] = absent[to_b] = False

    def put(p: np.ndarray, x: sp.spmatrix) -> sp.csr_matrix:
        t = sp.csr_matrix((np.ones(p.size), (p, np.arange(p.size))), shape=(absent.size, p.size))
        return (t @ x @ t.T).tocsr()

    return FEModel(put(to_a, a.stiffness) + put(to_b, b.stiffness),
                   put(to_a, a.mass) + put(to_b, b.mass), ids,
                   np.vstack([a.coords, b.coords]), absent=absent, source="hinged")


def mechanism_error(fe: FEModel) -> str:
    c = check_fe(fe)
    assert c.kinds == ("mechanism",), c.errors
    return c.errors[0]


@pytest.mark.parametrize(("released", "step", "axes"), [
    ((5,), (1.0, 0.0, 0.0), "rz"),
    ((4,), (1.0, 0.0, 0.0), "ry"),
    ((3,), (0.0, 1.0, 0.0), "rx"),             # an L: the second beam bends about the hinge
    ((3, 4, 5), (1.0, 0.0, 0.0), "rx, ry, rz"),                             # a ball joint
], ids=["pin-rz", "pin-ry", "L-pin-rx", "ball"])
def test_a_released_hinge_names_the_groups_and_the_hinge(released, step, axes) -> None:
    error = mechanism_error(hinged(released, step))
    assert f"{6 + len(released)} zero-energy modes" in error
    assert (f"(K connects all its nodes): {len(released)} mechanism mode(s): nodes 1–6 turn "
            f"against nodes 7–11, 106 about node 6 ({axes})") in error, error


def test_a_node_whose_rotations_have_no_stiffness_is_named() -> None:
    """A 5-node beam with node 3's rotations condensed out of K and put back without
    stiffness (a pin where its elements meet, as a truss node in a beam model)."""
    fe = beam(np.zeros(3), np.array([1.0, 0, 0]), [1, 2, 3, 4, 5])
    k = fe.stiffness.toarray()
    r = np.arange(15, 18)                      # node 3: row 2, rotations 3–5
    o = np.setdiff1d(np.arange(30), r)
    free = np.zeros_like(k)
    free[np.ix_(o, o)] = k[np.ix_(o, o)] - k[np.ix_(o, r)] @ np.linalg.solve(k[np.ix_(r, r)],
                                                                              k[np.ix_(r, o)])
    error = mechanism_error(fe.with_matrices(stiffness=sp.csr_matrix(free)))
    assert error.endswith("(K connects all its nodes): 3 mechanism mode(s): node 3's "
                          "rotations have no stiffness"), error


def test_disconnected_parts_with_a_hinge_name_both() -> None:
    h = hinged((5,))
    other = beam(np.array([0.0, 5.0, 0.0]), np.array([1.0, 0, 0]), [201, 202, 203])
    fe = FEModel(sp.block_diag([h.stiffness, other.stiffness]).tocsr(),
                 sp.block_diag([h.mass, other.mass]).tocsr(), np.r_[h.node_ids, other.node_ids],
                 np.vstack([h.coords, other.coords]), absent=np.r_[h.absent, other.absent])
    assert mechanism_error(fe).endswith(
        "disconnected parts (K connects its nodes in 2 parts: nodes 1–11, 106; nodes 201–203), "
        "and a mechanism or unrestrained massless DOFs: 1 mechanism mode(s): nodes 1–6 turn "
        "against nodes 7–11, 106 about node 6 (rz)")


def test_disconnected_parts_alone_name_no_mechanism() -> None:
    a = beam(np.zeros(3), np.array([1.0, 0, 0]), [1, 2, 3])
    b = beam(np.array([0.0, 5.0, 0.0]), np.array([1.0, 0, 0]), [11, 12, 13])
    fe = FEModel(sp.block_diag([a.stiffness, b.stiffness]).tocsr(),
                 sp.block_diag([a.mass, b.mass]).tocsr(), np.r_[1:4, 11:14],
                 np.vstack([a.coords, b.coords]))
    assert mechanism_error(fe).endswith(
        "disconnected parts (K connects its nodes in 2 parts: nodes 1–3; nodes 11–13)")


def test_a_truss_mechanism_without_rotations_names_the_nodes_that_move() -> None:
    """A triangular prism of bars without side diagonals (3 DOFs a node): its top triangle
    shears and twists against the bottom one, 3 mechanisms spread over all 6 nodes."""
    tri = np.array([[0.0, 0, 0], [1, 0, 0], [0.5, 0.8, 0]])
    xyz = np.vstack([tri, tri + np.array([0.0, 0.0, 1.0])])
    bars = np.array([[0, 1], [1, 2], [2, 0], [3, 4], [4, 5], [5, 3], [0, 3], [1, 4], [2, 5]])
    d = xyz[bars[:, 1]] - xyz[bars[:, 0]]
    e = d / np.linalg.norm(d, axis=1)[:, None]
    kb = 1e6 * np.einsum("ei,ej->eij", e, e)
    blocks = np.block([[kb, -kb], [-kb, kb]])
    dofs = np.c_[6 * bars[:, :1] + np.arange(3), 6 * bars[:, 1:] + np.arange(3)]
    rows = np.broadcast_to(dofs[:, :, None], blocks.shape).ravel()
    cols = np.broadcast_to(dofs[:, None, :], blocks.shape).ravel()
    trans = np.tile(np.r_[np.ones(3), np.zeros(3)], 6)
    fe = FEModel(sp.csr_matrix((blocks.ravel(), (rows, cols)), shape=(36, 36)),
                 sp.diags(2.0 * trans).tocsr(), np.arange(1, 7), xyz, absent=trans == 0)
    assert mechanism_error(fe).endswith("3 mechanism mode(s): spread over nodes 1–6")
