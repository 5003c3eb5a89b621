"""Checks of the API's arguments: counts, numbers, lists of names, paths, folders.

Every public function of :mod:`cmsgen.api` passes its arguments through these before any
work, so that a wrong type is an :class:`~cmsgen.errors.InputError` keyed with the
parameter's name (the command line maps the key to its flag,
:func:`cmsgen.cli.flags.flag_keys`), never a ``TypeError`` from deep inside, and never a
value quietly taken for another (``True`` for 1 mode, ``3.5`` modes, a string read
character by character as a list).
"""

from __future__ import annotations

import math
import numbers
import os
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from cmsgen.errors import InputError
from cmsgen.model.items import parse_dof_address
from cmsgen.model.node_items import DofAddress, Load
from cmsgen.pathnames import check_name_lengths, existing_ancestor, refuse_broken_links
from cmsgen.spec import MAX_AMPLITUDE, MAX_ANGLE_DEG, check_item_maximum
from cmsgen.tempfiles import writable_ancestor

__all__ = ["check_load", "count", "folder", "mapping", "names", "number", "path", "scalar"]


def scalar(value: object) -> object:
    """A 0-d numpy array of integers or floats as its scalar (``np.array(5)`` is 5); any
    other value as it is.

    Examples
    --------
    >>> scalar(np.array(5)), scalar("5")
    (5, '5')
    """
    if isinstance(value, np.ndarray) and value.ndim == 0 and value.dtype.kind in "iuf":
        return value[()]
    return value


def count(value: object, key: str, lo: int | None = 1, hi: int | None = None) -> int:
    """``value`` as an int in ``[lo, hi]`` (``lo`` None: any): an integer (numpy's too) or an
    integral float; a bool, a string, a fraction is refused.

    Examples
    --------
    >>> import numpy as np
    >>> count(np.int64(3), "n_modes"), count(3.0, "n_modes")
    (3, 3)
    >>> count(True, "n_modes")
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: n_modes: must be a whole number, got True
    >>> count(3.5, "n_modes")
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: n_modes: must be a whole number, got 3.5
    """
    value = scalar(value)
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not (
            isinstance(value, numbers.Integral) or (math.isfinite(value)
                                                    and float(value).is_integer())):
        raise InputError(f"must be a whole number, got {value!r}", key=key)
    n = int(value)
    if (lo is not None and n < lo) or (hi is not None and n > hi):
        top = "" if hi is None else f" and at most {hi}"
        raise InputError(f"must be at least {lo}{top}, got {n}", key=key)
    return n


def number(value: object, key: str, lo: float | None = None, hi: float | None = None,
           *, above: bool = False) -> float:
    """``value`` as a finite float in ``[lo, hi]`` (``above``: strictly above ``lo``); a
    bool, a string, NaN or infinity is refused.

    Examples
    --------
    >>> number(2, "amplitude"), number(0.5, "rigid_hz", 0.0, above=True)
    (2.0, 0.5)
    >>> number("0.01", "modal_damping")
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: modal_damping: must be a finite number, got '0.01'
    """
    value = scalar(value)
    if isinstance(value, bool) or not isinstance(value, numbers.Real) \
            or not math.isfinite(value):
        raise InputError(f"must be a finite number, got {value!r}", key=key)
    x = float(value)
    if lo is not None and (x <= lo if above else x < lo):
        raise InputError(f"must be {'above' if above else 'at least'} {lo:g}, got {x:g}",
                         key=key)
    if hi is not None and x > hi:
        raise InputError(f"must be at most {hi:g}, got {x:g}", key=key)
    return x


def names(value: object, key: str, kinds: type | tuple[type, ...] = str) -> tuple:
    """``value`` as a tuple of items of ``kinds`` (str by default): a list, tuple or 1-D
    array; a plain string, which would be read character by character, is refused.

    Examples
    --------
    >>> names(["arm1:x=10"], "at")
    ('arm1:x=10',)
    >>> names("arm1:x=10", "at")
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: at: give a list of items, not the string "arm1:x=10"
    """
    if isinstance(value, str):
        raise InputError(f'give a list of items, not the string "{value}"', key=key)
    if isinstance(value, np.ndarray) and value.ndim == 1:
        value = value.tolist()
    if not isinstance(value, Sequence):
        raise InputError(f"give a list of items, got {type(value).__name__} {value!r}",
                         key=key)
    bad = [v for v in value if not isinstance(v, kinds)]
    if bad:
        what = " or ".join("number" if k is numbers.Real else k.__name__
                           for k in (kinds if isinstance(kinds, tuple) else (kinds,)))
        raise InputError(f"every item must be a {what}, got {bad[0]!r}", key=key)
    return tuple(value)


