"""FE model checks (cmsgen.fe.checks): correct models pass, scrambled DOF orders are flagged."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest
import scipy.linalg as sla
import scipy.sparse as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from cmsgen.fe.checks import FECheck, check_fe, format_check
from cmsgen.fe.frame import assemble_frame
from cmsgen.fe.material import Material
from cmsgen.fe.model import FEModel
from cmsgen.fe.section import circular_tube
from cmsgen.geometry.rotations import dcm
from profiles import examples

RHO, SECTION = 2700.0, circular_tube(0.05, 0.002)


def box(stations: int = 4, rotation: np.ndarray | None = None,
        shift: np.ndarray | None = None, split: bool = False) -> tuple[FEModel, np.ndarray]:
    """A square-section space frame (4 longerons, rings, diagonals) and its elements.

    ``split`` halves every element (mid-nodes added): the same structure, another mesh.
    """
    corners = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    x = np.repeat(np.linspace(0.0, 3.0, stations), 4)
    xyz = np.column_stack([x, np.tile(corners, (stations, 1))])
    k = np.arange(4 * stations).reshape(stations, 4)
    el = np.vstack([np.column_stack([k[:-1].ravel(), k[1:].ravel()]),
                    np.column_stack([k.ravel(), np.roll(k, -1, axis=1).ravel()]),
                    np.column_stack([k[:-1].ravel(), np.roll(k[1:], -1, axis=1).ravel()])])
    if split:
        mid = 0.5 * (xyz[el[:, 0]] + xyz[el[:, 1]])
        m = xyz.shape[0] + np.arange(el.shape[0])
        xyz = np.vstack([xyz, mid])
        el = np.vstack([np.column_stack([el[:, 0], m]), np.column_stack([m, el[:, 1]])])
    if rotation is not None:
        xyz = xyz @ rotation.T
    if shift is not None:
        xyz = xyz + shift
    fe = assemble_frame(xyz, 10 + np.arange(xyz.shape[0]), el, Material(E=7e10, rho=RHO),
                        SECTION, source="box")
    return fe, el


@pytest.fixture(scope="module")
def frame() -> FEModel:
    return box()[0]


def dense_counts(fe: FEModel, delta: float) -> tuple[int, int]:
    """Negative and zero eigenvalue counts from a dense generalised eigensolver (oracle)."""
    a = fe.active_dofs
    lam = sla.eigh(fe.stiffness[a][:, a].toarray(), fe.mass[a][:, a].toarray(),
                   eigvals_only=True)
    return int(np.sum(lam < -delta)), int(np.sum(np.abs(lam) <= delta))


def test_correct_frame_passes(frame: FEModel) -> None:
    c = check_fe(frame)
    assert c.ok and c.warnings == ()
    assert (c.n_zero, c.n_negative) == (6, 0) == (dense_counts(frame, c.zero_threshold)[1], 0)
    assert c.rigid_residual < 1e-13 and c.symmetry_residual_k == c.symmetry_residual_m == 0.0
    assert c.mass_positive_definite and c.mass_isotropy_residual < 1e-13


def test_mass_properties_closed_form_and_mesh_independent(frame: FEModel) -> None:
    _, el = box()
    xyz = frame.coords
    length = np.linalg.norm(xyz[el[:, 1]] - xyz[el[:, 0]], axis=1)
    seg = RHO * SECTION.A * length
    centre = (seg[:, None] * 0.5 * (xyz[el[:, 0]] + xyz[el[:, 1]])).sum(axis=0) / seg.sum()
    c, fine = check_fe(frame), check_fe(box(split=True)[0])
    assert c.mass == pytest.approx(seg.sum(), rel=1e-13)
    np.testing.assert_allclose(c.centre_of_mass, centre, rtol=0, atol=1e-13)
    # the consistent mass is exact for rigid motions: a finer mesh gives the same inertia
    np.testing.assert_allclose(c.inertia, fine.inertia, rtol=0, atol=1e-12 * c.inertia.max())
    assert fine.ok


def _perm_nodes(n: int) -> np.ndarray:
    return (6 * np.random.default_rng(1).permutation(n)[:, None] + np.arange(6)).ravel()


def _per_node(order: list[int]) -> Callable[[int], np.ndarray]:
    return lambda n: (6 * np.arange(n)[:, None] + np.array(order)).ravel()


SCRAMBLES: list[tuple[str, Callable[[int], np.ndarray] | None, Callable | None]] = [
    ("nodes-permuted", _perm_nodes, None),
    ("rotations-translations-swapped", _per_node([3, 4, 5, 0, 1, 2]), None),
    ("ux-uy-swapped", _per_node([1, 0, 2, 4, 3, 5]), None),
    ("rotations-reversed", _per_node([0, 1, 2, 5, 4, 3]), None),
    ("coordinates-in-mm", None, lambda x: 1000.0 * x),
    ("two-nodes-coordinates-swapped", None, lambda x: x[np.r_[1, 0, 2:x.shape[0]]]),
    ("coordinates-y-z-swapped", None, lambda x: x[:, [0, 2, 1]]),
]


@pytest.mark.parametrize(("dofs", "coords"), [s[1:] for s in SCRAMBLES],
                         ids=[s[0] for s in SCRAMBLES])
def test_scrambled_dof_order_is_flagged(frame: FEModel, dofs, coords) -> None:
    k, m, xyz = frame.stiffness, frame.mass, frame.coords
    if dofs is not None:
        p = dofs(frame.n_nodes)
        k, m = k[p][:, p], m[p][:, p]
    if coords is not None:
        xyz = coords(xyz)
    bad = FEModel(k, m, frame.node_ids, xyz, source="scrambled")
    c = check_fe(bad)
    assert c.n_zero == 6 and c.n_negative == 0          # a permutation keeps the spectrum
    assert c.rigid_residual > 1e-4
    assert any("DOF order or node coordinates probably wrong" in w for w in c.warnings)
    assert not c.ok


def test_residual_without_counts_quotes_no_count(frame: FEModel, monkeypatch) -> None:
    """A K whose counts have no reliable factorisation (n_zero -1) and strained by rigid-body
    motions: warned of the residual, not as 'only -1 zero eigenvalue(s)' (found by fuzzing:
    an imported K with a third of its entries scaled by 1e16)."""
    import cmsgen.fe.checks as checks

    monkeypatch.setattr(checks, "_counts", lambda k, m, delta: (-1, -1, delta))
    p = _per_node([0, 1, 2, 5, 4, 3])(frame.n_nodes)
    c = check_fe(FEModel(frame.stiffness[p][:, p], frame.mass[p][:, p], frame.node_ids,
                         frame.coords, source="scrambled"))
    assert any("rigid-body motions of the nodes strain the model" in w for w in c.warnings)
    assert not any("-1" in w for w in c.warnings), c.warnings


def test_rotation_translation_swap_also_breaks_translational_mass(frame: FEModel) -> None:
    p = _per_node([3, 4, 5, 0, 1, 2])(frame.n_nodes)
    c = check_fe(FEModel(frame.stiffness[p][:, p], frame.mass[p][:, p], frame.node_ids,
                         frame.coords))
    assert c.mass_isotropy_residual > 0.1
    assert any("translations and rotations probably mixed up" in w for w in c.warnings)


def test_grounded_model(frame: FEModel) -> None:
    absent = np.zeros(frame.n_dof, bool)
    absent[:6] = True                                   # node 10 clamped
    mask = sp.diags((~absent).astype(float))
    fe = FEModel(mask @ frame.stiffness @ mask, mask @ frame.mass @ mask, frame.node_ids,
                 frame.coords, absent=absent)
    c = check_fe(fe)
    assert (c.n_zero, c.n_negative) == (0, 0) == dense_counts(fe, c.zero_threshold)[::-1]
    assert c.n_dof == frame.n_dof - 6 and c.n_absent == 6
    assert [w for w in c.warnings if "grounded" in w] and not [
        w for w in c.warnings if "probably wrong" in w]


def test_indefinite_stiffness_counted(frame: FEModel) -> None:
    lam = sla.eigh(frame.stiffness.toarray(), frame.mass.toarray(), eigvals_only=True)
    sigma = 0.5 * lam[6]                                # between rigid modes and first flexible
    fe = frame.with_matrices(stiffness=frame.stiffness - sigma * frame.mass)
    c = check_fe(fe)
    assert (c.n_negative, c.n_zero) == (6, 0) == dense_counts(fe, c.zero_threshold)
    assert any("not positive semi-definite: 6 eigenvalue(s)" in e for e in c.errors)
    assert c.kinds == ("indefinite",) and not c.ok


def test_disconnected_parts_show_twelve_zero_modes(frame: FEModel) -> None:
    other = box(shift=np.array([0.0, 5.0, 0.0]))[0]
    fe = FEModel(sp.block_diag([frame.stiffness, other.stiffness]),
                 sp.block_diag([frame.mass, other.mass]),
                 np.r_[frame.node_ids, other.node_ids + 1000], np.vstack([frame.coords,
                                                                         other.coords]))
    c = check_fe(fe)
    assert c.n_zero == 12 == dense_counts(fe, c.zero_threshold)[1]
    assert c.rigid_residual < 1e-13
    assert any("12 zero-energy modes" in e for e in c.errors)
    assert c.kinds == ("mechanism",) and not c.ok


def test_massless_rotations_are_condensed(frame: FEModel) -> None:
    """Lumped mass without rotary inertia: the counts run on the condensed pencil (which has
    exactly the finite eigenvalues), so the frame's 6 rigid-body modes, and no warning."""
    trans = np.tile(np.r_[np.ones(3), np.zeros(3)], frame.n_nodes)
    lumped = sp.diags(np.asarray(frame.mass.sum(axis=1)).ravel() * trans)
    c = check_fe(frame.with_matrices(mass=lumped))
    assert c.mass_positive_definite and c.n_zero == 6 and c.n_negative == 0
    assert c.mass == pytest.approx(check_fe(frame).mass, rel=1e-13)
    assert c.warnings == ()


