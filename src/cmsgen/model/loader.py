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
from cmsgen.model.attachments import read_attachments
from cmsgen.model.component_table import read_component
from cmsgen.model.items import (
    QUANTITIES,
    parse_dof_address,
    read_load,
    read_output,
    read_payload,
)
from cmsgen.model.structure import Structure
from cmsgen.spec import (
    check_keys,
    get_str,
    get_table,
    join,
)

__all__ = ["QUANTITIES", "load_structure", "parse_dof_address", "parse_structure"]

#: Longest structure name: it names the generated files, whose temporaries add some 40.
MAX_NAME = 100
TOP_KEYS = ("name", "description", "root", "component", "material", "section", "boundary",
            "attach", "payload", "load", "output")
#: Keys of the ``[boundary]`` table.
BOUNDARY_KEYS = ("clamped",)
_IDENT = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*\Z")
#: A structure name that can prefix CasADi function names (``<name>_mass_matrix``): a letter
#: first, then letters, digits and single underscores, no ``_`` at the end (CasADi's
#: ``Function::check_name`` refuses ``__`` and a leading ``_``).
_PREFIX = re.compile(r"^[A-Za-z][A-Za-z0-9]*(?:_[A-Za-z0-9]+)*\Z")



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
    try:
        is_dir, exists, is_file = path.is_dir(), path.exists(), path.is_file()
    except OSError as exc:          # e.g. a name too long for the file system
        text = str(path)
        shown = text if len(text) <= 60 else f"{text[:28]}…{text[-28:]}"
        raise InputError(f"cannot read: {exc.strerror or exc}", file=shown) from None
    if is_dir:
        raise InputError("is a folder, not a structure file", file=path)
    if exists and not is_file:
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
    if len(name) > MAX_NAME:
        raise InputError(f"{name[:12]}…: {len(name)} characters, above {MAX_NAME}: the name "
                         f"names the generated files ({name[:4]}…_linear_ss.npz, lib….so, …), "
                         "whose names must fit the file system's", key="name")
    if not _PREFIX.match(name):
        raise InputError(f"{name!r} cannot prefix the generated functions ({name}_mass_matrix, "
                         "…): start with a letter, use single underscores, and do not end in _",
                         key="name")
    get_str(data, "description", "", default="")
    comps_raw = get_table(data, "component", "")
    if not comps_raw:
        raise InputError("at least one component is needed", key="component")
    components = {n: read_component(n, t, base_dir) for n, t in comps_raw.items()}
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


