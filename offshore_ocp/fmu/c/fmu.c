/* FMI 2.0 co-simulation around a discrete-time component that steps at one period.
 *
 * The component is two CasADi-generated functions (fmu_functions.c) and a description of
 * its variables (fmu_model.h), both written by `ocp export-fmu`:
 *
 *     FMU_INIT(inputs, parameters, column 0)             -> (state, outputs)
 *     FMU_STEP(state, inputs, parameters, column k, k+1) -> (next state, outputs)
 *
 * The columns are those of a table the FMU carries (the plant's sea: the pulley's motion
 * and what the motion reference unit read, per period); a component without one gets
 * none. The outputs after fmi2ExitInitializationMode are FMU_INIT's; fmi2DoStep from t_k
 * to t_k + PERIOD gives FMU_STEP's. While the instance is being initialised, fmi2GetReal
 * of an output evaluates FMU_INIT on the inputs set so far (nothing is kept), so a master
 * that propagates the initial values sees them.
 *
 * Every refusal returns fmi2Error and logs one line naming the variable or the argument
 * and the reason: a communication step other than PERIOD, a value outside a variable's
 * [min, max] or not finite, a step past the table's end, a state that is not finite. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"
#include "fmu_model.h"
#include "fmu_functions.h"

#define DIM(n) ((n) > 0 ? (n) : 1)
#define N_VARS (N_IN + N_OUT + N_PAR)

typedef enum { INSTANTIATED, INITIALIZATION, STEPPING, TERMINATED } phase_t;

/* What fmi2GetFMUstate saves: everything that changes while the instance runs. */
typedef struct {
    phase_t phase;
    long k;                          /* periods stepped since the start */
    double time, in[DIM(N_IN)], par[DIM(N_PAR)], out[DIM(N_OUT)], state[DIM(N_STATE)];
} snapshot_t;

typedef struct {
    fmi2CallbackLogger logger;
    fmi2ComponentEnvironment env;
    char *name;
    int logging;
    snapshot_t s;
    const casadi_real **arg;
    casadi_real **res;
    casadi_int *iw;
    casadi_real *w;
    int mem_init, mem_step;
} instance_t;

static void say(instance_t *c, fmi2Status status, const char *category, const char *fmt, ...) {
    if (!c || !c->logger || (status == fmi2OK && !c->logging)) return;
    char text[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(text, sizeof text, fmt, ap);
    va_end(ap);
    c->logger(c->env, c->name, status, category, "%s", text);
}

static fmi2Status refuse(instance_t *c, const char *fmt, ...) {
    char text[480];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(text, sizeof text, fmt, ap);
    va_end(ap);
    say(c, fmi2Error, "logStatusError", "%s", text);
    return fmi2Error;
}

static void start_values(instance_t *c) {
    static const double in0[DIM(N_IN)] = IN_START, par0[DIM(N_PAR)] = PAR_START;
    memset(&c->s, 0, sizeof c->s);
    memcpy(c->s.in, in0, sizeof c->s.in);
    memcpy(c->s.par, par0, sizeof c->s.par);
    c->s.phase = INSTANTIATED;
}

static const double *column(long k) {
#if TABLE_ROWS > 0
    return FMU_TABLE + (size_t)k * TABLE_ROWS;
#else
    (void)k;
    return NULL;
#endif
}

static int all_finite(const double *v, int n) {
    for (int i = 0; i < n; ++i) if (!isfinite(v[i])) return 0;
    return 1;
}

/* FMU_INIT into (state, out); 0 on success. */
static int run_init(instance_t *c, double *state, double *out) {
    c->arg[0] = c->s.in; c->arg[1] = c->s.par; c->arg[2] = column(0);
    c->res[0] = state; c->res[1] = out;
    return FMU_INIT(c->arg, c->res, c->iw, c->w, c->mem_init);
}

static int work_sizes(casadi_int *arg, casadi_int *res, casadi_int *iw, casadi_int *w) {
    casadi_int a[2], r[2], i[2], x[2];
    if (FMU_INIT_WORK(&a[0], &r[0], &i[0], &x[0]) || FMU_STEP_WORK(&a[1], &r[1], &i[1], &x[1])) return 1;
    *arg = a[0] > a[1] ? a[0] : a[1]; *res = r[0] > r[1] ? r[0] : r[1];
    *iw = i[0] > i[1] ? i[0] : i[1]; *w = x[0] > x[1] ? x[0] : x[1];
    return 0;
}

/* ---- inquiry ---------------------------------------------------------------------- */

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component comp, fmi2Boolean on, size_t n, const fmi2String categories[]) {
    (void)n; (void)categories;
    if (!comp) return fmi2Error;
    ((instance_t *)comp)->logging = on ? 1 : 0;
    return fmi2OK;
}

