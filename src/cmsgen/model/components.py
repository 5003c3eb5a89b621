"""Building the FE model of every component and instance of a structure.

``build_components`` turns each ``[component.NAME]`` into an :class:`~cmsgen.fe.model.FEModel`
(built-in generator or imported matrices), once per definition, however many instances share
it. ``instance_fe`` adds the payloads of one instance: each payload's 6×6 rigid-body mass
matrix about its node (eq. II-4) is added to that node's block of M. ``modes_fe`` is the model
whose eigenproblems give the instance's component modes: only the payloads folded into the
modes (``in_modes = true``), or all of them for the loaded-interface set, which loads the
component with the rigid-body inertia of what is appended to it.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import scipy.sparse as sp

from cmsgen.errors import InputError, ModelError
from cmsgen.fe.model import FEModel
from cmsgen.model.references import check_nodes
from cmsgen.model.structure import Structure
from cmsgen.spec import join

__all__ = ["build_component", "build_components", "estimated_dofs", "instance_fe",
           "instance_model_pair", "instance_models", "modes_fe"]


def build_component(structure: Structure, name: str) -> FEModel:
    """The FE model of component ``name`` of ``structure``.

    Raises :class:`InputError` naming the structure file and the ``fe`` key at fault.

    Examples
    --------
    A 2 m beam of ρA = 1 kg/m: 3 nodes and a rigid-body mass (II-4) of 2 kg.

    >>> from pathlib import Path
    >>> from cmsgen.model.loader import parse_structure
    >>> beam = {"generator": "beam", "length": 2.0, "elements": 2,
    ...         "material": {"E": 7e10, "rho": 1000.0},
    ...         "section": {"type": "general", "A": 1e-3, "Iy": 1e-8, "Iz": 1e-8, "J": 2e-8}}
    >>> s = parse_structure({"name": "demo", "root": "hub", "component": {"hub": {"fe": beam}}},
    ...                     Path("."))
    >>> from cmsgen.fe.rigid import rigid_body_mass
    >>> fe = build_component(s, "hub")
    >>> fe.n_nodes, round(float(rigid_body_mass(fe.mass, fe.coords, np.zeros(3))[0, 0]), 9)
    (3, 2.0)
    >>> bad = parse_structure({"name": "demo", "root": "hub",
    ...                        "component": {"hub": {"fe": {**beam, "elements": 0}}}}, Path("."))
    >>> build_component(bad, "hub")
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: component.hub.fe.elements: must be at least 1, got 0
    """
    comp = structure.components[name]
    where = join(join("component", name), "fe")
    try:
        with np.errstate(over="raise", invalid="ignore", under="ignore", divide="ignore"):
            if "generator" in comp.fe:
                from cmsgen.fe.generators import build_generated

                fe = build_generated(comp.fe, where, materials=structure.materials,
                                     sections=structure.sections)
            else:
                from cmsgen.fe.io import load_imported

                fe = load_imported(comp.fe, comp.base_dir, where)
    except InputError as exc:
        raise exc.at(file=structure.path, key=where) from None
    except (ModelError, ArithmeticError) as exc:  # overflow, or a degenerate element
        raise InputError(f"cannot build the FE model: {' '.join(str(exc).split())} (a length, "
                         "material or section value out of range?)", file=structure.path,
                         key=where) from None
    for name, a in (("K", fe.stiffness), ("M", fe.mass)):
        bad = int(np.count_nonzero(~np.isfinite(a.data)))
        if bad:
            raise InputError(f"{name} has {bad} non-finite entr{'y' if bad == 1 else 'ies'} "
                             "(overflow: a material or section value too large?)",
                             file=structure.path, key=where)
    return fe


def estimated_dofs(structure: Structure, name: str) -> int | None:
    """The DOFs component ``name``'s FE model will have, known before it is built: from the
    generator's layout for a generated component, None for one read from files (their size
    is known only once read).

    Examples
    --------
    >>> from pathlib import Path
    >>> from cmsgen.model.loader import load_structure
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "platform_with_panels.toml")
    >>> estimated_dofs(s, "panel") == build_component(s, "panel").n_dof
    True
    """
    comp = structure.components[name]
    if "generator" not in comp.fe:
        return None
    from cmsgen.fe.generators import count_generated_dofs

    return count_generated_dofs(comp.fe, join(join("component", name), "fe"))


def build_components(structure: Structure) -> dict[str, FEModel]:
    """FE models of every component definition that an instance uses, keyed by name.

    Node ids referenced by the structure are checked (:func:`check_nodes`).

    Examples
    --------
    Two instances of ``bar`` share one model; the unused ``spare`` is not built:

    >>> from pathlib import Path
    >>> from cmsgen.model.loader import parse_structure
    >>> beam = {"generator": "beam", "length": 2.0, "elements": 2,
    ...         "material": {"E": 7e10, "rho": 1000.0},
    ...         "section": {"type": "general", "A": 1e-3, "Iy": 1e-8, "Iz": 1e-8, "J": 2e-8}}
    >>> arm = {"component": "bar", "parent": "hub", "parent_node": 3, "node": 1}
    >>> s = parse_structure({"name": "demo", "root": "hub",
    ...                      "component": {"hub": {"fe": beam}, "bar": {"fe": beam},
    ...                                    "spare": {"fe": beam}},
    ...                      "attach": [{"name": "a1", **arm}, {"name": "a2", **arm}]},
    ...                     Path("."))
    >>> fes = build_components(s)
    >>> s.instances, sorted(fes), fes["bar"].n_dof
    (('hub', 'a1', 'a2'), ['bar', 'hub'], 18)
    """
    used = {structure.root, *(a.component for a in structure.attachments)}
    fes = {name: build_component(structure, name) for name in structure.components
           if name in used}
    check_nodes(structure, fes)
    return fes


def instance_fe(structure: Structure, fes: Mapping[str, FEModel], instance: str) -> FEModel:
    """The FE model of one instance: its component's model, its spiders
    (:mod:`cmsgen.model.spiders`) and its payloads' mass (II-4).

    See Also
    --------
    cmsgen.assembly.global_fe.assemble_global

    Examples
    --------
    A 1 kg payload on the tip of a 2 kg beam: the instance's rigid-body mass (II-4) is 3 kg,
    the shared component model keeps 2 kg.

    >>> from pathlib import Path
    >>> from cmsgen.model.loader import parse_structure
    >>> beam = {"generator": "beam", "length": 2.0, "elements": 2,
    ...         "material": {"E": 7e10, "rho": 1000.0},
    ...         "section": {"type": "general", "A": 1e-3, "Iy": 1e-8, "Iz": 1e-8, "J": 2e-8}}
    >>> s = parse_structure({"name": "demo", "root": "hub", "component": {"hub": {"fe": beam}},
    ...                      "payload": [{"instance": "hub", "node": 3, "mass": 1.0}]},
    ...                     Path("."))
    >>> from cmsgen.fe.rigid import rigid_body_mass
    >>> fes = build_components(s)
    >>> fe = instance_fe(s, fes, "hub")
    >>> [round(float(rigid_body_mass(f.mass, f.coords, np.zeros(3))[0, 0]), 9)
    ...  for f in (fe, fes["hub"])]
    [3.0, 2.0]
    >>> fe.source.endswith("+ payloads"), abs(fe.mass - fe.mass.T).max() == 0
    (True, True)
    """
    return _with_payloads(_spidered(structure, fes, instance), structure.payloads_on(instance))


def modes_fe(structure: Structure, fes: Mapping[str, FEModel], instance: str,
             mode_set: str | None = None) -> FEModel:
    """The FE model of one instance as its component-mode eigenproblems see it (those of
    ``mode_set``; default its component's ``modes.set``).

    Its component's model plus the payloads with ``in_modes = true``; with the
    loaded-interface set (``modes.set = "loaded"``) every payload, whose rigid-body inertia
    at its node is the appended load that set is about. A payload left out here still enters
    the synthesis through :func:`instance_fe` (the projected mass, section V-3) and the
    global FE model.

    Examples
    --------
    The 1 kg payload of the :func:`instance_fe` example, appended in the synthesis only:

    >>> from pathlib import Path
    >>> from cmsgen.model.loader import parse_structure
    >>> beam = {"generator": "beam", "length": 2.0, "elements": 2,
    ...         "material": {"E": 7e10, "rho": 1000.0},
    ...         "section": {"type": "general", "A": 1e-3, "Iy": 1e-8, "Iz": 1e-8, "J": 2e-8}}
    >>> def demo(mode_set):
    ...     return parse_structure({"name": "demo", "root": "hub",
    ...         "component": {"hub": {"fe": beam, "modes": {"set": mode_set}}},
    ...         "payload": [{"instance": "hub", "node": 3, "mass": 1.0, "in_modes": False}]},
    ...         Path("."))
    >>> from cmsgen.fe.rigid import rigid_body_mass
    >>> [round(float(rigid_body_mass(modes_fe(s, build_components(s), "hub").mass,
    ...                              build_components(s)["hub"].coords, np.zeros(3))[0, 0]), 9)
    ...  for s in (demo("free"), demo("loaded"))]
    [2.0, 3.0]
    >>> s = demo("free")
    >>> round(float(modes_fe(s, build_components(s), "hub", "loaded").mass.sum()
    ...             - modes_fe(s, build_components(s), "hub").mass.sum()), 9)
    3.0
    """
    return _with_payloads(_spidered(structure, fes, instance),
                          _modes_payloads(structure, instance, mode_set))


def instance_models(structure: Structure, fes: Mapping[str, FEModel]
                    ) -> tuple[dict[str, FEModel], dict[str, FEModel]]:
    """Both models of every instance, :func:`instance_fe` and :func:`modes_fe`, with each
    instance's spiders applied once (and one object for both where every payload is in its
    modes).

    Examples
    --------
    >>> from pathlib import Path
    >>> from cmsgen.model.loader import load_structure
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "platform_with_panels.toml")
    >>> models, eigen = instance_models(s, build_components(s))
    >>> all(models[i] is eigen[i] for i in s.instances)      # its payload is in its modes
    True
    """
    models, eigen = {}, {}
    for inst in structure.instances:
        models[inst], eigen[inst] = instance_model_pair(structure, fes, inst)
    return models, eigen


def instance_model_pair(structure: Structure, fes: Mapping[str, FEModel], instance: str
                        ) -> tuple[FEModel, FEModel]:
    """:func:`instance_fe` and :func:`modes_fe` of one instance, its spiders applied once
    (one object for both where every payload is in its modes). ``fes`` needs only the
    instance's component.

    Examples
    --------
    >>> from pathlib import Path
    >>> from cmsgen.model.loader import load_structure
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "platform_with_panels.toml")
    >>> fe, eig = instance_model_pair(s, {"platform": build_component(s, "platform")},
    ...                               "platform")
    >>> fe is eig
    True
    """
    base = _spidered(structure, fes, instance)
    every = structure.payloads_on(instance)
    in_modes = _modes_payloads(structure, instance)
    model = _with_payloads(base, every)
    return model, (model if len(in_modes) == len(every) else _with_payloads(base, in_modes))


def _modes_payloads(structure: Structure, instance: str, mode_set: str | None = None
                    ) -> tuple:
    """The payloads of ``instance`` the eigenproblems of ``mode_set`` (default its own set)
    see (all of them for the loaded set)."""
    payloads = structure.payloads_on(instance)
    mode_set = structure.component_of(instance).modes.set if mode_set is None else mode_set
    if mode_set != "loaded":
        payloads = tuple(p for p in payloads if p.in_modes)
    return payloads


def _spidered(structure: Structure, fes: Mapping[str, FEModel], instance: str) -> FEModel:
    """The component's model of ``instance`` with the instance's spiders applied."""
    from cmsgen.model.spiders import apply_spiders, instance_spiders

    fe = fes[structure.component_of(instance).name]
    spiders = instance_spiders(structure, instance)
    return apply_spiders(fe, spiders, structure.path) if spiders else fe


def _with_payloads(fe: FEModel, payloads) -> FEModel:
    if not payloads:
        return fe
    rows, cols, vals = [], [], []
    for p in payloads:
        dofs = fe.node_dofs(p.node)
        r, c = np.meshgrid(dofs, dofs, indexing="ij")
        rows.append(r.ravel())
        cols.append(c.ravel())
        vals.append(p.mass_matrix().ravel())
    extra = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                          shape=fe.mass.shape)
    return fe.with_matrices(mass=fe.mass + extra, source=f"{fe.source} + payloads")
