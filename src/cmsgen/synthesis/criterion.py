"""Local-deformation criterion of section VII-3-4 and the mode-set advice of section VII-7.

For every inboard component i (an instance with appendages) compare the fundamental
eigenvalue of i loaded with the rigid-body inertia of its appendages (eq. II-4 masses at the
interface nodes, truncated for free axes; i held as in the structure: clamped root nodes, or
its own inboard joint) with the lowest fundamental eigenvalue of its appendages (each held
at its inboard joint, loaded with the inertia of its own appendages):

    ρ = λ_loaded / λ_appendage = (f_loaded / f_appendage)²

    ρ ≥ 2: low local deformation,  ρ ≤ 1/3: high,  otherwise medium.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from cmsgen.analysis.eigen import eigensolve
from cmsgen.assembly.placement import place_instances
from cmsgen.fe.model import FEModel
from cmsgen.model.components import build_components, instance_fe
from cmsgen.model.structure import Structure
from cmsgen.synthesis.modesets import instance_interfaces

__all__ = ["LocalDeformation", "fundamental_hz", "local_deformation"]

_ADVICE = {
    "low": ("free- or fixed-interface normal modes are adequate (section VII-7); keep the "
            "modes below about twice the highest frequency of interest"),
    "medium": ("use constraint modes (or redundant-constraint modes for a statically "
               "indeterminate component) with fixed-interface normal modes"),
    "high": ("use constraint or redundant-constraint modes with fixed-interface normal modes "
             "and increase the number of normal modes (about twice as many); avoid free- and "
             "fixed-interface sets"),
}


@dataclass(frozen=True)
class LocalDeformation:
    """Prediction for one inboard component (module docstring)."""

    instance: str
    loaded_hz: float
    appendage_hz: Mapping[str, float]
    ratio: float
    level: str
    recommended_set: str
    recommended_normal: int
    advice: str

    def to_json(self) -> dict:
        """A plain dictionary."""
        return {"instance": self.instance, "loaded_hz": self.loaded_hz,
                "appendage_hz": dict(self.appendage_hz), "eigenvalue_ratio": self.ratio,
                "level": self.level, "recommended_set": self.recommended_set,
                "recommended_normal": self.recommended_normal, "advice": self.advice}


def fundamental_hz(fe: FEModel, extra_mass: sp.spmatrix | None, fixed: np.ndarray) -> float:
    """Lowest non-zero frequency (Hz) of ``fe`` (mass + ``extra_mass``) with DOFs ``fixed``
    held.

    Examples
    --------
    >>> k = sp.csr_matrix(np.kron(np.array([[1.0, -1], [-1, 1]]), np.eye(6)))
    >>> fe = FEModel(k, sp.identity(12, format="csr"), np.array([1, 2]), np.zeros((2, 3)))
    >>> round(fundamental_hz(fe, None, np.arange(6)) * 2 * np.pi, 9)
    1.0
    """
    keep = ~fe.absent.copy()
    keep[np.asarray(fixed, dtype=np.int64)] = False
    idx = np.flatnonzero(keep)
    m = fe.mass if extra_mass is None else fe.mass + extra_mass
    k_r, m_r = fe.stiffness[idx][:, idx], m[idx][:, idx]
    n = min(idx.size - 1, 12) if idx.size > 1 else 1
    res = eigensolve(k_r, m_r, n)
    f = res.frequencies_hz
    flexible = f[f > 1e-3]
    return float(flexible[0]) if flexible.size else float("nan")


def _loaded_extra(fe: FEModel, joints) -> sp.csr_matrix:
    rows, cols, vals = [], [], []
    for j in joints:
        if j.inboard:
            continue
        d = fe.node_dofs(j.node)
        rows.append(np.repeat(d, 6))
        cols.append(np.tile(d, 6))
        vals.append(j.truncated_mass().reshape(-1))
    if not rows:
        return sp.csr_matrix(fe.mass.shape)
    return sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                         shape=fe.mass.shape)


def _held(structure: Structure, fe: FEModel, inst: str) -> np.ndarray:
    if inst == structure.root:
        if not structure.clamped:
            return np.zeros(0, np.int64)
        k = fe.node_indices(np.asarray(structure.clamped, dtype=np.int64))
        return (6 * k[:, None] + np.arange(6)).ravel()
    a = structure.attachment(inst)
    d = fe.node_dofs(a.node)
    return d[np.r_[True, True, True, a.locked]]


def local_deformation(structure: Structure, fes: Mapping[str, FEModel] | None = None
                      ) -> list[LocalDeformation]:
    """The criterion for every instance that has appendages (module docstring).

    Examples
    --------
    >>> from cmsgen.model.loader import load_structure
    >>> from pathlib import Path
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "platform_with_panels.toml")
    >>> c = local_deformation(s)[0]
    >>> c.instance, c.level, c.recommended_set
    ('platform', 'high', 'constraint')
    """
    fes = build_components(structure) if fes is None else fes
    placements = place_instances(structure, fes)
    models = {i: instance_fe(structure, fes, i) for i in structure.instances}
    out = []
    fundamentals: dict[str, float] = {}

    def loaded(inst: str) -> float:
        if inst not in fundamentals:
            joints, _ = instance_interfaces(structure, models, placements, inst)
            fundamentals[inst] = fundamental_hz(models[inst], _loaded_extra(models[inst], joints),
                                                _held(structure, models[inst], inst))
        return fundamentals[inst]

    for inst in structure.instances:
        children = structure.children(inst)
        if not children:
            continue
        f_in = loaded(inst)
        apps = {c.name: loaded(c.name) for c in children}
        f_app = min(apps.values())
        ratio = float((f_in / f_app) ** 2)
        level = "low" if ratio >= 2.0 else "high" if ratio <= 1.0 / 3.0 else "medium"
        spec = structure.component_of(inst).modes
        normal = 12 if spec.normal is None else spec.normal
        rec_set = "fixed" if level == "low" else "constraint"
        out.append(LocalDeformation(inst, f_in, apps, ratio, level, rec_set,
                                    2 * normal if level == "high" else normal, _ADVICE[level]))
    return out
