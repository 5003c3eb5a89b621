"""The modal response (``frf --modal K``): a count of modes that ends inside a repeated root
is refused (the rigid-body modes one root), and with rigid-body modes and structural damping
the modal response is the direct one down to very low frequency."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from cmsgen.api.frf import frf
from cmsgen.errors import InputError

#: A tube (equal bending stiffness in y and z: every bending root a pair), every normal mode
#: of its component kept; SET and BOUNDARY filled in.
TUBE = """\
name = "tube"
root = "b"
[material.al]
E = 7.0e10
rho = 2700.0
nu = 0.3
[section.tube]
type = "circular_tube"
outer_diameter = 0.1
thickness = 0.005
[component.b]
fe = {{ generator = "beam", length = 2.0, elements = 10, material = "al", section = "tube", \
theory = "euler-bernoulli" }}
modes = {{ set = "{set}", normal = "all" }}
damping = {{ structural = 0.03 }}
{boundary}
"""
CLAMPED = TUBE.format(set="fixed", boundary="[boundary]\nclamped = [1]")
FREE = TUBE.format(set="free", boundary="")   # 6 rigid-body modes, 66 in all


@pytest.fixture
def tube(tmp_path):
    def write(text: str):
        p = tmp_path / "tube.toml"
        p.write_text(text)
        return p
    return write


@pytest.mark.parametrize(("text", "modal", "expect"), [
    pytest.param(CLAMPED, 1, r"modal: 1 modes end inside a repeated root \(modes 1 to 2, "
                 r"23\.96 Hz.*keep 2 modes", id="clamped-first-bending-pair"),
    pytest.param(FREE, 2, r"modal: 2 modes end inside the 6 rigid-body modes.*keep 6 modes",
                 id="free-rigid-modes"),
    pytest.param(FREE, 7, r"modal: 7 modes end inside a repeated root \(modes 7 to 8.*keep 6 "
                 r"or 8 modes", id="free-first-bending-pair"),
])
def test_a_count_inside_a_repeated_root_is_refused(tube, text, modal, expect):
    """The clamped tube's --modal 1 gave |x| 2.5e-6 for a z force (the y mode of the pair,
    the one-mode oracle 2.19e-5); the free tube's --modal 2 gave −0.0598 at 0.1 Hz, 4 gave
    −1.063, 6 and direct −1.2574."""
    with pytest.raises(InputError, match=expect):
        frf(tube(text), ["b:11:uz"], ["b:11:uz"], 0.5, 400.0, 2, modal=modal)


@pytest.mark.parametrize(("text", "modal"), [
    pytest.param(CLAMPED, 2, id="clamped-pair-whole"),
    pytest.param(FREE, 6, id="free-rigid-whole"),
    pytest.param(FREE, 8, id="free-pair-whole"),
])
def test_a_count_of_whole_roots_is_accepted(tube, text, modal):
    rep = frf(tube(text), ["b:11:uz"], ["b:11:uz"], 0.5, 1.0, 2, modal=modal)
    assert np.all(np.isfinite(rep.values))


@pytest.mark.parametrize("f_hz", [1e-6, 1e-5, 1e-4, 1.0],
                         ids=["1e-6Hz", "1e-5Hz", "1e-4Hz", "1Hz"])
def test_modal_with_rigid_modes_and_structural_damping_equals_direct(tube, f_hz):
    """Every mode of the free tube, g = 0.03: the modal response is the direct one to
    round-off, and no solve is ill-conditioned (it was 97 % off at 1e-6 Hz, 7 % at 1e-5,
    7e-4 at 1e-4: Φᵀ D Φ's round-off coupled the rigid and flexible modes, solved whole,
    with scipy's "ill-conditioned matrix" warning)."""
    p = tube(FREE)
    args = (["b:11:uz:2:30", "b:6:ry:-3:-45"], ["b:11:uz", "b:3:ry"], f_hz, 2 * f_hz, 2)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        direct = frf(p, *args).values
        modal = frf(p, *args, modal=66).values
    np.testing.assert_allclose(modal, direct, rtol=1e-9)
