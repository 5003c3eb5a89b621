"""An imported M must be positive semi-definite (:mod:`cmsgen.fe.io.mass_checks`): refused
at import with the row where its Cholesky factorisation fails; massless DOFs (a lumped M,
zero rows) and a singular but semi-definite M are accepted."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

from cmsgen.errors import InputError
from cmsgen.fe.io.mass_checks import first_negative_pivot
from cmsgen.fe.io.matrix_checks import checked_matrix

IDS = np.array([1, 2])


def _m(*couplings: tuple[int, int, float], diag=None) -> sp.csr_matrix:
    m = np.diag(np.ones(12) if diag is None else np.asarray(diag, float))
    for i, j, v in couplings:
        m[i, j] = m[j, i] = v
    return sp.csr_matrix(m)


@pytest.mark.parametrize("m", [
    _m(),
    _m(diag=[1.0, 1, 1, 0, 0, 0] * 2),                 # lumped: massless rotations
    _m((0, 6, 1.0)),                                    # singular, semi-definite (1, 1; 1, 1)
    _m((0, 6, 0.5), (1, 7, -0.9)),                      # definite, coupled
    # BᵀB of rank 8: semi-definite, its zero eigenvalues computed either side of 0 (a rigid
    # mass spread over several nodes; refused as "negative pivots")
    sp.csr_matrix((lambda b: b.T @ b)(np.random.default_rng(4).normal(size=(8, 12)))),
], ids=["identity", "lumped", "semi-definite-coupled", "definite-coupled", "rank-8-of-12"])
def test_a_semi_definite_mass_is_accepted(m):
    out = checked_matrix(m, "M", 12, "M.mtx", "component.c.fe.mass", IDS)
    assert (out != m).nnz == 0


@pytest.mark.parametrize("m, match", [
    (_m((0, 6, 1.5)), r"1 negative pivot\(s\).* fails at row 6 = node 2:ux"),
    (_m((1, 7, -1.5)), r"fails at row 7 = node 2:uy"),
    # an exactly singular block before the indefinite one: the location was left out
    (_m((0, 6, 1.0), (1, 7, -1.5)), r"fails at row 7 = node 2:uy"),
    (_m((3, 4, 0.5), diag=[1.0, 1, 1, 0, 1, 1] * 2), r"row 3 = node 1:rx has no mass"),
    (sp.csr_matrix((12, 12)), "M is zero"),
], ids=["ux-coupling", "uy-coupling", "singular-then-indefinite", "massless-coupled", "zero"])
def test_an_indefinite_or_zero_mass_is_refused_naming_file_key_and_row(m, match):
    with pytest.raises(InputError, match=match) as err:
        checked_matrix(m, "M", 12, "M.mtx", "component.c.fe.mass", IDS)
    assert str(err.value).startswith("M.mtx: component.c.fe.mass: ")


@pytest.mark.parametrize("n", [12, 900], ids=["small", "sparse-900"])
def test_first_negative_pivot_is_the_leading_minor_that_fails(n):
    """Oracle: the smallest k with det of the leading (k+1) × (k+1) block < 0, here the
    coupling (0, k) of 1.5 on unit masses: 1 − 1.5² < 0 at row k."""
    k = n - 5
    m = sp.identity(n, format="lil")
    m[0, k] = m[k, 0] = 1.5
    assert first_negative_pivot(m.tocsc()) == k
    assert first_negative_pivot(sp.identity(n, format="csc")) is None


def test_the_rounding_of_a_few_digit_mass_is_not_indefiniteness():
    """Eccentric point masses without rotary inertia (m TᵀT per node: rank 3 of 6) written
    with 7 digits: eigenvalues of -1e-7 of the largest, the rounding of the values, not a
    negative kinetic energy. Refused as "negative pivots" when only round-off (1e-10 of the
    diagonal) was allowed; the same M with a real negative mass stays refused."""
    from cmsgen.fe.io.mass_checks import refuse_indefinite_mass_matrix

    rng = np.random.default_rng(2)
    blocks = []
    for _ in range(4):
        r = rng.uniform(-0.5, 0.5, 3)
        t = np.hstack([np.eye(3), -np.array([[0, -r[2], r[1]], [r[2], 0, -r[0]],
                                             [-r[1], r[0], 0]])])
        blocks.append(rng.uniform(1.0, 3.0) * t.T @ t)
    exact = sp.block_diag(blocks).toarray()
    rounded = np.vectorize(lambda v: float(f"{v:.6e}"))(exact)
    rounded = (rounded + rounded.T) / 2
    assert np.linalg.eigvalsh(rounded).min() < -1e-9 * np.abs(rounded).max()
    ids = np.arange(1, 5)
    refuse_indefinite_mass_matrix(sp.csr_matrix(rounded), "M.mtx", "c.fe.mass", ids, 5e-7)
    with pytest.raises(InputError, match="negative pivot"):
        refuse_indefinite_mass_matrix(sp.csr_matrix(rounded), "M.mtx", "c.fe.mass", ids)
    bad = rounded.copy()
    bad[0, 6] = bad[6, 0] = 1.5 * np.sqrt(bad[0, 0] * bad[6, 6])
    with pytest.raises(InputError, match="negative pivot"):
        refuse_indefinite_mass_matrix(sp.csr_matrix(bad), "M.mtx", "c.fe.mass", ids, 5e-7)
