"""C code of CasADi functions, compiled into ``lib<name>.so`` (the contract's generated C API).

Every function ``f`` of the mapping is exported under the symbol ``<name>_<fn>`` with the
CasADi calling convention

    int <name>_<fn>(const casadi_real** arg, casadi_real** res, casadi_int* iw,
                    casadi_real* w, int mem)

(plus ``_work``, ``_sparsity_in`` … helpers), so that ``casadi.external("<name>_<fn>",
"DIR/lib<name>.so")`` loads it back. One C file per function (``<name>_<fn>.c``, its nested
per-instance functions static inside it), compiled in parallel with the system C compiler
(``-O2 -fPIC`` by default) and linked with ``-shared``; ``<name>.h`` includes the headers of
all; ``<name>.json`` records the functions' inputs and outputs with their sizes and the
caller's metadata (names of q, u, y, x). CasADi's generated text is compiled as it is
written: where the functions call cmsgen's C kernels (external functions,
:mod:`cmsgen.export.emit.kernels`), the kernels' own files and ``<name>_kernels.c`` (their plans,
as data) are copied beside them and compiled as their own translation units with their own
flags (``-Wall -Wextra -Werror``), then linked into the library. The folder is built in a
temporary sibling and moved into place only when everything compiled, so a failure leaves no
half-written output.

A function of no input (``linear_ss``) is constant data: its outputs are written as one
``static const`` array each in its C file (MX constants; not one assignment per entry) and,
by output name, into ``<name>_<fn>.npz`` (named in the JSON under ``data``).
"""

from __future__ import annotations

import json
import os
import re
import shutil
import tempfile
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import casadi as ca
import numpy as np

from cmsgen.errors import ModelError
from cmsgen.export.emit.compiler import compile_sources
from cmsgen.export.emit.destinations import check_destinations, move_into
from cmsgen.export.emit.kernels import KERNEL_DIR, KERNEL_FILES, plans_of

__all__ = ["GeneratedLibrary", "generate_library", "library_files", "load_function"]

_IDENT = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*\Z")


@dataclass(frozen=True)
class GeneratedLibrary:
    """What :func:`generate_library` wrote (paths inside ``directory``)."""

    name: str
    directory: Path
    library: Path
    header: Path
    sources: tuple[Path, ...]
    metadata: Path
    functions: tuple[str, ...]      # exported symbols <name>_<fn>
    data: tuple[Path, ...] = ()     # <name>_<fn>.npz: the values of the functions of no input
    kernels: tuple[Path, ...] = ()  # cmsgen's C kernels (.c, .h) and <name>_kernels.c (plans)
    compiled: bool = True           # False: the C only, no ``library`` (generate_library)

    @property
    def files(self) -> list[str]:
        """Every written file, as strings (the ``files`` list of the JSON output)."""
        own = [s.with_suffix(".h") for s in self.sources]
        return [str(p) for p in (*self.sources, *own, self.header, *self.kernels,
                                 *([self.library] if self.compiled else []), self.metadata,
                                 *self.data)]

    @property
    def source_bytes(self) -> int:
        """Total size of the C sources (bytes)."""
        return sum(p.stat().st_size for p in self.sources)


def _renamed(f: ca.Function, symbol: str) -> ca.Function:
    """``f`` under the name ``symbol`` (an MX wrapper calling ``f``: f stays one function).

    A function of no input is its values: MX constants, which CasADi writes as one
    ``static const casadi_real`` array per output (17 significant digits, exact), not one
    assignment per entry (``f.call([])`` evaluates to DM, which would make an SX function).
    """
    args = f.mx_in()
    outs = f.call(args) if args else [ca.MX(v) for v in f.call([])]
    return ca.Function(symbol, args, outs, f.name_in(), f.name_out())


def _io(f: ca.Function) -> dict[str, list[dict[str, Any]]]:
    return {"inputs": [{"name": f.name_in(i), "shape": list(f.size_in(i))}
                       for i in range(f.n_in())],
            "outputs": [{"name": f.name_out(i), "shape": list(f.size_out(i))}
                        for i in range(f.n_out())]}


