"""The section VI-2 cost model: its formulas, its inputs against what cmsgen really builds."""

from __future__ import annotations

import json
import warnings

import numpy as np
import pytest
import scipy.sparse as sp

from cmsgen.assembly.global_fe import assemble_global
from cmsgen.cli.main import main
from cmsgen.model.loader import load_structure
from cmsgen.model.overrides import with_mode_sets
from cmsgen.modes import ModeSetCache
from cmsgen.synthesis import synthesise
from cmsgen.synthesis.cost import (
    ComponentCost,
    CostModel,
    givens_ops,
    inverse_power_ops,
    static_ops,
)
from cmsgen.synthesis.cost_inputs import active_columns, cost_model, factor_columns

from structures import BEAM_LIB, MODELS, beam_tree_toml, strut_toml

PLATFORM = MODELS / "platform_with_panels.toml"


@pytest.mark.parametrize(("got", "want"), [
    # E (½ N C² + 20 N C), VI-8: 30 (½·1e4·64 + 20·1e4·8)
    (inverse_power_ops(30, 10_000, 8.0), 30 * (320_000 + 1_600_000)),
    # ½ C² N + 2 N E_stat C, VI-10
    (static_ops(500, 4.0, 12), 0.5 * 16 * 500 + 2 * 500 * 12 * 4),
    (static_ops(500, 4.0, 0), 0.0),
    # 5 N³ (½ + E/N), VI-19
    (givens_ops(84, 84), 5 * 84 ** 3 * 1.5),
], ids=["VI-8", "VI-10", "VI-10-none", "VI-19"])
def test_formulas(got, want):
    assert got == pytest.approx(want, rel=1e-15)


@pytest.mark.parametrize("n", [2, 10, 257], ids=["2", "10", "257"])
def test_active_columns_of_a_shuffled_chain(n):
    """RCM finds the chain's ordering again: profile heights 1, 2, 2, … (mean (2n − 1)/n)."""
    a = sp.diags([np.ones(n - 1), 2 * np.ones(n), np.ones(n - 1)], [-1, 0, 1]).tocsr()
    perm = np.random.default_rng(n).permutation(n)
    shuffled = a[perm][:, perm]
    assert active_columns(shuffled) == pytest.approx((2 * n - 1) / n, rel=1e-15)


def test_active_columns_of_a_dense_block():
    assert active_columns(sp.csr_matrix(np.ones((6, 6)))) == pytest.approx(3.5, rel=1e-15)


@pytest.mark.parametrize("band", [1, 3, 12], ids=["1", "3", "12"])
def test_factor_of_a_band_matrix_fills_its_band(band):
    """Gaussian elimination of a full band in its natural order fills exactly the band: the
    factor's column count equals the profile's, the thesis's C (diagonal dominance: no
    row exchange)."""
    n = 60
    rng = np.random.default_rng(band)
    a = sp.diags([rng.uniform(0.5, 1.0, n - abs(k)) for k in range(-band, band + 1)],
                 list(range(-band, band + 1))).toarray()
    a = 0.5 * (a + a.T) + 4 * band * np.eye(n)
    k = sp.csc_matrix(a)
    got = factor_columns(k, sp.identity(n, format="csc"), "NATURAL")
    assert got == pytest.approx(active_columns(k), rel=1e-15)


@pytest.mark.parametrize("sets", [{}, {"platform": "redundant:24", "panel": "constraint:4"}],
                         ids=["as-filed", "redundant-constraint"])
def test_inputs_are_what_the_synthesis_builds(sets):
    s = with_mode_sets(load_structure(PLATFORM), sets)
    m = cost_model(s, 30)
    cache = ModeSetCache()
    rm = synthesise(s, cache=cache)
    assert m.n_fe == assemble_global(s).n_dof
    assert m.n_reduced == rm.n_dof                      # VI-20 against model D itself
    for c in m.components:
        kinds = rm.blocks[c.instance].mode_set.kinds
        assert (c.e_rigid, c.e_normal, c.e_static) == (
            kinds.count("rigid"), kinds.count("normal"),
            len(kinds) - kinds.count("rigid") - kinds.count("normal"))
        assert c.n_layout == rm.blocks[c.instance].fe.n_dof
    # D_rep: the cache reduced as many instances as the model counts
    assert sum(c.reduced for c in m.components) == cache.reductions


