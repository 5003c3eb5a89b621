"""An imported component's stiffness checked before it is reduced: positive semi-definite.

A component's mode set sees only part of its spectrum: the shift-invert Lanczos of a free
set finds the eigenvalues nearest 0 and drops the ``n_zero`` lowest as rigid-body modes, so
the eigenvalue of an imported K with a wrong sign (a negative diagonal entry, a sign error of
an exporter) far below 0 was never computed, and one of the rigid-body directions it spoils
was dropped with it: ``eig``, ``frf``, ``modes`` reported a free structure with 5 rigid-body
modes, exit 0, and ``ss`` failed on "the root mode set has 5 rigid columns". ``cmsgen check``
counted it (a Sturm count at −δ, :func:`cmsgen.fe.checks.check_fe`); every reduction of an
imported component now counts it the same way (one symmetric factorisation of K + δM per
distinct reduction, none on a mode-set cache hit) and refuses it, naming the DOF with the
most negative strain energy of the lowest mode. Generated components are positive
semi-definite by construction and are not counted.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from cmsgen.analysis.lanczos import lowest_pair
from cmsgen.analysis.sturm import sturm_count
from cmsgen.analysis.zero_modes import RIGID_HZ
from cmsgen.errors import InputError, ModelError, SolverError
from cmsgen.fe.count_pencil import count_pencil
from cmsgen.fe.model import FEModel
from cmsgen.model.structure import Structure
from cmsgen.modes import Interface
from cmsgen.spec import join

__all__ = ["before_reduction", "is_imported", "refuse_indefinite_stiffness"]


def is_imported(structure: Structure, component: str) -> bool:
    """Whether ``component``'s FE model is read from files (not a generator, not given)."""
    comp = structure.components[component]
    return (comp.continuous is None and "generator" not in comp.fe
            and comp.modes.set != "given")


def before_reduction(structure: Structure, instance: str, fe: FEModel,
                     interfaces: Sequence[Interface], boundary: Sequence[int],
                     check: Callable | None = None) -> None:
    """The checks of ``instance``'s reduction on its eigenproblem model ``fe``, run before
    it is reduced (not on a mode-set cache hit): an imported K positive semi-definite
    (:func:`refuse_indefinite_stiffness`), then the request (``check``, by default
    :func:`~cmsgen.synthesis.modesets.check_mode_count`)."""
    if check is None:
        from cmsgen.synthesis.modesets import check_mode_count as check

    if is_imported(structure, structure.component_of(instance).name):
        refuse_indefinite_stiffness(structure, instance, fe)
    check(structure, instance, fe, list(interfaces), list(boundary))


def refuse_indefinite_stiffness(structure: Structure, instance: str, fe: FEModel,
                                rigid_hz: float = RIGID_HZ) -> None:
    """Raise an :class:`~cmsgen.errors.InputError` (the structure file, the component's
    ``fe`` key) when the eigenproblem model ``fe`` of ``instance`` has eigenvalues of (K, M)
    below −δ, δ the rigid-body bound ``cmsgen check`` uses (module docstring).

    Examples
    --------
    >>> from pathlib import Path
    >>> from cmsgen.model.loader import load_structure
    >>> from cmsgen.model.components import build_component
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "imported_frame"
    ...                    / "imported_frame.toml")
    >>> fe = build_component(s, "frame")
    >>> refuse_indefinite_stiffness(s, "frame", fe)
    >>> k = fe.stiffness.tolil(); k[0, 0] = -k[0, 0]
    >>> import dataclasses
    >>> refuse_indefinite_stiffness(s, "frame", dataclasses.replace(fe, stiffness=k.tocsr()))
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: ...component.frame.fe: ...K is not positive semi-definite: 1 \
eigenvalue(s) of (K, M) below ...(most negative strain energy at frame:101:ux)...
    """
    p = count_pencil(fe, rigid_hz)          # the pencil and δ cmsgen check counts on
    k_c, m_c, rows, delta = p.stiffness_c.tocsc(), p.mass_c.tocsc(), p.rows_c, p.delta
    try:
        negative = sturm_count(k_c, m_c, -delta)
    except SolverError:          # no reliable count: the reduction's own checks stand
        return
    if not negative:
        return
    try:
        low, vec = lowest_pair(k_c, m_c, -delta, None)
    except (SolverError, ModelError, np.linalg.LinAlgError, ValueError):
        low, vec = -np.inf, None
    where, lowest = "", ""
    if vec is not None:
        dof = int(rows[int(np.argmin(vec * (k_c @ vec)))])
        where = f" (most negative strain energy at {fe.row_address(instance, dof)})"
    if np.isfinite(low):
        lowest = f", the lowest {low:.3g} rad²/s²"
    comp = structure.component_of(instance).name
    raise InputError(f"instance {instance!r}: {fe.source}: K is not positive semi-definite: "
                     f"{negative} eigenvalue(s) of (K, M) below -{delta:.2g} rad²/s² (the "
                     f"rigid-body cut-off){lowest}{where}: no mode set represents it "
                     "(cmsgen check reports it too)", file=structure.path,
                     key=join(join("component", comp), "fe"))
