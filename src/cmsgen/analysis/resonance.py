"""Sweep frequencies at an undamped natural frequency of a (large, sparse) model.

A mode k (mass-normalised φ_k, λ_k = ω_k² > 0) is undamped at ω = 2π f when

    min eig(Φ_kᵀ (D + ω C) Φ_k) ≤ max η_k,   η_k = 10 ε |φ_k|ᵀ |K| |φ_k|

(Φ_k the modes of the root at f_k; η_k the round-off of the energy φ_kᵀ K φ_k,
:func:`~cmsgen.analysis.zero_modes.roundoff`): the response there is unbounded and the
solve's value round-off. The modes within ``rtol`` of each sweep frequency, |f − f_k| ≤ rtol f,
are found from the spectrum below the sweep's top, counted by a Sturm count there
(:func:`~cmsgen.analysis.sturm.sturm_count`) and computed once (Sturm-checked,
:func:`~cmsgen.analysis.condensed_eigen.condensed_eigensolve`) when it holds at most
``SPECTRUM_LIMIT`` modes; above that, at each frequency, as the difference of two Sturm counts
at ω² (1 ∓ rtol)² (two factorisations of K − σ M), computed (shift-invert at ω²) only where
it is not 0.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from cmsgen.analysis.condensed_eigen import condensed_eigensolve
from cmsgen.analysis.sturm import sturm_count
from cmsgen.analysis.zero_modes import RIGID_HZ, roundoff

__all__ = ["SPECTRUM_LIMIT", "undamped_at"]

#: At most this many modes below the sweep's top are computed at once; above, the modes near
#: each frequency are counted (two Sturm counts) and computed there.
SPECTRUM_LIMIT = 200


def _modes_near(stiffness, mass, sigma: float, count: int) -> tuple[np.ndarray, np.ndarray]:
    """The ``count`` eigenpairs nearest ``sigma``, mass-normalised."""
    n = stiffness.shape[0]
    if not sp.issparse(stiffness) or count >= n - 1:
        k, m = (a.toarray() if sp.issparse(a) else np.asarray(a, float)
                for a in (stiffness, mass))
        lam, vec = sla.eigh(k, m)
        near = np.argsort(np.abs(lam - sigma))[:count]
        return lam[near], vec[:, near]
    lam, vec = spla.eigsh(sp.csc_matrix(stiffness), count, sp.csc_matrix(mass), sigma=sigma,
                          which="LM")
    vec = vec / np.sqrt(np.einsum("ij,ij->j", vec, mass @ vec))
    return lam, vec


def undamped_at(stiffness, mass, structural, viscous, freq_hz: np.ndarray, rtol: float,
                rigid_hz: float = RIGID_HZ, zero_bound: float = 0.0
                ) -> tuple[list[float], list[float]]:
    """The sweep frequencies (Hz) at an undamped natural frequency (module docstring), and
    those natural frequencies (Hz). Frequencies at or below ``rigid_hz`` are not looked at:
    a mode there is a rigid-body mode (:mod:`cmsgen.analysis.zero_modes`; the response to it
    is split off and bounded at every ω > 0), and K − σ M is singular to round-off there.
    ``zero_bound``: λ_d, what the data's digits resolve as a zero eigenvalue
    (:func:`~cmsgen.fe.zero_energy.data_zero_bound`; a free 7-digit imported component's
    rigid-body modes at ±0.18 rad²/s² were refused as indefinite); the modes within it are
    rigid-body modes, at 0.

    Examples
    --------
    >>> k, m = sp.diags([4.0, 9.0]).tocsc(), sp.identity(2, format="csc")
    >>> d = sp.diags([0.0, 0.1]).tocsc()              # the 3 rad/s mode damped, not the 2 rad/s one
    >>> f = np.array([2.0, 3.0]) / (2 * np.pi)
    >>> at, fn = undamped_at(k, m, d, None, f, 1e-9)
    >>> np.round(np.array(at) * 2 * np.pi, 12).tolist()
    [2.0]
    """
    freq = np.asarray(freq_hz, dtype=float)
    freq = freq[freq > rigid_hz]
    top = 2.0 * np.pi * float(freq.max(initial=0.0)) * (1.0 + rtol)
    below = sturm_count(stiffness, mass, top * top) if top > 0 else 0
    spectrum = None
    if 0 < below <= SPECTRUM_LIMIT:
        res = condensed_eigensolve(stiffness, mass, below, zero_bound=zero_bound)
        spectrum = (np.where(res.frequencies_hz == 0.0, 0.0, res.eigenvalues), res.vectors)
    at: list[float] = []
    natural: set[float] = set()
    for f in freq if below else ():
        w = 2.0 * np.pi * float(f)
        lo, hi = (w * (1.0 - rtol)) ** 2, (w * (1.0 + rtol)) ** 2
        if spectrum is not None:
            near = np.flatnonzero((spectrum[0] >= lo) & (spectrum[0] <= hi))
            if not near.size:
                continue
            lam, vec = spectrum[0][near], spectrum[1][:, near]
        else:
            count = sturm_count(stiffness, mass, hi) - sturm_count(stiffness, mass, lo)
            if count <= 0:
                continue
            lam, vec = _modes_near(stiffness, mass, w * w, count)
        damp = np.zeros((lam.size, lam.size))
        for x, scale in ((structural, 1.0), (viscous, w)):
            if x is not None:
                damp += scale * (vec.T @ np.asarray(x @ vec))
        if np.linalg.eigvalsh(0.5 * (damp + damp.T))[0] <= roundoff(stiffness, vec).max():
            at.append(float(f))
            natural.update(float(np.sqrt(v) / (2.0 * np.pi)) for v in lam)
    return at, sorted(natural)