/* ---- life cycle ------------------------------------------------------------------- */

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String resources,
                              const fmi2CallbackFunctions *functions, fmi2Boolean visible, fmi2Boolean logging) {
    (void)resources; (void)visible;
    instance_t probe = {functions ? functions->logger : NULL, functions ? functions->componentEnvironment : NULL,
                        (char *)(name ? name : "?"), 1};
    if (type != fmi2CoSimulation) {
        refuse(&probe, "fmi2Instantiate: fmuType %d: this FMU is co-simulation only", (int)type);
        return NULL;
    }
    if (!guid || strcmp(guid, MODEL_GUID) != 0) {
        refuse(&probe, "fmi2Instantiate: guid %s: this binary is %s (another export of the file?)",
               guid ? guid : "(none)", MODEL_GUID);
        return NULL;
    }
    casadi_int sz_arg, sz_res, sz_iw, sz_w;
    if (work_sizes(&sz_arg, &sz_res, &sz_iw, &sz_w)) {
        refuse(&probe, "fmi2Instantiate: the generated functions report no work sizes");
        return NULL;
    }
    instance_t *c = calloc(1, sizeof *c);
    if (!c) return NULL;
    c->logger = probe.logger;
    c->env = probe.env;
    c->name = malloc(strlen(probe.name) + 1);
    c->arg = malloc(DIM(sz_arg) * sizeof *c->arg);
    c->res = malloc(DIM(sz_res) * sizeof *c->res);
    c->iw = malloc(DIM(sz_iw) * sizeof *c->iw);
    c->w = malloc(DIM(sz_w) * sizeof *c->w);
    if (!c->name || !c->arg || !c->res || !c->iw || !c->w) {
        free(c->name); free(c->arg); free(c->res); free(c->iw); free(c->w); free(c);
        return NULL;
    }
    strcpy(c->name, probe.name);
    c->logging = logging ? 1 : 0;
    FMU_INIT_INCREF();
    FMU_STEP_INCREF();
    c->mem_init = FMU_INIT_CHECKOUT();
    c->mem_step = FMU_STEP_CHECKOUT();
    start_values(c);
    say(c, fmi2OK, "logAll", "instantiated %s", MODEL_IDENTIFIER);
    return c;
}

void fmi2FreeInstance(fmi2Component comp) {
    instance_t *c = comp;
    if (!c) return;
    FMU_INIT_RELEASE(c->mem_init);
    FMU_STEP_RELEASE(c->mem_step);
    FMU_INIT_DECREF();
    FMU_STEP_DECREF();
    free(c->arg); free(c->res); free(c->iw); free(c->w); free(c->name);
    free(c);
}

fmi2Status fmi2SetupExperiment(fmi2Component comp, fmi2Boolean tol_defined, fmi2Real tol, fmi2Real start,
                               fmi2Boolean stop_defined, fmi2Real stop) {
    instance_t *c = comp;
    (void)tol_defined; (void)tol;
    if (!c) return fmi2Error;
    if (c->s.phase != INSTANTIATED) return refuse(c, "fmi2SetupExperiment: only before the initialization");
    if (start != 0.0) return refuse(c, "fmi2SetupExperiment: startTime %g s: this FMU starts at t = 0", start);
#if TABLE_ROWS > 0
    double end = (TABLE_COLS - 1) * PERIOD;
    if (stop_defined && stop > end * (1 + 1e-12))
        return refuse(c, "fmi2SetupExperiment: stopTime %g s: the sea in this FMU ends at %g s "
                         "(closed_loop.duration_s of the file)", stop, end);
#else
    (void)stop_defined; (void)stop;
#endif
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component comp) {
    instance_t *c = comp;
    if (!c) return fmi2Error;
    if (c->s.phase != INSTANTIATED) return refuse(c, "fmi2EnterInitializationMode: called twice");
    c->s.phase = INITIALIZATION;
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component comp) {
    instance_t *c = comp;
    if (!c) return fmi2Error;
    if (c->s.phase != INITIALIZATION) return refuse(c, "fmi2ExitInitializationMode: not in initialization mode");
    if (run_init(c, c->s.state, c->s.out)) return refuse(c, "fmi2ExitInitializationMode: the initial step failed");
    if (!all_finite(c->s.state, N_STATE) || !all_finite(c->s.out, N_OUT))
        return refuse(c, "fmi2ExitInitializationMode: the initial state is not finite");
    c->s.phase = STEPPING;
    c->s.time = 0.0;
    c->s.k = 0;
    return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component comp) {
    instance_t *c = comp;
    if (!c) return fmi2Error;
    c->s.phase = TERMINATED;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component comp) {
    instance_t *c = comp;
    if (!c) return fmi2Error;
    start_values(c);
    return fmi2OK;
}

