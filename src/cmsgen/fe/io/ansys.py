"""ANSYS ``.full`` stiffness/mass files and ``.rst`` node coordinates (ansys-mapdl-reader).

A ``.full`` file holds K and M over its equations, equation e being DOF ``dofs[e]`` of node
``nodes[e]``; ANSYS stores the upper triangle only and removes the rows and columns of
constrained DOFs. :func:`scatter_dofs` maps the equations onto the 6-DOF-per-node layout of a
node table: with ``p(e) = 6 k(nodes[e]) + dofs[e]`` (k the table row),

    K6[p(e), p(f)] = K[e, f]        (6n, 6n)

and every DOF that is not an unconstrained equation is marked absent (zero row and column).
ANSYS DOF labels 1…6 (UX, UY, UZ, ROTX, ROTY, ROTZ) map to ux…rz; other labels (pressure,
temperature, …) are refused. ansys-mapdl-reader is an optional dependency.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import scipy.sparse as sp

from cmsgen.errors import InputError
from cmsgen.fe.io.ansys_records import refuse_truncated
from cmsgen.fe.io.matrix_checks import complete_triangle

__all__ = ["AnsysFull", "nodal_frames", "read_ansys_archive_nodes", "read_ansys_full",
           "read_ansys_node_angles", "read_ansys_nodes", "refuse_archive", "scatter_dofs"]

_ANSYS_DOF_LABELS = {1: "UX", 2: "UY", 3: "UZ", 4: "ROTX", 5: "ROTY", 6: "ROTZ"}


@dataclass(frozen=True, eq=False)
class AnsysFull:
    """K, M (neq, neq) of an ANSYS ``.full`` file over its equations.

    Attributes
    ----------
    nodes : ndarray of int64, shape (neq,)
        ANSYS node number of each equation.
    dofs : ndarray of int64, shape (neq,)
        cmsgen DOF index 0…5 (ux…rz) of each equation.
    stiffness, mass : csr_matrix, shape (neq, neq)
        As stored (one triangle or both; constrained rows and columns zero).
    constrained : ndarray of bool, shape (neq,)
        Equations constrained in ANSYS.
    """

    nodes: np.ndarray
    dofs: np.ndarray
    stiffness: sp.csr_matrix
    mass: sp.csr_matrix
    constrained: np.ndarray


def _reader(file: Path, key: str | None) -> Any:
    try:
        from ansys.mapdl.reader import read_binary
    except ImportError:
        raise InputError("reading ANSYS files needs the optional package ansys-mapdl-reader "
                         "(pip install 'cmsgen[ansys]')", file=file, key=key) from None
    try:
        return read_binary(str(file))
    except Exception as exc:  # the reader raises bare Exception / RuntimeError on bad files
        raise InputError(f"not a readable ANSYS binary file (the reader failed with "
                         f"{type(exc).__name__})", file=file, key=key) from None


def _dof_labels(obj: Any) -> np.ndarray:
    """ANSYS DOF labels (numdof,) of a FullFile, e.g. [1, 2, 3] for UX, UY, UZ."""
    try:
        from ansys.mapdl.reader.common import read_table

        with open(obj.filename, "rb") as fh:
            read_table(fh, skip=True)           # standard header
            read_table(fh, skip=True)           # full header
            return np.asarray(read_table(fh), dtype=np.int64)[: obj._header["numdof"]]
    except Exception:  # private layout changed: fall back on the usual structural sets
        return np.arange(1, int(obj._header["numdof"]) + 1, dtype=np.int64)


def read_ansys_full(path: str | Path, key: str | None = None) -> AnsysFull:
    """K, M and the equation → (node, DOF) map of an ANSYS ``.full`` file.

    Examples
    --------
    >>> from ansys.mapdl.reader import examples
    >>> full = read_ansys_full(examples.fullfile)
    >>> full.stiffness.shape, int(full.constrained.sum()), sorted(set(full.dofs.tolist()))
    ((963, 963), 63, [0, 1, 2])
    """
    path = Path(path)
    refuse_archive(path, key)
    obj = _reader(path, key)
    if hasattr(obj, "load_km"):
        refuse_truncated(path, key)          # the reader's C code aborts on a cut file
    if not hasattr(obj, "load_km"):
        raise InputError(f"not an ANSYS .full file (read as {type(obj).__name__})",
                         file=path, key=key)
    try:
        dof_ref, k, m = obj.load_km(sort=True)
        const = np.asarray(obj.const, dtype=np.int64).reshape(-1, 2)
    except (Exception, NotImplementedError) as exc:
        raise InputError(f"cannot read K and M from the .full file (the reader failed with "
                         f"{type(exc).__name__})",
                         file=path, key=key) from None
    dof_ref = np.asarray(dof_ref, dtype=np.int64)
    labels = _dof_labels(obj)
    ansys_dof = labels[dof_ref[:, 1]]
    bad = ~np.isin(ansys_dof, list(_ANSYS_DOF_LABELS))
    if bad.any():
        raise InputError(f"DOF label {int(ansys_dof[bad][0])} of node {int(dof_ref[bad][0, 0])} "
                         "is not a structural DOF (UX…ROTZ)", file=path, key=key)
    code = dof_ref[:, 0] * 64 + dof_ref[:, 1]
    constrained = np.isin(code, const[:, 0] * 64 + const[:, 1])
    return AnsysFull(dof_ref[:, 0], ansys_dof - 1, sp.csr_matrix(k, dtype=float),
                     sp.csr_matrix(m, dtype=float), constrained)


def read_ansys_nodes(path: str | Path, key: str | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Node numbers (n,) and coordinates (n, 3), sorted by number, of an ANSYS ``.rst`` file
    (or a ``.cdb`` archive, :func:`read_ansys_archive_nodes`).

    Examples
    --------
    >>> from ansys.mapdl.reader import examples
    >>> ids, xyz = read_ansys_nodes(examples.rstfile)
    >>> ids.size, xyz[1].tolist()
    (321, [1.0, 0.0, 0.0])
    """
    path = Path(path)
    if path.suffix.lower() == ".cdb":
        return read_ansys_archive_nodes(path, key)
    obj = _reader(path, key)
    mesh = getattr(obj, "mesh", None)
    if mesh is None or not hasattr(mesh, "nnum"):
        raise InputError(f"no node table in this file (read as {type(obj).__name__})",
                         file=path, key=key)
    ids = np.asarray(mesh.nnum, dtype=np.int64)
    xyz = np.asarray(mesh.nodes, dtype=float)[:, :3]
    order = np.argsort(ids)
    return ids[order], xyz[order]


