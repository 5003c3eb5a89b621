"""Round trip of a reduced component: export-component, then modes = { set = "given" }."""

from __future__ import annotations

import tomllib
from pathlib import Path

import numpy as np
import pytest
import scipy.io

from cmsgen.api.export_component import export_component
from cmsgen.errors import InputError
from cmsgen.geometry.rotations import dcm
from cmsgen.model.loader import parse_structure
from cmsgen.synthesis.reduced import synthesise
from cmsgen.synthesis.solve import reduced_eigen

from structures import arm_with_payload

MODEL = Path(__file__).parents[2] / "models" / "platform_with_panels.toml"


def with_given_panel(table: Path) -> object:
    """The bundled structure with [component.panel] replaced by the exported table."""
    data = tomllib.loads(MODEL.read_text())
    data["component"]["panel"] = tomllib.loads(table.read_text())["component"]["panel"]
    return parse_structure(data, table.parent)


def assert_same_synthesis(a: object, b: object) -> None:
    # both are Zᵀ M Z of the same Z (or of Z rotated by an orthogonal T and back), summed
    # the same way: round-off of the O(10) products relative to the largest entry
    for name in ("mass", "stiffness", "structural"):
        x, y = getattr(a, name), getattr(b, name)
        assert x.shape == y.shape
        np.testing.assert_allclose(y, x, rtol=0, atol=1e-10 * np.abs(x).max(), err_msg=name)
    ea, eb = reduced_eigen(a), reduced_eigen(b)
    # first-order perturbation with Xᵀ M X = I: δλ_i = x_iᵀ (δK − λ_i δM) x_i, bounded by
    # |x_i|ᵀ (|δK| + λ_i |δM|) |x_i|; |δf/f| = |δλ/λ| / 2 (× 4 for the second order); plus
    # the 1e-10 asked of the round trip, which covers LAPACK's own round-off on this pencil
    # (cond(M) ≈ 1e12: 4e-11 measured between two equal-to-round-off copies)
    lam, x = ea.eigenvalues[6:], np.abs(ea.vectors[:, 6:])
    d_k, d_m = np.abs(b.stiffness - a.stiffness), np.abs(b.mass - a.mass)
    first = np.einsum("ij,ij->j", x, d_k @ x) + lam * np.einsum("ij,ij->j", x, d_m @ x)
    bound = 4 * first / (2 * lam) + 1e-10
    rel = np.abs(eb.frequencies_hz[6:] / ea.frequencies_hz[6:] - 1.0)
    assert np.all(rel <= bound), (rel.max(), bound[np.argmax(rel / bound)])


@pytest.fixture(scope="module")
def original():
    from cmsgen.model.loader import load_structure

    return synthesise(load_structure(MODEL))


def test_matrix_market_round_trip(tmp_path: Path, original) -> None:
    rep = export_component(MODEL, "panel", tmp_path / "panel")
    assert (rep.instance, rep.boundary_node, rep.n_modal) == ("panel_left", 1, 12)
    assert_same_synthesis(original, synthesise(with_given_panel(rep.files[-1])))


@pytest.mark.parametrize("angles", [None, (30.0, -50.0, 110.0)], ids=["basic", "rotated-cd"])
def test_op4_round_trip(tmp_path: Path, original, angles) -> None:
    """pyNastran's OP4 writer (ASCII) and BDF writer; the boundary grid in a rotated CD."""
    pytest.importorskip("pyNastran")
    cd = None if angles is None else dcm("xyz", angles)
    rep = export_component(MODEL, "panel", tmp_path / "panel.op4", cd_frame=cd)
    text = rep.files[1].read_text()
    assert "ASET" in text and "QSET1" in text and ("CORD2R" in text) == (angles is not None)
    assert_same_synthesis(original, synthesise(with_given_panel(rep.files[-1])))


