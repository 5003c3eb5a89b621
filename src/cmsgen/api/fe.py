"""Validation and global FE eigen-analysis: ``cmsgen check``, ``cmsgen fe-eig``."""

from __future__ import annotations

import time
import warnings
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from cmsgen.analysis.condensed_eigen import condensed_eigensolve
from cmsgen.analysis.eigen import EigenResult, eigensolve, mode_capacity
from cmsgen.analysis.sturm import count_resolution, sturm_count
from cmsgen.api.arguments import count
from cmsgen.api.common import RIGID_HZ, _check_cutoff, _mode_count, _structure, locate_fault
from cmsgen.api.zero_energy import warn_zero_modes, zero_energy_allowance
from cmsgen.assembly.global_fe import GlobalFE, assemble_global
from cmsgen.errors import (
    IndefiniteError,
    InputWarning,
    MechanismError,
    ModelError,
    SolverError,
    file_prefix,
)
from cmsgen.fe.checks import FECheck, check_fe
from cmsgen.fe.condense import massless_dofs
from cmsgen.fe.model import FEModel
from cmsgen.model.components import build_component, build_components
from cmsgen.model.structure import Structure

__all__ = ["CheckReport", "FEEigReport", "GlobalCheck", "check", "fe_eig", "fe_mode_capacity",
           "solve_global", "warn_zero_modes", "zero_energy_allowance"]

_ERRORS: dict[str, type[ModelError]] = {"indefinite": IndefiniteError,
                                        "mechanism": MechanismError, "mass": ModelError}


@dataclass(frozen=True)
class GlobalCheck:
    """Sturm counts of the assembled model: ``n_negative`` eigenvalues below −δ, ``n_zero`` in
    [−δ, δ) against the ``allowed`` zero-energy modes (6 for a free root, plus one per free
    joint axis); ``location`` of the most negative strain energy when K is indefinite."""

    n_negative: int
    n_zero: int
    allowed: int
    zero_threshold: float
    location: str | None = None


@dataclass(frozen=True)
class CheckReport:
    """What ``cmsgen check`` found: the structure, its FE models, their import checks.

    ``accepted`` lists the faults a switch (``--allow-mechanism``, ``--allow-indefinite``)
    accepted on purpose; without the switch they raise. ``advice`` names mode sets that run
    but represent the structure poorly (:func:`cmsgen.synthesis.mode_advice.mode_set_advice`).
    ``unused`` names the components no instance uses: checked as the others (in
    ``components`` and ``checks``), outside the assembly.
    """

    structure: Structure
    components: dict[str, FEModel]
    checks: dict[str, FECheck]
    global_fe: GlobalFE
    timing_s: dict[str, float] = field(default_factory=dict)
    global_check: GlobalCheck | None = None
    accepted: tuple[str, ...] = ()
    rigid_hz: float = RIGID_HZ
    advice: tuple[str, ...] = ()
    unused: tuple[str, ...] = ()


@dataclass(frozen=True)
class FEEigReport:
    """Global FE eigen-analysis of a structure (``cmsgen fe-eig``)."""

    structure: Structure
    global_fe: GlobalFE
    result: EigenResult
    timing_s: dict[str, float]

    def to_json(self) -> dict:
        """The contract's JSON object."""
        s = self.result.sturm
        return {"name": self.structure.name,
                "fe_hz": [float(f) for f in self.result.frequencies_hz],
                "dof": {"fe": self.global_fe.n_dof}, "n_rigid": self.result.n_rigid(),
                "rigid_cutoff_hz": self.result.rigid_hz,
                "sturm": {"sigma_hz": s.sigma_hz, "count": s.count, "expected": s.expected,
                          "negative": s.negative, "ok": s.ok, "method": s.method},
                "timing_s": self.timing_s}


def _is_imported(structure: Structure, name: str) -> bool:
    return "generator" not in structure.components[name].fe


def _global_check(gfe: GlobalFE, delta: float) -> GlobalCheck:
    k, m = gfe.stiffness.tocsc(), gfe.mass.tocsc()
    allowed = zero_energy_allowance(gfe.structure)
    # where K ± δM has no reliable LDLᵀ (δ below its resolution, e.g. solids on spiders with
    # free joints: δ M beside ε ‖K‖), count at the shift the eigen-solve resolves instead
    for shift in dict.fromkeys((delta, max(delta, count_resolution(k, m)))):
        try:
            neg = sturm_count(k, m, -shift)
            zero = sturm_count(k, m, shift) - neg
            break
        except SolverError:
            continue
    else:
        return GlobalCheck(-1, -1, allowed, delta)
    delta = shift
    where = None
    if neg > 0:
        try:
            eigensolve(k, m, min(6, gfe.n_dof - 2))
        except IndefiniteError as exc:
            where = None if exc.vector is None else locate_fault(gfe, exc.vector)
        except (SolverError, np.linalg.LinAlgError):    # M not positive definite
            where = None
    return GlobalCheck(neg, zero, allowed, delta, where)


