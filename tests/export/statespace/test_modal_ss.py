"""Modal state-space form on free-free spring-mass chains: A's blocks, B, damping, FRF."""

from __future__ import annotations

import control
import numpy as np
import pytest
import scipy.linalg as sla
from hypothesis import example, given, settings
from hypothesis import strategies as st

from cmsgen.analysis.frf import frf_direct
from cmsgen.errors import InputError
from cmsgen.export.statespace.first_order import second_order_to_ss
from cmsgen.export.statespace.modal_basis import ModalBasis
from cmsgen.export.statespace.modal_ss import modal_to_ss
from profiles import examples

EPS = np.finfo(float).eps


def _chain(masses, springs):
    """A free-free chain: M diagonal, K of springs k_i between masses i and i+1."""
    n = len(masses)
    k = np.zeros((n, n))
    for i, s in enumerate(springs):
        k[np.ix_([i, i + 1], [i, i + 1])] += s * np.array([[1.0, -1.0], [-1.0, 1.0]])
    return np.diag(masses), k


def _basis(m, k):
    """The chain's rigid translation (all ones, exactly strain-free) and its flexible modes."""
    n = m.shape[0]
    lam, x = sla.eigh(k, m)
    ones = np.ones((n, 1))
    return ModalBasis(ones, ("rigid:tx",), ones.T @ m @ ones, (1,), x[:, 1:], lam[1:])


M, K = _chain([1.0, 2.0, 0.5, 1.5], [100.0, 40.0, 250.0])
G = np.array([[1.0, 0.0], [0.0, 0.0], [0.0, 1.0], [0.0, -1.0]])   # a force, an internal pair
OUT = np.array([[1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 1.0, -1.0]])
DAMPERS = {"none": None,
           "internal": np.array([[2, -2, 0, 0], [-2, 2, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0.0]]),
           "grounded": np.diag([0.0, 0.0, 0.0, 3.0])}


def test_undamped_blocks_are_exact():
    mb = _basis(M, K)
    ms = modal_to_ss(mb, G, displacement=OUT, modal_damping=0.02)
    w2 = mb.omega2
    ref = sla.block_diag([[0.0, 1.0], [0.0, 0.0]],
                         *[[[0.0, 1.0], [-x, -2 * 0.02 * np.sqrt(x)]] for x in w2])
    assert np.array_equal(ms.system.A, ref)
    assert not ms.coupled
    assert ms.system.state_labels == ["rigid:tx", "rigid:tx_dot", "mode:2", "mode:2_dot",
                                      "mode:3", "mode:3_dot", "mode:4", "mode:4_dot"]
    # B: the rigid row is Σ f / Σ m, exactly 0 for the internal pair (f = +1 and −1)
    assert ms.system.B[1].tolist() == [1.0 / 5.0, 0.0]
    assert np.array_equal(ms.system.B[0::2], np.zeros((4, 2)))
    assert np.array_equal(ms.system.B[3::2], mb.flexible.T @ G)
    assert np.array_equal(np.linalg.eigvals(ms.system.A[:2, :2]), [0.0, 0.0])


@pytest.mark.parametrize("dampers", list(DAMPERS), ids=list(DAMPERS))
@pytest.mark.parametrize("quantity", ["displacement", "velocity", "acceleration"],
                         ids=["disp", "vel", "acc"])
def test_frequency_response_equals_direct_solve(dampers, quantity):
    cv = DAMPERS[dampers]
    ms = modal_to_ss(_basis(M, K), G, damping=cv, **{quantity: OUT})
    assert ms.coupled == (dampers != "none")
    freq = np.array([0.05, 0.4, 0.9, 1.7, 3.0, 7.0])
    got = np.asarray(control.frequency_response(ms.system, 2 * np.pi * freq).complex)
    phys = second_order_to_ss(M, K, G, damping=cv, **{quantity: OUT})
    ref_p = np.asarray(control.frequency_response(phys, 2 * np.pi * freq).complex)
    cv0 = np.zeros_like(K) if cv is None else cv
    # the error of either route is a few n ε cond(K + iωC − ω²M) relative, per frequency
    kappa = np.array([np.linalg.cond(K + 2j * np.pi * f * cv0 - (2 * np.pi * f) ** 2 * M)
                      for f in freq])
    tol = 10 * M.shape[0] * EPS * kappa
    for j in range(G.shape[1]):
        ref = frf_direct(K, M, G[:, j], OUT, freq, viscous=cv, quantity=quantity)
        scale = np.abs(ref).max(axis=0)
        assert np.all(np.abs(got[:, j] - ref).max(axis=0) <= tol * scale)
        assert np.all(np.abs(ref_p[:, j] - ref).max(axis=0) <= tol * scale)


