"""AVX2/FMA dense product kernels, chosen at run time, for the generated C sources.

The generated code is compiled for the baseline instruction set (``-O2``, SSE2 on x86-64);
these kernels are compiled for AVX2 + FMA through GCC/Clang ``target`` attributes and used
only when the processor reports both (``__builtin_cpu_supports``), as optimised BLAS
libraries do. They compute, column-major,

    z (n, m) += x (n, k) · y (k, m)                       (tr = 0, register blocks 8 × 4)
    z (k', m) += xᵀ y,  x (k, k'), y (k, m)               (tr = 1, blocks of dot products)

and recognise the Gram product ``x = yᵀ`` (checked entry by entry, exactly), which is
symmetric: ``z_ij += Σ_l y_li y_lj`` is formed for ``i ≥ j`` only and added to both
triangles, half the multiply-adds. The sums run over four lanes and use fused
multiply-adds, so results agree with the portable kernel to round-off (≈ 1e-16 relative),
not bit for bit; ``-DCMSGEN_PORTABLE`` in the compiler flags disables this path.
"""

from __future__ import annotations

__all__ = ["SIMD_DISPATCH", "SIMD_KERNELS", "SUBDOT"]

SIMD_KERNELS = r"""
#if defined(__GNUC__) && defined(__x86_64__) && !defined(CMSGEN_PORTABLE)
#define CMSGEN_SIMD 1
typedef double cmsgen_v4 __attribute__((vector_size(32)));
#define CMSGEN_AVX __attribute__((target("avx2,fma")))
static int cmsgen_simd_state = -1;
static int cmsgen_simd(void) {
  if (cmsgen_simd_state < 0) {
    __builtin_cpu_init();
    cmsgen_simd_state = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  }
  return cmsgen_simd_state;
}
CMSGEN_AVX static inline cmsgen_v4 cmsgen_ld4(const double* p) {
  cmsgen_v4 t; __builtin_memcpy(&t, p, 32); return t;
}
CMSGEN_AVX static inline void cmsgen_st4(double* p, cmsgen_v4 t) { __builtin_memcpy(p, &t, 32); }
CMSGEN_AVX static inline double cmsgen_hsum(cmsgen_v4 a) { return (a[0] + a[1]) + (a[2] + a[3]); }

/* z[j + i*ldz] += dot(a + j*lda, b + i*ldb) over kk entries, j < nj, i < ni;
   sym: a == b, only j >= i, added to both z[j,i] and z[i,j] */
CMSGEN_AVX static void cmsgen_dots(casadi_int kk, const double* a, casadi_int lda,
    casadi_int nj, const double* b, casadi_int ldb, casadi_int ni, double* z,
    casadi_int ldz, int sym) {
  casadi_int i, j, l, k4 = kk - kk % 4;
  for (i = 0; i < ni; i += 2) {
    casadi_int w = (i + 1 < ni) ? 2 : 1;
    const double* b0 = b + i*ldb;
    const double* b1 = b + (i + w - 1)*ldb;
    j = sym ? i : 0;
    for (; j < nj; j += 4) {
      casadi_int h = (j + 4 <= nj) ? 4 : nj - j, r, c;
      const double* ar[4];
      cmsgen_v4 s[2][4] = {{{0}}};
      double t[2][4];
      for (r = 0; r < 4; ++r) ar[r] = a + (j + (r < h ? r : 0))*lda;
      for (l = 0; l < k4; l += 4) {
        cmsgen_v4 u0 = cmsgen_ld4(b0 + l), u1 = cmsgen_ld4(b1 + l);
#pragma GCC unroll 4
        for (r = 0; r < 4; ++r) {
          cmsgen_v4 v = cmsgen_ld4(ar[r] + l);
          s[0][r] += v*u0; s[1][r] += v*u1;
        }
      }
      for (c = 0; c < 2; ++c) for (r = 0; r < 4; ++r) t[c][r] = cmsgen_hsum(s[c][r]);
      for (; l < kk; ++l) for (r = 0; r < 4; ++r) {
        t[0][r] += ar[r][l]*b0[l]; t[1][r] += ar[r][l]*b1[l];
      }
      for (c = 0; c < w; ++c) for (r = 0; r < h; ++r) {
        casadi_int jj = j + r, ii = i + c;
        if (sym && jj < ii) continue;
        z[jj + ii*ldz] += t[c][r];
        if (sym && jj != ii) z[ii + jj*ldz] += t[c][r];
      }
    }
  }
}

/* add the register block t (rows r.., columns i..) to z (ldz); sym: only entries on or
   below the diagonal, each also added at its mirror */
CMSGEN_AVX static inline void cmsgen_put(double* z, casadi_int ldz, casadi_int r,
    casadi_int h, casadi_int i, casadi_int w, const double* t, int sym) {
  casadi_int c, q;
  for (c = 0; c < w; ++c) for (q = 0; q < h; ++q) {
    casadi_int rr = r + q, cc = i + c;
    if (sym && rr < cc) continue;
    z[rr + cc*ldz] += t[q + 8*c];
    if (sym && rr != cc) z[cc + rr*ldz] += t[q + 8*c];
  }
}

/* z (n,) += x (n, k) y (k,): one column, rows 8, 4, 2 and 1 at a time, the sum over l
   split in two (even / odd l) to hide the latency of the fused multiply-adds */
CMSGEN_AVX static void cmsgen_gemv(casadi_int n, casadi_int k, const double* x,
    const double* y, double* z) {
  typedef double cmsgen_v2 __attribute__((vector_size(16)));
  casadi_int r = 0, l, k2 = k - k % 2;
  for (; r + 8 <= n; r += 8) {
    cmsgen_v4 s0 = {0}, s1 = {0}, t0 = {0}, t1 = {0};
    for (l = 0; l < k2; l += 2) {
      double a = y[l], b = y[l + 1];
      s0 += cmsgen_ld4(x + r + l*n)*a; s1 += cmsgen_ld4(x + r + 4 + l*n)*a;
      t0 += cmsgen_ld4(x + r + (l + 1)*n)*b; t1 += cmsgen_ld4(x + r + 4 + (l + 1)*n)*b;
    }
    if (l < k) { s0 += cmsgen_ld4(x + r + l*n)*y[l]; s1 += cmsgen_ld4(x + r + 4 + l*n)*y[l]; }
    cmsgen_st4(z + r, cmsgen_ld4(z + r) + (s0 + t0));
    cmsgen_st4(z + r + 4, cmsgen_ld4(z + r + 4) + (s1 + t1));
  }
  if (r + 4 <= n) {
    cmsgen_v4 s0 = {0}, t0 = {0};
    for (l = 0; l < k2; l += 2) {
      s0 += cmsgen_ld4(x + r + l*n)*y[l]; t0 += cmsgen_ld4(x + r + (l + 1)*n)*y[l + 1];
    }
    if (l < k) s0 += cmsgen_ld4(x + r + l*n)*y[l];
    cmsgen_st4(z + r, cmsgen_ld4(z + r) + (s0 + t0));
    r += 4;
  }
  if (r + 2 <= n) {
    cmsgen_v2 s0 = {0}, t0 = {0}, a, b;
    for (l = 0; l < k2; l += 2) {
      __builtin_memcpy(&a, x + r + l*n, 16); __builtin_memcpy(&b, x + r + (l + 1)*n, 16);
      s0 += a*y[l]; t0 += b*y[l + 1];
    }
    if (l < k) { __builtin_memcpy(&a, x + r + l*n, 16); s0 += a*y[l]; }
    __builtin_memcpy(&a, z + r, 16); a += s0 + t0; __builtin_memcpy(z + r, &a, 16);
    r += 2;
  }
  if (r < n) {
    double a = 0, b = 0;
    for (l = 0; l < k2; l += 2) { a += x[r + l*n]*y[l]; b += x[r + (l + 1)*n]*y[l + 1]; }
    if (l < k) a += x[r + l*n]*y[l];
    z[r] += a + b;
  }
}

/* z (1, m) += x (1, k) y (k, m): z_i += dot(x, y_i), columns of y contiguous */
CMSGEN_AVX static void cmsgen_vecmat(casadi_int k, casadi_int m, const double* x,
    const double* y, double* z) {
  casadi_int i, l, k8 = k - k % 8;
  for (i = 0; i < m; ++i) {
    const double* yi = y + i*k;
    cmsgen_v4 s = {0}, t = {0};
    double a;
    for (l = 0; l < k8; l += 8) {
      s += cmsgen_ld4(x + l)*cmsgen_ld4(yi + l); t += cmsgen_ld4(x + l + 4)*cmsgen_ld4(yi + l + 4);
    }
    a = cmsgen_hsum(s + t);
    for (; l < k; ++l) a += x[l]*yi[l];
    z[i] += a;
  }
}

/* z (n, m) += x (n,) y (1, m): outer product, a column at a time */
CMSGEN_AVX static void cmsgen_outer(casadi_int n, casadi_int m, const double* x,
    const double* y, double* z) {
  casadi_int i, r;
  for (i = 0; i < m; ++i) {
    double t = y[i];
    double* zc = z + i*n;
    for (r = 0; r + 4 <= n; r += 4) cmsgen_st4(zc + r, cmsgen_ld4(zc + r) + cmsgen_ld4(x + r)*t);
    for (; r < n; ++r) zc[r] += x[r]*t;
  }
}

/* z (n, m) += x (n, k) y (k, m), column-major: blocks of 8 rows x 4 columns in registers;
   sym (x = yᵀ, n = m): the blocks on and below the diagonal only, mirrored */
CMSGEN_AVX static void cmsgen_gemm(casadi_int n, casadi_int k, casadi_int m, const double* x,
    const double* y, double* z, int sym) {
  casadi_int i, r, l, c;
  typedef double cmsgen_v2 __attribute__((vector_size(16)));
  for (i = 0; i < m; i += 4) {
    casadi_int w = (i + 4 <= m) ? 4 : m - i;
    const double* yc[4];
    if (w < 4 && !sym) {                  /* the last columns, one at a time */
      for (c = 0; c < w; ++c) cmsgen_gemv(n, k, x, y + (i + c)*k, z + (i + c)*n);
      break;
    }
    for (c = 0; c < 4; ++c) yc[c] = y + (i + (c < w ? c : 0))*k;
    r = sym ? i - i % 8 : 0;
    for (; r + 8 <= n; r += 8) {
      cmsgen_v4 s0[4] = {{0}}, s1[4] = {{0}};
      for (l = 0; l < k; ++l) {
        cmsgen_v4 v0 = cmsgen_ld4(x + r + l*n), v1 = cmsgen_ld4(x + r + 4 + l*n);
#pragma GCC unroll 4
        for (c = 0; c < 4; ++c) { double t = yc[c][l]; s0[c] += v0*t; s1[c] += v1*t; }
      }
      if (!sym || r >= i + 4) {
        for (c = 0; c < w; ++c) {
          double* zc = z + r + (i + c)*n;
          cmsgen_st4(zc, cmsgen_ld4(zc) + s0[c]); cmsgen_st4(zc + 4, cmsgen_ld4(zc + 4) + s1[c]);
        }
        if (sym) {
          double t[32];
          for (c = 0; c < 4; ++c) { cmsgen_st4(t + 8*c, s0[c]); cmsgen_st4(t + 8*c + 4, s1[c]); }
          for (c = 0; c < w; ++c) for (l = 0; l < 8; ++l) z[i + c + (r + l)*n] += t[l + 8*c];
        }
      } else {
        double t[32];
        for (c = 0; c < 4; ++c) { cmsgen_st4(t + 8*c, s0[c]); cmsgen_st4(t + 8*c + 4, s1[c]); }
        cmsgen_put(z, n, r, 8, i, w, t, sym);
      }
    }
    for (; r < n; ) {
      casadi_int h = n - r >= 4 ? 4 : (n - r >= 2 ? 2 : 1);
      int direct = !sym || r >= i + 4;
      double t[32];
      if (h == 4) {
        cmsgen_v4 s0[4] = {{0}};
        for (l = 0; l < k; ++l) {
          cmsgen_v4 v0 = cmsgen_ld4(x + r + l*n);
#pragma GCC unroll 4
          for (c = 0; c < 4; ++c) s0[c] += v0*yc[c][l];
        }
        if (direct) {
          for (c = 0; c < w; ++c) {
            double* zc = z + r + (i + c)*n;
            cmsgen_st4(zc, cmsgen_ld4(zc) + s0[c]);
          }
        }
        if (!direct || sym) for (c = 0; c < 4; ++c) cmsgen_st4(t + 8*c, s0[c]);
      } else if (h == 2) {
        cmsgen_v2 s0[4] = {{0}};
        for (l = 0; l < k; ++l) {
          cmsgen_v2 v0; __builtin_memcpy(&v0, x + r + l*n, 16);
#pragma GCC unroll 4
          for (c = 0; c < 4; ++c) s0[c] += v0*yc[c][l];
        }
        if (direct) {
          for (c = 0; c < w; ++c) {
            double* zc = z + r + (i + c)*n;
            cmsgen_v2 a; __builtin_memcpy(&a, zc, 16); a += s0[c]; __builtin_memcpy(zc, &a, 16);
          }
        }
        if (!direct || sym) for (c = 0; c < 4; ++c) __builtin_memcpy(t + 8*c, &s0[c], 16);
      } else {
        for (c = 0; c < 4; ++c) {
          double a = 0;
          for (l = 0; l < k; ++l) a += x[r + l*n]*yc[c][l];
          t[8*c] = a;
        }
        if (direct) for (c = 0; c < w; ++c) z[r + (i + c)*n] += t[8*c];
      }
      if (!direct) {
        cmsgen_put(z, n, r, h, i, w, t, sym);
      } else if (sym) {
        for (c = 0; c < w; ++c) for (l = 0; l < h; ++l) z[i + c + (r + l)*n] += t[l + 8*c];
      }
      r += h;
    }
  }
}

/* dot(a, b) over n entries, two 4-lane accumulators */
CMSGEN_AVX static double cmsgen_dot_avx(casadi_int n, const double* a, const double* b) {
  casadi_int l, n8 = n - n % 8;
  cmsgen_v4 s = {0}, t = {0};
  double r;
  for (l = 0; l < n8; l += 8) {
    s += cmsgen_ld4(a + l)*cmsgen_ld4(b + l); t += cmsgen_ld4(a + l + 4)*cmsgen_ld4(b + l + 4);
  }
  r = cmsgen_hsum(s + t);
  for (; l < n; ++l) r += a[l]*b[l];
  return r;
}

/* x (n, k) is the transpose of y (k, n), exactly */
static int cmsgen_is_gram(casadi_int n, casadi_int k, const double* x, const double* y) {
  casadi_int i, l;
  for (l = 0; l < k; ++l) for (i = 0; i < n; ++i) if (x[i + l*n] != y[l + i*k]) return 0;
  return 1;
}
#endif
"""

