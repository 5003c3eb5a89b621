"""Matrix Market files (``.mtx``) of imported stiffness and mass matrices.

Coordinate or array storage, field ``real`` or ``integer``, symmetry ``general``, ``symmetric``
(one triangle, the lower as the standard has it or the upper, mirrored by the reader; entries
in both are refused, as they would be summed) or ``skew-symmetric`` (the strict lower triangle,
mirrored with its sign changed). Duplicate coordinate entries are summed, as in FE assembly.
Explicit zeros are entries of no triangle: a zero above the diagonal of a file that stores the
lower one is harmless (summed twice, it stays 0) and accepted. The header is read with
:func:`scipy.io.mminfo`, the entries with :func:`numpy.loadtxt` (vectorised and strict: a
malformed number such as ``1.0e`` or ``2.4x`` is refused with its line; :func:`scipy.io.mmread`
reads ``1.0e`` as 1.0 and crashes on a file ending in ``2.4e``). Every fault is an
:class:`~cmsgen.errors.InputError` naming the file and, for an entry, its line (never the
file's content). The header's size is checked against the available memory
(:func:`cmsgen.memory.check_memory`) before the entries are read.
"""

from __future__ import annotations

import re
import warnings
from pathlib import Path

import numpy as np
import scipy.io as sio
import scipy.sparse as sp

from cmsgen.errors import InputError
from cmsgen.memory import check_memory, dense_bytes, sparse_bytes

__all__ = ["matrix_market_precision", "read_matrix_market", "write_matrix_market"]

_FIELDS = ("real", "integer", "double")
_SYMMETRIES = ("general", "symmetric", "skew-symmetric", "hermitian")
_ROW = re.compile(r"\brow (\d+)")
_LINE = re.compile(r"line\s*(\d+)", re.IGNORECASE)


def _header_fault(exc: Exception) -> str:
    """A description of a header the reader refused, without the file's content."""
    m = _LINE.search(str(exc))
    return f"line {m.group(1)}: unreadable header" if m else "unreadable header"


def _header_lines(path: Path) -> int:
    """The number of lines up to and including the size line (banner, comments, blanks)."""
    with path.open("rb") as f:
        for n, line in enumerate(f, 1):
            if n > 1 and line.strip() and not line.lstrip().startswith(b"%"):
                return n
    return n


def _line(path: Path, skip: int, row: int) -> int:
    """The file line (1-based) of data row ``row`` (0-based) after ``skip`` header lines,
    counting blank and comment lines as :func:`numpy.loadtxt` skips them (error path only)."""
    n = skip
    with path.open("rb") as f:
        for n, line in enumerate(f, 1):
            if n > skip and line.split(b"%", 1)[0].strip():
                if row == 0:
                    return n
                row -= 1
    return n + 1


def _entries(path: Path, skip: int, count: int, width: int, key: str | None) -> np.ndarray:
    """The (count, width) numbers of the data lines; malformed or missing ones raise."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")        # "input contained no data"
        try:
            data = np.loadtxt(path, dtype=float, comments="%", skiprows=skip,
                              max_rows=count + 1, ndmin=2, encoding="latin1")
        except ValueError as exc:   # numpy names the data row (0-based, 1-based if "columns")
            m = _ROW.search(str(exc))
            fields = "columns" in str(exc)
            what = "wrong number of fields" if fields else "malformed number"
            where = f"line {_line(path, skip, int(m.group(1)) - fields)}: " if m else ""
            raise InputError(f"malformed Matrix Market file: {where}{what} (expected "
                             f"{width} per entry)", file=path, key=key) from None
    if data.size and data.shape[1] != width:
        raise InputError(f"malformed Matrix Market file: line {_line(path, skip, 0)}: "
                         f"{data.shape[1]} fields, expected {width} per entry",
                         file=path, key=key)
    if data.shape[0] > count:
        raise InputError(f"malformed Matrix Market file: line {_line(path, skip, count)}: "
                         f"more entries than the {count} the header announces",
                         file=path, key=key)
    if data.shape[0] < count:
        raise InputError(f"malformed Matrix Market file: truncated: {data.shape[0]} entries "
                         f"of the {count} the header announces", file=path, key=key)
    return data.reshape(count, width)


def _refuse_first(bad: np.ndarray, what: str, path: Path, skip: int, key: str | None) -> None:
    if bad.any():
        k = int(np.argmax(bad))
        raise InputError(f"malformed Matrix Market file: line {_line(path, skip, k)}: {what}",
                         file=path, key=key)


def _coordinate(data: np.ndarray, shape: tuple[int, int], symmetry: str, path: Path,
                skip: int, key: str | None) -> sp.csr_matrix:
    """CSR of the (count, 3) entries ``i j a`` (1-based), mirrored by ``symmetry``."""
    ij = data[:, :2]
    _refuse_first((ij != np.floor(ij)).any(axis=1), "row or column index is not an integer",
                  path, skip, key)
    _refuse_first((ij < 1).any(axis=1) | (ij[:, 0] > shape[0]) | (ij[:, 1] > shape[1]),
                  f"row or column index out of bounds (the matrix is {shape[0]} × "
                  f"{shape[1]})", path, skip, key)
    i, j = ij[:, 0].astype(np.int64) - 1, ij[:, 1].astype(np.int64) - 1
    v = data[:, 2]
    if symmetry != "general":
        strict = symmetry == "skew-symmetric"
        # an explicit zero is no term of either triangle (summed twice, it stays 0)
        above = ((i <= j) if strict else (i < j)) & (v != 0)
        if not strict and above.any() and not ((i > j) & (v != 0)).any():
            i, j = j, i                # the upper triangle only: as unambiguous as the lower
            above = np.zeros_like(above)
        if above.any():
            k = int(np.argmax(above))
            where = f"line {_line(path, skip, k)}: entry ({i[k] + 1}, {j[k] + 1})"
            raise InputError(
                f"{where} on or above the diagonal in skew-symmetric storage" if strict else
                f"{where} above the diagonal in symmetric storage that also holds entries "
                "below it (one triangle is stored: both would be summed; store one or use "
                "'general')", file=path, key=key)
        off = i != j
        sign = -1.0 if strict else 1.0
        i, j, v = (np.concatenate([i, j[off]]), np.concatenate([j, i[off]]),
                   np.concatenate([v, sign * v[off]]))
    return sp.csr_matrix((v, (i, j)), shape=shape, dtype=float)


def _array(values: np.ndarray, shape: tuple[int, int], symmetry: str) -> sp.csr_matrix:
    """CSR of column-major ``values``: all of them, or the (strict) lower triangle."""
    if symmetry == "general":
        return sp.csr_matrix(values.reshape(shape, order="F"))
    strict = symmetry == "skew-symmetric"
    cols, rows = np.triu_indices(shape[0], 1 if strict else 0)  # column-major lower triangle
    low = np.zeros(shape)
    low[rows, cols] = values
    return sp.csr_matrix(low - low.T if strict else low + np.tril(low, -1).T)


def _count(fmt: str, rows: int, cols: int, entries: int, symmetry: str) -> int:
    """The number of stored values: the header's for coordinates, else those of the form."""
    if fmt != "array":
        return entries
    if symmetry == "general":
        return rows * cols
    return rows * (rows - 1) // 2 if symmetry == "skew-symmetric" else rows * (rows + 1) // 2


