"""Checks of an imported matrix: square, of the node table's size, finite, symmetric, and for
M a non-negative diagonal and positive semi-definite (:mod:`cmsgen.fe.io.mass_checks`).

    A ← (A + Aᵀ)/2   after   max |A − Aᵀ| ≤ SYMMETRY_TOL · max |A|     (n, n)

A matrix stored as one strict triangle (as ANSYS writes it) is completed first; a solid's
(3n, 3n) matrix is scattered to the six-DOFs-per-node layout. Every fault raises
:class:`~cmsgen.errors.InputError` naming the file, the key and the worst entry.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import scipy.sparse as sp

from cmsgen.errors import InputError
from cmsgen.fe.io.mass_checks import dof_name, refuse_indefinite_mass_matrix

__all__ = ["MAX_ENTRY", "MIN_SCALE", "SYMMETRY_TOL", "checked_matrix", "complete_triangle",
           "solid_to_six"]

#: Relative tolerance of the symmetry test, max |A − Aᵀ| ≤ tol · max |A|.
SYMMETRY_TOL = 1e-8

#: Largest |entry| of an imported K or M: no stiffness or mass of any unit system comes near
#: it, and above it the squares of the solvers' norms and residuals (≥ 1e308) overflow.
MAX_ENTRY = 1e100
#: Smallest largest |entry| of a non-zero imported K or M: below it the matrix's scale leaves
#: floating point (the Jacobi scaling 1/√A_ii and the quotients K/M overflow).
MIN_SCALE = 1e-100


_dof_name = dof_name


def complete_triangle(a: sp.spmatrix) -> sp.csr_matrix:
    """A (n, n) with an empty strict triangle mirrored: ``A + triu(A, 1)ᵀ`` or ``A + tril(A, −1)ᵀ``.

    Any other A is returned unchanged (as CSR).

    Examples
    --------
    >>> complete_triangle(sp.csr_matrix(np.array([[1.0, 2.0], [0.0, 3.0]]))).toarray().tolist()
    [[1.0, 2.0], [2.0, 3.0]]
    """
    a = sp.csr_matrix(a)
    rows = np.repeat(np.arange(a.shape[0]), np.diff(a.indptr))
    above, below = a.indices > rows, a.indices < rows
    for strict, other in ((above, below), (below, above)):
        if strict.any() and not other.any():
            mirror = sp.csr_matrix((a.data[strict], (a.indices[strict], rows[strict])),
                                   shape=a.shape)
            return (a + mirror).tocsr()
    return a


def _refuse_negative_diagonal(m: sp.csr_matrix, file: str | Path, key: str,
                              node_ids: np.ndarray | None) -> None:
    """Raise if a mass matrix M has a negative diagonal entry: e_iᵀ M e_i < 0 is a negative
    kinetic energy, and every eigen-solver needs M positive (semi-)definite."""
    d = m.diagonal()
    neg = np.flatnonzero(d < 0)
    if neg.size:
        i = int(neg[0])
        raise InputError(f"M has {neg.size} negative diagonal entr"
                         f"{'y' if neg.size == 1 else 'ies'}, first M[i,i] = {d[i]:.6g} at "
                         f"i = {_dof_name(i, node_ids)}: a mass matrix has none (negative "
                         "kinetic energy)", file=file, key=key)


def checked_matrix(a: sp.spmatrix, name: str, n: int | None, file: str | Path, key: str,
                   node_ids: np.ndarray | None = None) -> sp.csr_matrix:
    """The symmetric CSR ``(A + Aᵀ)/2`` (n, n) of an imported matrix A after checking it.

    A stored as one strict triangle (the other empty) is completed first,
    ``A + triu(A, 1)ᵀ`` or ``A + tril(A, −1)ᵀ``. ``name`` is ``"K"`` or ``"M"``; a mass
    (``"M"``) must have no negative diagonal entry, be positive semi-definite and not zero
    (:func:`~cmsgen.fe.io.mass_checks.refuse_indefinite_mass_matrix`).

    Raises
    ------
    InputError
        A not square, not (n, n), with NaN/inf or an entry above ``MAX_ENTRY`` in magnitude,
        or ``max|A − Aᵀ| > SYMMETRY_TOL · max|A|`` (the message gives the worst entry);
        M with a negative diagonal entry (the message gives the first), not positive
        semi-definite (the row where its Cholesky factorisation fails) or zero.

    Examples
    --------
    >>> a = sp.csr_matrix(np.array([[2.0, -1.0], [0.0, 2.0]]))   # upper triangle only
    >>> checked_matrix(a, "K", 2, "K.mtx", "fe.stiffness").toarray().tolist()
    [[2.0, -1.0], [-1.0, 2.0]]
    >>> checked_matrix(sp.csr_matrix(np.ones((2, 3))), "K", None, "K.mtx", "fe.stiffness")
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: K.mtx: fe.stiffness: K is not square: shape (2, 3)
    """
    a = sp.csr_matrix(a, dtype=float)
    a.sum_duplicates()
    if a.shape[0] != a.shape[1]:
        raise InputError(f"{name} is not square: shape {a.shape}", file=file, key=key)
    if n is not None and a.shape[0] != n:
        raise InputError(f"{name} is {a.shape[0]} × {a.shape[1]} but the node table has "
                         f"{n // 6} rows, so it must be {n} × {n} (6 DOFs per node)",
                         file=file, key=key)
    bad = ~np.isfinite(a.data)
    if bad.any():
        coo = a.tocoo()
        k = int(np.flatnonzero(~np.isfinite(coo.data))[0])
        count = int(bad.sum())
        raise InputError(f"{name} has {count} non-finite entr{'y' if count == 1 else 'ies'}, "
                         f"first {name}[i,j] = {coo.data[k]} at i = "
                         f"{_dof_name(int(coo.row[k]), node_ids)}, j = "
                         f"{_dof_name(int(coo.col[k]), node_ids)}", file=file, key=key)
    if name == "M":
        _refuse_negative_diagonal(a, file, key, node_ids)
    a = complete_triangle(a)
    scale = float(np.abs(a.data).max(initial=0.0))
    if scale > MAX_ENTRY:
        coo = a.tocoo()
        k = int(np.argmax(np.abs(coo.data)))
        raise InputError(f"{name} has entries up to {scale:.3g} in magnitude (largest at "
                         f"{_dof_name(int(coo.row[k]), node_ids)}), above {MAX_ENTRY:g}: not a "
                         "stiffness or mass of any unit system (check the file's units)",
                         file=file, key=key)
    if 0.0 < scale < MIN_SCALE:
        raise InputError(f"{name} has entries of at most {scale:.3g} in magnitude, below "
                         f"{MIN_SCALE:g}: not a stiffness or mass of any unit system (check the "
                         "file's units)", file=file, key=key)
    diff = (a - a.T).tocoo()
    if diff.nnz:
        k = int(np.argmax(np.abs(diff.data)))
        worst = abs(float(diff.data[k]))
        if worst > SYMMETRY_TOL * scale:
            i, j = int(diff.row[k]), int(diff.col[k])
            raise InputError(
                f"{name} is not symmetric: worst |{name}[i,j] − {name}[j,i]| = {worst:.3g} "
                f"({worst / scale:.2g} of max|{name}|, tolerance {SYMMETRY_TOL:g}) at "
                f"i = {_dof_name(i, node_ids)}, j = {_dof_name(j, node_ids)}",
                file=file, key=key)
    a = ((a + a.T) * 0.5).tocsr()
    if name == "M":
        from cmsgen.fe.zero_energy import data_precision

        refuse_indefinite_mass_matrix(a, file, key, node_ids, data_precision(a.data))
    return a


def solid_to_six(a: sp.spmatrix, n_nodes: int, name: str, file: str | Path, key: str
                 ) -> sp.csr_matrix:
    """A (3n, 3n) over ux, uy, uz of each node, checked and scattered to the 6-per-node layout.

    Row ``3k + d`` goes to ``6k + d``; the rotations' rows and columns are zero (absent).

    Examples
    --------
    >>> a6 = solid_to_six(sp.identity(6), 2, "K", "K.mtx", "fe.stiffness")
    >>> a6.shape, sorted(a6.nonzero()[0].tolist())
    ((12, 12), [0, 1, 2, 6, 7, 8])
    >>> solid_to_six(sp.identity(6), 3, "K", "K.mtx", "fe.stiffness")
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: K.mtx: fe.stiffness: K is 6 × 6 but the node table has 3 rows \
and dofs_per_node = 3, so it must be 9 × 9
    """
    a = sp.csr_matrix(a, dtype=float)
    if a.shape != (3 * n_nodes, 3 * n_nodes):
        raise InputError(f"{name} is {a.shape[0]} × {a.shape[1]} but the node table has "
                         f"{n_nodes} rows and dofs_per_node = 3, so it must be "
                         f"{3 * n_nodes} × {3 * n_nodes}", file=file, key=key)
    a = checked_matrix(a, name, None, file, key)
    rows = (6 * np.arange(n_nodes)[:, None] + np.arange(3)).ravel()
    p = sp.csr_matrix((np.ones(rows.size), (rows, np.arange(rows.size))),
                      shape=(6 * n_nodes, 3 * n_nodes))
    return (p @ a @ p.T).tocsr()
