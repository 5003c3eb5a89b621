"""The node table of an FE model without its matrices: what the synthesis keeps of a component.

Once a component's mode set exists, the synthesis needs of its FE model only the node table
(which rows a node owns, which DOFs are absent, where the nodes are): its ``K`` and ``M`` are
released, so that the memory of a run is that of its largest component, not of the structure
(:func:`cmsgen.synthesis.reduced.synthesise`). A :class:`NodeTable` has the node look-ups of
:class:`~cmsgen.fe.model.FEModel` (both are :class:`~cmsgen.fe.model.NodeLookup`) and no
``stiffness`` or ``mass``: code that would need the released matrices fails with an
``AttributeError`` instead of reading zeros.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from cmsgen.fe.model import FEModel, NodeLookup

__all__ = ["NodeTable", "node_table"]


@dataclass(frozen=True, eq=False)
class NodeTable(NodeLookup):
    """Node ids, coordinates and absent DOFs of an FE model (node ``k`` owns rows 6k … 6k+5).

    Attributes
    ----------
    node_ids : ndarray of int, shape (n,)
    coords : ndarray, shape (n, 3)
    absent : ndarray of bool, shape (6n,)
    source : str
    """

    node_ids: np.ndarray
    coords: np.ndarray
    absent: np.ndarray
    source: str = "<memory>"
    _index: dict[int, int] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "_index",
                           {int(i): k for k, i in enumerate(self.node_ids.tolist())})


def node_table(fe: FEModel | NodeTable) -> NodeTable:
    """The node table of ``fe`` (sharing its read-only arrays, holding no matrix).

    Examples
    --------
    >>> import scipy.sparse as sp
    >>> fe = FEModel(sp.identity(12, format="csr"), sp.identity(12, format="csr"),
    ...              np.array([7, 9]), np.zeros((2, 3)))
    >>> t = node_table(fe)
    >>> t.n_dof, t.dof_index(9, "uy"), t.node_dofs(9).tolist() == fe.node_dofs(9).tolist()
    (12, 7, True)
    >>> hasattr(t, "stiffness"), node_table(t) is t
    (False, True)
    """
    if isinstance(fe, NodeTable):
        return fe
    return NodeTable(fe.node_ids, fe.coords, fe.absent, fe.source)
