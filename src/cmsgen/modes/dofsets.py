"""DOF sets of a component in its structure (thesis Figure II-1): B, C, S, R, I, H.

The rotational DOFs of every interface node are turned into the joint frame by the
orthogonal transformation ``u = T u_l`` (T (6n, 6n) block-diagonal, ``θ = F θ_joint``),
so that the interface constraints C are plain DOFs of ``K_l = Tᵀ K T``, ``M_l = Tᵀ M T``:

    T = {B} + {C} + {I} + {H},     C = S + R

B: all DOFs of the boundary nodes; C: at each joint the translations and the locked
rotations; H: all DOFs of the imaginary nodes; I: the rest (absent DOFs excluded).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from cmsgen.errors import ModeSetError
from cmsgen.fe.model import FEModel
from cmsgen.fe.rigid import rigid_body_modes
from cmsgen.modes.characterisation import RANK_TOL, Characterisation, select_nonredundant
from cmsgen.modes.interface import Interface

__all__ = ["DofSets", "build_dof_sets", "joint_frames"]


@dataclass(frozen=True, eq=False)
class DofSets:
    """Physical coordinate sets of a component, as DOF indices of the local layout.

    Indices address rows of ``T`` (6n layout); interface rotations are joint-frame DOFs.

    Attributes
    ----------
    transform : scipy.sparse.csr_matrix, shape (6n, 6n)
        Orthogonal T with ``u = T u_l``.
    boundary, interface, nonredundant, redundant, imaginary, internal : ndarray of int
        B, C, S, R, H and I (sorted).
    inboard : ndarray of int
        The C DOFs of the inboard interface (subset of C; empty for a root).
    interface_owner : ndarray of int, shape (c,)
        Position in the interface list of the (first) joint owning each C DOF.
    imaginary_nodes : tuple of int
        Node ids of H.

    Examples
    --------
    See :func:`build_dof_sets`.
    """

    transform: sp.csr_matrix
    boundary: np.ndarray
    interface: np.ndarray
    nonredundant: np.ndarray
    redundant: np.ndarray
    imaginary: np.ndarray
    internal: np.ndarray
    inboard: np.ndarray
    interface_owner: np.ndarray
    imaginary_nodes: tuple[int, ...]


def joint_frames(interfaces: Sequence[Interface]) -> dict[int, tuple[np.ndarray, np.ndarray]]:
    """Per interface node: joint frame F (3, 3) and locked mask (3,) of all its joints.

    Joints sharing a node and a frame OR their locked flags; otherwise the locked axes of
    all of them are combined by an SVD whose leading columns span them.

    Examples
    --------
    >>> fr = joint_frames([Interface(4, np.eye(3), (True, False, False), True)])
    >>> fr[4][1].tolist()
    [True, False, False]
    """
    out: dict[int, tuple[np.ndarray, np.ndarray]] = {}
    for node in dict.fromkeys(j.node for j in interfaces):
        joints = [j for j in interfaces if j.node == node]
        if all(np.allclose(j.frame, joints[0].frame, atol=1e-12) for j in joints):
            locked = np.any([j.locked for j in joints], axis=0)
            out[node] = (joints[0].frame, locked)
            continue
        axes = np.hstack([j.locked_axes for j in joints])
        u, sv, _ = np.linalg.svd(axes) if axes.size else (np.eye(3), np.zeros(0), None)
        k = int(np.count_nonzero(sv > RANK_TOL * max(sv.max(initial=0.0), 1.0)))
        out[node] = (_canonical_frame(u, k), np.arange(3) < k)
    return out


def _first_near(values: np.ndarray, target: float) -> int:
    """The first index whose value is within 1e-9 of ``target`` (ties of round-off)."""
    return int(np.flatnonzero(np.abs(values - target) <= 1e-9)[0])


def _canonical_frame(u: np.ndarray, k: int) -> np.ndarray:
    """A right-handed frame (3, 3) whose first k columns span the same axes as u[:, :k].

    The SVD's basis of the locked span is round-off's (its signs, and any basis of a
    repeated singular value), so the frame is rebuilt from the span alone: k = 0 or 3, the
    component frame I; k = 1 or 2, the unit normal n of the one-dimensional part (the locked
    axis, or the free one) with its largest component positive, then a = the component
    axis least aligned with n, projected off n, and b = n × a.
    """
    if k in (0, 3):
        return np.eye(3)
    n = u[:, 0] if k == 1 else u[:, 2]
    n = n / np.linalg.norm(n)
    if n[_first_near(np.abs(n), np.abs(n).max())] < 0:
        n = -n
    e = np.eye(3)[_first_near(np.abs(n), np.abs(n).min())]
    a = e - (e @ n) * n
    a /= np.linalg.norm(a)
    b = np.cross(n, a)
    return np.column_stack([n, a, b] if k == 1 else [a, b, n])


def _node_dofs(fe: FEModel, nodes: Sequence[int]) -> np.ndarray:
    k = fe.node_indices(np.asarray(list(nodes), dtype=np.int64))
    dofs = (6 * k[:, None] + np.arange(6)).reshape(-1)
    return np.sort(dofs[~fe.absent[dofs]])


def build_dof_sets(fe: FEModel, interfaces: Sequence[Interface], boundary: Sequence[int],
                   imaginary: Sequence[int] = ()) -> tuple[DofSets, Characterisation]:
    """DOF sets and characterisation of a component (Figure II-1, section II-1-3).

    Interface nodes that are also boundary nodes contribute no C DOFs (they are in B).

    Examples
    --------
    >>> import scipy.sparse as sp
    >>> fe = FEModel(sp.identity(12, format="csr"), sp.identity(12, format="csr"),
    ...              np.array([1, 2]), np.array([[0.0, 0, 0], [1.0, 0, 0]]))
    >>> d, ch = build_dof_sets(fe, [Interface(1, np.eye(3), (True,) * 3, True)], [])
    >>> d.interface.tolist(), ch.s, ch.category
    ([0, 1, 2, 3, 4, 5], 6, 'determinate')
    """
    n = fe.n_dof
    b_nodes = {int(v) for v in boundary}
    h_nodes = tuple(int(v) for v in imaginary)
    frames = joint_frames(interfaces)
    c_nodes = [nd for nd in frames if nd not in b_nodes]
    if set(h_nodes) & (b_nodes | set(frames)):
        raise ModeSetError(f"{fe.source}: imaginary nodes {sorted(set(h_nodes))} overlap "
                           "boundary or interface nodes")
    rows: list[np.ndarray] = []
    cols: list[np.ndarray] = []
    vals: list[np.ndarray] = []
    keep = np.ones(n, dtype=bool)
    c_dofs, owner = [], []
    for node in c_nodes:
        frame, locked = frames[node]
        d = fe.node_dofs(node)
        rot_absent = fe.absent[d[3:]]
        if np.any(fe.absent[d[:3]]) or (np.any(rot_absent) and
                                        (np.any(locked) or not np.all(rot_absent))):
            raise ModeSetError(f"{fe.source}: interface node {node} lacks the DOFs its "
                               "joint constrains (or has only some rotations)")
        if not np.all(rot_absent):
            keep[d[3:]] = False
            rows.append(np.repeat(d[3:], 3))
            cols.append(np.tile(d[3:], 3))
            vals.append(frame.reshape(-1))
        c_dofs.append(d[np.r_[True, True, True, locked]])
        first = next(i for i, j in enumerate(interfaces) if j.node == node)
        owner.append(np.full(c_dofs[-1].size, first))
    diag = np.flatnonzero(keep)
    t = sp.csr_matrix((np.concatenate([np.ones(diag.size), *vals]),
                       (np.concatenate([diag, *rows]), np.concatenate([diag, *cols]))),
                      shape=(n, n))

    c_all = np.concatenate(c_dofs) if c_dofs else np.zeros(0, np.int64)
    owner_all = np.concatenate(owner) if owner else np.zeros(0, np.int64)
    order = np.argsort(c_all)
    c_all, owner_all = c_all[order], owner_all[order]
    b_all = _node_dofs(fe, sorted(b_nodes)) if b_nodes else np.zeros(0, np.int64)
    h_all = _node_dofs(fe, h_nodes) if h_nodes else np.zeros(0, np.int64)
    taken = np.zeros(n, dtype=bool)
    taken[np.concatenate([b_all, c_all, h_all]).astype(np.int64)] = True
    internal = np.flatnonzero(~taken & ~fe.absent)

    centre = fe.coords.mean(axis=0)
    length = max(float(np.abs(fe.coords - centre).max(initial=0.0)), 1e-12)
    phi = t.T @ rigid_body_modes(fe.coords, centre)
    phi[:, 3:] *= length
    beta, s_pos, r_pos = select_nonredundant(phi[b_all], phi[c_all])
    inboard_nodes = [j.node for j in interfaces if j.inboard]
    if len(set(inboard_nodes)) > 1:
        raise ModeSetError(f"{fe.source}: more than one inboard interface {inboard_nodes}")
    inboard = np.zeros(0, np.int64)
    if inboard_nodes and inboard_nodes[0] not in b_nodes:
        jn = next(j for j in interfaces if j.inboard)
        d = fe.node_dofs(jn.node)
        inboard_mask = np.zeros(n, dtype=bool)
        inboard_mask[d[:3]] = True
        frame, locked = frames[jn.node]
        if any(jn.locked):
            inboard_mask[d[3:]] = np.any(np.abs(frame.T @ jn.locked_axes) > 1e-9, axis=1)
        inboard = np.flatnonzero(inboard_mask)
    sets = DofSets(transform=t, boundary=b_all, interface=c_all, nonredundant=c_all[s_pos],
                   redundant=c_all[r_pos], imaginary=h_all, internal=internal,
                   inboard=inboard, interface_owner=owner_all, imaginary_nodes=h_nodes)
    char = Characterisation.from_counts(b=b_all.size, beta=beta, c=c_all.size,
                                        s=s_pos.size, h=h_all.size)
    return sets, char
