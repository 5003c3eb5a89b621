/* cmsgen kernels: portable C, and the same C compiled for AVX2/FMA on x86-64, chosen at run
 * time by the processor (see cmsgen_kernels.h). Compiled as its own translation unit, with
 * cmsgen's flags (-Wall -Wextra -Werror), never pasted into CasADi's generated code. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "cmsgen_kernels.h"

#if defined(__GNUC__) || defined(__clang__)
#define CMSGEN_VECTORS 1
/* four doubles, any alignment of a double, aliasing doubles */
typedef double cmsgen_v4 __attribute__((vector_size(32), aligned(8), may_alias));
typedef double cmsgen_v2 __attribute__((vector_size(16), aligned(8), may_alias));
#endif

#define CMSGEN_ISA(name) portable_##name
#define CMSGEN_TARGET
#if defined(__x86_64__) && !defined(__AVX__)
#define CMSGEN_ROWS 4                 /* 16 SSE2 registers: 4 x 4 register blocks */
#else
#define CMSGEN_ROWS 8
#endif
#include "cmsgen_kernels_impl.h"
#undef CMSGEN_ISA
#undef CMSGEN_TARGET
#undef CMSGEN_ROWS

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define CMSGEN_HAVE_AVX2 1
#define CMSGEN_ISA(name) avx2_##name
#define CMSGEN_TARGET __attribute__((target("avx2,fma")))
#define CMSGEN_ROWS 8
#include "cmsgen_kernels_impl.h"
#undef CMSGEN_ISA
#undef CMSGEN_TARGET
#endif

static int cmsgen_isa = -1;

int cmsgen_kernels_select(int isa) {
#ifdef CMSGEN_HAVE_AVX2
  int have = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#else
  int have = 0;
#endif
  if (isa < 0) {
    const char* env = getenv("CMSGEN_KERNELS");
    isa = env && strcmp(env, "portable") == 0 ? 0 : have;
  }
  if (isa > have) isa = have;
  cmsgen_isa = isa;
  return isa;
}

int cmsgen_kernel_eval(const cmsgen_int* plan, const double* data, const double** arg,
                       double** res, double* w) {
  const cmsgen_int* k = plan + plan[4];
  if (cmsgen_isa < 0) cmsgen_kernels_select(-1);
  switch (plan[0]) {
    case CMSGEN_ASSEMBLE:
      if (!res[0]) return 0;
#ifdef CMSGEN_HAVE_AVX2
      if (cmsgen_isa == 1) return avx2_assemble(k, data, arg, res[0], w);
#endif
      return portable_assemble(k, data, arg, res[0], w);
    case CMSGEN_BLOCK_SOLVE:
#ifdef CMSGEN_HAVE_AVX2
      if (cmsgen_isa == 1) return avx2_block_solve(k, arg, res, w);
#endif
      return portable_block_solve(k, arg, res, w);
    case CMSGEN_QUADRATIC:
    case CMSGEN_QUADRATIC_FWD:
    case CMSGEN_QUADRATIC_ADJ:
#ifdef CMSGEN_HAVE_AVX2
      if (cmsgen_isa == 1) return avx2_quadratic(plan[0], k, data, arg, res, w);
#endif
      return portable_quadratic(plan[0], k, data, arg, res, w);
    case CMSGEN_GRADIENT:
#ifdef CMSGEN_HAVE_AVX2
      if (cmsgen_isa == 1) return avx2_gradient(k, data, arg, res, w);
#endif
      return portable_gradient(k, data, arg, res, w);
    default:
      return 1;
  }
}
