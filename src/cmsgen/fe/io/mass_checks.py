"""An imported mass matrix must be positive semi-definite: ``xᵀ M x ≥ 0`` for every x.

    M = [[M_rr, 0], [0, 0]]   (massless DOFs z: M_zz = 0),   M_rr ⪰ 0

A massless DOF (a lumped M's rotations, a solid's absent rotations) has a zero diagonal,
and then, in a semi-definite M, a zero row: a zero diagonal with an off-diagonal term is
already indefinite (M_ii = 0, M_ij ≠ 0: xᵀ M x = 2 t M_ij + t² M_jj < 0 for some t). The rest,
M_rr, gets one factorisation (:func:`cmsgen.analysis.sturm.definite_inertia`: a Cholesky
when M_rr is definite, the usual case; its LDLᵀ inertia otherwise, zero pivots allowed). A
negative pivot of M_rr + max(1e-10, min(10 u, 1e-6)) diag|M_rr| (round-off of a singular M,
or the rounding u of its values, is not one) is refused at
import, whatever the command: it used to surface only in the
eigen-solves whose kept modes reach the negative-mass direction. The message names the row
where the Cholesky factorisation in the file's DOF order (SuperLU, natural order, no
pivoting: ``d_k`` the k-th pivot) first breaks down, ``d_k < 0``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from cmsgen.errors import InputError
from cmsgen.fe.model import DOF_NAMES

__all__ = ["DATA_ROUNDOFF", "SINGULAR_ROUNDOFF", "dof_name", "first_negative_pivot",
           "refuse_indefinite_mass_matrix"]

#: Negative eigenvalues of M above −SINGULAR_ROUNDOFF · M_ii are round-off of a singular M:
#: M + SINGULAR_ROUNDOFF · diag|M| is factorised (a BᵀB of rank 500 of 600 has −2.5e-13
#: beside 902 and was refused as "45 negative pivots").
SINGULAR_ROUNDOFF = 1e-10

#: The most of the diagonal the rounding of an M of few digits may shift its eigenvalues by
#: and M still count as semi-definite (the eigen-solves check M again).
DATA_ROUNDOFF = 1e-6


def dof_name(i: int, node_ids: np.ndarray | None) -> str:
    """``row i = node N:dof`` of row i (6 DOFs per node), or ``row i`` without a node table.

    Examples
    --------
    >>> dof_name(6, np.array([1, 2])), dof_name(6, None)
    ('row 6 = node 2:ux', 'row 6')
    """
    if node_ids is None or i // 6 >= node_ids.size:
        return f"row {i}"
    return f"row {i} = node {int(node_ids[i // 6])}:{DOF_NAMES[i % 6]}"


def first_negative_pivot(a: sp.spmatrix) -> int | None:
    """k: the first row at which the Cholesky factorisation of the symmetric ``a`` (n, n) in
    its own order breaks down, ``d_k < −8 ε |a_kk|`` or not finite (None if none does, or if
    the factorisation itself fails).

    Examples
    --------
    >>> m = sp.csc_matrix(np.array([[1.0, 0, 1.5], [0, 1, 0], [1.5, 0, 1]]))
    >>> first_negative_pivot(m), first_negative_pivot(sp.identity(3, format="csc"))
    (2, None)
    """
    a = sp.csc_matrix(a, dtype=float)
    try:
        lu = spla.splu(a, permc_spec="NATURAL", diag_pivot_thresh=0.0,
                       options={"SymmetricMode": True})
    except RuntimeError:                        # an exactly zero pivot
        return None
    if not np.array_equal(lu.perm_r, np.arange(a.shape[0])):
        return None
    d = lu.U.diagonal()
    tol = 8.0 * np.finfo(float).eps * np.abs(a.diagonal())
    bad = np.flatnonzero(~np.isfinite(d) | (d < -tol))
    return int(bad[0]) if bad.size else None


def refuse_indefinite_mass_matrix(m: sp.csr_matrix, file: str | Path, key: str,
                                  node_ids: np.ndarray | None = None,
                                  precision: float = 0.0) -> None:
    """Raise :class:`InputError` (naming ``file``, ``key`` and the row) unless the symmetric
    M (n, n) is positive semi-definite and not zero (module docstring).

    Examples
    --------
    >>> refuse_indefinite_mass_matrix(sp.csr_matrix(np.diag([1.0, 0.0])), "M.mtx", "c.fe.mass")
    >>> m = np.eye(12); m[0, 6] = m[6, 0] = 1.5
    >>> refuse_indefinite_mass_matrix(sp.csr_matrix(m), "M.mtx", "c.fe.mass",
    ...                               np.array([1, 2]))  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: M.mtx: c.fe.mass: M is not positive semi-definite: ... \
fails at row 6 = node 2:ux ...
    """
    from cmsgen.analysis.sturm import definite_inertia

    m = sp.csr_matrix(m)
    if m.nnz == 0 or not np.any(m.data):
        raise InputError("M is zero: no DOF has mass, so the component has no mode (a wrong "
                         "or empty export?)", file=file, key=key)
    zero = m.diagonal() == 0.0
    nonzero = m.copy()
    nonzero.eliminate_zeros()
    coupled = np.flatnonzero(zero & (np.diff(nonzero.indptr) > 0))
    if coupled.size:
        i = int(coupled[0])
        raise InputError(f"M is not positive semi-definite: {dof_name(i, node_ids)} has no "
                         "mass (M[i,i] = 0) but couples to other DOFs through M (a massless "
                         "DOF has a zero row; a consistent mass with terms left out?)",
                         file=file, key=key)
    kept = np.flatnonzero(~zero)
    mk = m[kept][:, kept].tocsc()
    # a singular M (a rigid mass spread over several nodes: BᵀB of rank < n) has eigenvalues
    # of round-off either side of 0, and of the data's rounding u for text of few digits
    # (eccentric point masses written with %.6e: -5e-8 of the largest): those within
    # max(SINGULAR_ROUNDOFF, min(10 u, DATA_ROUNDOFF)) of the diagonal are 0 (u from the
    # values can be coarse for round ones: no more than DATA_ROUNDOFF)
    shift = max(SINGULAR_ROUNDOFF, min(10.0 * precision, DATA_ROUNDOFF))
    mk = (mk + sp.diags(shift * np.abs(mk.diagonal()))).tocsc()
    neg = definite_inertia(mk)[0]
    if not neg:
        return
    where = first_negative_pivot(mk)
    at = (f"; the Cholesky factorisation in DOF order fails at "
          f"{dof_name(int(kept[where]), node_ids)}" if where is not None else "")
    raise InputError(f"M is not positive semi-definite: {neg} negative pivot(s) in its LDLᵀ "
                     f"factorisation{at} (a negative kinetic energy: an off-diagonal mass "
                     "term larger than the diagonal ones allow, or a wrong export)",
                     file=file, key=key)
