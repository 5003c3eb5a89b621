"""Direct and modal frequency response against closed forms and each other."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from cmsgen.analysis.frf import frf_direct, quantity_factor, symmetric_ordering
from cmsgen.analysis.modal_frf import frf_modal
from cmsgen.errors import ModelError
from profiles import examples


@pytest.mark.parametrize("quantity", ["displacement", "velocity", "acceleration"])
@pytest.mark.parametrize("sparse", [False, True], ids=["dense", "sparse"])
def test_single_dof_closed_form(quantity, sparse):
    k, m, c, g = 400.0, 2.0, 3.0, 0.05
    freq = np.array([0.0, 1.0, 2.2, 10.0])
    w = 2 * np.pi * freq
    x = 1.0 / (k * (1 + 1j * g) + 1j * w * c - w ** 2 * m)
    expected = x * {"displacement": 1, "velocity": 1j * w, "acceleration": -w ** 2}[quantity]
    mats = [np.array([[v]]) for v in (k, m, g * k, c)]
    if sparse:
        mats = [sp.csr_matrix(a) for a in mats]
    out = frf_direct(mats[0], mats[1], np.array([1.0 + 0j]), np.array([[1.0]]), freq,
                     structural=mats[2], viscous=mats[3], quantity=quantity)
    np.testing.assert_allclose(out[0], expected, rtol=1e-12)


@settings(max_examples=examples(25))
@given(st.integers(min_value=2, max_value=6), st.integers(min_value=0, max_value=10 ** 6))
def test_modal_with_all_modes_equals_direct(n, seed):
    rng = np.random.default_rng(seed)
    a = rng.normal(size=(n, n))
    k = a @ a.T + n * np.eye(n)
    b = rng.normal(size=(n, n))
    m = b @ b.T + n * np.eye(n)
    cmat = 0.01 * (k + m)
    f = rng.normal(size=n) + 1j * rng.normal(size=n)
    outs = rng.normal(size=(2, n))
    freq = np.array([0.05, 0.3])
    d = frf_direct(k, m, f, outs, freq, structural=0.02 * k, viscous=cmat)
    mo = frf_modal(k, m, f, outs, freq, n, structural=0.02 * k, viscous=cmat)
    np.testing.assert_allclose(mo, d, rtol=1e-9, atol=1e-12 * np.abs(d).max())


def test_modal_truncation_converges_below_first_resonance():
    k = sp.diags(np.arange(1.0, 41.0) ** 2 * 100).tocsr()
    m = sp.identity(40, format="csr")
    f = np.ones(40)
    freq = np.array([0.2])
    exact = frf_direct(k, m, f, np.ones((1, 40)), freq)
    errs = [abs(frf_modal(k, m, f, np.ones((1, 40)), freq, n)[0, 0] - exact[0, 0])
            for n in (2, 8, 30)]
    assert errs[0] > errs[1] > errs[2]


def test_bad_quantity_and_mode_count():
    with pytest.raises(ModelError, match="quantity"):
        quantity_factor(np.ones(1), "jerk")
    with pytest.raises(ModelError, match="modes"):
        frf_modal(np.eye(2), np.eye(2), np.ones(2), np.eye(2), np.ones(1), 3)


def _beam_pair(write_toml, clamped):
    """Global K, M of two 10-element beams joined at a node (free or clamped at one end)."""
    from cmsgen.assembly.global_fe import assemble_global
    from cmsgen.model.loader import load_structure

    from structures import two_beam_toml

    g = assemble_global(load_structure(write_toml(two_beam_toml(clamped=clamped))))
    return g.stiffness.tocsr(), g.mass.tocsr()


@pytest.mark.parametrize("clamped", ["[1]", ""], ids=["clamped", "free"])
def test_sparse_fast_path_equals_plain_solves(write_toml, clamped):
    # The fast path (symmetric mode, one minimum-degree ordering, threshold pivoting) against
    # two plain per-frequency solves: SciPy's default splu and dense LAPACK. Both are backward
    # stable, so each differs from the exact solution by at most ~ cond(Z) · n · eps relative
    # (norm-wise); the tolerance is 10 n eps cond(Z) per frequency with cond(Z) computed
    # densely. The free case is nearly singular at low frequency (rigid-body modes).
    import scipy.sparse.linalg as spla

    k, m = _beam_pair(write_toml, clamped)
    n = k.shape[0]
    d, c = 0.02 * k, 1e-4 * (k + m)
    rng = np.random.default_rng(1)
    f = rng.normal(size=n) + 1j * rng.normal(size=n)
    freq = np.array([0.05, 3.0, 41.0, 250.0, 1900.0])
    fast = frf_direct(k, m, f, sp.identity(n, format="csr"), freq, structural=d, viscous=c)
    for i, w in enumerate(2 * np.pi * freq):
        z = (k + 1j * d + 1j * w * c - w * w * m).tocsc()
        dense = np.linalg.solve(z.toarray(), f)
        plain = spla.splu(z).solve(f)
        tol = 10 * n * np.finfo(float).eps * np.linalg.cond(z.toarray())
        for ref in (dense, plain):
            assert np.linalg.norm(fast[:, i] - ref) <= tol * np.linalg.norm(ref), (i, tol)


def test_sparse_chunks_in_parallel_equal_serial(write_toml, two_workers):
    # Every frequency is solved by the same code whatever the split: bit for bit equal.
    k, m = _beam_pair(write_toml, "[1]")
    n = k.shape[0]
    f = np.zeros(n, complex)
    f[-3] = 1.0
    outs = sp.identity(n, format="csr")[::7]
    freq = np.linspace(0.5, 900.0, 23)
    kw = {"structural": 0.01 * k, "quantity": "velocity"}
    serial = frf_direct(k, m, f, outs, freq, **kw)
    parallel = frf_direct(k, m, f, outs, freq, runner=two_workers, **kw)
    assert two_workers.distributed                # the blocks ran on the 2 worker processes
    np.testing.assert_array_equal(parallel, serial)


@settings(max_examples=examples(20))
@given(st.integers(min_value=1, max_value=40), st.integers(min_value=0, max_value=10 ** 6))
def test_symmetric_ordering_is_a_permutation(n, seed):
    a = sp.random(n, n, density=0.2, random_state=seed)
    p = symmetric_ordering(a, a.T)
    np.testing.assert_array_equal(np.sort(p), np.arange(n))


def test_symmetric_ordering_cuts_fill_on_the_bundled_platform():
    # Fill (nonzeros of L + U) is deterministic: the ordering must beat SciPy's default
    # COLAMD on the bundled 4,062-DOF platform, the case of issue 14 (measured 75.5k vs 435k).
    from pathlib import Path

    import scipy.sparse.linalg as spla

    from cmsgen.analysis.frf import PIVOT
    from cmsgen.assembly.global_fe import assemble_global
    from cmsgen.model.loader import load_structure

    g = assemble_global(load_structure(Path(__file__).parents[2] / "models"
                                       / "platform_with_panels.toml"))
    z = (g.stiffness * (1 + 0.02j) - (2 * np.pi * 5.0) ** 2 * g.mass).tocsc()
    p = symmetric_ordering(g.stiffness, g.mass)
    fast = spla.splu(z[p][:, p].tocsc(), permc_spec="NATURAL", diag_pivot_thresh=PIVOT,
                     options={"SymmetricMode": True})
    plain = spla.splu(z)
    assert 3 * (fast.L.nnz + fast.U.nnz) < plain.L.nnz + plain.U.nnz


def _free_pair(k: float = 1e8):
    """Two unit masses on a spring k: rigid mode [1, 1]/√2 (λ = 0), flexible [1, −1]/√2."""
    return np.array([[k, -k], [-k, k]]), np.eye(2)


@pytest.mark.parametrize("sparse", [False, True], ids=["dense", "sparse"])
@pytest.mark.parametrize("f_hz", [1e-6, 1e-4, 1.0], ids=["1e-6Hz", "1e-4Hz", "1Hz"])
def test_rigid_body_response_is_split_off_exactly(f_hz, sparse):
    """Force on mass 1, response of mass 2, g = 0.02: the modal sum with the exact modes,
    ``−1/(2ω²) − 1/(2(2k(1+ig) − ω²))`` — to round-off down to 1e-6 Hz, where the whole
    solve's round-off along the rigid motion (∝ ε k / ω²) was 1e+3 times the response."""
    k, m = _free_pair()
    g = 0.02
    w = 2 * np.pi * f_hz
    exact = -1 / (2 * w ** 2) - 1 / (2 * (2 * k[0, 0] * (1 + 1j * g) - w ** 2))
    mats = [k, m, g * k] if not sparse else [sp.csr_matrix(a) for a in (k, m, g * k)]
    out = frf_direct(mats[0], mats[1], np.array([1.0 + 0j, 0]), np.array([[0.0, 1.0]]),
                     np.array([f_hz]), structural=mats[2], rigid=np.ones((2, 1)))
    np.testing.assert_allclose(out[0, 0], exact, rtol=1e-13)