def check(path: str | Path | Structure, *, rigid_hz: float = RIGID_HZ,
          allow_mechanism: bool = False, allow_indefinite: bool = False,
          switch_names: Mapping[str, str] | None = None) -> CheckReport:
    """Validate a structure file (or a loaded structure) and every referenced matrix.

    Every component is checked (symmetry, rigid-body null space, Sturm counts at the
    rigid-body cut-off ``rigid_hz``, mass properties: :func:`cmsgen.fe.checks.check_fe`); the
    global model is assembled and its zero-energy modes counted against
    :func:`zero_energy_allowance`.

    Raises
    ------
    IndefiniteError
        K (of a component or of the assembly) not positive semi-definite, unless
        ``allow_indefinite``.
    MechanismError
        More zero-energy modes than allowed (a component > 6, the assembly > the allowance),
        unless ``allow_mechanism``.
    ModelError
        Total mass ≤ 0 or a negative mass diagonal entry (no switch accepts these).
    InputError
        A mode set that cannot be formed as asked, or mode sets that leave the low-order model
        no generalised coordinates (as every computing command refuses them).

    The message of the first two says which switch accepts the fault: the keyword
    (``allow_mechanism=True``), or its name in ``switch_names`` (keyed ``allow_mechanism``,
    ``allow_indefinite``: how the caller spells them, e.g. a command-line option).

    Examples
    --------
    >>> from pathlib import Path
    >>> rep = check(Path(__file__).parents[3] / "models" / "timoshenko_beam.toml")
    >>> rep.global_fe.n_dof > 0, rep.global_check.n_zero, rep.global_check.allowed
    (True, 0, 0)
    """
    rigid_hz = _check_cutoff(rigid_hz)
    t0 = time.perf_counter()
    with warnings.catch_warnings():       # unused components: validated here, not ignored
        warnings.simplefilter("ignore", InputWarning)
        structure = _structure(path)
    fes = build_components(structure)     # and those no instance uses, checked all the same:
    unused = {n: build_component(structure, n)
              for n in sorted(set(structure.components) - set(fes))}
    from cmsgen.assembly.placement import place_instances
    from cmsgen.model.components import instance_model_pair
    from cmsgen.model.overrides import no_coordinates_error
    from cmsgen.synthesis.mode_advice import asks_no_coordinates, mode_set_advice
    from cmsgen.synthesis.modesets import check_mode_counts

    pairs = {i: instance_model_pair(structure, fes, i) for i in structure.instances}
    counts = check_mode_counts(structure, {i: p[0] for i, p in pairs.items()},
                               place_instances(structure, fes),
                               {i: p[1] for i, p in pairs.items()})
    if asks_no_coordinates(structure, counts):      # every computing command refuses it
        raise no_coordinates_error(structure)
    t1 = time.perf_counter()
    checks = {name: check_fe(fe, rigid_hz=rigid_hz) for name, fe in {**fes, **unused}.items()}
    t2 = time.perf_counter()
    gfe = assemble_global(structure, fes)
    t3 = time.perf_counter()
    delta = max(checks[name].zero_threshold for name in fes)
    glob = _global_check(gfe, delta)
    t4 = time.perf_counter()
    faults = [(kind, f"component {name!r}: {msg}") for name, c in checks.items()
              for kind, msg in zip(c.kinds, c.errors, strict=True)]
    if glob.n_negative > 0:
        at = f" (most negative strain energy at {glob.location})" if glob.location else ""
        faults.append(("indefinite", f"assembled model: K not positive semi-definite: "
                       f"{glob.n_negative} eigenvalue(s) below "
                       f"-{glob.zero_threshold:.2g} rad²/s²{at}"))
    if glob.n_zero > glob.allowed:
        faults.append(("mechanism", f"assembled model: {glob.n_zero} zero-energy modes, the "
                       f"supports and free joint axes allow {glob.allowed}: a mechanism or "
                       "disconnected parts"))
    allow = {"mechanism": allow_mechanism, "indefinite": allow_indefinite, "mass": False}
    fatal = sorted([(k, msg) for k, msg in faults if not allow[k]],
                   key=lambda f: f[0] != "mass")        # a wrong mass first: it voids the rest
    if fatal:
        names = {k: f"{k}=True" for k in ("allow_mechanism", "allow_indefinite")}
        names.update(switch_names or {})
        switch = {"mechanism": f" ({names['allow_mechanism']} accepts it)",
                  "indefinite": f" ({names['allow_indefinite']} accepts it)", "mass": ""}
        raise _ERRORS[fatal[0][0]](f"{file_prefix(structure.path)}" + "; ".join(
            msg + switch[k] for k, msg in fatal))
    return CheckReport(structure, {**fes, **unused}, checks, gfe,
                       {"load": t1 - t0, "checks": t2 - t1, "assemble": t3 - t2,
                        "global_counts": t4 - t3}, glob, tuple(m for _, m in faults), rigid_hz,
                       mode_set_advice(structure), tuple(unused))


