"""Spider tables in [[attach]]: parsing, ``check``'s report, and exit 2 with a fix on bad input."""

from __future__ import annotations

import json

import numpy as np
import pytest

from cmsgen.cli.main import main
from cmsgen.fe.hexa import solid_block
from cmsgen.model.keys import ACCEPTED_KEYS

from structures import BEAM_LIB

BLOCK = solid_block((0.4, 0.2, 0.2), (2, 2, 2), 7.2e10, 0.3, 2700.0, origin=(0.0, -0.1, -0.1))
FACE = BLOCK.node_ids[np.isclose(BLOCK.coords[:, 0], 0.0)].tolist()
EDGE = BLOCK.node_ids[np.isclose(BLOCK.coords[:, 0], 0.0)
                      & np.isclose(BLOCK.coords[:, 1], -0.1)].tolist()     # 3 collinear nodes


def _toml(node: str, parent_node: str = "11", extra: str = "") -> str:
    return f"""
name = "beam_and_block"
root = "platform"
{BEAM_LIB}
[component.platform]
fe = {{ generator = "beam", length = 2.0, elements = 10, material = "al", section = "tube" }}
modes = {{ set = "constraint", normal = 12 }}

[component.block]
modes = {{ set = "constraint", normal = 12 }}
[component.block.fe]
generator = "solid_block"
size = [0.4, 0.2, 0.2]
elements = [2, 2, 2]
origin = [0.0, -0.1, -0.1]
material = "al"

[[attach]]
name = "block"
component = "block"
parent = "platform"
parent_node = {parent_node}
node = {node}
{extra}
"""


def _rbe(kind: str = "rbe2", tail: str = f"nodes = {FACE}", ident: int = 500) -> str:
    return f'{{ spider = "{kind}", id = {ident}, centre = [0.0, 0.0, 0.0], {tail} }}'


def test_spider_keys_are_accepted_keys() -> None:
    assert ACCEPTED_KEYS["attach[*].node with spider"] == (
        "spider", "id", "centre", "nodes", "radius", "weights")


