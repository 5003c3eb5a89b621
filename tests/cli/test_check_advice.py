"""``cmsgen check`` advises on a mode set that runs but represents the structure poorly: the
fixed set on a component with appendages (Table II-3; the thesis's VII-27 is its cost)."""

from __future__ import annotations

import json

import pytest

from cli.test_bad_input import BASE
from cmsgen.cli.main import main


@pytest.mark.parametrize(("hub_set", "advised"), [("fixed", True), ("constraint", False),
                                                  ("free", False)],
                         ids=["fixed-advised", "constraint-quiet", "free-quiet"])
def test_fixed_set_with_appendages_is_advised_against(tmp_path, capsys, hub_set, advised):
    text = BASE.replace('modes = { set = "fixed", normal = 6 }',
                        f'modes = {{ set = "{hub_set}", normal = 6 }}', 1)
    assert f'set = "{hub_set}", normal = 6' in text
    (tmp_path / "s.toml").write_text(text)
    assert main(["check", str(tmp_path / "s.toml"), "--json"]) == 0
    advice = json.loads(capsys.readouterr().out)["advice"]
    assert bool(advice) == advised
    if advised:
        assert "component.hub.modes" in advice[0] and "arm1 at node 5" in advice[0]
