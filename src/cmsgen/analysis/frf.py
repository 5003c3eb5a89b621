"""Harmonic frequency response (thesis section V-8): direct (V-82) and modal (V-87).

With harmonic nodal forces ``f e^{iωt}`` (complex amplitudes ``a e^{iφ}``) and generalised
force ``Q = G f`` the steady response ``q e^{iωt}`` solves, at every frequency,

    (K + i D + iω C − ω² M) q = Q                                    (V-82)

(D the structural damping Σ g_j K_j of V-83/V-84, C the viscous damping IV-25 … IV-29).
The modal form (:mod:`cmsgen.analysis.modal_frf`) keeps the k lowest mass-normalised
eigenvectors P (n, k), ``q = P p``:

    (Λ + i PᵀDP + iω PᵀCP − ω² I) p = PᵀQ                            (V-86, V-87)

A model with rigid-body modes (K singular) is solved with them split off exactly: with S
(n, r) M-orthonormal rigid-body motions (K S = D S = C S = 0) and P = I − S Sᵀ M,

    q = −S Sᵀ Q / ω² + P Z(ω)⁻¹ Pᵀ Q,    Z(ω) = K + i D + iω C − ω² M

(exact: Sᵀ Z = −ω² Sᵀ M). Z is nearly singular in S at low ω, and the solve's round-off
along S, ∝ ε ‖K‖ / ω², is what P removes (one factorisation per frequency still). A dense
Z is solved as Z + σ(1+i) M S Sᵀ M (σ = ‖K‖₁/‖M‖₁), which is invertible even where Z is
singular in floating point and has the same solution for the right side Pᵀ Q (its part
along S is 0 and that off S is unchanged); a sparse one as the bordered system
``[[Z, M S], [Sᵀ M, −I / σ(1+i)]]``, which keeps its pattern (r dense rows and columns).
With ``precision`` the motions are rigid on their energies, as ``eig`` counts them
(:func:`~cmsgen.analysis.rigid_energy.rigid_part`: a soft spring's direction is left to the
solve); data of limited digits (a free 7-digit imported component) leave K and D null on S
only to their rounding, and they are made exactly null, Pᵀ X P, by a rank-2r update
(:func:`~cmsgen.analysis.rigid_split.null_correction`, bordered when sparse). Motions a
damper holds (C S ≠ 0) are solved whole with their block exact (:mod:`~.rigid_split`).

Outputs are ``y = c q`` (displacement), ``iω y`` (velocity) or ``−ω² y`` (acceleration).
Sparse systems (global FE) are factorised once per frequency by SuperLU in symmetric mode
(the matrix is complex symmetric): a minimum-degree ordering of the pattern of K + M + D + C,
computed once, is applied to every frequency's matrix (about 6 × less fill than SuperLU's
default column ordering, no reordering per frequency), with threshold pivoting (``PIVOT``)
toward the diagonal; blocks of frequencies are tasks of a
:class:`~cmsgen.runtime.cluster.Runner` (parallel processes or a Dask cluster).
Dense (low-order) systems are solved with LAPACK on one thread (small dense work, see
:mod:`cmsgen.runtime.threads`); the modal system is k × k.
"""

from __future__ import annotations

import warnings

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from cmsgen.analysis.rigid_energy import NullPrecision, rigid_part
from cmsgen.analysis.rigid_split import (
    RIGID_NULL,
    _norm,
    bordered,
    held_extension,
    m_orthonormal,
    null_correction,
    null_residual,
    rigid_coordinates,
    rigid_split,
)
from cmsgen.errors import ModelError, NumericalWarning
from cmsgen.runtime import threads
from cmsgen.runtime.cluster import Runner

__all__ = ["FREQ_BLOCK", "PIVOT", "QUANTITIES", "RESOLVED_RCOND", "RIGID_NULL", "frf_direct",
           "m_orthonormal", "null_residual", "quantity_factor", "rigid_coordinates",
           "rigid_split", "symmetric_ordering"]

QUANTITIES: tuple[str, ...] = ("displacement", "velocity", "acceleration")
FREQ_BLOCK = 8  # frequencies per task of a sparse system (one factorisation each)
PIVOT = 0.01    # SuperLU threshold: the diagonal pivot is kept if ≥ PIVOT × the column's largest
#: A dense solve LAPACK calls ill-conditioned is resolved when its scaled reciprocal
#: condition is at least this (relative error ≲ ε / RESOLVED_RCOND ≈ 2e-4).
RESOLVED_RCOND = 1e-12


