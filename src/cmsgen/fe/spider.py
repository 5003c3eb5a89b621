"""Spiders: a new 6-DOF centre node joined to a set of nodes by an exact RBE2 or RBE3 element.

Both are exact constraint eliminations, never penalty stiffness. The model's DOFs ``u`` (6n)
are written as ``u = T u'`` over the new DOFs ``u'`` (6n + 6: the old layout, with the
eliminated DOFs absent, then the centre's 6 DOFs), and

    K' = Tᵀ K T,     M' = Tᵀ M T.

**RBE2** (rigid): every DOF of a dependent node i follows the centre c rigidly,

    u_i = u_c + θ_c × (x_i − x_c) = u_c − [r_i×] θ_c,     θ_i = θ_c   (rotations where present)

so the dependent DOFs are eliminated and the centre's 6 DOFs are independent.

**RBE3** (interpolation): the centre moves with the weighted least-squares rigid fit of the
nodes' translations, ``min Σ w_i |u_i − B_i [u_c; θ_c]|²`` with ``B_i = [I, −[r_i×]]``:

    [u_c; θ_c] = G u_n,     G = (Bᵀ W B)⁻¹ Bᵀ W     (6, 3k).

Six of the nodes' translations ``u_m``, chosen by a column-pivoted QR of G so that ``G_m``
(6, 6) is well conditioned, are eliminated, ``u_m = G_m⁻¹ (u_c − G_o u_o)``, and the centre's
DOFs take their place as independent coordinates.

**Held nodes.** An ANSYS ``.full`` file removes the rows and columns of DOFs it constrains
(:mod:`cmsgen.fe.io.ansys`): they are absent here. An RBE2 whose dependent nodes are all such
held nodes moves them with the centre. The couplings the file dropped follow from rigid-body
invariance of the free solid, ``K_fh T_h = −K_ff R_f`` (R_f: the centre's rigid motion at the
free DOFs), so with the relative motion ``w = u_f − R_f u_c``

    K' = Sᵀ K_ff S,  S = [I, −R_f],     M' = [[M_ff, 0], [0, 0]]

exactly for the stiffness; the mass the file kept on the held DOFs is lost with them.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp

from cmsgen.errors import ModelError
from cmsgen.fe.model import FEModel
from cmsgen.fe.rigid import skew

__all__ = ["RANK_TOL", "rbe2", "rbe3", "rbe3_eliminated", "rbe3_fit", "rigid_map"]

#: Smallest eigenvalue, relative to the largest, of the length-scaled 6 × 6 normal matrix of
#: a spider's rigid fit below which the centre's motion is not determined (collinear nodes).
RANK_TOL = 1e-10


def rigid_map(offsets: np.ndarray) -> np.ndarray:
    """Translations (3k, 6) of points at ``offsets`` (k, 3) from a centre moving ``[u_c; θ_c]``.

    ``u_i = u_c + θ_c × r_i = [I, −[r_i×]] [u_c; θ_c]``.

    Examples
    --------
    >>> rigid_map(np.array([[1.0, 0.0, 0.0]])) @ [0, 0, 0, 0, 0, 1.0]   # θ_z moves +y
    array([0., 1., 0.])
    """
    r = np.asarray(offsets, dtype=float).reshape(-1, 3)
    out = np.zeros((r.shape[0], 3, 6))
    out[:, :, :3] = np.eye(3)
    out[:, :, 3:] = -skew(r)
    return out.reshape(-1, 6)


def _scaled_rank_check(b: np.ndarray, w: np.ndarray, length: float, what: str) -> None:
    """Refuse a rigid fit whose (length-scaled) normal matrix is singular."""
    scale = np.r_[np.ones(3), np.full(3, 1.0 / length)]
    bs = b * scale
    lam = np.linalg.eigvalsh(bs.T @ (w[:, None] * bs))
    if lam[0] <= RANK_TOL * lam[-1]:
        raise ModelError(f"{what}: the centre's motion is not determined by the nodes (they "
                         "are collinear, coincident or too few, or the centre is far from "
                         "them; smallest/largest eigenvalue of the rigid fit "
                         f"{max(lam[0], 0.0) / lam[-1]:.1e})")


def rbe3_fit(offsets: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """Weighted least-squares rigid fit G (6, 3k): ``[u_c; θ_c] = G u_n``.

    ``G = (Bᵀ W B)⁻¹ Bᵀ W`` with ``B`` = :func:`rigid_map` (offsets) and W the weights
    repeated on each node's 3 translations. Raises :class:`ModelError` when the nodes are
    collinear (rotation about their line undetermined).

    Examples
    --------
    Three nodes in a triangle around the centre: G reproduces any rigid motion exactly.

    >>> r = np.array([[1.0, 0, 0], [0, 1.0, 0], [-1.0, -1.0, 0.5]])
    >>> g = rbe3_fit(r, np.ones(3))
    >>> q = np.array([0.1, -0.2, 0.3, 0.01, 0.02, -0.03])
    >>> bool(np.allclose(g @ (rigid_map(r) @ q), q))
    True
    """
    r = np.asarray(offsets, dtype=float).reshape(-1, 3)
    w = np.repeat(np.asarray(weights, dtype=float), 3)
    b = rigid_map(r)
    length = float(np.sqrt(np.mean(np.sum(r**2, axis=1)))) or 1.0
    _scaled_rank_check(b, w, length, "rbe3")
    return np.linalg.solve(b.T @ (w[:, None] * b), b.T * w)


def _extended(fe: FEModel, centre_id: int, centre: np.ndarray, t: sp.csr_matrix,
              absent: np.ndarray, kind: str, mass_t: sp.csr_matrix | None = None) -> FEModel:
    if fe.has_node(centre_id):
        raise ModelError(f"spider centre id {centre_id} is already a node of {fe.source}")
    mt = t if mass_t is None else mass_t
    k = (t.T @ fe.stiffness @ t).tocsr()
    m = (mt.T @ fe.mass @ mt).tocsr()
    k, m = (0.5 * (k + k.T)).tocsr(), (0.5 * (m + m.T)).tocsr()
    return FEModel(k, m, np.r_[fe.node_ids, centre_id],
                   np.vstack([fe.coords, np.asarray(centre, float).reshape(1, 3)]),
                   source=f"{fe.source} + {kind} spider {centre_id}",
                   absent=np.r_[absent, np.zeros(6, dtype=bool)], precision=fe.precision)


def _node_rows(fe: FEModel, nodes: np.ndarray) -> np.ndarray:
    return (6 * fe.node_indices(nodes)[:, None] + np.arange(6)).ravel()


def rbe2(fe: FEModel, centre_id: int, centre: np.ndarray, nodes: np.ndarray) -> FEModel:
    """``fe`` with a centre node ``centre_id`` at ``centre`` joined rigidly to ``nodes``.

    ``u_i = u_c + θ_c × (x_i − x_c)``, ``θ_i = θ_c`` for every present DOF of each dependent
    node i; ``u = T u'``, ``K' = Tᵀ K T``, ``M' = Tᵀ M T`` (module docstring). The dependent
    DOFs become absent. If every dependent DOF is absent (held by the source file, as ANSYS
    constrained DOFs are), the held form ``K' = Sᵀ K S``, ``S = [I, −R_f]`` is used.

    Raises :class:`ModelError` if the centre id exists or the dependent DOFs do not determine
    the centre's 6 DOFs (e.g. translations of collinear nodes only).

    Examples
    --------
    Two free unit masses 1 m apart on a spring k = 4 along x, both on an RBE2 at their
    midpoint: the spring cannot stretch (no stiffness left) and the centre carries 2 kg.

    >>> k6 = np.zeros((12, 12)); k6[np.ix_([0, 6], [0, 6])] = [[4, -4], [-4, 4]]
    >>> m6 = np.diag(np.tile([1.0, 1, 1, 1e-3, 1e-3, 1e-3], 2))
    >>> fe = FEModel(sp.csr_matrix(k6), sp.csr_matrix(m6), np.array([1, 2]),
    ...              np.array([[-0.5, 0, 0], [0.5, 0, 0]]))
    >>> s = rbe2(fe, 9, np.zeros(3), np.array([1, 2]))
    >>> s.n_nodes, abs(s.stiffness).max(), s.mass[12, 12], s.absent[:12].all()
    (3, 0.0, 2.0, True)
    """
    centre = np.asarray(centre, dtype=float)
    k = fe.node_indices(nodes)
    rows = _node_rows(fe, nodes)
    n6 = fe.n_dof
    per_node = np.zeros((k.size, 6, 6))
    per_node[:, :3] = rigid_map(fe.coords[k] - centre).reshape(-1, 3, 6)
    per_node[:, 3:, 3:] = np.eye(3)
    dep = per_node.reshape(-1, 6)
    present = ~fe.absent[rows]
    if not present.any():
        return _held(fe, centre_id, centre, nodes)
    empty = ~present.reshape(-1, 6).any(axis=1)
    if empty.any():
        raise ModelError(f"rbe2: node {int(np.asarray(nodes)[empty][0])} has no DOFs in the "
                         "model (held by its file?) while other spider nodes have: a spider "
                         "joins either free nodes or only held ones")
    length = float(np.sqrt(np.mean(np.sum((fe.coords[k] - centre) ** 2, axis=1)))) or 1.0
    _scaled_rank_check(dep[present], np.ones(int(present.sum())), length, "rbe2")
    keep = np.setdiff1d(np.arange(n6), rows)
    r = np.r_[keep, np.repeat(rows, 6)]
    c = np.r_[keep, np.tile(n6 + np.arange(6), rows.size)]
    v = np.r_[np.ones(keep.size), dep.ravel()]
    t = sp.csr_matrix((v, (r, c)), shape=(n6, n6 + 6))
    absent = fe.absent.copy()
    absent[rows] = True
    return _extended(fe, centre_id, centre, t, absent, "rbe2")


def _held(fe: FEModel, centre_id: int, centre: np.ndarray, nodes: np.ndarray) -> FEModel:
    """RBE2 on held (absent) nodes: ``K' = Sᵀ K S``, ``S = [I, −R_f]``, ``M' = diag(M, 0)``."""
    held = fe.coords[fe.node_indices(nodes)] - centre
    length = float(np.sqrt(np.mean(np.sum(held**2, axis=1)))) or 1.0
    _scaled_rank_check(rigid_map(held), np.ones(3 * held.shape[0]), length, "rbe2")
    n6 = fe.n_dof
    act = fe.active_dofs
    per_node = np.zeros((fe.n_nodes, 6, 6))
    per_node[:, :3] = rigid_map(fe.coords - centre).reshape(-1, 3, 6)
    per_node[:, 3:, 3:] = np.eye(3)
    rig = per_node.reshape(-1, 6)[act]
    r = np.r_[np.arange(n6), np.repeat(act, 6)]
    c = np.r_[np.arange(n6), np.tile(n6 + np.arange(6), act.size)]
    s = sp.csr_matrix((np.r_[np.ones(n6), -rig.ravel()], (r, c)), shape=(n6, n6 + 6))
    p = sp.eye(n6, n6 + 6, format="csr")
    return _extended(fe, centre_id, centre, s, fe.absent.copy(), "rbe2 (held nodes)", p)


def rbe3_eliminated(g: np.ndarray) -> np.ndarray:
    """The six of the nodes' translations (columns of the RBE3 map G (6, 3k),
    :func:`rbe3_fit`: node j's ux, uy, uz are columns 3j … 3j + 2) that :func:`rbe3`
    eliminates: those a column-pivoted QR of G picks first, ascending.

    Examples
    --------
    >>> xyz = np.array([[1.0, 0, 0], [0, 1.0, 0], [-1.0, -1.0, 0]])
    >>> rbe3_eliminated(rbe3_fit(xyz, np.ones(3))).size
    6
    """
    piv = sla.qr(g, mode="r", pivoting=True)[1]
    return np.sort(piv[:6])


def rbe3(fe: FEModel, centre_id: int, centre: np.ndarray, nodes: np.ndarray,
         weights: np.ndarray | None = None) -> FEModel:
    """``fe`` with a centre node ``centre_id`` at ``centre`` that interpolates ``nodes`` (RBE3).

    ``[u_c; θ_c] = G u_n`` (:func:`rbe3_fit`, weights equal by default); six translations
    ``u_m`` chosen by a column-pivoted QR of G are eliminated, ``u_m = G_m⁻¹ (u_c − G_o u_o)``,
    and ``K' = Tᵀ K T``, ``M' = Tᵀ M T``. No stiffness is added: the nodes keep their own
    deformation, the centre carries the load-distributing average.

    Raises :class:`ModelError` for a node without its three translations, collinear nodes or
    a centre id that exists.

    Examples
    --------
    Three free unit point masses around the centre: the new model keeps 9 − 6 + 6 DOFs, and a
    rigid translation x of every kept DOF and the centre still carries 3 kg.

    >>> xyz = np.array([[1.0, 0, 0], [0, 1.0, 0], [-1.0, -1.0, 0]])
    >>> m6 = sp.diags(np.tile([1.0, 1, 1, 0, 0, 0], 3)).tocsr()
    >>> absent = np.tile([False] * 3 + [True] * 3, 3)
    >>> fe = FEModel(sp.csr_matrix((18, 18)), m6, np.array([1, 2, 3]), xyz, absent=absent)
    >>> s = rbe3(fe, 10, np.zeros(3), np.array([1, 2, 3]))
    >>> v = np.zeros(24); v[0:24:6] = 1.0; v[s.absent] = 0.0
    >>> int((~s.absent).sum()), round(float(v @ (s.mass @ v)), 12)
    (9, 3.0)
    """
    centre = np.asarray(centre, dtype=float)
    nodes = np.asarray(nodes, dtype=np.int64)
    w = np.ones(nodes.size) if weights is None else np.asarray(weights, dtype=float)
    k = fe.node_indices(nodes)
    trans = (6 * k[:, None] + np.arange(3)).ravel()
    if fe.absent[trans].any():
        bad = int(nodes[np.flatnonzero(fe.absent[trans].reshape(-1, 3).any(axis=1))[0]])
        raise ModelError(f"rbe3: node {bad} lacks some of its translations ux, uy, uz")
    g = rbe3_fit(fe.coords[k] - centre, w)
    m = rbe3_eliminated(g)
    o = np.setdiff1d(np.arange(g.shape[1]), m)
    gm_inv = np.linalg.inv(g[:, m])
    n6 = fe.n_dof
    keep = np.setdiff1d(np.arange(n6), trans[m])
    dm = trans[m]
    r = np.r_[keep, np.repeat(dm, o.size), np.repeat(dm, 6)]
    c = np.r_[keep, np.tile(trans[o], 6), np.tile(n6 + np.arange(6), 6)]
    v = np.r_[np.ones(keep.size), (-gm_inv @ g[:, o]).ravel(), gm_inv.ravel()]
    t = sp.csr_matrix((v, (r, c)), shape=(n6, n6 + 6))
    absent = fe.absent.copy()
    absent[dm] = True
    return _extended(fe, centre_id, centre, t, absent, "rbe3")
