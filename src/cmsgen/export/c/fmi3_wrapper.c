/* FMI 3.0 Model Exchange wrapper of a cmsgen generated model (cmsgen fmu --fmi 3).
 *
 * The same model and the same value references as fmi2_wrapper.c (read its header comment),
 * configured by the same generated header cmsgen_fmu_config.h, plus the independent
 * variable time at value reference CMSGEN_FMU_NV. Float64 variables only; no events, clocks,
 * FMU states or derivatives of the directional/adjoint kind; Co-Simulation and Scheduled
 * Execution are not offered (their instantiate functions return NULL).
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi3Functions.h"
#include "cmsgen_fmu_config.h"

#define CMSGEN_CAT_(a, b) a##b
#define CMSGEN_CAT(a, b) CMSGEN_CAT_(a, b)
#define DYN CMSGEN_FMU_DYNAMICS
#define OUT CMSGEN_FMU_OUTPUT
#define VR_TIME CMSGEN_FMU_NV

typedef enum {
    PHASE_INSTANTIATED, PHASE_INITIALIZATION, PHASE_EVENT, PHASE_CONTINUOUS, PHASE_TERMINATED
} Phase;

typedef struct {
    char *name;
    fmi3InstanceEnvironment env;
    fmi3LogMessageCallback log;
    fmi3Boolean logging;
    Phase phase;
    fmi3Float64 time;
    fmi3Float64 v[CMSGEN_FMU_NV];
    int stale_dx, stale_y;
    const casadi_real **arg;
    casadi_real **res;
    casadi_int *iw;
    casadi_real *w;
    int mem_dyn, mem_out;
} Model;

static const fmi3Float64 start_values[CMSGEN_FMU_NV] = CMSGEN_FMU_START;
static const fmi3Float64 nominals[CMSGEN_FMU_NX] = CMSGEN_FMU_NOMINAL;

static fmi3Status fail(Model *m, const char *fn, const char *what) {
    char buf[512];
    if (m->log != NULL) {
        snprintf(buf, sizeof buf, "%s: %s", fn, what);
        m->log(m->env, fmi3Error, "logStatusError", buf);
    }
    return fmi3Error;
}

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

static fmi3Status update(Model *m, const char *fn) {
    int k;
    if (m->stale_dx) {
        point_args(m);
        m->res[0] = m->v + CMSGEN_FMU_VR_DX;
        if (DYN(m->arg, m->res, m->iw, m->w, m->mem_dyn))
            return fail(m, fn, "the generated dynamics returned an error: the mass "
                        "matrix is singular to working precision at this state (Euler "
                        "angles at gimbal lock, a middle angle at +-90 deg?)");
        for (k = 0; k < CMSGEN_FMU_NX; k++)
            if (!isfinite(m->v[CMSGEN_FMU_VR_DX + k]))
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
    return fmi3OK;
}

static void touch(Model *m) { m->stale_dx = m->stale_y = 1; }

static void release(Model *m) {
    free(m->arg);
    free(m->res);
    free(m->iw);
    free(m->w);
    free(m->name);
    free(m);
}

const char *fmi3GetVersion(void) { return fmi3Version; }

fmi3Status fmi3SetDebugLogging(fmi3Instance c, fmi3Boolean loggingOn, size_t n,
                               const fmi3String categories[]) {
    (void)n;
    (void)categories;
    ((Model *)c)->logging = loggingOn;
    return fmi3OK;
}

fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName, fmi3String token,
                                          fmi3String resourcePath, fmi3Boolean visible,
                                          fmi3Boolean loggingOn, fmi3InstanceEnvironment env,
                                          fmi3LogMessageCallback logMessage) {
    Model *m;
    casadi_int sa = 0, sr = 0, si = 0, sw = 0;
    (void)resourcePath;
    (void)visible;
    if (instanceName == NULL) instanceName = "";
    m = (Model *)calloc(1, sizeof(Model));
    if (m == NULL) return NULL;
    m->env = env;
    m->log = logMessage;
    m->logging = loggingOn;
    m->name = (char *)calloc(strlen(instanceName) + 1, 1);
    if (m->name == NULL) {
        free(m);
        return NULL;
    }
    strcpy(m->name, instanceName);
    if (token == NULL || strcmp(token, CMSGEN_FMU_GUID) != 0) {
        fail(m, "fmi3InstantiateModelExchange",
             "the instantiation token does not match this binary's " CMSGEN_FMU_GUID);
        release(m);
        return NULL;
    }
    if (!dense_column(CMSGEN_CAT(DYN, _sparsity_in)(0), CMSGEN_FMU_NX)
        || !dense_column(CMSGEN_CAT(DYN, _sparsity_in)(1), CMSGEN_FMU_NU)
        || !dense_column(CMSGEN_CAT(DYN, _sparsity_out)(0), CMSGEN_FMU_NX)
#if CMSGEN_FMU_NY > 0
        || !dense_column(CMSGEN_CAT(OUT, _sparsity_out)(0), CMSGEN_FMU_NY)
#endif
        || CMSGEN_CAT(DYN, _n_in)() != 2 + (CMSGEN_FMU_NR > 0)) {
        fail(m, "fmi3InstantiateModelExchange",
             "the generated functions' sizes differ from the model description");
        release(m);
        return NULL;
    }
    grow(&sa, &sr, &si, &sw, CMSGEN_CAT(DYN, _work));
#if CMSGEN_FMU_NY > 0
    grow(&sa, &sr, &si, &sw, CMSGEN_CAT(OUT, _work));
#endif
    m->arg = (const casadi_real **)calloc((size_t)sa + 3, sizeof(void *));
    m->res = (casadi_real **)calloc((size_t)sr + 1, sizeof(void *));
    m->iw = (casadi_int *)calloc((size_t)si + 1, sizeof(casadi_int));
    m->w = (casadi_real *)calloc((size_t)sw + 1, sizeof(casadi_real));
    if (!m->arg || !m->res || !m->iw || !m->w) {
        fail(m, "fmi3InstantiateModelExchange", "out of memory");
        release(m);
        return NULL;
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
}

fmi3Instance fmi3InstantiateCoSimulation(
    fmi3String instanceName, fmi3String token, fmi3String resourcePath, fmi3Boolean visible,
    fmi3Boolean loggingOn, fmi3Boolean eventModeUsed, fmi3Boolean earlyReturnAllowed,
    const fmi3ValueReference required[], size_t nRequired, fmi3InstanceEnvironment env,
    fmi3LogMessageCallback logMessage, fmi3IntermediateUpdateCallback intermediateUpdate) {
    (void)instanceName, (void)token, (void)resourcePath, (void)visible, (void)loggingOn;
    (void)eventModeUsed, (void)earlyReturnAllowed, (void)required, (void)nRequired;
    (void)intermediateUpdate;
    if (logMessage) logMessage(env, fmi3Error, "logStatusError", "Model Exchange only");
    return NULL;
}

fmi3Instance fmi3InstantiateScheduledExecution(
    fmi3String instanceName, fmi3String token, fmi3String resourcePath, fmi3Boolean visible,
    fmi3Boolean loggingOn, fmi3InstanceEnvironment env, fmi3LogMessageCallback logMessage,
    fmi3ClockUpdateCallback clockUpdate, fmi3LockPreemptionCallback lockPreemption,
    fmi3UnlockPreemptionCallback unlockPreemption) {
    (void)instanceName, (void)token, (void)resourcePath, (void)visible, (void)loggingOn;
    (void)clockUpdate, (void)lockPreemption, (void)unlockPreemption;
    if (logMessage) logMessage(env, fmi3Error, "logStatusError", "Model Exchange only");
    return NULL;
}

void fmi3FreeInstance(fmi3Instance c) {
    Model *m = (Model *)c;
    if (m == NULL) return;
    CMSGEN_CAT(DYN, _release)(m->mem_dyn);
    CMSGEN_CAT(DYN, _decref)();
#if CMSGEN_FMU_NY > 0
    CMSGEN_CAT(OUT, _release)(m->mem_out);
    CMSGEN_CAT(OUT, _decref)();
#endif
    release(m);
}

fmi3Status fmi3EnterInitializationMode(fmi3Instance c, fmi3Boolean toleranceDefined,
                                       fmi3Float64 tolerance, fmi3Float64 startTime,
                                       fmi3Boolean stopTimeDefined, fmi3Float64 stopTime) {
    Model *m = (Model *)c;
    (void)toleranceDefined, (void)tolerance, (void)stopTimeDefined, (void)stopTime;
    if (m->phase != PHASE_INSTANTIATED)
        return fail(m, "fmi3EnterInitializationMode", "only allowed after instantiation");
    m->time = startTime;
    m->phase = PHASE_INITIALIZATION;
    return fmi3OK;
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance c) {
    Model *m = (Model *)c;
    if (m->phase != PHASE_INITIALIZATION)
        return fail(m, "fmi3ExitInitializationMode", "not in initialization mode");
    m->phase = PHASE_EVENT;
    return update(m, "fmi3ExitInitializationMode");
}

fmi3Status fmi3EnterEventMode(fmi3Instance c) {
    ((Model *)c)->phase = PHASE_EVENT;
    return fmi3OK;
}

fmi3Status fmi3Terminate(fmi3Instance c) {
    ((Model *)c)->phase = PHASE_TERMINATED;
    return fmi3OK;
}

fmi3Status fmi3Reset(fmi3Instance c) {
    Model *m = (Model *)c;
    memcpy(m->v, start_values, sizeof m->v);
    m->time = 0.0;
    m->phase = PHASE_INSTANTIATED;
    touch(m);
    return fmi3OK;
}

fmi3Status fmi3GetFloat64(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                          fmi3Float64 values[], size_t nValues) {
    Model *m = (Model *)c;
    size_t k;
    if (nValues != nvr) return fail(m, "fmi3GetFloat64", "scalars only: nValues != nvr");
    for (k = 0; k < nvr; k++)
        if (vr[k] > VR_TIME) return fail(m, "fmi3GetFloat64", "unknown value reference");
    if (nvr && m->phase != PHASE_INSTANTIATED && update(m, "fmi3GetFloat64") != fmi3OK)
        return fmi3Error;
    for (k = 0; k < nvr; k++) values[k] = vr[k] == VR_TIME ? m->time : m->v[vr[k]];
    return fmi3OK;
}

fmi3Status fmi3SetFloat64(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                          const fmi3Float64 values[], size_t nValues) {
    Model *m = (Model *)c;
    size_t k;
    int early = m->phase == PHASE_INSTANTIATED || m->phase == PHASE_INITIALIZATION;
    if (nValues != nvr) return fail(m, "fmi3SetFloat64", "scalars only: nValues != nvr");
    for (k = 0; k < nvr; k++) {
        fmi3ValueReference r = vr[k];
        int state = r < CMSGEN_FMU_VR_DX;
        int input = r >= CMSGEN_FMU_VR_U && r < CMSGEN_FMU_VR_Y;
        if (r >= CMSGEN_FMU_NV) return fail(m, "fmi3SetFloat64", "not a settable variable");
        if (!(input || (state && early)))
            return fail(m, "fmi3SetFloat64", "only the inputs, and the states' start values "
                        "before initialization ends, can be set");
    }
    for (k = 0; k < nvr; k++) m->v[vr[k]] = values[k];
    if (nvr) touch(m);
    return fmi3OK;
}

#define NONE_GET(T)                                                                        \
    fmi3Status fmi3Get##T(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,       \
                          fmi3##T values[], size_t nValues) {                              \
        (void)vr, (void)values, (void)nValues;                                            \
        return nvr ? fail((Model *)c, "fmi3Get" #T, "this FMU has Float64 variables only") \
                   : fmi3OK;                                                              \
    }
#define NONE_SET(T)                                                                        \
    fmi3Status fmi3Set##T(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,       \
                          const fmi3##T values[], size_t nValues) {                        \
        (void)vr, (void)values, (void)nValues;                                            \
        return nvr ? fail((Model *)c, "fmi3Set" #T, "this FMU has Float64 variables only") \
                   : fmi3OK;                                                              \
    }
#define NONE(T) NONE_GET(T) NONE_SET(T)
NONE(Float32)
NONE(Int8)
NONE(UInt8)
NONE(Int16)
NONE(UInt16)
NONE(Int32)
NONE(UInt32)
NONE(Int64)
NONE(UInt64)
NONE(Boolean)
NONE(String)

fmi3Status fmi3GetBinary(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                         size_t sizes[], fmi3Binary values[], size_t nValues) {
    (void)vr, (void)sizes, (void)values, (void)nValues;
    return nvr ? fail((Model *)c, "fmi3GetBinary", "no Binary variables") : fmi3OK;
}

fmi3Status fmi3SetBinary(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                         const size_t sizes[], const fmi3Binary values[], size_t nValues) {
    (void)vr, (void)sizes, (void)values, (void)nValues;
    return nvr ? fail((Model *)c, "fmi3SetBinary", "no Binary variables") : fmi3OK;
}

fmi3Status fmi3GetClock(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                        fmi3Clock values[]) {
    (void)vr, (void)values;
    return nvr ? fail((Model *)c, "fmi3GetClock", "no clocks") : fmi3OK;
}

fmi3Status fmi3SetClock(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                        const fmi3Clock values[]) {
    (void)vr, (void)values;
    return nvr ? fail((Model *)c, "fmi3SetClock", "no clocks") : fmi3OK;
}

/* Everything not offered by this FMU (the model description says so): an error. */
#define UNSUPPORTED(fn, params, uses)                                                      \
    fmi3Status fn params {                                                                \
        uses;                                                                             \
        return fail((Model *)c, #fn, "not supported by this FMU");                         \
    }
UNSUPPORTED(fmi3GetNumberOfVariableDependencies,
            (fmi3Instance c, fmi3ValueReference vr, size_t *n), ((void)vr, (void)n))
UNSUPPORTED(fmi3GetVariableDependencies,
            (fmi3Instance c, fmi3ValueReference d, size_t ed[], fmi3ValueReference ind[],
             size_t ei[], fmi3DependencyKind kinds[], size_t n),
            ((void)d, (void)ed, (void)ind, (void)ei, (void)kinds, (void)n))
UNSUPPORTED(fmi3GetFMUState, (fmi3Instance c, fmi3FMUState *s), ((void)s))
UNSUPPORTED(fmi3SetFMUState, (fmi3Instance c, fmi3FMUState s), ((void)s))
UNSUPPORTED(fmi3FreeFMUState, (fmi3Instance c, fmi3FMUState *s), ((void)s))
UNSUPPORTED(fmi3SerializedFMUStateSize, (fmi3Instance c, fmi3FMUState s, size_t *n),
            ((void)s, (void)n))
UNSUPPORTED(fmi3SerializeFMUState, (fmi3Instance c, fmi3FMUState s, fmi3Byte b[], size_t n),
            ((void)s, (void)b, (void)n))
UNSUPPORTED(fmi3DeserializeFMUState,
            (fmi3Instance c, const fmi3Byte b[], size_t n, fmi3FMUState *s),
            ((void)b, (void)n, (void)s))
UNSUPPORTED(fmi3GetDirectionalDerivative,
            (fmi3Instance c, const fmi3ValueReference u[], size_t nu,
             const fmi3ValueReference k[], size_t nk, const fmi3Float64 seed[], size_t ns,
             fmi3Float64 sens[], size_t nz),
            ((void)u, (void)nu, (void)k, (void)nk, (void)seed, (void)ns, (void)sens, (void)nz))
UNSUPPORTED(fmi3GetAdjointDerivative,
            (fmi3Instance c, const fmi3ValueReference u[], size_t nu,
             const fmi3ValueReference k[], size_t nk, const fmi3Float64 seed[], size_t ns,
             fmi3Float64 sens[], size_t nz),
            ((void)u, (void)nu, (void)k, (void)nk, (void)seed, (void)ns, (void)sens, (void)nz))
UNSUPPORTED(fmi3EnterConfigurationMode, (fmi3Instance c), ((void)0))
UNSUPPORTED(fmi3ExitConfigurationMode, (fmi3Instance c), ((void)0))
UNSUPPORTED(fmi3GetIntervalDecimal,
            (fmi3Instance c, const fmi3ValueReference vr[], size_t n, fmi3Float64 iv[],
             fmi3IntervalQualifier q[]),
            ((void)vr, (void)n, (void)iv, (void)q))
UNSUPPORTED(fmi3GetIntervalFraction,
            (fmi3Instance c, const fmi3ValueReference vr[], size_t n, fmi3UInt64 cn[],
             fmi3UInt64 rs[], fmi3IntervalQualifier q[]),
            ((void)vr, (void)n, (void)cn, (void)rs, (void)q))
UNSUPPORTED(fmi3GetShiftDecimal,
            (fmi3Instance c, const fmi3ValueReference vr[], size_t n, fmi3Float64 sh[]),
            ((void)vr, (void)n, (void)sh))
UNSUPPORTED(fmi3GetShiftFraction,
            (fmi3Instance c, const fmi3ValueReference vr[], size_t n, fmi3UInt64 cn[],
             fmi3UInt64 rs[]),
            ((void)vr, (void)n, (void)cn, (void)rs))
UNSUPPORTED(fmi3SetIntervalDecimal,
            (fmi3Instance c, const fmi3ValueReference vr[], size_t n, const fmi3Float64 iv[]),
            ((void)vr, (void)n, (void)iv))
UNSUPPORTED(fmi3SetIntervalFraction,
            (fmi3Instance c, const fmi3ValueReference vr[], size_t n, const fmi3UInt64 cn[],
             const fmi3UInt64 rs[]),
            ((void)vr, (void)n, (void)cn, (void)rs))
UNSUPPORTED(fmi3SetShiftDecimal,
            (fmi3Instance c, const fmi3ValueReference vr[], size_t n, const fmi3Float64 sh[]),
            ((void)vr, (void)n, (void)sh))
UNSUPPORTED(fmi3SetShiftFraction,
            (fmi3Instance c, const fmi3ValueReference vr[], size_t n, const fmi3UInt64 cn[],
             const fmi3UInt64 rs[]),
            ((void)vr, (void)n, (void)cn, (void)rs))
UNSUPPORTED(fmi3EnterStepMode, (fmi3Instance c), ((void)0))
UNSUPPORTED(fmi3GetOutputDerivatives,
            (fmi3Instance c, const fmi3ValueReference vr[], size_t n, const fmi3Int32 o[],
             fmi3Float64 v[], size_t nv),
            ((void)vr, (void)n, (void)o, (void)v, (void)nv))
UNSUPPORTED(fmi3DoStep,
            (fmi3Instance c, fmi3Float64 t, fmi3Float64 h, fmi3Boolean ns, fmi3Boolean *e,
             fmi3Boolean *term, fmi3Boolean *early, fmi3Float64 *last),
            ((void)t, (void)h, (void)ns, (void)e, (void)term, (void)early, (void)last))
UNSUPPORTED(fmi3ActivateModelPartition,
            (fmi3Instance c, fmi3ValueReference clock, fmi3Float64 t), ((void)clock, (void)t))

fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance c) {
    (void)c;
    return fmi3OK;
}