def quantity_factor(omega: np.ndarray, quantity: str) -> np.ndarray:
    """``1``, ``iω`` or ``−ω²`` (n_f,) turning displacements into the asked quantity.

    Examples
    --------
    >>> quantity_factor(np.array([2.0]), "acceleration").tolist()
    [(-4+0j)]
    """
    if quantity not in QUANTITIES:
        raise ModelError(f"quantity must be one of {', '.join(QUANTITIES)}, got {quantity!r}")
    w = np.asarray(omega, dtype=float)
    return {"displacement": np.ones_like(w) + 0j, "velocity": 1j * w,
            "acceleration": -(w ** 2) + 0j}[quantity]


def _zero_like(k, d):
    if d is None:
        return sp.csr_matrix(k.shape) if sp.issparse(k) else np.zeros(k.shape)
    return d


def symmetric_ordering(*matrices) -> np.ndarray:
    """A fill-reducing symmetric permutation p of the union pattern of ``matrices`` (sparse,
    square): SuperLU's minimum degree on the pattern of A + Aᵀ, so that ``Z[p][:, p]`` factorises
    with little fill for every Z of that pattern.

    The pattern is factorised once as ``B = Σ|A_k| + diag(row sums of Σ|A_k|) + I``,
    diagonally dominant, hence without pivoting; SuperLU's column permutation (which includes
    its elimination-tree postorder) is the ordering.

    Examples
    --------
    >>> a = sp.csc_matrix(np.array([[4.0, 1, 1, 1], [1, 4, 0, 0], [1, 0, 4, 0], [1, 0, 0, 4]]))
    >>> p = symmetric_ordering(a)
    >>> sorted(p.tolist()), int(p[-1])            # the dense row/column goes last: no fill
    ([0, 1, 2, 3], 0)
    """
    pattern = sum(abs(sp.csc_matrix(m)) for m in matrices)
    b = (pattern + sp.diags(np.asarray(pattern.sum(axis=1)).ravel() + 1.0)).tocsc()
    lu = spla.splu(b, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                   options={"SymmetricMode": True})
    p = np.empty_like(lu.perm_c)
    p[lu.perm_c] = np.arange(p.size)
    return p


def _sparse_chunk(base, viscous, mass, force, outputs, omega) -> np.ndarray:
    """Outputs (p, len(omega)) of the permuted sparse system, one factorisation per ω."""
    out = np.zeros((outputs.shape[0], omega.size), dtype=complex)
    with threads.small_dense():         # SuperLU's supernodes are small BLAS calls
        for i, w in enumerate(omega):
            z = (base + (1j * w) * viscous - (w * w) * mass).tocsc()
            lu = spla.splu(z, permc_spec="NATURAL", diag_pivot_thresh=PIVOT,
                           options={"SymmetricMode": True})
            out[:, i] = outputs @ lu.solve(force)
    return out


def _scaled_rcond(z, base, viscous, mass, w: float) -> float:
    """Reciprocal 1-norm condition of W Z W, W = diag(s)^(-1/2), s_i = |K_ii + iD_ii| +
    ω |C_ii| + ω² M_ii: the size of the terms Z's diagonal is formed from. A small entry of
    Z formed without cancellation (a damped rigid block, iω Sᵀ C S − ω² I) is then of unit
    size, one that is the round-off of a cancellation (K − ω² M at an undamped resonance) is
    still ε."""
    s = (np.abs(np.diag(base)) + w * np.abs(np.diag(np.asarray(viscous)))
         + w * w * np.abs(np.diag(np.asarray(mass))))
    s = 1.0 / np.sqrt(np.where(s > 0.0, s, 1.0))
    return float(1.0 / abs(np.linalg.cond(s[:, None] * z * s[None, :], 1)))


