"""Default imaginary constraints H: an imaginary fixed point inside the component.

H is chosen as the node nearest the centre of mass ``c`` (from M_rr, eq. II-4),

    H = argmin_k |x_k − c|   over nodes not in B or at an interface,

with the next-nearest nodes added while their active DOFs do not fix all six rigid-body
motions (rank Φ_H < 6, e.g. solid-element nodes without rotations). A component every node
of which is an interface (a one-element strut between two joints) has no node for H: its
constraint set is then formed without imaginary constraints, which the interfaces make
unnecessary where they hold all six rigid-body motions (K_ii regular); where they do not,
the set is refused (:func:`cmsgen.modes.eigenproblem.eigenproblem`).
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np

from cmsgen.errors import ModeSetError
from cmsgen.fe.model import FEModel
from cmsgen.fe.rigid import mass_properties, rigid_body_mass, rigid_body_modes

__all__ = ["default_imaginary_nodes", "imaginary_nodes"]

_MAX_NODES = 8


def default_imaginary_nodes(fe: FEModel, exclude: Iterable[int]) -> tuple[int, ...]:
    """Node ids of the default imaginary fixed point (section II-3-2).

    Parameters
    ----------
    fe : FEModel
        The component.
    exclude : iterable of int
        Node ids that may not be used (boundary and interface nodes).

    Examples
    --------
    >>> import scipy.sparse as sp
    >>> fe = FEModel(sp.identity(18, format="csr"), sp.identity(18, format="csr"),
    ...              np.array([1, 2, 3]), np.array([[0.0, 0, 0], [1, 0, 0], [2, 0, 0]]))
    >>> default_imaginary_nodes(fe, exclude=[1])
    (2,)
    """
    m, centre, _ = mass_properties(rigid_body_mass(fe.mass, fe.coords))
    if m <= 0.0:
        centre = fe.coords.mean(axis=0)
    allowed = ~np.isin(fe.node_ids, np.fromiter(exclude, dtype=np.int64))
    candidates = np.flatnonzero(allowed)
    if candidates.size == 0:
        raise ModeSetError(f"{fe.source}: no node left for imaginary constraints")
    dist = np.linalg.norm(fe.coords[candidates] - centre, axis=1)
    order = candidates[np.argsort(dist, kind="stable")][:_MAX_NODES]
    dofs = (6 * order[:, None] + np.arange(6))
    active = ~fe.absent[dofs]
    length = max(float(np.abs(fe.coords - centre).max(initial=0.0)), 1e-12)
    phi = rigid_body_modes(fe.coords[order], centre) * np.r_[np.ones(3), np.full(3, length)]
    phi = phi * active.reshape(-1, 1)
    for k in range(1, order.size + 1):
        sv = np.linalg.svd(phi[: 6 * k], compute_uv=False)
        if np.count_nonzero(sv > 1e-8 * sv[0]) == 6:
            return tuple(int(v) for v in fe.node_ids[order[:k]])
    raise ModeSetError(f"{fe.source}: no imaginary fixed point found that fixes all six "
                       "rigid-body motions; give the imaginary nodes explicitly")


def imaginary_nodes(fe: FEModel, interface_nodes: Iterable[int], boundary: Iterable[int],
                    set: str, imaginary: Iterable[int] | None) -> tuple[int, ...]:
    """The nodes H of a mode set's imaginary constraints: those given (``imaginary``), else
    for the ``constraint`` set of a component without boundary B the default ones
    (:func:`default_imaginary_nodes`), or none when every node is at an interface (module
    docstring); no H for the other sets, nor with B.

    Examples
    --------
    >>> import scipy.sparse as sp
    >>> fe = FEModel(sp.identity(12, format="csr"), sp.identity(12, format="csr"),
    ...              np.array([1, 2]), np.array([[0.0, 0, 0], [1, 0, 0]]))
    >>> imaginary_nodes(fe, [1], [], "constraint", None)
    (2,)
    >>> imaginary_nodes(fe, [1, 2], [], "constraint", None)
    ()
    >>> imaginary_nodes(fe, [1], [], "fixed", None)
    ()
    """
    if set != "constraint":
        return ()
    if imaginary is not None:
        return tuple(int(v) for v in imaginary)
    boundary = [int(b) for b in boundary]
    if boundary:
        return ()
    used = np.fromiter((int(n) for n in interface_nodes), dtype=np.int64)
    if np.all(np.isin(fe.node_ids, used)):
        return ()
    return default_imaginary_nodes(fe, used)
