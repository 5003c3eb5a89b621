"""``cmsgen check`` and ``fe-eig`` refuse what they cannot trust: an indefinite stiffness, a
mechanism, a negative mass (exit status 2, one line naming the file, component and DOF)."""

from __future__ import annotations

import json
import shutil

import numpy as np
import pytest
import scipy.io
import scipy.linalg as sla
import scipy.sparse as sp

from cmsgen import api
from cmsgen.api.fe import zero_energy_allowance
from cmsgen.cli.main import main
from cmsgen.errors import IndefiniteError, InputError, MechanismError
from cmsgen.model.loader import load_structure

from structures import MODELS, two_beam_toml

FRAME = MODELS / "imported_frame"


def imported(tmp_path, edit_k=None, edit_m=None):
    """The bundled imported frame (77 nodes) with K or M edited (lil matrices)."""
    for name in ("imported_frame.toml", "nodes.csv", "K.mtx", "M.mtx"):
        shutil.copy(FRAME / name, tmp_path / name)
    for name, edit in (("K.mtx", edit_k), ("M.mtx", edit_m)):
        if edit is not None:
            a = edit(sp.lil_matrix(scipy.io.mmread(tmp_path / name)))
            scipy.io.mmwrite(tmp_path / name, sp.csr_matrix(a), symmetry="symmetric")
    return tmp_path / "imported_frame.toml"


ROW = 6 * 39 + 2               # uz of the node in row 39 of nodes.csv
NODE = int(np.loadtxt(FRAME / "nodes.csv", delimiter=",", skiprows=1)[39, 0])


def negative_spring(a):
    a[ROW, ROW] = a[ROW, ROW] - 100.0 * a[ROW, ROW]
    return a


def two_frames(tmp_path):
    """The imported frame and a disjoint copy of it (ids + 1000, 5 m along y) as one
    component: a disconnected mesh, 12 zero-energy modes."""
    path = imported(tmp_path)
    for name in ("K.mtx", "M.mtx"):
        a = scipy.io.mmread(tmp_path / name)
        scipy.io.mmwrite(tmp_path / name, sp.block_diag([a, a]).tocsr(), symmetry="symmetric")
    nodes = np.loadtxt(FRAME / "nodes.csv", delimiter=",", skiprows=1)
    copy = nodes + np.array([1000.0, 0.0, 5.0, 0.0])
    rows = [f"{int(r[0])},{r[1]!r},{r[2]!r},{r[3]!r}" for r in np.vstack([nodes, copy])]
    (tmp_path / "nodes.csv").write_text("id,x,y,z\n" + "\n".join(rows) + "\n")
    return path


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_indefinite_stiffness_is_named_not_clipped(tmp_path, capsys):
    path = imported(tmp_path, negative_spring)
    k = scipy.io.mmread(path.parent / "K.mtx").toarray()
    m = scipy.io.mmread(path.parent / "M.mtx").toarray()
    lam, vec = sla.eigh(k, m, subset_by_index=[0, 0])        # oracle: dense LAPACK
    assert lam[0] < -1.0
    assert int(np.argmin(vec[:, 0] * (k @ vec[:, 0]))) == ROW
    with pytest.raises(IndefiniteError) as info:
        api.fe_eig(path, 12)
    assert info.value.location == f"frame:{NODE}:uz" and str(path) in str(info.value)
    code, out, err = run(capsys, "fe-eig", str(path), "--json")
    assert code == 2 and out == "" and err.count("\n") == 1
    assert f"frame:{NODE}:uz" in err and "not positive semi-definite" in err


def test_check_refuses_an_indefinite_stiffness_unless_allowed(tmp_path, capsys):
    path = imported(tmp_path, negative_spring)
    code, out, err = run(capsys, "check", str(path))
    assert code == 2 and out == "" and err.count("\n") == 1
    assert "component 'frame': K not positive semi-definite: 1 eigenvalue(s)" in err
    assert "assembled model" in err and f"frame:{NODE}:uz" in err
    assert "--allow-indefinite" in err
    code, out, _ = run(capsys, "check", str(path), "--allow-indefinite", "--json")
    data = json.loads(out)
    assert code == 0 and data["ok"] is False and len(data["accepted"]) == 2
    assert data["global"]["n_negative"] == 1 == data["components"]["frame"]["check"][
        "n_negative"]


