"""Zero-frequency modes a structure's supports and joints allow, and the warning when a model
has more: a mechanism or disconnected parts, or, under a rigid-body cut-off above the
physical bound, flexible modes shown as 0 Hz (named with their frequencies).
"""

from __future__ import annotations

import warnings

import numpy as np

from cmsgen.analysis.zero_modes import RIGID_HZ, cutoff_zeros
from cmsgen.errors import NumericalWarning, file_prefix
from cmsgen.model.structure import Structure

__all__ = ["warn_zero_modes", "zero_energy_allowance"]


def zero_energy_allowance(structure: Structure) -> int:
    """Zero-energy modes the supports and joints allow: 6 for a free root (0 clamped), plus
    one per free joint axis.

    Examples
    --------
    >>> from pathlib import Path
    >>> from cmsgen.model.loader import load_structure
    >>> zero_energy_allowance(load_structure(Path(__file__).parents[3] / "models" /
    ...                                      "platform_with_panels.toml"))
    6
    """
    return (0 if structure.clamped else 6) + sum(len(a.free_axes) for a in structure.attachments)


def warn_zero_modes(structure: Structure, n_zero: int, what: str, *,
                    eigenvalues: np.ndarray | None = None, rigid_hz: float = RIGID_HZ,
                    bound: np.ndarray | None = None) -> None:
    """A :class:`~cmsgen.errors.NumericalWarning` when ``what`` (a model of ``structure``)
    has more zero-frequency modes than :func:`zero_energy_allowance`: a mechanism or
    disconnected parts, which ``cmsgen check`` refuses (naming a component's disconnected
    parts). Given its
    ``eigenvalues`` (and round-off ``bound``), the modes a cut-off ``rigid_hz`` above the
    physical bound shows as 0 Hz are named with their frequencies instead, and not counted
    as a mechanism (:func:`~cmsgen.analysis.zero_modes.cutoff_zeros`).

    Examples
    --------
    >>> from pathlib import Path
    >>> import warnings
    >>> from cmsgen.model.loader import load_structure
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "platform_with_panels.toml")
    >>> with warnings.catch_warnings(record=True) as got:
    ...     warnings.simplefilter("always")
    ...     warn_zero_modes(s, 6, "global FE model")
    ...     warn_zero_modes(s, 8, "global FE model")
    >>> [str(w.message).split(": ", 1)[1][:40] for w in got]
    ['global FE model: 8 zero-frequency modes,']
    """
    if eigenvalues is not None:
        n_zero, note = cutoff_zeros(eigenvalues, rigid_hz, bound)
        if note:
            warnings.warn(f"{file_prefix(structure.path)}"
                          f"{what}: {note}", NumericalWarning, stacklevel=2)
    allowed = zero_energy_allowance(structure)
    if n_zero > allowed:
        warnings.warn(f"{file_prefix(structure.path)}"
                      f"{what}: {n_zero} zero-frequency modes, the supports "
                      f"and free joint axes allow {allowed}: a mechanism or disconnected parts "
                      "(cmsgen check names a component's disconnected parts and where its "
                      "mechanisms are)", NumericalWarning, stacklevel=2)
