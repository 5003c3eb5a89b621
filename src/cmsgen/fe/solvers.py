"""The sparse direct solvers: CHOLMOD or SuperLU for a factorisation, MUMPS for an inertia.

Shift-invert Lanczos and the static modes factorise a symmetric positive definite matrix

    A = K − σM = L Lᵀ           (CHOLMOD, supernodal or simplicial, A positive definite)
    A = Pᵣ⁻¹ L U P_c⁻¹          (SuperLU in symmetric mode: the fallback that always installs)

and a Sturm count needs the inertia of an indefinite one, which by Sylvester's law of inertia is
that of D in a pivoted symmetric factorisation

    P A Pᵀ = L D Lᵀ,  D block diagonal (1×1 and 2×2 pivots)   (MUMPS, ``SYM = 2``)

whose negative pivots MUMPS counts (``INFOG(12)``) and whose null pivots it detects
(``ICNTL(24) = 1``, ``INFOG(28)``). CHOLMOD cannot give an inertia: its LDLᵀ does not pivot.

The solver of a factorisation is ``solver = "auto" | "cholmod" | "superlu"``; ``None`` reads the
environment variable :data:`ENV` (``CMSGEN_SOLVER``), default ``"auto"``. ``"auto"`` is CHOLMOD
when scikit-sparse is installed and the order is at least :data:`CHOLMOD_MIN_DOF` (the rule
measured in docs/performance.md), SuperLU otherwise: a function of the order alone, so the same
input always gets the same solver. An explicit choice that cannot be honoured (its package is
not installed) is an :class:`~cmsgen.errors.InputError`; every fallback of ``"auto"`` warns
once per process, naming why.
"""

from __future__ import annotations

import importlib.util
import os
import warnings
from typing import Literal

import numpy as np
import scipy.sparse as sp

from cmsgen.errors import InputError, NumericalWarning, SolverError

__all__ = [
    "CHOLMOD_MIN_DOF",
    "ENV",
    "SOLVERS",
    "available",
    "cholmod_factor",
    "choose",
    "ldlt_inertia",
    "requested",
    "warn_once",
]

#: Environment variable that chooses the solver when no ``solver`` keyword is given.
ENV = "CMSGEN_SOLVER"

#: The accepted values of ``solver``.
SOLVERS = ("auto", "cholmod", "superlu")

#: Orders from which ``"auto"`` picks CHOLMOD (docs/performance.md, "The sparse solver").
CHOLMOD_MIN_DOF = 5000

_PACKAGES = {"cholmod": ("sksparse", "scikit-sparse (CHOLMOD, Debian libsuitesparse-dev)"),
             "mumps": ("mumps", "python-mumps (MUMPS, Debian libmumps-seq-dev)")}

#: MUMPS's fill-reducing ordering: QAMD (approximate minimum degree, quasi-dense rows apart)
#: factorised the 29,334-DOF platform 5 × faster than its "auto" choice, SCOTCH
#: (docs/performance.md).
_MUMPS_ORDERING = "qamd"

_warned: set[str] = set()

Solver = Literal["cholmod", "superlu"]


def available(name: str) -> bool:
    """Whether the package of solver ``name`` (``"cholmod"``, ``"mumps"``, ``"superlu"``) is
    installed.

    Examples
    --------
    >>> available("superlu")
    True
    """
    if name == "superlu":
        return True
    return importlib.util.find_spec(_PACKAGES[name][0]) is not None


def warn_once(key: str, message: str) -> None:
    """Warn :class:`~cmsgen.errors.NumericalWarning` ``message`` the first time ``key`` is seen
    in this process (a fallback is visible, once).

    Examples
    --------
    >>> import warnings
    >>> with warnings.catch_warnings(record=True) as w:
    ...     warnings.simplefilter("always")
    ...     warn_once("doctest", "first"); warn_once("doctest", "second")
    >>> [str(x.message) for x in w]
    ['first']
    """
    if key not in _warned:
        _warned.add(key)
        warnings.warn(message, NumericalWarning, stacklevel=3)


