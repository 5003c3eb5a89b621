"""Ctrl-C that no library can lose (the command line's SIGINT handling).

CPython turns SIGINT into a :class:`KeyboardInterrupt` raised in the main thread between
bytecodes. Two kinds of code can lose it: a C extension importing another turns it into an
:class:`ImportError` (numpy's ``_multiarray_umath``: "numpy._core.multiarray failed to
import"), and a library that checks for signals and clears the error swallows it — the
command then runs to its end and exits 0, as if never interrupted (measured: 6 of 227
interrupts on a machine with four busy processes, before this module). So the command line
runs under :func:`watch`, whose handler records the interrupt before it raises it:

    SIGINT → tripped = True → KeyboardInterrupt (unless deferred)

and asks :func:`interrupted` where it matters — whatever exception ends the command, its
exit status, each write to standard output (:class:`GuardedStream`) and each atomic rename
(:func:`check`, :mod:`cmsgen.tempfiles`) — so that an interrupted command exits 130 and
writes nothing after the interrupt. :func:`deferred` holds the interrupt back across the
heavy C-extension imports and raises it right after them. Outside :func:`watch` (cmsgen
used as a library) nothing is installed and :func:`check` never raises.
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from typing import IO, Any

__all__ = ["GuardedStream", "check", "deferred", "interrupted", "watch"]

_state = {"tripped": False, "defer": 0, "watching": False}


def _handler(signum: int, frame: object) -> None:
    _state["tripped"] = True
    if not _state["defer"]:
        raise KeyboardInterrupt


@contextmanager
def watch() -> Iterator[None]:
    """Install the recording SIGINT handler for the block (main thread only), then restore.

    Examples
    --------
    >>> with watch():
    ...     interrupted()
    False
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, _handler)
    _state.update(tripped=False, defer=0, watching=True)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
        _state["watching"] = False


@contextmanager
def deferred() -> Iterator[None]:
    """Hold an interrupt back for the block and raise it as it ends.

    Examples
    --------
    >>> with watch(), deferred():
    ...     import json
    """
    _state["defer"] += 1
    try:
        yield
    finally:
        _state["defer"] -= 1
    check()


def interrupted() -> bool:
    """Whether SIGINT arrived under :func:`watch` (whatever became of its exception).

    Examples
    --------
    >>> interrupted()
    False
    """
    return bool(_state["watching"] and _state["tripped"])


def check() -> None:
    """Raise :class:`KeyboardInterrupt` if :func:`interrupted`.

    Examples
    --------
    >>> check()
    """
    if interrupted():
        raise KeyboardInterrupt


class GuardedStream:
    """A text stream that refuses to write after an interrupt (:func:`check` first).

    Examples
    --------
    >>> import io
    >>> s = GuardedStream(io.StringIO())
    >>> s.write("ok")
    2
    >>> s.inner.getvalue()
    'ok'
    """

    def __init__(self, inner: IO[str]) -> None:
        self.inner = inner

    def write(self, text: str) -> int:
        check()
        return self.inner.write(text)

    def writelines(self, lines: Iterable[str]) -> None:
        check()
        self.inner.writelines(lines)

    def __getattr__(self, name: str) -> Any:
        return getattr(self.inner, name)
