"""Component mode sets of thesis Table II-3, with the correction terms of appendix A.

    Φ = [Φ_r | Φ_N | Ψ]   (6n, n_rigid + n_N + n_s), component frame, u = T u_l

Φ_r: rigid-body motions the synthesis carries as joint / floating-frame coordinates
(6 − β for a root; rotations about the free joint axes for a component with an inboard
joint); Φ_N: normal modes, M-orthonormal, of the free-interface (C free), loaded-interface
(C free, appended rigid masses eq. II-4 at the interface nodes) or fixed-interface (C and B
fixed) eigenproblem, zero-frequency modes removed (Table II-2); Ψ: redundant-constraint
(II-7) or constraint modes (II-10, or II-12 with imaginary constraints H). Then every
non-rigid column is corrected at the inboard joint (appendix A) and dependent columns are
removed (rank test, warning).

Every warning a reduction issues (a rank-deficient basis, a split repeated root, …) is kept
with its mode set (:attr:`ModeSet.notes`), so that a mode set read back from a cache says
what its computation said (:func:`issue_notes`).
"""

from __future__ import annotations

import dataclasses
import importlib
import sys
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import scipy.sparse as sp

from cmsgen.errors import ModelError, ModeSetError, NumericalWarning
from cmsgen.fe.condense import Condensation, massless_condensation, massless_dofs
from cmsgen.fe.model import FEModel
from cmsgen.fe.rigid import rigid_body_modes
from cmsgen.modes.characterisation import Characterisation
from cmsgen.modes.correction import correct_inboard
from cmsgen.modes.dofsets import DofSets, build_dof_sets
from cmsgen.modes.factor import factorise
from cmsgen.modes.given import ReducedFE, given_mode_set
from cmsgen.modes.imaginary import default_imaginary_nodes
from cmsgen.modes.interface import Interface
from cmsgen.modes.normal import Probe, default_shift, normal_modes, random_probe
from cmsgen.modes.rank import independent_columns
from cmsgen.modes.rigid_columns import (
    null_basis,
    rigid_columns,
    stored_precision,
    strain_free,
)
from cmsgen.modes.static import static_modes

if TYPE_CHECKING:
    from cmsgen.modes.cache import ModeSetCache

__all__ = ["GIVEN", "MODE_SETS", "EigenCounts", "ModeSet", "compute_mode_set",
           "eigenproblem_counts", "issue_notes", "reduce_component"]

#: The mode set of a component supplied already reduced (:mod:`cmsgen.modes.given`).
GIVEN = "given"

#: The component mode sets of Table II-3.
MODE_SETS: tuple[str, ...] = ("free", "fixed", "loaded", "redundant", "constraint")


@dataclass(frozen=True, eq=False)
class ModeSet:
    """A component mode set (Table II-3), corrected at the inboard joint (appendix A).

    Attributes
    ----------
    vectors : ndarray, shape (6n, m)
        Modes in the component frame, full DOF layout (absent rows 0).
    kinds : tuple of str
        Per column: ``"rigid"``, ``"normal"``, ``"redundant"`` or ``"constraint"``.
    frequencies_hz : ndarray
        Frequencies of the ``"normal"`` columns in their component eigenproblem.
    set : str
        One of :data:`MODE_SETS`.
    n_rigid : int
        Number of leading ``"rigid"`` columns.
    dof_sets : DofSets
    characterisation : Characterisation
    n_removed : int
        Dependent columns removed by the rank test.
    notes : tuple of (str, str)
        The warnings its reduction issued, in order, as (category, message): the category's
        ``module.QualName`` (:func:`issue_notes` issues them again).
    source : str
        The model's :attr:`~cmsgen.fe.model.FEModel.source` the notes name.
    """

    vectors: np.ndarray
    kinds: tuple[str, ...]
    frequencies_hz: np.ndarray
    set: str
    n_rigid: int
    dof_sets: DofSets
    characterisation: Characterisation
    n_removed: int = 0
    notes: tuple[tuple[str, str], ...] = ()
    source: str = ""

    def __post_init__(self) -> None:
        for name in ("vectors", "frequencies_hz"):
            arr = _frozen(getattr(self, name))
            object.__setattr__(self, name, arr)

    @property
    def n_modes(self) -> int:
        """Number of columns m."""
        return int(self.vectors.shape[1])


