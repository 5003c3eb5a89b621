"""The two-node 3-D Timoshenko beam element (vectorised over elements).

Local DOFs ``[ux uy uz rx ry rz]`` at node 1 then node 2, local x from node 1 to node 2.
Bending in the x–y plane (``uy``, ``rz``) uses ``Iz`` and ``Φy = 12 E Iz / (ky G A L²)``;
bending in the x–z plane (``uz``, ``ry``, with ``ry = −duz/dx``) uses ``Iy`` and
``Φz = 12 E Iy / (kz G A L²)``. Stiffness and consistent mass follow Przemieniecki (1968,
§5.6 and §11.3), i.e. the interdependent-interpolation element of Friedman & Kosmatka (1993):
exact static shape functions, translational and rotary inertia with their shear terms.
Torsion: ``GJ/L`` and rotary inertia ``ρ Ip L`` (``Ip = Iy + Iz``); axial: ``EA/L``, ``ρAL``.
"""

from __future__ import annotations

import numpy as np

from cmsgen.errors import ModelError

__all__ = ["element_rotations", "timoshenko_beam_matrices"]

#: Local rows of the x–y bending plane [uy1, rz1, uy2, rz2] and x–z plane [uz1, ry1, uz2, ry2].
_XY = np.array([1, 5, 7, 11])
_XZ = np.array([2, 4, 8, 10])
_SIGN_XZ = np.array([1.0, -1.0, 1.0, -1.0])


