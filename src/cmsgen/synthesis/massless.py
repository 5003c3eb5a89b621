"""Massless directions of the low-order model, which explicit equations of motion cannot carry.

A component of point masses without rotary inertia (a lumped-mass stick model: a line of
masses twisting about its own axis) gives model D coordinates, or combinations of them, that
carry no mass: M v = 0 for some v ≠ 0. Its eigen-solution and its frequency response
condense them statically (:func:`~cmsgen.analysis.condensed_eigen.condensed_eigh`), which is
exact: they only add infinite eigenvalues. Explicit equations of motion q̈ = M⁻¹ (f − K q −
C q̇) — the state-space form x = [q; q̇] of ``ss``, the generated C dynamics and the FMU —
cannot: a massless direction is an algebraic equation, not a state. :func:`require_mass`
refuses them there, naming the directions (found as :func:`~cmsgen.analysis.condensed_eigen.
singular_mass` finds them: the null space of the Jacobi-scaled M, massless rows first).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from cmsgen.analysis.condensed_eigen import massless_tol, singular_mass
from cmsgen.errors import ModelError, file_prefix
from cmsgen.synthesis.reduced import ReducedModel

__all__ = ["massless_directions", "require_mass"]

#: Coordinates named in one direction, largest first; the rest are counted.
NAMED = 3
#: A coordinate is part of a direction when its share is at least this of the largest.
SHARE = 0.1


def massless_directions(mass: np.ndarray, labels: Sequence[str]) -> list[str]:
    """The massless directions of a dense M (n, n), each written as its main coordinates
    (``labels``, the largest share first; those of at least ``SHARE`` of the largest, the
    shares taken on the Jacobi-scaled M, where each coordinate's own mass is its unit).

    Examples
    --------
    >>> m = np.diag([1.0, 0.0, 2.0])
    >>> massless_directions(m, ["a", "b", "c"])
    ['b']
    >>> massless_directions(np.array([[0.5, 0.5], [0.5, 0.5]]), ["a", "b"])
    ['a − b']
    >>> massless_directions(np.eye(2), ["a", "b"])
    []
    """
    m = 0.5 * (np.asarray(mass, dtype=float) + np.asarray(mass, dtype=float).T)
    d = np.diag(m)
    tol = massless_tol(d.size)
    zero = d <= tol * max(float(d.max(initial=0.0)), 1e-300)
    out = [labels[i] for i in np.flatnonzero(zero)]
    keep = np.flatnonzero(~zero)
    if keep.size:
        s = 1.0 / np.sqrt(d[keep])
        w, v = np.linalg.eigh(s[:, None] * m[np.ix_(keep, keep)] * s[None, :])
        for k in np.flatnonzero(w <= tol * max(float(w[-1]), 1e-300)):
            x = v[:, k]              # shares by mass: each coordinate's own mass a unit
            x = x / x[np.argmax(np.abs(x))]
            main = np.argsort(-np.abs(x), kind="stable")
            main = [j for j in main if abs(x[j]) >= SHARE][:NAMED + 1]
            terms = [labels[keep[j]] if not parts else
                     f"{'−' if x[j] < 0 else '+'} {labels[keep[j]]}"
                     for parts, j in enumerate(main[:NAMED])]
            more = " …" if len(main) > NAMED else ""
            out.append(" ".join(terms) + more)
    return out


def require_mass(model: ReducedModel, what: str, names: Sequence[str] | None = None) -> None:
    """Refuse model D for ``what`` (the export that needs M invertible) when its mass matrix
    has massless directions: a :class:`~cmsgen.errors.ModelError` naming them by ``names``
    (default model D's labels; an export passes the names its states carry), exit status 2
    on the command line. A regular M passes.

    Examples
    --------
    >>> from pathlib import Path
    >>> from cmsgen.model.loader import load_structure
    >>> from cmsgen.synthesis.reduced import synthesise
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "timoshenko_beam.toml")
    >>> require_mass(synthesise(s), "the state-space model")
    """
    if not singular_mass(model.mass):
        return
    dirs = massless_directions(model.mass, model.labels if names is None else names)
    shown = "; ".join(dirs[:4]) + (f"; and {len(dirs) - 4} more" if len(dirs) > 4 else "")
    raise ModelError(f"{file_prefix(model.structure.path)}{what} needs the low-order mass "
                     f"matrix invertible, and {len(dirs)} direction(s) of its coordinates carry "
                     f"no mass: {shown} (point masses without rotary inertia, e.g. a line of "
                     "them twisting about its axis). eig and frf condense them; give those "
                     "nodes rotary inertia to export the equations of motion")
