"""The rank updates of a mass matrix as one nested function with a direct C body.

For the g bodies of one parent chain (p coordinates), with Jacobians J_i (6, p), symmetric
weights W_i (6, 6) (𝕄_rr,i, or an articulated inertia in the solve) and couplings
C_i (6, o_i) to their own coordinates:

    G = Σ_i J_iᵀ W_i J_i = J_gᵀ U_g,   J_g = [J_1; …; J_g],  U_g = [W_1 J_1; …; W_g J_g]
    B_i = J_iᵀ C_i                      G (p, p) symmetric, B_i (p, o_i), J_g, U_g (6g, p)

As a CasADi expression the stacking is a chain of transposes (a vertical concatenation of
dense blocks is transposed, concatenated and transposed back), the product computes all p²
entries and each J_iᵀ C_i transposes J_i again. The C body emitted here packs J_gᵀ once
into the work vector, U_g with W_i J_i as 6 × 6 products, computes the lower triangle of
G (mirrored) and every B_i from the packed J_gᵀ with the AVX2 product kernel of
:mod:`cmsgen.export.csimd`; plain loops without it (``-DCMSGEN_PORTABLE``). Equal to the
CasADi expression to round-off.
"""

from __future__ import annotations

import hashlib

import casadi as ca

__all__ = ["GRAM_PREFIX", "gram_body", "gram_function"]

GRAM_PREFIX = "gram_"
_FUNCTIONS: dict[tuple[int, tuple[int, ...]], ca.Function] = {}


def gram_function(p: int, own: tuple[int, ...]) -> ca.Function:
    """``gram_…(J_1 … J_g, W_1 … W_g, C_1 … C_g) = (G, B_1 … B_g)`` (equation above) for
    g = len(own) bodies with own[i] = o_i coupled coordinates (0: no coupling).

    Examples
    --------
    >>> import numpy as np
    >>> g, b = gram_function(2, (1,))(np.ones((6, 2)), np.eye(6), np.ones((6, 1)))
    >>> np.array(g).tolist(), np.array(b).ravel().tolist()
    ([[6.0, 6.0], [6.0, 6.0]], [6.0, 6.0])
    """
    key = (p, tuple(int(o) for o in own))
    if key not in _FUNCTIONS:
        g = len(own)
        js = [ca.MX.sym(f"j{i}", 6, p) for i in range(g)]
        ws = [ca.MX.sym(f"w{i}", 6, 6) for i in range(g)]
        cs = [ca.MX.sym(f"c{i}", 6, o) for i, o in enumerate(key[1])]
        jgt = ca.horzcat(*[j.T for j in js])
        ug = ca.vertcat(*[ca.mtimes(w, j) for w, j in zip(ws, js, strict=True)])
        tag = hashlib.sha1(repr(key).encode()).hexdigest()[:8]
        _FUNCTIONS[key] = ca.Function(
            f"{GRAM_PREFIX}{p}_{g}_{tag}", js + ws + cs,
            [ca.mtimes(jgt, ug)] + [ca.mtimes(j.T, c) for j, c in zip(js, cs, strict=True)])
    return _FUNCTIONS[key]


def _shape(f: ca.Function) -> tuple[int, list[int]]:
    """p and the o_i of a :func:`gram_function`, checked against its signature."""
    g = f.n_in() // 3
    p = f.size2_in(0) if g else 0
    own = [f.size2_in(2 * g + i) for i in range(g)]
    ok = (f.name().startswith(GRAM_PREFIX) and g > 0 and f.n_in() == 3 * g
          and f.n_out() == g + 1 and f.size_out(0) == (p, p) and f.sz_w() >= 12 * g * p
          and all(f.size_in(i) == (6, p) and f.size_in(g + i) == (6, 6)
                  and f.size_out(1 + i) == (p, o) for i, o in enumerate(own)))
    if not ok:
        raise ValueError(f"{f.name()} is not a Gram function (or its work vector is short)")
    return p, own


def gram_body(f: ca.Function, header: str) -> str:
    """C definition (``header`` + body) of a :func:`gram_function` (module docstring).

    Raises ``ValueError`` (keep CasADi's body) if ``f`` is not one.

    Examples
    --------
    >>> print(gram_body(gram_function(3, (0, 2)), "int g(void) {").splitlines()[1])
      /* cmsgen: Gram of 2 bodies over 3 coordinates, lower triangle, packed */
    """
    p, own = _shape(f)
    g, k = len(own), 6 * len(own)
    couple = "".join(f"""  if (res[{1 + i}]) {{
    const casadi_real* C = arg[{2 * g + i}] ? arg[{2 * g + i}] : zero;
    casadi_real* B = res[{1 + i}];
#ifdef CMSGEN_SIMD
    if (cmsgen_simd()) cmsgen_gemm_rows({p}, 6, {o}, jt + {6 * i * p}, C, B, {p}, 0, 0); else
#endif
    for (c = 0; c < {o}; ++c) for (a = 0; a < {p}; ++a) {{
      for (s = 0, b = 0; b < 6; ++b) s += jt[a + {p}*({6 * i} + b)]*C[b + 6*c];
      B[a + {p}*c] = s;
    }}
  }}
""" for i, o in enumerate(own) if o)
    return f"""{header}
  /* cmsgen: Gram of {g} bodies over {p} coordinates, lower triangle, packed */
  static const casadi_real zero[36] = {{0}};
  casadi_real *jt = w, *ug = w + {k * p}, *z = res[0], s;
  casadi_int i, c, a, b;
  (void)iw; (void)mem; (void)s;
  for (i = 0; i < {g}; ++i) {{
    const casadi_real *J = arg[i], *W = arg[{g} + i] ? arg[{g} + i] : zero;
    if (!J) {{
      for (a = 0; a < 6; ++a) for (c = 0; c < {p}; ++c) {{
        jt[c + {p}*(6*i + a)] = 0; ug[6*i + a + {k}*c] = 0;
      }}
      continue;
    }}
    for (a = 0; a < 6; ++a) for (c = 0; c < {p}; ++c) jt[c + {p}*(6*i + a)] = J[a + 6*c];
#ifdef CMSGEN_SIMD
    if (cmsgen_simd()) {{
      cmsgen_gemm_rows(6, 6, {p}, W, J, ug + 6*i, {k}, 0, 0);
      continue;
    }}
#endif
    for (c = 0; c < {p}; ++c) for (a = 0; a < 6; ++a) {{
      for (s = 0, b = 0; b < 6; ++b) s += W[a + 6*b]*J[b + 6*c];
      ug[6*i + a + {k}*c] = s;
    }}
  }}
{couple}  if (!z) return 0;
#ifdef CMSGEN_SIMD
  if (cmsgen_simd()) {{
    cmsgen_gemm_rows({p}, {k}, {p}, jt, ug, z, {p}, 1, 0);
    for (c = 0; c < {p}; ++c) for (a = c + 1; a < {p}; ++a) z[c + {p}*a] = z[a + {p}*c];
    return 0;
  }}
#endif
  for (c = 0; c < {p}; ++c) for (a = c; a < {p}; ++a) {{
    for (s = 0, b = 0; b < {k}; ++b) s += jt[a + {p}*b]*ug[b + {k}*c];
    z[a + {p}*c] = s; z[c + {p}*a] = s;
  }}
  return 0;
}}
"""

