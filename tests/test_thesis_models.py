"""The structure files of ``models/thesis`` (chapter VII's case studies) against the thesis.

Every file loads and passes ``check``; a few cheap tables are recomputed the way
``docs/scripts/thesis_tables.py`` does and compared with the transcribed tables
(``tests/data/thesis``). The tolerances are the targets of the reproduction (issue 15,
``models/thesis/README.md``): a mode-set table's largest error within a factor two of the
thesis's (and not far below it: a payload folded into the modes makes method I exact, and
that would be the wrong model), the criterion's classes of Table VII-18.
"""

from __future__ import annotations

import numpy as np
import pytest

from cmsgen.api import check, component_modes, criterion, eig
from cmsgen.api.fe import fe_eig
from cmsgen.model.loader import load_structure
from thesis_tables import load_table

from structures import MODELS

THESIS = MODELS / "thesis"
FILES = sorted(THESIS.glob("*.toml"))


def test_there_is_a_file_per_case_study():
    names = {p.stem for p in FILES}
    assert {"case_study_1_spaceframe", "case_study_1_beam", "case_study_2", "case_study_3",
            "case_study_4", "case_study_5"} <= names


@pytest.mark.parametrize("path", FILES, ids=[p.stem for p in FILES])
def test_loads_and_checks(path):
    rep = check(path)             # raises on an indefinite or mechanism model
    g = rep.global_check
    assert g is not None and g.n_negative == 0 and g.n_zero == g.allowed
    assert g.allowed == (0 if rep.structure.clamped else 6)


def _errors(table: str, path, sets: dict[str, str]) -> tuple[np.ndarray, np.ndarray]:
    """cmsgen's and the thesis's method errors (percent), flexible modes only."""
    t = load_table(table)
    rep = eig(path, t["mode"].size, compare_fe=True, mode_sets=sets)
    fe, cms = np.asarray(rep.fe_hz), np.asarray(rep.cms_hz)
    keep = np.isfinite(t["difference_pct"])
    return 100 * (cms - fe)[keep] / fe[keep], t["difference_pct"][keep]


@pytest.mark.parametrize(("table", "file", "sets"), [
    ("VII-3", "case_study_1_beam", {}),
    ("VII-9", "case_study_1_beam_inertia", {}),
], ids=["VII-3", "VII-9"])
def test_free_interface_error_of_the_loaded_beam(table, file, sets):
    """Method I on the payload-loaded beam: the payload appended in the synthesis only
    (``in_modes = false``) gives the thesis's local-deformation error, its largest value
    within a factor 2 either way (the issue's target; folding the payload into the modes
    gives ≤ 1e-6 %, which fails the lower bound)."""
    ours, theirs = _errors(table, THESIS / f"{file}.toml", sets)
    big_ours, big_theirs = np.abs(ours).max(), np.abs(theirs).max()
    assert big_theirs / 2 <= big_ours <= 2 * big_theirs
    # method I errs from above (Rayleigh–Ritz bound): every error ≥ −round-off
    assert ours.min() > -1e-6


def test_the_loaded_beam_fe_spectrum_matches_table_vii_3():
    """The global FE model with the 16 kg payload against the thesis's ANSYS column: the
    beam was fitted to Table VII-2 within 0.2 %; the payload adds no new parameter, so the
    loaded spectrum must follow within the 2 % target."""
    t = load_table("VII-3")
    rep = eig(THESIS / "case_study_1_beam.toml", 30, compare_fe=True)
    d = 100 * (np.asarray(rep.fe_hz) - t["fem_hz"]) / t["fem_hz"]
    assert np.abs(d).max() < 2.0


def test_appendage_spectrum_table_vii_20():
    """The panel cantilevered at its joint (Table VII-20; its frequencies fixed the panel's
    length and radius of gyration): first 11 modes within 0.2 % (fit residual 0.03 %,
    mesh error of 24 elements on the 11th mode ≈ 0.1 %)."""
    ref = load_table("VII-20")["freq_hz"][:11]
    rep = component_modes(THESIS / "case_study_2_panel_E9.toml", "panel", "fixed", 11)
    assert np.allclose(rep.sets["fixed"], ref, rtol=2e-3)


