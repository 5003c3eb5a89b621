"""Static condensation of massless DOFs (cmsgen.fe.condense), the condensed eigen-solutions
(cmsgen.analysis.condensed_eigen) and their use by fe-eig and eig."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg as sla
import scipy.sparse as sp

from cmsgen import api
from cmsgen.analysis.condensed_eigen import condensed_eigensolve, condensed_eigh
from cmsgen.assembly.global_fe import assemble_global
from cmsgen.fe.condense import massless_condensation, massless_dofs
from cmsgen.fe.generators import build_generated
from cmsgen.fe.io import write_matrix_market, write_nodes

DATA = Path(__file__).parents[1] / "data" / "nastran"
BEAM = {"generator": "beam", "length": 4.0, "elements": 40,
        "material": {"E": 7e10, "rho": 2700.0},
        "section": {"type": "general", "A": 1e-3, "Iy": 2e-7, "Iz": 1e-7, "J": 2e-7}}


def dense_condensed(k: np.ndarray, m: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, ...]:
    """Oracle: the Schur complement K_aa − K_ab K_bb⁻¹ K_ba written out densely."""
    a = np.setdiff1d(np.arange(k.shape[0]), b)
    x = np.linalg.solve(k[np.ix_(b, b)], k[np.ix_(b, a)])
    return k[np.ix_(a, a)] - k[np.ix_(a, b)] @ x, m[np.ix_(a, a)], -x


def spd(n: int, seed: int) -> np.ndarray:
    g = np.random.default_rng(seed).standard_normal((n, n))
    return g @ g.T + n * np.eye(n)


@pytest.mark.parametrize("massless", [[0], [1, 4], [0, 2, 3, 6]], ids=["one", "two", "four"])
def test_condensation_is_the_schur_complement(massless: list[int]) -> None:
    k = spd(8, 3)
    m = spd(8, 4)
    m[massless] = 0.0
    m[:, massless] = 0.0
    c = massless_condensation(sp.csr_matrix(k), sp.csr_matrix(m))
    kc, mc, r = dense_condensed(k, m, np.array(massless))
    assert c.dropped.tolist() == massless
    # both are the same O(n) products of well-conditioned (cond < 10) matrices: round-off
    np.testing.assert_allclose(c.stiffness.toarray(), kc, rtol=0, atol=1e-12 * np.abs(k).max())
    np.testing.assert_array_equal(c.mass.toarray(), mc)
    u_a = np.random.default_rng(1).standard_normal((8 - len(massless), 2))
    u = c.expand(u_a)
    np.testing.assert_allclose(u[massless], r @ u_a, atol=1e-12)
    np.testing.assert_allclose((k @ u)[massless], 0.0, atol=1e-12 * np.abs(k).max())


def test_interface_dofs_are_never_condensed() -> None:
    k, m = spd(5, 1), np.diag([1.0, 0.0, 0.0, 1.0, 1.0])
    c = massless_condensation(k, m, keep=np.array([2]))
    assert c.dropped.tolist() == [1] and c.kept.tolist() == [0, 2, 3, 4]


def test_round_off_mass_is_massless() -> None:
    assert massless_dofs(np.diag([1.0, 1e-13, 2e-12, 0.0])).tolist() == [1, 3]


def test_dense_null_space_of_mass() -> None:
    """A massless combination of coordinates (not a row): rotated and condensed."""
    k, v = spd(4, 7), np.linalg.qr(np.random.default_rng(2).standard_normal((4, 4)))[0]
    m = v @ np.diag([0.0, 1.0, 2.0, 3.0]) @ v.T
    lam, x = condensed_eigh(k, m)
    kt = v.T @ k @ v                             # oracle: condense coordinate 0 of V-space
    kc = kt[1:, 1:] - np.outer(kt[1:, 0], kt[0, 1:]) / kt[0, 0]
    ref = sla.eigh(kc, np.diag([1.0, 2.0, 3.0]), eigvals_only=True)
    np.testing.assert_allclose(lam, ref, rtol=1e-12)
    np.testing.assert_allclose(x.T @ m @ x, np.eye(3), atol=1e-12)


def lumped(spec: dict, name: str, d: Path) -> None:
    """A beam with lumped translational mass (row sums) and no rotary inertia, as files."""
    fe = build_generated(spec, "fe")
    m = fe.mass.toarray()
    diag = np.zeros(fe.n_dof)
    for t in range(3):
        rows = np.arange(t, fe.n_dof, 6)
        diag[rows] = m[np.ix_(rows, rows)].sum(axis=1)
    write_matrix_market(d / f"{name}_K.mtx", fe.stiffness)
    write_matrix_market(d / f"{name}_M.mtx", sp.diags(diag))
    write_nodes(d / f"{name}_nodes.csv", fe.node_ids, fe.coords)


def lumped_structure(d: Path, hub_set: str, arm_set: str) -> Path:
    lumped(BEAM, "hub", d)
    lumped({**BEAM, "length": 2.0, "elements": 20}, "arm", d)
    path = d / "s.toml"
    path.write_text(f'''name = "lumped"
root = "hub"
[component.hub]
fe = {{ stiffness = "hub_K.mtx", mass = "hub_M.mtx", nodes = "hub_nodes.csv" }}
modes = {{ set = "{hub_set}", normal = 30 }}
[component.arm]
fe = {{ stiffness = "arm_K.mtx", mass = "arm_M.mtx", nodes = "arm_nodes.csv" }}
modes = {{ set = "{arm_set}", normal = 20 }}
[[attach]]
name = "arm1"
component = "arm"
parent = "hub"
parent_node = 21
node = 1
orientation = {{ angles = [90, 0, 0] }}
[[attach]]
name = "arm2"
component = "arm"
parent = "hub"
parent_node = 41
node = 1
orientation = {{ angles = [0, 0, 90] }}
''')
    return path


def test_fe_eig_of_a_lumped_mass_structure(tmp_path: Path) -> None:
    path = lumped_structure(tmp_path, "constraint", "fixed")
    rep = api.fe_eig(path, 30)
    assert rep.result.sturm.ok
    g = assemble_global(rep.structure)
    k, m = g.stiffness.toarray(), g.mass.toarray()
    b = np.flatnonzero(np.abs(m).max(axis=1) == 0.0)     # the rotations of every node
    assert b.size == g.n_dof // 2
    kc, mc, _ = dense_condensed(k, m, b)
    ref, xr = sla.eigh(kc, mc, subset_by_index=[0, 29])
    lam = rep.result.eigenvalues
    # the same condensed pencil by two routes: round-off relative to the largest eigenvalue
    # of the 30 (the 6 rigid-body ones are ~1e-9 of it)
    np.testing.assert_allclose(lam, ref, rtol=0, atol=1e-9 * ref[-1])
    # flexible modes: the two Schur complements differ by ΔK, ΔM (round-off of K_ab K_bb⁻¹
    # K_ba, amplified by cond K_bb); first order, |Δλ_i| ≤ |x_i|ᵀ(|ΔK| + λ_i |ΔM|)|x_i| for
    # Xᵀ M X = I, plus each eigh's own n ε (|x_i|ᵀ|K||x_i| + λ_i |x_i|ᵀ|M||x_i|)
    cond = massless_condensation(g.stiffness, g.mass)
    assert np.array_equal(cond.kept, np.setdiff1d(np.arange(g.n_dof), b))
    d_k = np.abs(cond.stiffness.toarray() - kc)
    d_m = np.abs(cond.mass.toarray() - mc)
    ax = np.abs(xr)

    def quad(a: np.ndarray) -> np.ndarray:
        return np.einsum("ij,ij->j", ax, a @ ax)

    eps_n = kc.shape[0] * np.finfo(float).eps
    bound = quad(d_k) + ref * quad(d_m) + 2 * eps_n * (quad(np.abs(kc)) + ref * quad(np.abs(mc)))
    assert np.all(np.abs(lam[6:] - ref[6:]) <= bound[6:])
    assert np.all(bound[6:] <= 1e-6 * ref[6:])            # and the bound itself is tight
    x = rep.result.vectors
    np.testing.assert_allclose(x.T @ g.mass @ x, np.eye(30), atol=1e-9)


@pytest.mark.parametrize(("hub_set", "arm_set"), [("constraint", "fixed"),
                                                   ("constraint", "constraint"),
                                                   ("redundant", "fixed")],
                         ids=["constraint-fixed", "constraint-constraint", "redundant-fixed"])
def test_eig_of_a_lumped_mass_structure(tmp_path: Path, hub_set: str, arm_set: str) -> None:
    rep = api.eig(lumped_structure(tmp_path, hub_set, arm_set), 30, compare_fe=True)
    assert np.nanmax(np.abs(rep.difference_pct[6:30])) < 0.5


def dmig_structure(d: Path, mode_set: str) -> Path:
    shutil.copy(DATA / "dmig.pch", d / "dmig.pch")
    ids = [101, 102, 105, 106, 107, 108, 109, 201, 301, 302, 305, 306, 307, 308, 309]
    write_nodes(d / "nodes.csv", np.array(ids), np.column_stack(
        [0.1 * np.arange(15), np.zeros(15), np.zeros(15)]))
    path = d / "s.toml"
    path.write_text('name = "dmig"\nroot = "bus"\n[component.bus]\nfe = { format = "dmig", '
                    f'file = "dmig.pch", nodes = "nodes.csv" }}\nmodes = {{ set = "{mode_set}", '
                    'normal = 8 }\n')
    return path


@pytest.mark.parametrize("mode_set", ["free", "fixed"])
def test_dmig_with_ux_only(tmp_path: Path, mode_set: str) -> None:
    pytest.importorskip("pyNastran")
    path = dmig_structure(tmp_path, mode_set)
    chk = api.check(path)
    assert chk.checks["bus"].warnings == ()
    fe = api.fe_eig(path, 8)
    g = fe.global_fe
    ref = sla.eigh(g.stiffness.toarray(), g.mass.toarray(), eigvals_only=True)[:8]
    np.testing.assert_allclose(fe.result.eigenvalues, ref, rtol=1e-10, atol=1e-9 * ref[-1])
    rep = api.eig(path, 8, compare_fe=True)
    assert rep.n_rigid == 1
    # a root without joints: its normal modes (free = fixed here) are eigenvectors of the
    # whole, so the synthesis is exact to the eigen-solvers' round-off
    np.testing.assert_allclose(rep.cms_hz[1:8], rep.fe_hz[1:8], rtol=1e-9)


def test_condensed_eigensolve_regular_pencil_unchanged() -> None:
    k, m = sp.diags([0.0, 1.0, 4.0, 9.0]).tocsr(), sp.identity(4, format="csr")
    r = condensed_eigensolve(k, m, 2)
    np.testing.assert_allclose(r.eigenvalues, [0.0, 1.0], atol=1e-12)


@pytest.mark.parametrize("modal", [None, 20, 86], ids=["direct", "modal-20", "modal-every"])
def test_frf_of_a_lumped_mass_structure(tmp_path: Path, modal: int | None) -> None:
    # model D of lumped-mass components has a massless coordinate and massless combinations
    # (88 coordinates, 86 finite modes): --modal failed, "M is not positive definite … fails
    # at DOF 40", where eig condenses them (condensed_eigh)
    path = lumped_structure(tmp_path, "constraint", "fixed")
    text = path.read_text().replace("normal = 30 }", "normal = 30 }\ndamping = "
                                    "{ structural = 0.02 }", 1)
    path.write_text(text)
    kw = {"forces": ["arm1:21:uz"], "responses": ["arm2:21:uy", "hub:41:uz"], "fmin": 0.5,
          "fmax": 50.0, "points": 40}
    ref = api.frf(path, **kw)
    assert ref.dof["cms"] == 88
    if modal is None:               # the direct solve against the global FE model
        fe = api.frf(path, compare_fe=True, **kw)
        h, h_ref = fe.values, fe.fe_values
        tol = 1e-4       # 30 + 2 × 20 normal modes: the reduction's own error (4.2e-5)
    else:
        h, h_ref = api.frf(path, modal=modal, **kw).values, ref.values
        # every finite mode: the direct response to round-off; 20 modes: the truncation
        tol = 1e-9 if modal == 86 else 1e-2
    err = np.abs(h - h_ref).max(axis=1) / np.abs(h_ref).max(axis=1)
    assert np.all(err < tol), err
