"""Eigen-solver and Sturm counts against dense LAPACK on problems with rigid modes and clusters."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg as sla
import scipy.sparse as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from cmsgen.analysis.eigen import eigensolve
from cmsgen.analysis.sturm import inertia, sturm_count
from cmsgen.errors import ModelError
from profiles import examples


def chain(n: int, n_free: int, seed: int, repeat: int = 1):
    """Block-diagonal copies (``repeat``) of a free-free spring chain: rigid modes and exact
    clusters (each eigenvalue ``repeat`` times); ``n_free`` chains left free, others grounded."""
    rng = np.random.default_rng(seed)
    main = np.r_[1.0, 2.0 * np.ones(n - 2), 1.0]
    base = sp.diags([main, -np.ones(n - 1), -np.ones(n - 1)], [0, 1, -1]).tolil()
    m = sp.diags(rng.uniform(1.0, 2.0, n))
    ks, ms = [], []
    for r in range(repeat):
        k = base.copy()
        if r >= n_free:
            k[0, 0] += 1.0
        ks.append(k.tocsr() * 1e4)
        ms.append(m)
    return sp.block_diag(ks).tocsc(), sp.block_diag(ms).tocsc()


CASES = [("sparse-free", 1600, 1, 1, 12), ("sparse-grounded", 1600, 0, 1, 12),
         ("sparse-cluster-x3", 540, 1, 3, 15), ("dense-small", 300, 1, 2, 10)]


@pytest.mark.parametrize(("n", "n_free", "repeat", "k"), [c[1:] for c in CASES],
                         ids=[c[0] for c in CASES])
def test_eigensolve_matches_lapack(n, n_free, repeat, k):
    K, M = chain(n, n_free, 1, repeat)
    ref = sla.eigh(K.toarray(), M.toarray(), eigvals_only=True, subset_by_index=[0, k + 5])
    r = eigensolve(K, M, k)
    scale = ref[k]
    np.testing.assert_allclose(r.eigenvalues, ref[:k], rtol=1e-9, atol=1e-9 * scale)
    assert r.sturm.ok and r.sturm.count >= k
    assert r.sturm.count == np.sum(ref < r.sturm.sigma)
    np.testing.assert_allclose(r.vectors.T @ (M @ r.vectors), np.eye(k), atol=1e-8)
    assert r.n_rigid() == n_free


def test_sturm_check_detects_a_missed_mode():
    K, M = chain(400, 1, 2)
    lam = sla.eigh(K.toarray(), M.toarray(), eigvals_only=True)
    sigma = 0.5 * (lam[5] + lam[6])
    assert sturm_count(K, M, sigma) == 6          # a list of 5 would be flagged incomplete


@settings(max_examples=examples(25))
@given(n=st.integers(5, 40), seed=st.integers(0, 10_000), frac=st.floats(0.05, 0.95))
def test_sturm_count_equals_dense_count(n, seed, frac):
    rng = np.random.default_rng(seed)
    a = rng.standard_normal((n, n))
    K = a @ a.T
    b = rng.standard_normal((n, n))
    M = b @ b.T + n * np.eye(n)
    lam = sla.eigh(K, M, eigvals_only=True)
    i = int(frac * (n - 1))
    sigma = 0.5 * (lam[i] + lam[i + 1])
    assert sturm_count(sp.csc_matrix(K), sp.csc_matrix(M), sigma) == i + 1


def test_inertia_sparse_path_matches_dense():
    K, M = chain(1500, 1, 3)
    a = (K - 3.0 * M).tocsc()
    ev = np.linalg.eigvalsh(a.toarray())
    neg, zero, pos = inertia(a)
    assert (neg, zero, pos) == (int(np.sum(ev < 0)), 0, int(np.sum(ev > 0)))


def test_bad_mode_count():
    K, M = chain(20, 1, 0)
    with pytest.raises(ModelError):
        eigensolve(K, M, 0)


@pytest.mark.parametrize(("n_modes", "dense_limit"), [(60, 1500), (59, 1500), (30, 10),
                                                      (60, 10)],
                         ids=["all-dense", "all-but-one-dense", "a-third-past-the-limit",
                              "all-past-the-limit"])
def test_a_large_share_of_the_spectrum_is_solved_dense(n_modes: int, dense_limit: int) -> None:
    """Every pair of the model (N = 60), or a third of it and more above the dense limit,
    where Lanczos would be asked for nearly all of them (ARPACK failed, 'no shifts could be
    applied', at N − 2 of 3,460): solved dense, equal to LAPACK, Sturm-checked."""
    K, M = chain(60, 1, 0)
    r = eigensolve(K, M, n_modes, dense_limit=dense_limit)
    ref = sla.eigh(K.toarray(), M.toarray(), eigvals_only=True)[:n_modes]
    assert r.sturm.ok and r.eigenvalues.size == n_modes
    np.testing.assert_allclose(r.eigenvalues[1:], ref[1:], rtol=1e-10)
    with pytest.raises(ModelError, match="expected 1 … 60"):
        eigensolve(K, M, 61, dense_limit=dense_limit)


# --- zero, negative and repeated eigenvalues: the rigid-body cut-off ------------------------

def _negative_spring(n: int, dof: int, k_neg: float):
    """The free chain with a negative spring to ground at ``dof``: K indefinite (one λ < 0)."""
    K, M = chain(n, 1, 4)
    bump = sp.csr_matrix(([-k_neg], ([dof], [dof])), shape=K.shape)
    return (K + bump).tocsc(), M


@pytest.mark.parametrize(("n", "k_neg", "localised"),
                         [(300, 1e5, True), (1600, 1.0, False), (1600, 1e5, True),
                          (1600, 1e10, True)],
                         ids=["dense", "sparse-in-computed-set", "sparse-below-set",
                              "sparse-far-below"])
def test_indefinite_stiffness_raises_with_the_lowest_mode(n, k_neg, localised):
    from cmsgen.errors import IndefiniteError

    dof = n // 3
    K, M = _negative_spring(n, dof, k_neg)
    # oracle: bisection (LAPACK stebz) on the tridiagonal M^-1/2 K M^-1/2
    s = 1.0 / np.sqrt(M.diagonal())
    lam = sla.eigvalsh_tridiagonal(K.diagonal() * s * s, K.diagonal(1) * s[:-1] * s[1:],
                                   select="i", select_range=(0, 1))
    assert lam[0] < -1e-4 and lam[1] > -1e-9        # one negative eigenvalue
    with pytest.raises(IndefiniteError, match=r"1 eigenvalue\(s\) of \(K, M\) below") as info:
        eigensolve(K, M, 6)
    v = info.value.vector
    energy = v * (K @ v)
    # a strong negative spring localises the mode: its DOF carries the most negative energy
    assert (int(np.argmin(energy)) == dof) is localised
    # Rayleigh quotient of the reported vector: the eigenvalue to the solver's accuracy
    assert abs(v @ (K @ v) / (v @ (M @ v)) - lam[0]) <= 1e-8 * abs(lam[0])
    assert f"{lam[0]:.3g}" in str(info.value)


def test_frequencies_hz_never_clips_a_negative_eigenvalue():
    from cmsgen.analysis.zero_modes import frequencies_hz, rigid_eigenvalue
    from cmsgen.errors import IndefiniteError

    lam_c = rigid_eigenvalue(1e-3)
    # round-off either side of 0 is a rigid-body mode; just beyond the cut-off is not
    np.testing.assert_array_equal(frequencies_hz(np.array([-0.99 * lam_c, 0.99 * lam_c])), 0.0)
    assert frequencies_hz(np.array([1.01 * lam_c]))[0] == pytest.approx(1.01 ** 0.5 * 1e-3,
                                                                       rel=1e-14)
    with pytest.raises(IndefiniteError):
        frequencies_hz(np.array([-1.01 * lam_c, 1.0]))
    # a round-off bound above the cut-off widens the rigid band for that mode only
    assert frequencies_hz(np.array([-2 * lam_c]), bound=np.array([3 * lam_c]))[0] == 0.0


@pytest.mark.parametrize(("cutoff", "n_rigid"), [(1e-3, 1), (1.0, 2)], ids=["default", "1Hz"])
def test_rigid_cutoff_classifies_modes(cutoff, n_rigid):
    # a stiff free chain (first flexible mode 25 Hz) plus a 0.1 Hz oscillator: rigid only
    # under a cut-off above 0.1 Hz
    K, M = chain(1600, 1, 5)
    K = K * 1e6
    soft = sp.diags(np.r_[(2 * np.pi * 0.1) ** 2, 1e6 * np.ones(9)]).tocsc()
    r = eigensolve(sp.block_diag([K, soft]).tocsc(), sp.block_diag([M, sp.identity(10)]).tocsc(),
                   4, rigid_hz=cutoff)
    assert r.n_rigid() == n_rigid and r.sturm.negative == 0
    assert r.sturm.zero_bound >= (2 * np.pi * cutoff) ** 2


def test_same_input_same_output():
    K, M = chain(1600, 1, 6, repeat=2)
    a, b = eigensolve(K, M, 10), eigensolve(K, M, 10)
    np.testing.assert_array_equal(a.eigenvalues, b.eigenvalues)
    np.testing.assert_array_equal(a.vectors, b.vectors)


# --- clusters longer than the extra pairs, free joints beyond the dense limit -------------

@pytest.mark.parametrize(("repeat", "n_modes"), [(8, 1), (8, 2), (8, 9), (20, 3), (20, 14)],
                         ids=["x8-first", "x8-inside", "x8-past", "x20-first", "x20-inside"])
def test_dense_solve_grows_past_a_long_cluster(repeat: int, n_modes: int) -> None:
    # grounded copies of one chain: each eigenvalue `repeat` times, more than the 6 extra
    # pairs; the check shift needs a gap, so the dense solve takes more pairs (it raised)
    K, M = chain(30, 0, 7, repeat)
    ref = sla.eigh(K.toarray(), M.toarray(), eigvals_only=True)[:n_modes]
    r = eigensolve(K, M, n_modes)
    assert r.sturm.ok and r.sturm.expected >= repeat
    np.testing.assert_allclose(r.eigenvalues, ref, rtol=1e-10)


def _twenty_fold(kind: str) -> tuple[sp.csc_matrix, sp.csc_matrix, np.ndarray]:
    """K, M past the dense limit with a 20-fold root, and their spectrum: 20 identical
    fixed-fixed chains (each eigenvalue of one chain 20 times), or a diagonal pencil whose
    third eigenvalue is 20-fold (a Krylov space holds one direction of that eigenspace but
    for round-off)."""
    if kind == "chains":
        n = 80
        t = sp.diags([-np.ones(n - 1), 2.0 * np.ones(n), -np.ones(n - 1)], [-1, 0, 1]) * 1e4
        m = sp.diags(np.linspace(1.0, 2.0, n))
        one = sla.eigh(t.toarray(), m.toarray(), eigvals_only=True)
        return (sp.block_diag([t] * 20).tocsc(), sp.block_diag([m] * 20).tocsc(),
                np.repeat(one, 20))
    d = np.concatenate([[0.5, 0.7], np.full(20, 1.0), np.linspace(1.5, 100.0, 1982)])
    return sp.diags(d).tocsc(), sp.identity(d.size, format="csc"), d


@pytest.mark.parametrize(("kind", "n_modes"),
                         [("chains", 1), ("chains", 10), ("chains", 30), ("diagonal", 1),
                          ("diagonal", 10), ("diagonal", 30)],
                         ids=["chains-first", "chains-inside", "chains-past", "diagonal-below",
                              "diagonal-inside", "diagonal-past"])
def test_lanczos_finds_every_copy_of_a_many_fold_root(kind: str, n_modes: int) -> None:
    # ARPACK drops copies of the root and a larger solve drops them again ("MODES MISSED" in
    # every case but the last before the deflated runs); the copies found again are exact
    # eigenpairs, M-orthonormal to the rest
    K, M, ref = _twenty_fold(kind)
    r = eigensolve(K, M, n_modes)
    assert r.sturm.ok and r.sturm.count == np.sum(ref < r.sturm.sigma)
    np.testing.assert_allclose(r.eigenvalues, ref[:n_modes], rtol=1e-10)
    np.testing.assert_allclose(r.vectors.T @ (M @ r.vectors), np.eye(n_modes), atol=1e-10)
    res = K @ r.vectors - (M @ r.vectors) * r.eigenvalues
    assert np.abs(res).max() <= 1e-9 * abs(K).max()


HINGED_ARMS = """\
name = "arms"
root = "hub"

[component.hub]
fe = { generator = "beam", length = 1.0, elements = 2, material = { E = 7e10, rho = 2700.0 }, \
section = { type = "circular_tube", outer_diameter = 0.1, thickness = 0.005 } }

[component.arm]
fe = { generator = "beam", length = 2.0, elements = 30, material = { E = 7e10, rho = 2700.0 }, \
section = { type = "circular_tube", outer_diameter = 0.05, thickness = 0.002 } }
"""


def test_lanczos_is_accurate_with_free_joint_axes(tmp_path, monkeypatch) -> None:
    """Ten arms on free hinges (16 zero modes, 1828 DOFs: Lanczos with SuperLU). A row-pivoted
    LU of K − σM put mode 25 at 1.0e-6 from the dense solve; the symmetric one, 1e-9."""
    from cmsgen.assembly.global_fe import assemble_global
    from cmsgen.model.loader import load_structure

    monkeypatch.setenv("CMSGEN_SOLVER", "superlu")
    arms = "".join(f'\n[[attach]]\nname = "a{i}"\ncomponent = "arm"\nparent = "hub"\n'
                   f'parent_node = 1\nnode = 1\nfree_axes = ["z"]\n'
                   f'orientation = {{ sequence = "zyx", angles = [{36.0 * i}, 0, 0] }}\n'
                   for i in range(10))
    path = tmp_path / "arms.toml"
    path.write_text(HINGED_ARMS + arms)
    g = assemble_global(load_structure(path))
    k, m = g.stiffness.tocsc(), g.mass.tocsc()
    assert k.shape[0] > 1500
    ref = sla.eigh(k.toarray(), m.toarray(), eigvals_only=True, subset_by_index=[0, 59])
    r = eigensolve(k, m, 60)
    flexible = ref > 1.0                    # the 16 zero modes are round-off on both sides
    assert int(np.sum(~flexible)) == 16 and r.n_rigid() == 16
    np.testing.assert_allclose(r.eigenvalues[flexible], ref[flexible], rtol=1e-8)


def _eb_boom():
    from cmsgen.fe.frame import assemble_frame
    from cmsgen.fe.material import Material
    from cmsgen.fe.section import circular_tube

    sec, n, length = circular_tube(0.05, 0.002), 161, 6.0
    xyz = np.column_stack([np.linspace(0.0, length, n), np.zeros(n), np.zeros(n)])
    fe = assemble_frame(xyz, np.arange(1, n + 1),
                        np.column_stack([np.arange(n - 1), np.arange(1, n)]),
                        Material(E=7.2e10, rho=2700.0, nu=0.3), sec, theory="euler-bernoulli")
    return fe.stiffness[6:, 6:].tocsc(), fe.mass[6:, 6:].tocsc()


def test_a_request_reaching_the_top_of_an_ill_conditioned_spectrum_keeps_eighs_pairs():
    """900 of the boom's 954 pairs: above √(λ_max λ_1) eigh's pairs are the better ones; the
    shift-inverted pass replacing them all lost M-orthogonality (4e-7 on a larger boom)."""
    k, m = _eb_boom()
    r = eigensolve(k, m, 900)
    v = r.vectors
    assert np.abs(v.T @ (m @ v) - np.eye(900)).max() < 1e-12


@pytest.mark.parametrize("n_modes", [60, 300, 900], ids=["60", "300", "900"])
def test_a_request_reaching_above_the_crossover_keeps_the_low_pairs_accurate(n_modes):
    """The boom's pairs below √(λ_max λ_1) (46 of them) are the shift-inverted ones whatever
    the request: a request reaching above kept eigh's pairs for all, its first four
    eigenvalues 8.6e-6 … 1.4e-5 off those of a 4-pair request (1.2e-8 now), so that a
    --compare-fe asking many modes compared against a yardstick worse than the model
    (a 923-DOF truss: fe-eig's first mode 4e-8 off, model D's 1e-9); still M-orthonormal."""
    k, m = _eb_boom()
    ref = eigensolve(k, m, 4).eigenvalues
    r = eigensolve(k, m, n_modes)
    assert np.abs(r.eigenvalues[:4] / ref - 1.0).max() < 5e-8
    v = r.vectors
    assert np.abs(v.T @ (m @ v) - np.eye(n_modes)).max() < 1e-12


@pytest.mark.parametrize("n_modes", [4, 10, 30], ids=["4", "10", "30"])
def test_dense_solve_of_an_ill_conditioned_pencil_is_accurate(n_modes: int) -> None:
    """A clamped 160-element Euler–Bernoulli boom (λ_max/λ_1 = 1.9e11, 960 DOFs: dense).
    eigh(K, M) resolves λ to ε λ_max: its first pair was 1.6e-6 above the closed form, by an
    amount that changed with the number of modes asked; the shift-inverted solve is within
    6e-9 … 3.3e-8 (its floor: the solves with K − σM, cond(K) ≈ 1e11)."""
    from cmsgen.fe.frame import assemble_frame
    from cmsgen.fe.material import Material
    from cmsgen.fe.section import circular_tube

    sec, n, length = circular_tube(0.05, 0.002), 161, 6.0
    xyz = np.column_stack([np.linspace(0.0, length, n), np.zeros(n), np.zeros(n)])
    fe = assemble_frame(xyz, np.arange(1, n + 1),
                        np.column_stack([np.arange(n - 1), np.arange(1, n)]),
                        Material(E=7.2e10, rho=2700.0, nu=0.3), sec, theory="euler-bernoulli")
    k, m = fe.stiffness[6:, 6:].tocsc(), fe.mass[6:, 6:].tocsc()
    bl = np.repeat([1.875104068711961, 4.694091132974175], 2)     # cantilever roots, pairs
    exact = bl**2 / (2 * np.pi * length**2) * np.sqrt(7.2e10 * sec.Iz / (2700.0 * sec.A))
    f = eigensolve(k, m, n_modes).frequencies_hz[:4]
    # the Hermite element's own error on these two pairs is below 1e-11
    np.testing.assert_allclose(f, exact, rtol=1e-7)
