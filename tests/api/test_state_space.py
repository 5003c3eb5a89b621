"""``cmsgen ss`` on structure files against independent routes: eig, frf, sweep, model D."""

from __future__ import annotations

import json

import numpy as np
import pytest
import scipy.linalg as sla

from cmsgen import api
from cmsgen.api import state_space
from cmsgen.cli.main import main
from cmsgen.errors import InputError
from cmsgen.export.statespace.first_order import read_ss
from cmsgen.export.statespace.structure_ss import signal_rows
from roundoff import eigenvalue_bounds, state_matrix_bounds

from structures import MODELS, two_beam_toml

PANELS = MODELS / "platform_with_panels.toml"
DAMPED = """
[component.b.damping]
dampers = [{ node_a = 11, dof = "uz", c = 40.0 }, { node_a = 6, dof = "uy", c = 15.0 }]
"""


@pytest.fixture(scope="module")
def joint_file(tmp_path_factory):
    p = tmp_path_factory.mktemp("ss") / "two_beams.toml"
    p.write_text(two_beam_toml(free_axes='["x"]', extra=DAMPED))
    return p


@pytest.fixture(scope="module")
def hinged_panels(tmp_path_factory):
    """The platform with panels, panel_left on a free hinge about its own z axis."""
    nominal = 'orientation = { sequence = "zyx", angles = [-90, 0, 0] }'
    text = PANELS.read_text()
    assert nominal in text
    p = tmp_path_factory.mktemp("ss") / "hinged.toml"
    p.write_text(text.replace(nominal, nominal + '\nfree_axes = ["z"]', 1))
    return p


def _flex_hz(a):
    """Damped frequencies (Hz) of the oscillatory eigenvalues (rigid-body modes, whose
    eigenvalues are defective zeros perturbed by ~√ε, left out)."""
    lam = np.linalg.eigvals(a)
    return np.sort(lam.imag[lam.imag > 2 * np.pi * 1e-3]) / (2 * np.pi)


def test_undamped_eigenvalues_are_cmsgen_eig():
    rep = state_space(PANELS, ["panel_left:25:uz"], ["panel_left:25:uz"], structural=False)
    m = rep.model
    ref = api.eig(PANELS, rep.model.n_dof).cms_hz
    flex = ref[ref > 1e-3]
    # cond(M) ≈ 8e11: each oscillatory eigenvalue of A is known to the bound of
    # tests/roundoff.py (forming M⁻¹K, then the non-symmetric eigensolver): 5e-9 relative on
    # the lowest modes, 2e-3 on the highest; cmsgen eig's eigh adds its own solver bound
    lam, rel = state_matrix_bounds(rep.system.A, m.mass, m.stiffness)
    lam_k, bound_k = eigenvalue_bounds(m.stiffness, m.mass, np.zeros_like(m.mass),
                                       np.zeros_like(m.mass))
    rel_k = 0.5 * bound_k[-flex.size:] / lam_k[-flex.size:]       # on ω = √λ: half
    assert lam.size == flex.size                                   # rigid: Jordan blocks
    assert np.all(np.abs(lam.real) <= rel * np.abs(lam))           # undamped: on the axis
    assert np.all(np.abs(lam.imag / (2 * np.pi) - flex) <= (rel + rel_k) * flex)
    direct = np.sqrt(np.sort(np.linalg.eigvals(np.linalg.solve(m.mass, m.stiffness)).real)
                     [-flex.size:]) / (2 * np.pi)
    err_a, err_direct = (np.abs(x - flex) / flex for x in (_flex_hz(rep.system.A), direct))
    assert err_a.max() <= 10 * err_direct.max() + 1e-12