def _bus_arms(arm_modes: str, *, free_axes: str = "[]", extra: str = "") -> str:
    """A free bus (constraint set, imaginary node 1) with two ``arm`` instances, ``arm2``
    turned 90° about z."""
    return f"""
name = "arms"
root = "bus"
{BEAM_LIB}
[component.bus]
fe = {{ generator = "beam", length = 2.0, elements = 4, material = "al", section = "tube" }}
modes = {{ set = "constraint", normal = 6, imaginary = [1] }}

[component.arm]
fe = {{ generator = "beam", length = 3.0, elements = 6, material = "al", section = "tube" }}
modes = {arm_modes}

[[attach]]
name = "arm1"
component = "arm"
parent = "bus"
parent_node = 5
node = 1
free_axes = {free_axes}

[[attach]]
name = "arm2"
component = "arm"
parent = "bus"
parent_node = 3
node = 1
free_axes = {free_axes}
orientation = {{ sequence = "zyx", angles = [90, 0, 0] }}
{extra}"""


_PAYLOAD = '\n[[payload]]\ninstance = "arm1"\nnode = 4\nmass = 20.0\nin_modes = {}\n'
_TIPBOXES = """
[component.box]
fe = { generator = "beam", length = 0.3, elements = 2, material = "al", section = "tube" }
modes = { set = "fixed", normal = 2 }

[[attach]]
name = "box1"
component = "box"
parent = "arm1"
parent_node = 7
node = 1

[[attach]]
name = "box2"
component = "box"
parent = "arm2"
parent_node = 7
node = 1
orientation = { sequence = "zyx", angles = [0, 90, 0] }
"""


@pytest.mark.parametrize(("text", "reduced"), [
    # arm1 carries a 20 kg payload in its modes: two reductions (cost said arm2 "shared")
    (_bus_arms('{ set = "fixed", normal = 6 }', extra=_PAYLOAD.format("true")),
     {"arm1": True, "arm2": True}),
    # appended in the synthesis only: the eigenproblems are equal, one reduction
    (_bus_arms('{ set = "fixed", normal = 6 }', extra=_PAYLOAD.format("false")),
     {"arm1": True, "arm2": False}),
    # loaded sets with the tip boxes' inertia in different orientations: two reductions
    (_bus_arms('{ set = "loaded", normal = 6 }', extra=_TIPBOXES),
     {"arm1": True, "arm2": True, "box1": True, "box2": False}),
    # a fixed set with a free joint axis, every normal mode: 36 + 1 DOFs, 1 zero mode (cost
    # counted 37 normal modes, the reduction 36)
    (_bus_arms('{ set = "fixed", normal = "all" }', free_axes='["y"]'),
     {"arm1": True, "arm2": False}),
], ids=["payload-in-modes", "payload-in-synthesis-only", "loaded-tip-boxes",
        "fixed-free-axis-all"])
def test_cost_counts_and_shares_as_the_reduction_does(write_toml, text, reduced):
    """Each instance's normal, static and rigid columns are those of its mode set, and it is
    reduced (not shared) exactly when the synthesis reduces it."""
    s = load_structure(write_toml(text))
    m = cost_model(s, 6)
    cache = ModeSetCache()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        rm = synthesise(s, cache=cache)
    assert {c.instance: c.reduced for c in m.components if c.instance != "bus"} == reduced
    assert sum(c.reduced for c in m.components) == cache.reductions
    for c in m.components:
        kinds = rm.blocks[c.instance].mode_set.kinds
        assert (c.e_rigid, c.e_normal, c.e_static) == (
            kinds.count("rigid"), kinds.count("normal"),
            len(kinds) - kinds.count("rigid") - kinds.count("normal")), c.instance
    assert m.n_reduced == rm.n_dof


@pytest.mark.parametrize("sets", [{"a": "constraint:4", "b": "constraint:3"},
                                  {"a": "free:5", "b": "loaded:2"},
                                  {"a": "fixed:3", "b": "fixed:3"}],
                         ids=["constraint", "free-loaded", "fixed"])
def test_order_of_model_d_for_every_set(write_toml, sets):
    s = with_mode_sets(load_structure(write_toml(beam_tree_toml(free_axes='["x"]'))), sets)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        rm = synthesise(s)
    assert cost_model(s, 3).n_reduced == rm.n_dof