#: ``*t -= Σ a_l b_l``: in place and in order (portable), or one 4-lane dot product.
SUBDOT = r"""
static void cmsgen_subdot(casadi_int n, const casadi_real* a, const casadi_real* b,
                          casadi_real* t) {
  casadi_int l;
#ifdef CMSGEN_SIMD
  if (n >= 8 && cmsgen_simd()) { *t -= cmsgen_dot_avx(n, a, b); return; }
#endif
  for (l = 0; l < n; ++l) *t -= a[l]*b[l];
}
"""

#: Inserted at the top of ``casadi_mtimes_dense``: the SIMD path when the processor has it.
SIMD_DISPATCH = r"""#ifdef CMSGEN_SIMD
  if (cmsgen_simd() && nrow_x*ncol_x*ncol_y >= 64) {
    if (tr) {
      cmsgen_dots(nrow_x, x, nrow_x, ncol_x, y, nrow_x, ncol_y, z, ncol_x, 0);
    } else {
      int sym = nrow_x == ncol_y && nrow_x >= 8 && cmsgen_is_gram(nrow_x, ncol_x, x, y);
      if (ncol_x == 1) {
        cmsgen_outer(nrow_x, ncol_y, x, y, z);
      } else if (nrow_x == 1) {
        cmsgen_vecmat(ncol_x, ncol_y, x, y, z);
      } else if (ncol_y == 1) {
        cmsgen_gemv(nrow_x, ncol_x, x, y, z);
      } else {
        cmsgen_gemm(nrow_x, ncol_x, ncol_y, x, y, z, sym);
      }
    }
    return;
  }
#endif
"""
