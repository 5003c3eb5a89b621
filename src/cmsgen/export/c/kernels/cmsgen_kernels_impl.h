/* Bodies of the kernels, included by cmsgen_kernels.c once per instruction set with
 * CMSGEN_ISA(name) naming the variant and CMSGEN_TARGET its function attribute. The loops
 * run over contiguous columns (column-major storage) so that the compiler vectorises them
 * for the instruction set of the variant. No intrinsics: the same text is the portable C. */

/* G[r, c] += sum_k A[r, k] B[k, c] for r >= c (lower triangle of a p x p product; A p x k,
 * B k x p, column-major with leading dimensions p, k). */
CMSGEN_TARGET static void CMSGEN_ISA(syrk_lower)(cmsgen_int p, cmsgen_int k,
                                                  const double* restrict a,
                                                  const double* restrict b,
                                                  double* restrict g) {
  cmsgen_int c, j, r;
  for (c = 0; c < p; ++c) {
    double* restrict gc = g + p * c;
    for (j = 0; j < k; ++j) {
      const double v = b[j + k * c];
      const double* restrict aj = a + p * j;
      for (r = c; r < p; ++r) gc[r] += aj[r] * v;
    }
  }
}

/* G[r, c] += sum_j A[r, j] A[c, j] for r >= c (lower triangle of A A'; A p x k). */
CMSGEN_TARGET static void CMSGEN_ISA(syrk_aat)(cmsgen_int p, cmsgen_int k,
                                                const double* restrict a,
                                                double* restrict g) {
  cmsgen_int c, j, r;
  for (c = 0; c < p; ++c) {
    double* restrict gc = g + p * c;
    for (j = 0; j < k; ++j) {
      const double v = a[c + p * j];
      const double* restrict aj = a + p * j;
      for (r = c; r < p; ++r) gc[r] += aj[r] * v;
    }
  }
}

/* Z (n x q) = A (n x k) B (k x q), column-major. */
CMSGEN_TARGET static void CMSGEN_ISA(gemm)(cmsgen_int n, cmsgen_int k, cmsgen_int q,
                                            const double* restrict a,
                                            const double* restrict b, double* restrict z) {
  cmsgen_int c, j, r;
  for (c = 0; c < q; ++c) {
    double* restrict zc = z + n * c;
    for (r = 0; r < n; ++r) zc[r] = 0;
    for (j = 0; j < k; ++j) {
      const double v = b[j + k * c];
      const double* restrict aj = a + n * j;
      for (r = 0; r < n; ++r) zc[r] += aj[r] * v;
    }
  }
}

/* At (cols x 6) = transpose of A (6 x cols), zeros for a missing A. */
CMSGEN_TARGET static void CMSGEN_ISA(transpose6)(cmsgen_int cols, const double* a,
                                                  double* restrict at, cmsgen_int ld) {
  cmsgen_int c, k;
  for (k = 0; k < 6; ++k)
    for (c = 0; c < cols; ++c) at[c + ld * k] = a ? a[k + 6 * c] : 0.0;
}

/* Plan of CMSGEN_ASSEMBLE (kernel part K): K[0] nonzeros of M, K[1] groups, K[2] bodies,
 * K[3] offset of the constant nonzeros in data; per group: p, g, the g body numbers, then
 * p(p+1)/2 destinations of the lower triangle of G (column by column) and as many of its
 * mirror (-1: none); per body: p, a, m, then (p+a)(a+m) destinations of B and as many of
 * the mirror. Body b reads arg[4b..4b+3] = J^P (6 x p), J^E (6 x a), Mrr (6 x 6),
 * Mrf (6 x m):
 *   G = sum_{i in group} J^P_i' Mrr_i J^P_i,   B_b = [J^P J^E]' [Mrr J^E, Mrf]. */
CMSGEN_TARGET static int CMSGEN_ISA(assemble)(const cmsgen_int* k, const double* data,
                                               const double** arg, double* restrict nz,
                                               double* restrict w) {
  static const double zero36[36] = {0};
  const cmsgen_int n_nz = k[0], n_groups = k[1], n_bodies = k[2];
  const double* base = data + k[3];
  const cmsgen_int* at = k + 4;
  cmsgen_int e, i, j, c;
  for (e = 0; e < n_nz; ++e) nz[e] = base[e];
  for (i = 0; i < n_groups; ++i) {
    const cmsgen_int p = at[0], g = at[1], t = p * (p + 1) / 2;
    const cmsgen_int *bodies = at + 2, *lo = at + 2 + g, *up = lo + t;
    double *gm = w, *jt = w + p * p, *u = jt + 6 * p;
    for (e = 0; e < p * p; ++e) gm[e] = 0;
    for (j = 0; j < g; ++j) {
      const double** ab = arg + 4 * bodies[j];
      if (!ab[0]) continue;
      CMSGEN_ISA(transpose6)(p, ab[0], jt, p);
      CMSGEN_ISA(gemm)(6, 6, p, ab[2] ? ab[2] : zero36, ab[0], u);
      CMSGEN_ISA(syrk_lower)(p, 6, jt, u, gm);
    }
    for (c = 0, e = 0; c < p; ++c)
      for (j = c; j < p; ++j, ++e) {
        const double v = gm[j + p * c];
        nz[lo[e]] += v;
        if (up[e] >= 0) nz[up[e]] += v;
      }
    at = up + t;
  }
  for (i = 0; i < n_bodies; ++i) {
    const cmsgen_int p = at[0], a = at[1], m = at[2], t = (p + a) * (a + m);
    const cmsgen_int *dst = at + 3, *mir = dst + t;
    const double** ab = arg + 4 * i;
    double *kt = w, *cm = w + 6 * (p + a), *b = cm + 6 * (a + m);
    at = mir + t;
    if (!t) continue;
    CMSGEN_ISA(transpose6)(p, ab[0], kt, p + a);
    CMSGEN_ISA(transpose6)(a, ab[1], kt + p, p + a);
    if (a) {
      if (ab[1]) CMSGEN_ISA(gemm)(6, 6, a, ab[2] ? ab[2] : zero36, ab[1], cm);
      else for (e = 0; e < 6 * a; ++e) cm[e] = 0;
    }
    for (e = 0; e < 6 * m; ++e) cm[6 * a + e] = ab[3] ? ab[3][e] : 0.0;
    CMSGEN_ISA(gemm)(p + a, 6, a + m, kt, cm, b);
    for (e = 0; e < t; ++e) {
      nz[dst[e]] += b[e];
      if (mir[e] >= 0) nz[mir[e]] += b[e];
    }
  }
  return 0;
}

