"""Dense pencils whose B must be positive definite (:mod:`cmsgen.modes.definite`), and the
eigen-solvers built on them: a mass matrix that is not positive (semi-)definite is the model's
fault, a :class:`ModelError` naming it, never LAPACK's ``LinAlgError``."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

from cmsgen.analysis.eigen import eigensolve
from cmsgen.errors import ModelError, SolverError
from cmsgen.modes.definite import definite_eigh, not_definite
from cmsgen.modes.normal import normal_modes

#: A free 4-DOF spring chain (one rigid mode).
K = sp.diags([[1.0, 2.0, 2.0, 1.0], [-1.0] * 3, [-1.0] * 3], [0, 1, -1]).toarray() * 1e4


def _mass(kind: str) -> np.ndarray:
    """Diagonal masses, then spoiled: a negative diagonal entry, or positive diagonal entries
    with a coupling that makes M indefinite (2 × 2 minor 1·1 − 3² < 0)."""
    m = np.eye(4)
    if kind == "negative-diagonal":
        m[0, 0] = -1.0
    elif kind == "indefinite":
        m[0, 1] = m[1, 0] = 3.0
    return m


@pytest.mark.parametrize(("message", "order"),
                         [("The leading minor of order 3 of B is not positive definite.", 3),
                          ("The algorithm failed to converge.", None)],
                         ids=["not-definite", "other-failure"])
def test_not_definite_reads_lapack_message(message: str, order: int | None) -> None:
    assert not_definite(np.linalg.LinAlgError(message)) == order


def test_definite_eigh_solves_a_definite_pencil() -> None:
    lam, vec = definite_eigh(K, _mass("none"), subset=[0, 1])
    assert lam.shape == (2,) and abs(lam[0]) < 1e-9
    np.testing.assert_allclose(vec.T @ vec, np.eye(2), atol=1e-12)


@pytest.mark.parametrize("kind", ["negative-diagonal", "indefinite"])
def test_definite_eigh_names_the_matrix_and_source(kind: str) -> None:
    with pytest.raises(ModelError, match=r"^M\.mtx: M is not positive definite: its Cholesky "
                                         r"factorisation fails at DOF \d+ of the eigenproblem "
                                         r"\(why\)$"):
        definite_eigh(K, _mass(kind), source="M.mtx", hint="why")


def test_definite_eigh_other_failure_is_a_solver_error(monkeypatch) -> None:
    def fail(*args, **kwargs):
        raise np.linalg.LinAlgError("did not converge")

    monkeypatch.setattr("scipy.linalg.eigh", fail)
    with pytest.raises(SolverError, match="dense eigen-solution failed: did not converge"):
        definite_eigh(K, np.eye(4))


@pytest.mark.parametrize("kind", ["negative-diagonal", "indefinite"])
def test_eigensolve_refuses_a_mass_that_is_not_definite(kind: str) -> None:
    with pytest.raises(ModelError, match="M is not positive definite"):
        eigensolve(sp.csr_matrix(K), sp.csr_matrix(_mass(kind)), 2)


@pytest.mark.parametrize(("kind", "shift", "message"),
                         [("negative-diagonal", -1e-3, "negative-mass mode"),
                          ("indefinite", -1e-3, "negative-mass mode"),
                          ("indefinite", -1e6, r"K − σM \(σ = -1e\+06\) is not positive "
                                               "definite")],
                         ids=["negative-diagonal", "indefinite", "indefinite-large-shift"])
def test_normal_modes_refuse_a_mass_that_is_not_semi_definite(kind: str, shift: float,
                                                              message: str) -> None:
    with pytest.raises(ModelError, match=rf"^c\.mtx: free set: .*{message}"):
        normal_modes(sp.csr_matrix(K), sp.csr_matrix(_mass(kind)), 2, 1, shift=shift,
                     source="c.mtx: free set")


def test_normal_modes_singular_mass_still_solved() -> None:
    m = _mass("none")
    m[3, 3] = 0.0                                    # a massless DOF: M semi-definite
    lam, _ = normal_modes(sp.csr_matrix(K), sp.csr_matrix(m), 2, 1, shift=-1e-3)
    assert lam.size == 2 and np.all(lam > 0)


def _long_chain(kind: str, n: int = 1600) -> tuple[sp.csr_matrix, sp.csr_matrix]:
    """A free n-DOF spring chain (beyond both dense limits: 1500 for ``eigensolve``, 400
    for ``normal_modes``) and unit masses spoiled as :func:`_mass` does at DOFs 0 and 1."""
    k = sp.diags([np.r_[1.0, 2.0 * np.ones(n - 2), 1.0], -np.ones(n - 1), -np.ones(n - 1)],
                 [0, 1, -1]) * 1e4
    m = sp.identity(n, format="lil")
    m[:2, :2] = _mass(kind)[:2, :2]
    return sp.csr_matrix(k), sp.csr_matrix(m)


@pytest.mark.parametrize("n", [1600, 6000], ids=["ldlt", "cholesky-first"])
@pytest.mark.parametrize("kind", ["negative-diagonal", "indefinite"])
def test_lanczos_eigensolve_refuses_a_mass_that_is_not_definite(kind: str, n: int) -> None:
    # the shift-invert path factorises K − σM only: M is factorised on its own to see this
    # (from CHOLMOD_MIN_DOF = 5000 DOFs a Cholesky first, then the LDLᵀ that counts)
    k, m = _long_chain(kind, n)
    with pytest.raises(ModelError, match=r"^M is not positive definite: its LDLᵀ "
                                         r"factorisation has 1 negative and 0 zero pivots"):
        eigensolve(k, m, 6)


def test_lanczos_eigensolve_accepts_the_definite_mass() -> None:
    k, m = _long_chain("none")
    lam = eigensolve(k, m, 3).eigenvalues          # oracle: the chain's closed form
    exact = 2e4 * (1.0 - np.cos(np.pi * np.arange(3) / 1600))
    np.testing.assert_allclose(lam, exact, rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("kind", ["negative-diagonal", "indefinite"])
def test_lanczos_normal_modes_refuse_a_mass_that_is_not_semi_definite(kind: str) -> None:
    k, m = _long_chain(kind)
    with pytest.raises(ModelError, match=r"^c\.mtx: free set: the mass matrix M is not "
                                         r"positive semi-definite: its LDLᵀ factorisation has "
                                         r"1 negative pivot\(s\)$"):
        normal_modes(k, m, 4, 1, shift=-1e-3, source="c.mtx: free set")
