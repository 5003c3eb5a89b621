"""Validation helpers shared by every module.

One helper, :func:`check_shape`, names the matrix, the expected and the actual shape.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from cmsgen.errors import ModelError

__all__ = ["check_finite", "check_shape", "check_square"]


def check_shape(name: str, array: object, expected: Sequence[int | None]) -> None:
    """Raise :class:`ModelError` unless ``array.shape`` matches ``expected``.

    ``None`` in ``expected`` matches any length along that axis.

    Parameters
    ----------
    name : str
        Name of the array in the message, e.g. ``"K"``.
    array : array_like or sparse matrix
        Anything with a ``shape``.
    expected : sequence of int or None
        The expected shape.

    Examples
    --------
    >>> check_shape("M", np.zeros((6, 6)), (6, 6))
    >>> check_shape("M", np.zeros((5, 6)), (6, None))
    Traceback (most recent call last):
    ...
    cmsgen.errors.ModelError: M: expected shape (6, *), got (5, 6)
    """
    shape = tuple(getattr(array, "shape", np.shape(array)))
    ok = len(shape) == len(expected) and all(
        e is None or s == e for s, e in zip(shape, expected, strict=False)
    )
    if not ok:
        exp = "(" + ", ".join("*" if e is None else str(e) for e in expected)
        exp += ",)" if len(expected) == 1 else ")"
        raise ModelError(f"{name}: expected shape {exp}, got {shape}")


def check_square(name: str, array: object, n: int | None = None) -> int:
    """Check that ``array`` is square (``n × n`` if given) and return its order.

    Examples
    --------
    >>> check_square("K", np.eye(3))
    3
    """
    shape = tuple(getattr(array, "shape", np.shape(array)))
    if len(shape) != 2 or shape[0] != shape[1]:
        raise ModelError(f"{name}: expected a square matrix, got shape {shape}")
    if n is not None:
        check_shape(name, array, (n, n))
    return shape[0]


def check_finite(name: str, values: np.ndarray) -> None:
    """Raise :class:`ModelError` if ``values`` holds NaN or infinity.

    Examples
    --------
    >>> check_finite("x", np.array([1.0, np.nan]))
    Traceback (most recent call last):
    ...
    cmsgen.errors.ModelError: x: 1 non-finite value(s)
    """
    bad = int(np.count_nonzero(~np.isfinite(values)))
    if bad:
        raise ModelError(f"{name}: {bad} non-finite value(s)")
