"""Temporaries of atomic writes, and the clean-up of those a killed run left behind.

An output file is written through a temporary in its own folder, renamed into place on
success. The temporary's name carries the writer's process id,
``.NAME.PID.cmsgen-RANDOM.SUFFIX``, so that the next writer into the same folder can tell a
live writer's temporary from a dead one's: :func:`remove_stale` removes every temporary whose
process no longer exists (or, whatever its process, older than :data:`STALE_AFTER_S`, which
covers a folder shared between machines).
"""

from __future__ import annotations

import os
import re
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

from cmsgen import interrupt

__all__ = ["STALE_AFTER_S", "atomic_write", "make_temp", "remove_stale"]

#: Age (s) after which any cmsgen temporary counts as stale, whatever its process.
STALE_AFTER_S = 24 * 3600.0

_TEMP = re.compile(r"^\..+\.(?P<pid>\d+)\.cmsgen-[^/]*$")


def _alive(pid: int) -> bool:
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OverflowError, OSError):
        return True                       # exists, owned by another user (or unknowable)
    return True


def remove_stale(folder: str | Path) -> list[Path]:
    """Remove the temporaries of dead writers in ``folder``; return what was removed.

    Examples
    --------
    >>> d = Path(tempfile.mkdtemp())
    >>> mine = make_temp(d, "a.csv", ".csv")
    >>> _ = (d / ".a.csv.999999999.cmsgen-x.csv").write_text("half")   # no such process
    >>> [p.name for p in remove_stale(d)], mine.exists()
    (['.a.csv.999999999.cmsgen-x.csv'], True)
    """
    removed = []
    try:
        entries = list(os.scandir(folder))
    except OSError:
        return removed
    now = time.time()
    for entry in entries:
        m = _TEMP.match(entry.name)
        if m is None or not entry.is_file(follow_symlinks=False):
            continue
        try:
            old = now - entry.stat(follow_symlinks=False).st_mtime > STALE_AFTER_S
            if old or not _alive(int(m.group("pid"))):
                os.unlink(entry.path)
                removed.append(Path(entry.path))
        except OSError:                   # raced with another cleaner, or not ours to remove
            continue
    return removed


def make_temp(folder: str | Path, name: str, suffix: str = "") -> Path:
    """A new empty temporary ``folder/.NAME.PID.cmsgen-RANDOM SUFFIX`` (mode 0600).

    Stale temporaries of dead writers in ``folder`` are removed first (:func:`remove_stale`).

    Examples
    --------
    >>> p = make_temp(tempfile.mkdtemp(), "x.npz", ".npz")
    >>> p.name.startswith(f".x.npz.{os.getpid()}.cmsgen-"), p.suffix
    (True, '.npz')
    """
    remove_stale(folder)
    fd, tmp = tempfile.mkstemp(dir=folder, prefix=f".{name}.{os.getpid()}.cmsgen-",
                               suffix=suffix)
    os.close(fd)
    return Path(tmp)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def atomic_write(path: str | Path, write: Callable[[Path], None]) -> Path:
    """Write a file through a temporary in the same folder, renamed into place on success.

    ``write(tmp_path)`` produces the content; on any exception the temporary is removed and
    ``path`` is untouched, so a failed command never leaves a half-written output file. The
    temporary is named after this process (:func:`make_temp`), and the
    temporaries of killed runs in the same folder are removed.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "x.txt"
    >>> _ = atomic_write(p, lambda t: t.write_text("hi"))
    >>> p.read_text()
    'hi'
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp_path = make_temp(path.parent, path.name, path.suffix)
    try:
        write(tmp_path)
        os.chmod(tmp_path, 0o666 & ~_umask())     # mkstemp makes 0600; give the usual mode
        interrupt.check()                         # nothing renamed into place after Ctrl-C
        os.replace(tmp_path, path)
    except BaseException:
        tmp_path.unlink(missing_ok=True)
        raise
    return path