def read_ansys_archive_nodes(path: str | Path, key: str | None = None
                             ) -> tuple[np.ndarray, np.ndarray]:
    """Node numbers (n,) and coordinates (n, 3), sorted, of an ANSYS ``.cdb`` mesh archive.

    Nodes with a nodal rotation (their DOFs in a rotated frame) are refused: the ``.full``
    matrices would then be in those frames.

    Examples
    --------
    >>> from ansys.mapdl.reader import examples
    >>> ids, xyz = read_ansys_archive_nodes(examples.hexarchivefile)
    >>> ids.size, xyz[1].tolist()
    (321, [1.0, 0.0, 0.0])
    """
    path = Path(path)
    try:
        from ansys.mapdl.reader import Archive
    except ImportError:
        raise InputError("reading ANSYS files needs the optional package ansys-mapdl-reader "
                         "(pip install 'cmsgen[ansys]')", file=path, key=key) from None
    try:
        arch = Archive(str(path), parse_vtk=False)
        ids = np.asarray(arch.nnum, dtype=np.int64)
        xyz = np.asarray(arch.nodes, dtype=float)[:, :3]
        angles = np.asarray(getattr(arch, "node_angles", np.zeros((ids.size, 3))), dtype=float)
    except Exception as exc:  # the archive reader raises bare exceptions on bad files
        raise InputError(f"not a readable ANSYS .cdb archive ({exc})", file=path,
                         key=key) from None
    if ids.size == 0:
        raise InputError("the archive holds no nodes", file=path, key=key)
    if angles.size and np.any(np.abs(angles) > 0):
        k = int(np.flatnonzero(np.any(np.abs(angles) > 0, axis=1))[0])
        raise InputError(f"node {int(ids[k])} has a nodal rotation {angles[k].tolist()} deg; "
                         "rotated nodal frames are not supported: remove them (NROTAT) "
                         "before exporting", file=path, key=key)
    order = np.argsort(ids)
    return ids[order], xyz[order]


def refuse_archive(path: Path, key: str | None) -> None:
    """An :class:`InputError` with the fix when a ``.cdb`` archive is given as matrices.

    Examples
    --------
    >>> refuse_archive(Path("beam.cdb"), "component.beam.fe.file")
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: beam.cdb: component.beam.fe.file: a .cdb is a mesh archive, not \
matrices: export the .full (and .rst for coordinates) and give fe = { format = "ansys", \
file = "model.full", result = "model.rst" } (a .cdb may be the 'result', for coordinates)
    """
    if path.suffix.lower() == ".cdb":
        raise InputError("a .cdb is a mesh archive, not matrices: export the .full (and .rst "
                         "for coordinates) and give fe = { format = \"ansys\", file = "
                         "\"model.full\", result = \"model.rst\" } (a .cdb may be the "
                         "'result', for coordinates)", file=path, key=key)


