"""Symbolic model of a structure file, its linearisation about turned joints, its eigenvalues.

    M(q) q̈ + h(q, q̇) + B q̇ + K q = Q(q) u                      (method III, ch. IV–V)
    M0 δq̈ + D0 δq̇ + K0 δq = Q0 δu   about  q0 = configuration(at = NAME:AXIS=DEG …)
    K0 x = ω² M0 x,   f = ω / 2π (Hz, ascending, rigid-body modes ≈ 0 included)

``at = ["NAME:AXIS=DEG", …]`` turns free joint axis AXIS (x, y, z of the child frame) of attachment
NAME by DEG degrees from its nominal orientation. Methods I and II (small-angle linear
models with lumped nodal masses, :mod:`cmsgen.symbolic.methods`) share the interface.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
import scipy.linalg as sla

from cmsgen.errors import InputError, SolverError
from cmsgen.model.joints import AXES, AxisKind
from cmsgen.model.loader import load_structure
from cmsgen.model.node_items import DofAddress
from cmsgen.model.structure import Structure
from cmsgen.modes import ModeSetCache
from cmsgen.runtime.cluster import Runner
from cmsgen.spec import MAX_ANGLE_DEG, check_item_maximum
from cmsgen.symbolic.bodies import NodeLoad
from cmsgen.symbolic.lagrange import SymbolicModel, build_model
from cmsgen.symbolic.linearise import LinearModel, configuration, linearise
from cmsgen.symbolic.structure import StructureBodies, structure_bodies

__all__ = ["METHODS", "eigen", "linear_model", "parse_at", "symbolic_model"]

#: The synthesis methods of chapter IV.
METHODS: tuple[str, ...] = ("I", "II", "III")
_DOFS = ("ux", "uy", "uz", "rx", "ry", "rz")


def _structure(structure: Structure | str | Path) -> Structure:
    return structure if isinstance(structure, Structure) else load_structure(structure)


def _method(method: str) -> str:
    if method not in METHODS:
        raise InputError(f"must be one of {', '.join(METHODS)}, got {method!r}", key="method")
    return method


def parse_at(items: Sequence[str] | Mapping[str, float] | None,
             structure: Structure | None = None) -> dict[str, float]:
    """``["NAME:AXIS=DEG", …]`` as ``{"NAME:AXIS": DEG}``, checked against ``structure``.

    Raises :class:`InputError` (key ``at``) for a malformed item, a non-finite angle or one
    beyond ±:data:`~cmsgen.spec.MAX_ANGLE_DEG`, an axis given twice, an unknown attachment,
    the root, or an axis that is not free.

    Examples
    --------
    >>> parse_at(["panel:x=90", "panel:y=-5.5"])
    {'panel:x': 90.0, 'panel:y': -5.5}
    >>> parse_at(["panel=90"])
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: at: 'panel=90' is not of the form NAME:AXIS=DEG
    """
    if not items:
        return {}
    pairs: list[tuple[str, str, object]] = []
    if isinstance(items, Mapping):
        for key, deg in items.items():
            name, _, axis = str(key).rpartition(":")
            pairs.append((str(key), f"{name}:{axis}", deg))
    else:
        for text in items:
            head, eq, deg = str(text).partition("=")
            name, colon, axis = head.rpartition(":")
            if not (eq and colon and name and axis):
                raise InputError(f"{text!r} is not of the form NAME:AXIS=DEG", key="at")
            pairs.append((str(text), f"{name}:{axis}", deg))
    out: dict[str, float] = {}
    for text, key, deg in pairs:
        name, _, axis = key.rpartition(":")
        try:
            value = float(deg)  # type: ignore[arg-type]
        except (TypeError, ValueError):
            raise InputError(f"{text!r}: the angle must be a number of degrees",
                             key="at") from None
        if not math.isfinite(value):
            raise InputError(f"{text!r}: the angle must be finite", key="at")
        check_item_maximum(text, "angle", value, MAX_ANGLE_DEG, "at", " deg")
        if axis not in AXES:
            raise InputError(f"{text!r}: AXIS must be one of x, y, z", key="at")
        if key in out:
            raise InputError(f"{text!r}: axis {key} is given twice", key="at")
        if structure is not None:
            _check_free(structure, name, axis, text)
        out[key] = value
    if structure is not None:
        _check_gimbal_lock(structure, out)
    return out


def _check_gimbal_lock(structure: Structure, angles: Mapping[str, float]) -> None:
    """Refuse a joint with free x and z axes turned to y = ±90° (the gimbal x → y → z locks:
    the two rate axes coincide, det G = cos y, and cond M0 grows as 1/cos² y): within
    |cos y| ≤ √ε, M0 is singular to working precision."""
    for key, deg in angles.items():
        name, _, axis = key.rpartition(":")
        if axis != "y" or abs(math.cos(math.radians(deg))) > math.sqrt(np.finfo(float).eps):
            continue
        att = structure.attachment_for_option(name, "at")
        if att.axes[0] is AxisKind.FREE and att.axes[2] is AxisKind.FREE:
            raise InputError(f"'{key}={deg:.12g}': the joint's free x and z axes coincide at "
                             "y = ±90° (gimbal lock of the x → y → z joint angles): its "
                             "linearised mass matrix is singular; turn y away from ±90°",
                             key="at")


def _check_free(structure: Structure, name: str, axis: str, text: str) -> None:
    if name == structure.root:
        raise InputError(f"{text!r}: {name!r} is the root, which has no joint", key="at")
    att = structure.attachment_for_option(name, "at", prefix=f"{text!r}: ")
    kind = att.axes[AXES.index(axis)]
    if kind is not AxisKind.FREE:
        free = ", ".join(att.free_axes) or "none"
        raise InputError(f"{text!r}: axis {axis} of {name!r} is {kind.value}, not free "
                         f"(free axes: {free})", key="at")


def _loads(sb: StructureBodies, inputs: Sequence[DofAddress]) -> list[NodeLoad]:
    index = {inst: k for k, inst in enumerate(sb.structure.instances)}
    out = []
    for a in inputs:
        if a.instance not in index:
            raise InputError(f"no instance named {a.instance!r}", key="inputs")
        fe = sb.models[a.instance]
        if not fe.has_node(a.node):
            raise InputError(f"node {a.node} is not a node of {a.instance!r}", key="inputs")
        dofs = range(6) if a.dof is None else (_DOFS.index(a.dof),)
        out.append(NodeLoad(index[a.instance], fe.node_index(a.node), tuple(dofs)))
    return out


def symbolic_model(structure: Structure | str | Path, *, method: str = "III",
                   omega_cross: bool = True, cache: ModeSetCache | None = None,
                   inputs: Sequence[DofAddress] = (), runner: Runner | None = None
                   ) -> SymbolicModel:
    """The nonlinear equations of motion of a structure (method III; module docstring).

    Parameters
    ----------
    structure : Structure or path
    method : str
        ``"III"`` (consistent mass). Methods I and II are linear (small-angle) models: use
        :func:`linear_model` or :func:`eigen` for them.
    omega_cross : bool
        Keep the ``ω × u`` terms (eq. III-6).
    cache : ModeSetCache, optional
        Shared with the synthesis, the mode sets are computed once.
    inputs : sequence of DofAddress
        Nodal force/torque inputs u (body-frame components), in order.
    runner : Runner, optional
        Runs the distinct component reductions (:mod:`cmsgen.runtime.cluster`; in this
        process when None).

    Examples
    --------
    >>> s = Path(__file__).parents[3] / "models" / "imported_frame" / "imported_frame.toml"
    >>> m = symbolic_model(s)
    >>> m.n_q, m.names[:2], m.names[-1]
    (18, ('frame:pos_x', 'frame:pos_y'), 'frame:eta12')
    """
    if _method(method) != "III":
        raise InputError(f"method {method} is a linear (small-angle) model without nonlinear "
                         "equations of motion; use method III", key="method")
    s = _structure(structure)
    sb = structure_bodies(s, cache=cache, runner=runner)
    return build_model(list(sb.bodies), _loads(sb, inputs), omega_cross=omega_cross)


def linear_model(structure: Structure | str | Path, *, method: str = "III",
                 at: Mapping[str, float] | Sequence[str] | None = None,
                 cache: ModeSetCache | None = None,
                 inputs: Sequence[DofAddress] = (), runner: Runner | None = None
                 ) -> LinearModel:
    """Linearised M0, D0, K0, Q0 about the ``at`` configuration (module docstring).

    Parameters
    ----------
    structure : Structure or path
    method : str
        ``"III"``, ``"II"`` or ``"I"``.
    at : mapping ``{"NAME:AXIS": DEG}`` or sequence of ``"NAME:AXIS=DEG"``, optional
        Free joint axes turned from the nominal configuration (default: at rest).
    cache : ModeSetCache, optional
    inputs : sequence of DofAddress
        Nodal inputs (columns of Q0; method III only).
    runner : Runner, optional
        Runs the distinct component reductions (in this process when None).

    Examples
    --------
    >>> s = Path(__file__).parents[3] / "models" / "imported_frame" / "imported_frame.toml"
    >>> lin = linear_model(s)
    >>> lin.mass.shape, float(np.abs(lin.stiffness[:6]).max())
    ((18, 18), 0.0)
    """
    s = _structure(structure)
    angles = parse_at(at, s)
    if _method(method) != "III":
        from cmsgen.symbolic.methods import lumped_linear_model

        return lumped_linear_model(s, method, angles, cache=cache, runner=runner)
    model = symbolic_model(s, cache=cache, inputs=inputs, runner=runner)
    return linearise(model, configuration(model, angles))


def eigen(structure: Structure | str | Path, method: str = "III",
          at: Mapping[str, float] | Sequence[str] | None = None, n_modes: int | None = None,
          *, cache: ModeSetCache | None = None, runner: Runner | None = None) -> np.ndarray:
    """Natural frequencies (Hz, ascending, rigid-body modes ≈ 0 included) of the linear model.

    ``K0 x = ω² M0 x`` of :func:`linear_model`; ``n_modes`` (default all) must lie in
    1 … n_q (:class:`InputError`, key ``n_modes``); ``runner`` runs the distinct component
    reductions (in this process when None).

    Examples
    --------
    >>> s = Path(__file__).parents[3] / "models" / "timoshenko_beam.toml"
    >>> f = eigen(s, "III", None, 3)
    >>> f.shape, bool(abs(f[0] - f[1]) < 1e-9 * f[0])      # first bending pair
    ((3,), True)
    """
    lin = linear_model(structure, method=method, at=at, cache=cache, runner=runner)
    n = lin.mass.shape[0]
    if n_modes is not None and not 1 <= n_modes <= n:
        raise InputError(f"must be between 1 and {n} (the order of the model), got {n_modes}",
                         key="n_modes")
    try:
        lam = sla.eigh(lin.stiffness, lin.mass, eigvals_only=True)
    except np.linalg.LinAlgError as exc:
        raise SolverError(f"linearised eigenproblem failed (mass matrix not positive "
                          f"definite?): {exc}") from None
    freq = np.sqrt(np.clip(lam, 0.0, None)) / (2.0 * np.pi)
    return freq if n_modes is None else freq[:n_modes]
