"""The sparse solvers: the choice, CHOLMOD against SuperLU, MUMPS's inertia against eigh."""

from __future__ import annotations

import os
import warnings
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg as sla
import scipy.sparse as sp
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from cmsgen.analysis import sturm
from cmsgen.analysis.eigen import eigensolve
from cmsgen.cli.main import main
from cmsgen.errors import InputError, NumericalWarning, SolverError
from cmsgen.fe import solvers
from cmsgen.model.components import build_components
from cmsgen.model.loader import load_structure
from cmsgen.modes.factor import factorise
from profiles import examples
from roundoff import EPS, shift_invert_bound

MODELS = Path(__file__).resolve().parents[2] / "models"


def need(name: str) -> None:
    """Skip (reason printed by -ra) when solver ``name`` is not installed, but never in CI,
    which installs it (.ci/run): there the test fails instead."""
    if solvers.available(name):
        return
    if os.environ.get("CI"):
        pytest.fail(f"{name} is not installed, but CI installs it (.ci/run, cmsgen[fast])")
    pytest.skip(f"{name} is not installed (pip install cmsgen[fast])")


@pytest.fixture
def fresh_warnings(monkeypatch):
    monkeypatch.setattr(solvers, "_warned", set())


def pencil(n: int, seed: int) -> tuple[sp.csc_matrix, sp.csc_matrix]:
    """A sparse SPD pencil (K, M) of order n: K a banded Laplacian-like matrix with random
    springs (semi-definite: one rigid mode), M diagonal plus a coupled band (definite)."""
    rng = np.random.default_rng(seed)
    springs = rng.uniform(0.5, 2.0, n - 1)
    k = sp.diags([np.r_[springs, 0.0] + np.r_[0.0, springs], -springs, -springs], [0, 1, -1])
    extra = rng.uniform(0.0, 0.3, n - 2)          # second-neighbour springs
    k = k + sp.diags([np.r_[extra, 0, 0] + np.r_[0, 0, extra], -extra, -extra], [0, 2, -2])
    masses = rng.uniform(1.0, 3.0, n)
    m = sp.diags([masses, np.full(n - 1, 0.2), np.full(n - 1, 0.2)], [0, 1, -1])
    return sp.csc_matrix(k), sp.csc_matrix(m)


CHOICES = [  # (n, asked, CHOLMOD installed, expected)
    (10, "auto", True, "superlu"),
    (solvers.CHOLMOD_MIN_DOF - 1, "auto", True, "superlu"),
    (solvers.CHOLMOD_MIN_DOF, "auto", True, "cholmod"),
    (10 ** 6, "auto", False, "superlu"),
    (10, "cholmod", True, "cholmod"),
    (10 ** 6, "superlu", True, "superlu"),
    (10 ** 6, " SuperLU ", True, "superlu"),
]


@pytest.mark.parametrize(("n", "asked", "installed", "expected"), CHOICES,
                         ids=[f"{n}-{a.strip()}-{i}" for n, a, i, _ in CHOICES])
def test_choice_is_a_function_of_order_request_and_installation(monkeypatch, fresh_warnings,
                                                                n, asked, installed,
                                                                expected):
    monkeypatch.setattr(solvers, "available",
                        lambda name: name == "superlu" or (installed and name == "cholmod"))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", NumericalWarning)
        got = [solvers.choose(n, asked) for _ in range(3)]
    assert got == [expected] * 3


def test_environment_chooses_when_no_keyword(monkeypatch):
    monkeypatch.setenv(solvers.ENV, "superlu")
    assert solvers.choose(10 ** 6) == "superlu"
    monkeypatch.setenv(solvers.ENV, "umfpack")
    with pytest.raises(InputError, match="CMSGEN_SOLVER = umfpack"):
        solvers.choose(10)


def test_auto_without_cholmod_warns_once_naming_why(monkeypatch, fresh_warnings):
    monkeypatch.setattr(solvers, "available", lambda name: name == "superlu")
    with pytest.warns(NumericalWarning, match="CHOLMOD is not installed"):
        solvers.choose(10 ** 6, "auto")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert solvers.choose(10 ** 6, "auto") == "superlu"     # once per process


def test_missing_solver_asked_by_name_is_an_input_error(monkeypatch):
    monkeypatch.setattr(solvers, "available", lambda name: name == "superlu")
    with pytest.raises(InputError, match="solver = cholmod: scikit-sparse"):
        factorise(sp.identity(3, format="csc"), solver="cholmod")


def test_cli_missing_solver_exits_2_with_one_line(monkeypatch, capsys):
    monkeypatch.setattr(solvers, "available", lambda name: name == "superlu")
    monkeypatch.setenv(solvers.ENV, "cholmod")
    with pytest.raises(SystemExit) as exit_:
        main(["fe-eig", str(MODELS / "timoshenko_beam.toml"), "--quiet"])
    status = exit_.value.code
    err = capsys.readouterr().err
    assert status == 2
    assert err.count("\n") == 1 and err.startswith("cmsgen: error: CMSGEN_SOLVER = cholmod")