def mapping(value: object, key: str, form: str = 'NAME: "TEXT"') -> dict[str, str]:
    """``value`` as a dict of str to str (``mode_sets``: ``{COMPONENT: "SET[:NORMAL]"}``,
    ``form`` inside the braces of the message).

    Examples
    --------
    >>> mapping({"panel": "fixed:6"}, "mode_sets")
    {'panel': 'fixed:6'}
    >>> mapping({"base": 4}, "mode_sets")
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: mode_sets: give {NAME: "TEXT"}, got {'base': 4}
    """
    if not isinstance(value, Mapping) or not all(
            isinstance(k, str) and isinstance(v, str) for k, v in value.items()):
        raise InputError(f"give {{{form}}}, got {value!r}", key=key)
    return dict(value)


def path(value: object, key: str, what: str = "file") -> Path:
    """``value`` as a :class:`~pathlib.Path`: a non-empty str or path-like (``what``: file or
    folder, for the message).

    Examples
    --------
    >>> path("a.toml", "path").name
    'a.toml'
    >>> path(None, "path")
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: path: give a file name (str or Path), got None
    """
    if not isinstance(value, str | os.PathLike) or str(value).strip() == "":
        raise InputError(f"give a {what} name (str or Path), got {value!r}", key=key)
    return Path(value)


def folder(value: object, key: str) -> Path:
    """``value`` as a folder that can be created or written: not empty, not a file, under a
    writable folder (the command line's ``--cache`` and ``-o`` checks).

    Examples
    --------
    >>> import tempfile
    >>> d = Path(tempfile.mkdtemp())
    >>> folder(d / "cache", "cache_dir") == d / "cache"
    True
    >>> folder("", "cache_dir")
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: cache_dir: '' is not a folder name
    """
    if not isinstance(value, str | os.PathLike):
        raise InputError(f"give a folder name (str or Path), got {value!r}", key=key)
    if str(value).strip() == "":
        raise InputError(f"{str(value)!r} is not a folder name", key=key)
    p = Path(value)
    # its name, and that of the temporary folder .NAME.RANDOM a folder is written as
    check_name_lengths(p, existing_ancestor(p), key, extra=10)
    refuse_broken_links(p, key, itself=True)
    if p.exists() and not p.is_dir():
        raise InputError(f"cannot use {p} as a folder: it is a file", key=key)
    writable_ancestor(p / "x" if p.is_dir() else p, key)
    return p


def check_load(load: Load, key: str = "forces") -> Load:
    """A :class:`~cmsgen.model.node_items.Load` given as an object checked as its text form
    would be (:func:`cmsgen.api.frf.parse_force`): ``INSTANCE:NODE:DOF`` with a known DOF, a
    finite amplitude and phase within the plausible bounds.

    Examples
    --------
    >>> check_load(Load(DofAddress("arm", 5, "uz"), 2)).amplitude
    2.0
    >>> check_load(Load(DofAddress("arm", 5, "uq")))
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: forces: 'arm:5:uq': unknown DOF 'uq'; DOFs are ux uy uz rx ry rz
    >>> check_load(Load(DofAddress("arm", 5, "uz"), float("nan")))
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: forces: 'arm:5:uz': the amplitude must be a finite number, got nan
    """
    if not isinstance(load.dof, DofAddress):
        raise InputError(f"{load!r}: its dof must be a DofAddress", key=key)
    address = parse_dof_address(str(load.dof), key)
    if not isinstance(load.dof.node, numbers.Integral) or isinstance(load.dof.node, bool):
        raise InputError(f"{str(load.dof)!r}: the node must be an integer", key=key)
    values = []
    for what, value, maximum, unit in (("amplitude", load.amplitude, MAX_AMPLITUDE, ""),
                                       ("phase", load.phase_deg, MAX_ANGLE_DEG, " deg")):
        value = scalar(value)
        if isinstance(value, bool) or not isinstance(value, numbers.Real) \
                or not math.isfinite(value):
            raise InputError(f"{str(address)!r}: the {what} must be a finite number, got "
                             f"{value!r}", key=key)
        values.append(check_item_maximum(str(address), what, float(value), maximum, key, unit))
    return Load(address, *values)
