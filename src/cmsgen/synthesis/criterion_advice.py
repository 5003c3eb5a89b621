"""The mode-set recommendation that goes with the local-deformation class (sections VII-3-4,
VII-7), for a component that carries appendages.

Such a component is never recommended the fixed set: it holds the nodes its appendages join
still in every mode (:func:`~cmsgen.synthesis.mode_advice.mode_set_advice`, Table VII-27). The
constraint set is recommended at every class (or the redundant-constraint set for a
statically indeterminate component): its static modes carry the interface deformation, so a
low class needs only a few normal modes (section VII-7). The count:

    N_rec = N          (low, medium),      N_rec = 2 N        (high: "about twice as many")

with N the component's ``modes.normal``; ``"all"`` stays ``"all"`` (there is no more to
add); for ``0`` (no normal mode) N is the number of modes the criterion compared
(``--modes``), the band it judged. A count above what the constraint set's eigenproblem has
(:func:`constraint_capacity`) is ``"all"``.
"""

from __future__ import annotations

from collections.abc import Mapping

from cmsgen.errors import ModeSetError
from cmsgen.fe.model import FEModel
from cmsgen.model.structure import Structure

__all__ = ["ADVICE", "constraint_capacity", "recommended_normal"]

ADVICE = {
    "low": ("constraint modes (or redundant-constraint modes for a statically indeterminate "
            "component) with a few fixed-interface normal modes are adequate (section VII-7): "
            "keep the modes below about twice the highest frequency of interest; a fixed set "
            "would hold the appendages' joints still"),
    "medium": ("use constraint modes (or redundant-constraint modes for a statically "
               "indeterminate component) with fixed-interface normal modes"),
    "high": ("use constraint or redundant-constraint modes with fixed-interface normal modes "
             "and increase the number of normal modes (about twice as many); avoid free- and "
             "fixed-interface sets"),
}


def recommended_normal(level: str, normal: int | None, compared: int,
                       most: int | None = None) -> int | str:
    """The recommended number of normal modes (module docstring) for the class ``level``,
    the component's ``modes.normal`` (None: all), ``compared`` modes of the criterion and
    ``most`` normal modes of the recommended set (None: not known).

    Examples
    --------
    >>> recommended_normal("high", 6, 12), recommended_normal("low", 6, 12)
    (12, 6)
    >>> recommended_normal("high", None, 12), recommended_normal("high", 0, 12)
    ('all', 24)
    >>> recommended_normal("medium", 0, 8), recommended_normal("high", 6, 12, most=10)
    (8, 'all')
    """
    if normal is None:
        return "all"
    base = normal if normal > 0 else compared
    n = 2 * base if level == "high" else base
    return "all" if most is not None and n > most else n


def constraint_capacity(structure: Structure, fes: Mapping[str, FEModel],
                        models: Mapping[str, FEModel], placements: Mapping, inst: str
                        ) -> int | None:
    """The most normal modes of the constraint set of ``inst`` (its eigenproblem's DOFs
    less its zero modes; None if that set cannot be formed, e.g. a given component). ``fes``
    the component models, ``models`` the instance models (for the appended masses).

    Examples
    --------
    >>> from pathlib import Path
    >>> from cmsgen.assembly.placement import place_instances
    >>> from cmsgen.model.components import build_components, instance_fe
    >>> from cmsgen.model.loader import load_structure
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "platform_with_panels.toml")
    >>> fes = build_components(s)
    >>> models = {i: instance_fe(s, fes, i) for i in s.instances}
    >>> constraint_capacity(s, fes, models, place_instances(s, fes), "platform") > 0
    True
    """
    from cmsgen.model.components import modes_fe
    from cmsgen.modes.eigenproblem import normal_capacity
    from cmsgen.synthesis.modesets import instance_interfaces

    joints, boundary = instance_interfaces(structure, models, placements, inst)
    spec = structure.component_of(inst).modes
    imaginary = spec.imaginary if spec.set == "constraint" else None
    try:
        return normal_capacity(modes_fe(structure, fes, inst, "constraint"), joints, boundary,
                               "constraint", imaginary)
    except ModeSetError:
        return None
