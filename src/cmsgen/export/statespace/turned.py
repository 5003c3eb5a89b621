"""Input columns and output rows of nodal signals at a turned configuration (``ss --at``).

About the configuration q0 of joint angles ``{"NAME:AXIS": DEG}`` the nonlinear model
``M(q) q̈ + h(q, q̇) + B q̇ + K q = Q(q) u`` has the input columns ``Q(q0)`` of its nodal
forces and torques (body-frame components, virtual work V-68 … V-72). By the same virtual
work, the nodal displacement or rotation of that DOF (the instance's own frame) moves by

    δy = Q_k(q0)ᵀ δq,

so the output row of a nodal item is the input column of its load, transposed: both are the
Jacobian of the node's motion at q0. A joint turns as the gimbal x → y → z of the symbolic
model (an earlier axis stays with the parent when a later one turns), whatever the order of
the angles; a model D re-oriented by the angles would turn every axis with the child instead.
Joint items (``NAME:AXIS``, unit generalised forces and coordinates) do not change.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from cmsgen.model.loader import parse_dof_address
from cmsgen.model.structure import Structure
from cmsgen.modes import ModeSetCache
from cmsgen.runtime.cluster import Runner
from cmsgen.symbolic.linearise import LinearModel

__all__ = ["turned_signals"]


def _nodal(name: str) -> bool:
    """Whether a signal name is a nodal item ``INSTANCE:NODE:DOF[:QUANTITY]`` (not a joint
    ``NAME:AXIS[…]`` nor a driven axis's ``NAME:rot_AXIS:acc``): its node is an integer."""
    parts = name.split(":")
    return len(parts) >= 3 and parts[1].lstrip("+-").isdigit()


def turned_signals(structure: Structure, angles: Mapping[str, float],
                   input_names: Sequence[str], output_names: Sequence[str],
                   g: np.ndarray, c: np.ndarray, *, cache: ModeSetCache | None = None,
                   runner: Runner | None = None) -> tuple[LinearModel, np.ndarray, np.ndarray]:
    """``Q(q0)`` and ``Q(q0)ᵀ`` (module docstring) in place of the nodal rows of ``g``
    (inputs, (k, n_q)) and ``c`` (outputs, (m, n_q)) of the nominal model D, and the model
    linearised about q0 (:func:`cmsgen.symbolic.linear.linear_model`).

    Examples
    --------
    A beam on a hinge with free x and z, z turned by −25°: a torque about the beam's own x
    does the work ``τ cos α_z α̇_x`` (x stays with the parent), and the tip 1.5 m along the
    beam's x rises by ``1.5 sin α_z`` per radian of α_x:

    >>> from pathlib import Path
    >>> from cmsgen.model.loader import parse_structure
    >>> beam = {"generator": "beam", "length": 1.5, "elements": 2,
    ...         "material": {"E": 7e10, "rho": 2700.0},
    ...         "section": {"type": "circular_tube", "outer_diameter": 0.1,
    ...                     "thickness": 0.005}}
    >>> s = parse_structure({"name": "demo", "root": "hub", "boundary": {"clamped": [1]},
    ...     "component": {"hub": {"fe": beam, "modes": {"set": "constraint", "normal": 1}},
    ...                   "arm": {"fe": beam, "modes": {"normal": 1}}},
    ...     "attach": [{"name": "arm", "component": "arm", "parent": "hub", "parent_node": 3,
    ...                 "node": 1, "free_axes": ["x", "z"]}]}, Path("."))
    >>> from cmsgen.synthesis.reduced import synthesise
    >>> from cmsgen.export.statespace.structure_ss import joint_index, signal_rows
    >>> md = synthesise(s)
    >>> g = signal_rows(md, ["arm:1:rx"], "inputs")[0]
    >>> c = signal_rows(md, ["arm:3:uz"], "outputs")[0]
    >>> _, g, c = turned_signals(s, {"arm:z": -25.0}, ["arm:1:rx"], ["arm:3:uz:displacement"],
    ...                          g, c)
    >>> k = joint_index(md, "arm", "x", "inputs")
    >>> round(float(g[0, k]), 6), round(float(c[0, k]), 6)      # cos 25°, 1.5 sin(−25°)
    (0.906308, -0.633927)
    """
    from cmsgen.symbolic.linear import linear_model

    rows_in = [i for i, name in enumerate(input_names) if _nodal(name)]
    rows_out = [i for i, name in enumerate(output_names) if _nodal(name)]
    names = [input_names[i] for i in rows_in] + [output_names[i] for i in rows_out]
    addrs = [parse_dof_address(":".join(name.split(":")[:3])) for name in names]
    lin = linear_model(structure, at=angles, cache=cache, inputs=addrs, runner=runner)
    q0 = np.asarray(lin.input_matrix, dtype=float).reshape(g.shape[1], -1).T
    g, c = np.array(g, dtype=float), np.array(c, dtype=float)
    g[rows_in] = q0[:len(rows_in)]
    c[rows_out] = q0[len(rows_in):]
    return lin, g, c
