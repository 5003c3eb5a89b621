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

__all__ = ["check_name_lengths", "existing_ancestor", "refuse_broken_links", "temp_name"]

#: Bytes a temporary's name adds to its file's (``.NAME.PID.cmsgen-RANDOM SUFFIX``), besides
#: the pid and the suffix: the dots, ``cmsgen-`` and mkstemp's 8 random characters.
_TEMP_EXTRA = 1 + 1 + 1 + len("cmsgen-") + 8


def _name_max(folder: str | Path) -> int:
    try:
        return int(os.pathconf(folder, "PC_NAME_MAX"))
    except (OSError, ValueError, AttributeError):
        return 255


def _temp_overhead(suffix: str) -> int:
    return _TEMP_EXTRA + len(str(os.getpid())) + len(os.fsencode(suffix))


def temp_name(folder: str | Path, name: str, suffix: str) -> str:
    """``name`` as a temporary in ``folder`` carries it (``.NAME.PID.cmsgen-RANDOM SUFFIX``):
    shortened, to one character at least, where the whole would be above ``NAME_MAX`` — a
    legal name of 240 bytes was refused because its temporary's was not.

    Examples
    --------
    >>> import tempfile
    >>> len(temp_name(tempfile.mkdtemp(), "a" * 250 + ".csv", ".csv")) < 254
    True
    >>> temp_name(tempfile.mkdtemp(), "a.csv", ".csv")
    'a.csv'
    """
    room = _name_max(folder) - _temp_overhead(suffix)
    while len(name) > 1 and len(os.fsencode(name)) > room:
        name = name[:-1]
    return name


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
    >>> check_name_lengths(d / ("a" * 250 + ".csv"), d, "--csv")   # its temporary shortened
    >>> check_name_lengths(d / ("a" * 252 + ".csv"), d, "--csv")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: --csv: cannot write aaaa…aaaa.csv: a name of 256 bytes, ...
    """
    path, ancestor = Path(path), Path(ancestor)
    limit = _name_max(ancestor)
    parts = path.relative_to(ancestor).parts if path.is_relative_to(ancestor) else (path.name,)
    for k, part in enumerate(parts):
        size = len(os.fsencode(part))
        add = 0
        if k == len(parts) - 1:
            if extra is None:   # the temporary's name is shortened to fit (temp_name), to
                # one character of the name at least: only a long suffix can overflow it
                overhead = _temp_overhead(Path(part).suffix)
                add = overhead if size <= limit < 1 + overhead else 0
            else:
                add = extra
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
