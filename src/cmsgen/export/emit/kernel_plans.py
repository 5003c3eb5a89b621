"""The plans of cmsgen's two C kernels for one model (:mod:`cmsgen.export.emit.kernels`).

**Assembly** of the mass matrix from the bodies' blocks (:mod:`cmsgen.export.dynamics.bodyterms`):
body i with parent-chain coordinates P_i (p), own joint axes E_i (a) and modes O_i (m),
Jacobian blocks J^P (6, p), J^E (6, a) and body mass 𝕄_rr (6, 6), 𝕄_rf (6, m); the
Jacobians are built in the kernel from the junction maps (A_i, B_i, E_i of
:mod:`cmsgen.symbolic.recursion`) and the parents' constant modal rows Φ_J:

    [J^P J^E] = [A_i J_parent, B_i Φ_J, E_i]

    M = M_c + Σ_groups G_g + Σ_i (B_i at rows P_i ∪ E_i, columns E_i ∪ O_i, and mirror)
    G_g = Σ_{i ∈ g} J^Pᵀ 𝕄_rr J^P    (bodies of one parent chain, lower triangle, mirrored)
    B_i = [J^P J^E]ᵀ [𝕄_rr J^E, 𝕄_rf]

**Block solve** x = M⁻¹ r, eliminating each leaf body's own coordinates o_i first (they
couple only to themselves and to its parent chain P_i in the core):

    D = M[o, o] = L Lᵀ,  Yᵀ = M[P, o] L⁻ᵀ,  y = L⁻¹ r_o
    S = M[core, core] − Σ Yᵀ Y,   x_core = S⁻¹ (r_core − Σ Yᵀ y),   x_o = L⁻ᵀ (y − Y x_P)

Each plan holds the destinations (positions among the nonzeros of M) of every computed
entry, so the kernels write the caller's output directly. The third kernel, of the body
masses quadratic in η, is planned by :mod:`cmsgen.export.emit.quadratic_plan`.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Sequence

import casadi as ca
import numpy as np
import scipy.sparse as sp

from cmsgen.errors import ModelError
from cmsgen.export.emit.kernels import Plan, make_plan

__all__ = ["BodyBlocks", "JacobianLink", "assembly_plan", "block_solve_plan", "mass_pattern"]

BodyBlocks = tuple[np.ndarray, np.ndarray, np.ndarray]     # parent P, joint E, modal O
JacobianLink = tuple[int, np.ndarray | None]                      # parent body, its modal rows Φ


def _up(n: int, m: int) -> int:
    return -(-n // m) * m


def _positions(pattern: sp.csc_matrix):
    """(rows, cols) → positions among the nonzeros of ``pattern`` (column-major), −1 off it."""
    pos = sp.csc_matrix((np.arange(1, pattern.nnz + 1, dtype=float), pattern.indices,
                         pattern.indptr), shape=pattern.shape)

    def at(r: np.ndarray, c: np.ndarray) -> np.ndarray:
        if not np.size(r):
            return np.zeros(0, dtype=np.int64)
        return np.asarray(pos[r, c], dtype=np.int64).ravel() - 1
    return at


def _blocks(n: int, const: np.ndarray, bodies: Sequence[BodyBlocks]):
    groups: dict[tuple, list[int]] = defaultdict(list)
    for i, (par, _, _) in enumerate(bodies):
        if par.size:
            groups[tuple(int(v) for v in par)].append(i)
    rows, cols = [np.nonzero(const)[0]], [np.nonzero(const)[1]]
    for key in groups:
        par = np.array(key, dtype=np.int64)
        rows.append(np.tile(par, par.size))
        cols.append(np.repeat(par, par.size))
    for par, joint, modal in bodies:
        r, c = np.concatenate([par, joint]), np.concatenate([joint, modal])
        rr, cc = np.tile(r, c.size), np.repeat(c, r.size)
        rows += [rr, cc]
        cols += [cc, rr]
    r, c = np.concatenate(rows).astype(np.int64), np.concatenate(cols).astype(np.int64)
    pattern = sp.csc_matrix((np.ones(r.size), (r, c)), shape=(n, n))
    pattern.sum_duplicates()
    pattern.sort_indices()
    return groups, pattern


def _runs(src: np.ndarray, zero: int) -> list[int]:
    """(first nonzero, first position, length, step) of the runs in which the nonzeros of M
    read the products at evenly spaced positions ``src`` (``zero``: no product, alone)."""
    out, i, n = [], 0, src.size
    while i < n:
        j, step = i + 1, 1
        if src[i] != zero and j < n and src[j] != zero and src[j] != src[i]:
            step = int(src[j] - src[i])
            while j < n and src[j] != zero and src[j] - src[j - 1] == step:
                j += 1
        out += [i, int(src[i]), j - i, step if j - i > 1 else 1]
        i = j
    return out


def mass_pattern(n: int, const: np.ndarray, bodies: Sequence[BodyBlocks]) -> ca.Sparsity:
    """The sparsity of M (union of the constant part and of every body's blocks).

    Examples
    --------
    >>> b = (np.array([0]), np.array([1]), np.array([2]))
    >>> mass_pattern(4, np.diag([0, 0, 1.0, 1.0]), [b]).nnz()
    10
    """
    pattern = _blocks(n, const, bodies)[1]
    return ca.Sparsity(n, n, pattern.indptr.tolist(), pattern.indices.tolist())


def assembly_plan(n: int, const: np.ndarray, bodies: Sequence[BodyBlocks],
                  links: Sequence[JacobianLink] | None = None) -> Plan:
    """The plan of the assembly kernel (module docstring): inputs A, B, E, 𝕄_rr, 𝕄_rf of
    every body in turn (dense), output M (n, n) on :func:`mass_pattern`. Each body's
    Jacobian is built in the kernel, parents first, from its ``links`` entry (parent, Φ):

        J = [J^P J^E] = [A J_parent, B Φ, E]

    ``parent`` the position in ``bodies`` of the body whose J it extends (−1: none, A not
    read, an empty input), Φ (6, m_b) constant (None: no B, an empty input); E (6, k) the
    remaining columns. ``links`` None: no parent and no Φ for any body (E = J).

    Examples
    --------
    >>> from cmsgen.export.emit.kernels import external
    >>> b = (np.array([0]), np.array([1]), np.array([2]))
    >>> f = external(assembly_plan(3, np.diag([0, 0, 2.0]), [b]))
    >>> j = np.ones((6, 1))
    >>> np.array(f([], [], np.ones((6, 2)), np.eye(6), j)).tolist()
    [[6.0, 6.0, 6.0], [6.0, 6.0, 6.0], [6.0, 6.0, 2.0]]
    """
    if links is None:
        links = [(-1, None)] * len(bodies)
    groups, pattern = _blocks(n, const, bodies)
    at = _positions(pattern)
    head, pos, src, off, pack = [], [], [], 0, 0
    for key, ks in groups.items():
        par = np.array(key, dtype=np.int64)
        p8, p4 = _up(par.size, 8), _up(par.size, 4)
        c, r = np.triu_indices(par.size)                   # lower triangle: r ≥ c
        slot = off + r + p8 * c
        pos += [at(par[r], par[c]), at(par[c], par[r])[r != c]]
        src += [slot, slot[r != c]]
        head += [par.size, len(ks), *ks, off]
        off += p8 * p4
        pack = max(pack, (p8 + p4) * 6 * len(ks))
    for par, joint, modal in bodies:
        rows, cols = np.concatenate([par, joint]), np.concatenate([joint, modal])
        r8, c4 = _up(rows.size, 8), _up(cols.size, 4)
        r, c = np.tile(np.arange(rows.size), cols.size), np.repeat(np.arange(cols.size),
                                                                   rows.size)
        slot = off + r + r8 * c                  # B; Bᵀ read from it (strided runs)
        mirror = ~((r >= par.size) & (c < joint.size))   # the E × E block is computed whole
        pos += [at(rows[r], cols[c]), at(cols[c], rows[r])[mirror]]
        src += [slot, slot[mirror]]
        head += [par.size, joint.size, modal.size, off]
        off += r8 * c4
        pack = max(pack, 6 * (r8 + c4))
    pos_a = np.concatenate(pos) if pos else np.zeros(0, np.int64)
    src_a = np.concatenate(src) if src else np.zeros(0, np.int64)
    order = np.argsort(pos_a, kind="stable")
    pos_a, src_a = pos_a[order], src_a[order]
    first = np.r_[True, pos_a[1:] != pos_a[:-1]] if pos_a.size else pos_a.astype(bool)
    src1 = np.full(pattern.nnz, off, dtype=np.int64)     # v[off] = 0: no product
    src1[pos_a[first]] = src_a[first]
    extra = np.column_stack([pos_a[~first], src_a[~first]]).ravel()
    rc, cc_ = np.nonzero(const)
    cix = at(rc, cc_)
    corder = np.argsort(cix, kind="stable")                # constants in the order of M
    cix, rc, cc_ = cix[corder], rc[corder], cc_[corder]
    cstart = np.flatnonzero(np.r_[True, np.diff(cix) != 1]) if cix.size else cix
    cruns = np.column_stack([cix[cstart], np.diff(np.r_[cstart, cix.size])]).ravel()
    runs = _runs(src1, off)
    jat = off + 1 + pack                                 # the Jacobians' region
    joff = np.cumsum([0] + [6 * _up(par.size + joint.size, 4) for par, joint, _ in bodies])
    link_part, phis, ins = [], [], []
    for i, ((par, joint, modal), (parent, phi)) in enumerate(zip(bodies, links, strict=True)):
        cols = 0 if parent < 0 else bodies[parent][0].size + bodies[parent][1].size
        mb = 0 if phi is None else np.shape(phi)[1]
        ke = par.size + joint.size - cols - mb
        if (cols + mb > par.size or (phi is not None and np.shape(phi)[0] != 6)
                or not -1 <= parent < i):
            raise ModelError(f"assembly plan: body {i}'s link does not fit its columns")
        at_phi = rc.size + sum(p.size for p in phis)
        link_part += [-1 if parent < 0 else jat + joff[parent], cols, mb, at_phi, ke,
                      jat + joff[i]]
        if phi is not None:
            phis.append(np.asarray(phi, dtype=float).ravel(order="F"))
        ins += [ca.Sparsity.dense(6, 6) if parent >= 0 else ca.Sparsity.dense(0, 0),
                ca.Sparsity.dense(6, 6) if mb else ca.Sparsity.dense(0, 0),
                ca.Sparsity.dense(6, ke), ca.Sparsity.dense(6, 6),
                ca.Sparsity.dense(6, modal.size)]
    part = [pattern.nnz, len(groups), len(bodies), cstart.size, off + 1, *link_part, *head,
            len(runs) // 4, *runs, extra.size // 2, *extra, *cruns]
    work = jat + int(joff[-1]) + 8                       # slack of the runs' 4-double moves
    base = np.concatenate([np.asarray(const, dtype=float)[rc, cc_], *phis])
    out = ca.Sparsity(n, n, pattern.indptr.tolist(), pattern.indices.tolist())
    return make_plan("assemble", ins, [out], work, part, base)


def block_solve_plan(pattern: ca.Sparsity, leaves: Sequence[tuple[np.ndarray, np.ndarray]]
                     ) -> Plan | None:
    """The plan of the block solve (module docstring) for M of ``pattern`` and the leaves'
    (own, parent) coordinates; inputs M and r (n,), output x (n,). None when a leaf's own
    coordinates couple to others than its own and its parent chain, or its parent chain
    holds another leaf's own coordinates (then the solve cannot be split so).

    Examples
    --------
    >>> from cmsgen.export.emit.kernels import external
    >>> m = np.array([[4.0, 1, 0], [1, 3, 1], [0, 1, 2]])
    >>> s = ca.DM(sp.csc_matrix(m)).sparsity()
    >>> f = external(block_solve_plan(s, [(np.array([2]), np.array([1]))]))
    >>> bool(np.allclose(np.array(f(ca.DM(sp.csc_matrix(m)), [1.0, 2, 3])).ravel(),
    ...                  np.linalg.solve(m, [1.0, 2, 3])))
    True
    """
    n = pattern.size1()
    csc = sp.csc_matrix((np.ones(pattern.nnz()), pattern.row(), pattern.colind()),
                        shape=(n, n))
    at = _positions(csc)
    owned = np.concatenate([o for o, _ in leaves]) if leaves else np.zeros(0, np.int64)
    if np.unique(owned).size != owned.size:
        return None
    core = np.setdiff1d(np.arange(n), owned)
    where = np.full(n, -1, dtype=np.int64)
    where[core] = np.arange(core.size)
    c, r = np.triu_indices(core.size)
    # leaves of one parent chain next to each other: their Schur updates are one product
    leaves = sorted(leaves, key=lambda leaf: tuple(int(v) for v in leaf[1]))
    groups: dict[tuple, int] = defaultdict(int)
    for own, par in leaves:
        groups[tuple(int(v) for v in par)] += own.size
    tt = max((_up(len(g), 8) * _up(len(g), 4) + (_up(len(g), 8) + _up(len(g), 4)) * kg
              for g, kg in groups.items()), default=0)
    part = [n, core.size, len(leaves), tt, *core, *at(core[r], core[c])]
    work = core.size * core.size + core.size + tt
    kofs: dict[tuple, int] = defaultdict(int)
    for own, par in leaves:
        allowed = np.zeros(n, bool)
        allowed[own] = allowed[par] = True
        if (where[par] < 0).any() or not allowed[csc[:, own].nonzero()[0]].all():
            return None
        oc, orr = np.triu_indices(own.size)
        pc = np.repeat(own, par.size)
        key = tuple(int(v) for v in par)
        part += [own.size, par.size, kofs[key], groups[key], *own, *where[par],
                 *at(own[orr], own[oc]), *at(np.tile(par, own.size), pc)]
        kofs[key] += own.size
        work += own.size * own.size + par.size * own.size + own.size
    return make_plan("block_solve", [pattern, ca.Sparsity.dense(n, 1)],
                     [ca.Sparsity.dense(n, 1)], work, part, np.zeros(0))
