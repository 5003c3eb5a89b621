"""Acceptance tests of issue 5: the symbolic model of a structure file against model D.

Oracle: the model-D synthesis (:func:`cmsgen.synthesis.synthesise`), which assembles the
linear model from the per-instance projections Zᵀ M Z — no CasADi, no kinematics. Both
share one ModeSetCache, so they use identical mode sets.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import scipy.linalg as sla

from cmsgen.model.loader import load_structure
from cmsgen.model.structure import AxisKind, ModeSpec, Structure
from cmsgen.modes import ModeSetCache
from cmsgen.symbolic.lagrange import build_model
from cmsgen.symbolic.linear import linear_model
from cmsgen.symbolic.linearise import configuration, linearise
from cmsgen.symbolic.structure import structure_bodies
from cmsgen.synthesis import reduced_eigen, reorient, synthesise

from structures import MODELS, beam_tree_toml

# the four-panel platform_with_panels (cond(M) ≈ 8e11) is left to the end-to-end tests: its
# eigenvalues reach the 1e-9 of the check below only to within its round-off (measured 2.4e-9)
BUNDLED = ["platform_two_panels.toml", "spaceframe_cantilever.toml", "timoshenko_beam.toml",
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
    """Model-D label ``INST:KIND:k`` ↔ symbolic name ``INST:pos_/phi/rot_…`` or ``INST:eta…``."""
    for label, k in zip(rm.labels, sb.order, strict=True):
        inst, kind, _ = label.split(":")
        name = model.names[k]
        assert name.startswith(inst + ":")
        tail = name[len(inst) + 1:]
        assert (kind == "rigid") == tail.startswith(("pos_", "phi", "rot_")), (label, name)


def _clean_rigid(rm) -> np.ndarray:
    """Model D's K with its rigid-coordinate rows zeroed, after checking they are round-off.

    K Φ_r = 0 in exact arithmetic; model D forms Φ_rᵀ K Φ_r numerically (≈ 1e-11 ‖K‖ with
    30 m lever arms), the symbolic model carries exact zeros."""
    k = rm.stiffness.copy()
    rigid = np.array([":rigid:" in label for label in rm.labels])
    scale = np.abs(k).max()
    assert np.abs(k[rigid]).max(initial=0.0) <= 1e-9 * scale
    k[rigid] = 0.0
    k[:, rigid] = 0.0
    return k


def _assert_same_eigenvalues(k1, m1, k2, m2, rtol: float) -> None:
    a = sla.eigh(k1, m1, eigvals_only=True)
    b = sla.eigh(k2, m2, eigvals_only=True)
    top = np.abs(b).max()
    rigid = np.abs(b) < 1e-9 * top
    assert np.count_nonzero(np.abs(a) < 1e-9 * top) == np.count_nonzero(rigid)
    np.testing.assert_allclose(a[~rigid], b[~rigid], rtol=rtol, atol=0.0)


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
    o = sb.order
    assert sorted(o.tolist()) == list(range(model.n_q)) and model.n_q == rm.n_dof
    _assert_names_match(sb, model, rm)
    m_sym = lin.mass[np.ix_(o, o)]
    k_sym = lin.stiffness[np.ix_(o, o)]
    np.testing.assert_allclose(m_sym, rm.mass, rtol=0, atol=1e-12 * np.abs(rm.mass).max())
    k_d = _clean_rigid(rm)
    np.testing.assert_allclose(k_sym, k_d, rtol=0, atol=1e-12 * np.abs(k_d).max())
    np.testing.assert_allclose(lin.damping[np.ix_(o, o)], rm.viscous, rtol=0, atol=1e-12)
    _assert_same_eigenvalues(k_sym, m_sym, k_d, rm.mass, rtol=1e-9)


@pytest.mark.parametrize(("free_axes", "clamped"), [('["x"]', False), ('["y", "z"]', True),
                                                   ("[]", True)],
                         ids=["free-root-x", "clamped-root-yz", "clamped-root-locked"])
def test_tree_with_joints_payload_and_dampers_equals_model_d(write_toml, free_axes,
                                                             clamped) -> None:
    s = load_structure(write_toml(tree_toml(free_axes, clamped, DAMPER)))
    sb, model, rm = _both(s)
    lin = linearise(model)
    o = sb.order
    _assert_names_match(sb, model, rm)
    scale = np.abs(rm.mass).max()
    np.testing.assert_allclose(lin.mass[np.ix_(o, o)], rm.mass, rtol=0, atol=1e-12 * scale)
    np.testing.assert_allclose(lin.stiffness[np.ix_(o, o)], _clean_rigid(rm), rtol=0,
                               atol=1e-11 * np.abs(rm.stiffness).max())
    assert np.abs(rm.viscous).max() > 1.0          # the dampers do act
    np.testing.assert_allclose(lin.damping[np.ix_(o, o)], rm.viscous, rtol=0,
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
    lin = linearise(model, configuration(model, {f"{name}:{axis}": deg}))
    a = s.attachment(name)
    turned = reorient(rm, dataclasses.replace(a, orientation=a.orientation.then(axis, deg)))
    o = sb.order
    np.testing.assert_allclose(lin.mass[np.ix_(o, o)], turned.mass, rtol=0,
                               atol=1e-12 * np.abs(turned.mass).max())
    _assert_same_eigenvalues(lin.stiffness[np.ix_(o, o)], lin.mass[np.ix_(o, o)],
                             _clean_rigid(turned), turned.mass, rtol=1e-8)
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
