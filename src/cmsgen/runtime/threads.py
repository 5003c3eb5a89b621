"""How many threads the BLAS/LAPACK pools and cmsgen's own workers may use.

OpenBLAS starts one busy-waiting thread per core for every call. On the small dense problems
of component-mode synthesis (a 160 × 160 generalised ``eigh``, the assembly of the low-order
matrices, the supernodes of a sparse LU) the threads cost more than they save, and on a
machine with other work they wait for each other: 20–70 × slower. cmsgen therefore runs

* small dense work on one thread (:func:`small_dense`, a context manager and a decorator);
* dense work of order ``LARGE_DENSE`` or more on :func:`count` threads (:func:`for_size`);
* its own parallel work (frequency chunks of a direct FRF) on at most :func:`count` workers.

:func:`count` is ``--threads N`` or ``CMSGEN_THREADS`` (the option beats the variable), by
default the number of cores this process may run on. The command line calls
:func:`configure` once; the library on its own changes nothing until a context is entered.
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Iterator, Mapping

import scipy.linalg  # noqa: F401  (loads SciPy's own OpenBLAS, so that the limits reach it)
from threadpoolctl import threadpool_limits

from cmsgen.errors import InputError

__all__ = ["ENV", "LARGE_DENSE", "configure", "count", "explicit", "for_size", "limits",
           "parse_threads", "resolve", "small_dense"]

ENV = "CMSGEN_THREADS"
LARGE_DENSE = 2000          # dense order from which LAPACK's threads pay for themselves

_configured: int | None = None
_explicit: int | None = None        # the count when the option or CMSGEN_THREADS gave it


def parse_threads(text: str | int, where: str) -> int:
    """A thread count (an integer ≥ 1) from ``text``; ``where`` names the option or variable.

    Examples
    --------
    >>> parse_threads("4", "threads")
    4
    >>> parse_threads("0", "CMSGEN_THREADS")
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: CMSGEN_THREADS: must be an integer >= 1, got '0'
    """
    try:
        n = int(str(text).strip())
    except ValueError:
        n = 0
    if n < 1 or str(text).strip() != str(n):
        raise InputError(f"must be an integer >= 1, got {str(text)!r}", key=where)
    return n


def cores() -> int:
    """Cores this process may run on (its CPU affinity), at least 1.

    Examples
    --------
    >>> cores() >= 1
    True
    """
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover (not Linux)
        return max(1, os.cpu_count() or 1)


def resolve(option: str | int | None, environ: Mapping[str, str] | None = None) -> int:
    """The thread count: ``option`` (``--threads``) if given, else ``CMSGEN_THREADS``, else
    :func:`cores`.

    Examples
    --------
    >>> resolve("3", {"CMSGEN_THREADS": "2"}), resolve(None, {"CMSGEN_THREADS": "2"})
    (3, 2)
    >>> resolve(None, {}) == cores()
    True
    """
    env = os.environ if environ is None else environ
    if option is not None:
        return parse_threads(option, "threads")
    if env.get(ENV, "").strip():
        return parse_threads(env[ENV], ENV)
    return cores()


def configure(n: int | None) -> int:
    """Set the thread count of this process (``None``: from ``CMSGEN_THREADS`` or the cores)
    and make one thread the default of every BLAS pool; return the count.

    Examples
    --------
    >>> configure(2)
    2
    >>> count()
    2
    >>> _ = configure(None)
    """
    global _configured, _explicit
    _configured = resolve(n)
    _explicit = _configured if n is not None or os.environ.get(ENV, "").strip() else None
    threadpool_limits(limits=1)      # small dense work is the default; for_size lifts it
    return _configured


def explicit() -> int | None:
    """The thread count if the option or ``CMSGEN_THREADS`` gave it (:func:`configure`),
    else None (the cores: parallel workers then share them).

    Examples
    --------
    >>> _ = configure(3); explicit()
    3
    >>> _ = configure(None)
    """
    return _explicit


def count() -> int:
    """The configured thread count (:func:`configure`), else :func:`resolve` ``(None)``.

    Examples
    --------
    >>> count() >= 1
    True
    """
    return _configured if _configured is not None else resolve(None)


@contextlib.contextmanager
def limits(n: int) -> Iterator[None]:
    """Every BLAS/OpenMP pool limited to ``n`` threads inside the block (restored after).

    Examples
    --------
    >>> from threadpoolctl import threadpool_info
    >>> with limits(1):
    ...     {p["num_threads"] for p in threadpool_info() if p["user_api"] == "blas"}
    {1}
    """
    with threadpool_limits(limits=parse_threads(n, "threads")):
        yield


class _SmallDense(contextlib.ContextDecorator):
    def _recreate_cm(self) -> _SmallDense:  # a fresh limiter for every decorated call
        return _SmallDense()

    def __enter__(self) -> _SmallDense:
        self._limiter = threadpool_limits(limits=1)
        return self

    def __exit__(self, *exc: object) -> None:
        self._limiter.restore_original_limits()


def small_dense() -> _SmallDense:
    """One BLAS thread inside the block (or the decorated function): small dense work.

    Examples
    --------
    >>> import numpy as np
    >>> @small_dense()
    ... def solve(a):
    ...     return np.linalg.eigvalsh(a)
    >>> solve(np.diag([2.0, 1.0])).tolist()
    [1.0, 2.0]
    """
    return _SmallDense()


def for_size(order: int) -> contextlib.AbstractContextManager[None]:
    """:func:`limits` ``(count())`` for dense work of order ≥ ``LARGE_DENSE``, else one thread.

    Examples
    --------
    >>> with for_size(10):
    ...     pass
    """
    return limits(count() if order >= LARGE_DENSE else 1)
