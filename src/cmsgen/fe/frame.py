"""Assembly of 3-D Timoshenko beam frames into a sparse :class:`~cmsgen.fe.model.FEModel`.

Each element's local matrices (ne, 12, 12) are rotated to the component frame,
``K_e = Tᵀ K_local T`` with ``T = diag(R, R, R, R)`` (``R`` from
:func:`~cmsgen.fe.beam.element_rotations``), and scattered into the global ``6n × 6n``
matrices through COO triplets (duplicates summed), without a Python loop over elements.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import scipy.sparse as sp

from cmsgen.errors import ModelError
from cmsgen.fe.beam import element_rotations, timoshenko_beam_matrices
from cmsgen.fe.material import Material
from cmsgen.fe.model import FEModel
from cmsgen.fe.section import Section
from cmsgen.validation import check_finite, check_shape

__all__ = ["MIN_LENGTH_RATIO", "THEORIES", "assemble_frame", "element_dofs"]

#: Beam theories of :func:`assemble_frame` (the first is the default).
THEORIES = ("timoshenko", "euler-bernoulli")
#: Smallest ratio of the shortest element to the longest of a frame: below it their bending
#: stiffnesses (∝ 1/L³, ratio beyond 1e27) leave K without a reliable factorisation.
MIN_LENGTH_RATIO = 1e-9


def element_dofs(elements: np.ndarray) -> np.ndarray:
    """Global DOF indices (ne, 12): ``6 i + [0..5]`` then ``6 j + [0..5]`` for element (i, j).

    Examples
    --------
    >>> element_dofs(np.array([[0, 2]]))[0].tolist()
    [0, 1, 2, 3, 4, 5, 12, 13, 14, 15, 16, 17]
    """
    e = np.asarray(elements, dtype=np.int64)
    return (6 * e[:, :, None] + np.arange(6)).reshape(-1, 12)


def _per_element(items: object, kind: type, ne: int, name: str) -> list:
    if isinstance(items, kind):
        return [items]
    seq = list(items)  # type: ignore[call-overload]
    if len(seq) != ne or not all(isinstance(s, kind) for s in seq):
        raise ModelError(f"assemble_frame: {name} must be one {kind.__name__} or one per "
                         f"element ({ne}), got {len(seq)} item(s)")
    return seq


def assemble_frame(coords: np.ndarray, node_ids: np.ndarray, elements: np.ndarray,
                   material: Material | Sequence[Material], section: Section | Sequence[Section],
                   *, reference: np.ndarray | None = None, source: str = "frame",
                   theory: str = "timoshenko") -> FEModel:
    """Global ``K = Σ Lₑᵀ Tₑᵀ Kₑ Tₑ Lₑ`` and ``M`` likewise (6n, 6n) of a beam frame.

    Parameters
    ----------
    coords : ndarray, shape (n, 3)
        Node coordinates in the component frame.
    node_ids : ndarray of int, shape (n,)
        Node identifiers (row k of ``coords`` is node ``node_ids[k]``).
    elements : ndarray of int, shape (ne, 2)
        Node INDICES (rows of ``coords``) of each element's ends.
    material, section : Material / Section, or a sequence of one per element
    reference : ndarray, shape (3,) or (ne, 3), optional
        A vector in each element's local x–y plane; default: see
        :func:`~cmsgen.fe.beam.element_rotations`.
    source : str
        Name of the model for messages.
    theory : {"timoshenko", "euler-bernoulli"}
        Beam theory: the sections' shear coefficients and rotary inertia (default), or
        shear-rigid elements without the rotary inertia of bending.

    Returns
    -------
    FEModel
        Sparse CSR stiffness and consistent mass, symmetric.

    Examples
    --------
    >>> from cmsgen.fe.rigid import rigid_body_mass
    >>> fe = assemble_frame(np.array([[0.0, 0, 0], [1.0, 0, 0], [2.0, 0, 0]]),
    ...                     np.array([1, 2, 3]), np.array([[0, 1], [1, 2]]),
    ...                     Material(E=7e10, rho=2700.0), Section(1e-4, 1e-9, 1e-9, 2e-9))
    >>> fe.stiffness.shape, round(float(rigid_body_mass(fe.mass, fe.coords)[0, 0]), 12)
    ((18, 18), 0.54)
    """
    xyz = np.asarray(coords, dtype=float)
    check_shape("coords", xyz, (None, 3))
    check_finite("coords", xyz)
    elem = np.asarray(elements)
    check_shape("elements", elem, (None, 2))
    if elem.size and not np.issubdtype(elem.dtype, np.integer):
        raise ModelError("assemble_frame: elements must hold integer node indices")
    elem = elem.astype(np.int64)
    n, ne = xyz.shape[0], elem.shape[0]
    if ne and (elem.min() < 0 or elem.max() >= n):
        raise ModelError(f"assemble_frame: element node index out of range 0..{n - 1}")
    mats = _per_element(material, Material, ne, "material")
    secs = _per_element(section, Section, ne, "section")
    E, rho, G = (np.array([getattr(m, a) for m in mats], float)
                 for a in ("E", "rho", "shear_modulus"))
    A, Iy, Iz, J, ky, kz = (np.array([getattr(s, a) for s in secs], float)
                            for a in ("A", "Iy", "Iz", "J", "ky", "kz"))
    if theory not in THEORIES:
        raise ModelError(f"assemble_frame: theory must be one of {', '.join(THEORIES)}, "
                         f"got {theory!r}")
    timoshenko = theory == THEORIES[0]
    if not timoshenko:
        ky = kz = np.full(ne, np.inf)
    x1, x2 = xyz[elem[:, 0]], xyz[elem[:, 1]]
    R = element_rotations(x1, x2, reference)
    lengths = np.linalg.norm(x2 - x1, axis=1)
    if ne and lengths.min() < MIN_LENGTH_RATIO * lengths.max():
        raise ModelError(f"its elements are {lengths.min():.3g} to {lengths.max():.3g} m long, "
                         f"a ratio below {MIN_LENGTH_RATIO:g}: no reliable factorisation of K "
                         "holds both")
    k_loc, m_loc = timoshenko_beam_matrices(lengths,
                                            E, G, rho, A, Iy, Iz, J, ky, kz,
                                            rotary=timoshenko)
    T = np.zeros((ne, 12, 12))
    for b in range(4):          # the four 3x3 diagonal blocks of T
        T[:, 3 * b:3 * b + 3, 3 * b:3 * b + 3] = R
    Tt = T.transpose(0, 2, 1)
    k_glb, m_glb = Tt @ k_loc @ T, Tt @ m_loc @ T
    dofs = element_dofs(elem)
    rows = np.broadcast_to(dofs[:, :, None], (ne, 12, 12)).ravel()
    cols = np.broadcast_to(dofs[:, None, :], (ne, 12, 12)).ravel()
    shape = (6 * n, 6 * n)
    K = sp.coo_matrix((k_glb.ravel(), (rows, cols)), shape=shape).tocsr()
    M = sp.coo_matrix((m_glb.ravel(), (rows, cols)), shape=shape).tocsr()
    # duplicates are summed in no fixed order: restore exact symmetry
    K, M = ((X + X.T.tocsr()) * 0.5 for X in (K, M))
    return FEModel(K, M, np.asarray(node_ids), xyz, source)
