/* Bodies of the kernels, included by cmsgen_kernels.c once per instruction set with
 * CMSGEN_ISA(name) naming the variant and CMSGEN_TARGET its function attribute. The loops
 * run over contiguous columns (column-major storage) so that the compiler vectorises them
 * for the instruction set of the variant. No intrinsics: the same text is the portable C. */

/* Z = A B on blocks of 8 rows x 4 columns held in registers over the whole inner dimension
 * k: A (n x k, leading dimension lda), B (k x q, ldb), Z (n x q, ldz), n a multiple of 8 and
 * q of 4 (callers pad with zeros); with lower, only the blocks that meet the lower triangle.
 * The accumulators are GCC/Clang generic vectors (4 doubles: one AVX register, two SSE2 or
 * NEON ones), plain arrays for other compilers. */
CMSGEN_TARGET static void CMSGEN_ISA(gemm_8x4)(cmsgen_int n, cmsgen_int q, cmsgen_int k,
                                                const double* restrict a, cmsgen_int lda,
                                                const double* restrict b, cmsgen_int ldb,
                                                double* restrict z, cmsgen_int ldz,
                                                int lower) {
  cmsgen_int r0, c0, j;
  for (c0 = 0; c0 < q; c0 += 4) {
    const double *b0 = b + ldb * c0, *b1 = b0 + ldb, *b2 = b1 + ldb, *b3 = b2 + ldb;
    for (r0 = lower ? c0 - c0 % 8 : 0; r0 < n; r0 += 8) {
      double* zc = z + r0 + ldz * c0;
#ifdef CMSGEN_VECTORS
#if CMSGEN_ROWS == 4                                /* 4 x 4 blocks: 8 SSE2 accumulators */
      cmsgen_int h;
      for (h = 0; h < 8; h += 4) {
        cmsgen_v4 z0 = {0, 0, 0, 0}, z1 = z0, z2 = z0, z3 = z0;
        for (j = 0; j < k; ++j) {
          const cmsgen_v4 al = *(const cmsgen_v4*)(a + r0 + h + lda * j);
          z0 += al * b0[j]; z1 += al * b1[j]; z2 += al * b2[j]; z3 += al * b3[j];
        }
        *(cmsgen_v4*)(zc + h) = z0; *(cmsgen_v4*)(zc + h + ldz) = z1;
        *(cmsgen_v4*)(zc + h + 2 * ldz) = z2; *(cmsgen_v4*)(zc + h + 3 * ldz) = z3;
      }
#else
      cmsgen_v4 z0l = {0, 0, 0, 0}, z0h = z0l, z1l = z0l, z1h = z0l, z2l = z0l, z2h = z0l,
                z3l = z0l, z3h = z0l;
      for (j = 0; j < k; ++j) {
        const cmsgen_v4 al = *(const cmsgen_v4*)(a + r0 + lda * j);
        const cmsgen_v4 ah = *(const cmsgen_v4*)(a + r0 + 4 + lda * j);
        const double v0 = b0[j], v1 = b1[j], v2 = b2[j], v3 = b3[j];
        z0l += al * v0; z0h += ah * v0;
        z1l += al * v1; z1h += ah * v1;
        z2l += al * v2; z2h += ah * v2;
        z3l += al * v3; z3h += ah * v3;
      }
      *(cmsgen_v4*)zc = z0l; *(cmsgen_v4*)(zc + 4) = z0h;
      *(cmsgen_v4*)(zc + ldz) = z1l; *(cmsgen_v4*)(zc + ldz + 4) = z1h;
      *(cmsgen_v4*)(zc + 2 * ldz) = z2l; *(cmsgen_v4*)(zc + 2 * ldz + 4) = z2h;
      *(cmsgen_v4*)(zc + 3 * ldz) = z3l; *(cmsgen_v4*)(zc + 3 * ldz + 4) = z3h;
#endif
#else
      cmsgen_int i;
      double acc[4][8] = {{0}};
      for (j = 0; j < k; ++j) {
        const double* aj = a + r0 + lda * j;
        const double v[4] = {b0[j], b1[j], b2[j], b3[j]};
        for (i = 0; i < 32; ++i) acc[i / 8][i % 8] += aj[i % 8] * v[i / 8];
      }
      for (i = 0; i < 32; ++i) zc[i % 8 + ldz * (i / 8)] = acc[i / 8][i % 8];
#endif
    }
  }
}

