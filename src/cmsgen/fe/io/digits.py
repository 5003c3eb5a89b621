"""The precision a text file's numbers were written with: its significant digits.

    u = max(½ · 10^(1−d), 2⁻⁵³),   d = max(the most digits a value carries, W)

A value's digits are those its token writes, leading zeros excluded and trailing ones
included (``2.10000000000000000e+08``: 18; ``6.804e6``: 4; ``0.5``: 1); the digits it
carries leave out the trailing zeros (``2.1e8`` and ``2.100000e+08`` both carry 2). The
most a value carries is a lower bound of the writer's digits, and is them for ``%g`` and
``repr`` writers, which drop trailing zeros; a fixed writer (``%.16e``) shows its width W
in the tokens that end in zeros, which are many where values are round: W counts when at
least 2 tokens, and a tenth of the nonzero ones, write it. The values themselves cannot
tell it: a full-precision stiffness of round numbers (E = 70e9 on a 2 m beam: 2.1e8,
6.804e6) reads like 2-digit text. Not the longest token: a value retyped in full
(``27165020.0`` in a ``%.6e`` file, ``repr``'s ``.0`` of a whole number) does not make a
7-digit file double precision (its rigid-body modes were refused as negative eigenvalues).
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

__all__ = ["carried_digits", "digits_precision", "mantissa_digits", "written_precision"]

_COMMENT = re.compile(rb"%[^\n]*")


def _significand(tokens: np.ndarray) -> np.ndarray:
    """Each token's mantissa digits: no sign, point, exponent or leading zeros (bytes)."""
    t = np.char.lower(np.asarray(tokens, dtype=bytes))
    for exponent in (b"e", b"d"):
        t = np.char.partition(t, exponent)[..., 0]
    return np.char.lstrip(np.char.replace(np.char.lstrip(t, b"+-"), b".", b""), b"0")


def mantissa_digits(tokens: np.ndarray) -> np.ndarray:
    """d (n,): the significant digits each number token (bytes) writes (0 for a zero).

    Examples
    --------
    >>> mantissa_digits(np.array([b"2.10000000000000000e+08", b"-6.804E6", b"0.5",
    ...                           b"1.5D-3", b"0.0", b"120"])).tolist()
    [18, 4, 1, 2, 0, 3]
    """
    return np.char.str_len(_significand(tokens)).astype(np.int64)


def carried_digits(tokens: np.ndarray) -> np.ndarray:
    """The significant digits each number token (bytes) carries: :func:`mantissa_digits`
    without the trailing zeros (0 for a zero).

    Examples
    --------
    >>> carried_digits(np.array([b"2.10000000000000000e+08", b"27165020.0", b"0.5"])).tolist()
    [2, 7, 1]
    """
    return np.char.str_len(np.char.rstrip(_significand(tokens), b"0")).astype(np.int64)


def digits_precision(d: int) -> float:
    """u = max(½ · 10^(1−d), 2⁻⁵³): the relative rounding of numbers of d digits.

    Examples
    --------
    >>> digits_precision(7), digits_precision(17) == 2.0 ** -53
    (5e-07, True)
    """
    return max(0.5 * 10.0 ** (1 - int(d)), 2.0 ** -53)


def written_precision(path: str | Path, skip: int, width: int) -> float:
    """u of the numbers in column ``width`` of every ``width`` tokens after ``skip`` lines
    of a text file (``%`` comments dropped): :func:`digits_precision` of the digits they
    were written with (module docstring); 2⁻⁵³ for a file of zeros.

    Examples
    --------
    >>> import tempfile, os
    >>> p = os.path.join(tempfile.mkdtemp(), "k.mtx")
    >>> _ = open(p, "w").write("%%MatrixMarket matrix coordinate real symmetric\\n"
    ...                        "2 2 2\\n1 1 2.100000e+08\\n2 1 -6.804000e+06 % spring\\n")
    >>> written_precision(p, 2, 3)
    5e-07
    """
    text = Path(path).read_bytes().split(b"\n", skip)[-1] if skip else Path(path).read_bytes()
    tokens = np.array(_COMMENT.sub(b"", text).split()[width - 1::width] or [b"0"])
    written, carried = mantissa_digits(tokens), carried_digits(tokens)
    nonzero = carried > 0
    if not np.any(nonzero):
        return 2.0 ** -53
    d = int(carried.max())
    # a fixed writer's width: the commonest one of the tokens that end in zeros, but not
    # repr's "NNN.0" of a whole number
    whole = np.char.endswith(np.char.lstrip(tokens, b"+-"), b".0") & (
        np.char.find(np.char.lower(tokens), b"e") < 0)
    padded = written[nonzero & (written > carried) & ~whole]
    if padded.size:
        counts = np.bincount(padded)
        w = int(np.flatnonzero(counts == counts.max())[-1])
        if counts[w] >= max(2, 0.1 * int(nonzero.sum())):
            d = max(d, w)
    return digits_precision(d)
