"""Symbolic direction-cosine and angular-velocity matrices of the 24 Euler sequences.

For a sequence ``"abc"`` and angles ``φ = (θ1, θ2, θ3)`` (thesis eq. B-4)

    body form:   C = R_a(θ1) R_b(θ2) R_c(θ3)      (rotations about the moving axes)
    space form:  C = R_c(θ3) R_b(θ2) R_a(θ1)      (rotations about the fixed axes)

with ``v_parent = C v_child``.  The angular velocity of the child frame (eq. B-5:
``[ω×] = Cᵀ Ċ`` in child components) is linear in the rates (eqs. B-8, IV-3)

    ω_child = E_b(φ) φ̇,        ω_parent = C ω_child = E_s(φ) φ̇.

The matrices are derived once with sympy (:func:`sympy_dcm`, :func:`sympy_rate_matrix`) and
turned into CasADi expressions by :func:`casadi_dcm` and :func:`casadi_rate_matrix` through
``sympy.lambdify``.  Their small-angle limits (Table B-1) are ``C → I`` and
``E → E(0) = [e_a e_b e_c]`` (eq. B-9: the identity, up to the order of the axes; singular for
the proper Euler sequences, whose first and third axes coincide).
"""

from __future__ import annotations

from functools import cache

import casadi as ca
import numpy as np
import sympy

from cmsgen.geometry.rotations import SEQUENCES

__all__ = [
    "TABLE_B1",
    "casadi_dcm",
    "casadi_rate_matrix",
    "small_angle_rate_matrix",
    "sympy_dcm",
    "sympy_rate_matrix",
]

_AXIS = {"x": 0, "y": 1, "z": 2}

#: Table B-1: (system, kinematics) -> (rotation matrix C, matrix E, equations of motion).
TABLE_B1: dict[tuple[str, str], tuple[str, str, str]] = {
    ("single body", "large angle arbitrary rotation"): ("nonlinear", "nonlinear", "nonlinear"),
    ("single body", "large angle planar rotation"): ("identity", "identity", "linear"),
    ("single body", "small angle arbitrary rotation"): ("identity", "identity", "linear"),
    ("articulating", "large angle arbitrary relative rotations"):
        ("nonlinear", "nonlinear", "nonlinear"),
    ("articulating", "large angle planar relative rotations"):
        ("nonlinear", "identity", "nonlinear"),
    ("articulating", "small angle arbitrary relative rotations"):
        ("identity", "identity", "linear"),
}


def _check(sequence: str) -> None:
    if sequence not in SEQUENCES:
        raise ValueError(f"unknown Euler sequence {sequence!r}; expected one of {SEQUENCES}")


def _elementary(axis: str, angle: sympy.Expr) -> sympy.Matrix:
    c, s = sympy.cos(angle), sympy.sin(angle)
    i = _AXIS[axis]
    j, k = (i + 1) % 3, (i + 2) % 3
    r = sympy.zeros(3, 3)
    r[i, i] = 1
    r[j, j] = c
    r[k, k] = c
    r[j, k] = -s
    r[k, j] = s
    return r


def _unit(axis: str) -> sympy.Matrix:
    e = sympy.zeros(3, 1)
    e[_AXIS[axis]] = 1
    return e


_ANGLES = sympy.symbols("theta1:4", real=True)


@cache
def sympy_dcm(sequence: str, body: bool = True) -> sympy.Matrix:
    """Direction-cosine matrix C(θ1, θ2, θ3) (3, 3) in sympy, eq. B-4.

    The symbols are ``theta1``, ``theta2``, ``theta3`` (real).

    Examples
    --------
    >>> sympy_dcm("zyx")[2, 0]
    -sin(theta2)
    """
    _check(sequence)
    mats = [_elementary(a, t) for a, t in zip(sequence, _ANGLES, strict=True)]
    if not body:
        mats = mats[::-1]
    return sympy.ImmutableMatrix(mats[0] * mats[1] * mats[2])


