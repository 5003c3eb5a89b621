"""State-space export: eigenvalues, frequency response, outputs, truncation, files."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg as sla
from hypothesis import given, settings
from hypothesis import strategies as st

from cmsgen.analysis.frf import frf_direct
from cmsgen.errors import InputError
from cmsgen.export.statespace.first_order import (
    read_ss,
    second_order_to_ss,
    structural_viscous,
    write_ss,
)
from export.standin import DAMP, B, K, mass_np
from profiles import examples

M0 = mass_np(np.array([0.0, 0.3, -0.2]))
OUT = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, -1.0]])


def _omega():
    return np.sqrt(sla.eigh(K, M0, eigvals_only=True))


def test_undamped_eigenvalues_are_pm_j_omega():
    sys = second_order_to_ss(M0, K, B, displacement=OUT)
    lam = np.linalg.eigvals(sys.A)
    assert np.allclose(lam.real, 0.0, atol=1e-12 * _omega().max())
    assert np.allclose(np.sort(np.abs(lam.imag)), np.repeat(_omega(), 2), rtol=1e-12)


@pytest.mark.parametrize("zeta", [0.01, np.array([0.02, 0.05, 0.1])], ids=["uniform", "per-mode"])
def test_modal_damping_closed_form(zeta):
    sys = second_order_to_ss(M0, K, B, modal_damping=zeta, displacement=OUT)
    w, z = _omega(), np.broadcast_to(zeta, (3,))
    ref = np.r_[-z * w + 1j * w * np.sqrt(1 - z ** 2), -z * w - 1j * w * np.sqrt(1 - z ** 2)]
    got = np.linalg.eigvals(sys.A)
    assert np.allclose(np.sort_complex(got), np.sort_complex(ref), rtol=1e-10, atol=0)


def test_structural_damping_is_zeta_g_over_two():
    g = 0.04
    sys = second_order_to_ss(M0, K, B, structural=g, displacement=OUT)
    w = _omega()
    ref = np.r_[-g / 2 * w + 1j * w * np.sqrt(1 - g ** 2 / 4),
                -g / 2 * w - 1j * w * np.sqrt(1 - g ** 2 / 4)]
    assert np.allclose(np.sort_complex(np.linalg.eigvals(sys.A)), np.sort_complex(ref),
                       rtol=1e-10, atol=0)
    same = second_order_to_ss(M0, K, B, structural=g * K, displacement=OUT)
    assert np.allclose(same.A, sys.A, rtol=0, atol=1e-12 * np.abs(sys.A).max())


def _free(m: np.ndarray, k: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The stand-in with a free first coordinate (no stiffness, inertia coupled)."""
    n = k.shape[0] + 1
    m2, k2 = np.zeros((n, n)), np.zeros((n, n))
    m2[1:, 1:], k2[1:, 1:] = m, k
    m2[0, 0] = 10.0 * np.trace(m)
    m2[0, 1:] = m2[1:, 0] = 0.5 * m.sum(axis=0)
    return m2, k2


# (M, K, structural): uniform g, a matrix D_s, a free coordinate (rigid: undamped)
VISCOUS = {"uniform": (M0, K, 0.04), "matrix": (M0, K, np.diag([0.01, 0.03, 0.02]) @ K),
           "free-coordinate": (*_free(M0, K), 0.04)}


@pytest.mark.parametrize("case", list(VISCOUS), ids=list(VISCOUS))
def test_structural_viscous_is_the_damping_of_the_structural_form(case):
    m, k, ds = VISCOUS[case]
    b = np.ones((m.shape[0], 1))
    c_s = structural_viscous(m, k, ds)
    want = second_order_to_ss(m, k, b, structural=ds, displacement=np.eye(m.shape[0]))
    got = second_order_to_ss(m, k, b, damping=c_s, displacement=np.eye(m.shape[0]))
    assert np.allclose(got.A, want.A, rtol=0, atol=1e-12 * np.abs(want.A).max())
    assert np.array_equal(c_s, c_s.T)
    assert np.linalg.eigvalsh(c_s).min() >= -1e-13 * np.abs(c_s).max()     # dissipates
    free = ~k.any(axis=0)
    assert np.all(c_s[free] == 0.0) and np.all(c_s[:, free] == 0.0)     # no rigid damping


