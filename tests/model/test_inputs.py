"""input_files: every file a structure reads, per import format (the list an output is
checked against, so that no output replaces an input)."""

from __future__ import annotations

from pathlib import Path

import pytest

from cmsgen.model.inputs import input_files
from cmsgen.model.loader import parse_structure

GEN = {"generator": "beam", "length": 1.0, "elements": 2,
       "material": {"E": 7e10, "rho": 2700.0},
       "section": {"type": "circular_tube", "outer_diameter": 0.05, "thickness": 0.002}}


@pytest.mark.parametrize("fe, expect", [
    pytest.param({"stiffness": "K.mtx", "mass": "M.mtx", "nodes": "n.csv"},
                 {"stiffness": "K.mtx", "mass": "M.mtx", "nodes": "n.csv"}, id="mtx"),
    pytest.param({"stiffness": "K.mtx", "mass": "M.mtx", "nodes": "../c/n.csv",
                  "boundary": [1]},
                 {"stiffness": "K.mtx", "mass": "M.mtx", "nodes": "../c/n.csv"}, id="mtx-given"),
    pytest.param({"format": "ansys", "file": "m.full", "result": "m.rst"},
                 {"file": "m.full", "result": "m.rst"}, id="ansys-result"),
    pytest.param({"format": "ansys", "file": "m.full", "nodes": "n.csv"},
                 {"file": "m.full", "nodes": "n.csv"}, id="ansys-nodes"),
    pytest.param({"format": "op4", "file": "m.op4", "stiffness": "KAA", "mass": "MAA",
                  "bdf": "m.bdf"}, {"file": "m.op4", "bdf": "m.bdf"}, id="op4-bdf"),
    pytest.param({"format": "dmig", "file": "m.bdf", "nodes": "n.csv"},
                 {"file": "m.bdf", "nodes": "n.csv"}, id="dmig-nodes"),
    pytest.param(GEN, {}, id="generated"),
])
def test_input_files_lists_every_imported_file(fe, expect):
    base = Path("/models/x")
    s = parse_structure({"name": "x", "root": "hub", "component": {
        "hub": {"fe": GEN, "modes": {"set": "free"}},
        "unused": {"fe": fe, "modes": {"set": "free"}}}}, base, base / "s.toml")
    got = input_files(s)
    assert got.pop("the structure file FILE") == base / "s.toml"
    assert got == {f"component.unused.fe.{k}, a file the structure reads": base / v
                   for k, v in expect.items()}


@pytest.mark.parametrize("fe", [
    pytest.param({"format": "dmig", "file": "main.bdf", "nodes": "n.csv"}, id="dmig-file"),
    pytest.param({"format": "op4", "file": "m.op4", "bdf": "main.bdf"}, id="op4-bdf"),
])
def test_bulk_data_includes_are_inputs(tmp_path, fe):
    """A bulk-data file's INCLUDE files are read too (frf --csv mats.bdf replaced the DMIG
    cards that main.bdf includes, exit 0)."""
    (tmp_path / "main.bdf").write_text("BEGIN BULK\nINCLUDE 'sub/mats.bdf'\nENDDATA\n")
    (tmp_path / "sub").mkdir()
    # pyNastran reads an INCLUDE of an included file beside the top file: grids.bdf, not
    # sub/grids.bdf (which was protected while grids.bdf was overwritten)
    (tmp_path / "sub" / "mats.bdf").write_text("INCLUDE 'grids.bdf'\n")
    s = parse_structure({"name": "x", "root": "hub", "component": {
        "hub": {"fe": GEN, "modes": {"set": "free"}},
        "unused": {"fe": fe, "modes": {"set": "free"}}}}, tmp_path, tmp_path / "s.toml")
    got = set(input_files(s).values())
    assert {tmp_path / "sub" / "mats.bdf", tmp_path / "grids.bdf"} <= got
    assert tmp_path / "sub" / "grids.bdf" not in got
