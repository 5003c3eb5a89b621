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
from typing import TYPE_CHECKING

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
from cmsgen.runtime.cluster import open_runner
from cmsgen.symbolic.linear import symbolic_model

if TYPE_CHECKING:
    from cmsgen.symbolic.latex import LatexEquations

__all__ = ["DEFAULT_MAX_COORDINATES", "document", "register", "run"]

#: Largest model printed unless ``--max-coordinates`` allows more.
DEFAULT_MAX_COORDINATES = 8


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


def document(name: str, eqs: LatexEquations) -> str:
    r"""A stand-alone LaTeX document of the equations, energies and symbol legend.

    Examples
    --------
    >>> from cmsgen.symbolic.latex import LatexEquations
    >>> doc = document("m", LatexEquations(("q_{1} = 0",), "T", "V", {"q_{1}": "m:eta1"}))
    >>> "\\begin{document}" in doc and "m:eta1" in doc
    True
    """
    def esc(text: str) -> str:
        return text.replace("_", r"\_")

    lines = [r"\documentclass{article}", r"\usepackage{amsmath}", r"\allowdisplaybreaks",
             r"\begin{document}", rf"\section*{{Equations of motion of {esc(name)}}}",
             r"\begin{align}"]
    lines.append(" \\\\\n".join(f"  & {e}" for e in eqs.equations))
    lines += [r"\end{align}", r"Kinetic and elastic potential energy:", r"\begin{align*}",
              f"  T &= {eqs.kinetic} \\\\", f"  V &= {eqs.potential}", r"\end{align*}",
              r"\begin{tabular}{ll}", r"symbol & coordinate \\ \hline"]
    lines += [f"${sym}$ & \\texttt{{{esc(name_)}}} \\\\" for sym, name_ in eqs.legend.items()]
    lines += [r"\end{tabular}", r"\end{document}", ""]
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    """Build the symbolic model, refuse big ones, print or write the LaTeX."""
    if args.max_coordinates < 1:
        raise InputError(f"must be at least 1, got {args.max_coordinates}",
                         key="--max-coordinates")
    if not 1 <= args.digits <= 17:
        raise InputError(f"must be between 1 and 17, got {args.digits}", key="--digits")
    if args.output:
        check_output_file(args.output, "-o", structure_keep(args.file))
    structure = structure_with_sets(args)
    with flag_keys({**CLUSTER_FLAGS, **SET_FLAGS}), open_runner(**cluster_arguments(args)) as run:
        model = symbolic_model(structure, omega_cross=not args.no_omega_cross, runner=run)
    if model.n_q > args.max_coordinates:
        raise InputError(f"the model has {model.n_q} generalised coordinates, more than "
                         f"{args.max_coordinates}: its equations are too big to print (use "
                         "fewer modes with --set, or raise --max-coordinates)", file=args.file,
                         key="--max-coordinates")
    if model.layout.n_driven:
        raise InputError("LaTeX rendering of driven joint axes is not provided",
                         file=args.file, key="attach.driven_axes")
    from cmsgen.symbolic.latex import latex_equations  # sympy: imported by this command only

    text = document(structure.name, latex_equations(model, digits=args.digits))
    if args.output:
        out = Path(args.output)
        try:
            atomic_write(out, lambda tmp: tmp.write_text(text, encoding="utf-8"))
        except OSError as exc:
            raise InputError(f"cannot write: {exc.strerror}", key="-o") from None
        print(f"{structure.name}: {model.n_q} equations of motion written to {out}")
    else:
        print(text, end="")
    return 0
