"""Which of a model's rigid-body motions a frequency solve splits off: decided on their
energies, as ``eig`` decides a zero-energy mode (:mod:`cmsgen.analysis.zero_modes`).

With S (n, r) the M-orthonormal motions given as rigid (the written-down rigid-body motions of
model D, :func:`~cmsgen.synthesis.rigid_motion.rigid_columns`, and their image on the global FE
DOFs) and θ, C the Rayleigh–Ritz values and vectors of K on span(S) (Sᵀ K S C = C diag θ):

* |θ_i| within the bound δ_i = max((2π·RIGID_HZ)², η_i) of ``eig`` (η the round-off and the
  data's digits, :class:`NullPrecision`): S c_i is a rigid-body motion. Null to round-off
  already (θ_i ≤ the round-off of an exactly null vector's energy, and ‖K S‖ ≤ RIGID_NULL
  ‖K‖ ‖S‖) the split is exact as it is; else the motions of rounded data, made exactly null
  (:func:`~cmsgen.analysis.rigid_split.null_correction`) — whatever their relative residual:
  a 7-digit global FE with ‖K‖₁ ≈ 1e8 has residuals ≤ 8e-9 < RIGID_NULL on energies of 0.9 …
  1.3 rad²/s², which uncorrected put its response at 0.05 Hz 60 % low.
* θ_i > δ_i: not rigid (a soft spring to ground that the data resolve, 0.03 Hz on a 17-digit
  frame: ``eig`` counts 5 zero modes, and split off as a sixth rigid motion the response at
  0.002 Hz was −796 for 3.5). Only the null sub-space of span(S) is split off; the spring is
  left to the ordinary solve.
* θ_i < −δ_i: K is not positive semi-definite on them, refused.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

import numpy as np

from cmsgen.analysis.rigid_split import (
    RIGID_NULL,
    m_orthonormal,
    null_residual,
    symmetric_congruence,
)
from cmsgen.analysis.zero_modes import RIGID_HZ, roundoff, zero_bounds
from cmsgen.errors import ModelError

__all__ = ["NullPrecision", "RigidPart", "rigid_part"]


class NullPrecision(NamedTuple):
    """What a model's data resolve as zero energy on its rigid-body motions.

    Attributes
    ----------
    bound : callable
        Φ (n, k), M-normalised → η (k,) rad²/s²: the energy φᵀ K φ each may have and still
        be a zero-energy mode (``eig``'s bound, :func:`~cmsgen.synthesis.solve.eigen_roundoff`:
        round-off and the digits of imported data).
    loss : float
        The largest structural loss factor g of the model (D = Σ g_j K_j: its energy on a
        rigid motion at most g times K's).
    exact : callable, optional
        Φ → the round-off of the energy of exactly null vectors (default
        :func:`~cmsgen.analysis.zero_modes.roundoff` of K; for model D the round-off of forming
        K from its components): within it a motion is null already, not rounded.
    """

    bound: Callable[[np.ndarray], np.ndarray]
    loss: float = 0.0
    exact: Callable[[np.ndarray], np.ndarray] | None = None


class RigidPart(NamedTuple):
    """The rigid-body motions a solve splits off: ``basis`` (n, r₀) — the given motions when
    every one is rigid, else the null sub-space of their span (M-orthonormal) — and whether K
    and D are null on them only to the data's precision (``rounded``: to be made exactly
    null)."""

    basis: np.ndarray
    rounded: bool


def rigid_part(stiffness, structural, mass, rigid: np.ndarray, precision: NullPrecision
               ) -> RigidPart:
    """The rigid part of ``rigid`` (n, r) for K (``stiffness``) and D (``structural``,
    optional): the module docstring's classification on the Ritz energies of K.

    Raises :class:`~cmsgen.errors.ModelError` when K's energy on a motion is below −δ (not
    positive semi-definite), or D's on the rigid ones above g (``precision.loss``) times δ.

    Examples
    --------
    A free pair of unit masses whose spring was written with 3 digits (energy 5e-4 on the
    rigid motion, within a bound of 1e-3: rigid, rounded), then held to ground by a spring
    of 0.01 that the data resolve (energy 5e-3: flexible, nothing split off):

    >>> k = np.array([[1.0, -1.0005], [-1.0005, 1.0]]); m = np.eye(2)
    >>> bound = NullPrecision(lambda v: np.full(v.shape[1], 1e-3))
    >>> part = rigid_part(k, None, m, np.ones((2, 1)), bound)
    >>> part.basis.tolist(), part.rounded
    ([[1.0], [1.0]], True)
    >>> rigid_part(k + np.diag([0.0105, 0.0]), None, m, np.ones((2, 1)), bound).basis.shape
    (2, 0)
    """
    r = np.asarray(rigid, dtype=float).reshape(mass.shape[0], -1)
    s = m_orthonormal(r, mass)
    theta, c = np.linalg.eigh(symmetric_congruence(stiffness, s))
    v = s @ c
    allowed = zero_bounds(theta, RIGID_HZ, precision.bound(v))
    worst = int(np.argmin(theta + allowed))
    if theta[worst] < -allowed[worst]:
        raise ModelError("the stiffness is not positive semi-definite on the rigid-body "
                         f"motions: its energy on them reaches {theta[worst]:.3g}, below the "
                         f"-{allowed[worst]:.3g} its data resolve as zero")
    keep = theta <= allowed
    if not keep.all():                        # only the null sub-space of span(S) is rigid
        r = s = v[:, keep]
        theta, v, allowed = theta[keep], v[:, keep], allowed[keep]
    if not keep.any():
        return RigidPart(r, False)
    exact = roundoff(stiffness, v) if precision.exact is None else precision.exact(v)
    rounded = bool(np.any(np.abs(theta) > exact)) or null_residual(stiffness, r) > RIGID_NULL
    if structural is not None:
        energy = np.linalg.eigvalsh(symmetric_congruence(structural, s))
        null = roundoff(structural, v).max() + precision.loss * float(exact.max())
        limit = max(precision.loss * float(allowed.max()), null)
        if float(np.abs(energy).max()) > limit:
            raise ModelError("the rigid-body motions are not null vectors of the structural "
                             f"damping: its energy on them reaches {np.abs(energy).max():.3g}"
                             f", above the {limit:.3g} its data resolve as zero: they are not "
                             "rigid")
        rounded = (rounded or float(np.abs(energy).max()) > null
                   or null_residual(structural, r) > RIGID_NULL)
    return RigidPart(r, rounded)
