"""The frequency response of a free imported component written with 7 significant digits.

Its K is null on the rigid-body motions only to the rounding of its values (‖K R‖ / ‖K‖ ‖R‖
= 4.9e-7 on this 72-DOF frame, 1.9e-3 on model D of the bundled imported frame), above the
rigid split's ``RIGID_NULL`` = 1e-8: ``frf`` refused it ('the rigid-body motions are not null
vectors of the stiffness … they are not rigid'), direct, modal and with ``--compare-fe``,
while ``eig`` counts its six rigid-body modes. The split now accepts them within the energy
``eig`` resolves as zero and makes K and D exactly null on them (Pᵀ X P).

The oracle is the same frame written with 17 digits: 7 digits round each value of K and M by
at most u = 5e-7 of itself, so to first order the response moves by at most

    |ΔH| ≤ |1 + ig| |c Z⁻¹ Pᵀ| u|K| |P Z⁻¹ Q| + ω² |c Z⁻¹| u|M| |Z⁻¹ Q|

(Z = (1 + ig) K − ω² M of the 17-digit model, P = I − S Sᵀ M: K's rounding acts on the
flexible response only, the rigid one being split off exactly). That bound is ≤ 5.5e-3 of
|H| here, so second-order terms are below 1 % of it; the measured differences are ≤ 0.29 of it.
"""

from __future__ import annotations

import json
import warnings
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg as sla
import scipy.sparse as sp

from cmsgen.analysis.frf import frf_direct, m_orthonormal
from cmsgen.analysis.rigid_energy import NullPrecision, rigid_part
from cmsgen.analysis.zero_modes import frequencies_hz, roundoff
from cmsgen.api.frf import frf
from cmsgen.assembly.global_fe import assemble_global
from cmsgen.cli.main import main
from cmsgen.errors import NumericalWarning
from cmsgen.fe.io import load_imported
from cmsgen.fe.rigid import rigid_body_modes
from cmsgen.fe.zero_energy import data_zero_bound
from cmsgen.model.loader import load_structure, parse_dof_address

from structures import rounded_box_frame

G = 0.02                                    # structural damping: D is rounded as K is
U7 = 5e-7                                   # ½ 10^(1−7)
FORCES = ["f:12:uz", "f:1:ry:2:30"]
RESPONSES = ["f:12:uz", "f:5:ux", "f:1:rx", "f:8:ry"]
SWEEP = (0.01, 300.0, 5)


@pytest.fixture(scope="module")
def files(tmp_path_factory) -> tuple[Path, Path]:
    d = tmp_path_factory.mktemp("rounded")
    return rounded_box_frame(d / "d17", 17, G), rounded_box_frame(d / "d7", 7, G)


@pytest.fixture(scope="module")
def reports(files):
    """Direct (with the global FE values) of both files, and modal (every mode) of 7 digits."""
    full, rounded = files
    kw = {"compare_fe": True}
    return (frf(full, FORCES, RESPONSES, *SWEEP, **kw), frf(rounded, FORCES, RESPONSES, *SWEEP,
                                                           **kw),
            frf(rounded, FORCES, RESPONSES, *SWEEP, modal=72))