@pytest.mark.parametrize("quantity", ["displacement", "velocity", "acceleration"],
                         ids=["disp", "vel", "acc"])
def test_frequency_response_equals_direct_solve(quantity):
    import control

    sys = second_order_to_ss(M0, K, B, damping=DAMP, **{quantity: OUT})
    freq = np.array([0.05, 0.4, 0.9, 1.7, 3.0])
    resp = control.frequency_response(sys, 2 * np.pi * freq)
    got = np.asarray(resp.complex).reshape(OUT.shape[0], B.shape[1], freq.size)
    for j in range(B.shape[1]):
        ref = frf_direct(K, M0, B[:, j], OUT, freq, viscous=DAMP, quantity=quantity)
        assert np.abs(got[:, j] - ref).max() <= 1e-9 * np.abs(ref).max()


def test_acceleration_feedthrough():
    sys = second_order_to_ss(M0, K, B, acceleration=OUT)
    assert np.allclose(sys.D, OUT @ np.linalg.solve(M0, B), rtol=1e-12)
    assert not second_order_to_ss(M0, K, B, velocity=OUT).D.any()


def test_truncation_keeps_lowest_modes():
    full = second_order_to_ss(M0, K, B, modal_damping=0.02, displacement=OUT)
    cut = second_order_to_ss(M0, K, B, modal_damping=0.02, displacement=OUT, truncate=2)
    keep = np.sort_complex(np.linalg.eigvals(full.A))
    keep = keep[np.argsort(np.abs(keep))][:4]
    assert np.allclose(np.sort_complex(np.linalg.eigvals(cut.A)), np.sort_complex(keep),
                       rtol=1e-10)
    assert cut.state_labels == ["mode:1", "mode:2", "mode:1_dot", "mode:2_dot"]
    # static response of the truncated model: the two-mode modal sum
    lam, phi = sla.eigh(K, M0)
    ref = OUT @ phi[:, :2] @ np.diag(1 / lam[:2]) @ phi[:, :2].T @ B
    assert np.allclose(cut.C @ np.linalg.solve(-cut.A, cut.B) + cut.D, ref, rtol=1e-10)
    with pytest.raises(InputError, match="between 1 and 3"):
        second_order_to_ss(M0, K, B, truncate=4)


def test_names():
    sys = second_order_to_ss(M0, K, B, displacement=OUT, coordinate_names=["x", "a", "b"],
                             input_names=["F", "T"], output_names=["y1", "y2"])
    assert sys.state_labels == ["x", "a", "b", "x_dot", "a_dot", "b_dot"]
    assert (sys.input_labels, sys.output_labels) == (["F", "T"], ["y1", "y2"])


@pytest.mark.parametrize("suffix", [".npz", ".mat"], ids=["npz", "mat"])
def test_file_round_trip(tmp_path, suffix):
    sys = second_order_to_ss(M0, K, B, damping=DAMP, acceleration=OUT,
                             coordinate_names=["x", "a", "b"], input_names=["F", "T"],
                             output_names=["y1", "y2"])
    path = write_ss(tmp_path / f"m{suffix}", sys)
    back = read_ss(path)
    for name in "ABCD":
        assert np.array_equal(getattr(back, name), getattr(sys, name))
    assert back.state_labels == sys.state_labels
    assert (back.input_labels, back.output_labels) == (sys.input_labels, sys.output_labels)
    assert [p.name for p in tmp_path.iterdir()] == [f"m{suffix}"]


def test_mat_readable_arrays_named_abcd(tmp_path):
    import scipy.io

    sys = second_order_to_ss(M0, K, B, displacement=OUT)
    data = scipy.io.loadmat(write_ss(tmp_path / "m.mat", sys))
    assert {"A", "B", "C", "D"} <= set(data)
    assert data["A"].shape == (6, 6)


