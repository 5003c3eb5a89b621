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

The eigenproblem of each set is :mod:`cmsgen.modes.eigenproblem`. Every warning a reduction
issues (a rank-deficient basis, a split repeated root, …) is kept with its mode set
(:attr:`ModeSet.notes`), so that a mode set read back from a cache says what its computation
said (:func:`~cmsgen.modes.notes.issue_notes`).
"""

from __future__ import annotations

import dataclasses
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import scipy.sparse as sp

from cmsgen.errors import ModelError, ModeSetError, NumericalWarning
from cmsgen.fe.condense import Condensation, massless_condensation
from cmsgen.fe.model import FEModel
from cmsgen.modes.characterisation import Characterisation
from cmsgen.modes.correction import correct_inboard
from cmsgen.modes.dofsets import DofSets
from cmsgen.modes.eigenproblem import (
    GIVEN,
    MODE_SETS,
    check_given,
    eigenproblem,
)
from cmsgen.modes.factor import factorise
from cmsgen.modes.given import ReducedFE, given_mode_set
from cmsgen.modes.interface import Interface
from cmsgen.modes.normal import Probe, default_shift, normal_modes, random_probe
from cmsgen.modes.notes import NOT_NOTES, category_name, reissue
from cmsgen.modes.rank import independent_columns
from cmsgen.modes.rigid_columns import rigid_columns
from cmsgen.modes.static import static_modes

if TYPE_CHECKING:
    from cmsgen.modes.cache import ModeSetCache

__all__ = ["GIVEN", "MODE_SETS", "ModeSet", "compute_mode_set", "reduce_component"]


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
        ``module.QualName`` (:func:`~cmsgen.modes.notes.issue_notes` issues them again).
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


def reduce_component(fe: FEModel, interfaces: Sequence[Interface], boundary: Sequence[int],
                     set: str, normal: int | None,
                     imaginary: Sequence[int] | None = None) -> ModeSet:
    """Compute a mode set without any cache (see :func:`compute_mode_set`).

    The warnings of the reduction are issued, in order, and kept as the set's
    :attr:`~ModeSet.notes` (:func:`~cmsgen.modes.notes.issue_notes`).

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
        reissue(str(w.message), w.category)                    # as the reduction issued it
        if not issubclass(w.category, NOT_NOTES):
            notes.append((category_name(w.category), str(w.message)))
    return dataclasses.replace(ms, notes=tuple(notes), source=str(fe.source))


def _reduce(fe: FEModel, interfaces: Sequence[Interface], boundary: Sequence[int], set: str,
            normal: int | None, imaginary: Sequence[int] | None) -> ModeSet:
    """:func:`reduce_component` before its warnings are kept."""
    if set == GIVEN or (isinstance(fe, ReducedFE) and fe.n_modal):
        check_given(fe, set)
        return given_mode_set(fe, interfaces, boundary)
    if normal is not None and (int(normal) != normal or normal < 0):
        raise ModeSetError(f"number of normal modes must be >= 0 or 'all', got {normal!r}")
    p = eigenproblem(fe, interfaces, boundary, set, imaginary)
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