def test_a_seven_digit_free_component_is_accepted(files, reports, capsys):
    """Refused before ('… not null vectors of the stiffness (… 4.92e-07 > 1e-08): they are
    not rigid'); the CLI exits 0 with a response."""
    assert reports[1].values.shape == (len(RESPONSES), SWEEP[2])
    assert main(["frf", str(files[1]), "--force", FORCES[0], "--response", RESPONSES[0],
                 "--fmin", "0.01", "--fmax", "300", "--points", "3", "--modal", "20",
                 "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert np.all(np.isfinite(out["responses"][0]["real"]))


def test_direct_equals_modal_and_the_global_fe(reports):
    """The three solves of the same 7-digit data agree to round-off: the rigid-body motions
    are exactly null in all of them (measured 1e-17 modal, 6e-13 FE, of the largest)."""
    _, direct, modal = reports
    scale = np.abs(direct.values).max(axis=1, keepdims=True)
    assert np.all(np.abs(modal.values - direct.values) <= 1e-12 * scale)
    assert np.all(np.abs(direct.fe_values - direct.values) <= 1e-10 * scale)


def _first_order_bound(path: Path) -> np.ndarray:
    """The module docstring's bound (p, n_f) from the 17-digit model's global FE matrices."""
    gfe = assemble_global(load_structure(path))
    k, m = gfe.stiffness.toarray(), gfe.mass.toarray()
    dofs = [parse_dof_address(":".join(f.split(":")[:3]), "f") for f in FORCES]
    q = np.vstack([gfe.selector(a).toarray() for a in dofs]).T @ np.array(
        [1.0, 2.0 * np.exp(1j * np.deg2rad(30.0))])
    c = np.vstack([gfe.selector(parse_dof_address(r, "r")).toarray() for r in RESPONSES])
    fe = load_imported({"stiffness": "K.mtx", "mass": "M.mtx", "nodes": "n.csv"},
                       path.parent, "component.f.fe")
    s = m_orthonormal(rigid_body_modes(fe.coords), m)
    p = np.eye(k.shape[0]) - s @ (m @ s).T
    sigma = np.abs(k).sum(axis=0).max() / np.abs(m).sum(axis=0).max()
    out = []
    for f in np.linspace(*SWEEP):
        w = 2.0 * np.pi * f       # Z⁻¹ = −S Sᵀ / ω² + P (Z + σ M S Sᵀ M)⁻¹ Pᵀ, exact
        z = (1.0 + 1j * G) * k - w * w * m + sigma * (m @ s) @ (m @ s).T
        zinv = -s @ s.T / w ** 2 + p @ np.linalg.solve(z, p.T)
        x, y = zinv @ q, c @ zinv
        out.append(abs(1.0 + 1j * G) * (np.abs(y @ p.T) @ (U7 * np.abs(k)) @ np.abs(p @ x))
                   + w * w * (np.abs(y) @ (U7 * np.abs(m)) @ np.abs(x)))
    return np.column_stack(out)


def test_seven_digits_are_the_full_files_response_to_their_rounding(files, reports):
    """7 digits against the 17-digit oracle, CMS and global FE: within the first-order bound
    of the rounding (module docstring; ≤ 5.5e-3 of |H|, measured ≤ 0.29 of it)."""
    full, rounded = reports[0], reports[1]
    bound = _first_order_bound(files[0])
    assert np.all(bound <= 1e-2 * np.abs(full.values))     # second order: < 1 % of it
    assert np.all(np.abs(rounded.values - full.values) <= 1.01 * bound)
    assert np.all(np.abs(rounded.fe_values - full.fe_values) <= 1.01 * bound)


def test_a_soft_spring_to_ground_is_not_rigid(files):
    """A 50 N/m spring to ground (uz of node 12) in the 7-digit K: its mode, 0.436 Hz (7.5
    rad²/s²), is above what the digits resolve as zero (λ_d = 6.0 rad²/s², 0.39 Hz; the
    rounded rigid-body modes come out at 0.17 Hz), so eig's bound calls it flexible (five
    zero-frequency modes) and so does the split: of the six motions given, the five of
    span(R)'s null sub-space are split off (made exactly null), the held one is left to the
    solve — the dense solve of Pᵀ K P − ω² M, P = I − S Sᵀ M on those five (it was refused).
    Without the spring all six are split off."""
    fe = load_imported({"stiffness": "K.mtx", "mass": "M.mtx", "nodes": "n.csv"},
                       files[1].parent, "component.f.fe")
    spring = sp.csr_matrix(([50.0], ([fe.n_dof - 4], [fe.n_dof - 4])), shape=fe.stiffness.shape)
    m, r = fe.mass.toarray(), rigid_body_modes(fe.coords)
    q, c, freq = np.eye(fe.n_dof)[-4], np.eye(fe.n_dof)[-4:-3], np.array([1.0])

    def zeros_and_precision(k: np.ndarray) -> tuple[int, NullPrecision]:
        lam = sla.eigh(k, m, eigvals_only=True)
        bound = np.full(lam.size, data_zero_bound(fe))
        return (int(np.sum(frequencies_hz(lam, bound=bound) == 0.0)),
                NullPrecision(lambda v: np.maximum(roundoff(k, v), data_zero_bound(fe))))

    free = fe.stiffness.toarray()
    zeros, precision = zeros_and_precision(free)
    assert zeros == 6 == rigid_part(free, None, m, r, precision).basis.shape[1]
    assert np.all(np.isfinite(frf_direct(free, m, q, c, freq, rigid=r, precision=precision)))
    held = (fe.stiffness + spring).toarray()
    zeros, precision = zeros_and_precision(held)
    part = rigid_part(held, None, m, r, precision)
    assert zeros == 5 == part.basis.shape[1] and part.rounded
    s = m_orthonormal(part.basis, m)
    p = np.eye(fe.n_dof) - s @ (m @ s).T
    w2 = (2.0 * np.pi * freq[0]) ** 2
    want = c @ np.linalg.solve(p.T @ held @ p - w2 * m, q)
    got = frf_direct(held, m, q, c, freq, rigid=r, precision=precision)[:, 0]
    assert np.all(np.abs(got - want) <= 1e-10 * np.abs(want))


def test_five_digits_compare_fe_checks_resonance_with_the_data_bound(tmp_path):
    """--compare-fe checks the global FE model's undamped natural frequencies with what its
    data resolve as zero: 5 digits put its rigid-body eigenvalues at −444 rad²/s² (λ_d = 1777),
    which it refused as 'not positive semi-definite' (the 7-digit bundled frame, −0.183)."""
    path = rounded_box_frame(tmp_path / "d5", 5, G)
    with pytest.warns(NumericalWarning, match="expected 6 zero-frequency modes"):
        got = frf(path, FORCES[:1], RESPONSES[:1], 0.01, 300.0, 3, compare_fe=True)
    assert np.all(np.abs(got.fe_values - got.values) <= 1e-10 * np.abs(got.values))


def test_a_damper_to_ground_on_the_seven_digit_frame(tmp_path):
    """A damper to ground (uz of node 12, c = 50) holds the rigid-body motions: model D is
    solved whole in exact-null coordinates, the sparse global FE with K and D made null on
    them and their block formed exactly (analysis.rigid_split.held_extension). At 1e-4 Hz the
    FE values were 0.9999 off model D's (K's rounding, ±1 rad²/s² on the rigid motions, over
    ω² = 4e-7), then, solved whole with K and D made null, 3.5e-7 (uz) and 2e-5 (rx) of each
    response's largest (K's round-off along them over ω²: 6.7e-4 on rx of the 17-digit file);
    now 3.3e-16 and 2.1e-12, without the warning that they are not split off."""
    path = rounded_box_frame(tmp_path / "d7", 7, G)
    path.write_text(path.read_text().replace(
        f"structural = {G} }}",
        f'structural = {G}, dampers = [{{ node_a = 12, dof = "uz", c = 50.0 }}] }}'))
    with warnings.catch_warnings():
        warnings.simplefilter("error", NumericalWarning)
        got = frf(path, FORCES[:1], ["f:12:uz", "f:1:rx"], 1e-4, 300.0, 4, compare_fe=True)
        modal = frf(path, FORCES[:1], ["f:12:uz", "f:1:rx"], 1e-4, 300.0, 4, modal=72)
    scale = np.abs(got.values).max(axis=1, keepdims=True)
    assert np.all(np.abs(modal.values - got.values) <= 1e-12 * scale)
    assert np.all(np.abs(got.fe_values - got.values) <= 1e-10 * scale)
