"""The record chain of an ANSYS binary ``.full`` file, walked before its reader sees it.

ansys-mapdl-reader's C code trusts the file: a ``.full`` cut short (a partial copy or
download) made it abort the process (``std::bad_alloc``, SIGABRT: no message, no exit
status 2). The file is a chain of Fortran-style records ``[n][flags][n words][pad]``
(:func:`ansys.mapdl.reader.common.read_table`), ended by a record of length −1 and padding;
a record whose declared length runs past the end of the file means the file is truncated.
Only that is refused: a negative length (the end, or a layout this walk does not know)
ends the walk, so that no readable file is refused.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from cmsgen.errors import InputError

__all__ = ["refuse_truncated"]


def refuse_truncated(path: str | Path, key: str | None = None) -> None:
    """Raise :class:`~cmsgen.errors.InputError` when a record of the ANSYS binary file
    ``path`` runs past its end (module docstring).

    Examples
    --------
    >>> from ansys.mapdl.reader import examples
    >>> refuse_truncated(examples.fullfile)
    >>> import tempfile, os
    >>> p = os.path.join(tempfile.mkdtemp(), "cut.full")
    >>> _ = open(p, "wb").write(open(examples.fullfile, "rb").read()[:2000])
    >>> refuse_truncated(p, "fe.file")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: ...cut.full: fe.file: truncated or damaged: record 4 (at byte \
848) declares 321 words, but the file ends 1152 bytes later...
    """
    words = np.fromfile(path, dtype="<i4")
    pos, record = 0, 0
    while pos < words.size:
        n = int(words[pos])
        if n < 0:
            return
        if pos + n + 3 > words.size:
            raise InputError(f"truncated or damaged: record {record + 1} (at byte {4 * pos}) "
                             f"declares {n} words, but the file ends {4 * (words.size - pos)} "
                             "bytes later (a partial copy or download?)", file=path, key=key)
        pos += n + 3
        record += 1