@cache
def sympy_rate_matrix(sequence: str, body: bool = True, frame: str = "child") -> sympy.Matrix:
    """Angular-velocity matrix E(φ) (3, 3) in sympy: ω = E(φ) φ̇ (eqs. B-8, IV-3).

    ``frame="child"`` gives the components of ω in the rotated (child, body) frame,
    ``frame="parent"`` in the reference (parent, space) frame; ``E_parent = C E_child``.

    Examples
    --------
    >>> sympy_rate_matrix("xyz")[:, 2].T
    Matrix([[0, 0, 1]])
    """
    _check(sequence)
    if frame not in ("child", "parent"):
        raise ValueError(f"frame must be 'child' or 'parent', got {frame!r}")
    r = [_elementary(a, t) for a, t in zip(sequence, _ANGLES, strict=True)]
    e = [_unit(a) for a in sequence]
    if body and frame == "child":        # C = R1 R2 R3
        cols = [r[2].T * r[1].T * e[0], r[2].T * e[1], e[2]]
    elif body:
        cols = [e[0], r[0] * e[1], r[0] * r[1] * e[2]]
    elif frame == "parent":              # C = R3 R2 R1
        cols = [r[2] * r[1] * e[0], r[2] * e[1], e[2]]
    else:
        cols = [e[0], r[0].T * e[1], r[0].T * r[1].T * e[2]]
    em = sympy.Matrix.hstack(*cols)
    return sympy.ImmutableMatrix(em.applyfunc(sympy.expand))


def _to_casadi(mat: sympy.Matrix, angles: ca.SX | ca.MX) -> ca.SX | ca.MX:
    f = sympy.lambdify(_ANGLES, mat.tolist(),
                       modules=[{"sin": ca.sin, "cos": ca.cos}, "math"])
    rows = f(angles[0], angles[1], angles[2])
    return ca.vertcat(*[ca.horzcat(*row) for row in rows])


def casadi_dcm(sequence: str, angles: ca.SX | ca.MX, body: bool = True) -> ca.SX | ca.MX:
    """CasADi direction-cosine matrix C(φ) (3, 3) generated from :func:`sympy_dcm`.

    Examples
    --------
    >>> phi = ca.SX.sym("phi", 3)
    >>> C = ca.Function("C", [phi], [casadi_dcm("zyx", phi)])
    >>> np.round(np.array(C([np.pi / 2, 0, 0])) @ [1.0, 0.0, 0.0], 12) + 0.0
    array([0., 1., 0.])
    """
    return _to_casadi(sympy_dcm(sequence, body), angles)


def casadi_rate_matrix(sequence: str, angles: ca.SX | ca.MX, body: bool = True,
                       frame: str = "child") -> ca.SX | ca.MX:
    """CasADi angular-velocity matrix E(φ) (3, 3), ω = E φ̇, from :func:`sympy_rate_matrix`.

    Examples
    --------
    >>> phi = ca.SX.sym("phi", 3)
    >>> E = ca.Function("E", [phi], [casadi_rate_matrix("zyx", phi)])
    >>> (np.array(E([0, 0, 0])) + 0.0).tolist()
    [[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]]
    """
    return _to_casadi(sympy_rate_matrix(sequence, body, frame), angles)


def small_angle_rate_matrix(sequence: str) -> np.ndarray:
    """Small-angle limit E(0) = [e_a e_b e_c] (3, 3) of either form (eq. B-9, Table B-1).

    Then ``C(φ) ≈ I + [(E(0) φ)×]`` and ``ω ≈ E(0) φ̇``: the identity for ``"xyz"``, a
    permutation for the other Tait-Bryan sequences, singular for proper Euler sequences.

    Examples
    --------
    >>> small_angle_rate_matrix("xyz").tolist()
    [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
    """
    _check(sequence)
    e = np.zeros((3, 3))
    for col, axis in enumerate(sequence):
        e[_AXIS[axis], col] = 1.0
    return e
