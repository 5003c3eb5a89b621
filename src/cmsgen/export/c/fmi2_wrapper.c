/* FMI 2.0 Model Exchange wrapper of a cmsgen generated model (cmsgen fmu).
 *
 * The model is the generated library's CasADi-convention functions
 *     <name>_dynamics (x, u[, r]) -> xdot      <name>_output (x, u[, r]) -> y
 * named, with every size and value reference, by the generated header cmsgen_fmu_config.h
 * (this file is never edited per model). The FMU's real variables are one array v,
 * indexed by value reference:
 *     v[VR_X  .. VR_X  + NX)   continuous states x = [q; qdot]   (local, start values = x0)
 *     v[VR_DX .. VR_DX + NX)   their derivatives xdot            (local, calculated)
 *     v[VR_U  .. VR_U  + NU)   inputs u (loads, joint torques)   (input)
 *     v[VR_R  .. VR_R  + NR)   driven angles, rates, accelerations r (input)
 *     v[VR_Y  .. VR_Y  + NY)   outputs y                         (output, calculated)
 * xdot and y are evaluated on demand after any change of time, states or inputs.
 * No events, no FMU state get/set, no directional derivatives.
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "fmi2Functions.h"
#include "cmsgen_fmu_config.h"

#define CMSGEN_CAT_(a, b) a##b
#define CMSGEN_CAT(a, b) CMSGEN_CAT_(a, b)
#define DYN CMSGEN_FMU_DYNAMICS
#define OUT CMSGEN_FMU_OUTPUT

typedef enum {
    PHASE_INSTANTIATED, PHASE_INITIALIZATION, PHASE_EVENT, PHASE_CONTINUOUS,
    PHASE_TERMINATED, PHASE_ERROR
} Phase;

typedef struct {
    char *name;
    fmi2CallbackFunctions cb;
    fmi2Boolean logging;
    Phase phase;
    fmi2Real time;
    fmi2Real v[CMSGEN_FMU_NV];
    int stale_dx, stale_y;
    const casadi_real **arg;
    casadi_real **res;
    casadi_int *iw;
    casadi_real *w;
    int mem_dyn, mem_out;
} Model;

static const fmi2Real start_values[CMSGEN_FMU_NV] = CMSGEN_FMU_START;
static const fmi2Real nominals[CMSGEN_FMU_NX] = CMSGEN_FMU_NOMINAL;

static void say(const Model *m, fmi2Status status, const char *fmt, ...) {
    char buf[512];
    va_list ap;
    if (status == fmi2OK && !m->logging) return;
    if (m->cb.logger == NULL) return;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    m->cb.logger(m->cb.componentEnvironment, m->name, status,
                 status == fmi2OK ? "logAll" : "logStatusError", buf);
}

static fmi2Status fail(Model *m, const char *fn, const char *what) {
    say(m, fmi2Error, "%s: %s", fn, what);
    return fmi2Error;
}

/* Dense column of `rows` entries, in CasADi's compact sparsity format {nrow, ncol, 1}. */
static int dense_column(const casadi_int *sp, casadi_int rows) {
    return sp != NULL && sp[0] == rows && sp[1] == 1 && sp[2] == 1;
}

static void grow(casadi_int *a, casadi_int *r, casadi_int *i, casadi_int *w,
                 int (*work)(casadi_int *, casadi_int *, casadi_int *, casadi_int *)) {
    casadi_int sa = 0, sr = 0, si = 0, sw = 0;
    work(&sa, &sr, &si, &sw);
    if (sa > *a) *a = sa;
    if (sr > *r) *r = sr;
    if (si > *i) *i = si;
    if (sw > *w) *w = sw;
}

static void point_args(Model *m) {
    m->arg[0] = m->v + CMSGEN_FMU_VR_X;
    m->arg[1] = m->v + CMSGEN_FMU_VR_U;
#if CMSGEN_FMU_NR > 0
    m->arg[2] = m->v + CMSGEN_FMU_VR_R;
#endif
}

static int all_finite(const fmi2Real *a, int n) {
    int k;
    for (k = 0; k < n; k++)
        if (!isfinite(a[k])) return 0;
    return 1;
}

