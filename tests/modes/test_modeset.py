"""Component mode sets (Table II-3): completeness, frequencies, orthonormality, corrections.

Oracles: dense generalised eigenvalues (scipy.linalg.eigh) of the partitioned FE matrices,
and dense static solutions, computed here independently of cmsgen.modes.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest
import scipy.linalg as sla

from cmsgen.errors import ModeSetError, NumericalWarning
from cmsgen.fe.generators import build_generated
from cmsgen.geometry.rotations import dcm
from cmsgen.modes import MODE_SETS, Interface, compute_mode_set
from cmsgen.modes.modeset import reduce_component

CL, REV = (True, True, True), (True, False, True)      # revolute: free about joint y
FRAME = dcm("zyx", [20.0, -35.0, 50.0])


def root_joints(n: int = 4) -> list[Interface]:
    """Clamped joint at rail end n, revolute at the other rail end 2n (ladder(n))."""
    return [Interface(n, np.eye(3), CL, inboard=False),
            Interface(2 * n, FRAME, REV, inboard=False)]


def child_joints(n: int = 4) -> list[Interface]:
    """Inboard revolute at node 1, clamped outboard joint at rail end n."""
    return [Interface(1, FRAME, REV, inboard=True), Interface(n, np.eye(3), CL, inboard=False)]


def local(ms, fe):
    t = ms.dof_sets.transform.toarray()
    return t, t.T @ fe.stiffness.toarray() @ t, t.T @ fe.mass.toarray() @ t


def eigvals(k, m, keep):
    return sla.eigh(k[np.ix_(keep, keep)], m[np.ix_(keep, keep)], eigvals_only=True)


def ritz(v, k, m):
    return sla.eigh(v.T @ k @ v, v.T @ m @ v, eigvals_only=True)


def assert_spectra(got, want):
    assert got.shape == want.shape
    np.testing.assert_allclose(got, want, rtol=1e-7, atol=1e-9 * want.max())


def compute(fe, joints, boundary, set_, normal, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", NumericalWarning)
        return compute_mode_set(fe, joints, boundary, set_, normal, **kw)


@pytest.mark.parametrize("set_", [s for s in MODE_SETS if s != "loaded"])
@pytest.mark.parametrize("who", ["root", "child"])
def test_all_modes_complete(make_ladder, set_, who):
    """Every normal mode kept: the set spans the attached component's whole space."""
    fe = make_ladder(4)
    joints = root_joints() if who == "root" else child_joints()
    ms = compute(fe, joints, [], set_, None)
    t, k, m = local(ms, fe)
    d = ms.dof_sets
    held = d.inboard
    space = np.setdiff1d(np.arange(fe.n_dof), np.concatenate([held, d.boundary]))
    vl = t.T @ ms.vectors
    assert np.abs(vl[held]).max(initial=0.0) < 1e-12
    # with C fixed: the fixed-interface eigenvalues
    c_fixed = np.setdiff1d(space, d.interface)
    z = sla.null_space(vl[d.interface]) if d.interface.size else np.eye(ms.n_modes)
    assert_spectra(ritz(ms.vectors @ z, fe.stiffness.toarray(), fe.mass.toarray()),
                   eigvals(k, m, c_fixed))
    if set_ != "fixed":            # with C free: the component's own eigenvalues
        assert ms.n_modes == space.size
        assert_spectra(ritz(ms.vectors, fe.stiffness.toarray(), fe.mass.toarray()),
                       eigvals(k, m, space))


def test_loaded_all_modes_complete(make_ladder):
    fe = make_ladder(4)
    mass = np.diag([3.0, 3.0, 3.0, 0.2, 0.3, 0.4])
    joints = [Interface(4, FRAME, REV, inboard=False, appended_mass=mass)]
    ms = compute(fe, joints, [], "loaded", None)
    t = ms.dof_sets.transform.toarray()
    k, m = fe.stiffness.toarray(), fe.mass.toarray()
    m_loaded = m.copy()
    d6 = fe.node_dofs(4)
    tj = np.eye(6)
    tj[3:, 3:] = FRAME
    trunc = tj.T @ mass @ tj
    trunc[4, :] = trunc[:, 4] = 0.0              # joint y is free
    m_loaded[np.ix_(d6, d6)] += tj @ trunc @ tj.T
    assert_spectra(ritz(ms.vectors, k, m_loaded), sla.eigh(k, m_loaded, eigvals_only=True))
    normal = ms.vectors[:, [i for i, kd in enumerate(ms.kinds) if kd == "normal"]]
    want = np.sqrt(np.clip(sla.eigh(k, m_loaded, eigvals_only=True)[6:], 0, None))
    np.testing.assert_allclose(2 * np.pi * ms.frequencies_hz, want, rtol=1e-8)
    np.testing.assert_allclose(normal.T @ m_loaded @ normal, np.eye(normal.shape[1]),
                               atol=1e-9)
    assert t.shape == k.shape


