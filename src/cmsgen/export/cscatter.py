"""Direct C bodies for the assembly functions of a sparse matrix (``scatter_*`` functions).

An assembly function maps dense pieces a_1 … a_P (and constants c) onto the nonzeros of a
sparse output:

    nz(M)_p = Σ_{(ℓ, j) ∈ S_p} a_ℓ[j] + c_p,     summed in increasing (ℓ, j), then c_p

CasADi generates it as a concatenation of the pieces, gathers by index lists, one per
overlap layer, and a copy of the result: every nonzero moves three to four times. The body
emitted here reads each piece where it lies and writes the output once, by *runs*: (output
offset, piece, piece offset, length, stride), contiguous in the output and strided in the
piece, first contributions assigned, further ones added layer by layer (the same sums in the
same order as the assembly of :mod:`cmsgen.export.structured`, so bit-identical results;
any other order of the sums agrees to round-off). Runs of equal shape whose offsets progress
arithmetically become loops; contiguous runs are AVX moves, transposed blocks (the mirrored
halves of symmetric pieces) 4 × 4 AVX tiles, where the processor has them. A caller whose
output is the assembly's result hands its output array to it (no copy). The map S is read
off the function itself (its Jacobian, all ones), so no side table is needed.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Sequence

import casadi as ca
import numpy as np
import scipy.sparse as sp

from cmsgen.export.cmoves import PUT, TCOPY
from cmsgen.export.coptimize import at_o3

__all__ = ["SCATTER_PREFIX", "replace_bodies", "scatter_body", "scatter_map",
           "with_direct_scatter"]

SCATTER_PREFIX = "scatter_"

_HELPERS = TCOPY + PUT + """#include <string.h>
/* cmsgen: d[i] += s[i], i < n (two lanes at a time where the compiler has vector types) */
static inline void cmsgen_acc(casadi_real* d, const casadi_real* s, casadi_int n) {
  casadi_int i = 0;
#if defined(__GNUC__)
  typedef double cmsgen_w2 __attribute__((vector_size(16)));
  cmsgen_w2 a, b;
  for (; i + 2 <= n; i += 2) {
    memcpy(&a, s + i, 16); memcpy(&b, d + i, 16); b += a; memcpy(d + i, &b, 16);
  }
#endif
  for (; i < n; ++i) d[i] += s[i];
}

