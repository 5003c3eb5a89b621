"""The node table of an imported component: a CSV file with header ``id,x,y,z``.

Row ``k`` of the table (``k = 0, 1, …``, header excluded) is node ``k`` of the component:
it owns matrix rows and columns ``6k … 6k+5`` (ux, uy, uz, rx, ry, rz). Blank lines and
lines starting with ``#`` are ignored. The columns are found by their header names (case and
spaces aside): a table exported with more columns (``id,x,y,z,cp,cd,label``) or in another
order (``x,y,z,id``) is read by its ``id``, ``x``, ``y`` and ``z`` columns, the others are
ignored (not parsed). Parsing is vectorised (:func:`numpy.loadtxt`).
"""

from __future__ import annotations

import io
import re
from pathlib import Path

import numpy as np

from cmsgen.errors import InputError
from cmsgen.spec import MAX_LENGTH

__all__ = ["MAX_ID", "NODE_HEADER", "read_nodes", "write_nodes"]

#: Node ids must be below 2^53 in magnitude: the CSV is read as floating-point numbers,
#: which hold every integer exactly only up to 2^53.
MAX_ID = 2.0 ** 53

#: The required header of a node CSV file.
NODE_HEADER: tuple[str, ...] = ("id", "x", "y", "z")

_ROW = re.compile(r"row (\d+)")
_COLUMN = re.compile(r"column (\d+)")


def _data_lines(text: str) -> tuple[list[str], list[int]]:
    """Non-blank, non-comment lines after the header and their 1-based file line numbers."""
    lines = text.splitlines()
    keep = [i for i, line in enumerate(lines) if line.strip() and not line.lstrip().startswith("#")]
    return [lines[i] for i in keep], [i + 1 for i in keep]


def _columns(header: list[str], line: int, path: Path, key: str | None) -> tuple[int, ...]:
    """The positions of the ``id, x, y, z`` columns in ``header`` (each named once)."""
    names = [h.strip().lower() for h in header]
    for name in NODE_HEADER:
        count = names.count(name)
        if count != 1:
            fault = f"no column {name!r}" if count == 0 else f"column {name!r} named {count} times"
            if len(names) == 1 and any(c in header[0] for c in ";\t"):
                fault += " (the columns must be separated by commas)"
            raise InputError(f"line {line}: the header must be 'id,x,y,z' (those four columns, "
                             f"in any order, others ignored): {fault}", file=path, key=key)
    return tuple(names.index(name) for name in NODE_HEADER)


def _parse(rows: list[str], numbers: list[int], use: tuple[int, ...], path: Path,
           key: str | None) -> np.ndarray:
    """The (n, 4) float table (id, x, y, z) of columns ``use`` of the data rows, errors
    naming the file line."""
    try:
        return np.loadtxt(io.StringIO("\n".join(rows)), delimiter=",", dtype=float, ndmin=2,
                          usecols=use)
    except ValueError as exc:
        m, c = _ROW.search(str(exc)), _COLUMN.search(str(exc))
        where = f"line {numbers[int(m.group(1))]}: " if m and int(m.group(1)) < len(numbers) else ""
        j = int(c.group(1)) - 1 if c else -1          # numpy counts columns from 1
        col = f" in column {NODE_HEADER[use.index(j)]}" if j in use else ""
        raise InputError(f"{where}not a number{col} (expected id,x,y,z numbers)", file=path,
                         key=key) from None