def test_structural_damping_is_g_over_two():
    """g = 0.02 everywhere: ζ = g/2 on every mode, within each eigenvalue's bound |Δλ|/|λ|
    (tests/roundoff.py: 3e-10 on the lowest modes, 8e-4 at 1,249 Hz with cond(M) ≈ 8e11)."""
    rep = state_space(PANELS, ["panel_left:25:uz"], ["panel_left:25:uz"])
    m = rep.model
    lam, rel = state_matrix_bounds(rep.system.A, m.mass, m.stiffness)
    assert lam.size >= 70
    assert np.all(np.abs(-lam.real / np.abs(lam) - 0.01) <= rel)


@pytest.mark.parametrize("quantity", ["displacement", "velocity", "acceleration"],
                         ids=["disp", "vel", "acc"])
def test_frequency_response_equals_cmsgen_frf(joint_file, quantity):
    import control

    rep = state_space(joint_file, ["b1:11:uz"], [f"b1:6:uy:{quantity}", f"b1:11:uz:{quantity}"])
    frf = api.frf(joint_file, ["b1:11:uz"], ["b1:6:uy", "b1:11:uz"], 1.0, 60.0, 7,
                      quantity=quantity)
    got = control.frequency_response(rep.system, 2 * np.pi * frf.freq_hz).complex
    got = np.asarray(got).reshape(2, frf.freq_hz.size)
    assert np.abs(got - frf.values).max() <= 1e-6 * np.abs(frf.values).max()


def test_at_equals_sweep_of_model_d(hinged_panels):
    """--at (symbolic linearisation) against the re-oriented model D (cmsgen sweep)."""
    rep = state_space(hinged_panels, ["panel_left:z"], ["panel_left:z"], at=["panel_left:z=35"],
                      structural=False)
    sw = api.sweep(hinged_panels, "panel_left", "z", [0.0, 35.0], rep.model.n_dof).cms_hz
    flex = sw[1][sw[1] > 1e-3]
    assert not np.allclose(sw[0][sw[0] > 1e-3], flex, rtol=1e-3)     # the turn matters
    assert np.allclose(_flex_hz(rep.system.A), flex, rtol=1e-6)


def test_joint_torque_and_angle(joint_file):
    rep = state_space(joint_file, ["b1:x"], ["b1:x", "b1:x:rate"], structural=False)
    m = rep.model
    k = m.labels.index(next(lb for lb in m.labels if lb.startswith("b1:rigid")))
    n = m.n_dof
    e = np.eye(n)[:, k]
    assert np.allclose(rep.system.B[n:, 0], np.linalg.solve(m.mass, e), rtol=1e-12)
    assert np.array_equal(rep.system.C, np.vstack([np.r_[e, 0 * e], np.r_[0 * e, e]]))
    assert rep.system.output_labels == ["b1:x:angle", "b1:x:rate"]


def test_truncation(joint_file):
    rep = state_space(joint_file, ["b1:11:uz"], ["b1:11:uz"], truncate=4)
    assert rep.system.nstates == 8


BAD_ITEMS = [
    (["b1:11:uz:velocity"], ["b1:11:uz"], "inputs", "outputs only"),
    (["b1:z"], ["b1:11:uz"], "inputs", "not a free joint axis"),
    (["zz:x"], ["b1:11:uz"], "inputs", "no attachment"),
    (["b1:11:uz"], ["b1:11:uz:jerk"], "outputs", "quantity"),
    (["b1:11:uz"], ["b1:x:speed"], "outputs", "angle|rate"),
    (["b1:11:uz", "b1:11:uz"], ["b1:11:uz"], "inputs", "twice"),
    (["b1:11:uz"], [], "outputs", "at least one output"),
]
BAD_IDS = ["input-qty", "locked-axis", "no-attach", "bad-qty", "bad-joint-qty", "twice",
           "no-output"]


@pytest.mark.parametrize("inputs,outputs,key,message", BAD_ITEMS, ids=BAD_IDS)
def test_bad_items_name_the_parameter(joint_file, inputs, outputs, key, message):
    with pytest.raises(InputError) as err:
        state_space(joint_file, inputs, outputs)
    assert err.value.key == key and err.value.file is None and message in err.value.message


