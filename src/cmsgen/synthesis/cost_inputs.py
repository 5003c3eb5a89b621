"""The inputs of the section VI-2 cost model for one structure (:mod:`cmsgen.synthesis.cost`).

For every instance: the order of its eigenproblem (the DOFs its mode set leaves free, from
its DOF sets, no eigen-solution needed), its whole DOF layout, its normal, static and rigid
columns, whether it is the first of identical instances (reduced once), and its active
columns C; for the global FE model its order and C. C is the mean column height of the matrix
profile after a reverse Cuthill–McKee ordering (``columns = "profile"``, the banded solver
the thesis assumed) or the mean column count of SuperLU's factor (``columns = "factor"``).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import reverse_cuthill_mckee

from cmsgen.model.structure import Structure
from cmsgen.synthesis.cost import ComponentCost, CostModel

__all__ = ["COLUMNS", "active_columns", "cost_model", "factor_columns"]

#: How the active columns C are obtained (module docstring).
COLUMNS: tuple[str, ...] = ("profile", "factor")


def active_columns(matrix: sp.spmatrix) -> float:
    """Mean column height of the profile of a symmetric sparse matrix after a reverse
    Cuthill–McKee ordering: the C of a banded (skyline) solver.

    Examples
    --------
    A tridiagonal matrix has one active column below the diagonal plus the diagonal:

    >>> a = sp.diags([np.ones(9), 2 * np.ones(10), np.ones(9)], [-1, 0, 1])
    >>> round(active_columns(a), 6)
    1.9
    """
    a = sp.csr_matrix(matrix)
    if a.shape[0] == 0:
        return 0.0
    pattern = sp.csr_matrix((np.ones(a.nnz), a.indices, a.indptr), shape=a.shape)
    perm = reverse_cuthill_mckee(pattern, symmetric_mode=True)
    p = sp.csc_matrix(pattern[perm][:, perm])
    n = p.shape[0]
    j = np.arange(n)
    top = j.copy()
    filled = np.diff(p.indptr) > 0
    if p.nnz:
        top[filled] = np.minimum.reduceat(p.indices, p.indptr[:-1][filled])
    return float(np.mean(j - np.minimum(top, j) + 1))


def factor_columns(stiffness: sp.spmatrix, mass: sp.spmatrix, permc_spec: str = "COLAMD"
                   ) -> float:
    """Mean column count (nnz(L) + nnz(U)) / 2N of SuperLU's factor of K − σM (σ < 0 just
    below the spectrum), with the column ordering ``permc_spec`` (``"COLAMD"``: what
    ``eigsh``'s shift-invert and the global solver use; the static-mode solver of
    :mod:`cmsgen.modes.factor` uses ``"MMD_AT_PLUS_A"`` without pivoting).

    Examples
    --------
    A tridiagonal K factorises without fill: L and U each hold 2 non-zeros per column, less
    one:

    >>> k = sp.diags([-np.ones(9), 2 * np.ones(10), -np.ones(9)], [-1, 0, 1]).tocsc()
    >>> round(factor_columns(k, sp.identity(10, format="csc"), "NATURAL"), 6)
    1.9
    """
    import scipy.sparse.linalg as spla

    k, m = sp.csc_matrix(stiffness), sp.csc_matrix(mass)
    dk, dm = np.abs(k.diagonal()), np.abs(m.diagonal())
    ok = (dm > 0) & (dk > 0)
    sigma = -1e-9 * (float(np.median(dk[ok] / dm[ok])) if np.any(ok) else 1.0)
    opts = {"diag_pivot_thresh": 0.0} if permc_spec == "MMD_AT_PLUS_A" else {}
    lu = spla.splu((k - sigma * m).tocsc(), permc_spec=permc_spec, **opts)
    return float(lu.L.nnz + lu.U.nnz) / (2.0 * k.shape[0])


def _component(structure: Structure, models, eigen, placements, inst: str, seen: dict,
               columns: str) -> ComponentCost:
    """The cost inputs of ``inst``: its reduction checked and sized as ``eig`` does it
    (:func:`~cmsgen.synthesis.modesets.check_mode_count`), shared with an earlier instance
    exactly when the synthesis shares it (the same mode-set key, :class:`~cmsgen.synthesis.
    reductions.ReductionSpec`)."""
    from cmsgen.modes.dofsets import build_dof_sets
    from cmsgen.synthesis.modesets import check_mode_count, instance_interfaces
    from cmsgen.synthesis.reductions import ReductionSpec

    fe = eigen[inst]
    spec = structure.component_of(inst).modes
    joints, boundary = instance_interfaces(structure, models, placements, inst)
    counts = check_mode_count(structure, inst, fe, joints, boundary)   # eig's refusals
    if inst == structure.root:
        rigid = 0 if structure.clamped else 6
    else:
        rigid = len(structure.attachment(inst).free_axes)
    if counts is None:              # given: its modal coordinates, no eigen-solution
        dof, _ = build_dof_sets(fe, joints, boundary, ())
        eig = np.sort(np.concatenate([dof.internal, dof.imaginary])).astype(np.int64)
        order, normal, static = int(eig.size), int(eig.size), 0
    else:
        order, static = counts.order, counts.static
        normal = counts.normal if spec.normal is None else int(spec.normal)
        eig = None
    key = ReductionSpec.of(structure, inst, fe, joints, boundary).key
    first = key not in seen
    n = fe.n_dof
    if first:   # an identical instance reports the C of the one reduced (not factorised again)
        if eig is None:
            eig = _eigen_dofs(fe, joints, boundary, spec)
        k_ee = fe.stiffness[eig][:, eig]
        seen[key] = (active_columns(k_ee) if columns == "profile"
                     else factor_columns(k_ee, fe.mass[eig][:, eig]))
    c = seen[key]
    active = int(fe.active_dofs.size)
    if inst != structure.root:      # the joint imposes 3 translations and the locked rotations
        independent = active - 6 + rigid
    else:                           # the clamp holds its nodes' DOFs
        held = sum(int(np.count_nonzero(~fe.absent[fe.node_dofs(b)])) for b in boundary)
        independent = active - held
    return ComponentCost(inst, structure.component_of(inst).name, order, n, c, normal,
                         static, rigid, first, float(fe.mass.nnz) / float(n * n),
                         None if counts is None else independent)


def _eigen_dofs(fe, joints, boundary, spec) -> np.ndarray:
    """The DOFs of the normal-mode eigenproblem of ``spec``'s set (Table II-3)."""
    from cmsgen.modes.dofsets import build_dof_sets
    from cmsgen.modes.imaginary import imaginary_nodes

    h_nodes = imaginary_nodes(fe, (j.node for j in joints), boundary, spec.set, spec.imaginary)
    dof, _ = build_dof_sets(fe, joints, boundary, h_nodes)
    parts = [dof.internal, dof.imaginary]
    if spec.set in ("free", "loaded"):
        parts.append(dof.interface)
    return np.sort(np.concatenate(parts)).astype(np.int64)