def _frozen(value) -> np.ndarray:
    """``value`` as a read-only float array: itself when it is one already and owns its data
    (a mode set's vectors are the largest arrays of a reduction: never copied twice), else a
    read-only copy, so that no other handle can change it."""
    arr = np.asarray(value, dtype=float)
    if arr is value and not arr.flags.writeable and arr.base is None:
        return arr
    arr = np.array(arr, dtype=float)
    arr.setflags(write=False)
    return arr


#: Warnings about the software, not the mode set: issued by a reduction, not kept with it.
_NOT_NOTES = (DeprecationWarning, PendingDeprecationWarning, ImportWarning, ResourceWarning)


def _category_name(category: type[Warning]) -> str:
    return f"{category.__module__}.{category.__qualname__}"


def _category(name: str) -> type[Warning]:
    """The warning class named ``module.QualName`` (:func:`_category_name`); UserWarning
    when it is not one that this process can import."""
    module, _, qualname = name.rpartition(".")
    try:
        found = importlib.import_module(module or "builtins")
        for part in qualname.split("."):
            found = getattr(found, part)
    except (ImportError, AttributeError, ValueError):
        return UserWarning
    return found if isinstance(found, type) and issubclass(found, Warning) else UserWarning


#: The warnings filters in force when a reduction last issued a warning again, and the
#: (category, text) pairs issued under them (:func:`_reissue`).
_issued: tuple[list, tuple, set[tuple[type[Warning], str]]] | None = None


def _action(text: str, category: type[Warning], module: str) -> str:
    """The action of the first of ``warnings.filters`` that matches (as ``warnings.warn``
    picks it; a filter on a line number is not matched)."""
    for action, message, cat, mod, lineno in warnings.filters:
        if ((message is None or message.match(text)) and issubclass(category, cat)
                and (mod is None or mod.match(module)) and lineno == 0):
            return action
    return warnings.defaultaction


def _reissue(text: str, category: type[Warning]) -> None:
    """``warnings.warn(text, category)`` at the caller's caller, once per text under the
    actions that show a warning once ("default", "module", "once"), as one
    ``warnings.warn`` line would: the ``catch_warnings`` that records each reduction resets
    Python's own registry of warnings shown, and the same text (a component reduced for two
    instances) would be shown again."""
    global _issued
    filters = warnings.filters
    if _issued is None or _issued[0] is not filters or _issued[1] != tuple(filters):
        _issued = (filters, tuple(filters), set())           # new filters: shown afresh
    module = sys._getframe(2).f_globals.get("__name__", "<string>")
    if _action(text, category, module) in ("default", "module", "once"):
        if (category, text) in _issued[2]:
            return
        _issued[2].add((category, text))
    warnings.warn(text, category, stacklevel=3)


def issue_notes(ms: ModeSet, source: str | None = None) -> None:
    """Issue again the warnings of the reduction that computed ``ms`` (:attr:`ModeSet.notes`,
    same categories and texts): a mode set reused from a cache says what its computation
    said. ``source``, the name of the model it is reused for, replaces the name of the
    model it was computed on (equal content, another file or component).

    Examples
    --------
    >>> import scipy.sparse as sp
    >>> k = sp.csr_matrix(np.kron(np.array([[1.0, -1], [-1, 1]]), np.eye(6)))
    >>> fe = FEModel(k, sp.identity(12, format="csr"), np.array([1, 2]), np.zeros((2, 3)),
    ...              source="a.mtx")
    >>> with warnings.catch_warnings(record=True) as seen:
    ...     warnings.simplefilter("always")
    ...     ms = reduce_component(fe, [], [1], "fixed", 1)   # a root of 3, split
    ...     issue_notes(ms, "b.mtx")
    >>> [(w.category.__name__, str(w.message)[:40]) for w in seen]  # doctest: +NORMALIZE_WHITESPACE
    [('NumericalWarning', 'a.mtx: fixed set: the 1 normal modes kep'),
     ('NumericalWarning', 'b.mtx: fixed set: the 1 normal modes kep')]
    """
    for name, message in ms.notes:
        if source and ms.source and source != ms.source:
            message = message.replace(ms.source, source)
        _reissue(message, _category(name))


def _loaded_mass(fe: FEModel, interfaces: Sequence[Interface]) -> sp.csr_matrix:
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


