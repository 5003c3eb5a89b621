"""Eigen-analysis of the low-order model: ``cmsgen eig`` (model D, methods I–III, ``--at``)."""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from cmsgen.analysis.mac import REPEATED_RTOL, pair_modes
from cmsgen.analysis.zero_modes import classify_modes
from cmsgen.api.arguments import count, folder, names
from cmsgen.api.common import (
    MAC_FLAG,
    RIGID_HZ,
    _check_cutoff,
    _check_modes,
    _mode_count,
    _round,
    _structure,
    _with_sets,
)
from cmsgen.api.fe import fe_mode_capacity, solve_global, warn_zero_modes
from cmsgen.api.turned import turned, turned_joint_axes
from cmsgen.assembly.global_fe import assemble_global
from cmsgen.errors import IndefiniteError, InputError, SolverError, file_prefix
from cmsgen.model.structure import Structure
from cmsgen.modes import ModeSetCache
from cmsgen.runtime.cluster import Runner, open_runner
from cmsgen.synthesis.reduced import ReducedModel, synthesise
from cmsgen.synthesis.solve import COND_WARN, deflated_eigh, reduced_eigen, warn_ill_conditioned

__all__ = ['CmsEigReport', 'eig', 'refuse_continuous']


@dataclass(frozen=True)
class CmsEigReport:
    """Eigen-analysis of the synthesised model, optionally against the global FE model.

    ``cond_mass`` is the 2-norm condition number of the low-order mass matrix as assembled,
    ``cond_mass_scaled`` that of the Jacobi-scaled matrix the eigen-solve factorises
    (:mod:`cmsgen.synthesis.solve`). ``mac_value`` is the subspace MAC of the groups of
    repeated roots (:func:`cmsgen.analysis.mac.pair_modes`).
    """

    structure: Structure
    model: ReducedModel | None      # the model D (None for the symbolic methods I, II, --at)
    cms_hz: np.ndarray
    timing_s: dict[str, float]
    method: str = "III"
    n_dof: int = 0                  # generalised coordinates of the low-order model
    n_rigid: int = 0
    fe_hz: np.ndarray | None = None
    fe_dof: int | None = None
    mac_pair: np.ndarray | None = None      # FE mode paired with each CMS mode
    mac_value: np.ndarray | None = None
    reductions: dict[str, int] | None = None  # component reductions done / reused
    cond_mass: float | None = None
    cond_mass_scaled: float | None = None
    rigid_hz: float = RIGID_HZ

    @property
    def difference_pct(self) -> np.ndarray | None:
        """100 (CMS − FE) / FE by order (NaN for rigid-body modes, FE at 0 Hz)."""
        if self.fe_hz is None:
            return None
        fe = np.asarray(self.fe_hz)
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(fe > self.rigid_hz, 100.0 * (self.cms_hz - fe) / fe, np.nan)

    def to_json(self) -> dict:
        """The contract's JSON object (``difference_pct`` null for rigid-body modes)."""
        out: dict = {"name": self.structure.name, "method": self.method,
                     "cms_hz": [float(f) for f in self.cms_hz],
                     "dof": {"cms": self.n_dof}, "n_rigid": self.n_rigid,
                     "rigid_cutoff_hz": self.rigid_hz, "timing_s": self.timing_s}
        if self.cond_mass is not None:
            out["cond_mass"] = self.cond_mass
            out["cond_mass_scaled"] = self.cond_mass_scaled
        if self.reductions is not None:
            out["reductions"] = self.reductions
        if self.fe_hz is not None:
            out["fe_hz"] = [float(f) for f in self.fe_hz]
            out["difference_pct"] = [None if np.isnan(d) else float(d)
                                     for d in self.difference_pct]
            out["dof"] = {"fe": self.fe_dof, "cms": self.n_dof}
        if self.mac_pair is not None:
            out["mac"] = {"fe_mode": [int(i) + 1 if i >= 0 else None for i in self.mac_pair],
                          "value": [None if i < 0 else float(v)
                                    for i, v in zip(self.mac_pair, self.mac_value,
                                                    strict=True)],
                          "flag_below": MAC_FLAG, "repeated_rtol": REPEATED_RTOL}
        return out


