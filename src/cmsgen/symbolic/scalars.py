"""The array operations of one scalar type: numpy floats, CasADi SX or CasADi MX.

:mod:`cmsgen.symbolic.recursion` is written once against this small set (zeros, constants,
concatenation, products, gathers, the direction-cosine and rate matrices of
:mod:`cmsgen.symbolic.rotations`, [r×]); :func:`backend` picks the set from the type of an
argument. numpy vectors are 1-D (k,), CasADi vectors columns (k, 1).
"""

from __future__ import annotations

from functools import cache
from typing import Any

import casadi as ca
import numpy as np

__all__ = ["Scalars", "backend", "body_function_name", "body_tag", "skew"]


def body_tag(index: int) -> str:
    """``b<index>``: the part of an internal CasADi function name that tells body ``index``
    apart (:func:`body_function_name`).

    Examples
    --------
    >>> body_tag(12)
    'b12'
    """
    return f"b{int(index)}"


def body_function_name(kind: str, index: int) -> str:
    """The name of the CasADi function ``kind`` of body ``index``: ``<kind>_b<index>``.

    The body's index, not its instance name: the loader accepts instance names (``c-2``,
    ``arm__x``, ``_arm``) that CasADi refuses as function names (a letter first, then letters,
    digits and single underscores). ``kind`` is a letter-led identifier without ``__``, so the
    name is always valid, and distinct bodies get distinct names.

    Parameters
    ----------
    kind : str
        What the function computes (``"jmap"``, ``"mass"``, ``"mgrad"``).
    index : int
        The body's position in the model's tree.

    Returns
    -------
    str
        A valid CasADi function name.

    Examples
    --------
    >>> body_function_name("jmap", 3)
    'jmap_b3'
    >>> _ = ca.Function(body_function_name("mass", 0), [ca.SX.sym("x")], [1])
    """
    return f"{kind}_{body_tag(index)}"


@cache
def _numpy_rotation(kind: str, sequence: str):
    import sympy  # on first use: the numeric synthesis never needs it (import time)

    from cmsgen.symbolic.rotations import sympy_dcm, sympy_rate_matrix

    mat = sympy_dcm(sequence) if kind == "dcm" else sympy_rate_matrix(sequence)
    return sympy.lambdify(sympy.symbols("theta1:4", real=True), mat, modules="numpy")


class Scalars:
    """numpy float arrays (the base class); :class:`_CasADi` overrides every operation."""

    zeros = staticmethod(lambda r, c: np.zeros((r, c)))
    vzeros = staticmethod(lambda n: np.zeros(n))
    const = staticmethod(lambda a: np.asarray(a, dtype=float))
    vector = staticmethod(lambda xs: np.array(xs, dtype=float))
    hcat = staticmethod(lambda xs: np.hstack(xs))
    block = staticmethod(lambda rows: np.block(rows))
    mm = staticmethod(lambda a, b: a @ b)
    take = staticmethod(lambda x, idx: x[np.asarray(idx, dtype=np.int64)])

    @staticmethod
    def dcm(sequence: str, a) -> np.ndarray:
        return np.array(_numpy_rotation("dcm", sequence)(*a), dtype=float)

    @staticmethod
    def rate(sequence: str, a) -> np.ndarray:
        return np.array(_numpy_rotation("rate", sequence)(*a), dtype=float)


class _CasADi(Scalars):
    """CasADi SX or MX (``kind``)."""

    def __init__(self, kind: type) -> None:
        self.kind = kind

    def zeros(self, r: int, c: int):
        return self.kind.zeros(r, c) if r * c else self.kind(r, c)

    def vzeros(self, n: int):
        return self.zeros(n, 1)

    const = staticmethod(ca.DM)
    vector = staticmethod(lambda xs: ca.vertcat(*xs))
    hcat = staticmethod(lambda xs: ca.horzcat(*xs))
    block = staticmethod(lambda rows: ca.vertcat(*[ca.horzcat(*r) for r in rows]))
    mm = staticmethod(ca.mtimes)
    take = staticmethod(lambda x, idx: x[[int(k) for k in idx]])
    @staticmethod
    def dcm(sequence: str, a):
        from cmsgen.symbolic.rotations import casadi_dcm

        return casadi_dcm(sequence, a)

    @staticmethod
    def rate(sequence: str, a):
        from cmsgen.symbolic.rotations import casadi_rate_matrix

        return casadi_rate_matrix(sequence, a)


_BACKENDS: dict[type, Scalars] = {ca.SX: _CasADi(ca.SX), ca.MX: _CasADi(ca.MX)}
_NUMPY = Scalars()


def backend(x: Any) -> Scalars:
    """The operations for the scalar type of ``x``: SX, MX, else numpy (arrays, DM, lists).

    Examples
    --------
    >>> backend(np.zeros(3)).zeros(2, 1).shape, backend(ca.SX.sym("q", 2)).zeros(2, 1).shape
    ((2, 1), (2, 1))
    """
    return _BACKENDS.get(type(x), _NUMPY)


def skew(ops: Scalars, r) -> Any:
    """[r×] (3, 3) in the scalar type of ``ops``: [r×] w = r × w.

    Examples
    --------
    >>> (skew(backend(None), np.array([1.0, 2.0, 3.0])) @ np.array([0.0, 0.0, 1.0])).tolist()
    [2.0, -1.0, 0.0]
    """
    return ops.block([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])
