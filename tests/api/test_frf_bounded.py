"""Frequencies where the response is unbounded: 0 Hz of a model with rigid-body modes (an
error), an undamped natural frequency (a warning); and the modal response's rigid-body modes
taken at λ = 0 exactly."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from cli.test_bad_input import BASE
from cmsgen.analysis.frf import frf_direct
from cmsgen.analysis.modal_frf import frf_modal
from cmsgen.api.frf import frf
from cmsgen.errors import InputError, NumericalWarning
from cmsgen.synthesis.reduced import synthesise


@pytest.fixture
def hinged(tmp_path):
    """The base file: a clamped hub, an arm on a free z axis (1 rigid-body mode), undamped."""
    p = tmp_path / "s.toml"
    p.write_text(BASE)
    return p


def test_zero_hz_with_a_rigid_body_mode_is_refused(hinged):
    with pytest.raises(InputError, match=r"fmin: 0 Hz: the model has 1 rigid-body mode"):
        frf(hinged, ["arm1:3:uz"], ["arm1:3:uz"], 0.0, 1.0, 3)


def test_a_sweep_through_an_undamped_natural_frequency_warns(hinged):
    from cmsgen.api.eig import eig

    f1 = float(eig(hinged, 2).cms_hz[1])
    with pytest.warns(NumericalWarning, match="at an undamped natural frequency"):
        frf(hinged, ["arm1:3:uz"], ["arm1:3:uz"], f1, 2 * f1, 3)
    with warnings.catch_warnings(record=True) as got:   # off the resonance: no such warning
        warnings.simplefilter("always")
        frf(hinged, ["arm1:3:uz"], ["arm1:3:uz"], 1.01 * f1, 2 * f1, 3)
    assert not [w for w in got if "natural frequency" in str(w.message)]


def test_modal_rigid_body_modes_are_exact_zeros():
    """A free-free 2-DOF chain whose K carries a round-off rigid eigenvalue (1e-9): at
    ω² = 1e-6 the modal response with every mode equals the direct one of the exact K, not
    the 0.1 % off that 1e-9 / 1e-6 would give."""
    k = np.array([[1.0, -1.0], [-1.0, 1.0]])
    noisy = k + 1e-9 * np.eye(2) / 2.0                   # rigid eigenvalue 1e-9: round-off
    m = np.eye(2)
    f = np.array([1e-3 / (2 * np.pi)])
    exact = frf_direct(k + 0j, m, np.array([1.0, 0.0]), np.eye(2), f)
    modal = frf_modal(noisy, m, np.array([1.0, 0.0]), np.eye(2), f, 2)
    np.testing.assert_allclose(modal, exact, rtol=1e-6)


FREE_HUB = """\
name = "s2"
root = "hub"
[material.al]
E = 7.2e10
rho = 2700.0
nu = 0.3
[section.tube]
type = "circular_tube"
outer_diameter = 0.1
thickness = 0.002
[component.hub]
fe = { generator = "beam", length = 4.0, elements = 4, material = "al", section = "tube" }
modes = { set = "free", normal = 7 }
[component.arm]
fe = { generator = "beam", length = 3.0, elements = 6, material = "al", section = "tube" }
modes = { set = "fixed", normal = 6 }
[[attach]]
name = "arm"
component = "arm"
parent = "hub"
parent_node = 5
node = 1
orientation = { sequence = "zyx", angles = [90, 0, 0] }
free_axes = ["z"]
[[payload]]
instance = "hub"
node = 1
mass = 10.0
inertia = [1.0, 1.0, 1.0]
"""


def test_a_sweep_through_an_undamped_fe_natural_frequency_warns(hinged):
    """compare_fe at a natural frequency of the global FE model (not of the low-order one):
    its FE value was round-off, without a word (the warning covered the CMS model only)."""
    from cmsgen.api.fe import fe_eig

    hz = fe_eig(hinged, 3).result.frequencies_hz
    f_fe = float(hz[hz > 0][0])
    args = (["arm1:3:uz"], ["arm1:3:uz"], f_fe, f_fe, 1)
    with pytest.warns(NumericalWarning, match=r"at an undamped natural frequency of the "
                      r"global FE model \(" + f"{f_fe:.9g}"[:8]) as got:
        frf(hinged, *args, compare_fe=True)
    assert not any("low-order" in str(w.message) or "mode(s)" in str(w.message) for w in got)
    with warnings.catch_warnings(record=True) as off:       # off it (and without FE): none
        warnings.simplefilter("always")
        frf(hinged, ["arm1:3:uz"], ["arm1:3:uz"], 1.01 * f_fe, 1.01 * f_fe, 1, compare_fe=True)
        frf(hinged, *args)
    assert not [w for w in off if "undamped natural frequency" in str(w.message)]


@pytest.mark.parametrize("f_hz", [1e-6, 1e-5, 1e-4, 1.0], ids=["1e-6Hz", "1e-5Hz", "1e-4Hz",
                                                               "1Hz"])
def test_direct_response_of_a_free_structure_at_low_frequency(tmp_path, f_hz):
    """A free hub with an arm on a free joint (7 rigid-body modes): the direct response, CMS
    and global FE, equals the modal sum with exact rigid modes (every mode, λ_r = 0) — it
    was 0.15 % off at 1e-4 Hz, 14 % at 1e-5 Hz and of the wrong sign at 1e-6 Hz."""
    import scipy.linalg as sla

    from cmsgen.assembly.global_fe import assemble_global
    from cmsgen.model.loader import load_structure, parse_dof_address

    p = tmp_path / "s2.toml"
    p.write_text(FREE_HUB)
    fr = [f_hz, 1.001 * f_hz]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", NumericalWarning)
        rep = frf(p, ["arm:7:uz"], ["hub:1:uz"], *fr, 2, compare_fe=True)
        n = rep.dof["cms"]
        modal = frf(p, ["arm:7:uz"], ["hub:1:uz"], *fr, 2, modal=n).values
    np.testing.assert_allclose(rep.values, modal, rtol=1e-11)
    g = assemble_global(load_structure(p))
    b, c = (g.selector(parse_dof_address(a, "x")).toarray()[0] for a in ("arm:7:uz",
                                                                         "hub:1:uz"))
    lam, phi = sla.eigh(g.stiffness.toarray(), g.mass.toarray())
    lam[:7] = 0.0
    w = 2 * np.pi * np.array(fr)
    fe_oracle = (c @ phi) @ ((phi.T @ b)[:, None] / (lam[:, None] - w[None, :] ** 2))
    np.testing.assert_allclose(rep.fe_values[0], fe_oracle, rtol=1e-9)


BAR = """\
name = "bar"
root = "bar"
[material.al]
E = 7.0e10
rho = 2700.0
nu = 0.3
[section.rod]
type = "general"
A = 1e-4
Iy = 1e-8
Iz = 1e-8
J = 2e-8
[component.bar]
fe = { generator = "beam", length = 2.0, elements = 4, material = "al", section = "rod" }
modes = { set = "fixed", normal = "all" }
DAMPING
[boundary]
clamped = [1]
"""


@pytest.mark.parametrize(("damping", "warns"), [
    pytest.param('damping = { dampers = [{ node_a = 5, dof = "ux", c = 10.0 }] }', True,
                 id="axial-damper-leaves-bending-undamped"),
    pytest.param('damping = { dampers = [{ node_a = 5, dof = "uz", c = 10.0 }] }', True,
                 id="damper-on-one-of-the-repeated-pair"),
    pytest.param('damping = { dampers = [{ node_a = 5, dof = "uz", c = 10.0 }, '
                 '{ node_a = 5, dof = "uy", c = 10.0 }] }', False, id="dampers-on-both"),
    pytest.param("damping = { structural = 0.02 }", False, id="structural"),
    pytest.param("", True, id="undamped"),
])
def test_undamped_mode_warns_whatever_other_damping(tmp_path, damping, warns):
    """At the first bending frequency (a repeated root, uy and uz): a damper that acts only
    axially leaves it undamped (the response 8.4e7 m/N was round-off, with no warning), and
    so does one in z alone (the y bending mode of the pair has none)."""
    from cmsgen.model.loader import load_structure
    from cmsgen.synthesis.solve import reduced_eigen

    p = tmp_path / "bar.toml"
    p.write_text(BAR.replace("DAMPING", damping))
    f1 = float(reduced_eigen(synthesise(load_structure(p))).frequencies_hz[0])
    with warnings.catch_warnings(record=True) as got:
        warnings.simplefilter("always")
        frf(p, ["bar:5:uz"], ["bar:5:uz"], f1, 2 * f1, 2)
    hit = [w for w in got if "at an undamped natural frequency" in str(w.message)]
    assert bool(hit) is warns
    if warns:
        assert "mode(s) 1, 2," in str(hit[0].message)