@given(n=st.integers(40, 160), seed=st.integers(0, 2 ** 32 - 1), modes=st.integers(1, 8))
@settings(max_examples=examples(15))
def test_cholmod_and_superlu_shift_invert_give_the_same_eigenpairs(n, seed, modes):
    need("cholmod")
    k, m = pencil(n, seed)
    res = {s: eigensolve(k, m, modes, dense_limit=0, solver=s) for s in ("cholmod", "superlu")}
    lam_c, lam_s = res["cholmod"].eigenvalues, res["superlu"].eigenvalues
    sigma = -1e-9 * float(np.median(k.diagonal() / m.diagonal()))   # eigensolve's shift
    bound = shift_invert_bound(k, m, lam_s, sigma, 1e-13)
    assert np.all(np.abs(lam_c - lam_s) <= bound), float(np.max(np.abs(lam_c - lam_s) / bound))
    # eigenvectors: sin∠(φ_c, φ_s) ≤ (‖r_c‖ + ‖r_s‖)_{M⁻¹} / gap (Davis–Kahan, M-inner product)
    kd, md = k.toarray(), m.toarray()
    every = sla.eigh(kd, md, eigvals_only=True)
    m_inv = np.linalg.inv(md)
    for i in range(modes):
        gap = np.min(np.abs(np.delete(every, np.argmin(np.abs(every - lam_s[i]))) - lam_s[i]))
        phi_c, phi_s = res["cholmod"].vectors[:, i], res["superlu"].vectors[:, i]
        resid = sum(np.sqrt(max(r @ m_inv @ r, 0.0)) for r in
                    (kd @ phi_c - lam_c[i] * md @ phi_c, kd @ phi_s - lam_s[i] * md @ phi_s))
        cos = abs(phi_c @ md @ phi_s)
        sin = np.sqrt(max(1.0 - min(cos, 1.0) ** 2, 0.0))
        # 1 - cos² loses digits below √ε: the computed sin is no better than that
        assert sin <= resid / gap + np.sqrt(8 * EPS), (i, sin, resid / gap)


@given(n=st.integers(2, 60), seed=st.integers(0, 2 ** 32 - 1), data=st.data())
@settings(max_examples=examples(25))
def test_mumps_inertia_is_the_count_of_eigenvalues_below_sigma(n, seed, data):
    need("mumps")
    k, m = pencil(max(n, 3), seed)
    lam = sla.eigh(k.toarray(), m.toarray(), eigvals_only=True)
    # σ between two eigenvalues, or below or above all of them; the count is defined when
    # σ is farther from every eigenvalue than a factorisation's error ≈ ε ‖K‖ ‖M⁻¹‖
    j = data.draw(st.integers(0, lam.size), label="eigenvalues below sigma")
    lo = lam[j - 1] if j else lam[0] - 1.0
    hi = lam[j] if j < lam.size else lam[-1] + 1.0
    sigma = 0.5 * (lo + hi)
    resolution = 1e3 * EPS * np.abs(lam).max() / np.linalg.eigvalsh(m.toarray()).min()
    assume(hi - lo > 2 * resolution)                # a double eigenvalue: no gap to count at
    neg, zero, pos = solvers.ldlt_inertia(sp.csc_matrix(k - sigma * m))
    assert (neg, zero, pos) == (j, 0, lam.size - j)


INERTIAS = [  # (matrix, its inertia by construction)
    # zero diagonal: no 1×1 pivot exists, a 2×2 one does (SuperLU without pivoting fails here)
    (sp.block_diag([np.array([[0.0, 1.0], [1.0, 0.0]]), np.diag([-2.0, 3.0])]), (2, 0, 2)),
    # a free spring chain: positive semi-definite, one exact rigid mode
    (sp.diags([[1.0, 2.0, 2.0, 1.0], [-1.0] * 3, [-1.0] * 3], [0, 1, -1]), (0, 1, 3)),
    (sp.diags([-1.0, -2.0, 5.0]), (2, 0, 1)),
]


@pytest.mark.parametrize(("a", "expected"), INERTIAS, ids=["2x2-pivot", "singular", "diag"])
def test_mumps_inertia_of_indefinite_and_singular_matrices(a, expected):
    need("mumps")
    assert solvers.ldlt_inertia(sp.csc_matrix(a)) == expected


BUNDLED = [("timoshenko_beam.toml", "beam"), ("platform_two_panels.toml", "panel")]


