"""Helpers shared by the API functions: loading, rounding, mode-count checks, fault location."""

from __future__ import annotations

import numbers
import warnings
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from cmsgen.analysis.zero_modes import RIGID_HZ
from cmsgen.api.arguments import count, mapping, scalar
from cmsgen.api.arguments import path as path_argument
from cmsgen.assembly.global_fe import GlobalFE
from cmsgen.errors import InputError
from cmsgen.model.loader import load_structure
from cmsgen.model.overrides import with_mode_sets
from cmsgen.model.structure import Structure
from cmsgen.spec import MAX_FREQUENCY_HZ, check_maximum

__all__ = ['DEFAULT_MODES', 'MAC_FLAG', 'RIGID_HZ', 'locate_fault']

#: Modes of ``eig``, ``fe-eig`` and ``sweep`` when no count is given: at most what the model has.
DEFAULT_MODES = 20


#: MAC below which a CMS/FE mode pair is flagged.
MAC_FLAG = 0.9


def _structure(path: str | Path | Structure) -> Structure:
    return path if isinstance(path, Structure) else load_structure(path_argument(path, "path"))


def _with_sets(structure: Structure, mode_sets: Mapping[str, str] | None) -> Structure:
    """``structure`` with the ``mode_sets`` overrides (``{COMPONENT: "SET[:NORMAL]"}``,
    ``--set``: :func:`~cmsgen.model.overrides.with_mode_sets`), checked to be a mapping."""
    if mode_sets is None:
        return structure
    return with_mode_sets(structure, mapping(mode_sets, "mode_sets", 'COMPONENT: "SET[:NORMAL]"'))


def _round(t: dict[str, float]) -> dict[str, float]:
    return {k: float(np.round(v, 6)) for k, v in t.items()}


def _check_modes(n_modes: int, available: int, key: str = "n_modes",
                 what: str = "the order of the model") -> int:
    n_modes = count(n_modes, key, None)
    if not 1 <= n_modes <= available:
        raise InputError(f"must be between 1 and {available} ({what}), got {n_modes}", key=key)
    return n_modes


def _mode_count(n_modes: int | None, available: int, default: int = DEFAULT_MODES,
                what: str = "the order of the model", key: str = "n_modes") -> int:
    """``n_modes`` checked against ``available`` (:func:`_check_modes`); None (no count given):
    ``default``, or all ``available`` modes if fewer, with a warning that says so.

    Examples
    --------
    >>> _mode_count(None, 50), _mode_count(8, 50)
    (20, 8)
    >>> import warnings
    >>> with warnings.catch_warnings(record=True) as seen:
    ...     warnings.simplefilter("always")
    ...     n = _mode_count(None, 11)
    >>> n, str(seen[0].message)
    (11, '11 modes, not the default 20: the model has only 11 (the order of the model)')
    """
    if n_modes is not None:
        return _check_modes(n_modes, available, key)
    if available < default:
        warnings.warn(f"{available} modes, not the default {default}: the model has only "
                      f"{available} ({what})", UserWarning, stacklevel=3)
        return max(available, 1)
    return default


def _check_cutoff(rigid_hz: float) -> float:
    rigid_hz = scalar(rigid_hz)             # a 0-d array is its number
    if isinstance(rigid_hz, bool) or not isinstance(rigid_hz, numbers.Real) or not (
            np.isfinite(rigid_hz) and rigid_hz > 0):
        shown = repr(rigid_hz) if isinstance(rigid_hz, str) else rigid_hz
        raise InputError(f"must be a frequency > 0 Hz, got {shown}", key="rigid_hz")
    return float(check_maximum(rigid_hz, MAX_FREQUENCY_HZ, "rigid_hz", " Hz"))


def locate_fault(gfe: GlobalFE, vector: np.ndarray) -> str:
    """``INSTANCE:NODE:DOF`` of the most negative strain energy ``u_d (K_i u)_d`` of a global
    mode ``vector`` (N,): the DOF nearest the fault of an indefinite stiffness.

    ``u = L_i vector`` are the instance's DOFs (own frame, :mod:`cmsgen.assembly.global_fe`);
    the energies of all DOFs of all instances sum to ``vectorᵀ K vector``.

    Examples
    --------
    >>> from cmsgen.model.loader import parse_structure
    >>> beam = {"generator": "beam", "length": 2.0, "elements": 2,
    ...         "material": {"E": 7e10, "rho": 1000.0},
    ...         "section": {"type": "general", "A": 1e-3, "Iy": 1e-8, "Iz": 1e-8, "J": 2e-8}}
    >>> from cmsgen.assembly.global_fe import assemble_global
    >>> g = assemble_global(parse_structure({"name": "b", "root": "a",
    ...                                      "component": {"a": {"fe": beam}}}, Path(".")))
    >>> v = np.zeros(g.n_dof); v[g.expansion["a"][7].indices[0]] = 1.0  # node 2 uy
    >>> locate_fault(g, v)
    'a:2:uy'
    """
    best, where = np.inf, ""
    big, big_where = -1.0, ""           # largest |u|, should no DOF carry negative energy
    for inst, li in gfe.expansion.items():
        fe = gfe.instance_models[inst]
        u = li @ np.asarray(vector, dtype=float)
        e = u * (fe.stiffness @ u)
        j, a = int(np.argmin(e)), int(np.argmax(np.abs(u)))
        if e[j] < best:
            best, where = float(e[j]), fe.row_address(inst, j)
        if abs(u[a]) > big:
            big, big_where = float(abs(u[a])), fe.row_address(inst, a)
    return where if best < 0 else big_where