def read_matrix_market(path: str | Path, key: str | None = None) -> sp.csr_matrix:
    """A real matrix A (rows, cols) from a Matrix Market file, as CSR.

    Parameters
    ----------
    path : str or Path
        The ``.mtx`` file.
    key : str, optional
        Dotted key naming the file in the structure file, for error messages.

    Returns
    -------
    scipy.sparse.csr_matrix
        A (rows, cols), symmetric storage mirrored, duplicate entries summed.

    Raises
    ------
    InputError
        Missing file or a directory, malformed content (with the line), complex or pattern
        fields, an entry above the diagonal in symmetric storage.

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
    if path.is_dir():
        raise InputError("is a directory, not a file", file=path, key=key)
    if not path.is_file():
        raise InputError("matrix file not found", file=path, key=key)
    try:
        rows, cols, entries, fmt, field, symmetry = sio.mminfo(str(path))
    except Exception as exc:
        raise InputError(f"not a Matrix Market file ({_header_fault(exc)}; expected a first "
                         "line '%%MatrixMarket matrix coordinate real symmetric|general')",
                         file=path, key=key) from None
    if field not in _FIELDS:
        raise InputError(f"Matrix Market field {str(field)[:20]!r} not supported (need real "
                         "or integer)", file=path, key=key)
    if symmetry not in _SYMMETRIES or (symmetry != "general" and rows != cols):
        raise InputError(f"Matrix Market symmetry {str(symmetry)[:20]!r} not supported for a "
                         f"{rows} × {cols} matrix", file=path, key=key)
    if min(rows, cols) < 0 or entries < 0:
        raise InputError(f"negative size in the header ({rows} × {cols}, {entries} entries)",
                         file=path, key=key)
    stored = entries * (2 if symmetry != "general" else 1)
    need = dense_bytes(rows, cols) if fmt == "array" else sparse_bytes(max(rows, cols), stored)
    check_memory(need, f"the {rows:.3g} × {cols:.3g} matrix of {entries:.3g} entries the header "
                 "announces", file=path, key=key)
    symmetry = "symmetric" if symmetry == "hermitian" else symmetry   # real: the same
    skip = _header_lines(path)
    count = _count(fmt, rows, cols, entries, symmetry)
    data = _entries(path, skip, count, 1 if fmt == "array" else 3, key)
    if field == "integer":
        v = data[:, -1]
        _refuse_first(np.isfinite(v) & (v != np.round(v)), "not an integer in an 'integer' "
                      "field", path, skip, key)
    if fmt == "array":
        return _array(data[:, 0], (rows, cols), symmetry)
    return _coordinate(data, (rows, cols), symmetry, path, skip, key)


def matrix_market_precision(path: str | Path) -> float:
    """u, the relative rounding of the values a Matrix Market file (read by
    :func:`read_matrix_market`) writes: from their longest mantissa
    (:func:`cmsgen.fe.io.digits.written_precision`), not from the values.

    Examples
    --------
    >>> import tempfile, os
    >>> p = os.path.join(tempfile.mkdtemp(), "k.mtx")
    >>> write_matrix_market(p, sp.identity(2) * 2.1e8)     # round values, 17 digits
    >>> matrix_market_precision(p) == 2.0 ** -53
    True
    """
    from cmsgen.fe.io.digits import written_precision

    fmt = sio.mminfo(str(path))[3]
    return written_precision(path, _header_lines(Path(path)), 1 if fmt == "array" else 3)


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