def test_check_names_spiders_and_dofs_per_node(capsys, tmp_path) -> None:
    path = tmp_path / "s.toml"
    path.write_text(_toml(_rbe("rbe3", "radius = 0.15"),
                          '{ spider = "rbe2", id = 900, centre = [2.0, 0.0, 0.0], '
                          'nodes = [10, 11] }'))
    assert main(["check", str(path), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["components"]["block"]["dofs_per_node"] == "3 (ux uy uz)"
    assert out["components"]["platform"]["dofs_per_node"] == "6"
    spiders = {(s["instance"], s["id"]): s for s in out["spiders"]}
    assert spiders["block", 500]["kind"] == "rbe3" and spiders["block", 500]["nodes"] == 9
    assert spiders["platform", 900]["note"] == "6-DOF nodes: rotations tied too"
    assert main(["check", str(path)]) == 0
    text = capsys.readouterr().out
    assert "spider rbe3 block:500 (attach[0].node)" in text and "DOFs per node: 3" in text


def test_a_spider_centre_is_an_address_like_any_node(capsys, tmp_path) -> None:
    path = tmp_path / "s.toml"
    path.write_text(_toml(_rbe()))
    argv = ["frf", str(path), "--force", "block:500:rx", "--response", "block:500:rz",
            "--response", f"block:{BLOCK.node_ids[-1]}:uz", "--fmin", "1", "--fmax", "2",
            "--points", "2", "--json"]
    assert main(argv) == 0
    out = json.loads(capsys.readouterr().out)
    assert [r["dof"] for r in out["responses"]] == ["block:500:rz",
                                                   f"block:{BLOCK.node_ids[-1]}:uz"]


BAD = [
    pytest.param(_rbe("rbe3", f"nodes = {EDGE}"), "attach[0].node: rbe3: the centre's motion "
                 "is not determined by the nodes (they are collinear", id="rbe3-collinear"),
    pytest.param(_rbe("rbe2", f"nodes = {EDGE}"), "attach[0].node: rbe2: the centre's motion "
                 "is not determined", id="rbe2-collinear-translations"),
    pytest.param(_rbe("rbe2", "radius = 0.01").replace("[0.0, 0.0, 0.0]", "[0.0, 0.05, 0.05]"),
                 "attach[0].node.radius: radius 0.01 m catches no node (the nearest, node 1",
                 id="radius-catches-nothing"),
    pytest.param(_rbe("rbe2", f"nodes = {FACE}, radius = 0.1"), "give 'nodes' or 'radius', "
                 "not both", id="nodes-and-radius"),
    pytest.param(_rbe("rbe2", "weights = [1.0]"[:-1] + ", 2.0], nodes = [1, 4]"),
                 "weights are for rbe3", id="weights-on-rbe2"),
    pytest.param(_rbe("rbe3", f"nodes = {FACE}, weights = [1.0, 2.0]"),
                 "expected 9 positive numbers", id="weights-count"),
    pytest.param(_rbe("rbe2", ident=3), "attach[0].node.id: spider id 3 is already a node",
                 id="centre-id-exists"),
    pytest.param(_rbe("rbe2", "nodes = [1, 9999]"), "spider node 9999 is not a node",
                 id="unknown-node"),
    pytest.param(_rbe("rbe4"), "attach[0].node.spider: 'rbe4' is not one of rbe2, rbe3",
                 id="unknown-kind"),
    pytest.param("1", "attach[0].node: node 1 lacks some of the 6 DOFs a joint needs (its "
                 "DOFs: ux uy uz); join a solid with a spider", id="solid-without-spider"),
    pytest.param(_rbe("rbe2", "nodes = [1, 2, 4]"), "attach[1].parent_node: node 1 is already "
                 "a node of the spider at attach[0].node",
                 id="overlapping-spiders"),
]


@pytest.mark.parametrize(("node", "message"), BAD)
def test_bad_spiders_exit_2_with_the_key(capsys, tmp_path, node, message) -> None:
    extra = ""
    if "overlapping" in message or "already a node of the spider" in message:
        extra = f"""
[[attach]]
name = "second"
component = "platform"
parent = "block"
parent_node = {_rbe("rbe3", "nodes = [1, 2, 3, 4]", 600)}
node = 1
"""
    path = tmp_path / "s.toml"
    path.write_text(_toml(node, extra=extra))
    assert main(["check", str(path)]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err
    assert err.count("\n") == 1


TIED = FACE[0]               # a node of the face the RBE2 spider ties to its centre 500
CORNER = BLOCK.node_ids[-1]  # a node of the block no spider touches (ux uy uz only)

#: What a node an RBE2 eliminates, or a node without rotations, cannot carry: refused, where
#: it would vanish from the model (a payload's mass at 1e-13 of the spectrum, a damper's c).
ON_TIED = [
    pytest.param(f"[[payload]]\ninstance = \"block\"\nnode = {TIED}\nmass = 50.0\n",
                 f"payload[0].node: node {TIED} of 'block' is tied to the centre 500 of the "
                 "RBE2 spider attach[0].node, which eliminates its DOFs: put the payload",
                 id="payload-on-tied-node"),
    pytest.param(f"[[payload]]\ninstance = \"block\"\nnode = {CORNER}\nmass = 10.0\n"
                 "offset = [0.0, 0.0, 1.0]\n",
                 f"payload[0].node: node {CORNER} of 'block' carries ux uy uz only: an offset "
                 "or inertia needs rx ry rz", id="payload-offset-on-solid-node"),
    pytest.param(f"[[payload]]\ninstance = \"block\"\nnode = {CORNER}\nmass = 10.0\n"
                 "inertia = [1.0, 1.0, 1.0]\n",
                 "an offset or inertia needs rx ry rz", id="payload-inertia-on-solid-node"),
    pytest.param(f"[[output]]\ndof = \"block:{TIED}:uz\"\n",
                 f"output[0].dof: node {TIED} of 'block' is tied to the centre 500",
                 id="output-on-tied-node"),
    pytest.param(f"[[load]]\ndof = \"block:{TIED}:uz\"\n",
                 "load[0].dof: node", id="load-on-tied-node"),
    pytest.param(f"[[component.block.damping.dampers]]\nnode_a = {TIED}\ndof = \"uz\"\n"
                 "c = 5000.0\n",
                 "component.block.damping.dampers[0].node_a: node", id="damper-on-tied-node"),
    # a component's table names its own nodes: the advice was "attach the damper to the
    # centre 500", which is then refused as "not a node of component 'block'"
    pytest.param(f"[[component.block.damping.dampers]]\nnode_a = {TIED}\ndof = \"uz\"\n"
                 "c = 5000.0\n",
                 "eliminates its DOFs: attach the damper to a node the spider does not tie; "
                 "the centre 500 is attach[0].node's, not a node of component 'block'",
                 id="damper-advice-names-a-node-it-can-take"),
]


@pytest.mark.parametrize(("extra", "message"), ON_TIED)
def test_what_a_tied_or_solid_node_cannot_carry_is_refused(capsys, tmp_path, extra,
                                                           message) -> None:
    path = tmp_path / "s.toml"
    path.write_text(_toml(_rbe(), extra=extra))
    for cmd in ("check", "fe-eig"):
        assert main([cmd, str(path)]) == 2
        err = capsys.readouterr().err
        assert message in err and "Traceback" not in err and err.count("\n") == 1


def test_a_point_mass_on_a_solid_node_is_accepted(capsys, tmp_path) -> None:
    path = tmp_path / "s.toml"
    path.write_text(_toml(_rbe(), extra=f"[[payload]]\ninstance = \"block\"\n"
                                        f"node = {CORNER}\nmass = 10.0\n"))
    assert main(["check", str(path)]) == 0


def test_clamping_a_tied_node_is_refused(capsys, tmp_path) -> None:
    """A solid root clamped on the face its RBE2 spider ties: the clamp found no DOF left
    and the structure stayed free (6 zero modes); clamping the centre is what was meant."""
    text = _toml("1", _rbe()).replace('root = "platform"', 'root = "block"')
    text = text.replace('name = "block"\ncomponent = "block"\nparent = "platform"',
                        'name = "platform"\ncomponent = "platform"\nparent = "block"')
    path = tmp_path / "s.toml"
    path.write_text(text + f"\n[boundary]\nclamped = [{TIED}]\n")
    assert main(["check", str(path)]) == 2
    err = capsys.readouterr().err
    assert (f"boundary.clamped[0]: node {TIED} of 'block' is tied to the centre 500 of the "
            "RBE2 spider attach[0].parent_node, which eliminates its DOFs: clamp the centre "
            "500") in err
    path.write_text(text + "\n[boundary]\nclamped = [500]\n")
    assert main(["check", str(path)]) == 0


def test_an_rbe3_refuses_exactly_the_dofs_it_eliminates(capsys, tmp_path) -> None:
    """An RBE3 solves six of its nodes' translations for its centre: a load or output on one
    of them vanished (check accepted it, frf refused it). Oracle: the DOFs absent from the
    spidered instance model; every other DOF of the face is accepted."""
    from cmsgen.model.components import build_components, instance_fe
    from cmsgen.model.loader import load_structure

    path = tmp_path / "s.toml"
    path.write_text(_toml(_rbe("rbe3")))
    s = load_structure(path)
    fe = instance_fe(s, build_components(s), "block")
    absent = {(int(n), d) for n in FACE for d, name in enumerate(("ux", "uy", "uz"))
              if fe.absent[fe.node_dofs(n)[d]]}
    assert len(absent) == 6
    for n in FACE:
        for d, name in enumerate(("ux", "uy", "uz")):
            path.write_text(_toml(_rbe("rbe3"), extra=f'[[load]]\ndof = "block:{n}:{name}"\n'))
            code = main(["check", str(path)])
            err = capsys.readouterr().err
            assert code == (2 if (n, d) in absent else 0), (n, name, err)
            if code == 2:
                assert f"load[0].dof: node {n} of 'block' is tied to the centre 500 of the " \
                       "RBE3 spider attach[0].node" in err
