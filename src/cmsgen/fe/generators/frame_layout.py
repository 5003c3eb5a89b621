"""The layout of a beam frame before assembly: node coordinates, ids, elements, families.

A generator of beam frames (:mod:`~cmsgen.fe.generators.spaceframe`,
:mod:`~cmsgen.fe.generators.panel`) first lays out its members between the joint nodes, then
splits each into equal elements (:func:`subdivide`), so that the local bending modes of the
members appear in the spectrum; :func:`cmsgen.fe.frame.assemble_frame` assembles the
resulting :class:`FrameLayout`. This module is a helper of the generators, not a generator.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["FrameLayout", "subdivide"]


@dataclass(frozen=True)
class FrameLayout:
    """Geometry and connectivity of a beam frame, before assembly.

    Attributes
    ----------
    coords : (n, 3) node coordinates
    node_ids : (n,) int node ids
    elements : (ne, 2) int node indices (rows of ``coords``) of each element
    family : (ne,) int member family of each element
    """

    coords: np.ndarray
    node_ids: np.ndarray
    elements: np.ndarray
    family: np.ndarray


def subdivide(coords: np.ndarray, node_ids: np.ndarray, members: np.ndarray,
              family: np.ndarray, subdivisions: int, first_id: int) -> FrameLayout:
    """Split every member into ``k`` equal elements: ``x = x₁ + (j/k)(x₂ − x₁)``, j = 1…k−1.

    Parameters
    ----------
    coords : (n, 3); node_ids : (n,); members : (m, 2) node indices; family : (m,)
    subdivisions : int, k ≥ 1
    first_id : int, id of the first interior node (the rest follow member by member).

    Returns
    -------
    FrameLayout with ``n + m (k − 1)`` nodes and ``m k`` elements.

    Examples
    --------
    >>> lay = subdivide(np.array([[0.0, 0, 0], [3.0, 0, 0]]), np.array([1, 2]),
    ...                 np.array([[0, 1]]), np.array([0]), 3, 10)
    >>> lay.node_ids.tolist(), lay.coords[:, 0].tolist(), lay.elements.tolist()
    ([1, 2, 10, 11], [0.0, 3.0, 1.0, 2.0], [[0, 2], [2, 3], [3, 1]])
    """
    xyz = np.asarray(coords, dtype=float)
    mem = np.asarray(members, dtype=np.int64).reshape(-1, 2)
    fam = np.asarray(family, dtype=np.int64).reshape(-1)
    n, m, k = xyz.shape[0], mem.shape[0], int(subdivisions)
    t = np.arange(1, k) / k                                          # (k-1,)
    a, b = xyz[mem[:, 0]], xyz[mem[:, 1]]                            # (m, 3)
    inner = a[:, None, :] + t[None, :, None] * (b - a)[:, None, :]   # (m, k-1, 3)
    inner_idx = n + np.arange(m * (k - 1)).reshape(m, k - 1)
    chain = np.column_stack([mem[:, :1], inner_idx, mem[:, 1:]])     # (m, k+1)
    elements = np.stack([chain[:, :-1], chain[:, 1:]], axis=2).reshape(-1, 2)
    return FrameLayout(
        coords=np.vstack([xyz, inner.reshape(-1, 3)]),
        node_ids=np.concatenate([np.asarray(node_ids, np.int64),
                                 first_id + np.arange(m * (k - 1), dtype=np.int64)]),
        elements=elements,
        family=np.repeat(fam, k))