@pytest.mark.parametrize(("set_", "n_zero"), [("free", 6), ("fixed", 0)])
@pytest.mark.parametrize("n", [4, 40], ids=["dense", "lanczos"])
def test_frequencies_and_orthonormality(make_ladder, set_, n_zero, n):
    fe = make_ladder(n)
    ms = compute(fe, root_joints(n), [], set_, 5)
    t, k, m = local(ms, fe)
    d = ms.dof_sets
    free = np.arange(fe.n_dof) if set_ == "free" else d.internal
    want = eigvals(k, m, free)[n_zero: n_zero + 5]
    np.testing.assert_allclose((2 * np.pi * ms.frequencies_hz) ** 2, want, rtol=1e-8)
    v = ms.vectors
    gram = v.T @ fe.mass.toarray() @ v
    normal = np.array([kd == "normal" for kd in ms.kinds])
    np.testing.assert_allclose(gram[np.ix_(normal, normal)], np.eye(5), atol=1e-9)
    if set_ == "free":             # rigid columns M-orthogonal to the elastic ones
        assert np.abs(gram[np.ix_(~normal, normal)]).max() < 1e-9 * np.abs(gram).max()
    else:
        assert np.abs((t.T @ v)[d.interface][:, normal]).max() < 1e-12
    assert ms.kinds.count("rigid") == ms.n_rigid == 6


def test_static_completeness_constraint_with_imaginary(make_ladder):
    """Constraint modes with H fixed reproduce the static response to any C load."""
    fe = make_ladder(4)
    ms = compute(fe, root_joints(), [], "constraint", 3)
    t, k, _ = local(ms, fe)
    d = ms.dof_sets
    assert d.imaginary.size == 6 and ms.characterisation.h == 6
    psi = (t.T @ ms.vectors)[:, [kd == "constraint" for kd in ms.kinds]]
    load = np.random.default_rng(1).standard_normal((d.interface.size, 3))
    free = np.setdiff1d(np.arange(fe.n_dof), d.imaginary)
    f = np.zeros((fe.n_dof, 3))
    f[d.interface] = load
    u = np.zeros_like(f)
    u[free] = np.linalg.solve(k[np.ix_(free, free)], f[free])
    np.testing.assert_allclose(psi @ u[d.interface], u, atol=1e-10 * np.abs(u).max())


def test_static_completeness_constraint_clamped(make_ladder):
    fe = make_ladder(4)
    ms = compute(fe, root_joints()[:1], [1, 5], "constraint", 2)
    t, k, _ = local(ms, fe)
    d = ms.dof_sets
    assert ms.n_rigid == 0 and d.imaginary.size == 0
    psi = (t.T @ ms.vectors)[:, [kd == "constraint" for kd in ms.kinds]]
    free = np.setdiff1d(np.arange(fe.n_dof), d.boundary)
    f = np.zeros(fe.n_dof)
    f[d.interface] = np.random.default_rng(2).standard_normal(d.interface.size)
    u = np.zeros(fe.n_dof)
    u[free] = np.linalg.solve(k[np.ix_(free, free)], f[free])
    np.testing.assert_allclose(psi @ u[d.interface], u, atol=1e-10 * np.abs(u).max())


def test_static_completeness_redundant(make_ladder):
    """Redundant-constraint modes reproduce the response to R loads with S fixed."""
    fe = make_ladder(4)
    ms = compute(fe, root_joints(), [], "redundant", 2)
    t, k, _ = local(ms, fe)
    d = ms.dof_sets
    assert ms.kinds.count("redundant") == d.redundant.size == ms.characterisation.r == 5
    psi = (t.T @ ms.vectors)[:, [kd == "redundant" for kd in ms.kinds]]
    free = np.setdiff1d(np.arange(fe.n_dof), d.nonredundant)
    f = np.zeros(fe.n_dof)
    f[d.redundant] = np.random.default_rng(3).standard_normal(d.redundant.size)
    u = np.zeros(fe.n_dof)
    u[free] = np.linalg.solve(k[np.ix_(free, free)], f[free])
    np.testing.assert_allclose(psi @ u[d.redundant], u, atol=1e-10 * np.abs(u).max())


@pytest.mark.parametrize("set_", MODE_SETS)
def test_child_stays_attached(make_ladder, set_):
    """Correction terms: zero translation and locked rotation at the inboard joint."""
    fe = make_ladder(4)
    ms = compute(fe, child_joints(), [], set_, 4)
    at = ms.vectors[fe.node_dofs(1)]
    assert np.abs(at[:3]).max() < 1e-12
    locked_rot = FRAME[:, [0, 2]].T @ at[3:]
    assert np.abs(locked_rot).max() < 1e-12
    rigid = ms.vectors[:, : ms.n_rigid]
    assert ms.n_rigid == 1 and np.allclose(FRAME[:, [1]].T @ rigid[fe.node_dofs(1)[3:]], 1.0)
    assert np.abs(fe.stiffness @ rigid).max() < 1e-6 * np.abs(fe.stiffness).max()


