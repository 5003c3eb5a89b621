"""The rigid-body motions of a frequency solve: null vectors of K, D and C, split off exactly
(:func:`rigid_split`, :func:`~cmsgen.analysis.frf.frf_direct`), or, where a damper holds them
(C S ≠ 0), kept in the solve in coordinates where their block is formed exactly
(:func:`rigid_coordinates`; sparse, :func:`held_extension`).

A dense model whose rigid-body motions a damper holds: with S (n, r) the M-orthonormal
rigid-body motions (K S = D S = 0, C S ≠ 0: a damper to ground on a free structure, a damped
free joint) the response cannot be split off as
:func:`~cmsgen.analysis.frf.frf_direct` does where C S = 0; solved whole in the original
coordinates it is the round-off of K's null space divided by ω² (the free tube with a damper
to ground, 1e-6 Hz: the tip 8.75 times its value, a moment-free rx 7e-18 where it is 0).
It is solved whole instead in the coordinates T = [S N] (N a basis of the M-orthogonal
complement of S, Sᵀ M N = 0), q = T y:

    Tᵀ (K + i D + iω C − ω² M) T y = Tᵀ Q,     Sᵀ K = Sᵀ D = 0 exactly, Sᵀ M S = I,

so that the rigid block holds iω Sᵀ C S − ω² I only, formed without cancellation. A sparse
model (the global FE) keeps its pattern with q = w + S y, Sᵀ M w = 0 (y = Sᵀ M q), and
X = K + i D made exactly null on S (X̃ = Pᵀ X P, :func:`null_correction`):

    [ X̃ + σ M S Sᵀ M + iω C − ω² M    (iω C − ω² M) S   ] [w]   [ Q  ]
    [ Sᵀ (iω C − ω² M)                iω Sᵀ C S − ω² I  ] [y] = [SᵀQ ]

(its Sᵀ-projected first row less the second gives σ Sᵀ M w = 0, so q = w + S y solves
(X̃ + iω C − ω² M) q = Q), the rank-2r update of X̃ + σ M S Sᵀ M bordered
(:func:`held_extension`). Solved whole instead, K's round-off along S divided by ω² is the
answer where the exact one is small: a joint rotation about a free axis whose torque no
hinge passes (the 17-digit frame's arm spinning between collinear free axes, exactly 0) was
−1.7e-6 rad at 0.05 Hz next to 0.39 rad elsewhere.

A model read with limited digits (a free imported component of 7 significant digits): its
K is null on the rigid-body motions only to the rounding of its values (‖K R‖ / ‖K‖ ‖R‖
= 1.9e-3 on model D of the 7-digit imported frame, far above ``RIGID_NULL``), yet the
motions are rigid — ``eig`` counts them so, their energy within the bound its digits resolve
as zero (:func:`~cmsgen.synthesis.solve.eigen_roundoff`).
:func:`~cmsgen.analysis.rigid_energy.rigid_part` accepts them on that bound (on their
energies, not on this residual), and :func:`null_correction` makes K and D exactly null on
them, ``Pᵀ X P`` with P = I − S Sᵀ M (the exact-null coordinates of :func:`rigid_coordinates`,
as a rank-2r update): a change of X within its rounding.
"""

from __future__ import annotations

import warnings

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from cmsgen.errors import ModelError, NumericalWarning

__all__ = ["RIGID_NULL", "bordered", "held_extension", "m_orthonormal", "null_correction",
           "null_residual", "rigid_coordinates", "rigid_split", "symmetric_congruence"]

#: ‖X S‖ ≤ RIGID_NULL ‖X‖ ‖S‖ (X = K, D, C): the rigid-body motions S are null vectors of X.
RIGID_NULL = 1e-8


def _norm(a) -> float:
    return float(spla.norm(a, 1) if sp.issparse(a) else np.linalg.norm(a, 1))


def null_residual(x, r: np.ndarray) -> float:
    """max over the columns r_j of ‖X r_j‖ / (‖X‖₁ ‖r_j‖) (0 for X = 0): r is null for X
    when this is at most RIGID_NULL.

    Examples
    --------
    >>> null_residual(np.array([[1.0, -1.0], [-1.0, 1.0]]), np.ones((2, 1)))
    0.0
    """
    scale = max(_norm(x), 1e-300)
    cols = np.linalg.norm(r, axis=0)
    return float((np.linalg.norm(np.asarray(x @ r), axis=0) / cols).max(initial=0.0)) / scale