/* ---- values ----------------------------------------------------------------------- */

static const char *VAR_NAMES[DIM(N_VARS)] = VARIABLE_NAMES;
static const double VAR_MIN[DIM(N_VARS)] = VARIABLE_MIN, VAR_MAX[DIM(N_VARS)] = VARIABLE_MAX;

static double *slot(instance_t *c, fmi2ValueReference vr) {
    if (vr < N_IN) return &c->s.in[vr];
    if (vr < N_IN + N_OUT) return &c->s.out[vr - N_IN];
    if (vr < N_VARS) return &c->s.par[vr - N_IN - N_OUT];
    return NULL;
}

fmi2Status fmi2GetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t n, fmi2Real value[]) {
    instance_t *c = comp;
    if (!c) return fmi2Error;
    double preview_state[DIM(N_STATE)], preview_out[DIM(N_OUT)];
    const double *out = c->s.out;
    if (c->s.phase == INSTANTIATED || c->s.phase == INITIALIZATION) {
        for (size_t i = 0; i < n; ++i)
            if (vr[i] >= N_IN && vr[i] < N_IN + N_OUT) {
                if (run_init(c, preview_state, preview_out)) return refuse(c, "fmi2GetReal: the initial step failed");
                out = preview_out;
                break;
            }
    }
    for (size_t i = 0; i < n; ++i) {
        if (vr[i] >= N_VARS) return refuse(c, "fmi2GetReal: value reference %u: no such variable", vr[i]);
        value[i] = (vr[i] >= N_IN && vr[i] < N_IN + N_OUT) ? out[vr[i] - N_IN] : *slot(c, vr[i]);
    }
    return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t n, const fmi2Real value[]) {
    instance_t *c = comp;
    if (!c) return fmi2Error;
    for (size_t i = 0; i < n; ++i) {
        if (vr[i] >= N_VARS) return refuse(c, "fmi2SetReal: value reference %u: no such variable", vr[i]);
        const char *name = VAR_NAMES[vr[i]];
        if (vr[i] >= N_IN && vr[i] < N_IN + N_OUT) return refuse(c, "fmi2SetReal: %s: an output", name);
        if (isnan(value[i])) return refuse(c, "fmi2SetReal: %s: NaN (not a number)", name);
        if (!(value[i] >= VAR_MIN[vr[i]] && value[i] <= VAR_MAX[vr[i]]))
            return refuse(c, "fmi2SetReal: %s = %g: outside [%g, %g]", name, value[i], VAR_MIN[vr[i]], VAR_MAX[vr[i]]);
    }
    for (size_t i = 0; i < n; ++i) *slot(c, vr[i]) = value[i];
    return fmi2OK;
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer value[]) {
    (void)vr; (void)value;
    return n ? refuse(c, "fmi2GetInteger: this FMU has no integer variables") : fmi2OK;
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean value[]) {
    (void)vr; (void)value;
    return n ? refuse(c, "fmi2GetBoolean: this FMU has no boolean variables") : fmi2OK;
}

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String value[]) {
    (void)vr; (void)value;
    return n ? refuse(c, "fmi2GetString: this FMU has no string variables") : fmi2OK;
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer value[]) {
    (void)vr; (void)value;
    return n ? refuse(c, "fmi2SetInteger: this FMU has no integer variables") : fmi2OK;
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean value[]) {
    (void)vr; (void)value;
    return n ? refuse(c, "fmi2SetBoolean: this FMU has no boolean variables") : fmi2OK;
}

fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String value[]) {
    (void)vr; (void)value;
    return n ? refuse(c, "fmi2SetString: this FMU has no string variables") : fmi2OK;
}

/* ---- state save and restore ------------------------------------------------------- */

fmi2Status fmi2GetFMUstate(fmi2Component comp, fmi2FMUstate *state) {
    instance_t *c = comp;
    if (!c || !state) return fmi2Error;
    snapshot_t *s = *state ? *state : malloc(sizeof *s);
    if (!s) return refuse(c, "fmi2GetFMUstate: out of memory");
    *s = c->s;
    *state = s;
    return fmi2OK;
}

fmi2Status fmi2SetFMUstate(fmi2Component comp, fmi2FMUstate state) {
    instance_t *c = comp;
    if (!c) return fmi2Error;
    if (!state) return refuse(c, "fmi2SetFMUstate: no state given");
    c->s = *(snapshot_t *)state;
    return fmi2OK;
}

fmi2Status fmi2FreeFMUstate(fmi2Component comp, fmi2FMUstate *state) {
    (void)comp;
    if (state && *state) {
        free(*state);
        *state = NULL;
    }
    return fmi2OK;
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component comp, fmi2FMUstate state, size_t *size) {
    (void)comp; (void)state;
    *size = sizeof(snapshot_t);
    return fmi2OK;
}