@pytest.mark.parametrize(("joints", "imaginary", "removed"), [
    ([(1, (False,) * 3, True), (4, CL, False)], (), 6),     # II-3(b)
    ([(1, (True, False, False), True), (4, (False,) * 3, False)], (), 6),  # II-3(d)
    ([(1, (True, False, False), True), (4, (False, False, True), False)], (), 6),  # II-3(e)
    ([(1, (False,) * 3, True), (4, CL, False)], None, 0),   # same, imaginary point H
], ids=["II-3(b)", "II-3(d)", "II-3(e)", "II-3(b)+H"])
def test_rank_deficient_constraint_modes(make_ladder, joints, imaginary, removed):
    fe = make_ladder(4)
    js = [Interface(n, np.eye(3), lk, inboard=ib) for n, lk, ib in joints]
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        ms = compute_mode_set(fe, js, [], "constraint", 3, imaginary=imaginary)
    msgs = [str(w.message) for w in caught if issubclass(w.category, NumericalWarning)]
    assert ms.n_removed == removed
    if removed:
        assert len(msgs) == 1 and f"{removed} mode(s) removed" in msgs[0]
        assert "rank-deficient" in msgs[0]
    else:
        assert not msgs
    v = ms.vectors / np.linalg.norm(ms.vectors, axis=0)
    assert np.linalg.matrix_rank(v, tol=1e-8) == ms.n_modes


def test_plain_constraint_modes_contain_a_rigid_mode(make_ladder):
    """II-3(b) without H: exactly one constraint mode is a rigid rotation about x."""
    fe = make_ladder(4)
    js = [Interface(1, np.eye(3), (False,) * 3, False), Interface(4, np.eye(3), CL, False)]
    ms = compute(fe, js, [], "constraint", 0, imaginary=())
    # every constraint mode dependent on the six rigid columns was removed
    assert ms.n_rigid == 6 and ms.n_removed == 6 and ms.kinds.count("constraint") == 3


@pytest.mark.parametrize(("set_", "normal", "boundary", "match"), [
    ("fixed", 10_000, [], "normal modes asked"),
    ("free", 10_000, [], "normal modes asked"),
    ("redundant", 2, [], "not defined for a statically determinate"),
    ("bogus", 2, [], "unknown mode set"),
    ("fixed", -1, [], ">= 0"),
], ids=["too-many-fixed", "too-many-free", "redundant-determinate", "bad-set", "negative"])
def test_clear_errors(make_ladder, set_, normal, boundary, match):
    fe = make_ladder(3)
    with pytest.raises(ModeSetError, match=match):
        compute_mode_set(fe, [Interface(1, np.eye(3), CL, True)], boundary, set_, normal)


def test_plain_constraint_modes_refused_for_underdeterminate(make_ladder):
    fe = make_ladder(3)
    with pytest.raises(ModeSetError, match="underdeterminate"):
        compute_mode_set(fe, [Interface(1, np.eye(3), (False,) * 3, True)], [],
                         "constraint", 2, imaginary=())


@pytest.mark.parametrize("set_", MODE_SETS)
def test_absent_dofs_are_removed(make_ladder, set_):
    """An imported model with an extra DOF-less node gives the same modes, zero rows."""
    import scipy.sparse as sp

    from cmsgen.fe.model import FEModel

    fe = make_ladder(3)
    pad = sp.block_diag([fe.stiffness, sp.csr_matrix((6, 6))], format="csr")
    padm = sp.block_diag([fe.mass, sp.csr_matrix((6, 6))], format="csr")
    absent = np.r_[np.zeros(fe.n_dof, bool), np.ones(6, bool)]
    big = FEModel(pad, padm, np.r_[fe.node_ids, 99], np.vstack([fe.coords, [[5.0, 5, 5]]]),
                  source="imported.mtx", absent=absent)
    a = compute(fe, child_joints(3), [], set_, 3)
    b = compute(big, child_joints(3), [], set_, 3)
    assert a.kinds == b.kinds and np.abs(b.vectors[fe.n_dof:]).max() == 0.0
    np.testing.assert_allclose(b.frequencies_hz, a.frequencies_hz, rtol=1e-10)
    np.testing.assert_allclose(np.abs(b.vectors[: fe.n_dof]), np.abs(a.vectors), atol=1e-9)


@pytest.mark.parametrize(("action", "shown"), [("default", 1), ("always", 2)],
                         ids=["default-once", "always-every-time"])
def test_a_warning_of_two_reductions_is_shown_as_python_shows_it(action, shown):
    """A reduction records its warnings (ModeSet.notes) and issues them again; two reductions
    with the same text (one component, two instances) show it once under the default action,
    as one warnings.warn line would, and every time under "always"."""
    fe = build_generated({"generator": "beam", "length": 4.0, "elements": 8,
                          "material": {"E": 7e10, "rho": 2700.0},
                          "section": {"type": "circular_tube", "outer_diameter": 0.05,
                                      "thickness": 0.002}}, "component.boom.fe")
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter(action)
        for _ in range(2):                       # one split bending pair each
            ms = reduce_component(fe, [], [], "free", 1)
    assert len(seen) == shown and "repeated root" in str(seen[0].message)
    assert len(ms.notes) == 1                    # recorded whether shown or not