/* n rounded up to a multiple of m. */
static cmsgen_int CMSGEN_ISA(up)(cmsgen_int n, cmsgen_int m) { return (n + m - 1) / m * m; }

/* Z (6 x c, leading dimension ldz) = X (6 x 6) Y (6 x c), column-major; X null: Z = 0.
 * Four columns at a time: eight independent vector sums (no chain of dependent
 * multiply-adds). */
CMSGEN_TARGET static void CMSGEN_ISA(mm6)(cmsgen_int c, const double* restrict x,
                                           const double* restrict y, double* restrict z,
                                           cmsgen_int ldz) {
  cmsgen_int j = 0, r, l;
  if (!x) {
    for (j = 0; j < c; ++j)
      for (r = 0; r < 6; ++r) z[r + ldz * j] = 0;
    return;
  }
#ifdef CMSGEN_VECTORS
  for (; j + 4 <= c; j += 4) {
    cmsgen_v4 h0 = {0, 0, 0, 0}, h1 = h0, h2 = h0, h3 = h0;
    cmsgen_v2 t0 = {0, 0}, t1 = t0, t2 = t0, t3 = t0;
    const double* yj = y + 6 * j;
    for (l = 0; l < 6; ++l) {
      const cmsgen_v4 xh = *(const cmsgen_v4*)(x + 6 * l);
      const cmsgen_v2 xt = *(const cmsgen_v2*)(x + 6 * l + 4);
      const double a0 = yj[l], a1 = yj[l + 6], a2 = yj[l + 12], a3 = yj[l + 18];
      h0 += xh * a0; t0 += xt * a0; h1 += xh * a1; t1 += xt * a1;
      h2 += xh * a2; t2 += xt * a2; h3 += xh * a3; t3 += xt * a3;
    }
    *(cmsgen_v4*)(z + ldz * j) = h0; *(cmsgen_v2*)(z + ldz * j + 4) = t0;
    *(cmsgen_v4*)(z + ldz * (j + 1)) = h1; *(cmsgen_v2*)(z + ldz * (j + 1) + 4) = t1;
    *(cmsgen_v4*)(z + ldz * (j + 2)) = h2; *(cmsgen_v2*)(z + ldz * (j + 2) + 4) = t2;
    *(cmsgen_v4*)(z + ldz * (j + 3)) = h3; *(cmsgen_v2*)(z + ldz * (j + 3) + 4) = t3;
  }
#endif
  for (; j < c; ++j) {
    double acc[6] = {0, 0, 0, 0, 0, 0};
    for (l = 0; l < 6; ++l) {
      const double t = y[l + 6 * j];
      for (r = 0; r < 6; ++r) acc[r] += x[r + 6 * l] * t;
    }
    for (r = 0; r < 6; ++r) z[r + ldz * j] = acc[r];
  }
}

/* Plan of CMSGEN_ASSEMBLE (kernel part K): K[0] nonzeros of M, K[1] groups, K[2] bodies,
 * K[3] the count of runs of constant nonzeros, K[4] size of the products' region of the
 * work vector (its last entry a zero); per body the link of its Jacobian: the offset of the
 * parent's J in the work vector (-1: none) and its columns np, the columns mb of the
 * parent's modal rows Phi (6 x mb), their offset in data, the columns ke of E and the offset
 * of the body's J; per group: p, g, the g body numbers, the offset of its product; per
 * body: p, a, m, the offset of its product; then the count and (first nonzero, first
 * position, length, step) runs that copy the products into the nonzeros of M in their order
 * (a step other than 1: the mirror B_b' read from B_b), the count and (nonzero, position)
 * pairs of further contributions, and the K[3] runs (first nonzero, length) of the nonzeros
 * with a constant part (their values first in data). Body b reads
 * arg[5b..5b+4] = A (6 x 6), B (6 x 6), E (6 x ke), Mrr (6 x 6), Mrf (6 x m). In body order
 * (parents first):
 *   J_b = [A J_parent, B Phi, E] = [J^P J^E]   (6 x p + a, in the work vector),
 *   G = sum_{i in group} J^P_i' Mrr_i J^P_i,   B_b = [J^P J^E]' [Mrr J^E, Mrf],
 * products held in the work vector, then M copied from them in runs of its nonzeros. */
