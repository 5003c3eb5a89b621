"""The joints and the component mode set of every instance of a structure (Table II-3).

Instance ``i`` has at most one inboard joint (its own ``node``, joint axes = its own frame
axes, free axes from its ``[[attach]]``) and one outboard joint per child ``c`` at
``c.parent_node``, whose frame is the child's axes in the parent frame, ``F = C_c``, with the
rigid-body mass of everything appended through it (eq. II-4) about that node in the frame of
``i`` (used by the loaded-interface set):

    M_app = Σ_{d ∈ subtree(c)} B(R_id) Φ_r^(d)(x)ᵀ M_d Φ_r^(d)(x) B(R_id)ᵀ,   B(R) = diag(R, R)

with ``R_id = R_iᵀ R_d`` the rotation of instance d in the frame of i and ``x`` the node's
position in the frame of d. Each term is formed from d's rigid-body mass about its own origin,
``M_0 = Φ_r^(d)(0)ᵀ M_d Φ_r^(d)(0)``, moved to x by ``Φ_r(x) = Φ_r(0) T(x)``,
``T(x) = [[I, [x×]], [0, I]]``: ``Φ_r(x)ᵀ M_d Φ_r(x) = T(x)ᵀ M_0 T(x)``, so an instance's
mass matrix is not needed once its 6 × 6 ``M_0`` is known. The root carries the clamped
nodes as its boundary B.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import scipy.linalg as sla

from cmsgen.assembly.placement import Placement
from cmsgen.errors import InputError, ModeSetError
from cmsgen.fe.model import FEModel
from cmsgen.fe.rigid import rigid_body_mass, skew
from cmsgen.memory import check_memory, dense_bytes
from cmsgen.model.joints import AxisKind
from cmsgen.model.overrides import mode_request_error
from cmsgen.model.structure import Structure
from cmsgen.modes import Interface, ModeSet, ModeSetCache
from cmsgen.modes.eigenproblem import GIVEN, EigenCounts, eigenproblem_counts
from cmsgen.modes.given import check_given
from cmsgen.modes.normal import ALL_LIMIT, DENSE_LIMIT
from cmsgen.runtime.cluster import Runner
from cmsgen.synthesis.reductions import ReductionSpec, reduce_specs

__all__ = ["appended_mass", "check_mode_count", "check_mode_counts", "instance_interfaces",
           "instance_mode_sets", "subtree"]


def subtree(structure: Structure, instance: str) -> tuple[str, ...]:
    """``instance`` and all its descendants, parents first.

    Examples
    --------
    >>> from cmsgen.model.loader import load_structure
    >>> from pathlib import Path
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "platform_with_panels.toml")
    >>> subtree(s, "platform")
    ('platform', 'panel_left', 'panel_right', 'panel_left_down', 'panel_right_down')
    """
    out = [instance]
    for a in structure.attachments:            # parents come before children
        if a.parent in out:
            out.append(a.name)
    return tuple(out)


def appended_mass(structure: Structure, models: Mapping[str, FEModel],
                  placements: Mapping[str, Placement], parent: str, child: str,
                  rigid: Mapping[str, np.ndarray] | None = None) -> np.ndarray:
    """Rigid-body mass (6, 6) of the subtree of ``child`` about its parent node, in the frame
    of ``parent`` (module docstring; eq. II-4).

    ``rigid`` (instance → its ``M_0``, the rigid-body mass about its own origin) replaces the
    mass matrices of ``models``, which then only need their node tables.

    Examples
    --------
    >>> from cmsgen.model.loader import load_structure
    >>> from cmsgen.model.components import build_components, instance_fe
    >>> from cmsgen.assembly.placement import place_instances
    >>> from pathlib import Path
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "platform_with_panels.toml")
    >>> fes = build_components(s)
    >>> models = {i: instance_fe(s, fes, i) for i in s.instances}
    >>> m = appended_mass(s, models, place_instances(s, fes), "platform", "panel_left")
    >>> panel = models["panel_left"]                 # translational block = panel mass
    >>> bool(np.isclose(m[0, 0], rigid_body_mass(panel.mass, panel.coords)[0, 0]))
    True
    """
    att = structure.attachment(child)
    pp = placements[parent]
    fe_p = models[parent]
    node_root = pp.to_root(fe_p.coords[fe_p.node_index(att.parent_node)][None, :])[0]
    total = np.zeros((6, 6))
    for d in subtree(structure, child):
        pd = placements[d]
        x = pd.rotation.T @ (node_root - pd.origin)
        rel = pp.rotation.T @ pd.rotation
        b = sla.block_diag(rel, rel)
        m0 = (rigid_body_mass(models[d].mass, models[d].coords, np.zeros(3)) if rigid is None
              else rigid[d])
        t = np.eye(6)
        t[0:3, 3:6] = skew(x)
        total += b @ (t.T @ m0 @ t) @ b.T
    return 0.5 * (total + total.T)


def instance_interfaces(structure: Structure, models: Mapping[str, FEModel],
                        placements: Mapping[str, Placement], instance: str,
                        rigid: Mapping[str, np.ndarray] | None = None
                        ) -> tuple[list[Interface], list[int]]:
    """Joints (inboard first) and boundary node ids of one instance (module docstring).

    ``rigid``: the descendants' rigid-body masses about their origins (:func:`appended_mass`).

    Examples
    --------
    >>> from cmsgen.model.loader import load_structure
    >>> from cmsgen.model.components import build_components, instance_fe
    >>> from cmsgen.assembly.placement import place_instances
    >>> from pathlib import Path
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "platform_with_panels.toml")
    >>> fes = build_components(s)
    >>> models = {i: instance_fe(s, fes, i) for i in s.instances}
    >>> js, b = instance_interfaces(s, models, place_instances(s, fes), "platform")
    >>> [(j.node, j.inboard, j.joint_type) for j in js][:2], len(js), b
    ([(41, False, 'clamped'), (42, False, 'clamped')], 4, [])
    """
    joints: list[Interface] = []
    if instance != structure.root:
        a = structure.attachment(instance)
        joints.append(Interface(a.node, np.eye(3), a.locked, inboard=True,
                                driven=tuple(k is AxisKind.DRIVEN for k in a.axes)))
    for c in structure.children(instance):
        joints.append(Interface(c.parent_node, c.orientation.matrix(), c.locked, inboard=False,
                                appended_mass=appended_mass(structure, models, placements,
                                                            instance, c.name, rigid)))
    boundary = list(structure.clamped) if instance == structure.root else []
    return joints, boundary


def check_mode_counts(structure: Structure, models: Mapping[str, FEModel],
                      placements: Mapping[str, Placement],
                      eigen_models: Mapping[str, FEModel] | None = None
                      ) -> dict[str, EigenCounts | None]:
    """Refuse a component whose mode set cannot be formed as its ``modes`` table asks; return
    the sizes of each instance's reduction (:func:`check_mode_count`).

    For every instance the normal modes requested must not exceed those of its mode set's
    eigenproblem (:func:`~cmsgen.modes.eigenproblem.normal_capacity`: its DOFs minus its zero
    modes); no eigen-solution is computed. Raises :class:`~cmsgen.errors.InputError` naming the
    file and ``component.NAME.modes.normal`` with the maximum (or ``component.NAME.modes``
    when the set itself cannot be formed).

    ``models`` (every payload folded in) give the joints' appended masses; ``eigen_models``
    (default ``models``) the eigenproblems (:func:`~cmsgen.model.components.modes_fe`): a
    payload appended in the synthesis only gives DOFs mass there, not in the eigenproblem,
    whose massless DOFs are condensed and have no mode.

    Examples
    --------
    >>> import dataclasses
    >>> from cmsgen.model.loader import load_structure
    >>> from cmsgen.model.components import build_components, instance_fe
    >>> from cmsgen.assembly.placement import place_instances
    >>> from pathlib import Path
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "timoshenko_beam.toml")
    >>> fes = build_components(s)
    >>> models = {i: instance_fe(s, fes, i) for i in s.instances}
    >>> check_mode_counts(s, models, place_instances(s, fes))
    {'beam': EigenCounts(order=240, normal=240, static=0)}
    >>> c = s.components[s.root]
    >>> big = dataclasses.replace(c, modes=dataclasses.replace(c.modes, normal=10**6))
    >>> s2 = dataclasses.replace(s, components={**s.components, s.root: big})
    >>> check_mode_counts(s2, models, place_instances(s2, fes))  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: ...: component.beam.modes.normal: 1000000 normal modes asked, ...
    """
    eigen = models if eigen_models is None else eigen_models
    counts = {}
    for inst in structure.instances:
        joints, boundary = instance_interfaces(structure, models, placements, inst)
        counts[inst] = check_mode_count(structure, inst, eigen[inst], joints, boundary)
    return counts


def check_mode_count(structure: Structure, inst: str, model: FEModel,
                     joints: list[Interface], boundary: list[int]) -> EigenCounts | None:
    """:func:`check_mode_counts` for one instance, the FE model of its eigenproblems
    (:func:`~cmsgen.model.components.modes_fe`) and its interfaces given; the sizes of the
    reduction it checked (None for a ``given`` component, whose modes are kept).

    Examples
    --------
    >>> from cmsgen.model.loader import load_structure
    >>> from cmsgen.model.components import build_components, instance_fe
    >>> from pathlib import Path
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "timoshenko_beam.toml")
    >>> check_mode_count(s, s.root, instance_fe(s, build_components(s), s.root), [], [])
    EigenCounts(order=246, normal=240, static=0)
    """
    comp = structure.component_of(inst)
    spec = comp.modes
    if spec.set == GIVEN:               # already reduced: its modal coordinates are kept
        try:
            check_given(model, joints, boundary)
        except ModeSetError as exc:
            raise mode_request_error(structure, comp.name, f"instance {inst!r}: {exc}") from None
        return None
    try:
        counts = eigenproblem_counts(model, joints, boundary, spec.set, spec.imaginary)
        most = counts.normal
    except ModeSetError as exc:
        raise mode_request_error(structure, comp.name, f"the {spec.set} set of instance "
                                 f"{inst!r} cannot be formed: {exc}") from None
    if spec.normal is not None and spec.normal > most:
        has = (f"has at most {most} (its DOFs minus its zero-frequency modes)" if most > 0 else
               "has none: its DOFs are held, zero-frequency or massless (M zero?)")
        raise mode_request_error(structure, comp.name, f"{spec.normal} normal modes asked, "
                                 f"but the {spec.set}-interface eigenproblem of instance "
                                 f"{inst!r} {has}", count=True)
    n = model.n_dof
    if spec.normal is None and n > ALL_LIMIT:
        raise mode_request_error(structure, comp.name, f'"all" normal modes of instance '
                                 f"{inst!r} need a dense solve of its {n} DOFs (limit "
                                 f"{ALL_LIMIT}): give a number of modes", count=True)
    want = most if spec.normal is None else spec.normal
    dense = n <= DENSE_LIMIT or spec.normal is None or 2 * want >= n
    # dense: K, M and the eigenvectors (n, n); Lanczos: a basis of about 2·want vectors
    try:
        check_memory(3 * dense_bytes(n, n) if dense else 3 * dense_bytes(n, 2 * want + 1),
                     f"{want} normal modes of instance {inst!r} ({n} DOFs)")
    except InputError as exc:
        raise mode_request_error(structure, comp.name, exc.message, count=True) from None
    return counts


def instance_mode_sets(structure: Structure, models: Mapping[str, FEModel],
                       placements: Mapping[str, Placement],
                       cache: ModeSetCache | None = None, *,
                       eigen_models: Mapping[str, FEModel] | None = None,
                       runner: Runner | None = None) -> dict[str, ModeSet]:
    """The mode set of every instance, as its component's ``modes`` table asks.

    ``models`` (every payload folded in, :func:`~cmsgen.model.components.instance_fe`) give
    the appended masses; ``eigen_models`` (default ``models``) the models whose eigenproblems
    give the modes (:func:`~cmsgen.model.components.modes_fe`: payloads appended in the
    synthesis only are left out).

    Identical instances (same FE model, joints and request) share one reduction through
    ``cache`` (a fresh in-memory :class:`~cmsgen.modes.ModeSetCache` if not given); the
    distinct reductions are tasks of ``runner`` (:mod:`cmsgen.synthesis.reductions`; in this
    process when None).

    Examples
    --------
    >>> from cmsgen.model.loader import load_structure
    >>> from cmsgen.model.components import build_components, instance_fe
    >>> from cmsgen.assembly.placement import place_instances
    >>> from pathlib import Path
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "platform_with_panels.toml")
    >>> fes = build_components(s)
    >>> models = {i: instance_fe(s, fes, i) for i in s.instances}
    >>> sets = instance_mode_sets(s, models, place_instances(s, fes))
    >>> sets["panel_left"].n_modes, sets["panel_left"] is sets["panel_right"]
    (12, True)
    """
    eigen = models if eigen_models is None else eigen_models
    check_mode_counts(structure, models, placements, eigen)
    cache = ModeSetCache() if cache is None else cache
    specs = []
    for inst in structure.instances:
        joints, boundary = instance_interfaces(structure, models, placements, inst)
        specs.append(ReductionSpec.of(structure, inst, eigen[inst], joints, boundary))
    return reduce_specs(specs, eigen, cache, runner)