@pytest.mark.parametrize("inputs,outputs,key,message", BAD_ITEMS[:-1], ids=BAD_IDS[:-1])
def test_bad_items_exit_2_name_the_flag_and_write_nothing(joint_file, tmp_path, capsys, inputs,
                                                          outputs, key, message):
    argv = ["ss", str(joint_file), "-o", str(tmp_path / "m.npz")]
    for i in inputs:
        argv += ["--input", i]
    for o in outputs:
        argv += ["--output", o]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"cmsgen: error: --{key[:-1]}: ") and message in err
    assert err.count("\n") == 1
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("suffix", [".npz", ".mat"], ids=["npz", "mat"])
def test_cli_writes_abcd(joint_file, tmp_path, capsys, suffix):
    out = tmp_path / f"m{suffix}"
    assert main(["ss", str(joint_file), "-o", str(out), "--input", "b1:11:uz", "--input",
                 "b1:x", "--output", "b1:11:uz:acceleration", "--json"]) == 0
    rep = json.loads(capsys.readouterr().out)
    ref = state_space(joint_file, ["b1:11:uz", "b1:x"], ["b1:11:uz:acceleration"]).system
    assert (rep["states"], rep["inputs"], rep["outputs"]) == (ref.nstates, 2, 1)
    assert rep["files"] == [str(out)]
    back = read_ss(out)
    for name in "ABCD":
        assert np.allclose(getattr(back, name), getattr(ref, name), rtol=1e-12, atol=0)
    assert back.input_labels == ["b1:11:uz", "b1:x"]


def test_cli_bad_suffix(joint_file, tmp_path, capsys):
    assert main(["ss", str(joint_file), "-o", str(tmp_path / "m.csv"), "--input", "b1:11:uz",
                 "--output", "b1:11:uz"]) == 2
    assert "NAME.npz or NAME.mat" in capsys.readouterr().err


def test_driven_axis_acceleration_input(tmp_path):
    """−∂h/∂θ̈ (bias of the symbolic model) against −∂²T/∂q̇∂θ̇ (Hessian of its kinetic
    energy), the inertia coupling of the prescribed angle with the coordinates."""
    import casadi as ca

    from cmsgen.symbolic.linear import symbolic_model

    driven = tmp_path / "driven.toml"
    driven.write_text(two_beam_toml(free_axes="[]").replace("free_axes = []",
                                                           'driven_axes = ["z"]'))
    rep = state_space(driven, ["b1:11:uz", "b1:z:acc"], ["b1:11:uz"], structural=False)
    structure = rep.model.structure
    sym = symbolic_model(structure)
    n = sym.n_q
    x, r = ca.SX.sym("x", 2 * n), ca.SX.sym("r", 3)
    t = sym.energy(x, r)[0]
    hess = ca.Function("h", [x, r], [ca.jacobian(ca.gradient(t, x[n:]), r[1])])
    col_sym = -np.array(hess(np.zeros(2 * n), np.zeros(3))).ravel()
    col = col_sym                     # the symbolic model's coordinates are model D's
    got = rep.model.mass @ rep.system.B[n:, 1]        # M q̈ = G u: the generalised force
    assert np.abs(col).max() > 0
    assert np.abs(got - col).max() <= 1e-9 * np.abs(col).max()
    assert rep.system.input_labels == ["b1:11:uz", "b1:rot_z:acc"]      # as the FMU's r
    free = tmp_path / "free.toml"
    free.write_text(two_beam_toml(free_axes='["z"]'))
    with pytest.raises(InputError, match="not driven"):
        state_space(free, ["b1:z:acc"], ["b1:11:uz"])
    # a driven input twice, in either spelling: B had 3 columns for 2 names
    for twice in (["b1:z:acc", "b1:z:acc"], ["b1:z:acc", "b1:z:acceleration"]):
        with pytest.raises(InputError, match=r"given twice: b1:rot_z:acc"):
            state_space(driven, [*twice, "b1:11:uz"], ["b1:11:uz"])