CMSGEN_TARGET static int CMSGEN_ISA(assemble)(const cmsgen_int* k, const double* data,
                                               const double** arg, double* restrict nz,
                                               double* restrict w) {
  const cmsgen_int n_groups = k[1], n_bodies = k[2], n_const = k[3];
  const cmsgen_int* links = k + 5;
  const cmsgen_int* at = links + 6 * n_bodies;
  double *v = w, *pack = w + k[4];
  cmsgen_int e, i, j, c, r, l;
  for (i = 0; i < n_bodies; ++i) {                 /* the Jacobians, parents first */
    const cmsgen_int* lk = links + 6 * i;
    const cmsgen_int np = lk[1], mb = lk[2], ke = lk[4];
    const double* ee = arg[5 * i + 2];
    double* ji = w + lk[5];
    const cmsgen_int nj = np + mb + ke, n4 = CMSGEN_ISA(up)(nj, 4);
    if (lk[0] >= 0) CMSGEN_ISA(mm6)(np, arg[5 * i], w + lk[0], ji, 6);
    if (mb) CMSGEN_ISA(mm6)(mb, arg[5 * i + 1], data + lk[3], ji + 6 * np, 6);
    for (e = 0; e < 6 * ke; ++e) ji[6 * (np + mb) + e] = ee ? ee[e] : 0.0;
    for (e = 6 * nj; e < 6 * n4; ++e) ji[e] = 0;   /* zero columns up to a multiple of 4 */
  }
  for (i = 0; i < n_groups; ++i) {
    const cmsgen_int p = at[0], g = at[1];
    const cmsgen_int p8 = CMSGEN_ISA(up)(p, 8), p4 = CMSGEN_ISA(up)(p, 4), kk = 6 * g;
    const cmsgen_int* bodies = at + 2;
    double *jt = pack, *u = jt + p8 * kk;
    for (e = 0; e < p8 * kk + kk * p4; ++e) pack[e] = 0;
    for (j = 0; j < g; ++j) {                       /* J_g' (p x 6g), U_g = [Mrr_i J_i] */
      const double *jp = w + links[6 * bodies[j] + 5], *mrr = arg[5 * bodies[j] + 3];
      if (!mrr) continue;
      for (r = 0; r < 6; ++r)
        for (c = 0; c < p; ++c) jt[c + p8 * (6 * j + r)] = jp[r + 6 * c];
      CMSGEN_ISA(mm6)(p, mrr, jp, u + 6 * j, kk);
    }
    CMSGEN_ISA(gemm_8x4)(p8, p4, kk, jt, p8, u, kk, v + at[2 + g], p8, 1);
    at += 3 + g;
  }
  for (i = 0; i < n_bodies; ++i) {
    const cmsgen_int p = at[0], a = at[1], m = at[2], nr = p + a, ncol = a + m;
    const cmsgen_int r8 = CMSGEN_ISA(up)(nr, 8), c4 = CMSGEN_ISA(up)(ncol, 4);
    const double *jp = w + links[6 * i + 5], *je = jp + 6 * p;
    const double *mrr = arg[5 * i + 3], *mrf = arg[5 * i + 4];
    double *kt = pack, *cm = kt + 6 * r8;
    double* out = v + at[3];
    at += 4;
    if (!nr || !ncol) continue;
    for (r = 0; r < 6; ++r) {                       /* K' = [J^P J^E]' (p + a x 6) */
      for (c = 0; c < nr; ++c) kt[c + r8 * r] = jp[r + 6 * c];
      for (; c < r8; ++c) kt[c + r8 * r] = 0;
    }
    if (mrr) CMSGEN_ISA(mm6)(a, mrr, je, cm, 6);    /* C = [Mrr J^E, Mrf] (6 x a + m) */
    else for (e = 0; e < 6 * a; ++e) cm[e] = 0;
    for (e = 0; e < 6 * m; ++e) cm[6 * a + e] = mrf ? mrf[e] : 0.0;
    for (e = 6 * ncol; e < 6 * c4; ++e) cm[e] = 0;
    CMSGEN_ISA(gemm_8x4)(r8, c4, 6, kt, r8, cm, 6, out, r8, 0);
  }
  {
    const cmsgen_int n_runs = at[0], *runs = at + 1;
    const cmsgen_int n_extra = runs[4 * n_runs];
    const cmsgen_int *extra = runs + 4 * n_runs + 1, *cix = extra + 2 * n_extra;
    v[k[4] - 1] = 0;
    for (e = 0; e < n_runs; ++e) {
      double* restrict d = nz + runs[4 * e];
      const double* restrict sv = v + runs[4 * e + 1];
      const cmsgen_int len = runs[4 * e + 2], step = runs[4 * e + 3];
      if (step != 1) {                              /* a transposed block: strided */
        const double* restrict t = sv;
        for (l = 0; l + 4 <= len; l += 4, t += 4 * step) {
          const double t0 = t[0], t1 = t[step], t2 = t[2 * step], t3 = t[3 * step];
          d[l] = t0; d[l + 1] = t1; d[l + 2] = t2; d[l + 3] = t3;
        }
        for (; l < len; ++l, t += step) d[l] = *t;
        continue;
      }
#ifdef CMSGEN_VECTORS
      /* a short run as one or two 4-double moves: the runs cover the nonzeros in order, so
       * what it writes past its end the next runs overwrite (not beyond the last nonzero;
       * the work vector has 8 doubles of slack for the reads) */
      if (len <= 8 && runs[4 * e] + 8 <= k[0]) {
        *(cmsgen_v4*)d = *(const cmsgen_v4*)sv;
        if (len > 4) *(cmsgen_v4*)(d + 4) = *(const cmsgen_v4*)(sv + 4);
        continue;
      }
#endif
      for (l = 0; l < len; ++l) d[l] = sv[l];
    }
    for (e = 0; e < n_extra; ++e) nz[extra[2 * e]] += v[extra[2 * e + 1]];
    for (e = 0, c = 0; e < n_const; ++e) {         /* constants, in runs of the nonzeros */
      double* restrict d = nz + cix[2 * e];
      const double* restrict cd = data + c;
      const cmsgen_int len = cix[2 * e + 1];
      for (l = 0; l < len; ++l) d[l] += cd[l];
      c += len;
    }
  }
  return 0;
}

