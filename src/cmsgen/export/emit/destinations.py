"""Where a generated library is written: its folder checked before any C is written, the
files built in a temporary sibling moved into it only when everything compiled
(:func:`cmsgen.export.emit.codegen.generate_library`), so that a failure leaves it as it was.
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from pathlib import Path

from cmsgen import interrupt
from cmsgen.errors import InputError
from cmsgen.tempfiles import check_target, writable_ancestor

__all__ = ["check_destinations", "move_into"]


def check_destinations(out_dir: str | Path, names: Iterable[str]) -> None:
    """Refuse to build into ``out_dir`` when it is not a folder, or one of the files
    ``names`` cannot be replaced there (it is a folder or another non-regular file; the folder
    is not writable): :class:`~cmsgen.errors.InputError` keyed ``out_dir``, naming the path.

    Examples
    --------
    >>> import tempfile
    >>> d = Path(tempfile.mkdtemp())
    >>> (d / "demo.json").mkdir()
    >>> check_destinations(d, ["demo.h", "demo.json"])  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: out_dir: cannot write .../demo.json: it is a folder
    """
    out_dir = Path(out_dir)
    if out_dir.exists() and not out_dir.is_dir():
        raise InputError(f"cannot use {out_dir} as a folder: it is a file", key="out_dir")
    if not out_dir.is_dir():
        writable_ancestor(out_dir, key="out_dir")
        return
    for n in names:
        check_target(out_dir / n, key="out_dir")


def move_into(tmp: Path, out_dir: Path) -> None:
    """Move the built files of ``tmp`` into ``out_dir``: the folder itself when there is none,
    else each file, every destination checked before the first is moved."""
    if not out_dir.exists():
        os.replace(tmp, out_dir)
        return
    built = sorted(tmp.iterdir())
    check_destinations(out_dir, [p.name for p in built])
    interrupt.check()                     # nothing moved into place after Ctrl-C
    for p in built:
        os.replace(p, out_dir / p.name)
    tmp.rmdir()