def rigid_split(stiffness, mass, structural, viscous, rigid: np.ndarray
                ) -> np.ndarray | None:
    """S (n, r): ``rigid`` (n, r) made M-orthonormal, S = R L⁻ᵀ with Rᵀ M R = L Lᵀ, after
    checking it is null for K, D and C (‖X R‖ ≤ RIGID_NULL ‖X‖ ‖R‖).

    Not null for K or D: a ModelError (the motions are not rigid). Not null for C (viscous
    dampers on a rigid-body motion, e.g. a damped free joint): None, with a
    NumericalWarning — the split would not be exact, and the (sparse) response is solved
    whole (its round-off along the rigid motions ∝ 1 / ω²; a dense one is solved in
    :func:`rigid_coordinates` instead, without this check of C).

    Examples
    --------
    >>> k = np.array([[1.0, -1.0], [-1.0, 1.0]]); m = np.eye(2)
    >>> rigid_split(k, m, None, None, np.ones((2, 1))).round(6).tolist()
    [[0.707107], [0.707107]]
    """
    r = np.asarray(rigid, dtype=float).reshape(mass.shape[0], -1)
    for name, x in (("stiffness", stiffness), ("structural damping", structural),
                    ("viscous damping", viscous)):
        if x is None:
            continue
        res = null_residual(x, r)
        if res <= RIGID_NULL:
            continue
        what = (f"the rigid-body motions are not null vectors of the {name} (‖X r‖ / ‖X‖ ‖r‖"
                f" = {res:.2e} > {RIGID_NULL:g})")
        if name != "viscous damping":
            raise ModelError(f"{what}: they are not rigid")
        warnings.warn(f"{what}: dampers act on them, so their response is not split off and "
                      "the low-frequency response carries round-off ∝ 1/ω²",
                      NumericalWarning, stacklevel=3)
        return None
    return m_orthonormal(r, mass)


def symmetric_congruence(x, t: np.ndarray) -> np.ndarray:
    """Tᵀ X T (k, k) of a symmetric X (n, n; dense or sparse) and T (n, k), symmetrised
    against round-off.

    Examples
    --------
    >>> symmetric_congruence(np.diag([1.0, 3.0]), np.ones((2, 1))).tolist()
    [[4.0]]
    """
    y = t.T @ np.asarray(x @ t)
    return 0.5 * (y + y.T)


def m_orthonormal(r: np.ndarray, mass) -> np.ndarray:
    """S = R L⁻ᵀ (n, k), Rᵀ M R = L Lᵀ: the columns of R made M-orthonormal (Sᵀ M S = I),
    spanning the same space.

    Examples
    --------
    >>> m_orthonormal(np.ones((2, 1)), np.diag([1.0, 3.0])).round(6).tolist()
    [[0.5], [0.5]]
    """
    r = np.asarray(r, dtype=float)
    mr = r.T @ np.asarray(mass @ r)
    low = np.linalg.cholesky(0.5 * (mr + mr.T))
    return sla.solve_triangular(low, r.T, lower=True).T


def rigid_coordinates(stiffness: np.ndarray, mass: np.ndarray, structural: np.ndarray,
                      viscous: np.ndarray, force: np.ndarray, outputs: np.ndarray,
                      s: np.ndarray) -> tuple[np.ndarray, ...]:
    """K, M, D, C, Q and the output rows in the coordinates T = [S N] (module docstring):
    the rows and columns of S in Tᵀ K T and Tᵀ D T, and the S-N block of Tᵀ M T, set to 0.

    ``s`` (n, r): the rigid-body motions, M-orthonormal
    (:func:`~cmsgen.analysis.frf.m_orthonormal`).

    Examples
    --------
    A free pair of unit masses on a unit spring, a damper to ground on the first:

    >>> k, m = np.array([[1.0, -1.0], [-1.0, 1.0]]), np.eye(2)
    >>> c = np.diag([1.0, 0.0])
    >>> s = np.ones((2, 1)) / np.sqrt(2)
    >>> kt, mt, dt, ct, qt, yt = rigid_coordinates(k, m, 0 * k, c, np.array([1.0, 0]),
    ...                                            np.eye(2), s)
    >>> np.round(kt, 12).tolist(), np.round(mt, 12).tolist()
    ([[0.0, 0.0], [0.0, 2.0]], [[1.0, 0.0], [0.0, 1.0]])
    """
    r = s.shape[1]
    q_full = sla.qr(np.asarray(mass @ s), mode="full")[0]
    t = np.hstack([s, q_full[:, r:]])                   # Sᵀ M N = 0: N ⟂ M S

    def congruent(x, rigid_zero: bool) -> np.ndarray:
        y = symmetric_congruence(x, t)
        if rigid_zero:
            y[:r] = 0.0
            y[:, :r] = 0.0
        return y

    kt, dt = congruent(stiffness, True), congruent(structural, True)
    mt = congruent(mass, False)
    mt[:r, :r] = np.eye(r)
    mt[:r, r:] = 0.0
    mt[r:, :r] = 0.0
    ct = congruent(viscous, False)
    return kt, mt, dt, ct, t.T @ force, np.asarray(outputs @ t)


