"""The equations of motion of a small model in LaTeX: ``cmsgen equations`` (section V-2-2).

Each coordinate's equation ``Σ_j M_kj(q) q̈_j + h_k(q, q̇) + Σ_j B_kj q̇_j + Σ_j K_kj q_j =
Σ_l Q_kl(q) u_l`` (eq. V-12, method III) and the energies T, V are rendered by sympy from the
CasADi graphs (:func:`cmsgen.symbolic.latex.latex_equations`). A model with more generalised
coordinates than ``max_coordinates`` is refused: its expressions fill pages; ``mode_sets``
keeps fewer modes, as on :func:`~cmsgen.api.eig`.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from cmsgen.api.arguments import count
from cmsgen.api.common import _structure, _with_sets
from cmsgen.errors import InputError
from cmsgen.model.structure import Structure
from cmsgen.runtime.cluster import Runner, open_runner

if TYPE_CHECKING:                   # sympy is loaded on the first call only
    from cmsgen.symbolic.latex import LatexEquations

__all__ = ["DEFAULT_MAX_COORDINATES", "EquationsReport", "document", "equations"]

#: Largest model rendered unless ``max_coordinates`` allows more.
DEFAULT_MAX_COORDINATES = 8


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


@dataclass(frozen=True)
class EquationsReport:
    """The rendered equations (``latex``: one string per coordinate, T, V and the legend
    ``q_k`` → coordinate name) of ``structure``, a model of ``n_q`` coordinates."""

    structure: Structure
    n_q: int
    latex: LatexEquations

    def document(self) -> str:
        """The stand-alone LaTeX document (:func:`document`)."""
        return document(self.structure.name, self.latex)

    def to_json(self) -> dict:
        """``{"name", "coordinates", "equations": [TeX], "kinetic", "potential", "legend"}``."""
        return {"name": self.structure.name, "coordinates": self.n_q,
                "equations": list(self.latex.equations), "kinetic": self.latex.kinetic,
                "potential": self.latex.potential, "legend": dict(self.latex.legend)}


def equations(path: str | Path | Structure, *, digits: int = 4, omega_cross: bool = True,
              max_coordinates: int = DEFAULT_MAX_COORDINATES,
              mode_sets: Mapping[str, str] | None = None,
              workers: int | Runner | None = None,
              scheduler: str | None = None) -> EquationsReport:
    r"""The equations of motion of a small structure in LaTeX (module docstring).

    Parameters
    ----------
    path : str, Path or Structure
        The structure file, or a loaded structure.
    digits : int
        Significant digits of the printed coefficients, 1 … 17.
    omega_cross : bool
        Keep the ω × u terms (eq. III-11).
    max_coordinates : int
        Refuse models with more generalised coordinates than this (at least 1).
    mode_sets : mapping, optional
        ``{COMPONENT: "SET[:NORMAL]"}`` overrides, as ``--set``.
    workers, scheduler
        Where the component reductions run (:mod:`cmsgen.runtime.cluster`).

    Returns
    -------
    EquationsReport

    Raises
    ------
    InputError
        Keyed by the parameter at fault (``digits``, ``max_coordinates``, ``mode_sets``), or
        by the file's ``attach.driven_axes`` for a model with driven axes (not rendered).

    Examples
    --------
    >>> f = Path(__file__).parents[3] / "models" / "imported_frame" / "imported_frame.toml"
    >>> rep = equations(f, mode_sets={"frame": "free:2"})
    >>> rep.n_q, len(rep.latex.equations), rep.document().startswith(r"\documentclass")
    (8, 8, True)
    >>> equations(f)
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: ...: max_coordinates: the model has 18 generalised coordinates, ...
    """
    digits = count(digits, "digits", 1, 17)
    max_coordinates = count(max_coordinates, "max_coordinates", 1)
    structure = _with_sets(_structure(path), mode_sets)
    from cmsgen.symbolic.linear import symbolic_model

    with open_runner(workers, scheduler) as run:
        model = symbolic_model(structure, omega_cross=bool(omega_cross), runner=run)
    if model.n_q > max_coordinates:
        raise InputError(f"the model has {model.n_q} generalised coordinates, more than "
                         f"{max_coordinates}: its equations are too big to print (keep fewer "
                         "modes, or raise the limit)",
                         file=structure.path, key="max_coordinates")
    if model.layout.n_driven:
        raise InputError("LaTeX rendering of driven joint axes is not provided",
                         file=structure.path, key="attach.driven_axes")
    from cmsgen.symbolic.latex import latex_equations  # sympy: imported by this function only

    return EquationsReport(structure, model.n_q, latex_equations(model, digits=digits))
