"""Direct C bodies for functions quadratic in their one input (the body mass functions).

A body mass function (:func:`cmsgen.export.bodyterms.body_mass_function`) is, output by
output, an exact quadratic in the modal coordinates η (m,):

    y_k(η) = c_k + A_k η + Q_k π(η),   π(η) = [η_j η_l]_{j ≤ l}  (m(m+1)/2,)

CasADi generates it as some ten small products, reshapes and index copies of constant
arrays, each with its own call and zeroing. The body emitted here evaluates the products
π once and, per output, two matrix-vector products over the rows that have linear or
quadratic terms (A_k, Q_k restricted to them, constant arrays) with the AVX2 kernel of
:mod:`cmsgen.export.csimd` (plain loops with ``-DCMSGEN_PORTABLE``), added to the constant
part. c, A and Q are read off the function (its value, Jacobian and Hessian at η = 0) and
checked against it at random points, so that no side table is needed and a function that
is not quadratic keeps CasADi's body.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

__all__ = ["QUADRATIC_PREFIX", "quadratic_body", "quadratic_terms"]

QUADRATIC_PREFIX = "mass_"


def quadratic_terms(f: ca.Function) -> list[tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """(c_k, A_k, Q_k) of every output of ``f`` (equation above): c_k (n_k,),
    A_k (n_k, m), Q_k (n_k, m(m+1)/2) over the pairs j ≤ l in row-major order of j.

    Raises ``ValueError`` unless ``f`` has one dense input and reproduces c + Aη + Qπ(η) at
    random points to 1e-12 (relative to its magnitude).

    Examples
    --------
    >>> e = ca.MX.sym("e", 2)
    >>> f = ca.Function("mass_t", [e], [ca.vertcat(1 + 2 * e[1], e[0] * e[1])])
    >>> [x.tolist() for x in quadratic_terms(f)[0]]
    [[1.0, 0.0], [[0.0, 2.0], [0.0, 0.0]], [[0.0, 0.0, 0.0], [0.0, 1.0, 0.0]]]
    """
    if f.n_in() != 1 or not f.sparsity_in(0).is_dense() or f.size2_in(0) != 1:
        raise ValueError(f"{f.name()}: not a function of one dense vector")
    m = f.size1_in(0)
    x = ca.MX.sym("x", m)
    j, l = np.triu_indices(m)
    terms = []
    rng = np.random.default_rng(0)
    probes = [rng.normal(size=m) for _ in range(3)]
    for k in range(f.n_out()):
        if not f.sparsity_out(k).is_dense():
            raise ValueError(f"{f.name()}: output {k} is not dense")
        y = ca.vec(f(x) if f.n_out() == 1 else f(x)[k])
        jac = ca.jacobian(y, x)
        hes = ca.jacobian(ca.vec(jac), x)                   # (n m, m): ∂²y_r/∂x_a∂x_b
        ev = ca.Function("t", [x], [y, jac, hes])
        c, a, h = (np.array(v, dtype=float) for v in ev(np.zeros(m)))
        c = c.ravel()
        h = h.reshape(m, c.size, m).transpose(1, 0, 2) if m else np.zeros((c.size, 0, 0))
        q = h[:, j, l] * np.where(j == l, 0.5, 1.0)
        for e in probes:
            got = np.array(ev(e)[0], dtype=float).ravel()
            want = c + a @ e + q @ (e[j] * e[l])
            if np.abs(got - want).max(initial=0.0) > 1e-12 * max(1.0, np.abs(want).max(
                    initial=0.0)):
                raise ValueError(f"{f.name()}: output {k} is not quadratic in its input")
        terms.append((c, a, q))
    return terms


def _array(name: str, a: np.ndarray) -> str:
    vals = ", ".join(repr(float(v)) for v in np.asarray(a, dtype=float).ravel(order="F"))
    return f"  static const casadi_real {name}[] = {{{vals or '0'}}};\n"


def _index(name: str, a: np.ndarray) -> str:
    vals = ", ".join(str(int(v)) for v in a)
    return f"  static const int {name}[] = {{{vals or '0'}}};\n"


def quadratic_body(f: ca.Function, header: str) -> str:
    """C definition (``header`` + body) of a quadratic function ``f`` (module docstring).

    Examples
    --------
    >>> e = ca.MX.sym("e", 2)
    >>> f = ca.Function("mass_t", [e], [ca.vertcat(1 + 2 * e[1], e[0] * e[1])])
    >>> print(quadratic_body(f, "int g(void) {").splitlines()[1])
      /* cmsgen: quadratic in 2 inputs, 3 products; linear rows 1, quadratic rows 1 */
    """
    terms = quadratic_terms(f)
    m = f.size1_in(0)
    n_pairs = m * (m + 1) // 2
    need = n_pairs + max([t[0].size for t in terms] + [0]) + 3      # + padding rows
    if f.sz_w() >= need:
        scratch = f"  casadi_real *p = w, *t = w + {n_pairs};\n"
    elif need <= 4096:                              # small: on the stack
        scratch = f"  casadi_real p[{max(n_pairs, 1)}], t[{max(need - n_pairs, 1)}];\n"
    else:
        raise ValueError(f"{f.name()}: work vector shorter than {need}")
    consts, code, n_lin, n_quad = [], [], 0, 0
    for k, (c, a, q) in enumerate(terms):
        lin = np.flatnonzero(np.any(a != 0, axis=1))
        quad = np.flatnonzero(np.any(q != 0, axis=1))
        n_lin, n_quad = n_lin + lin.size, n_quad + quad.size
        consts += [_array(f"c{k}", c)]
        code.append(f"  if (res[{k}]) {{\n    casadi_real* y = res[{k}];\n"
                    f"    for (i = 0; i < {c.size}; ++i) y[i] = c{k}[i];\n")
        for tag, rows, mat, vec, width in (("a", lin, a, "e", m), ("q", quad, q, "p", n_pairs)):
            if not rows.size:
                continue
            # equal rows (the two triangles of 𝕄_rr) once; padded to 4 rows for the kernel
            uniq, inv = np.unique(mat[rows], axis=0, return_inverse=True)
            n_u = -(-uniq.shape[0] // 4) * 4
            uniq = np.vstack([uniq, np.zeros((n_u - uniq.shape[0], width))])
            consts += [_array(f"{tag}{k}", uniq), _index(f"r{tag}{k}", rows),
                       _index(f"u{tag}{k}", inv.ravel())]
            code.append(f"    cmsgen_mv({n_u}, {width}, {tag}{k}, {vec}, t);\n"
                        f"    for (i = 0; i < {rows.size}; ++i) "
                        f"y[r{tag}{k}[i]] += t[u{tag}{k}[i]];\n")
        code.append("  }\n")
    pairs = (f"  for (i = 0, j = 0; j < {m}; ++j) for (l = j; l < {m}; ++l) p[i++] = e[j]*e[l];\n"
             if n_quad else "")                 # π in the order of np.triu_indices
    return (f"{header}\n"
            f"  /* cmsgen: quadratic in {m} inputs, {n_pairs} products; linear rows "
            f"{n_lin}, quadratic rows {n_quad} */\n"
            + "".join(consts)
            + f"  static const casadi_real zero[{max(m, 1)}] = {{0}};\n"
            f"  const casadi_real* e = arg[0] ? arg[0] : zero;\n"
            + scratch + "  casadi_int i, j, l;\n"
            "  (void)iw; (void)w; (void)mem; (void)e; (void)p; (void)t; (void)zero; (void)j; "
            "(void)l;\n"
            + pairs + "".join(code) + "  return 0;\n}\n")


HELPERS = """
/* cmsgen: t (n,) = a (n, k) x (k,), a column-major */
static void cmsgen_mv(casadi_int n, casadi_int k, const casadi_real* a, const casadi_real* x,
                      casadi_real* t) {
  casadi_int i, c;
#ifdef CMSGEN_SIMD
  if (cmsgen_simd()) { cmsgen_gemv(n, k, a, n, x, t, 0); return; }
#endif
  for (i = 0; i < n; ++i) t[i] = 0;
  for (c = 0; c < k; ++c) for (i = 0; i < n; ++i) t[i] += a[i + n*c]*x[c];
}

"""