def test_ratio_is_vi_21():
    c = [ComponentCost("m", "m", 1000, 1020, 30.0, 30, 12, 6, True, 0.01),
         ComponentCost("a1", "a", 200, 210, 10.0, 10, 6, 0, True, 0.02),
         ComponentCost("a2", "a", 200, 210, 10.0, 10, 6, 0, False, 0.02)]
    m = CostModel(1500, 40.0, 30, tuple(c))
    stages = m.stage_ops()
    # the thesis's D_rep sums count the identical appendage once, in every stage but the
    # reduced solve (VI-9 … VI-18), and VI-19 extracts E_r = E_g = 30 eigenvalues
    assert stages["component_eigen"] == inverse_power_ops(30, 1000, 30.0) + \
        inverse_power_ops(10, 200, 10.0)
    e_m, e_a = 48, 16
    core_m, core_a = e_m * 1020 ** 2 + e_m ** 2 * 1020, e_a * 210 ** 2 + e_a ** 2 * 210
    assert stages["stiffness"] == pytest.approx(core_m + core_a, rel=1e-15)
    n_r = e_m + 2 * e_a
    assert stages["reduced_eigen"] == pytest.approx(5 * n_r ** 3 * (0.5 + 30 / n_r))
    assert m.ratio() == pytest.approx(inverse_power_ops(30, 1500, 40.0) / sum(stages.values()),
                                      rel=1e-15)
    # cmsgen's mapping: one factorisation per eigenproblem (+ the Sturm check's for the FE),
    # sparse projections
    mapped = m.stage_ops("cmsgen")
    assert mapped["component_eigen"] == pytest.approx(
        0.5 * 1000 * 30.0 ** 2 + 20 * 30 * 1000 * 30.0 + 0.5 * 200 * 10.0 ** 2
        + 20 * 10 * 200 * 10.0, rel=1e-15)
    assert m.fe_ops("cmsgen") == pytest.approx(1500 * 40.0 ** 2 + 20 * 30 * 1500 * 40.0,
                                               rel=1e-15)
    # cmsgen projects every instance (the appendage twice) and solves model D whole
    assert mapped["stiffness"] == pytest.approx(
        0.01 * e_m * 1020 ** 2 + e_m ** 2 * 1020 + 2 * (0.02 * e_a * 210 ** 2 + e_a ** 2 * 210),
        rel=1e-15)
    assert mapped["reduced_eigen"] == pytest.approx(5 * n_r ** 3 * 1.5)
    with pytest.raises(ValueError, match="variant"):
        m.stage_ops("banded")


def test_cli_json(capsys, write_toml):
    path = write_toml(beam_tree_toml(normal="3"))
    assert main(["cost", str(path), "--modes", "4", "--json", "--measure"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert {"name", "predicted", "measured_s", "measured_cpu_s", "measured_ratio"} <= set(out)
    p = out["predicted"]
    for variant in ("thesis", "cmsgen"):
        v = p[variant]
        assert set(v["stages_ops"]) == {"component_eigen", "static", "mass", "stiffness",
                                        "reduced_eigen"}
        assert v["cms_ops"] == pytest.approx(sum(v["stages_ops"].values()), rel=1e-12)
        assert v["ratio"] == pytest.approx(v["fe_ops"] / v["cms_ops"], rel=1e-12)
    assert set(out["measured_s"]) == {"fe", "cms"}
    assert main(["cost", str(path), "--modes", "4", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["measured_s"] is None


def test_cli_bad_modes(capsys, write_toml):
    assert main(["cost", str(write_toml(beam_tree_toml(normal="3"))), "--modes", "0"]) == 2
    assert "--modes: must be at least 1" in capsys.readouterr().err


@pytest.mark.parametrize("columns", ["profile", "factor"])
def test_identical_instances_report_the_c_of_the_one_reduced(columns):
    """With columns = "factor" an identical instance reported its profile C (2.8 beside its
    twin's 2.883): it is not factorised again, so it takes its twin's."""
    m = cost_model(load_structure(PLATFORM), 6, columns=columns)
    by_component: dict[str, set[float]] = {}
    for c in m.components:
        by_component.setdefault(c.component, set()).add(c.c)
    assert any(sum(c.component == k for c in m.components) > 1 for k in by_component)
    assert all(len(v) == 1 for v in by_component.values()), by_component


@pytest.mark.parametrize(("hub", "arm", "clamped", "free"), [
    ("constraint", "free", True, "[]"),
    ("free", "constraint", False, '["z"]'),
    ("loaded", "fixed", True, '["y", "z"]'),
], ids=["clamped", "free-root", "two-free-axes"])
def test_predicted_order_leaves_out_dependent_modes(tmp_path, hub, arm, clamped, free):
    """N_r = the coordinates model D keeps: each instance gives at most its DOFs less those
    its joint (3 translations, the locked rotations) or clamp imposes. It counted the
    dependent columns too (60 predicted, 54 kept on the clamped case: the link's 12 static
    modes in a 12-DOF component whose joint imposes 6)."""
    path = tmp_path / "link.toml"
    path.write_text(strut_toml(hub, arm, clamped, link_axes=free))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        n = synthesise(load_structure(path)).n_dof
        model = cost_model(load_structure(path))
    assert model.n_reduced == n == assemble_global(load_structure(path)).n_dof
    link = next(c for c in model.components if c.instance == "link")
    n_free = len(json.loads(free))
    assert link.e_basis == 12 + n_free and link.coordinates == 6 + n_free
