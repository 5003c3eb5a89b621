"""Sweep frequencies at an undamped natural frequency of a sparse model, from its spectrum
below the sweep's top or, above SPECTRUM_LIMIT modes, from two Sturm counts per frequency."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

from cmsgen.analysis import resonance
from cmsgen.analysis.resonance import undamped_at


def _chain(n: int = 12):
    """A fixed-free chain of unit masses and springs 1e4 (distinct roots), sparse."""
    k = sp.diags([np.r_[2.0 * np.ones(n - 1), 1.0], -np.ones(n - 1), -np.ones(n - 1)],
                 [0, 1, -1]).tocsc() * 1e4
    return k, sp.identity(n, format="csc")


@pytest.mark.parametrize("limit", [resonance.SPECTRUM_LIMIT, 0], ids=["spectrum", "sturm"])
@pytest.mark.parametrize(("damper", "shift", "hit"), [
    pytest.param(None, 0.0, True, id="undamped-at-root"),
    pytest.param(None, 1e-7, False, id="undamped-off-root"),
    pytest.param("tip", 0.0, False, id="damped-at-root"),
    pytest.param("zero-row", 0.0, True, id="damper-with-no-effect-on-that-mode"),
])
def test_undamped_at(monkeypatch, limit, damper, shift, hit):
    monkeypatch.setattr(resonance, "SPECTRUM_LIMIT", limit)
    k, m = _chain()
    lam = np.linalg.eigvalsh(k.toarray())
    f3 = np.sqrt(lam[2]) / (2 * np.pi)
    c = None
    if damper == "tip":
        c = sp.csc_matrix(([1.0], ([11], [11])), shape=k.shape)
    elif damper == "zero-row":       # a damper between two nodes that move together: none
        c = sp.csc_matrix(k.shape)
    freq = np.array([0.5 * f3, f3 * (1 + shift), 2.0 * f3 * (1 + 1e-3)])
    at, fn = undamped_at(k, m, None, c, freq, 1e-9)
    assert at == ([freq[1]] if hit else [])
    if hit:
        np.testing.assert_allclose(fn, [f3], rtol=1e-12)


def _rounded(folder, digits: int):
    from cmsgen.fe.io import load_imported
    from cmsgen.fe.zero_energy import data_zero_bound

    from structures import rounded_box_frame

    rounded_box_frame(folder, digits)
    fe = load_imported({"stiffness": "K.mtx", "mass": "M.mtx", "nodes": "n.csv"}, folder,
                       "component.f.fe")
    return fe.stiffness, fe.mass, data_zero_bound(fe)


def test_rounded_rigid_body_modes_are_not_indefinite(tmp_path):
    """A free frame read from 5-digit text: its rigid-body eigenvalues (down to −444
    rad²/s²) are within what the digits resolve as zero (λ_d = 1777): counted as rigid-body
    modes (an IndefiniteError without ``zero_bound``, as frf --compare-fe of the 7-digit
    bundled frame exited 2 on −0.183 rad²/s²)."""
    from cmsgen.errors import IndefiniteError

    k, m, bound = _rounded(tmp_path / "f", 5)
    freq = np.array([1.0, 30.0])
    with pytest.raises(IndefiniteError):
        undamped_at(k, m, None, None, freq, 1e-2)
    assert undamped_at(k, m, None, None, freq, 1e-2, zero_bound=bound) == ([], [])


def test_a_rounded_rigid_body_mode_is_no_natural_frequency(tmp_path):
    """6 digits: the rigid-body eigenvalues come out at 4.2 … 11.3 rad²/s² (λ_d = 45); a
    sweep frequency on one of them (0.535 Hz), undamped, is no undamped natural frequency:
    they are at 0 (it was reported as one, at 0.535 Hz)."""
    from cmsgen.analysis.eigen import eigensolve

    k, m, bound = _rounded(tmp_path / "f", 6)
    lam = eigensolve(k, m, 7, zero_bound=bound).eigenvalues[:6]
    assert np.all((lam > 0.0) & (lam < bound))
    freq = np.array([np.sqrt(lam[-1]) / (2.0 * np.pi), 30.0])
    assert undamped_at(k, m, None, None, freq, 1e-6, zero_bound=bound) == ([], [])