/* In-place Cholesky A = L L' of the lower triangle of A (n x n, column-major); 1 if A is not
 * positive definite to working precision: a pivot d_c = a_cc - sum_j l_cj^2 at most n eps a_cc
 * (a_cc recovered as d_c + sum_j l_cj^2) leaves nothing of that coordinate's own mass, as at
 * the gimbal lock of Euler angles, where the solve would return an arbitrary split of the
 * accelerations of the coinciding axes. The test is invariant to the scaling of coordinates. */
CMSGEN_TARGET static int CMSGEN_ISA(cholesky)(cmsgen_int n, double* restrict a) {
  cmsgen_int j, r, c;
  const double tol = (double)n * DBL_EPSILON;
  for (c = 0; c < n; ++c) {
    double* restrict ac = a + n * c;
    double d = ac[c], taken = 0;
    for (j = 0; j < c; ++j) taken += a[c + n * j] * a[c + n * j];
    if (!(d > tol * (d + taken))) return 1;
    d = sqrt(d);
    ac[c] = d;
    d = 1.0 / d;
    for (r = c + 1; r < n; ++r) ac[r] *= d;
    for (j = c + 1; j < n; ++j) {
      const double l = ac[j];
      double* restrict aj = a + n * j;
      for (r = j; r < n; ++r) aj[r] -= ac[r] * l;
    }
  }
  return 0;
}

/* y := L^-1 y, then (if back) y := L'^-1 y; L lower n x n from cmsgen_cholesky. */
CMSGEN_TARGET static void CMSGEN_ISA(chol_solve)(cmsgen_int n, const double* restrict l,
                                                  double* restrict y, int back) {
  cmsgen_int c, r;
  for (c = 0; c < n; ++c) {
    const double* restrict lc = l + n * c;
    const double v = y[c] / lc[c];
    y[c] = v;
    for (r = c + 1; r < n; ++r) y[r] -= lc[r] * v;
  }
  if (!back) return;
  for (c = n - 1; c >= 0; --c) {
    const double* restrict lc = l + n * c;
    double s = y[c];
    for (r = c + 1; r < n; ++r) s -= lc[r] * y[r];
    y[c] = s / lc[c];
  }
}

