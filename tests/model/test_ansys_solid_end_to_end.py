"""ansys-mapdl-reader's ``file.full`` (a 321-node solid beam) on a platform, through an RBE2.

The file holds K and M of the solid with its z = 0 face clamped: ANSYS removed the 63 rows and
columns of that face. Attached by an RBE2 spider on that face, the face moves rigidly with
the platform node; the dropped couplings follow from the free solid's rigid-body invariance,
K_fh R_h = −K_ff R_f, so the solid's strain energy is that of the relative motion,
½ (u_f − R_f u_p)ᵀ K_ff (u_f − R_f u_p), and its kinetic energy ½ u̇_fᵀ M_ff u̇_f (the face's
own mass is not in the file). The test writes that model itself, densely, from the file's
equations and compares ``eig --compare-fe`` (every mode kept) with it.

The file's units are lbf, in, s. Read with ``units = "lbf-in"`` it is converted to SI on
import: on the platform converted to SI by hand (E, ρ, A, I, length) it must give the
file-unit reference's frequencies (they are unit-independent). On the bundled SI
``models/timoshenko_beam.toml`` (tip node 41) it must equal its twin written wholly in the
file's units, within the resolution of this ill-conditioned pencil measured by two
independent solvers.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg as sla
import scipy.sparse.linalg as spla

from cmsgen.assembly.global_fe import assemble_global
from cmsgen.cli.main import main
from cmsgen.geometry.rotations import dcm
from cmsgen.model.components import build_component
from cmsgen.model.loader import load_structure

examples = pytest.importorskip("ansys.mapdl.reader.examples")

ANGLES = (0.0, 90.0, 0.0)                    # the solid's z axis along the platform's x
CENTRE = (0.5, 0.5, 0.0)                     # centre of the clamped face
INCH, LBF = 0.0254, 4.4482216152605          # m and N per file unit (exact definitions)
MODELS = Path(__file__).resolve().parents[2] / "models"


def _face_and_file():
    from cmsgen.fe.io.ansys import read_ansys_full

    full = read_ansys_full(examples.fullfile)
    return np.unique(full.nodes[full.constrained]).tolist(), full


def _toml(face: list[int], normal: str) -> str:
    return f"""
name = "platform_with_ansys_beam"
root = "platform"

[material.steel_in]                          # the file's units: lbf, in, s
E = 3.0e7
rho = 7.3e-4
nu = 0.3

[component.platform]
modes = {{ set = "constraint", normal = {normal} }}

[component.platform.fe]
generator = "beam"
length = 10.0
elements = 10
material = "steel_in"
section = {{ type = "general", A = 0.5, Iy = 0.05, Iz = 0.05, J = 0.1 }}

[component.beam]
fe = {{ format = "ansys", file = "file.full", result = "HexBeam.cdb" }}
modes = {{ set = "constraint", normal = {normal} }}

