"""NASTRAN OP4 import (cmsgen.fe.io.nastran) through pyNastran write/read round trips."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest
import scipy.sparse as sp

from cmsgen.errors import InputError
from cmsgen.fe.io import load_imported, write_nodes
from cmsgen.fe.io.nastran import read_op4_matrices, write_op4_matrices
from cmsgen.fe.model import FEModel

pytest.importorskip("pyNastran")
WHERE = "component.bus.fe"


@pytest.mark.parametrize("storage", ["sparse", "dense"])
def test_op4_roundtrip_is_exact(tmp_path: Path, frame: FEModel, storage: str) -> None:
    k, m = frame.stiffness, frame.mass
    if storage == "dense":
        k, m = k.toarray(), m.toarray()
    write_op4_matrices(tmp_path / "bus.op4", {"KGG": k, "MGG": m, "PG": np.ones((96, 1))})
    write_nodes(tmp_path / "nodes.csv", frame.node_ids, frame.coords)
    spec = {"format": "op4", "file": "bus.op4", "stiffness": "KGG", "mass": "MGG",
            "nodes": "nodes.csv"}
    fe = load_imported(spec, tmp_path, WHERE)
    assert (fe.stiffness != frame.stiffness).nnz == 0
    assert (fe.mass != frame.mass).nnz == 0
    assert fe.source.endswith("bus.op4:KGG")


def test_default_names_kaa_maa(tmp_path: Path) -> None:
    write_op4_matrices(tmp_path / "a.op4", {"KAA": 3 * np.eye(6), "MAA": np.eye(6)})
    write_nodes(tmp_path / "n.csv", np.array([9]), np.zeros((1, 3)))
    fe = load_imported({"format": "op4", "file": "a.op4", "nodes": "n.csv"}, tmp_path, WHERE)
    np.testing.assert_array_equal(fe.stiffness.diagonal(), 3.0)


@pytest.mark.parametrize(("names", "key", "message"), [
    ({"stiffness": "KXX", "mass": "MAA"}, "stiffness", "no matrix 'KXX' in the OP4 file "
     "(it holds: KAA, MAA)"),
    ({"stiffness": "KAA", "mass": "MGG"}, "mass", "no matrix 'MGG'"),
], ids=["unknown-K", "unknown-M"])
def test_unknown_matrix_name(tmp_path: Path, names: dict, key: str, message: str) -> None:
    write_op4_matrices(tmp_path / "a.op4", {"KAA": np.eye(6), "MAA": np.eye(6)})
    with pytest.raises(InputError) as err:
        read_op4_matrices(tmp_path / "a.op4", names, WHERE)
    assert message in err.value.message and err.value.key == f"{WHERE}.{key}"


def test_size_mismatch_with_node_table(tmp_path: Path) -> None:
    write_op4_matrices(tmp_path / "a.op4", {"KAA": np.eye(12), "MAA": np.eye(12)})
    write_nodes(tmp_path / "n.csv", np.array([1]), np.zeros((1, 3)))
    with pytest.raises(InputError) as err:
        load_imported({"format": "op4", "file": "a.op4", "nodes": "n.csv"}, tmp_path, WHERE)
    assert "K is 12 × 12" in err.value.message and err.value.key == f"{WHERE}.stiffness"


def test_rectangular_matrix_refused(tmp_path: Path) -> None:
    write_op4_matrices(tmp_path / "a.op4", {"KAA": sp.csr_matrix(np.ones((6, 5))),
                                            "MAA": np.eye(6)})
    write_nodes(tmp_path / "n.csv", np.array([1]), np.zeros((1, 3)))
    with pytest.raises(InputError, match=r"K is not square: shape \(6, 5\)"):
        load_imported({"format": "op4", "file": "a.op4", "nodes": "n.csv"}, tmp_path, WHERE)


def test_garbage_file(tmp_path: Path) -> None:
    (tmp_path / "g.op4").write_text("garbage\nmore\n")
    with pytest.raises(InputError, match="not a readable OP4 file") as err:
        read_op4_matrices(tmp_path / "g.op4", {"stiffness": "KAA"}, WHERE)
    assert err.value.key == f"{WHERE}.file"


def test_missing_optional_package(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    (tmp_path / "a.op4").write_text("x")
    monkeypatch.setitem(sys.modules, "pyNastran.op4.op4", None)
    with pytest.raises(InputError, match="pyNastran"):
        read_op4_matrices(tmp_path / "a.op4", {"stiffness": "KAA"}, WHERE)


@pytest.mark.parametrize(("written", "asked"), [
    (("kaa", "maa"), ("KAA", "MAA")),       # a lower-case header, the default names
    (("Kaa", "mAA"), ("kAA", "MAA")),
    (("KAA", "MAA"), ("kaa", "maa")),
    (("KAA", "kaa"), ("KAA", "kaa")),       # the exact name wins over its case twin
], ids=["lower-file", "mixed", "lower-spec", "exact-first"])
def test_op4_names_are_case_insensitive(tmp_path: Path, written: tuple, asked: tuple) -> None:
    """Nastran names are case-insensitive: an OP4 whose header says 'kaa' holds KAA
    (pyNastran keeps the case it reads; cmsgen refused 'KAA': "no matrix 'KAA' in the OP4
    file (it holds: kaa, maa)")."""
    write_op4_matrices(tmp_path / "a.op4", {written[0]: 2 * np.eye(6), written[1]: np.eye(6)})
    names = dict(zip(("stiffness", "mass"), asked, strict=True))
    got = read_op4_matrices(tmp_path / "a.op4", names, WHERE)
    assert got["stiffness"].diagonal().tolist() == [2.0] * 6
    assert got["mass"].diagonal().tolist() == [1.0] * 6


def test_op4_names_equal_up_to_case_are_ambiguous(tmp_path: Path) -> None:
    write_op4_matrices(tmp_path / "a.op4", {"KAA": np.eye(6), "kaa": np.eye(6)})
    with pytest.raises(InputError, match="2 matrices named 'Kaa' up to case") as err:
        read_op4_matrices(tmp_path / "a.op4", {"stiffness": "Kaa"}, WHERE)
    assert err.value.key == f"{WHERE}.stiffness"
