"""The structure-file loader: valid files parse, every kind of bad input gets one clear message."""

from __future__ import annotations

import numpy as np
import pytest

from cmsgen.errors import InputError, InputWarning
from cmsgen.model.components import build_components
from cmsgen.model.joints import AxisKind
from cmsgen.model.loader import load_structure, parse_dof_address

from structures import two_beam_toml


def test_valid_file_parses(write_toml):
    s = load_structure(write_toml(two_beam_toml(free_axes='["x"]')))
    assert s.name == "two_beams" and s.instances == ("a", "b1")
    att = s.attachment("b1")
    assert att.axes == (AxisKind.FREE, AxisKind.LOCKED, AxisKind.LOCKED)
    assert att.free_axes == ("x",) and att.locked == (False, True, True)
    np.testing.assert_allclose(att.orientation.matrix() @ [1, 0, 0], [0, 1, 0], atol=1e-15)
    assert s.clamped == (1,) and not s.free


def test_attachments_out_of_order_are_sorted_parent_first(write_toml):
    text = two_beam_toml() + """
[[attach]]
name = "c2"
component = "b"
parent = "c1"
parent_node = 11
node = 1

[[attach]]
name = "c1"
component = "b"
parent = "b1"
parent_node = 11
node = 1
"""
    assert load_structure(write_toml(text)).instances == ("a", "b1", "c1", "c2")


CYCLE = """
[[attach]]
name = "c1"
component = "b"
parent = "c2"
parent_node = 11
node = 1

[[attach]]
name = "c2"
component = "b"
parent = "c1"
parent_node = 11
node = 1
"""

# (id, text transformation, expected key in the message, expected fragment)
BAD = [
    ("unknown-top-key", lambda t: "nmae = 'x'\n" + t, "nmae", "unknown key"),
    ("misspelt-component-key", lambda t: t.replace("modes = {", "mode = {", 1),
     "component.a.mode", "did you mean 'modes'"),
    ("bad-mode-set", lambda t: t.replace('set = "fixed"', 'set = "fixd"'),
     "component.a.modes.set", "did you mean 'fixed'"),
    ("negative-normal", lambda t: t.replace("normal = 6", "normal = -2"),
     "component.a.modes.normal", "at least 0"),
    ("bad-name", lambda t: t.replace('name = "two_beams"', 'name = "2 beams"'),
     "name", "C identifier"),
    ("unknown-root", lambda t: t.replace('root = "a"', 'root = "zz"'), "root", "not one of"),
    ("unknown-parent", lambda t: t.replace('parent = "a"', 'parent = "boom"'),
     "attach[0].parent", "unknown parent 'boom'"),
    ("unknown-component", lambda t: t.replace('component = "b"', 'component = "q"'),
     "attach[0].component", "not one of"),
    ("duplicate-name", lambda t: t + CYCLE.replace('"c1"', '"b1"', 1), "attach[1].name",
     "duplicate instance name"),
    ("cycle", lambda t: t + CYCLE, "attach[1].parent", "cycle"),
    ("bad-sequence", lambda t: t.replace('"zyx"', '"zzx"'),
     "attach[0].orientation.sequence", "not one of"),
    ("two-angles", lambda t: t.replace("[90, 0, 0]", "[90, 0]"),
     "attach[0].orientation.angles", "3 finite numbers"),
    ("bad-axis", lambda t: t.replace("free_axes = []", 'free_axes = ["w"]'),
     "attach[0].free_axes", "unknown axis 'w'"),
    ("free-and-driven", lambda t: t.replace("free_axes = []",
                                            'free_axes = ["z"]\ndriven_axes = ["z"]'),
     "attach[0].driven_axes", "both free and driven"),
    ("zero-mass", lambda t: t + '[[payload]]\ninstance = "a"\nnode = 11\nmass = 0.0\n',
     "payload[0].mass", "must be positive"),
    ("negative-mass", lambda t: t + '[[payload]]\ninstance = "a"\nnode = 11\nmass = -3\n',
     "payload[0].mass", "must be positive"),
    ("bad-inertia", lambda t: t + '[[payload]]\ninstance = "a"\nnode = 11\nmass = 1\n'
     "inertia = [1, 1, 5]\n", "payload[0].inertia", "triangle inequality"),
    ("payload-unknown-instance", lambda t: t + '[[payload]]\ninstance = "x"\nnode = 1\n'
     "mass = 1\n", "payload[0].instance", "unknown instance"),
    ("bad-dof-address", lambda t: t + '[[load]]\ndof = "a:11:uw"\n', "load[0].dof",
     "unknown DOF 'uw'"),
    ("invalid-toml", lambda t: t + "\n[[attach]\n", None, "invalid TOML"),
    ("fe-and-continuous", lambda t: t.replace("modes = { set", 'continuous = { type = "beam", '
                                              'length = 1.0, material = "al", section = "tube" }'
                                              "\nmodes = { set", 1),
     "component.a", "exactly one of fe"),
    ("continuous-type", lambda t: t.replace(
        'fe = { generator = "beam", length = 2.0, elements = 10, material = "al", '
        'section = "tube" }\nmodes = { set = "fixed", normal = 6 }',
        'continuous = { type = "plate", length = 2.0, material = "al", section = "tube" }\n'
        'modes = { set = "fixed", normal = 6 }', 1),
     "component.a.continuous.type", "not one of beam"),
    ("negative-damping", lambda t: t.replace("modes = { set", "damping = { structural = -0.1 }"
                                             "\nmodes = { set", 1),
     "component.a.damping.structural", "must not be negative"),
]


