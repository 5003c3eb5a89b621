"""First-order state-space form of a damped second-order model, written to .npz / .mat.

For ``M q̈ + C q̇ + K q = B u`` with x = [q; q̇] (2n,)

    ẋ = A x + B_s u,    A = [[0, I], [−M⁻¹K, −M⁻¹C]],    B_s = [[0], [M⁻¹B]]      (2n, 2n), (2n, m)
    y = [C_d q; C_v q̇; C_a q̈] = C x + D u,   C_a rows: C_a [−M⁻¹K, −M⁻¹C], D = C_a M⁻¹ B

The damping C is the model's viscous damping plus, on the undamped modes φ_k (φ_kᵀ M φ_k = 1,
frequency ω_k), modal viscous damping ζ_k and the structural damping turned into the
equivalent viscous ratio of the time domain, ζ_k = g_k / 2 with the modal loss factor
``g_k = φ_kᵀ D_s φ_k / ω_k²`` (``D_s = g K`` for a uniform factor g, thesis V-83/V-84):

    C = C_v + M Φ diag(2 ζ_k ω_k + φ_kᵀ D_s φ_k / ω_k) Φᵀ M        (rigid modes, ω_k = 0: none)

A mode is rigid as ``cmsgen eig`` classifies it (:mod:`cmsgen.analysis.zero_modes`):
|λ_k| ≤ max((2π f_c)², η_k), the absolute cut-off f_c (``RIGID_HZ``) and the round-off η_k of
its energy; never relative to λ_max (a 100 m boom's 0.01 Hz fundamental is 2.7e-12 λ_max).

(exact at the resonances, a frequency-independent approximation of hysteretic damping
elsewhere). Modal truncation to the K lowest modes projects q = Φ_K p (p mass-normalised).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path

import control
import numpy as np
import scipy.io
import scipy.linalg as sla

from cmsgen.analysis.mode_cut import check_mode_cut
from cmsgen.analysis.zero_modes import RIGID_HZ, classify_modes
from cmsgen.errors import InputError, ModelError, SolverError
from cmsgen.validation import check_finite, check_shape

__all__ = ["read_ss", "second_order_to_ss", "structural_viscous", "write_ss"]


def _rows(name: str, a: np.ndarray | None, n: int) -> np.ndarray:
    if a is None:
        return np.zeros((0, n))
    arr = np.atleast_2d(np.asarray(a, dtype=float))
    check_shape(name, arr, (None, n))
    return arr


def _modal_viscous(lam: np.ndarray, phi: np.ndarray, zeta, structural, flex: np.ndarray
                   ) -> np.ndarray:
    """Diagonal ``2 ζ_k ω_k + φ_kᵀ D_s φ_k / ω_k`` (rigid modes, ``flex`` False: 0)."""
    n = lam.size
    omega = np.sqrt(np.where(flex, lam, 1.0))
    z = np.broadcast_to(np.asarray(0.0 if zeta is None else zeta, dtype=float), (n,))
    coeff = 2.0 * z * omega
    if structural is not None:
        ds = np.asarray(structural, dtype=float)
        g_k = np.einsum("ik,ij,jk->k", phi, ds, phi) / omega ** 2
        coeff = coeff + g_k * omega            # 2 (g_k / 2) ω_k
    return np.where(flex, coeff, 0.0)


def structural_viscous(mass: np.ndarray, stiffness: np.ndarray,
                       structural: float | np.ndarray, *, rigid_hz: float = RIGID_HZ,
                       rigid_bound: Callable[[np.ndarray], np.ndarray] | None = None
                       ) -> np.ndarray:
    """The viscous equivalent of structural damping D_s on the undamped modes of (K, M):

        C_s = M Φ diag(φ_kᵀ D_s φ_k / ω_k) Φᵀ M,   ζ_k = g_k / 2,   g_k = φ_kᵀ D_s φ_k / ω_k²

    (module docstring; rigid modes as eig classifies them: none). It is symmetric positive
    semi-definite for D_s ⪰ 0 (q̇ᵀ C_s q̇ ≥ 0: energy is only dissipated), and the rows and
    columns of coordinates without stiffness (rigid-body and joint coordinates, K's row and
    column exactly zero, to which the flexible modes are M-orthogonal) are exactly zero:
    it damps no rigid motion, at rest or turned. ``second_order_to_ss(M, K, B,
    damping=C_v + C_s)`` is ``second_order_to_ss(M, K, B, damping=C_v, structural=D_s)``.

    Examples
    --------
    >>> m, k = np.diag([1.0, 2.0]), np.array([[0.0, 0.0], [0.0, 8.0]])
    >>> structural_viscous(m, k, 0.1).round(12).tolist()   # 2 ζ ω m = 2 (0.05) (2) (2)
    [[0.0, 0.0], [0.0, 0.4]]
    """
    m_, k_ = np.asarray(mass, dtype=float), np.asarray(stiffness, dtype=float)
    n = m_.shape[0]
    ds = structural * k_ if np.ndim(structural) == 0 else np.asarray(structural, float)
    check_shape("structural", ds, (n, n))
    try:
        lam, phi = sla.eigh(k_, m_)
    except np.linalg.LinAlgError as exc:
        raise SolverError(f"mass matrix not positive definite: {exc}") from None
    lam, phi, hz, _ = classify_modes(lam, phi, k_, m_, rigid_hz, rigid_bound)    # as eig
    mp = m_ @ phi
    c_s = (mp * _modal_viscous(lam, phi, None, ds, hz > 0.0)) @ mp.T
    c_s = 0.5 * (c_s + c_s.T)
    free = np.flatnonzero(~k_.any(axis=0) & ~k_.any(axis=1))
    c_s[free, :] = 0.0
    c_s[:, free] = 0.0
    return c_s


def second_order_to_ss(mass: np.ndarray, stiffness: np.ndarray, input_matrix: np.ndarray, *,
                       damping: np.ndarray | None = None,
                       modal_damping: float | np.ndarray | None = None,
                       structural: float | np.ndarray | None = None,
                       displacement: np.ndarray | None = None,
                       velocity: np.ndarray | None = None,
                       acceleration: np.ndarray | None = None,
                       truncate: int | None = None,
                       rigid_hz: float = RIGID_HZ,
                       rigid_bound: Callable[[np.ndarray], np.ndarray] | None = None,
                       coordinate_names: Sequence[str] | None = None,
                       input_names: Sequence[str] | None = None,
                       output_names: Sequence[str] | None = None,
                       as_system: bool = True) -> control.StateSpace | tuple:
    """State-space model (module docstring) of ``M q̈ + C q̇ + K q = B u``.

    Parameters
    ----------
    mass, stiffness : (n, n)
        M (symmetric positive definite) and K (symmetric).
    input_matrix : (n, m)
        B, generalised forces per unit input.
    damping : (n, n), optional
        Viscous damping C_v.
    modal_damping : float or (n,), optional
        ζ_k of the undamped modes (ascending), added as viscous damping.
    structural : float or (n, n), optional
        Uniform structural damping factor g (D_s = g K) or the matrix D_s; ζ_k = g_k / 2.
    displacement, velocity, acceleration : (p_i, n), optional
        Output rows on q, q̇ and q̈ (outputs are stacked in this order).
    truncate : int, optional
        Keep only the ``truncate`` lowest modes: the states are then their mass-normalised
        modal coordinates, x = [η; η̇], named ``mode:k``, ``mode:k_dot`` (k = 1 … truncate, the
        k-th lowest mode, as the modal form of :mod:`cmsgen.export.statespace.modal_ss`
        numbers them).
    rigid_hz : float
        Rigid-body cut-off f_c (Hz) of the classification (module docstring).
    rigid_bound : callable, optional
        η_k (k,) of mass-normalised vectors (n, k), the round-off of their energy (default
        :func:`~cmsgen.analysis.zero_modes.roundoff` of K;
        :func:`~cmsgen.synthesis.solve.eigen_roundoff` for a synthesised model, as eig).
    coordinate_names, input_names, output_names : sequence of str, optional
    as_system : bool
        False: return the arrays ``(A, B, C, D, state_names)`` instead (any number of inputs
        and outputs, zero included, which ``control.StateSpace`` does not accept).

    Examples
    --------
    >>> sys = second_order_to_ss(np.eye(1), 4.0 * np.eye(1), np.eye(1),
    ...                          displacement=np.eye(1), modal_damping=0.1)
    >>> np.sort_complex(np.linalg.eigvals(sys.A)).round(6).tolist()      # −ζω ± jω√(1−ζ²)
    [(-0.2-1.989975j), (-0.2+1.989975j)]
    >>> sys.state_labels
    ['q0', 'q0_dot']
    """
    m_ = np.asarray(mass, dtype=float)
    n = m_.shape[0]
    check_shape("mass", m_, (n, n))
    k_ = np.asarray(stiffness, dtype=float)
    check_shape("stiffness", k_, (n, n))
    b_ = np.asarray(input_matrix, dtype=float).reshape(n, np.size(input_matrix) // max(n, 1))
    c_v = np.zeros((n, n)) if damping is None else np.asarray(damping, dtype=float)
    check_shape("damping", c_v, (n, n))
    for nm, a in (("mass", m_), ("stiffness", k_), ("input_matrix", b_), ("damping", c_v)):
        check_finite(nm, a)
    outs = [_rows(nm, a, n) for nm, a in (("displacement", displacement),
                                          ("velocity", velocity),
                                          ("acceleration", acceleration))]
    try:
        lam, phi = sla.eigh(k_, m_)
    except np.linalg.LinAlgError as exc:
        raise SolverError(f"mass matrix not positive definite: {exc}") from None
    lam, phi, hz, _ = classify_modes(lam, phi, k_, m_, rigid_hz, rigid_bound)    # as eig
    flex = hz > 0.0
    ds = None
    if structural is not None:
        ds = structural * k_ if np.ndim(structural) == 0 else np.asarray(structural, float)
        check_shape("structural", ds, (n, n))
    if modal_damping is not None and np.ndim(modal_damping) == 1:
        check_shape("modal_damping", np.asarray(modal_damping), (n,))
    coeff = _modal_viscous(lam, phi, modal_damping, ds, flex)
    mp = m_ @ phi
    c_tot = c_v + (mp * coeff) @ mp.T
    names = list(coordinate_names) if coordinate_names is not None else [
        f"q{i}" for i in range(n)]
    if len(names) != n:
        raise ModelError(f"{len(names)} coordinate names for {n} coordinates")
    if truncate is not None:
        n_rigid = int(np.count_nonzero(~flex))
        if not max(1, n_rigid) <= truncate <= n:
            low = (f"{n_rigid} (the rigid-body modes, kept whole: any fewer is an arbitrary "
                   "part of them)" if n_rigid else "1")
            raise InputError(f"must be between {low} and {n} (the order of the model), got "
                             f"{truncate}", key="truncate")
        check_mode_cut(np.where(flex, lam, 0.0), truncate, "truncate")
        p = phi[:, :truncate]
        # the rigid-body modes at exactly ω² = 0 (as eig classifies them), not at round-off
        lam_t = np.where(flex[:truncate], lam[:truncate], 0.0)
        m_, k_, c_tot = np.eye(truncate), np.diag(lam_t), p.T @ c_tot @ p
        b_, outs = p.T @ b_, [o @ p for o in outs]
        names, n = [f"mode:{k + 1}" for k in range(truncate)], truncate
    fac = sla.cho_factor(m_)
    mk, mc, mb = (sla.cho_solve(fac, a) for a in (k_, c_tot, b_))
    a_mat = np.block([[np.zeros((n, n)), np.eye(n)], [-mk, -mc]])
    b_mat = np.vstack([np.zeros((n, b_.shape[1])), mb])
    c_d, c_vel, c_a = outs
    c_mat = np.vstack([np.hstack([c_d, np.zeros_like(c_d)]),
                       np.hstack([np.zeros_like(c_vel), c_vel]),
                       c_a @ a_mat[n:]])
    d_mat = np.vstack([np.zeros((c_d.shape[0] + c_vel.shape[0], b_.shape[1])), c_a @ mb])
    states = names + [f"{s}_dot" for s in names]
    if not as_system:
        return a_mat, b_mat, c_mat, d_mat, states
    if not (b_mat.shape[1] and c_mat.shape[0]):
        raise InputError("a state-space model needs at least one input and one output")
    return control.ss(a_mat, b_mat, c_mat, d_mat, states=states,
                      inputs=list(input_names) if input_names is not None else
                      [f"u{i}" for i in range(b_mat.shape[1])],
                      outputs=list(output_names) if output_names is not None else
                      [f"y{i}" for i in range(c_mat.shape[0])])


def write_ss(path: str | Path, sys: control.StateSpace) -> Path:
    """Write A, B, C, D (and the state, input and output names) to ``.npz`` or ``.mat``.

    The file is written atomically (temporary + rename). ``.mat`` is MATLAB 5 (scipy.io),
    names as cell arrays of strings.

    Examples
    --------
    >>> import tempfile
    >>> sys = second_order_to_ss(np.eye(1), np.eye(1), np.eye(1), displacement=np.eye(1))
    >>> p = write_ss(Path(tempfile.mkdtemp()) / "m.mat", sys)
    >>> back = read_ss(p)
    >>> bool((back.A == sys.A).all()), back.state_labels
    (True, ['q0', 'q0_dot'])
    """
    from cmsgen.tempfiles import atomic_write

    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in (".npz", ".mat"):
        raise InputError(f"{path}: the output file must be NAME.npz or NAME.mat", key="path")
    arrays = {"A": sys.A, "B": sys.B, "C": sys.C, "D": sys.D}
    names = {"state_names": sys.state_labels, "input_names": sys.input_labels,
             "output_names": sys.output_labels}

    def write(tmp: Path) -> None:
        with tmp.open("wb") as f:
            if suffix == ".npz":
                np.savez(f, **arrays, **{k: np.array(v, dtype=str) for k, v in names.items()})
            else:
                scipy.io.savemat(f, {**arrays, **{k: np.array(v, dtype=object)
                                                  for k, v in names.items()}})
    return atomic_write(path, write)


def read_ss(path: str | Path) -> control.StateSpace:
    """Read a model written by :func:`write_ss` back as a named ``control.StateSpace``.

    See Also
    --------
    write_ss

    Examples
    --------
    >>> import tempfile
    >>> sys = second_order_to_ss(np.eye(1), 4.0 * np.eye(1), np.eye(1), displacement=np.eye(1),
    ...                          input_names=["f"], output_names=["x"])
    >>> with tempfile.TemporaryDirectory() as d:
    ...     back = [read_ss(write_ss(Path(d) / f"m{ext}", sys)) for ext in (".npz", ".mat")]
    >>> [np.array_equal(b.A, sys.A) and np.array_equal(b.D, sys.D) for b in back]
    [True, True]
    >>> np.sort(np.linalg.eigvals(back[1].A).imag).round(6).tolist()      # ω = 2 rad/s
    [-2.0, 2.0]
    >>> back[1].state_labels, back[1].input_labels, back[0].output_labels
    (['q0', 'q0_dot'], ['f'], ['x'])
    """
    path = Path(path)
    if path.suffix.lower() == ".npz":
        with np.load(path) as z:
            data = {k: z[k] for k in z.files}
        label = {k: [str(s) for s in data[k]] for k in ("state_names", "input_names",
                                                        "output_names")}
    else:
        data = scipy.io.loadmat(path)
        label = {k: [str(np.asarray(s).reshape(-1)[0]) for s in np.ravel(data[k])]
                 for k in ("state_names", "input_names", "output_names")}
    return control.ss(data["A"], data["B"], data["C"], data["D"], states=label["state_names"],
                      inputs=label["input_names"], outputs=label["output_names"])