@pytest.fixture(scope="module", params=BUNDLED, ids=[c for _, c in BUNDLED])
def bundled(request):
    """A bundled free component: K, M and all its eigenvalues by LAPACK (the oracle)."""
    path, name = request.param
    fe = build_components(load_structure(MODELS / path))[name]
    k, m = sp.csc_matrix(fe.stiffness), sp.csc_matrix(fe.mass)
    return k, m, sla.eigh(k.toarray(), m.toarray(), eigvals_only=True)


def test_mumps_inertia_on_a_bundled_model_between_its_closest_eigenvalues(bundled):
    need("mumps")
    k, m, lam = bundled
    kd, md = k.toarray(), m.toarray()
    # the closest pair of flexible eigenvalues still farther apart than 1e3 × the
    # factorisation's resolution ε ‖K‖ ‖M⁻¹‖ (exact doubles of the symmetric sections are not)
    resolution = EPS * np.abs(sla.eigvalsh(kd)).max() / np.linalg.eigvalsh(md).min()
    flex = np.flatnonzero(lam > 1e-6 * lam.max())
    gaps = np.diff(lam[flex])
    ok = np.flatnonzero(gaps > 1e3 * resolution)
    i = flex[ok[np.argmin(gaps[ok] / lam[flex][ok])]]   # lam[i] < σ < lam[i + 1]
    assert lam[i + 1] - lam[i] < 1e-3 * lam[i]            # a close pair indeed
    sigma = 0.5 * (lam[i] + lam[i + 1])                   # exactly between them
    assert solvers.ldlt_inertia(sp.csc_matrix(k - sigma * m)) == (i + 1, 0, lam.size - i - 1)


def test_cholmod_and_superlu_shift_invert_on_a_bundled_model(bundled):
    need("cholmod")
    k, m, lam = bundled
    res = {s: eigensolve(k, m, 20, dense_limit=0, solver=s) for s in ("cholmod", "superlu")}
    sigma = -1e-9 * float(np.median(k.diagonal() / m.diagonal()))
    bound = shift_invert_bound(k, m, lam[:20], sigma, 1e-13)
    assert all(r.sturm.ok for r in res.values())
    diff = np.abs(res["cholmod"].eigenvalues - res["superlu"].eigenvalues)
    assert np.all(diff <= bound), float(np.max(diff / bound))


@pytest.fixture(scope="module")
def large():
    """A sparse pencil above the dense limit of the Sturm count, and its eigenvalues."""
    k, m = pencil(700, 11)
    return k, m, sla.eigh(k.toarray(), m.toarray(), eigvals_only=True)


def test_sturm_count_of_a_sparse_pencil_uses_mumps(large):
    need("mumps")
    k, m, lam = large
    assert sturm.sturm_method(k) == "MUMPS pivoted LDLt"
    assert sturm.sturm_count(k, m, 0.5 * (lam[40] + lam[41])) == 41
    assert eigensolve(k, m, 12, dense_limit=0).sturm.method == "MUMPS pivoted LDLt"


def test_sturm_without_mumps_says_so(monkeypatch, fresh_warnings, large):
    k, m, lam = large
    monkeypatch.setattr(solvers, "available", lambda name: name == "superlu")
    with pytest.warns(NumericalWarning, match="python-mumps .* not installed"):
        method = sturm.sturm_method(k)
    assert method == "SuperLU LU without pivoting"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", NumericalWarning)
        assert sturm.sturm_count(k, m, 0.5 * (lam[20] + lam[21])) == 21
        assert eigensolve(k, m, 12, dense_limit=0).sturm.method == method


def test_indefinite_matrix_falls_back_to_superlu_loudly(monkeypatch, fresh_warnings):
    need("cholmod")
    monkeypatch.setattr(solvers, "CHOLMOD_MIN_DOF", 0)
    a = sp.csc_matrix(sp.diags([-2.0, 1.0, 3.0, 4.0]) + sp.diags([0.5, 0.5, 0.5], 1)
                      + sp.diags([0.5, 0.5, 0.5], -1))
    b = np.arange(1.0, 5.0)
    with pytest.warns(NumericalWarning, match="not positive definite, so CHOLMOD"):
        x = factorise(a, "A", solver="auto")(b)
    np.testing.assert_allclose(a @ x, b, rtol=0, atol=1e2 * EPS * np.abs(b).max())
    with pytest.raises(SolverError, match="not positive definite: CHOLMOD"):
        factorise(a, "A", solver="cholmod")


def test_cholmod_refuses_a_singular_definite_matrix():
    need("cholmod")
    k = sp.csc_matrix(np.array([[1.0, -1.0], [-1.0, 1.0]]))     # a free spring: singular
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", NumericalWarning)
        with pytest.raises(SolverError, match=r"singular|not positive definite"):
            factorise(k, "K_ii", solver="auto" if solvers.CHOLMOD_MIN_DOF <= 2 else "cholmod")