def _dense_chunk(base, viscous, mass, force, outputs, omega) -> np.ndarray:
    """Outputs (p, len(omega)) of the dense system, LAPACK on one thread below LARGE_DENSE.

    LAPACK's "ill-conditioned matrix" warning becomes one NumericalWarning naming the
    frequencies where Z(ω) is singular to round-off (an undamped resonance, a rigid-body
    motion K's round-off holds) and the response not resolved: where Z, scaled by the size of
    the terms it is formed from (:func:`_scaled_rcond`), is still conditioned worse than
    ``RESOLVED_RCOND`` (a damped rigid block, tiny but formed exactly, is resolved)."""
    out = np.zeros((outputs.shape[0], omega.size), dtype=complex)
    singular: list[tuple[float, float]] = []
    with threads.for_size(base.shape[0]):
        for i, w in enumerate(omega):
            z = base + (1j * w) * viscous - (w * w) * mass
            with warnings.catch_warnings(record=True) as seen:
                warnings.simplefilter("always", sla.LinAlgWarning)
                out[:, i] = outputs @ sla.solve(z, force, assume_a="sym")
            if any(issubclass(x.category, sla.LinAlgWarning) for x in seen):
                rc = _scaled_rcond(z, base, viscous, mass, w)
                if rc < RESOLVED_RCOND:
                    singular.append((float(w / (2.0 * np.pi)), rc))
    if singular:
        warnings.warn(f"{len(singular)} frequency(ies) (first {singular[0][0]:.9g} Hz) where "
                      "the system matrix K + iD + iωC − ω²M is singular to round-off "
                      f"(reciprocal condition {singular[0][1]:.1e}): the response there is "
                      "unbounded or not resolved, the value shown round-off", NumericalWarning,
                      stacklevel=2)
    return out


def _sparse_direct(k, m, d, c, force, outputs, omega, runner: Runner | None,
                   border: np.ndarray | None = None, corner: np.ndarray | None = None
                   ) -> np.ndarray:
    """The sparse solves; with ``border`` B (n, r) those of ``[[Z, B], [Bᵀ, corner]]`` on
    ``[Q; 0]`` (q is their first n entries: ``(Z − B corner⁻¹ Bᵀ) q = Q``)."""
    if border is not None:
        r = border.shape[1]
        b = sp.csr_matrix(border)
        k = sp.bmat([[k, b], [b.T, sp.csr_matrix(corner)]], format="csr")
        m, d, c = (sp.block_diag([x, sp.csr_matrix((r, r))], format="csr") for x in (m, d, c))
        force = np.concatenate([force, np.zeros(r, dtype=complex)])
        outputs = sp.hstack([sp.csr_matrix(outputs), sp.csr_matrix((outputs.shape[0], r))])
    p = symmetric_ordering(k, m, d, c)

    def perm(a):
        return sp.csc_matrix(a)[p][:, p].tocsc()

    base = (perm(k) + 1j * perm(d)).astype(complex)
    args = (base, perm(c).astype(complex), perm(m), force.astype(complex)[p],
            sp.csr_matrix(outputs)[:, p].tocsr())
    chunks = [omega[i:i + FREQ_BLOCK] for i in range(0, omega.size, FREQ_BLOCK)]
    runner = Runner(workers=1) if runner is None else runner
    done = runner.map(_sparse_chunk, chunks, shared=args, work=[c.size * k.shape[0]
                                                                for c in chunks],
                      label=f"FE frequencies (x{FREQ_BLOCK})")
    return np.hstack(done)


