"""Exceptions of cmsgen.

Every exception raised on purpose by cmsgen derives from :class:`CmsgenError` and from the
built-in exception that best describes it, so callers may catch either.

``InputError`` carries the file and the key (or item) at fault; the command line prints
``str(error)`` as its one-line message and exits with status 2.
"""

from __future__ import annotations

import functools
from pathlib import Path

__all__ = [
    "ClusterError",
    "CmsgenError",
    "FastPathWarning",
    "IndefiniteError",
    "InputError",
    "InputWarning",
    "MechanismError",
    "ModeCountError",
    "ModeSetError",
    "ModelError",
    "NumericalWarning",
    "SolverError",
    "file_prefix",
]


def file_prefix(file: str | Path | None) -> str:
    """``"FILE: "``, the start of a message about a file as :class:`InputError` puts it, or
    nothing when there is no file (a structure built in memory:
    :func:`cmsgen.model.loader.parse_structure` without a path).

    Examples
    --------
    >>> file_prefix("a.toml") + "bad", file_prefix(None) + "bad"
    ('a.toml: bad', 'bad')
    """
    return "" if file is None else f"{file}: "


class CmsgenError(Exception):
    """Base class of every cmsgen error."""


class InputError(CmsgenError, ValueError):
    """Invalid user input: a structure file, a matrix file or a command-line value.

    Parameters
    ----------
    message : str
        What is wrong, e.g. ``"must be positive, got -3.0"``.
    file : str or Path, optional
        The file at fault.
    key : str, optional
        The key or item at fault, as a dotted path (``"component.panel.modes.normal"``).

    Examples
    --------
    >>> str(InputError("must be positive, got -3", file="a.toml", key="payload[0].mass"))
    'a.toml: payload[0].mass: must be positive, got -3'
    """

    def __init__(self, message: str, *, file: str | Path | None = None, key: str | None = None):
        self.message = message
        self.file = str(file) if file is not None else None
        self.key = key
        super().__init__(str(self))

    def __reduce__(self):  # pickled whole (file, key): errors raised on a Dask worker
        return functools.partial(type(self), file=self.file, key=self.key), (self.message,)

    def __str__(self) -> str:
        parts = [p for p in (self.file, self.key) if p]
        return ": ".join([*parts, self.message])

    def at(self, *, file: str | Path | None = None, key: str | None = None) -> InputError:
        """Return a copy located at ``file``/``key`` where this error has none.

        Examples
        --------
        >>> str(InputError("bad").at(file="s.toml", key="root"))
        's.toml: root: bad'
        """
        return type(self)(
            self.message,
            file=self.file if self.file is not None else file,
            key=self.key if self.key is not None else key,
        )


class ModelError(CmsgenError, ValueError):
    """An inconsistent model: wrong shapes, incompatible matrices, an impossible request."""


class ModeSetError(ModelError):
    """A component mode set cannot be formed as asked (e.g. too many normal modes)."""


class ModeCountError(ModeSetError):
    """More normal modes asked than a component eigenproblem has (or can give)."""


class IndefiniteError(ModelError):
    """A stiffness matrix that is not positive semi-definite: eigenvalues of (K, M) below the
    rigid-body cut-off −(2π f_c)², which no rigid-body mode or round-off explains.

    ``location`` names the DOF nearest the fault (``INSTANCE:NODE:DOF``) when it is known;
    ``vector`` is the eigenvector of the lowest eigenvalue (in the solver's DOFs), if computed.

    Examples
    --------
    >>> str(IndefiniteError("K has 1 negative eigenvalue", location="a:3:uz"))
    'K has 1 negative eigenvalue (most negative strain energy at a:3:uz)'
    """

    def __init__(self, message: str, *, location: str | None = None, vector=None):
        self.message = message
        self.location = location
        self.vector = vector
        super().__init__(str(self))

    def __reduce__(self):  # pickled whole (location, vector): errors raised on a Dask worker
        return (functools.partial(type(self), location=self.location, vector=self.vector),
                (self.message,))

    def __str__(self) -> str:
        where = f" (most negative strain energy at {self.location})" if self.location else ""
        return f"{self.message}{where}"


class MechanismError(ModelError):
    """More zero-energy modes than the structure's supports and joints allow (a mechanism or
    disconnected parts)."""


class SolverError(CmsgenError, RuntimeError):
    """A numerical procedure failed (no convergence, a singular factorisation)."""


class ClusterError(CmsgenError, RuntimeError):
    """The Dask cluster running cmsgen's tasks failed: a worker lost, a cluster not started
    (:mod:`cmsgen.runtime.cluster`)."""


class NumericalWarning(UserWarning):
    """A numerical condition worth knowing (rank-deficient basis removed, loose residual)."""


class InputWarning(UserWarning):
    """An input accepted but without effect (a component no instance uses)."""


class FastPathWarning(UserWarning):
    """Generated code that runs, right, but not on cmsgen's fast path (a C kernel that cannot
    be used, an untested CasADi version); ``strict=True`` (``--strict``) makes it an error."""