fmi3Status fmi3UpdateDiscreteStates(fmi3Instance c, fmi3Boolean *needUpdate,
                                    fmi3Boolean *terminate, fmi3Boolean *nominalsChanged,
                                    fmi3Boolean *valuesChanged, fmi3Boolean *nextDefined,
                                    fmi3Float64 *nextTime) {
    (void)c;
    *needUpdate = fmi3False;
    *terminate = fmi3False;
    *nominalsChanged = fmi3False;
    *valuesChanged = fmi3False;
    *nextDefined = fmi3False;
    *nextTime = 0.0;
    return fmi3OK;
}

fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance c) {
    Model *m = (Model *)c;
    if (m->phase != PHASE_EVENT)
        return fail(m, "fmi3EnterContinuousTimeMode", "not in event mode");
    m->phase = PHASE_CONTINUOUS;
    return fmi3OK;
}

fmi3Status fmi3CompletedIntegratorStep(fmi3Instance c, fmi3Boolean noSetFMUStatePrior,
                                       fmi3Boolean *enterEventMode,
                                       fmi3Boolean *terminateSimulation) {
    (void)c, (void)noSetFMUStatePrior;
    *enterEventMode = fmi3False;
    *terminateSimulation = fmi3False;
    return fmi3OK;
}

fmi3Status fmi3SetTime(fmi3Instance c, fmi3Float64 time) {
    ((Model *)c)->time = time;       /* the dynamics are autonomous: nothing to recompute */
    return fmi3OK;
}

