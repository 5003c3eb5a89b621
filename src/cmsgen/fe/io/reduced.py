"""FE models from labelled Nastran matrices: grids in their CD frames, SPOINT modal coordinates.

A matrix A (r, r) whose rows are labelled (id, component) — DMIG labels, or the a-set of a
BDF for an OP4 matrix (:meth:`~cmsgen.fe.io.bdf.BdfGeometry.a_set_labels`) — is placed on
the coordinates ``c = [u_b; q]``: the six DOFs of every grid, in grid-id order, then the
SPOINTs in id order. The grid DOFs are rotated from their CD frames to the basic frame, which
is the component frame (:func:`~cmsgen.fe.io.bdf.cd_transform`, ``K = T K_cd Tᵀ``). Without
SPOINTs the result is a plain :class:`~cmsgen.fe.model.FEModel` (DOFs no label names are
absent); with them, a :class:`~cmsgen.modes.given.ReducedFE` whose boundary nodes are the
grids (all six components needed) and whose modal coordinates are the SPOINTs.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import scipy.sparse as sp

from cmsgen.errors import InputError
from cmsgen.fe.io.bdf import BdfGeometry, cd_transform
from cmsgen.fe.model import FEModel
from cmsgen.modes.given import reduced_fe

__all__ = ["labelled_model", "place_labelled"]


def place_labelled(a: sp.spmatrix, labels: np.ndarray, grids: np.ndarray, spoints: np.ndarray,
                   file: str | Path, key: str) -> tuple[sp.csr_matrix, np.ndarray]:
    """A on c = [6 DOFs per grid; SPOINTs] (6g + s, 6g + s) and the rows it names.

    Examples
    --------
    >>> a = sp.csr_matrix(np.array([[2.0, 1.0], [1.0, 3.0]]))
    >>> c, rows = place_labelled(a, np.array([[9, 0], [4, 2]]), np.array([4]), np.array([9]),
    ...                          "k.pch", "fe")
    >>> c.shape, rows.tolist(), c[1, 6], c[6, 6]
    ((7, 7), [1, 6], 1.0, 2.0)
    """
    pos = np.full(labels.shape[0], -1, dtype=np.int64)
    if grids.size:
        gi = np.clip(np.searchsorted(grids, labels[:, 0]), 0, grids.size - 1)
        is_grid = (grids[gi] == labels[:, 0]) & (labels[:, 1] >= 1) & (labels[:, 1] <= 6)
        pos[is_grid] = 6 * gi[is_grid] + labels[is_grid, 1] - 1
    if spoints.size:
        si = np.clip(np.searchsorted(spoints, labels[:, 0]), 0, spoints.size - 1)
        is_sp = (spoints[si] == labels[:, 0]) & (labels[:, 1] == 0)
        pos[is_sp] = 6 * grids.size + si[is_sp]
    if np.any(pos < 0):
        g, c = (int(v) for v in labels[pos < 0][0])
        raise InputError(f"row/column ({g}, {c}) is neither a component 1…6 of a GRID nor an "
                         "SPOINT (component 0) of the bulk data", file=file, key=key)
    n = 6 * grids.size + spoints.size
    coo = sp.coo_matrix(a)
    return (sp.csr_matrix((coo.data, (pos[coo.row], pos[coo.col])), shape=(n, n)),
            np.unique(pos))


def labelled_model(k: sp.csr_matrix, m: sp.csr_matrix, present: np.ndarray,
                   geom: BdfGeometry, grids: np.ndarray, spoints: np.ndarray,
                   source: str, file: str | Path, key: str) -> FEModel:
    """The FE model of K, M placed by :func:`place_labelled` (module docstring).

    ``present`` are the rows of c some label names; ``grids`` must be GRIDs of ``geom``.
    """
    if grids.size == 0 and spoints.size:
        raise InputError(f"the matrices have {spoints.size} SPOINT (modal) rows and no grid: "
                         "a reduced component needs its boundary grids (ASET, six components "
                         "each in the a-set) to be attached and to move as a rigid body; "
                         "modal coordinates alone have neither", file=file, key=key)
    missing = np.setdiff1d(grids, geom.grid_ids)
    if missing.size:
        raise InputError(f"grid {int(missing[0])} has no GRID card in the bulk data",
                         file=file, key=key)
    t = sp.block_diag([cd_transform(geom.frame_of(grids)), sp.identity(spoints.size)],
                      format="csr")
    k, m = (t @ k @ t.T).tocsr(), (t @ m @ t.T).tocsr()
    xyz = geom.position_of(grids)
    absent = np.ones(k.shape[0], dtype=bool)
    absent[present] = False
    # a DOF whose rows of K and M are both zero does not exist (the rotations of a grid of
    # solid elements in a superelement's boundary): absent, not an undefined coordinate
    absent |= (abs(k).max(axis=1).toarray().ravel() == 0) & (
        abs(m).max(axis=1).toarray().ravel() == 0)
    if spoints.size == 0 and not geom.explicit_aset:    # a plain FE model of the grids
        return FEModel(k, m, grids, xyz, source=source, absent=absent)
    return reduced_fe(k, m, grids, xyz, modal_ids=spoints[::6], source=source,
                      absent=absent[: 6 * grids.size])
