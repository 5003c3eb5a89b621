"""The normal-mode eigenproblem of a component mode set (Table II-2), before any solution.

For the set asked, the DOF sets (:func:`~cmsgen.modes.dofsets.build_dof_sets`) in the
interface frame u = T u_l, the pencil (K_ee, M_ee) on the DOFs the eigenproblem keeps free
(interface free for the free and loaded sets, held for the fixed, redundant and constraint
sets; the loaded set's mass with the appended rigid-body inertia of eq. II-4 at the interface
nodes) and its zero-frequency modes: the rigid-body motions the held nodes allow that are
strain-free. :func:`eigenproblem_counts` and :func:`normal_capacity` read the sizes of a
reduction off it without solving.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from cmsgen.errors import ModeSetError
from cmsgen.fe.condense import massless_dofs
from cmsgen.fe.model import FEModel
from cmsgen.fe.rigid import rigid_body_modes
from cmsgen.modes.characterisation import Characterisation
from cmsgen.modes.dofsets import DofSets, build_dof_sets
from cmsgen.modes.given import ReducedFE
from cmsgen.modes.imaginary import imaginary_nodes
from cmsgen.modes.interface import Interface
from cmsgen.modes.rigid_columns import null_basis, stored_precision, strain_free

__all__ = ["GIVEN", "MODE_SETS", "EigenCounts", "Eigenproblem", "check_given",
           "eigenproblem", "eigenproblem_counts", "loaded_mass", "normal_capacity"]


#: The mode set of a component supplied already reduced (:mod:`cmsgen.modes.given`).
GIVEN = "given"

#: The component mode sets of Table II-3.
MODE_SETS: tuple[str, ...] = ("free", "fixed", "loaded", "redundant", "constraint")


def loaded_mass(fe: FEModel, interfaces: Sequence[Interface]) -> sp.csr_matrix:
    """M of the loaded-interface set: ``fe.mass`` plus the truncated appended rigid-body mass
    (eq. II-4) of each outboard interface that carries one (n, n)."""
    rows, cols, vals = [], [], []
    for j in interfaces:
        if j.appended_mass is not None and not j.inboard:
            d = fe.node_dofs(j.node)
            rows.append(np.repeat(d, 6))
            cols.append(np.tile(d, 6))
            vals.append(j.truncated_mass().reshape(-1))
    if not rows:
        return fe.mass
    extra = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows),
                                                  np.concatenate(cols))), shape=fe.mass.shape)
    return fe.mass + extra


def check_given(fe: FEModel, set: str) -> None:
    """A reduced component (boundary DOFs + modal coordinates) takes only the given set."""
    if set != GIVEN:
        raise ModeSetError(f"{fe.source}: a reduced component (boundary DOFs + "
                           f"{getattr(fe, 'n_modal', 0)} modal coordinates) takes modes.set = "
                           f"\"given\", not {set!r}")


@dataclass(frozen=True)
class Eigenproblem:
    """The normal-mode eigenproblem of a mode set, before any eigen-solution."""

    dof: DofSets
    char: Characterisation
    t: sp.spmatrix
    k_l: sp.csr_matrix
    phi_r: np.ndarray
    eig: np.ndarray
    k_ee: sp.csr_matrix
    m_ee: sp.csr_matrix
    zero_modes: np.ndarray
    n_zero: int


def eigenproblem(fe: FEModel, interfaces: Sequence[Interface], boundary: Sequence[int],
                 set: str, imaginary: Sequence[int] | None) -> Eigenproblem:
    """The eigenproblem of mode set ``set`` (module docstring), or a
    :class:`~cmsgen.errors.ModeSetError` for a set the component does not admit (redundant
    modes of a statically determinate component, constraint modes of an underdeterminate
    one without imaginary constraints).

    Examples
    --------
    >>> from cmsgen.fe.generators import build_generated
    >>> fe = build_generated({"generator": "beam", "length": 2.0, "elements": 4,
    ...                       "material": {"E": 7e10, "rho": 1000.0},
    ...                       "section": {"type": "general", "A": 1e-3, "Iy": 1e-8,
    ...                                   "Iz": 1e-8, "J": 2e-8}}, "fe")
    >>> p = eigenproblem(fe, [], [], "free", None)
    >>> p.k_ee.shape, p.n_zero
    ((30, 30), 6)
    """
    if set not in MODE_SETS:
        raise ModeSetError(f"unknown mode set {set!r}; expected one of {', '.join(MODE_SETS)}")
    h_nodes = imaginary_nodes(fe, (j.node for j in interfaces), boundary, set, imaginary)
    dof, char = build_dof_sets(fe, interfaces, boundary, h_nodes)
    if set == "redundant" and char.category != "indeterminate":
        raise ModeSetError(f"{fe.source}: redundant-constraint modes are not defined for a "
                           f"statically {char.category} component (s = {char.s}, "
                           f"r = {char.r}, n_r = {char.n_r}); use the constraint set")
    if set == "constraint" and not h_nodes and char.n_mechanism > 0:
        joints = [*(int(j.node) for j in interfaces), *(int(b) for b in boundary)]
        advice = ("use imaginary constraints" if not np.all(np.isin(fe.node_ids, joints)) else
                  "every node is a joint, so none is left for imaginary constraints: give "
                  "the component a node between its joints (e.g. two elements) or lock one "
                  "of the free axes that leave it the mechanism")
        raise ModeSetError(f"{fe.source}: constraint modes need K_ii regular, but the "
                           f"component is statically underdeterminate (s = {char.s} < n_r = "
                           f"{char.n_r}); {advice}")
    t = dof.transform
    k_l = (t.T @ fe.stiffness @ t).tocsr()
    mass = loaded_mass(fe, interfaces) if set == "loaded" else fe.mass
    m_l = (t.T @ mass @ t).tocsr()
    phi_r = t.T @ rigid_body_modes(fe.coords)
    phi_r[fe.absent] = 0.0

    c_free = set in ("free", "loaded")
    eig = np.sort(np.concatenate([dof.internal, dof.imaginary,
                                  dof.interface if c_free else dof.boundary[:0]]))
    held = dof.boundary if c_free else np.concatenate([dof.boundary, dof.interface])
    zero_modes = phi_r @ null_basis(phi_r[held])
    k_ee, m_ee = k_l[eig][:, eig], m_l[eig][:, eig]
    zero_modes = zero_modes @ strain_free(k_ee, zero_modes[eig], lambda: stored_precision(fe))
    n_zero = zero_modes.shape[1]
    return Eigenproblem(dof, char, t, k_l, phi_r, eig, k_ee, m_ee, zero_modes, n_zero)


@dataclass(frozen=True)
class EigenCounts:
    """The sizes of a mode set's reduction, before any eigen-solution: ``order`` DOFs of its
    normal-mode eigenproblem, at most ``normal`` normal modes (its DOFs minus its massless and
    zero-frequency ones), ``static`` static modes."""

    order: int
    normal: int
    static: int


def eigenproblem_counts(fe: FEModel, interfaces: Sequence[Interface],
                        boundary: Sequence[int], set: str,
                        imaginary: Sequence[int] | None = None) -> EigenCounts:
    """:class:`EigenCounts` of the mode set, from the eigenproblem
    :func:`~cmsgen.modes.modeset.reduce_component` solves (the same DOF sets, zero modes and
    refusals); no eigen-solution is computed.

    Examples
    --------
    A 4-element cantilever clamped at node 1; free with a constraint set and imaginary
    constraints at node 1, all 30 DOFs, less its 6 rigid-body modes (no interface, so no
    static modes):

    >>> from cmsgen.fe.generators import build_generated
    >>> fe = build_generated({"generator": "beam", "length": 2.0, "elements": 4,
    ...                       "material": {"E": 7e10, "rho": 1000.0},
    ...                       "section": {"type": "general", "A": 1e-3, "Iy": 1e-8,
    ...                                   "Iz": 1e-8, "J": 2e-8}}, "fe")
    >>> eigenproblem_counts(fe, [], [1], "fixed")
    EigenCounts(order=24, normal=24, static=0)
    >>> eigenproblem_counts(fe, [], [], "constraint", [1])
    EigenCounts(order=30, normal=24, static=0)
    """
    if set == GIVEN or (isinstance(fe, ReducedFE) and fe.n_modal):
        check_given(fe, set)
        n = int(getattr(fe, "n_modal", 0))
        return EigenCounts(n, n, 0)
    p = eigenproblem(fe, interfaces, boundary, set, imaginary)
    massless = int(massless_dofs(p.m_ee).size)       # condensed statically
    static = {"redundant": p.dof.redundant, "constraint": p.dof.interface}.get(set)
    return EigenCounts(int(p.eig.size), int(p.eig.size - massless - p.n_zero),
                       0 if static is None else int(static.size))


def normal_capacity(fe: FEModel, interfaces: Sequence[Interface], boundary: Sequence[int],
                    set: str, imaginary: Sequence[int] | None = None) -> int:
    """The most normal modes the mode set's eigenproblem has: its DOFs minus its zero modes.

    No eigen-solution is computed; :func:`~cmsgen.modes.modeset.reduce_component` refuses a
    larger ``normal``.

    Examples
    --------
    A 4-element cantilever clamped at node 1: 24 free DOFs, no zero mode; free: 30 − 6.

    >>> from cmsgen.fe.generators import build_generated
    >>> fe = build_generated({"generator": "beam", "length": 2.0, "elements": 4,
    ...                       "material": {"E": 7e10, "rho": 1000.0},
    ...                       "section": {"type": "general", "A": 1e-3, "Iy": 1e-8,
    ...                                   "Iz": 1e-8, "J": 2e-8}}, "fe")
    >>> normal_capacity(fe, [], [1], "fixed"), normal_capacity(fe, [], [], "free")
    (24, 24)
    """
    return eigenproblem_counts(fe, interfaces, boundary, set, imaginary).normal
