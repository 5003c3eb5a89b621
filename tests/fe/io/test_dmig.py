"""NASTRAN DMIG import (cmsgen.fe.io.nastran.read_dmig_matrices, dmig_to_six)."""

from __future__ import annotations

import contextlib
import io
from pathlib import Path

import numpy as np
import pytest
import scipy.sparse as sp

from cmsgen.errors import InputError
from cmsgen.fe.io import load_imported, write_nodes
from cmsgen.fe.model import FEModel

bdf_module = pytest.importorskip("pyNastran.bdf.bdf")
WHERE = "component.bus.fe"


def write_dmig(path: Path, matrices: dict[str, sp.spmatrix], ids: np.ndarray,
               dofs: np.ndarray) -> None:
    """Upper triangles (form 6) of layout matrices restricted to ``dofs``, columns shuffled."""
    model = bdf_module.BDF(debug=None)
    label = np.column_stack([ids[dofs // 6], dofs % 6 + 1])
    for name, a in matrices.items():
        up = sp.triu(a[dofs][:, dofs]).tocoo()
        order = np.random.default_rng(5).permutation(up.nnz)
        gcj = [tuple(map(int, label[j])) for j in up.col[order]]
        gci = [tuple(map(int, label[i])) for i in up.row[order]]
        model.add_dmig(name, 6, 2, 2, 0, None, gcj, gci, up.data[order].tolist())
    with contextlib.redirect_stdout(io.StringIO()):
        model.write_bdf(str(path), size=16, is_double=True, enddata=True)


def eight_digits(a: sp.spmatrix) -> sp.csr_matrix:
    """A with every entry rounded to 8 significant digits: exactly representable in the
    10-digit large-field DMIG format, so the round trip can be tested for equality."""
    a = sp.csr_matrix(a, copy=True)
    a.data = np.array([float(f"{x:.8g}") for x in a.data])
    return a


def test_dmig_roundtrip_with_absent_dofs(tmp_path: Path, frame: FEModel) -> None:
    keep = np.flatnonzero(np.arange(frame.n_dof) % 6 != 5)            # no rz anywhere
    frame = frame.with_matrices(eight_digits(frame.stiffness), eight_digits(frame.mass))
    write_dmig(tmp_path / "bus.bdf", {"KAAX": frame.stiffness, "MAAX": frame.mass},
               frame.node_ids, keep)
    write_nodes(tmp_path / "nodes.csv", frame.node_ids, frame.coords)
    fe = load_imported({"format": "dmig", "file": "bus.bdf", "nodes": "nodes.csv"}, tmp_path,
                       WHERE)
    np.testing.assert_array_equal(np.flatnonzero(~fe.absent), keep)
    for got, ref in ((fe.stiffness, frame.stiffness), (fe.mass, frame.mass)):
        np.testing.assert_array_equal(got[keep][:, keep].toarray(), ref[keep][:, keep].toarray())
        assert abs(got[fe.absent]).sum() == 0


def test_unknown_dmig_name_and_grid(tmp_path: Path, frame: FEModel) -> None:
    dofs = np.arange(frame.n_dof)
    write_dmig(tmp_path / "bus.bdf", {"KAAX": frame.stiffness, "MAAX": frame.mass},
               frame.node_ids, dofs)
    write_nodes(tmp_path / "nodes.csv", frame.node_ids, frame.coords)
    spec = {"format": "dmig", "file": "bus.bdf", "nodes": "nodes.csv", "mass": "MGG"}
    with pytest.raises(InputError) as err:
        load_imported(spec, tmp_path, WHERE)
    assert "no DMIG matrix 'MGG' in the file (it holds: KAAX, MAAX)" in err.value.message
    assert err.value.key == f"{WHERE}.mass"
    write_nodes(tmp_path / "nodes.csv", frame.node_ids[1:], frame.coords[1:])
    with pytest.raises(InputError, match=r"DMIG row/column \(100, 1\) is not a DOF"):
        load_imported({"format": "dmig", "file": "bus.bdf", "nodes": "nodes.csv"}, tmp_path,
                      WHERE)


#: Symmetric (IFO = 6) DMIG cards of K = [[2, −1], [−1, 3]] on grid 7 (components 1, 2): the
#: off-diagonal term in the upper triangle, the lower one, or in both (refused: summed twice).
SYMMETRIC = {
    "upper": "DMIG,KAAX,7,1,,7,1,2.0\nDMIG,KAAX,7,2,,7,2,3.0\n,7,1,-1.0\n",
    "lower": "DMIG,KAAX,7,1,,7,1,2.0\n,7,2,-1.0\nDMIG,KAAX,7,2,,7,2,3.0\n",
    "both": "DMIG,KAAX,7,1,,7,1,2.0\n,7,2,-1.0\nDMIG,KAAX,7,2,,7,2,3.0\n,7,1,-1.0\n",
    # the lower triangle and an explicit 0.0 at its mirror: no term twice (it was refused)
    "lower-and-zero": "DMIG,KAAX,7,1,,7,1,2.0\n,7,2,-1.0\nDMIG,KAAX,7,2,,7,2,3.0\n,7,1,0.0\n",
}


@pytest.mark.parametrize(("form", "error"),
                         [("upper", None), ("lower", None), ("lower-and-zero", None),
                          ("both", r"symmetric \(IFO = 6\) but gives the term at row \(7, \d\), "
                                   r"column \(7, \d\) and its mirror \(1 such pair")],
                         ids=["upper-triangle", "lower-triangle", "explicit-zero-mirror",
                              "both-triangles-refused"])
def test_symmetric_dmig_lists_each_term_once(tmp_path: Path, form: str, error: str | None
                                             ) -> None:
    from cmsgen.fe.io.nastran import read_dmig_matrices

    path = tmp_path / "k.bdf"
    path.write_text("DMIG,KAAX,0,6,1,1,0\n" + SYMMETRIC[form])
    if error is not None:
        with pytest.raises(InputError, match=error) as err:
            read_dmig_matrices(path, {"stiffness": "KAAX"}, WHERE)
        assert err.value.file == str(path) and err.value.key == f"{WHERE}.stiffness"
        return
    a, rows, _ = read_dmig_matrices(path, {"stiffness": "KAAX"}, WHERE)["stiffness"]
    assert rows.tolist() == [[7, 1], [7, 2]]
    np.testing.assert_array_equal(a.toarray(), [[2.0, -1.0], [-1.0, 3.0]])


@pytest.mark.parametrize("header", ["", "BEGIN BULK\n", "$ bulk data only\nBEGIN BULK\n",
                                    "SOL 103\nCEND\nBEGIN BULK\n"],
                         ids=["bulk-only", "begin-bulk", "comment-begin-bulk", "whole-deck"])
def test_dmig_deck_forms_read_alike(tmp_path: Path, frame: FEModel, header: str) -> None:
    """Bulk data alone, after a bare BEGIN BULK (pyNastran refused it: no executive and case
    control), or in a whole deck: the same matrices."""
    frame = frame.with_matrices(eight_digits(frame.stiffness), eight_digits(frame.mass))
    write_dmig(tmp_path / "bus.bdf", {"KAAX": frame.stiffness, "MAAX": frame.mass},
               frame.node_ids, np.arange(frame.n_dof))
    text = (tmp_path / "bus.bdf").read_text()
    (tmp_path / "deck.bdf").write_text(header + text)
    write_nodes(tmp_path / "nodes.csv", frame.node_ids, frame.coords)
    fe = load_imported({"format": "dmig", "file": "deck.bdf", "nodes": "nodes.csv"}, tmp_path,
                       WHERE)
    assert (fe.stiffness != frame.stiffness).nnz == 0 and (fe.mass != frame.mass).nnz == 0


@pytest.mark.parametrize("names", [("kaax", "maax"), ("Kaax", "mAAX"), ("KAAX", "MAAX")],
                         ids=["lower", "mixed", "upper"])
def test_dmig_names_are_case_insensitive(tmp_path: Path, frame: FEModel,
                                         names: tuple[str, str]) -> None:
    """pyNastran upper-cases DMIG names: a deck that writes 'DMIG,kaax' and a spec naming
    'kaax', as written, was refused ("no DMIG matrix 'kaax' in the file (it holds: KAAX,
    MAAX)")."""
    write_dmig(tmp_path / "bus.bdf", {"kaax": frame.stiffness, "maax": frame.mass},
               frame.node_ids, np.arange(frame.n_dof))
    write_nodes(tmp_path / "nodes.csv", frame.node_ids, frame.coords)
    spec = {"format": "dmig", "file": "bus.bdf", "nodes": "nodes.csv",
            "stiffness": names[0], "mass": names[1]}
    fe = load_imported(spec, tmp_path, WHERE)
    assert fe.n_dof == frame.n_dof
    for got, ref in ((fe.stiffness, frame.stiffness), (fe.mass, frame.mass)):
        assert abs(got - ref).max() <= 1e-9 * abs(ref).max()     # 10-digit large fields