def frf_direct(stiffness, mass, force: np.ndarray, outputs, freq_hz: np.ndarray, *,
               structural=None, viscous=None, quantity: str = "displacement",
               rigid: np.ndarray | None = None, precision: NullPrecision | None = None,
               runner: Runner | None = None) -> np.ndarray:
    """Direct response (V-82): outputs (p, n_f) complex.

    Parameters
    ----------
    stiffness, mass, structural, viscous : (n, n) dense or sparse
        K, M, D (structural) and C (viscous); D, C optional.
    force : ndarray (n,) complex
        Generalised force Q.
    outputs : (p, n) dense or sparse
        Output rows c.
    freq_hz : ndarray (n_f,)
    quantity : str
    rigid : ndarray (n, r), optional
        The rigid-body motions (any basis of them; null vectors of K, D and C,
        :func:`rigid_split`), split off exactly (module docstring); every frequency > 0.
    precision : NullPrecision, optional
        What the data resolve as zero energy on them: the motions are rigid on their energies
        (:func:`~cmsgen.analysis.rigid_energy.rigid_part`, as ``eig`` counts them; directions
        above it are left to the solve), and K and D null on them only to it (limited digits)
        are made exactly null (``null_correction``), not refused.
    runner : Runner, optional
        Where the blocks of ``FREQ_BLOCK`` frequencies of a sparse system run
        (:mod:`cmsgen.runtime.cluster`; default: here); each frequency's solve is the same
        wherever it runs.

    Examples
    --------
    >>> k, m = np.array([[4.0]]), np.array([[1.0]])
    >>> frf_direct(k, m, np.array([1.0]), np.array([[1.0]]), np.array([0.0])).real.tolist()
    [[0.25]]
    """
    d = _zero_like(stiffness, structural)
    c = _zero_like(stiffness, viscous)
    omega = 2.0 * np.pi * np.asarray(freq_hz, dtype=float)
    rigid_resp, shift, border = 0.0, 0.0, (None, None)
    s_r, rounded = None, False
    r = None if rigid is None else np.asarray(rigid, dtype=float).reshape(mass.shape[0], -1)
    if r is not None and r.size and precision is not None:
        # rigid on their energies, as eig counts them; only to the data's digits: made null
        r, rounded = rigid_part(stiffness, structural, mass, r, precision)
    if r is not None and r.size:
        if np.any(omega == 0.0):
            raise ModelError("0 Hz: the response of the rigid-body modes is unbounded")
        k_chk, d_chk = (None, None) if rounded else (stiffness, structural)
        if null_residual(c, r) > RIGID_NULL:
            # a damper holds them: solved whole in coordinates where their block is exact
            s_h = rigid_split(k_chk, mass, d_chk, None, r)
            if sp.issparse(stiffness):                    # (w, border, y): K, D made null
                stiffness, mass, d, c, force, outputs = held_extension(
                    stiffness, mass, d, c, force, outputs, s_h,
                    (1 + 1j) * _norm(stiffness) / max(_norm(mass), 1e-300))
            else:                                         # the coordinates [S N]
                stiffness, mass, d, c, force, outputs = rigid_coordinates(
                    stiffness, mass, d, c, force, outputs.toarray() if sp.issparse(outputs)
                    else outputs, s_h)
        else:
            s_r = rigid_split(k_chk, mass, d_chk, viscous, r)
    if s_r is not None:
        ms = np.asarray(mass @ s_r)                       # M S (n, r)
        cs = np.asarray(outputs @ s_r)                    # c S (p, r)
        with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
            rigid_resp = -(cs @ (s_r.T @ force))[:, None] / (omega ** 2)[None, :]
        if not np.all(np.isfinite(rigid_resp)):
            raise ModelError(f"{float(freq_hz.min()):g} Hz: the response of the rigid-body "
                             "modes, ∝ 1/ω², overflows there")
        force = force - ms @ (s_r.T @ force)              # Pᵀ Q
        dense = outputs.toarray() if sp.issparse(outputs) else np.asarray(outputs)
        outputs = dense - cs @ ms.T                       # c P
        sigma = (1 + 1j) * _norm(stiffness) / max(_norm(mass), 1e-300)
        if rounded:                                       # Pᵀ Z P + σ(1+i) M S Sᵀ M
            u, g = null_correction(stiffness + 1j * d, ms, s_r, sigma)
            if sp.issparse(stiffness):
                border = bordered(u, g)
            else:
                shift = u @ g @ u.T
        elif sp.issparse(stiffness):                      # σ(1+i) M S Sᵀ M: Z invertible
            border = (ms, -np.eye(ms.shape[1]) / sigma)
        else:
            shift = sigma * (ms @ ms.T)
    if sp.issparse(stiffness):
        out = _sparse_direct(stiffness, mass, d, c, force, outputs, omega, runner, *border)
        return (out + rigid_resp) * quantity_factor(omega, quantity)
    chunks = [omega[i:i + FREQ_BLOCK] for i in range(0, omega.size, FREQ_BLOCK)]
    runner = Runner(workers=1) if runner is None else runner
    args = ((stiffness + 1j * d + shift).astype(complex), c, mass, force.astype(complex),
            outputs)
    done = runner.map(_dense_chunk, chunks, shared=args, work=[c.size * stiffness.shape[0]
                                                               for c in chunks],
                      label=f"frequencies (x{FREQ_BLOCK})")
    return (np.hstack(done) + rigid_resp) * quantity_factor(omega, quantity)