/* In-place Cholesky A = L L' of the lower triangle of A (n x n, column-major); 1 if A is not
 * positive definite. */
CMSGEN_TARGET static int CMSGEN_ISA(cholesky)(cmsgen_int n, double* restrict a) {
  cmsgen_int j, r, c;
  for (c = 0; c < n; ++c) {
    double* restrict ac = a + n * c;
    double d = ac[c];
    if (!(d > 0)) return 1;
    d = sqrt(d);
    ac[c] = d;
    for (r = c + 1; r < n; ++r) ac[r] /= d;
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
 * largest parent chain, then the nc core coordinates, the nc(nc+1)/2 positions in the
 * nonzeros of M of the core's lower triangle (-1: structural zero), and per leaf: o, p, its o
 * own coordinates, the p positions of its parent chain in the core, the o(o+1)/2 positions
 * of the lower triangle of D = M[own, own] and the p o positions of C = M[parent, own].
 * arg[0] the nonzeros of M, arg[1] r (n); res[0] x = M^-1 r (n). With D = L L',
 * Y' = C L'^-1 and y = L^-1 r_own:
 *   S = M_core - sum Y'Y,   x_core = S^-1 (r_core - sum Y'y),   x_own = L'^-1 (y - Y x_P). */
CMSGEN_TARGET static int CMSGEN_ISA(block_solve)(const cmsgen_int* k, const double** arg,
                                                  double** res, double* restrict w) {
  const cmsgen_int n = k[0], nc = k[1], n_leaves = k[2], pmax = k[3];
  const cmsgen_int *core = k + 4, *sg = core + nc, *at = sg + nc * (nc + 1) / 2;
  const double *mnz = arg[0], *rhs = arg[1];
  double* x = res[0];
  double *s = w, *rc = s + nc * nc, *tt = rc + nc, *leaf = tt + pmax * pmax;
  cmsgen_int i, j, c, r, e;
  if (!x) return 0;
  for (c = 0, e = 0; c < nc; ++c) {
    rc[c] = rhs ? rhs[core[c]] : 0.0;
    for (r = c; r < nc; ++r, ++e) s[r + nc * c] = sg[e] >= 0 && mnz ? mnz[sg[e]] : 0.0;
  }
  for (i = 0; i < n_leaves; ++i) {
    const cmsgen_int o = at[0], p = at[1];
    const cmsgen_int *own = at + 2, *par = own + o, *dg = par + p, *cg = dg + o * (o + 1) / 2;
    double *l = leaf, *yt = l + o * o, *y = yt + p * o;
    for (c = 0, e = 0; c < o; ++c)
      for (r = c; r < o; ++r, ++e) l[r + o * c] = dg[e] >= 0 && mnz ? mnz[dg[e]] : 0.0;
    if (CMSGEN_ISA(cholesky)(o, l)) return 1;
    for (e = 0; e < p * o; ++e) yt[e] = cg[e] >= 0 && mnz ? mnz[cg[e]] : 0.0;
    for (c = 0; c < o; ++c) {                       /* Y' L' = C, column by column */
      double* restrict yc = yt + p * c;
      for (j = 0; j < c; ++j) {
        const double v = l[c + o * j];
        const double* restrict yj = yt + p * j;
        for (r = 0; r < p; ++r) yc[r] -= yj[r] * v;
      }
      for (r = 0; r < p; ++r) yc[r] /= l[c + o * c];
    }
    for (c = 0; c < o; ++c) y[c] = rhs ? rhs[own[c]] : 0.0;
    CMSGEN_ISA(chol_solve)(o, l, y, 0);
    for (e = 0; e < p * p; ++e) tt[e] = 0;
    CMSGEN_ISA(syrk_aat)(p, o, yt, tt);             /* T = Y'Y, lower triangle */
    for (c = 0; c < p; ++c) {
      double acc = 0;
      for (j = 0; j < o; ++j) acc += yt[c + p * j] * y[j];
      rc[par[c]] -= acc;
      for (r = c; r < p; ++r) {
        const cmsgen_int a = par[r], b = par[c];
        if (a >= b) s[a + nc * b] -= tt[r + p * c]; else s[b + nc * a] -= tt[r + p * c];
      }
    }
    leaf = y + o;
    at = cg + p * o;
  }
  if (CMSGEN_ISA(cholesky)(nc, s)) return 1;
  CMSGEN_ISA(chol_solve)(nc, s, rc, 1);
  for (c = 0; c < nc; ++c) x[core[c]] = rc[c];
  at = sg + nc * (nc + 1) / 2;
  leaf = tt + pmax * pmax;
  for (i = 0; i < n_leaves; ++i) {
    const cmsgen_int o = at[0], p = at[1];
    const cmsgen_int *own = at + 2, *par = own + o, *cg = par + p + o * (o + 1) / 2;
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