def _write_kernels(folder: Path, name: str, functions) -> list[Path]:
    """cmsgen's kernel files and ``<name>_kernels.c`` (the plans the functions call, as data)
    in ``folder``; none when no function calls a kernel."""
    plans = plans_of(functions)
    if not plans:
        return []
    out = []
    for f in KERNEL_FILES:
        shutil.copyfile(KERNEL_DIR / f, folder / f)
        out.append(folder / f)
    (folder / f"{name}_kernels.c").write_text("".join(p.source() for p in plans))
    return [*out, folder / f"{name}_kernels.c"]


def library_files(name: str, functions: Mapping[str, ca.Function] | None = None
                  ) -> list[str]:
    """Names of the files :func:`generate_library` writes for ``functions`` (without them:
    only those every library has, ``<name>.h``, ``lib<name>.so``, ``<name>.json``).

    Examples
    --------
    >>> x = ca.SX.sym("x")
    >>> library_files("demo", {"f": ca.Function("f", [x], [x])})
    ['demo_f.c', 'demo_f.h', 'demo.h', 'libdemo.so', 'demo.json']
    """
    names = []
    for fn, f in (functions or {}).items():
        names += [f"{name}_{fn}.c", f"{name}_{fn}.h", *([f"{name}_{fn}.npz"] * (not f.n_in()))]
    names += [f"{name}.h", f"lib{name}.so", f"{name}.json"]
    if functions and plans_of(functions.values()):
        names += [*KERNEL_FILES, f"{name}_kernels.c"]
    return names


def generate_library(functions: Mapping[str, ca.Function], name: str, out_dir: str | Path,
                     *, metadata: Mapping[str, Any] | None = None, cc: str = "cc",
                     cflags: Sequence[str] = ("-O2", "-fPIC"),
                     compiled: bool = True) -> GeneratedLibrary:
    """Generate, compile and describe ``lib<name>.so`` exporting ``<name>_<fn>`` for each fn.

    Parameters
    ----------
    functions : mapping fn → casadi.Function
        E.g. ``{"mass_matrix": M, "dynamics": f}``; each becomes symbol ``<name>_<fn>``.
    name : str
        C identifier, the prefix of every symbol (the structure's ``name``).
    out_dir : path
        Receives ``<name>_<fn>.c``/``.h`` per function, ``<name>.h``, ``lib<name>.so`` and
        ``<name>.json``; created (or its files replaced) only when the build succeeded. A
        destination that cannot be replaced (a folder, say) is an
        :class:`~cmsgen.errors.InputError` keyed ``out_dir`` before any C is written
        (:func:`~cmsgen.export.emit.destinations.check_destinations`), so that a failure
        leaves ``out_dir`` as it was.
    metadata : mapping, optional
        Extra JSON content (names of the coordinates, inputs, outputs, …).
    cc, cflags : str, sequence of str
        The compiler and its flags (``-c`` and ``-shared`` are added) of CasADi's files;
        cmsgen's kernels, where the functions call them, are compiled by ``cc`` with their
        own flags (:func:`~cmsgen.export.emit.kernels.kernel_flags`); ``<name>.json`` records
        them (``compiler``: ``cc``, ``cflags``, ``kernels``, the kernels' C files).
    compiled : bool
        False: the C and the JSON only, no ``lib<name>.so`` (the FMU compiles them, once).

    Examples
    --------
    >>> import tempfile
    >>> x = ca.SX.sym("x", 2)
    >>> lib = generate_library({"twice": ca.Function("f", [x], [2 * x])}, "demo",
    ...                        Path(tempfile.mkdtemp()) / "out")
    >>> g = load_function(lib, "twice")
    >>> g([1.0, 2.0]).T
    DM([[2, 4]])

    A function of no input is data, in the C and in ``<name>_<fn>.npz``:

    >>> c = ca.Function("c", [], [ca.DM([[0.1, 2.0]])], [], ["A"])
    >>> lib = generate_library({"const": c}, "demo", Path(tempfile.mkdtemp()) / "out")
    >>> load_function(lib, "const")()["A"], np.load(lib.data[0])["A"].tolist()
    (DM([[0.1, 2]]), [[0.1, 2.0]])
    >>> "static const casadi_real" in lib.sources[0].read_text()
    True
    """
    if not _IDENT.match(name):
        raise ModelError(f"{name!r} is not a C identifier (letters, digits, _), needed as the "
                         "prefix of the generated symbols")
    for fn in functions:
        if not _IDENT.match(fn):
            raise ModelError(f"function name {fn!r} is not a C identifier")
    out_dir = Path(out_dir)
    check_destinations(out_dir, library_files(name, functions))   # before any C is written
    out_dir.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(dir=out_dir.parent, prefix=f".{out_dir.name}."))
    mask = os.umask(0)
    os.umask(mask)
    os.chmod(tmp, 0o777 & ~mask)            # mkdtemp makes 0700; DIR gets the usual mode
    try:
        sources, headers, symbols, io, data = [], [], [], {}, []
        for fn, f in functions.items():
            symbol = f"{name}_{fn}"
            cg = ca.CodeGenerator(f"{symbol}.c", {"with_header": True})
            cg.add(_renamed(f, symbol))
            cg.generate(str(tmp) + os.sep)
            sources.append(tmp / f"{symbol}.c")
            headers.append(f"{symbol}.h")
            symbols.append(symbol)
            io[fn] = {"symbol": symbol, **_io(f)}
            if not f.n_in():
                data.append(tmp / f"{symbol}.npz")
                np.savez(data[-1], **{f.name_out(i): np.array(v)
                                      for i, v in enumerate(f.call([]))})
                io[fn]["data"] = data[-1].name
        guard = f"{name.upper()}_H"
        (tmp / f"{name}.h").write_text(
            f"/* cmsgen generated C API of {name}: CasADi calling convention. */\n"
            f"#ifndef {guard}\n#define {guard}\n"
            + "".join(f'#include "{h}"\n' for h in headers) + f"#endif /* {guard} */\n")
        kernels = _write_kernels(tmp, name, functions.values())
        kernel_c = [k for k in kernels if k.suffix == ".c"]
        if compiled:
            compile_sources(sources, tmp / f"lib{name}.so", cc=cc, cflags=cflags,
                            kernels=kernel_c)
        meta = {"name": name, **dict(metadata or {}), "functions": io, "compiler": {
            "cc": cc, "cflags": list(cflags), "kernels": [k.name for k in kernel_c]}}
        (tmp / f"{name}.json").write_text(json.dumps(meta, indent=2) + "\n")
        move_into(tmp, out_dir)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return GeneratedLibrary(name, out_dir, out_dir / f"lib{name}.so", out_dir / f"{name}.h",
                            tuple(out_dir / s.name for s in sources), out_dir / f"{name}.json",
                            tuple(symbols), tuple(out_dir / p.name for p in data),
                            tuple(out_dir / p.name for p in kernels), compiled)


