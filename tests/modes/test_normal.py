"""Normal modes (:mod:`cmsgen.modes.normal`): a count that ends inside a repeated root is
told, on the dense and on the Lanczos path; a count that holds the whole root is not; the
kept directions of a split root depend on its eigenspace only, not on the basis a solver
returned nor on which solver it was."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
import scipy.sparse as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from cmsgen.errors import NumericalWarning
from cmsgen.fe.generators import build_generated
from cmsgen.modes import normal as normal_module
from cmsgen.modes.modeset import reduce_component
from cmsgen.modes.normal import DENSE_LIMIT, SPLIT_RTOL, normal_modes
from profiles import examples


def _beam(elements: int):
    """A free tube (Iy = Iz): its bending modes come in pairs of one frequency."""
    return build_generated({"generator": "beam", "length": 4.0, "elements": elements,
                            "material": {"E": 7e10, "rho": 2700.0},
                            "section": {"type": "circular_tube", "outer_diameter": 0.05,
                                        "thickness": 0.002}}, "component.boom.fe")


def _split_warnings(fn) -> list[str]:
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        fn()
    return [str(w.message) for w in seen if issubclass(w.category, NumericalWarning)
            and "repeated root" in str(w.message)]


@pytest.mark.parametrize(("elements", "normal", "split"), [
    (8, 1, True), (8, 2, False), (8, 3, True),           # 54 DOFs: dense
    (80, 1, True), (80, 2, False), (80, 3, True),        # 486 DOFs: shift-invert Lanczos
], ids=["dense-1", "dense-2", "dense-3", "lanczos-1", "lanczos-2", "lanczos-3"])
def test_a_split_bending_pair_is_told(elements, normal, split):
    """Oracle: the tube's bending pairs are equal to round-off (its section is round), so 1
    and 3 modes split a pair, 2 keeps the first pair whole."""
    fe = _beam(elements)
    assert (fe.n_dof > DENSE_LIMIT) == (elements == 80)
    got = _split_warnings(lambda: reduce_component(fe, [], [], "free", normal))
    assert bool(got) == split
    if split:
        assert got[0].startswith("component.boom.fe (beam generator): free set: the "
                                 f"{normal} normal modes kept end inside a repeated root")
        assert f"keep {normal - 1} normal modes" in got[0]


def test_a_close_but_distinct_pair_is_not_a_repeated_root():
    """Eigenvalues 4 and 4 (1 + 2 SPLIT_RTOL) are two roots: no warning; 4 and 4 (1 +
    SPLIT_RTOL / 2) are one."""
    for gap, split in ((2 * SPLIT_RTOL, False), (SPLIT_RTOL / 2, True)):
        k = sp.diags([1.0, 4.0, 4.0 * (1 + gap), 9.0])
        got = _split_warnings(lambda k=k: normal_modes(k, sp.identity(4), 2))
        assert bool(got) == split, gap


def test_the_kept_modes_do_not_change_for_the_extra_eigenvalue():
    """The one eigenvalue computed past the count is not kept: the same λ as asked for
    exactly that many, on the Lanczos path (oracle: the dense solve of the same pencil)."""
    fe = _beam(80)
    k, m = fe.stiffness, fe.mass
    lam, phi = normal_modes(k, m, 4, n_zero=6, shift=-1.0)      # two whole pairs
    dense = np.linalg.eigvalsh(np.linalg.solve(np.linalg.cholesky(m.toarray()),
                                               np.linalg.solve(np.linalg.cholesky(
                                                   m.toarray()), k.toarray()).T))
    assert lam.shape == (4,) and phi.shape == (fe.n_dof, 4)
    # both solves err by ~ε cond(M) ‖λ‖ (cond M of this mesh ~1e4): 1e-8 is far above
    np.testing.assert_allclose(lam, np.sort(dense)[6:10], rtol=1e-8)


def _triple_root(n: int, seed: int = 7) -> tuple[sp.csr_matrix, sp.csr_matrix]:
    """A pencil (K, M) of n DOFs with eigenvalues 1, 2, 2, 2, 3, 4, …: diagonal K = Λ D,
    M = D (D random positive), mixed by a congruence T = I + (random 8 × 8 block) so that no
    eigenvector is a coordinate vector (the eigenvalues are those of the diagonal pencil)."""
    rng = np.random.default_rng(seed)
    d = rng.uniform(1.0, 2.0, n)
    lam = np.concatenate([[1.0, 2.0, 2.0, 2.0], 3.0 + np.arange(n - 4)])
    t = sp.identity(n, format="lil")
    t[:8, :8] = np.eye(8) + 0.3 * rng.standard_normal((8, 8))
    t = sp.csr_matrix(t)
    return sp.csr_matrix(t.T @ sp.diags(lam * d) @ t), sp.csr_matrix(t.T @ sp.diags(d) @ t)


@settings(max_examples=examples(25))
@given(seed=st.integers(0, 2**32 - 1))
def test_the_kept_directions_of_a_split_root_do_not_depend_on_the_solver_basis(seed):
    """Property: a solver that returns the triple root as Φ_c W, W any orthogonal (3, 3),
    gives the same kept λ and Φ (2 of the 3 directions kept) as the solver itself (oracle);
    only round-off of the rotation differs (1e-12, the root is 1 apart from its neighbours)."""
    k, m = _triple_root(30)
    real = normal_module._dense
    with pytest.warns(NumericalWarning, match="repeated root"):
        lam0, phi0 = normal_modes(k, m, 3)
    w, _ = np.linalg.qr(np.random.default_rng(seed).standard_normal((3, 3)))

    def rotated(*args):
        lam, phi = real(*args)
        phi = phi.copy()
        phi[:, 1:4] = phi[:, 1:4] @ w
        return lam, phi

    with pytest.MonkeyPatch.context() as patch, \
            pytest.warns(NumericalWarning, match="repeated root"):
        patch.setattr(normal_module, "_dense", rotated)
        lam1, phi1 = normal_modes(k, m, 3)
    np.testing.assert_allclose(lam1, lam0, rtol=1e-12)
    np.testing.assert_allclose(phi1[:, 1:], phi0[:, 1:], atol=1e-12 * np.abs(phi0).max())


@pytest.mark.parametrize("count", [2, 3], ids=["one-of-three", "two-of-three"])
def test_lanczos_computes_a_split_root_whole_and_fixes_it_as_the_dense_solve_does(
        monkeypatch, count):
    """Oracle: the dense solve of the same pencil. A count that ends inside the triple root
    makes the Lanczos path compute past it (the first extra eigenvalue is inside it too);
    both paths then keep the same directions of the root — to 1e-9, the two solvers' own
    eigenvector error (ε over a gap of 1, times cond M ~ 10)."""
    k, m = _triple_root(DENSE_LIMIT + 100)
    with pytest.warns(NumericalWarning, match="repeated root"):
        lam_l, phi_l = normal_modes(k, m, count)
    monkeypatch.setattr(normal_module, "DENSE_LIMIT", 10 * DENSE_LIMIT)
    with pytest.warns(NumericalWarning, match="repeated root"):
        lam_d, phi_d = normal_modes(k, m, count)
    np.testing.assert_allclose(lam_l, [1.0] + [2.0] * (count - 1), rtol=1e-10)
    np.testing.assert_allclose(lam_l, lam_d, rtol=1e-10)
    sign = np.sign(phi_l[:, 0] @ phi_d[:, 0])          # mode 1 is simple: its sign is free
    scale = np.abs(phi_d).max()
    np.testing.assert_allclose(sign * phi_l[:, 0], phi_d[:, 0], atol=1e-9 * scale)
    np.testing.assert_allclose(phi_l[:, 1:], phi_d[:, 1:], atol=1e-9 * scale)


@pytest.mark.parametrize("elements", [8, 80], ids=["dense", "lanczos"])
def test_a_joint_in_any_frame_gives_the_same_free_modes_sign_and_pair_included(elements):
    """Oracle: the free-interface set with the joint in the component frame. In a turned
    joint frame the pencil is the same one written in other coordinates at the joint node,
    so every normal mode — its sign, and the basis of each bending pair — is the same to
    round-off (1e-9 of the largest entry: the two pencils' own eigenvector error)."""
    from cmsgen.modes.interface import Interface

    fe = _beam(elements)
    turned = np.linalg.qr(np.array([[1.0, 2.0, 0.5], [-0.3, 1.0, 2.0], [0.7, -1.0, 1.0]]))[0]
    if np.linalg.det(turned) < 0:
        turned[:, 2] *= -1.0
    with pytest.warns(NumericalWarning, match="repeated root"):     # 5 splits a pair
        sets = [reduce_component(fe, [Interface(1, frame, (True, True, True), inboard=True)],
                                 [], "free", 5) for frame in (np.eye(3), turned)]
    a, b = (np.asarray(ms.vectors)[:, [i for i, kd in enumerate(ms.kinds) if kd == "normal"]]
            for ms in sets)
    np.testing.assert_allclose(sets[1].frequencies_hz, sets[0].frequencies_hz, rtol=1e-10)
    np.testing.assert_allclose(b, a, atol=1e-9 * np.abs(a).max())
