"""Where a count of modes may cut a spectrum: between roots, never inside one.

A truncation to the k lowest modes of (K, M) (``frf --modal K``, ``ss --truncate K``) is
defined only when the k kept modes hold whole roots:

    k = n,  or  λ_k and λ_{k+1} are not one root,   |λ_{k+1} − λ_k| > SPLIT_RTOL λ_k

(:data:`~cmsgen.modes.normal.SPLIT_RTOL`, as the component mode sets count), the r rigid-body
modes (λ = 0) being one root: k ≥ r. Inside a root the kept columns are one direction of its
eigenspace, the one the eigensolver happened to return, and the truncated model depends on it
(a tube's y/z bending pair: a response in z from the y mode; a part of the six rigid motions:
any low-frequency response). Such a count is refused, naming the nearest whole counts.
"""

from __future__ import annotations

import numpy as np

from cmsgen.errors import InputError
from cmsgen.modes.normal import SPLIT_RTOL

__all__ = ["check_mode_cut", "root_of"]


def _same_root(lo: float, hi: float) -> bool:
    if lo == 0.0:
        return hi == 0.0
    return abs(hi - lo) <= SPLIT_RTOL * abs(lo)


def root_of(eigenvalues: np.ndarray, index: int) -> tuple[int, int]:
    """``(a, b)``: the modes ``a … b − 1`` (0-based) of the root holding mode ``index``.

    ``eigenvalues`` ascending, the rigid-body ones exactly 0.

    Examples
    --------
    >>> root_of(np.array([0.0, 0.0, 4.0, 4.0, 9.0]), 3)
    (2, 4)
    """
    lam = np.asarray(eigenvalues, dtype=float)
    a = b = int(index)
    while a > 0 and _same_root(lam[a - 1], lam[a]):
        a -= 1
    while b + 1 < lam.size and _same_root(lam[b], lam[b + 1]):
        b += 1
    return a, b + 1


def check_mode_cut(eigenvalues: np.ndarray, count: int, key: str) -> None:
    """Refuse a truncation to the ``count`` lowest modes that ends inside a repeated root:

        λ_count and λ_count+1 one root (module docstring)

    with an :class:`~cmsgen.errors.InputError` keyed ``key`` that names the root and the
    nearest counts that hold it whole. ``eigenvalues`` (n,): all of the model's, ascending,
    the rigid-body ones exactly 0.

    Examples
    --------
    >>> lam = np.array([0.0, 0.0, 4.0, 4.0, 9.0])
    >>> check_mode_cut(lam, 4, "modal")
    >>> check_mode_cut(lam, 3, "modal")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: modal: 3 modes end inside a repeated root (modes 3 to 4, ...
    >>> check_mode_cut(lam, 1, "modal")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: modal: 1 modes end inside the 2 rigid-body modes ...; keep 2 ...
    """
    lam = np.asarray(eigenvalues, dtype=float)
    if not 1 <= count < lam.size or not _same_root(lam[count - 1], lam[count]):
        return
    a, b = root_of(lam, count - 1)
    whole = " or ".join(str(k) for k in (a, b) if k >= 1)
    if lam[a] == 0.0:
        raise InputError(f"{count} modes end inside the {b} rigid-body modes (one root at 0 Hz, "
                         "of which any basis is as good: the response to any part of it depends "
                         f"on the basis the solver returned); keep {b} modes or more", key=key)
    hz = np.sqrt(lam[a]) / (2.0 * np.pi)
    spread = (lam[b - 1] - lam[a]) / lam[a]
    raise InputError(f"{count} modes end inside a repeated root (modes {a + 1} to {b}, "
                     f"{hz:.4g} Hz, agree to {spread:.1e}): the kept ones are an arbitrary part "
                     "of its eigenspace, the one the solver returned, and the response depends "
                     f"on it; keep {whole} modes (whole roots)", key=key)
