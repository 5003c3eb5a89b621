"""Local-deformation criterion of section VII-3-4 and the mode-set advice of section VII-7.

For every inboard component i (an instance with appendages) compare the fundamental
eigenvalue of i loaded with the rigid-body inertia of its appendages (eq. II-4 masses at the
interface nodes, truncated for free axes; i held as in the structure: clamped root nodes, or
its own inboard joint) with the lowest fundamental eigenvalue of its appendages (each held
at its inboard joint, loaded with the inertia of its own appendages):

    ρ = λ_loaded / λ_appendage = (f_loaded / f_appendage)²

    ρ ≥ 2: low local deformation,  ρ ≤ 1/3: high,  otherwise medium.

The thesis (section VII-3-4, remark i) reads the whole spectra, not only the fundamentals:
"the higher the natural frequencies of the loaded platform relative to the natural
frequencies of the appendage, the lower the local deformation". So each prediction also
carries the first ``n_modes`` flexible frequencies of the loaded component (Tables
VII-22…24) and of each appendage held at its joint (fixed interface, Tables VII-19…21),
compared mode by mode in :meth:`.deformation.LocalDeformation.comparison`. Read on the thesis's own
tables, the fundamentals give ρ = 0.142, 1.42, 14.2, 1.42, 0.198 for Tables VII-13…17:
High, Medium, Low, Medium, High, Table VII-18's classes. Loaded problems see every payload,
an appendage's plain fixed one those with ``in_modes`` (``modes_fe``); a spectrum with no
flexible mode is left out with a warning; the recommendation: :mod:`.criterion_advice`.
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping

import numpy as np
import scipy.sparse as sp

from cmsgen.analysis.eigen import DENSE_LIMIT, EXTRA_PAIRS, eigensolve
from cmsgen.assembly.placement import place_instances
from cmsgen.errors import NumericalWarning, file_prefix
from cmsgen.fe.model import FEModel
from cmsgen.fe.zero_energy import data_zero_bound
from cmsgen.model.components import build_components, instance_fe, modes_fe
from cmsgen.model.structure import Structure
from cmsgen.runtime.cluster import REDUCTION_WORK, Runner
from cmsgen.runtime.threads import small_dense
from cmsgen.synthesis.criterion_advice import ADVICE, constraint_capacity, recommended_normal
from cmsgen.synthesis.deformation import LocalDeformation, deformation_class
from cmsgen.synthesis.modesets import instance_interfaces

__all__ = ["fundamental_hz", "instance_spectrum", "local_deformation", "spectrum_hz"]


@small_dense()
def spectrum_hz(fe: FEModel, extra_mass: sp.spmatrix | None, fixed: np.ndarray,
                n_modes: int) -> np.ndarray:
    """The lowest ``n_modes`` non-zero frequencies (Hz) of ``fe`` (mass + ``extra_mass``) with
    DOFs ``fixed`` held (fewer if the problem has fewer). On one BLAS thread, so that the
    spectrum is the same bit for bit in this process and on a worker.

    Examples
    --------
    >>> k = sp.csr_matrix(np.kron(np.array([[1.0, -1], [-1, 1]]), np.eye(6)))
    >>> fe = FEModel(k, sp.identity(12, format="csr"), np.array([1, 2]), np.zeros((2, 3)))
    >>> np.round(spectrum_hz(fe, None, np.arange(0), 2) * 2 * np.pi, 9).tolist()
    [1.414213562, 1.414213562]

    Held at one node, the last mode of the 6-DOF problem is there too:

    >>> spectrum_hz(fe, None, np.arange(6), 10).size
    6
    """
    keep = ~fe.absent.copy()
    keep[np.asarray(fixed, dtype=np.int64)] = False
    idx = np.flatnonzero(keep)
    if idx.size == 0:                   # every DOF held: no mode at all
        return np.zeros(0)
    m = fe.mass if extra_mass is None else fe.mass + extra_mass
    k_r, m_r = fe.stiffness[idx][:, idx], m[idx][:, idx]
    # every pair of a small problem; Lanczos (above DENSE_LIMIT) gives N − 2, less the
    # pairs it needs past the last one to find a gap (every mode of 1,560 DOFs exited 1)
    most = idx.size if idx.size <= DENSE_LIMIT else idx.size - 2 - EXTRA_PAIRS
    n = min(most, n_modes + 6)
    # zeros as every eigen-analysis counts them: within the rounding of the stored data
    f = eigensolve(k_r, m_r, n, zero_bound=data_zero_bound(fe),
                   dense_limit=DENSE_LIMIT).frequencies_hz
    return f[f > 0.0][:n_modes]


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
    flexible = spectrum_hz(fe, extra_mass, fixed, 6)     # the same 12-pair solve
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


def instance_spectrum(structure: Structure, inst: str, joints: tuple, n_modes: int
                      ) -> np.ndarray:
    """The criterion's spectrum of ``inst`` (loaded by its ``joints``' appended masses, held
    as in the structure), its component built here: a task on a worker.

    Examples
    --------
    >>> from cmsgen.model.loader import load_structure
    >>> from pathlib import Path
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "platform_with_panels.toml")
    >>> instance_spectrum(s, "panel_left", (), 2).shape
    (2,)
    """
    from cmsgen.model.components import build_component

    name = structure.component_of(inst).name
    fe = _criterion_fe(structure, {name: build_component(structure, name)}, inst)
    return _spectrum(structure, fe, inst, joints, n_modes)


def _criterion_fe(structure: Structure, fes: Mapping[str, FEModel], inst: str) -> FEModel:
    """The model of ``inst``'s criterion eigenproblem: loaded with appended inertia when it
    carries appendages (every payload, as the loaded set sees them), else the fixed-interface
    problem of ``cmsgen modes --set fixed`` (the payloads with ``in_modes = true``)."""
    return modes_fe(structure, fes, inst, "loaded" if structure.children(inst) else "fixed")


def _spectrum(structure: Structure, fe: FEModel, inst: str, joints: tuple, n_modes: int
              ) -> np.ndarray:
    """The criterion's spectrum of ``inst`` from its instance model ``fe``."""
    return spectrum_hz(fe, _loaded_extra(fe, joints), _held(structure, fe, inst), n_modes)


