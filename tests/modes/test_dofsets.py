"""Joint frames of a node shared by joints in different frames
(:func:`cmsgen.modes.dofsets.joint_frames`): the frame follows from the span of the locked
axes alone — not from the joints' own frames nor from the SVD's round-off — so that turning a
joint about its free axis leaves the component's mode set as it was."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cmsgen.modes.dofsets import joint_frames
from cmsgen.modes.interface import Interface
from profiles import examples


def _turn(axis: np.ndarray, deg: float) -> np.ndarray:
    """Rotation (3, 3) by ``deg`` about the unit ``axis`` (Rodrigues)."""
    a = axis / np.linalg.norm(axis)
    x = np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])
    t = np.radians(deg)
    return np.eye(3) + np.sin(t) * x + (1.0 - np.cos(t)) * (x @ x)


def _frame_about(n: np.ndarray, deg: float, column: int) -> np.ndarray:
    """A right-handed frame whose ``column`` is the unit n, turned by ``deg`` about n."""
    n = n / np.linalg.norm(n)
    q, _ = np.linalg.qr(np.column_stack([n, np.eye(3)[np.argmin(np.abs(n))], np.ones(3)]))
    q[:, 0] = n
    if np.linalg.det(q) < 0:
        q[:, 2] *= -1.0
    f = _turn(n, deg) @ q
    return np.roll(f, column, axis=1)          # n to ``column``, still right-handed


AXES = st.tuples(*[st.floats(-1.0, 1.0) for _ in range(3)]).map(np.array).filter(
    lambda v: np.linalg.norm(v) > 0.1)


@settings(max_examples=examples(40))
@given(n=AXES, a=st.floats(-180.0, 180.0), b=st.floats(-180.0, 180.0))
@pytest.mark.parametrize(("locked", "column", "k"),
                         [((True, True, False), 2, 2), ((True, False, False), 0, 1)],
                         ids=["two-revolutes-free-n", "two-locking-n-only"])
def test_the_frame_of_a_shared_node_depends_on_the_locked_span_only(n, a, b, locked, column,
                                                                    k):
    """Property: two joints whose frames are turned by a and b about the same axis n (free
    for revolutes, the one locked axis otherwise) give the frame of a = b = 0 (oracle): its
    first k columns span the locked axes, and it is right-handed and orthonormal."""
    def frame(deg_a: float, deg_b: float) -> tuple[np.ndarray, np.ndarray]:
        joints = [Interface(7, _frame_about(n, deg_a, column), locked, inboard=True),
                  Interface(7, _frame_about(n, deg_b + 30.0, column), locked, inboard=False)]
        return joint_frames(joints)[7]

    f, mask = frame(a, b)
    f0, mask0 = frame(0.0, 0.0)
    assert mask.tolist() == mask0.tolist() == [i < k for i in range(3)]
    np.testing.assert_allclose(f, f0, atol=1e-12)
    np.testing.assert_allclose(f.T @ f, np.eye(3), atol=1e-12)
    assert np.linalg.det(f) == pytest.approx(1.0, abs=1e-12)
    unit = n / np.linalg.norm(n)
    along = f[:, 0] if k == 1 else f[:, 2]        # the one-dimensional part is ±n
    assert abs(along @ unit) == pytest.approx(1.0, abs=1e-12)


def test_all_rotations_locked_by_two_joints_is_the_component_frame():
    """A revolute and a clamp in other frames lock all three rotations: the frame is I."""
    joints = [Interface(3, _turn(np.array([1.0, 2.0, 3.0]), 40.0), (True, True, False), True),
              Interface(3, _turn(np.array([0.0, 1.0, 0.0]), -70.0), (True, True, True), False)]
    f, mask = joint_frames(joints)[3]
    np.testing.assert_array_equal(f, np.eye(3))
    assert mask.tolist() == [True, True, True]