/* Plan of CMSGEN_BLOCK_SOLVE (kernel part K): K[0] n, K[1] nc (core), K[2] leaves, K[3] the
 * size of the Schur products' region, then the nc core coordinates, the nc(nc+1)/2 positions
 * in the nonzeros of M of the core's lower triangle (-1: structural zero), and per leaf: o,
 * p, its first column kofs among the leaves of its parent chain and their count of columns
 * kg (the leaves of one chain follow each other), its o own coordinates, the p positions of
 * its parent chain in the core, the o(o+1)/2 positions of the lower triangle of
 * D = M[own, own] and the p o positions of C = M[parent, own]. arg[0] the nonzeros of M,
 * arg[1] r (n); res[0] x = M^-1 r (n). With D = L L', Y' = C L'^-1 and y = L^-1 r_own:
 *   S = M_core - sum Y'Y,   x_core = S^-1 (r_core - sum Y'y),   x_own = L'^-1 (y - Y x_P),
 * sum Y'Y over the leaves of one chain as one product [Y'_1 Y'_2 ...] [Y_1; Y_2; ...]. */
CMSGEN_TARGET static int CMSGEN_ISA(block_solve)(const cmsgen_int* k, const double** arg,
                                                  double** res, double* restrict w) {
  const cmsgen_int n = k[0], nc = k[1], n_leaves = k[2];
  const cmsgen_int *core = k + 4, *sg = core + nc, *at = sg + nc * (nc + 1) / 2;
  const double *mnz = arg[0], *rhs = arg[1];
  double* x = res[0];
  double *s = w, *rc = s + nc * nc, *tt = rc + nc;
  double* leaf = tt + k[3];
  cmsgen_int i, j, c, r, e;
  if (!x) return 0;
  for (c = 0, e = 0; c < nc; ++c) {
    rc[c] = rhs ? rhs[core[c]] : 0.0;
    for (r = c; r < nc; ++r, ++e) s[r + nc * c] = sg[e] >= 0 && mnz ? mnz[sg[e]] : 0.0;
  }
  for (i = 0; i < n_leaves; ++i) {
    const cmsgen_int o = at[0], p = at[1], kofs = at[2], kg = at[3];
    const cmsgen_int *own = at + 4, *par = own + o, *dg = par + p, *cg = dg + o * (o + 1) / 2;
    const cmsgen_int p8 = CMSGEN_ISA(up)(p, 8), p4 = CMSGEN_ISA(up)(p, 4);
    double *l = leaf, *yt = l + o * o, *y = yt + p * o;
    double *pa = tt + p8 * p4, *pb = pa + p8 * kg;
    for (c = 0, e = 0; c < o; ++c)
      for (r = c; r < o; ++r, ++e) l[r + o * c] = dg[e] >= 0 && mnz ? mnz[dg[e]] : 0.0;
    if (CMSGEN_ISA(cholesky)(o, l)) return 1;
    for (e = 0; e < p * o; ++e) yt[e] = cg[e] >= 0 && mnz ? mnz[cg[e]] : 0.0;
    for (c = 0; c < o; ++c) {                       /* Y' L' = C, column by column */
      double* restrict yc = yt + p * c;
      const double inv = 1.0 / l[c + o * c];
      for (j = 0; j < c; ++j) {
        const double v = l[c + o * j];
        const double* restrict yj = yt + p * j;
        for (r = 0; r < p; ++r) yc[r] -= yj[r] * v;
      }
      for (r = 0; r < p; ++r) yc[r] *= inv;
    }
    for (c = 0; c < o; ++c) y[c] = rhs ? rhs[own[c]] : 0.0;
    CMSGEN_ISA(chol_solve)(o, l, y, 0);
    for (c = 0; c < p; ++c) {
      double acc = 0;
      for (j = 0; j < o; ++j) acc += yt[c + p * j] * y[j];
      rc[par[c]] -= acc;
    }
    for (j = 0; j < o; ++j) {                       /* Y' into the chain's products */
      double* restrict pj = pa + p8 * (kofs + j);
      for (r = 0; r < p; ++r) {
        pj[r] = yt[r + p * j];
        pb[kofs + j + kg * r] = yt[r + p * j];
      }
      for (; r < p8; ++r) pj[r] = 0;
      for (r = p; r < p4; ++r) pb[kofs + j + kg * r] = 0;
    }
    if (kofs + o == kg) {                           /* T = sum Y'Y of the chain, lower */
      CMSGEN_ISA(gemm_8x4)(p8, p4, kg, pa, p8, pb, kg, tt, p8, 1);
      for (c = 0; c < p; ++c) {
        const cmsgen_int b = par[c];
        for (r = c; r < p; ++r) {
          const cmsgen_int a = par[r];
          if (a >= b) s[a + nc * b] -= tt[r + p8 * c]; else s[b + nc * a] -= tt[r + p8 * c];
        }
      }
    }
    leaf = y + o;
    at = cg + p * o;
  }
  if (CMSGEN_ISA(cholesky)(nc, s)) return 1;
  CMSGEN_ISA(chol_solve)(nc, s, rc, 1);
  for (c = 0; c < nc; ++c) x[core[c]] = rc[c];
  at = sg + nc * (nc + 1) / 2;
  leaf = tt + k[3];
  for (i = 0; i < n_leaves; ++i) {
    const cmsgen_int o = at[0], p = at[1];
    const cmsgen_int *own = at + 4, *par = own + o, *cg = par + p + o * (o + 1) / 2;
    double *l = leaf, *yt = l + o * o, *y = yt + p * o;
    for (j = 0; j < o; ++j) {
      double acc = y[j];
      for (r = 0; r < p; ++r) acc -= yt[r + p * j] * rc[par[r]];
      y[j] = acc;
    }
    for (c = o - 1; c >= 0; --c) {                  /* L' x = y */
      double acc = y[c];
      for (r = c + 1; r < o; ++r) acc -= l[r + o * c] * y[r];
      y[c] = acc / l[c + o * c];
    }
    for (c = 0; c < o; ++c) x[own[c]] = y[c];
    leaf = y + o;
    at = cg + p * o;
  }
  (void)n;
  return 0;
}