@pytest.mark.parametrize("out", ["panel.op4", "panel"], ids=["op4", "matrix-market"])
def test_a_component_reduced_to_its_boundary_reads_back(tmp_path: Path, out) -> None:
    """normal = 0: boundary DOFs and no modal coordinate. The OP4's bdf has the ASET grid and
    no SPOINT, and was read as a plain FE model, so check and eig refused it as 'not a
    reduced component'; its synthesis equals the original's."""
    pytest.importorskip("pyNastran")
    data = tomllib.loads(MODEL.read_text())
    data["component"]["panel"]["modes"] = {"set": "fixed", "normal": 0}
    source = parse_structure(data, tmp_path)
    rep = export_component(source, "panel", tmp_path / out)
    data["component"]["panel"] = tomllib.loads(rep.files[-1].read_text())["component"]["panel"]
    assert data["component"]["panel"]["modes"]["set"] == "given"
    assert_same_synthesis(synthesise(source),
                          synthesise(parse_structure(data, rep.files[-1].parent)))


@pytest.mark.parametrize("normal", [0, 4], ids=["rigid-only", "with-modes"])
def test_rigid_rows_of_k_are_exact_zeros(tmp_path: Path, normal) -> None:
    """K Φ_r = 0 for a free component: K_r's rigid rows and columns are written as exact
    zeros, not round-off (a rigid-only arm wrote |K| ~ 1e-5 with a diagonal -3.8e-6, and
    check read it back with a false 'K Φ_r residual 7.9e-01: DOF order … wrong')."""
    from cmsgen.fe.checks import check_fe
    from cmsgen.model.components import build_component

    data = tomllib.loads(MODEL.read_text())
    data["component"]["panel"]["modes"] = {"set": "fixed", "normal": normal}
    rep = export_component(parse_structure(data, tmp_path), "panel", tmp_path / "panel")
    k = scipy.io.mmread(rep.files[0]).toarray()
    assert k.shape == (6 + normal,) * 2 and not np.any(k[:6]) and not np.any(k[:, :6])
    assert np.all(np.diag(k)[6:] > 0)
    data["component"]["panel"] = tomllib.loads(rep.files[-1].read_text())["component"]["panel"]
    fe = build_component(parse_structure(data, rep.files[-1].parent), "panel")
    assert check_fe(fe).rigid_residual == 0.0


def test_root_cannot_be_exported(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="not attached to a parent"):
        export_component(MODEL, "platform", tmp_path / "p")


@pytest.mark.parametrize(("out", "kw", "setup", "key", "match"), [
    ("arm.xyz", {}, None, "out", "unknown output form '.xyz'"),
    ("arm.mtx", {}, None, "out", "Matrix Market output is a folder"),
    ("model.toml", {}, "file", "out", "unknown output form '.toml'"),
    ("plain", {}, "file", "out", "is a file"),
    ("d.op4", {}, "folder", "out", "d.op4: it is a folder"),
    ("f/x.op4", {}, "parent-file", "out", "is a file, not a folder"),
    ("f/x", {}, "parent-file", "out", "is a file, not a folder"),
    ("p/p.op4", {}, "table-folder", "out", "p_component.toml: it is a folder"),
    ("p/p.op4", {}, "bdf-folder", "out", "p.bdf: it is a folder"),
    ("p", {}, "mtx-folder", "out", "panel_M.mtx: it is a folder"),
    ("p", {"binary": True}, None, "binary", "no effect on Matrix Market"),
    ("p.op4", {"binary": True}, None, "binary", "binary OP4 cannot be written"),
    ("p", {"cd_frame": np.eye(3)}, None, "cd_frame", "CD frame"),
    # a CD frame that is not a rotation: 2 I wrote the arm with 4 x its mass, silently
    ("p.op4", {"cd_frame": 2 * np.eye(3)}, None, "cd_frame", r"max \|AᵀA − I\| = 3"),
    ("p.op4", {"cd_frame": np.eye(3) + 1e-8}, None, "cd_frame", "proper rotation"),
    ("p.op4", {"cd_frame": np.diag([1.0, 1.0, -1.0])}, None, "cd_frame", "det -1"),
    ("p.op4", {"cd_frame": np.eye(2)}, None, "cd_frame", r"shape \(2, 2\)"),
    ("p.op4", {"cd_frame": "eye"}, None, "cd_frame", "got 'eye'"),
    ("p.op4", {"cd_frame": np.full((3, 3), np.nan)}, None, "cd_frame", "non-finite"),
    ("p.op4", {"binary": "no"}, None, "binary", "true or false, got 'no'"),
], ids=["unknown-suffix", "mtx-suffix", "existing-file-suffix", "existing-file-no-suffix",
        "op4-is-folder", "op4-under-file", "folder-under-file", "table-is-folder",
        "bdf-is-folder", "mtx-is-folder", "binary-matrix-market", "binary-op4",
        "cd-frame-matrix-market",
        "cd-frame-scaled", "cd-frame-skewed-1e-8", "cd-frame-reflection", "cd-frame-2x2",
        "cd-frame-string", "cd-frame-nan", "binary-string"])
