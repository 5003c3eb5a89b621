"""``cmsgen cost FILE [--modes N] [--measure] [--json]``: the chapter VI cost model.

Predicts the operation counts (section VI-2, :mod:`cmsgen.synthesis.cost`) of the global FE
eigen-solution and of the synthesis for one structure and, with ``measure``, runs both
(``fe-eig`` and ``eig`` with a fresh in-memory cache, ``n_modes`` modes) and times them, so that
the predicted ratio s (VI-21) stands beside the measured one.
"""

from __future__ import annotations

import dataclasses
import warnings
from dataclasses import dataclass
from pathlib import Path

from cmsgen.api.arguments import count
from cmsgen.api.common import _structure
from cmsgen.errors import InputError
from cmsgen.model.overrides import no_coordinates_error
from cmsgen.model.structure import Structure
from cmsgen.runtime.cluster import Runner, open_runner
from cmsgen.synthesis.cost import CostModel
from cmsgen.synthesis.cost_inputs import COLUMNS, cost_model

__all__ = ["DEFAULT_COST_MODES", "CostReport", "cost"]

#: Eigenvalues of the cost model when no count is given (the thesis's studies extract 30), at
#: most the order of the synthesised model.
DEFAULT_COST_MODES = 30


@dataclass(frozen=True)
class CostReport:
    """Predicted operation counts and, with ``--measure``, measured times (s)."""

    structure: Structure
    model: CostModel
    measured_s: dict[str, float] | None = None       # wall-clock
    measured_cpu_s: dict[str, float] | None = None   # process CPU time (all threads)

    @property
    def measured_ratio(self) -> float | None:
        """Measured FE time over measured synthesis time (``eig``: reductions, synthesis,
        solve)."""
        if self.measured_s is None:
            return None
        return self.measured_s["fe"] / self.measured_s["cms"]

    @property
    def measured_cpu_ratio(self) -> float | None:
        """The same ratio in process CPU time (less sensitive to other jobs on the machine)."""
        if self.measured_cpu_s is None:
            return None
        return self.measured_cpu_s["fe"] / self.measured_cpu_s["cms"]

    def to_json(self) -> dict:
        """``{"name", "predicted": {...}, "measured_s", "measured_cpu_s": {"fe", "cms"} |
        null, "measured_ratio", "measured_cpu_ratio"}``."""
        return {"name": self.structure.name, "predicted": self.model.to_json(),
                "measured_s": self.measured_s, "measured_cpu_s": self.measured_cpu_s,
                "measured_ratio": self.measured_ratio,
                "measured_cpu_ratio": self.measured_cpu_ratio}


def cost(path: str | Path | Structure, *, n_modes: int | None = None, measure: bool = False,
         columns: str = "profile", workers: int | Runner | None = None,
         scheduler: str | None = None) -> CostReport:
    """Section VI-2's prediction for a structure, optionally with measured times; the active
    columns from the matrix profile (a banded solver, the thesis's) or from the sparse factor
    (``columns = "factor"``, one factorisation per matrix).

    The prediction reduces no component. The measured ``eig`` runs its distinct component
    reductions on ``workers`` processes or the Dask ``scheduler`` (as :func:`cmsgen.api.eig`:
    a local cluster's start is then part of its wall-clock time, and the CPU times count
    this process only); ``fe-eig`` runs here. ``n_modes`` eigenvalues are wanted (None:
    :data:`DEFAULT_COST_MODES`, or the order of the synthesised model if lower, with a
    warning).

    Examples
    --------
    >>> rep = cost(Path(__file__).parents[3] / "models" / "platform_with_panels.toml",
    ...            n_modes=12, measure=True)
    >>> rep.model.n_fe, set(rep.measured_s) == {"fe", "cms"}, rep.measured_ratio > 0
    (4062, True, True)
    """
    import time

    from cmsgen.api.eig import eig
    from cmsgen.api.fe import fe_eig

    n_modes = None if n_modes is None else count(n_modes, "n_modes")
    structure = _structure(path)
    asked, n_modes = n_modes, DEFAULT_COST_MODES if n_modes is None else n_modes
    if columns not in COLUMNS:
        raise InputError(f"must be one of {', '.join(COLUMNS)}, got {columns!r}",
                         key="columns")
    with open_runner(workers, scheduler) as run:     # a bad count: refused before any work
        model = cost_model(structure, n_modes, columns)
        if model.n_reduced == 0:
            raise no_coordinates_error(structure)
        available = min(model.n_reduced, model.n_fe - 1)
        if asked is None and n_modes > available:
            warnings.warn(f"{available} eigenvalues, not the default {n_modes}: the "
                          f"synthesised model's predicted order is {available}", UserWarning,
                          stacklevel=2)
            n_modes = available
            model = dataclasses.replace(model, e_fe=n_modes)
        if n_modes > available:
            raise InputError(f"must be at most {available} (the predicted order of the "
                             "synthesised model; eig keeps fewer if the reduction removes "
                             f"linearly dependent modes), got {n_modes}", key="n_modes")
        if not measure:
            return CostReport(structure, model)
        t0, c0 = time.perf_counter(), time.process_time()
        fe_eig(structure, n_modes)
        t1, c1 = time.perf_counter(), time.process_time()
        eig(structure, n_modes, workers=run)
        t2, c2 = time.perf_counter(), time.process_time()
    return CostReport(structure, model, {"fe": round(t1 - t0, 6), "cms": round(t2 - t1, 6)},
                      {"fe": round(c1 - c0, 6), "cms": round(c2 - c1, 6)})
