"""``cmsgen equations FILE --latex [-o OUT.tex] [--max-coordinates N] [--digits D]
[--no-omega-cross] [--set COMPONENT=SET[:NORMAL] …]``: the equations of motion of a small
model in LaTeX (section V-2-2).

Each coordinate's equation ``Σ M_kj(q) q̈_j + h_k(q, q̇) + Σ B_kj q̇_j + Σ K_kj q_j = 0`` and
the energies T, V are rendered by sympy from the CasADi graphs
(:func:`cmsgen.symbolic.latex.latex_equations`). Models with more generalised coordinates
than ``--max-coordinates`` (default 8) are refused (exit 2): their expressions fill pages;
``--set`` keeps fewer modes for this run, as on ``eig``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from cmsgen.api.equations import DEFAULT_MAX_COORDINATES, equations
from cmsgen.cli.common import (
    CLUSTER_FLAGS,
    add_cluster_options,
    add_runtime_options,
    cluster_arguments,
)
from cmsgen.cli.flags import flag_keys
from cmsgen.cli.output import atomic_write
from cmsgen.cli.paths import check_output_file, structure_keep
from cmsgen.cli.sets import FLAGS as SET_FLAGS
from cmsgen.cli.sets import add_set_option, structure_with_sets
from cmsgen.errors import InputError

__all__ = ["FLAGS", "register", "run"]

#: The flags of :func:`cmsgen.api.equations.equations`' keys.
FLAGS = {"digits": "--digits", "max_coordinates": "--max-coordinates"}


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``equations`` sub-command."""
    p = sub.add_parser("equations", help="the equations of motion of a small model in LaTeX")
    p.add_argument("file", help="structure file (TOML)")
    p.add_argument("--latex", action="store_true", required=True,
                   help="render in LaTeX (the only format)")
    p.add_argument("-o", "--output", metavar="OUT.tex",
                   help="write a LaTeX document here (default: standard output)")
    p.add_argument("--max-coordinates", type=int, default=DEFAULT_MAX_COORDINATES,
                   metavar="N", help="refuse models with more than N generalised "
                   f"coordinates (default {DEFAULT_MAX_COORDINATES})")
    p.add_argument("--digits", type=int, default=4, help="significant digits (default 4)")
    p.add_argument("--no-omega-cross", action="store_true",
                   help="drop the ω × u terms (eq. III-11)")
    add_set_option(p)
    add_runtime_options(p)
    add_cluster_options(p)
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Check the output, build the equations (:func:`cmsgen.api.equations.equations`), print
    or write the LaTeX."""
    read = structure_keep(args.file) if args.output else None
    if read is not None:
        check_output_file(args.output, "-o", read.keep)
    structure = structure_with_sets(args, None if read is None else read.source())
    try:
        with flag_keys({**CLUSTER_FLAGS, **SET_FLAGS, **FLAGS}):
            rep = equations(structure, digits=args.digits, omega_cross=not args.no_omega_cross,
                            max_coordinates=args.max_coordinates, **cluster_arguments(args))
    except InputError as exc:       # the model's size, blamed on the file: the flag, and --set
        if exc.key != "max_coordinates":
            raise
        raise InputError(f"{exc.message}; --set COMPONENT=SET:NORMAL keeps fewer",
                         file=exc.file, key="--max-coordinates") from None
    text = rep.document()
    if args.output:
        out = Path(args.output)
        try:
            atomic_write(out, lambda tmp: tmp.write_text(text, encoding="utf-8"))
        except OSError as exc:
            raise InputError(f"cannot write: {exc.strerror}", key="-o") from None
        print(f"{structure.name}: {rep.n_q} equations of motion written to {out}")
    else:
        print(text, end="")
    return 0