def _massive(modes: np.ndarray, mass: sp.csr_matrix) -> np.ndarray:
    """A basis of the combinations of ``modes`` (n, z) that carry mass (M-orthonormal).

    A zero-frequency mode made of massless DOFs only (the spin of a lumped-mass straight beam
    about its axis) vanishes on the kept DOFs of the condensed pencil: it is not one of its
    zero modes.
    """
    if modes.shape[1] == 0:
        return modes
    gram = modes.T @ (mass @ modes)
    lam, vec = np.linalg.eigh(0.5 * (gram + gram.T))
    keep = lam > 1e-10 * max(float(lam.max(initial=0.0)), 1e-300)
    return modes @ (vec[:, keep] / np.sqrt(lam[keep]))


def _physical_probe(n_dof: int, t: sp.spmatrix, rows: np.ndarray) -> Probe:
    """The probe G of :func:`~cmsgen.modes.normal.normal_modes` drawn on the component's
    physical DOFs (n_dof, c) and written in the pencil's: (Tᵀ G)[rows], so that the sign
    and basis of every mode follow from the structure, not from its joint frames (T)."""
    physical = random_probe(n_dof)
    return lambda c: np.asarray(t.T @ physical(c))[rows]


def _condense(fe: FEModel, k_ee: sp.csr_matrix, m_ee: sp.csr_matrix) -> Condensation:
    try:
        return massless_condensation(k_ee, m_ee, name="K of the eigenproblem")
    except ModelError as exc:
        raise ModeSetError(f"{fe.source}: {exc}") from None


def _check_given(fe: FEModel, set: str) -> None:
    """A reduced component (boundary DOFs + modal coordinates) takes only the given set."""
    if set != GIVEN:
        raise ModeSetError(f"{fe.source}: a reduced component (boundary DOFs + "
                           f"{getattr(fe, 'n_modal', 0)} modal coordinates) takes modes.set = "
                           f"\"given\", not {set!r}")


@dataclass(frozen=True)
class _Problem:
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


def _eigenproblem(fe: FEModel, interfaces: Sequence[Interface], boundary: Sequence[int],
                  set: str, imaginary: Sequence[int] | None) -> _Problem:
    if set not in MODE_SETS:
        raise ModeSetError(f"unknown mode set {set!r}; expected one of {', '.join(MODE_SETS)}")
    h_nodes: tuple[int, ...] = ()
    if set == "constraint":
        if imaginary is not None:
            h_nodes = tuple(int(v) for v in imaginary)
        elif len(boundary) == 0:
            h_nodes = default_imaginary_nodes(fe, [*boundary, *(j.node for j in interfaces)])
    dof, char = build_dof_sets(fe, interfaces, boundary, h_nodes)
    if set == "redundant" and char.category != "indeterminate":
        raise ModeSetError(f"{fe.source}: redundant-constraint modes are not defined for a "
                           f"statically {char.category} component (s = {char.s}, "
                           f"r = {char.r}, n_r = {char.n_r}); use the constraint set")
    if set == "constraint" and not h_nodes and char.n_mechanism > 0:
        raise ModeSetError(f"{fe.source}: constraint modes need K_ii regular, but the "
                           f"component is statically underdeterminate (s = {char.s} < n_r = "
                           f"{char.n_r}); use imaginary constraints")
    t = dof.transform
    k_l = (t.T @ fe.stiffness @ t).tocsr()
    mass = _loaded_mass(fe, interfaces) if set == "loaded" else fe.mass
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
    return _Problem(dof, char, t, k_l, phi_r, eig, k_ee, m_ee, zero_modes, n_zero)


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
    """:class:`EigenCounts` of the mode set, from the eigenproblem :func:`reduce_component`
    solves (the same DOF sets, zero modes and refusals); no eigen-solution is computed.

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
        _check_given(fe, set)
        n = int(getattr(fe, "n_modal", 0))
        return EigenCounts(n, n, 0)
    p = _eigenproblem(fe, interfaces, boundary, set, imaginary)
    massless = int(massless_dofs(p.m_ee).size)       # condensed statically
    static = {"redundant": p.dof.redundant, "constraint": p.dof.interface}.get(set)
    return EigenCounts(int(p.eig.size), int(p.eig.size - massless - p.n_zero),
                       0 if static is None else int(static.size))


def normal_capacity(fe: FEModel, interfaces: Sequence[Interface], boundary: Sequence[int],
                    set: str, imaginary: Sequence[int] | None = None) -> int:
    """The most normal modes the mode set's eigenproblem has: its DOFs minus its zero modes.

    No eigen-solution is computed; :func:`reduce_component` refuses a larger ``normal``.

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