static fmi2Status update(Model *m, const char *fn) {
    if (m->stale_dx) {
        point_args(m);
        m->res[0] = m->v + CMSGEN_FMU_VR_DX;
        if (DYN(m->arg, m->res, m->iw, m->w, m->mem_dyn))
            return fail(m, fn, "the generated dynamics returned an error: the mass "
                        "matrix is singular to working precision at this state (Euler "
                        "angles at gimbal lock, a middle angle at +-90 deg?)");
        if (!all_finite(m->v + CMSGEN_FMU_VR_DX, CMSGEN_FMU_NX))
            return fail(m, fn, "the generated dynamics gave a non-finite derivative");
        m->stale_dx = 0;
    }
#if CMSGEN_FMU_NY > 0
    if (m->stale_y) {
        point_args(m);
        m->res[0] = m->v + CMSGEN_FMU_VR_Y;
        if (OUT(m->arg, m->res, m->iw, m->w, m->mem_out))
            return fail(m, fn, "the generated output function returned an error");
        m->stale_y = 0;
    }
#endif
    return fmi2OK;
}

static void touch(Model *m) { m->stale_dx = m->stale_y = 1; }

/* ---- common functions -------------------------------------------------------------- */

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }

const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[]) {
    (void)nCategories;
    (void)categories;
    ((Model *)c)->logging = loggingOn;
    return fmi2OK;
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation,
                              const fmi2CallbackFunctions *functions, fmi2Boolean visible,
                              fmi2Boolean loggingOn) {
    Model *m;
    casadi_int sa = 0, sr = 0, si = 0, sw = 0;
    (void)fmuResourceLocation;
    (void)visible;
    if (functions == NULL || functions->allocateMemory == NULL || functions->freeMemory == NULL)
        return NULL;
    if (instanceName == NULL) instanceName = "";
    m = (Model *)functions->allocateMemory(1, sizeof(Model));
    if (m == NULL) return NULL;
    m->cb = *functions;
    m->logging = loggingOn;
    m->name = (char *)functions->allocateMemory(strlen(instanceName) + 1, 1);
    if (m->name == NULL) {
        functions->freeMemory(m);
        return NULL;
    }
    strcpy(m->name, instanceName);
    if (fmuType != fmi2ModelExchange) {
        fail(m, "fmi2Instantiate", "this FMU supports Model Exchange only");
        goto error;
    }
    if (fmuGUID == NULL || strcmp(fmuGUID, CMSGEN_FMU_GUID) != 0) {
        fail(m, "fmi2Instantiate", "the GUID does not match this binary's " CMSGEN_FMU_GUID);
        goto error;
    }
    if (!dense_column(CMSGEN_CAT(DYN, _sparsity_in)(0), CMSGEN_FMU_NX)
        || !dense_column(CMSGEN_CAT(DYN, _sparsity_in)(1), CMSGEN_FMU_NU)
        || !dense_column(CMSGEN_CAT(DYN, _sparsity_out)(0), CMSGEN_FMU_NX)
#if CMSGEN_FMU_NY > 0
        || !dense_column(CMSGEN_CAT(OUT, _sparsity_out)(0), CMSGEN_FMU_NY)
#endif
        || CMSGEN_CAT(DYN, _n_in)() != 2 + (CMSGEN_FMU_NR > 0)) {
        fail(m, "fmi2Instantiate", "the generated functions' sizes differ from the model "
             "description");
        goto error;
    }
    grow(&sa, &sr, &si, &sw, CMSGEN_CAT(DYN, _work));
#if CMSGEN_FMU_NY > 0
    grow(&sa, &sr, &si, &sw, CMSGEN_CAT(OUT, _work));
#endif
    m->arg = (const casadi_real **)functions->allocateMemory((size_t)sa + 3, sizeof(void *));
    m->res = (casadi_real **)functions->allocateMemory((size_t)sr + 1, sizeof(void *));
    m->iw = (casadi_int *)functions->allocateMemory((size_t)si + 1, sizeof(casadi_int));
    m->w = (casadi_real *)functions->allocateMemory((size_t)sw + 1, sizeof(casadi_real));
    if (!m->arg || !m->res || !m->iw || !m->w) {
        fail(m, "fmi2Instantiate", "out of memory");
        goto error;
    }
    CMSGEN_CAT(DYN, _incref)();
    m->mem_dyn = CMSGEN_CAT(DYN, _checkout)();
#if CMSGEN_FMU_NY > 0
    CMSGEN_CAT(OUT, _incref)();
    m->mem_out = CMSGEN_CAT(OUT, _checkout)();
#endif
    memcpy(m->v, start_values, sizeof m->v);
    m->phase = PHASE_INSTANTIATED;
    touch(m);
    return m;
error:
    functions->freeMemory(m->arg);
    functions->freeMemory(m->res);
    functions->freeMemory(m->iw);
    functions->freeMemory(m->w);
    functions->freeMemory(m->name);
    functions->freeMemory(m);
    return NULL;
}