[[attach]]
name = "beam"
component = "beam"
parent = "platform"
parent_node = 11
node = {{ spider = "rbe2", id = 1000, centre = {list(CENTRE)}, nodes = {face} }}
orientation = {{ sequence = "zyx", angles = {list(ANGLES)} }}
"""


def _rigid(r: np.ndarray) -> np.ndarray:
    """(3k, 6): u_i = u + θ × r_i, θ × r = (θ_y r_z − θ_z r_y, θ_z r_x − θ_x r_z, …)."""
    out = np.zeros((len(r), 3, 6))
    out[:, :, :3] = np.eye(3)
    x, y, z = r.T
    out[:, 0, 4], out[:, 0, 5] = z, -y
    out[:, 1, 3], out[:, 1, 5] = -z, x
    out[:, 2, 3], out[:, 2, 4] = y, -x
    return out.reshape(-1, 6)


def _reference_hz(path, full) -> np.ndarray:
    from ansys.mapdl.reader import Archive

    plat = build_component(load_structure(path), "platform")
    ap = plat.active_dofs
    free = ~full.constrained
    kf = full.stiffness[free][:, free].toarray()
    mf = full.mass[free][:, free].toarray()
    kf, mf = np.triu(kf) + np.triu(kf, 1).T, np.triu(mf) + np.triu(mf, 1).T   # one triangle
    arch = Archive(examples.hexarchivefile, parse_vtk=False)
    xyz = dict(zip(arch.nnum.tolist(), arch.nodes[:, :3].tolist(), strict=True))
    r = np.array([xyz[int(n)] for n in full.nodes[free]]) - CENTRE
    rig = _rigid(r).reshape(-1, 3, 6)[np.arange(r.shape[0]), full.dofs[free]]   # (nf, 6)
    ct = dcm("zyx", ANGLES, degrees=True, body=True).T
    sel = np.zeros((6, ap.size))                   # platform node 11 from its DOFs
    sel[np.arange(6), np.searchsorted(ap, 6 * plat.node_index(11) + np.arange(6))] = 1.0
    n_p, n_f = ap.size, kf.shape[0]
    s = np.hstack([-rig @ np.kron(np.eye(2), ct) @ sel, np.eye(n_f)])   # w = u_f − R_f u_p
    k = s.T @ kf @ s
    m = np.zeros_like(k)
    m[n_p:, n_p:] = mf
    k[:n_p, :n_p] += plat.stiffness[ap][:, ap].toarray()
    m[:n_p, :n_p] += plat.mass[ap][:, ap].toarray()
    lam = sla.eigh(k, m, eigvals_only=True)
    return np.sqrt(np.abs(lam)) / (2 * np.pi)


@pytest.fixture(scope="module")
def case(tmp_path_factory):
    d = tmp_path_factory.mktemp("ansys")
    shutil.copy(examples.fullfile, d / "file.full")
    shutil.copy(examples.hexarchivefile, d / "HexBeam.cdb")
    face, full = _face_and_file()
    assert len(face) == 21
    path = d / "s.toml"
    path.write_text(_toml(face, '"all"'))
    return path, face, _reference_hz(path, full)


def _eig(capsys, path, modes: int) -> dict:
    assert main(["eig", str(path), "--modes", str(modes), "--compare-fe", "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_every_mode_kept_equals_global_fe_and_the_written_model(capsys, case) -> None:
    path, _, ref = case
    out = _eig(capsys, path, 60)                     # the lowest 60 of the ~1000 (time)
    assert out["dof"]["fe"] == out["dof"]["cms"] == ref.size
    fmax, ref = ref.max(), ref[:60]
    # one pencil in three bases: λ_k to ~1e-13 λ_max / λ_k (≤ 1e-8 here); rigid modes ≈ 0
    for a in (np.array(out["fe_hz"]), np.array(out["cms_hz"])):
        np.testing.assert_allclose(a[6:] ** 2, ref[6:] ** 2, rtol=1e-7)
        assert np.all(a[:6] < 1e-6 * fmax)


def test_thirty_modes_within_a_third_of_a_percent(capsys, tmp_path, case) -> None:
    path, face, ref = case
    small = path.with_name("s30.toml")
    small.write_text(_toml(face, "30"))
    out = _eig(capsys, small, 30)
    cms = np.array(out["cms_hz"])
    np.testing.assert_allclose(out["fe_hz"][6:], ref[6:30], rtol=1e-7)
    assert np.max(np.abs(cms[6:] - ref[6:30]) / ref[6:30]) < 3e-3


def test_a_rotation_of_a_solid_node_is_refused(capsys, case) -> None:
    # the structure with 30 normal modes a component, not every mode: the refusal is of the
    # address, whatever the reductions kept (every mode of the solid is a dense solve)
    path, face, _ = case
    path = path.with_name("s30_refused.toml")
    path.write_text(_toml(face, "30"))
    node = int(np.setdiff1d(np.arange(1, 322), face)[0])
    code = main(["frf", str(path), "--force", f"beam:{node}:rx", "--response",
                 f"beam:{node}:ux", "--fmin", "1", "--fmax", "2", "--points", "2"])
    assert code == 2
    assert f"beam:{node}:rx: node {node} of 'beam' carries ux uy uz only" in \
        capsys.readouterr().err


def _with_solid(text: str, parent: str, tip: int, centre: list[float], units: str) -> str:
    return text + f"""
[component.solid]
fe = {{ format = "ansys", file = "file.full", result = "HexBeam.cdb"{units} }}
modes = {{ set = "constraint", normal = "all" }}

[[attach]]
name = "solid"
component = "solid"
parent = "{parent}"
parent_node = {tip}
node = {{ spider = "rbe2", id = 1000, centre = {centre}, nodes = {{FACE}} }}
orientation = {{ sequence = "zyx", angles = {list(ANGLES)} }}
"""


def _bundled_si(face: list[int]) -> str:
    """models/timoshenko_beam.toml (SI, clamped at node 1), every mode kept, with the file's
    solid read with units = "lbf-in" at the tip node 41 (the structure file is SI: metres)."""
    old = 'modes = { set = "free", normal = 40 }'
    text = (MODELS / "timoshenko_beam.toml").read_text()
    assert old in text
    text = text.replace(old, 'modes = { set = "constraint", normal = "all" }')
    return _with_solid(text, "beam", 41, [c * INCH for c in CENTRE],
                       ', units = "lbf-in"').replace("{FACE}", str(face))


def _twin_in_file_units(face: list[int]) -> str:
    """The same structure written wholly in the file's units (lbf, in, s), by hand: E in
    lbf/in² (× L²/F), ρ in lbf·s²/in⁴ (× L⁴/F), A in in², I and J in in⁴, length in in."""
    f_l2, f_l4 = LBF / INCH**2, LBF / INCH**4
    text = f"""
name = "timoshenko_beam_in"
root = "beam"

[material.aluminium]
E = {7.2e10 / f_l2!r}
rho = {2700.0 / f_l4!r}
nu = 0.3

[section.equivalent]
type = "general"
A = {4.900e-4 / INCH**2!r}
Iy = {7.520e-5 / INCH**4!r}
Iz = {7.520e-5 / INCH**4!r}
J = {1.4555e-4 / INCH**4!r}
ky = 1.0e6
kz = 1.0e6