def fe_eig(path: str | Path | Structure, n_modes: int | None = None, *,
           rigid_hz: float = RIGID_HZ) -> FEEigReport:
    """Global finite-element eigen-analysis of the whole assembled structure.

    Parameters
    ----------
    path : str, Path or Structure
        The structure file (or an already loaded structure).
    n_modes : int, optional
        Number of modes, rigid-body modes included (at most :func:`fe_mode_capacity`); None:
        :data:`~cmsgen.api.common.DEFAULT_MODES`, or all there are if fewer (with a warning).
    rigid_hz : float
        Rigid-body cut-off (Hz): modes below it are reported at 0 Hz; eigenvalues below
        −(2π rigid_hz)² (beyond round-off) raise :class:`cmsgen.errors.IndefiniteError`
        naming the DOF of the most negative strain energy.

    Examples
    --------
    >>> from pathlib import Path
    >>> rep = fe_eig(Path(__file__).parents[3] / "models" / "timoshenko_beam.toml", 4)
    >>> rep.result.sturm.ok
    True
    """
    rigid_hz = _check_cutoff(rigid_hz)
    t0 = time.perf_counter()
    n_modes = None if n_modes is None else count(n_modes, "n_modes", None)
    structure = _structure(path)
    gfe = assemble_global(structure)
    t1 = time.perf_counter()
    n_modes = _mode_count(n_modes, fe_mode_capacity(gfe),
                          what="the global FE model's DOFs that carry mass")
    try:
        result = solve_global(gfe, n_modes, rigid_hz)
    except ModelError as exc:
        if structure.path is not None and str(structure.path) in str(exc):
            raise
        raise type(exc)(f"{file_prefix(structure.path)}global FE model: {exc}") from None
    warn_zero_modes(structure, result.n_rigid(), "global FE model",
                    eigenvalues=result.eigenvalues, rigid_hz=rigid_hz, bound=result.roundoff)
    t2 = time.perf_counter()
    timing = {"assemble": t1 - t0, **result.timing_s, "total": t2 - t0}
    return FEEigReport(structure, gfe, result, {k: float(np.round(v, 6))
                                                for k, v in timing.items()})


def fe_mode_capacity(gfe: GlobalFE) -> int:
    """The most modes :func:`solve_global` gives: those of the pencil of the DOFs that carry
    mass (the massless ones are condensed out), :func:`~cmsgen.analysis.eigen.mode_capacity`
    — all of them up to ``DENSE_MAX`` DOFs.

    Examples
    --------
    >>> from pathlib import Path
    >>> from cmsgen.model.loader import load_structure
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "timoshenko_beam.toml")
    >>> g = assemble_global(s)
    >>> g.n_dof, fe_mode_capacity(g)
    (240, 240)
    """
    return mode_capacity(gfe.n_dof - int(massless_dofs(gfe.mass).size))


def solve_global(gfe: GlobalFE, n_modes: int, rigid_hz: float = RIGID_HZ) -> EigenResult:
    """:func:`cmsgen.analysis.eigen.eigensolve` of the global model; an indefinite K raises
    :class:`cmsgen.errors.IndefiniteError` naming the structure and ``INSTANCE:NODE:DOF``.

    Examples
    --------
    >>> from pathlib import Path
    >>> from cmsgen.model.loader import load_structure
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "timoshenko_beam.toml")
    >>> solve_global(assemble_global(s), 3).n_rigid()
    0
    """
    try:
        return condensed_eigensolve(gfe.stiffness, gfe.mass, n_modes, rigid_hz=rigid_hz,
                                    zero_bound=gfe.zero_bound)
    except IndefiniteError as exc:
        where = None if exc.vector is None else locate_fault(gfe, exc.vector)
        raise IndefiniteError(f"{file_prefix(gfe.structure.path)}global FE model: {exc.message}",
                              location=where, vector=exc.vector) from None
