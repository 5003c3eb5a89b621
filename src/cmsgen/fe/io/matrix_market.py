"""Matrix Market files (``.mtx``) of imported stiffness and mass matrices.

Coordinate or array storage, field ``real`` or ``integer``, symmetry ``general`` or
``symmetric`` (the lower triangle is mirrored by the reader). Duplicate coordinate entries are
summed, as in FE assembly. Reading uses :func:`scipy.io.mmread`; its errors are reworded
into :class:`~cmsgen.errors.InputError` naming the file and, where SciPy gives it, the line.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import scipy.io as sio
import scipy.sparse as sp

from cmsgen.errors import InputError

__all__ = ["read_matrix_market", "write_matrix_market"]

_FIELDS = ("real", "integer", "double")


def read_matrix_market(path: str | Path, key: str | None = None) -> sp.csr_matrix:
    """A real matrix A (rows, cols) from a Matrix Market file, as CSR.

    Parameters
    ----------
    path : str or Path
        The ``.mtx`` file.
    key : str, optional
        Dotted key naming the file in the structure file, for error messages.

    Raises
    ------
    InputError
        Missing file, malformed content (with the line), complex or pattern fields.

    Examples
    --------
    >>> import tempfile, os
    >>> p = os.path.join(tempfile.mkdtemp(), "k.mtx")
    >>> _ = open(p, "w").write("%%MatrixMarket matrix coordinate real symmetric\\n"
    ...                        "2 2 2\\n1 1 2.0\\n2 1 -1.0\\n")
    >>> read_matrix_market(p).toarray().tolist()
    [[2.0, -1.0], [-1.0, 0.0]]
    """
    path = Path(path)
    if not path.is_file():
        raise InputError("matrix file not found", file=path, key=key)
    try:
        _, _, _, fmt, field, _ = sio.mminfo(str(path))
    except (ValueError, OSError, IndexError) as exc:
        raise InputError(f"not a Matrix Market file ({exc})", file=path, key=key) from None
    if field not in _FIELDS:
        raise InputError(f"Matrix Market field {field!r} not supported (need real or integer)",
                         file=path, key=key)
    try:
        a = sio.mmread(str(path))
    except (ValueError, OSError, IndexError, OverflowError) as exc:
        raise InputError(f"malformed Matrix Market file: {exc}", file=path, key=key) from None
    if fmt == "array":
        return sp.csr_matrix(np.asarray(a, dtype=float))
    return sp.csr_matrix(a, dtype=float)


def write_matrix_market(path: str | Path, matrix: sp.spmatrix | np.ndarray, *,
                        symmetric: bool = True, comment: str = "") -> None:
    """Write A to a coordinate Matrix Market file to round-off (17 significant digits).

    ``symmetric=True`` stores the lower triangle with symmetry ``symmetric`` (A must be
    symmetric); otherwise ``general`` storage of every nonzero.

    Examples
    --------
    >>> import tempfile, os
    >>> p = os.path.join(tempfile.mkdtemp(), "m.mtx")
    >>> a = sp.csr_matrix(np.array([[2.0, 1 / 3], [1 / 3, 1.0]]))
    >>> write_matrix_market(p, a)
    >>> bool((read_matrix_market(p) != a).nnz == 0)
    True
    """
    a = sp.coo_matrix(matrix, dtype=float)
    sio.mmwrite(str(path), a, comment=comment, field="real", precision=17,
                symmetry="symmetric" if symmetric else "general")