def test_asymmetry_is_measured_exactly(frame: FEModel) -> None:
    kmax = abs(frame.stiffness).max()
    bump = sp.csr_matrix(([3e-6 * kmax], ([4], [40])), shape=frame.stiffness.shape)
    c = check_fe(frame.with_matrices(stiffness=frame.stiffness + bump))
    assert c.symmetry_residual_k == pytest.approx(3e-6 * kmax / abs(frame.stiffness + bump).max(),
                                                  rel=1e-12)
    assert any("not symmetric" in w for w in c.warnings)


def tetra_truss(order: np.ndarray | None = None) -> FEModel:
    """A free 4-node, 6-bar truss (translations only; rotations absent)."""
    xyz = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]])
    bars = np.array([[0, 1], [0, 2], [0, 3], [1, 2], [1, 3], [2, 3]])
    d = xyz[bars[:, 1]] - xyz[bars[:, 0]]
    length = np.linalg.norm(d, axis=1)
    e = d / length[:, None]
    kb = (1e6 / length)[:, None, None] * np.einsum("ei,ej->eij", e, e)
    blocks = np.concatenate([np.concatenate([kb, -kb], axis=2),
                             np.concatenate([-kb, kb], axis=2)], axis=1)       # (6, 6, 6)
    dofs = np.concatenate([6 * bars[:, :1] + np.arange(3), 6 * bars[:, 1:] + np.arange(3)], 1)
    rows = np.broadcast_to(dofs[:, :, None], blocks.shape).ravel()
    cols = np.broadcast_to(dofs[:, None, :], blocks.shape).ravel()
    k = sp.csr_matrix((blocks.ravel(), (rows, cols)), shape=(24, 24))
    trans = np.tile(np.r_[np.ones(3), np.zeros(3)], 4)
    m = sp.diags(2.0 * trans).tocsr()
    if order is not None:
        p = (6 * order[:, None] + np.arange(6)).ravel()
        k, m = k[p][:, p], m[p][:, p]
    return FEModel(k, m, np.arange(1, 5), xyz, absent=trans == 0)


