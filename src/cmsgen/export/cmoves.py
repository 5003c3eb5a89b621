"""Block moves for the direct C bodies: AVX where the processor has it, plain C otherwise.

    TCOPY:  d[i + j ld] (+)= s[j + i ls],  i < n, j < m   (a transposed block: the mirrored
            half of a symmetric piece), by 4 × 4 tiles of AVX registers
    PUT:    d[i] = s[i],  i < n                           (a contiguous run), by AVX moves;
            an inlined ``memcpy`` of a few hundred bytes is a ``rep movs``, slow to start

Both use the dispatch of :mod:`cmsgen.export.csimd` (``CMSGEN_SIMD``, ``cmsgen_simd()``)
when its kernels precede them in the file, and are guarded so that a file holds them once.
"""

from __future__ import annotations

__all__ = ["PUT", "TCOPY"]

TCOPY = r"""
#ifndef CMSGEN_TCOPY
#define CMSGEN_TCOPY 1
/* cmsgen: d[i + j*ld] (+)= s[j + i*ls], i < n, j < m: a transposed block, by 4 x 4 tiles
   of AVX registers where the processor has them */
#ifdef CMSGEN_SIMD
#include <immintrin.h>
CMSGEN_AVX static void cmsgen_tcopy_avx(casadi_real* d, casadi_int ld, const casadi_real* s,
    casadi_int ls, casadi_int n, casadi_int m, int add) {
  casadi_int i, j, a, b;
  for (i = 0; i + 4 <= n; i += 4) {
    for (j = 0; j + 4 <= m; j += 4) {
      const casadi_real* q = s + j + i*ls;
      __m256d v0 = _mm256_loadu_pd(q), v1 = _mm256_loadu_pd(q + ls);
      __m256d v2 = _mm256_loadu_pd(q + 2*ls), v3 = _mm256_loadu_pd(q + 3*ls);
      __m256d t0 = _mm256_unpacklo_pd(v0, v1), t1 = _mm256_unpackhi_pd(v0, v1);
      __m256d t2 = _mm256_unpacklo_pd(v2, v3), t3 = _mm256_unpackhi_pd(v2, v3);
      __m256d w[4];
      casadi_real* o = d + i + j*ld;
      w[0] = _mm256_permute2f128_pd(t0, t2, 0x20); w[1] = _mm256_permute2f128_pd(t1, t3, 0x20);
      w[2] = _mm256_permute2f128_pd(t0, t2, 0x31); w[3] = _mm256_permute2f128_pd(t1, t3, 0x31);
      for (b = 0; b < 4; ++b) {
        if (add) w[b] = _mm256_add_pd(_mm256_loadu_pd(o + b*ld), w[b]);
        _mm256_storeu_pd(o + b*ld, w[b]);
      }
    }
    for (; j < m; ++j) for (a = i; a < i + 4; ++a) {
      if (add) d[a + j*ld] += s[j + a*ls]; else d[a + j*ld] = s[j + a*ls];
    }
  }
  for (; i < n; ++i) for (j = 0; j < m; ++j) {
    if (add) d[i + j*ld] += s[j + i*ls]; else d[i + j*ld] = s[j + i*ls];
  }
}
#endif
static void cmsgen_tcopy(casadi_real* d, casadi_int ld, const casadi_real* s, casadi_int ls,
                         casadi_int n, casadi_int m, int add) {
  casadi_int i, j;
#ifdef CMSGEN_SIMD
  if (cmsgen_simd()) { cmsgen_tcopy_avx(d, ld, s, ls, n, m, add); return; }
#endif
  for (j = 0; j < m; ++j) for (i = 0; i < n; ++i) {
    if (add) d[i + j*ld] += s[j + i*ls]; else d[i + j*ld] = s[j + i*ls];
  }
}
#endif
"""

PUT = r"""
#ifndef CMSGEN_PUT
#define CMSGEN_PUT 1
#include <string.h>
/* cmsgen: d[i] = s[i], i < n: AVX moves where the processor has them (an inlined memcpy of
   a few hundred bytes is a rep movs, slow to start) */
#ifdef CMSGEN_SIMD
CMSGEN_AVX static void cmsgen_put_avx(casadi_real* d, const casadi_real* s, casadi_int n) {
  casadi_int i = 0;
  for (; i + 4 <= n; i += 4) cmsgen_st4(d + i, cmsgen_ld4(s + i));
  for (; i < n; ++i) d[i] = s[i];
}
#endif
static void cmsgen_put(casadi_real* d, const casadi_real* s, casadi_int n) {
#ifdef CMSGEN_SIMD
  if (cmsgen_simd()) { cmsgen_put_avx(d, s, n); return; }
#endif
  memcpy(d, s, n*sizeof(casadi_real));
}
#endif
"""
