"""Imported FE models in other unit systems: the ``units`` key and the exact conversion to SI.

An imported file written in a consistent system of length unit L (metres per file unit),
force unit F (newtons per file unit) and the second has the mass unit F·s²/L (lbf-in:
lbf·s²/in ≈ 175.1 kg; N-mm: the tonne). Its DOFs relate to SI ones by

    u_file = u_SI / L  (translations),     θ_file = θ_SI  (rotations),

and its energies by E_SI = F·L·E_file. With D = diag(1/L on translations, 1 on rotations)
per node, u_file = D u_SI, so ½ u_fileᵀ K_file u_file · F·L = ½ u_SIᵀ K_SI u_SI gives

    K_SI = F·L · D K_file D,       M_SI = F·L · D M_file D,       x_SI = L · x_file.

A modal coordinate q of a reduced component has no physical unit; it is taken as
q_SI = √(F·L) q_file (D = 1/√(F·L) on modal rows), which leaves the modal block of K and M
unchanged (mass-normalised modes stay mass-normalised, K_qq = diag ω² unchanged) and scales
each boundary–modal coupling by √(F·L) times 1/L on translations. Frequencies are unchanged.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
import scipy.sparse as sp

from cmsgen.errors import InputError
from cmsgen.fe.model import FEModel
from cmsgen.spec import join

__all__ = ["UNIT_SYSTEMS", "convert", "parse_units"]

#: Named unit systems: (metres per length unit, newtons per force unit); time in seconds.
UNIT_SYSTEMS: dict[str, tuple[float, float]] = {
    "SI": (1.0, 1.0),
    "lbf-in": (0.0254, 4.4482216152605),
    "N-mm": (1e-3, 1.0),
}


def parse_units(spec: Mapping[str, Any], where: str) -> tuple[float, float]:
    """(L, F) of the ``units`` key of an ``fe`` table: a name of :data:`UNIT_SYSTEMS` or
    ``{ length = L, force = F }`` (each positive and finite, default 1); absent: SI.

    Examples
    --------
    >>> parse_units({"units": "lbf-in"}, "c.fe")
    (0.0254, 4.4482216152605)
    >>> parse_units({"units": {"length": 1e-3}}, "c.fe")
    (0.001, 1.0)
    >>> parse_units({"units": {"length": 0}}, "component.b.fe")
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: component.b.fe.units.length: must be a positive finite number \
(metres per file length unit), got 0
    """
    key = join(where, "units")
    value = spec.get("units", "SI")
    if isinstance(value, str):
        if value not in UNIT_SYSTEMS:
            raise InputError(f"unknown unit system {value!r} (known: "
                             f"{', '.join(UNIT_SYSTEMS)}; or {{ length = L, force = F }} in "
                             "metres and newtons per file unit)", key=key)
        return UNIT_SYSTEMS[value]
    if not isinstance(value, Mapping):
        raise InputError(f"expected a unit system name ({', '.join(UNIT_SYSTEMS)}) or a table "
                         f"{{ length = L, force = F }}, got {value!r}", key=key)
    unknown = sorted(set(value) - {"length", "force"})
    if unknown:
        raise InputError("unknown key (allowed: force, length)", key=join(key, unknown[0]))
    out = []
    for name, what in (("length", "metres per file length unit"),
                       ("force", "newtons per file force unit")):
        v = value.get(name, 1.0)
        if (isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v)
                or v <= 0):
            raise InputError(f"must be a positive finite number ({what}), got {v!r}",
                             key=join(key, name))
        out.append(float(v))
    return out[0], out[1]


def convert(fe: FEModel, length: float, force: float) -> FEModel:
    """``fe`` (in file units L, F, s) in SI: K_SI = F·L·D K D, M_SI = F·L·D M D, x_SI = L x.

    D = diag(1/L on translations, 1 on rotations, 1/√(F·L) on the modal coordinates of a
    reduced component) (module docstring). Absent DOFs (rotations of 3-DOF nodes) stay
    absent (their rows are zero whatever the scale). SI (1, 1) returns ``fe`` itself.

    Examples
    --------
    A spring of 1 lbf/in between two nodes 1 in apart, and 1 lbf·s²/in of mass:

    >>> k = sp.csr_matrix(np.kron([[1.0, -1.0], [-1.0, 1.0]], np.diag([1.0, 0, 0, 0, 0, 0])))
    >>> m = sp.csr_matrix(np.diag([1.0, 1, 1, 0, 0, 0] * 2))
    >>> fe = FEModel(k, m, np.array([1, 2]), np.array([[0.0, 0, 0], [1, 0, 0]]))
    >>> si = convert(fe, 0.0254, 4.4482216152605)
    >>> round(si.stiffness[0, 0], 3), round(si.mass[0, 0], 3), si.coords[1, 0]   # N/m, kg, m
    (175.127, 175.127, 0.0254)
    """
    if length == 1.0 and force == 1.0:
        return fe
    from cmsgen.modes.given import ReducedFE, reduced_fe

    energy = force * length

    def scaled(a: sp.spmatrix, dd: sp.spmatrix) -> sp.csr_matrix:
        b = energy * (dd @ a @ dd)
        return ((b + b.T) * 0.5).tocsr()      # exactly symmetric again

    if isinstance(fe, ReducedFE):
        kc, mc = fe.reduced_matrices()
        nb = fe.n_boundary
        d = np.r_[np.tile(np.repeat([1.0 / length, 1.0], 3), nb),
                  np.full(fe.n_modal, 1.0 / math.sqrt(energy))]
        dd = sp.diags(d)
        return reduced_fe(scaled(kc, dd), scaled(mc, dd),
                          fe.boundary_nodes, length * fe.coords[:nb],
                          modal_ids=fe.node_ids[nb:], source=fe.source,
                          absent=fe.absent[:6 * nb], precision=fe.precision)
    dd = sp.diags(np.tile(np.repeat([1.0 / length, 1.0], 3), fe.n_nodes))
    return FEModel(scaled(fe.stiffness, dd), scaled(fe.mass, dd), fe.node_ids, length * fe.coords,
                   source=fe.source, absent=fe.absent, precision=fe.precision)
