"""MAC matrix and pairing."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from cmsgen.analysis.mac import mac, pair_by_mac


@settings(max_examples=30, deadline=None)
@given(st.integers(min_value=0, max_value=10 ** 6), st.floats(min_value=0.1, max_value=1e3))
def test_mac_invariants(seed, scale):
    rng = np.random.default_rng(seed)
    a = rng.normal(size=(8, 3))
    b = rng.normal(size=(8, 4))
    m = mac(a, b)
    assert m.shape == (3, 4) and np.all(m >= 0) and np.all(m <= 1 + 1e-12)
    np.testing.assert_allclose(mac(a, -scale * b), m, rtol=1e-12)      # scale invariant
    np.testing.assert_allclose(np.diag(mac(a, a)), 1.0, rtol=1e-12)
    # closed form for one pair
    x, y = a[:, 0], b[:, 1]
    assert abs(m[0, 1] - (x @ y) ** 2 / ((x @ x) * (y @ y))) < 1e-12


def test_mass_weighted_orthogonal_modes_have_unit_diagonal():
    w = np.diag([1.0, 2.0, 3.0])
    v = np.diag(1 / np.sqrt([1.0, 2.0, 3.0]))
    np.testing.assert_allclose(mac(v, v, w), np.eye(3), atol=1e-15)


@settings(max_examples=20, deadline=None)
@given(st.permutations(list(range(5))))
def test_pairing_recovers_a_permutation_inside_a_cluster(perm):
    rng = np.random.default_rng(0)
    q, _ = np.linalg.qr(rng.normal(size=(10, 5)))
    noisy = q[:, perm] + 1e-3 * rng.normal(size=(10, 5))
    idx, val = pair_by_mac(mac(q, noisy))
    np.testing.assert_array_equal(idx, np.argsort(perm))
    assert np.all(val > 0.99)


def test_extra_rows_are_unpaired():
    idx, val = pair_by_mac(np.array([[0.9], [0.2]]))
    assert idx.tolist() == [0, -1] and val.tolist() == [0.9, 0.0]
