"""Model-D synthesis against the global FE model: with every normal mode kept, each complete
mode set reproduces the global FE spectrum and direct response to round-off."""

from __future__ import annotations

import dataclasses
import warnings

import numpy as np
import pytest
import scipy.linalg as sla

from cmsgen.analysis.frf import frf_direct
from cmsgen.assembly.global_fe import assemble_global
from cmsgen.errors import ModelError
from cmsgen.model.components import build_components, instance_models
from cmsgen.model.loader import load_structure, parse_dof_address
from cmsgen.model.node_items import Load
from cmsgen.synthesis import dof_rows, force_matrix, reduced_eigen, reorient, synthesise
from roundoff import EPS, eigenvalue_bounds, roundoff

# (root set, child set): complete bases when all normal modes are kept. The fixed set is
# complete only for a component with a single interface (here: the leaf b2 with "fixed"
# is exercised through child_set on a free root with one... see the ids).
COMPLETE = [("free", "free"), ("loaded", "loaded"), ("constraint", "constraint"),
            ("constraint", "free"), ("loaded", "constraint"), ("free", "loaded")]
AXES = ['[]', '["x"]', '["y", "z"]']


def _load(tree, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")          # rank warnings: every mode kept
        s = load_structure(tree(**kw))
        return s, synthesise(s)


def _fe_eigenvalues(s):
    g = assemble_global(s)
    return g, sla.eigh(g.stiffness.toarray(), g.mass.toarray(), eigvals_only=True)


def _assert_flexible_frequencies_equal(rm, g, lam, lam_fe, flex) -> None:
    """√λ of model D against the global FE model's: equal in exact arithmetic for a complete
    basis (D's M, K are Tᵀ M T, Tᵀ K T of a square invertible T). |Δλ| is bounded by model
    D's own rounding (tests/roundoff.py: its M, K within their entrywise bound, propagated
    to first order, and D's Cholesky-solver error), plus the FE solve's ε‖K‖‖M⁻¹‖; on √λ,
    half the relative error. With cond(M_D) up to 2e9 here the bound runs from ~1e-12
    (highest modes) to 1.5e-5 (lowest); the measured errors (≤ 2.4e-10) stay below 1.2 % of
    it."""
    _, bound = eigenvalue_bounds(rm.stiffness, rm.mass, roundoff(rm, "stiffness"),
                                 roundoff(rm, "mass"))
    k, m = g.stiffness.toarray(), g.mass.toarray()
    bound += 2 * EPS * np.linalg.norm(k, 2) / np.linalg.eigvalsh(m).min()
    err = np.abs(np.sqrt(lam[flex]) - np.sqrt(lam_fe[flex]))
    assert np.all(err <= 0.5 * bound[flex] / np.sqrt(lam_fe[flex])), err


@pytest.mark.parametrize("clamped", [False, True], ids=["free", "clamped"])
@pytest.mark.parametrize("free_axes", AXES, ids=["locked", "x", "yz"])
@pytest.mark.parametrize("sets", COMPLETE, ids=["-".join(c) for c in COMPLETE])
def test_all_modes_reproduce_global_fe(tree, sets, free_axes, clamped):
    s, rm = _load(tree, root_set=sets[0], child_set=sets[1], free_axes=free_axes,
                  clamped=clamped)
    g, lam_fe = _fe_eigenvalues(s)
    lam = reduced_eigen(rm).eigenvalues
    assert rm.n_dof == g.n_dof                     # complete basis, nothing dependent left
    n_free = len(s.attachment("b1").free_axes)
    expected_rigid = (0 if clamped else 6) + n_free
    assert rm.n_rigid == expected_rigid
    tol = 1e-8 * lam_fe.max()
    assert np.count_nonzero(lam < tol) == np.count_nonzero(lam_fe < tol)
    flex = lam_fe > tol
    _assert_flexible_frequencies_equal(rm, g, lam, lam_fe, flex)


def test_rigid_count_matches_fe_for_free_structure(tree):
    s, rm = _load(tree, free_axes='["x"]')
    _, lam_fe = _fe_eigenvalues(s)
    lam = reduced_eigen(rm).eigenvalues
    tol = 1e-8 * lam_fe.max()
    assert np.count_nonzero(lam < tol) == np.count_nonzero(lam_fe < tol) == 7 == rm.n_rigid


DAMPER = ', dampers = [{ node_a = 3, node_b = 6, dof = "uy", c = 40.0 }, ' \
         '{ node_a = 6, dof = "rz", c = 2.0 }]'


@pytest.mark.parametrize("quantity", ["displacement", "velocity", "acceleration"])
@pytest.mark.parametrize("sets", [("constraint", "free"), ("free", "constraint")],
                         ids=["constraint-free", "free-constraint"])
def test_direct_frf_equals_global_direct(tree, sets, quantity):
    s, rm = _load(tree, root_set=sets[0], child_set=sets[1], free_axes='["x"]',
                  dampers=DAMPER)
    assert np.any(rm.viscous) and np.any(rm.structural)
    g = assemble_global(s)
    loads = [Load(parse_dof_address("b2:6:uz"), 2.0, 30.0),
             Load(parse_dof_address("a:2:ry"), 0.5, -45.0)]
    outs = [parse_dof_address(t) for t in ("b2:6:uz", "b1:3:ux", "a:7:uy", "b1:1:rx")]
    freq = np.array([0.5, 3.0, 17.0, 55.0])
    cms = frf_direct(rm.stiffness, rm.mass, force_matrix(rm, loads), dof_rows(rm, outs),
                     freq, structural=rm.structural, viscous=rm.viscous, quantity=quantity)
    import scipy.sparse as sp
    f = sp.vstack([g.selector(ld.dof) for ld in loads]).T @ np.array(
        [ld.amplitude * np.exp(1j * np.deg2rad(ld.phase_deg)) for ld in loads])
    c = sp.vstack([g.selector(a) for a in outs]).tocsr()
    fe = frf_direct(g.stiffness, g.mass, f, c, freq, structural=g.structural,
                    viscous=g.viscous, quantity=quantity)
    np.testing.assert_allclose(cms, fe, rtol=1e-6, atol=1e-6 * np.abs(fe).max())


def test_physical_mode_shapes_match_fe(tree):
    s, rm = _load(tree)
    g = assemble_global(s)
    e = reduced_eigen(rm)
    lam_fe, vec = sla.eigh(g.stiffness.toarray(), g.mass.toarray())
    k = 10                                        # a simple flexible mode
    assert abs(lam_fe[k] - lam_fe[k - 1]) > 1e-3 * lam_fe[k]
    assert abs(lam_fe[k + 1] - lam_fe[k]) > 1e-3 * lam_fe[k]
    for inst in s.instances:
        u_fe = g.expansion[inst] @ vec[:, k]
        u_cms = e.shapes(inst, [k])[:, 0]
        np.testing.assert_allclose(abs(u_cms @ u_fe), np.linalg.norm(u_cms) *
                                   np.linalg.norm(u_fe), rtol=1e-8)
    # mass-normalised in physical space too: Σ u_jᵀ M_j u_j = 1 (M_j rebuilt: the synthesis
    # releases the FE matrices)
    models = instance_models(s, build_components(s))[0]
    total = sum(float(e.shapes(i, [k])[:, 0] @ (models[i].mass @ e.shapes(i, [k])[:, 0]))
                for i in s.instances)
    assert total == pytest.approx(1.0, rel=1e-10)


# b1's own y axis is a's (axisymmetric) axis, so the turns that change anything are about
# b1's z, or bend b2 (collinear with b1) about its y.
@pytest.mark.parametrize(("name", "axis", "deg"), [("b1", "z", 35.0), ("b1", "z", -70.0),
                                                   ("b2", "y", 50.0)])
def test_reorient_equals_fresh_synthesis_and_fe(tree, name, axis, deg):
    s, rm = _load(tree, root_set="constraint", child_set="constraint")
    att = s.attachment(name)
    turned = dataclasses.replace(att, orientation=att.orientation.then(axis, deg))
    moved = reorient(rm, turned)
    assert all(moved.blocks[i] is rm.blocks[i] for i in s.instances)   # nothing recomputed
    s2 = s.replace_attachment(turned)
    g2, lam_fe = _fe_eigenvalues(s2)
    lam = reduced_eigen(moved).eigenvalues
    flex = lam_fe > 1e-8 * lam_fe.max()
    _assert_flexible_frequencies_equal(moved, g2, lam, lam_fe, flex)
    lam0 = reduced_eigen(rm).eigenvalues
    assert not np.allclose(lam0[flex], lam[flex], rtol=1e-6)   # the turn changed something


def test_reorient_refuses_a_different_node(tree):
    s, rm = _load(tree)
    with pytest.raises(ModelError, match="keeps the component"):
        reorient(rm, dataclasses.replace(s.attachment("b1"), node=2))


def test_truncated_model_bounds_fe_from_above(tree):
    s, rm = _load(tree, normal="3")
    _, lam_fe = _fe_eigenvalues(s)
    lam = reduced_eigen(rm).eigenvalues
    assert rm.n_dof < lam_fe.size
    assert np.all(lam[6:] >= lam_fe[6:lam.size] * (1 - 1e-9))   # Rayleigh-Ritz bound
