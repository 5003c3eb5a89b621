"""Direction-cosine matrices from Euler-angle sequences (numeric, numpy).

The nominal orientation of a child frame in its parent frame is ``v_parent = C v_child``
with, for a body (intrinsic) sequence ``"abc"`` and angles ``(θ1, θ2, θ3)``,

    C = R_a(θ1) R_b(θ2) R_c(θ3)                                     (thesis eq. B-4, body form)

where ``R_x``, ``R_y``, ``R_z`` are the elementary rotations of a frame about its own axes.
The space (extrinsic) form of the same sequence multiplies in the reverse order.
The symbolic forms (CasADi, sympy) live in :mod:`cmsgen.symbolic`.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from cmsgen.errors import InputError

__all__ = ["SEQUENCES", "check_rotation", "dcm", "elementary", "gimbal_axes", "is_rotation"]

#: The 12 Euler sequences: 6 Tait-Bryan (three distinct axes) and 6 proper Euler.
SEQUENCES: tuple[str, ...] = (
    "xyz", "xzy", "yxz", "yzx", "zxy", "zyx",
    "xyx", "xzx", "yxy", "yzy", "zxz", "zyz",
)

_AXIS = {"x": 0, "y": 1, "z": 2}


def elementary(axis: str, angle: float) -> np.ndarray:
    """Rotation matrix (3, 3) of a frame turned by ``angle`` (rad) about its ``axis``.

    Examples
    --------
    >>> np.round(elementary("z", np.pi / 2) @ [1.0, 0.0, 0.0], 12)
    array([0., 1., 0.])
    """
    c, s = np.cos(angle), np.sin(angle)
    i = _AXIS[axis]
    j, k = (i + 1) % 3, (i + 2) % 3
    r = np.zeros((3, 3))
    r[i, i] = 1.0
    r[j, j] = c
    r[k, k] = c
    r[j, k] = -s
    r[k, j] = s
    return r


def dcm(sequence: str, angles: Sequence[float], *, degrees: bool = True,
        body: bool = True) -> np.ndarray:
    """Direction-cosine matrix C (3, 3) of an Euler sequence, ``v_parent = C v_child``.

    Parameters
    ----------
    sequence : str
        One of :data:`SEQUENCES`, e.g. ``"zyx"``.
    angles : sequence of 3 floats
        The three successive angles.
    degrees : bool
        Angles in degrees (default) or radians.
    body : bool
        Body (intrinsic, default) or space (extrinsic) rotations.

    Examples
    --------
    >>> C = dcm("zyx", [90, 0, 0])
    >>> np.round(C @ [1.0, 0.0, 0.0], 12)
    array([0., 1., 0.])
    """
    if sequence not in SEQUENCES:
        raise ValueError(f"unknown Euler sequence {sequence!r}; expected one of {SEQUENCES}")
    a = np.asarray(angles, dtype=float)
    if a.shape != (3,):
        raise ValueError(f"angles: expected 3 values, got {a.shape}")
    if degrees:
        a = np.deg2rad(a)
    mats = [elementary(ax, th) for ax, th in zip(sequence, a, strict=True)]
    if not body:
        mats = mats[::-1]
    return mats[0] @ mats[1] @ mats[2]


def is_rotation(c: np.ndarray, tol: float = 1e-10) -> bool:
    """True if ``c`` is a proper rotation matrix (orthonormal, det = +1).

    Examples
    --------
    >>> is_rotation(dcm("xyz", [10, 20, 30]))
    True
    """
    c = np.asarray(c, dtype=float)
    return bool(
        c.shape == (3, 3)
        and np.allclose(c.T @ c, np.eye(3), atol=tol)
        and abs(np.linalg.det(c) - 1.0) < tol
    )


def check_rotation(a: object, key: str, tol: float = 1e-9) -> np.ndarray:
    """``a`` as a (3, 3) array if it is a proper rotation, AᵀA = I and det A = +1 to ``tol``
    (round-off, or 10 written digits), else :class:`InputError` keyed ``key``.

    A frame that is not (2 I as an export's CD frame wrote the arm with 4 × its mass,
    3.2572 kg instead of 0.8143 kg) changes what it transforms.

    Examples
    --------
    >>> check_rotation(2 * np.eye(3), "cd_frame")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: cd_frame: must be ... rotation ..., got max |AᵀA − I| = 3, det 8...
    """
    try:
        c = np.asarray(a, dtype=float)
    except (TypeError, ValueError):
        c = None
    if c is None or not is_rotation(c, tol=tol):
        what = (repr(a) if c is None else f"shape {c.shape}" if c.shape != (3, 3)
                else "non-finite entries" if not np.all(np.isfinite(c)) else
                f"max |AᵀA − I| = {np.abs(c.T @ c - np.eye(3)).max():.3g}, "
                f"det {np.linalg.det(c):.6g}")
        raise InputError(f"must be a 3 x 3 proper rotation (orthonormal columns, det +1) to "
                         f"{tol:g}, got {what}: another frame would change the mass and "
                         "stiffness it transforms", key=key)
    return c


def gimbal_axes(angles: Sequence[float], *, degrees: bool = True) -> np.ndarray:
    """Directions G (3, 3), in the child frame, of the three axes of an x → y → z gimbal.

        C(α) = R_x(α_x) R_y(α_y) R_z(α_z),   ω_child = G α̇,
        G = [ (R_y R_z)ᵀ e_x,  R_zᵀ e_y,  e_z ]

    The joint of a child (thesis eq. III-13 with the body sequence ``"xyz"``) turns about x
    fixed in the parent, then y, then z fixed in the child: column k is the unit axis about
    which angle k turns the child at ``angles`` (α_x, α_y, α_z). At rest G = I; turning a later
    axis moves the earlier ones in the child frame (``G[:, 0]`` leaves e_x when α_y ≠ 0).

    Examples
    --------
    After 90° about y, x (fixed in the parent) is the child's z:

    >>> g = gimbal_axes([0.0, 90.0, 0.0])
    >>> (g.round(12) + 0.0).tolist()
    [[0.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 0.0, 1.0]]
    """
    a = np.asarray(angles, dtype=float)
    if a.shape != (3,):
        raise ValueError(f"angles: expected 3 values, got {a.shape}")
    if degrees:
        a = np.deg2rad(a)
    ry, rz = elementary("y", a[1]), elementary("z", a[2])
    return np.column_stack([(ry @ rz).T[:, 0], rz.T[:, 1], np.array([0.0, 0.0, 1.0])])

