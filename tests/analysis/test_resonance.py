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