/* sum_i a[i] b[i], in four (vector) partial sums. */
CMSGEN_TARGET static double CMSGEN_ISA(dot)(cmsgen_int n, const double* restrict a,
                                             const double* restrict b) {
  cmsgen_int i = 0;
  double s;
#ifdef CMSGEN_VECTORS
  cmsgen_v4 s0 = {0, 0, 0, 0}, s1 = s0, s2 = s0, s3 = s0;
  for (; i + 16 <= n; i += 16) {
    s0 += *(const cmsgen_v4*)(a + i) * *(const cmsgen_v4*)(b + i);
    s1 += *(const cmsgen_v4*)(a + i + 4) * *(const cmsgen_v4*)(b + i + 4);
    s2 += *(const cmsgen_v4*)(a + i + 8) * *(const cmsgen_v4*)(b + i + 8);
    s3 += *(const cmsgen_v4*)(a + i + 12) * *(const cmsgen_v4*)(b + i + 12);
  }
  for (; i + 4 <= n; i += 4) s0 += *(const cmsgen_v4*)(a + i) * *(const cmsgen_v4*)(b + i);
  s0 += s1;
  s2 += s3;
  s0 += s2;
  s = (s0[0] + s0[1]) + (s0[2] + s0[3]);
#else
  double t0 = 0, t1 = 0, t2 = 0, t3 = 0;
  for (; i + 4 <= n; i += 4) {
    t0 += a[i] * b[i]; t1 += a[i + 1] * b[i + 1];
    t2 += a[i + 2] * b[i + 2]; t3 += a[i + 3] * b[i + 3];
  }
  s = (t0 + t1) + (t2 + t3);
#endif
  for (; i < n; ++i) s += a[i] * b[i];
  return s;
}

/* y = A x, A (n x m) column-major: 16 rows at a time held in registers over all m columns
 * (no store per multiply-add), then 4, the last rows one by one. */
