"""The modal state-space form: q = Φ η on the modal basis.

(``form="modal"`` of :func:`cmsgen.export.statespace.structure_ss.linear_system`.)

With Φ = [R | Φ_f] (:mod:`cmsgen.export.statespace.modal_basis`) the model ``M q̈ + C q̇ + K q = G u``
becomes, in modal coordinates η (rigid first, then the flexible modes by frequency),

    M̃ η̈ + C̃ η̇ + K̃ η = Φᵀ G u,   M̃ = diag(M_r, I),   K̃ = diag(0, Ω²),
    C̃ = Φᵀ C_v Φ + diag(0, 2 ζ_k ω_k + g_k ω_k),   g_k = φ_kᵀ D_s φ_k / ω_k²

(the damping of the physical form, :mod:`cmsgen.export.statespace.first_order`: viscous dampers C_v,
modal ζ, structural g → ζ = g / 2). K R = 0 and Rᵀ M Φ_f = 0 hold to round-off and are
taken as exact. The state is **interleaved**, one pair per mode,
``x = [η_1, η̇_1, η_2, η̇_2, …]``, named ``rigid:tx``, ``rigid:tx_dot``, …, ``mode:7``,
``mode:7_dot``, … (flexible modes numbered as in ``cmsgen eig``, rigid ones counted first).
Without viscous dampers A is block-diagonal: ``[[0, 1], [0, 0]]`` per rigid coordinate
(eigenvalues exactly 0) and ``[[0, 1], [−ω_k², −2 ζ_k ω_k]]`` per flexible mode. Viscous
dampers are projected in full: entries of Φᵀ C_v Φ within the round-off bound
``n ε (|Φ|ᵀ |C_v| |Φ|)`` of the product are set to 0, the rest kept — when off-diagonal
entries remain (``coupled``) the velocity columns of A couple the modes, and the ζ_k reported
are the diagonal ones. B rows are ``M_r⁻¹ Rᵀ G`` (M_r block-diagonal, inverted block by
block) and ``Φ_fᵀ G``; outputs ``y = C_d Φ η + C_v Φ η̇ + C_a Φ η̈``. Truncation keeps every
rigid coordinate and the ``K − r`` lowest flexible modes (a Galerkin projection).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import control
import numpy as np

from cmsgen.analysis.mode_cut import check_mode_cut
from cmsgen.errors import InputError
from cmsgen.export.statespace.modal_basis import ModalBasis
from cmsgen.validation import check_shape

__all__ = ["ModalSystem", "modal_to_ss"]


@dataclass(frozen=True, eq=False)
class ModalSystem:
    """The modal state-space model and its modes.

    Attributes
    ----------
    system : control.StateSpace
    basis : ModalBasis
    n_flexible : int
        Flexible modes kept.
    damping_ratio : ndarray (n_flexible,)
        ``C̃_kk / 2 ω_k`` of the kept flexible modes.
    coupled : bool
        Whether the projected viscous damping has off-diagonal entries (kept in A).
    """

    system: control.StateSpace
    basis: ModalBasis
    n_flexible: int
    damping_ratio: np.ndarray
    coupled: bool

    @property
    def frequencies_hz(self) -> np.ndarray:
        """Natural frequencies (Hz) of the kept flexible modes."""
        return self.basis.frequencies_hz[:self.n_flexible]

    def modes_json(self) -> list[dict]:
        """``[{"state", "frequency_hz", "damping_ratio"}]`` per kept flexible mode.

        Examples
        --------
        >>> mb = ModalBasis(np.ones((2, 1)), ("rigid:tx",), np.array([[2.0]]), (1,),
        ...                 np.array([[1.0], [-1.0]]) / np.sqrt(2.0), np.array([4.0 * np.pi ** 2]))
        >>> modal_to_ss(mb, np.eye(2)[:, :1], displacement=np.eye(2)[:1],
        ...             modal_damping=0.02).modes_json()
        [{'state': 'mode:2', 'frequency_hz': 1.0, 'damping_ratio': 0.02}]
        """
        r = self.basis.n_rigid
        return [{"state": f"mode:{r + k + 1}", "frequency_hz": float(f),
                 "damping_ratio": float(z)}
                for k, (f, z) in enumerate(zip(self.frequencies_hz, self.damping_ratio,
                                               strict=True))]


def _inv_blocks(m: np.ndarray, sizes: Sequence[int]) -> np.ndarray:
    out, start = np.zeros_like(m), 0
    for size in sizes:
        sl = slice(start, start + size)
        out[sl, sl] = np.linalg.inv(m[sl, sl])
        start += size
    return out


def _projected(phi: np.ndarray, c: np.ndarray) -> np.ndarray:
    """Φᵀ C Φ with the entries inside the round-off bound ``n ε |Φ|ᵀ|C||Φ|`` set to 0."""
    p = phi.T @ c @ phi
    bound = c.shape[0] * np.finfo(float).eps * (np.abs(phi).T @ np.abs(c) @ np.abs(phi))
    p[np.abs(p) <= bound] = 0.0
    return 0.5 * (p + p.T)


def modal_to_ss(basis: ModalBasis, input_matrix: np.ndarray, *,
                damping: np.ndarray | None = None, modal_damping: float | None = None,
                structural: np.ndarray | None = None,
                displacement: np.ndarray | None = None, velocity: np.ndarray | None = None,
                acceleration: np.ndarray | None = None, truncate: int | None = None,
                input_names: Sequence[str] | None = None,
                output_names: Sequence[str] | None = None) -> ModalSystem:
    """Modal state-space model (module docstring) of ``M q̈ + C q̇ + K q = G u``.

    Parameters
    ----------
    basis : ModalBasis
        Φ of (M, K).
    input_matrix : (n, m)
        G.
    damping, structural : (n, n), optional
        Viscous damping C_v and structural damping D_s.
    modal_damping : float, optional
        ζ added to every flexible mode.
    displacement, velocity, acceleration : (p_i, n), optional
        Output rows on q, q̇, q̈ (outputs stacked in this order).
    truncate : int, optional
        Keep the ``truncate`` lowest modes (every rigid coordinate included).

    Examples
    --------
    Two unit masses on a spring k = 4 (one rigid mode, ω = 2√2 rad/s), force on mass 1:

    >>> mb = ModalBasis(np.array([[1.0], [1.0]]), ("rigid:tx",), np.array([[2.0]]), (1,),
    ...                 np.array([[1.0], [-1.0]]) / np.sqrt(2.0), np.array([8.0]))
    >>> ms = modal_to_ss(mb, np.array([[1.0], [0.0]]), displacement=np.array([[1.0, 0.0]]),
    ...                  modal_damping=0.05)
    >>> ms.system.state_labels
    ['rigid:tx', 'rigid:tx_dot', 'mode:2', 'mode:2_dot']
    >>> ms.system.A.round(4).tolist()
    [[0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0], [0.0, 0.0, -8.0, -0.2828]]
    >>> ms.system.B.round(4).ravel().tolist(), ms.damping_ratio.tolist()
    ([0.0, 0.5, 0.0, 0.7071], [0.05])
    """
    n, r = basis.rigid.shape
    f = basis.flexible.shape[1]
    if truncate is not None:
        if not max(r, 1) <= truncate <= n:
            raise InputError(f"must be between {max(r, 1)} and {n} (the modal form keeps "
                             f"every one of the {r} rigid-body modes), got {truncate}",
                             key="truncate")
        check_mode_cut(np.concatenate([np.zeros(r), basis.omega2]), truncate, "truncate")
        f = truncate - r
    g = np.asarray(input_matrix, dtype=float).reshape(n, -1)
    outs = []
    for name, rows in (("displacement", displacement), ("velocity", velocity),
                       ("acceleration", acceleration)):
        arr = np.zeros((0, n)) if rows is None else np.atleast_2d(np.asarray(rows, float))
        check_shape(name, arr, (None, n))
        outs.append(arr)
    rig, flex, w2 = basis.rigid, basis.flexible[:, :f], basis.omega2[:f]
    phi = np.hstack([rig, flex])
    nm = r + f
    m_inv = _inv_blocks(basis.rigid_mass, basis.rigid_blocks)
    omega = np.sqrt(w2)
    coeff = 2.0 * (0.0 if modal_damping is None else float(modal_damping)) * omega
    if structural is not None and np.any(structural):
        coeff = coeff + np.einsum("ik,ij,jk->k", flex, structural, flex) / omega
    c_m = np.zeros((nm, nm))
    if damping is not None and np.any(damping):
        c_m = _projected(phi, np.asarray(damping, dtype=float))
    c_m[r:, r:] += np.diag(coeff)
    coupled = bool(np.any(c_m - np.diag(np.diag(c_m))))
    acc = np.zeros((nm, 2 * nm))                 # η̈ = acc @ [η; η̇] + b_m u (0.0 − x: no −0)
    acc[r:, r:nm] = 0.0 - np.diag(w2)
    acc[:r, nm:] = 0.0 - m_inv @ c_m[:r]
    acc[r:, nm:] = 0.0 - c_m[r:]
    b_m = np.vstack([m_inv @ (rig.T @ g), flex.T @ g])
    a_mat = np.block([[np.zeros((nm, nm)), np.eye(nm)], [acc]])
    b_mat = np.vstack([np.zeros_like(b_m), b_m])
    c_d, c_v, c_a = (o @ phi for o in outs)
    c_mat = np.vstack([np.hstack([c_d, np.zeros_like(c_d)]),
                       np.hstack([np.zeros_like(c_v), c_v]), c_a @ acc])
    d_mat = np.vstack([np.zeros((c_d.shape[0] + c_v.shape[0], g.shape[1])), c_a @ b_m])
    perm = np.ravel(np.column_stack([np.arange(nm), nm + np.arange(nm)]))
    names = list(basis.rigid_names) + [f"mode:{r + k + 1}" for k in range(f)]
    states = [s for name in names for s in (name, f"{name}_dot")]
    if not (b_mat.shape[1] and c_mat.shape[0]):
        raise InputError("a state-space model needs at least one input and one output")
    sys = control.ss(a_mat[np.ix_(perm, perm)], b_mat[perm], c_mat[:, perm], d_mat,
                     states=states,
                     inputs=list(input_names) if input_names is not None else
                     [f"u{i}" for i in range(g.shape[1])],
                     outputs=list(output_names) if output_names is not None else
                     [f"y{i}" for i in range(c_mat.shape[0])])
    zeta = np.diag(c_m)[r:] / (2.0 * omega) if f else np.zeros(0)
    return ModalSystem(sys, basis, f, zeta, coupled)
