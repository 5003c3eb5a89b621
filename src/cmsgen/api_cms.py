"""The Python API of the component-mode-synthesis commands: eig, frf, sweep, criterion.

Each function takes a structure file (or a loaded :class:`~cmsgen.model.structure.Structure`)
and returns a plain report whose ``to_json()`` is the contract's JSON object; the command
line (:mod:`cmsgen.cli.commands`) only parses arguments and prints.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import scipy.sparse as sp

from cmsgen.analysis.eigen import eigensolve
from cmsgen.analysis.frf import QUANTITIES, frf_direct, frf_modal
from cmsgen.analysis.mac import mac, pair_by_mac
from cmsgen.assembly.global_fe import assemble_global
from cmsgen.errors import InputError
from cmsgen.model.loader import load_structure, parse_dof_address
from cmsgen.model.structure import AXES, DofAddress, Load, Structure
from cmsgen.modes import ModeSetCache
from cmsgen.synthesis.criterion import LocalDeformation, local_deformation
from cmsgen.synthesis.dofmap import dof_rows, force_matrix
from cmsgen.synthesis.reduced import ReducedModel, reorient, synthesise
from cmsgen.synthesis.solve import reduced_eigen

__all__ = ["CmsEigReport", "FrfReport", "SweepReport", "criterion", "eig", "frf",
           "parse_angles", "parse_force", "sweep"]

#: MAC below which a CMS/FE mode pair is flagged.
MAC_FLAG = 0.9
#: Frequencies (Hz) below which a mode counts as a rigid-body mode.
RIGID_HZ = 1e-3


def _structure(path: str | Path | Structure) -> Structure:
    return path if isinstance(path, Structure) else load_structure(path)


def _round(t: dict[str, float]) -> dict[str, float]:
    return {k: float(np.round(v, 6)) for k, v in t.items()}


def _check_modes(n_modes: int, available: int, key: str = "--modes") -> None:
    if not 1 <= n_modes <= available:
        raise InputError(f"must be between 1 and {available} (the order of the model), got "
                         f"{n_modes}", key=key)


@dataclass(frozen=True)
class CmsEigReport:
    """Eigen-analysis of the synthesised model, optionally against the global FE model."""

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

    @property
    def difference_pct(self) -> np.ndarray | None:
        """100 (CMS − FE) / FE by order (NaN for rigid-body modes, FE < 1e-3 Hz)."""
        if self.fe_hz is None:
            return None
        fe = np.asarray(self.fe_hz)
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(fe > RIGID_HZ, 100.0 * (self.cms_hz - fe) / fe, np.nan)

    def to_json(self) -> dict:
        """The contract's JSON object (``difference_pct`` null for rigid-body modes)."""
        out: dict = {"name": self.structure.name, "method": self.method,
                     "cms_hz": [float(f) for f in self.cms_hz],
                     "dof": {"cms": self.n_dof}, "n_rigid": self.n_rigid,
                     "timing_s": self.timing_s}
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
                          "flag_below": MAC_FLAG}
        return out


