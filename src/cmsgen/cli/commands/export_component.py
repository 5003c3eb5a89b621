"""``cmsgen export-component FILE --component NAME -o OUT``: a component's reduced K and M."""

from __future__ import annotations

import argparse
from pathlib import Path

from cmsgen.api.export_component import export_component
from cmsgen.cli.common import (
    CLUSTER_FLAGS,
    add_cluster_options,
    add_runtime_options,
    cluster_arguments,
)
from cmsgen.cli.flags import flag_keys
from cmsgen.cli.paths import check_output_file, structure_keep

__all__ = ["FLAGS", "register", "run"]

#: The flag of each parameter of :func:`cmsgen.api.export_component.export_component` (keys
#: of its input errors).
FLAGS = {"component": "--component", "binary": "--binary", "out": "-o"}


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``export-component`` sub-command."""
    p = sub.add_parser("export-component",
                       help="write a component's reduced K and M (OP4 + BDF or Matrix Market)")
    p.add_argument("file", help="structure file (TOML)")
    p.add_argument("--component", required=True, help="the [component.NAME] to export")
    p.add_argument("-o", "--output", required=True, metavar="OUT.op4|FOLDER",
                   help="OUT.op4 (with OUT.bdf beside it) or a folder (an existing one, or a "
                        "new name without an extension) for Matrix Market; written all or "
                        "none")
    p.add_argument("--binary", action="store_true",
                   help="binary OP4: refused (pyNastran's binary writer is broken); "
                   "ASCII OP4 is written without it")
    add_runtime_options(p)
    add_cluster_options(p)
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Export (every destination checked before any work) and list the files written."""
    out = Path(args.output)
    read = structure_keep(args.file)
    if out.suffix.lower() == ".op4":       # OUT.op4 and OUT.bdf beside it
        for name in (out, out.with_suffix(".bdf")):
            check_output_file(name, "-o", read.keep)
    with flag_keys({**FLAGS, **CLUSTER_FLAGS}):
        rep = export_component(read.source(), args.component, args.output, binary=args.binary,
                               **cluster_arguments(args))
    print(f"{rep.component} (instance {rep.instance}): boundary node {rep.boundary_node} "
          f"(6 DOFs) + {rep.n_modal} modal coordinates")
    for f in rep.files:
        print(f"  wrote {f}")
    return 0
