"""Nastran grids in rotated CD frames (cmsgen.fe.io.bdf, cmsgen.fe.io.reduced)."""

from __future__ import annotations

import contextlib
import io
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg as sla
import scipy.sparse as sp

from cmsgen.fe.checks import check_fe
from cmsgen.fe.io import load_imported
from cmsgen.fe.io.bdf import cd_transform, read_bdf_geometry
from cmsgen.fe.io.nastran import write_op4_matrices
from cmsgen.fe.model import FEModel
from cmsgen.geometry.rotations import dcm

bdf_module = pytest.importorskip("pyNastran.bdf.bdf")
WHERE = "component.bus.fe"


def write_grids(path: Path, fe: FEModel, seed: int, cylindrical: bool = False) -> list:
    """GRIDs of ``fe`` with a random CD frame each (CORD2R, or CORD2C for every third) and,
    for every other grid, a CP frame turned 90° about z and shifted (exactly representable,
    so that the positions read back are exact); returns (axes, origin, kind) per grid."""
    rng = np.random.default_rng(seed)
    model = bdf_module.BDF(debug=None)
    cp = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    model.add_cord2r(900, origin=[0.5, -0.25, 0.125], zaxis=[0.5, -0.25, 1.125],
                     xzplane=[0.5, 0.75, 0.125])
    made = []
    for k, (nid, x) in enumerate(zip(fe.node_ids, fe.coords, strict=True)):
        a = dcm("xyz", rng.uniform(-180, 180, 3))
        cid = 1000 + k
        origin = rng.standard_normal(3)
        add = model.add_cord2c if cylindrical and k % 3 == 0 else model.add_cord2r
        add(cid, origin=origin, zaxis=origin + a[:, 2], xzplane=origin + a[:, 0])
        made.append((a, origin, "C" if add == model.add_cord2c else "R"))
        local = cp.T @ (x - np.array([0.5, -0.25, 0.125]))
        model.add_grid(int(nid), local.tolist(), cp=900 if k % 2 else 0, cd=cid)
        if k % 2 == 0:
            model.nodes[int(nid)].xyz = x.copy()
    with contextlib.redirect_stdout(io.StringIO()):
        model.write_bdf(str(path), size=16, is_double=True, enddata=True)
    return made


def expected_axes(made: list, xyz: np.ndarray) -> np.ndarray:
    """Oracle for the CD axes read: a CORD2R's own axes; for a CORD2C at x, e_z the frame's
    z axis and e_r the direction from the axis to x, e_θ = e_z × e_r."""
    out = []
    for (a, origin, kind), x in zip(made, xyz, strict=True):
        if kind == "R":
            out.append(a)
            continue
        d = x - origin
        e_r = d - (d @ a[:, 2]) * a[:, 2]
        e_r /= np.linalg.norm(e_r)
        out.append(np.column_stack([e_r, np.cross(a[:, 2], e_r), a[:, 2]]))
    return np.array(out)


@pytest.mark.parametrize("cylindrical", [False, True], ids=["rectangular", "cylindrical"])
def test_rotated_cd_frames_keep_spectrum_and_rigid_residual(tmp_path: Path, frame: FEModel,
                                                            cylindrical: bool) -> None:
    made = write_grids(tmp_path / "grids.bdf", frame, 3, cylindrical)
    g = read_bdf_geometry(tmp_path / "grids.bdf")
    np.testing.assert_array_equal(g.xyz, frame.coords)             # CP frames resolved
    frames = g.frames
    # axes from the 16-character CORD2 fields (~10 digits): agree to that
    np.testing.assert_allclose(frames, expected_axes(made, frame.coords), atol=1e-9)
    t = cd_transform(frames)
    k_cd, m_cd = (t.T @ frame.stiffness @ t), (t.T @ frame.mass @ t)   # K = T K_cd Tᵀ
    assert abs(k_cd - frame.stiffness).max() > 1e-3 * abs(frame.stiffness).max()
    write_op4_matrices(tmp_path / "k.op4", {"KAA": k_cd.toarray(), "MAA": m_cd.toarray()})
    fe = load_imported({"format": "op4", "file": "k.op4", "bdf": "grids.bdf"}, tmp_path, WHERE)
    assert type(fe) is FEModel and fe.node_ids.tolist() == sorted(frame.node_ids.tolist())
    ref = sla.eigh(frame.stiffness.toarray(), frame.mass.toarray(), eigvals_only=True)
    got = sla.eigh(fe.stiffness.toarray(), fe.mass.toarray(), eigvals_only=True)
    # orthogonal similarity, written with 16 digits: round-off relative to the largest λ
    np.testing.assert_allclose(got, ref, rtol=0, atol=1e-11 * ref[-1])
    c0, c1 = check_fe(frame), check_fe(fe)
    assert c1.rigid_residual < 1e-13 and c0.rigid_residual < 1e-13 and c1.n_zero == 6
    assert c1.warnings == ()


