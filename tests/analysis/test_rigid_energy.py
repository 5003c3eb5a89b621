"""Rigid-body motions told apart on their energies (analysis.rigid_energy), not on the
relative residual ‖K r‖ / (‖K‖₁ ‖r‖), which admits energies of O(1) rad²/s² when ‖K‖₁ ≈ 1e8."""

from __future__ import annotations

import numpy as np
import pytest

from cmsgen.analysis.frf import RIGID_NULL, frf_direct, null_residual
from cmsgen.analysis.rigid_energy import NullPrecision, rigid_part
from cmsgen.errors import ModelError

STIFF = 1e9                                   # ‖K‖₁: the relative residual is tiny


def _bound(value: float) -> NullPrecision:
    return NullPrecision(lambda v: np.full(v.shape[1], value))


def test_a_rounded_motion_below_the_residual_test_is_made_null():
    """A free pair on a spring of 1e8 rounded by 1: residual 5e-9 < RIGID_NULL, energy 1
    rad²/s² — far above round-off, within the data's bound 2: rigid and rounded (the global
    FE of the 7-digit frame: exact_null called it null already and left the energy)."""
    a, delta = STIFF / 10, 1.0
    k = np.array([[a, -a + delta], [-a + delta, a]])
    r = np.ones((2, 1))
    assert null_residual(k, r) < RIGID_NULL
    part = rigid_part(k, None, np.eye(2), r, _bound(2.0))
    assert part.rounded and part.basis.shape == (2, 1)


def test_an_exact_motion_is_split_as_it_is():
    k = np.array([[1.0, -1.0], [-1.0, 1.0]]) * STIFF
    part = rigid_part(k, 0.02 * k, np.eye(2), np.ones((2, 1)), NullPrecision(
        lambda v: np.full(v.shape[1], 2.0), 0.02))
    assert not part.rounded and part.basis.tolist() == [[1.0], [1.0]]


def test_a_resolved_soft_spring_is_not_split_off():
    """Two motions given as rigid, one held by a spring of 0.5 rad²/s² the data resolve
    (bound 0.1), residual 5e-10 < RIGID_NULL: only the other one is split off, and the
    response is the dense solve's (it was −1/ω² on the held one: −2.53 for 9.50 at
    0.1 Hz)."""
    k = np.diag([0.0, 0.5, STIFF])
    rigid = np.eye(3)[:, :2]
    assert null_residual(k, rigid) < RIGID_NULL
    part = rigid_part(k, None, np.eye(3), rigid, _bound(0.1))
    assert part.basis.shape == (3, 1) and abs(abs(part.basis[0, 0]) - 1.0) < 1e-15
    freq = np.array([0.1, 0.3])
    w2 = (2 * np.pi * freq) ** 2
    got = frf_direct(k, np.eye(3), np.ones(3), np.eye(3), freq, rigid=rigid,
                     precision=_bound(0.1))
    want = 1.0 / (np.diag(k)[:, None] - w2[None, :])
    assert np.allclose(got, want, rtol=1e-12, atol=0.0)


def test_a_negative_energy_beyond_the_bound_is_refused():
    k = np.diag([-1.0, STIFF])
    with pytest.raises(ModelError, match="not positive semi-definite"):
        rigid_part(k, None, np.eye(2), np.eye(2)[:, :1], _bound(0.1))
