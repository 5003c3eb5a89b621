"""``cmsgen.api.equations``: the Python counterpart of ``cmsgen equations`` — the same
document as the command line, ``mode_sets`` as ``--set``, and its arguments checked."""

from __future__ import annotations

import pytest

from cmsgen import api
from cmsgen.cli.main import main
from cmsgen.errors import InputError
from cmsgen.model.loader import load_structure

from structures import small_tree_toml

TWO_BEAMS = small_tree_toml(b_normal=2, joint='free_axes = ["x"]')


@pytest.fixture
def two_beams(write_toml):
    return write_toml(TWO_BEAMS)


def test_api_document_is_the_command_line_output(two_beams, capsys) -> None:
    rep = api.equations(two_beams, mode_sets={"a": "fixed:1"})
    assert main(["equations", str(two_beams), "--latex", "--set", "a=fixed:1"]) == 0
    assert capsys.readouterr().out == rep.document()
    assert rep.n_q == 4 and len(rep.latex.equations) == 4       # a:eta1, b1:rot_x, b1:eta1/2
    assert rep.to_json()["legend"]["q_{1}"] == "a:eta1"
    full = api.equations(load_structure(two_beams))              # a Structure, as the file has
    assert full.n_q == 5


@pytest.mark.parametrize(("kw", "key"), [
    ({"digits": 0}, "digits"), ({"digits": 18}, "digits"), ({"digits": 2.5}, "digits"),
    ({"max_coordinates": 0}, "max_coordinates"), ({"max_coordinates": 3}, "max_coordinates"),
    ({"mode_sets": "a=fixed:1"}, "mode_sets"), ({"mode_sets": {"zz": "free"}}, "mode_sets"),
], ids=["digits-zero", "digits-big", "digits-fraction", "limit-zero", "model-too-big",
        "sets-not-a-mapping", "sets-unknown-component"])
def test_api_refuses_bad_arguments(two_beams, kw, key) -> None:
    with pytest.raises(InputError) as err:
        api.equations(two_beams, **kw)
    assert err.value.key == key


def test_driven_axis_is_refused_naming_the_file_key(write_toml) -> None:
    path = write_toml(TWO_BEAMS.replace('free_axes = ["x"]', 'driven_axes = ["x"]'))
    with pytest.raises(InputError) as err:
        api.equations(path)
    assert err.value.key == "attach.driven_axes" and str(path) in str(err.value)