def null_correction(x, ms: np.ndarray, s: np.ndarray, shift: complex = 0.0
                    ) -> tuple[np.ndarray, np.ndarray]:
    """U (n, 2r), G (2r, 2r) with X + U G Uᵀ = Pᵀ X P + ``shift`` M S Sᵀ M, P = I − S (M S)ᵀ:
    X (symmetric, dense or sparse, real or complex) made exactly null on the M-orthonormal
    ``s`` (n, r), unchanged on their M-orthogonal complement (``ms`` = M S), plus the shift
    that keeps Z invertible (:func:`~cmsgen.analysis.frf.frf_direct`).
    U = [M S, X S], G = [[Sᵀ X S + shift I, −I], [−I, 0]].

    Examples
    --------
    >>> k = np.array([[1.0, -1.0005], [-1.0005, 1.0]]); s = np.ones((2, 1)) / np.sqrt(2)
    >>> u, g = null_correction(k, s, s)
    >>> kp = k + u @ g @ u.T
    >>> np.abs(kp @ s).max() < 1e-15, np.round(kp, 6).tolist()
    (True, [[1.00025, -1.00025], [-1.00025, 1.00025]])
    """
    xs = np.asarray(x @ s)
    a = s.T @ xs
    r = s.shape[1]
    eye = np.eye(r)
    g = np.block([[0.5 * (a + a.T) + shift * eye, -eye], [-eye, np.zeros((r, r))]])
    return np.hstack([ms, xs]), g


def bordered(u: np.ndarray, g: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """B = U and C = −G⁻¹ = [[0, I], [I, G₁₁]] (written exactly) of G of
    :func:`null_correction`: ``[[Z, B], [Bᵀ, C]]`` solves Z + U G Uᵀ, its Schur complement
    Z − B C⁻¹ Bᵀ, keeping Z's sparsity (2r dense rows and columns).

    Examples
    --------
    >>> g = np.array([[2.0, -1.0], [-1.0, 0.0]])
    >>> c = bordered(np.ones((3, 2)), g)[1]
    >>> c.tolist(), bool(np.allclose(-np.linalg.inv(g), c))
    ([[0.0, 1.0], [1.0, 2.0]], True)
    """
    r = g.shape[0] // 2
    corner = np.zeros_like(g)
    corner[:r, r:] = corner[r:, :r] = np.eye(r)
    corner[r:, r:] = g[:r, :r]
    return u, corner


def held_extension(stiffness, mass, structural, viscous, force: np.ndarray, outputs,
                   s: np.ndarray, sigma: complex) -> tuple:
    """K, M, D, C, Q and the output rows (sparse, n + 3r) of the module docstring's system
    in (w, the 2r border of the update, y) for M-orthonormal rigid-body motions ``s`` (n, r)
    that a damper holds; K + iD made exactly null on them (its S part set to 0) and shifted by
    ``sigma`` M S Sᵀ M. The response is the solve's output, nothing added.

    Examples
    --------
    The free pair on a unit spring with a damper to ground: the whole dense solve.

    >>> k, m, c = np.array([[1.0, -1.0], [-1.0, 1.0]]), np.eye(2), np.diag([1.0, 0.0])
    >>> x = held_extension(sp.csr_matrix(k), sp.csr_matrix(m), sp.csr_matrix((2, 2)),
    ...                    sp.csr_matrix(c), np.array([1.0, 0j]), np.eye(2),
    ...                    np.ones((2, 1)) / np.sqrt(2), 1.0 + 1j)
    >>> w = 0.5
    >>> z = (x[0] + 1j * x[2] + 1j * w * x[3] - w * w * x[1]).toarray()
    >>> got = x[5] @ np.linalg.solve(z, x[4])
    >>> bool(np.allclose(got, np.linalg.solve(k + 1j * w * c - w * w * m, [1.0, 0])))
    True
    """
    n, r = s.shape
    ms, cs = np.asarray(mass @ s), np.asarray(viscous @ s)
    border, corner = bordered(*null_correction(stiffness + 1j * structural, ms, s, sigma))
    z2, zr = sp.csr_matrix((2 * r, 2 * r)), sp.csr_matrix((2 * r, r))
    b = sp.csr_matrix(border)
    k = sp.bmat([[stiffness, b, None], [b.T, sp.csr_matrix(corner), None],
                 [None, None, sp.csr_matrix((r, r))]], format="csr")

    def coupled(x, xs, corner_block):      # [[X, 0, X S], [0, 0, 0], [Sᵀ X, 0, corner]]
        xs = sp.csr_matrix(xs)
        return sp.bmat([[x, sp.csr_matrix((n, 2 * r)), xs], [None, z2, zr],
                        [xs.T, zr.T, sp.csr_matrix(corner_block)]], format="csr")

    m = coupled(mass, ms, np.eye(r))
    c = coupled(viscous, cs, 0.5 * (s.T @ cs + (s.T @ cs).T))
    d = sp.block_diag([structural, sp.csr_matrix((3 * r, 3 * r))], format="csr")
    f = np.concatenate([force, np.zeros(2 * r), s.T @ force])
    out = sp.hstack([sp.csr_matrix(outputs), sp.csr_matrix((outputs.shape[0], 2 * r)),
                     sp.csr_matrix(outputs @ s)], format="csr")
    return k, m, d, c, f, out