void fmi2FreeInstance(fmi2Component c) {
    Model *m = (Model *)c;
    fmi2CallbackFreeMemory release;
    if (m == NULL) return;
    CMSGEN_CAT(DYN, _release)(m->mem_dyn);
    CMSGEN_CAT(DYN, _decref)();
#if CMSGEN_FMU_NY > 0
    CMSGEN_CAT(OUT, _release)(m->mem_out);
    CMSGEN_CAT(OUT, _decref)();
#endif
    release = m->cb.freeMemory;
    release(m->arg);
    release(m->res);
    release(m->iw);
    release(m->w);
    release(m->name);
    release(m);
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined,
                               fmi2Real tolerance, fmi2Real startTime,
                               fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
    Model *m = (Model *)c;
    (void)toleranceDefined;
    (void)tolerance;
    (void)stopTimeDefined;
    (void)stopTime;
    if (m->phase != PHASE_INSTANTIATED)
        return fail(m, "fmi2SetupExperiment", "only allowed after fmi2Instantiate");
    m->time = startTime;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
    Model *m = (Model *)c;
    if (m->phase != PHASE_INSTANTIATED)
        return fail(m, "fmi2EnterInitializationMode", "only allowed after fmi2Instantiate");
    m->phase = PHASE_INITIALIZATION;
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    Model *m = (Model *)c;
    if (m->phase != PHASE_INITIALIZATION)
        return fail(m, "fmi2ExitInitializationMode", "not in initialization mode");
    m->phase = PHASE_EVENT;
    return update(m, "fmi2ExitInitializationMode");
}

fmi2Status fmi2Terminate(fmi2Component c) {
    ((Model *)c)->phase = PHASE_TERMINATED;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component c) {
    Model *m = (Model *)c;
    memcpy(m->v, start_values, sizeof m->v);
    m->time = 0.0;
    m->phase = PHASE_INSTANTIATED;
    touch(m);
    return fmi2OK;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                       fmi2Real value[]) {
    Model *m = (Model *)c;
    size_t k;
    for (k = 0; k < nvr; k++)
        if (vr[k] >= CMSGEN_FMU_NV) return fail(m, "fmi2GetReal", "unknown value reference");
    if (nvr && m->phase != PHASE_INSTANTIATED && update(m, "fmi2GetReal") != fmi2OK)
        return fmi2Error;
    for (k = 0; k < nvr; k++) value[k] = m->v[vr[k]];
    return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                       const fmi2Real value[]) {
    Model *m = (Model *)c;
    size_t k;
    int early = m->phase == PHASE_INSTANTIATED || m->phase == PHASE_INITIALIZATION;
    for (k = 0; k < nvr; k++) {
        fmi2ValueReference r = vr[k];
        int state = r < CMSGEN_FMU_VR_DX;
        int input = r >= CMSGEN_FMU_VR_U && r < CMSGEN_FMU_VR_Y;
        if (r >= CMSGEN_FMU_NV) return fail(m, "fmi2SetReal", "unknown value reference");
        if (!(input || (state && early)))
            return fail(m, "fmi2SetReal", "only the inputs, and the states' start values "
                        "before initialization ends, can be set");
    }
    for (k = 0; k < nvr; k++) m->v[vr[k]] = value[k];
    if (nvr) touch(m);
    return fmi2OK;
}

