"""Frequency response: ``cmsgen frf`` (direct or modal, CMS and global FE)."""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from cmsgen.analysis.frf import QUANTITIES, frf_direct
from cmsgen.analysis.modal_frf import frf_modal
from cmsgen.analysis.rigid_energy import NullPrecision
from cmsgen.analysis.zero_modes import roundoff
from cmsgen.api.arguments import check_load, count, names, number
from cmsgen.api.common import _check_modes, _round, _structure, _with_sets
from cmsgen.api.frf_bounds import check_bounded, warn_fe_undamped
from cmsgen.assembly.global_fe import GlobalFE, assemble_global
from cmsgen.errors import InputError
from cmsgen.memory import check_memory
from cmsgen.model.loader import parse_dof_address
from cmsgen.model.node_items import DofAddress, Load
from cmsgen.model.structure import Structure
from cmsgen.runtime.cluster import Runner, open_runner
from cmsgen.runtime.progress import stage
from cmsgen.spec import (
    MAX_AMPLITUDE,
    MAX_ANGLE_DEG,
    MAX_FREQUENCY_HZ,
    check_item_maximum,
    check_maximum,
)
from cmsgen.synthesis.dofmap import (
    check_not_clamped,
    dof_rows,
    force_matrix,
    physical_shapes,
)
from cmsgen.synthesis.reduced import ReducedModel, synthesise
from cmsgen.synthesis.rigid_motion import rigid_columns
from cmsgen.synthesis.solve import eigen_roundoff

__all__ = ['FrfReport', 'frf', 'parse_force']


def parse_force(text: str, where: str = "forces") -> Load:
    """``INSTANCE:NODE:DOF[:AMP[:PHASE]]`` (phase in degrees) as a :class:`Load`; |AMP| ≤
    :data:`~cmsgen.spec.MAX_AMPLITUDE`, |PHASE| ≤ :data:`~cmsgen.spec.MAX_ANGLE_DEG`.

    Examples
    --------
    >>> parse_force("panel_left:25:uz:2:90")
    Load(dof=DofAddress(instance='panel_left', node=25, dof='uz'), amplitude=2.0, phase_deg=90.0)
    """
    parts = text.split(":")
    if not 3 <= len(parts) <= 5:
        raise InputError(f"{text!r} is not of the form INSTANCE:NODE:DOF[:AMP[:PHASE]]",
                         key=where)
    address = parse_dof_address(":".join(parts[:3]), where)
    try:
        nums = [float(v) for v in parts[3:]]
    except ValueError:
        raise InputError(f"{text!r}: amplitude and phase must be numbers", key=where) from None
    if not np.all(np.isfinite(nums)):
        raise InputError(f"{text!r}: amplitude and phase must be finite", key=where)
    for value, maximum, what, unit in zip(nums, (MAX_AMPLITUDE, MAX_ANGLE_DEG),
                                          ("amplitude", "phase"), ("", " deg"), strict=False):
        check_item_maximum(text, what, value, maximum, where, unit)
    return Load(address, *nums)


@dataclass(frozen=True)
class FrfReport:
    """Frequency response at the requested DOFs (complex, one row per response)."""

    freq_hz: np.ndarray
    responses: tuple[DofAddress, ...]
    values: np.ndarray
    quantity: str
    timing_s: dict[str, float]
    fe_values: np.ndarray | None = None
    modal: int | None = None
    dof: dict[str, int] = field(default_factory=dict)

    def to_json(self) -> dict:
        """The contract's JSON object."""
        resp = []
        for k, a in enumerate(self.responses):
            r = {"dof": str(a), "real": self.values[k].real.tolist(),
                 "imag": self.values[k].imag.tolist()}
            if self.fe_values is not None:
                r["fe_real"] = self.fe_values[k].real.tolist()
                r["fe_imag"] = self.fe_values[k].imag.tolist()
            resp.append(r)
        return {"freq_hz": self.freq_hz.tolist(), "quantity": self.quantity,
                "method": "direct" if self.modal is None else f"modal:{self.modal}",
                "responses": resp, "dof": self.dof, "timing_s": self.timing_s}


