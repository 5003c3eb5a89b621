"""``frf`` splits off the rigid-body motions that ``eig`` counts, on their energies.

Two faults of a relative-residual test ‖K r‖ / (‖K‖₁ ‖r‖) ≤ RIGID_NULL = 1e-8, which admits
energies of O(1) rad²/s² where ‖K‖₁ ≈ 1e8 (tests/structures.rounded_box_frame, g = 0.02):

* the 7-digit frame with a child beam on a free joint axis and a damper on it: the global FE's
  rigid columns had residuals ≤ 8e-9 on Ritz energies of 0.9 … 1.3 rad²/s² (the rounding, λ_d
  = 6.0), were taken as null already and not corrected; the damper holding them, the sparse
  system was solved whole with those energies: |H| at 0.05 Hz 0.114 for 0.283;
* the 17-digit frame with a 0.2856 N/m spring to ground (a 0.0302 Hz mode the data resolve,
  eig: five zero-frequency modes): the six written-down rigid motions had residuals 2e-9, and
  all six were split off, the held one as −S Sᵀ Q / ω²: −795.8 at 0.002 Hz for 3.515.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest
import scipy.io as sio
import scipy.sparse as sp

from cmsgen.api import eig
from cmsgen.api.frf import frf

from structures import rounded_box_frame, with_damped_arm

G = 0.02
U7 = 5e-7                                   # ½ 10^(1−7): the 7-digit rounding
def test_rounded_rigid_motions_held_by_a_damper_are_made_null_in_the_global_fe(tmp_path):
    """7 digits against 17, model D and global FE: within 4 u of the rounding (measured
    ≤ 2.7e-7); the global FE was 0.60 off at 0.05 Hz (0.114 for 0.283), 6 % at 0.525 Hz."""
    got = {}
    for digits in (17, 7):
        path = with_damped_arm(rounded_box_frame(tmp_path / f"d{digits}", digits, G))
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")      # the damper: rigid response not split off
            got[digits] = frf(path, ["f:1:uz", "arm:7:uy:2:45"], ["f:12:uz", "f:1:rx"],
                              0.05, 0.525, 2, compare_fe=True)
    full, rounded = got[17], got[7]
    assert np.all(np.abs(rounded.fe_values - full.fe_values) <= 4 * U7 * np.abs(full.fe_values))
    assert np.all(np.abs(rounded.values - full.values) <= 4 * U7 * np.abs(full.values))


@pytest.fixture(scope="module")
def sprung(tmp_path_factory) -> Path:
    """The 17-digit frame with a 0.2856 N/m spring to ground on uz of node 12 in K.mtx."""
    path = rounded_box_frame(tmp_path_factory.mktemp("sprung") / "d17", 17, G)
    k = sp.csr_matrix(sio.mmread(path.parent / "K.mtx"))
    k[k.shape[0] - 4, k.shape[0] - 4] += 0.2855955005608997
    sio.mmwrite(path.parent / "K.mtx", k, symmetry="symmetric", precision=17)
    return path


@pytest.mark.parametrize("modal", [None, 72, 20])
def test_a_resolved_soft_spring_to_ground_is_not_split_off(sprung, modal):
    """eig counts five zero-frequency modes and a flexible one at 0.0302 Hz; frf (direct,
    global FE, modal) splits off those five only: the dense solve of the file's own
    K(1 + ig) − ω² M to 1e-6 (measured ≤ 3.7e-7, modal; the oracle's own condition at
    0.002 Hz, ‖K‖ / ω² ≈ 1e12, allows no less), where it was −795.8 for 3.515 at 0.002 Hz."""
    hz = eig(sprung, n_modes=7).cms_hz
    assert np.count_nonzero(hz == 0.0) == 5 and abs(hz[5] - 0.0302) < 5e-5
    k = sp.csr_matrix(sio.mmread(sprung.parent / "K.mtx")).toarray()
    m = sp.csr_matrix(sio.mmread(sprung.parent / "M.mtx")).toarray()
    dof = k.shape[0] - 4
    freq = np.array([0.002, 0.006, 0.01])
    want = np.array([np.linalg.solve((1 + 1j * G) * k - (2 * np.pi * f) ** 2 * m,
                                     np.eye(k.shape[0])[dof])[dof] for f in freq])
    rep = frf(sprung, ["f:12:uz"], ["f:12:uz"], 0.002, 0.01, 3, modal=modal,
              compare_fe=modal is None)
    assert np.allclose(rep.freq_hz, freq, rtol=1e-15, atol=0.0)
    for got in (rep.values[0],) + (() if modal else (rep.fe_values[0],)):
        assert np.all(np.abs(got - want) <= 1e-6 * np.abs(want))
