/* The CasADi-convention entry points of one kernel plan (see cmsgen_kernels.h):
 *     CMSGEN_EXTERNAL(symbol, plan, data)
 * defines symbol(arg, res, iw, w, mem) and its _n_in, _n_out, _sparsity_in, _sparsity_out and
 * _work companions, as casadi.external and CasADi's code generator expect them. */
#ifndef CMSGEN_EXTERNAL_H
#define CMSGEN_EXTERNAL_H

#include "cmsgen_kernels.h"

#define CMSGEN_EXTERNAL(sym, plan, data)                                                     \
  int sym(const double** arg, double** res, cmsgen_int* iw, double* w, int mem);            \
  int sym(const double** arg, double** res, cmsgen_int* iw, double* w, int mem) {           \
    (void)iw; (void)mem;                                                                     \
    return cmsgen_kernel_eval(plan, data, arg, res, w);                                      \
  }                                                                                          \
  cmsgen_int sym##_n_in(void);                                                               \
  cmsgen_int sym##_n_in(void) { return plan[1]; }                                            \
  cmsgen_int sym##_n_out(void);                                                              \
  cmsgen_int sym##_n_out(void) { return plan[2]; }                                           \
  const cmsgen_int* sym##_sparsity_in(cmsgen_int i);                                         \
  const cmsgen_int* sym##_sparsity_in(cmsgen_int i) {                                        \
    return i >= 0 && i < plan[1] ? plan + plan[CMSGEN_PLAN_HEADER + i] : 0;                  \
  }                                                                                          \
  const cmsgen_int* sym##_sparsity_out(cmsgen_int i);                                        \
  const cmsgen_int* sym##_sparsity_out(cmsgen_int i) {                                       \
    return i >= 0 && i < plan[2] ? plan + plan[CMSGEN_PLAN_HEADER + plan[1] + i] : 0;        \
  }                                                                                          \
  int sym##_work(cmsgen_int* sz_arg, cmsgen_int* sz_res, cmsgen_int* sz_iw,                  \
                 cmsgen_int* sz_w);                                                          \
  int sym##_work(cmsgen_int* sz_arg, cmsgen_int* sz_res, cmsgen_int* sz_iw,                  \
                 cmsgen_int* sz_w) {                                                         \
    if (sz_arg) *sz_arg = plan[1];                                                           \
    if (sz_res) *sz_res = plan[2];                                                           \
    if (sz_iw) *sz_iw = 0;                                                                   \
    if (sz_w) *sz_w = plan[3];                                                               \
    return 0;                                                                                \
  }

#endif /* CMSGEN_EXTERNAL_H */
