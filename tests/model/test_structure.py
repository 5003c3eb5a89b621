"""The model objects are read-only all the way down, and still pickle (Dask workers)."""

from __future__ import annotations

import pickle
from pathlib import Path

import pytest

from cmsgen import api
from cmsgen.model.loader import parse_structure

BEAM = {"generator": "beam", "length": 2.0, "elements": 4, "material": "al", "section": "s",
        "direction": [1, 0, 0]}
TABLE = {"name": "b", "root": "a",
         "material": {"al": {"E": 7e10, "rho": 2700.0, "nu": 0.3}},
         "section": {"s": {"type": "circular_tube", "outer_diameter": 0.05,
                           "thickness": 0.002}},
         "component": {"a": {"fe": BEAM, "modes": {"set": "free", "normal": 4}}}}


@pytest.fixture
def beam():
    return parse_structure(TABLE, Path("."))


def _set_material(s):
    s.materials["al"]["E"] = 7e9


def _set_fe(s):
    s.components["a"].fe["length"] = 3.0


def _set_section(s):
    s.sections["s"]["thickness"] = 0.01


def _append_list(s):
    s.components["a"].fe["direction"].append(0)


def _set_list_item(s):
    s.components["a"].fe["direction"][0] = 0


# (id, mutation): each would change the structure's frequencies behind its back
MUTATIONS = [("material", _set_material), ("fe", _set_fe), ("section", _set_section),
             ("fe-list-append", _append_list), ("fe-list-item", _set_list_item)]


@pytest.mark.parametrize("mutate", [m for _, m in MUTATIONS], ids=[i for i, _ in MUTATIONS])
def test_nested_tables_are_read_only(beam, mutate):
    with pytest.raises((TypeError, AttributeError)):
        mutate(beam)


def test_frequencies_unchanged_by_an_attempted_change(beam):
    before = api.eig(beam, 8).cms_hz
    with pytest.raises(TypeError):
        _set_material(beam)
    assert (api.eig(beam, 8).cms_hz == before).all()


def test_read_only_structure_pickles_to_an_equal_one(beam):
    back = pickle.loads(pickle.dumps(beam))
    assert back == beam and back.components["a"].fe["direction"] == (1, 0, 0)
    with pytest.raises(TypeError):
        back.materials["al"]["E"] = 1.0


def test_caller_table_is_copied_not_frozen_in_place():
    table = {**TABLE, "component": {"a": {"fe": dict(BEAM), "modes": {"set": "free"}}}}
    parse_structure(table, Path("."))
    table["component"]["a"]["fe"]["length"] = 5.0      # the caller's own dict stays a dict
    assert table["component"]["a"]["fe"]["length"] == 5.0
