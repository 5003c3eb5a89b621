"""The ``fe`` tables of Nastran matrices: OP4 (``format = "op4"``) and DMIG (``"dmig"``).

With a node CSV (``nodes``) the matrices are in node-table order (OP4: 6 rows per node; DMIG:
placed by their (grid, component) labels). With a bulk-data file instead (``bdf``; for DMIG
also the DMIG deck itself) the grids, their CD frames (``frames = "cp"``: CP frames) and the
SPOINTs come from it (:mod:`cmsgen.fe.io.bdf`), the OP4 rows being its a-set, and the model is
built by :func:`cmsgen.fe.io.reduced.labelled_model`: a plain FE model, or with SPOINTs a
reduced component (``modes.set = "given"``).
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import scipy.sparse as sp

from cmsgen.errors import InputError
from cmsgen.fe.io import DMIG_KEYS, FRAMES, OP4_KEYS, _path
from cmsgen.fe.io.bdf import BdfGeometry
from cmsgen.fe.io.matrix_checks import checked_matrix
from cmsgen.fe.io.nodes import read_nodes
from cmsgen.fe.model import FEModel
from cmsgen.spec import check_keys, get_str, join

__all__ = ["load_dmig", "load_op4"]


def _geometry(spec: Mapping[str, Any], base_dir: Path, where: str, key: str) -> BdfGeometry:
    from cmsgen.fe.io.bdf import read_bdf_geometry

    frames = get_str(spec, "frames", where, "cd", choices=FRAMES)
    geom = read_bdf_geometry(_path(spec, key, base_dir, where), join(where, key))
    return geom.in_cp_frames() if frames == "cp" else geom


def load_op4(spec: Mapping[str, Any], base_dir: Path, where: str) -> FEModel:
    """The FE model of an ``format = "op4"`` table (module docstring).

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from cmsgen.fe.io import write_nodes
    >>> from cmsgen.fe.io.nastran import write_op4_matrices
    >>> d = pathlib.Path(tempfile.mkdtemp())
    >>> write_nodes(d / "n.csv", np.array([5]), np.zeros((1, 3)))
    >>> write_op4_matrices(d / "a.op4", {"KAA": np.eye(6), "MAA": np.eye(6)})
    >>> load_op4({"file": "a.op4", "nodes": "n.csv"}, d, "c.fe").n_dof
    6
    """
    from cmsgen.fe.io.nastran import read_op4_matrices

    check_keys(spec, OP4_KEYS, where, required=("file",))
    if ("nodes" in spec) == ("bdf" in spec):
        raise InputError("give exactly one of nodes (CSV id,x,y,z; matrices in node order) "
                         "or bdf (the bulk data with the GRIDs, CD frames, ASET/QSET and "
                         "SPOINTs of the a-set)", key=join(where, "nodes"))
    op4 = _path(spec, "file", base_dir, where)
    names = {k: get_str(spec, k, where, d) for k, d in (("stiffness", "KAA"), ("mass", "MAA"))}
    raw = read_op4_matrices(op4, names, where)
    if "bdf" in spec:
        from cmsgen.fe.io.reduced import labelled_model, place_labelled

        geom = _geometry(spec, base_dir, where, "bdf")
        labels = geom.a_set_labels()
        grids, spoints = geom.a_grids, geom.q_spoints
        mats = {}
        for k, name in (("stiffness", "K"), ("mass", "M")):
            n_a = labels.shape[0]
            a = checked_matrix(raw[k], name, None, op4, join(where, k))
            if a.shape[0] != n_a:
                raise InputError(f"{names[k]} is {a.shape[0]} × {a.shape[0]} but the a-set of "
                                 f"the bdf has {n_a} DOFs ({grids.size} ASET grids × 6 + "
                                 f"{spoints.size} QSET SPOINTs)", file=op4, key=join(where, k))
            mats[k], present = place_labelled(a, labels, grids, spoints, op4, join(where, k))
        return labelled_model(mats["stiffness"], mats["mass"], present, geom, grids, spoints,
                              f"{op4}:{names['stiffness']}", op4, join(where, "file"))
    ids, xyz = read_nodes(_path(spec, "nodes", base_dir, where), join(where, "nodes"))
    k = checked_matrix(raw["stiffness"], "K", 6 * ids.size, op4, join(where, "stiffness"), ids)
    m = checked_matrix(raw["mass"], "M", 6 * ids.size, op4, join(where, "mass"), ids)
    return FEModel(k, m, ids, xyz, source=f"{op4}:{names['stiffness']}")


def load_dmig(spec: Mapping[str, Any], base_dir: Path, where: str) -> FEModel:
    """The FE model of a ``format = "dmig"`` table (module docstring).

    Examples
    --------
    >>> import tempfile, pathlib
    >>> d = pathlib.Path(tempfile.mkdtemp())
    >>> _ = (d / "k.bdf").write_text("GRID,7,,0.,0.,0.\\nDMIG,KAAX,0,6,1,1,0\\n"
    ...     "DMIG,KAAX,7,3,,7,3,5.0\\nDMIG,MAAX,0,6,1,1,0\\nDMIG,MAAX,7,3,,7,3,2.0\\n")
    >>> fe = load_dmig({"file": "k.bdf"}, d, "c.fe")
    >>> fe.node_ids.tolist(), fe.stiffness[2, 2], int(fe.absent.sum())
    ([7], 5.0, 5)
    """
    from cmsgen.fe.io.nastran import dmig_to_six, read_dmig_matrices

    check_keys(spec, DMIG_KEYS, where, required=("file",))
    if "nodes" in spec and "bdf" in spec:     # one geometry: the CSV has no CD frames
        raise InputError("give nodes (CSV id,x,y,z: DOFs in the component frame) or bdf "
                         "(the bulk data with the GRIDs, CD frames, ASET/QSET and SPOINTs), "
                         "not both", key=join(where, "nodes"))
    bdf = _path(spec, "file", base_dir, where)
    names = {k: get_str(spec, k, where, d) for k, d in (("stiffness", "KAAX"), ("mass", "MAAX"))}
    raw = read_dmig_matrices(bdf, names, where)
    if "nodes" not in spec:           # grids (CD frames) and SPOINTs from the bulk data
        from cmsgen.fe.io.reduced import labelled_model, place_labelled

        geom = _geometry(spec, base_dir, where, "bdf" if "bdf" in spec else "file")
        labels = np.vstack([np.vstack([r, c]) for r_c in (raw["stiffness"], raw["mass"])
                            for r, c in [r_c[1:]]])
        grids = np.unique(labels[labels[:, 1] > 0, 0])
        spoints = np.unique(labels[labels[:, 1] == 0, 0])
        mats, present = {}, []
        for k, name in (("stiffness", "K"), ("mass", "M")):
            a, rows, cols = raw[k]
            a_rows, got = place_labelled(sp.csr_matrix(a), rows, grids, spoints, bdf,
                                         join(where, k)) if np.array_equal(rows, cols) else \
                _place_rect(a, rows, cols, grids, spoints, bdf, join(where, k))
            mats[k] = checked_matrix(a_rows, name, None, bdf, join(where, k))
            present.append(got)
        return labelled_model(mats["stiffness"], mats["mass"], np.unique(np.concatenate(present)),
                              geom, grids, spoints, f"{bdf}:{names['stiffness']}", bdf,
                              join(where, "file"))
    ids, xyz = read_nodes(_path(spec, "nodes", base_dir, where), join(where, "nodes"))
    mats, present = {}, np.zeros(6 * ids.size, dtype=bool)
    for k, name in (("stiffness", "K"), ("mass", "M")):
        a6, dofs = dmig_to_six(ids, *raw[k], bdf, join(where, k))
        mats[k] = checked_matrix(a6, name, 6 * ids.size, bdf, join(where, k), ids)
        present[dofs] = True
    return FEModel(mats["stiffness"], mats["mass"], ids, xyz,
                   source=f"{bdf}:{names['stiffness']}", absent=~present)


def _place_rect(a: sp.spmatrix, rows: np.ndarray, cols: np.ndarray, grids: np.ndarray,
                spoints: np.ndarray, file: Path, key: str) -> tuple[sp.csr_matrix, np.ndarray]:
    """A DMIG with different row and column labels (one triangle), placed square."""
    from cmsgen.fe.io.reduced import place_labelled

    labels = np.unique(np.vstack([rows, cols]), axis=0)
    index = {tuple(v): i for i, v in enumerate(labels.tolist())}
    coo = sp.coo_matrix(a)
    r = np.array([index[tuple(v)] for v in rows.tolist()])[coo.row]
    c = np.array([index[tuple(v)] for v in cols.tolist()])[coo.col]
    sq = sp.csr_matrix((coo.data, (r, c)), shape=(labels.shape[0],) * 2)
    return place_labelled(sq, labels, grids, spoints, file, key)