def read_nodes(path: str | Path, key: str | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Node ids (n,) int64 and coordinates (n, 3) from a CSV file with header ``id,x,y,z``
    (or those four columns among others, in any order: module docstring).

    Parameters
    ----------
    path : str or Path
        The CSV file.
    key : str, optional
        Dotted key naming the file in the structure file, for error messages.

    Raises
    ------
    InputError
        Missing file, a header without one of id, x, y, z (or with one twice), a row
        without as many values as the header, a non-integer id or one of
        magnitude :data:`MAX_ID` or more, a non-finite
        coordinate, duplicate ids or no node at all; the message names the line.

    Examples
    --------
    >>> import tempfile, os
    >>> d = tempfile.mkdtemp(); p = os.path.join(d, "n.csv")
    >>> _ = open(p, "w").write("id,x,y,z\\n10,0,0,0\\n# a comment\\n20,1.5,0,0\\n")
    >>> ids, xyz = read_nodes(p)
    >>> ids.tolist(), xyz[1].tolist()
    ([10, 20], [1.5, 0.0, 0.0])
    """
    path = Path(path)
    if not path.is_file():
        raise InputError("node file not found", file=path, key=key)
    try:
        text = path.read_text(encoding="utf-8-sig")
    except OSError as exc:
        raise InputError(f"cannot read node file: {exc.strerror or type(exc).__name__}",
                         file=path, key=key) from None
    except UnicodeDecodeError as exc:
        raise InputError(f"not UTF-8 text (byte {exc.start}); a node file is a CSV id,x,y,z",
                         file=path, key=key) from None
    rows, numbers = _data_lines(text)
    if not rows:
        raise InputError("empty node file (expected header id,x,y,z)", file=path, key=key)
    header = rows[0].split(",")
    use = _columns(header, numbers[0], path, key)
    rows, numbers = rows[1:], numbers[1:]
    if not rows:
        raise InputError("the node file lists no node", file=path, key=key)
    width = np.array([r.count(",") for r in rows])
    bad = np.flatnonzero(width != len(header) - 1)
    if bad.size:
        what = "id,x,y,z" if len(header) == 4 else "(the header's columns)"
        raise InputError(f"line {numbers[bad[0]]}: expected {len(header)} comma-separated "
                         f"values {what}, got {width[bad[0]] + 1}", file=path, key=key)
    table = _parse(rows, numbers, use, path, key)
    ids_f, xyz = table[:, 0], table[:, 1:]
    integral = np.isfinite(ids_f) & (ids_f == np.round(ids_f))
    if not integral.all():
        k = int(np.flatnonzero(~integral)[0])
        raise InputError(f"line {numbers[k]}: the node id must be an integer", file=path,
                         key=key)
    huge = np.abs(ids_f) >= MAX_ID
    if huge.any():
        k = int(np.flatnonzero(huge)[0])
        raise InputError(f"line {numbers[k]}: the node id is above the largest allowed in "
                         f"magnitude, 2^53 − 1 = {int(MAX_ID) - 1} (ids are read as "
                         "floating-point numbers, exact up to it): renumber the nodes",
                         file=path, key=key)
    ids = ids_f.astype(np.int64)
    finite = np.isfinite(xyz).all(axis=1)
    if not finite.all():
        k = int(np.flatnonzero(~finite)[0])
        raise InputError(f"line {numbers[k]}: non-finite coordinate", file=path, key=key)
    huge = np.abs(xyz).max(axis=1) > MAX_LENGTH
    if huge.any():
        k = int(np.flatnonzero(huge)[0])
        raise InputError(f"line {numbers[k]}: a coordinate above {MAX_LENGTH:g} in magnitude: "
                         "not a plausible value (and products of it overflow)", file=path,
                         key=key)
    order = np.argsort(ids, kind="stable")
    dup = np.flatnonzero(np.diff(ids[order]) == 0)
    if dup.size:
        first, second = sorted((int(order[dup[0]]), int(order[dup[0] + 1])))
        raise InputError(f"duplicate node id {int(ids[first])} on lines {numbers[first]} and "
                         f"{numbers[second]}", file=path, key=key)
    return ids, xyz


def write_nodes(path: str | Path, node_ids: np.ndarray, coords: np.ndarray) -> None:
    """Write a node CSV file (header ``id,x,y,z``, coordinates to round-off, ``%.17g``).

    Examples
    --------
    >>> import tempfile, os
    >>> p = os.path.join(tempfile.mkdtemp(), "n.csv")
    >>> write_nodes(p, np.array([3, 4]), np.array([[0.1, 0, 0], [0, 0.2, 0]]))
    >>> read_nodes(p)[1][0, 0]
    0.1
    """
    ids = np.asarray(node_ids, dtype=np.int64).reshape(-1, 1)
    table = np.hstack([ids.astype(object), np.asarray(coords, dtype=float).astype(object)])
    np.savetxt(path, table, fmt=["%d", "%.17g", "%.17g", "%.17g"], delimiter=",",
               header=",".join(NODE_HEADER), comments="")
