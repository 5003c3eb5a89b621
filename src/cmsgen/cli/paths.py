"""Checks of the command line's output paths, made before any computing.

A command that writes files checks every output path first, so that a long run never ends
with an answer it cannot save: :func:`check_output_file` for a file (``--csv``, ``--plot``,
``ss -o``, ``equations -o``), :func:`check_output_dir` for a folder (``codegen -o``,
``--cache``), :func:`check_plot_format` for the suffix of an image. Each raises
:class:`~cmsgen.errors.InputError` naming the option and the path.
"""

from __future__ import annotations

from pathlib import Path

from cmsgen.api.arguments import folder
from cmsgen.errors import InputError
from cmsgen.tempfiles import check_target

__all__ = ["check_output_dir", "check_output_file", "check_plot_format"]


def check_output_file(path: str | Path, option: str) -> Path:
    """Refuse an output file path that cannot be written: a folder, under a file, read-only
    (:func:`cmsgen.tempfiles.check_target`).

    Missing parent folders are allowed (they are created when the file is written).

    Examples
    --------
    >>> import tempfile, pathlib
    >>> d = pathlib.Path(tempfile.mkdtemp())
    >>> check_output_file(d / "new" / "a.csv", "--csv") == d / "new" / "a.csv"
    True
    >>> check_output_file(d, "--csv")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: --csv: cannot write ...: it is a folder
    """
    if str(path).strip() == "":
        raise InputError(f"{str(path)!r} is not a file name", key=option)
    return check_target(path, option)


def check_output_dir(path: str | Path, option: str) -> Path:
    """Refuse an output folder that cannot be created or written: a file, under a file, …
    (:func:`cmsgen.api.arguments.folder`, as the API refuses its ``cache_dir``).

    Examples
    --------
    >>> import tempfile, pathlib
    >>> d = pathlib.Path(tempfile.mkdtemp())
    >>> _ = (d / "f").write_text("x")
    >>> check_output_dir(d / "out", "-o") == d / "out"
    True
    >>> check_output_dir(d / "f", "-o")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: -o: cannot use ...f as a folder: it is a file
    """
    return folder(path, option)            # the API's check of its folders (``cache_dir``)


def check_plot_format(path: str | Path, option: str = "--plot") -> str:
    """The image format of ``path`` (its suffix, default png) if matplotlib can write it.

    Examples
    --------
    >>> check_plot_format("fig.pdf"), check_plot_format("fig")
    ('pdf', 'png')
    >>> check_plot_format("fig.xyz")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: --plot: fig.xyz: unknown image format 'xyz' (supported: ...)
    """
    fmt = Path(path).suffix.lstrip(".").lower() or "png"
    from matplotlib.figure import Figure

    supported = Figure().canvas.get_supported_filetypes()
    if fmt not in supported:
        raise InputError(f"{path}: unknown image format {fmt!r} (supported: "
                         f"{', '.join(sorted(supported))})", key=option)
    return fmt