def test_criterion_classes_of_table_vii_18():
    """``cmsgen criterion`` on the five files of case study II gives the thesis's
    High/Medium/Low degrees of local deformation (Table VII-18)."""
    t = load_table("VII-18")
    files = ["case_study_2", "case_study_2_panel_E9", "case_study_2_panel_E8",
             "case_study_2_platform_E11", "case_study_2_panel_rho2700"]
    got = [criterion(THESIS / f"{f}.toml")[0].level.capitalize() for f in files]
    assert got == list(t["degree_of_local_deformation"])


def test_local_axial_mode_of_the_loaded_space_frame_table_vii_4():
    """The 16 kg payload on the space frame's tip cross-members: the global FE model's
    mode 5 (the payload's axial local mode, to whose frequency the cross-members'
    stiffness was fitted) within 1 % of Table VII-4's ANSYS value, and method I with 40
    free-interface modes errs on it by the thesis's order (largest error within a factor
    2 either way of its 4.84 %): folded into the modes, the payload would give ≈ 0 %."""
    t = load_table("VII-4")
    rep = eig(THESIS / "case_study_1_spaceframe.toml", 30, compare_fe=True)
    fe, cms = np.asarray(rep.fe_hz), np.asarray(rep.cms_hz)
    assert abs(fe[4] / t["fem_hz"][4] - 1) < 0.01
    big, theirs = np.abs(100 * (cms - fe) / fe).max(), np.nanmax(np.abs(t["difference_pct"]))
    assert theirs / 2 <= big <= 2 * theirs


def _fe(path, n: int) -> np.ndarray:
    """Global FE frequencies (Hz) of a structure file, rigid-body modes included."""
    return fe_eig(path, n).result.frequencies_hz


def test_the_panels_sit_on_node_71_the_thesis_interface_point():
    """Figure VII-4's "point 71, at the interface of the main structure with the appendage":
    with the generator's numbering (corner c of station s = node 4 s + c + 1) node 71 is
    corner (+y, +z) of station 17; the other panel on its −y twin 72 (readings and their
    errors: models/thesis/README.md, docs/scripts/readings.py)."""
    s = load_structure(THESIS / "case_study_3.toml")
    assert sorted(a.parent_node for a in s.attachments) == [71, 72]


def test_loaded_platform_fundamentals_table_vii_24():
    """The free platform loaded with the panels' rigid inertia (Table VII-24 = the FE column
    of VII-36): modes 7–9, the platform flexing under the panels' inertia, within the 5 %
    FE target of Table VII-25 (measured 2.2 %; the modes above are not: README)."""
    ref = load_table("VII-24")["freq_hz"][6:9]
    rep = component_modes(THESIS / "case_study_2_panel_rho2700.toml", "platform", "loaded", 3)
    assert np.allclose(rep.sets["loaded"], ref, rtol=0.05)


def test_two_panel_fundamentals_table_vii_25():
    """The free two-panel structure (Table VII-25): flexible modes 7 and 9 within the 5 %
    target (measured 1.3 % and 1.9 %; mode 8 is 5.05 %, modes 10–30 up to 40 %: README)."""
    f = _fe(THESIS / "case_study_3.toml", 9)
    ref = load_table("VII-25")["freq_hz"]
    assert np.allclose(f[[6, 8]], ref[[6, 8]], rtol=0.05)


@pytest.mark.xfail(strict=True, reason="open target: no reading of chapter VII tried meets "
                   "it (best: VII-1 3.2 %, VII-25 24 %, VII-31 34 %; models/thesis/README.md, "
                   "docs/scripts/readings.py); a pass means the README and this mark are stale")
@pytest.mark.parametrize(("table", "path", "rows", "column", "target"), [
    ("VII-1", MODELS / "spaceframe_cantilever.toml", slice(0, 30), "freq_hz", 2.0),
    ("VII-25", THESIS / "case_study_3.toml", slice(6, 30), "freq_hz", 5.0),
    ("VII-31", THESIS / "case_study_4.toml", slice(0, 30), "fem_hz", 5.0),
], ids=["VII-1", "VII-25", "VII-31"])
def test_fe_spectrum_targets_not_met(table, path, rows, column, target):
    """Issue 15's FE-spectrum targets that stay open, kept as strict expected failures."""
    f = _fe(path, 30)[rows]
    ref = load_table(table)[column][rows]
    assert np.abs(100 * (f - ref) / ref).max() <= target