def test_dmig_without_node_table(tmp_path: Path, frame: FEModel) -> None:
    """DMIG deck with the GRIDs (CD frames) in a bdf: no nodes CSV needed."""
    write_grids(tmp_path / "grids.bdf", frame, 5)
    t = cd_transform(read_bdf_geometry(tmp_path / "grids.bdf").frames)
    model = bdf_module.BDF(debug=None)
    label = [(int(frame.node_ids[i // 6]), i % 6 + 1) for i in range(frame.n_dof)]
    for name, a in (("KAAX", t.T @ frame.stiffness @ t), ("MAAX", t.T @ frame.mass @ t)):
        up = sp.triu(sp.csr_matrix(a)).tocoo()
        model.add_dmig(name, 6, 2, 2, 0, None, [label[j] for j in up.col],
                       [label[i] for i in up.row], up.data.tolist())
    with contextlib.redirect_stdout(io.StringIO()):
        model.write_bdf(str(tmp_path / "m.pch"), size=16, is_double=True, enddata=True)
    fe = load_imported({"format": "dmig", "file": "m.pch", "bdf": "grids.bdf"}, tmp_path, WHERE)
    ref = sla.eigh(frame.stiffness.toarray(), frame.mass.toarray(), eigvals_only=True)
    got = sla.eigh(fe.stiffness.toarray(), fe.mass.toarray(), eigvals_only=True)
    # the DMIG double field keeps ~10 significant digits: that, relative to the largest λ
    np.testing.assert_allclose(got, ref, rtol=0, atol=1e-8 * ref[-1])
    assert check_fe(fe).rigid_residual < 1e-8


#: A QSET1 naming SPOINTs the deck lacks: pyNastran's KeyError lists every id, over lines.
MISSING_SPOINTS = ("GRID,1,,0.,0.,0.\nSPOINT,100\nQSET1,0,"
                   + ",".join(str(i) for i in range(101, 109)) + "\n"
                   + "".join(f",{i},{i + 1},{i + 2},{i + 3},{i + 4},{i + 5},{i + 6},{i + 7}\n"
                             for i in range(109, 189, 8)))


@pytest.mark.parametrize(("exc", "expected"),
                         [(KeyError("nids=[" + ", ".join(map(str, range(60))) + "] are not "
                                    "a GRID\nnids=[1 2]\nspoints=[3]"),
                           "KeyError: nids=[…] are not a GRID"),
                          (KeyError("short [1, 2]"), "KeyError: short [1, 2]"),
                          (ValueError("x" * 300), "ValueError: " + "x" * 199 + "…"),
                          (RuntimeError(""), "RuntimeError")],
                         ids=["long-list-and-lines", "short-list-kept", "capped", "empty"])
def test_reader_fault_is_one_short_line(exc: Exception, expected: str) -> None:
    from cmsgen.fe.io.bdf import reader_fault

    assert reader_fault(exc) == expected


def test_unreadable_deck_message_is_one_line(tmp_path: Path) -> None:
    from cmsgen.errors import InputError

    path = tmp_path / "m.bdf"
    path.write_text(MISSING_SPOINTS)
    with pytest.raises(InputError) as err:
        read_bdf_geometry(path, key=f"{WHERE}.bdf")
    text = str(err.value)
    assert "not a readable bulk-data file (KeyError: " in text, text
    assert "\n" not in text and "\\n" not in text and len(text) < 300, text


@pytest.mark.parametrize(("asets", "grids", "fault"), [
    ("ASET1,123456,1,2\n", [1, 2], None),
    ("ASET1,123,1,2\nASET1,456,1,2\n", [1, 2], None),            # split over two cards
    ("ASET,1,123,2,123456\nASET,1,456\n", [1, 2], None),
    ("ASET,1,12,1,3\nASET1,645,1\nASET1,123456,2\n", [1, 2], None),
    ("ASET,1,123,2,123456\n", None, "ASET grid 1 has components 123"),
    ("ASET1,12,1\nASET1,45,1\n", None, "ASET grid 1 has components 1245"),
], ids=["one-card", "aset1-split", "aset-split", "three-pieces", "missing-456",
        "missing-36"])
def test_aset_components_add_up_over_cards(tmp_path: Path, asets: str, grids: list | None,
                                           fault: str | None) -> None:
    """Nastran adds up a grid's a-set components over every ASET/ASET1 card: ASET1,123 and
    ASET1,456 of the same grids were refused ("ASET grid 19 has components 123: a boundary
    grid of a reduced component needs all six") though the a-set holds all six."""
    from cmsgen.errors import InputError

    path = tmp_path / "a.bdf"
    path.write_text("GRID,1,,0.,0.,0.\nGRID,2,,1.,0.,0.\nGRID,3,,2.,0.,0.\nSPOINT,100\n"
                    "QSET1,0,100\n" + asets)
    if fault is None:
        geom = read_bdf_geometry(path, key=f"{WHERE}.bdf")
        assert geom.a_grids.tolist() == grids and geom.explicit_aset
        assert geom.a_set_labels().shape == (6 * len(grids) + 1, 2)
        return
    with pytest.raises(InputError, match=fault) as err:
        read_bdf_geometry(path, key=f"{WHERE}.bdf")
    assert err.value.key == f"{WHERE}.bdf"