def eig(path: str | Path | Structure, n_modes: int | None = None, *, method: str = "III",
        compare_fe: bool = False, at: Sequence[str] = (),
        cache_dir: str | Path | None = None, rigid_hz: float = RIGID_HZ,
        mode_sets: Mapping[str, str] | None = None, workers: int | Runner | None = None,
        scheduler: str | None = None) -> CmsEigReport:
    """Eigen-analysis of the synthesised low-order model (method III, model D): the lowest
    ``n_modes`` modes (None: :data:`~cmsgen.api.common.DEFAULT_MODES`, or all the model has
    if fewer, with a warning; a count above the order of the model is an
    :class:`~cmsgen.errors.InputError`).

    ``mode_sets`` (``{COMPONENT: "SET[:NORMAL]"}``, ``--set``) overrides component mode sets
    for this run (:func:`~cmsgen.model.overrides.with_mode_sets`).

    With ``compare_fe`` the global FE model is solved for the same number of modes and the
    modes are paired both by order and by the MAC of the physical mode shapes of all
    instances (stacked, each in its own frame), repeated roots as subspaces
    (:func:`cmsgen.analysis.mac.pair_modes`). Modes below ``rigid_hz`` are rigid-body modes
    (0 Hz); an indefinite stiffness raises :class:`cmsgen.errors.IndefiniteError`.
    ``cache_dir`` keeps the component mode sets on disk (content-hashed, atomic writes) so
    that a second run skips the reductions. The distinct component reductions run on
    ``workers`` processes or the Dask ``scheduler`` (:mod:`cmsgen.runtime.cluster`; by
    default in this process unless the reductions are large), with the same result, for
    every method and ``at``.

    Examples
    --------
    >>> rep = eig(Path(__file__).parents[3] / "models" / "platform_with_panels.toml", 8)
    >>> len(rep.cms_hz), rep.model.n_rigid
    (8, 6)
    >>> eig(rep.structure, 8, mode_sets={"platform": "free:30"}).model.blocks[
    ...     "platform"].mode_set.set
    'free'
    """
    if method not in ("I", "II", "III"):
        raise InputError(f"unknown method {method!r}; use I, II or III", key="method")
    rigid_hz = _check_cutoff(rigid_hz)
    n_modes = None if n_modes is None else count(n_modes, "n_modes", None)
    at = names(at, "at")
    cache_dir = None if cache_dir is None else folder(cache_dir, "cache_dir")
    structure = _with_sets(_structure(path), mode_sets)
    if method == "III":
        refuse_continuous(structure)
    if method != "III" or at:
        return _eig_symbolic(structure, n_modes, method, compare_fe, at, cache_dir, rigid_hz,
                             workers, scheduler)
    t0 = time.perf_counter()
    cache = ModeSetCache(cache_dir)
    with open_runner(workers, scheduler) as run:
        model = synthesise(structure, cache=cache, runner=run)
    t1 = time.perf_counter()
    try:
        res = reduced_eigen(model, rigid_hz)
    except IndefiniteError as exc:
        raise IndefiniteError(f"{file_prefix(structure.path)}{exc.message}", location=exc.location,
                              vector=exc.vector) from None
    t2 = time.perf_counter()
    # the modes found: the order of the model, less any massless coordinates condensed
    asked, n_modes = n_modes, _mode_count(n_modes, res.frequencies_hz.size)
    warn_zero_modes(structure, int(np.sum(res.frequencies_hz == 0.0)), "low-order model",
                    eigenvalues=res.eigenvalues, rigid_hz=rigid_hz, bound=res.roundoff)
    timing = {"synthesis": t1 - t0, "solve": t2 - t1}
    cms = res.frequencies_hz[:n_modes]
    reductions = {"done": cache.reductions, "reused": cache.reused}
    common = {"n_dof": model.n_dof, "n_rigid": model.n_rigid, "reductions": reductions,
              "cond_mass": res.cond_mass, "cond_mass_scaled": res.cond_mass_scaled,
              "rigid_hz": rigid_hz}
    if not compare_fe:
        timing["total"] = t2 - t0
        return CmsEigReport(structure, model, cms, _round(timing), **common)
    gfe = assemble_global(structure)
    n_modes = _fe_count(asked, n_modes, fe_mode_capacity(gfe))
    cms = cms[:n_modes]
    fe = solve_global(gfe, n_modes, rigid_hz)
    fe_hz = fe.frequencies_hz
    t3 = time.perf_counter()
    fe_shapes = np.vstack([gfe.expansion[i] @ fe.vectors for i in structure.instances])
    flex_c = np.flatnonzero(cms > rigid_hz)
    flex_f = np.flatnonzero(fe_hz > rigid_hz)
    idx, val = np.full(n_modes, -1), np.zeros(n_modes)
    if flex_c.size and flex_f.size:        # rigid-body subspaces have no unique basis
        sub_i, sub_v = pair_modes(res.stacked_shapes(flex_c), cms[flex_c],
                                  fe_shapes[:, flex_f], fe_hz[flex_f])
        idx[flex_c] = np.where(sub_i >= 0, flex_f[sub_i], -1)
        val[flex_c] = sub_v
    timing.update({"fe": t3 - t2, "total": t3 - t0})
    return CmsEigReport(structure, model, cms, _round(timing), fe_hz=fe_hz, fe_dof=gfe.n_dof,
                        mac_pair=idx, mac_value=val, **common)