def scatter_dofs(node_ids: np.ndarray, full: AnsysFull, file: str | Path,
                 key: str | None = None) -> tuple[sp.csr_matrix, sp.csr_matrix, np.ndarray]:
    """K6, M6 (6n, 6n) and the absent mask (6n,) of ``full`` on the node table ``node_ids``.

    A matrix stored as one triangle is completed in equation order (before the scatter
    mixes the triangles). Constrained equations are absent (their rows and columns zeroed).

    Examples
    --------
    >>> full = AnsysFull(np.array([7, 7]), np.array([0, 2]), sp.csr_matrix(np.eye(2)),
    ...                  sp.csr_matrix(np.eye(2)), np.array([False, False]))
    >>> k6, m6, absent = scatter_dofs(np.array([3, 7]), full, "x.full")
    >>> np.flatnonzero(~absent).tolist(), k6[8, 8]
    ([6, 8], 1.0)
    """
    ids = np.asarray(node_ids, dtype=np.int64)
    order = np.argsort(ids)
    pos = np.clip(np.searchsorted(ids, full.nodes, sorter=order), 0, ids.size - 1)
    row = order[pos]
    missing = ids[row] != full.nodes
    if missing.any():
        raise InputError(f"node {int(full.nodes[missing][0])} of the .full file is not in the "
                         f"node table ({int(np.unique(full.nodes[missing]).size)} node(s) "
                         "missing)", file=file, key=key)
    p = 6 * row + full.dofs
    n6 = 6 * ids.size
    keep = sp.diags((~full.constrained).astype(float))
    scatter = sp.csr_matrix((np.ones(p.size), (p, np.arange(p.size))), shape=(n6, p.size))
    k6 = (scatter @ (keep @ complete_triangle(full.stiffness) @ keep) @ scatter.T).tocsr()
    m6 = (scatter @ (keep @ complete_triangle(full.mass) @ keep) @ scatter.T).tocsr()
    absent = np.ones(n6, dtype=bool)
    absent[p[~full.constrained]] = False
    return k6, m6, absent


def nodal_frames(angles: np.ndarray) -> np.ndarray:
    """Axes (columns, global frame) A (n, 3, 3) of ANSYS nodal coordinate systems.

    ``angles`` (n, 3) are the nodal rotations THXY, THYZ, THZX (degrees) of the node table
    (``mesh.node_angles`` of ansys-mapdl-reader), applied in that order about z, x, y as the
    reader's ``rotate_to_global`` does: a vector with nodal components v has global
    components A v, so ``K_global = T K_nodal Tᵀ`` with T = diag(A, A) per node.

    Examples
    --------
    >>> a = nodal_frames(np.array([[90.0, 0.0, 0.0]]))    # THXY = 90°: nodal x is global y
    >>> np.round(a[0] @ [1.0, 0.0, 0.0], 12).tolist()
    [0.0, 1.0, 0.0]
    """
    out = np.zeros((angles.shape[0], 3, 3))
    for n, (txy, tyz, tzx) in enumerate(np.radians(np.asarray(angles, dtype=float))):
        rz = np.array([[np.cos(txy), -np.sin(txy), 0], [np.sin(txy), np.cos(txy), 0],
                       [0, 0, 1]])
        rx = np.array([[1, 0, 0], [0, np.cos(tyz), -np.sin(tyz)],
                       [0, np.sin(tyz), np.cos(tyz)]])
        ry = np.array([[np.cos(tzx), 0, np.sin(tzx)], [0, 1, 0],
                       [-np.sin(tzx), 0, np.cos(tzx)]])
        out[n] = ry @ rx @ rz
    return out


def read_ansys_node_angles(path: str | Path, key: str | None = None) -> np.ndarray:
    """Nodal rotations (n, 3) THXY, THYZ, THZX in degrees, sorted by node number, of an ANSYS
    ``.rst`` file (zeros where a node has none).

    Examples
    --------
    >>> from ansys.mapdl.reader import examples
    >>> read_ansys_node_angles(examples.rstfile).shape
    (321, 3)
    """
    path = Path(path)
    mesh = getattr(_reader(path, key), "mesh", None)
    if mesh is None or not hasattr(mesh, "node_angles"):
        raise InputError("no node table in this file", file=path, key=key)
    order = np.argsort(np.asarray(mesh.nnum, dtype=np.int64))
    angles = np.asarray(mesh.node_angles, dtype=float)
    if angles.ndim != 2 or angles.shape[1] < 3:
        return np.zeros((order.size, 3))
    return angles[order, :3]
