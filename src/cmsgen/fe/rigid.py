"""Rigid-body modes and rigid-body mass matrices from node coordinates.

For a node at ``r`` relative to the reference point ``O``, a rigid motion with translation
``t`` and small rotation ``θ`` of ``O`` moves the node by

    u = t + θ × r = t − [r×] θ,        rotation = θ

so the rigid-body modes (6n, 6) stack, per node, ``[[I, −[r×]], [0, I]]``.
The rigid-body mass matrix about ``O`` is ``M_rr = Φ_rᵀ M Φ_r`` (6, 6) (thesis eq. II-4).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from cmsgen.validation import check_shape

__all__ = ["mass_properties", "rigid_body_mass", "rigid_body_modes", "skew"]


def skew(v: np.ndarray) -> np.ndarray:
    """Cross-product matrix [v×] (…, 3, 3) such that ``skew(a) @ b == a × b``.

    Examples
    --------
    >>> skew(np.array([1.0, 2.0, 3.0])) @ np.array([0.0, 0.0, 1.0])
    array([ 2., -1.,  0.])
    """
    v = np.asarray(v, dtype=float)
    s = np.zeros((*v.shape[:-1], 3, 3))
    s[..., 0, 1], s[..., 0, 2] = -v[..., 2], v[..., 1]
    s[..., 1, 0], s[..., 1, 2] = v[..., 2], -v[..., 0]
    s[..., 2, 0], s[..., 2, 1] = -v[..., 1], v[..., 0]
    return s


def rigid_body_modes(coords: np.ndarray, origin: np.ndarray | None = None) -> np.ndarray:
    """Rigid-body modes Φ_r (6n, 6) of nodes at ``coords`` (n, 3) about ``origin``.

    Columns: translations x, y, z then rotations about x, y, z through ``origin``.

    Examples
    --------
    >>> phi = rigid_body_modes(np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]]))
    >>> phi[6:9, 5] + 0.0    # rotation about z moves node 2 along +y
    array([0., 1., 0.])
    """
    xyz = np.asarray(coords, dtype=float)
    check_shape("coords", xyz, (None, 3))
    r = xyz - (np.zeros(3) if origin is None else np.asarray(origin, dtype=float))
    n = xyz.shape[0]
    phi = np.zeros((n, 6, 6))
    phi[:, 0:3, 0:3] = np.eye(3)
    phi[:, 3:6, 3:6] = np.eye(3)
    phi[:, 0:3, 3:6] = -skew(r)
    return phi.reshape(6 * n, 6)


def rigid_body_mass(mass: sp.spmatrix | np.ndarray, coords: np.ndarray,
                    origin: np.ndarray | None = None) -> np.ndarray:
    """Rigid-body mass matrix M_rr = Φ_rᵀ M Φ_r (6, 6) about ``origin`` (eq. II-4).

    Examples
    --------
    >>> M = np.diag([2.0] * 3 + [0.0] * 3)
    >>> rigid_body_mass(M, np.array([[1.0, 0.0, 0.0]]))[5, 5]   # m r² about z
    2.0
    """
    phi = rigid_body_modes(coords, origin)
    return phi.T @ (mass @ phi)


def mass_properties(mrr: np.ndarray) -> tuple[float, np.ndarray, np.ndarray]:
    """Total mass, centre of mass (3,) and inertia tensor about it (3, 3) from M_rr.

    With ``M_rr = [[m I, −m[c×]], [m[c×], J_O]]`` about O: ``c`` is the centre of mass
    relative to O and the inertia about the centre of mass is ``J_O + m [c×][c×]``.

    Examples
    --------
    >>> m, c, J = mass_properties(rigid_body_mass(np.diag([2.0] * 3 + [0.0] * 3),
    ...                                           np.array([[1.0, 0.0, 0.0]])))
    >>> m, c.tolist(), float(J[2, 2])
    (2.0, [1.0, 0.0, 0.0], 0.0)
    """
    m = float(np.trace(mrr[0:3, 0:3]) / 3.0)
    if m == 0.0:
        return 0.0, np.zeros(3), np.zeros((3, 3))
    s = mrr[3:6, 0:3] / m          # = [c×]
    c = np.array([s[2, 1] - s[1, 2], s[0, 2] - s[2, 0], s[1, 0] - s[0, 1]]) / 2.0
    cx = skew(c)
    j = mrr[3:6, 3:6] + m * cx @ cx
    return m, c, 0.5 * (j + j.T)
