"""``cmsgen modes FILE --component NAME [--set SET] [--modes N] [--json]``.

Oracles: Table VII-20 (the cantilever panel: the fixed-interface spectrum of the appendage
alone) and, on the clamped beam carrying a payload appended in the synthesis only, the global
FE spectra of the beam with and without the payload (independent assembly and solver).
"""

from __future__ import annotations

import json
import tomllib

import numpy as np
import pytest
import scipy.sparse as sp

from cmsgen.api import DEFAULT_MODES, component_modes, fe_eig
from cmsgen.cli.main import main
from cmsgen.fe.generators import build_generated
from cmsgen.fe.io import write_matrix_market, write_nodes
from cmsgen.model.loader import parse_structure
from thesis_tables import load_table

from structures import BEAM_LIB, MODELS

PLATFORM = MODELS / "platform_with_panels.toml"


def _json(capsys, argv):
    assert main([str(a) for a in argv]) == 0
    return json.loads(capsys.readouterr().out)


def test_json_keys_and_all_three_sets(capsys):
    out = _json(capsys, ["modes", PLATFORM, "--component", "panel", "--modes", "5", "--json"])
    assert set(out) == {"name", "component", "instance", "sets", "dof", "dof_independent",
                        "zero_modes"}
    assert out["zero_modes"] == {"free": 0, "fixed": 0, "loaded": 0}
    assert out["component"] == "panel" and out["instance"] == "panel_left"
    assert list(out["sets"]) == ["free", "fixed", "loaded"] and out["dof"] == 150
    assert out["dof_independent"] == 150
    assert all(len(v) == 5 and v == sorted(v) for v in out["sets"].values())
    # a leaf carries nothing: its loaded interface is its free interface
    np.testing.assert_allclose(out["sets"]["loaded"], out["sets"]["free"], rtol=1e-12)


def test_fixed_panel_is_table_vii_20(capsys):
    out = _json(capsys, ["modes", PLATFORM, "--component", "panel", "--set", "fixed",
                         "--modes", "11", "--json"])
    assert list(out["sets"]) == ["fixed"]
    thesis = load_table("VII-20")["freq_hz"][:11]
    # the panel was sized to this table (models/README.md: within 0.03 %)
    np.testing.assert_allclose(out["sets"]["fixed"], thesis, rtol=5e-4)


def test_loaded_beam_is_the_fe_spectrum_with_the_payload():
    raw = tomllib.loads((MODELS / "timoshenko_beam.toml").read_text())
    raw["payload"] = [{"instance": "beam", "node": 41, "mass": 16.0, "in_modes": False}]
    s = parse_structure(raw, MODELS)
    rep = component_modes(s, "beam", n_modes=12)
    with_payload = fe_eig(s, 12).result.frequencies_hz
    raw.pop("payload")
    bare = fe_eig(parse_structure(raw, MODELS), 12).result.frequencies_hz
    # two shift-invert Lanczos solutions of the same pencil: ~1e-10 relative
    np.testing.assert_allclose(rep.sets["loaded"], with_payload, rtol=1e-8)
    np.testing.assert_allclose(rep.sets["free"], bare, rtol=1e-8)
    np.testing.assert_allclose(rep.sets["fixed"], bare, rtol=1e-8)   # no joint to hold