def cost_model(structure: Structure, n_modes: int = 30, columns: str = "profile"
               ) -> CostModel:
    """The inputs of section VI-2 for ``structure``, ``n_modes`` eigenvalues wanted of the
    global FE model (the thesis's studies extract 30), active columns from the RCM profile
    or the sparse factor (``columns``, module docstring).

    Examples
    --------
    >>> from pathlib import Path
    >>> from cmsgen.model.loader import load_structure
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "platform_with_panels.toml")
    >>> m = cost_model(s)
    >>> m.n_fe, m.n_reduced, [c.reduced for c in m.components]
    (4062, 84, [True, True, False, False, False])
    >>> m.ratio() > 0, cost_model(s, columns="factor").c_fe < m.c_fe
    (True, True)
    """
    if columns not in COLUMNS:
        raise ValueError(f"columns must be one of {', '.join(COLUMNS)}, got {columns!r}")
    from cmsgen.assembly.global_fe import assemble_global
    from cmsgen.assembly.placement import place_instances
    from cmsgen.model.components import build_components, instance_fe, modes_fe

    fes = build_components(structure)
    placements = place_instances(structure, fes)
    models = {i: instance_fe(structure, fes, i) for i in structure.instances}
    eigen = {i: modes_fe(structure, fes, i) for i in structure.instances}
    seen: dict = {}
    comps = tuple(_component(structure, models, eigen, placements, i, seen, columns)
                  for i in structure.instances)
    g = assemble_global(structure, fes)
    c_fe = (active_columns(g.stiffness) if columns == "profile"
            else factor_columns(g.stiffness, g.mass))
    return CostModel(g.n_dof, c_fe, n_modes, comps, columns)
