/* cmsgen kernels: the hand-written C of the generated libraries (body masses and their
 * derivatives, their energy's eta-gradient, assembly of M, block solve).
 *
 * Each kernel is driven by a plan: a constant integer array (sizes, index maps) and a constant
 * double array (values), written as data by cmsgen.export.kernels for one model. The plans
 * are reached from CasADi's generated code as external functions (CasADi calling convention,
 * CMSGEN_EXTERNAL in cmsgen_external.h); CasADi's emitted text is never edited.
 *
 * Plan header (integers): [0] kind, [1] n_in, [2] n_out, [3] size of the work vector,
 * [4] offset of the kernel's own part, then n_in + n_out offsets of the inputs' and outputs'
 * sparsity patterns (CasADi's compressed column format) in the same array.
 */
#ifndef CMSGEN_KERNELS_H
#define CMSGEN_KERNELS_H

typedef long long int cmsgen_int;

enum { CMSGEN_ASSEMBLE = 1, CMSGEN_BLOCK_SOLVE = 2, CMSGEN_QUADRATIC = 3,
       CMSGEN_QUADRATIC_FWD = 4, CMSGEN_QUADRATIC_ADJ = 5,
       CMSGEN_GRADIENT = 6 };
enum { CMSGEN_PLAN_HEADER = 5 };

/* The instruction set the kernels run with: 0 portable C, 1 AVX2/FMA (x86-64 only).
 * cmsgen_kernels_select(-1) chooses by the processor (the default, at the first call), or
 * portable C where the environment variable CMSGEN_KERNELS is "portable"; it returns the
 * instruction set in use. */
int cmsgen_kernels_select(int isa);

/* Evaluate the kernel of a plan; returns 0, or 1 when a matrix is not positive definite or
 * the plan is malformed. */
int cmsgen_kernel_eval(const cmsgen_int* plan, const double* data, const double** arg,
                       double** res, double* w);

#endif /* CMSGEN_KERNELS_H */