"""



def scatter_map(f: ca.Function) -> tuple[np.ndarray, ...]:
    """Contributions (p, ℓ, j, layer) and constants c of an assembly function ``f``.

    Returns the output nonzero p, piece ℓ (−1: the constants), entry j of the piece (of the
    constant array c for ℓ = −1) and the layer (0: first contribution of p), each (N,),
    and c (n_c,); checks that ``f`` is such a map (equation above): every Jacobian entry
    is 1.

    Examples
    --------
    >>> a, b = ca.MX.sym("a", 2), ca.MX.sym("b", 1)
    >>> f = ca.Function("scatter_t", [a, b], [ca.vertcat(a[1], a[0] + b, 3.0)])
    >>> [x.tolist() for x in scatter_map(f)]
    [[0, 1, 1, 2], [0, 0, 1, -1], [1, 0, 0, 0], [0, 0, 1, 0], [3.0]]
    """
    if f.n_out() != 1:
        raise ValueError(f"{f.name()}: an assembly function has one output")
    xs = [ca.MX.sym(f"a{k}", f.nnz_in(k)) for k in range(f.n_in())]
    args = [ca.MX(f.sparsity_in(k), x) for k, x in enumerate(xs)]
    y = f(*args)
    y = y[0] if isinstance(y, (list, tuple)) else y
    x = ca.vertcat(*xs)
    jac = ca.Function("j", xs, [ca.jacobian(y.nz[:], x), y.nz[:]])
    zeros = [np.zeros(k.numel()) for k in xs]
    jdm, c = jac(*zeros)
    j = sp.csr_matrix(jdm.sparse())
    c = np.asarray(c, dtype=float).ravel()
    if j.nnz and not np.all(j.data == 1.0):
        raise ValueError(f"{f.name()}: not a gather-and-add map (Jacobian entries ≠ 1)")
    offsets = np.cumsum([0] + [k.numel() for k in xs])
    p = np.repeat(np.arange(j.shape[0]), np.diff(j.indptr))
    s = j.indices.astype(np.int64)
    order = np.lexsort((s, p))
    p, s = p[order], s[order]
    piece = np.searchsorted(offsets, s, side="right") - 1
    local = s - offsets[piece]
    covered = np.zeros(c.size, dtype=bool)
    covered[p] = True
    pc = np.flatnonzero((c != 0) | ~covered)    # constants (zero: no piece) added last
    p = np.concatenate([p, pc])
    piece = np.concatenate([piece, np.full(pc.size, -1)])
    local = np.concatenate([local, np.arange(pc.size)])
    order = np.lexsort((piece < 0, p))          # stable: pieces by index, then c
    p, piece, local = p[order], piece[order], local[order]
    first = np.r_[True, p[1:] != p[:-1]] if p.size else np.zeros(0, bool)
    start = np.maximum.accumulate(np.where(first, np.arange(p.size), 0)) if p.size else p
    return p, piece, local, np.arange(p.size) - start, c[pc]


def _runs(p: np.ndarray, piece: np.ndarray, local: np.ndarray) -> list[list[int]]:
    """Runs (d, ℓ, o, n, s) covering the contributions, contiguous in p (build time only)."""
    order = np.lexsort((p, piece))
    runs: list[list[int]] = []
    for pp, ll, jj in zip(p[order].tolist(), piece[order].tolist(), local[order].tolist(),
                          strict=True):
        if runs:
            d, lp, o, n, st = runs[-1]
            if lp == ll and pp == d + n and ((n == 1 and jj != o) or jj == o + n * st):
                if n == 1:
                    runs[-1][4] = jj - o
                runs[-1][3] = n + 1
                continue
        runs.append([pp, ll, jj, 1, 1])
    return runs


def _loops(runs: list[list[int]]) -> list[tuple[int, ...]]:
    """Runs of equal piece, length and stride whose offsets progress arithmetically, as
    loops (ℓ, n, s, d₀, o₀, m, Δd, Δo): m runs, the k-th at (d₀ + kΔd, o₀ + kΔo)."""
    keyed: dict[tuple[int, int, int], list[tuple[int, int]]] = {}
    for d, ll, o, n, st in runs:
        keyed.setdefault((ll, n, st if n > 1 else 1), []).append((d, o))
    loops = []
    for (ll, n, st), at in keyed.items():
        at.sort()
        k = 0
        while k < len(at):
            m, dd, do = 1, 0, 0
            if k + 1 < len(at):
                dd, do = at[k + 1][0] - at[k][0], at[k + 1][1] - at[k][1]
                m = 2
                while (k + m < len(at) and at[k + m][0] - at[k + m - 1][0] == dd
                       and at[k + m][1] - at[k + m - 1][1] == do):
                    m += 1
            loops.append((ll, n, st, *at[k], m, dd, do))
            k += m
    return loops


def _loop_code(loop: tuple[int, ...], add: bool) -> str:
    ll, n, st, d0, o0, m, dd, do = loop
    src = "c" if ll < 0 else f"a{ll}"
    op = "+=" if add else "="
    s_i = "s[i]" if st == 1 else f"s[i*{st}]"
    if n == 1:
        inner = f"d[0] {op} s[0];"
    elif st == 1:                   # contiguous: a block copy, or two lanes at a time
        inner = (f"cmsgen_acc(d, s, {n});" if add
                 else f"cmsgen_put(d, s, {n});")
    else:
        inner = f"for (i = 0; i < {n}; ++i) d[i] {op} {s_i};"
    if n > 1 and m > 1 and st != 1 and do == 1:     # a transposed block: by tiles
        return f"  cmsgen_tcopy(r + {d0}, {dd}, {src} + {o0}, {st}, {n}, {m}, {int(add)});\n"
    if m == 1:
        return f"  d = r + {d0}; s = {src} + {o0}; {inner}\n"
    return (f"  for (j = 0; j < {m}; ++j) {{ d = r + {d0} + j*{dd}; s = {src} + {o0} + j*{do}; "
            f"{inner} }}\n")


def scatter_body(f: ca.Function, header: str) -> str:
    """C definition (``header`` + body) of the assembly function ``f``: the runs of each
    layer as loops, layer 0 assigned, the further layers added (module docstring).

    Examples
    --------
    >>> a = ca.MX.sym("a", 3)
    >>> f = ca.Function("scatter_t", [a], [ca.vertcat(a[0], a[1] + a[2])])
    >>> print(scatter_body(f, "int g(void) {").splitlines()[-3])
      d = r + 1; s = a0 + 2; d[0] += s[0];
    """
    p, piece, local, layer, c = scatter_map(f)
    code, n_runs = [], 0
    for lay in range(int(layer.max()) + 1 if layer.size else 0):
        sel = layer == lay
        runs = _runs(p[sel], piece[sel], local[sel])
        n_runs += len(runs)
        code += [_loop_code(lp, lay > 0) for lp in sorted(_loops(runs), key=lambda v: v[3])]
    big = max([f.nnz_in(k) for k in range(f.n_in())] + [1])
    ptrs = "".join(f"  const casadi_real* a{k} = arg[{k}] ? arg[{k}] : z;\n"
                   for k in range(f.n_in()))
    consts = ", ".join(repr(float(v)) for v in c) or "0"
    return (f"{header}\n"
            f"  /* cmsgen: direct assembly, {p.size} contributions, {n_runs} runs in "
            f"{len(code)} loops */\n"
            f"  static const casadi_real z[{big}] = {{0}};\n"
            f"  static const casadi_real c[] = {{{consts}}};\n" + ptrs +
            "  casadi_real* r = res[0];\n  casadi_real* d;\n  const casadi_real* s;\n"
            "  casadi_int i, j;\n"
            "  (void)iw; (void)w; (void)mem; (void)z; (void)c; (void)i; (void)j; (void)d; "
            "(void)s;\n  if (!r) return 0;\n" + "".join(code) + "  return 0;\n}\n")


_DEF = re.compile(r"/\* (\w+):\([^\n]*\*/\n(static int casadi_f\d+\(const casadi_real\*\* arg, "
                  r"casadi_real\*\* res, casadi_int\* iw, casadi_real\* w, int mem\) \{)\n")


def replace_bodies(text: str, functions: Sequence[ca.Function], prefix: str,
                   emit: Callable[[ca.Function, str], str], helpers: str = ""
                   ) -> tuple[str, set[str]]:
    """``text`` with the body of every function of ``functions`` named ``prefix…`` replaced
    by ``emit(function, header)`` (``helpers`` inserted once before the first), and the C
    names (``casadi_f…``) of the replaced ones. An ``emit`` raising ``ValueError`` keeps
    CasADi's body.

    Examples
    --------
    >>> a = ca.MX.sym("a", 1)
    >>> g = ca.Function("twice_t", [a], [2 * a])
    >>> cg = ca.CodeGenerator("t.c")
    >>> cg.add(ca.Function("f", [a], [g(3 * a)]))
    >>> body = "\\n  res[0][0] = 2*arg[0][0]; return 0;\\n}\\n"
    >>> text, ids = replace_bodies(cg.dump(), [g], "twice_", lambda g, h: h + body)
    >>> "res[0][0] = 2*arg[0][0]" in text, len(ids)
    (True, 1)
    """
    by_name = {g.name(): g for g in functions if g.name().startswith(prefix)}
    out, pos, ids = [], 0, set()
    for m in _DEF.finditer(text):
        if m.group(1) not in by_name:
            continue
        try:
            body = emit(by_name[m.group(1)], m.group(2))
        except ValueError:
            continue
        end = text.index("\n}\n", m.end()) + 3
        out.append(text[pos:m.start()] + (at_o3(helpers) if not ids else "")
                   + at_o3(text[m.start():m.start(2)] + body))
        ids.add(re.search(r"casadi_f\d+", m.group(2)).group(0))
        pos = end
    return "".join(out) + text[pos:], ids


def with_direct_scatter(text: str, functions: Sequence[ca.Function]) -> str:
    """``text`` (CasADi generated C) with the body of every assembly function of
    ``functions`` (those named ``scatter_…``) replaced by :func:`scatter_body`, and a
    caller whose output is the assembly's result handing its own output to it (no copy).

    Examples
    --------
    >>> a = ca.MX.sym("a", 2)
    >>> g = ca.Function("scatter_t", [a], [ca.vertcat(a[1], a[0])])
    >>> cg = ca.CodeGenerator("t.c")
    >>> cg.add(ca.Function("f", [a], [g(2 * a)]))
    >>> "cmsgen: direct assembly" in with_direct_scatter(cg.dump(), [g])
    True
    """
    text, ids = replace_bodies(text, functions, SCATTER_PREFIX, scatter_body, _HELPERS)

    def direct(m: re.Match) -> str:            # the caller's output is the assembly's
        if m.group(3) not in ids:
            return m.group(0)
        return f"  res1[0]=res[{m.group(4)}];\n{m.group(2)}  return 0;\n}}\n"
    return _OUT.sub(direct, text)


_OUT = re.compile(r"  res1\[0\]=(w\d+);\n"
                  r"(  if \((casadi_f\d+)\(arg1, res1, iw, w, 0\)\) return 1;\n)"
                  r"  /\* #\d+: output\[(\d+)\]\[0\] = @\d+ \*/\n"
                  r"  casadi_copy\(\1, \d+, res\[\4\]\);\n"
                  r"  return 0;\n\}\n")
