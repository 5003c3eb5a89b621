"""A component read from text of 7 or 6 significant digits: its rigid-body modes are
rigid-body modes for the mode sets, model D, the modal state space and the criterion, as
``cmsgen check`` and every eigen-analysis count them (:mod:`cmsgen.fe.zero_energy`).

The rounding of the stored values leaves K Φ_r at 2.7e-8 (7 digits) and 5.4e-7 (6 digits)
of ‖K‖ ‖Φ_r‖: above the 1e-8 of the strain-free test, the free set kept 4 (or 0) rigid-body
modes and two rigid motions as 'normal' modes at 0.18 Hz; projected onto modes whose
stiffness is 1e4 times smaller than K's, the same rounding couples the rigid and the
flexible coordinates of model D (a strain of 1.9e-3, which the modal state space refused)
and gave the criterion a negative eigenvalue. Zeroing model D's rigid stiffness rows instead
made a constraint-set tree indefinite (−3.3e7 rad²/s²): they are kept, and the modal basis
accepts a rigid column whose energy is within eig's zero bound."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.io as sio

from cmsgen.api import criterion, eig, fe_eig, state_space
from cmsgen.model.loader import load_structure
from cmsgen.synthesis import synthesise

from structures import MODELS

FRAME = MODELS / "imported_frame"
ARM = ('fe = { generator = "beam", length = 3.0, elements = 6, material = { E = 7e10, '
       'rho = 2700.0, nu = 0.3 }, section = { type = "circular_tube", outer_diameter = 0.05, '
       'thickness = 0.002 } }')


def _frame(folder, digits: int | None, set_: str = "free", arm: bool = False):
    for name in ("K", "M"):
        a = sio.mmread(FRAME / f"{name}.mtx").tocsr()
        if digits is None:
            (folder / f"{name}.mtx").write_text((FRAME / f"{name}.mtx").read_text())
        else:
            sio.mmwrite(folder / f"{name}.mtx", a, symmetry="symmetric", precision=digits)
    (folder / "nodes.csv").write_text((FRAME / "nodes.csv").read_text())
    text = (f'name = "frame"\nroot = "frame"\n[component.frame]\nfe = {{ stiffness = "K.mtx", '
            f'mass = "M.mtx", nodes = "nodes.csv" }}\nmodes = {{ set = "{set_}", normal = 12 }}\n')
    if arm:
        text += (f'[component.arm]\n{ARM}\nmodes = {{ set = "fixed", normal = 4 }}\n'
                 '[[attach]]\nname = "arm"\ncomponent = "arm"\nparent = "frame"\n'
                 'parent_node = 101\nnode = 1\n')
    path = folder / "s.toml"
    path.write_text(text)
    return path


@pytest.fixture(scope="module")
def exact(tmp_path_factory):
    d = tmp_path_factory.mktemp("exact")
    return None, criterion(_frame(d, None, "constraint", arm=True), 3)[0].loaded_hz


@pytest.mark.parametrize("digits", [7, 6], ids=["7-digits", "6-digits"])
@pytest.mark.parametrize("set_", ["free", "constraint"])
def test_rounded_text_keeps_its_six_rigid_body_modes(tmp_path, exact, digits, set_):
    path = _frame(tmp_path, digits, set_)
    model = synthesise(load_structure(path))
    assert model.blocks["frame"].mode_set.n_rigid == 6
    hz = np.asarray(eig(path, 14).cms_hz)
    assert np.all(hz[:6] == 0.0) and np.all(hz[6:] > 40.0)
    if set_ == "free":     # the root's own lowest modes: the global FE of the same file
        ref = np.asarray(fe_eig(path, 14).result.frequencies_hz)
        assert np.all(ref[:6] == 0.0)
        # the free set deflates the exact rigid-body modes, the global solve the rounded
        # data's near-zero modes: their flexible modes differ at second order, 1.1e-9
        # measured at 6 digits
        np.testing.assert_allclose(hz[6:], ref[6:], rtol=1e-8)
    # the rigid-body coordinates are strain-free in model D: the modal form is built
    ss = state_space(path, ["frame:101:ux"], ["frame:101:ux"], form="modal")
    assert ss.system.nstates == 2 * model.n_dof


@pytest.mark.parametrize("digits", [7, 6], ids=["7-digits", "6-digits"])
def test_rounded_text_gives_the_criterion_of_the_exact_file(tmp_path, exact, digits):
    got = criterion(_frame(tmp_path, digits, "constraint", arm=True), 3)[0].loaded_hz
    # the data's own perturbation of the spectrum: ≤ 100 u (u = ½ 10^(1−d)); 2e-5 measured
    # at 7 digits
    assert abs(got / exact[1] - 1.0) <= 100 * 0.5 * 10.0 ** (1 - digits)


@pytest.mark.parametrize("digits", [7, 6], ids=["7-digits", "6-digits"])
def test_rounded_text_in_a_tree_gives_the_exact_files_spectrum(tmp_path, digits):
    d0, d1 = tmp_path / "exact", tmp_path / "rounded"
    d0.mkdir()
    d1.mkdir()
    p0 = _frame(d0, None, "constraint", arm=True)
    p1 = _frame(d1, digits, "constraint", arm=True)
    ref, got = (np.asarray(eig(p, 16).cms_hz) for p in (p0, p1))
    assert np.all(got[:6] == 0.0) and np.all(ref[:6] == 0.0)
    # the rounding moves model D's spectrum as much as it moves the global FE model's (the
    # oracle of what the data resolve): 5.3e-5 against the FE's 6.0e-5 at 7 digits, 1.3e-4
    # against 1.4e-4 at 6
    fe0, fe1 = (np.asarray(fe_eig(p, 16).result.frequencies_hz)[6:] for p in (p0, p1))
    moved = float(np.abs(fe1 / fe0 - 1.0).max())
    assert 0.0 < moved and float(np.abs(got[6:] / ref[6:] - 1.0).max()) <= 1.5 * moved
