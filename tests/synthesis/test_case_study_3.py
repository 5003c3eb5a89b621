"""Case study III analogue (Tables VII-26, VII-27, VII-29, VII-30) on the bundled
platform_with_panels model (four panels on two joints), and the thesis's two-panel structure
platform_two_panels: the pattern of the thesis, against the global FE model."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from cmsgen.analysis.eigen import eigensolve
from cmsgen.assembly.global_fe import assemble_global
from cmsgen.model.component_def import ModeSpec
from cmsgen.model.loader import load_structure
from cmsgen.synthesis import reduced_eigen, synthesise

from structures import MODELS

N_FLEX = 30


def _load(name: str):
    s = load_structure(MODELS / name)
    g = assemble_global(s)
    return s, eigensolve(g.stiffness, g.mass, 6 + N_FLEX).frequencies_hz[6:]


@pytest.fixture(scope="module")
def platform():
    return _load("platform_with_panels.toml")


@pytest.fixture(scope="module")
def two_panels():
    return _load("platform_two_panels.toml")


def _errors(s, fe, set_, normal, component_modes=30):
    comps = dict(s.components)
    comps["platform"] = dataclasses.replace(comps["platform"], modes=ModeSpec(set_, normal))
    rm = synthesise(dataclasses.replace(s, components=comps))
    f = reduced_eigen(rm).frequencies_hz
    assert rm.n_rigid == 6 and np.all(f[:6] < 1e-3)
    # the platform's component modes (30 in the thesis's sets) plus its rigid-body ones
    assert rm.blocks["platform"].mode_set.n_modes == 6 + component_modes
    return 100.0 * (f[6:6 + N_FLEX] - fe) / fe


@pytest.mark.parametrize(("set_", "normal"), [("constraint", 18), ("redundant", 24)],
                         ids=["constraint-12+18", "redundant-6+24"])
def test_static_mode_sets_are_accurate_on_the_first_30_flexible_modes(platform, set_, normal):
    s, fe = platform
    err = _errors(s, fe, set_, normal)
    assert np.all(err > -1e-6)                      # Rayleigh-Ritz: never below FE
    # the acceptance: at most 0.3 % on modes 7-36 (0.38-24.1 Hz); measured 0.112 %
    # for 12 + 18 and 0.087 % for 6 + 24
    assert np.abs(err).max() <= 0.3


@pytest.mark.parametrize("set_", ["free", "fixed"])
def test_normal_mode_sets_miss_the_local_deformation(platform, set_):
    s, fe = platform
    err = _errors(s, fe, set_, 30)
    assert err.max() > 50.0                         # tens of percent, Tables VII-26/27
    assert np.count_nonzero(err > 10.0) >= 5


@pytest.mark.parametrize(("set_", "normal"), [("constraint", 18), ("redundant", 24)],
                         ids=["constraint-12+18", "redundant-6+24"])
def test_two_panels_accurate_below_27_hz(two_panels, set_, normal):
    """The thesis's structure: its 21 flexible modes below 27 Hz (modes 7-27) within 0.25 %
    (measured 0.196 % for 12 + 18, 0.168 % for 6 + 24)."""
    s, fe = two_panels
    err = _errors(s, fe, set_, normal)
    assert np.all(err > -1e-6)
    assert np.abs(err[:21]).max() < 0.25
    assert np.abs(err).max() < 6.0                  # modes 28-36 (31-47 Hz): measured 4.5 %


def test_two_panels_modes_28_to_30_converge_slowly_with_platform_modes(two_panels):
    """docs/case-study-3.md: with two panels, the platform modes from 31 Hz (modes 28-30)
    need far more than 18 platform modes, and the Ritz bound holds."""
    s, fe = two_panels
    e18, e120 = (_errors(s, fe, "constraint", n, component_modes=12 + n) for n in (18, 120))
    assert np.all(e120 > -1e-6) and np.all(e120 <= e18 + 1e-9)   # nested bases: monotone
    assert np.abs(e18[21:24]).max() > 1.0                       # measured 4.0 %
    assert np.abs(e120[21:24]).max() < np.abs(e18[21:24]).max() / 2
