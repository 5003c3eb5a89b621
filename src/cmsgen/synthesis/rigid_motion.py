"""The exact rigid-body motions of the low-order model, written down, not solved for.

    R (n_q, n_rigid) = [R₆ | R_j],   n_rigid = ``ReducedModel.n_rigid``

For a free root (6 rigid coordinates: translations along and rotations about the root axes
through the root origin, :func:`cmsgen.fe.rigid.rigid_body_modes`) the columns of R are

* ``rigid:tx, ty, tz``: unit translations of the whole structure (the root coordinates e_0,
  e_1, e_2 themselves);
* ``rigid:rx, ry, rz``: unit rotations of the whole structure about the **structure (root)
  axes** through its centre of mass c, ``r = e_{3+i} + [c×] e_i`` on the translations
  (u = θ × (x − c)); c from the rigid-body mass ``M[:6, :6]`` about the origin
  (:func:`cmsgen.fe.rigid.mass_properties`). Structure axes, not principal axes: the
  rotation states then measure the attitude about the axes torques and sensors are given
  in; the inertia J_c keeps its products of inertia (it appears in B, never in A);
* ``rigid:joint:NAME:AXIS``: the mechanism of each free joint axis, its joint coordinate
  made M-orthogonal to the six, ``r = e_j − R₆ M₆⁻¹ R₆ᵀ M e_j`` (the joint turns by one
  radian while the structure counter-moves so that it keeps zero momentum; its state is the
  joint angle itself, as R₆ has no joint entry).

A root with fewer rigid coordinates (partly grounded) keeps them as they are
(``rigid:ROOT:k``); a grounded root has none.

They span the zero-frequency motions of model D (its rigid-body modes and joint
mechanisms); :mod:`cmsgen.export.statespace.modal_basis` builds the modal basis on them and
the frequency response (:mod:`cmsgen.api.frf`) splits them off.
"""

from __future__ import annotations

import numpy as np

from cmsgen.errors import ModelError
from cmsgen.fe.rigid import mass_properties, skew
from cmsgen.synthesis.reduced import ReducedModel

__all__ = ["rigid_columns"]

_AXES = "xyz"


def _root_columns(model: ReducedModel, mass: np.ndarray) -> tuple[np.ndarray, list[str]]:
    root = model.structure.root
    sl, n_r = model.offsets[root], model.blocks[root].mode_set.n_rigid
    cols = np.zeros((model.n_dof, n_r))
    cols[np.arange(sl.start, sl.start + n_r), np.arange(n_r)] = 1.0
    if n_r != 6:
        return cols, [f"rigid:{root}:{k}" for k in range(n_r)]
    s = sl.start
    _, c, _ = mass_properties(mass[s:s + 6, s:s + 6])
    cols[s:s + 3, 3:6] = skew(c)                 # u = θ × (x − c): t = [c×] θ at the origin
    return cols, [f"rigid:t{a}" for a in _AXES] + [f"rigid:r{a}" for a in _AXES]


def _joint_columns(model: ReducedModel) -> tuple[np.ndarray, list[str]]:
    cols, names = [], []
    for inst in model.structure.instances:
        n_r = model.blocks[inst].mode_set.n_rigid
        if inst == model.structure.root or not n_r:
            continue
        axes = model.structure.attachment(inst).free_axes
        if len(axes) != n_r:
            raise ModelError(f"{inst}: {n_r} rigid coordinates for the free axes {axes}")
        for k, axis in enumerate(axes):
            e = np.zeros(model.n_dof)
            e[model.offsets[inst].start + k] = 1.0
            cols.append(e)
            names.append(f"rigid:joint:{inst}:{axis}")
    return np.array(cols).reshape(-1, model.n_dof).T, names


def rigid_columns(model: ReducedModel, mass: np.ndarray | None = None
                  ) -> tuple[np.ndarray, list[str]]:
    """R (n_q, n_rigid) and its names: the exact rigid-body motions of the module docstring
    (root translations and rotations about the centre of mass of ``mass``, default model D's,
    then the free joint axes made M-orthogonal to them), without an eigensolve.

    Examples
    --------
    >>> from pathlib import Path
    >>> from cmsgen.model.loader import load_structure
    >>> from cmsgen.synthesis.reduced import synthesise
    >>> rm = synthesise(load_structure(Path(__file__).parents[3] / "models"
    ...                                / "platform_with_panels.toml"))
    >>> r, names = rigid_columns(rm)
    >>> r.shape, float(np.abs(rm.stiffness @ r).max() / np.abs(rm.stiffness).max()) < 1e-8
    ((84, 6), True)
    """
    m_ = np.asarray(model.mass if mass is None else mass, dtype=float)
    r6, names6 = _root_columns(model, m_)
    mech, names_m = _joint_columns(model)
    if r6.shape[1] and mech.shape[1]:
        m6 = r6.T @ m_ @ r6
        mech = mech - r6 @ np.linalg.solve(0.5 * (m6 + m6.T), r6.T @ (m_ @ mech))
    rig = np.hstack([r6, mech])
    if rig.shape[1] != model.n_rigid:
        raise ModelError(f"{rig.shape[1]} rigid-body columns for n_rigid = {model.n_rigid}")
    return rig, names6 + names_m
