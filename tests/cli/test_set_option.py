"""``--set COMPONENT=SET[:NORMAL]`` on eig, sweep, frf, equations: same as editing the file;
exit 2."""

from __future__ import annotations

import json

import numpy as np
import pytest

from cmsgen.cli.main import main

from structures import MODELS

PLATFORM = MODELS / "platform_with_panels.toml"


def _json(capsys, argv):
    assert main([str(a) for a in argv]) == 0
    return json.loads(capsys.readouterr().out)


@pytest.fixture
def edited(tmp_path):
    """The platform file with its modes tables edited by hand: the oracle for ``--set``."""
    def make(platform: str, panel: str) -> str:
        text = PLATFORM.read_text()
        text = text.replace('modes = { set = "constraint", normal = 18 }', platform, 1)
        text = text.replace('modes = { set = "fixed", normal = 12 }', panel, 1)
        p = tmp_path / "edited.toml"
        p.write_text(text)
        return str(p)
    return make


def test_eig_set_equals_the_edited_file(capsys, edited):
    out = _json(capsys, ["eig", PLATFORM, "--modes", "16", "--json",
                         "--set", "platform=redundant:24", "--set", "panel=loaded:6"])
    ref = _json(capsys, ["eig", edited('modes = { set = "redundant", normal = 24 }',
                                       'modes = { set = "loaded", normal = 6 }'),
                         "--modes", "16", "--json"])
    assert out["dof"] == ref["dof"] == {"cms": 6 + 6 + 24 + 4 * 6}
    # the same computation on the same matrices: identical to round-off
    np.testing.assert_allclose(out["cms_hz"], ref["cms_hz"], rtol=1e-10, atol=1e-9)
    plain = _json(capsys, ["eig", PLATFORM, "--modes", "16", "--json"])
    assert plain["dof"]["cms"] == 84 and plain["cms_hz"] != out["cms_hz"]


def test_sweep_takes_set(capsys, edited):
    argv = ["--attach", "panel_left", "--axis", "y", "--angles", "0:30:30", "--modes", "10",
            "--json"]
    out = _json(capsys, ["sweep", PLATFORM, *argv, "--set", "panel=free:8"])
    ref = _json(capsys, ["sweep", edited('modes = { set = "constraint", normal = 18 }',
                                         'modes = { set = "free", normal = 8 }'), *argv])
    np.testing.assert_allclose(out["cms_hz"], ref["cms_hz"], rtol=1e-10, atol=1e-9)


def test_equations_set_equals_the_edited_file(capsys, tmp_path):
    """``equations --set`` keeps the modes the file would: 6 rigid + 1 free mode of the
    imported frame, 7 equations, as with the edited file (the README runs its 8)."""
    frame = MODELS / "imported_frame"
    edited = tmp_path / "frame.toml"
    edited.write_text((frame / "imported_frame.toml").read_text().replace(
        'modes = { set = "free", normal = 12 }', 'modes = { set = "free", normal = 1 }'))
    for name in ("K.mtx", "M.mtx", "nodes.csv"):
        (tmp_path / name).symlink_to(frame / name)
    assert main(["equations", str(frame / "imported_frame.toml"), "--latex", "--quiet",
                 "--set", "frame=free:1", "--digits", "2"]) == 0
    out = capsys.readouterr().out
    assert main(["equations", str(edited), "--latex", "--quiet", "--digits", "2"]) == 0
    assert out == capsys.readouterr().out and r"\ddot{q}_{7}" in out
    assert r"\ddot{q}_{8}" not in out


@pytest.mark.parametrize(("value", "message"), [
    ("panelx=fixed", "no component named 'panelx'"),
    ("panel=fixd", "unknown mode set 'fixd'"),
    ("panel=fixed:many", "got 'many'"),
    ("panel", "not of the form COMPONENT=SET[:NORMAL]"),
    ("panel=fixed:5000", "panel=fixed:5000: 5000 normal modes asked, but the fixed-interface "
     "eigenproblem of instance 'panel_"),
], ids=["component", "set", "count", "form", "count-too-large"])
@pytest.mark.parametrize("command", [
    ["eig"], ["sweep", "--attach", "panel_left", "--axis", "y", "--angles", "0:10:10"],
    ["frf", "--force", "panel_left:25:uz", "--response", "panel_left:25:uz", "--fmin", "1",
     "--fmax", "2", "--points", "2"],
    ["equations", "--latex"],
    ["ss", "-o", "never.npz", "--input", "panel_left:25:uz", "--output", "panel_left:25:uz"],
], ids=["eig", "sweep", "frf", "equations", "ss"])
def test_bad_set_is_exit_2_naming_the_option(capsys, monkeypatch, tmp_path, command, value,
                                             message):
    monkeypatch.chdir(tmp_path)                     # ss's -o, never written
    # a count the file did not give is the option's fault (it was blamed on the file's
    # component.panel.modes.normal)
    assert main([command[0], str(PLATFORM), *command[1:], "--set", value]) == 2
    err = capsys.readouterr().err
    assert err.startswith("cmsgen: error: --set: ") and message in err
    assert err.count("\n") == 1
