"""What bounds a frequency response: the sweep checked against the rigid-body and undamped
modes of the model (``cmsgen frf``, :func:`cmsgen.api.frf`).

A model with rigid-body modes has no response at 0 Hz, and below ``MIN_RIGID_HZ`` its
response ∝ 1/ω² is not representable: both refused. A sweep frequency at an undamped natural
frequency (within ``RESONANCE_RTOL``) of the low-order model or of the global FE model is
warned of: the response there is unbounded and the value computed is round-off.
"""

from __future__ import annotations

import warnings

import numpy as np

from cmsgen.analysis.resonance import undamped_at
from cmsgen.assembly.global_fe import GlobalFE
from cmsgen.errors import InputError, NumericalWarning, SolverError, file_prefix
from cmsgen.model.structure import Structure
from cmsgen.runtime.progress import stage
from cmsgen.synthesis.reduced import ReducedModel
from cmsgen.synthesis.solve import reduced_eigen

__all__ = ["MIN_RIGID_HZ", "RESONANCE_RTOL", "check_bounded", "warn_fe_undamped"]

#: How near (relative) a frequency of the sweep may come to an undamped natural frequency
#: before the response there is reported as unbounded.
RESONANCE_RTOL = 1e-9
#: The lowest frequency (Hz) of a sweep of a model with rigid-body modes, whose response
#: ∝ 1 / ω² then stays far inside the doubles (ω² ≈ 4e-199; below 1e-154 Hz ω² underflows
#: and the response was NaN).
MIN_RIGID_HZ = 1e-100


def check_bounded(model: ReducedModel, freq: np.ndarray) -> None:
    """Refuse 0 Hz when the model has rigid-body modes (K singular: the response is unbounded,
    the solve's value round-off) and any frequency below MIN_RIGID_HZ (1/ω² not representable),
    and warn of a frequency at an undamped natural frequency.

    A mode k (mass-normalised φ_k, natural frequency f_k > 0) is undamped at ω = 2π f when

        min eig(Φ_kᵀ (D + ω C) Φ_k) ≤ max η_k,   η_k = the round-off of the energy φ_kᵀ K φ_k

    (Φ_k the modes of the root at f_k, one column unless it is repeated;
    :func:`~cmsgen.synthesis.solve.eigen_roundoff`): its damping is nil next to its
    stiffness, whatever damping other modes have (a damper in y leaves a z mode undamped).
    Warned when |f − f_k| ≤ RESONANCE_RTOL f.

    Examples
    --------
    >>> from cmsgen.model.loader import load_structure
    >>> from cmsgen.synthesis.reduced import synthesise
    >>> from pathlib import Path
    >>> f = Path(__file__).parents[3] / "models" / "imported_frame" / "imported_frame.toml"
    >>> frame = synthesise(load_structure(f))
    >>> check_bounded(frame, np.array([1.0, 10.0]))
    >>> check_bounded(frame, np.array([0.0, 1.0]))
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: fmin: 0 Hz: the model has 6 rigid-body mode(s) (a free root ...
    """
    if model.n_rigid and np.any(freq == 0.0):
        raise InputError(f"0 Hz: the model has {model.n_rigid} rigid-body mode(s) (a free root "
                         "or free joint axes), whose response to a force there is unbounded; "
                         "start the sweep above 0 Hz", key="fmin")
    if model.n_rigid and np.any(freq < MIN_RIGID_HZ):
        raise InputError(f"{float(freq.min()):g} Hz: the model has {model.n_rigid} rigid-body "
                         "mode(s), whose response ∝ 1/ω² is not representable that low; start "
                         f"the sweep at {MIN_RIGID_HZ:g} Hz or above", key="fmin")
    eig = reduced_eigen(model)
    fn, vec = eig.frequencies_hz, eig.vectors
    near, modes = [], set()
    for f in freq:
        hit = np.flatnonzero((fn > 0.0) & (np.abs(fn - f) <= RESONANCE_RTOL
                                           * max(float(f), 1e-300)))
        if not hit.size:
            continue
        v = vec[:, hit]           # a repeated root: its least damped combination counts
        damp = v.T @ (model.structural + (2.0 * np.pi * f) * model.viscous) @ v
        if np.linalg.eigvalsh(0.5 * (damp + damp.T))[0] <= eig.roundoff[hit].max():
            near.append(float(f))
            modes.update(int(k) + 1 for k in hit)
    if near:
        listed = ", ".join(str(k) for k in sorted(modes))
        warnings.warn(f"{file_prefix(model.structure.path)}{len(near)} frequency(ies) of the sweep "
                      f"(first {near[0]:.9g} Hz) at an undamped natural frequency (mode(s) "
                      f"{listed}, on which no damping acts): the response there is unbounded "
                      "and the value shown is round-off; add damping or move the sweep",
                      NumericalWarning, stacklevel=2)


def warn_fe_undamped(structure: Structure, gfe: GlobalFE, freq: np.ndarray) -> None:
    """Warn of sweep frequencies at an undamped natural frequency of the global FE model (the
    ``compare_fe`` values), as :func:`check_bounded` does of the low-order model's
    (:func:`~cmsgen.analysis.resonance.undamped_at`: two Sturm counts per frequency).

    Examples
    --------
    >>> from cmsgen.assembly.global_fe import assemble_global
    >>> from cmsgen.model.loader import load_structure
    >>> from pathlib import Path
    >>> f = Path(__file__).parents[3] / "models" / "imported_frame" / "imported_frame.toml"
    >>> s = load_structure(f)
    >>> warn_fe_undamped(s, assemble_global(s), np.array([1.0, 10.0]))    # no warning
    """
    try:
        with stage("global FE undamped natural frequencies"):
            at, fn = undamped_at(gfe.stiffness, gfe.mass, gfe.structural, gfe.viscous, freq,
                                 RESONANCE_RTOL, zero_bound=gfe.zero_bound)
    except SolverError as exc:
        warnings.warn(f"{file_prefix(structure.path)}"
                      f"whether a frequency of the sweep is at an undamped "
                      f"natural frequency of the global FE model was not checked ({exc})",
                      NumericalWarning, stacklevel=3)
        return
    if at:
        listed = ", ".join(f"{f:.9g}" for f in fn)
        warnings.warn(f"{file_prefix(structure.path)}{len(at)} frequency(ies) of the sweep (first "
                      f"{at[0]:.9g} Hz) at an undamped natural frequency of the global FE model "
                      f"({listed} Hz, on which no damping acts): its response there (the FE "
                      "values) is unbounded and the value shown is round-off; add damping or "
                      "move the sweep", NumericalWarning, stacklevel=3)