@pytest.mark.parametrize(("case", "rigid", "viscous", "expect"), [
    pytest.param("not-rigid", np.array([[1.0], [0.0]]), None, ModelError, id="not-null-of-K"),
    pytest.param("damped", np.ones((2, 1)), np.array([[1.0, 0.0], [0.0, 0.0]]), None,
                 id="damped-rigid-motion"),
])
def test_rigid_split_refused(case, rigid, viscous, expect):
    """Motions that K does not annihilate are an error; motions a damper acts on are not
    split off: solved whole, dense in the coordinates [S N] (analysis.rigid_split), sparse in
    (w, y) with q = w + S y (held_extension; it was the whole sparse solve, with a warning
    that the low-frequency response carries round-off), without a warning: the whole solve's
    answer where that is resolved (0.1 Hz)."""
    k, m = _free_pair(1.0)
    args = (k, m, np.array([1.0 + 0j, 0]), np.eye(2), np.array([0.1]))
    if expect is ModelError:
        with pytest.raises(ModelError, match="not null vectors of the stiffness"):
            frf_direct(*args, viscous=viscous, rigid=rigid)
        return
    import warnings

    sparse_args = (sp.csr_matrix(k), sp.csr_matrix(m), *args[2:])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        out = frf_direct(*sparse_args, viscous=sp.csr_matrix(viscous), rigid=rigid)
        dense = frf_direct(*args, viscous=viscous, rigid=rigid)
    np.testing.assert_allclose(out, frf_direct(*args, viscous=viscous), rtol=1e-12)
    np.testing.assert_allclose(dense, frf_direct(*args, viscous=viscous), rtol=1e-12)


