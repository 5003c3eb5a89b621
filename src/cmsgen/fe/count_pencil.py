"""The pencil a component's zero and negative eigenvalue counts are taken on.

K and M of the component's active DOFs and its rigid-body modes Φ_r (about the mean of its
nodes), then the massless DOFs condensed statically (:func:`~cmsgen.fe.condense.
massless_condensation`), so that the counts see exactly the finite eigenvalues:

    K_c = K_aa − K_ab K_bb⁻¹ K_ba,   M_c = M_aa,

and the threshold δ below which an eigenvalue counts as zero: the larger of the rigid-body
cut-off and round-off bound (:func:`~cmsgen.fe.zero_energy.zero_threshold`) and the bound of
the file's limited digits (:func:`~cmsgen.fe.zero_energy.zero_bound`). ``cmsgen check``
(:func:`cmsgen.fe.checks.check_fe`) and the reductions' stiffness check
(:func:`cmsgen.synthesis.stiffness_check.refuse_indefinite_stiffness`) count on it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from cmsgen.analysis.zero_modes import RIGID_HZ
from cmsgen.errors import ModelError
from cmsgen.fe.condense import Condensation, massless_condensation
from cmsgen.fe.model import FEModel
from cmsgen.fe.rigid import rigid_body_modes
from cmsgen.fe.zero_energy import zero_bound, zero_threshold

__all__ = ["CountPencil", "count_pencil"]


@dataclass(frozen=True)
class CountPencil:
    """(K, M) (n_a, n_a) of the active DOFs ``rows`` and Φ_r (n_a, 6); the condensed pencil
    and Φ_r on it (``condensation`` None when nothing could be condensed: then the same); δ."""

    rows: np.ndarray
    stiffness: sp.csr_matrix
    mass: sp.csr_matrix
    rigid: np.ndarray
    condensation: Condensation | None
    stiffness_c: sp.csr_matrix
    mass_c: sp.csr_matrix
    rigid_c: np.ndarray
    delta: float

    @property
    def rows_c(self) -> np.ndarray:
        """The component's matrix rows of the condensed pencil's DOFs."""
        return self.rows if self.condensation is None else self.rows[self.condensation.kept]


def count_pencil(fe: FEModel, rigid_hz: float = RIGID_HZ) -> CountPencil:
    """The :class:`CountPencil` of ``fe`` (module docstring).

    Examples
    --------
    >>> from cmsgen.fe.generators import build_generated
    >>> fe = build_generated({"generator": "beam", "length": 2.0, "elements": 4,
    ...                       "material": {"E": 7e10, "rho": 1000.0},
    ...                       "section": {"type": "general", "A": 1e-3, "Iy": 1e-8,
    ...                                   "Iz": 1e-8, "J": 2e-8}}, "fe")
    >>> p = count_pencil(fe)
    >>> p.stiffness_c.shape, p.rigid_c.shape, p.delta >= (2 * np.pi * 1e-3) ** 2
    ((30, 30), (30, 6), True)
    """
    act = fe.active_dofs
    k = fe.stiffness[act][:, act].tocsr()
    m = fe.mass[act][:, act].tocsr()
    origin = fe.coords.mean(axis=0) if fe.n_nodes else np.zeros(3)
    phi = rigid_body_modes(fe.coords, origin)[act]
    cond: Condensation | None
    try:        # counts on the massless-condensed pencil: exactly its finite eigenvalues
        cond = massless_condensation(k, m)
        k_c, m_c, phi_c = cond.stiffness, cond.mass, phi[cond.kept]
    except ModelError:
        k_c, m_c, phi_c, cond = k, m, phi, None
    # a file's limited digits put its rigid-body eigenvalues above round-off: count up to λ_d,
    # as every eigen-analysis of a model built from it does
    delta = max(zero_threshold(k_c, m_c, phi_c, rigid_hz), zero_bound(k, m, phi, fe.precision))
    return CountPencil(act, k, m, phi, cond, k_c, m_c, phi_c, delta)
