"""The local-deformation criterion (section VII-3-4): the classes of Table VII-18 and the
spectra of Tables VII-19…24 behind them.

Oracles: the thesis's tables (the appendage spectra VII-19…21; the classes of VII-18, both
from the thesis's own fundamentals and from the case-study II variants of the bundled
two-panel structure) and, for the loaded spectrum, the loaded-interface eigenproblem of the
mode-set code (:func:`cmsgen.api.component_modes`), which builds the appended masses its own
way.
"""

from __future__ import annotations

import copy
import tomllib
import warnings

import numpy as np
import pytest

from cmsgen.api import component_modes
from cmsgen.model.loader import load_structure, parse_structure
from cmsgen.model.overrides import with_mode_sets
from cmsgen.synthesis.criterion import local_deformation
from cmsgen.synthesis.deformation import deformation_class
from thesis_tables import load_table

from structures import MODELS

TWO_PANELS = MODELS / "platform_two_panels.toml"
# Table VII-18: table → (platform E, appendage E, appendage ρ), the appendage spectrum table
# and the loaded-platform table of section VII-3-4
CASES = {13: ((7.2e10, 7.2e10, 270.0), "VII-19", "VII-22"),
         14: ((7.2e10, 7.2e9, 270.0), "VII-20", "VII-22"),
         15: ((7.2e10, 7.2e8, 270.0), "VII-21", "VII-22"),
         16: ((7.2e11, 7.2e10, 270.0), "VII-19", "VII-23"),
         17: ((7.2e10, 7.2e10, 2700.0), "VII-20", "VII-24")}


def _thesis_class(table: int) -> str:
    t = load_table("VII-18")
    return str(t["degree_of_local_deformation"][list(t["table_number"]).index(table)]).lower()


def _flexible(table: str) -> np.ndarray:
    f = load_table(table)["freq_hz"]
    return f[f > 1e-3]


@pytest.mark.parametrize("table", sorted(CASES), ids=[f"VII-{t}" for t in sorted(CASES)])
def test_thesis_fundamentals_give_table_vii_18(table):
    _, app, plat = CASES[table]
    assert deformation_class((_flexible(plat)[0] / _flexible(app)[0]) ** 2) == \
        _thesis_class(table)


def _variant(platform_e: float, app_e: float, app_rho: float):
    raw = tomllib.loads(TWO_PANELS.read_text())
    raw = copy.deepcopy(raw)
    raw["material"]["platform_material"] = {"E": platform_e, "rho": 2700.0, "nu": 0.3}
    raw["material"]["appendage"] = {"E": app_e, "rho": app_rho, "nu": 0.3}
    raw["component"]["platform"]["fe"]["material"] = "platform_material"
    raw["component"]["panel"]["fe"]["material"] = "appendage"
    return parse_structure(raw, MODELS)


@pytest.mark.parametrize("table", sorted(CASES), ids=[f"VII-{t}" for t in sorted(CASES)])
def test_case_study_2_variants_give_table_vii_18(table):
    props, app_table, _ = CASES[table]
    (c,) = local_deformation(_variant(*props), n_modes=6)
    assert c.level == _thesis_class(table)
    # the appendage, held at its joint, is the cantilever of Tables VII-19…21: the panel
    # was sized to Table VII-20 (models/README.md: within 0.03 %); the others scale by
    # √(E/ρ) exactly, so the same tolerance holds
    np.testing.assert_allclose(c.appendage_spectra_hz["panel_left"],
                               _flexible(app_table)[:6], rtol=5e-4)
    rows = c.comparison()
    assert [r["mode"] for r in rows] == list(range(1, 7))
    assert rows[0]["eigenvalue_ratio"] == pytest.approx(c.ratio, rel=1e-12)


def test_loaded_spectrum_is_the_loaded_interface_eigenproblem():
    s = _variant(7.2e10, 7.2e10, 2700.0)
    (c,) = local_deformation(s, n_modes=8)
    ref = component_modes(s, "platform", "loaded", 8).sets["loaded"]
    # two shift-invert Lanczos solutions of the same pencil, tolerance ~1e-10 each
    np.testing.assert_allclose(c.loaded_spectrum_hz, ref, rtol=1e-7)


@pytest.mark.parametrize(("ratio", "level"), [(2.0, "low"), (1.99, "medium"),
                                              (1 / 3, "high"), (0.34, "medium")],
                         ids=["low-edge", "below-low", "high-edge", "above-high"])
def test_class_boundaries(ratio, level):
    assert deformation_class(ratio) == level


def test_fewer_modes_than_asked_are_named_in_a_warning(write_toml):
    from cli.test_bad_input import BASE
    from cmsgen.errors import NumericalWarning
    from cmsgen.model.loader import load_structure

    s = load_structure(write_toml(BASE))
    with pytest.warns(NumericalWarning, match=r"fewer flexible modes than the 200 asked"):
        c = local_deformation(s, n_modes=200)[0]
    assert 0 < len(c.comparison()) < 200


def _base(old: str = "", new: str = "", *, cut_payload: bool = False) -> str:
    from cli.test_bad_input import BASE

    text = BASE.replace(old, new, 1) if old else BASE
    assert not old or old in BASE, old
    return text[:text.index("[[payload]]")] if cut_payload else text


_ARM = 'fe = { generator = "beam", length = 1.0, elements = 2'
_NO_MODES_PAYLOAD = "mass = 1.0\n"