# --- the modal form (--form modal) ------------------------------------------------------

EPS = np.finfo(float).eps
TORQUES = ["platform:1:rx", "platform:1:ry", "platform:1:rz"]
COLLOCATED = TORQUES + [f"{t}:velocity" for t in TORQUES]


@pytest.fixture(scope="module")
def modal_pd():
    """Torques at platform:1 in, rotations and rates there out: both forms."""
    return (state_space(PANELS, TORQUES, COLLOCATED, form="modal"),
            state_space(PANELS, TORQUES, COLLOCATED))


def _names_without_translations(sys):
    return [i for i, s in enumerate(sys.state_labels) if not s.startswith("rigid:t")]


def test_modal_eigenvalues_are_cmsgen_eig():
    import control

    from cmsgen.synthesis.solve import reduced_eigen

    rep = state_space(PANELS, ["panel_left:25:uz"], ["panel_left:25:uz"], structural=False,
                      form="modal")
    poles = control.poles(rep.system)
    assert np.count_nonzero(poles == 0) == 12          # 6 rigid double integrators, exactly
    flex = np.sort(poles.imag[poles.imag > 0]) / (2 * np.pi)
    assert np.all(poles[poles != 0].real == 0)          # undamped: [[0, 1], [−ω², 0]] blocks
    ev = reduced_eigen(rep.model)
    ref = api.eig(PANELS, rep.model.n_dof).cms_hz[6:]
    m, k, x = rep.model.mass, rep.model.stiffness, ev.vectors[:, 6:]
    lam = ev.eigenvalues[6:]
    # δλ/λ ≤ n ε (‖K‖/λ + ‖M‖) ‖x‖² (first-order sensitivity to either solver's backward
    # error), halved for f ∝ √λ
    tol = 0.5 * m.shape[0] * EPS * (np.linalg.norm(k, 2) / lam + np.linalg.norm(m, 2)) \
        * np.sum(x ** 2, axis=0)
    assert np.all(np.abs(flex - ref) <= tol * ref)
    # the JSON's frequencies: √ω² / 2π, the 2 × 2 blocks' eigenvalues to a few ε
    np.testing.assert_allclose(rep.modal.frequencies_hz, flex, rtol=1e-14)


def test_modal_poles_are_stable_with_rigid_ones_exactly_zero(modal_pd):
    import control

    modal, phys = modal_pd
    poles = control.poles(modal.system)
    assert np.count_nonzero(poles == 0) == 12
    assert np.all(poles[poles != 0].real < 0)
    # g = 0.02 everywhere: ζ_k = φ_kᵀ D_s φ_k / 2 ω_k² = 0.01, each evaluated with the error
    # n ε |φ_k|ᵀ |D_s| |φ_k| / 2 ω_k²
    phi, d_s = modal.modal.basis.flexible, np.abs(modal.model.structural)
    tol = phi.shape[0] * EPS * np.einsum("ik,ij,jk->k", np.abs(phi), d_s, np.abs(phi)) / (
        2 * modal.modal.basis.omega2)
    assert np.all(np.abs(modal.modal.damping_ratio - 0.01) <= tol)
    assert np.count_nonzero(control.poles(phys.system).real > 0) > 0   # why the form exists


@pytest.mark.parametrize("inputs", [TORQUES, ["panel_left:25:rx", "panel_right:13:ry"]],
                         ids=["platform", "panels"])
def test_torques_leave_translations_exactly_uncontrollable(inputs):
    rep = state_space(PANELS, [*inputs, "panel_left:25:uz"], ["platform:1:rx"], form="modal")
    b, names = rep.system.B, rep.system.state_labels
    trans = [i for i, s in enumerate(names) if s.startswith("rigid:t")]
    assert len(trans) == 6
    assert np.all(b[np.ix_(trans, range(len(inputs)))] == 0.0)    # exact, not small
    assert np.any(b[trans, len(inputs)] != 0.0)                   # a force does drive them
    # rotational rows: J_c⁻¹ times the unit torque (root axes; panels' own axes rotated)
    rows = [names.index(f"rigid:r{a}_dot") for a in "xyz"]
    j_c = rep.modal.basis.rigid_mass[3:6, 3:6]
    got = j_c @ b[rows, :len(inputs)]
    assert np.allclose(np.abs(got).max(axis=0), 1.0, rtol=1e-12)