def load_function(lib: GeneratedLibrary | str | Path, fn: str,
                  name: str | None = None) -> ca.Function:
    """``casadi.external("<name>_<fn>", lib<name>.so)`` of a generated library.

    ``lib`` is the :class:`GeneratedLibrary` or the path of ``lib<name>.so``; ``name``
    overrides the symbol prefix read from the file name.

    See Also
    --------
    generate_library

    Examples
    --------
    >>> import tempfile
    >>> x = ca.SX.sym("x", 2)
    >>> with tempfile.TemporaryDirectory() as d:
    ...     lib = generate_library({"square": ca.Function("f", [x], [x * x])}, "demo",
    ...                            Path(d) / "out")
    ...     by_lib = load_function(lib, "square")
    ...     by_path = load_function(str(lib.library), "square")
    ...     renamed = Path(d) / "out" / "libother.so"
    ...     _ = lib.library.rename(renamed)
    ...     by_name = load_function(renamed, "square", name="demo")
    ...     print(by_lib.name(), by_lib([3.0, 4.0]).T, by_path([1.0, 2.0]).T,
    ...           by_name([0.5, -2.0]).T)
    demo_square [[9, 16]] [[1, 4]] [[0.25, 4]]
    """
    if isinstance(lib, GeneratedLibrary):
        return ca.external(f"{lib.name}_{fn}", str(lib.library))
    path = Path(lib)
    stem = name if name is not None else path.name.removeprefix("lib").removesuffix(".so")
    return ca.external(f"{stem}_{fn}", str(path))