@pytest.mark.parametrize(("text", "component", "instance", "mode_set"), [
    # the hub held at node 1 (24 DOFs): the 24th loaded mode was dropped (23 listed)
    (_base(), "hub", "hub", "loaded"),
    # arm1 held at its joint but its free z axis: 12 flexible modes, 11 listed
    (_base(), "arm", "arm1", "fixed"),
    # a payload appended in the synthesis only: the fixed spectrum of `modes` leaves it out
    # (criterion folded it in: another eigenproblem under the same label)
    (_base(_NO_MODES_PAYLOAD, _NO_MODES_PAYLOAD + "in_modes = false\n"), "arm", "arm1",
     "fixed"),
], ids=["loaded-every-mode", "fixed-every-mode", "fixed-payload-in-synthesis-only"])
def test_spectra_are_those_of_cmsgen_modes(write_toml, text, component, instance, mode_set):
    s = load_structure(write_toml(text))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        (c,) = local_deformation(s, n_modes=200)
        ref = component_modes(with_mode_sets(s, {component: f"{mode_set}:all"}), component,
                              mode_set).sets[mode_set]
    got = c.loaded_spectrum_hz if instance == c.instance else c.appendage_spectra_hz[instance]
    np.testing.assert_allclose(got, ref, rtol=1e-7)


_HUB = 'length = 2.0, elements = 4'


@pytest.mark.parametrize(("hub_length", "arm_length", "hub_normal", "compared", "level",
                          "normal"), [
    # a short hub, a long arm: low local deformation (rho 2.96); the fixed set recommended
    # before holds the arm's joint still in every mode (check's own advice): constraint
    ("0.5", "6.0", "6", 12, "low", 6),
    ("0.5", "1.0", "6", 12, "medium", 6),
    ("2.0", "1.0", "6", 12, "high", 12),
    # 0 normal modes: twice the 6 compared (it said 0 and "about twice as many")
    ("2.0", "1.0", "0", 6, "high", 12),
    # every mode: all (it said 24, a hard-coded 12 x 2)
    ("2.0", "1.0", '"all"', 12, "high", "all"),
    # twice 10 is more than the 19 normal modes of the hub's constraint set: all
    ("2.0", "1.0", "10", 12, "high", "all"),
], ids=["low", "medium", "high", "high-none-kept", "high-all-kept", "high-beyond-the-set"])
def test_recommendation_for_a_component_with_appendages(write_toml, hub_length, arm_length,
                                                        hub_normal, compared, level, normal):
    text = _base(_ARM, _ARM.replace("1.0", arm_length)).replace(
        _HUB, _HUB.replace("2.0", hub_length)).replace("normal = 6", f"normal = {hub_normal}")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        (c,) = local_deformation(load_structure(write_toml(text)), n_modes=compared)
    assert (c.level, c.recommended_set, c.recommended_normal) == (level, "constraint", normal)


def test_a_component_without_flexible_modes_is_reported_not_an_error(tmp_path):
    """A component exported with normal = 0 (boundary DOFs only): criterion stopped with
    "n_modes: expected 1 … 0, got 1"; now a warning names it and it is left out."""
    from cmsgen.api.export_component import export_component
    from cmsgen.errors import NumericalWarning

    fixed = _base('set = "fixed", normal = 4', 'set = "fixed", normal = 0').replace(
        'free_axes = ["z"]\n', "")
    (tmp_path / "s.toml").write_text(fixed)
    export_component(tmp_path / "s.toml", "arm", tmp_path / "exp")
    arm = _ARM + ', material = "al", section = "tube" }\nmodes = { set = "fixed", normal = 4 }'
    given = _base(arm, 'fe = { stiffness = "exp/arm_K.mtx", mass = "exp/arm_M.mtx", '
                  'nodes = "exp/arm_nodes.csv", boundary = [1] }\nmodes = { set = "given" }',
                  cut_payload=True).replace('free_axes = ["z"]\n', "")
    (tmp_path / "g.toml").write_text(given)
    with pytest.warns(NumericalWarning, match=r"no flexible mode .* in arm1: left out"):
        assert local_deformation(load_structure(tmp_path / "g.toml")) == []


@pytest.mark.parametrize("n_modes", [50, 10_000], ids=["some", "every"])
def test_every_mode_of_a_lanczos_sized_component(monkeypatch, n_modes):
    """Above the dense limit Lanczos gives N − 2 pairs, less the gap it needs: asking every
    mode of a 1,560-DOF component exited 1 ("no spectral gap found"). The dense limit is
    lowered so that a 240-DOF free chain takes the Lanczos path; its spectrum is eigh's."""
    import scipy.linalg as sla
    import scipy.sparse as sp

    import cmsgen.synthesis.criterion as criterion
    from cmsgen.fe.model import FEModel

    monkeypatch.setattr(criterion, "DENSE_LIMIT", 200)
    n = 40
    k1 = sp.diags([-np.ones(n - 1), 2.0 * np.ones(n), -np.ones(n - 1)], [-1, 0, 1]) * 1e4
    k = sp.kron(k1, sp.identity(6)).tocsr()                   # 6 identical chains, 240 DOFs
    m = sp.kron(sp.diags(np.linspace(1.0, 2.0, n)), sp.identity(6)).tocsr()
    fe = FEModel(k, m, np.arange(1, n + 1), np.zeros((n, 3)))
    got = criterion.spectrum_hz(fe, None, np.arange(0), n_modes)
    ref = np.sqrt(sla.eigh(k.toarray(), m.toarray(), eigvals_only=True)) / (2 * np.pi)
    assert got.size == min(n_modes, 240 - 2 - 6)
    np.testing.assert_allclose(got, ref[:got.size], rtol=1e-9)