[component.beam]
modes = {{ set = "constraint", normal = "all" }}

[component.beam.fe]
generator = "beam"
length = {30.0 / INCH!r}
elements = 40
material = "aluminium"
section = "equivalent"

[boundary]
clamped = [1]
"""
    return _with_solid(text, "beam", 41, list(CENTRE), "").replace("{FACE}", str(face))


def test_lbf_in_file_on_the_bundled_si_beam_equals_its_twin_in_file_units(capsys,
                                                                          tmp_path) -> None:
    shutil.copy(examples.fullfile, tmp_path / "file.full")
    shutil.copy(examples.hexarchivefile, tmp_path / "HexBeam.cdb")
    face, _ = _face_and_file()
    si, twin = tmp_path / "si.toml", tmp_path / "in.toml"
    si.write_text(_bundled_si(face))
    twin.write_text(_twin_in_file_units(face))
    n = 40
    a, b = _eig(capsys, si, n), _eig(capsys, twin, n)
    assert a["dof"]["fe"] == a["dof"]["cms"] == b["dof"]["fe"]
    ref = np.array(b["fe_hz"])                    # the structure in the file's own units
    assert ref[0] > 1.0                           # clamped: no rigid-body mode
    # frequencies are unit-independent; the pencils differ by the exact diagonal scaling
    # (round-off) and every mode is kept (CMS = FE). A millimetre steel solid on a 30 m
    # shear-rigid beam resolves its low eigenvalues only coarsely in double precision: how
    # coarsely is measured here, by two independent backward-stable solvers of the same global
    # pencil (dense LAPACK eigh and ARPACK shift-invert; 1e-3 apart on λ_1); every route must
    # agree within ten times that spread (a unit slip moves modes by factors, and a wrong
    # synthesis by 23 % was seen before the Rayleigh-quotient fix)
    g = assemble_global(load_structure(twin))
    k, m = g.stiffness.tocsc(), g.mass.tocsc()
    lam_d = sla.eigh(k.toarray(), m.toarray(), eigvals_only=True, subset_by_index=[0, n - 1])
    lam_a = np.sort(spla.eigsh(k, n, m, sigma=-1.0, return_eigenvectors=False))
    # their absolute disagreement is the solvers' resolution ε‖K‖‖M⁻¹‖, the same for every
    # mode: relative to λ_k it is largest on the lowest
    spread = np.abs(lam_d - lam_a).max() / lam_d
    assert spread[0] < 1e-2                       # the solvers themselves are close
    for hz in (a["fe_hz"], a["cms_hz"], b["cms_hz"]):
        rel = np.abs(np.array(hz) ** 2 / ref ** 2 - 1.0)
        assert np.all(rel <= 10 * spread + 1e-9), (rel / (10 * spread + 1e-9)).max()
    # a unit slip would move the solid's modes by a factor (F/L)^(1/2) ≈ 13 or L^(-1/2)
    assert a["fe_hz"][-1] > 100 * a["fe_hz"][0]


def _si_platform_toml(face: list[int]) -> str:
    """``_toml``'s platform converted by hand to SI (E × F/L², ρ × F/L⁴, A × L², I, J × L⁴,
    length × L), the solid read with units = "lbf-in" and the spider centre in metres."""
    text = _toml(face, '"all"')
    for old, new in (("E = 3.0e7", f"E = {3.0e7 * LBF / INCH**2!r}"),
                     ("rho = 7.3e-4", f"rho = {7.3e-4 * LBF / INCH**4!r}"),
                     ("length = 10.0", f"length = {10.0 * INCH!r}"),
                     ("A = 0.5, Iy = 0.05, Iz = 0.05, J = 0.1",
                      f"A = {0.5 * INCH**2!r}, Iy = {0.05 * INCH**4!r}, "
                      f"Iz = {0.05 * INCH**4!r}, J = {0.1 * INCH**4!r}"),
                     ('result = "HexBeam.cdb" }', 'result = "HexBeam.cdb", units = "lbf-in" }'),
                     (f"centre = {list(CENTRE)}", f"centre = {[c * INCH for c in CENTRE]}")):
        assert old in text
        text = text.replace(old, new)
    return text


def test_lbf_in_file_on_an_si_platform_equals_the_file_unit_reference(capsys, case) -> None:
    path, face, ref = case                         # ref: the model written in lbf, in, s
    si = path.with_name("si.toml")
    si.write_text(_si_platform_toml(face))
    out = _eig(capsys, si, 60)
    assert out["dof"]["fe"] == out["dof"]["cms"] == ref.size
    fmax, ref = ref.max(), ref[:60]
    # frequencies are unit-independent; the SI pencil is the file's under an exact diagonal
    # congruence (round-off), so the bound is the first test's: λ_k to <= 1e-8
    for a in (np.array(out["fe_hz"]), np.array(out["cms_hz"])):
        np.testing.assert_allclose(a[6:] ** 2, ref[6:] ** 2, rtol=1e-7)
        assert np.all(a[:6] < 1e-6 * fmax)
