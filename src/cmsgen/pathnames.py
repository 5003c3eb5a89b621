"""Names a file system cannot hold, found before any work: a path whose folder to be made,
or the temporary an output is written through (``.NAME.PID.cmsgen-RANDOM SUFFIX``,
:func:`cmsgen.tempfiles.make_temp`), has a name above the file system's ``NAME_MAX`` failed
with 'File name too long' — an internal error, exit 1, after the work (``ss -o`` of a
300-character name, ``export-component`` of a component of a 250-character name) — or made
every ``Path.is_dir`` on it raise; and a folder on the way that is a symbolic link to
nothing (a loop, a missing target): 'Symlink loop from …' or 'File exists' when it was made,
exit 1."""

from __future__ import annotations

import os
from pathlib import Path

from cmsgen.errors import InputError

__all__ = ["check_name_lengths", "existing_ancestor", "refuse_broken_links"]

#: Bytes a temporary's name adds to its file's (``.NAME.PID.cmsgen-RANDOM SUFFIX``), besides
#: the pid and the suffix: the dots, ``cmsgen-`` and mkstemp's 8 random characters.
_TEMP_EXTRA = 1 + 1 + 1 + len("cmsgen-") + 8


def check_name_lengths(path: str | Path, ancestor: str | Path, key: str | None = None,
                       extra: int | None = None) -> None:
    """Refuse ``path`` when a folder to be made for it, or the temporary it is written
    through (:func:`cmsgen.tempfiles.make_temp`), has a name longer than the file system
    under its existing ``ancestor`` takes (``NAME_MAX``, 255 bytes on most): the write
    would fail with 'File name too long' after the work. ``extra``: the bytes the last
    name's own temporary adds, in place of a temporary file's (0 for a folder written in
    place).

    Examples
    --------
    >>> import tempfile
    >>> d = Path(tempfile.mkdtemp())
    >>> check_name_lengths(d / "a.csv", d)
    >>> check_name_lengths(d / ("a" * 250 + ".csv"), d, "--csv")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: --csv: cannot write aaaa…aaaa.csv: a name of 254 bytes, ...
    """
    path, ancestor = Path(path), Path(ancestor)
    try:
        limit = int(os.pathconf(ancestor, "PC_NAME_MAX"))
    except (OSError, ValueError, AttributeError):
        limit = 255
    parts = path.relative_to(ancestor).parts if path.is_relative_to(ancestor) else (path.name,)
    for k, part in enumerate(parts):
        size = len(os.fsencode(part))
        add = 0
        if k == len(parts) - 1:
            add = (_TEMP_EXTRA + len(str(os.getpid())) + len(os.fsencode(Path(part).suffix))
                   if extra is None else extra)
        if size + add > limit:
            shown = part if len(part) <= 40 else f"{part[:4]}…{part[-8:]}"
            added = f", and the temporary it is written through adds {add}" if add else ""
            raise InputError(f"cannot write {shown}: a name of {size} bytes{added}, above the "
                             f"{limit} bytes a file name may have there", key=key)


def existing_ancestor(path: str | Path) -> Path:
    """The nearest ancestor of ``path`` that exists (a name too long to stat is missing).

    Examples
    --------
    >>> import tempfile
    >>> d = Path(tempfile.mkdtemp())
    >>> existing_ancestor(d / "new" / "a.csv") == d
    True
    """
    parent = Path(path).parent
    while parent != parent.parent:
        try:
            if parent.exists():
                break
        except OSError:
            pass
        parent = parent.parent
    return parent



def refuse_broken_links(path: str | Path, key: str | None = None, *, itself: bool = False
                        ) -> None:
    """Refuse ``path`` when a folder on its way (``itself``: or ``path``, a folder to be
    written) is a symbolic link that leads nowhere: a loop, or a target that does not exist.
    A file written over such a link is fine (the rename replaces the link).

    Examples
    --------
    >>> import tempfile
    >>> d = Path(tempfile.mkdtemp())
    >>> (d / "loop").symlink_to("loop")
    >>> refuse_broken_links(d / "x.csv")
    >>> refuse_broken_links(d / "loop" / "x.csv", "--csv")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: --csv: cannot write .../loop/x.csv: .../loop is a symbolic link \
to nothing (a loop, or its target is missing)
    """
    path = Path(path)
    for q in ([path] if itself else []) + list(path.parents):
        try:
            broken = q.is_symlink() and not q.exists()
        except OSError:
            broken = False
        if broken:
            raise InputError(f"cannot write {path}: {q} is a symbolic link to nothing (a loop, "
                             "or its target is missing)", key=key)
