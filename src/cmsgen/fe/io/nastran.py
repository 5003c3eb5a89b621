"""NASTRAN OUTPUT4 (``.op4``) matrices, read and written with pyNastran (optional).

An OP4 file holds named matrices (e.g. ``KAA``, ``MAA``); :func:`read_op4_matrices` returns the
requested ones as real CSR matrices A (rows, cols), dense or sparse storage alike. The matrices
must already be in the contract's DOF order (6 DOFs per node, ux … rz, node table order).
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

__all__ = ["read_op4_matrices", "write_op4_matrices"]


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
        raise InputError(f"not a readable OP4 file ({type(exc).__name__}: {exc})",
                         file=path, key=join(where, "file")) from None
    out: dict[str, sp.csr_matrix] = {}
    for spec_key, name in names.items():
        if name not in found:
            have = ", ".join(sorted(found)) or "none"
            raise InputError(f"no matrix {name!r} in the OP4 file (it holds: {have})",
                             file=path, key=join(where, spec_key))
        data = found[name].data
        if np.iscomplexobj(data.data if sp.issparse(data) else data):
            raise InputError(f"matrix {name!r} is complex; a real matrix is needed",
                             file=path, key=join(where, spec_key))
        out[spec_key] = sp.csr_matrix(data, dtype=float)
    return out


def write_op4_matrices(path: str | Path, matrices: Mapping[str, Any], *,
                       binary: bool = False) -> None:
    """Write named real matrices to an OP4 file (symmetric form 6 where A = Aᵀ, else 2).

    Sparse matrices are written in sparse ASCII form. pyNastran's binary writer is only
    used on request (``binary=True``).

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
        writer.write_op4(str(path), table, is_binary=binary)
