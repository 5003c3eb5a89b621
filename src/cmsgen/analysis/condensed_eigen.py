"""Eigen-solutions of pencils whose mass matrix is singular: massless DOFs condensed first.

A massless DOF of (K, M) only adds an infinite eigenvalue: the massless-condensed pencil
(K_c, M_c) of :func:`cmsgen.fe.condense.massless_condensation` has exactly the finite
eigenvalues of (K, M), and T φ_c is an eigenvector of (K, M) (see :mod:`cmsgen.fe.condense`).
:func:`condensed_eigensolve` solves the condensed pencil of a (large, sparse) FE model with the
Sturm-checked :func:`~cmsgen.analysis.eigen.eigensolve`; :func:`condensed_eigh` gives every
finite pair of a small dense pencil, condensing massless combinations of coordinates too.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import scipy.sparse as sp

from cmsgen.errors import ModelError
from cmsgen.fe.condense import MASSLESS_TOL, massless_condensation

if TYPE_CHECKING:
    from cmsgen.analysis.eigen import EigenResult

__all__ = ["condensed_eigensolve", "condensed_eigh", "massless_tol", "singular_mass"]


def condensed_eigensolve(stiffness: sp.spmatrix | np.ndarray, mass: sp.spmatrix | np.ndarray,
                         n_modes: int, **kwargs: object) -> EigenResult:
    """:func:`~cmsgen.analysis.eigen.eigensolve` on the massless-condensed pencil, vectors
    expanded to all n DOFs (T φ_c; still M-normalised since Tᵀ M T = M_c).

    The Sturm check runs on (K_c, M_c), which has exactly the finite eigenvalues of (K, M)
    (:mod:`cmsgen.fe.condense`), so it proves the same completeness as on a regular pencil.

    Examples
    --------
    A free chain of three unit springs whose inner two DOFs are massless, unit end masses:
    a rigid mode and the two masses on a series spring 1/3, λ = 2/3.

    >>> k = np.array([[1.0, -1, 0, 0], [-1, 2, -1, 0], [0, -1, 2, -1], [0, 0, -1, 1]])
    >>> r = condensed_eigensolve(k, np.diag([1.0, 0.0, 0.0, 1.0]), 2)
    >>> np.round(r.eigenvalues, 12).tolist(), r.sturm.ok, r.vectors.shape
    ([0.0, 0.666666666667], True, (4, 2))
    """
    from cmsgen.analysis.eigen import EigenResult, eigensolve
    from cmsgen.errors import IndefiniteError

    cond = massless_condensation(stiffness, mass)
    if cond.dropped.size == 0:
        return eigensolve(stiffness, mass, n_modes, **kwargs)  # type: ignore[arg-type]
    if cond.kept.size == 0:
        raise ModelError("every DOF is massless: no finite eigenvalue")
    try:
        res = eigensolve(cond.stiffness, cond.mass, n_modes, **kwargs)  # type: ignore[arg-type]
    except IndefiniteError as exc:   # the fault's vector on all n DOFs, for locating it
        vec = None if exc.vector is None else cond.expand(np.asarray(exc.vector)[:, None])[:, 0]
        raise IndefiniteError(exc.message, location=exc.location, vector=vec) from None
    return EigenResult(res.eigenvalues, cond.expand(res.vectors), res.sturm, res.timing_s)


def condensed_eigh(stiffness: np.ndarray, mass: np.ndarray, tol: float = MASSLESS_TOL
                   ) -> tuple[np.ndarray, np.ndarray]:
    """Every finite eigenpair of a small dense pencil whose M may be singular: λ (r,), X (n, r).

    Massless rows are condensed first (:func:`massless_condensation`, threshold ``tol``); what
    null space of M remains is found on its Jacobi-scaled form D M D (D = diag(M)^(-1/2), so
    that coordinates of different units — a modal coordinate of unit mass beside a payload's
    translation — are compared as masses of their own): eigenvalues w ≤ ``tol`` of the largest
    are rotated onto coordinates of their own, ``q = D V p`` with ``Vᵀ D M D V = diag(w)``, and
    condensed statically (:func:`massless_condensation`): massless combinations of
    coordinates, not only massless rows. Xᵀ M X = I. A regular M gives plain ``eigh(K, M)``.

    Examples
    --------
    >>> k = np.array([[2.0, -1.0], [-1.0, 1.0]])
    >>> m = np.array([[0.5, 0.5], [0.5, 0.5]])     # only q1 + q2 carries mass
    >>> lam, x = condensed_eigh(k, m)
    >>> np.round(lam, 12).tolist(), np.round(x.T @ m @ x, 12).tolist()
    ([0.4], [[1.0]])
    """
    import scipy.linalg as sla

    k = 0.5 * (np.asarray(stiffness, float) + np.asarray(stiffness, float).T)
    m = 0.5 * (np.asarray(mass, float) + np.asarray(mass, float).T)
    rows = massless_condensation(k, m, tol=tol)       # massless rows first: exact
    k1, m1 = rows.stiffness.toarray(), rows.mass.toarray()
    d = np.diag(m1)
    if np.any(d <= 0.0):
        raise ModelError("mass matrix: a coordinate with mass has a diagonal entry <= 0 (M is "
                         "not positive semi-definite)")
    sc = 1.0 / np.sqrt(d)
    w, v = np.linalg.eigh(sc[:, None] * m1 * sc[None, :])
    null = w <= tol * max(float(w.max(initial=0.0)), 1e-300)
    if not null.any():
        lam, x1 = sla.eigh(k1, m1)
        return lam, rows.expand(x1)
    w = np.where(null, 0.0, w)                        # then massless combinations
    t = sc[:, None] * v
    cond = massless_condensation(t.T @ k1 @ t, np.diag(w), tol=tol)
    kc, mc = cond.stiffness.toarray(), cond.mass.toarray()
    lam, xc = sla.eigh(0.5 * (kc + kc.T), 0.5 * (mc + mc.T))
    return lam, rows.expand(t @ cond.expand(xc))


def massless_tol(n: int) -> float:
    """What a low-order model calls massless, relative to its largest (scaled) mass: n ε, the
    working precision of an n-term sum. Its coordinates mix units (unit-mass modal coordinates
    beside a 1e11 kg payload's translation, ``cond(M)`` 1e25 and 1e14 Jacobi-scaled), so the
    FE models' ``MASSLESS_TOL`` (1e-12, one unit system) would condense coordinates with mass.

    Examples
    --------
    >>> massless_tol(100) == 100 * np.finfo(float).eps
    True
    """
    return max(n, 1) * float(np.finfo(float).eps)


def singular_mass(mass: np.ndarray) -> bool:
    """True when a dense M (n, n) has massless rows or combinations: a diagonal entry, or an
    eigenvalue of its Jacobi-scaled form, at most :func:`massless_tol` of the largest (those
    coordinates are condensed statically, :func:`condensed_eigh`).

    Examples
    --------
    >>> singular_mass(np.eye(2)), singular_mass(np.array([[0.5, 0.5], [0.5, 0.5]]))
    (False, True)
    """
    mass = np.asarray(mass, dtype=float)
    d = np.diag(mass)
    tol = massless_tol(d.size)
    if not np.all(d > tol * max(float(d.max(initial=0.0)), 1e-300)):
        return True
    s = 1.0 / np.sqrt(d)
    w = np.linalg.eigvalsh(s[:, None] * mass * s[None, :])
    return bool(w[0] <= tol * w[-1])
