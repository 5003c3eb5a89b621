"""``cmsgen sweep``: at every angle the frequencies of a fresh ``eig`` of the turned structure,
the mode sets that depend on the turned attachment's orientation recomputed, and only those."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from cmsgen import api
from cmsgen.model.structure import Structure

from structures import arm_on_beam

ANGLES = (35.0, 90.0)
#: Round-off of two syntheses whose reused mode sets span the same space in another basis
#: (the parent's constraint modes in a turned joint frame), and of the appended masses read
#: off the invariants instead of the FE mass: at most 7e-12 measured.
RTOL = 1e-10


def _turned(s: Structure, name: str, axis: str, deg: float) -> Structure:
    a = s.attachment(name)
    return s.replace_attachment(dataclasses.replace(a, orientation=a.orientation.then(axis,
                                                                                      deg)))


CASES = {
    # the parent's loaded set: the arm's appended inertia turns with it
    "loaded-parent": (dict(base="loaded"), "z", ("base",)),
    "loaded-parent-free-axis": (dict(base="loaded", free_axes=("x",)), "z", ("base",)),
    # the locked rotations (y, z) of a revolute joint about the arm's x turn with it
    "constraint-parent-free-axis": (dict(base="constraint", free_axes=("x",)), "z", ("base",)),
    "fixed-parent-free-axis": (dict(base="fixed", free_axes=("x",)), "z", ("base",)),
    "redundant-parent-free-axis": (dict(base="redundant", free_axes=("x",)), "z", ("base",)),
    # nothing depends: a clamped joint holds every rotation whatever its frame, and a turn
    # about the free axis itself leaves the locked span (y, z) where it was
    "constraint-parent-clamped": (dict(base="constraint"), "z", ()),
    "constraint-parent-turned-about-free-axis": (dict(base="constraint", free_axes=("x",)),
                                                 "x", ()),
    "free-parent-free-axis": (dict(base="free", free_axes=("x",)), "z", ()),
    # two levels up: the root's loaded set sees the arm through m1; m1's constraint set
    # (clamped joint) does not depend on it
    "loaded-grandparent": (dict(base="loaded", mid="constraint"), "z", ("base",)),
    "loaded-grandparent-and-parent": (dict(base="loaded", mid="loaded"), "z", ("base", "m1")),
}


@pytest.mark.parametrize(("kw", "axis", "recomputed"), list(CASES.values()), ids=list(CASES))
def test_sweep_equals_eig_of_the_turned_structure(kw, axis, recomputed) -> None:
    """At 35° and 90° the sweep's frequencies are those of ``eig`` on the structure
    turned so (RTOL), and exactly the instances whose mode set depends on the orientation
    were recomputed (the nominal sets gave +53 % on the first flexible mode of the loaded
    parent at 90°, 1.118 Hz for 0.730 Hz)."""
    s = arm_on_beam(**kw)
    rep = api.sweep(s, "a1", axis, ANGLES, 8)
    for row, deg in zip(rep.cms_hz, ANGLES, strict=True):
        ref = api.eig(_turned(s, "a1", axis, deg), 8).cms_hz
        np.testing.assert_allclose(row, ref, rtol=RTOL, atol=RTOL * max(ref),
                                   err_msg=f"{deg} deg")
    assert rep.recomputed == recomputed
    if recomputed:      # the turn changed the recomputed mode sets' frequencies
        nominal = api.eig(s, 8).cms_hz
        assert np.max(np.abs(rep.cms_hz[-1] - nominal) / max(nominal)) > 1e-3

