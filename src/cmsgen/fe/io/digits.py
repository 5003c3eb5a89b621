"""The precision a text file's numbers were written with: its significant digits.

    u = max(½ · 10^(1−d), 2⁻⁵³),   d = max over the file's values of the mantissa's digits

A value's digits are those its token writes, leading zeros excluded and trailing ones
included (``2.10000000000000000e+08``: 18; ``6.804e6``: 4; ``0.5``: 1). The longest mantissa
is the writer's format: ``%.6e`` writes 7 digits in every token, ``%.7g`` up to 7 (dropping
trailing zeros). The values themselves cannot tell it: a full-precision stiffness of round
numbers (E = 70e9 on a 2 m beam: 2.1e8, 6.804e6) reads like 4-digit text.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

__all__ = ["digits_precision", "mantissa_digits", "written_precision"]

_COMMENT = re.compile(rb"%[^\n]*")


def mantissa_digits(tokens: np.ndarray) -> np.ndarray:
    """d (n,): the significant digits each number token (bytes) writes (0 for a zero).

    Examples
    --------
    >>> mantissa_digits(np.array([b"2.10000000000000000e+08", b"-6.804E6", b"0.5",
    ...                           b"1.5D-3", b"0.0", b"120"])).tolist()
    [18, 4, 1, 2, 0, 3]
    """
    t = np.char.lower(np.asarray(tokens, dtype=bytes))
    for exponent in (b"e", b"d"):
        t = np.char.partition(t, exponent)[..., 0]
    t = np.char.lstrip(np.char.replace(np.char.lstrip(t, b"+-"), b".", b""), b"0")
    return np.char.str_len(t).astype(np.int64)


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
    of a text file (``%`` comments dropped): :func:`digits_precision` of their longest
    mantissa; 2⁻⁵³ for a file of zeros.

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
    tokens = _COMMENT.sub(b"", text).split()[width - 1::width]
    if not tokens:
        return 2.0 ** -53
    return digits_precision(int(mantissa_digits(np.array(tokens)).max()))