def test_bad_suffix_writes_nothing(tmp_path):
    sys = second_order_to_ss(M0, K, B, displacement=OUT)
    with pytest.raises(InputError, match=r"NAME\.npz or NAME\.mat"):
        write_ss(tmp_path / "m.txt", sys)
    assert list(tmp_path.iterdir()) == []


def test_all_modes_truncation_equals_full_model():
    import control

    full = second_order_to_ss(M0, K, B, damping=DAMP, velocity=OUT, acceleration=OUT)
    modal = second_order_to_ss(M0, K, B, damping=DAMP, velocity=OUT, acceleration=OUT,
                               truncate=3)
    w = 2 * np.pi * np.array([0.1, 0.7, 1.3, 4.0])
    a = np.asarray(control.frequency_response(full, w).complex)
    b = np.asarray(control.frequency_response(modal, w).complex)
    assert np.abs(a - b).max() <= 1e-10 * np.abs(a).max()


@settings(max_examples=examples(25))
@given(st.integers(2, 6).flatmap(lambda n: st.tuples(
    st.just(n), st.lists(st.floats(-1, 1), min_size=2 * n * n, max_size=2 * n * n))))
def test_undamped_spectrum_property(data):
    """For any SPD M, K: eig(A) = ±jω with ω² the eigenvalues of K x = ω² M x."""
    n, vals = data
    a = np.array(vals[:n * n]).reshape(n, n)
    c = np.array(vals[n * n:]).reshape(n, n)
    m = a @ a.T + n * np.eye(n)
    k = c @ c.T + np.eye(n)
    sys = second_order_to_ss(m, k, np.ones((n, 1)), displacement=np.ones((1, n)))
    lam = np.linalg.eigvals(sys.A)
    w = np.sqrt(sla.eigh(k, m, eigvals_only=True))
    assert np.abs(lam.real).max() <= 1e-10 * w.max()
    assert np.allclose(np.sort(np.abs(lam.imag)), np.repeat(w, 2), rtol=1e-9)


#: ω² of a long structure's fundamental (0.01 Hz) and of its top mode (λ1/λmax = 2.7e-12,
#: the 100 m boom of 200 elements): the fundamental is no rigid-body mode.
_LOW, _TOP = (2 * np.pi * 0.01) ** 2, (2 * np.pi * 0.01) ** 2 / 2.7e-12


@pytest.mark.parametrize(("lam", "rigid"), [
    pytest.param([_LOW, 4 * _LOW, _TOP], [False, False, False], id="long-structure-fundamental"),
    pytest.param([0.0, _LOW, _TOP], [True, False, False], id="exact-rigid-mode"),
    pytest.param([(2 * np.pi * 5e-4) ** 2, _LOW, _TOP], [True, False, False],
                 id="below-rigid-cutoff"),
])
def test_damping_follows_eigs_rigid_classification(lam, rigid):
    """Poles −ζω ± jω√(1−ζ²) (ζ = 0.01 + g/2) on every mode above the absolute cut-off
    RIGID_HZ, none on the rigid ones (poles ±jω) — not a cut-off relative to λ_max."""
    zeta, g = 0.01, 0.02
    k = np.diag(lam)
    sys = second_order_to_ss(np.eye(3), k, np.ones((3, 1)), displacement=np.ones((1, 3)),
                             modal_damping=zeta, structural=g)
    poles = np.linalg.eigvals(sys.A)
    z = zeta + g / 2
    for lk, rk in zip(lam, rigid, strict=True):
        w = np.sqrt(lk)
        want = 1j * w if rk else -z * w + 1j * w * np.sqrt(1 - z * z)
        got = poles[np.argmin(np.abs(poles - want))]
        assert abs(got - want) <= 1e-9 * w + 1e-12, (lk, got)
    assert poles.real.max() <= 0.0
