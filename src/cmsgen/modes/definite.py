"""Dense generalised eigen-solutions ``A x = λ B x`` whose B must be positive definite.

LAPACK's ``eigh(A, B)`` starts with the Cholesky factor ``B = L Lᵀ``; for a B that is not
positive definite it raises :class:`numpy.linalg.LinAlgError` ("the leading minor of order k
of B is not positive definite"). B is the model's mass (or ``K − σM``): the fault is the
input's, so :func:`definite_eigh` turns it into a :class:`~cmsgen.errors.ModelError` that
names the matrix and the source (exit status 2 on the command line); any other LAPACK failure
is a :class:`~cmsgen.errors.SolverError`.
"""

from __future__ import annotations

import re

import numpy as np
import scipy.linalg as sla

from cmsgen.errors import ModelError, SolverError

__all__ = ["definite_eigh", "not_definite", "refuse_indefinite_mass"]

_MINOR = re.compile(r"leading minor of order (\d+) of B", re.IGNORECASE)


def not_definite(exc: np.linalg.LinAlgError) -> int | None:
    """The order k of the leading minor of B that LAPACK found not positive definite, or None
    when ``exc`` is another failure.

    Examples
    --------
    >>> not_definite(np.linalg.LinAlgError("The leading minor of order 3 of B is not positive"))
    3
    >>> not_definite(np.linalg.LinAlgError("did not converge")) is None
    True
    """
    m = _MINOR.search(str(exc))
    return int(m.group(1)) if m else None


def definite_eigh(a: np.ndarray, b: np.ndarray, *, subset: list[int] | None = None,
                  b_name: str = "M", source: str = "", hint: str = ""
                  ) -> tuple[np.ndarray, np.ndarray]:
    """``scipy.linalg.eigh(a, b, subset_by_index=subset)``: ascending λ (k,) and B-normalised
    vectors (n, k) of the symmetric pencil (A, B), B positive definite.

    Parameters
    ----------
    a, b : ndarray (n, n)
        Symmetric A (e.g. K) and positive definite B (e.g. M).
    subset : [lo, hi], optional
        Indices of the eigenvalues wanted (all by default).
    b_name : str
        What B is, for the message (``"M"``, ``"K − σM"``).
    source : str
        Where the pencil comes from (a file, a component), prefixed to the message.
    hint : str
        The likely cause, appended to the message.

    Raises
    ------
    ModelError
        B not positive definite (Cholesky factorisation failed at DOF k − 1).
    SolverError
        Any other LAPACK failure.

    Examples
    --------
    >>> definite_eigh(np.diag([2.0, 1.0]), np.eye(2))[0].tolist()
    [1.0, 2.0]
    >>> definite_eigh(np.eye(2), np.diag([1.0, -1.0]), source="M.mtx")
    Traceback (most recent call last):
    ...
    cmsgen.errors.ModelError: M.mtx: M is not positive definite: its Cholesky factorisation \
fails at DOF 1 of the eigenproblem
    """
    try:
        return sla.eigh(a, b, subset_by_index=subset)
    except np.linalg.LinAlgError as exc:
        order = not_definite(exc)
        where = f"{source}: " if source else ""
        if order is None:
            raise SolverError(f"{where}dense eigen-solution failed: "
                              f"{' '.join(str(exc).split())}") from None
        tail = f" ({hint})" if hint else ""
        raise ModelError(f"{where}{b_name} is not positive definite: its Cholesky "
                         f"factorisation fails at DOF {order - 1} of the eigenproblem"
                         f"{tail}") from None


def refuse_indefinite_mass(mass, *, singular: bool = False, source: str = "",
                           hint: str = "", name: str = "M") -> None:
    """A :class:`~cmsgen.errors.ModelError` unless the sparse M (n, n) is positive definite
    (``singular``: semi-definite, zero pivots of massless DOFs allowed), from its inertia
    (:func:`cmsgen.analysis.sturm.definite_inertia`: one Cholesky when M is definite). For
    the shift-invert eigen-solvers, which factorise K − σM only and would take an indefinite
    M for a structure's. ``name`` is what the message calls M.

    Examples
    --------
    >>> import scipy.sparse as sp
    >>> refuse_indefinite_mass(sp.identity(3, format="csc"))
    >>> refuse_indefinite_mass(sp.diags([1.0, 0.0, 1.0]).tocsc(), singular=True)
    >>> refuse_indefinite_mass(sp.diags([1.0, -1.0]).tocsc(), source="M.mtx")
    Traceback (most recent call last):
    ...
    cmsgen.errors.ModelError: M.mtx: M is not positive definite: its LDLᵀ factorisation has \
1 negative and 0 zero pivots
    """
    from cmsgen.analysis.sturm import definite_inertia

    neg, zero, _ = definite_inertia(mass)
    if neg or (zero and not singular):
        where = f"{source}: " if source else ""
        kind = "semi-definite" if singular else "definite"
        pivots = (f"{neg} negative pivot(s)" if singular
                  else f"{neg} negative and {zero} zero pivots")
        tail = f" ({hint})" if hint else ""
        raise ModelError(f"{where}{name} is not positive {kind}: its LDLᵀ factorisation "
                         f"has {pivots}{tail}")