def test_check_refuses_a_mechanism_unless_allowed(tmp_path, capsys):
    path = two_frames(tmp_path)
    with pytest.raises(MechanismError, match="12 zero-energy modes"):
        api.check(path)
    code, _, err = run(capsys, "check", str(path))
    assert code == 2 and "--allow-mechanism" in err
    rep = api.check(path, allow_mechanism=True)
    assert (rep.global_check.n_zero, rep.global_check.allowed) == (12, 6)
    assert rep.checks["frame"].n_zero == 12 and len(rep.accepted) == 2


@pytest.mark.parametrize("edit", ["diagonal", "total"])
def test_check_refuses_negative_mass(tmp_path, edit):
    def negate(a):
        if edit == "diagonal":
            a[ROW, ROW] = -a[ROW, ROW]
            return a
        return -a

    path = imported(tmp_path, edit_m=negate)
    with pytest.raises(InputError, match=r"M\.mtx: component\.frame\.fe\.mass: M has \d+ "
                                         "negative diagonal entr"):  # refused on import
        api.check(path, allow_mechanism=True, allow_indefinite=True)


@pytest.mark.parametrize(("clamped", "axes", "allowed"),
                         [("[1]", "[]", 0), ("", "[]", 6), ("", '["z"]', 7),
                          ("[1]", '["x", "z"]', 2)],
                         ids=["clamped", "free", "free+1-axis", "clamped+2-axes"])
def test_zero_energy_allowance_follows_the_tree(write_toml, clamped, axes, allowed):
    path = write_toml(two_beam_toml(clamped=clamped, free_axes=axes))
    assert zero_energy_allowance(load_structure(path)) == allowed
    rep = api.check(path)
    g = rep.global_fe
    lam = sla.eigh(g.stiffness.toarray(), g.mass.toarray(), eigvals_only=True)
    assert rep.global_check.n_zero == allowed == int(np.sum(np.abs(lam) <=
                                                            rep.global_check.zero_threshold))


def test_fe_eig_reports_rigid_modes_at_zero(write_toml, capsys):
    path = write_toml(two_beam_toml(clamped="", free_axes='["z"]'))
    code, out, _ = run(capsys, "fe-eig", str(path), "--modes", "9", "--json")
    data = json.loads(out)
    assert code == 0 and data["fe_hz"][:7] == [0.0] * 7 and data["fe_hz"][7] > 1.0
    assert data["n_rigid"] == 7 and data["rigid_cutoff_hz"] == 1e-3
    assert data["sturm"]["negative"] == 0 and data["sturm"]["ok"]
    code, _, err = run(capsys, "fe-eig", str(path), "--rigid-cutoff", "-1")
    assert code == 2 and "--rigid-cutoff" in err


@pytest.mark.parametrize("n_modes", [1, 2, 7], ids=["one", "two", "seven"])
def test_fewer_modes_than_the_rigid_cluster(write_toml, n_modes):
    """1 or 2 modes of a structure with 7 rigid-body modes: the dense solve's zeros (±7e-7
    rad²/s², its error) were spread enough to seem a gap inside the cluster, and the
    Sturm check then found none: 'no spectral gap found after the requested modes'."""
    path = write_toml(two_beam_toml(clamped="", free_axes='["z"]'))
    rep = api.fe_eig(path, n_modes)
    assert rep.result.sturm.ok and rep.result.frequencies_hz.tolist() == [0.0] * n_modes


