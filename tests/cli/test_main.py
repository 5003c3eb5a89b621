"""The command line: exit statuses, one-line messages, the contract's JSON."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from cmsgen.cli.main import main

from structures import small_tree_toml, two_beam_toml


def run(capsys, *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_fe_eig_json_follows_contract(capsys, write_toml):
    path = write_toml(two_beam_toml())
    code, out, err = run(capsys, "fe-eig", str(path), "--modes", "6", "--json")
    assert code == 0 and err == ""
    data = json.loads(out)
    assert out.count("\n") == 1
    assert {"name", "fe_hz", "dof", "timing_s"} <= set(data)
    assert data["name"] == "two_beams" and len(data["fe_hz"]) == 6
    assert data["fe_hz"] == sorted(data["fe_hz"]) and data["dof"]["fe"] == 120
    assert data["sturm"]["ok"] is True


def test_fe_eig_free_structure_reports_rigid_modes(capsys, write_toml):
    path = write_toml(two_beam_toml(clamped="", free_axes='["z"]'))
    code, out, _ = run(capsys, "fe-eig", str(path), "--modes", "10", "--json")
    hz = np.array(json.loads(out)["fe_hz"])
    assert code == 0 and np.sum(hz < 1e-3) == 7 and hz[7] > 1.0


def test_check_text_and_json(capsys, write_toml):
    path = write_toml(two_beam_toml())
    code, out, _ = run(capsys, "check", str(path))
    assert code == 0 and "two_beams" in out and "ok" in out
    code, out, _ = run(capsys, "check", str(path), "--json")
    data = json.loads(out)
    assert code == 0 and data["dof"]["fe"] == 120 and set(data["components"]) == {"a", "b"}


@pytest.mark.parametrize(("joint", "line"), [
    ('free_axes = ["x"]\ndriven_axes = ["z"]', "free axes x, driven axes z"),
    ('driven_axes = ["y", "z"]', "free axes none, driven axes y,z"),
    ('free_axes = ["x", "z"]', "free axes x,z"),
    ("", "free axes none"),
], ids=["free-and-driven", "driven-only", "free-only", "locked"])
def test_check_names_the_joint_axes(capsys, write_toml, joint, line):
    path = write_toml(small_tree_toml(joint=joint))
    code, out, _ = run(capsys, "check", str(path))
    inst = next(x for x in out.splitlines() if x.strip().startswith("instance b1"))
    assert code == 0 and inst.endswith(line)


BAD = [
    ("missing-file", lambda p: [str(p.parent / "none.toml")], "none.toml: file not found"),
    ("bad-key", None, "attach[0].parent_node: node 99 is not a node of parent 'a'"),
    ("too-many-modes", lambda p: [str(p), "--modes", "500"], "--modes"),
]


COMBOS = [(c, *b[1:]) for b in BAD for c in ("fe-eig", "check") if c == "fe-eig" or
          b[0] != "too-many-modes"]
IDS = [f"{c}-{b[0]}" for b in BAD for c in ("fe-eig", "check") if c == "fe-eig" or
       b[0] != "too-many-modes"]


@pytest.mark.parametrize(("command", "argv", "fragment"), COMBOS, ids=IDS)
def test_bad_input_exit_2_one_line(capsys, write_toml, command, argv, fragment):
    text = two_beam_toml()
    if argv is None:
        text = text.replace("parent_node = 11", "parent_node = 99")
    path = write_toml(text)
    args = argv(path) if argv else [str(path)]
    code, out, err = run(capsys, command, *args)
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and fragment in err and "Traceback" not in err


def test_internal_error_exit_1(capsys, write_toml, monkeypatch):
    import cmsgen.api

    def boom(*_a, **_k):
        raise RuntimeError("kaput")

    monkeypatch.setattr(cmsgen.api, "fe_eig", boom)
    code, _out, err = run(capsys, "fe-eig", str(write_toml(two_beam_toml())))
    assert code == 1 and "internal error" in err and "Traceback" not in err


def test_usage_error_exit_2(capsys):
    with pytest.raises(SystemExit) as info:
        main(["fe-eig"])
    assert info.value.code == 2


def test_console_script_runs(write_toml):
    path = write_toml(two_beam_toml())
    proc = subprocess.run([sys.executable, "-m", "cmsgen.cli.main", "fe-eig", str(path),
                           "--modes", "3", "--json"], capture_output=True, text=True, check=False)
    assert proc.returncode == 0, proc.stderr
    assert len(json.loads(proc.stdout)["fe_hz"]) == 3


def test_eig_cache_skips_reductions_on_second_run(capsys, tmp_path):
    from structures import MODELS

    path = MODELS / "platform_with_panels.toml"
    runs = []
    for _ in range(2):
        assert main(["eig", str(path), "--modes", "8", "--cache", str(tmp_path / "c"),
                     "--json"]) == 0
        runs.append(json.loads(capsys.readouterr().out))
    assert runs[0]["reductions"] == {"done": 2, "reused": 3}     # four panels share one set
    assert runs[1]["reductions"] == {"done": 0, "reused": 5}
    assert runs[0]["cms_hz"] == runs[1]["cms_hz"]


FREE_PANEL = """
name = "freepanel"
root = "platform"
[material.al]
E = 7.2e10
rho = 2700.0
[section.tube]
type = "circular_tube"
outer_diameter = 0.1
thickness = 0.005
[component.platform]
fe = { generator = "beam", length = 4.0, elements = 8, material = "al", section = "tube" }
modes = { set = "free", normal = 8 }
[component.panel]
fe = { generator = "beam", length = 2.0, elements = 8, material = "al", section = "tube" }
modes = { set = "fixed", normal = 6 }
[[attach]]
name = "p1"
component = "panel"
parent = "platform"
parent_node = 5
node = 1
orientation = { sequence = "zyx", angles = [90, 0, 0] }
free_axes = ["y"]
"""


@pytest.mark.parametrize("method", ["I", "II", "III"])
def test_eig_methods_run_with_rigid_count(capsys, write_toml, method):
    path = write_toml(FREE_PANEL)
    assert main(["eig", str(path), "--modes", "10", "--method", method, "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["method"] == method and data["n_rigid"] == 7
    hz = np.array(data["cms_hz"])
    assert np.all(hz[:7] < 1e-3) and hz[7] > 1.0


def test_eig_at_equals_model_d_of_the_turned_structure(capsys, write_toml):
    """--at p1:y=90 (symbolic linearisation) = model D re-synthesised with the attachment's
    nominal orientation turned by 90° about its own y."""
    turned = FREE_PANEL.replace("angles = [90, 0, 0]", "angles = [90, 90, 0]")
    assert main(["eig", str(write_toml(FREE_PANEL, "a.toml")), "--modes", "12",
                 "--at", "p1:y=90", "--json"]) == 0
    at = np.array(json.loads(capsys.readouterr().out)["cms_hz"])
    assert main(["eig", str(write_toml(turned, "b.toml")), "--modes", "12", "--json"]) == 0
    ref = np.array(json.loads(capsys.readouterr().out)["cms_hz"])
    np.testing.assert_allclose(at[7:], ref[7:], rtol=1e-8)


@pytest.mark.parametrize(("at", "fragment"), [("p1:x=90", "locked"),
                                              ("q:y=1", "no attachment named"),
                                              ("p1:y", "NAME:AXIS=DEG")],
                         ids=["locked-axis", "unknown-attachment", "malformed"])
def test_eig_bad_at_exit_2(capsys, write_toml, at, fragment):
    assert main(["eig", str(write_toml(FREE_PANEL)), "--at", at]) == 2
    err = capsys.readouterr().err
    assert "--at" in err and fragment in err and err.count("\n") == 1


def test_atomic_write_failure_leaves_nothing_and_success_has_usual_mode(tmp_path):
    import os

    from cmsgen.cli.output import atomic_write

    target = tmp_path / "out.csv"

    def fail(p):
        p.write_text("half")
        raise RuntimeError("disk full")

    with pytest.raises(RuntimeError):
        atomic_write(target, fail)
    assert not target.exists() and list(tmp_path.iterdir()) == []
    atomic_write(target, lambda p: p.write_text("ok"))
    mask = os.umask(0)
    os.umask(mask)
    assert target.read_text() == "ok" and (target.stat().st_mode & 0o777) == 0o666 & ~mask


def _sub_commands() -> dict:
    import argparse

    from cmsgen.cli.main import build_parser

    sub = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    return dict(sub.choices)


@pytest.mark.parametrize("command", sorted(_sub_commands()))
def test_every_option_has_help(command):
    """Every argument of every sub-command says what it is in ``--help`` (frf's --fmin,
    --fmax, --points, --force, --response, --quantity and -o of ss, codegen and fmu had
    none: the unit Hz was stated nowhere)."""
    import argparse

    bare = [a.option_strings or [a.dest] for a in _sub_commands()[command]._actions
            if not isinstance(a, argparse._HelpAction)
            and (not a.help or a.help == argparse.SUPPRESS)]
    assert bare == []


def test_frf_help_states_the_frequency_unit(capsys):
    with pytest.raises(SystemExit):
        main(["frf", "--help"])
    out = " ".join(capsys.readouterr().out.split())
    assert "--fmin HZ lowest frequency of the sweep (Hz" in out
    assert "--fmax HZ highest frequency of the sweep (Hz" in out


def test_check_reports_a_component_no_instance_uses(capsys, write_toml):
    """The other commands warn that an unused component is 'checked only by cmsgen check';
    check built it but said nothing of it. It is now checked as the others and listed as
    unused, outside the assembly (its DOFs are not in the global model)."""
    spare = ('[component.spare]\nfe = { generator = "beam", length = 1.0, elements = 2, '
             'material = "al", section = "tube" }\n')
    path = write_toml(small_tree_toml(joint="") + spare)
    code, out, _ = run(capsys, "check", str(path))
    line = next(x for x in out.splitlines() if x.strip().startswith("component spare:"))
    assert code == 0 and line.endswith("no instance uses it (checked, not assembled)")
    code, out, _ = run(capsys, "check", str(path), "--json")
    data = json.loads(out)
    assert code == 0 and data["ok"] and data["components"]["spare"]["used"] is False
    assert data["components"]["a"]["used"] is True and data["dof"]["fe"] == 42