fmi2Status fmi2SerializeFMUstate(fmi2Component comp, fmi2FMUstate state, fmi2Byte bytes[], size_t size) {
    if (!state || size < sizeof(snapshot_t)) return refuse(comp, "fmi2SerializeFMUstate: %zu bytes: %zu needed",
                                                          size, sizeof(snapshot_t));
    memcpy(bytes, state, sizeof(snapshot_t));
    return fmi2OK;
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component comp, const fmi2Byte bytes[], size_t size, fmi2FMUstate *state) {
    if (size != sizeof(snapshot_t)) return refuse(comp, "fmi2DeSerializeFMUstate: %zu bytes: a state of this "
                                                        "FMU has %zu", size, sizeof(snapshot_t));
    snapshot_t *s = malloc(sizeof *s);
    if (!s) return fmi2Error;
    memcpy(s, bytes, sizeof *s);
    *state = s;
    return fmi2OK;
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[], size_t nu,
                                        const fmi2ValueReference z[], size_t nz, const fmi2Real du[], fmi2Real dz[]) {
    (void)u; (void)nu; (void)z; (void)nz; (void)du; (void)dz;
    return refuse(c, "fmi2GetDirectionalDerivative: not provided (providesDirectionalDerivative is false)");
}

/* ---- co-simulation ---------------------------------------------------------------- */

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                       const fmi2Integer order[], const fmi2Real value[]) {
    (void)vr; (void)n; (void)order; (void)value;
    return refuse(c, "fmi2SetRealInputDerivatives: the inputs are held over a period (canInterpolateInputs false)");
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                        const fmi2Integer order[], fmi2Real value[]) {
    (void)vr; (void)n; (void)order; (void)value;
    return refuse(c, "fmi2GetRealOutputDerivatives: not provided (maxOutputDerivativeOrder 0)");
}

fmi2Status fmi2DoStep(fmi2Component comp, fmi2Real t, fmi2Real h, fmi2Boolean no_prior) {
    instance_t *c = comp;
    (void)no_prior;
    if (!c) return fmi2Error;
    if (c->s.phase != STEPPING) return refuse(c, "fmi2DoStep: the instance is not initialised (or terminated)");
    if (fabs(h - PERIOD) > 1e-9 * PERIOD)
        return refuse(c, "fmi2DoStep: communication step %.9g s: this FMU steps at its period %.9g s only", h, PERIOD);
    if (fabs(t - c->s.time) > 1e-9 * (PERIOD + fabs(t)))
        return refuse(c, "fmi2DoStep: currentCommunicationPoint %.9g s: the instance is at %.9g s", t, c->s.time);
#if TABLE_ROWS > 0
    if (c->s.k + 1 >= TABLE_COLS)
        return refuse(c, "fmi2DoStep: t = %g s: the sea in this FMU ends at %g s (closed_loop.duration_s)",
                      t, (TABLE_COLS - 1) * PERIOD);
#endif
    double next[DIM(N_STATE)], out[DIM(N_OUT)];
    c->arg[0] = c->s.state; c->arg[1] = c->s.in; c->arg[2] = c->s.par;
    c->arg[3] = column(c->s.k); c->arg[4] = column(c->s.k + 1);
    c->res[0] = next; c->res[1] = out;
    if (FMU_STEP(c->arg, c->res, c->iw, c->w, c->mem_step)) return refuse(c, "fmi2DoStep: t = %g s: the step failed", t);
    if (!all_finite(next, N_STATE) || !all_finite(out, N_OUT))
        return refuse(c, "fmi2DoStep: t = %g s: the state is not finite after the step (diverged)", t);
    memcpy(c->s.state, next, sizeof next);
    memcpy(c->s.out, out, sizeof out);
    c->s.k += 1;
    c->s.time = c->s.k * PERIOD;
    return fmi2OK;
}

fmi2Status fmi2CancelStep(fmi2Component c) {
    return refuse(c, "fmi2CancelStep: every step finishes before fmi2DoStep returns");
}

static fmi2Status no_status(fmi2Component c, const char *what) {
    return refuse(c, "%s: every step finishes before fmi2DoStep returns; there is no pending status", what);
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value) {
    (void)s; (void)value;
    return no_status(c, "fmi2GetStatus");
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value) {
    instance_t *i = c;
    if (i && s == fmi2LastSuccessfulTime) {
        *value = i->s.time;
        return fmi2OK;
    }
    return no_status(c, "fmi2GetRealStatus");
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value) {
    (void)s; (void)value;
    return no_status(c, "fmi2GetIntegerStatus");
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value) {
    (void)s; (void)value;
    return no_status(c, "fmi2GetBooleanStatus");
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value) {
    (void)s; (void)value;
    return no_status(c, "fmi2GetStringStatus");
}
