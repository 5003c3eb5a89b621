"""Linearisation of the nonlinear symbolic model about any configuration (method III, ch. IV).

About a state ``(q0, q̇0)`` with driven inputs ``r0`` and ``u = 0``, the equations
``M(q) q̈ + h(q, q̇) + B q̇ + K q = Q(q) u`` give, for ``q = q0 + δq``,

    M0 δq̈ + D0 δq̇ + K0 δq = Q0 δu,
    M0 = M(q0),   D0 = ∂h/∂q̇ + B,   K0 = ∂h/∂q + K + ∂(M(q) q̈0)/∂q,   Q0 = Q(q0),
    q̈0 = −M0⁻¹ (h(q0, q̇0) + B q̇0 + K q0)

(the last term of K0 is the change of the inertia forces of the reference motion, which
accelerates unless ``(q0, q̇0)`` is an equilibrium; when ``q̇0 = 0``, the driven angles are at
rest and ``K q0 = 0``, ``h`` is quadratic in the rates apart from the dampers' forces
``B_v(q) q̇``, so ``q̈0 = 0``, ``D0 = B + B_v(q0)``, ``K0 = K``: the consistent-mass model D of
the synthesis; this case skips the Jacobians).
``configuration`` builds q0 from joint angles such as ``{"NAME:AXIS": DEG}``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import casadi as ca
import numpy as np

from cmsgen.errors import ModelError
from cmsgen.symbolic.kinematics import joint_name
from cmsgen.symbolic.lagrange import SymbolicModel

__all__ = ["LinearModel", "configuration", "linearise"]


@dataclass(frozen=True, eq=False)
class LinearModel:
    """Second-order linear model M0 δq̈ + D0 δq̇ + K0 δq = Q0 δu (all (n, n) but Q0 (n, p))."""

    mass: np.ndarray
    damping: np.ndarray
    stiffness: np.ndarray
    input_matrix: np.ndarray
    names: tuple[str, ...]


def configuration(model: SymbolicModel, angles_deg: Mapping[str, float]) -> np.ndarray:
    """Coordinate vector q0 (n,) with the named free joint axes turned (degrees).

    Keys are ``"NAME:AXIS"`` (``"panel:x"``) or coordinate names (``"panel:rot_x"``).

    Examples
    --------
    >>> import numpy as np, scipy.sparse as sp
    >>> from cmsgen.symbolic import BodyData, build_model
    >>> rb = lambda name, parent, axes: BodyData(name, parent, np.zeros(3), None, np.eye(3),
    ...     axes, sp.identity(6, format="csr"), sp.csr_matrix((6, 6)), np.zeros((1, 3)),
    ...     np.zeros((6, 0)))
    >>> m = build_model([rb("a", None, ("locked",) * 3), rb("b", 0, ("free", "locked", "locked"))])
    >>> configuration(m, {"b:x": 90.0}).round(6).tolist()
    [1.570796]
    """
    q0 = np.zeros(model.n_q)
    for key, deg in angles_deg.items():
        name = key
        if name not in model.names:
            inst, _, axis = key.rpartition(":")
            name = joint_name(inst, axis)
        if name not in model.names:
            raise ModelError(f"{key}: not a free joint axis of the model "
                             f"(free axes: {[n for n in model.names if ':rot_' in n]})")
        q0[model.names.index(name)] = np.deg2rad(deg)
    return q0


def linearise(model: SymbolicModel, q0: np.ndarray | None = None,
              qd0: np.ndarray | None = None, r0: np.ndarray | None = None) -> LinearModel:
    """Linearised M0, D0, K0, Q0 about ``(q0, qd0)`` (module docstring; method III).

    Examples
    --------
    >>> import numpy as np, scipy.sparse as sp
    >>> from cmsgen.symbolic import BodyData, build_model
    >>> b = BodyData("a", None, np.zeros(3), None, np.eye(3), ("locked",) * 3,
    ...              2 * sp.identity(6, format="csr"), 8 * sp.identity(6, format="csr"),
    ...              np.zeros((1, 3)), np.eye(6)[:, :1])
    >>> lin = linearise(build_model([b]))
    >>> float(lin.stiffness[0, 0] / lin.mass[0, 0])      # ω² = k / m
    4.0
    """
    n = model.n_q
    q0 = np.zeros(n) if q0 is None else np.asarray(q0, float)
    qd0 = np.zeros(n) if qd0 is None else np.asarray(qd0, float)
    nd = model.layout.n_driven
    extra = [] if nd == 0 else [np.zeros(3 * nd) if r0 is None else np.asarray(r0, float)]
    m0 = np.array(model.mass_matrix(q0, *extra))
    q_in = np.array(model.input_matrix(q0, *extra))
    at_rest = (not np.any(qd0) and (nd == 0 or not np.any(extra[0][nd:]))
               and not np.any(model.stiffness @ q0))
    if at_rest and model.viscous is not None:
        return LinearModel(
            mass=0.5 * (m0 + m0.T),
            damping=np.array(model.viscous(q0, *extra)) + model.damping,
            stiffness=np.array(model.stiffness, copy=True), input_matrix=q_in,
            names=model.names)
    q, qd = ca.SX.sym("q", n), ca.SX.sym("qd", n)
    rs = [ca.SX.sym("r", 3 * nd)] if nd else []
    h = model.bias(q, qd, *rs)
    qdd0 = -np.linalg.solve(m0, np.array(model.bias(q0, qd0, *extra)).ravel()
                            + model.damping @ qd0 + model.stiffness @ q0)
    inertia = ca.mtimes(model.mass_matrix(q, *rs), ca.DM(qdd0))
    jac = ca.Function("jh", [q, qd, *rs], [ca.jacobian(h + inertia, q), ca.jacobian(h, qd)])
    kh, dh = (np.array(a) for a in jac(q0, qd0, *extra))
    return LinearModel(
        mass=0.5 * (m0 + m0.T), damping=dh + model.damping, stiffness=kh + model.stiffness,
        input_matrix=q_in, names=model.names,
    )
