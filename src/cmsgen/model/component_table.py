"""Reading one ``[component.NAME]`` table of a structure file into a ``ComponentDef``.

Its FE source (``fe = {...}``: a generator or imported matrices; or ``continuous = {...}``,
a uniform beam of admissible functions with the equivalent ``beam`` generator as its FE
yardstick), its mode set request (``modes``: set, normal, imaginary) and its damping
(``damping``: structural factor g, viscous dampers). Every fault raises
:class:`~cmsgen.errors.InputError` naming the key and what is wrong.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from cmsgen.errors import InputError
from cmsgen.fe.model import DOF_NAMES
from cmsgen.memory import check_memory, dense_bytes
from cmsgen.model.attachments import NAME_PATTERN
from cmsgen.model.component_def import MODE_SETS, ComponentDef, Damper, Damping, ModeSpec
from cmsgen.spec import (
    MAX_DAMPING_RATIO,
    MAX_LENGTH,
    MAX_STRUCTURAL_DAMPING,
    MAX_VISCOUS_DAMPING,
    check_keys,
    get_float,
    get_int,
    get_str,
    get_table,
    join,
)

__all__ = [
    "COMPONENT_KEYS",
    "CONTINUOUS_KEYS",
    "DAMPER_KEYS",
    "DAMPING_KEYS",
    "MODES_KEYS",
    "MODE_SET_CHOICES",
    "read_component",
]

#: Keys of a ``[component.NAME]`` table.
COMPONENT_KEYS = ("fe", "continuous", "modes", "damping", "description")
#: ``modes.set`` choices: the mode sets of Table II-3 and ``given`` (a component supplied
#: already reduced, its own basis).
MODE_SET_CHOICES = (*MODE_SETS, "given")
#: Keys of a component's ``modes`` table.
MODES_KEYS = ("set", "normal", "imaginary")
#: Keys of a component's ``damping`` table.
DAMPING_KEYS = ("structural", "dampers")
#: Keys of one entry of ``damping.dampers``.
DAMPER_KEYS = ("node_a", "node_b", "dof", "c")


def read_component(name: str, table: Mapping[str, Any], base_dir: Path) -> ComponentDef:
    """The component definition of ``[component.NAME]`` (module docstring); ``base_dir``:
    the folder its files are read from.

    Examples
    --------
    >>> c = read_component("arm", {"fe": {"generator": "beam"}, "modes": {"set": "free",
    ...                                                                  "normal": 4}}, Path("."))
    >>> c.modes.set, c.modes.normal, c.damping.structural
    ('free', 4, 0.0)
    >>> read_component("arm", {"fe": {"generator": "beam"}, "modes": {"normal": -1}}, Path("."))
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: component.arm.modes.normal: ...
    """
    where = join("component", name)
    if not NAME_PATTERN.match(name):
        raise InputError(f"{name!r}: a component name uses letters, digits, _ and -, a letter "
                         "or _ first (it names the root instance and --set COMPONENT=SET)",
                         key=where)
    if not isinstance(table, Mapping):
        raise InputError("expected a table", key=where)
    check_keys(table, COMPONENT_KEYS, where)
    get_str(table, "description", where, default="")
    if ("fe" in table) == ("continuous" in table):
        raise InputError("needs exactly one of fe = {...} (finite elements) or "
                         "continuous = {...} (a continuous beam)", key=where)
    continuous = None
    if "continuous" in table:
        continuous = get_table(table, "continuous", where)
        fe = _continuous_fe(continuous, join(where, "continuous"))
    else:
        fe = get_table(table, "fe", where)
    if "generator" not in fe and "format" not in fe and "stiffness" not in fe:
        raise InputError("needs either generator = ... or stiffness/mass/nodes files",
                         key=join(where, "fe"))
    modes_t = get_table(table, "modes", where, default={})
    mw = join(where, "modes")
    check_keys(modes_t, MODES_KEYS, mw)
    mset = get_str(modes_t, "set", mw, default="fixed", choices=MODE_SET_CHOICES)
    if mset == "given" and ("normal" in modes_t or "imaginary" in modes_t):
        raise InputError("a given (already reduced) component keeps its modal coordinates: "
                         "normal and imaginary do not apply", key=mw)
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
        if len(set(imaginary)) != len(imaginary):
            raise InputError("a node is listed twice", key=join(mw, "imaginary"))
        if mset != "constraint":
            raise InputError(f"imaginary constraints (eq. II-12) belong to the constraint set, "
                             f"not to modes.set = {mset!r}", key=join(mw, "imaginary"))
        imaginary = tuple(imaginary)
    return ComponentDef(name, fe, ModeSpec(mset, normal, imaginary),
                        _damping(get_table(table, "damping", where, default={}),
                                 join(where, "damping")), base_dir, continuous)


#: Keys of a ``continuous`` component table (a uniform beam along its x axis, nodes 1 … n+1).
CONTINUOUS_KEYS = ("type", "length", "material", "section", "theory", "functions", "points",
                   "fe_elements")


def _continuous_fe(table: Mapping[str, Any], where: str) -> dict[str, Any]:
    """The ``beam`` generator table equivalent to a continuous beam component: the same
    theory (Euler–Bernoulli: shear-rigid, no rotary inertia of bending), so the FE yardstick
    differs from the admissible functions by discretisation only."""
    check_keys(table, CONTINUOUS_KEYS, where, required=("type", "length", "material",
                                                         "section"))
    get_str(table, "type", where, choices=("beam",))
    theory = get_str(table, "theory", where, default="euler-bernoulli",
                     choices=("euler-bernoulli", "timoshenko"))
    n_f = get_int(table, "functions", where, default=6, minimum=1)
    n_p = get_int(table, "points", where, default=20, minimum=1)
    # the admissible functions at the quadrature points and their dense mass/stiffness
    check_memory(dense_bytes(6 * n_f, 6 * n_f + n_p), f"{n_f} admissible functions at {n_p} "
                 "points", key=join(where, "functions"))
    if n_p < n_f:           # as the Ritz discretisation requires (checked at load, by check)
        raise InputError(f"must be >= functions = {n_f}, got {n_p}", key=join(where, "points"))
    return {"generator": "beam", "length": get_float(table, "length", where, positive=True,
                                                     maximum=MAX_LENGTH),
            "elements": get_int(table, "fe_elements", where, default=40, minimum=1),
            "material": table["material"], "section": table["section"], "theory": theory}


def _damping(table: Mapping[str, Any], where: str) -> Damping:
    check_keys(table, DAMPING_KEYS, where)
    g = get_float(table, "structural", where, default=0.0, nonnegative=True)
    if g > MAX_STRUCTURAL_DAMPING:
        raise InputError(f"{g:g} is above {MAX_STRUCTURAL_DAMPING:g}: the state-space model "
                         f"damps each mode by ζ = g/2, which may not exceed the modal damping "
                         f"ratio bound {MAX_DAMPING_RATIO:g}", key=join(where, "structural"))
    dampers = []
    raw = table.get("dampers", [])
    if not isinstance(raw, list):
        raise InputError("expected a list of tables", key=join(where, "dampers"))
    for i, t in enumerate(raw):
        w = join(join(where, "dampers"), i)
        check_keys(t, DAMPER_KEYS, w, required=("node_a", "dof", "c"))
        if t.get("node_b") is not None and t.get("node_b") == t.get("node_a"):
            raise InputError("node_b is node_a: a damper between a node and itself does "
                             "nothing (omit node_b to ground it)", key=join(w, "node_b"))
        dampers.append(Damper(get_int(t, "node_a", w), get_int(t, "node_b", w, default=None),
                              get_str(t, "dof", w, choices=DOF_NAMES),
                              get_float(t, "c", w, positive=True,
                                        maximum=MAX_VISCOUS_DAMPING)))
    return Damping(g, tuple(dampers))