#define NO_VARIABLES(fn, type, constness)                                                 \
    fmi2Status fn(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,            \
                  constness type value[]) {                                             \
        (void)vr;                                                                       \
        (void)value;                                                                    \
        return nvr ? fail((Model *)c, #fn, "this FMU has real variables only") : fmi2OK; \
    }
NO_VARIABLES(fmi2GetInteger, fmi2Integer, )
NO_VARIABLES(fmi2GetBoolean, fmi2Boolean, )
NO_VARIABLES(fmi2GetString, fmi2String, )
NO_VARIABLES(fmi2SetInteger, fmi2Integer, const)
NO_VARIABLES(fmi2SetBoolean, fmi2Boolean, const)
NO_VARIABLES(fmi2SetString, fmi2String, const)

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *s) {
    (void)s;
    return fail((Model *)c, "fmi2GetFMUstate", "not supported (canGetAndSetFMUstate=false)");
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s) {
    (void)s;
    return fail((Model *)c, "fmi2SetFMUstate", "not supported (canGetAndSetFMUstate=false)");
}

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *s) {
    (void)s;
    return fail((Model *)c, "fmi2FreeFMUstate", "not supported (canGetAndSetFMUstate=false)");
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t *n) {
    (void)s;
    (void)n;
    return fail((Model *)c, "fmi2SerializedFMUstateSize", "not supported");
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte b[], size_t n) {
    (void)s;
    (void)b;
    (void)n;
    return fail((Model *)c, "fmi2SerializeFMUstate", "not supported");
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte b[], size_t n,
                                   fmi2FMUstate *s) {
    (void)b;
    (void)n;
    (void)s;
    return fail((Model *)c, "fmi2DeSerializeFMUstate", "not supported");
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[],
                                        size_t nu, const fmi2ValueReference z[], size_t nz,
                                        const fmi2Real dv[], fmi2Real dz[]) {
    (void)u;
    (void)nu;
    (void)z;
    (void)nz;
    (void)dv;
    (void)dz;
    return fail((Model *)c, "fmi2GetDirectionalDerivative",
                "not supported (providesDirectionalDerivative=false)");
}

/* ---- Model Exchange ---------------------------------------------------------------- */

fmi2Status fmi2EnterEventMode(fmi2Component c) {
    ((Model *)c)->phase = PHASE_EVENT;
    return fmi2OK;
}

fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *info) {
    (void)c;
    info->newDiscreteStatesNeeded = fmi2False;
    info->terminateSimulation = fmi2False;
    info->nominalsOfContinuousStatesChanged = fmi2False;
    info->valuesOfContinuousStatesChanged = fmi2False;
    info->nextEventTimeDefined = fmi2False;
    info->nextEventTime = 0.0;
    return fmi2OK;
}

fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c) {
    Model *m = (Model *)c;
    if (m->phase != PHASE_EVENT)
        return fail(m, "fmi2EnterContinuousTimeMode", "not in event mode");
    m->phase = PHASE_CONTINUOUS;
    return fmi2OK;
}

fmi2Status fmi2CompletedIntegratorStep(fmi2Component c, fmi2Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi2Boolean *enterEventMode,
                                       fmi2Boolean *terminateSimulation) {
    (void)c;
    (void)noSetFMUStatePriorToCurrentPoint;
    *enterEventMode = fmi2False;
    *terminateSimulation = fmi2False;
    return fmi2OK;
}

fmi2Status fmi2SetTime(fmi2Component c, fmi2Real time) {
    Model *m = (Model *)c;
    m->time = time;           /* the dynamics are autonomous: nothing to recompute */
    return fmi2OK;
}

fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx) {
    Model *m = (Model *)c;
    if (nx != CMSGEN_FMU_NX) return fail(m, "fmi2SetContinuousStates", "wrong number of states");
    memcpy(m->v + CMSGEN_FMU_VR_X, x, nx * sizeof(fmi2Real));
    touch(m);
    return fmi2OK;
}

fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real dx[], size_t nx) {
    Model *m = (Model *)c;
    if (nx != CMSGEN_FMU_NX) return fail(m, "fmi2GetDerivatives", "wrong number of states");
    if (update(m, "fmi2GetDerivatives") != fmi2OK) return fmi2Error;
    memcpy(dx, m->v + CMSGEN_FMU_VR_DX, nx * sizeof(fmi2Real));
    return fmi2OK;
}

fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real z[], size_t nz) {
    (void)z;
    return nz ? fail((Model *)c, "fmi2GetEventIndicators", "this FMU has no event indicators")
              : fmi2OK;
}

fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx) {
    Model *m = (Model *)c;
    if (nx != CMSGEN_FMU_NX) return fail(m, "fmi2GetContinuousStates", "wrong number of states");
    memcpy(x, m->v + CMSGEN_FMU_VR_X, nx * sizeof(fmi2Real));
    return fmi2OK;
}

fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x_nominal[], size_t nx) {
    Model *m = (Model *)c;
    size_t k;
    if (nx != CMSGEN_FMU_NX)
        return fail(m, "fmi2GetNominalsOfContinuousStates", "wrong number of states");
    for (k = 0; k < nx; k++) x_nominal[k] = nominals[k];
    return fmi2OK;
}