def reduce_component(fe: FEModel, interfaces: Sequence[Interface], boundary: Sequence[int],
                     set: str, normal: int | None,
                     imaginary: Sequence[int] | None = None) -> ModeSet:
    """Compute a mode set without any cache (see :func:`compute_mode_set`).

    The warnings of the reduction are issued, in order, and kept as the set's
    :attr:`~ModeSet.notes` (:func:`issue_notes`).

    Examples
    --------
    A 2 m cantilever (4 elements, EI = 700 N·m², ρA = 1 kg/m) clamped at node 1: its two
    lowest fixed-interface modes are the bending pair at the Euler-Bernoulli frequency
    ``f_1 = (1.8751² / 2π) √(EI / ρA L⁴)``; free, it has 6 rigid-body columns first.

    >>> from cmsgen.fe.generators import build_generated
    >>> fe = build_generated({"generator": "beam", "length": 2.0, "elements": 4,
    ...                       "material": {"E": 7e10, "rho": 1000.0},
    ...                       "section": {"type": "general", "A": 1e-3, "Iy": 1e-8,
    ...                                   "Iz": 1e-8, "J": 2e-8}}, "fe")
    >>> ms = reduce_component(fe, [], [1], "fixed", 2)
    >>> f1 = 1.875104 ** 2 / (2 * np.pi) * np.sqrt(700.0 / 2.0 ** 4)
    >>> ms.kinds, ms.vectors.shape, (ms.frequencies_hz / f1).round(4).tolist()
    (('normal', 'normal'), (30, 2), [1.0, 1.0])
    >>> free = reduce_component(fe, [], [], "free", 2)
    >>> free.n_rigid, free.kinds.count("normal")
    (6, 2)
    """
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        ms = _reduce(fe, interfaces, boundary, set, normal, imaginary)
    notes = []
    for w in seen:
        _reissue(str(w.message), w.category)                    # as the reduction issued it
        if not issubclass(w.category, _NOT_NOTES):
            notes.append((_category_name(w.category), str(w.message)))
    return dataclasses.replace(ms, notes=tuple(notes), source=str(fe.source))