@pytest.mark.parametrize(("transform", "key", "fragment"), [b[1:] for b in BAD],
                         ids=[b[0] for b in BAD])
def test_bad_input_names_file_key_and_fault(write_toml, transform, key, fragment):
    path = write_toml(transform(two_beam_toml()))
    with pytest.raises(InputError) as info:
        load_structure(path)
    err = info.value
    assert err.file == str(path)
    if key is not None:
        assert err.key == key
    assert fragment in str(err)
    assert "\n" not in str(err)


# Faults that only show once the FE models are built (node ids).
NODE_BAD = [
    ("unknown-parent-node", lambda t: t.replace("parent_node = 11", "parent_node = 99"),
     "attach[0].parent_node"),
    ("unknown-child-node", lambda t: t.replace("node = 1\n", "node = 42\n"), "attach[0].node"),
    ("unknown-clamp-node", lambda t: t.replace("clamped = [1]", "clamped = [1, 77]"),
     "boundary.clamped[1]"),
    ("payload-node", lambda t: t + '[[payload]]\ninstance = "b1"\nnode = 12\nmass = 1\n',
     "payload[0].node"),
    ("generator-key", lambda t: t.replace("elements = 10,", "elemnts = 10,", 1),
     "component.a.fe.elemnts"),
    ("unknown-generator", lambda t: t.replace('generator = "beam"', 'generator = "bem"', 1),
     "component.a.fe.generator"),
]


@pytest.mark.parametrize(("transform", "key"), [b[1:] for b in NODE_BAD],
                         ids=[b[0] for b in NODE_BAD])
def test_bad_nodes_and_fe_keys(write_toml, transform, key):
    path = write_toml(transform(two_beam_toml()))
    with pytest.raises(InputError) as info:
        build_components(load_structure(path))
    assert info.value.key == key
    assert info.value.file == str(path)


def test_missing_file(tmp_path):
    with pytest.raises(InputError, match="file not found"):
        load_structure(tmp_path / "nope.toml")


@pytest.mark.parametrize(("encode", "ok"), [
    (lambda t: t.encode(), True),
    (lambda t: b"\xef\xbb\xbf" + t.encode(), True),
    (lambda t: b"\xef\xbb\xbf" + t.replace("\n", "\r\n").encode(), True),
    (lambda t: b"\xef\xbb\xbf\xef\xbb\xbf" + t.encode(), False),
], ids=["plain", "utf8-bom", "utf8-bom-crlf", "two-boms"])
def test_structure_file_may_begin_with_a_byte_order_mark(tmp_path, encode, ok):
    """A UTF-8 byte-order mark at the start is dropped (as in node CSVs); only one."""
    path = tmp_path / "s.toml"
    path.write_bytes(encode(two_beam_toml(free_axes='["x"]')))
    if ok:
        assert load_structure(path).instances == ("a", "b1")
    else:
        with pytest.raises(InputError, match="invalid TOML"):
            load_structure(path)


@pytest.mark.parametrize(("text", "ok"), [("p:70:uz", True), ("p:70", False), ("p:x:uz", False),
                                          ("p:70:uz:1", False)], ids=["full", "no-dof",
                                                                       "bad-node", "too-long"])
def test_dof_address(text, ok):
    if ok:
        assert str(parse_dof_address(text)) == text
    else:
        with pytest.raises(InputError):
            parse_dof_address(text)


def test_continuous_component_gets_an_equivalent_fe_table(write_toml):
    text = two_beam_toml().replace(
        'fe = { generator = "beam", length = 2.0, elements = 10, material = "al", '
        'section = "tube" }\n\n[boundary]',
        'continuous = { type = "beam", length = 2.0, material = "al", section = "tube", '
        'fe_elements = 10 }\n\n[boundary]')
    s = load_structure(write_toml(text))
    comp = s.components["b"]
    assert comp.continuous is not None and comp.continuous["type"] == "beam"
    assert dict(comp.fe) == {"generator": "beam", "length": 2.0, "elements": 10,
                             "material": "al", "section": "tube", "theory": "euler-bernoulli"}


def test_a_component_no_instance_uses_is_named_in_a_warning(write_toml):
    spare = '\n[component.spare]\nfe = { stiffness = "none.mtx", mass = "none.mtx", ' \
            'nodes = "none.csv" }\n'
    with pytest.warns(InputWarning, match=r"component\.spare: no instance uses it"):
        s = load_structure(write_toml(two_beam_toml() + spare))
    assert "spare" not in build_components(s)          # not built, so its files are not read
