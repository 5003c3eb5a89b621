"""Checks of the command line's output paths, made before any computing.

A command that writes files checks every output path first, so that a long run never ends
with an answer it cannot save: :func:`check_output_file` for a file (``--csv``, ``--plot``,
``ss -o``, ``equations -o``), :func:`check_output_dir` for a folder (``codegen -o``,
``--cache``), :func:`check_plot_format` for the suffix of an image. Each raises
:class:`~cmsgen.errors.InputError` naming the option and the path. No output may replace a
file the structure reads: :func:`structure_keep` loads the structure once, lists those files,
and hands the loaded structure on to the command.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path

from cmsgen.api.arguments import folder
from cmsgen.errors import InputError
from cmsgen.model.structure import Structure
from cmsgen.tempfiles import check_not_input, check_target

__all__ = ["StructureFile", "check_output_dir", "check_output_file", "check_plot_format",
           "structure_keep"]


def check_output_file(path: str | Path, option: str,
                      keep: Mapping[str, str | Path | None] | None = None) -> Path:
    """Refuse an output file path that cannot be written: a folder, under a file, read-only
    (:func:`cmsgen.tempfiles.check_target`), or one of the files ``keep`` names (label → path:
    the structure file the command reads, another output of the same run), which writing
    would destroy.

    Missing parent folders are allowed (they are created when the file is written). The same
    file is the same folder entry (the folder resolved, links followed) or the file a link
    there leads to.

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
    >>> check_output_file(d / "s.toml", "--csv", {"the structure file FILE": d / "s.toml"})
    ... # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: --csv: ...s.toml is the structure file FILE: writing it would \
destroy it; give another name
    """
    if str(path).strip() == "":
        raise InputError(f"{str(path)!r} is not a file name", key=option)
    return check_not_input(check_target(path, option), keep, option)


@dataclass(frozen=True, eq=False)
class StructureFile:
    """The structure file a command reads, loaded once (:func:`structure_keep`).

    ``keep`` is label → path of every file it reads, the ``keep`` of the output checks;
    :meth:`source` is what the command's API call then reads: the structure already loaded
    (its warnings issued at that point, not while the outputs are checked, so that a refused
    output stays one line), or ``file`` itself when it did not load, for the API to stop on
    its fault where it always has (after its own checks of the other arguments).
    """

    file: str | Path
    keep: dict[str, Path]
    structure: Structure | None = None
    caught: tuple[warnings.WarningMessage, ...] = ()

    def source(self) -> Structure | str | Path:
        """The loaded structure (its load's warnings issued now), else ``file``."""
        for w in self.caught:
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno,
                                   source=w.source)
        return self.file if self.structure is None else self.structure


def structure_keep(file: str | Path) -> StructureFile:
    """The structure ``file`` loaded once, with every file it reads
    (:func:`cmsgen.model.inputs.input_files`: the TOML, every imported K, M, node table, OP4,
    DMIG, bulk-data and ANSYS file) as its ``keep``. A file that does not load yet keeps the
    TOML alone (the command then stops on its fault, :meth:`StructureFile.source`).

    Examples
    --------
    >>> list(structure_keep("missing.toml").keep), structure_keep("missing.toml").source()
    (['the structure file FILE'], 'missing.toml')
    """
    from cmsgen.model.inputs import input_files
    from cmsgen.model.loader import load_structure

    try:
        with warnings.catch_warnings(record=True) as caught:   # issued by source(), once
            structure = load_structure(file)
    except InputError:
        return StructureFile(file, {"the structure file FILE": Path(file)})
    return StructureFile(file, input_files(structure), structure, tuple(caught))


def check_output_dir(path: str | Path, option: str,
                     keep: Mapping[str, str | Path | None] | None = None,
                     writes: Callable[[str], bool] | None = None) -> Path:
    """Refuse an output folder that cannot be created or written: a file, under a file, …
    (:func:`cmsgen.api.arguments.folder`, as the API refuses its ``cache_dir``), or one in
    which the command would write over a file ``keep`` names (label → path, as for
    :func:`check_output_file`): a file of that folder whose name ``writes`` accepts (the
    names the command writes there).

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
    >>> check_output_dir(d, "-o", {"the structure file FILE": d / "f"}, {"f", "g"}.__contains__)
    ... # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: -o: ...f is the structure file FILE: writing it would destroy \
it; give another name
    """
    out = folder(path, option)             # the API's check of its folders (``cache_dir``)
    for label, kept in (keep or {}).items():
        if kept is not None and writes is not None and writes(Path(kept).name):
            check_not_input(out / Path(kept).name, {label: kept}, option)
    return out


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