def test_a_numerically_singular_indefinite_k_is_an_input_fault(tmp_path, capsys):
    """30 % of the bundled frame's K entries scaled by 1e16 (still symmetric, indefinite,
    numerically singular: no LDLᵀ of K ± δM is reliable): eig exited 1, 'SolverError: K -
    sigma M … singular', and check only warned 'eigenvalue counts not computed'. The counts
    come from dense eigenvalues (462 DOFs): both exit 2 naming the indefinite K."""
    shutil.copytree(MODELS / "imported_frame", tmp_path / "f")
    k = sp.coo_matrix(scipy.io.mmread(tmp_path / "f" / "K.mtx"))
    up = k.row <= k.col
    r, c, v = k.row[up], k.col[up], k.data[up]
    v = np.where(np.random.default_rng(0).random(v.size) < 0.3, v * 1e16, v)
    off = r != c
    scipy.io.mmwrite(tmp_path / "f" / "K.mtx", sp.coo_matrix(
        (np.r_[v, v[off]], (np.r_[r, c[off]], np.r_[c, r[off]])), shape=k.shape).tocsr(),
        symmetry="symmetric")
    toml = str(tmp_path / "f" / "imported_frame.toml")
    for argv in (["eig", toml, "--modes", "6"], ["check", toml]):
        code, _, err = run(capsys, *argv)
        assert code == 2 and "K not positive semi-definite" in err, err


def test_fe_eig_gives_every_mode(write_toml, capsys):
    """All N modes of the global FE model (it refused N: 'between 1 and N − 1'), equal to
    LAPACK's eigh of the assembled K, M; N + 1 refused naming --modes."""
    path = write_toml(two_beam_toml(clamped="", free_axes='["z"]'))
    gfe = api.fe_eig(path, 1).global_fe
    n = gfe.n_dof
    rep = api.fe_eig(path, n)
    ref = sla.eigh(gfe.stiffness.toarray(), gfe.mass.toarray(), eigvals_only=True)
    assert rep.result.sturm.ok and rep.result.eigenvalues.size == n
    np.testing.assert_allclose(rep.result.eigenvalues[7:], ref[7:], rtol=1e-9)
    code, _, err = run(capsys, "fe-eig", str(path), "--modes", str(n + 1))
    assert code == 2 and f"--modes: must be between 1 and {n}" in err


@pytest.mark.parametrize("command", ["eig", "fe_eig"], ids=["eig", "fe-eig"])
def test_rigid_cutoff_above_flexible_modes_names_them(write_toml, command):
    """A cut-off above flexible modes shows them as 0 Hz (as asked) and the warning says so
    with their frequencies; it said "10 zero-frequency modes … a mechanism or disconnected
    parts" for small.toml under --rigid-cutoff 100 (34.3, 65.7, 83.9 Hz shown as 0)."""
    import warnings

    path = write_toml(two_beam_toml(clamped="", free_axes='["z"]'))

    def hz(rep):
        return np.asarray(rep.cms_hz if command == "eig" else rep.result.frequencies_hz)

    flex = hz(getattr(api, command)(path, 11))[7:]
    cut = float(np.sqrt(flex[2] * flex[3]))              # between the 3rd and 4th mode
    with warnings.catch_warnings(record=True) as got:
        warnings.simplefilter("always")
        assert np.all(hz(getattr(api, command)(path, 11, rigid_hz=cut))[:10] == 0.0)
    text = [str(w.message) for w in got]
    assert not any("mechanism" in t for t in text), text
    assert any(f"3 mode(s) at {flex[0]:.4g} … {flex[2]:.4g} Hz are below the rigid-body "
               f"cut-off {cut:g} Hz" in t for t in text), text


def test_check_takes_a_loaded_structure(tmp_path):
    f = tmp_path / "s.toml"
    f.write_text(two_beam_toml())
    from_file, loaded = api.check(f), api.check(load_structure(f))
    assert loaded.global_fe.n_dof == from_file.global_fe.n_dof
    assert loaded.global_check == from_file.global_check


