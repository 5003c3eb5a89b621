"""Frequencies where the response is unbounded: 0 Hz of a model with rigid-body modes (an
error), an undamped natural frequency (a warning); and the modal response's rigid-body modes
taken at λ = 0 exactly."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from cli.test_bad_input import BASE
from cmsgen.analysis.frf import frf_direct, frf_modal
from cmsgen.api.frf import frf
from cmsgen.errors import InputError, NumericalWarning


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
