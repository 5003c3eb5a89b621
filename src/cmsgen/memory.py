"""Memory estimates of a request, checked against the machine before the work starts.

An absurd size in an input (a Matrix Market header of 3e9 × 3e9, ``elements = 10**9`` in a
generator) must be refused at once with the estimate, not end in a ``MemoryError`` or a
machine brought to a halt. The estimates are deliberately simple upper-bound-like counts:

- a sparse matrix read from a file: ``3 (24 nnz + 8 (n + 1))`` bytes (COO triplets of 8-byte
  indices and values, then CSR, then the symmetrised copy);
- a dense (array) matrix: ``8 rows cols`` bytes;
- a frame model of ``e`` elements: ``2 · 144 e · (24 + 12)`` bytes (K and M, one 12 × 12
  block per element as COO triplets, then CSR);
- a block of ``e`` hexahedra: ``2 · 576 e · (24 + 12 + 8)`` bytes (K and M, one 24 × 24
  block per element as COO triplets, then CSR, and the element matrices themselves).

:func:`check_memory` refuses an estimate above the available memory (``MemAvailable`` of
``/proc/meminfo``, else the physical pages the OS reports).
"""

from __future__ import annotations

import os
from pathlib import Path

from cmsgen.errors import InputError

__all__ = [
    "available_memory",
    "check_memory",
    "dense_bytes",
    "format_bytes",
    "frame_bytes",
    "solid_bytes",
    "sparse_bytes",
]


def available_memory() -> int | None:
    """Bytes of memory available to a new allocation (None if the OS does not say).

    Examples
    --------
    >>> m = available_memory()
    >>> m is None or m > 0
    True
    """
    try:
        with open("/proc/meminfo", encoding="ascii") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        return int(os.sysconf("SC_AVPHYS_PAGES")) * int(os.sysconf("SC_PAGE_SIZE"))
    except (ValueError, OSError, AttributeError):
        return None


def format_bytes(n: float) -> str:
    """``n`` bytes in the largest binary unit below it, 3 significant figures.

    Examples
    --------
    >>> format_bytes(512), format_bytes(3 * 2**30), format_bytes(2.5e18)
    ('512 B', '3 GiB', '2.27e+06 TiB')
    """
    for unit, size in (("TiB", 2**40), ("GiB", 2**30), ("MiB", 2**20), ("KiB", 2**10)):
        if n >= size:
            return f"{n / size:.3g} {unit}"
    return f"{n:.0f} B"


def sparse_bytes(n: int, nnz: int) -> int:
    """Estimated peak bytes of reading an (n, n) sparse matrix of ``nnz`` stored entries.

    ``3 (24 nnz + 8 (n + 1))``.

    Examples
    --------
    >>> sparse_bytes(10, 100)
    7464
    """
    return 3 * (24 * int(nnz) + 8 * (int(n) + 1))


def dense_bytes(rows: int, cols: int) -> int:
    """Bytes of a dense float64 (rows, cols) array, ``8 rows cols``.

    Examples
    --------
    >>> dense_bytes(1000, 1000)
    8000000
    """
    return 8 * int(rows) * int(cols)


def frame_bytes(n_elements: int) -> int:
    """Estimated peak bytes of assembling K and M of a frame of ``n_elements`` elements.

    ``2 · 144 e · (24 + 12)``.

    Examples
    --------
    >>> frame_bytes(1000)
    10368000
    """
    return 2 * 144 * int(n_elements) * (24 + 12)


def solid_bytes(n_elements: int) -> int:
    """Estimated peak bytes of assembling K and M of ``n_elements`` 8-node hexahedra.

    ``2 · 576 e · (24 + 12 + 8)``.

    Examples
    --------
    >>> solid_bytes(1000)
    50688000
    """
    return 2 * 576 * int(n_elements) * (24 + 12 + 8)


def check_memory(n_bytes: int, what: str, *, file: str | Path | None = None,
                 key: str | None = None, available: int | None = None) -> None:
    """Refuse a request estimated at ``n_bytes`` bytes when more than the available memory.

    Parameters
    ----------
    n_bytes : int
        The estimate (see the module docstring).
    what : str
        What needs it, for the message ("a 3e+09 × 3e+09 matrix of 1e+06 entries").
    file, key : optional
        Where the size comes from, for the :class:`~cmsgen.errors.InputError`.
    available : int, optional
        Bytes available (default :func:`available_memory`).

    Examples
    --------
    >>> check_memory(10**6, "a small matrix", available=10**9)
    >>> check_memory(10**13, "10**9 elements", key="fe.elements", available=2**33)
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: fe.elements: 10**9 elements would need about 9.09 TiB of memory, \
more than the 8 GiB available
    """
    avail = available_memory() if available is None else available
    if avail is not None and n_bytes > avail:
        raise InputError(f"{what} would need about {format_bytes(n_bytes)} of memory, more "
                         f"than the {format_bytes(avail)} available", file=file, key=key)


def release_freed() -> bool:
    """Return the memory freed so far to the operating system (glibc ``malloc_trim``).

    Large arrays freed after a component's reduction may stay in the C heap (glibc raises its
    mmap threshold after each large free), so the next component's allocations would come on
    top of them in the resident set. True if the C library did so (False where it has no
    ``malloc_trim``: other libcs return large blocks themselves).

    Examples
    --------
    >>> isinstance(release_freed(), bool)
    True
    """
    import ctypes
    import ctypes.util

    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6")
        return bool(libc.malloc_trim(0))
    except (OSError, AttributeError):
        return False
