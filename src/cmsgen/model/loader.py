"""Reading a structure file (TOML, see CONTRACT.md) into a ``Structure``.

Every fault raises :class:`~cmsgen.errors.InputError` naming the file, the key and what is
wrong. Node ids are checked later, against the built FE models
(:func:`cmsgen.model.references.check_nodes`).
"""

from __future__ import annotations

import re
import tomllib
import warnings
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from cmsgen.errors import InputError, InputWarning, file_prefix
from cmsgen.fe.model import DOF_NAMES
from cmsgen.memory import check_memory, dense_bytes
from cmsgen.model.attachments import NAME_PATTERN, read_attachments
from cmsgen.model.items import (
    QUANTITIES,
    parse_dof_address,
    read_load,
    read_output,
    read_payload,
)
from cmsgen.model.structure import (
    MODE_SETS,
    ComponentDef,
    Damper,
    Damping,
    ModeSpec,
    Structure,
)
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

__all__ = ["QUANTITIES", "load_structure", "parse_dof_address", "parse_structure"]

TOP_KEYS = ("name", "description", "root", "component", "material", "section", "boundary",
            "attach", "payload", "load", "output")
#: Keys of a ``[component.NAME]`` table.
COMPONENT_KEYS = ("fe", "continuous", "modes", "damping", "description")
#: Keys of a component's ``modes`` table.
MODES_KEYS = ("set", "normal", "imaginary")
#: Keys of a component's ``damping`` table.
DAMPING_KEYS = ("structural", "dampers")
#: Keys of one entry of ``damping.dampers``.
DAMPER_KEYS = ("node_a", "node_b", "dof", "c")
#: Keys of the ``[boundary]`` table.
BOUNDARY_KEYS = ("clamped",)
_IDENT = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*\Z")
#: A structure name that can prefix CasADi function names (``<name>_mass_matrix``): a letter
#: first, then letters, digits and single underscores, no ``_`` at the end (CasADi's
#: ``Function::check_name`` refuses ``__`` and a leading ``_``).
_PREFIX = re.compile(r"^[A-Za-z][A-Za-z0-9]*(?:_[A-Za-z0-9]+)*\Z")

#: ``modes.set`` choices: the mode sets of Table II-3 and ``given`` (a component supplied
#: already reduced, its own basis); the keys of a ``modes`` table.
MODE_SET_CHOICES = (*MODE_SETS, "given")
MODES_KEYS = ("set", "normal", "imaginary")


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
    text = _read_text(path)
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"invalid TOML: {exc}", file=path) from None
    except RecursionError:
        raise InputError("invalid TOML: tables or arrays nested too deeply", file=path) from None
    try:
        return parse_structure(data, path.parent, path)
    except InputError as exc:
        raise exc.at(file=path) from None


#: Largest structure file read (bytes): far above any real one, far below a memory problem.
MAX_FILE_BYTES = 64 * 2**20


def _read_text(path: Path) -> str:
    """The UTF-8 text of a structure file (a leading byte-order mark dropped, as for node
    CSVs), every fault an :class:`InputError`."""
    if path.is_dir():
        raise InputError("is a folder, not a structure file", file=path)
    if path.exists() and not path.is_file():
        raise InputError("is not a regular file (a device or a pipe?)", file=path)
    try:
        size = path.stat().st_size
        if size > MAX_FILE_BYTES:
            raise InputError(f"{size} bytes: too big for a structure file (limit "
                             f"{MAX_FILE_BYTES} bytes; matrices belong in their own files)",
                             file=path)
        raw = path.read_bytes()
    except FileNotFoundError:
        raise InputError("file not found", file=path) from None
    except OSError as exc:
        raise InputError(f"cannot read: {exc.strerror}", file=path) from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw[:exc.start].count(b"\n") + 1
        raise InputError(f"line {line}: not UTF-8 text (byte {exc.start}); a structure file "
                         "is TOML, UTF-8 encoded", file=path) from None
    text = text.removeprefix("\ufeff")   # a byte-order mark (some Windows editors write one)
    if "\0" in text:
        line = text[:text.index("\0")].count("\n") + 1
        raise InputError(f"line {line}: a NUL byte; a structure file is TOML text", file=path)
    return text


