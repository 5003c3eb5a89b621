"""The generated C library of a structure file: ``cmsgen codegen`` (method III).

``<name>_mass_matrix``, ``_dynamics``, ``_energy``, ``_output`` and ``_linear_ss``
(:func:`cmsgen.export.dynamics.structure_codegen.model_functions`) compiled into ``lib<name>.so``
with ``<name>.json`` naming the coordinates, inputs and outputs
(:func:`cmsgen.export.emit.codegen.generate_library`). While it works, one line per stage goes to
standard error when that is a terminal.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from cmsgen.api import arguments
from cmsgen.api.common import _structure
from cmsgen.errors import FastPathWarning, InputError, InputWarning
from cmsgen.model.structure import Structure
from cmsgen.runtime.cluster import Runner, open_runner
from cmsgen.runtime.progress import stage

if TYPE_CHECKING:                   # CasADi's code generator is loaded on the first call only
    from cmsgen.export.emit.codegen import GeneratedLibrary
    from cmsgen.modes import ModeSetCache

__all__ = ["FUNCTIONS", "CodegenReport", "codegen", "library_outputs"]

#: The functions of every generated library (the contract's, and ``output``); ``linear_ss``
#: takes no input, so its matrices are ``<name>_linear_ss.npz`` as well.
FUNCTIONS = ("mass_matrix", "dynamics", "energy", "output", "linear_ss")


def library_outputs(name: str) -> list[str]:
    """Names of every file :func:`codegen` may write into its ``out_dir`` for a structure
    named ``name`` (cmsgen's kernel files included, written where the functions call them),
    the files an output check compares with those the structure reads.

    Examples
    --------
    >>> library_outputs("demo")[:3], library_outputs("demo")[10:13]
    (['demo_mass_matrix.c', 'demo_mass_matrix.h', 'demo_dynamics.c'], \
['demo_linear_ss.npz', 'demo.h', 'libdemo.so'])
    """
    from cmsgen.export.emit.codegen import library_files
    from cmsgen.export.emit.kernels import KERNEL_FILES

    own = [f"{name}_{fn}{ext}" for fn in FUNCTIONS for ext in (".c", ".h")]
    return [*own, f"{name}_linear_ss.npz", *library_files(name), *KERNEL_FILES,
            f"{name}_kernels.c"]


@dataclass(frozen=True, eq=False)
class CodegenReport:
    """The generated library and the names of its coordinates, inputs and outputs."""

    library: GeneratedLibrary
    coordinates: tuple[str, ...]
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]

    def to_json(self) -> dict:
        """The contract's JSON object."""
        return {"states": 2 * len(self.coordinates), "inputs": len(self.inputs),
                "outputs": len(self.outputs), "files": self.library.files,
                "name": self.library.name}


def codegen(path: str | Path | Structure, out_dir: str | Path, *,
            inputs: Sequence[str] | None = None, outputs: Sequence[str] | None = None,
            cc: str = "cc", cflags: Sequence[str] = ("-O2", "-fPIC"),
            cache: ModeSetCache | None = None, strict: bool = False,
            workers: int | Runner | None = None, scheduler: str | None = None,
            warn_empty: bool = True, compiled: bool = True) -> CodegenReport:
    """Generate and compile the C library of a structure into ``out_dir`` (module docstring).

    ``inputs``/``outputs`` default to the file's loads and outputs; u holds the nodal loads first,
    then the joint torques. An :class:`~cmsgen.errors.InputError` names the parameter at fault as
    its key (``inputs``, ``outputs``, ``cc``, ``out_dir``: a file of the library that exists there
    as a folder, refused before the model is built where its name is known then, else before any C
    is written, so that ``out_dir`` is left as it was; one that is a file the structure reads,
    :func:`library_outputs`, before the model is built). Where generated code cannot use cmsgen's
    fast path (a C kernel that does not apply, a structure with driven axes, a CasADi version
    outside the tested range) a
    :class:`~cmsgen.errors.FastPathWarning` says so; ``strict=True`` makes it an
    :class:`~cmsgen.errors.InputError` keyed ``strict``. The distinct component reductions
    run on ``workers`` processes or the Dask ``scheduler`` (:mod:`cmsgen.runtime.cluster`;
    by default in this process unless they are large), with the same library. A library
    without inputs or outputs gets an :class:`~cmsgen.errors.InputWarning` (its
    ``_linear_ss`` has B with 0 columns or C with 0 rows) unless ``warn_empty`` is False (an
    FMU, which does not export ``_linear_ss``). ``compiled=False`` writes the C and
    ``<name>.json`` but no ``lib<name>.so``: an FMU compiles the sources once, with its wrapper
    (:func:`cmsgen.export.fmu.archive.build_fmu`); the flags are probed all the same.

    Examples
    --------
    >>> import tempfile
    >>> s = Path(__file__).parents[3] / "models" / "imported_frame" / "imported_frame.toml"
    >>> rep = codegen(s, Path(tempfile.mkdtemp()) / "gen", outputs=["frame:101:ux"])
    >>> rep.to_json()["states"], rep.outputs, rep.library.library.name
    (36, ('frame:101:ux:displacement',), 'libimported_frame.so')
    >>> [p.name for p in rep.library.data]
    ['imported_frame_linear_ss.npz']
    """
    with warnings.catch_warnings():
        if strict:
            warnings.simplefilter("error", FastPathWarning)
        try:
            return _codegen(path, out_dir, inputs, outputs, cc, cflags, cache, workers,
                            scheduler, warn_empty, compiled)
        except FastPathWarning as w:
            raise InputError(f"{w} (refused: strict)", key="strict") from None


def _codegen(path, out_dir, inputs, outputs, cc, cflags, cache, workers,
             scheduler, warn_empty: bool = True, compiled: bool = True) -> CodegenReport:
    from cmsgen.export.dynamics.structure_codegen import model_functions
    from cmsgen.export.emit.casadi_version import check_casadi_version
    from cmsgen.export.emit.codegen import generate_library, library_files
    from cmsgen.export.emit.compiler import check_compiler
    from cmsgen.export.emit.destinations import check_destinations
    from cmsgen.model.inputs import input_files
    from cmsgen.tempfiles import check_not_input

    out_dir = arguments.path(out_dir, "out_dir", "folder")
    inputs = None if inputs is None else list(arguments.names(inputs, "inputs"))
    outputs = None if outputs is None else list(arguments.names(outputs, "outputs"))
    cflags = arguments.names(cflags, "cflags")
    if not isinstance(cc, str):
        raise InputError(f"give the compiler's name or path as a str, got {cc!r}", key="cc")
    check_casadi_version()
    check_compiler(cc, cflags)            # bad flags: refused before the model is built
    structure = _structure(path)
    check_destinations(out_dir, library_files(structure.name))    # and a folder in the way
    keep = input_files(structure)         # nor a file the structure reads
    for n in library_outputs(structure.name):
        check_not_input(out_dir / n, keep, "out_dir")
    if inputs is None:
        inputs = [str(ld.dof) for ld in structure.loads]
    if outputs is None:
        outputs = [f"{o.dof}:{o.quantity}" for o in structure.outputs]
    if len(set(inputs)) != len(inputs):
        raise InputError(f"an input is given twice: {list(inputs)}", key="inputs")
    with (stage("model functions (synthesis, symbolic model, linear state space)"),
          open_runner(workers, scheduler) as run):
        funcs, names = model_functions(structure, list(inputs), list(outputs), cache=cache,
                                       runner=run)
    empty = [k for k in ("inputs", "outputs") if not names[k]]
    if empty and warn_empty:              # after the items are checked: one line if bad
        tables = " and no ".join("[[load]]" if k == "inputs" else "[[output]]" for k in empty)
        shapes = " and ".join("B with 0 columns" if k == "inputs" else "C with 0 rows"
                              for k in empty)
        warnings.warn(f"{structure.path or structure.name}: no {' and no '.join(empty)} (the "
                      f"file has no {tables} and none were given): {structure.name}_linear_ss "
                      f"has {shapes}", InputWarning, stacklevel=3)
    meta = {**names, "x": names["states"], "q": names["coordinates"], "u": names["inputs"],
            "y": names["outputs"], **({"r": names["rheonomic"]} if "rheonomic" in names else {}),
            "model": "method III, nonlinear (symbolic)"}
    built = f", compiled with {cc}" if compiled else " (not compiled)"
    with stage(f"C code of {len(funcs)} functions{built}"):
        lib = generate_library(funcs, structure.name, out_dir, cc=cc, cflags=cflags,
                               metadata=meta, compiled=compiled)
    return CodegenReport(lib, tuple(names["coordinates"]), tuple(names["inputs"]),
                         tuple(names["outputs"]))