def _plane(L: np.ndarray, EI: np.ndarray, phi: np.ndarray, rhoA: np.ndarray,
           rhoI: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Bending stiffness and mass (ne, 4, 4) in the x–y convention [v1, θ1, v2, θ2]."""
    ne = L.size
    p, p2, L2 = phi, phi**2, L**2
    c = (EI / ((1.0 + p) * L**3))[:, None, None]
    k = np.empty((ne, 4, 4))
    k[:, 0] = np.stack([12 + 0 * L, 6 * L, -12 + 0 * L, 6 * L], axis=1)
    k[:, 1] = np.stack([6 * L, (4 + p) * L2, -6 * L, (2 - p) * L2], axis=1)
    k[:, 2] = -k[:, 0]
    k[:, 3] = np.stack([6 * L, (2 - p) * L2, -6 * L, (4 + p) * L2], axis=1)
    # translational inertia, rho A L / (1 + phi)^2
    a11 = 13 / 35 + 7 / 10 * p + p2 / 3
    a12 = (11 / 210 + 11 / 120 * p + p2 / 24) * L
    a13 = 9 / 70 + 3 / 10 * p + p2 / 6
    a14 = -(13 / 420 + 3 / 40 * p + p2 / 24) * L
    a22 = (1 / 105 + p / 60 + p2 / 120) * L2
    a24 = -(1 / 140 + p / 60 + p2 / 120) * L2
    mt = np.stack([a11, a12, a13, a14,
                   a12, a22, -a14, a24,
                   a13, -a14, a11, -a12,
                   a14, a24, -a12, a22], axis=1).reshape(ne, 4, 4)
    # rotary inertia, rho I / ((1 + phi)^2 L)
    b11 = 6 / 5 + 0 * L
    b12 = (1 / 10 - p / 2) * L
    b22 = (2 / 15 + p / 6 + p2 / 3) * L2
    b24 = (-1 / 30 - p / 6 + p2 / 6) * L2
    mr = np.stack([b11, b12, -b11, b12,
                   b12, b22, -b12, b24,
                   -b11, -b12, b11, -b12,
                   b12, b24, -b12, b22], axis=1).reshape(ne, 4, 4)
    d = (1.0 + p) ** 2
    m = (rhoA * L / d)[:, None, None] * mt + (rhoI / (d * L))[:, None, None] * mr
    return c * k, m


def timoshenko_beam_matrices(lengths: np.ndarray, E: np.ndarray, G: np.ndarray,
                             rho: np.ndarray, A: np.ndarray, Iy: np.ndarray, Iz: np.ndarray,
                             J: np.ndarray, ky: np.ndarray, kz: np.ndarray,
                             rotary: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """Local stiffness and consistent mass (ne, 12, 12) of 3-D Timoshenko beams.

    x–y plane, DOFs ``[uy1, rz1, uy2, rz2]``, ``Φ = 12 E Iz / (ky G A L²)``::

        K = E Iz / ((1+Φ) L³) [[12, 6L, −12, 6L], [6L, (4+Φ)L², −6L, (2−Φ)L²], …]
        M = ρAL/(1+Φ)² [13/35 + 7Φ/10 + Φ²/3, …] + ρ Iz/((1+Φ)² L) [6/5, (1/10 − Φ/2)L, …]

    (Przemieniecki eqs. 5.116 and 11.41); x–z plane likewise with ``Iy``, ``kz`` and the
    rotation sign reversed; axial ``EA/L [[1, −1], [−1, 1]]``, ``ρAL/6 [[2, 1], [1, 2]]``;
    torsion ``GJ/L`` and ``ρ Ip L/6 [[2, 1], [1, 2]]`` with ``Ip = Iy + Iz``.

    Parameters
    ----------
    lengths, E, G, rho, A, Iy, Iz, J, ky, kz : array_like, shape (ne,)
        Per-element length, moduli, density and section properties (scalars broadcast).
        ``ky = inf`` (or ``kz``) makes that bending plane shear-rigid.
    rotary : bool
        Keep the rotary inertia of bending (``ρ I`` terms); False with ``ky = kz = inf`` is
        the Euler–Bernoulli element (cubic Hermite stiffness and consistent mass). Torsional
        inertia ``ρ Ip`` stays either way.

    Returns
    -------
    K, M : ndarray, shape (ne, 12, 12)
        Local stiffness and mass matrices, symmetric.

    Examples
    --------
    >>> K, M = timoshenko_beam_matrices(2.0, 1.0, 0.5, 3.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0)
    >>> K.shape, float(K[0, 0, 0]), round(float(M[0, 0, 0]), 12)   # EA/L, rho A L / 3
    ((1, 12, 12), 0.5, 2.0)
    """
    L, E, G, rho, A, Iy, Iz, J, ky, kz = (
        np.atleast_1d(np.asarray(v, dtype=float))
        for v in np.broadcast_arrays(lengths, E, G, rho, A, Iy, Iz, J, ky, kz))
    if np.any(~(L > 0)):
        raise ModelError("timoshenko_beam_matrices: element lengths must be positive")
    ne = L.size
    K = np.zeros((ne, 12, 12))
    M = np.zeros((ne, 12, 12))
    two = np.array([[1.0, -1.0], [-1.0, 1.0]])
    cons = np.array([[2.0, 1.0], [1.0, 2.0]]) / 6.0
    for rows, stiff, mass in (((0, 6), E * A / L, rho * A * L),
                              ((3, 9), G * J / L, rho * (Iy + Iz) * L)):
        ix = np.ix_(rows, rows)
        K[:, ix[0], ix[1]] = stiff[:, None, None] * two
        M[:, ix[0], ix[1]] = mass[:, None, None] * cons
    for rows, inertia, k, sign in ((_XY, Iz, ky, None), (_XZ, Iy, kz, _SIGN_XZ)):
        phi = 12.0 * E * inertia / (k * G * A * L**2)
        kb, mb = _plane(L, E * inertia, phi, rho * A, rho * inertia * float(rotary))
        if sign is not None:
            s = sign[:, None] * sign[None, :]
            kb, mb = kb * s, mb * s
        ix = np.ix_(rows, rows)
        K[:, ix[0], ix[1]] = kb
        M[:, ix[0], ix[1]] = mb
    return K, M


def element_rotations(coords1: np.ndarray, coords2: np.ndarray,
                      reference: np.ndarray | None = None) -> np.ndarray:
    """Rotation matrices R (ne, 3, 3), ``u_local = R u_global``, rows = local axes.

    ``e_x = (x2 − x1)/|x2 − x1|``, ``e_z = e_x × r / |e_x × r|``, ``e_y = e_z × e_x``, with
    ``r`` (3,) or (ne, 3) the reference vector in the local x–y plane. Default: local z
    as close to global Z as possible (``r = Z × e_x``); for elements within 8° of Z,
    local z as close to global Y as possible (``r = Y × e_x``).

    Examples
    --------
    >>> R = element_rotations(np.zeros((1, 3)), np.array([[0.0, 2.0, 0.0]]))
    >>> R[0] + 0.0       # local x = Y, local y = -X, local z = Z
    array([[ 0.,  1.,  0.],
           [-1.,  0.,  0.],
           [ 0.,  0.,  1.]])
    """
    d = np.atleast_2d(np.asarray(coords2, float)) - np.atleast_2d(np.asarray(coords1, float))
    length = np.linalg.norm(d, axis=1)
    if np.any(~(length > 0)):
        raise ModelError(f"element_rotations: {int(np.sum(~(length > 0)))} element(s) of "
                         "zero length")
    ex = d / length[:, None]
    if reference is None:
        hint = np.where((np.abs(ex[:, 2]) < np.cos(np.radians(8.0)))[:, None],
                        np.array([0.0, 0.0, 1.0]), np.array([0.0, 1.0, 0.0]))
        ref = np.cross(hint, ex)
    else:
        ref = np.broadcast_to(np.asarray(reference, float), ex.shape)
    ez = np.cross(ex, ref)
    nz = np.linalg.norm(ez, axis=1)
    bad = ~(nz > 1e-8 * np.linalg.norm(ref, axis=1))
    if np.any(bad):
        raise ModelError(f"element_rotations: reference vector parallel to element "
                         f"{int(np.flatnonzero(bad)[0])} (or zero)")
    ez = ez / nz[:, None]
    ey = np.cross(ez, ex)
    return np.stack([ex, ey, ez], axis=1)
