"""The files a structure reads: its TOML and the files its components' ``fe`` tables import.

A command that writes a file checks it against this list first
(:func:`cmsgen.cli.paths.check_output_file`,
:func:`cmsgen.api.export_component.export_targets`), so that an output never replaces an
input: ``frf s.toml --csv K.mtx`` once replaced the Matrix Market K a component imports.
"""

from __future__ import annotations

import re
from pathlib import Path

from cmsgen.model.structure import Structure

__all__ = ["BULK_KEYS", "FILE_KEYS", "included_files", "input_files"]

#: Keys naming Nastran bulk data, whose ``INCLUDE`` files the structure reads too.
BULK_KEYS = {("dmig", "file"), ("op4", "bdf"), ("dmig", "bdf")}

_INCLUDE = re.compile(r"^[ \t]*INCLUDE[ \t]+(?:'([^']+)'|\"([^\"]+)\"|(\S+))",
                      re.IGNORECASE | re.MULTILINE)

#: Keys of an ``fe`` table naming a file, per import ``format`` (:mod:`cmsgen.fe.io`); an OP4
#: or DMIG table's ``stiffness`` and ``mass`` name matrices inside ``file``, not files.
FILE_KEYS: dict[str, tuple[str, ...]] = {
    "mtx": ("stiffness", "mass", "nodes"),
    "ansys": ("file", "nodes", "result"),
    "op4": ("file", "nodes", "bdf"),
    "dmig": ("file", "nodes", "bdf"),
}


def input_files(structure: Structure) -> dict[str, Path]:
    """Label → path of every file ``structure`` reads.

    The structure file (``"the structure file FILE"``, when ``structure.path`` is known) and,
    for every component (used or not) whose ``fe`` table imports files, each file key of its
    format (:data:`FILE_KEYS`), labelled by its dotted key: ``"component.frame.fe.stiffness,
    a file the structure reads"``. A generated or continuous component reads none.

    Examples
    --------
    >>> from cmsgen.model.loader import parse_structure
    >>> s = parse_structure({"name": "x", "root": "f", "component": {"f": {
    ...     "fe": {"stiffness": "K.mtx", "mass": "M.mtx", "nodes": "n.csv"},
    ...     "modes": {"set": "free"}}}}, Path("/m"), Path("/m/s.toml"))
    >>> {k: v.as_posix() for k, v in input_files(s).items()}  # doctest: +NORMALIZE_WHITESPACE
    {'the structure file FILE': '/m/s.toml',
     'component.f.fe.stiffness, a file the structure reads': '/m/K.mtx',
     'component.f.fe.mass, a file the structure reads': '/m/M.mtx',
     'component.f.fe.nodes, a file the structure reads': '/m/n.csv'}
    """
    files: dict[str, Path] = {}
    if structure.path is not None:
        files["the structure file FILE"] = Path(structure.path)
    for name, comp in structure.components.items():
        fe = comp.fe
        if comp.continuous is not None or "generator" in fe:
            continue
        fmt = fe.get("format", "mtx")
        for key in FILE_KEYS.get(fmt, ()):
            value = fe.get(key)
            if isinstance(value, str) and value.strip():
                label = f"component.{name}.fe.{key}, a file the structure reads"
                files[label] = Path(comp.base_dir) / value
                if (fmt, key) in BULK_KEYS:
                    for inc in included_files(files[label]):
                        files[f"included by component.{name}.fe.{key} ({inc.name}), a "
                              "file the structure reads"] = inc
    return files


def included_files(path: Path) -> list[Path]:
    r"""The files a Nastran bulk-data file names in ``INCLUDE`` lines, recursively (every
    path relative to the folder of ``path``, the top file, as pyNastran reads them: an
    ``INCLUDE 'b.bdf'`` inside ``sub/a.bdf`` is ``b.bdf`` beside the top file); an unreadable
    file includes none.

    Examples
    --------
    >>> import tempfile
    >>> d = Path(tempfile.mkdtemp())
    >>> _ = (d / "main.bdf").write_text("BEGIN BULK\nINCLUDE 'sub/mats.bdf'\nENDDATA\n")
    >>> (d / "sub").mkdir()
    >>> _ = (d / "sub" / "mats.bdf").write_text("include 'grids.bdf'\n")
    >>> [p.relative_to(d).as_posix() for p in included_files(d / "main.bdf")]
    ['sub/mats.bdf', 'grids.bdf']
    """
    out: list[Path] = []
    top = Path(path).parent                 # pyNastran's include_dir: every level's base
    todo, seen = [Path(path)], {Path(path).resolve()}
    while todo:
        here = todo.pop(0)
        try:
            text = here.read_text(errors="replace")
        except OSError:
            continue
        for m in _INCLUDE.finditer(text):
            inc = top / next(g for g in m.groups() if g)
            if inc.resolve() not in seen:
                seen.add(inc.resolve())
                out.append(inc)
                todo.append(inc)
    return out