@pytest.mark.parametrize(("order", "ok"), [(None, True), (np.array([1, 0, 2, 3]), False)],
                         ids=["correct", "nodes-swapped"])
def test_three_dof_model_with_absent_rotations(order: np.ndarray | None, ok: bool) -> None:
    c = check_fe(tetra_truss(order))
    assert c.n_dof == 12 and c.n_zero == 6 and c.mass == pytest.approx(8.0, rel=1e-14)
    assert c.ok is ok and (c.rigid_residual < 1e-14) is ok


@settings(max_examples=examples(10))
@given(st.lists(st.floats(-180, 180), min_size=3, max_size=3),
       st.lists(st.floats(-50, 50), min_size=3, max_size=3))
def test_invariant_under_a_rigid_change_of_frame(angles: list[float], shift: list[float]) -> None:
    r, t = dcm("zyx", angles), np.array(shift)
    base, moved = check_fe(box()[0]), check_fe(box(rotation=r, shift=t)[0])
    assert moved.ok and moved.n_zero == 6
    assert moved.mass == pytest.approx(base.mass, rel=1e-13)
    np.testing.assert_allclose(moved.centre_of_mass, r @ base.centre_of_mass + t, rtol=0,
                               atol=1e-11 * (1 + np.abs(t).max()))
    np.testing.assert_allclose(moved.inertia, r @ base.inertia @ r.T, rtol=0,
                               atol=1e-9 * base.inertia.max())


