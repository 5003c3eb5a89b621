"""The functions of a structure's generated C library (:func:`model_functions`), method III.

The nonlinear symbolic model (:func:`cmsgen.symbolic.linear.symbolic_model`) in the compact
form of :mod:`cmsgen.export.dynamics.structured` gives ``<name>_mass_matrix`` q → M(q),
``<name>_dynamics`` (x, u) → ẋ and ``<name>_energy`` x → [T, V]; further

    <name>_output (x, u) → y = C_d q + C_v q̇ + C_a q̈(x, u)      (outputs of the file or command)
    <name>_linear_ss () → A, B, C, D                              (nominal configuration)

with the output rows of the nominal model D in the symbolic coordinates (nodal DOFs in the
instance's own frame, joint angles and rates) and ``linear_ss`` the linearised model
(:func:`cmsgen.symbolic.linearise.linearise`) through
:func:`~cmsgen.export.statespace.first_order.second_order_to_ss`.
Structural damping (``damping = { structural = g }``) has no exact time-domain form; the
dynamics carry its viscous equivalent on the modes of rest,
``C_s = M Φ diag(2 ζ_k ω_k) Φᵀ M`` with ζ_k = g_k / 2
(:func:`~cmsgen.export.statespace.first_order.structural_viscous`: constant, on the elastic
coordinates only, q̇ᵀ C_s q̇ ≥ 0), added to the viscous damping, so that the dynamics
linearised at rest are ``linear_ss`` (whose damping is the same C_s).
Inputs u: the nodal loads ``INSTANCE:NODE:DOF`` first, then the joint torques ``NAME:AXIS``
(each group in the order given). ``linear_ss`` has no input: its outputs are constant data
(:func:`cmsgen.export.emit.codegen.generate_library` writes them as arrays).
A structure with driven axes gets one more input r = [θ; θ̇; θ̈] (the prescribed angles, rates
and accelerations, named in ``<name>.json`` under ``r``) in ``mass_matrix`` (q, r),
``dynamics`` (x, u, r), ``energy`` (x, r) and ``output`` (x, u, r); these are then the
symbolic model's own functions (not the compact form), and ``linear_ss`` is taken at θ = 0
at rest (:func:`cmsgen.export.statespace.structure_ss.linear_system` gives θ̈ as an input of a linear
model).
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from typing import TYPE_CHECKING

import casadi as ca
import numpy as np

from cmsgen.errors import FastPathWarning
from cmsgen.export.statespace.first_order import second_order_to_ss, structural_viscous
from cmsgen.export.statespace.structure_ss import coordinate_names, signal_rows
from cmsgen.model.joints import AXES
from cmsgen.model.loader import parse_dof_address
from cmsgen.model.structure import Structure
from cmsgen.modes import ModeSetCache

if TYPE_CHECKING:
    from cmsgen.runtime.cluster import Runner

__all__ = ["is_joint", "model_functions"]


def is_joint(text: str) -> bool:
    """Whether an input item is a joint torque ``NAME:AXIS`` (else a nodal load).

    Examples
    --------
    >>> is_joint("panel:x"), is_joint("panel:25:uz")
    (True, False)
    """
    parts = text.split(":")
    return len(parts) == 2 and parts[1] in AXES


def model_functions(structure: Structure, inputs: Sequence[str], outputs: Sequence[str], *,
                    cache: ModeSetCache | None = None, runner: Runner | None = None
                    ) -> tuple[dict[str, ca.Function], dict[str, list[str]]]:
    """The five contract functions of ``structure`` and the names (module docstring).

    The distinct component reductions are tasks of ``runner``
    (:mod:`cmsgen.runtime.cluster`; in this process when None); the symbolic model reuses
    them through ``cache``.

    Examples
    --------
    >>> from pathlib import Path
    >>> from cmsgen.model.loader import load_structure
    >>> s = load_structure(Path(__file__).parents[4] / "models" / "imported_frame"
    ...                    / "imported_frame.toml")
    >>> funcs, names = model_functions(s, [], [])
    >>> sorted(funcs), len(names["coordinates"])
    (['dynamics', 'energy', 'linear_ss', 'mass_matrix', 'output'], 18)
    """
    from cmsgen.export.dynamics.structured import structured_functions
    from cmsgen.symbolic.kinematics import rheonomic_names
    from cmsgen.symbolic.linear import symbolic_model
    from cmsgen.symbolic.linearise import linearise
    from cmsgen.synthesis.massless import require_mass
    from cmsgen.synthesis.reduced import synthesise

    cache = ModeSetCache() if cache is None else cache
    nodal = [t for t in inputs if not is_joint(t)]
    joints = [t for t in inputs if is_joint(t)]
    # model D: its coordinates are the symbolic model's
    model_d = synthesise(structure, cache=cache, runner=runner)
    require_mass(model_d, "the generated dynamics (q̈ = M⁻¹ (…))", coordinate_names(model_d))
    n = model_d.n_dof
    signal_rows(model_d, nodal + joints, "inputs")           # checks every item
    addrs = [parse_dof_address(t, "inputs") for t in nodal]
    model = symbolic_model(structure, cache=cache, inputs=addrs, runner=runner)
    extra = signal_rows(model_d, joints, "inputs")[0].T if joints else None
    nd = model.layout.n_driven
    if nd:
        warnings.warn(f"{structure.name} has driven axes: its mass matrix and dynamics are the "
                      "symbolic model's own CasADi functions, without cmsgen's C kernels",
                      FastPathWarning, stacklevel=2)
    lin = linearise(model)                                   # at rest (and r = 0)
    structural = model_d.structural
    # structural damping in the time domain: its viscous equivalent ζ = g/2 on the modes of
    # rest, a constant C_s on the elastic coordinates, in the dynamics as in linear_ss
    c_s = (structural_viscous(lin.mass, lin.stiffness, structural) if np.any(structural)
           else None)
    funcs = (structured_functions(model, extra_inputs=extra, damping=c_s) if not nd
             else _rheonomic_functions(model, extra, c_s))
    rx = [ca.MX.sym("r", 3 * nd)] if nd else []
    c, qty, out_names = signal_rows(model_d, outputs, "outputs")
    pick = {k: np.array([qk == k for qk in qty], dtype=bool) for k in
            ("displacement", "velocity", "acceleration")}
    c_x = np.hstack([c * pick["displacement"][:, None], c * pick["velocity"][:, None]])
    c_a = c * pick["acceleration"][:, None]
    x = ca.MX.sym("x", 2 * n)
    u = ca.MX.sym("u", len(inputs))
    y = ca.mtimes(ca.DM(c_x), x)
    if pick["acceleration"].any():
        y = y + ca.mtimes(ca.DM(c_a), funcs["dynamics"](x, u, *rx)[n:])
    funcs["output"] = ca.Function("output", [x, u, *rx], [y], ["x", "u", *(["r"] * bool(nd))],
                                  ["y"])
    g = np.asarray(lin.input_matrix).reshape(n, -1)          # Q at q = 0 (and r = 0)
    if extra is not None:
        g = np.hstack([g, extra])
    in_names = [str(parse_dof_address(t)) for t in nodal] + joints
    sys = second_order_to_ss(
        lin.mass, lin.stiffness, g, damping=lin.damping if c_s is None else lin.damping + c_s,
        displacement=c[pick["displacement"]], velocity=c[pick["velocity"]],
        acceleration=c[pick["acceleration"]], coordinate_names=model.names, as_system=False)
    a_m, b_m, c_m, d_m, states = sys
    perm = np.argsort(np.concatenate([np.flatnonzero(pick[k]) for k in
                                      ("displacement", "velocity", "acceleration")]))
    funcs["linear_ss"] = ca.Function("linear_ss", [], [ca.DM(a_m), ca.DM(b_m),
                                                       ca.DM(c_m[perm]), ca.DM(d_m[perm])],
                                     [], ["A", "B", "C", "D"])
    names = {"coordinates": list(model.names), "states": states,
             "inputs": in_names, "outputs": out_names}
    if nd:
        names["rheonomic"] = list(rheonomic_names(model.layout.driven_names))
    return funcs, names


def _rheonomic_functions(model, extra: np.ndarray | None, damping: np.ndarray | None
                         ) -> dict[str, ca.Function]:
    """``mass_matrix`` (q, r), ``dynamics`` (x, u, r) and ``energy`` (x, r) of a model with
    driven axes, r = [θ; θ̇; θ̈] (n_d each): the symbolic model's own functions, with the
    joint torques ``extra`` (n_q, k) added to its generalised forces and the constant
    ``damping`` C_s (or None) to its B,

        q̈ = M(q, r)⁻¹ (Q(q, r) u_n + E u_j − h(q, q̇, r) − (B + C_s) q̇ − K q).
    """
    n, nd = model.n_q, model.layout.n_driven
    k = 0 if extra is None else extra.shape[1]
    x, u, r = ca.MX.sym("x", 2 * n), ca.MX.sym("u", len(model.input_names) + k), \
        ca.MX.sym("r", 3 * nd)
    q, qd = x[:n], x[n:]
    u_n = u[:len(model.input_names)]
    rhs = (ca.mtimes(model.input_matrix(q, r), u_n) - model.bias(q, qd, r)
           - ca.mtimes(ca.DM(model.damping if damping is None else model.damping + damping),
                       qd) - ca.mtimes(ca.DM(model.stiffness), q))
    if k:
        rhs = rhs + ca.mtimes(ca.DM(extra), u[len(model.input_names):])
    acc = ca.solve(model.mass_matrix(q, r), rhs, "qr")
    qs, xs, rs = ca.MX.sym("q", n), ca.MX.sym("x", 2 * n), ca.MX.sym("r", 3 * nd)
    return {
        "mass_matrix": ca.Function("mass_matrix", [qs, rs], [model.mass_matrix(qs, rs)],
                                   ["q", "r"], ["M"]),
        "dynamics": ca.Function("dynamics", [x, u, r], [ca.vertcat(qd, acc)],
                                ["x", "u", "r"], ["xdot"]),
        "energy": ca.Function("energy", [xs, rs], [model.energy(xs, rs)], ["x", "r"], ["TV"]),
    }
