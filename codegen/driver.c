/* cmsgen C driver: load a CasADi-convention function from lib<name>.so, evaluate, time.
 *
 *   driver LIB SYMBOL [REPEAT]  < inputs
 *
 * Reads the nonzeros of every input of SYMBOL (in order, whitespace separated, as many as
 * SYMBOL_sparsity_in says) from standard input, evaluates SYMBOL once and prints every
 * output's nonzeros on one line ("%.17g", column-major CasADi order). With REPEAT > 0 it
 * then calls SYMBOL REPEAT more times and prints "SYMBOL: REPEAT calls, T us/call" on
 * standard error. Exit status 0 on success, 1 on a load or evaluation error.
 *
 * Build: cc -O2 -o driver driver.c -ldl
 */
#define _POSIX_C_SOURCE 199309L
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

typedef long long int casadi_int;
typedef double casadi_real;
typedef int (*eval_t)(const casadi_real **, casadi_real **, casadi_int *, casadi_real *, int);
typedef int (*work_t)(casadi_int *, casadi_int *, casadi_int *, casadi_int *);
typedef casadi_int (*count_t)(void);
typedef const casadi_int *(*sparsity_t)(casadi_int);
typedef int (*checkout_t)(void);
typedef void (*release_t)(int);
typedef void (*ref_t)(void);

static void *sym(void *lib, const char *base, const char *suffix, int required) {
    char name[512];
    snprintf(name, sizeof name, "%s%s", base, suffix);
    void *p = dlsym(lib, name);
    if (!p && required) {
        fprintf(stderr, "driver: symbol %s not found: %s\n", name, dlerror());
        exit(1);
    }
    return p;
}

/* Number of nonzeros of a CasADi compressed sparsity pattern. */
static casadi_int nnz(const casadi_int *sp) {
    casadi_int nrow = sp[0], ncol = sp[1];
    if (sp[2] == 1) return nrow * ncol; /* dense: {nrow, ncol, 1} (colind[0] is always 0) */
    return sp[2 + ncol];
}

static double now_us(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return 1e6 * (double)t.tv_sec + 1e-3 * (double)t.tv_nsec;
}

int main(int argc, char **argv) {
    if (argc < 3) {
        fprintf(stderr, "usage: %s LIB SYMBOL [REPEAT] < inputs\n", argv[0]);
        return 1;
    }
    const char *fn = argv[2];
    long repeat = argc > 3 ? strtol(argv[3], NULL, 10) : 0;
    void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        fprintf(stderr, "driver: cannot load %s: %s\n", argv[1], dlerror());
        return 1;
    }
    eval_t eval = (eval_t)sym(lib, fn, "", 1);
    work_t work = (work_t)sym(lib, fn, "_work", 1);
    count_t n_in = (count_t)sym(lib, fn, "_n_in", 1), n_out = (count_t)sym(lib, fn, "_n_out", 1);
    sparsity_t sp_in = (sparsity_t)sym(lib, fn, "_sparsity_in", 1);
    sparsity_t sp_out = (sparsity_t)sym(lib, fn, "_sparsity_out", 1);
    checkout_t checkout = (checkout_t)sym(lib, fn, "_checkout", 0);
    release_t release = (release_t)sym(lib, fn, "_release", 0);
    ref_t incref = (ref_t)sym(lib, fn, "_incref", 0), decref = (ref_t)sym(lib, fn, "_decref", 0);

    casadi_int sz_arg, sz_res, sz_iw, sz_w;
    if (work(&sz_arg, &sz_res, &sz_iw, &sz_w)) {
        fprintf(stderr, "driver: %s_work failed\n", fn);
        return 1;
    }
    casadi_int ni = n_in(), no = n_out();
    const casadi_real **arg = calloc((size_t)(sz_arg > ni ? sz_arg : ni) + 1, sizeof *arg);
    casadi_real **res = calloc((size_t)(sz_res > no ? sz_res : no) + 1, sizeof *res);
    casadi_int *iw = calloc((size_t)sz_iw + 1, sizeof *iw);
    casadi_real *w = calloc((size_t)sz_w + 1, sizeof *w);
    for (casadi_int i = 0; i < ni; ++i) {
        casadi_int k = nnz(sp_in(i));
        casadi_real *v = calloc((size_t)k + 1, sizeof *v);
        for (casadi_int j = 0; j < k; ++j) {
            if (scanf("%lf", &v[j]) != 1) {
                fprintf(stderr, "driver: input %lld needs %lld numbers\n", i, k);
                return 1;
            }
        }
        arg[i] = v;
    }
    for (casadi_int i = 0; i < no; ++i) res[i] = calloc((size_t)nnz(sp_out(i)) + 1, sizeof **res);

    if (incref) incref();
    int mem = checkout ? checkout() : 0;
    if (eval(arg, res, iw, w, mem)) {
        fprintf(stderr, "driver: evaluation of %s failed\n", fn);
        return 1;
    }
    for (casadi_int i = 0; i < no; ++i) {
        casadi_int k = nnz(sp_out(i));
        for (casadi_int j = 0; j < k; ++j) printf(j ? " %.17g" : "%.17g", res[i][j]);
        printf("\n");
    }
    if (repeat > 0) {
        double t0 = now_us();
        for (long r = 0; r < repeat; ++r) eval(arg, res, iw, w, mem);
        double t1 = now_us();
        fprintf(stderr, "%s: %ld calls, %.4f us/call\n", fn, repeat, (t1 - t0) / (double)repeat);
    }
    if (release) release(mem);
    if (decref) decref();
    dlclose(lib);
    return 0;
}
