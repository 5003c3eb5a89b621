"""Body mass functions: the explicit η-gradient equals reverse-mode AD of the body energy."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from cmsgen.export.dynamics.body_mass import (
    body_gradient_kernel,
    body_mass_function,
    body_mass_gradient,
)
from cmsgen.symbolic import build_model
from export.bodies import random_body


def _invariants(n_nodes: int, m: int, seed: int):
    """Invariants of a free random body with m modes."""
    body = random_body("b", None, n_nodes, m, np.random.default_rng(seed))
    return build_model([body]).invariants[0]


CASES = {"1 mode": (3, 1), "4 modes": (4, 4), "9 modes": (6, 9)}


@pytest.mark.parametrize("seed", [0, 1], ids=["s0", "s1"])
@pytest.mark.parametrize("case", sorted(CASES), ids=sorted(CASES))
def test_gradient_equals_reverse_mode(case, seed):
    """g = ∂/∂η [½ ξᵀ 𝕄_rr(η) ξ + ξᵀ 𝕄_rf(η) η̇] at fixed ξ, η̇ (oracle: CasADi AD)."""
    inv = _invariants(*CASES[case], seed)
    m = inv.n_modes
    eta, xi, etad = ca.MX.sym("e", m), ca.MX.sym("x", 6), ca.MX.sym("d", m)
    mrr, mrf = body_mass_function(inv, "b")(eta)
    t = 0.5 * ca.dot(xi, ca.mtimes(mrr, xi)) + ca.dot(xi, ca.mtimes(mrf, etad))
    ad = ca.Function("ad", [eta, xi, etad], [ca.gradient(t, eta)])
    rng = np.random.default_rng(10 + seed)
    args = (rng.normal(size=m), rng.normal(size=6), rng.normal(size=m))
    want = np.array(ad(*args)).ravel()
    got = np.array(body_mass_gradient(inv, "b")(*args)).ravel()
    assert np.abs(want).max() > 1e-3                  # the η-dependence is really there
    np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12 * np.abs(want).max())


@pytest.mark.parametrize("case", sorted(CASES), ids=sorted(CASES))
def test_gradient_kernel_equals_gradient(case):
    """The gradient C kernel equals the MX gradient (itself checked against AD above): the
    same sums of ≤ 18 + 3m + m(m+1)/2 products in another order, 100 eps of the largest."""
    inv = _invariants(*CASES[case], 3)
    m = inv.n_modes
    rng = np.random.default_rng(20)
    args = (rng.normal(size=m), rng.normal(size=6), rng.normal(size=m))
    want = np.array(body_mass_gradient(inv, "b")(*args)).ravel()
    got = np.array(body_gradient_kernel(inv, "b")(*args)).ravel()
    assert np.abs(got - want).max() <= 100 * np.finfo(float).eps * np.abs(want).max()


def test_body_without_modes_has_empty_gradient():
    inv = _invariants(2, 0, 0)
    g = body_mass_gradient(inv, "b")(np.zeros(0), np.ones(6), np.zeros(0))
    assert g.shape == (0, 1)
