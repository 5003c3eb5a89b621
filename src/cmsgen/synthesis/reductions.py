"""Component reductions as tasks: every distinct mode set of a structure computed once, on the
workers of a :class:`~cmsgen.runtime.cluster.Runner`.

One reduction is named by a :class:`ReductionSpec`: the structure, the instance, its joints
and boundary, and the content hash of its eigenproblem (:func:`~cmsgen.modes.cache.
mode_set_key`). Instances of equal hash are one task. A task run on a Dask worker builds
the instance's component FE model there (generated, or read from its files: a remote worker
must see the same paths), applies the instance's spiders and the payloads its modes see
(:func:`~cmsgen.model.components.modes_fe`), reduces it, and sends back only the
:class:`~cmsgen.modes.ModeSet`; run in this process, a task reduces the model already at
hand. Either way the same functions run on the same numbers (the Lanczos start vectors are
fixed), so the mode sets do not depend on where, or in which order, the tasks ran.
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass

from cmsgen.errors import ModeCountError, ModeSetError
from cmsgen.fe.model import FEModel
from cmsgen.model.overrides import mode_request_error
from cmsgen.model.structure import Structure
from cmsgen.modes import Interface, ModeSet, ModeSetCache
from cmsgen.modes.cache import mode_set_key
from cmsgen.modes.modeset import reduce_component
from cmsgen.runtime.cluster import REDUCTION_WORK, Runner
from cmsgen.synthesis.stiffness_check import is_imported, refuse_indefinite_stiffness

__all__ = ["ReductionSpec", "located", "reduce_on_worker", "reduce_specs"]


@contextlib.contextmanager
def located(structure: Structure, instance: str) -> Iterator[None]:
    """A :class:`~cmsgen.errors.ModeSetError` of ``instance``'s reduction as an
    :class:`~cmsgen.errors.InputError` naming the file, the key (``component.NAME.modes``;
    ``….modes.normal`` for a normal-mode count the eigenproblem cannot give,
    :class:`~cmsgen.errors.ModeCountError`) and the instance.

    The up-front checks (:func:`~cmsgen.synthesis.modesets.check_mode_count`) refuse such
    requests before any reduction; this names what they cannot foresee.

    Examples
    --------
    >>> from pathlib import Path
    >>> from cmsgen.model.loader import load_structure
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "platform_with_panels.toml")
    >>> with located(s, "panel_right"):                     # doctest: +ELLIPSIS
    ...     raise ModeCountError("13 normal modes asked of an eigenproblem with 12")
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: ...platform_with_panels.toml: component.panel.modes.normal: \
instance 'panel_right': 13 normal modes asked of an eigenproblem with 12
    """
    try:
        yield
    except ModeSetError as exc:
        raise mode_request_error(structure, structure.component_of(instance).name,
                                 f"instance {instance!r}: {exc}",
                                 count=isinstance(exc, ModeCountError)) from None


@dataclass(frozen=True)
class ReductionSpec:
    """One instance's component reduction, as a worker redoes it from the structure.

    Attributes
    ----------
    structure : Structure
    instance : str
    interfaces : tuple of Interface
        Its joints, inboard first (:func:`~cmsgen.synthesis.modesets.instance_interfaces`).
    boundary : tuple of int
        Node ids clamped to inertial space.
    set : str
    normal : int or None
    imaginary : tuple of int or None
    key : str
        Content hash of the eigenproblem (equal keys: one reduction).
    n_dof : int
        DOFs of the eigenproblem's model (the task's size).
    """

    structure: Structure
    instance: str
    interfaces: tuple[Interface, ...]
    boundary: tuple[int, ...]
    set: str
    normal: int | None
    imaginary: tuple[int, ...] | None
    key: str
    n_dof: int

    @classmethod
    def of(cls, structure: Structure, instance: str, fe: FEModel,
           interfaces: Sequence[Interface], boundary: Sequence[int]) -> ReductionSpec:
        """The spec of ``instance`` whose eigenproblem model is ``fe``, as its component's
        ``modes`` table asks."""
        spec = structure.component_of(instance).modes
        imaginary = None if spec.imaginary is None else tuple(spec.imaginary)
        key = mode_set_key(fe, interfaces, boundary, spec.set, spec.normal, imaginary)
        return cls(structure, instance, tuple(interfaces), tuple(boundary), spec.set,
                   spec.normal, imaginary, key, fe.n_dof)

    def reduce(self, fe: FEModel) -> ModeSet:
        """The mode set of this spec on its eigenproblem model ``fe`` (its errors
        :func:`located`)."""
        if is_imported(self.structure, self.structure.component_of(self.instance).name):
            refuse_indefinite_stiffness(self.structure, self.instance, fe)
        with located(self.structure, self.instance):
            return reduce_component(fe, list(self.interfaces), list(self.boundary), self.set,
                                    self.normal, self.imaginary)


def reduce_on_worker(spec: ReductionSpec) -> ModeSet:
    """Build the instance's eigenproblem model from the structure, here, and reduce it.

    Examples
    --------
    >>> from pathlib import Path
    >>> from cmsgen.model.loader import load_structure
    >>> from cmsgen.model.components import build_components, modes_fe
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "platform_with_panels.toml")
    >>> fe = modes_fe(s, build_components(s), "panel_left")
    >>> spec = ReductionSpec.of(s, "panel_left", fe, [], [])
    >>> bool((reduce_on_worker(spec).vectors == spec.reduce(fe).vectors).all())
    True
    """
    from cmsgen.model.components import build_component, modes_fe

    name = spec.structure.component_of(spec.instance).name
    fe = modes_fe(spec.structure, {name: build_component(spec.structure, name)}, spec.instance)
    return spec.reduce(fe)


def reduce_specs(specs: Sequence[ReductionSpec], models: Mapping[str, FEModel],
                 cache: ModeSetCache, runner: Runner | None = None) -> dict[str, ModeSet]:
    """The mode set of every spec's instance: from ``cache``, else reduced once per distinct
    key, as tasks of ``runner`` (in this process when None), in the order of ``specs``.

    ``models`` are the eigenproblem models of the instances, used when a task runs here.

    Examples
    --------
    >>> from pathlib import Path
    >>> from cmsgen.model.loader import load_structure
    >>> from cmsgen.model.components import build_components, modes_fe
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "platform_with_panels.toml")
    >>> fes = build_components(s)
    >>> models = {i: modes_fe(s, fes, i) for i in ("panel_left", "panel_right")}
    >>> specs = [ReductionSpec.of(s, i, models[i], [], []) for i in models]
    >>> cache = ModeSetCache()
    >>> out = reduce_specs(specs, models, cache)
    >>> out["panel_left"] is out["panel_right"], cache.reductions, cache.reused
    (True, 1, 1)
    """
    found: dict[str, ModeSet] = {}
    todo: dict[str, ReductionSpec] = {}            # first spec of each key, in spec order
    for spec in specs:
        if spec.key in found or spec.key in todo:
            cache.reused += 1                     # an identical instance: shares the set
            continue
        model = models.get(spec.instance)
        ms = cache.lookup(spec.key, spec.n_dof, None if model is None else str(model.source))
        if ms is not None:
            found[spec.key] = ms
        else:
            todo[spec.key] = spec
    if todo:
        jobs = list(todo.values())
        runner = Runner(workers=1) if runner is None else runner
        work = [REDUCTION_WORK * s.n_dof for s in jobs]
        results = runner.map(reduce_on_worker, jobs, work=work, label="component reductions",
                             local=lambda s: s.reduce(models[s.instance]))
        for spec, ms in zip(jobs, results, strict=True):
            found[spec.key] = cache.add(spec.key, ms)
    out = {}
    for spec in specs:
        out[spec.instance] = found[spec.key]
    return out