def free_rotations(a):
    """Node ``NODE``'s rotations condensed out of K and put back without stiffness (its
    elements pinned together there)."""
    k = a.toarray()
    r = 6 * 39 + np.arange(3, 6)
    o = np.setdiff1d(np.arange(k.shape[0]), r)
    out = np.zeros_like(k)
    out[np.ix_(o, o)] = k[np.ix_(o, o)] - k[np.ix_(o, r)] @ np.linalg.solve(k[np.ix_(r, r)],
                                                                           k[np.ix_(r, o)])
    return sp.lil_matrix(out)


def test_check_names_the_node_of_a_mechanism(tmp_path, capsys):
    """One part, 9 zero-energy modes: the error said "a mechanism … (K connects all its
    nodes)" and no node; it names the node whose rotations have no stiffness."""
    path = imported(tmp_path, edit_k=free_rotations)
    code, _, err = run(capsys, "check", str(path))
    assert code == 2 and "component 'frame': 9 zero-energy modes" in err
    assert (f"(K connects all its nodes): 3 mechanism mode(s): node {NODE}'s rotations have "
            "no stiffness (--allow-mechanism accepts it)") in err, err


PLATE_ROD_CUBE = """
name = "plate_rod_cube"
root = "base"
[material.steel]
E = 2.1e11
rho = 7800.0
nu = 0.29
[component.base]
fe = { generator = "solid_block", size = [0.6, 0.6, 0.1], elements = [3, 3, 1], material = "steel" }
[section.bar]
type = "circular_tube"
outer_diameter = 0.03
thickness = 0.015
[component.rod]
fe = { generator = "beam", length = 1.5, elements = 5, material = "steel", section = "bar", \
direction = [0, 0, -1] }
[component.tip.fe]
generator = "solid_block"
size = [0.1, 0.1, 0.1]
elements = [1, 1, 1]
material = "steel"
origin = [-0.05, -0.05, 0.0]
[boundary]
clamped = [1, 4, 13, 16]
[[attach]]
name = "rod"
component = "rod"
parent = "base"
parent_node = { spider = "rbe2", id = 500, centre = [0.3, 0.3, 0.1], radius = 0.15 }
node = 1
free_axes = ROD
[[attach]]
name = "tip"
component = "tip"
parent = "rod"
parent_node = 6
node = { spider = "rbe3", id = 9, centre = [0.0, 0.0, 0.0], nodes = [1, 2, 3, 4] }
free_axes = TIP
"""


@pytest.mark.parametrize(("rod", "tip", "zero"),
                         [('["z"]', '["x", "y", "z"]', 4), ('["z"]', '["z"]', 2),
                          ("[]", '["x", "y", "z"]', 3)],
                         ids=["rod-z-tip-xyz", "rod-z-tip-z", "rod-clamped-tip-xyz"])
def test_check_counts_the_joint_modes_of_solids_on_spiders(tmp_path, capsys, rod, tip, zero):
    """A clamped steel plate (hexahedra) carrying a rod on an RBE2, a steel cube on an RBE3 at
    its tip. K ± δM at the cut-off δ = 3.9e-5 rad²/s² (0.001 Hz) has a null pivot (δ M
    beside ε ‖K‖, λ_max ≈ 5e10): with the rod's free axis the check printed 'eigenvalue
    counts not computed (no reliable factorisation)' and skipped the mechanism test; it now
    counts at the shift the eigen-solve resolves (100 ε λ_max: 1.1e-3 rad²/s², 0.0052 Hz),
    the free joint axes' modes exactly, as fe-eig finds them."""
    path = tmp_path / "s.toml"
    path.write_text(PLATE_ROD_CUBE.replace("ROD", rod).replace("TIP", tip))
    g = api.check(path).global_check
    assert (g.n_zero, g.allowed, g.n_negative) == (zero, zero, 0)
    assert g.zero_threshold < (2 * np.pi * 0.01) ** 2
    code, out, _ = run(capsys, "check", str(path))
    assert code == 0 and f"assembled: {zero} zero-energy mode(s) (allowed {zero})" in out
    assert api.fe_eig(path, zero + 1).result.n_rigid() == zero
