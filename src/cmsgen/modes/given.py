"""Components supplied already reduced (``modes = { set = "given" }``): boundary DOFs + modal.

A reduced component (a Craig–Bampton superelement) comes as K, M over the coordinates
``c = [u_b; q]``: the 6 DOFs of each boundary node (component frame) and q modal
coordinates. To let it enter every analysis as an FE model, the modal coordinates are put on
pseudo-nodes of 6 DOFs each (the last one padded with absent DOFs) at the position of the
reference boundary node r = boundary[0], and made to follow that node's rigid motion:

    y = q + E u_r,        x = [u_b; y] = T c,     K_x = T⁻ᵀ K T⁻¹,  M_x = T⁻ᵀ M T⁻¹

(E (6p, 6) stacks I_6 per pseudo-node). A rigid motion of the boundary with q = 0 is then the
rigid-body field ``rigid_body_modes(coords)`` over all nodes, so the rigid-body residual,
the mass properties (Φ_rᵀ M_x Φ_r = [Φ_r(b); 0]ᵀ M [Φ_r(b); 0]) and the joint kinematics are
those of the reduced model itself.

Its mode set (:func:`given_mode_set`) is the reduced basis itself, no eigenproblem: the
modal coordinates (``"normal"``, c = [0; e_k]), the DOFs of the boundary nodes that are not
the inboard joint node nor clamped (``"constraint"``, c = [e_j; 0], for a root made
independent of the rigid-body columns), and the rigid-body columns of Table II-3.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import scipy.sparse as sp

from cmsgen.errors import ModeSetError
from cmsgen.fe.model import FEModel
from cmsgen.fe.rigid import rigid_body_modes
from cmsgen.modes.correction import correct_inboard
from cmsgen.modes.dofsets import build_dof_sets
from cmsgen.modes.interface import Interface
from cmsgen.modes.rigid_columns import null_basis, rigid_columns

if TYPE_CHECKING:
    from cmsgen.modes.modeset import ModeSet

__all__ = ["ReducedFE", "check_given", "given_mode_set", "reduced_fe"]


@dataclass(frozen=True, eq=False)
class ReducedFE(FEModel):
    """An :class:`FEModel` holding a reduced component in the pseudo-node layout (module
    docstring). ``node_ids[:n_boundary]`` are the boundary nodes, the rest pseudo-nodes.

    Attributes
    ----------
    n_boundary : int
        Boundary nodes (6 DOFs each).
    n_modal : int
        Modal coordinates q.
    """

    n_boundary: int = 0
    n_modal: int = 0

    def with_matrices(self, stiffness: sp.spmatrix | None = None,
                      mass: sp.spmatrix | None = None, source: str | None = None) -> ReducedFE:
        """A copy with other matrices (e.g. a payload mass added), still reduced."""
        return ReducedFE(self.stiffness if stiffness is None else stiffness,
                         self.mass if mass is None else mass, self.node_ids, self.coords,
                         self.source if source is None else source, self.absent,
                         self.precision, n_boundary=self.n_boundary, n_modal=self.n_modal)

    @property
    def boundary_nodes(self) -> np.ndarray:
        """Ids of the boundary nodes."""
        return self.node_ids[: self.n_boundary]

    def row_address(self, instance: str, row: int) -> str:
        """``INSTANCE:NODE:DOF`` of a boundary row; a modal row is modal coordinate k of the
        instance (1-based, the order of the file's modal rows), not a node's DOF.

        Examples
        --------
        >>> fe = reduced_fe(sp.identity(8, format="csr"), sp.identity(8, format="csr"), [7],
        ...                 np.zeros((1, 3)))
        >>> fe.row_address("arm", 2), fe.row_address("arm", 7)
        ('arm:7:uz', 'arm: modal coordinate 2')
        """
        if row < 6 * self.n_boundary:
            return super().row_address(instance, row)
        return f"{instance}: modal coordinate {row - 6 * self.n_boundary + 1}"

    def modal_rows(self) -> np.ndarray:
        """Layout rows of the modal (pseudo-node) coordinates y, (q,)."""
        return 6 * self.n_boundary + np.arange(self.n_modal)

    def transform(self) -> sp.csr_matrix:
        """T (6n, 6n_b + q): layout x = T c from the reduced coordinates c = [u_b; q]."""
        nb6, q = 6 * self.n_boundary, self.n_modal
        rows = [np.arange(nb6), nb6 + np.arange(q), nb6 + np.arange(q)]
        cols = [np.arange(nb6), nb6 + np.arange(q), np.arange(q) % 6]
        return sp.csr_matrix((np.ones(nb6 + 2 * q), (np.concatenate(rows),
                                                     np.concatenate(cols))),
                             shape=(self.n_dof, nb6 + q))

    def reduced_matrices(self) -> tuple[sp.csr_matrix, sp.csr_matrix]:
        """K, M over c = [u_b; q] (the matrices as supplied, frame-rotated): Tᵀ K_x T."""
        t = self.transform()
        return (t.T @ self.stiffness @ t).tocsr(), (t.T @ self.mass @ t).tocsr()


def reduced_fe(stiffness: sp.spmatrix, mass: sp.spmatrix, boundary_ids: Sequence[int],
               boundary_xyz: np.ndarray, modal_ids: Iterable[int] | None = None,
               source: str = "<memory>", absent: np.ndarray | None = None,
               precision: float = 2.0 ** -53) -> ReducedFE:
    """The :class:`ReducedFE` of K, M (6n_b + q) over ``[u_b; q]`` (module docstring).

    ``modal_ids`` name the pseudo-nodes (one per 6 modal coordinates; default: the ids
    after the largest boundary id); Nastran SPOINT ids are used for OP4/DMIG. ``absent``
    (6n_b,) marks boundary DOFs the component does not have (zero rows of K and M).

    Examples
    --------
    One boundary node and one modal coordinate of unit modal mass and stiffness 4, coupled
    to the boundary translation x through the mass only (a Craig–Bampton form):

    >>> k = sp.diags([0.0] * 6 + [4.0]).tocsr()
    >>> m = np.diag([2.0, 2, 2, 0, 0, 0, 1.0]); m[0, 6] = m[6, 0] = 0.5
    >>> fe = reduced_fe(k, sp.csr_matrix(m), [10], np.zeros((1, 3)))
    >>> fe.node_ids.tolist(), int(fe.absent.sum()), fe.n_modal
    ([10, 11], 5, 1)
    >>> kk, mm = fe.reduced_matrices()
    >>> bool(abs(kk - k).max() < 1e-15), bool(abs(mm - m).max() < 1e-15)
    (True, True)
    """
    nb = len(boundary_ids)
    k = sp.csr_matrix(stiffness, dtype=float)
    n = k.shape[0]
    q = n - 6 * nb
    if q < 0:
        raise ModeSetError(f"{source}: {n} rows cannot hold {nb} boundary nodes (6 DOFs each)")
    p = -(-q // 6)
    if modal_ids is None:
        start = int(max(boundary_ids, default=0)) + 1
        modal_ids = list(range(start, start + p))
    modal_ids = list(itertools.islice(modal_ids, p))
    n_x = 6 * (nb + p)
    # T⁻¹: u_b = x_b, q = y − E u_r, as a (6n_b + q, n_x) map c = T⁻¹ x
    nb6 = 6 * nb
    rows = [np.arange(nb6), np.arange(nb6, n), np.arange(nb6, n)]
    cols = [np.arange(nb6), np.arange(nb6, n), np.arange(q) % 6]
    vals = [np.ones(nb6), np.ones(q), -np.ones(q)]
    t_inv = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                          shape=(n, n_x))
    k_x = (t_inv.T @ k @ t_inv).tocsr()
    m_x = (t_inv.T @ sp.csr_matrix(mass, dtype=float) @ t_inv).tocsr()
    mask = np.zeros(n_x, dtype=bool)
    mask[n:] = True
    if absent is not None:
        mask[:nb6] = np.asarray(absent, dtype=bool)[:nb6]
    coords = np.vstack([np.asarray(boundary_xyz, float).reshape(nb, 3),
                        np.repeat(np.asarray(boundary_xyz, float).reshape(nb, 3)[:1], p, 0)])
    return ReducedFE(k_x, m_x, np.r_[np.asarray(boundary_ids, np.int64),
                                     np.asarray(modal_ids, np.int64)],
                     coords, source, mask, precision, n_boundary=nb, n_modal=q)


def check_given(fe: FEModel, interfaces: Sequence[Interface], boundary: Sequence[int]
                ) -> None:
    """Raise :class:`ModeSetError` unless ``fe`` is reduced and every joint or clamped node
    is one of its boundary nodes: what the given set needs (``cmsgen check`` asks it too).

    Examples
    --------
    >>> fe = FEModel(sp.identity(6, format="csr"), sp.identity(6, format="csr"),
    ...              np.array([1]), np.zeros((1, 3)), source="K.mtx, M.mtx")
    >>> check_given(fe, [], [])  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    cmsgen.errors.ModeSetError: K.mtx, M.mtx: modes.set = "given" needs a reduced component ...
    """
    if not isinstance(fe, ReducedFE):
        raise ModeSetError(f"{fe.source}: modes.set = \"given\" needs a reduced component "
                           "(fe with boundary = [...] for Matrix Market, or an OP4/DMIG with "
                           "its bdf)")
    bnodes = {int(v) for v in fe.boundary_nodes}
    for node in [*(j.node for j in interfaces), *boundary]:
        if int(node) not in bnodes:
            raise ModeSetError(f"{fe.source}: node {node} (a joint or clamped node) is not a "
                               f"boundary node of the reduced component "
                               f"({sorted(bnodes)}): its motion is not one of the coordinates")


def given_mode_set(fe: FEModel, interfaces: Sequence[Interface], boundary: Sequence[int]
                   ) -> ModeSet:
    """The mode set of a reduced component: its own basis (module docstring).

    Raises :class:`ModeSetError` when ``fe`` is not reduced or a joint or clamped node is not
    one of its boundary nodes (its interface must be among the DOFs it keeps).

    Examples
    --------
    >>> k = sp.diags([0.0] * 6 + [4.0]).tocsr()
    >>> fe = reduced_fe(k, sp.diags([2.0] * 3 + [1.0] * 4).tocsr(), [10], np.zeros((1, 3)))
    >>> ms = given_mode_set(fe, [], [])
    >>> ms.kinds, ms.set, np.round(ms.frequencies_hz * 2 * np.pi, 12).tolist()
    (('rigid', 'rigid', 'rigid', 'rigid', 'rigid', 'rigid', 'normal'), 'given', [2.0])
    """
    from cmsgen.modes.modeset import ModeSet  # modeset imports this

    check_given(fe, interfaces, boundary)
    dof, char = build_dof_sets(fe, interfaces, boundary)
    phi_r = dof.transform.T @ rigid_body_modes(fe.coords)
    phi_r[fe.absent] = 0.0
    rigid = dof.transform @ rigid_columns(fe, interfaces, phi_r, dof)
    t = fe.transform()
    k_c, m_c = fe.reduced_matrices()
    nb6 = 6 * fe.n_boundary
    modal = t[:, nb6:].toarray()
    d = np.arange(fe.n_modal) + nb6
    freq = np.sqrt(np.clip(k_c.diagonal()[d], 0.0, None)
                   / np.where(m_c.diagonal()[d] > 0, m_c.diagonal()[d], np.inf)) / (2 * np.pi)
    skip = {int(j.node) for j in interfaces if j.inboard} | {int(v) for v in boundary}
    rows = np.array([6 * k + i for k, nd in enumerate(fe.boundary_nodes)
                     if int(nd) not in skip for i in range(6)], dtype=np.int64)
    rows = rows[~fe.absent[rows]] if rows.size else rows
    if rigid.shape[1] and rows.size and not any(j.inboard for j in interfaces):
        ref = rows[:6]                            # a free root: the rigid-body columns stand
        if (rigid.shape[1] == 6 and ref.size == 6 and ref[-1] == ref[0] + 5  # for one node's
                and abs(np.linalg.det(rigid[ref])) > 1e-12):                  # DOFs
            cons = t[:, rows[6:]].toarray()
        else:                                     # else combinations independent of them
            cons = t[:, rows].toarray() @ null_basis(rigid[rows].T)
    else:
        cons = t[:, rows].toarray()
    vectors = np.hstack([rigid, modal, cons])
    vectors[fe.absent] = 0.0
    kinds = ["rigid"] * rigid.shape[1] + ["normal"] * fe.n_modal + ["constraint"] * cons.shape[1]
    inboard = [j for j in interfaces if j.inboard]
    n_rigid = rigid.shape[1]
    if inboard:
        vectors[:, n_rigid:] = correct_inboard(fe, inboard[0], vectors[:, n_rigid:])
    return ModeSet(vectors=vectors, kinds=tuple(kinds), frequencies_hz=freq, set="given",
                   n_rigid=n_rigid, dof_sets=dof, characterisation=char)
