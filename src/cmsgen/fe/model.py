"""The finite-element model of one component.

A component is described by its consistent stiffness and mass matrices ``K``, ``M``
(sparse, symmetric, ``6n × 6n``) and a node table: node ``k`` (row ``k`` of the table,
``k = 0 … n-1``) owns rows and columns ``6k … 6k+5`` in the DOF order
``ux, uy, uz, rx, ry, rz``, all in the component's own frame.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

from cmsgen.errors import ModelError
from cmsgen.validation import check_shape, check_square

__all__ = ["DOF_NAMES", "FEModel", "NodeLookup"]

#: Nodal DOF names in matrix order.
DOF_NAMES: tuple[str, ...] = ("ux", "uy", "uz", "rx", "ry", "rz")


def _frozen(a: np.ndarray) -> np.ndarray:
    a = np.array(a)
    a.setflags(write=False)
    return a


class NodeLookup:
    """The node look-ups of a node table (``node_ids`` (n,), ``absent`` (6n,), ``source`` and
    ``_index``, id → row, of the class that uses it): node ``k`` owns rows 6k … 6k+5.
    Shared by :class:`FEModel` and :class:`cmsgen.fe.nodes.NodeTable`."""

    node_ids: np.ndarray
    absent: np.ndarray
    source: str
    _index: dict[int, int]

    @property
    def n_nodes(self) -> int:
        """Number of nodes n."""
        return int(self.node_ids.size)

    @property
    def n_dof(self) -> int:
        """Number of DOFs, 6n."""
        return 6 * self.n_nodes

    @property
    def active_dofs(self) -> np.ndarray:
        """Indices of the DOFs the model has (all but :attr:`absent`)."""
        return np.flatnonzero(~self.absent)

    def has_node(self, node_id: int) -> bool:
        """True if ``node_id`` is a node of this model."""
        return int(node_id) in self._index

    def node_index(self, node_id: int) -> int:
        """Row ``k`` of the node table for a node id (raises ``KeyError`` if unknown)."""
        try:
            return self._index[int(node_id)]
        except KeyError:
            raise KeyError(f"node {node_id} is not in {self.source}") from None

    def node_indices(self, node_ids: np.ndarray) -> np.ndarray:
        """Vectorised :meth:`node_index` for an array of node ids."""
        ids = np.asarray(node_ids, dtype=np.int64)
        order = np.argsort(self.node_ids)
        pos = np.searchsorted(self.node_ids, ids, sorter=order)
        pos = np.clip(pos, 0, self.node_ids.size - 1)
        k = order[pos]
        bad = self.node_ids[k] != ids
        if np.any(bad):
            raise KeyError(f"node {int(ids[bad][0])} is not in {self.source}")
        return k

    def dof_index(self, node_id: int, dof: str | int) -> int:
        """Matrix row of DOF ``dof`` (name or 0–5) of node ``node_id``."""
        d = DOF_NAMES.index(dof) if isinstance(dof, str) else int(dof)
        return 6 * self.node_index(node_id) + d

    def node_dofs(self, node_id: int) -> np.ndarray:
        """The six matrix rows of node ``node_id``."""
        return 6 * self.node_index(node_id) + np.arange(6)

    def row_address(self, instance: str, row: int) -> str:
        """``INSTANCE:NODE:DOF`` of matrix row ``row`` (a reduced component names its modal
        coordinates instead: :class:`cmsgen.modes.given.ReducedFE`)."""
        return f"{instance}:{int(self.node_ids[row // 6])}:{DOF_NAMES[row % 6]}"


@dataclass(frozen=True, eq=False)
class FEModel(NodeLookup):
    """Consistent FE matrices and node table of one component (immutable).

    Parameters
    ----------
    stiffness : sparse matrix, shape (6n, 6n)
        Stiffness matrix K.
    mass : sparse matrix, shape (6n, 6n)
        Consistent mass matrix M.
    node_ids : array of int, shape (n,)
        User node identifiers, unique.
    coords : array of float, shape (n, 3)
        Node coordinates in the component frame (m).
    source : str
        Where the model came from (file name or generator), for messages.
    absent : array of bool, shape (6n,), optional
        DOFs the model does not have (e.g. rotations of solid-element nodes): their rows
        and columns of K and M are zero and every analysis removes them. Default: none.
    precision : float, optional
        u, the relative rounding of K's stored values: 2⁻⁵³ (double precision, the default:
        a generated model), or what an imported file's digits resolve
        (:func:`cmsgen.fe.io.digits.written_precision`: 5e-7 for text of 7 significant
        digits). It sets how far the rigid-body modes may be off zero and stay rigid
        (:func:`cmsgen.fe.zero_energy.data_zero_bound`).

    Examples
    --------
    >>> import scipy.sparse as sp
    >>> fe = FEModel(sp.identity(6, format="csr"), sp.identity(6, format="csr"),
    ...              np.array([7]), np.zeros((1, 3)))
    >>> fe.n_nodes, fe.n_dof, fe.dof_index(7, "uz")
    (1, 6, 2)
    """

    stiffness: sp.csr_matrix
    mass: sp.csr_matrix
    node_ids: np.ndarray
    coords: np.ndarray
    source: str = "<memory>"
    absent: np.ndarray | None = None
    precision: float = 2.0 ** -53
    _index: dict[int, int] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        ids = np.asarray(self.node_ids, dtype=np.int64).reshape(-1)
        xyz = np.asarray(self.coords, dtype=float)
        check_shape("coords", xyz, (ids.size, 3))
        n = 6 * ids.size
        check_square("K", self.stiffness, n)
        check_square("M", self.mass, n)
        if np.unique(ids).size != ids.size:
            raise ModelError(f"{self.source}: node ids are not unique")
        object.__setattr__(self, "stiffness", sp.csr_matrix(self.stiffness, dtype=float))
        object.__setattr__(self, "mass", sp.csr_matrix(self.mass, dtype=float))
        object.__setattr__(self, "node_ids", _frozen(ids))
        object.__setattr__(self, "coords", _frozen(xyz))
        mask = np.zeros(n, dtype=bool) if self.absent is None else np.asarray(self.absent, bool)
        check_shape("absent", mask, (n,))
        object.__setattr__(self, "absent", _frozen(mask))
        object.__setattr__(self, "_index", {int(i): k for k, i in enumerate(ids)})

    def with_matrices(self, stiffness: sp.spmatrix | None = None,
                      mass: sp.spmatrix | None = None, source: str | None = None) -> FEModel:
        """A copy with other matrices (e.g. a payload mass added)."""
        return FEModel(
            self.stiffness if stiffness is None else stiffness,
            self.mass if mass is None else mass,
            self.node_ids, self.coords, self.source if source is None else source,
            self.absent, self.precision,
        )
