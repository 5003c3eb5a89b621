"""Reading values out of parsed TOML tables with precise error messages.

Every reader takes ``where``, the dotted key path of the table being read
(``"component.panel.fe"``), and raises :class:`~cmsgen.errors.InputError` naming
``where.key`` and what is wrong. The structure loader adds the file name.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

from cmsgen.errors import InputError

__all__ = ["MAX_AMPLITUDE", "MAX_ANGLE_DEG", "MAX_DAMPING_RATIO", "MAX_FREQUENCY_HZ",
           "MAX_LENGTH", "MAX_MASS", "MAX_STRUCTURAL_DAMPING", "MAX_VISCOUS_DAMPING",
           "check_item_maximum", "check_keys", "check_maximum", "get_bool", "get_float",
           "get_int", "get_str", "get_table", "get_vector", "join"]


def join(where: str, key: str | int) -> str:
    """Dotted key path: ``join("a.b", "c") == "a.b.c"``, ``join("a", 2) == "a[2]"``.

    Examples
    --------
    >>> join("attach", 1), join("component.p", "fe")
    ('attach[1]', 'component.p.fe')
    """
    if isinstance(key, int):
        return f"{where}[{key}]"
    return f"{where}.{key}" if where else key


def check_keys(table: Mapping[str, Any], allowed: Iterable[str], where: str,
               required: Iterable[str] = ()) -> None:
    """Refuse unknown keys (with a suggestion) and missing required keys.

    Examples
    --------
    >>> check_keys({"lenght": 1}, ["length", "elements"], "component.b.fe")
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: component.b.fe.lenght: unknown key (did you mean 'length'?)
    """
    if not isinstance(table, Mapping):
        raise InputError(f"expected a table, got {type(table).__name__}", key=where or None)
    allowed = list(allowed)
    for key in table:
        if key not in allowed:
            close = difflib.get_close_matches(key, allowed, n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else (
                f" (allowed: {', '.join(sorted(allowed))})")
            raise InputError("unknown key" + hint, key=join(where, key))
    for key in required:
        if key not in table:
            raise InputError("required key is missing", key=join(where, key))


def _get(table: Mapping[str, Any], key: str, where: str, default: Any) -> Any:
    if key in table:
        return table[key]
    if default is _REQUIRED:
        raise InputError("required key is missing", key=join(where, key))
    return default


_REQUIRED = object()

#: Largest accepted length or coordinate (m): far beyond any structure, far from overflow.
MAX_LENGTH = 1e6
#: Largest accepted payload mass (kg).
MAX_MASS = 1e12
#: Largest accepted frequency (Hz: ``--fmin``, ``--fmax``, ``--rigid-cutoff``): far above any
#: structural mode, far from the overflow of ω² and of ω² M.
MAX_FREQUENCY_HZ = 1e9
#: Largest accepted angle or phase, either sign (degrees: ``--at``, ``--angles``, a force's
#: phase): some 2,800 turns, whose sine and cosine keep 1e-10 of their accuracy.
MAX_ANGLE_DEG = 1e6
#: Largest accepted force or moment amplitude, either sign (N, N m), or start value of a state.
MAX_AMPLITUDE = 1e12
#: Largest accepted modal damping ratio ζ (``--modal-damping``; ζ ≥ 1, overdamped, is legal).
MAX_DAMPING_RATIO = 100.0
#: Largest accepted structural damping factor g (``damping.structural``): ζ = g / 2 in the
#: state-space model, so g ≤ 2 MAX_DAMPING_RATIO bounds ζ as ``--modal-damping`` is bounded.
MAX_STRUCTURAL_DAMPING = 2.0 * MAX_DAMPING_RATIO
#: Largest accepted viscous damper coefficient (N s/m, N m s/rad: ``damping.dampers[*].c``):
#: a rigid link for any structure, far from the overflow of ω c and of M⁻¹ C.
MAX_VISCOUS_DAMPING = 1e15


def check_maximum(value: float, maximum: float, key: str | None, unit: str = "") -> float:
    """``value`` if |value| ≤ ``maximum`` (a plausible physical value whose products cannot
    overflow), else an :class:`InputError` on ``key``; ``unit`` follows the numbers.

    Examples
    --------
    >>> check_maximum(-90.0, MAX_ANGLE_DEG, "--at", " deg")
    -90.0
    >>> check_maximum(1e300, MAX_FREQUENCY_HZ, "--fmax", " Hz")
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: --fmax: 1e+300 Hz is above 1e+09 Hz: not a plausible value (and \
products of it overflow)
    """
    if abs(value) > maximum:
        bound = f"{maximum:g}{unit}" if value > 0 else f"-{maximum:g}{unit}"
        raise InputError(f"{value:g}{unit} is {'above' if value > 0 else 'below'} {bound}: not "
                         "a plausible value (and products of it overflow)", key=key)
    return value


def check_item_maximum(item: str, what: str, value: float, maximum: float, key: str | None,
                       unit: str = "") -> float:
    """``value`` of the command-line ``item`` if |value| ≤ ``maximum``, else an
    :class:`InputError` on ``key`` that quotes the item (:func:`check_maximum` for a lone value).

    Examples
    --------
    >>> check_item_maximum("arm:z=1e7", "angle", 1e7, MAX_ANGLE_DEG, "at", " deg")
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: at: 'arm:z=1e7': the angle 1e+07 deg is beyond ±1e+06 deg: not a \
plausible value
    """
    if abs(value) > maximum:
        raise InputError(f"{item!r}: the {what} {value:g}{unit} is beyond ±{maximum:g}{unit}: "
                         "not a plausible value", key=key)
    return value


def get_float(table: Mapping[str, Any], key: str, where: str, default: Any = _REQUIRED, *,
              positive: bool = False, nonnegative: bool = False,
              maximum: float | None = None) -> float:
    """A finite real number (``positive``: > 0, ``nonnegative``: ≥ 0, |value| ≤ ``maximum``).

    ``maximum`` bounds a physical value to a plausible range whose products cannot overflow
    (e.g. a length ≤ :data:`MAX_LENGTH`).

    Examples
    --------
    >>> get_float({"E": 7.2e10}, "E", "material", positive=True)
    72000000000.0
    >>> get_float({"E": -1}, "E", "material", positive=True)
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: material.E: must be positive, got -1
    """
    value = _get(table, key, where, default)
    if value is default and default is not _REQUIRED:
        return value
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise InputError(f"expected a number, got {value!r}", key=join(where, key))
    if not math.isfinite(value):
        raise InputError(f"must be finite, got {value!r}", key=join(where, key))
    if positive and value <= 0:
        raise InputError(f"must be positive, got {value!r}", key=join(where, key))
    if nonnegative and value < 0:
        raise InputError(f"must not be negative, got {value!r}", key=join(where, key))
    if maximum is not None:
        check_maximum(value, maximum, join(where, key))
    return float(value)


def get_int(table: Mapping[str, Any], key: str, where: str, default: Any = _REQUIRED, *,
            minimum: int | None = None) -> int:
    """An integer (≥ ``minimum`` if given).

    Examples
    --------
    >>> get_int({"elements": 0}, "elements", "fe", minimum=1)
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: fe.elements: must be at least 1, got 0
    """
    value = _get(table, key, where, default)
    if value is default and default is not _REQUIRED:
        return value
    if isinstance(value, bool) or not isinstance(value, int):
        raise InputError(f"expected an integer, got {value!r}", key=join(where, key))
    if minimum is not None and value < minimum:
        raise InputError(f"must be at least {minimum}, got {value}", key=join(where, key))
    return int(value)


def get_str(table: Mapping[str, Any], key: str, where: str, default: Any = _REQUIRED, *,
            choices: Sequence[str] | None = None) -> str:
    """A string (one of ``choices`` if given).

    Examples
    --------
    >>> get_str({"set": "fixd"}, "set", "modes", choices=["fixed", "free"])
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: modes.set: 'fixd' is not one of fixed, free (did you mean 'fixed'?)
    """
    value = _get(table, key, where, default)
    if value is default and default is not _REQUIRED:
        return value
    if not isinstance(value, str):
        raise InputError(f"expected a string, got {value!r}", key=join(where, key))
    if choices is not None and value not in choices:
        close = difflib.get_close_matches(value, list(choices), n=1)
        hint = f" (did you mean {close[0]!r}?)" if close else ""
        raise InputError(f"{value!r} is not one of {', '.join(choices)}{hint}",
                         key=join(where, key))
    return value


def get_bool(table: Mapping[str, Any], key: str, where: str, default: Any = _REQUIRED) -> bool:
    """A boolean.

    Examples
    --------
    >>> get_bool({"x": True}, "x", "t")
    True
    """
    value = _get(table, key, where, default)
    if not isinstance(value, bool):
        raise InputError(f"expected true or false, got {value!r}", key=join(where, key))
    return value


def get_vector(table: Mapping[str, Any], key: str, where: str, default: Any = _REQUIRED,
               length: int = 3, maximum: float | None = MAX_LENGTH) -> tuple[float, ...]:
    """A list of ``length`` finite numbers, each of magnitude ≤ ``maximum``.

    Examples
    --------
    >>> get_vector({"offset": [0, 0, 1]}, "offset", "payload[0]")
    (0.0, 0.0, 1.0)
    """
    value = _get(table, key, where, default)
    if value is default and default is not _REQUIRED:
        return value
    ok = isinstance(value, list | tuple) and len(value) == length and all(
        isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v)
        for v in value)
    if not ok:
        raise InputError(f"expected a list of {length} finite numbers, got {value!r}",
                         key=join(where, key))
    if maximum is not None and max(abs(v) for v in value) > maximum:
        raise InputError(f"{max(abs(v) for v in value):g} is above {maximum:g}: not a "
                         "plausible value (and products of it overflow)", key=join(where, key))
    return tuple(float(v) for v in value)


def get_table(table: Mapping[str, Any], key: str, where: str,
              default: Any = _REQUIRED) -> Mapping[str, Any]:
    """A sub-table (TOML inline or standard table).

    Examples
    --------
    >>> get_table({"fe": {"generator": "beam"}}, "fe", "component.b")
    {'generator': 'beam'}
    """
    value = _get(table, key, where, default)
    if value is default and default is not _REQUIRED:
        return value
    if not isinstance(value, Mapping):
        raise InputError(f"expected a table, got {value!r}", key=join(where, key))
    return value


def named_table(value: Any, where: str, library: Mapping[str, Mapping[str, Any]] | None,
                kind: str) -> tuple[Mapping[str, Any], str]:
    """Resolve an inline table or the name of a top-level ``[kind.NAME]`` table.

    Returns the table and the key path its own keys are reported under (``where`` for an
    inline table, ``kind.NAME`` for a named one).

    Examples
    --------
    >>> named_table("al", "fe.material", {"al": {"E": 1.0}}, "material")
    ({'E': 1.0}, 'material.al')
    >>> named_table("steel", "fe.material", {}, "material")
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: fe.material: unknown material 'steel' (materials: none defined)
    """
    if isinstance(value, str):
        known = {} if library is None else library
        if value not in known:
            names = ", ".join(sorted(known)) or "none defined"
            raise InputError(f"unknown {kind} {value!r} ({kind}s: {names})", key=where)
        return known[value], join(kind, value)
    if isinstance(value, Mapping):
        return value, where
    raise InputError(f"expected a {kind} name or table, got {value!r}", key=where)
