"""Imported finite-element components: the ``fe`` table naming matrix files.

Three forms of the ``fe`` table of a component are read by :func:`load_imported`
(paths are relative to the structure file):

``{stiffness = "K.mtx", mass = "M.mtx", nodes = "nodes.csv"}``
    Matrix Market K and M (6n, 6n) and a node CSV ``id,x,y,z`` of n rows (the contract form).
    With ``dofs_per_node = 3`` (a solid) K and M are (3n, 3n), row k of the CSV owning rows
    3k … 3k+2 (ux, uy, uz); the rotations are absent. A ``.cdb`` archive given as K or M is
    refused with the fix (export the ``.full``).
``{format = "ansys", file = "model.full", nodes = "nodes.csv"}``
    An ANSYS ``.full`` file. Instead of ``nodes`` the coordinates may come from the result
    file of the same model, ``result = "model.rst"`` (``nodes`` wins if both are given); the
    nodal rotations of a ``result`` file (THXY, THYZ, THZX) turn the DOFs of rotated nodes
    from their nodal coordinate systems to the global frame.
    Node k of the table owns rows 6k … 6k+5; DOFs the ``.full`` lacks (e.g. rotations of solid
    elements) are marked absent. DOFs constrained in ANSYS are marked absent too (held at
    zero: the component is then grounded there), or refused with ``constrained = "error"``.
``{format = "op4", file = "model.op4", stiffness = "KAA", mass = "MAA", nodes = "nodes.csv"}``
    Two matrices of a NASTRAN OUTPUT4 file (defaults ``KAA``, ``MAA``), already in the DOF order
    of the node table (6 per node, ux … rz). With ``bdf = "model.bdf"`` in place of ``nodes``
    the rows are the a-set of that bulk data (:mod:`cmsgen.fe.io.bdf`): its grids, in their CD
    frames (``frames = "cp"``: their CP frames) rotated to the basic frame, and its SPOINTs as
    modal coordinates (a reduced component, ``modes.set = "given"``).
``{format = "dmig", file = "model.bdf", stiffness = "KAAX", mass = "MAAX", nodes = "nodes.csv"}``
    Two DMIG matrices of a NASTRAN bulk-data file (defaults ``KAAX``, ``MAAX``); their (grid,
    component) labels place them, DOFs neither matrix names are absent. Without ``nodes`` the
    GRIDs (CD frames) come from ``bdf`` or the DMIG file itself, and SPOINT labels are modal
    coordinates.
``{stiffness, mass, nodes, boundary = [ids]}``
    A reduced component in Matrix Market: rows 6j … 6j+5 the DOFs of node ``boundary[j]``, the
    rest modal coordinates (:mod:`cmsgen.modes.given`).

Every form takes ``units``, the file's consistent unit system: ``"SI"`` (default),
``"lbf-in"``, ``"N-mm"`` or ``{ length = L, force = F }`` (metres and newtons per file unit,
time in seconds); K, M and the coordinates are converted to SI on import
(:mod:`cmsgen.fe.io.units`).

Every matrix is checked: square, 6 × (node rows), finite, symmetric to a relative 1e-8 of its
largest entry (a matrix stored as one triangle, as ANSYS writes it, is completed first), and M
without a negative diagonal entry, not zero and positive semi-definite
(:mod:`cmsgen.fe.io.mass_checks`). It is then symmetrised exactly, ``(A + Aᵀ)/2``. Every
fault raises :class:`~cmsgen.errors.InputError` naming the file and the dotted key.

Paths may lead outside the structure file's folder (``nodes = "../common/nodes.csv"``: shared
matrices are common practice). Whatever the file, messages describe a fault by its line and
kind and never quote the file's content.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import scipy.sparse as sp

from cmsgen.errors import InputError
from cmsgen.fe.io.matrix_checks import SYMMETRY_TOL, checked_matrix, complete_triangle, solid_to_six
from cmsgen.fe.io.matrix_market import read_matrix_market, write_matrix_market
from cmsgen.fe.io.nodes import read_nodes, write_nodes
from cmsgen.fe.model import DOF_NAMES, FEModel
from cmsgen.spec import check_keys, get_int, get_str, join

__all__ = [
    "DMIG_KEYS",
    "FORMAT_KEYS",
    "FRAMES",
    "MTX_KEYS",
    "OP4_KEYS",
    "SYMMETRY_TOL",
    "checked_matrix",
    "complete_triangle",
    "load_imported",
    "read_matrix_market",
    "read_nodes",
    "solid_to_six",
    "write_matrix_market",
    "write_nodes",
]

#: Keys of the ``fe`` table of each import ``format`` (``"mtx"``, the default: Matrix Market).
FORMAT_KEYS: dict[str, tuple[str, ...]] = {
    "mtx": ("format", "stiffness", "mass", "nodes", "boundary", "dofs_per_node",
            "units"),
    "ansys": ("format", "file", "nodes", "result", "constrained", "units"),
    "op4": ("format", "file", "stiffness", "mass", "nodes", "bdf", "frames", "units"),
    "dmig": ("format", "file", "stiffness", "mass", "nodes", "bdf", "frames", "units"),
}


def _path(spec: Mapping[str, Any], key: str, base_dir: Path, where: str) -> Path:
    name = get_str(spec, key, where)
    if not name.strip():
        raise InputError("expected a file name, got an empty string", key=join(where, key))
    path = base_dir / name
    try:
        is_dir, is_file = path.is_dir(), path.is_file()
    except OSError as exc:          # e.g. a name too long for the file system
        raise InputError(f"cannot read: {exc.strerror or exc}", file=_shown(path),
                         key=join(where, key)) from None
    if is_dir:
        raise InputError("is a directory, not a file", file=path, key=join(where, key))
    if not is_file:
        raise InputError("file not found", file=path, key=join(where, key))
    return path


def _shown(path: Path) -> str:
    """``path`` for a message, a name of more than 60 characters cut in its middle."""
    text = str(path)
    return text if len(text) <= 60 else f"{text[:28]}…{text[-28:]}"


#: Keys of the ``fe`` table of each imported format (the entries of :data:`FORMAT_KEYS`).
MTX_KEYS = FORMAT_KEYS["mtx"]
OP4_KEYS = FORMAT_KEYS["op4"]
DMIG_KEYS = FORMAT_KEYS["dmig"]
#: ``frames``: the grids' displacement frames are their CD frames (Nastran's rule, default)
#: or, for matrices written in the position frames, their CP frames.
FRAMES = ("cd", "cp")


def _boundary_ids(spec: Mapping[str, Any], where: str) -> list[int]:
    value = spec["boundary"]
    if not isinstance(value, list | tuple) or not value or not all(
            isinstance(v, int) and not isinstance(v, bool) for v in value):
        raise InputError("expected a non-empty list of node ids", key=join(where, "boundary"))
    if len(set(value)) != len(value):
        raise InputError("a node is listed twice", key=join(where, "boundary"))
    return [int(v) for v in value]


def _stored_precision(path: Path, k: sp.spmatrix) -> float:
    """u of a Matrix Market K: the digits its text writes, or single precision if its values
    are all float32 (:mod:`cmsgen.fe.io.digits`; never the values' decimal roundness)."""
    from cmsgen.fe.io.matrix_market import matrix_market_precision
    from cmsgen.fe.zero_energy import binary_precision

    return max(matrix_market_precision(path), binary_precision(sp.csr_matrix(k).data))


def _load_mtx(spec: Mapping[str, Any], base_dir: Path, where: str) -> FEModel:
    from cmsgen.fe.io.ansys import refuse_archive

    check_keys(spec, MTX_KEYS, where, required=("stiffness", "mass", "nodes"))
    per_node = get_int(spec, "dofs_per_node", where, 6)
    if per_node not in (3, 6):
        raise InputError(f"must be 6 (ux … rz) or 3 (ux uy uz: a solid), got {per_node}",
                         key=join(where, "dofs_per_node"))
    paths = {k: _path(spec, k, base_dir, where) for k in ("nodes", "stiffness", "mass")}
    for k in ("stiffness", "mass"):
        refuse_archive(paths[k], join(where, k))
    ids, xyz = read_nodes(paths["nodes"], join(where, "nodes"))
    if "boundary" in spec:           # reduced: rows 6j … 6j+5 = boundary[j], then modal
        from cmsgen.modes.given import reduced_fe

        if per_node != 6:
            raise InputError("a reduced component's boundary nodes carry 6 DOFs (rows 6j … "
                             "6j+5); dofs_per_node = 3 does not apply",
                             key=join(where, "dofs_per_node"))

        bids = _boundary_ids(spec, where)
        unknown = sorted(set(bids) - {int(v) for v in ids})
        if unknown:
            raise InputError(f"boundary node {unknown[0]} is not in the node table",
                             file=paths["nodes"], key=join(where, "boundary"))
        index = {int(v): i for i, v in enumerate(ids)}
        bxyz = xyz[[index[b] for b in bids]]
        mats = {}
        for k, name in (("stiffness", "K"), ("mass", "M")):
            raw = read_matrix_market(paths[k], join(where, k))
            mats[k] = checked_matrix(raw, name, None, paths[k], join(where, k))
            if k == "stiffness":
                u = _stored_precision(paths[k], raw)
            if mats[k].shape[0] < 6 * len(bids):
                raise InputError(f"{name} is {mats[k].shape[0]} × {mats[k].shape[0]}: fewer "
                                 f"rows than the 6 × {len(bids)} boundary DOFs",
                                 file=paths[k], key=join(where, k))
        if mats["stiffness"].shape != mats["mass"].shape:
            raise InputError(f"K is {mats['stiffness'].shape} but M {mats['mass'].shape}",
                             file=paths["mass"], key=join(where, "mass"))
        return reduced_fe(mats["stiffness"], mats["mass"], bids, bxyz,
                          modal_ids=range(max(int(ids.max()), max(bids)) + 1, 2**62),
                          source=f"{paths['stiffness']}, {paths['mass']}", precision=u)
    mats = {}
    for k, name in (("stiffness", "K"), ("mass", "M")):
        raw = read_matrix_market(paths[k], join(where, k))
        if per_node == 3:
            mats[k] = solid_to_six(raw, ids.size, name, paths[k], join(where, k))
        else:
            mats[k] = checked_matrix(raw, name, 6 * ids.size, paths[k], join(where, k), ids)
        if k == "stiffness":
            u = _stored_precision(paths[k], raw)
    absent = None if per_node == 6 else np.tile(np.repeat([False, True], 3), ids.size)
    return FEModel(mats["stiffness"], mats["mass"], ids, xyz,
                   source=f"{paths['stiffness']}, {paths['mass']}", absent=absent, precision=u)


def _load_ansys(spec: Mapping[str, Any], base_dir: Path, where: str) -> FEModel:
    from cmsgen.fe.io.ansys import read_ansys_full, read_ansys_nodes, scatter_dofs

    check_keys(spec, FORMAT_KEYS["ansys"], where, required=("file",))
    full = _path(spec, "file", base_dir, where)
    policy = get_str(spec, "constrained", where, "fix", choices=("fix", "error"))
    if "nodes" in spec:
        ids, xyz = read_nodes(_path(spec, "nodes", base_dir, where), join(where, "nodes"))
    elif "result" in spec:
        ids, xyz = read_ansys_nodes(_path(spec, "result", base_dir, where), join(where, "result"))
    else:
        raise InputError("give the node coordinates: 'nodes' (CSV id,x,y,z) or 'result' "
                         "(the ANSYS .rst of the same model)", key=join(where, "nodes"))
    data = read_ansys_full(full, join(where, "file"))
    if policy == "error" and data.constrained.any():
        c = int(np.flatnonzero(data.constrained)[0])
        raise InputError(f"{int(data.constrained.sum())} DOF(s) are constrained in the .full "
                         f"file (first: node {int(data.nodes[c])}:{DOF_NAMES[data.dofs[c]]}); "
                         "export the free model or set constrained = \"fix\"",
                         file=full, key=join(where, "constrained"))
    k, m, absent = scatter_dofs(ids, data, full, join(where, "file"))
    key = join(where, "file")
    rst = _path(spec, "result", base_dir, where) if "result" in spec else None
    if rst is not None and rst.suffix.lower() != ".cdb":
        # nodal coordinate systems (rotated nodes) to global; a .cdb with rotated nodes is
        # refused where its coordinates are read
        from cmsgen.fe.io.ansys import nodal_frames, read_ansys_node_angles
        from cmsgen.fe.io.bdf import cd_transform

        r_ids, _ = read_ansys_nodes(rst, join(where, "result"))
        angles = read_ansys_node_angles(rst, join(where, "result"))
        pos = np.searchsorted(r_ids, ids)
        pos = np.clip(pos, 0, r_ids.size - 1)
        have = r_ids[pos] == ids
        table = np.where(have[:, None], angles[pos], 0.0)
        if np.any(table):
            t = cd_transform(nodal_frames(table))
            k, m = (t @ k @ t.T).tocsr(), (t @ m @ t.T).tocsr()
    k = checked_matrix(k, "K", 6 * ids.size, full, key, ids)
    m = checked_matrix(m, "M", 6 * ids.size, full, key, ids)
    return FEModel(k, m, ids, xyz, source=str(full), absent=absent)


def load_imported(spec: Mapping[str, Any], base_dir: str | Path, where: str) -> FEModel:
    """The :class:`FEModel` (K, M (6n, 6n), n nodes) of an ``fe`` table naming files.

    Parameters
    ----------
    spec : mapping
        The ``fe`` table (see the module docstring for its three forms).
    base_dir : str or Path
        Directory of the structure file; relative paths are resolved against it.
    where : str
        Dotted key of the table, e.g. ``"component.platform.fe"``, for messages.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> import scipy.sparse as sp
    >>> d = pathlib.Path(tempfile.mkdtemp())
    >>> write_nodes(d / "n.csv", np.array([5]), np.zeros((1, 3)))
    >>> write_matrix_market(d / "K.mtx", sp.identity(6))
    >>> write_matrix_market(d / "M.mtx", sp.identity(6))
    >>> fe = load_imported({"stiffness": "K.mtx", "mass": "M.mtx", "nodes": "n.csv"}, d, "c.fe")
    >>> fe.n_dof, fe.node_ids.tolist()
    (6, [5])
    >>> load_imported({"stiffness": "K.mtx", "mass": "X.mtx", "nodes": "n.csv"},
    ...               d, "c.fe")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: ...X.mtx: c.fe.mass: file not found
    """
    from cmsgen.fe.io.units import convert, parse_units

    base = Path(base_dir)
    fmt = get_str(spec, "format", where, "mtx", choices=tuple(FORMAT_KEYS))
    length, force = parse_units(spec, where)
    if fmt == "ansys":
        fe = _load_ansys(spec, base, where)
    elif fmt in ("op4", "dmig"):
        from cmsgen.fe.io.nastran_fe import load_dmig, load_op4

        fe = (load_op4 if fmt == "op4" else load_dmig)(spec, base, where)
    else:
        fe = _load_mtx(spec, base, where)
    if fmt != "mtx":       # a binary .full is double; OP4 and DMIG: judged from the values
        from cmsgen.fe.zero_energy import binary_precision, data_precision

        guess = binary_precision if fmt == "ansys" else data_precision
        fe = dataclasses.replace(fe, precision=guess(fe.stiffness.data))
    return convert(fe, length, force)
