"""The inputs of driven joint axes in the linear model (:func:`driven_columns`).

A driven axis (prescribed angle θ(t), no coordinate) enters ``cmsgen ss`` through its
acceleration θ̈, the input item ``NAME:AXIS:acc`` (or ``NAME:AXIS:acceleration``), named
``NAME:rot_AXIS:acc`` as the generated code names it in r = [θ; θ̇; θ̈] (``<name>.json``) and
the FMU names that input (:func:`~cmsgen.symbolic.kinematics.rheonomic_names`).
"""

from __future__ import annotations

from collections.abc import Sequence

import casadi as ca
import numpy as np

from cmsgen.errors import InputError
from cmsgen.model.joints import AXES
from cmsgen.model.structure import Structure
from cmsgen.modes import ModeSetCache
from cmsgen.symbolic.kinematics import joint_name, rheonomic_names
from cmsgen.symbolic.linear import symbolic_model
from cmsgen.symbolic.linearise import configuration
from cmsgen.synthesis.reduced import ReducedModel

__all__ = ["driven_columns", "driven_name", "is_driven"]


def is_driven(text: str) -> bool:
    """Whether an input item is a driven axis's acceleration ``NAME:AXIS:acc``.

    Examples
    --------
    >>> is_driven("arm:z:acc"), is_driven("arm:z"), is_driven("arm:7:uy")
    (True, False, False)
    """
    parts = str(text).split(":")
    return len(parts) == 3 and parts[1] in AXES and parts[2] in ("acc", "acceleration")


def driven_name(text: str) -> str:
    """The name of the input ``NAME:AXIS:acc``: the generated code's and the FMU's name of
    that θ̈ (:func:`~cmsgen.symbolic.kinematics.rheonomic_names`).

    Examples
    --------
    >>> driven_name("arm:z:acc"), driven_name("arm:z:acceleration")
    ('arm:rot_z:acc', 'arm:rot_z:acc')
    """
    name, axis, _ = str(text).split(":")
    return rheonomic_names([joint_name(name, axis)])[-1]


def driven_columns(structure: Structure, model: ReducedModel, items: Sequence[str],
                   angles: dict[str, float], cache: ModeSetCache
                   ) -> tuple[np.ndarray, list[str]]:
    """Input rows (k, n_q) of driven-axis accelerations ``NAME:AXIS:acc``: ``−∂h/∂θ̈``.

    The prescribed angle θ(t) enters the linearised equations through the inertia coupling
    ``M_qθ θ̈`` (the bias h of :mod:`cmsgen.symbolic.lagrange`), so the generalised force per
    unit driven acceleration is ``−∂h/∂θ̈`` at the configuration (rows on model-D order).

    Examples
    --------
    See :func:`cmsgen.api.state_space`.
    """
    sym = symbolic_model(structure, cache=cache)
    names = sym.layout.driven_names
    for text in items:
        name, axis, _ = str(text).split(":")
        if joint_name(name, axis) not in names:
            raise InputError(f"{text!r}: axis {axis} of {name!r} is not driven (driven axes: "
                             f"{', '.join(names) or 'none'})", key="inputs")
    n, nd = sym.n_q, len(names)
    q, qd, r = ca.SX.sym("q", n), ca.SX.sym("qd", n), ca.SX.sym("r", 3 * nd)
    dh = ca.Function("dh", [q, qd, r], [ca.jacobian(sym.bias(q, qd, r), r[2 * nd:])])
    cols = -np.array(dh(configuration(sym, angles), np.zeros(n), np.zeros(3 * nd)))
    rows, out = np.zeros((len(items), model.n_dof)), []
    for i, text in enumerate(items):
        name, axis, _ = str(text).split(":")
        rows[i] = cols[:, names.index(joint_name(name, axis))]   # model D's coordinate order
        out.append(driven_name(text))
    return rows, out