def _frequencies(fmin: float, fmax: float, points: int) -> np.ndarray:
    """``points`` frequencies from ``fmin`` to ``fmax``; one point is one frequency, so
    ``fmax`` must then equal ``fmin`` (it was ignored)."""
    fmin, fmax = number(fmin, "fmin", 0.0), number(fmax, "fmax")
    check_maximum(fmin, MAX_FREQUENCY_HZ, "fmin", " Hz")
    points = count(points, "points")
    if points == 1 and fmax != fmin:
        raise InputError(f"one point is one frequency: it must equal the lowest one ({fmin}), "
                         f"got {fmax}", key="fmax")
    if points > 1 and not fmax > fmin:
        raise InputError(f"must be a frequency above the lowest one ({fmin}), got {fmax}",
                         key="fmax")
    check_maximum(fmax, MAX_FREQUENCY_HZ, "fmax", " Hz")
    # the grid, and per response a complex value and its FE twin at every frequency
    check_memory(points * 8 * 16, f"{points} frequencies", key="points")
    return np.linspace(fmin, fmax, points)


def frf(path: str | Path | Structure, forces: Sequence[str | Load],
        responses: Sequence[str | DofAddress], fmin: float, fmax: float, points: int, *,
        modal: int | None = None, quantity: str = "displacement",
        compare_fe: bool = False, mode_sets: Mapping[str, str] | None = None,
        workers: int | Runner | None = None, scheduler: str | None = None) -> FrfReport:
    """Frequency response of the synthesised model, direct (V-82) or modal (V-87).

    ``forces`` and ``responses`` are lists (of ``INSTANCE:NODE:DOF[:AMP[:PHASE]]`` strings or
    :class:`Load` objects, of ``INSTANCE:NODE:DOF`` strings or :class:`DofAddress` objects);
    ``mode_sets`` overrides component mode sets as :func:`~cmsgen.api.eig` does (``--set``).

    The component reductions and the blocks of frequencies (of the low-order model, and with
    ``compare_fe`` of the global FE model) are tasks of ``workers`` processes or the Dask
    ``scheduler`` (:mod:`cmsgen.runtime.cluster`; by default in this process unless the work
    is large).

    Examples
    --------
    >>> rep = frf(Path(__file__).parents[3] / "models" / "platform_with_panels.toml",
    ...           ["panel_left:25:uz"], ["panel_left:25:uz"], 0.1, 1.0, 3)
    >>> rep.values.shape
    (1, 3)
    """
    if quantity not in QUANTITIES:
        raise InputError(f"must be one of {', '.join(QUANTITIES)}, got {quantity!r}",
                         key="quantity")
    forces = names(forces, "forces", (str, Load))
    responses = names(responses, "responses", (str, DofAddress))
    if not forces:
        raise InputError("at least one force is needed", key="forces")
    if not responses:
        raise InputError("at least one response DOF is needed", key="responses")
    freq = _frequencies(fmin, fmax, points)
    modal = None if modal is None else count(modal, "modal", None)
    loads = [check_load(f) if isinstance(f, Load) else parse_force(f) for f in forces]
    if all(ld.amplitude == 0.0 for ld in loads):
        raise InputError(f"{', '.join(str(ld.dof) for ld in loads)}: every force has amplitude "
                         "0, so the response is zero whatever the model", key="forces")
    outs = tuple(parse_dof_address(str(r), "responses", need_dof=False)   # checked as text
                 if isinstance(r, DofAddress) else parse_dof_address(r, "responses")
                 for r in responses)
    t0 = time.perf_counter()
    structure = _with_sets(_structure(path), mode_sets)
    _refuse_held(structure, loads, outs)
    with open_runner(workers, scheduler) as run:
        return _frf(structure, loads, outs, freq, modal, quantity, compare_fe, run, t0)


