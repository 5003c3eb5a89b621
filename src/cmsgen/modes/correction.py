"""Correction terms of appendix A: keep a component attached at its inboard joint.

For each mode φ with displacement u_J and rotation θ_J at the inboard node J (position
p_J), the matching rigid-body motion about J is removed (eqs. A-7, A-14, A-24, A-25):

    φ' = φ − Φ_r(p_J) [u_J ; P θ_J],     P = F_L F_Lᵀ                   (6n, m)

where Φ_r(p_J) (6n, 6) are the rigid-body modes about J and F_L (3, k) the joint axes of
:attr:`~cmsgen.modes.interface.Interface.corrected_axes` — the locked ones, and the free
ones a later joint axis turns — so that φ' has zero translation and zero rotation about
those axes at J. A mode already zero there is unchanged; the strain energy φᵀKφ is
unchanged (K Φ_r = 0).
"""

from __future__ import annotations

import numpy as np

from cmsgen.fe.model import FEModel
from cmsgen.fe.rigid import rigid_body_modes
from cmsgen.modes.interface import Interface

__all__ = ["correct_inboard"]


def correct_inboard(fe: FEModel, joint: Interface, vectors: np.ndarray) -> np.ndarray:
    """Modes (6n, m) corrected so the inboard ``joint`` stays attached (appendix A).

    Examples
    --------
    >>> import scipy.sparse as sp
    >>> fe = FEModel(sp.identity(12, format="csr"), sp.identity(12, format="csr"),
    ...              np.array([1, 2]), np.array([[0.0, 0, 0], [1, 0, 0]]))
    >>> j = Interface(1, np.eye(3), (False, False, True), inboard=True)
    >>> v = np.zeros((12, 1)); v[5] = 1.0          # unit rz at the joint node
    >>> correct_inboard(fe, j, v)[6:12, 0].tolist()  # node 2 follows the rotation back
    [0.0, -1.0, 0.0, 0.0, 0.0, -1.0]
    """
    k = fe.node_index(joint.node)
    at_joint = vectors[6 * k: 6 * k + 6]
    axes = joint.corrected_axes
    amount = np.vstack([at_joint[:3], axes @ (axes.T @ at_joint[3:])])
    rigid = rigid_body_modes(fe.coords, fe.coords[k])
    rigid[fe.absent] = 0.0
    return vectors - rigid @ amount
