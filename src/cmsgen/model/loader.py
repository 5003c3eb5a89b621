"""Reading a structure file (TOML, see CONTRACT.md) into a ``Structure``.

Every fault raises :class:`~cmsgen.errors.InputError` naming the file, the key and what is
wrong. Node ids are checked later, against the built FE models
(:func:`cmsgen.model.components.check_nodes`).
"""

from __future__ import annotations

import re
import tomllib
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from cmsgen.errors import InputError
from cmsgen.fe.model import DOF_NAMES
from cmsgen.geometry.rotations import SEQUENCES
from cmsgen.model.structure import (
    AXES,
    MODE_SETS,
    Attachment,
    AxisKind,
    ComponentDef,
    Damper,
    Damping,
    DofAddress,
    Load,
    ModeSpec,
    Orientation,
    Output,
    Payload,
    Structure,
)
from cmsgen.spec import (
    check_keys,
    get_float,
    get_int,
    get_str,
    get_table,
    get_vector,
    join,
)

__all__ = ["load_structure", "parse_dof_address", "parse_structure"]

TOP_KEYS = ("name", "description", "root", "component", "material", "section", "boundary",
            "attach", "payload", "load", "output")
QUANTITIES = ("displacement", "velocity", "acceleration")
_IDENT = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
_INSTANCE = re.compile(r"^[A-Za-z_][A-Za-z0-9_\-]*$")