def test_text_output(capsys):
    assert main(["modes", str(PLATFORM), "--component", "platform", "--modes", "3"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert "free (Hz)" in out[1] and "loaded (Hz)" in out[1] and len(out) == 5


@pytest.mark.parametrize(("argv", "message"), [
    (["--component", "boom"], "--component: no component named 'boom'"),
    # the panel's 150 DOFs less its 6 rigid-body modes: the free set has 144 normal modes
    (["--component", "panel", "--modes", "0"], "--modes: must be between 1 and 144"),
    (["--component", "panel", "--modes", "145"], "--modes: must be between 1 and 144 (the "
                                                 "normal modes of the free-interface"),
    (["--component", "panel", "--set", "constraint"], "invalid choice: 'constraint'"),
], ids=["component", "count", "count-above-the-free-set", "set"])
def test_bad_input_is_exit_2(capsys, argv, message):
    try:
        status = main(["modes", str(PLATFORM), *argv])
    except SystemExit as exc:          # argparse's own refusals exit from the parser
        status = exc.code
    assert status == 2
    assert message in capsys.readouterr().err


#: A clamped 2-element tube (3 nodes, 18 DOFs) carrying a 1-element arm at its tip: every set
#: of the arm has 12 normal modes (18 DOFs, less 6 held or rigid-body ones).
ARM = """\
name = "small"
root = "hub"

[material.al]
E = 7.0e10
rho = 2700.0

[section.tube]
type = "circular_tube"
outer_diameter = 0.05
thickness = 0.002

[component.hub]
fe = {{ generator = "beam", length = 2.0, elements = 2, material = "al", section = "tube" }}
modes = {{ set = "fixed", normal = 3 }}

[component.arm]
fe = {{ generator = "beam", length = 1.0, elements = 2, material = "al", section = "tube" }}
modes = {{ set = "fixed", normal = {normal} }}

[boundary]
clamped = [1]

[[attach]]
name = "arm1"
component = "arm"
parent = "hub"
parent_node = 3
node = 1
"""


@pytest.mark.parametrize(("normal", "count", "warned"), [
    (0, 12, f"12 modes, not the default {DEFAULT_MODES}"),   # keeps none: the default count
    (4, 4, None),                                              # its own count
    (30, 12, "12 modes, not the default 30"),                  # above what each set has
], ids=["normal-0", "normal-4", "normal-above"])
def test_the_default_count_is_the_components_or_the_commands(capsys, tmp_path, normal, count,
                                                             warned):
    """Without --modes: the component's modes.normal, or the default of the other commands
    when that is 0 (the command lists a spectrum; it was refused as '--modes … got 0'); at most
    what each eigenproblem has, with a warning."""
    (tmp_path / "s.toml").write_text(ARM.format(normal=normal))
    assert main(["modes", str(tmp_path / "s.toml"), "--component", "arm", "--json",
                 "--quiet"]) == 0
    captured = capsys.readouterr()
    out = json.loads(captured.out)
    assert [len(v) for v in out["sets"].values()] == [count] * 3
    if warned is None:
        assert captured.err == ""
    else:
        assert captured.err.count(warned) == 3          # one per set
        assert "fixed-interface eigenproblem of 'arm' has only 12" in captured.err


def _hinged(folder):
    """Two 4-element tubes joined at x = 2 m by a hinge about z (all but rz tied by a
    penalty spring: no stiffness about it), clamped at node 1. Oracle, by construction: one
    zero-energy mode, the outer tube turning about the hinge."""
    beam = {"generator": "beam", "length": 2.0, "elements": 4,
            "material": {"E": 7e10, "rho": 2700.0},
            "section": {"type": "circular_tube", "outer_diameter": 0.1, "thickness": 0.003}}
    a = build_generated(beam, "a")
    b = build_generated({**beam, "origin": [2.0, 0, 0], "first_node": 10}, "b")
    k = sp.block_diag([a.stiffness, b.stiffness]).tolil()
    tie = 1e3 * abs(a.stiffness).max()
    for d in range(5):                                    # node 5 of a, node 10 of b
        p, q = 24 + d, 30 + d
        k[p, p] += tie
        k[q, q] += tie
        k[p, q] -= tie
        k[q, p] -= tie
    write_matrix_market(folder / "K.mtx", k.tocsr())
    write_matrix_market(folder / "M.mtx", sp.block_diag([a.mass, b.mass]).tocsr())
    write_nodes(folder / "n.csv", np.r_[a.node_ids, b.node_ids], np.vstack([a.coords, b.coords]))
    (folder / "s.toml").write_text(
        'name = "hinged"\nroot = "m"\n[component.m]\n'
        'fe = { stiffness = "K.mtx", mass = "M.mtx", nodes = "n.csv" }\n'
        'modes = { set = "fixed", normal = 4 }\n[boundary]\nclamped = [1]\n')
    return str(folder / "s.toml")


@pytest.mark.parametrize("form", ["json", "text"], ids=["json", "text"])
def test_a_mechanism_is_listed_at_zero_and_labelled(capsys, tmp_path, form):
    """A zero-energy mode the held nodes do not explain is listed (at 0 Hz, as every command
    reports a rigid-body mode), labelled and warned of; not hidden, not printed as a
    frequency."""
    argv = ["modes", _hinged(tmp_path), "--component", "m", "--set", "fixed", "--modes", "3",
            "--quiet", *(["--json"] if form == "json" else [])]
    assert main(argv) == 0
    captured = capsys.readouterr()
    assert "1 in the fixed-interface eigenproblem" in captured.err
    assert "a mechanism or a part connected to nothing" in captured.err
    if form == "json":
        out = json.loads(captured.out)
        assert out["sets"]["fixed"][0] == 0.0 and out["sets"]["fixed"][1] > 1.0
        assert out["zero_modes"] == {"fixed": 1}
    else:
        rows = captured.out.splitlines()
        assert rows[2].split(None, 1) == ["1", "0 (zero-energy)"]
        assert "0.000000" not in captured.out and rows[-1].startswith("zero-energy: ")


@pytest.mark.parametrize(("argv", "message"), [
    (["--set", "fixed", "--modes", "4"], "--set: "),
    ([], "--component: "),
], ids=["one-set", "every-set"])
def test_a_given_component_is_refused_naming_the_option(capsys, tmp_path, argv, message):
    """It said "mode_sets: arm=fixed (normal = 12 from component.arm.modes.normal)": an
    internal key and a count neither the file nor the command line gave."""
    from cmsgen.api.export_component import export_component

    (tmp_path / "s.toml").write_text(ARM.format(normal=4))
    export_component(tmp_path / "s.toml", "arm", tmp_path / "exp")
    given = ARM.format(normal=4).replace(
        'fe = { generator = "beam", length = 1.0, elements = 2, material = "al", '
        'section = "tube" }\nmodes = { set = "fixed", normal = 4 }',
        'fe = { stiffness = "exp/arm_K.mtx", mass = "exp/arm_M.mtx", '
        'nodes = "exp/arm_nodes.csv", boundary = [1] }\nmodes = { set = "given" }')
    assert 'set = "given"' in given
    (tmp_path / "g.toml").write_text(given)
    assert main(["modes", str(tmp_path / "g.toml"), "--component", "arm", *argv]) == 2
    err = capsys.readouterr().err
    assert message + f"{tmp_path / 'g.toml'}: component 'arm' is supplied already reduced" \
        in err
    assert "mode_sets" not in err and "normal = 12" not in err


@pytest.mark.parametrize("form", ["json", "text"], ids=["json", "text"])
def test_dofs_of_a_solid_on_a_spider_are_dofs_not_layout_slots(capsys, tmp_path, form):
    """A 7 x 3 x 3-node solid block (3 DOFs a node: 189) on an RBE2 centre at its x = 0 face
    (9 nodes, 27 DOFs eliminated): 189 + 6 = 195 DOFs, 168 independent. It said "384
    DOFs", the 6-per-node layout of its 64 nodes, the solid's rotation slots included."""
    from cmsgen.fe.hexa import solid_block

    block = solid_block((0.6, 0.2, 0.2), (6, 2, 2), 7.2e10, 0.3, 2700.0,
                        origin=(0.0, -0.1, -0.1))
    face = block.node_ids[np.isclose(block.coords[:, 0], 0.0)].tolist()
    (tmp_path / "s.toml").write_text(f"""
name = "spidered"
root = "platform"
{BEAM_LIB}
[component.platform]
fe = {{ generator = "beam", length = 2.0, elements = 4, material = "al", section = "tube" }}
modes = {{ set = "free", normal = 2 }}
[component.block]
modes = {{ set = "fixed", normal = 2 }}
[component.block.fe]
generator = "solid_block"
size = [0.6, 0.2, 0.2]
elements = [6, 2, 2]
origin = [0.0, -0.1, -0.1]
material = {{ E = 7.2e10, rho = 2700.0, nu = 0.3 }}
[[attach]]
name = "block"
component = "block"
parent = "platform"
parent_node = 5
node = {{ spider = "rbe2", id = 1000, centre = [0.0, 0.0, 0.0], nodes = {face} }}
""")
    argv = ["modes", tmp_path / "s.toml", "--component", "block", "--modes", "2"]
    if form == "json":
        out = _json(capsys, [*argv, "--json"])
        assert (out["dof"], out["dof_independent"]) == (195, 168)
    else:
        assert main([str(a) for a in argv]) == 0
        assert "195 DOFs (168 independent after its spiders)" in capsys.readouterr().out