def test_joint_torque_drives_only_the_mechanism(hinged_panels):
    rep = state_space(hinged_panels, ["panel_left:z"], ["panel_left:z"], form="modal",
                      structural=False)
    names = rep.system.state_labels
    assert "rigid:joint:panel_left:z" in names
    rigid6 = [i for i, s in enumerate(names) if s.startswith(("rigid:t", "rigid:r"))]
    assert np.all(rep.system.B[rigid6, 0] == 0.0)     # an internal torque pair
    k = names.index("rigid:joint:panel_left:z_dot")
    assert rep.system.B[k, 0] == pytest.approx(1.0 / rep.modal.basis.rigid_mass[6, 6],
                                               rel=4 * EPS)
    assert np.count_nonzero(rep.system.C[0]) and rep.system.C[0, k - 1] == 1.0


def test_forms_have_the_same_frequency_response():
    from cmsgen.export.statespace.modal_basis import modal_basis

    ins, outs = ["platform:1:rx", "panel_left:25:uz"], ["platform:1:rx", "panel_left:25:uz"]
    modal = state_space(PANELS, ins, outs, form="modal")
    phys = state_space(PANELS, ins, outs)
    m = modal.model
    mb = modal_basis(m)
    phi, r, n = mb.vectors, mb.n_rigid, m.n_dof
    gq, cq = signal_rows(m, ins, "inputs")[0].T, signal_rows(m, outs, "outputs")[0]
    # The modal form takes K R = 0 and Φ_fᵀ K Φ_f = Ω² as exact, where K carries the residual
    # E = Φᵀ K Φ − K̃ (assembly round-off, ‖K r‖ ~ 1e-12 ‖K‖). To first order the responses
    # differ by ≤ ‖C Φ Z̃⁻¹‖ ‖E‖ ‖Z̃⁻¹ Φᵀ G‖ (Z̃ = K̃ + iω C̃ − ω² M̃ the modal dynamic
    # stiffness), plus the solution error n ε κ(Z) ‖H‖ of the physical form's evaluation.
    k_t = np.diag(np.r_[np.zeros(r), mb.omega2])
    e = phi.T @ m.stiffness @ phi - k_t
    c_t = np.diag(np.r_[np.zeros(r), 0.02 * np.sqrt(mb.omega2)])      # g = 0.02: ζ = g/2
    m_t = sla.block_diag(mb.rigid_mass, np.eye(n - r))
    mf = m.mass @ mb.flexible
    c_q = mf @ np.diag(0.02 * np.sqrt(mb.omega2)) @ mf.T                # the physical C
    for f in [0.05, 0.2, 0.9, 3.3, 10.0]:
        w = 2 * np.pi * f
        hm, hp = modal.system(1j * w), phys.system(1j * w)
        z_t = k_t + 1j * w * c_t - w ** 2 * m_t
        bound = (np.linalg.norm(cq @ phi @ np.linalg.inv(z_t), 2) * np.linalg.norm(e, 2)
                 * np.linalg.norm(np.linalg.solve(z_t, phi.T @ gq), 2))
        z = m.stiffness + 1j * w * c_q - w ** 2 * m.mass
        tol = bound + n * EPS * np.linalg.cond(z) * np.linalg.norm(hp, 2)
        assert np.linalg.norm(hm - hp, 2) <= tol, f
        assert np.linalg.norm(hm - hp, 2) <= 1e-6 * np.linalg.norm(hp, 2), f


