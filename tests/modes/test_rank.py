"""The rank test of a mode basis against modified Gram-Schmidt (twice), column by column."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cmsgen.modes.rank import DEPENDENCE_TOL, independent_columns
from profiles import examples


def mgs_keep(v: np.ndarray, n_fixed: int, tol: float, scale: np.ndarray) -> np.ndarray:
    """The oracle: each column against the kept ones, modified Gram-Schmidt twice."""
    n, m = v.shape
    keep = np.zeros(m, dtype=bool)
    basis = np.zeros((n, 0))
    for j in range(m):
        x = v[:, j].copy()
        for _ in range(2):
            x = x - basis @ (basis.T @ x)
        res = np.linalg.norm(x)
        if j < n_fixed or (scale[j] > 0 and res > tol * scale[j] and basis.shape[1] < n):
            keep[j] = True
            if res > 0:
                basis = np.column_stack([basis, x / res])
    return keep


@given(seed=st.integers(0, 2**32 - 1), n=st.integers(3, 60), m=st.integers(1, 12),
       n_fixed=st.integers(0, 3), n_dep=st.integers(0, 4))
@settings(max_examples=examples(60))
def test_equals_gram_schmidt_with_planted_dependencies(seed, n, m, n_fixed, n_dep):
    """Columns that are combinations of earlier ones (exactly, or 1e-12 off: both far below
    the 1e-8 threshold; independent ones are far above it) are dropped exactly where
    Gram-Schmidt drops them; the fixed columns are always kept."""
    rng = np.random.default_rng(seed)
    v = rng.standard_normal((n, m)) * rng.uniform(0.1, 10.0, m)     # disparate sizes
    for _ in range(min(n_dep, m - 1)):
        j = int(rng.integers(1, m))
        v[:, j] = v[:, :j] @ rng.standard_normal(j) + 1e-12 * rng.standard_normal(n)
    scale = np.linalg.norm(v, axis=0)
    n_fixed = min(n_fixed, m)
    got = independent_columns(v, n_fixed, scale=scale)
    assert got.tolist() == mgs_keep(v, n_fixed, DEPENDENCE_TOL, scale).tolist()
    assert got[:n_fixed].all()
    if not n_fixed:                 # the kept columns are independent
        assert np.linalg.matrix_rank(v[:, got]) == got.sum()


@pytest.mark.parametrize("v, n_fixed, expected", [
    (np.array([[1.0, 0.0, 1.0], [0.0, 1.0, 1.0], [0.0, 0.0, 0.0]]), 0, [True, True, False]),
    (np.array([[1.0, 2.0], [1.0, 2.0]]), 2, [True, True]),
    (np.zeros((3, 2)), 0, [False, False]),
    (np.eye(2, 4), 0, [True, True, False, False]),
], ids=["dependent-third", "fixed-kept-though-dependent", "zero-columns", "more-than-rank"])
def test_cases(v, n_fixed, expected):
    assert independent_columns(v, n_fixed).tolist() == expected


@pytest.mark.parametrize("block", [1, 5, 16], ids=["rows-1", "rows-5", "rows-16"])
def test_row_blocks_give_the_whole_qr(monkeypatch, block):
    """Formed a few rows at a time (tall-skinny QR), R's diagonal is that of one QR of the
    whole basis, and the kept columns are the ones Gram-Schmidt keeps."""
    import cmsgen.modes.rank as rank

    rng = np.random.default_rng(7)
    v = rng.standard_normal((53, 9)) * rng.uniform(0.1, 10.0, 9)
    whole = np.abs(np.diagonal(np.linalg.qr(v, mode="r")))       # full rank: R is unique
    monkeypatch.setattr(rank, "ROW_BLOCK", block)
    got = rank._diagonal_of_r(v, list(range(9)))
    assert np.allclose(got, whole, rtol=0, atol=64 * np.finfo(float).eps * np.abs(v).max() * 53)
    v[:, 4] = v[:, :4] @ rng.standard_normal(4)
    assert rank._diagonal_of_r(v, list(range(9)))[4] < 1e-12 * np.linalg.norm(v[:, 4])
    scale = np.linalg.norm(v, axis=0)
    assert (rank.independent_columns(v, scale=scale).tolist()
            == mgs_keep(v, 0, DEPENDENCE_TOL, scale).tolist())
