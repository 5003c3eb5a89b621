"""The modal basis: rigid-body columns against the geometry of the global FE model."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg as sla

from cmsgen.assembly.global_fe import assemble_global
from cmsgen.errors import ModelError
from cmsgen.export.statespace.modal_basis import STRAIN_FREE, modal_basis
from cmsgen.fe.rigid import mass_properties, rigid_body_modes
from cmsgen.model.loader import load_structure
from cmsgen.synthesis.dofmap import physical_shapes
from cmsgen.synthesis.reduced import synthesise

from structures import MODELS

PANELS = MODELS / "platform_with_panels.toml"
EPS = np.finfo(float).eps


@pytest.fixture(scope="module")
def panels():
    model = synthesise(load_structure(PANELS))
    return model, modal_basis(model), assemble_global(model.structure)


@pytest.fixture(scope="module")
def hinged(tmp_path_factory):
    """panel_left on a free hinge about its own z axis: one mechanism mode."""
    nominal = 'orientation = { sequence = "zyx", angles = [-90, 0, 0] }'
    p = tmp_path_factory.mktemp("mb") / "hinged.toml"
    p.write_text(PANELS.read_text().replace(nominal, nominal + '\nfree_axes = ["z"]', 1))
    model = synthesise(load_structure(p))
    return model, modal_basis(model)


def _own_frame_rigid(gfe, inst, centre):
    """Rigid-body modes about ``centre`` (root frame) of instance ``inst`` in its own DOFs."""
    pl, fe = gfe.placements[inst], gfe.instance_models[inst]
    phi = rigid_body_modes(pl.to_root(fe.coords), centre).reshape(-1, 3, 6)
    return np.einsum("ji,njk->nik", pl.rotation, phi).reshape(-1, 6)   # Rᵀ per 3-block


def _global_mass_properties(gfe):
    mrr = sum(_own_frame_rigid(gfe, i, np.zeros(3)).T
              @ (gfe.instance_models[i].mass @ _own_frame_rigid(gfe, i, np.zeros(3)))
              for i in gfe.structure.instances)
    return mass_properties(mrr)


def test_rigid_columns_are_translations_and_rotations_about_the_centre_of_mass(panels):
    """Every node of every instance moves as u = t + θ × (x − c), c the centre of mass of
    the global FE model (an oracle independent of model D)."""
    model, mb, gfe = panels
    _, centre, _ = _global_mass_properties(gfe)
    assert mb.rigid_names == ("rigid:tx", "rigid:ty", "rigid:tz", "rigid:rx", "rigid:ry",
                              "rigid:rz")
    for inst in model.structure.instances:
        got = physical_shapes(model, inst, mb.rigid)
        ref = _own_frame_rigid(gfe, inst, centre)
        # lever arms up to ~20 m: c and the coordinates carry ~1e-15 relative round-off
        assert np.abs(got - ref).max() <= 1e-12 * np.abs(ref).max(), inst


def test_rigid_mass_is_that_of_the_global_fe_model(panels):
    _, mb, gfe = panels
    m, _, inertia = _global_mass_properties(gfe)
    ref = sla.block_diag(m * np.eye(3), inertia)
    # sums of ~1e4 element contributions: round-off ~1e-13 relative
    assert np.abs(mb.rigid_mass - ref).max() <= 1e-11 * np.abs(ref).max()
    assert np.all(mb.rigid_mass[:3, 3:] == 0) and np.all(mb.rigid_mass[3:, :3] == 0)
    assert mb.rigid_blocks == (3, 3)


def test_rigid_basis_is_strain_free_and_flexible_modes_orthonormal(panels):
    model, mb, _ = panels
    k, m = model.stiffness, model.mass
    strain = np.linalg.norm(k @ mb.rigid, axis=0) / (np.linalg.norm(k, 2)
                                                      * np.linalg.norm(mb.rigid, axis=0))
    assert strain.max() <= STRAIN_FREE
    phi = mb.flexible
    # Φᵀ M Φ is evaluated with the error ε |Φ|ᵀ|M||Φ| (cond M ≈ 8e11): the bound per entry
    bound = m.shape[0] * EPS * (np.abs(phi).T @ np.abs(m) @ np.abs(phi))
    assert np.all(np.abs(phi.T @ m @ phi - np.eye(phi.shape[1])) <= bound)
    # Φ_f = N Y with N from a Householder QR of M R: Nᵀ M R is ε-small column by column,
    # |r_iᵀ M φ_k| ≤ n ε ‖M r_i‖ ‖φ_k‖
    cross = m.shape[0] * EPS * np.outer(np.linalg.norm(m @ mb.rigid, axis=0),
                                        np.linalg.norm(phi, axis=0))
    assert np.all(np.abs(mb.rigid.T @ m @ phi) <= cross)
    assert np.all(np.diff(mb.omega2) >= 0) and mb.omega2[0] > 0


def test_flexible_frequencies_are_those_of_the_reduced_eigenproblem(panels):
    model, mb, _ = panels
    lam, x = sla.eigh(model.stiffness, model.mass)
    lam, x = lam[6:], x[:, 6:]
    # first-order sensitivity of a symmetric-definite eigenvalue to backward errors
    # n ε ‖K‖, n ε ‖M‖ of either solver: |δλ| / λ ≤ n ε (‖K‖ / λ + ‖M‖) ‖x‖²
    n = model.n_dof
    tol = n * EPS * (np.linalg.norm(model.stiffness, 2) / lam
                     + np.linalg.norm(model.mass, 2)) * np.sum(x ** 2, axis=0)
    assert np.all(np.abs(mb.omega2 - lam) <= tol * lam)


def test_mechanism_mode_is_the_joint_angle_with_zero_momentum(hinged):
    model, mb = hinged
    assert mb.rigid_names[6:] == ("rigid:joint:panel_left:z",)
    assert mb.rigid_blocks == (3, 3, 1)
    mech = mb.rigid[:, 6]
    k = model.offsets["panel_left"].start
    assert mech[k] == 1.0                       # its state is the joint angle itself
    momentum = mb.rigid[:, :6].T @ model.mass @ mech
    # the M-orthogonalisation leaves ε-level residuals of ‖R₆‖‖M‖‖mech‖
    scale = np.linalg.norm(mb.rigid[:, :6], 2) * np.linalg.norm(model.mass, 2) * np.linalg.norm(
        mech)
    assert np.abs(momentum).max() <= 1e3 * EPS * scale
    assert mb.flexible.shape[1] == model.n_dof - 7


@pytest.mark.parametrize("change,message", [
    ("zero-stiffness", "zero-frequency modes"),
    ("stiff-rigid", "not a zero-frequency motion"),
], ids=["extra-zero-modes", "rigid-not-strain-free"])
def test_inconsistent_rigid_count_fails_loudly(panels, change, message):
    model, _, _ = panels
    k = model.stiffness.copy()
    if change == "zero-stiffness":
        k = np.zeros_like(k)
    else:
        k[0, 0] += 1e-6 * np.abs(k).max()      # translation x now strained
    with pytest.raises(ModelError, match=message):
        modal_basis(model, stiffness=k)


def test_grounded_root_has_no_root_columns(tmp_path):
    from structures import two_beam_toml

    p = tmp_path / "two.toml"
    p.write_text(two_beam_toml(free_axes='["x"]'))
    model = synthesise(load_structure(p))
    mb = modal_basis(model)
    assert mb.rigid_names == ("rigid:joint:b1:x",)
    k = model.offsets["b1"].start
    assert np.array_equal(mb.rigid[:, 0], np.eye(model.n_dof)[k])
    assert mb.rigid_blocks == (1,) and mb.flexible.shape[1] == model.n_dof - 1


LONG_BOOM = """\
name = "longboom"
root = "boom"
[material.al]
E = 7.2e10
rho = 2700.0
nu = 0.3
[section.tube]
type = "circular_tube"
outer_diameter = 0.1
thickness = 0.002
[component.boom]
fe = { generator = "beam", length = 100.0, elements = 60, material = "al", section = "tube" }
modes = { set = "fixed", normal = "all" }
damping = { structural = 0.02 }
[boundary]
clamped = [1]
"""


@pytest.fixture(scope="module")
def long_boom(tmp_path_factory):
    """A clamped 100 m tube: fundamental 0.0100 Hz, λ1 / λmax = 3.4e-11 (no rigid mode)."""
    p = tmp_path_factory.mktemp("lb") / "longboom.toml"
    p.write_text(LONG_BOOM)
    return synthesise(load_structure(p))


def test_long_clamped_structure_is_no_mechanism(long_boom):
    """Its low modes are flexible, as eig says (absolute cut-off RIGID_HZ), at the
    Euler-Bernoulli cantilever frequency 1.8751² / 2π √(EI / ρA L⁴) (60 elements: 1.6e-6)."""
    from cmsgen.synthesis.solve import reduced_eigen

    mb = modal_basis(long_boom)
    eig_hz = reduced_eigen(long_boom).frequencies_hz
    assert mb.n_rigid == 0 and np.count_nonzero(eig_hz == 0.0) == 0
    np.testing.assert_allclose(mb.frequencies_hz, eig_hz, rtol=1e-6)   # eig: ~n ε λ_max abs.
    ro, ri = 0.05, 0.048
    ei, rho_a = 7.2e10 * np.pi * (ro ** 4 - ri ** 4) / 4, 2700.0 * np.pi * (ro ** 2 - ri ** 2)
    f1 = 1.8751040687 ** 2 / (2 * np.pi) * np.sqrt(ei / (rho_a * 100.0 ** 4))
    np.testing.assert_allclose(mb.frequencies_hz[:2], f1, rtol=1e-5)


@pytest.mark.parametrize("form", ["physical", "modal"])
def test_long_clamped_structure_keeps_its_damping(long_boom, form):
    """ζ = 0.01 (modal) + g/2 = 0.01 (structural) on every pole of the state-space model:
    the 0.01 Hz modes included (they had ζ = 0, poles up to Re = +1.4e-13)."""
    from cmsgen.export.statespace.structure_ss import linear_system

    sys, _, _ = linear_system(long_boom.structure, ["boom:61:uz"], ["boom:61:uz"], {},
                              modal_damping=0.01, form=form)
    poles = np.linalg.eigvals(sys.A)
    np.testing.assert_allclose(-poles.real / np.abs(poles), 0.02, rtol=1e-6)
