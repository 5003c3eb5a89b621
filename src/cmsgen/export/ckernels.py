"""Faster drop-in bodies for CasADi's dense product and LDLᵀ kernels in generated C sources.

CasADi's ``casadi_mtimes_dense(x, nrow_x, ncol_x, y, ncol_y, z, tr)`` accumulates

    z (nrow_x, ncol_y) += x (nrow_x, ncol_x) · y (ncol_x, ncol_y)      (tr = 0)
    z (ncol_x, ncol_y) += xᵀ · y,  x (nrow_x, ncol_x), y (nrow_x, ncol_y)   (tr = 1)

(column-major) with the reduction index k innermost, so for ``tr = 0`` the inner loop strides
through x by ``nrow_x`` and stores z on every step. The body written here is the same
arithmetic in the same order for every entry of z (``z_ji += x_jk y_ki`` for k = 0, 1, …),
hence bit-identical results, with the loops interchanged for ``tr = 0`` (an axpy on
contiguous columns, two lanes at a time with GCC/Clang vector types, plain C otherwise) and a
register accumulator for ``tr = 1``. The axpy loop of ``casadi_mtimes_dense_sparse``
(``z (nrow_x, ncol_y) += x · y``, y sparse) gets the same vector axpy. This portable body
is what ``-DCMSGEN_PORTABLE`` compiles; by default, on a processor with AVX2 and FMA, the
products go to the register-blocked kernels of :mod:`cmsgen.export.csimd` (chosen at run
time; equal to round-off), and so do the dense columns of ``casadi_ldl``. :func:`tune_source`
swaps them into a generated file; a source in which CasADi's kernels are not found verbatim
is returned unchanged.
"""

from __future__ import annotations

import re

from cmsgen.export.coptimize import at_o3
from cmsgen.export.csimd import SIMD_DISPATCH, SIMD_KERNELS, SUBDOT

__all__ = ["MTIMES_DENSE", "tune_source"]

_HEAD = ("void casadi_mtimes_dense(const casadi_real* x, casadi_int nrow_x, casadi_int ncol_x,\n"
         "    const casadi_real* y, casadi_int ncol_y, casadi_real* z, casadi_int tr) {\n")

_CASADI_BODY = """  casadi_int i, j, k;
  if (tr) {
    for (i=0; i<ncol_y; ++i) {
      for (j=0; j<ncol_x; ++j) {
        for (k=0; k<nrow_x; ++k) {
          z[j + i*ncol_x] += x[k + j*nrow_x] * y[k + i*nrow_x];
        }
      }
    }
  } else {
    for (i=0; i<ncol_y; ++i) {
      for (j=0; j<nrow_x; ++j) {
        for (k=0; k<ncol_x; ++k) {
          z[j + i*nrow_x] += x[j + k*nrow_x] * y[k + i*ncol_x];
        }
      }
    }
  }
}
"""

_AXPY = """#ifndef CMSGEN_AXPY
#define CMSGEN_AXPY cmsgen_axpy
#if defined(__GNUC__)
typedef double cmsgen_v2 __attribute__((vector_size(16)));
#endif
/* z[j] += x[j]*t, j < n (two lanes at a time where the compiler has vector types) */
static inline void cmsgen_axpy(casadi_int n, casadi_real t, const casadi_real* x,
                               casadi_real* z) {
  casadi_int j = 0;
#if defined(__GNUC__)
  cmsgen_v2 tv = {t, t}, a, b, c, d;
  for (; j+4<=n; j+=4) {
    __builtin_memcpy(&a, x+j, 16); __builtin_memcpy(&b, x+j+2, 16);
    __builtin_memcpy(&c, z+j, 16); __builtin_memcpy(&d, z+j+2, 16);
    c += a*tv; d += b*tv;
    __builtin_memcpy(z+j, &c, 16); __builtin_memcpy(z+j+2, &d, 16);
  }
#endif
  for (; j<n; ++j) z[j] += x[j]*t;
}
#endif
"""

_DS_HEAD = ("void casadi_mtimes_dense_sparse(const casadi_real* x, casadi_int nrow_x,\n"
            "    const casadi_real* y, const casadi_int* sp_y, casadi_real* z) {\n")
_DS_LOOP = "      for (i = 0; i < nrow_x; ++i) zj[i] += x_col[i] * yk;\n"
_DS_NEW = "      CMSGEN_AXPY(nrow_x, yk, x_col, zj); (void)i;\n"

MTIMES_DENSE = """  /* cmsgen: CasADi order of the sums per entry; loops swapped for tr = 0 */
  casadi_int i, j, k;
""" + SIMD_DISPATCH + """  if (tr) {
    for (i=0; i<ncol_y; ++i) {
      const casadi_real* yi = y + i*nrow_x;
      for (j=0; j<ncol_x; ++j) {
        const casadi_real* xj = x + j*nrow_x;
        casadi_real s = z[j + i*ncol_x];
        for (k=0; k<nrow_x; ++k) s += xj[k] * yi[k];
        z[j + i*ncol_x] = s;
      }
    }
  } else {
    for (i=0; i<ncol_y; ++i) {
      casadi_real* zi = z + i*nrow_x;
      for (k=0; k<ncol_x; ++k) {
        CMSGEN_AXPY(nrow_x, y[k + i*ncol_x], x + k*nrow_x, zi);
      }
    }
  }
}
"""