def eig(path: str | Path | Structure, n_modes: int = 20, *, method: str = "III",
        compare_fe: bool = False, at: Sequence[str] = (),
        cache_dir: str | Path | None = None) -> CmsEigReport:
    """Eigen-analysis of the synthesised low-order model (method III, model D).

    With ``compare_fe`` the global FE model is solved for the same number of modes and the
    modes are paired both by order and by the MAC of the physical mode shapes of all
    instances (stacked, each in its own frame). ``cache_dir`` keeps the component mode sets
    on disk (content-hashed, atomic writes) so that a second run skips the reductions.

    Examples
    --------
    >>> rep = eig(Path(__file__).parents[2] / "models" / "platform_with_panels.toml", 8)
    >>> len(rep.cms_hz), rep.model.n_rigid
    (8, 6)
    """
    if method not in ("I", "II", "III"):
        raise InputError(f"unknown method {method!r}; use I, II or III", key="--method")
    structure = _structure(path)
    if method == "III":
        refuse_continuous(structure)
    if method != "III" or at:
        return _eig_symbolic(structure, n_modes, method, compare_fe, at, cache_dir)
    t0 = time.perf_counter()
    cache = ModeSetCache(cache_dir)
    model = synthesise(structure, cache=cache)
    t1 = time.perf_counter()
    _check_modes(n_modes, model.n_dof)
    res = reduced_eigen(model)
    t2 = time.perf_counter()
    timing = {"synthesis": t1 - t0, "solve": t2 - t1}
    cms = res.frequencies_hz[:n_modes]
    reductions = {"done": cache.reductions, "reused": cache.reused}
    if not compare_fe:
        timing["total"] = t2 - t0
        return CmsEigReport(structure, model, cms, _round(timing), n_dof=model.n_dof,
                            n_rigid=model.n_rigid, reductions=reductions)
    gfe = assemble_global(structure)
    _check_modes(n_modes, gfe.n_dof - 1)
    fe = eigensolve(gfe.stiffness, gfe.mass, n_modes)
    t3 = time.perf_counter()
    fe_shapes = np.vstack([gfe.expansion[i] @ fe.vectors for i in structure.instances])
    flex_c = np.flatnonzero(cms > RIGID_HZ)
    flex_f = np.flatnonzero(fe.frequencies_hz > RIGID_HZ)
    idx, val = np.full(n_modes, -1), np.zeros(n_modes)
    if flex_c.size and flex_f.size:        # rigid-body subspaces have no unique basis
        sub_i, sub_v = pair_by_mac(mac(res.stacked_shapes(flex_c), fe_shapes[:, flex_f]))
        idx[flex_c] = np.where(sub_i >= 0, flex_f[sub_i], -1)
        val[flex_c] = sub_v
    timing.update({"fe": t3 - t2, "total": t3 - t0})
    return CmsEigReport(structure, model, cms, _round(timing), n_dof=model.n_dof,
                        n_rigid=model.n_rigid, fe_hz=fe.frequencies_hz, fe_dof=gfe.n_dof,
                        mac_pair=idx, mac_value=val, reductions=reductions)


def refuse_continuous(structure: Structure) -> None:
    """Method III (model D) uses consistent FE matrices: refuse continuous components.

    Examples
    --------
    >>> refuse_continuous(_structure(Path(__file__).parents[2] / "models" /
    ...                              "timoshenko_beam.toml"))
    """
    used = {structure.component_of(i).name for i in structure.instances}
    for name in sorted(used):
        if structure.components[name].continuous is not None:
            raise InputError(f"component {name!r} is continuous (closed-form admissible "
                             "functions): method III needs its FE matrices; use --method I or "
                             "II", key="--method")


def turned(structure: Structure, angles: dict[str, float]) -> Structure:
    """``structure`` with free axis AXIS of attachment NAME turned by DEG (``{"NAME:AXIS":
    DEG}``), i.e. nominal orientation C → C R_AXIS(DEG): the configuration ``--at`` names.

    Examples
    --------
    >>> s = _structure(Path(__file__).parents[2] / "models" / "timoshenko_beam.toml")
    >>> turned(s, {}) is s
    True
    """
    for key, deg in angles.items():
        name, axis = key.split(":")
        att = structure.attachment(name)
        structure = structure.replace_attachment(
            dataclasses.replace(att, orientation=att.orientation.then(axis, deg)))
    return structure