def _refuse_held(structure: Structure, loads: Sequence[Load], outs: Sequence[DofAddress]
                 ) -> None:
    """Refuse a force or a response at a DOF a clamp holds (a clamped node, a joint node
    joined to one through its locked or driven axes, :func:`~cmsgen.model.clamps.held_by_clamp`;
    a driven axis stays at its angle here): the force would act on the support, the
    response would be zero at every frequency. A DOF a free joint axis turns is kept."""
    for ld in loads:
        check_not_clamped(structure, ld.dof, "forces", driven=True)
    for a in outs:
        check_not_clamped(structure, a, "responses", "response", driven=True)


def _fe_rigid(gfe: GlobalFE, model: ReducedModel, rigid: np.ndarray) -> np.ndarray:
    """The rigid-body motions ``rigid`` (n_q, r) of model D on the global FE DOFs z (N, r):
    the least-squares solution of L_j z = u_j for every instance (u_j their physical motion,
    exact where the motion is rigid; :func:`~cmsgen.analysis.frf.rigid_split` checks it)."""
    insts = list(gfe.expansion)
    lift = sp.vstack([gfe.expansion[i] for i in insts]).tocsr()
    u = np.vstack([physical_shapes(model, i, rigid) for i in insts])
    solve = spla.factorized((lift.T @ lift).tocsc())    # one factorisation for every column
    rhs = lift.T @ u
    return np.column_stack([solve(rhs[:, k]) for k in range(rigid.shape[1])])


def _frf(structure: Structure, loads: Sequence[Load], outs: tuple[DofAddress, ...],
         freq: np.ndarray, modal: int | None, quantity: str, compare_fe: bool, run: Runner,
         t0: float) -> FrfReport:
    with stage("component reductions and synthesis"):
        model = synthesise(structure, runner=run)
    if modal is not None:
        _check_modes(modal, model.n_dof, "modal")
    q = force_matrix(model, loads, "forces")
    c = dof_rows(model, outs, "responses")
    check_bounded(model, freq)
    t1 = time.perf_counter()
    kw = {"structural": model.structural, "viscous": model.viscous, "quantity": quantity,
          "runner": run}
    rigid = rigid_columns(model)[0] if model.n_rigid else None
    # what eig resolves as zero energy (round-off, an imported file's digits): the rigid
    # motions of a free 7-digit component are null in K only to that; above it they are not
    # rigid (a soft spring to ground), as eig counts them
    loss = max(structure.component_of(i).damping.structural for i in structure.instances)
    precision = NullPrecision(lambda v: eigen_roundoff(model, v), loss,
                              lambda v: eigen_roundoff(model, v, data=False))
    values = (frf_direct(model.stiffness, model.mass, q, c, freq, rigid=rigid,
                         precision=precision, **kw)
              if modal is None
              else frf_modal(model.stiffness, model.mass, q, c, freq, modal, key="modal",
                             rigid=rigid, precision=precision, **kw))
    t2 = time.perf_counter()
    timing = {"synthesis": t1 - t0, "response": t2 - t1}
    fe_values, dof = None, {"cms": model.n_dof}
    if compare_fe:
        with stage("global FE assembly"):
            gfe = assemble_global(structure)
        sel_f = sp.vstack([gfe.selector(ld.dof, "forces") for ld in loads]).T.tocsr()
        amp = np.array([ld.amplitude * np.exp(1j * np.deg2rad(ld.phase_deg)) for ld in loads])
        sel_o = sp.vstack([gfe.selector(a, "responses") for a in outs]).tocsr()
        warn_fe_undamped(structure, gfe, freq)
        fe_values = frf_direct(gfe.stiffness, gfe.mass, sel_f @ amp, sel_o, freq,
                               structural=gfe.structural, viscous=gfe.viscous,
                               quantity=quantity, runner=run,
                               rigid=None if rigid is None else _fe_rigid(gfe, model, rigid),
                               precision=NullPrecision(lambda v: np.maximum(
                                   roundoff(gfe.stiffness, v), gfe.zero_bound), loss))
        timing["fe"] = time.perf_counter() - t2
        dof["fe"] = gfe.n_dof
    timing["total"] = time.perf_counter() - t0
    return FrfReport(freq, outs, values, quantity, _round(timing), fe_values, modal, dof)
