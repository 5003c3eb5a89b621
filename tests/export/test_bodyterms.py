"""Body mass functions: the explicit η-gradient equals reverse-mode AD of the body energy."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest
import scipy.sparse as sp

from cmsgen.export.bodyterms import body_mass_function, body_mass_gradient
from cmsgen.symbolic import BodyData, build_model


def _invariants(n_nodes: int, m: int, seed: int):
    """Invariants of a free body with a consistent-like mass matrix and m random modes."""
    rng = np.random.default_rng(seed)
    coords = np.c_[np.linspace(0, 2.0, n_nodes), 0.2 * rng.normal(size=(n_nodes, 2))]
    n = 6 * n_nodes
    d = 1.0 + rng.random(n)
    mass = sp.diags([d, 0.1 * d[6:], 0.1 * d[6:]], [0, 6, -6], format="csr")
    stiff = sp.diags([1e3 * d, -300 * d[6:], -300 * d[6:]], [0, 6, -6], format="csr")
    phi = np.linalg.qr(rng.normal(size=(n, m)))[0]
    body = BodyData("b", None, np.zeros(3), None, np.eye(3), ("free",) * 3, mass, stiff,
                    coords, phi)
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


def test_body_without_modes_has_empty_gradient():
    inv = _invariants(2, 0, 0)
    g = body_mass_gradient(inv, "b")(np.zeros(0), np.ones(6), np.zeros(0))
    assert g.shape == (0, 1)
