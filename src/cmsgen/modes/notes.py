"""The warnings of a reduction kept with its mode set, and issued again when it is reused.

Every warning a reduction issues (a rank-deficient basis, a split repeated root, …) is kept
with its mode set as ``(category name, text)``
(:attr:`~cmsgen.modes.modeset.ModeSet.notes`), so that a mode set read back from a cache
says what its computation said (:func:`issue_notes`), once per text as one ``warnings.warn``
line would.
"""

from __future__ import annotations

import importlib
import sys
import warnings
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from cmsgen.modes.modeset import ModeSet

__all__ = ["NOT_NOTES", "category_name", "issue_notes", "reissue"]


#: Warnings about the software, not the mode set: issued by a reduction, not kept with it.
NOT_NOTES = (DeprecationWarning, PendingDeprecationWarning, ImportWarning, ResourceWarning)


def category_name(category: type[Warning]) -> str:
    return f"{category.__module__}.{category.__qualname__}"


def _category(name: str) -> type[Warning]:
    """The warning class named ``module.QualName`` (:func:`category_name`); UserWarning
    when it is not one that this process can import."""
    module, _, qualname = name.rpartition(".")
    try:
        found = importlib.import_module(module or "builtins")
        for part in qualname.split("."):
            found = getattr(found, part)
    except (ImportError, AttributeError, ValueError):
        return UserWarning
    return found if isinstance(found, type) and issubclass(found, Warning) else UserWarning


#: The warnings filters in force when a reduction last issued a warning again, and the
#: (category, text) pairs issued under them (:func:`reissue`).
_issued: tuple[list, tuple, set[tuple[type[Warning], str]]] | None = None


def _action(text: str, category: type[Warning], module: str) -> str:
    """The action of the first of ``warnings.filters`` that matches (as ``warnings.warn``
    picks it; a filter on a line number is not matched)."""
    for action, message, cat, mod, lineno in warnings.filters:
        if ((message is None or message.match(text)) and issubclass(category, cat)
                and (mod is None or mod.match(module)) and lineno == 0):
            return action
    return warnings.defaultaction


def reissue(text: str, category: type[Warning]) -> None:
    """``warnings.warn(text, category)`` at the caller's caller, once per text under the
    actions that show a warning once ("default", "module", "once"), as one
    ``warnings.warn`` line would: the ``catch_warnings`` that records each reduction resets
    Python's own registry of warnings shown, and the same text (a component reduced for two
    instances) would be shown again."""
    global _issued
    filters = warnings.filters
    if _issued is None or _issued[0] is not filters or _issued[1] != tuple(filters):
        _issued = (filters, tuple(filters), set())           # new filters: shown afresh
    module = sys._getframe(2).f_globals.get("__name__", "<string>")
    if _action(text, category, module) in ("default", "module", "once"):
        if (category, text) in _issued[2]:
            return
        _issued[2].add((category, text))
    warnings.warn(text, category, stacklevel=3)


def issue_notes(ms: ModeSet, source: str | None = None) -> None:
    """Issue again the warnings of the reduction that computed ``ms`` (:attr:`ModeSet.notes`,
    same categories and texts): a mode set reused from a cache says what its computation
    said. ``source``, the name of the model it is reused for, replaces the name of the
    model it was computed on (equal content, another file or component).

    Examples
    --------
    >>> import numpy as np
    >>> import scipy.sparse as sp
    >>> from cmsgen.fe.model import FEModel
    >>> from cmsgen.modes.modeset import reduce_component
    >>> k = sp.csr_matrix(np.kron(np.array([[1.0, -1], [-1, 1]]), np.eye(6)))
    >>> fe = FEModel(k, sp.identity(12, format="csr"), np.array([1, 2]), np.zeros((2, 3)),
    ...              source="a.mtx")
    >>> with warnings.catch_warnings(record=True) as seen:
    ...     warnings.simplefilter("always")
    ...     ms = reduce_component(fe, [], [1], "fixed", 1)   # a root of 3, split
    ...     issue_notes(ms, "b.mtx")
    >>> [(w.category.__name__, str(w.message)[:40]) for w in seen]  # doctest: +NORMALIZE_WHITESPACE
    [('NumericalWarning', 'a.mtx: fixed set: the 1 normal modes kep'),
     ('NumericalWarning', 'b.mtx: fixed set: the 1 normal modes kep')]
    """
    for name, message in ms.notes:
        if source and ms.source and source != ms.source:
            message = message.replace(ms.source, source)
        reissue(message, _category(name))