fmi3Status fmi3SetContinuousStates(fmi3Instance c, const fmi3Float64 x[], size_t nx) {
    Model *m = (Model *)c;
    if (nx != CMSGEN_FMU_NX) return fail(m, "fmi3SetContinuousStates", "wrong number of states");
    memcpy(m->v + CMSGEN_FMU_VR_X, x, nx * sizeof(fmi3Float64));
    touch(m);
    return fmi3OK;
}

fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance c, fmi3Float64 dx[], size_t nx) {
    Model *m = (Model *)c;
    if (nx != CMSGEN_FMU_NX)
        return fail(m, "fmi3GetContinuousStateDerivatives", "wrong number of states");
    if (update(m, "fmi3GetContinuousStateDerivatives") != fmi3OK) return fmi3Error;
    memcpy(dx, m->v + CMSGEN_FMU_VR_DX, nx * sizeof(fmi3Float64));
    return fmi3OK;
}

fmi3Status fmi3GetEventIndicators(fmi3Instance c, fmi3Float64 z[], size_t nz) {
    (void)z;
    return nz ? fail((Model *)c, "fmi3GetEventIndicators", "no event indicators") : fmi3OK;
}

fmi3Status fmi3GetContinuousStates(fmi3Instance c, fmi3Float64 x[], size_t nx) {
    Model *m = (Model *)c;
    if (nx != CMSGEN_FMU_NX) return fail(m, "fmi3GetContinuousStates", "wrong number of states");
    memcpy(x, m->v + CMSGEN_FMU_VR_X, nx * sizeof(fmi3Float64));
    return fmi3OK;
}

fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance c, fmi3Float64 x[], size_t nx) {
    Model *m = (Model *)c;
    if (nx != CMSGEN_FMU_NX)
        return fail(m, "fmi3GetNominalsOfContinuousStates", "wrong number of states");
    memcpy(x, nominals, nx * sizeof(fmi3Float64));
    return fmi3OK;
}

fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance c, size_t *n) {
    (void)c;
    *n = 0;
    return fmi3OK;
}

fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance c, size_t *n) {
    (void)c;
    *n = CMSGEN_FMU_NX;
    return fmi3OK;
}