def test_bad_destinations_are_refused_before_any_work(tmp_path: Path, monkeypatch, out, kw,
                                                      setup, key, match) -> None:
    """Every destination is checked before the component is reduced; nothing is written."""
    import cmsgen.api.export_component as ec

    made = {"file": lambda: (tmp_path / out).write_text("x"),
            "folder": lambda: (tmp_path / out).mkdir(),
            "parent-file": lambda: (tmp_path / "f").write_text("x"),
            "table-folder": lambda: (tmp_path / "p" / "p_component.toml").mkdir(
                parents=True),
            "bdf-folder": lambda: (tmp_path / "p" / "p.bdf").mkdir(parents=True),
            "mtx-folder": lambda: (tmp_path / "p" / "panel_M.mtx").mkdir(parents=True)}
    if setup:
        made[setup]()
    before = sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*"))
    monkeypatch.setattr(ec, "reduced_component", lambda *a, **k: pytest.fail("reduced"))
    with pytest.raises(InputError, match=match) as err:
        export_component(MODEL, "panel", tmp_path / out, **kw)
    assert err.value.key == key
    assert sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*")) == before


@pytest.mark.parametrize(("out", "failing"), [
    ("panel.op4", "write_bdf"),
    ("panel.op4", "table"),
    ("panel", "write_nodes"),
    ("panel", "table"),
    ("new/deeper/panel", "write_matrix_market"),
], ids=["op4-bdf-fails", "op4-table-fails", "mtx-nodes-fails", "mtx-table-fails",
        "mtx-new-folders-fail"])
def test_a_failing_writer_writes_nothing(tmp_path: Path, monkeypatch, out, failing) -> None:
    """All or none: a writer that fails after others have written leaves no file, no
    temporary and no folder made for them; the files already there are untouched."""
    pytest.importorskip("pyNastran")
    import cmsgen.api.export_component as ec

    def boom(*args, **kwargs):
        raise OSError("disk full")

    (tmp_path / "keep.txt").write_text("x")
    if failing == "write_bdf":
        from pyNastran.bdf.bdf import BDF
        monkeypatch.setattr(BDF, "write_bdf", boom)
    elif failing == "table":                   # the last file, after the matrices
        monkeypatch.setattr(Path, "write_text", boom)
    else:
        calls = []

        def second_fails(*args, **kwargs):     # the first Matrix Market file is written
            calls.append(args)
            if len(calls) > 1 or failing != "write_matrix_market":
                raise OSError("disk full")
            return write(*args, **kwargs)

        write = getattr(ec, failing)
        monkeypatch.setattr(ec, failing, second_fails)
    with pytest.raises(OSError, match="disk full"):
        export_component(MODEL, "panel", tmp_path / out)
    assert [p.name for p in tmp_path.rglob("*")] == ["keep.txt"]


