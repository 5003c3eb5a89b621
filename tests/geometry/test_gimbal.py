"""The axes of a joint's x → y → z gimbal (:func:`cmsgen.geometry.rotations.gimbal_axes`)
against the derivative of its direction-cosine matrix."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from cmsgen.geometry.rotations import dcm, gimbal_axes
from profiles import examples

ANGLES = st.tuples(*[st.floats(-179.0, 179.0) for _ in range(3)]).map(np.array)


@settings(max_examples=examples(40))
@given(angles=ANGLES)
def test_columns_are_the_angular_velocity_of_each_angle(angles):
    """Column k = vee(Cᵀ ∂C/∂α_k), the child-frame angular velocity of a unit α̇_k
    (central differences, h = 1e-6 rad: truncation ~h² ‖C'''‖)."""
    h, g = 1e-6, gimbal_axes(angles)
    for k in range(3):
        step = np.zeros(3)
        step[k] = np.rad2deg(h)
        w = dcm("xyz", angles).T @ (dcm("xyz", angles + step) - dcm("xyz", angles - step))
        w /= 2 * h
        np.testing.assert_allclose([w[2, 1], w[0, 2], w[1, 0]], g[:, k], atol=1e-8)
    np.testing.assert_allclose(np.linalg.norm(g, axis=0), 1.0, atol=1e-14)


def test_at_rest_the_axes_are_the_child_axes_and_the_inner_one_stays():
    np.testing.assert_array_equal(gimbal_axes([0.0, 0.0, 0.0]), np.eye(3))
    g = gimbal_axes([25.0, -40.0, 0.0])
    np.testing.assert_allclose(g[:, 1:], np.eye(3)[:, 1:], atol=1e-15)   # z locked: y inner
    assert abs(g[2, 0]) > 0.6                      # x (outer) moved off the child's x
