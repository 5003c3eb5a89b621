"""Mode-set overrides (``--set COMPONENT=SET[:NORMAL]``): a new structure, the file untouched."""

from __future__ import annotations

import pytest

from cmsgen.errors import InputError
from cmsgen.model.component_def import ModeSpec
from cmsgen.model.loader import load_structure
from cmsgen.model.overrides import parse_set_options, with_mode_sets
from cmsgen.synthesis import synthesise

from structures import MODELS

PLATFORM = MODELS / "platform_with_panels.toml"


@pytest.fixture(scope="module")
def platform():
    return load_structure(PLATFORM)


@pytest.mark.parametrize(("overrides", "component", "spec"), [
    ({"platform": "redundant:24"}, "platform", ModeSpec("redundant", 24)),
    ({"platform": "free"}, "platform", ModeSpec("free", 18)),          # the file's count kept
    ({"panel": "loaded:all"}, "panel", ModeSpec("loaded", None)),
    ({"panel": "fixed:0"}, "panel", ModeSpec("fixed", 0)),
    ({"panel": "constraint:6", "platform": "fixed:30"}, "platform", ModeSpec("fixed", 30)),
], ids=["set-and-count", "set-only", "all", "zero", "two"])
def test_with_mode_sets(platform, overrides, component, spec):
    out = with_mode_sets(platform, overrides)
    assert out.components[component].modes == spec
    assert platform.components["platform"].modes == ModeSpec("constraint", 18)   # untouched
    assert platform.components["panel"].modes == ModeSpec("fixed", 12)
    untouched = set(platform.components) - set(overrides)
    assert all(out.components[c] == platform.components[c] for c in untouched)


@pytest.mark.parametrize(("overrides", "message"), [
    ({"panels": "fixed"}, r"no component named 'panels' \(components: panel, platform\)"),
    ({"panel_left": "fixed"}, r"'panel_left' is an instance of component 'panel'"),
    ({"panel": "fixd"}, r"panel=fixd: unknown mode set 'fixd'; sets: free, fixed"),
    ({"panel": "fixed:-1"}, r"count must be an integer ≥ 0 or 'all', got '-1'"),
    ({"panel": "fixed:1.5"}, r"got '1.5'"),
    ({"panel": "fixed:"}, r"got ''"),
], ids=["unknown-component", "instance-name", "unknown-set", "negative", "float", "empty"])
def test_bad_overrides_name_the_parameter(platform, overrides, message):
    with pytest.raises(InputError, match=r"^mode_sets: .*" + message):
        with_mode_sets(platform, overrides)


@pytest.mark.parametrize(("values", "message"), [
    (["panel"], "not of the form COMPONENT=SET"),
    (["=fixed"], "not of the form COMPONENT=SET"),
    (["panel=fixed", "panel=free"], "component 'panel' is given twice"),
], ids=["no-equals", "no-name", "twice"])
def test_parse_set_options_refuses(values, message):
    with pytest.raises(InputError, match=message):
        parse_set_options(values)


def test_every_instance_of_the_component_gets_the_set(platform):
    rm = synthesise(with_mode_sets(platform, {"panel": "constraint:4"}))
    panels = [i for i in platform.instances if i != "platform"]
    assert len(panels) == 4
    for inst in panels:
        ms = rm.blocks[inst].mode_set
        # a panel has one (clamped, 6-DOF) joint: 6 constraint modes + 4 normal modes
        assert (ms.set, ms.kinds.count("normal"), ms.kinds.count("constraint")) == (
            "constraint", 4, 6)
    assert rm.blocks["platform"].mode_set.set == "constraint"