def test_grounded_damper_damps_the_rigid_mode_and_couples():
    ms = modal_to_ss(_basis(M, K), G, damping=DAMPERS["grounded"], displacement=OUT)
    a = ms.system.A
    assert a[1, 1] == pytest.approx(-3.0 / 5.0, rel=4 * EPS)   # −rᵀ C r / rᵀ M r, r = ones
    assert np.any(a[1, 3::2])                  # the rigid acceleration sees the mode rates
    lam = np.linalg.eigvals(a)
    assert np.count_nonzero(lam == 0) == 1     # the position of a damped free mass
    assert lam.real.max() == 0.0


def test_internal_damper_leaves_rigid_rows_exactly_zero():
    """r = ones: (C r)_i = c − c = 0, so the rigid rows of Φᵀ C Φ are exactly 0."""
    ms = modal_to_ss(_basis(M, K), G, damping=DAMPERS["internal"], displacement=OUT)
    assert np.array_equal(ms.system.A[:2], np.array([[0, 1] + [0] * 6, [0] * 8]))


@pytest.mark.parametrize("kept", [1, 2, 4], ids=["rigid-only", "one-flexible", "all"])
def test_truncation_equals_physical_truncation(kept):
    ms = modal_to_ss(_basis(M, K), G, displacement=OUT, modal_damping=0.03, truncate=kept)
    phys = second_order_to_ss(M, K, G, displacement=OUT, modal_damping=0.03, truncate=kept)
    w = 2 * np.pi * np.array([0.1, 0.7, 1.3, 4.0])
    a = np.asarray(control.frequency_response(ms.system, w).complex)
    b = np.asarray(control.frequency_response(phys, w).complex)
    assert ms.system.nstates == 2 * kept and ms.n_flexible == kept - 1
    assert np.abs(a - b).max() <= 1e-10 * np.abs(b).max()


@pytest.mark.parametrize("kept", [0, 5], ids=["zero", "too-many"])
def test_truncation_out_of_range(kept):
    with pytest.raises(InputError, match="rigid-body"):
        modal_to_ss(_basis(M, K), G, displacement=OUT, truncate=kept)


def test_structural_damping_is_g_over_two():
    g = 0.04
    ms = modal_to_ss(_basis(M, K), G, structural=g * K, displacement=OUT)
    np.testing.assert_allclose(ms.damping_ratio, g / 2, rtol=1e-12)
    blocks = [ms.system.A[2 * i:2 * i + 2, 2 * i:2 * i + 2] for i in range(1, 4)]
    w = np.sqrt(ms.basis.omega2)
    np.testing.assert_allclose([-b[1, 1] for b in blocks], g * w, rtol=1e-12)


@settings(max_examples=examples(25))
@given(st.integers(2, 6).flatmap(lambda n: st.tuples(
    st.lists(st.floats(0.2, 5.0), min_size=n, max_size=n),
    st.lists(st.floats(1.0, 500.0), min_size=n - 1, max_size=n - 1),
    st.floats(0.001, 0.2))))
@example(([1.0, 1.125, 4.0, 2.0, 2.0], [56.0, 171.0, 224.0, 239.0], 0.0625))   # |ref| ≈ 2e-7
def test_modal_and_physical_forms_agree(data):
    """Any chain: the two forms have the same transfer function and the modal form's rigid
    eigenvalues are exactly 0."""
    masses, springs, zeta = data
    m, k = _chain(masses, springs)
    n = m.shape[0]
    b = np.eye(n)[:, :1]
    c = np.eye(n)[-1:]
    ms = modal_to_ss(_basis(m, k), b, displacement=c, modal_damping=zeta)
    phys = second_order_to_ss(m, k, b, displacement=c, modal_damping=zeta)
    assert np.count_nonzero(np.linalg.eigvals(ms.system.A) == 0) == 2
    w = np.sqrt(ms.basis.omega2)
    s = 1j * np.array([0.3 * w[0], 0.5 * (w[0] + w[-1]), 3.0 * w[-1]])
    got = np.array([ms.system(x) for x in s]).ravel()
    ref = np.array([phys(x) for x in s]).ravel()
    # both evaluate C (sI − A)⁻¹ B; κ(sI − A) ≲ (ω_max / ω_min)² / ζ here, bounded by 1e8. The
    # solve's error is normwise, ε κ ‖x‖ for the state response x = (sI − A)⁻¹ B, so an output
    # entry is bounded by ‖C‖ times that, not by its own size (small far above resonance)
    z_cond = (w[-1] / w[0]) ** 2 / zeta
    size = [max(np.linalg.norm(np.linalg.solve(x * np.eye(sys.A.shape[0]) - sys.A, sys.B))
                * np.linalg.norm(sys.C, 2) for sys in (ms.system, phys)) for x in s]
    assert np.all(np.abs(got - ref) <= 1e3 * EPS * z_cond * np.array(size))