@pytest.mark.parametrize("quantity", ["displacement", "acceleration"])
def test_rigid_body_response_that_overflows_is_refused(quantity):
    """At 1e-170 Hz ω² underflows to 0: the rigid-body part was inf (NaN for acceleration)."""
    k, m = _free_pair(1.0)
    with pytest.raises(ModelError, match="1e-170 Hz: the response of the rigid-body modes"):
        frf_direct(k, m, np.array([1.0 + 0j, 0]), np.eye(2), np.array([1e-170]),
                   quantity=quantity, rigid=np.ones((2, 1)))


@pytest.mark.parametrize("n_modes", [1, 2], ids=["one", "every-finite"])
def test_modal_with_a_massless_coordinate(n_modes):
    """A chain with a massless middle DOF has 2 finite eigenvalues: every finite mode is the
    direct response, and asking one mode past the count (to see if a root goes on) stops at
    the finite spectrum (it raised LinAlgError from eigh on the singular M)."""
    k = np.array([[2.0, -1, 0], [-1, 2, -1], [0, -1, 1]]) * 100
    m = np.diag([1.0, 0.0, 1.0])
    f, freq = np.array([1.0 + 0j, 0, 0]), np.array([0.3])
    modal = frf_modal(k, m, f, np.eye(3), freq, n_modes)
    if n_modes == 2:
        np.testing.assert_allclose(modal, frf_direct(k, m, f, np.eye(3), freq), rtol=1e-12)
    assert np.all(np.isfinite(modal))


def test_a_solve_singular_to_round_off_is_one_cmsgen_warning():
    """At an undamped resonance (to round-off) LAPACK's own "ill-conditioned matrix" warning
    came out raw; it is now one NumericalWarning naming the frequency."""
    import warnings

    from cmsgen.errors import NumericalWarning

    k, m = np.diag([4.0, 9e4]), np.eye(2)
    f_hz = 2.0 * (1 + 4e-16) / (2 * np.pi)
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        frf_direct(k, m, np.ones(2, dtype=complex), np.eye(2), np.array([f_hz, 0.1]))
    assert [w.category for w in seen] == [NumericalWarning]
    assert f"1 frequency(ies) (first {f_hz:.9g} Hz)" in str(seen[0].message)
    assert "singular to round-off" in str(seen[0].message)


@pytest.mark.parametrize("n_modes", [1, 3], ids=["one", "three"])
def test_modal_with_massless_coordinates_refuses_a_count_inside_a_root(n_modes):
    """Two identical massless-middle chains: 4 finite modes in two double roots. 3 modes was
    accepted (the one-past retry failed on the singular M and fell back to the 3 asked, so
    the root going on was not seen) and gave different responses for identical chains."""
    from cmsgen.errors import InputError

    k = np.kron(np.eye(2), np.array([[2.0, -1, 0], [-1, 2, -1], [0, -1, 1]]) * 100)
    m = np.kron(np.eye(2), np.diag([1.0, 0.0, 1.0]))
    with pytest.raises(InputError, match=f"{n_modes} modes end inside a repeated root"):
        frf_modal(k, m, np.r_[1.0 + 0j, 0, 0, 1, 0, 0], np.eye(6), np.array([0.3]), n_modes)
