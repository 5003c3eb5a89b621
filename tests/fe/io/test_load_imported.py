"""The ``fe`` table of imported components (cmsgen.fe.io.load_imported, checked_matrix)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import scipy.sparse as sp

from cmsgen.errors import InputError
from cmsgen.fe.io import (
    SYMMETRY_TOL,
    checked_matrix,
    load_imported,
    write_matrix_market,
    write_nodes,
)
from cmsgen.fe.model import FEModel

WHERE = "component.platform.fe"
SPEC = {"stiffness": "K.mtx", "mass": "M.mtx", "nodes": "nodes.csv"}


def _same(a: sp.spmatrix, b: sp.spmatrix) -> bool:
    return (sp.csr_matrix(a) != sp.csr_matrix(b)).nnz == 0


def test_contract_form_roundtrip_is_exact(frame_files: Path, frame: FEModel) -> None:
    fe = load_imported(SPEC, frame_files, WHERE)
    assert _same(fe.stiffness, frame.stiffness) and _same(fe.mass, frame.mass)
    np.testing.assert_array_equal(fe.node_ids, frame.node_ids)
    np.testing.assert_array_equal(fe.coords, frame.coords)
    assert not fe.absent.any()
    # both matrices are named: an eigen-solution's fault may be either's
    k_file, m_file = fe.source.split(", ")
    assert k_file.endswith("K.mtx") and m_file.endswith("M.mtx")


@pytest.mark.parametrize("storage", ["general", "upper", "lower"])
def test_general_and_one_triangle_storage(tmp_path: Path, frame: FEModel, storage: str) -> None:
    k = {"general": frame.stiffness, "upper": sp.triu(frame.stiffness),
         "lower": sp.tril(frame.stiffness)}[storage]
    write_matrix_market(tmp_path / "K.mtx", k, symmetric=False)
    write_matrix_market(tmp_path / "M.mtx", frame.mass, symmetric=False)
    write_nodes(tmp_path / "nodes.csv", frame.node_ids, frame.coords)
    fe = load_imported(SPEC, tmp_path, WHERE)
    assert _same(fe.stiffness, frame.stiffness)


def test_paths_are_relative_to_base_dir(tmp_path: Path, frame: FEModel) -> None:
    (tmp_path / "mats").mkdir()
    write_matrix_market(tmp_path / "mats" / "K.mtx", frame.stiffness)
    write_matrix_market(tmp_path / "mats" / "M.mtx", frame.mass)
    write_nodes(tmp_path / "nodes.csv", frame.node_ids, frame.coords)
    spec = {"stiffness": "mats/K.mtx", "mass": "mats/M.mtx", "nodes": "nodes.csv",
            "format": "mtx"}
    assert load_imported(spec, tmp_path, WHERE).n_dof == frame.n_dof


def _write(d: Path, name: str, a: np.ndarray | sp.spmatrix, symmetric: bool = False) -> None:
    write_matrix_market(d / name, sp.csr_matrix(a), symmetric=symmetric)


def _nan_k(d: Path, fe: FEModel) -> None:
    k = fe.stiffness.tolil()
    k[3, 3] = np.nan
    _write(d, "K.mtx", k)


def _inf_k(d: Path, fe: FEModel) -> None:
    k = fe.stiffness.tolil()
    k[13, 1] = k[1, 13] = np.inf                      # node 114:uy against node 100:uy
    _write(d, "K.mtx", k, symmetric=True)


def _asym_k(d: Path, fe: FEModel) -> None:
    k = fe.stiffness.tolil()
    k[13, 2] += 1e-6 * abs(fe.stiffness).max()       # node 114:uy against node 100:uz
    _write(d, "K.mtx", k)


def _negative_m(d: Path, fe: FEModel) -> None:
    m = fe.mass.tolil()
    m[14, 14] = -m[14, 14]                            # node 114:uz
    _write(d, "M.mtx", m)


def _folder(d: Path, name: str) -> None:
    (d / name).unlink()
    (d / name).mkdir()


FAULTS = [
    ("missing-K", lambda d, fe: (d / "K.mtx").unlink(), "stiffness", "K.mtx", "file not found"),
    ("missing-nodes", lambda d, fe: (d / "nodes.csv").unlink(), "nodes", "nodes.csv",
     "file not found"),
    ("non-square", lambda d, fe: _write(d, "K.mtx", fe.stiffness[:, :-1]), "stiffness", "K.mtx",
     "K is not square: shape (96, 95)"),
    ("K-size", lambda d, fe: _write(d, "K.mtx", fe.stiffness[:90, :90]), "stiffness", "K.mtx",
     "K is 90 × 90 but the node table has 16 rows, so it must be 96 × 96"),
    ("M-size", lambda d, fe: _write(d, "M.mtx", sp.identity(102)), "mass", "M.mtx",
     "M is 102 × 102"),
    ("nodes-size", lambda d, fe: write_nodes(d / "nodes.csv", fe.node_ids[:-1], fe.coords[:-1]),
     "stiffness", "K.mtx", "the node table has 15 rows"),
    # it said "non-finite entr(y/ies), first at (3, 3)": 0-based indices of no file's
    # convention, no node; now as the other faults, the DOF by its node
    ("nan", _nan_k, "stiffness", "K.mtx", "K has 1 non-finite entry, first K[i,j] = nan at "
     "i = row 3 = node 100:rx, j = row 3 = node 100:rx"),
    ("inf-off-diagonal", _inf_k, "stiffness", "K.mtx", "K has 2 non-finite entries, first "
     "K[i,j] = inf at i = row 1 = node 100:uy, j = row 13 = node 114:uy"),
    ("asymmetric", _asym_k, "stiffness", "K.mtx",
     "K is not symmetric: worst |K[i,j] − K[j,i]|"),
    ("asymmetric-worst-entry", _asym_k, "stiffness", "K.mtx",
     "i = row 2 = node 100:uz, j = row 13 = node 114:uy"),
    ("duplicate-ids", lambda d, fe: write_nodes(d / "nodes.csv", np.r_[fe.node_ids[:-1], 100],
                                                fe.coords), "nodes", "nodes.csv",
     "duplicate node id 100"),
    ("malformed", lambda d, fe: (d / "M.mtx").write_text("%%MatrixMarket matrix coordinate "
                                                         "real general\n2 2 1\n1 q 1\n"),
     "mass", "M.mtx", "line 3"),
    ("M-negative-diagonal", _negative_m, "mass", "M.mtx",
     "M has 1 negative diagonal entry, first M[i,i] = -"),
    ("M-negative-diagonal-entry", _negative_m, "mass", "M.mtx", "i = row 14 = node 114:uz"),
    ("M-folder", lambda d, fe: _folder(d, "M.mtx"), "mass", "M.mtx", "is a directory"),
    ("nodes-folder", lambda d, fe: _folder(d, "nodes.csv"), "nodes", "nodes.csv",
     "is a directory"),
]


@pytest.mark.parametrize(("spoil", "key", "file", "message"), [f[1:] for f in FAULTS],
                         ids=[f[0] for f in FAULTS])
def test_faults_name_file_and_key(frame_files: Path, frame: FEModel, spoil, key: str,
                                  file: str, message: str) -> None:
    spoil(frame_files, frame)
    with pytest.raises(InputError) as err:
        load_imported(SPEC, frame_files, WHERE)
    assert message in err.value.message
    assert err.value.key == f"{WHERE}.{key}"
    assert err.value.file == str(frame_files / file)


SPEC_FAULTS = [
    ("unknown-key", {**SPEC, "stifness": "K.mtx"}, "stifness", "unknown key"),
    ("missing-key", {"stiffness": "K.mtx", "nodes": "nodes.csv"}, "mass", "required key"),
    ("bad-format", {**SPEC, "format": "abaqus"}, "format", "'abaqus' is not one of"),
    ("path-type", {**SPEC, "mass": 3}, "mass", "expected a string"),
    ("ansys-no-nodes", {"format": "ansys", "file": "K.mtx"}, "nodes", "'nodes'"),
]


@pytest.mark.parametrize(("spec", "key", "message"), [f[1:] for f in SPEC_FAULTS],
                         ids=[f[0] for f in SPEC_FAULTS])
def test_spec_faults(frame_files: Path, spec: dict, key: str, message: str) -> None:
    with pytest.raises(InputError) as err:
        load_imported(spec, frame_files, WHERE)
    assert message in err.value.message
    assert err.value.key == f"{WHERE}.{key}"


@pytest.mark.parametrize(("relative", "accepted"), [(0.1 * SYMMETRY_TOL, True),
                                                    (10 * SYMMETRY_TOL, False)],
                         ids=["below-tol", "above-tol"])
def test_symmetry_tolerance_and_exact_symmetrisation(relative: float, accepted: bool) -> None:
    a = np.array([[2.0, -1.0, 0.0], [-1.0, 2.0, -1.0], [0.0, -1.0, 1.0]])
    b = a.copy()
    b[0, 1] += relative * 2.0
    if not accepted:
        with pytest.raises(InputError, match="not symmetric"):
            checked_matrix(sp.csr_matrix(b), "K", 3, "k.mtx", "fe.stiffness")
        return
    got = checked_matrix(sp.csr_matrix(b), "K", 3, "k.mtx", "fe.stiffness").toarray()
    np.testing.assert_array_equal(got, got.T)
    np.testing.assert_allclose(got, a, rtol=0, atol=relative * 2.0)


@pytest.mark.parametrize(("name", "diagonal", "message"),
                         [("M", [1.0, 0.0, 2.0], None), ("K", [1.0, -1.0, 2.0], None),
                          ("M", [1.0, -1e-30, 2.0], "M has 1 negative diagonal entry, first "
                                                    "M[i,i] = -1e-30 at i = row 1")],
                         ids=["M-massless-dof", "K-not-checked-here", "M-negative"])
def test_mass_diagonal_must_not_be_negative(name: str, diagonal: list, message: str | None
                                            ) -> None:
    a = sp.diags(diagonal).tocsr()
    if message is None:
        assert _same(checked_matrix(a, name, 3, "m.mtx", "fe.mass"), a)
        return
    with pytest.raises(InputError) as err:
        checked_matrix(a, name, 3, "m.mtx", "fe.mass")
    assert message in str(err.value) and str(err.value).startswith("m.mtx: fe.mass: ")