def _reduce(fe: FEModel, interfaces: Sequence[Interface], boundary: Sequence[int], set: str,
            normal: int | None, imaginary: Sequence[int] | None) -> ModeSet:
    """:func:`reduce_component` before its warnings are kept."""
    if set == GIVEN or (isinstance(fe, ReducedFE) and fe.n_modal):
        _check_given(fe, set)
        return given_mode_set(fe, interfaces, boundary)
    if normal is not None and (int(normal) != normal or normal < 0):
        raise ModeSetError(f"number of normal modes must be >= 0 or 'all', got {normal!r}")
    p = _eigenproblem(fe, interfaces, boundary, set, imaginary)
    dof, char, t, k_l, phi_r = p.dof, p.char, p.t, p.k_l, p.phi_r
    eig, k_ee, m_ee, zero_modes = p.eig, p.k_ee, p.m_ee, p.zero_modes
    statics = {"redundant": dof.redundant, "constraint": dof.interface}.get(set)
    static_free = dof.internal
    solve, shift = None, 0.0
    # Massless DOFs of the eigenproblem are condensed statically (exact for them; a massless
    # interface DOF of a free-interface problem too: there it is a free DOF like any other,
    # and T φ_c gives its exact motion). The static modes below still use the full K.
    cond = _condense(fe, k_ee, m_ee)
    k_c, m_c = cond.stiffness, cond.mass
    deflate = _massive(zero_modes[eig][cond.kept], m_c)
    n_zero_c = deflate.shape[1]               # zero modes of the condensed pencil
    if n_zero_c:
        shift = default_shift(k_c, m_c)
    elif statics is not None and static_free.size == eig.size and cond.dropped.size == 0:
        solve = factorise(k_ee, "K_ii")       # one factorisation: static and eigen
    lam, phi_c = normal_modes(k_c, m_c, normal, n_zero_c, solve=solve, shift=shift,
                              deflate=deflate, source=f"{fe.source}: {set} set",
                              probe=_physical_probe(fe.n_dof, t, eig[cond.kept]))
    phi_n = cond.expand(phi_c)
    blocks = [rigid_columns(fe, interfaces, phi_r, dof)]
    n_rigid = blocks[0].shape[1]
    full_n = np.zeros((fe.n_dof, lam.size))
    full_n[eig] = phi_n
    blocks.append(full_n)
    kinds = ["rigid"] * n_rigid + ["normal"] * lam.size
    if statics is not None:
        if solve is None:
            solve = factorise(k_l[static_free][:, static_free], "K_ii")
        blocks.append(static_modes(k_l, static_free, statics, solve))
        kinds += [set] * statics.size
    vectors = t @ np.hstack(blocks)
    vectors[fe.absent] = 0.0
    inboard = [j for j in interfaces if j.inboard]
    size = np.linalg.norm(vectors, axis=0)
    if inboard and dof.inboard.size:
        vectors[:, n_rigid:] = correct_inboard(fe, inboard[0], vectors[:, n_rigid:])
    keep = independent_columns(vectors, n_rigid, scale=size)
    n_removed = int(np.count_nonzero(~keep))
    if n_removed:
        dropped = [k for k, kk in zip(kinds, keep, strict=True) if not kk]
        detail = ", ".join(f"{dropped.count(k)} {k}" for k in dict.fromkeys(dropped))
        warnings.warn(f"{fe.source}: {n_removed} mode(s) removed from the {set} set "
                      f"({detail}): linearly dependent on the rigid-body modes or on the "
                      "other modes (rank-deficient basis, e.g. a constraint mode that is a "
                      "rigid-body motion, or every mode kept with the rigid-body modes)",
                      NumericalWarning, stacklevel=3)
    normal_keep = keep[n_rigid: n_rigid + lam.size]
    freq = np.sqrt(np.clip(lam[normal_keep], 0.0, None)) / (2.0 * np.pi)
    vectors = vectors if keep.all() else vectors[:, keep]
    vectors.setflags(write=False)                 # handed to ModeSet without a copy
    return ModeSet(vectors=vectors, kinds=tuple(np.asarray(kinds)[keep].tolist()),
                   frequencies_hz=freq, set=set, n_rigid=n_rigid, dof_sets=dof,
                   characterisation=char, n_removed=n_removed)


def compute_mode_set(fe: FEModel, interfaces: Sequence[Interface], boundary: Sequence[int],
                     set: str, normal: int | None, *,
                     imaginary: Sequence[int] | None = None,
                     cache: ModeSetCache | None = None,
                     before: Callable[[], None] | None = None) -> ModeSet:
    """Component mode set of Table II-3 for one component (computed once per content).

    Parameters
    ----------
    fe : FEModel
        The component (absent DOFs removed from every analysis).
    interfaces : sequence of Interface
        Its joints (at most one inboard).
    boundary : sequence of int
        Node ids clamped to inertial space (all DOFs).
    set : str
        ``"free"``, ``"fixed"``, ``"loaded"``, ``"redundant"`` or ``"constraint"``.
    normal : int or None
        Normal modes kept (None: all).
    imaginary : sequence of int, optional
        Imaginary constraint nodes H for the constraint set; default: none for a clamped
        component, else the node nearest the centre of mass; ``()`` forces plain II-10.
    cache : ModeSetCache, optional
        Shares results between identical components (and runs, if on disk).
    before : callable, optional
        Called before the set is computed, not when it comes from ``cache`` (the checks of
        the request, :func:`~cmsgen.synthesis.modesets.check_mode_count`).

    Examples
    --------
    >>> import scipy.sparse as sp
    >>> k = sp.csr_matrix(np.kron(np.array([[1.0, -1], [-1, 1]]), np.eye(6)))
    >>> fe = FEModel(k, sp.identity(12, format="csr"), np.array([1, 2]),
    ...              np.zeros((2, 3)))           # two coincident nodes, spring-coupled
    >>> ms = compute_mode_set(fe, [], [1], "fixed", 2)
    >>> ms.kinds, np.round(ms.frequencies_hz * 2 * np.pi, 12).tolist()
    (('normal', 'normal'), [1.0, 1.0])
    """
    if cache is None:
        if before is not None:
            before()
        return reduce_component(fe, interfaces, boundary, set, normal, imaginary)
    return cache.get_or_compute(fe, interfaces, boundary, set, normal, imaginary, before)
