"""The linear state-space model of a structure, method III (:func:`linear_system`).

The second-order model ``M q̈ + C q̇ + K q = G u`` in the coordinates of model D
(:func:`cmsgen.synthesis.synthesise`; named as the symbolic model names them,
:func:`coordinate_names`) is put in first-order form
by :func:`~cmsgen.export.statespace.first_order.second_order_to_ss`. At the nominal configuration M,
K are model D's; with joint angles ``{"NAME:AXIS": DEG}`` (``angles``) they are the nonlinear
symbolic model linearised about the turned configuration
(:func:`cmsgen.symbolic.linear.linear_model`, on the model-D coordinates), and so are the
nodal input columns and output rows (:mod:`cmsgen.export.statespace.turned`: the joint turns
as the model's gimbal x → y → z, in whatever order the angles come). Damping: the model's
viscous damping, plus modal ζ (``modal_damping``), plus the structural damping g of every
component as ζ_k = g_k / 2 per mode (time domain); at turned joints that is the viscous
equivalent on the modes of rest that the nonlinear model (the generated dynamics) carries,
:func:`~cmsgen.export.statespace.first_order.structural_viscous`, so that ``ss --at`` is its
linearisation there (ζ ≈ g/2 on the turned modes).

Inputs (columns of G): ``INSTANCE:NODE:DOF`` a nodal force or torque (virtual work, V-73)
and ``NAME:AXIS`` a torque on a free joint axis (the pair on child and parent: unit
generalised force on the joint angle). Outputs (rows): ``INSTANCE:NODE:DOF[:QUANTITY]`` the
nodal displacement, velocity or acceleration (own frame) and ``NAME:AXIS[:angle|rate]``.
A driven axis (prescribed angle θ(t)) gives the input ``NAME:AXIS:acc``, its acceleration θ̈,
named ``NAME:rot_AXIS:acc`` as in the generated code's r and the FMU.
Nodal outputs beyond a driven axis are relative to the driven frame: θ(t) is no coordinate,
so the prescribed rotation (θ̈ × r in an acceleration) is excluded, where a free axis's joint
rotation (a coordinate) is included; D of an acceleration row on ``NAME:AXIS:acc`` is the
relative one (−3.058 at 3 m from the axis against the inertial −0.058).

Two forms (``form``): ``physical`` (default), x = [q; q̇] (states ``NAME``, ``NAME_dot``, the
names of ``cmsgen codegen``'s ``<name>.json`` and of the FMU's states: ``ROOT:pos_x`` …
``ROOT:phi3``, ``INSTANCE:rot_AXIS``, ``INSTANCE:eta1`` …);
``modal``, the same model on the modal basis with exact rigid-body motions
(:mod:`cmsgen.export.statespace.modal_ss`): rigid double integrators with eigenvalues exactly 0, one
2 × 2 block (ω_k, ζ_k) per flexible mode, states ``rigid:tx``, …, ``mode:7``, … (modal
coordinates, not q: named apart, :mod:`~cmsgen.export.statespace.modal_ss`).
``truncate`` K cuts the physical form to the K lowest modes of (K, M): its states are then
their mass-normalised modal coordinates x = [η; η̇], ``mode:1``, …, ``mode:K``, then
``mode:1_dot``, … (the k-th lowest mode is ``mode:k`` in both forms; rigid-body modes are
not told apart there, and ``cmsgen ss --json`` says ``"form": "truncated"``); the modal form
keeps every rigid-body mode and the K − n_rigid lowest flexible ones.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence

import control
import numpy as np

from cmsgen.analysis.frf import QUANTITIES
from cmsgen.errors import InputError
from cmsgen.export.statespace.modal_basis import modal_basis
from cmsgen.export.statespace.modal_ss import ModalSystem, modal_to_ss
from cmsgen.model.joints import AXES
from cmsgen.model.loader import parse_dof_address
from cmsgen.model.structure import Structure
from cmsgen.modes import ModeSetCache
from cmsgen.runtime.cluster import Runner
from cmsgen.spec import MAX_DAMPING_RATIO
from cmsgen.synthesis.dofmap import check_not_clamped, dof_rows
from cmsgen.synthesis.massless import require_mass
from cmsgen.synthesis.reduced import ReducedModel, synthesise
from cmsgen.synthesis.solve import eigen_roundoff

__all__ = ["FORMS", "coordinate_names", "joint_index", "linear_system", "signal_rows"]

#: The state-space forms (``form`` of :func:`linear_system`).
FORMS = ("physical", "modal")


def joint_index(model: ReducedModel, name: str, axis: str, where: str) -> int:
    """Coordinate of free joint axis ``axis`` of attachment ``name`` (its joint angle).

    See Also
    --------
    state_space

    Examples
    --------
    The joint angle of ``arm`` follows the 10 coordinates of the free root ``hub``:

    >>> from pathlib import Path
    >>> from cmsgen.model.loader import parse_structure
    >>> beam = {"generator": "beam", "length": 2.0, "elements": 2,
    ...         "material": {"E": 7e10, "rho": 1000.0},
    ...         "section": {"type": "general", "A": 1e-3, "Iy": 1e-8, "Iz": 1e-8, "J": 2e-8}}
    >>> s = parse_structure({"name": "demo", "root": "hub",
    ...                      "component": {"hub": {"fe": beam, "modes": {"set": "free",
    ...                                                                  "normal": 4}},
    ...                                    "bar": {"fe": beam, "modes": {"normal": 4}}},
    ...                      "attach": [{"name": "arm", "component": "bar", "parent": "hub",
    ...                                  "parent_node": 3, "node": 1, "free_axes": ["z"],
    ...                                  "orientation": {"angles": [90, 0, 0]}}]}, Path("."))
    >>> rm = synthesise(s)
    >>> k = joint_index(rm, "arm", "z", "inputs")
    >>> k, coordinate_names(rm)[k]
    (10, 'arm:rot_z')
    >>> joint_index(rm, "arm", "x", "inputs")
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: inputs: arm:x: not a free joint axis (free axes of 'arm': z)
    """
    try:
        att = model.structure.attachment(name)
    except KeyError:
        raise InputError(f"{name}:{axis}: no attachment named {name!r}", key=where) from None
    if axis not in att.free_axes:
        free = ", ".join(att.free_axes) or "none"
        raise InputError(f"{name}:{axis}: not a free joint axis (free axes of {name!r}: "
                         f"{free})", key=where)
    return model.offsets[name].start + att.free_axes.index(axis)


def coordinate_names(model: ReducedModel) -> tuple[str, ...]:
    """Names of the coordinates of model D: the symbolic model's
    (:func:`cmsgen.symbolic.structure.structure_layout`), which the generated code and the
    FMU name their states by.

    Examples
    --------
    See :func:`joint_index`.
    """
    from cmsgen.symbolic.structure import structure_layout

    sets = {inst: b.mode_set for inst, b in model.blocks.items()}
    return structure_layout(model.structure, sets).names


def signal_rows(model: ReducedModel, items: Sequence[str], where: str
                ) -> tuple[np.ndarray, list[str], list[str]]:
    """Rows (k, n_q) on q, quantities and names of input/output items (``where``:
    ``"inputs"`` or ``"outputs"``, also the key of the errors).

    Examples
    --------
    >>> from pathlib import Path
    >>> from cmsgen.model.loader import load_structure
    >>> s = load_structure(Path(__file__).parents[4] / "models" / "platform_with_panels.toml")
    >>> rows, qty, names = signal_rows(synthesise(s), ["panel_left:25:uz:velocity"], "outputs")
    >>> rows.shape[0], qty, names
    (1, ['velocity'], ['panel_left:25:uz:velocity'])
    """
    rows, qty, names = np.zeros((len(items), model.n_dof)), [], []
    for i, text in enumerate(items):
        parts = str(text).split(":")
        if len(parts) in (2, 3) and parts[1] in AXES:          # NAME:AXIS[:angle|rate]
            kind = parts[2] if len(parts) == 3 else "angle"
            if kind not in ("angle", "rate") or (where == "inputs" and len(parts) == 3):
                raise InputError(f"{text!r}: a joint is NAME:AXIS" + (
                    "" if where == "inputs" else "[:angle|rate]"), key=where)
            rows[i, joint_index(model, parts[0], parts[1], where)] = 1.0
            qty.append("displacement" if kind == "angle" else "velocity")
            names.append(f"{parts[0]}:{parts[1]}" + ("" if where == "inputs" else f":{kind}"))
            continue
        kind = "displacement"
        if len(parts) == 4:
            kind = parts.pop()
            if kind not in QUANTITIES or where == "inputs":
                raise InputError(f"{text!r}: the quantity must be one of "
                                 f"{', '.join(QUANTITIES)} (outputs only)", key=where)
        addr = parse_dof_address(":".join(parts), where)
        check_not_clamped(model.structure, addr, where,
                          "force" if where == "inputs" else "output")
        rows[i] = dof_rows(model, [addr], where)[0]
        qty.append(kind)
        names.append(f"{addr}" + ("" if where == "inputs" else f":{kind}"))
    if len(set(names)) != len(names):
        raise InputError(f"an item is given twice: {names}", key=where)
    return rows, qty, names


def _plain(text: str) -> str:
    parts = str(text).split(":")
    return str(text) if len(parts) == 2 else str(parse_dof_address(str(text), "inputs"))


def linear_system(structure: Structure, inputs: Sequence[str], outputs: Sequence[str],
                  angles: dict[str, float], *, modal_damping: float | None = None,
                  structural: bool = True, truncate: int | None = None,
                  form: str = "physical", cache: ModeSetCache | None = None,
                  runner: Runner | None = None
                  ) -> tuple[control.StateSpace, ReducedModel, ModalSystem | None]:
    """A, B, C, D of the linear model of ``structure`` (module docstring): the system, the
    model D it is built on (the nominal one, whose coordinates are those of the model
    linearised about ``angles``, as :func:`cmsgen.symbolic.linear.parse_at` checks them) and,
    for ``form="modal"``, the modal system. The reductions are
    tasks of ``runner`` (here when None); the symbolic model of ``angles`` reuses them.

    Examples
    --------
    >>> from pathlib import Path
    >>> from cmsgen.model.loader import load_structure
    >>> s = load_structure(Path(__file__).parents[4] / "models" / "platform_with_panels.toml")
    >>> sys, model, _ = linear_system(s, ["panel_left:25:uz"], ["panel_left:25:uz"], {})
    >>> sys.nstates == 2 * model.n_dof, sys.output_labels
    (True, ['panel_left:25:uz:displacement'])
    """
    from cmsgen.export.statespace.driven import driven_columns, driven_name, is_driven
    from cmsgen.export.statespace.first_order import second_order_to_ss, structural_viscous
    from cmsgen.export.statespace.turned import turned_signals

    if form not in FORMS:
        raise InputError(f"{form!r}: the form must be one of {', '.join(FORMS)}", key="form")
    if not inputs:
        raise InputError("at least one input is needed", key="inputs")
    if not outputs:
        raise InputError("at least one output is needed", key="outputs")
    if modal_damping is not None and not (math.isfinite(modal_damping) and modal_damping >= 0
                                          and modal_damping <= MAX_DAMPING_RATIO):
        # zeta < 0 gives unstable poles; zeta >= 1 (overdamped) is legal, up to a bound
        raise InputError(f"the modal damping ratio must be finite, >= 0 and <= "
                         f"{MAX_DAMPING_RATIO:g} (zeta >= 1 is overdamped, allowed), got "
                         f"{modal_damping!r}", key="modal_damping")
    cache = ModeSetCache() if cache is None else cache
    model = synthesise(structure, cache=cache, runner=runner)
    require_mass(model, "the state-space model (x = [q; q̇], and the modal form's basis)",
                 coordinate_names(model))
    mass, stiff, visc = model.mass, model.stiffness, model.viscous
    driven = [t for t in inputs if is_driven(t)]
    twice = sorted({driven_name(t) for t in driven
                    if sum(driven_name(u) == driven_name(t) for u in driven) > 1})
    if twice:
        raise InputError(f"an item is given twice: {', '.join(twice)}", key="inputs")
    g, _, in_names = signal_rows(model, [t for t in inputs if not is_driven(t)], "inputs")
    if driven:
        g_d, d_names = driven_columns(structure, model, driven, angles, cache)
        g, in_names = np.vstack([g, g_d]), in_names + d_names
        order = [in_names.index(driven_name(t) if is_driven(t) else _plain(t))
                 for t in inputs]
        g, in_names = g[order], [in_names[i] for i in order]
    c, qty, out_names = signal_rows(model, outputs, "outputs")
    if angles:
        lin, g, c = turned_signals(structure, angles, in_names, out_names, g, c,
                                   cache=cache, runner=runner)   # the gimbal's, not D's
        mass, stiff, visc = lin.mass, lin.stiffness, lin.damping
    ds = model.structural if structural and np.any(model.structural) else None
    if angles and ds is not None:       # the nonlinear model's: ζ = g/2 on the modes of rest
        visc, ds = visc + structural_viscous(model.mass, model.stiffness, ds), None
    groups = {k: [i for i, qk in enumerate(qty) if qk == k] for k in QUANTITIES}
    # --truncate is checked by each form, against its rigid-body modes and its order
    perm = np.argsort(np.concatenate([groups[k] for k in QUANTITIES]))
    if form == "modal":
        ms = modal_to_ss(modal_basis(model, mass, stiff), g.T, damping=visc,
                         modal_damping=modal_damping,
                         structural=ds,
                         truncate=truncate, input_names=in_names,
                         **{k: c[idx] for k, idx in groups.items() if idx})
        s = ms.system
        sys = control.ss(s.A, s.B, s.C[perm], s.D[perm], states=s.state_labels,
                         inputs=in_names, outputs=out_names)
        return sys, model, dataclasses.replace(ms, system=sys)
    sys = second_order_to_ss(
        mass, stiff, g.T, damping=visc, modal_damping=modal_damping,
        structural=ds,
        truncate=truncate, coordinate_names=coordinate_names(model), input_names=in_names,
        rigid_bound=None if angles else (lambda v: eigen_roundoff(model, v)),   # as eig
        **{k: c[idx] for k, idx in groups.items() if idx})
    sys = control.ss(sys.A, sys.B, sys.C[perm], sys.D[perm], states=sys.state_labels,
                     inputs=in_names, outputs=out_names)
    return sys, model, None