CMSGEN_TARGET static void CMSGEN_ISA(gemv)(cmsgen_int n, cmsgen_int m,
                                            const double* restrict a,
                                            const double* restrict x, double* restrict y) {
  cmsgen_int r = 0, i;
#ifdef CMSGEN_VECTORS
  for (; r + 16 <= n; r += 16) {
    cmsgen_v4 y0 = {0, 0, 0, 0}, y1 = y0, y2 = y0, y3 = y0;
    for (i = 0; i < m; ++i) {
      const double v = x[i];
      const double* ai = a + r + n * i;
      y0 += *(const cmsgen_v4*)ai * v;
      y1 += *(const cmsgen_v4*)(ai + 4) * v;
      y2 += *(const cmsgen_v4*)(ai + 8) * v;
      y3 += *(const cmsgen_v4*)(ai + 12) * v;
    }
    *(cmsgen_v4*)(y + r) = y0; *(cmsgen_v4*)(y + r + 4) = y1;
    *(cmsgen_v4*)(y + r + 8) = y2; *(cmsgen_v4*)(y + r + 12) = y3;
  }
  for (; r + 4 <= n; r += 4) {
    cmsgen_v4 y0 = {0, 0, 0, 0};
    for (i = 0; i < m; ++i) y0 += *(const cmsgen_v4*)(a + r + n * i) * x[i];
    *(cmsgen_v4*)(y + r) = y0;
  }
#endif
  for (; r < n; ++r) {
    double acc = 0;
    for (i = 0; i < m; ++i) acc += a[r + n * i] * x[i];
    y[r] = acc;
  }
}

/* Plan of CMSGEN_QUADRATIC and its derivatives (kernel part K): K[0] m, K[1] ny, K[2] the
 * entries of the first output, K[3] nl, K[4] nq, K[5] P = m(m+1)/2, then the nl rows with a
 * linear term, the nq rows with a quadratic one, and the pairs (j, l), j <= l (P each);
 * data: c (ny), A (nl x m) column-major, Q (nq x P) row-major. With pi = [eta_j eta_l]:
 *   y = c + A eta + Q pi                   (value: arg eta; res the two outputs)
 *   dy = A d + Q dpi, dpi = eta_j d_l + d_j eta_l     (forward: arg eta, y1, y2, d)
 *   eta_bar = A' ybar + sum_p (Q' ybar)_p (eta_l e_j + eta_j e_l)   (reverse) */
CMSGEN_TARGET static int CMSGEN_ISA(quadratic)(cmsgen_int kind, const cmsgen_int* k,
                                                const double* data, const double** arg,
                                                double** res, double* restrict w) {
  const cmsgen_int m = k[0], ny = k[1], n0 = k[2], nl = k[3], nq = k[4], np = k[5];
  const cmsgen_int *rl = k + 6, *rq = rl + nl, *pj = rq + nq, *pl = pj + np;
  const double *c = data, *a = c + ny, *q = a + nl * m, *eta = arg[0];
  double *y = w, *pi = y + ny, *ys = pi + np, *zs = ys + (nl > nq ? nl : nq);
  cmsgen_int i, r;
  if (kind == CMSGEN_QUADRATIC_ADJ) {
    const double *b0 = arg[3], *b1 = arg[4];
    double* g = res[0];
    if (!g) return 0;
    for (i = 0; i < m; ++i) g[i] = 0;
    for (r = 0; r < ny; ++r) y[r] = r < n0 ? (b0 ? b0[r] : 0.0) : (b1 ? b1[r - n0] : 0.0);
    for (r = 0; r < nl; ++r) ys[r] = y[rl[r]];
    for (i = 0; i < m; ++i) g[i] = CMSGEN_ISA(dot)(nl, a + nl * i, ys);
    if (!eta) return 0;
    for (i = 0; i < np; ++i) pi[i] = 0;
    for (r = 0; r < nq; ++r) {                      /* Q' ybar, row by row of Q */
      const double v = y[rq[r]];
      const double* restrict qr = q + np * r;
      for (i = 0; i < np; ++i) pi[i] += qr[i] * v;
    }
    for (i = 0; i < np; ++i) {
      g[pj[i]] += pi[i] * eta[pl[i]];
      g[pl[i]] += pi[i] * eta[pj[i]];
    }
    return 0;
  }
  {
    const double* d = kind == CMSGEN_QUADRATIC ? eta : arg[3];
    for (r = 0; r < ny; ++r) y[r] = kind == CMSGEN_QUADRATIC ? c[r] : 0.0;
    for (i = 0; i < np; ++i) {
      const double ej = eta ? eta[pj[i]] : 0.0, el = eta ? eta[pl[i]] : 0.0;
      const double dj = d ? d[pj[i]] : 0.0, dl = d ? d[pl[i]] : 0.0;
      pi[i] = kind == CMSGEN_QUADRATIC ? ej * el : ej * dl + dj * el;
    }
    if (d) CMSGEN_ISA(gemv)(nl, m, a, d, ys);
    else for (r = 0; r < nl; ++r) ys[r] = 0;
    for (r = 0; r < nq; ++r) zs[r] = CMSGEN_ISA(dot)(np, q + np * r, pi);
    for (r = 0; r < nl; ++r) y[rl[r]] += ys[r];
    for (r = 0; r < nq; ++r) y[rq[r]] += zs[r];
    if (res[0]) for (r = 0; r < n0; ++r) res[0][r] = y[r];
    if (res[1]) for (r = n0; r < ny; ++r) res[1][r - n0] = y[r];
  }
  return 0;
}

