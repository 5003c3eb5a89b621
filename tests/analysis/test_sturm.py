"""Eigenvalue counts about zero (cmsgen.analysis.sturm.counts_about_zero), dense route."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg as sla
import scipy.sparse as sp

from cmsgen.analysis import sturm
from cmsgen.errors import SolverError


def _pencil(seed: int, low: tuple[float, ...]) -> tuple[np.ndarray, np.ndarray]:
    """K = Q diag(low, 1e8 … 1e10) Qᵀ (40, 40), M diagonal over 1e-5 … 1: the eigenvalues
    near zero of a dense eigh(K, M) carry an error up to ε ‖K‖ ‖M⁻¹‖ ≈ 0.2 rad²/s²."""
    rng = np.random.default_rng(seed)
    q, _ = np.linalg.qr(rng.standard_normal((40, 40)))
    d = np.r_[low, 10 ** rng.uniform(8, 10, 40 - len(low))]
    k = (q * d) @ q.T
    return 0.5 * (k + k.T), np.diag(10 ** rng.uniform(-5, 0, 40))


@pytest.mark.parametrize(("seed", "low", "expected"), [
    (0, (0.0,) * 6, (0, 6)),             # raw eigh: -2.6e-3 and -3.5e-4 (δ = 1e-3)
    (4, (0.0,) * 6, (0, 6)),             # raw eigh: -2.4e-3
    (0, (-5.0,) + (0.0,) * 5, (1, 5)),   # a true negative eigenvalue is still one
    (4, (-5.0, -3.0) + (0.0,) * 4, (2, 4)),
], ids=["null-6-a", "null-6-b", "one-negative", "two-negative"])
def test_dense_counts_use_rayleigh_quotients(monkeypatch: pytest.MonkeyPatch, seed: int,
                                             low: tuple, expected: tuple) -> None:
    """Where no LDLᵀ of K ± δM is reliable the counts come from a dense eigh: its null
    eigenvalues (error ε ‖K‖ ‖M⁻¹‖) came out below −δ, and `cmsgen check` refused a
    Craig–Bampton component read from OP4 with a rotated CD frame ("K not positive
    semi-definite: 1 eigenvalue(s) of (K, M) below -8.5e-05", the null mode at −1.1e-4)
    that fe-eig and eig accepted. The Rayleigh quotients of their vectors decide."""
    k, m = _pencil(seed, low)
    raw = sla.eigh(k, m, eigvals_only=True)
    if expected[0] == 0:
        assert raw.min() < -1e-3             # the fault the raw eigenvalues make
    def singular(*args, **kwargs):
        raise SolverError("K - sigma M is numerically singular")

    monkeypatch.setattr(sturm, "sturm_count", singular)
    neg, zero, how = sturm.counts_about_zero(sp.csc_matrix(k), sp.csc_matrix(m), 1e-3)
    assert (neg, zero) == expected and how.startswith("dense eigenvalues")


@pytest.mark.parametrize(("seed", "neg"), [
    (3, -0.002),     # generalised eigenvalue -0.057 (40-digit reference); counted 2
    (19, -0.002),    # -0.017; counted 5 negative, 1 zero
    (0, -0.01),      # -0.22; counted 2
    (1, -0.05),      # -3.2; counted 2
], ids=["neg-0.057", "neg-0.017", "neg-0.22", "neg-3.2"])
def test_a_negative_among_null_modes_is_counted_once(monkeypatch: pytest.MonkeyPatch,
                                                      seed: int, neg: float) -> None:
    """One true negative eigenvalue (well below −δ, as a 40-digit solve of the pencil gives)
    beside five null modes, all within the dense eigh's error of 0: its vectors mix the
    cluster, and the Rayleigh quotient of each was an average — 2 to 5 below −δ. The Ritz
    values of the cluster count it once."""
    k, m = _pencil(seed, (neg,) + (0.0,) * 5)

    def singular(*args, **kwargs):
        raise SolverError("K - sigma M is numerically singular")

    monkeypatch.setattr(sturm, "sturm_count", singular)
    assert sturm.counts_about_zero(sp.csc_matrix(k), sp.csc_matrix(m), 1e-3)[:2] == (1, 5)
