"""The rigid-body columns Φ_r of a mode set (thesis Table II-3, section II-3).

    Φ_r = Φ_rigid(p_j) G_free N      (6n, n_rigid), pencil coordinates

For a component with an inboard joint at node j: the rotations about the joint's free axes
(G_free, the free columns of the joint frame) about that node, restricted to the null space
N of the held boundary DOFs. For a root: the rigid motions its DOFs can carry, i.e. nonzero on
the DOFs the model has and strain-free in K (an imported model grounded through DOFs it does
not have carries fewer than six).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np
import scipy.sparse as sp

from cmsgen.fe.model import FEModel
from cmsgen.fe.rigid import skew
from cmsgen.modes.characterisation import RANK_TOL
from cmsgen.modes.dofsets import DofSets
from cmsgen.modes.interface import Interface

__all__ = ["null_basis", "rigid_columns", "shift_origin", "stored_precision", "strain_free"]


def null_basis(rows: np.ndarray) -> np.ndarray:
    """Orthonormal basis N (p, q) of the null space of ``rows`` (k, p): rows @ N = 0.

    The rank is the count of singular values above RANK_TOL × the largest; no rows give I.

    Examples
    --------
    >>> null_basis(np.array([[1.0, 0.0, 0.0]])).shape
    (3, 2)
    >>> bool(np.allclose(np.array([[1.0, 1.0, 0.0]]) @ null_basis(np.array([[1.0, 1.0, 0.0]])), 0))
    True
    """
    if rows.shape[0] == 0:
        return np.eye(rows.shape[1])
    _, sv, vt = np.linalg.svd(rows)
    rank = int(np.count_nonzero(sv > RANK_TOL * max(float(sv[0]), 1e-300)))
    return vt[rank:].T


def strain_free(k: sp.spmatrix, modes: np.ndarray,
                precision: Callable[[], float] | None = None) -> np.ndarray:
    """Combinations (q, q') of rigid ``modes`` (n, q) that ``k`` (n, n) leaves strain-free.

    A component grounded through DOFs it does not have (an imported model whose constrained
    DOFs were removed) has fewer zero-frequency modes than the geometry suggests: keep only
    the combinations c with ‖K Φ_r c‖ ≤ τ ‖K‖ ‖Φ_r c‖, τ = max(1e-8, 2u), u the relative
    rounding of K's stored values (``precision()``, :func:`stored_precision`: 5e-7 for a
    file of 7 significant digits,
    whose rigid-body residuals reach a few 1e-8). ``precision`` is called only when a
    residual lies above 1e-8 (never for a model computed in double precision).

    Examples
    --------
    A spring grounding the first of two DOFs leaves only the second's motion free:

    >>> k = sp.csr_matrix(np.diag([1.0, 0.0]))
    >>> np.abs(strain_free(k, np.eye(2))).round(12).tolist()
    [[0.0], [1.0]]
    """
    if modes.shape[1] == 0:
        return np.eye(0)
    scale = float(abs(k).sum(axis=1).max()) * max(float(np.linalg.norm(modes, 2)), 1e-300)
    r = k @ modes                                     # (n, q), q ≤ 6: a thin SVD
    _, sv, vt = np.linalg.svd(r, full_matrices=r.shape[0] < r.shape[1])
    sv = np.r_[sv, np.zeros(modes.shape[1] - sv.size)]
    tol = 1e-8
    if precision is not None and np.any(sv > tol * scale):
        tol = max(tol, 2.0 * precision())
    return vt[sv <= tol * scale].T


def rigid_columns(fe: FEModel, interfaces: Sequence[Interface], phi: np.ndarray,
                  dof: DofSets) -> np.ndarray:
    """Rigid motions Φ_r (6n, n_rigid) carried by the synthesis coordinates, pencil layout.

    ``phi`` (6n, 6) are the rigid-body modes about the origin in the pencil's coordinates
    (Tᵀ Φ_rigid); ``dof`` gives the boundary (held) DOFs and T.

    Examples
    --------
    A free solid block as a root keeps all six rigid motions, its rotations carried by its
    nodes' translations:

    >>> from cmsgen.fe.hexa import solid_block
    >>> from cmsgen.fe.rigid import rigid_body_modes
    >>> from cmsgen.modes.dofsets import build_dof_sets
    >>> fe = solid_block((1.0, 1, 1), (1, 1, 1), 1e6, 0.3, 1.0)
    >>> dof, _ = build_dof_sets(fe, [], [])
    >>> phi = dof.transform.T @ rigid_body_modes(fe.coords)
    >>> phi[fe.absent] = 0.0
    >>> rigid_columns(fe, [], phi, dof).shape
    (48, 6)
    """
    inboard = [j for j in interfaces if j.inboard]
    if inboard:
        j = inboard[0]
        free_axes = j.frame[:, ~np.asarray(j.locked)]
        g = np.vstack([np.zeros((3, free_axes.shape[1])), free_axes])
        base = phi @ shift_origin(fe.coords[fe.node_index(j.node)]) @ g
    else:
        base = phi
    base = base @ null_basis(base[dof.boundary])
    if inboard:
        return base
    # A root keeps the rigid motions its DOFs can carry: not zero on every present DOF (a model
    # with only ux has no rotation about its line) and strain-free in K (a model grounded
    # through DOFs it does not have, or with only some components, has fewer).
    present = np.flatnonzero(~fe.absent)
    if base.shape[1] == 0 or present.size == 0:
        return base[:, :0]
    _, sv, vt = np.linalg.svd(base[present], full_matrices=False)
    carried = sv > RANK_TOL * max(float(sv.max(initial=0.0)), 1e-300)
    if not carried.all():
        base = base @ vt[carried].T
    free = strain_free(dof.transform.T @ fe.stiffness @ dof.transform, base,
                       lambda: stored_precision(fe))
    # the usual case keeps the rigid-body modes as they are (the symbolic model's coordinates)
    return base if carried.all() and free.shape[1] == base.shape[1] else base @ free


def stored_precision(fe: FEModel) -> float:
    """u of the values ``fe``'s K was read with (``fe.precision``: the digits an imported
    file writes, :mod:`cmsgen.fe.io.digits`; 2⁻⁵³ for a generated model).

    Examples
    --------
    >>> from cmsgen.fe.hexa import solid_block
    >>> stored_precision(solid_block((1.0, 1, 1), (1, 1, 1), 1e6, 0.3, 1.0)) < 1e-15
    True
    """
    return float(fe.precision)


def shift_origin(p: np.ndarray) -> np.ndarray:
    """A (6, 6) with Φ_r(p) = Φ_r(0) A: rigid coordinates about the point p (3,).

    Examples
    --------
    >>> (shift_origin(np.array([0.0, 0.0, 1.0]))[0:3, 3:6] + 0.0).tolist()
    [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0]]
    """
    a = np.eye(6)
    a[0:3, 3:6] = skew(p)
    return a
