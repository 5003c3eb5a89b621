"""NASTRAN matrices read with pyNastran (optional): OUTPUT4 files and DMIG bulk-data cards.

An OP4 file holds named matrices (e.g. ``KAA``, ``MAA``); :func:`read_op4_matrices` returns the
requested ones as real CSR matrices A (rows, cols), dense or sparse storage alike. OP4 matrices
must already be in the contract's DOF order (6 DOFs per node, ux … rz, node table order).

DMIG cards (:func:`read_dmig_matrices`) label every row and column with (grid, component 1…6);
:func:`dmig_to_six` places them on the 6-DOF layout of the node table,

    A6[6 k(g_i) + c_i − 1, 6 k(g_j) + c_j − 1] = A[i, j]        (6n, 6n),

so their order does not matter; DOFs no matrix mentions are absent.
"""

from __future__ import annotations

import contextlib
import io
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import scipy.sparse as sp

from cmsgen.errors import InputError
from cmsgen.spec import join

__all__ = ["dmig_to_six", "read_dmig_matrices", "read_op4_matrices", "write_op4_matrices"]


def _op4(file: Path, key: str | None) -> Any:
    try:
        from pyNastran.op4.op4 import OP4
    except ImportError:
        raise InputError("reading OP4 files needs the optional package pyNastran "
                         "(pip install 'cmsgen[nastran]')", file=file, key=key) from None
    from cpylog import SimpleLogger

    return OP4(log=SimpleLogger(level="critical"))


def read_op4_matrices(path: str | Path, names: Mapping[str, str],
                      where: str = "") -> dict[str, sp.csr_matrix]:
    """The matrices ``names[k]`` of an OP4 file, as ``{k: CSR}`` (k: the spec key).

    Parameters
    ----------
    path : str or Path
        The OP4 file (ASCII or binary).
    names : mapping
        Spec key → matrix name, e.g. ``{"stiffness": "KAA", "mass": "MAA"}``.
    where : str
        Dotted key of the ``fe`` table; errors name ``where.<spec key>``.

    Examples
    --------
    >>> import tempfile, os
    >>> p = os.path.join(tempfile.mkdtemp(), "a.op4")
    >>> write_op4_matrices(p, {"KAA": 2 * np.eye(3)})
    >>> read_op4_matrices(p, {"stiffness": "KAA"})["stiffness"].diagonal().tolist()
    [2.0, 2.0, 2.0]
    """
    path = Path(path)
    if not path.is_file():
        raise InputError("OP4 file not found", file=path, key=join(where, "file"))
    reader = _op4(path, join(where, "file"))
    try:
        with contextlib.redirect_stdout(io.StringIO()):
            found = reader.read_op4(str(path), precision="double")
    except Exception as exc:  # pyNastran raises anything on a malformed file
        raise InputError(f"not a readable OP4 file (the reader failed with "
                         f"{type(exc).__name__})",
                         file=path, key=join(where, "file")) from None
    out: dict[str, sp.csr_matrix] = {}
    for spec_key, name in names.items():
        data = found[_lookup(found, name, "matrix", "the OP4 file", path,
                             join(where, spec_key))].data
        if np.iscomplexobj(data.data if sp.issparse(data) else data):
            raise InputError(f"matrix {name!r} is complex; a real matrix is needed",
                             file=path, key=join(where, spec_key))
        out[spec_key] = sp.csr_matrix(data, dtype=float)
    return out


def _lookup(found: Mapping[str, Any], name: str, what: str, where: str, path: Path,
            key: str) -> str:
    """The key of ``found`` that is matrix ``name``: the same text, or the one that differs
    from it in case only (Nastran names are case-insensitive: a ``kaa`` OP4 header is KAA
    to Nastran, and pyNastran reads DMIG names upper-cased); several such are refused."""
    if name in found:
        return name
    same = [str(n) for n in found if str(n).upper() == name.upper()]
    if len(same) == 1:
        return same[0]
    if same:
        raise InputError(f"{len(same)} matrices named {name!r} up to case in {where}: "
                         "Nastran names are case-insensitive, rename one", file=path, key=key)
    raise InputError(f"no {what} {name!r} in {where} (it holds: {_names(found)})",
                     file=path, key=key)