_LDL_HEAD = "void casadi_ldl(const casadi_int* sp_a, const casadi_real* a,\n"
_LDL_LOOP = ("      for (k2=lt_colind[r]; k2<lt_colind[r+1]; ++k2) {\n"
             "        lt[k] -= lt[k2] * w[lt_row[k2]];\n"
             "      }\n")
_LDL_NEW = ("      if (lt_colind[r+1] - lt_colind[r] == r) {   /* cmsgen: dense column */\n"
            "        cmsgen_subdot(r, lt + lt_colind[r], w, lt + k);\n"
            "      } else {\n" + _LDL_LOOP.replace("\n      ", "\n        ").replace(
                "      for", "        for", 1) + "      }\n")


def tune_source(text: str) -> str:
    """``text`` with CasADi's dense product and LDLᵀ kernels replaced by faster ones.

    ``casadi_mtimes_dense`` gets :data:`MTIMES_DENSE`; in ``casadi_ldl`` the update of an
    entry of Lᵀ by a dense column (rows 0 … r−1, the dense blocks of a mass matrix) becomes
    one dot product. With ``-DCMSGEN_PORTABLE`` both perform the same operations in the same
    order as CasADi's (bit-identical results); otherwise the AVX2/FMA paths of
    :mod:`cmsgen.export.csimd` agree with them to round-off.

    Examples
    --------
    >>> src = "/* x */\\n" + _HEAD + _CASADI_BODY
    >>> "swapped" in tune_source(src), tune_source("int f;") == "int f;"
    (True, True)
    """
    has_mtimes = _HEAD + _CASADI_BODY in text
    at_ldl = text.find(_LDL_HEAD)
    has_ldl = at_ldl >= 0 and _LDL_LOOP in text[at_ldl:]
    if not (has_mtimes or has_ldl):
        return text
    first = min(i for i in (text.find(_HEAD + _CASADI_BODY) if has_mtimes else -1,
                            at_ldl if has_ldl else -1) if i >= 0)
    text = text[:first] + at_o3(_AXPY + SIMD_KERNELS + SUBDOT) + text[first:]
    if has_mtimes:
        text = text.replace(_HEAD + _CASADI_BODY, at_o3(_HEAD + MTIMES_DENSE), 1)
    if has_ldl:
        at = text.find(_LDL_HEAD)
        text = text[:at] + text[at:].replace(_LDL_LOOP, _LDL_NEW, 1)
    at = text.find(_DS_HEAD)
    if at >= 0:
        end = text.find("\n}\n", at)
        end, body = end + 3, text[at:end + 3] if end >= 0 else ""
        if _DS_LOOP in body:
            text = text[:at] + at_o3(body.replace(_DS_LOOP, _DS_NEW)) + text[end:]
    return _set_products(text) if has_mtimes else text


_SET = """
/* cmsgen: z = x y (a product into a zeroed block: the store mode of the kernels, no
   zeroing first; portable: CasADi's zeroing and product) */
static void cmsgen_mtimes_set(const casadi_real* x, casadi_int nrow_x, casadi_int ncol_x,
    const casadi_real* y, casadi_int ncol_y, casadi_real* z) {
#ifdef CMSGEN_SIMD
  if (cmsgen_simd() && nrow_x*ncol_x*ncol_y >= 64 && nrow_x > 1 && ncol_x > 1) {
    if (ncol_y == 1) cmsgen_gemv(nrow_x, ncol_x, x, nrow_x, y, z, 0);
    else cmsgen_gemm_rows(nrow_x, ncol_x, ncol_y, x, y, z, nrow_x, 0, 0);
    return;
  }
#endif
  casadi_clear(z, nrow_x*ncol_y);
  casadi_mtimes_dense(x, nrow_x, ncol_x, y, ncol_y, z, 0);
}

"""
_CLEAR = re.compile(r"  casadi_clear\((w\d+), (\d+)\);\n")
_MAC = re.compile(r"  casadi_mtimes_dense\(([^,]+), (\d+), (\d+), ([^,]+), (\d+), (w\d+), 0\);\n")


def _set_products(text: str) -> str:
    """``casadi_clear(z, n)`` followed, at the next mention of z, by the product
    ``casadi_mtimes_dense(x, r, c, y, m, z, 0)`` with r m = n becomes one
    ``cmsgen_mtimes_set`` (store mode: z is written, not zeroed and accumulated)."""
    out, pos, done = [], 0, False
    for m in _CLEAR.finditer(text):
        if m.start() < pos:
            continue
        z, n = m.group(1), int(m.group(2))
        nxt = re.compile(rf"\b{z}\b").search(text, m.end())
        if nxt is None:
            continue
        line0 = text.rfind("\n", 0, nxt.start()) + 1
        mac = _MAC.match(text, line0)
        if (mac is None or mac.group(6) != z or int(mac.group(2)) * int(mac.group(5)) != n
                or "\n}\n" in text[m.end():line0]):          # the same function only
            continue
        out.append(text[pos:m.start()] + text[m.end():line0]
                   + f"  cmsgen_mtimes_set({mac.group(1)}, {mac.group(2)}, {mac.group(3)}, "
                   f"{mac.group(4)}, {mac.group(5)}, {z});\n")
        pos, done = mac.end(), True
    if not done:
        return text
    text = "".join(out) + text[pos:]
    first = text.find("\nstatic int casadi_f")          # before it and its comment line
    if first < 0:
        return text
    prev = text.rfind("\n", 0, first) + 1
    at = prev if text.startswith("/*", prev) else first + 1
    return text[:at] + at_o3(_SET.lstrip("\n")) + text[at:]
