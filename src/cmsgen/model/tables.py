"""Read-only tables: the model objects hold the tables of the structure file so.

:func:`frozen` makes a table read-only all the way down, so that changing one after loading
(``structure.materials["al"]["E"] = …``) cannot change the results of every analysis of the
structure behind its back; such a table still pickles (Dask workers receive structures).
"""

from __future__ import annotations

import copyreg
from collections.abc import Mapping
from types import MappingProxyType
from typing import Any

__all__ = ["frozen"]


def frozen(value: Any) -> Any:
    """``value`` read-only all the way down: every mapping a :class:`~types.MappingProxyType`
    of a copy, every list or tuple a tuple, each of frozen items (other values as they are).

    The model objects hold the tables of the file so: changing one after loading would change
    the results of every analysis of the structure behind its back.

    Examples
    --------
    >>> t = frozen({"material": {"E": 7e10}, "size": [1, 2]})
    >>> t["size"], type(t["material"]).__name__
    ((1, 2), 'mappingproxy')
    >>> t["material"]["E"] = 1.0
    Traceback (most recent call last):
    ...
    TypeError: 'mappingproxy' object does not support item assignment
    """
    if isinstance(value, Mapping):
        return MappingProxyType({k: frozen(v) for k, v in value.items()})
    if isinstance(value, list | tuple) and not hasattr(value, "_fields"):
        return tuple(frozen(v) for v in value)
    return value


def _proxy(table: dict[str, Any]) -> Mapping[str, Any]:
    return MappingProxyType(table)


# a read-only table pickles as the dict it shows (Dask workers receive structures)
copyreg.pickle(MappingProxyType, lambda m: (_proxy, (dict(m),)))
