"""Temporaries of atomic writes, and the clean-up of those a killed run left behind.

An output file is written through a temporary in its own folder, renamed into place on success
(:func:`atomic_write`; several files all or none, :func:`atomic_write_all`, their destinations
checked first with :func:`check_target`). The temporary's name carries the writer's process id,
``.NAME.PID.cmsgen-RANDOM.SUFFIX``, so that the next writer into the same folder can tell a live
writer's temporary from a dead one's: :func:`remove_stale` removes every temporary whose process no
longer exists (or, whatever its process, older than :data:`STALE_AFTER_S`, which covers a folder
shared between machines).
"""

from __future__ import annotations

import contextlib
import os
import re
import tempfile
import time
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path

from cmsgen import interrupt
from cmsgen.errors import InputError
from cmsgen.pathnames import (
    check_name_lengths,
    existing_ancestor,
    refuse_broken_links,
    temp_name,
)

__all__ = ["STALE_AFTER_S", "atomic_write", "atomic_write_all", "check_not_input",
           "check_target", "make_temp", "remove_stale", "writable_ancestor"]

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
    name = temp_name(folder, name, suffix)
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

    ``write(tmp_path)`` produces the content; on any exception the temporary (and any folder
    made for it) is removed and ``path`` is untouched, so a failed command never leaves a
    half-written output file (:func:`atomic_write_all` of one file). The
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
    return atomic_write_all([(path, write)])[0]


def writable_ancestor(path: str | Path, key: str | None = None) -> Path:
    """The nearest existing ancestor of ``path``, if it is a folder this process can write
    into (the missing folders between are made when ``path`` is written); else
    :class:`~cmsgen.errors.InputError` keyed ``key``, naming ``path``.

    Examples
    --------
    >>> d = Path(tempfile.mkdtemp())
    >>> _ = (d / "f").write_text("x")
    >>> writable_ancestor(d / "new" / "a.csv") == d
    True
    >>> writable_ancestor(d / "f" / "a.csv", "out")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: out: cannot write .../f/a.csv: .../f is a file, not a folder
    """
    path = Path(path)
    parent = path.parent
    while not parent.exists():
        if parent == parent.parent:
            break
        parent = parent.parent
    if not parent.is_dir():
        raise InputError(f"cannot write {path}: {parent} is a file, not a folder", key=key)
    try:                                  # the honest test (os.access ignores e.g. root, ACLs)
        fd, probe = tempfile.mkstemp(dir=parent, prefix=".cmsgen-probe.")
    except OSError as exc:
        raise InputError(f"cannot write into {parent}: {exc.strerror or exc}", key=key) \
            from None
    os.close(fd)
    os.unlink(probe)
    return parent


def check_target(path: str | Path, key: str | None = None) -> Path:
    """``path`` if a file can be renamed into place there: missing or a regular file (or a
    symbolic link, which the rename replaces), in a folder that exists or can be made and
    is writable; else :class:`~cmsgen.errors.InputError` keyed ``key``, naming ``path``.

    Examples
    --------
    >>> d = Path(tempfile.mkdtemp())
    >>> check_target(d / "a.mtx") == d / "a.mtx"
    True
    >>> check_target(d, "out")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: out: cannot write ...: it is a folder
    """
    path = Path(path)
    if path.name in ("", ".", ".."):
        raise InputError(f"{str(path)!r} is not a file name", key=key)
    check_name_lengths(path, existing_ancestor(path), key)   # before any stat fails on it
    refuse_broken_links(path, key)
    if not path.is_symlink():
        if path.is_dir():
            raise InputError(f"cannot write {path}: it is a folder", key=key)
        if path.exists() and not path.is_file():
            raise InputError(f"cannot write {path}: it is not a regular file", key=key)
    writable_ancestor(path, key)
    return path


def check_not_input(path: str | Path, keep: Mapping[str, str | Path | None] | None,
                    key: str | None = None) -> Path:
    """``path`` unless it is one of the files ``keep`` names (label → path: the files the
    command reads, :func:`cmsgen.model.inputs.input_files`, another output of the same run),
    which writing would destroy: then :class:`~cmsgen.errors.InputError` keyed ``key``,
    naming the label.

    The same file is the same folder entry (the folder resolved, links followed) or the file
    a link there leads to.

    Examples
    --------
    >>> d = Path(tempfile.mkdtemp())
    >>> check_not_input(d / "K.mtx", {"the K": d / "sub" / ".." / "K.mtx"}, "--csv")
    ... # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: --csv: ...K.mtx is the K: writing it would destroy it; give \
another name
    """
    target = Path(path)
    for label, other in (keep or {}).items():
        if other is not None and str(other).strip() and _same_file(target, Path(other)):
            raise InputError(f"{path} is {label}: writing it would destroy it; give another "
                             "name", key=key)
    return target


def _places(path: Path) -> set[Path]:
    """Where ``path`` is: its folder entry (folder resolved) and, for a link, its target."""
    try:
        entry = path.absolute().parent.resolve() / path.name
        return {entry, path.resolve()}
    except (OSError, RuntimeError):     # a link loop: it is only where it is
        return {path.absolute()}


def _same_file(a: Path, b: Path) -> bool:
    """Whether writing ``a`` would replace ``b`` (or the file it is)."""
    if _places(a) & _places(b):
        return True
    try:
        return a.exists() and b.exists() and a.samefile(b)
    except OSError:
        return False


def _make_parents(folder: Path) -> list[Path]:
    """Make ``folder`` and its missing ancestors; return those made, outermost first."""
    missing = []
    while not folder.exists() and folder != folder.parent:
        missing.append(folder)
        folder = folder.parent
    for d in reversed(missing):
        d.mkdir(exist_ok=True)
    return missing[::-1]


def atomic_write_all(writes: Sequence[tuple[str | Path, Callable[[Path], None]]]
                     ) -> list[Path]:
    """Write several files all or none: each ``write(tmp)`` to a temporary beside its
    ``path``, and only when every one succeeded are they renamed into place.

    On any exception the temporaries are removed, the folders made for them too (if still
    empty), and no destination is touched. Check the destinations first
    (:func:`check_target`): the renames are then all but certain to succeed.

    Returns
    -------
    list of Path
        The paths written, in the order given.

    Examples
    --------
    >>> d = Path(tempfile.mkdtemp())
    >>> def fail(t):
    ...     raise ValueError("no")
    >>> atomic_write_all([(d / "a.txt", lambda t: t.write_text("a")), (d / "b.txt", fail)])
    Traceback (most recent call last):
    ...
    ValueError: no
    >>> sorted(p.name for p in d.iterdir())
    []
    >>> [p.name for p in atomic_write_all([(d / "s" / "a.txt", lambda t: t.write_text("a")),
    ...                                    (d / "b.txt", lambda t: t.write_text("b"))])]
    ['a.txt', 'b.txt']
    """
    targets = [Path(p) for p, _ in writes]
    made: list[Path] = []
    temps: list[Path] = []
    try:
        for path in targets:
            made += _make_parents(path.parent)
        for path, (_, write) in zip(targets, writes, strict=True):
            temps.append(make_temp(path.parent, path.name, path.suffix))
            write(temps[-1])
            os.chmod(temps[-1], 0o666 & ~_umask())  # mkstemp makes 0600; the usual mode
        interrupt.check()                         # nothing renamed into place after Ctrl-C
        for tmp, path in zip(temps, targets, strict=True):
            os.replace(tmp, path)
    except BaseException:
        for tmp in temps:
            tmp.unlink(missing_ok=True)
        for d in reversed(made):
            with contextlib.suppress(OSError):
                d.rmdir()
        raise
    return targets