def _spectrum_task(structure: Structure, n_modes: int, task: tuple) -> np.ndarray:
    return instance_spectrum(structure, task[0], task[1], n_modes)


def local_deformation(structure: Structure, fes: Mapping[str, FEModel] | None = None,
                      n_modes: int = 12, runner: Runner | None = None
                      ) -> list[LocalDeformation]:
    """The criterion for every instance that has appendages (module docstring), with the
    first ``n_modes`` flexible frequencies of every spectrum compared.

    The spectra are tasks of ``runner`` (:mod:`cmsgen.runtime.cluster`; in this process when
    None): on a worker, :func:`instance_spectrum` builds the instance's component there.

    Examples
    --------
    >>> from cmsgen.model.loader import load_structure
    >>> from pathlib import Path
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "platform_with_panels.toml")
    >>> c = local_deformation(s)[0]
    >>> c.instance, c.level, c.recommended_set
    ('platform', 'high', 'constraint')
    >>> len(c.comparison()), c.critical_appendage
    (12, 'panel_left')
    """
    fes = build_components(structure) if fes is None else fes
    placements = place_instances(structure, fes)
    models = {i: instance_fe(structure, fes, i) for i in structure.instances}
    inboard = [i for i in structure.instances if structure.children(i)]
    needed = list(dict.fromkeys(
        [x for i in inboard for x in (i, *(c.name for c in structure.children(i)))]))
    joints = {i: tuple(instance_interfaces(structure, models, placements, i)[0])
              for i in needed}

    def here(inst: str) -> np.ndarray:
        fe = _criterion_fe(structure, fes, inst)
        return _spectrum(structure, fe, inst, joints[inst], n_modes)

    runner = Runner(workers=1) if runner is None else runner
    work = [REDUCTION_WORK * models[i].n_dof for i in needed]
    found = runner.map(_spectrum_task, [(i, joints[i]) for i in needed],
                       shared=(structure, n_modes), work=work, label="component spectra",
                       local=lambda t: here(t[0]))
    spectra = dict(zip(needed, found, strict=True))
    rigid = [i for i, f in spectra.items() if f.size == 0]
    if rigid:
        warnings.warn(f"{file_prefix(structure.path)}"
                      f"criterion: no flexible mode (every DOF held, or a "
                      "reduced component kept none) in " + ", ".join(rigid) + ": left out of "
                      "the comparison; a component without appendages to compare, or that "
                      "has none itself, gets no prediction", NumericalWarning, stacklevel=2)
    short = {i: f.size for i, f in spectra.items() if 0 < f.size < n_modes}
    if short:
        warnings.warn(f"{file_prefix(structure.path)}"
                      f"criterion: fewer flexible modes than the {n_modes} "
                      "asked, compared as far as they go: " + ", ".join(
                          f"{i} {k}" for i, k in short.items()), NumericalWarning, stacklevel=2)

    out = []
    for inst in inboard:
        children = structure.children(inst)
        apps = {c.name: float(spectra[c.name][0]) for c in children if spectra[c.name].size}
        if not spectra[inst].size or not apps:
            continue
        f_in = float(spectra[inst][0])
        ratio = float((f_in / min(apps.values())) ** 2)
        level = deformation_class(ratio)
        normal = structure.component_of(inst).modes.normal
        out.append(LocalDeformation(
            inst, f_in, apps, ratio, level, "constraint",
            recommended_normal(level, normal, n_modes,
                               constraint_capacity(structure, fes, models, placements, inst)),
            ADVICE[level],
            tuple(float(f) for f in spectra[inst]),
            {c: tuple(float(f) for f in spectra[c]) for c in apps},
            tuple(c.name for c in children if c.name not in apps)))
    return out
