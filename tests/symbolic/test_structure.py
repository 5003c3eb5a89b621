"""Acceptance tests of issue 5: the symbolic model of a structure file against model D.

Oracle: the model-D synthesis (:func:`cmsgen.synthesis.synthesise`), which assembles the
linear model from the per-instance projections Zᵀ M Z — no CasADi, no kinematics. Both
share one ModeSetCache, so they use identical mode sets.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from cmsgen.model.component_def import ModeSpec
from cmsgen.model.joints import AxisKind
from cmsgen.model.loader import load_structure
from cmsgen.model.structure import Structure
from cmsgen.modes import ModeSetCache
from cmsgen.runtime.cluster import Runner
from cmsgen.symbolic.lagrange import build_model
from cmsgen.symbolic.linear import linear_model
from cmsgen.symbolic.linearise import configuration, linearise
from cmsgen.symbolic.structure import structure_bodies
from cmsgen.synthesis import reduced_eigen, reorient, synthesise
from roundoff import (
    assert_same_eigenvalues,
    assert_same_matrix,
    assert_same_wherever,
    clean_rigid,
    roundoff,
)
from runners import Recording

from structures import MODELS, beam_tree_toml

BUNDLED = ["platform_with_panels.toml", "platform_two_panels.toml",
           "spaceframe_cantilever.toml", "timoshenko_beam.toml",
           "imported_frame/imported_frame.toml"]


def _modest(s: Structure, normal: int = 10) -> Structure:
    """The same structure with at most ``normal`` normal modes per component (fast tests)."""
    comps = {k: dataclasses.replace(c, modes=ModeSpec(c.modes.set, min(c.modes.normal or normal,
                                                                    normal), c.modes.imaginary))
             for k, c in s.components.items()}
    return dataclasses.replace(s, components=comps)


def _free(s: Structure, name: str, *axes: str) -> Structure:
    a = s.attachment(name)
    kinds = tuple(AxisKind.FREE if ax in axes else AxisKind.LOCKED for ax in "xyz")
    return s.replace_attachment(dataclasses.replace(a, axes=kinds))


def _both(s: Structure):
    cache = ModeSetCache()
    sb = structure_bodies(s, cache=cache)
    return sb, build_model(list(sb.bodies)), synthesise(s, cache=cache)


def _assert_names_match(sb, model, rm) -> None:
    """Model-D label ``INST:KIND:k`` ↔ symbolic name ``INST:pos_/phi/rot_…`` or ``INST:eta…``
    at the same position: one coordinate order."""
    assert sb.names == model.names
    for label, name in zip(rm.labels, model.names, strict=True):
        inst, kind, _ = label.split(":")
        assert name.startswith(inst + ":")
        tail = name[len(inst) + 1:]
        assert (kind == "rigid") == tail.startswith(("pos_", "phi", "rot_")), (label, name)


def tree_toml(free_axes: str = '["x"]', clamped: bool = False, dampers: str = "") -> str:
    """Free beam ``a`` carrying ``b1`` (free axes) at node 4, which carries ``b2`` at its tip,
    with a payload and optional dampers on b."""
    return beam_tree_toml("constraint", "fixed", free_axes, clamped, "5", dampers,
                          child_normal="4", root_damping=0.0, payload=True)


DAMPER = (', dampers = [{ node_a = 3, node_b = 6, dof = "uy", c = 40.0 }, '
          '{ node_a = 4, dof = "uz", c = 15.0 }]')


@pytest.mark.parametrize("path", BUNDLED, ids=[p.split("/")[0].removesuffix(".toml")
                                               for p in BUNDLED])
def test_method_iii_at_rest_equals_model_d(path: str) -> None:
    s = _modest(load_structure(MODELS / path))
    sb, model, rm = _both(s)
    lin = linearise(model)
    assert model.n_q == rm.n_dof
    _assert_names_match(sb, model, rm)
    m_sym = lin.mass
    k_sym = lin.stiffness
    dm = roundoff(rm, "mass")
    assert_same_matrix(m_sym, rm.mass, dm)
    k_d, dk = clean_rigid(rm)
    assert_same_matrix(k_sym, k_d, dk)
    np.testing.assert_array_equal(lin.damping, 0.0)   # no dampers here
    np.testing.assert_array_equal(rm.viscous, 0.0)
    assert_same_eigenvalues(k_sym, m_sym, k_d, rm.mass, dk, dm)
    with pytest.raises(AssertionError):          # the bound is tight enough to see 1e-6
        assert_same_eigenvalues((1 + 1e-6) * k_sym, m_sym, k_d, rm.mass, dk, dm)


@pytest.mark.parametrize(("free_axes", "clamped"), [('["x"]', False), ('["y", "z"]', True),
                                                   ("[]", True)],
                         ids=["free-root-x", "clamped-root-yz", "clamped-root-locked"])
def test_tree_with_joints_payload_and_dampers_equals_model_d(write_toml, free_axes,
                                                             clamped) -> None:
    s = load_structure(write_toml(tree_toml(free_axes, clamped, DAMPER)))
    sb, model, rm = _both(s)
    lin = linearise(model)
    _assert_names_match(sb, model, rm)
    assert_same_matrix(lin.mass, rm.mass, roundoff(rm, "mass"))
    assert_same_matrix(lin.stiffness, *clean_rigid(rm))
    assert np.abs(rm.viscous).max() > 1.0          # the dampers do act
    np.testing.assert_allclose(lin.damping, rm.viscous, rtol=0,
                               atol=1e-12 * np.abs(rm.viscous).max())


@pytest.mark.parametrize(("name", "axis", "deg"),
                         [("panel_left", "z", 90.0), ("panel_right", "y", 90.0),
                          ("panel_right", "y", -35.0)],
                         ids=["left-z-90", "right-y-90", "right-y-minus35"])
def test_turned_free_joint_equals_reoriented_model_d(name: str, axis: str, deg: float) -> None:
    """panel_right is a gimbal (outer y, inner z: C_rot = R_y R_z); turning its outer axis
    leaves the inner one along the re-oriented frame's z, as model D's re-oriented joint.
    (Turning an inner axis moves the outer one off the frame axes: no model-D twin.)"""
    s = _modest(load_structure(MODELS / "platform_two_panels.toml"), 8)
    s = _free(_free(s, "panel_left", "z"), "panel_right", "y", "z")
    sb, model, rm = _both(s)
    _assert_names_match(sb, model, rm)
    lin = linearise(model, configuration(model, {f"{name}:{axis}": deg}))
    a = s.attachment(name)
    turned = reorient(rm, dataclasses.replace(a, orientation=a.orientation.then(axis, deg)))
    dm = roundoff(turned, "mass")
    k_d, dk = clean_rigid(turned)
    assert_same_matrix(lin.mass, turned.mass, dm)
    assert_same_matrix(lin.stiffness, k_d, dk)
    assert_same_eigenvalues(lin.stiffness, lin.mass,
                             k_d, turned.mass, dk, dm)
    # the turn matters: the nominal model has other frequencies
    nominal = reduced_eigen(rm).eigenvalues
    assert np.max(np.abs(reduced_eigen(turned).eigenvalues - nominal) / nominal.max()) > 1e-4


def test_linear_model_accepts_cli_items_and_matches_mapping() -> None:
    s = _free(_modest(load_structure(MODELS / "platform_with_panels.toml"), 4), "panel_left",
              "z")
    cache = ModeSetCache()
    a = linear_model(s, at=["panel_left:z=30"], cache=cache)
    b = linear_model(s, at={"panel_left:z": 30.0}, cache=cache)
    c = linear_model(s, cache=cache)
    np.testing.assert_array_equal(a.mass, b.mass)
    assert np.abs(a.mass - c.mass).max() > 1e-3 * np.abs(c.mass).max()


def test_bodies_on_two_workers_equal_serial(two_workers) -> None:
    """The distinct reductions (platform, panel) as tasks of the session's 2-process cluster:
    the same bodies as in this process (roundoff.WHEREVER_RTOL)."""
    s = load_structure(MODELS / "platform_with_panels.toml")
    run = Recording(two_workers)
    para = structure_bodies(s, runner=run)
    serial = structure_bodies(s, runner=Runner(workers=1))
    assert run.labels == ["component reductions"] and para.names == serial.names
    for a, b in zip(para.bodies, serial.bodies, strict=True):
        assert (a.name, a.parent, a.axes) == (b.name, b.parent, b.axes)
        assert_same_wherever(a.modes, b.modes)
        if b.parent_node_modes is not None:
            assert_same_wherever(a.parent_node_modes, b.parent_node_modes)
