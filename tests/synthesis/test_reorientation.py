"""Which mode sets a new attachment changes (:mod:`cmsgen.synthesis.reorientation`) when it
also moves the joint to another parent node."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from cmsgen.synthesis.reduced import synthesise
from cmsgen.synthesis.reorientation import dependent_mode_sets, resynthesise
from cmsgen.synthesis.solve import reduced_eigen

from structures import arm_on_beam


@pytest.mark.parametrize(("base", "expected"), [("constraint", ["base"]), ("loaded", ["base"]),
                                                ("free", [])],
                         ids=["constraint-parent", "loaded-parent", "free-parent"])
def test_a_moved_joint_recomputes_the_parents_set(base, expected) -> None:
    """The arm moved from the base's node 5 to node 4 (and turned): a set that holds or loads
    the joint is recomputed, a free one is not; either way the model is a fresh synthesis's."""
    s = arm_on_beam(base)
    a = s.attachment("a1")
    moved = dataclasses.replace(a, parent_node=4, orientation=a.orientation.then("z", 40))
    rm = synthesise(s)
    assert list(dependent_mode_sets(rm, moved)) == expected
    f = reduced_eigen(resynthesise(rm, moved)).frequencies_hz
    g = reduced_eigen(synthesise(s.replace_attachment(moved))).frequencies_hz
    np.testing.assert_allclose(f, g, rtol=1e-10, atol=1e-10 * g.max())
