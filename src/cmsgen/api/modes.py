"""One component's own spectrum: ``cmsgen modes FILE --component NAME [--set SET]``.

The normal modes of the component eigenproblems of Table II-2, on the component as it sits in
the structure (its first instance: clamped root nodes held, joints as the file makes them):

- ``free``: the interface free (only the clamped root nodes held);
- ``fixed``: the interface held as well (an appendage alone, cantilevered at its joint:
  Tables VII-19…21);
- ``loaded``: the interface free but loaded with the rigid-body inertia (eq. II-4) of all
  that is appended to it (the platform loaded with the appendages: Tables VII-22…24).

The frequencies are those of the normal modes the component mode set would keep: the
rigid-body modes each eigenproblem removes (the motions its held nodes allow, Table II-2)
are not listed. A zero-frequency mode that remains — one the held nodes do not account for:
a mechanism (a hinge left free in the component) or a part connected to nothing — is listed,
at 0 Hz (below the rigid-body cut-off :data:`~cmsgen.analysis.zero_modes.RIGID_HZ`, as
every command reports a rigid-body mode), counted in :attr:`ComponentModesReport.zero`,
marked ``0 (zero-energy)`` by ``cmsgen modes`` and told by a
:class:`~cmsgen.errors.NumericalWarning`: the mode set would keep it as a normal mode without
stiffness.

``--modes N`` defaults to the component's ``modes.normal`` (all modes for ``"all"``), or
:data:`~cmsgen.api.common.DEFAULT_MODES` when that is 0 (a component that keeps no normal
mode still has a spectrum); a default above what an eigenproblem has becomes all it has,
with a warning. An explicit ``N`` must be between 1 and the normal modes of every
eigenproblem asked. A component supplied already reduced (``modes.set = "given"``) has no
FE model to form them from: refused (exit 2, naming ``--component`` or ``--set``).
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from cmsgen.analysis.zero_modes import RIGID_HZ
from cmsgen.api.arguments import count
from cmsgen.api.common import DEFAULT_MODES, _structure
from cmsgen.assembly.placement import place_instances
from cmsgen.errors import InputError, NumericalWarning, file_prefix
from cmsgen.model.components import build_components, instance_fe, modes_fe
from cmsgen.model.overrides import with_mode_sets
from cmsgen.model.structure import Structure
from cmsgen.modes.eigenproblem import GIVEN, normal_capacity
from cmsgen.runtime.cluster import REDUCTION_WORK, Runner, open_runner
from cmsgen.synthesis.modesets import instance_interfaces
from cmsgen.synthesis.reductions import ReductionSpec, located, reduce_on_worker

__all__ = ["SPECTRUM_SETS", "ComponentModesReport", "component_instance", "component_modes"]

#: The sets ``cmsgen modes`` computes without ``--set``.
SPECTRUM_SETS: tuple[str, ...] = ("free", "fixed", "loaded")


@dataclass(frozen=True)
class ComponentModesReport:
    """Spectra of one component (module docstring): ``sets`` maps a set to its Hz, ``zero``
    to the number of its leading zero-frequency (zero-energy) normal modes, listed at 0."""

    structure: Structure
    component: str
    instance: str
    sets: Mapping[str, np.ndarray]
    n_dof: int
    zero: Mapping[str, int] = field(default_factory=dict)
    #: DOFs left after the instance's spiders eliminate theirs (``n_dof`` when none).
    n_independent: int | None = None

    def to_json(self) -> dict:
        """``{"name", "component", "instance", "sets": {SET: [Hz]}, "dof": N,
        "dof_independent": N', "zero_modes": {SET: n}}``."""
        return {"name": self.structure.name, "component": self.component,
                "instance": self.instance,
                "sets": {k: [float(f) for f in v] for k, v in self.sets.items()},
                "dof": self.n_dof, "dof_independent": self.independent,
                "zero_modes": {k: int(self.zero.get(k, 0)) for k in self.sets}}

    @property
    def independent(self) -> int:
        """DOFs after the spiders' eliminations (:attr:`n_independent`, else ``n_dof``)."""
        return self.n_dof if self.n_independent is None else self.n_independent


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

    ``mode_set`` limits it to one of :data:`SPECTRUM_SETS`; ``n_modes`` modes per set
    (default: the component's ``modes.normal``, all when that is ``"all"``,
    :data:`~cmsgen.api.common.DEFAULT_MODES` when it is 0; module docstring). The sets are
    tasks of ``workers`` processes or the Dask ``scheduler`` (:mod:`cmsgen.runtime.cluster`).

    Examples
    --------
    A panel of the bundled platform, cantilevered at its joint (Table VII-20's appendage):

    >>> f = Path(__file__).parents[3] / "models" / "platform_with_panels.toml"
    >>> rep = component_modes(f, "panel", "fixed", 3)
    >>> rep.instance, np.round(rep.sets["fixed"], 4).tolist()
    ('panel_left', [1.6217, 1.6217, 10.1615])
    """
    n_modes = None if n_modes is None else count(n_modes, "n_modes", None)
    structure = _structure(path)
    inst = component_instance(structure, component)
    if mode_set is not None and mode_set not in SPECTRUM_SETS:
        raise InputError(f"unknown set {mode_set!r}; sets: {', '.join(SPECTRUM_SETS)}",
                         key="mode_set")
    if structure.components[component].modes.set == GIVEN:
        which = ("free-, fixed- and loaded-interface eigenproblems" if mode_set is None
                 else f"{mode_set}-interface eigenproblem")
        raise InputError(f"{file_prefix(structure.path)}"
                         f"component {component!r} is supplied already "
                         f'reduced (component.{component}.modes.set = "given": boundary DOFs '
                         f"and modal coordinates): it has no FE model to form the {which} "
                         "from; its modal coordinates enter the synthesis as they are "
                         "(cmsgen eig)", key="component" if mode_set is None else "mode_set")
    fes = build_components(structure)
    models = {i: instance_fe(structure, fes, i) for i in structure.instances}
    joints, boundary = instance_interfaces(structure, models, place_instances(structure, fes),
                                           inst)
    names = SPECTRUM_SETS if mode_set is None else (mode_set,)
    variants = {name: with_mode_sets(structure, {component: name}) for name in names}
    eigen = {name: modes_fe(variants[name], fes, inst) for name in names}
    most = {}
    for name in names:
        with located(variants[name], inst):
            most[name] = normal_capacity(eigen[name], joints, boundary, name)
    counts = _counts(structure.components[component].modes.normal, n_modes, most, component)
    specs = [ReductionSpec(variants[name], inst, tuple(joints), tuple(boundary), name,
                           counts[name], None, name, eigen[name].n_dof) for name in names]
    with open_runner(workers, scheduler) as run:
        done = run.map(reduce_on_worker, specs, label="component eigenproblems",
                       work=[REDUCTION_WORK * s.n_dof for s in specs],
                       local=lambda s: s.reduce(eigen[s.set]))
    sets, zero = {}, {}
    for name, ms in zip(names, done, strict=True):
        hz = np.array(ms.frequencies_hz)
        zero[name] = int(np.count_nonzero(hz < RIGID_HZ))
        hz[hz < RIGID_HZ] = 0.0                # zero-energy: reported as 0, as rigid-body
        sets[name] = hz
    if any(zero.values()):
        where = ", ".join(f"{k} in the {name}-interface eigenproblem"
                          for name, k in zero.items() if k)
        warnings.warn(f"{file_prefix(structure.path)}"
                      f"component {component!r}: zero-frequency normal "
                      f"modes (below {RIGID_HZ:g} Hz) besides the rigid-body modes the held "
                      f"nodes allow ({where}): a mechanism or a part connected to nothing "
                      "(cmsgen check names a component's disconnected parts and where its "
                      "mechanisms are); listed at 0 Hz",
                      NumericalWarning, stacklevel=2)
    # the model's DOFs (not the 6-per-node layout's slots): the component's, plus 6 for each
    # spider centre, of which the spiders eliminate the dependent ones
    model, comp = models[inst], fes[component]
    n_dof = int(comp.active_dofs.size) + 6 * (model.n_nodes - comp.n_nodes)
    return ComponentModesReport(structure, component, inst, sets, n_dof, zero,
                                int(model.active_dofs.size))


def _counts(normal: int | None, n_modes: int | None, most: Mapping[str, int],
            component: str) -> dict[str, int | None]:
    """The normal modes to compute in each set (module docstring): ``n_modes`` if given
    (1 … the fewest of ``most``, the normal modes of each set's eigenproblem), else
    ``normal`` (``modes.normal``; None: all), or :data:`DEFAULT_MODES` for 0, capped at each
    set's ``most`` with a warning.

    Examples
    --------
    >>> _counts(0, None, {"free": 24, "fixed": 24}, "arm")
    {'free': 20, 'fixed': 20}
    >>> with warnings.catch_warnings(record=True) as seen:
    ...     warnings.simplefilter("always")
    ...     out = _counts(12, None, {"free": 24, "fixed": 8}, "arm")
    >>> out, str(seen[0].message)
    ({'free': 12, 'fixed': 8}, "8 modes, not the default 12: the fixed-interface \
eigenproblem of 'arm' has only 8")
    >>> _counts(None, 30, {"free": 24, "fixed": 8}, "arm")
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: n_modes: must be between 1 and 8 (the normal modes of the \
fixed-interface eigenproblem of 'arm'), got 30
    """
    if n_modes is not None:
        fewest = min(most, key=lambda name: most[name])
        if not 1 <= n_modes <= most[fewest]:
            raise InputError(f"must be between 1 and {most[fewest]} (the normal modes of the "
                             f"{fewest}-interface eigenproblem of {component!r}), got "
                             f"{n_modes}", key="n_modes")
        return dict.fromkeys(most, n_modes)
    if normal is None:
        return dict.fromkeys(most)
    want = normal or DEFAULT_MODES
    out = {}
    for name, has in most.items():
        out[name] = min(want, has)
        if has < want:
            warnings.warn(f"{has} modes, not the default {want}: the {name}-interface "
                          f"eigenproblem of {component!r} has only {has}", UserWarning,
                          stacklevel=3)
    return out