def _names(found: Mapping[str, Any]) -> str:
    """The matrix names of a file for a message: identifiers only, never other content."""
    names = sorted(str(n) for n in found if str(n).isidentifier() and len(str(n)) <= 16)
    more = len(found) - len(names)
    text = ", ".join(names[:20]) or "none"
    if len(names) > 20 or more:
        text += f" and {len(found) - min(len(names), 20)} other(s)"
    return text


def write_op4_matrices(path: str | Path, matrices: Mapping[str, Any]) -> None:
    """Write named real matrices to an ASCII OP4 file (symmetric form 6 where A = Aᵀ, else 2;
    17 significant digits).

    Sparse matrices are written in sparse ASCII form. There is no binary form: pyNastran
    1.4.1's dense binary writer packs wrong records (or writes a file its reader cannot read
    back) and its sparse one is not implemented.

    Examples
    --------
    >>> import tempfile, os
    >>> p = os.path.join(tempfile.mkdtemp(), "b.op4")
    >>> write_op4_matrices(p, {"MAA": sp.identity(2, format="csr")})
    >>> read_op4_matrices(p, {"mass": "MAA"})["mass"].nnz
    2
    """
    path = Path(path)
    writer = _op4(path, None)
    table = {}
    for name, a in matrices.items():
        sym = a.shape[0] == a.shape[1] and abs(a - a.T).max() == 0
        data = sp.coo_matrix(a, dtype=float) if sp.issparse(a) else np.asarray(a, float)
        table[name] = (6 if sym else 2, data)
    with contextlib.redirect_stdout(io.StringIO()):
        writer.write_op4(str(path), table, is_binary=False)


def read_dmig_matrices(path: str | Path, names: Mapping[str, str], where: str = ""
                       ) -> dict[str, tuple[sp.csr_matrix, np.ndarray, np.ndarray]]:
    """DMIG matrices ``names[k]`` of a bulk-data file: ``{k: (A, row_labels, col_labels)}``.

    ``A`` is (nr, nc) CSR (symmetric forms, IFO = 6, completed from the one triangle they
    list: a term given in both triangles is refused), labels are (nr, 2) and (nc, 2) int64
    (grid, component). A file without ``BEGIN BULK`` is read as bulk data only.

    Examples
    --------
    >>> import tempfile, os
    >>> p = os.path.join(tempfile.mkdtemp(), "k.bdf")
    >>> _ = open(p, "w").write("DMIG,KAAX,0,6,1,1,0\\nDMIG,KAAX,7,3,,7,3,5.0\\n")
    >>> a, rows, cols = read_dmig_matrices(p, {"stiffness": "KAAX"})["stiffness"]
    >>> a.toarray().tolist(), rows.tolist()
    ([[5.0]], [[7, 3]])
    """
    path = Path(path)
    if not path.is_file():
        raise InputError("bulk-data file not found", file=path, key=join(where, "file"))
    try:
        from pyNastran.bdf.bdf import read_bdf
    except ImportError:
        raise InputError("reading DMIG cards needs the optional package pyNastran "
                         "(pip install 'cmsgen[nastran]')", file=path,
                         key=join(where, "file")) from None
    from cmsgen.fe.io.bdf import bulk_deck

    raw = path.read_text(errors="replace")
    text, punch = bulk_deck(raw)
    # the file itself where pyNastran can read it (INCLUDEs resolve next to it); the bulk
    # data after BEGIN BULK when the deck has no executive and case control
    source = str(path) if text is raw else io.StringIO(text)
    try:
        with contextlib.redirect_stdout(io.StringIO()):
            model = read_bdf(source, punch=punch, xref=False, debug=None)
    except Exception as exc:  # pyNastran raises many kinds on a malformed deck
        raise InputError(f"not a readable bulk-data file (the reader failed with "
                         f"{type(exc).__name__})",
                         file=path, key=join(where, "file")) from None
    out = {}
    for spec_key, name in names.items():
        dmig = model.dmig[_lookup(model.dmig, name, "DMIG matrix", "the file", path,
                                  join(where, spec_key))]
        a, rows, cols = dmig.get_matrix(is_sparse=True, apply_symmetry=False)
        if np.iscomplexobj(a.data):
            raise InputError(f"DMIG matrix {name!r} is complex; a real matrix is needed",
                             file=path, key=join(where, spec_key))
        labels = [np.array([lab[i] for i in range(len(lab))], dtype=np.int64).reshape(-1, 2)
                  for lab in (rows, cols)]
        a = sp.coo_matrix(a, dtype=float)
        if int(dmig.matrix_form) == 6:
            a = _mirrored(a, labels[0], name, path, join(where, spec_key))
        out[spec_key] = (sp.csr_matrix(a), labels[0], labels[1])
    return out


