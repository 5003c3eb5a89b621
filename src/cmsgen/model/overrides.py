"""Mode-set overrides: a structure with other component mode sets, for one run.

``cmsgen eig FILE --set COMPONENT=SET[:NORMAL]`` (repeatable) replaces the ``modes`` table of
``[component.COMPONENT]`` (hence of every instance of it) by ``set = SET`` and, when given,
``normal = NORMAL`` (a count ≥ 0 or ``all``); without NORMAL the file's count stays, and so do
its imaginary-constraint nodes. The structure file is not touched: :func:`with_mode_sets`
returns a new frozen :class:`~cmsgen.model.structure.Structure`, so that the mode-set studies
of Tables VII-26…38 are one loop over ``--set`` values.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterable, Mapping

from cmsgen.errors import InputError
from cmsgen.model.component_def import MODE_SETS, ModeSpec
from cmsgen.model.structure import Structure

__all__ = ["OPTION", "mode_request_error", "no_coordinates_error", "parse_set_options",
           "with_mode_sets"]

#: The key of the messages (the parameter ``mode_sets`` of the API; ``--set`` on the
#: command line).
OPTION = "mode_sets"
_KEEP = object()


def _parse_value(component: str, value: str) -> tuple[str, object]:
    mset, sep, count = value.partition(":")
    if mset not in MODE_SETS:
        raise InputError(f"{component}={value}: unknown mode set {mset!r}; sets: "
                         f"{', '.join(MODE_SETS)}", key=OPTION)
    if not sep:
        return mset, _KEEP
    if count == "all":
        return mset, None
    if not (count.isascii() and count.isdigit()):
        raise InputError(f"{component}={value}: the normal-mode count must be an integer "
                         f"≥ 0 or 'all', got {count!r}", key=OPTION)
    return mset, int(count)


def parse_set_options(values: Iterable[str]) -> dict[str, str]:
    """``["COMPONENT=SET[:NORMAL]", …]`` → ``{COMPONENT: "SET[:NORMAL]"}``.

    A component named twice, or a value without ``=``, is an :class:`InputError` keyed
    ``mode_sets``.

    Examples
    --------
    >>> parse_set_options(["platform=constraint:18", "panel=fixed"])
    {'platform': 'constraint:18', 'panel': 'fixed'}
    >>> parse_set_options(["platform"])
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: mode_sets: 'platform' is not of the form COMPONENT=SET[:NORMAL]
    """
    out: dict[str, str] = {}
    for text in values:
        name, sep, value = text.partition("=")
        if not sep or not name or not value:
            raise InputError(f"{text!r} is not of the form COMPONENT=SET[:NORMAL]", key=OPTION)
        if name in out:
            raise InputError(f"component {name!r} is given twice", key=OPTION)
        out[name] = value
    return out


def with_mode_sets(structure: Structure, overrides: Mapping[str, str]) -> Structure:
    """``structure`` with the mode set of each named component replaced (module docstring).

    ``overrides`` maps a component name (the root instance's name is its component's) to
    ``"SET"`` or ``"SET:NORMAL"``. Unknown components (an attachment's instance name is
    refused with the component it is made of), unknown sets and bad counts are
    :class:`InputError` keyed ``mode_sets`` (``--set`` on the command line). No override:
    ``structure`` itself.

    Examples
    --------
    >>> from pathlib import Path
    >>> from cmsgen.model.loader import load_structure
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "platform_with_panels.toml")
    >>> t = with_mode_sets(s, {"platform": "redundant:24", "panel": "loaded"})
    >>> t.components["platform"].modes, t.components["panel"].modes.normal
    (ModeSpec(set='redundant', normal=24, imaginary=None), 12)
    >>> s.components["platform"].modes.set, with_mode_sets(s, {}) is s
    ('constraint', True)
    >>> with_mode_sets(s, {"panel_left": "free"})
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: mode_sets: 'panel_left' is an instance of component 'panel'; ...
    """
    if not overrides:
        return structure
    components = dict(structure.components)
    for name, value in overrides.items():
        if name not in components:
            names = ", ".join(sorted(components))
            if name in structure.instances:
                raise InputError(f"{name!r} is an instance of component "
                                 f"{structure.component_of(name).name!r}; mode-set overrides "
                                 f"name components (components: {names})", key=OPTION)
            raise InputError(f"no component named {name!r} (components: {names})",
                             key=OPTION)
        mset, normal = _parse_value(name, value)
        old = components[name]
        spec = ModeSpec(mset, old.modes.normal if normal is _KEEP else normal,  # type: ignore
                        old.modes.imaginary, override=value)
        components[name] = dataclasses.replace(old, modes=spec)
    return dataclasses.replace(structure, components=components)


def mode_request_error(structure: Structure, component: str, message: str, *,
                       count: bool = False) -> InputError:
    """An :class:`InputError` about ``component``'s mode-set request, located where the
    request was made: the override (key ``mode_sets``, ``--set`` on the command line; a count
    kept from the file is named) or the file's ``component.NAME.modes`` (``….normal`` when
    ``count``: the normal-mode count is at fault).

    Examples
    --------
    >>> from pathlib import Path
    >>> from cmsgen.model.loader import load_structure
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "platform_with_panels.toml")
    >>> mode_request_error(s, "panel", "too many", count=True).key
    'component.panel.modes.normal'
    >>> print(mode_request_error(with_mode_sets(s, {"panel": "free:500"}), "panel", "too many"))
    mode_sets: panel=free:500: too many
    >>> print(mode_request_error(with_mode_sets(s, {"panel": "free"}), "panel", "too many"))
    mode_sets: panel=free (normal = 12 from component.panel.modes.normal): too many
    >>> t = with_mode_sets(s, {"panel": "free:all"})
    >>> print(mode_request_error(with_mode_sets(t, {"panel": "fixed"}), "panel", "too many"))
    mode_sets: panel=fixed (normal = "all" from component.panel.modes.normal): too many
    """
    spec = structure.components[component].modes
    where = f"component.{component}.modes"
    if spec.override is None:
        return InputError(message, file=structure.path,
                          key=f"{where}.normal" if count else where)
    count_text = '"all"' if spec.normal is None else spec.normal
    kept = "" if ":" in spec.override else f" (normal = {count_text} from {where}.normal)"
    return InputError(f"{component}={spec.override}{kept}: {message}", key=OPTION)


def no_coordinates_error(structure: Structure) -> InputError:
    """The :func:`mode_request_error` of a low-order model with no generalised coordinates (a
    clamped structure without free joint axes whose mode sets keep no mode: ``normal = 0``,
    or every mode linearly dependent), on the first component asking ``normal = 0`` (else
    the root's).

    Examples
    --------
    >>> from pathlib import Path
    >>> from cmsgen.model.loader import load_structure
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "timoshenko_beam.toml")
    >>> print(no_coordinates_error(with_mode_sets(s, {"beam": "fixed:0"})))  # doctest: +ELLIPSIS
    mode_sets: beam=fixed:0: the low-order model has no generalised coordinates: ...
    """
    comp = next((c.name for c in map(structure.component_of, structure.instances)
                 if c.modes.normal == 0), structure.root)
    return mode_request_error(structure, comp, "the low-order model has no generalised "
                              "coordinates: no instance keeps a mode (normal, static or "
                              "rigid-body) and no joint axis is free", count=True)
