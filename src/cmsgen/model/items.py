"""Reading the item tables of a structure file: payloads, loads, outputs, DOF addresses."""

from __future__ import annotations

import re
from collections.abc import Mapping
from typing import Any

import numpy as np

from cmsgen.errors import InputError
from cmsgen.fe.model import DOF_NAMES
from cmsgen.model.node_items import DofAddress, Load, Output, Payload
from cmsgen.spec import (
    MAX_AMPLITUDE,
    MAX_ANGLE_DEG,
    MAX_LENGTH,
    MAX_MASS,
    check_keys,
    get_bool,
    get_float,
    get_int,
    get_str,
    get_vector,
    join,
)

#: A node field of a DOF address: ASCII digits, one optional leading minus (at most 18 digits,
#: so that int() takes it whatever its length).
NODE_PATTERN = re.compile(r"-?[0-9]{1,18}")

__all__ = ["LOAD_KEYS", "OUTPUT_KEYS", "PAYLOAD_KEYS", "QUANTITIES", "parse_dof_address",
           "read_load", "read_output", "read_payload"]

QUANTITIES = ("displacement", "velocity", "acceleration")
#: Keys of one ``[[payload]]`` table.
PAYLOAD_KEYS = ("name", "instance", "node", "mass", "offset", "inertia", "in_modes")
#: Keys of one ``[[load]]`` table.
LOAD_KEYS = ("dof", "amplitude", "phase")
#: Keys of one ``[[output]]`` table.
OUTPUT_KEYS = ("dof", "quantity")


def _instance(t: Mapping[str, Any], where: str, instances: set[str]) -> str:
    name = get_str(t, "instance", where)
    if name not in instances:
        raise InputError(f"unknown instance {name!r}; instances: {', '.join(sorted(instances))}",
                         key=join(where, "instance"))
    return name


def _inertia(t: Mapping[str, Any], where: str) -> tuple[tuple[float, float, float], ...]:
    raw = t.get("inertia", [0.0, 0.0, 0.0])
    key = join(where, "inertia")
    try:
        arr = np.array(raw, dtype=float)
    except (TypeError, ValueError):
        raise InputError("expected 3 numbers or a 3×3 list", key=key) from None
    if arr.shape == (3,):
        arr = np.diag(arr)
    if arr.shape != (3, 3) or not np.all(np.isfinite(arr)):
        raise InputError("expected 3 finite numbers (Ixx, Iyy, Izz) or a 3×3 list", key=key)
    if np.abs(arr).max() > MAX_MASS * MAX_LENGTH**2:
        raise InputError(f"{np.abs(arr).max():g} is above {MAX_MASS * MAX_LENGTH**2:g} kg m²: "
                         "not a plausible value (and products of it overflow)", key=key)
    if not np.allclose(arr, arr.T, rtol=1e-12, atol=0):
        raise InputError("the inertia tensor must be symmetric", key=key)
    ev = np.linalg.eigvalsh(arr)
    if ev[0] < -1e-12 * max(1.0, ev[-1]):
        raise InputError("the inertia tensor must be positive semi-definite", key=key)
    if ev.sum() > 0 and 2 * ev.max() > ev.sum() * (1 + 1e-9):
        raise InputError("principal moments violate the triangle inequality", key=key)
    return tuple(tuple(float(x) for x in row) for row in arr)  # type: ignore[return-value]


def read_payload(t: Mapping[str, Any], where: str, instances: set[str]) -> Payload:
    """One ``[[payload]]`` table: a rigid body at a node (inertia about its centre of mass).

    Examples
    --------
    >>> p = read_payload({"instance": "p", "node": 4, "mass": 16.0}, "payload[0]", {"p"})
    >>> p.mass, p.in_modes
    (16.0, True)
    >>> read_payload({"instance": "p", "node": 4, "mass": 16.0, "in_modes": False},
    ...              "payload[0]", {"p"}).in_modes
    False
    """
    check_keys(t, PAYLOAD_KEYS, where,
               required=("instance", "node", "mass"))
    return Payload(_instance(t, where, instances), get_int(t, "node", where),
                   get_float(t, "mass", where, positive=True, maximum=MAX_MASS),
                   get_vector(t, "offset", where, default=(0.0, 0.0, 0.0)),  # type: ignore
                   _inertia(t, where), get_str(t, "name", where, default=""),
                   get_bool(t, "in_modes", where, default=True))


def parse_dof_address(text: str, where: str = "", *, need_dof: bool = True,
                      instances: set[str] | None = None) -> DofAddress:
    """Parse ``INSTANCE:NODE:DOF`` (or ``INSTANCE:NODE`` when ``need_dof`` is False).

    Examples
    --------
    >>> str(parse_dof_address("panel_left:70:uz"))
    'panel_left:70:uz'
    >>> parse_dof_address("panel_left:70.0:uz", "responses")
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: responses: 'panel_left:70.0:uz': the node must be an integer \
node id, got '70.0'
    """
    parts = text.split(":") if isinstance(text, str) else []
    ok = len(parts) == 3 or (not need_dof and len(parts) == 2)
    if not ok:
        form = "INSTANCE:NODE:DOF" if need_dof else "INSTANCE:NODE[:DOF]"
        raise InputError(f"{text!r} is not of the form {form}", key=where or None)
    if not NODE_PATTERN.fullmatch(parts[1]):     # not '²' (isdigit), not '--5'
        raise InputError(f"{text!r}: the node must be an integer node id, got {parts[1]!r}",
                         key=where or None)
    dof = parts[2] if len(parts) == 3 else None
    if dof is not None and dof not in DOF_NAMES:
        raise InputError(f"{text!r}: unknown DOF {dof!r}; DOFs are {' '.join(DOF_NAMES)}",
                         key=where or None)
    if instances is not None and parts[0] not in instances:
        raise InputError(f"{text!r}: unknown instance {parts[0]!r}", key=where or None)
    return DofAddress(parts[0], int(parts[1]), dof)


def read_load(t: Mapping[str, Any], where: str, instances: set[str]) -> Load:
    """One ``[[load]]`` table: ``dof``, ``amplitude`` (default 1), ``phase`` (deg, default 0).

    Examples
    --------
    >>> str(read_load({"dof": "p:4:uz", "amplitude": 2.0}, "load[0]", {"p"}).dof)
    'p:4:uz'
    """
    check_keys(t, LOAD_KEYS, where, required=("dof",))
    return Load(parse_dof_address(get_str(t, "dof", where), join(where, "dof"),
                                  instances=instances),
                get_float(t, "amplitude", where, default=1.0, maximum=MAX_AMPLITUDE),
                get_float(t, "phase", where, default=0.0, maximum=MAX_ANGLE_DEG))


def read_output(t: Mapping[str, Any], where: str, instances: set[str]) -> Output:
    """One ``[[output]]`` table: ``dof`` and ``quantity`` (displacement, velocity, acceleration).

    Examples
    --------
    >>> read_output({"dof": "p:4:rx", "quantity": "velocity"}, "output[0]", {"p"}).quantity
    'velocity'
    """
    check_keys(t, OUTPUT_KEYS, where, required=("dof",))
    return Output(parse_dof_address(get_str(t, "dof", where), join(where, "dof"),
                                    instances=instances),
                  get_str(t, "quantity", where, default="displacement", choices=QUANTITIES))