def _mirrored(a: sp.coo_matrix, labels: np.ndarray, name: str, path: Path, key: str
              ) -> sp.csr_matrix:
    """A + (A − diag A)ᵀ of a symmetric DMIG (IFO = 6) listing each off-diagonal term once.

    A term given in both triangles, (i, j) and (j, i), would be summed twice into the matrix
    (pyNastran mirrors every entry): it is refused, naming the first pair by its labels.
    """
    off = (a.row != a.col) & (a.data != 0)      # an explicit zero is no term: summed, 0
    i, j = a.row[off].astype(np.int64), a.col[off].astype(np.int64)
    n = max(a.shape)
    both = np.isin(j * n + i, i * n + j)
    if both.any():
        k = int(np.argmax(both))
        (gi, ci), (gj, cj) = labels[i[k]], labels[j[k]]
        raise InputError(f"DMIG matrix {name!r} is symmetric (IFO = 6) but gives the term at "
                         f"row ({gi}, {ci}), column ({gj}, {cj}) and its mirror "
                         f"({int(both.sum()) // 2} such pair(s)); a symmetric DMIG lists each "
                         "off-diagonal term once (both would be summed): give one triangle, or "
                         "IFO = 1 (square)", file=path, key=key)
    mirror = sp.csr_matrix((a.data[off], (j, i)), shape=a.shape)
    return (a.tocsr() + mirror).tocsr()


def dmig_to_six(node_ids: np.ndarray, a: sp.spmatrix, rows: np.ndarray, cols: np.ndarray,
                file: str | Path, key: str | None = None) -> tuple[sp.csr_matrix, np.ndarray]:
    """A6 (6n, 6n) of a DMIG matrix A (nr, nc) with (grid, component) labels, and its DOFs.

    Returns A6 and the sorted layout indices (m,) that label a row or a column of A.

    Examples
    --------
    >>> a6, dofs = dmig_to_six(np.array([4, 7]), sp.csr_matrix([[5.0]]), np.array([[7, 3]]),
    ...                        np.array([[7, 3]]), "k.bdf")
    >>> a6.shape, a6[8, 8], dofs.tolist()
    ((12, 12), 5.0, [8])
    """
    ids = np.asarray(node_ids, dtype=np.int64)
    order = np.argsort(ids)
    index = []
    for lab in (rows, cols):
        pos = order[np.clip(np.searchsorted(ids, lab[:, 0], sorter=order), 0, ids.size - 1)]
        bad = (ids[pos] != lab[:, 0]) | (lab[:, 1] < 1) | (lab[:, 1] > 6)
        if bad.any():
            g, c = (int(v) for v in lab[bad][0])
            raise InputError(f"DMIG row/column ({g}, {c}) is not a DOF of the node table "
                             "(grid unknown or component not 1…6)", file=file, key=key)
        index.append(6 * pos + lab[:, 1] - 1)
    coo = sp.coo_matrix(a)
    n6 = 6 * ids.size
    a6 = sp.csr_matrix((coo.data, (index[0][coo.row], index[1][coo.col])), shape=(n6, n6))
    return a6, np.union1d(index[0], index[1])