def _eig_symbolic(path: str | Path | Structure, n_modes: int, method: str, compare_fe: bool,
                  at: Sequence[str], cache_dir: str | Path | None) -> CmsEigReport:
    """``eig`` through the symbolic model: methods I, II, or III linearised about ``--at``."""
    from cmsgen.symbolic.linear import eigen, parse_at

    t0 = time.perf_counter()
    structure = _structure(path)
    angles = parse_at(list(at), structure)
    cache = ModeSetCache(cache_dir)
    freq = eigen(structure, method, angles, None, cache=cache)
    t1 = time.perf_counter()
    _check_modes(n_modes, freq.size)
    cms = freq[:n_modes]
    timing = {"symbolic": t1 - t0}
    reductions = {"done": cache.reductions, "reused": cache.reused}
    common = {"method": method, "n_dof": int(freq.size),
              "n_rigid": int(np.sum(freq < RIGID_HZ)), "reductions": reductions}
    if not compare_fe:
        timing["total"] = t1 - t0
        return CmsEigReport(structure, None, cms, _round(timing), **common)
    gfe = assemble_global(turned(structure, angles))
    _check_modes(n_modes, gfe.n_dof - 1)
    fe = eigensolve(gfe.stiffness, gfe.mass, n_modes)
    t2 = time.perf_counter()
    timing.update({"fe": t2 - t1, "total": t2 - t0})
    return CmsEigReport(structure, None, cms, _round(timing), fe_hz=fe.frequencies_hz,
                        fe_dof=gfe.n_dof, **common)


def parse_force(text: str, where: str = "--force") -> Load:
    """``INSTANCE:NODE:DOF[:AMP[:PHASE]]`` (phase in degrees) as a :class:`Load`.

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
    if not (np.isfinite(fmin) and fmin >= 0):
        raise InputError(f"must be a finite frequency >= 0, got {fmin}", key="--fmin")
    if not (np.isfinite(fmax) and fmax > fmin):
        raise InputError(f"must be a finite frequency above --fmin ({fmin}), got {fmax}",
                         key="--fmax")
    if points < 1:
        raise InputError(f"must be at least 1, got {points}", key="--points")
    return np.linspace(fmin, fmax, points)


def frf(path: str | Path | Structure, forces: Sequence[str | Load],
        responses: Sequence[str | DofAddress], fmin: float, fmax: float, points: int, *,
        modal: int | None = None, quantity: str = "displacement",
        compare_fe: bool = False) -> FrfReport:
    """Frequency response of the synthesised model, direct (V-82) or modal (V-87).

    Examples
    --------
    >>> rep = frf(Path(__file__).parents[2] / "models" / "platform_with_panels.toml",
    ...           ["panel_left:25:uz"], ["panel_left:25:uz"], 0.1, 1.0, 3)
    >>> rep.values.shape
    (1, 3)
    """
    if quantity not in QUANTITIES:
        raise InputError(f"must be one of {', '.join(QUANTITIES)}, got {quantity!r}",
                         key="--quantity")
    if not forces:
        raise InputError("at least one force is needed", key="--force")
    if not responses:
        raise InputError("at least one response DOF is needed", key="--response")
    freq = _frequencies(fmin, fmax, points)
    loads = [f if isinstance(f, Load) else parse_force(f) for f in forces]
    outs = tuple(r if isinstance(r, DofAddress) else parse_dof_address(r, "--response")
                 for r in responses)
    t0 = time.perf_counter()
    structure = _structure(path)
    model = synthesise(structure)
    if modal is not None:
        _check_modes(modal, model.n_dof, "--modal")
    q = force_matrix(model, loads, "--force")
    c = dof_rows(model, outs, "--response")
    t1 = time.perf_counter()
    kw = {"structural": model.structural, "viscous": model.viscous, "quantity": quantity}
    values = (frf_direct(model.stiffness, model.mass, q, c, freq, **kw) if modal is None
              else frf_modal(model.stiffness, model.mass, q, c, freq, modal, **kw))
    t2 = time.perf_counter()
    timing = {"synthesis": t1 - t0, "response": t2 - t1}
    fe_values, dof = None, {"cms": model.n_dof}
    if compare_fe:
        gfe = assemble_global(structure)
        sel_f = sp.vstack([gfe.selector(ld.dof, "--force") for ld in loads]).T.tocsr()
        amp = np.array([ld.amplitude * np.exp(1j * np.deg2rad(ld.phase_deg)) for ld in loads])
        sel_o = sp.vstack([gfe.selector(a, "--response") for a in outs]).tocsr()
        fe_values = frf_direct(gfe.stiffness, gfe.mass, sel_f @ amp, sel_o, freq,
                               structural=gfe.structural, viscous=gfe.viscous,
                               quantity=quantity)
        timing["fe"] = time.perf_counter() - t2
        dof["fe"] = gfe.n_dof
    timing["total"] = time.perf_counter() - t0
    return FrfReport(freq, outs, values, quantity, _round(timing), fe_values, modal, dof)


def parse_angles(text: str, where: str = "--angles") -> np.ndarray:
    """``START:STOP:STEP`` in degrees, STOP included (``0:350:10`` → 36 angles).

    Examples
    --------
    >>> parse_angles("0:350:10").size, parse_angles("0:90:45").tolist()
    (36, [0.0, 45.0, 90.0])
    """
    try:
        start, stop, step = (float(v) for v in text.split(":"))
    except ValueError:
        raise InputError(f"{text!r} is not of the form START:STOP:STEP", key=where) from None
    if not np.all(np.isfinite([start, stop, step])) or step == 0 or (stop - start) * step < 0:
        raise InputError(f"{text!r}: STEP must be non-zero and lead from START to STOP",
                         key=where)
    n = int(np.floor((stop - start) / step + 1e-9)) + 1
    if n > 100000:
        raise InputError(f"{text!r}: too many angles ({n})", key=where)
    return start + step * np.arange(n)


@dataclass(frozen=True)
class SweepReport:
    """Frequencies of the synthesised model at every angle of a reorientation sweep."""

    attach: str
    axis: str
    angles: np.ndarray
    cms_hz: np.ndarray          # (n_angles, n_modes)
    timing_s: dict[str, float]

    def to_json(self) -> dict:
        """The contract's JSON object."""
        return {"attach": self.attach, "axis": self.axis, "angles": self.angles.tolist(),
                "cms_hz": self.cms_hz.tolist(), "timing_s": self.timing_s}


