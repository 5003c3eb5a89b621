"""The mechanisms inside a component: its zero-energy modes that are no rigid-body motion of a
part, and where they are (what ``cmsgen check`` names besides the disconnected parts).

On the active DOFs of (K, M), massless DOFs condensed (:mod:`cmsgen.fe.condense`), with z
zero-energy modes (eigenvalues within δ, the bound the check counted them with):

1. the DOFs F without stiffness (:func:`stiffless_dofs`): K_dd ≤ δ M_dd — a unit motion of d
   alone costs no energy (a truss node's rotations in a beam model, a released DOF left in K).
   K being positive semi-definite, their columns vanish with K_dd, so the null space is the
   span of their unit motions ⊕ that of K_oo on the other DOFs o;
2. Z (N_o, z − |F|): the zero-energy modes of (K_oo, M_oo) (:func:`zero_energy_modes`);
3. the other mechanisms W (:func:`mechanism_modes`): span Z projected M-orthogonally off the
   rigid-body modes Φ_o of each connected part on o (:func:`cmsgen.fe.rigid.rigid_body_modes`
   of the part's nodes about their centroid); the directions of Z that keep more than half of
   their M-norm are mechanism modes, the rest rigid motions;
4. the mechanisms of F: |F| less the rigid motions that move F only, rank Φ − rank Φ_o
   (M-ranks, columns scaled to unit M-norm: a rotation of rotary inertia only counts too).

:func:`locate_mechanisms` names them, in one line: the nodes whose DOFs have no stiffness, and
for the other mechanism modes the rigid groups that turn against each other and the hinge nodes
(:mod:`cmsgen.fe.hinges`), or, without rotations to tell, the nodes carrying most of the modes'
kinetic energy.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp

from cmsgen.analysis.eigen import eigensolve
from cmsgen.fe.condense import Condensation
from cmsgen.fe.connectivity import part_labels
from cmsgen.fe.hinges import describe_hinges, kinetic_share
from cmsgen.fe.model import DOF_NAMES, FEModel
from cmsgen.fe.rigid import rigid_body_modes

__all__ = ["locate_mechanisms", "mechanism_modes", "stiffless_dofs", "zero_energy_modes"]


def zero_energy_modes(k: sp.csr_matrix, m: sp.csr_matrix, count: int, delta: float
                      ) -> np.ndarray:
    """The eigenvectors (N, ≤ count) of (K, M) with |λ| ≤ ``delta``, mass-normalised.

    Examples
    --------
    >>> k = sp.csr_matrix(np.diag([0.0, 0.0, 4.0, 9.0])); m = sp.identity(4, format="csr")
    >>> zero_energy_modes(k, m, 2, 1e-6).shape
    (4, 2)
    """
    n = k.shape[0]
    if count + 1 < n:
        res = eigensolve(k, m, count, zero_bound=delta)
        lam, vec = res.eigenvalues, res.vectors
    else:
        lam, vec = sla.eigh(k.toarray(), m.toarray())
    return vec[:, np.abs(lam) <= delta]


def stiffless_dofs(k: sp.csr_matrix, m: sp.csr_matrix, delta: float) -> np.ndarray:
    """DOFs d whose unit motion costs no energy: K_dd ≤ δ M_dd (module docstring).

    Examples
    --------
    >>> k = sp.csr_matrix(np.diag([1.0, 0.0, 1e-9])); m = sp.identity(3, format="csr")
    >>> stiffless_dofs(k, m, 1e-6).tolist()
    [1, 2]
    """
    kd, md = k.diagonal(), m.diagonal()
    return np.flatnonzero((md > 0) & (kd <= delta * md))


def mechanism_modes(z: np.ndarray, m: sp.csr_matrix, basis: sp.csr_matrix) -> np.ndarray:
    """The mechanism modes W (N, q), M-orthonormal, of zero-energy modes Z (N, z): span Z
    projected M-orthogonally off the span of ``basis`` (N, b), the directions that keep more
    than half their M-norm (module docstring).

    Examples
    --------
    Two unit masses and nothing between them: their common motion is rigid, the relative
    one a mechanism.

    >>> m = sp.identity(2, format="csr")
    >>> w = mechanism_modes(np.eye(2), m, sp.csr_matrix(np.ones((2, 1))))
    >>> np.abs(w.ravel() * np.sqrt(2)).round(12).tolist()
    [1.0, 1.0]
    """
    mz = m @ z
    basis, g = _unit_gram(basis, m)
    c = basis.T @ mz                                    # (b, z)
    s, v = np.linalg.eigh(0.5 * (g + g.T))
    ok = s > 1e-10 * max(float(s.max(initial=0.0)), 1e-300)
    coef = v[:, ok] @ ((v[:, ok].T @ c) / s[ok, None])  # G⁺ C
    zp = z - basis @ coef
    gram = z.T @ mz
    kept, vec = sla.eigh(0.5 * (zp.T @ (m @ zp) + (zp.T @ (m @ zp)).T), 0.5 * (gram + gram.T))
    return zp @ vec[:, kept > 0.5]


def _unit_gram(basis: sp.csr_matrix, m: sp.csr_matrix) -> tuple[sp.csr_matrix, np.ndarray]:
    """``basis`` (N, b) with its columns scaled to unit M-norm (zero columns kept at zero)
    and their Gram matrix (b, b): a light rotation (rotary inertia only) weighs as much as
    the rest in the rank and the projection."""
    g = basis.T @ (m @ basis)
    g = g.toarray() if sp.issparse(g) else np.asarray(g)
    norm = np.sqrt(np.clip(np.diag(g), 0.0, None))
    inv = np.divide(1.0, norm, out=np.zeros_like(norm), where=norm > 0)
    return (basis @ sp.diags(inv)).tocsr(), inv[:, None] * g * inv[None, :]


def _m_rank(basis: sp.csr_matrix, m: sp.csr_matrix) -> int:
    """Rank of the columns of ``basis`` in the M-inner product (:func:`_unit_gram`,
    eigenvalues above 1e-10 of the largest)."""
    s = np.linalg.eigvalsh(_unit_gram(basis, m)[1]) if basis.shape[1] else np.zeros(0)
    return int(np.sum(s > 1e-10 * s.max(initial=0.0))) if s.size and s.max() > 0 else 0


def _rigid_basis(fe: FEModel, rows: np.ndarray, labels: np.ndarray) -> sp.csr_matrix:
    """The rigid-body modes of each part (6 columns a part) on the DOF ``rows`` (sparse)."""
    node = rows // 6
    parts, inverse = np.unique(labels[node], return_inverse=True)
    centre = np.zeros((parts.size, 3))
    np.add.at(centre, inverse, fe.coords[node])
    centre /= np.bincount(inverse, minlength=parts.size)[:, None]
    local = fe.coords.copy()
    local[node] -= centre[inverse]
    phi = rigid_body_modes(local)[rows]                 # (N, 6): each row about its part
    cols = 6 * inverse[:, None] + np.arange(6)
    keep = phi != 0
    r = np.broadcast_to(np.arange(rows.size)[:, None], phi.shape)
    return sp.csr_matrix((phi[keep], (r[keep], cols[keep])), shape=(rows.size, 6 * parts.size))


def _dof_names(comps: np.ndarray) -> str:
    """``rotations``, ``uy, uz and rotations``: DOFs 0–5 of one node."""
    said = []
    for group, name in (({0, 1, 2}, "translations"), ({3, 4, 5}, "rotations")):
        got = sorted(set(comps.tolist()) & group)
        said.append(name if len(got) == 3 else ", ".join(DOF_NAMES[c] for c in got))
    return " and ".join(s for s in said if s)


def _free_text(fe: FEModel, free: np.ndarray, most: int = 3) -> str:
    """``node 12's rotations have no stiffness`` for the DOFs ``free`` (indices of 6n)."""
    nodes, start = np.unique(free // 6, return_index=True)
    end = np.r_[start[1:], free.size]
    said = [f"node {int(fe.node_ids[nodes[i]])}'s {_dof_names(free[start[i]:end[i]] % 6)}"
            for i in range(min(most, nodes.size))]
    more = f" and of {nodes.size - most} more nodes" if nodes.size > most else ""
    verb = "has" if free.size == 1 else "have"
    return f"{', '.join(said)}{more} {verb} no stiffness"


def locate_mechanisms(fe: FEModel, k: sp.csr_matrix, m: sp.csr_matrix, count: int,
                      delta: float, cond: Condensation | None = None) -> str:
    """Where the mechanisms of ``fe`` are (module docstring): ``""`` if its ``count``
    zero-energy modes are all rigid-body motions of its parts, else one phrase.

    Parameters
    ----------
    fe : FEModel
        The component.
    k, m : csr (N, N)
        K, M on ``fe.active_dofs`` (or on ``cond.kept`` of them when ``cond`` is given).
    count : int
        Zero-energy modes the Sturm counts found in [−δ, δ).
    delta : float
        δ (rad²/s²), the check's zero bound.
    cond : Condensation, optional
        The massless condensation ``k``, ``m`` come from.

    Examples
    --------
    A bar along x between nodes 1 and 2 (axial stiffness only): 11 zero-energy modes, the
    6 rigid-body modes and 5 mechanisms of the DOFs it does not hold.

    >>> k = sp.lil_matrix((12, 12)); k[0, 0] = k[6, 6] = 1.0; k[0, 6] = k[6, 0] = -1.0
    >>> fe = FEModel(k.tocsr(), sp.identity(12, format="csr"), np.array([1, 2]),
    ...              np.array([[0.0, 0, 0], [1, 0, 0]]))
    >>> locate_mechanisms(fe, fe.stiffness, fe.mass, 11, 1e-6)
    "5 mechanism mode(s): node 1's uy, uz and rotations, node 2's uy, uz and rotations have \
no stiffness"
    """
    act = fe.active_dofs
    rows = act if cond is None else act[cond.kept]
    labels = part_labels(fe)
    free = stiffless_dofs(k, m, delta)
    other = np.setdiff1d(np.arange(rows.size), free)
    rigid = _rigid_basis(fe, rows, labels)
    k_o, m_o, rigid_o = k[other][:, other], m[other][:, other], rigid[other]
    # null(K) = the unit motions of the DOFs without stiffness ⊕ null(K_oo) on the others:
    # of its rigid motions, those with no motion of the others lie among the unit motions
    r_o = _m_rank(rigid_o, m_o)
    n_free = max(free.size - (_m_rank(rigid, m) - r_o), 0)
    n_other = count - free.size
    w = (mechanism_modes(zero_energy_modes(k_o, m_o, n_other, delta), m_o, rigid_o)
         if n_other > r_o else np.zeros((other.size, 0)))
    if n_free + w.shape[1] == 0:
        return ""
    said = [_free_text(fe, rows[free])] if n_free > 0 else []
    if w.shape[1]:
        kept = np.zeros((rows.size, w.shape[1]))
        kept[other] = w
        full = np.zeros((fe.n_dof, w.shape[1]))
        full[act] = kept if cond is None else cond.expand(kept)
        present = np.zeros(fe.n_dof, dtype=bool)
        present[act] = True
        present[rows[free]] = False
        text = describe_hinges(fe, full, present, labels)
        if not text:
            share = kinetic_share(fe, w, m_o, rows[other])
            text = (share if share.startswith("spread") else
                    f"most of their kinetic energy at {share}")
        said.append(text)
    return f"{n_free + w.shape[1]} mechanism mode(s): {'; '.join(said)}"