@pytest.mark.parametrize(("model", "head"), [
    ("frame", "box: 96 DOFs; asymmetry"),
    # 12 DOFs of a 3-DOF model; it said "12 DOFs (12 absent)", as if the rotations were DOFs
    ("truss", "<memory>: 12 DOFs (12 slots of the 6-per-node layout hold none); asymmetry"),
], ids=["six-dof", "three-dof"])
def test_format_check_counts_dofs_not_slots(frame: FEModel, model, head) -> None:
    fe = frame if model == "frame" else tetra_truss()
    assert format_check(check_fe(fe))[0].startswith(head)


def test_format_check_lines(frame: FEModel) -> None:
    good = format_check(check_fe(frame))
    assert len(good) == 3 and good[0].startswith("box: 96 DOFs;")
    assert "6 zero, 0 negative" in good[2]
    p = _perm_nodes(frame.n_nodes)
    bad: FECheck = check_fe(frame.with_matrices(frame.stiffness[p][:, p], frame.mass[p][:, p]))
    lines = format_check(bad)
    assert len(lines) == 3 + len(bad.warnings) and lines[3].startswith("warning: K Φ_r residual")


# --- errors, the rigid-body cut-off on fine meshes ------------------------------------------

def _generated(spec: dict) -> FEModel:
    from cmsgen.fe.generators import build_generated

    return build_generated(spec, "fe")


ALUMINIUM = {"E": 7.2e10, "rho": 2700.0, "nu": 0.3}


def test_spine_with_stiff_shear_counts_six_zero_modes() -> None:
    # the bundled platform's panel (shear factors 1e6): its rigid-mode pivots at ±δ are
    # ~1e-15 of the largest pivot, which a tolerance relative to that pivot called zero
    fe = _generated({"generator": "panel", "layout": "spine", "length": 6.0964, "nx": 24,
                     "material": ALUMINIUM,
                     "section": {"type": "general", "A": 1.3061e-2, "Iy": 5.6824e-6,
                                 "Iz": 5.6824e-6, "J": 1.13648e-5, "ky": 1e6, "kz": 1e6}})
    c = check_fe(fe)
    assert (c.n_negative, c.n_zero) == (0, 6) == dense_counts(fe, c.zero_threshold)
    assert c.ok and c.rigid_body_hz < 1e-3


@pytest.mark.parametrize(("scale_row", "fragment"),
                         [(2.0, None), (0.5, "M is not positive definite"),
                          (-1.0, "1 negative diagonal entry of M"), ("all", "total mass")],
                         ids=["positive", "indefinite", "negative-diagonal", "negative-total"])
def test_negative_mass_is_an_error(frame: FEModel, scale_row, fragment) -> None:
    m = frame.mass.tolil()
    if scale_row == "all":
        m = -m
    else:
        m[3, 3] = scale_row * m[3, 3]
    c = check_fe(frame.with_matrices(mass=m.tocsr()))
    if scale_row in (0.5, 2.0):       # oracle: halving a rotary diagonal of this consistent
        lowest = sla.eigvalsh(m.toarray())[0]     # mass makes it indefinite, doubling not
        assert bool(lowest < 0) is (scale_row == 0.5)
    assert ("mass" in c.kinds) is (fragment is not None)
    if fragment:
        assert any(fragment in e for e in c.errors) and not c.ok