def sweep(path: str | Path | Structure, attach: str, axis: str, angles: Sequence[float] | str,
          n_modes: int = 20) -> SweepReport:
    """Turn attachment ``attach`` about its own ``axis`` by each angle (degrees, from its
    nominal orientation) and re-synthesise without recomputing any mode set (VI-2-5-4).

    Examples
    --------
    >>> rep = sweep(Path(__file__).parents[2] / "models" / "platform_with_panels.toml",
    ...             "panel_left", "x", "0:90:90", 8)
    >>> rep.cms_hz.shape
    (2, 8)
    """
    ang = parse_angles(angles) if isinstance(angles, str) else np.asarray(angles, float)
    if axis not in AXES:
        raise InputError(f"must be one of x, y, z, got {axis!r}", key="--axis")
    t0 = time.perf_counter()
    structure = _structure(path)
    try:
        att = structure.attachment(attach)
    except KeyError:
        names = ", ".join(a.name for a in structure.attachments) or "none"
        raise InputError(f"no attachment named {attach!r} (attachments: {names})",
                         key="--attach") from None
    model = synthesise(structure)
    _check_modes(n_modes, model.n_dof)
    t1 = time.perf_counter()
    rows = []
    for a in ang:
        turned = dataclasses.replace(att, orientation=att.orientation.then(axis, float(a)))
        rows.append(reduced_eigen(reorient(model, turned)).frequencies_hz[:n_modes])
    t2 = time.perf_counter()
    timing = {"reduction": t1 - t0, "sweep": t2 - t1, "per_angle": (t2 - t1) / max(ang.size, 1),
              "total": t2 - t0}
    return SweepReport(attach, axis, ang, np.array(rows).reshape(ang.size, n_modes),
                       _round(timing))


def criterion(path: str | Path | Structure) -> list[LocalDeformation]:
    """Local-deformation criterion (section VII-3-4) for every inboard component.

    Examples
    --------
    >>> out = criterion(Path(__file__).parents[2] / "models" / "platform_with_panels.toml")
    >>> [(c.instance, c.level) for c in out]
    [('platform', 'high')]
    """
    return local_deformation(_structure(path))