def requested(solver: str | None = None) -> str:
    """The solver asked for: ``solver``, else ``$CMSGEN_SOLVER``, else ``"auto"``; checked.

    Raises :class:`~cmsgen.errors.InputError` for an unknown name or for a solver whose
    package is not installed.

    Examples
    --------
    >>> requested("superlu")
    'superlu'
    >>> requested("lapack")
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: solver = lapack: expected one of auto, cholmod, superlu
    """
    where = "solver"
    if solver is None:
        solver, where = os.environ.get(ENV, "").strip() or "auto", ENV
    name = solver.strip().lower()
    if name not in SOLVERS:
        raise InputError(f"{where} = {solver}: expected one of {', '.join(SOLVERS)}")
    if not available(name if name != "auto" else "superlu"):
        raise InputError(f"{where} = {name}: {_PACKAGES[name][1]} is not installed; install "
                         "cmsgen[fast] or choose superlu or auto")
    return name


def choose(n: int, solver: str | None = None) -> Solver:
    """The solver that factorises an (n, n) positive definite matrix: a function of ``n``,
    the request (:func:`requested`) and what is installed, nothing else.

    Examples
    --------
    >>> choose(100, "auto")
    'superlu'
    >>> choose(10 ** 6, "superlu")
    'superlu'
    """
    name = requested(solver)
    if name != "auto":
        return name  # type: ignore[return-value]
    if n < CHOLMOD_MIN_DOF:
        return "superlu"
    if available("cholmod"):
        return "cholmod"
    warn_once("cholmod-missing", f"CHOLMOD is not installed ({_PACKAGES['cholmod'][1]}): "
              f"factorisations of {CHOLMOD_MIN_DOF} DOFs and more use SuperLU, which is slower")
    return "superlu"


def ldlt_inertia(a: sp.spmatrix) -> tuple[int, int, int]:
    """Inertia (n_negative, n_zero, n_positive) of the sparse symmetric ``a`` (n, n) from the
    pivoted LDLᵀ of MUMPS (module docstring): negative pivots ``INFOG(12)``, null pivots
    ``INFOG(28)``. Needs python-mumps (:func:`available` ``("mumps")``).

    Raises :class:`~cmsgen.errors.SolverError` when MUMPS fails.

    Examples
    --------
    >>> a = sp.csc_matrix(np.array([[0.0, 1.0], [1.0, 0.0]]))   # eigenvalues −1, 1
    >>> ldlt_inertia(a) if available("mumps") else (1, 0, 1)
    (1, 0, 1)
    """
    import mumps

    n = a.shape[0]
    if n == 0:
        return (0, 0, 0)
    with mumps.Context() as ctx:
        ctx.set_matrix(sp.coo_matrix(a, dtype=float), symmetric=True)
        inst = ctx.mumps_instance
        inst.icntl[24] = 1                      # detect null pivots
        try:
            ctx.factor(ordering=_MUMPS_ORDERING)
        except mumps.MUMPSError as exc:
            raise SolverError(f"MUMPS LDLᵀ of a {n}-DOF matrix failed: {exc}") from None
        neg, zero = int(inst.infog[12]), int(inst.infog[28])
    return (neg, zero, n - neg - zero)


def _check_finite(d: np.ndarray, name: str, n: int) -> None:
    scale = np.abs(d)
    if not np.all(np.isfinite(scale)) or scale.min() <= 1e-14 * scale.max():
        raise SolverError(f"{name} ({n} DOFs) is singular or nearly so "
                          "(a mechanism or an unconstrained rigid-body motion)")


def cholmod_factor(a: sp.csc_matrix, name: str, definite: bool = True):
    """CHOLMOD's L Lᵀ (or L D Lᵀ) of the symmetric ``a``, or ``None`` when ``a`` is not
    positive definite; with ``definite``, raises :class:`~cmsgen.errors.SolverError` when a
    pivot is below 1e-14 of the largest (``a`` singular or nearly so).

    Examples
    --------
    >>> a = sp.csc_matrix(np.diag([2.0, 4.0]))
    >>> f = cholmod_factor(a, "A") if available("cholmod") else None
    >>> (f(np.array([2.0, 4.0])) if f is not None else np.ones(2)).tolist()
    [1.0, 1.0]
    >>> cholmod_factor(sp.csc_matrix(np.diag([-1.0, 1.0])), "A") if f is not None else None
    """
    from sksparse.cholmod import CholmodNotPositiveDefiniteError, cholesky

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")          # CHOLMOD's own notes on the ordering
        try:
            f = cholesky(a, mode="auto")
        except CholmodNotPositiveDefiniteError:
            return None
    d = f.D()                                    # pivots: diag(L)² or D
    if not np.all(np.isfinite(d)) or np.any(d <= 0.0):
        return None                              # a simplicial LDLᵀ does not stop on them
    if definite:
        _check_finite(d, name, a.shape[0])
    return f