def parse_structure(data: Mapping[str, Any], base_dir: Path,
                    path: Path | None = None) -> Structure:
    """Validate a parsed structure table (see :func:`load_structure`).

    Examples
    --------
    >>> import tomllib
    >>> s = parse_structure(tomllib.loads('''
    ... name = "demo"
    ... root = "hub"
    ... [component.hub]
    ... fe = { generator = "beam" }
    ... [component.bar]
    ... fe = { generator = "beam" }
    ... modes = { set = "constraint", normal = "all" }
    ... [boundary]
    ... clamped = [1]
    ... [[attach]]
    ... name = "arm"
    ... component = "bar"
    ... parent = "hub"
    ... parent_node = 3
    ... node = 1
    ... free_axes = ["z"]
    ... '''), Path("."))
    >>> s.instances, s.clamped, s.attachment("arm").free_axes, s.component_of("arm").modes
    (('hub', 'arm'), (1,), ('z',), ModeSpec(set='constraint', normal=None, imaginary=None))
    >>> parse_structure({"name": "my model", "root": "hub", "component": {}}, Path("."))
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: name: 'my model' is not a valid C identifier (it prefixes \
generated symbols)
    """
    check_keys(data, TOP_KEYS, "", required=("name", "root", "component"))
    name = get_str(data, "name", "")
    if not _IDENT.match(name):
        raise InputError(f"{name!r} is not a valid C identifier (it prefixes generated symbols)",
                         key="name")
    if not _PREFIX.match(name):
        raise InputError(f"{name!r} cannot prefix the generated functions ({name}_mass_matrix, "
                         "…): start with a letter, use single underscores, and do not end in _",
                         key="name")
    get_str(data, "description", "", default="")
    comps_raw = get_table(data, "component", "")
    if not comps_raw:
        raise InputError("at least one component is needed", key="component")
    components = {n: _component(n, t, base_dir) for n, t in comps_raw.items()}
    root = get_str(data, "root", "", choices=sorted(components))
    materials = _named_tables(data, "material")
    sections = _named_tables(data, "section")
    attachments = read_attachments(data.get("attach", []), components, root)
    instances = {root, *(a.name for a in attachments)}
    clamped = _boundary(data)
    payloads = tuple(read_payload(t, join("payload", i), instances)
                     for i, t in enumerate(_array(data, "payload")))
    loads = tuple(read_load(t, join("load", i), instances)
                  for i, t in enumerate(_array(data, "load")))
    outputs = tuple(read_output(t, join("output", i), instances)
                    for i, t in enumerate(_array(data, "output")))
    used = {root, *(a.component for a in attachments)}
    for n in sorted(set(components) - used):
        warnings.warn(f"{file_prefix(path)}"
                      f"component.{n}: no instance uses it (neither root nor any "
                      "[[attach]] names it): ignored, and checked only by cmsgen check",
                      InputWarning, stacklevel=2)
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
    if not NAME_PATTERN.match(name):
        raise InputError(f"{name!r}: a component name uses letters, digits, _ and -, a letter "
                         "or _ first (it names the root instance and --set COMPONENT=SET)",
                         key=where)
    if not isinstance(table, Mapping):
        raise InputError("expected a table", key=where)
    check_keys(table, COMPONENT_KEYS, where)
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


def _int_list(value: Any, key: str) -> tuple[int, ...]:
    if not isinstance(value, list) or not all(
            isinstance(v, int) and not isinstance(v, bool) for v in value):
        raise InputError("expected a list of node ids", key=key)
    if len(set(value)) != len(value):
        raise InputError("a node is listed twice", key=key)
    return tuple(value)


def _boundary(data: Mapping[str, Any]) -> tuple[int, ...]:
    t = get_table(data, "boundary", "", default={})
    check_keys(t, BOUNDARY_KEYS, "boundary")
    return _int_list(t.get("clamped", []), "boundary.clamped")