def _fe_count(asked: int | None, n_modes: int, capacity: int) -> int:
    """The mode count of a comparison with the global FE model, whose eigen-solve gives at
    most ``capacity`` pairs (:func:`~cmsgen.api.fe.fe_mode_capacity`: every one of a model
    solved dense, as ``fe-eig`` gives): ``n_modes`` checked if the user gave it, else reduced
    to ``capacity`` if need be (with a warning)."""
    what = "the modes the global FE model's eigen-solve gives"
    if asked is None and n_modes > capacity:
        return _mode_count(None, capacity, n_modes, what)
    _check_modes(n_modes, capacity, what=what)
    return n_modes


def refuse_continuous(structure: Structure) -> None:
    """Method III (model D) uses consistent FE matrices: refuse continuous components.

    Examples
    --------
    >>> refuse_continuous(_structure(Path(__file__).parents[3] / "models" /
    ...                              "timoshenko_beam.toml"))
    """
    used = {structure.component_of(i).name for i in structure.instances}
    for name in sorted(used):
        if structure.components[name].continuous is not None:
            raise InputError("a continuous component (closed-form admissible functions): "
                             "method III needs FE matrices; use method I or II",
                             file=structure.path, key=f"component.{name}.continuous")


def _eig_symbolic(path: str | Path | Structure, n_modes: int | None, method: str,
                  compare_fe: bool,
                  at: Sequence[str], cache_dir: str | Path | None,
                  rigid_hz: float = RIGID_HZ, workers: int | Runner | None = None,
                  scheduler: str | None = None) -> CmsEigReport:
    """``eig`` through the symbolic model: methods I, II, or III linearised about ``--at``.

    The linearised ``K0 x = ω² M0 x`` is solved as the low-order model is
    with its rigid-body and joint coordinates deflated
    (:func:`cmsgen.synthesis.solve.deflated_eigh`), so ``cond_mass`` is that of M0. The
    distinct component reductions run as :func:`eig`'s (``workers``, ``scheduler``).
    """
    from cmsgen.symbolic.linear import linear_model, parse_at

    t0 = time.perf_counter()
    structure = _structure(path)
    angles = parse_at(list(at), structure)
    cache = ModeSetCache(cache_dir)
    with open_runner(workers, scheduler) as run:
        lin = linear_model(structure, method=method, at=angles, cache=cache, runner=run)
    try:
        lam, vec, cond, cond_s = deflated_eigh(lin.stiffness, lin.mass, "linearised")
    except SolverError as exc:
        if not angles:
            raise
        raise InputError(f"{', '.join(at)}: the model is singular at this configuration "
                         f"(a joint near gimbal lock, y near ±90°?): {exc}", key="at") from None
    if COND_WARN < cond_s < float("inf"):      # inf: massless directions, condensed
        warn_ill_conditioned(f"{file_prefix(structure.path)}the linearised mass matrix", cond_s,
                             "e.g. a joint near gimbal lock, y near ±90°")
    try:
        lam, vec, freq, _ = classify_modes(lam, vec, lin.stiffness, lin.mass, rigid_hz)
    except IndefiniteError as exc:
        x = exc.vector
        j = int(np.argmin(x * (lin.stiffness @ x)))
        raise IndefiniteError(f"{file_prefix(structure.path)}linearised model (method {method}): "
                              f"{exc.message}", location=f"coordinate {lin.names[j]}",
                              vector=x) from None
    t1 = time.perf_counter()
    asked, n_modes = n_modes, _mode_count(n_modes, int(freq.size))
    cms = freq[:n_modes]
    timing = {"symbolic": t1 - t0}
    reductions = {"done": cache.reductions, "reused": cache.reused}
    common = {"method": method, "n_dof": int(freq.size),
              "n_rigid": int(np.sum(freq == 0.0)), "reductions": reductions,
              "cond_mass": cond, "cond_mass_scaled": cond_s, "rigid_hz": rigid_hz}
    if not compare_fe:
        timing["total"] = t1 - t0
        return CmsEigReport(structure, None, cms, _round(timing), **common)
    gfe = assemble_global(turned(structure, angles), joint_axes=turned_joint_axes(angles))
    n_modes = _fe_count(asked, n_modes, fe_mode_capacity(gfe))
    cms = cms[:n_modes]
    fe = solve_global(gfe, n_modes, rigid_hz)
    t2 = time.perf_counter()
    timing.update({"fe": t2 - t1, "total": t2 - t0})
    return CmsEigReport(structure, None, cms, _round(timing), fe_hz=fe.frequencies_hz,
                        fe_dof=gfe.n_dof, **common)
