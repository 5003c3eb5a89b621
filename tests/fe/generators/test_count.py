"""``count_nodes`` of every generator (the size known before a component is built, for the
automatic choice of workers) against the model it builds."""

from __future__ import annotations

import pytest

from cmsgen.fe.generators import build_generated, count_generated_dofs
from cmsgen.model.components import build_component, estimated_dofs
from cmsgen.model.loader import load_structure

from structures import MODELS

MAT = {"E": 7.2e10, "rho": 2700.0}
TUBE = {"type": "circular_tube", "outer_diameter": 0.05, "thickness": 0.002}
TRUSS = {"generator": "spaceframe", "length": 6.0, "width": 1.0, "height": 1.0, "bays": 5,
         "material": MAT, "section": TUBE}

SPECS = {
    "beam": {"generator": "beam", "length": 2.0, "elements": 7, "material": MAT,
             "section": TUBE},
    "spaceframe": TRUSS,
    "spaceframe-subdivided-both-centres": {**TRUSS, "subdivisions": 3, "centre_nodes": "both"},
    "spaceframe-parallel-section-diagonals": {**TRUSS, "diagonal_pattern": "parallel",
                                              "section_diagonals": True, "subdivisions": 2},
    "panel-spine": {"generator": "panel", "layout": "spine", "length": 6.0, "nx": 9,
                    "material": MAT, "section": TUBE},
    "panel-grid-subdivided": {"generator": "panel", "length": 6.0, "width": 2.0, "nx": 5,
                              "ny": 4, "subdivisions": 3, "material": MAT,
                              "spar_section": TUBE, "rib_section": TUBE},
    "solid_block": {"generator": "solid_block", "size": [2.0, 1.0, 0.5],
                    "elements": [4, 2, 3], "material": {"E": 1e6, "rho": 10.0}},
}


@pytest.mark.parametrize("spec", list(SPECS.values()), ids=list(SPECS))
def test_counted_dofs_are_the_built_ones(spec):
    assert count_generated_dofs(spec, "component.c.fe") == build_generated(
        spec, "component.c.fe").n_dof


BUNDLED = sorted(MODELS.rglob("*.toml"))


@pytest.mark.parametrize("path", BUNDLED, ids=[str(p.relative_to(MODELS)) for p in BUNDLED])
def test_every_bundled_component_is_estimated_exactly_or_unknown(path):
    """Generated components: the estimate is the built model's size; read from files: None
    (known only once read)."""
    s = load_structure(path)
    for name, comp in s.components.items():
        want = build_component(s, name).n_dof if "generator" in comp.fe else None
        assert estimated_dofs(s, name) == want, name


def test_an_invalid_table_is_not_estimated():
    """The build reports what is wrong; the estimate only declines."""
    assert count_generated_dofs({**SPECS["beam"], "elements": 0}, "component.c.fe") is None
    assert count_generated_dofs({"generator": "bean"}, "component.c.fe") is None
