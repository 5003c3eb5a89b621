/* Test driver linked statically with a generated library's C sources (no dlopen), so that it
 * runs where the library was cross-compiled for (tests/export/test_cross_build.py runs it
 * under qemu-user).
 *
 *   driver FN < inputs        FN: mass_matrix or dynamics
 *
 * Reads sets of the nonzeros of every input of <name>_FN (in order, whitespace separated, as
 * many as <name>_FN_sparsity_in says) from standard input until end of file; evaluates
 * <name>_FN once per set with the CasADi calling convention (work sizes from <name>_FN_work)
 * and prints every output's nonzeros on one line ("%.17g": a double round-trips exactly).
 * Exit status 0 on success, 1 on an unknown FN, a short set or a failed evaluation.
 *
 * Build: CC -DCMSGEN_NAME=<name> -DCMSGEN_HEADER='"<name>.h"' -I DIR static_driver.c DIR/*.c
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include CMSGEN_HEADER

#define CAT_(a, b) a##b
#define CAT(a, b) CAT_(a, b)
/* <name>_<fn><suffix>, e.g. SYM(_dynamics, _work) = tree_dynamics_work */
#define SYM(fn, suffix) CAT(CAT(CMSGEN_NAME, fn), suffix)
#define ENTRY(fn) {#fn, SYM(_##fn, ), SYM(_##fn, _work), SYM(_##fn, _n_in), \
                   SYM(_##fn, _n_out), SYM(_##fn, _sparsity_in), SYM(_##fn, _sparsity_out), \
                   SYM(_##fn, _checkout), SYM(_##fn, _release)}

typedef struct {
    const char *name;
    int (*eval)(const casadi_real **, casadi_real **, casadi_int *, casadi_real *, int);
    int (*work)(casadi_int *, casadi_int *, casadi_int *, casadi_int *);
    casadi_int (*n_in)(void), (*n_out)(void);
    const casadi_int *(*sparsity_in)(casadi_int), *(*sparsity_out)(casadi_int);
    int (*checkout)(void);
    void (*release)(int);
} function_t;

static const function_t FUNCTIONS[] = {ENTRY(mass_matrix), ENTRY(dynamics)};

/* Number of nonzeros of a CasADi compressed sparsity pattern {nrow, ncol, colind.., row..}. */
static casadi_int nnz(const casadi_int *sp) {
    casadi_int ncol = sp[1];
    if (sp[2] == 1) return sp[0] * ncol; /* dense: {nrow, ncol, 1} (colind[0] is always 0) */
    return sp[2 + ncol];
}

int main(int argc, char **argv) {
    const function_t *f = NULL;
    for (size_t k = 0; argc == 2 && k < sizeof FUNCTIONS / sizeof *FUNCTIONS; ++k)
        if (!strcmp(argv[1], FUNCTIONS[k].name)) f = &FUNCTIONS[k];
    if (!f) {
        fprintf(stderr, "usage: %s mass_matrix|dynamics < inputs\n", argv[0]);
        return 1;
    }
    casadi_int sz_arg, sz_res, sz_iw, sz_w, ni = f->n_in(), no = f->n_out();
    if (f->work(&sz_arg, &sz_res, &sz_iw, &sz_w)) {
        fprintf(stderr, "driver: %s_work failed\n", f->name);
        return 1;
    }
    const casadi_real **arg = calloc((size_t)(sz_arg > ni ? sz_arg : ni) + 1, sizeof *arg);
    casadi_real **res = calloc((size_t)(sz_res > no ? sz_res : no) + 1, sizeof *res);
    casadi_int *iw = calloc((size_t)sz_iw + 1, sizeof *iw);
    casadi_real *w = calloc((size_t)sz_w + 1, sizeof *w);
    casadi_real **in = calloc((size_t)ni + 1, sizeof *in);
    for (casadi_int i = 0; i < ni; ++i) in[i] = calloc((size_t)nnz(f->sparsity_in(i)) + 1,
                                                       sizeof **in);
    for (casadi_int i = 0; i < no; ++i) res[i] = calloc((size_t)nnz(f->sparsity_out(i)) + 1,
                                                        sizeof **res);
    int mem = f->checkout();
    for (long set = 0;; ++set) {
        for (casadi_int i = 0; i < ni; ++i) {
            casadi_int k = nnz(f->sparsity_in(i));
            for (casadi_int j = 0; j < k; ++j) {
                int got = scanf("%lf", &in[i][j]);
                if (got == EOF && i == 0 && j == 0) goto done;
                if (got != 1) {
                    fprintf(stderr, "driver: set %ld: input %lld needs %lld numbers\n", set,
                            (long long)i, (long long)k);
                    return 1;
                }
            }
            arg[i] = in[i];
        }
        if (f->eval(arg, res, iw, w, mem)) {
            fprintf(stderr, "driver: evaluation of %s failed\n", f->name);
            return 1;
        }
        for (casadi_int i = 0; i < no; ++i) {
            casadi_int k = nnz(f->sparsity_out(i));
            for (casadi_int j = 0; j < k; ++j) printf(j ? " %.17g" : "%.17g", res[i][j]);
            printf("\n");
        }
    }
done:
    f->release(mem);
    return 0;
}