def load_structure(path: str | Path) -> Structure:
    """Read and validate a structure file.

    Parameters
    ----------
    path : str or Path
        The TOML file; FE paths inside it are relative to its folder.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> d = pathlib.Path(tempfile.mkdtemp())
    >>> _ = (d / "s.toml").write_text('name = "s"\\nroot = "b"\\n[component.b]\\n'
    ...     'fe = { generator = "beam" }\\nmodes = { set = "fixed", normal = 4 }\\n')
    >>> load_structure(d / "s.toml").instances
    ('b',)
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputError("file not found", file=path) from None
    except OSError as exc:
        raise InputError(f"cannot read: {exc.strerror}", file=path) from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"invalid TOML: {exc}", file=path) from None
    try:
        return parse_structure(data, path.parent, path)
    except InputError as exc:
        raise exc.at(file=path) from None


def parse_structure(data: Mapping[str, Any], base_dir: Path,
                    path: Path | None = None) -> Structure:
    """Validate a parsed structure table (see :func:`load_structure`)."""
    check_keys(data, TOP_KEYS, "", required=("name", "root", "component"))
    name = get_str(data, "name", "")
    if not _IDENT.match(name):
        raise InputError(f"{name!r} is not a valid C identifier (it prefixes generated symbols)",
                         key="name")
    get_str(data, "description", "", default="")
    comps_raw = get_table(data, "component", "")
    if not comps_raw:
        raise InputError("at least one component is needed", key="component")
    components = {n: _component(n, t, base_dir) for n, t in comps_raw.items()}
    root = get_str(data, "root", "", choices=sorted(components))
    materials = _named_tables(data, "material")
    sections = _named_tables(data, "section")
    attachments = _attachments(data.get("attach", []), components, root)
    instances = {root, *(a.name for a in attachments)}
    clamped = _boundary(data)
    payloads = tuple(_payload(t, join("payload", i), instances)
                     for i, t in enumerate(_array(data, "payload")))
    loads = tuple(_load(t, join("load", i), instances) for i, t in enumerate(_array(data, "load")))
    outputs = tuple(_output(t, join("output", i), instances)
                    for i, t in enumerate(_array(data, "output")))
    return Structure(name, root, components, attachments, clamped, payloads, loads, outputs,
                     path, materials, sections)


def _array(data: Mapping[str, Any], key: str) -> list[Mapping[str, Any]]:
    value = data.get(key, [])
    if not isinstance(value, list) or not all(isinstance(v, Mapping) for v in value):
        raise InputError(f"expected an array of tables ([[{key}]])", key=key)
    return value


def _named_tables(data: Mapping[str, Any], key: str) -> dict[str, Mapping[str, Any]]:
    tables = get_table(data, key, "", default={})
    for n, t in tables.items():
        if not isinstance(t, Mapping):
            raise InputError("expected a table", key=join(key, n))
    return dict(tables)


def _component(name: str, table: Mapping[str, Any], base_dir: Path) -> ComponentDef:
    where = join("component", name)
    if not isinstance(table, Mapping):
        raise InputError("expected a table", key=where)
    check_keys(table, ("fe", "modes", "damping", "description"), where, required=("fe",))
    fe = get_table(table, "fe", where)
    if "generator" not in fe and "format" not in fe and "stiffness" not in fe:
        raise InputError("needs either generator = ... or stiffness/mass/nodes files",
                         key=join(where, "fe"))
    modes_t = get_table(table, "modes", where, default={})
    mw = join(where, "modes")
    check_keys(modes_t, ("set", "normal", "imaginary"), mw)
    mset = get_str(modes_t, "set", mw, default="fixed", choices=MODE_SETS)
    normal_raw = modes_t.get("normal", 12)
    if normal_raw == "all":
        normal: int | None = None
    else:
        if isinstance(normal_raw, str):
            raise InputError(f'expected a number or "all", got {normal_raw!r}',
                             key=join(mw, "normal"))
        normal = get_int(modes_t, "normal", mw, default=12, minimum=0)
    imaginary = modes_t.get("imaginary")
    if imaginary is not None:
        if not isinstance(imaginary, list) or not all(
                isinstance(v, int) and not isinstance(v, bool) for v in imaginary):
            raise InputError("expected a list of node ids", key=join(mw, "imaginary"))
        imaginary = tuple(imaginary)
    return ComponentDef(name, fe, ModeSpec(mset, normal, imaginary),
                        _damping(get_table(table, "damping", where, default={}),
                                 join(where, "damping")), base_dir)


def _damping(table: Mapping[str, Any], where: str) -> Damping:
    check_keys(table, ("structural", "dampers"), where)
    g = get_float(table, "structural", where, default=0.0, nonnegative=True)
    dampers = []
    raw = table.get("dampers", [])
    if not isinstance(raw, list):
        raise InputError("expected a list of tables", key=join(where, "dampers"))
    for i, t in enumerate(raw):
        w = join(join(where, "dampers"), i)
        check_keys(t, ("node_a", "node_b", "dof", "c"), w, required=("node_a", "dof", "c"))
        dampers.append(Damper(get_int(t, "node_a", w), get_int(t, "node_b", w, default=None),
                              get_str(t, "dof", w, choices=DOF_NAMES),
                              get_float(t, "c", w, positive=True)))
    return Damping(g, tuple(dampers))


def _axes_list(table: Mapping[str, Any], key: str, where: str) -> tuple[str, ...]:
    value = table.get(key, [])
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
        raise InputError('expected a list such as ["x", "z"]', key=join(where, key))
    for v in value:
        if v not in AXES:
            raise InputError(f"unknown axis {v!r}; axes are x, y, z", key=join(where, key))
    if len(set(value)) != len(value):
        raise InputError("an axis is listed twice", key=join(where, key))
    return tuple(value)


def _orientation(table: Mapping[str, Any], where: str) -> Orientation:
    t = get_table(table, "orientation", where, default={})
    w = join(where, "orientation")
    check_keys(t, ("sequence", "angles"), w)
    seq = get_str(t, "sequence", w, default="zyx", choices=SEQUENCES)
    angles = get_vector(t, "angles", w, default=(0.0, 0.0, 0.0))
    return Orientation(seq, angles)


def _attachments(raw: Any, components: Mapping[str, ComponentDef],
                 root: str) -> tuple[Attachment, ...]:
    if not isinstance(raw, list) or not all(isinstance(v, Mapping) for v in raw):
        raise InputError("expected an array of tables ([[attach]])", key="attach")
    atts: list[Attachment] = []
    names = {root: "root"}
    for i, t in enumerate(raw):
        w = join("attach", i)
        check_keys(t, ("name", "component", "parent", "parent_node", "node", "orientation",
                       "free_axes", "driven_axes"), w,
                   required=("name", "component", "parent", "parent_node", "node"))
        name = get_str(t, "name", w)
        if not _INSTANCE.match(name):
            raise InputError(f"{name!r}: use letters, digits, _ and -", key=join(w, "name"))
        if name in names:
            raise InputError(f"duplicate instance name {name!r} (also {names[name]})",
                             key=join(w, "name"))
        names[name] = w
        free = _axes_list(t, "free_axes", w)
        driven = _axes_list(t, "driven_axes", w)
        both = set(free) & set(driven)
        if both:
            raise InputError(f"axis {sorted(both)[0]!r} cannot be both free and driven",
                             key=join(w, "driven_axes"))
        kinds = tuple(AxisKind.FREE if a in free else AxisKind.DRIVEN if a in driven
                      else AxisKind.LOCKED for a in AXES)
        atts.append(Attachment(
            name, get_str(t, "component", w, choices=sorted(components)),
            get_str(t, "parent", w), get_int(t, "parent_node", w), get_int(t, "node", w),
            _orientation(t, w), kinds))  # type: ignore[arg-type]
    return _tree_order(atts, root)


def _tree_order(atts: list[Attachment], root: str) -> tuple[Attachment, ...]:
    """Order attachments parent first; refuse unknown parents and cycles."""
    by_name = {a.name: (i, a) for i, a in enumerate(atts)}
    for i, a in enumerate(atts):
        if a.parent != root and a.parent not in by_name:
            raise InputError(f"unknown parent {a.parent!r} (the root is {root!r})",
                             key=join(join("attach", i), "parent"))
    for i, a in enumerate(atts):
        seen, p = [a.name], a.parent
        while p != root:
            if p in seen:
                cycle = " -> ".join([*seen[seen.index(p):], p])
                raise InputError(f"attachment cycle {cycle}", key=join(join("attach", i),
                                                                         "parent"))
            seen.append(p)
            p = by_name[p][1].parent
    order: list[Attachment] = []
    placed = {root}
    while len(order) < len(atts):
        for a in atts:
            if a.name not in placed and a.parent in placed:
                order.append(a)
                placed.add(a.name)
    return tuple(order)


def _int_list(value: Any, key: str) -> tuple[int, ...]:
    if not isinstance(value, list) or not all(
            isinstance(v, int) and not isinstance(v, bool) for v in value):
        raise InputError("expected a list of node ids", key=key)
    if len(set(value)) != len(value):
        raise InputError("a node is listed twice", key=key)
    return tuple(value)


def _boundary(data: Mapping[str, Any]) -> tuple[int, ...]:
    t = get_table(data, "boundary", "", default={})
    check_keys(t, ("clamped",), "boundary")
    return _int_list(t.get("clamped", []), "boundary.clamped")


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
    if not np.allclose(arr, arr.T, rtol=1e-12, atol=0):
        raise InputError("the inertia tensor must be symmetric", key=key)
    ev = np.linalg.eigvalsh(arr)
    if ev[0] < -1e-12 * max(1.0, ev[-1]):
        raise InputError("the inertia tensor must be positive semi-definite", key=key)
    if ev.sum() > 0 and 2 * ev.max() > ev.sum() * (1 + 1e-9):
        raise InputError("principal moments violate the triangle inequality", key=key)
    return tuple(tuple(float(x) for x in row) for row in arr)  # type: ignore[return-value]


def _payload(t: Mapping[str, Any], where: str, instances: set[str]) -> Payload:
    check_keys(t, ("name", "instance", "node", "mass", "offset", "inertia"), where,
               required=("instance", "node", "mass"))
    return Payload(_instance(t, where, instances), get_int(t, "node", where),
                   get_float(t, "mass", where, positive=True),
                   get_vector(t, "offset", where, default=(0.0, 0.0, 0.0)),  # type: ignore
                   _inertia(t, where), get_str(t, "name", where, default=""))


def parse_dof_address(text: str, where: str = "", *, need_dof: bool = True,
                      instances: set[str] | None = None) -> DofAddress:
    """Parse ``INSTANCE:NODE:DOF`` (or ``INSTANCE:NODE`` when ``need_dof`` is False).

    Examples
    --------
    >>> str(parse_dof_address("panel_left:70:uz"))
    'panel_left:70:uz'
    """
    parts = text.split(":") if isinstance(text, str) else []
    ok = len(parts) == 3 or (not need_dof and len(parts) == 2)
    if not ok or not parts[1].lstrip("-").isdigit():
        form = "INSTANCE:NODE:DOF" if need_dof else "INSTANCE:NODE[:DOF]"
        raise InputError(f"{text!r} is not of the form {form}", key=where or None)
    dof = parts[2] if len(parts) == 3 else None
    if dof is not None and dof not in DOF_NAMES:
        raise InputError(f"{text!r}: unknown DOF {dof!r}; DOFs are {' '.join(DOF_NAMES)}",
                         key=where or None)
    if instances is not None and parts[0] not in instances:
        raise InputError(f"{text!r}: unknown instance {parts[0]!r}", key=where or None)
    return DofAddress(parts[0], int(parts[1]), dof)


def _load(t: Mapping[str, Any], where: str, instances: set[str]) -> Load:
    check_keys(t, ("dof", "amplitude", "phase"), where, required=("dof",))
    return Load(parse_dof_address(get_str(t, "dof", where), join(where, "dof"),
                                  instances=instances),
                get_float(t, "amplitude", where, default=1.0),
                get_float(t, "phase", where, default=0.0))


def _output(t: Mapping[str, Any], where: str, instances: set[str]) -> Output:
    check_keys(t, ("dof", "quantity"), where, required=("dof",))
    return Output(parse_dof_address(get_str(t, "dof", where), join(where, "dof"),
                                    instances=instances),
                  get_str(t, "quantity", where, default="displacement", choices=QUANTITIES))
