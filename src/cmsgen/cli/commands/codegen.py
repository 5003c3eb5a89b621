"""``cmsgen codegen FILE -o DIR [--input ITEM …] [--output ITEM …] [--cc CC] [--cflags F]
[--strict] [--json]``: emit and compile the C functions of the generated C API."""

from __future__ import annotations

import argparse
import shlex

from cmsgen.cli.common import (
    CLUSTER_FLAGS,
    add_cluster_options,
    add_runtime_options,
    cluster_arguments,
)
from cmsgen.cli.flags import flag_keys
from cmsgen.cli.output import emit_json
from cmsgen.cli.paths import check_output_dir, structure_keep

__all__ = ["FLAGS", "register", "run"]

#: The flag of each parameter of :func:`cmsgen.api.codegen` (keys of its input errors).
FLAGS = {"inputs": "--input", "outputs": "--output", "cc": "--cc", "cflags": "--cflags",
         "strict": "--strict", "out_dir": "-o", **CLUSTER_FLAGS}


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``codegen`` sub-command."""
    p = sub.add_parser("codegen", help="emit and compile the C functions of the model")
    p.add_argument("file", help="structure file (TOML)")
    p.add_argument("-o", "--out", required=True, metavar="DIR",
                   help="folder for the generated C sources and the compiled library")
    p.add_argument("--input", action="append", default=None, metavar="DOFADDR|NAME:AXIS",
                   help="inputs u (default: the file's loads)")
    p.add_argument("--output", action="append", default=None,
                   metavar="DOFADDR[:QUANTITY]|NAME:AXIS[:angle|rate]",
                   help="outputs y of <name>_output (default: the file's outputs)")
    p.add_argument("--cc", default="cc", help="C compiler (default cc)")
    p.add_argument("--cflags", default="-O2 -fPIC", help="compiler flags (default -O2 -fPIC)")
    p.add_argument("--strict", action="store_true",
                   help="refuse to build where the generated code cannot use cmsgen's fast "
                        "path (C kernels, tested CasADi) instead of warning")
    p.add_argument("--json", action="store_true", help="one JSON object on standard output")
    add_runtime_options(p)
    add_cluster_options(p)
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Generate, compile and report."""
    from cmsgen.api import codegen
    from cmsgen.api.codegen import library_outputs

    read = structure_keep(args.file)
    writes = None if read.structure is None else set(library_outputs(read.structure.name))
    check_output_dir(args.out, "-o", read.keep, None if writes is None else writes.__contains__)
    with flag_keys(FLAGS):
        rep = codegen(read.source(), args.out, inputs=args.input, outputs=args.output, cc=args.cc,
                      cflags=tuple(shlex.split(args.cflags)), strict=args.strict,
                      **cluster_arguments(args))
    if args.json:
        emit_json(rep.to_json())
        return 0
    print(f"{len(rep.coordinates)} generalised coordinates, {len(rep.inputs)} inputs, "
          f"{len(rep.outputs)} outputs; wrote {rep.library.directory}:")
    for f in rep.library.files:
        print(f"  {f}")
    return 0
