"""The rank updates of a mass matrix as one nested function with a direct C body.

For the g bodies of one parent chain (p coordinates), with Jacobians J_i (6, p) and
symmetric weights W_i (6, 6) (𝕄_rr,i, or an articulated inertia in the solve):

    G = Σ_i J_iᵀ W_i J_i = J_gᵀ U_g,   J_g = [J_1; …; J_g],  U_g = [W_1 J_1; …; W_g J_g]
    (6g, p) each, G (p, p) symmetric

As a CasADi expression the stacking is a chain of transposes (a vertical concatenation of
dense blocks is transposed, concatenated and transposed back) and the product computes all
p² entries. The C body emitted here packs J_g and U_g column by column into the work
vector (J_g transposed), with W_i J_i as 6 × 6 products, and computes the lower triangle
(mirrored) with the AVX2 product kernel of :mod:`cmsgen.export.csimd`; plain loops
without it (``-DCMSGEN_PORTABLE``). Equal to the CasADi expression to
round-off.
"""

from __future__ import annotations

import casadi as ca

__all__ = ["GRAM_PREFIX", "gram_body", "gram_function"]

GRAM_PREFIX = "gram_"
_FUNCTIONS: dict[tuple[int, int], ca.Function] = {}


def gram_function(p: int, g: int) -> ca.Function:
    """``gram_<p>_<g>(J_1 … J_g, W_1 … W_g) = Σ_i J_iᵀ W_i J_i`` (equation above).

    Examples
    --------
    >>> import numpy as np
    >>> f = gram_function(2, 1)
    >>> np.array(f(np.ones((6, 2)), np.eye(6))).tolist()
    [[6.0, 6.0], [6.0, 6.0]]
    """
    if (p, g) not in _FUNCTIONS:
        js = [ca.MX.sym(f"j{i}", 6, p) for i in range(g)]
        ws = [ca.MX.sym(f"w{i}", 6, 6) for i in range(g)]
        jgt = ca.horzcat(*[j.T for j in js])
        ug = ca.vertcat(*[ca.mtimes(w, j) for w, j in zip(ws, js, strict=True)])
        _FUNCTIONS[p, g] = ca.Function(f"{GRAM_PREFIX}{p}_{g}", js + ws,
                                       [ca.mtimes(jgt, ug)])
    return _FUNCTIONS[p, g]


def gram_body(f: ca.Function, header: str) -> str:
    """C definition (``header`` + body) of a :func:`gram_function` (module docstring).

    Raises ``ValueError`` (keep CasADi's body) if ``f`` is not one, or if its work vector
    cannot hold J_g and U_g.

    Examples
    --------
    >>> print(gram_body(gram_function(3, 2), "int g(void) {").splitlines()[1])
      /* cmsgen: Gram of 2 bodies over 3 coordinates, lower triangle, packed */
    """
    name = f.name()
    try:
        p, g = (int(v) for v in name.removeprefix(GRAM_PREFIX).split("_"))
    except ValueError as err:
        raise ValueError(f"{name} is not a Gram function") from err
    if f.n_in() != 2 * g or f.size_out(0) != (p, p) or f.sz_w() < 12 * g * p:
        raise ValueError(f"{name}: unexpected signature or work size")
    k = 6 * g
    return f"""{header}
  /* cmsgen: Gram of {g} bodies over {p} coordinates, lower triangle, packed */
  static const casadi_real zero[36] = {{0}};
  casadi_real *jt = w, *ug = w + {k * p}, *z = res[0], s;
  casadi_int i, c, a, b;
  (void)iw; (void)mem;
  if (!z) return 0;
  for (i = 0; i < {k * p}; ++i) ug[i] = 0;
  for (i = 0; i < {g}; ++i) {{
    const casadi_real *J = arg[i], *W = arg[{g} + i] ? arg[{g} + i] : zero;
    if (!J) {{
      for (a = 0; a < 6; ++a) for (c = 0; c < {p}; ++c) jt[c + {p}*(6*i + a)] = 0;
      continue;
    }}
    for (a = 0; a < 6; ++a) for (c = 0; c < {p}; ++c) jt[c + {p}*(6*i + a)] = J[a + 6*c];
#ifdef CMSGEN_SIMD
    if (cmsgen_simd()) {{
      cmsgen_gemm_rows(6, 6, {p}, W, J, ug + 6*i, {k}, 0);
      continue;
    }}
#endif
    for (c = 0; c < {p}; ++c) for (b = 0; b < 6; ++b) for (a = 0; a < 6; ++a)
      ug[6*i + a + {k}*c] += W[a + 6*b]*J[b + 6*c];
  }}
  for (i = 0; i < {p * p}; ++i) z[i] = 0;
#ifdef CMSGEN_SIMD
  if (cmsgen_simd()) {{
    cmsgen_gemm_rows({p}, {k}, {p}, jt, ug, z, {p}, 1);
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
