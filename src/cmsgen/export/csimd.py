"""AVX2/FMA dense product kernels, chosen at run time, for the generated C sources.

The generated code is compiled for the baseline instruction set (``-O2``, SSE2 on x86-64);
these kernels are compiled for AVX2 + FMA through GCC/Clang ``target`` attributes and used
only when the processor reports both (``__builtin_cpu_supports``), as optimised BLAS
libraries do. They compute, column-major,

    z (n, m) += x (n, k) · y (k, m)     (tr = 0: register blocks of 8 × 4, 4 × 4, 2 × 4,
                                          1 × 4; matrix-vector, vector-matrix and outer
                                          products apart)
    z (k', m) += xᵀ y,  x (k, k'), y (k, m)               (tr = 1, blocks of dot products)

and a dot product for the dense columns of CasADi's LDLᵀ (:mod:`cmsgen.export.ckernels`).
The sums run over four lanes and use fused multiply-adds, so results agree with the
portable kernel to round-off (≈ 1e-16 relative), not bit for bit; ``-DCMSGEN_PORTABLE`` in
the compiler flags disables this path.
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

/* z (n,) += x (n, k) y (k,) (= when !acc): one column, rows 8, 4, 2 and 1 at a time,
   the sum over l
   split in two (even / odd l) to hide the latency of the fused multiply-adds */
CMSGEN_AVX static void cmsgen_gemv(casadi_int n, casadi_int k, const double* x,
    casadi_int ldx, const double* y, double* z, int acc) {
  typedef double cmsgen_v2 __attribute__((vector_size(16)));
  casadi_int r = 0, l, k2 = k - k % 2;
  for (; r + 8 <= n; r += 8) {
    cmsgen_v4 s0 = {0}, s1 = {0}, t0 = {0}, t1 = {0};
    for (l = 0; l < k2; l += 2) {
      double a = y[l], b = y[l + 1];
      s0 += cmsgen_ld4(x + r + l*ldx)*a; s1 += cmsgen_ld4(x + r + 4 + l*ldx)*a;
      t0 += cmsgen_ld4(x + r + (l + 1)*ldx)*b; t1 += cmsgen_ld4(x + r + 4 + (l + 1)*ldx)*b;
    }
    if (l < k) { s0 += cmsgen_ld4(x + r + l*ldx)*y[l]; s1 += cmsgen_ld4(x + r + 4 + l*ldx)*y[l]; }
    cmsgen_st4(z + r, acc ? cmsgen_ld4(z + r) + (s0 + t0) : s0 + t0);
    cmsgen_st4(z + r + 4, acc ? cmsgen_ld4(z + r + 4) + (s1 + t1) : s1 + t1);
  }
  if (r + 4 <= n) {
    cmsgen_v4 s0 = {0}, t0 = {0};
    for (l = 0; l < k2; l += 2) {
      s0 += cmsgen_ld4(x + r + l*ldx)*y[l]; t0 += cmsgen_ld4(x + r + (l + 1)*ldx)*y[l + 1];
    }
    if (l < k) s0 += cmsgen_ld4(x + r + l*ldx)*y[l];
    cmsgen_st4(z + r, acc ? cmsgen_ld4(z + r) + (s0 + t0) : s0 + t0);
    r += 4;
  }
  if (r + 2 <= n) {
    cmsgen_v2 s0 = {0}, t0 = {0}, a, b;
    for (l = 0; l < k2; l += 2) {
      __builtin_memcpy(&a, x + r + l*ldx, 16); __builtin_memcpy(&b, x + r + (l + 1)*ldx, 16);
      s0 += a*y[l]; t0 += b*y[l + 1];
    }
    if (l < k) { __builtin_memcpy(&a, x + r + l*ldx, 16); s0 += a*y[l]; }
    if (acc) { __builtin_memcpy(&a, z + r, 16); a += s0 + t0; } else a = s0 + t0;
    __builtin_memcpy(z + r, &a, 16);
    r += 2;
  }
  if (r < n) {
    double a = 0, b = 0;
    for (l = 0; l < k2; l += 2) { a += x[r + l*ldx]*y[l]; b += x[r + (l + 1)*ldx]*y[l + 1]; }
    if (l < k) a += x[r + l*ldx]*y[l];
    if (acc) z[r] += a + b; else z[r] = a + b;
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

/* register blocks of z (ldz) += x (n, k) y (= when !acc): rows r.. (8, 4, 2 or 1),
   columns of y y0..y3 */
CMSGEN_AVX static inline void cmsgen_b8(casadi_int n, casadi_int k, const double* x,
    const double* y0, const double* y1, const double* y2, const double* y3, double* z,
    casadi_int ldz, int acc) {
  casadi_int l;
  cmsgen_v4 a0 = {0}, a1 = {0}, b0 = {0}, b1 = {0}, c0 = {0}, c1 = {0}, d0 = {0}, d1 = {0};
  for (l = 0; l < k; ++l) {
    cmsgen_v4 v0 = cmsgen_ld4(x + l*n), v1 = cmsgen_ld4(x + 4 + l*n);
    double s0 = y0[l], s1 = y1[l], s2 = y2[l], s3 = y3[l];
    a0 += v0*s0; a1 += v1*s0; b0 += v0*s1; b1 += v1*s1;
    c0 += v0*s2; c1 += v1*s2; d0 += v0*s3; d1 += v1*s3;
  }
  cmsgen_st4(z, acc ? cmsgen_ld4(z) + a0 : a0);
  cmsgen_st4(z + 4, acc ? cmsgen_ld4(z + 4) + a1 : a1); z += ldz;
  cmsgen_st4(z, acc ? cmsgen_ld4(z) + b0 : b0);
  cmsgen_st4(z + 4, acc ? cmsgen_ld4(z + 4) + b1 : b1); z += ldz;
  cmsgen_st4(z, acc ? cmsgen_ld4(z) + c0 : c0);
  cmsgen_st4(z + 4, acc ? cmsgen_ld4(z + 4) + c1 : c1); z += ldz;
  cmsgen_st4(z, acc ? cmsgen_ld4(z) + d0 : d0);
  cmsgen_st4(z + 4, acc ? cmsgen_ld4(z + 4) + d1 : d1);
}
CMSGEN_AVX static inline void cmsgen_b4(casadi_int n, casadi_int k, const double* x,
    const double* y0, const double* y1, const double* y2, const double* y3, double* z,
    casadi_int ldz, int acc) {
  casadi_int l;
  cmsgen_v4 a0 = {0}, b0 = {0}, c0 = {0}, d0 = {0};
  for (l = 0; l < k; ++l) {
    cmsgen_v4 v0 = cmsgen_ld4(x + l*n);
    a0 += v0*y0[l]; b0 += v0*y1[l]; c0 += v0*y2[l]; d0 += v0*y3[l];
  }
  cmsgen_st4(z, acc ? cmsgen_ld4(z) + a0 : a0); z += ldz;
  cmsgen_st4(z, acc ? cmsgen_ld4(z) + b0 : b0); z += ldz;
  cmsgen_st4(z, acc ? cmsgen_ld4(z) + c0 : c0); z += ldz;
  cmsgen_st4(z, acc ? cmsgen_ld4(z) + d0 : d0);
}
CMSGEN_AVX static inline void cmsgen_b2(casadi_int n, casadi_int k, const double* x,
    const double* y0, const double* y1, const double* y2, const double* y3, double* z,
    casadi_int ldz, int acc) {
  typedef double cmsgen_v2 __attribute__((vector_size(16)));
  casadi_int l, c;
  cmsgen_v2 s[4] = {{0}}, v, t;
  for (l = 0; l < k; ++l) {
    __builtin_memcpy(&v, x + l*n, 16);
    s[0] += v*y0[l]; s[1] += v*y1[l]; s[2] += v*y2[l]; s[3] += v*y3[l];
  }
  for (c = 0; c < 4; ++c) {
    if (acc) { __builtin_memcpy(&t, z + c*ldz, 16); t += s[c]; } else t = s[c];
    __builtin_memcpy(z + c*ldz, &t, 16);
  }
}
CMSGEN_AVX static inline void cmsgen_b1(casadi_int n, casadi_int k, const double* x,
    const double* y0, const double* y1, const double* y2, const double* y3, double* z,
    casadi_int ldz, int acc) {
  casadi_int l;
  double a = 0, b = 0, c = 0, d = 0;
  for (l = 0; l < k; ++l) {
    double v = x[l*n];
    a += v*y0[l]; b += v*y1[l]; c += v*y2[l]; d += v*y3[l];
  }
  if (acc) { z[0] += a; z[ldz] += b; z[2*ldz] += c; z[3*ldz] += d; }
  else { z[0] = a; z[ldz] = b; z[2*ldz] = c; z[3*ldz] = d; }
}

/* z (ldz) += x (n, k) y (k, m) (= when !acc) for rows r0 … n−1 of every block of 4
   columns (rows from
   the block's first column when tri: the lower triangle and the diagonal blocks); the
   last m % 4 columns one at a time */
CMSGEN_AVX static void cmsgen_gemm_rows(casadi_int n, casadi_int k, casadi_int m,
    const double* x, const double* y, double* z, casadi_int ldz, int tri, int acc) {
  casadi_int i, r, c;
  for (i = 0; i + 4 <= m; i += 4) {
    const double *y0 = y + i*k, *y1 = y0 + k, *y2 = y1 + k, *y3 = y2 + k;
    r = tri ? i : 0;
    for (; r + 8 <= n; r += 8) cmsgen_b8(n, k, x + r, y0, y1, y2, y3, z + r + i*ldz, ldz, acc);
    if (r + 4 <= n) { cmsgen_b4(n, k, x + r, y0, y1, y2, y3, z + r + i*ldz, ldz, acc); r += 4; }
    if (r + 2 <= n) { cmsgen_b2(n, k, x + r, y0, y1, y2, y3, z + r + i*ldz, ldz, acc); r += 2; }
    if (r < n) cmsgen_b1(n, k, x + r, y0, y1, y2, y3, z + r + i*ldz, ldz, acc);
  }
  for (c = i; c < m; ++c) {
    r = tri ? c : 0;
    cmsgen_gemv(n - r, k, x + r, n, y + c*k, z + r + c*ldz, acc);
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
      if (ncol_x == 1) {
        cmsgen_outer(nrow_x, ncol_y, x, y, z);
      } else if (nrow_x == 1) {
        cmsgen_vecmat(ncol_x, ncol_y, x, y, z);
      } else if (ncol_y == 1) {
        cmsgen_gemv(nrow_x, ncol_x, x, nrow_x, y, z, 1);
      } else {
        cmsgen_gemm_rows(nrow_x, ncol_x, ncol_y, x, y, z, nrow_x, 0, 1);
      }
    }
    return;
  }
#endif
"""
