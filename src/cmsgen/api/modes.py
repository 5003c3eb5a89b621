"""One component's own spectrum: ``cmsgen modes FILE --component NAME [--set SET]``.

The normal modes of the component eigenproblems of Table II-2, on the component as it sits in
the structure (its first instance: clamped root nodes held, joints as the file makes them):

- ``free``: the interface free (only the clamped root nodes held);
- ``fixed``: the interface held as well (an appendage alone, cantilevered at its joint:
  Tables VII-19…21);
- ``loaded``: the interface free but loaded with the rigid-body inertia (eq. II-4) of all
  that is appended to it (the platform loaded with the appendages: Tables VII-22…24).

Zero-frequency (rigid-body) modes are not listed: the frequencies are those of the normal
modes the component mode set would keep, so ``--modes N`` defaults to the component's
``modes.normal``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from cmsgen.api.common import _structure
from cmsgen.assembly.placement import place_instances
from cmsgen.errors import InputError
from cmsgen.model.components import build_components, instance_fe, modes_fe
from cmsgen.model.overrides import with_mode_sets
from cmsgen.model.structure import Structure
from cmsgen.runtime.cluster import REDUCTION_WORK, Runner, open_runner
from cmsgen.synthesis.modesets import instance_interfaces
from cmsgen.synthesis.reductions import ReductionSpec, reduce_on_worker

__all__ = ["SPECTRUM_SETS", "ComponentModesReport", "component_instance", "component_modes"]

#: The sets ``cmsgen modes`` computes without ``--set``.
SPECTRUM_SETS: tuple[str, ...] = ("free", "fixed", "loaded")


@dataclass(frozen=True)
class ComponentModesReport:
    """Spectra of one component (module docstring): ``sets`` maps a set to its Hz."""

    structure: Structure
    component: str
    instance: str
    sets: Mapping[str, np.ndarray]
    n_dof: int

    def to_json(self) -> dict:
        """``{"name", "component", "instance", "sets": {SET: [Hz]}, "dof": N}``."""
        return {"name": self.structure.name, "component": self.component,
                "instance": self.instance,
                "sets": {k: [float(f) for f in v] for k, v in self.sets.items()},
                "dof": self.n_dof}


def component_instance(structure: Structure, component: str, key: str = "component") -> str:
    """The first instance (parents first) of ``component``; an :class:`InputError` on
    ``key`` if there is no such component or no instance of it.

    Examples
    --------
    >>> s = _structure(Path(__file__).parents[3] / "models" / "platform_with_panels.toml")
    >>> component_instance(s, "panel"), component_instance(s, "platform")
    ('panel_left', 'platform')
    >>> component_instance(s, "boom")
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: component: no component named 'boom' (components: panel, platform)
    """
    if component not in structure.components:
        raise InputError(f"no component named {component!r} (components: "
                         f"{', '.join(sorted(structure.components))})", key=key)
    for inst in structure.instances:
        if structure.component_of(inst).name == component:
            return inst
    raise InputError(f"component {component!r} has no instance in the structure", key=key)


def component_modes(path: str | Path | Structure, component: str, mode_set: str | None = None,
                    n_modes: int | None = None, *, workers: int | Runner | None = None,
                    scheduler: str | None = None) -> ComponentModesReport:
    """Normal-mode frequencies of one component in the free, fixed and loaded eigenproblems.

    ``mode_set`` limits it to one of :data:`SPECTRUM_SETS`; ``n_modes`` (default: the
    component's ``modes.normal``, all when that is ``"all"``) modes per set. The sets are
    tasks of ``workers`` processes or the Dask ``scheduler`` (:mod:`cmsgen.runtime.cluster`).

    Examples
    --------
    A panel of the bundled platform, cantilevered at its joint (Table VII-20's appendage):

    >>> f = Path(__file__).parents[3] / "models" / "platform_with_panels.toml"
    >>> rep = component_modes(f, "panel", "fixed", 3)
    >>> rep.instance, np.round(rep.sets["fixed"], 4).tolist()
    ('panel_left', [1.6217, 1.6217, 10.1615])
    """
    structure = _structure(path)
    inst = component_instance(structure, component)
    if mode_set is not None and mode_set not in SPECTRUM_SETS:
        raise InputError(f"unknown set {mode_set!r}; sets: {', '.join(SPECTRUM_SETS)}",
                         key="mode_set")
    spec = structure.components[component].modes
    n = spec.normal if n_modes is None else n_modes
    fes = build_components(structure)
    models = {i: instance_fe(structure, fes, i) for i in structure.instances}
    if n is not None and not 1 <= n <= models[inst].n_dof:
        raise InputError(f"must be between 1 and {models[inst].n_dof} (the DOFs of "
                         f"{component!r}), got {n}", key="n_modes")
    joints, boundary = instance_interfaces(structure, models, place_instances(structure, fes),
                                           inst)
    names = SPECTRUM_SETS if mode_set is None else (mode_set,)
    variants = {name: with_mode_sets(structure, {component: name}) for name in names}
    eigen = {name: modes_fe(variants[name], fes, inst) for name in names}
    specs = [ReductionSpec(variants[name], inst, tuple(joints), tuple(boundary), name, n, None,
                           name, eigen[name].n_dof) for name in names]
    with open_runner(workers, scheduler) as run:
        done = run.map(reduce_on_worker, specs, label="component eigenproblems",
                       work=[REDUCTION_WORK * s.n_dof for s in specs],
                       local=lambda s: s.reduce(eigen[s.set]))
    sets = {name: np.asarray(ms.frequencies_hz) for name, ms in zip(names, done, strict=True)}
    return ComponentModesReport(structure, component, inst, sets, models[inst].n_dof)