def test_lqr_on_the_modal_form_without_translations(modal_pd):
    """The translations (uncontrollable by torques) dropped by name, the Riccati equation is
    solvable; the closed loop is stable."""
    import control

    sys = modal_pd[0].system
    keep = _names_without_translations(sys)
    assert len(keep) == sys.nstates - 6
    a, b = sys.A[np.ix_(keep, keep)], sys.B[keep]
    gain, _, poles = control.lqr(a, b, np.eye(len(keep)), np.eye(3))
    assert np.all(poles.real < 0)
    assert np.allclose(np.sort_complex(np.linalg.eigvals(a - b @ gain)), np.sort_complex(poles),
                       rtol=1e-6)


def test_collocated_pd_moves_the_rigid_rotations_into_the_left_half_plane(modal_pd):
    """u = −K_p θ − K_d θ̇ at platform:1: the translations stay exactly at 0 (no torque
    reaches them), every other pole moves into the left half plane; the six slow ones (the
    rigid rotations) equal those of the physical form's closed loop within their condition."""
    modal, phys = modal_pd
    gain = np.hstack([50.0 * np.eye(3), 2000.0 * np.eye(3)])
    closed = [r.system.A - r.system.B @ gain @ r.system.C for r in (modal, phys)]
    lam = np.linalg.eigvals(closed[0])
    assert np.count_nonzero(lam == 0) == 6
    assert np.all(lam[lam != 0].real < 0)
    keep = _names_without_translations(modal.system)
    assert np.all(np.linalg.eigvals(closed[0][np.ix_(keep, keep)]).real < 0)
    w1 = 2 * np.pi * modal.modal.frequencies_hz[0]
    slow = lam[(lam != 0) & (np.abs(lam) < 0.5 * w1)]
    assert slow.size == 6                                # open loop: exactly 0
    ref, left, right = sla.eig(closed[1], left=True, right=True)
    for s in slow:
        i = int(np.argmin(np.abs(ref - s)))
        y, x = left[:, i], right[:, i]
        kappa = np.linalg.norm(y) * np.linalg.norm(x) / abs(np.vdot(y, x))
        # a simple eigenvalue of the physical A moves by ≤ n ε ‖A‖ κ under its backward error
        tol = closed[1].shape[0] * EPS * np.linalg.norm(closed[1], 2) * kappa
        assert abs(ref[i] - s) <= tol


def test_modal_truncation_keeps_rigid_and_lowest_flexible(modal_pd):
    full = modal_pd[0].system
    rep = state_space(PANELS, TORQUES, COLLOCATED, form="modal", truncate=20)
    s = rep.system
    assert s.nstates == 40 and s.state_labels == full.state_labels[:40]
    # truncating an already modal model is a restriction: A's leading block bit for bit,
    # the rigid rows of B too (the same products); Φ_fᵀ G and C Φ are summed in another order
    # by BLAS for another width, within n ε |Φ|ᵀ|G| and n ε |C||Φ|
    assert np.array_equal(s.A, full.A[:40, :40])
    assert np.array_equal(s.B[:12], full.B[:12])
    m, phi = rep.model, rep.modal.basis.vectors[:, :20]
    g = signal_rows(m, TORQUES, "inputs")[0].T
    c = signal_rows(m, COLLOCATED, "outputs")[0]
    n = m.n_dof
    assert np.all(np.abs(s.B[13::2] - full.B[13:40:2])
                  <= n * EPS * (np.abs(phi[:, 6:]).T @ np.abs(g)))
    assert np.all(np.abs(s.C - full.C[:, :40])
                  <= n * EPS * np.repeat(np.abs(c) @ np.abs(phi), 2, axis=1))
    assert [m["state"] for m in rep.to_json()["modes"]] == [f"mode:{k}" for k in range(7, 21)]
    with pytest.raises(InputError, match="rigid-body modes"):
        state_space(PANELS, TORQUES, COLLOCATED, form="modal", truncate=5)


