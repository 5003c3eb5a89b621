"""What an FE model's own data resolve as zero (:mod:`cmsgen.fe.zero_energy`): a file's
limited digits perturb K's null space, and every eigen-analysis — ``check``, ``fe-eig``,
``eig`` — must call the same modes rigid."""

from __future__ import annotations

import shutil

import numpy as np
import pytest
import scipy.io as sio
import scipy.linalg as sla

from cmsgen.analysis.zero_modes import RIGID_HZ, rigid_eigenvalue
from cmsgen.api.eig import eig
from cmsgen.api.fe import check, fe_eig
from cmsgen.errors import IndefiniteError
from cmsgen.fe import zero_energy
from cmsgen.fe.io import load_imported
from cmsgen.fe.model import FEModel
from cmsgen.fe.zero_energy import DOUBLE, SINGLE, data_precision, data_zero_bound

from structures import MODELS

FRAME = MODELS / "imported_frame"


def _frame(tmp_path, digits: str | None):
    """The bundled imported frame, its K and M rounded to single precision (``"single"``) or
    kept (None), as a structure file in tmp_path."""
    for name in ("K", "M"):
        a = sio.mmread(FRAME / f"{name}.mtx").tocsr()
        if digits == "single":
            a = a.astype(np.float32).astype(float)
        sio.mmwrite(tmp_path / f"{name}.mtx", a, symmetry="symmetric", precision=17)
    shutil.copy(FRAME / "nodes.csv", tmp_path / "nodes.csv")
    shutil.copy(FRAME / "imported_frame.toml", tmp_path / "s.toml")
    return tmp_path / "s.toml"


def _fe(path) -> FEModel:
    """The imported FE model, its precision that of the files (float32 values: single)."""
    return load_imported({"stiffness": "K.mtx", "mass": "M.mtx", "nodes": "nodes.csv"},
                         path.parent, "component.frame.fe")


@pytest.mark.parametrize("digits", [None, "single"], ids=["double", "single"])
def test_the_bound_holds_the_rigid_eigenvalues_and_no_flexible_one(tmp_path, digits):
    """Oracle: dense eigh of (K, M). Single precision puts the six rigid eigenvalues at
    |λ| ~ 0.1 rad²/s², above the solve's round-off; λ_d holds them and stays 1e4 below the
    first flexible one. Written with 17 digits, λ_d lies below the 1e-3 Hz cut-off, so it
    changes nothing."""
    fe = _fe(_frame(tmp_path, digits))
    lam = sla.eigh(fe.stiffness.toarray(), fe.mass.toarray(), eigvals_only=True)
    bound = data_zero_bound(fe)
    if digits is None:             # the solve's own round-off (1e-8) decides there
        assert bound < rigid_eigenvalue(RIGID_HZ)
    else:
        assert 1e-2 < np.abs(lam[:6]).max() <= bound < 1e-4 * lam[6]


@pytest.mark.parametrize(("values", "u"), [
    (np.array([0.1, 2.0 / 3.0, -7.25e9]), DOUBLE),
    (np.float32([0.1, 2.0 / 3.0, -7.25e9]).astype(float), SINGLE),
    (np.array([1.234567e3, -2.5e-7, 9.999999e12]), 5e-7),
    # short decimals are float32 numbers too, so no sign of single precision: the decimal
    # rule (3 digits); only values that are not short decimals show float32 storage
    (np.array([1.5, -2.25]), 0.005),
    (np.array([0.1, 0.25, -30.0]), 0.05),                    # one or two digits
    (np.array([1.23456789012e-3, 5.0]), 5e-12),
    (np.array([1.234567890123e-3, 5.0]), DOUBLE),            # beyond 12 digits
    (np.zeros(3), DOUBLE),
], ids=["double", "float32", "7-digits", "binary-fractions", "2-digits", "12-digits",
        "13-digits", "empty"])
def test_data_precision(values, u):
    assert data_precision(values) == u