@pytest.mark.parametrize("out", ["panel.op4", "panel"], ids=["op4", "matrix-market"])
def test_report_lists_the_files_written(tmp_path: Path, out) -> None:
    """The files reported are those written, and no temporary is left beside them."""
    if out.endswith(".op4"):
        pytest.importorskip("pyNastran")
    rep = export_component(MODEL, "panel", tmp_path / out)
    on_disk = sorted(p for p in tmp_path.rglob("*") if p.is_file())
    assert sorted(rep.files) == on_disk and all(p.stat().st_size for p in on_disk)


def test_two_op4_exports_into_one_folder_keep_their_own_tables(tmp_path: Path) -> None:
    """The table beside ``OUT.op4`` is ``OUT_component.toml``: exporting e1.op4 then e3.op4
    into one folder left one ``panel_component.toml``, pointing to e3."""
    pytest.importorskip("pyNastran")
    for out in ("e1", "e3"):
        rep = export_component(MODEL, "panel", tmp_path / f"{out}.op4")
        assert rep.files[-1] == tmp_path / f"{out}_component.toml"
    for out in ("e1", "e3"):
        fe = tomllib.loads((tmp_path / f"{out}_component.toml").read_text())
        assert fe["component"]["panel"]["fe"]["file"] == f"{out}.op4"


@pytest.mark.parametrize("in_modes", [False, True], ids=["payload-not-in-modes",
                                                         "payload-in-modes"])
def test_payload_in_modes_is_kept(tmp_path: Path, in_modes) -> None:
    """The exported arm, read back as ``given`` (its payload then in K_r, M_r and dropped
    from the file), gives the synthesis of the structure it came from, whether its payload
    is in its modes or not (with ``in_modes = false`` the reduction here used the model with
    the payload: 10.198 Hz instead of 10.203 Hz on the fault-finder's t4p; on workers it did
    not, tests/runtime/test_cluster.py)."""
    data = arm_with_payload(in_modes)
    s = parse_structure(data, tmp_path)
    rep = export_component(s, "arm", tmp_path / "arm", workers=1)
    given = {**data, "payload": [],
             "component": {**data["component"],
                           "arm": tomllib.loads(rep.files[-1].read_text())["component"]["arm"]}}
    assert_same_synthesis(synthesise(s), synthesise(parse_structure(given,
                                                                    rep.files[-1].parent)))


@pytest.mark.parametrize("form", ["json", "text"], ids=["json", "text"])
def test_check_counts_the_nodes_of_an_exported_component(tmp_path: Path, capsys, form) -> None:
    """A reduced component has its boundary nodes, not the pseudo-nodes holding its modal
    coordinates in the 6-per-node layout: check said "3 nodes" for an arm exported with one
    boundary node and 8 modal coordinates."""
    import json

    from cmsgen.cli.main import main

    from structures import BEAM_LIB

    arm = '{ generator = "beam", length = 1.0, elements = 4, material = "al", section = "tube" }'
    head = f'name = "g"\nroot = "hub"\n{BEAM_LIB}\n[component.hub]\nfe = {arm}\n' \
           'modes = { set = "free", normal = 2 }\n'
    tail = '[[attach]]\nname = "arm"\ncomponent = "arm"\nparent = "hub"\nparent_node = 5\n' \
           'node = 1\n'
    (tmp_path / "s.toml").write_text(head + f'[component.arm]\nfe = {arm}\nmodes = {{ set = '
                                     '"fixed", normal = 8 }\n' + tail)
    rep = export_component(tmp_path / "s.toml", "arm", tmp_path / "exp")
    (tmp_path / "g.toml").write_text(head + rep.files[-1].read_text().replace(
        '"arm_', '"exp/arm_') + tail)
    argv = ["check", str(tmp_path / "g.toml")] + (["--json"] if form == "json" else [])
    assert main(argv) == 0
    out = capsys.readouterr().out
    if form == "json":
        assert {k: json.loads(out)["components"]["arm"][k] for k in ("nodes", "dof")} == {
            "nodes": 1, "dof": 14}
    else:
        assert "1 node(s) + 8 modal coordinates, 14 DOFs" in out