def test_modal_at_turned_joint_equals_sweep(hinged_panels):
    rep = state_space(hinged_panels, ["panel_left:z"], ["panel_left:z"], at=["panel_left:z=35"],
                      structural=False, form="modal")
    sw = api.sweep(hinged_panels, "panel_left", "z", [35.0], rep.model.n_dof).cms_hz[0]
    assert rep.modal.basis.rigid_names[-1] == "rigid:joint:panel_left:z"
    lam = np.linalg.eigvals(rep.system.A)
    assert np.count_nonzero(lam == 0) == 14            # 6 + 1 rigid double integrators
    # as in test_at_equals_sweep_of_model_d: the symbolic linearisation against model D
    assert np.allclose(rep.modal.frequencies_hz, sw[sw > 1e-3], rtol=1e-6)


def test_cli_modal_json(tmp_path, capsys):
    out = tmp_path / "m.npz"
    argv = ["ss", str(PANELS), "-o", str(out), "--form", "modal", "--json", "--truncate", "10",
            "--modal-damping", "0.005"]
    for t in TORQUES:
        argv += ["--input", t]
    for o in COLLOCATED:
        argv += ["--output", o]
    assert main(argv) == 0
    rep = json.loads(capsys.readouterr().out)
    ref = state_space(PANELS, TORQUES, COLLOCATED, form="modal", truncate=10,
                      modal_damping=0.005)
    assert rep["form"] == "modal" and rep["states"] == 20
    assert rep["state_names"] == ref.system.state_labels
    assert rep["state_names"][:2] == ["rigid:tx", "rigid:tx_dot"]
    assert rep["rigid_states"] == ["rigid:tx", "rigid:ty", "rigid:tz", "rigid:rx", "rigid:ry",
                                   "rigid:rz"]
    assert rep["input_names"] == TORQUES
    assert rep["output_names"] == [f"{t}:displacement" for t in TORQUES] + COLLOCATED[3:]
    assert [m["state"] for m in rep["modes"]] == [f"mode:{k}" for k in range(7, 11)]
    np.testing.assert_allclose([m["frequency_hz"] for m in rep["modes"]],
                               ref.modal.frequencies_hz, rtol=0, atol=0)
    # ζ = g/2 + the modal 0.005 (structural and modal add, as in the physical form)
    np.testing.assert_allclose([m["damping_ratio"] for m in rep["modes"]], 0.015, rtol=1e-8)
    assert rep["damping_coupled"] is False
    back = read_ss(out)
    assert np.array_equal(back.A, ref.system.A) and back.state_labels == rep["state_names"]


def test_cli_physical_json_names_states(joint_file, tmp_path, capsys):
    assert main(["ss", str(joint_file), "-o", str(tmp_path / "m.npz"), "--input", "b1:11:uz",
                 "--output", "b1:11:uz", "--json"]) == 0
    rep = json.loads(capsys.readouterr().out)
    assert rep["form"] == "physical" and len(rep["state_names"]) == rep["states"]
    assert rep["state_names"][-1].endswith("_dot") and "modes" not in rep


def test_cli_modal_truncate_below_rigid_count_exits_2(tmp_path, capsys):
    assert main(["ss", str(PANELS), "-o", str(tmp_path / "m.npz"), "--form", "modal",
                 "--truncate", "3", "--input", "platform:1:rx", "--output",
                 "platform:1:rx"]) == 2
    assert "rigid-body modes" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_physical_truncate_keeps_the_rigid_body_modes_whole_and_at_zero(tmp_path, capsys):
    """The free platform: K below its 6 rigid-body modes kept an arbitrary part of their
    space (s²G of rz by rz 8.7 % off J⁻¹, a spurious rz–rx coupling); at K ≥ 6 the kept rigid
    modes are at ω² = 0 exactly (they were real poles ±7.9e-6 rad/s, one unstable)."""
    assert main(["ss", str(PANELS), "-o", str(tmp_path / "m.npz"), "--truncate", "3",
                 "--input", "platform:1:rx", "--output", "platform:1:rx"]) == 2
    assert "must be between 6 (the rigid-body modes" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []
    cut = state_space(PANELS, TORQUES, COLLOCATED, truncate=10).system
    n = 10
    assert np.all(cut.A[n:n + 6, :6] == 0.0)          # −K of the rigid modes: exactly 0
    assert np.all(np.linalg.eigvals(cut.A).real <= 1e-12)


