"""One set of names across the exports: ``cmsgen ss --json``, ``cmsgen codegen``'s
``<name>.json`` and the FMU's ``modelDescription.xml`` name the same states, inputs and
outputs alike (the coordinate naming of the symbolic model,
:func:`cmsgen.symbolic.kinematics.coordinate_layout`)."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import pytest

from cmsgen.api import codegen, state_space
from cmsgen.api.fmu import fmu
from cmsgen.model.loader import load_structure
from cmsgen.model.overrides import with_mode_sets

from structures import MODELS, small_tree_toml

#: Structure, --input and --output items, and the ss-only inputs (driven accelerations).
#: ``joints``: a clamped beam with a child free about x, driven about z, locked about y;
#: ``free-root``: the free-floating platform (pos_x … phi3), modest mode counts.
STRUCTURES = {
    "joints": (["b1:4:uz", "b1:x"], ["b1:4:uz", "b1:4:uy:acceleration", "b1:x:rate"],
               ["b1:z:acc"]),
    "free-root": (["panel_left:25:uz", "platform:1:rx"],
                  ["panel_left:25:uz:velocity", "platform:1:rx"], []),
}


def _structure(key: str, tmp: Path):
    if key == "joints":
        path = tmp / "small.toml"
        path.write_text(small_tree_toml(b_normal=2))
        return load_structure(path)
    return with_mode_sets(load_structure(MODELS / "platform_with_panels.toml"),
                          {"platform": "fixed:2", "panel": "fixed:2"})


def _fmu_names(path: Path) -> dict[str, list[str]]:
    """States (the variables the derivatives point at), inputs and outputs of an FMU."""
    root = ET.fromstring(zipfile.ZipFile(path).read("modelDescription.xml"))
    variables = root.findall("ModelVariables/ScalarVariable")
    states = [variables[int(v.find("Real").get("derivative")) - 1].get("name")
              for v in variables if v.find("Real").get("derivative") is not None]
    return {"states": states,
            **{c: [v.get("name") for v in variables if v.get("causality") == c[:-1]]
               for c in ("inputs", "outputs")}}


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    """The structure of a key of STRUCTURES and the names of its generated code
    (``<name>.json``) and of its FMU, built once when first asked for."""
    cache: dict[str, tuple] = {}

    def get(key: str) -> tuple:
        if key not in cache:
            tmp = tmp_path_factory.mktemp(key)
            s = _structure(key, tmp)
            inputs, outputs, _ = STRUCTURES[key]
            codegen(s, tmp / "gen", inputs=inputs, outputs=outputs, warn_empty=False)
            meta = json.loads((tmp / "gen" / f"{s.name}.json").read_text())
            fmu(s, tmp / "m.fmu", inputs=inputs, outputs=outputs)
            cache[key] = (s, meta, _fmu_names(tmp / "m.fmu"))
        return cache[key]
    return get


@pytest.mark.parametrize(("key", "at"), [("joints", ()), ("joints", ("b1:x=30",)),
                                         ("free-root", ())],
                         ids=["joints-at-rest", "joints-at-30deg", "free-root"])
def test_ss_state_names_are_the_generated_codes_and_the_fmus(exported, key, at):
    s, meta, fmu_names = exported(key)
    inputs, outputs, extra = STRUCTURES[key]
    rep = state_space(s, [*inputs, *extra], outputs, at=at).to_json()
    assert rep["form"] == "physical"
    assert rep["state_names"] == meta["states"] == meta["x"] == fmu_names["states"]
    n = len(meta["q"])
    assert rep["state_names"] == [*meta["q"], *(f"{c}_dot" for c in meta["q"])]
    assert len(set(rep["state_names"])) == 2 * n
    assert rep["input_names"][:len(inputs)] == meta["u"] == fmu_names["inputs"][:len(inputs)]
    assert rep["output_names"] == meta["y"] == fmu_names["outputs"]
    # a driven axis's θ̈: the ss input is named as the generated code's r and the FMU's input
    assert rep["input_names"][len(inputs):] == [r for r in meta.get("r", [])
                                                if r.endswith(":acc")]
    assert set(meta.get("r", [])) <= set(fmu_names["inputs"])


@pytest.mark.parametrize(("key", "first", "rigid"), [
    ("joints", ["a:eta1", "a:eta2", "b1:rot_x", "b1:eta1", "b1:eta2"], ["rigid:joint:b1:x"]),
    ("free-root", ["platform:pos_x", "platform:pos_y", "platform:pos_z", "platform:phi1",
                   "platform:phi2", "platform:phi3", "platform:eta1", "platform:eta2"],
     ["rigid:tx", "rigid:ty", "rigid:tz", "rigid:rx", "rigid:ry", "rigid:rz"]),
], ids=["joints", "free-root"])
def test_physical_and_modal_names(tmp_path, key, first, rigid):
    """Physical states are the coordinates (then ``_dot``); modal states are the modal
    coordinates, named apart: ``rigid:…`` then ``mode:k`` (the k-th lowest mode), each with
    its ``_dot`` beside it."""
    s = _structure(key, tmp_path)
    inputs, outputs, extra = STRUCTURES[key]
    phys = state_space(s, [*inputs, *extra], outputs).to_json()["state_names"]
    assert phys[:len(first)] == first
    modal = state_space(s, [*inputs, *extra], outputs, form="modal").to_json()
    names = modal["state_names"]
    assert modal["rigid_states"] == rigid
    n_r = len(rigid)
    flexible = [f"mode:{k}" for k in range(n_r + 1, len(names) // 2 + 1)]
    assert names == [x for m in [*rigid, *flexible] for x in (m, f"{m}_dot")]
    assert not set(names) & set(phys)