@pytest.fixture(scope="module")
def fine_panel() -> FEModel:
    """A 100,686-DOF grid panel (179 × 9 grid points, 6 elements per cell edge)."""
    return _generated({"generator": "panel", "layout": "grid", "length": 6.0, "width": 2.0,
                       "nx": 178, "ny": 8, "subdivisions": 6, "material": ALUMINIUM,
                       "section": {"type": "circular_tube", "outer_diameter": 0.0364,
                                   "thickness": 0.001}})


def test_fine_mesh_has_six_zero_energy_modes(fine_panel: FEModel) -> None:
    from cmsgen.analysis.eigen import eigensolve

    fe = fine_panel
    assert fe.n_dof == 100_686
    c = check_fe(fe)
    assert (c.n_negative, c.n_zero, c.errors, c.warnings) == (0, 6, (), ())
    # oracle: the seven lowest eigenvalues, one Lanczos solve
    lam = eigensolve(fe.stiffness, fe.mass, 7).eigenvalues
    assert np.all(np.abs(lam[:6]) <= c.zero_threshold)
    assert lam[6] > 1e4 * c.zero_threshold              # first flexible mode, about 2.3 Hz
    # the former threshold, 1e-10 max K_ii / M_ii, lies above it (it counted 7 zero modes)
    assert 1e-10 * np.max(fe.stiffness.diagonal() / fe.mass.diagonal()) > lam[6]


@pytest.mark.parametrize("copies", [2, 3], ids=["two-parts", "three-parts"])
def test_disconnected_parts_are_located(frame: FEModel, copies: int) -> None:
    """The promise "cmsgen check locates it" held no node: the error names each part."""
    parts = [frame] + [box(shift=np.array([0.0, 5.0 * c, 0.0]))[0] for c in range(1, copies)]
    fe = FEModel(sp.block_diag([p.stiffness for p in parts]),
                 sp.block_diag([p.mass for p in parts]),
                 np.concatenate([p.node_ids + 1000 * c for c, p in enumerate(parts)]),
                 np.vstack([p.coords for p in parts]))
    (error,) = check_fe(fe).errors
    lo, hi = int(frame.node_ids.min()), int(frame.node_ids.max())
    named = "; ".join(f"nodes {lo + 1000 * c}–{hi + 1000 * c}" for c in range(copies))
    assert f"{6 * copies} zero-energy modes" in error
    assert f"disconnected parts (K connects its nodes in {copies} parts: {named})" in error


@pytest.mark.parametrize(("flip", "counts", "errors"), [
    (False, (0, 6), ()),
    (True, (1, 5), ("indefinite",)),
], ids=["sound", "indefinite"])
def test_dense_counts_are_no_warning(monkeypatch: pytest.MonkeyPatch, frame: FEModel,
                                     flip: bool, counts: tuple, errors: tuple) -> None:
    """Where no LDLᵀ of K ± δM is reliable the counts come from a dense solve: that alone
    was a warning ('eigenvalue counts from (dense eigenvalues …)'), so `cmsgen check
    --strict` exited 2 on a sound Craig–Bampton component (2 boundary grids + 42 modes from
    Matrix Market). Its counts now use the Rayleigh quotients of the eigenvectors, as
    reliable as Sturm's: a sound model passes, an indefinite one is still an error."""
    from cmsgen.analysis import sturm
    from cmsgen.errors import SolverError

    fe = frame
    if flip:                         # K[0, 0] → −K[0, 0]: one negative eigenvalue
        k = fe.stiffness.tolil()
        k[0, 0] = -k[0, 0]
        fe = fe.with_matrices(stiffness=k.tocsr())

    def singular(*args, **kwargs):
        raise SolverError("K - sigma M is numerically singular")

    monkeypatch.setattr(sturm, "sturm_count", singular)
    c = check_fe(fe)
    assert (c.n_negative, c.n_zero) == counts and c.kinds == errors
    assert not any("eigenvalue counts" in w for w in c.warnings)
    if not flip:
        assert c.ok and c.warnings == ()