def test_a_spring_to_ground_stays_flexible(tmp_path):
    """A soft spring (1e3 N/m to ground at one node, 0.83 Hz) on the single-precision frame
    is no rounding: its Ritz vector's residual (9e-7) is above what single precision
    explains, so λ_d comes from the five others, above their eigenvalues and below its
    (27 rad²/s²; oracle: dense eigh)."""
    fe = _fe(_frame(tmp_path, "single"))
    k = fe.stiffness.tolil()
    k[0, 0] += 1e3
    sprung = FEModel(k.tocsr(), fe.mass, fe.node_ids, fe.coords, precision=fe.precision)
    lam = sla.eigh(sprung.stiffness.toarray(), sprung.mass.toarray(), eigvals_only=True)
    assert 5.0 < lam[5] < 50.0 and np.abs(lam[:5]).max() < 1.0
    assert np.abs(lam[:5]).max() <= data_zero_bound(sprung) < lam[5]


def test_every_command_calls_the_single_precision_rigid_modes_rigid(tmp_path):
    """check, fe-eig and eig (model D, with --compare-fe) agree: six rigid-body modes, and
    flexible frequencies within single precision (1e-6) of the double-precision frame."""
    for sub in ("s", "d"):
        (tmp_path / sub).mkdir()
    single, double = _frame(tmp_path / "s", "single"), _frame(tmp_path / "d", None)
    rep = check(single)
    assert rep.global_check.n_zero == 6 and rep.global_check.n_negative == 0
    ref = fe_eig(double, 12).result.frequencies_hz
    got = fe_eig(single, 12).result.frequencies_hz
    assert np.all(got[:6] == 0.0) and np.all(got[6:] > 0.0)
    np.testing.assert_allclose(got[6:], ref[6:], rtol=1e-6)
    r = eig(single, 12, compare_fe=True)
    assert r.n_rigid == 6 and np.all(r.fe_hz[:6] == 0.0)
    np.testing.assert_allclose(r.cms_hz[6:], ref[6:], rtol=1e-6)


def test_without_the_bound_the_single_precision_frame_is_called_indefinite(tmp_path,
                                                                          monkeypatch):
    """The negative control: the solve's round-off bound alone refuses the same file."""
    single = _frame(tmp_path, "single")
    monkeypatch.setattr(zero_energy, "rigid_residuals", lambda k, y: np.ones(y.shape[1]))
    with pytest.raises(IndefiniteError):
        fe_eig(single, 12)


@pytest.mark.parametrize("k_spring", [50.0, 500.0], ids=["50-N-m", "500-N-m"])
def test_a_soft_spring_on_double_data_is_flexible_in_every_command(tmp_path, k_spring):
    """A free 4 m tube (10 elements) imported in full digits with a soft spring to ground
    at node 6 uz: 50 N/m leaves a Ritz residual of 7.5e-8 ‖K‖₁, below the single-precision
    floor the data bound had for double data, so fe-eig called its 0.40 Hz mode rigid while
    eig counted 5 rigid-body modes; the floor for double data is now 1e-10 (oracle: dense
    eigh, 5 zeros then the spring)."""
    from cmsgen.fe.generators import build_generated
    from cmsgen.fe.io import write_matrix_market, write_nodes

    fe = build_generated({"generator": "beam", "length": 4.0, "elements": 10,
                          "direction": [1.0, 0.3, 0.2],
                          "material": {"E": 7e10, "rho": 2700.0, "nu": 0.3},
                          "section": {"type": "circular_tube", "outer_diameter": 0.08,
                                      "thickness": 0.003}}, "b")
    k = fe.stiffness.tolil()
    k[6 * 5 + 2, 6 * 5 + 2] += k_spring
    write_matrix_market(tmp_path / "K.mtx", k.tocsr())
    write_matrix_market(tmp_path / "M.mtx", fe.mass)
    write_nodes(tmp_path / "n.csv", fe.node_ids, fe.coords)
    path = tmp_path / "s.toml"
    path.write_text('name = "b"\nroot = "b"\n[component.b]\nfe = { stiffness = "K.mtx", '
                    'mass = "M.mtx", nodes = "n.csv" }\nmodes = { set = "free", normal = 12 }\n')
    lam = sla.eigh(k.toarray(), fe.mass.toarray(), eigvals_only=True)[:7]
    spring_hz = np.sqrt(lam[5]) / (2 * np.pi)
    assert np.abs(lam[:5]).max() < 1e-3 < lam[5]
    fe_hz = np.asarray(fe_eig(path, 8).result.frequencies_hz)
    rep = eig(path, 8)
    for hz in (fe_hz, np.asarray(rep.cms_hz)):
        assert np.all(hz[:5] == 0.0)
        assert hz[5] == pytest.approx(spring_hz, rel=1e-8)
    assert rep.n_rigid == 5


