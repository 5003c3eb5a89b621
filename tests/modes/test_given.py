"""Components supplied already reduced (cmsgen.modes.given), on pyNastran's se_test_n11."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest
import scipy.sparse as sp

from cmsgen import api
from cmsgen.errors import InputError, ModelError, ModeSetError
from cmsgen.fe.io import write_matrix_market, write_nodes
from cmsgen.fe.rigid import rigid_body_modes
from cmsgen.modes import Interface
from cmsgen.modes.given import ReducedFE, given_mode_set, reduced_fe

DATA = Path(__file__).parents[1] / "data" / "nastran"


def se_structure(d: Path, frames: str) -> Path:
    for f in ("se_test_n11.op4", "se_test_n11.pch"):
        shutil.copy(DATA / f, d / f)
    path = d / "s.toml"
    path.write_text(f'''name = "se"
root = "n11"
[component.n11]
fe = {{ format = "op4", file = "se_test_n11.op4", bdf = "se_test_n11.pch", frames = "{frames}" }}
modes = {{ set = "given" }}
''')
    return path


def test_se_test_n11_imports_and_checks_cleanly(tmp_path: Path) -> None:
    """11 boundary grids (5 of them without rotations: zero rows of K and M, absent) + 39
    QSET SPOINTs. Its KAA is rigid-body free in the grids' CP frame 20110001 (residual
    1.5e-12), not in their CD frames 20110002/3, tilted 0.15° and 0.004° from it (4e-4)."""
    pytest.importorskip("pyNastran")
    rep = api.check(se_structure(tmp_path, "cp"))
    fe, chk = rep.components["n11"], rep.checks["n11"]
    assert isinstance(fe, ReducedFE)
    assert (fe.n_boundary, fe.n_modal, int(fe.absent.sum())) == (11, 39, 3 + 15)
    assert chk.warnings == () and chk.n_zero == 6 and chk.rigid_residual < 1e-10
    cd = api.check(se_structure(tmp_path, "cd")).checks["n11"]
    assert cd.rigid_residual > 1e-5 and any("K Φ_r residual" in w for w in cd.warnings)


def test_se_test_n11_synthesis_equals_its_fe(tmp_path: Path) -> None:
    """A root alone with its whole reduced basis: eig equals fe-eig (both the 90 DOFs)."""
    pytest.importorskip("pyNastran")
    path = se_structure(tmp_path, "cp")
    rep = api.eig(path, 20, compare_fe=True)
    assert rep.n_rigid == 6 and rep.n_dof == 90
    # flexible modes 113 Hz … : the same pencil in two bases, each solved by LAPACK with a
    # backward error ~ eps (‖K‖ + λ‖M‖) ‖x‖² on λ (x M-normalised: large where the mode lives
    # on the 1e-8 rotational masses), 10 × over that first-order estimate for the two solves
    # and the change of basis; the six rigid-body ones (round-off) compared as zeros
    fe = api.fe_eig(path, 20)
    k, m = fe.global_fe.stiffness.toarray(), fe.global_fe.mass.toarray()
    lam, x = fe.result.eigenvalues[6:], fe.result.vectors[:, 6:]
    bound = 100 * 2.2e-16 * (np.linalg.norm(k, 2) / lam + np.linalg.norm(m, 2)) * (
        np.linalg.norm(x, axis=0) ** 2)
    rel = np.abs(rep.cms_hz[6:] / rep.fe_hz[6:] - 1.0)
    assert np.all(rel <= bound), (rel, bound)
    assert rep.cms_hz[:6].max() < 4e-3 and rep.fe_hz[:6].max() < 4e-3 < rep.fe_hz[6]
    assert np.all(rep.mac_value[6:] > 0.999)


def craig_bampton(n_modal: int = 4) -> tuple[sp.csr_matrix, sp.csr_matrix]:
    """A free two-node reduced component: boundary mass and spring with modal coupling."""
    rng = np.random.default_rng(4)
    xyz = np.array([[0.0, 0, 0], [1.0, 0.5, 0]])
    phi = rigid_body_modes(xyz)
    g = rng.standard_normal((12, 12))
    kb = g @ g.T
    p = np.eye(12) - phi @ np.linalg.pinv(phi)            # K_bb Φ_r = 0
    kb = p @ kb @ p
    k = sp.block_diag([kb, np.diag(np.arange(1.0, n_modal + 1) * 100)]).toarray()
    m = np.eye(12 + n_modal)
    m[:12, 12:] = 0.1 * rng.standard_normal((12, n_modal))
    m = 0.5 * (m + m.T) + np.eye(12 + n_modal)
    return sp.csr_matrix(k), sp.csr_matrix(m)


def test_pseudo_nodes_carry_the_rigid_motion() -> None:
    k, m = craig_bampton()
    fe = reduced_fe(k, m, [3, 8], np.array([[0.0, 0, 0], [1.0, 0.5, 0]]))
    phi = rigid_body_modes(fe.coords)
    phi[fe.absent] = 0.0
    # K annihilates the boundary's rigid motions with q = 0, so K_x annihilates Φ_r
    assert abs(fe.stiffness @ phi).max() < 1e-12 * abs(k).max()
    kk, mm = fe.reduced_matrices()
    assert abs(kk - k).max() < 1e-13 * abs(k).max() and abs(mm - m).max() < 1e-14


@pytest.mark.parametrize(("node", "match"), [(5, "not a boundary node")], ids=["interior"])
def test_joint_must_be_a_boundary_node(node: int, match: str) -> None:
    k, m = craig_bampton()
    fe = reduced_fe(k, m, [3, 8], np.array([[0.0, 0, 0], [1.0, 0.5, 0]]))
    with pytest.raises(ModeSetError, match=match):
        given_mode_set(fe, [Interface(node, np.eye(3), (True,) * 3, True)], [])


def test_child_basis_is_zero_at_the_joint() -> None:
    k, m = craig_bampton()
    fe = reduced_fe(k, m, [3, 8], np.array([[0.0, 0, 0], [1.0, 0.5, 0]]))
    ms = given_mode_set(fe, [Interface(3, np.eye(3), (True,) * 3, True)], [])
    assert ms.kinds == ("normal",) * 4 + ("constraint",) * 6 and ms.n_rigid == 0
    assert abs(ms.vectors[:6]).max() == 0.0                   # node 3 stays on the joint


def given_root(d: Path, k: sp.spmatrix, m: sp.spmatrix) -> Path:
    """A structure of one given component ``c`` (Matrix Market K, M over boundary nodes 3 and
    8 + modal coordinates), written into ``d``."""
    write_matrix_market(d / "K.mtx", k)
    write_matrix_market(d / "M.mtx", m)
    write_nodes(d / "n.csv", np.array([3, 8]), np.array([[0.0, 0, 0], [1.0, 0.5, 0]]))
    path = d / "s.toml"
    path.write_text('name = "g"\nroot = "c"\n[component.c]\nfe = { stiffness = "K.mtx", '
                    'mass = "M.mtx", nodes = "n.csv", boundary = [3, 8] }\n'
                    'modes = { set = "given" }\n')
    return path


def test_matrix_market_given_root(tmp_path: Path) -> None:
    """The Matrix Market form (boundary = [ids]); eig (all coordinates) equals fe-eig."""
    k, m = craig_bampton()
    path = given_root(tmp_path, k, m)
    rep = api.eig(path, 12, compare_fe=True)
    np.testing.assert_allclose(rep.cms_hz[6:], rep.fe_hz[6:], rtol=1e-9)
    path.write_text(path.read_text().replace('"given"', '"fixed"'))
    with pytest.raises(InputError, match=r'component.c.modes: .*takes modes.set = "given"'):
        api.eig(path, 12)
    path.write_text(path.read_text().replace('"fixed"', '"given", normal = 4'))
    with pytest.raises(InputError, match="normal and imaginary do not apply"):
        api.eig(path, 12)


def test_se_test_n11_between_two_beams(tmp_path: Path) -> None:
    """se_test_n11 as a child joined at boundary grid 20110010 carrying a beam at another
    boundary grid, 20110020: its other boundary DOFs and its modes stay coordinates, and the
    synthesis matches the global FE model (the beams' constraint sets truncated at 20
    modes: the error is theirs, < 0.01 % measured)."""
    pytest.importorskip("pyNastran")
    se_structure(tmp_path, "cp")
    beam = ('{ generator = "beam", length = 4.0, elements = 8, material = { E = 7e10, '
            'rho = 2700.0 }, section = { type = "general", A = 1e-2, Iy = 1e-5, Iz = 1e-5, '
            'J = 2e-5 } }')
    path = tmp_path / "child.toml"
    path.write_text(f'''name = "se_child"
root = "bus"
[component.bus]
fe = {beam}
modes = {{ set = "constraint", normal = 20 }}
[component.n11]
fe = {{ format = "op4", file = "se_test_n11.op4", bdf = "se_test_n11.pch", frames = "cp" }}
modes = {{ set = "given" }}
[[attach]]
name = "se"
component = "n11"
parent = "bus"
parent_node = 9
node = 20110010
[[attach]]
name = "arm"
component = "bus"
parent = "se"
parent_node = 20110020
node = 1
''')
    rep = api.eig(path, 20, compare_fe=True)
    assert np.nanmax(np.abs(rep.difference_pct[6:20])) < 0.01
    assert np.all(rep.mac_value[6:20] > 0.99)


@pytest.mark.parametrize("command", ["fe_eig", "eig", "check"])
def test_a_negative_modal_stiffness_is_named_as_a_modal_coordinate(tmp_path: Path,
                                                                   command: str) -> None:
    """A given component whose 3rd modal coordinate has a negative stiffness: the refusal
    names 'c: modal coordinate 3' (or model D's column); it named the pseudo-node DOF
    'c:9:uz', a node the component does not have (its nodes are 3 and 8)."""
    k, m = craig_bampton()
    k = k.tolil()
    k[14, 14] = -300.0
    path = given_root(tmp_path, k.tocsr(), m)
    with pytest.raises((InputError, ModelError)) as err:      # check: exit 2 either way
        {"fe_eig": lambda: api.fe_eig(path, 10), "eig": lambda: api.eig(path, 10),
         "check": lambda: api.check(path)}[command]()
    text = str(err.value)
    assert "not positive semi-definite" in text and ":9:" not in text, text
    assert "c: modal coordinate 3" in text or "generalised coordinate c:" in text, text