def test_cli_physical_truncate_names_modal_states(joint_file, tmp_path, capsys):
    """The physical form cut to K modes has modal coordinates for states: JSON form
    "truncated", states mode:k as the modal form names the k-th lowest mode."""
    assert main(["ss", str(joint_file), "-o", str(tmp_path / "m.npz"), "--input", "b1:11:uz",
                 "--output", "b1:11:uz", "--truncate", "4", "--json"]) == 0
    rep = json.loads(capsys.readouterr().out)
    assert rep["form"] == "truncated" and rep["states"] == 8
    assert rep["state_names"] == [f"mode:{k}" for k in range(1, 5)] + [
        f"mode:{k}_dot" for k in range(1, 5)]


def test_physical_truncate_mode_k_is_the_modal_forms_mode_k():
    """mode:k of the truncated physical form is the k-th lowest mode, as in the modal form:
    −A[K + k, k] = ω_k² there (mass-normalised), the modal form's ω of mode:k."""
    cut = state_space(PANELS, TORQUES, COLLOCATED, truncate=10)
    modal = state_space(PANELS, TORQUES, COLLOCATED, form="modal", truncate=10)
    assert cut.to_json()["form"] == "truncated" and modal.to_json()["form"] == "modal"
    w2 = -np.diag(cut.system.A[10:, :10])
    flex = {m["state"]: m["frequency_hz"] for m in modal.to_json()["modes"]}
    for k in range(7, 11):
        np.testing.assert_allclose(np.sqrt(w2[k - 1]) / (2 * np.pi), flex[f"mode:{k}"],
                                   rtol=1e-8)
        assert cut.system.state_labels[k - 1] == f"mode:{k}"


def test_a_free_rotation_at_a_child_joined_to_a_clamped_node_is_an_output(tmp_path):
    """The child's rotation about its free axis moves where its translations and locked
    rotations are held by the clamped node its joint sits on (those are refused)."""
    path = tmp_path / "pin.toml"
    path.write_text(two_beam_toml(free_axes='["z"]').replace("parent_node = 11",
                                                            "parent_node = 1"))
    rep = state_space(path, ["b1:11:uy"], ["b1:1:rz"], structural=False)
    assert np.abs(rep.system.C).max() > 0.0
    with pytest.raises(InputError, match="joined to the clamped node 1"):
        state_space(path, ["b1:11:uy"], ["b1:1:uy"], structural=False)


@pytest.mark.parametrize(("form", "kept", "expect"), [
    pytest.param("physical", 1, r"truncate: 1 modes end inside a repeated root.*keep 2 modes",
                 id="physical-inside-pair"),
    pytest.param("modal", 1, r"truncate: 1 modes end inside a repeated root.*keep 2 modes",
                 id="modal-inside-pair"),
    pytest.param("physical", 2, None, id="physical-pair-whole"),
    pytest.param("modal", 2, None, id="modal-pair-whole"),
])
def test_truncation_inside_a_repeated_root_is_refused(tmp_path, form, kept, expect):
    """The clamped tube's first bending roots are y/z pairs (23.96 Hz): --truncate 1 kept
    whichever of the two the solver returned (a z input then drove the y mode or not)."""
    from api.test_frf_modal import CLAMPED

    p = tmp_path / "tube.toml"
    p.write_text(CLAMPED)
    if expect is None:
        rep = state_space(p, ["b:11:uz"], ["b:11:uz"], form=form, truncate=kept)
        assert rep.system.nstates == 2 * kept
        return
    with pytest.raises(InputError, match=expect):
        state_space(p, ["b:11:uz"], ["b:11:uz"], form=form, truncate=kept)