/* Plan of CMSGEN_GRADIENT (kernel part K): K[0] m, K[1] P = m(m+1)/2, K[2] the columns
 * nl = 18 + 3m of G, then the pairs (j, l), j <= l (P each); data: G (m x nl) row-major,
 * coef (6 x P) row-major. arg eta (m), xi = [v; w] (6), etad (m); res g (m):
 *   lin = [vec(xi w'), vec(w etad')],   c = coef' [w0^2, 2w0w1, 2w0w2, w1^2, 2w1w2, w2^2],
 *   g = G lin + C_sym eta,   C_sym[j][l] = c_(j,l) (j = l), c_(j,l) / 2 (j != l). */
CMSGEN_TARGET static int CMSGEN_ISA(gradient)(const cmsgen_int* k, const double* data,
                                               const double** arg, double** res,
                                               double* restrict w) {
  const cmsgen_int m = k[0], np = k[1], nl = k[2];
  const cmsgen_int *pj = k + 3, *pl = pj + np;
  const double *gm = data, *coef = data + m * nl;
  const double *eta = arg[0], *xi = arg[1], *etad = arg[2];
  double *lin = w, *c = lin + nl, *g = res[0];
  double om[3], ww[6];
  cmsgen_int i, a;
  if (!g) return 0;
  for (a = 0; a < 3; ++a) om[a] = xi ? xi[3 + a] : 0.0;
  for (a = 0; a < 3; ++a)
    for (i = 0; i < 6; ++i) lin[i + 6 * a] = xi ? xi[i] * om[a] : 0.0;
  for (i = 0; i < m; ++i)
    for (a = 0; a < 3; ++a) lin[18 + a + 3 * i] = etad ? om[a] * etad[i] : 0.0;
  for (i = 0; i < m; ++i) g[i] = CMSGEN_ISA(dot)(nl, gm + nl * i, lin);
  if (!eta) return 0;
  ww[0] = om[0] * om[0]; ww[1] = 2 * om[0] * om[1]; ww[2] = 2 * om[0] * om[2];
  ww[3] = om[1] * om[1]; ww[4] = 2 * om[1] * om[2]; ww[5] = om[2] * om[2];
  for (i = 0; i < np; ++i) c[i] = 0;
  for (a = 0; a < 6; ++a) {
    const double t = ww[a];
    const double* restrict ca = coef + np * a;
    for (i = 0; i < np; ++i) c[i] += ca[i] * t;
  }
  for (i = 0; i < np; ++i) {
    const cmsgen_int j = pj[i], l = pl[i];
    if (j == l) {
      g[j] += c[i] * eta[j];
    } else {
      g[j] += 0.5 * c[i] * eta[l];
      g[l] += 0.5 * c[i] * eta[j];
    }
  }
  return 0;
}