@pytest.mark.parametrize("k_spring, spring_hz", [(1e2, 0.6849), (1e3, 2.1658), (1e5, 21.648)],
                         ids=["100-N-m", "1e3-N-m", "1e5-N-m"])
def test_a_spring_on_a_round_valued_full_digit_file_stays_flexible(tmp_path, k_spring,
                                                                    spring_hz):
    """A 2 m Euler–Bernoulli beam of 6 elements, E = 70e9, A = 1e-3: K's values are round
    (2.1e8, 6.804e6), which the values-only precision took for text of few digits (K[0,0] =
    2.101e8: u = 5e-4; 2.10001e8: 5e-6) and so called the spring to ground at node 1 ux rigid
    (6 zeros; 2.17 Hz and 21.6 Hz lost). Written with 17 digits, the file is full precision:
    5 zeros, then the spring (oracle: dense eigh)."""
    from cmsgen.fe.generators import build_generated
    from cmsgen.fe.io import write_matrix_market, write_nodes

    fe = build_generated({"generator": "beam", "length": 2.0, "elements": 6,
                          "theory": "euler-bernoulli",
                          "material": {"E": 7e10, "rho": 2700.0, "nu": 0.4},   # G = 25e9
                          "section": {"type": "general", "A": 1e-3, "Iy": 2e-7, "Iz": 3e-7,
                                      "J": 4e-7}}, "b")
    k = fe.stiffness.copy()
    # the exact round values (the assembly leaves 1e-9 of cancellation where they are 0)
    k.data = np.array([float(f"{v:.12g}") if abs(v) > 1.0 else 0.0 for v in k.data])
    k.eliminate_zeros()
    k = k.tolil()
    k[0, 0] += k_spring
    assert data_precision(k.tocsr().data) > DOUBLE      # what the values alone suggest
    write_matrix_market(tmp_path / "K.mtx", k.tocsr())
    write_matrix_market(tmp_path / "M.mtx", fe.mass)
    write_nodes(tmp_path / "n.csv", fe.node_ids, fe.coords)
    path = tmp_path / "s.toml"
    path.write_text('name = "b"\nroot = "b"\n[component.b]\nfe = { stiffness = "K.mtx", '
                    'mass = "M.mtx", nodes = "n.csv" }\nmodes = { set = "free", normal = 12 }\n')
    lam = sla.eigh(k.toarray(), fe.mass.toarray(), eigvals_only=True)[:7]
    assert np.sqrt(lam[5]) / (2 * np.pi) == pytest.approx(spring_hz, rel=1e-4)
    rep = check(path)
    assert rep.global_check.n_zero == 5
    for hz in (np.asarray(fe_eig(path, 8).result.frequencies_hz), np.asarray(eig(path, 8).cms_hz)):
        assert np.all(hz[:5] == 0.0)
        assert hz[5] == pytest.approx(np.sqrt(lam[5]) / (2 * np.pi), rel=1e-8)
    assert eig(path, 8).n_rigid == 5
