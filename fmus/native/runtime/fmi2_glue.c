/* fmi2_glue.c: the FMI 2.0 Co-Simulation interface of every native FMU, written once.
 *
 * A model (fmus/<Name>/model.c) provides model_initialize/evaluate/step/release and its state size
 * (model.h); its variable table comes generated (variables.c). Everything FMI is here:
 *
 * - lifecycle: fmi2Instantiate (checks the GUID and the interface type) .. fmi2FreeInstance, fmi2Reset;
 * - the call sequence of FMI 2.0 §4.2.4: a call in a state that does not allow it returns fmi2Error
 *   with a message saying what was called when, and leaves the instance as it was;
 * - get/set by value reference: every reference is bounds- and type-checked (fmi2Error naming it);
 *   a fixed parameter after fmi2ExitInitializationMode or an output is refused with fmi2Error;
 * - parameters are range-checked at fmi2ExitInitializationMode with the Python twin's messages
 *   (`<Model> '<instance>': mass = -1.0 kg is invalid: valid range is (0, inf)`): fmi2Error, and the
 *   instance can still be reset or freed;
 * - fmi2DoStep: non-finite inputs and failed steps return fmi2Discard with the state and outputs
 *   kept at their last valid values, in state stepFailed: the master goes back with fmi2SetFMUstate
 *   (and retries, say with a smaller step) or terminates;
 * - direct feedthrough: outputs recomputed from the inputs at the next get of an output after a set; if
 *   the inputs leave them uncomputable, that get returns fmi2Error, as every one after it until an
 *   input makes them computable (never the previous outputs with fmi2OK);
 * - the status returned is the status logged: a warning logged makes the call return fmi2Warning, and
 *   every message goes out in the category of its status (logStatusDiscard for an fmi2Discard);
 * - initialization mode: a get computes provisional outputs from the values set so far (libcosim
 *   iterates initial values that way); problems are reported at fmi2ExitInitializationMode;
 * - Model Exchange (FMI 2.0 §3.2) for a model that gives its ContinuousModel (model.h): the ME functions and
 *   the ME call sequence of §3.2.3, in the same masks as Co-Simulation's (an instance of one interface never
 *   enters the other's own states, and the functions of the other interface are refused);
 * - FMU state: get/set/free and serialization (fmu_state.c);
 * - fmi2Fatal only when the instance itself is broken (memory exhausted).
 */
#include "numerics/numerics.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "runtime/fmu_state.h"
#include "runtime/model.h"
#include "io/pyformat.h"
#include "io/resources.h"

#define N_VARS (model_info.n_variables)
#define VAR(vr) (model_info.variables[(vr)])

/* -- logging -------------------------------------------------------------------------------------- */

/* The LogCategories of modelDescription.xml (packaging/model_description.py LOG_CATEGORIES), by the
 * bit an instance keeps for each: a message at fmi2OK goes out as logEvents, every other one in the
 * category of its status. "logAll" names them all. */
enum { LOG_EVENTS, LOG_WARNING, LOG_DISCARD, LOG_ERROR, LOG_FATAL, N_LOG_CATEGORIES };
static const char *const LOG_CATEGORY[N_LOG_CATEGORIES] = {
    "logEvents", "logStatusWarning", "logStatusDiscard", "logStatusError", "logStatusFatal"};
#define LOG_ALL ((1u << N_LOG_CATEGORIES) - 1u)
/* loggingOn = fmi2False at fmi2Instantiate: what went wrong or needs attention, not the events */
#define LOG_STATUS (LOG_ALL & ~(1u << LOG_EVENTS))

static int category_index(fmi2Status status) {
    switch (status) {
    case fmi2Warning: return LOG_WARNING;
    case fmi2Discard: return LOG_DISCARD;
    case fmi2Error: return LOG_ERROR;
    case fmi2Fatal: return LOG_FATAL;
    default: return LOG_EVENTS;
    }
}

/* The logger's message is a printf format (FMI 2.0 §2.1.5). The text goes as the format itself with every
 * '%' doubled, and no arguments: a formatting logger prints the text, and a logger that cannot format (a
 * ctypes callback, which cannot receive variadic arguments; FMPy-style loggers print the format) still
 * gets all of it, with "%%" for '%'. */
static void send_text(fmi2CallbackLogger logger, fmi2ComponentEnvironment env, const char *name,
                      fmi2Status status, const char *text) {
    char escaped[4 * MESSAGE_SIZE];
    size_t n = 0;
    if (!logger) return;
    for (const char *c = text; *c && n + 2 < sizeof escaped; c++) {
        if (*c == '%') escaped[n++] = '%';
        escaped[n++] = *c;
    }
    escaped[n] = '\0';
    logger(env, name, status, LOG_CATEGORY[category_index(status)], escaped);
}

/* A message goes out when its category is on; an fmi2Error's or fmi2Fatal's always (the host must be
 * able to learn why a call failed, whatever it asked for). */
static void log_text(Instance *inst, fmi2Status status, const char *text) {
    if (status == fmi2Warning) inst->warned = 1;
    if (status < fmi2Error && !(inst->log_categories & (1u << category_index(status)))) return;
    send_text(inst->logger, inst->environment, inst->name, status, text);
}

/* "<Model> '<instance>': " + message, at the given status */
static void log_labelled(Instance *inst, fmi2Status status, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

static void log_labelled(Instance *inst, fmi2Status status, const char *fmt, ...) {
    char text[2 * MESSAGE_SIZE];
    int k = snprintf(text, sizeof text, "%s '%s': ", model_info.model_name, inst->name);
    va_list ap;
    va_start(ap, fmt);
    if (k >= 0 && (size_t)k < sizeof text) vsnprintf(text + k, sizeof text - (size_t)k, fmt, ap);
    va_end(ap);
    log_text(inst, status, text);
}

Status model_fail(Instance *inst, const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(inst->message, sizeof inst->message, fmt, ap);
    va_end(ap);
    return STATUS_ERROR;
}

/* a model's message at `status`, labelled; none while computing provisional outputs */
static void model_message(Instance *inst, fmi2Status status, const char *fmt, va_list ap) {
    if (inst->provisional) return;
    char text[MESSAGE_SIZE];
    vsnprintf(text, sizeof text, fmt, ap);
    log_labelled(inst, status, "%s", text);
}

void model_event(Instance *inst, const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    model_message(inst, fmi2OK, fmt, ap);
    va_end(ap);
}

void model_forward(Instance *inst, fmi2Status status, const char *text) {
    if (inst->provisional && status < fmi2Error) return;
    log_text(inst, status, text);
}

void model_warn(Instance *inst, const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    model_message(inst, fmi2Warning, fmt, ap);
    va_end(ap);
}

int variable_reference(const char *name) {
    for (int vr = 0; vr < N_VARS; vr++)
        if (strcmp(VAR(vr).name, name) == 0) return vr;
    return -1;
}

int all_finite(const double *x, size_t n) {
    for (size_t i = 0; i < n; i++)
        if (!isfinite(x[i])) return 0;
    return 1;
}

void *model_alloc(Instance *inst, size_t count, size_t size) {
    void *p = calloc(count ? count : 1, size ? size : 1);
    if (!p) model_fail(inst, "out of memory (%zu x %zu bytes)", count, size);
    return p;
}

/* -- the call sequence: FMI 2.0 §4.2.4, the table of which function each state allows ------------------- */

#define IN(p) (1u << (p))

/* the table's columns, one mask per row (functions with the same row share it). One mask serves both
 * interfaces: Co-Simulation's own states (stepComplete, stepFailed, ...) and Model Exchange's (eventMode,
 * continuousTimeMode) are never entered by an instance of the other; the states they share (instantiated,
 * initializationMode, terminated, error) allow the same calls in both tables, but where noted. */
#define ME_MODES (IN(PHASE_EVENT_MODE) | IN(PHASE_CONTINUOUS_TIME))
enum {
    /* fmi2FreeInstance, fmi2Reset and the FMU state functions: every state but stepInProgress and fatal */
    CALLS_ANY_SETTLED = IN(PHASE_INSTANTIATED) | IN(PHASE_INITIALIZATION) | IN(PHASE_STEP_COMPLETE) |
                        IN(PHASE_STEP_FAILED) | IN(PHASE_STEP_CANCELED) | IN(PHASE_TERMINATED) | IN(PHASE_ERROR) |
                        ME_MODES,
    CALLS_DEBUG_LOGGING = CALLS_ANY_SETTLED | IN(PHASE_STEP_IN_PROGRESS),
    CALLS_SETUP = IN(PHASE_INSTANTIATED),                   /* fmi2SetupExperiment, fmi2EnterInitializationMode */
    CALLS_EXIT_INIT = IN(PHASE_INITIALIZATION),
    CALLS_TERMINATE = IN(PHASE_STEP_COMPLETE) | IN(PHASE_STEP_FAILED) | ME_MODES,
    /* fmi2GetReal/Integer/Boolean/String, fmi2GetDirectionalDerivative */
    CALLS_GET = CALLS_ANY_SETTLED & ~IN(PHASE_INSTANTIATED),
    /* fmi2SetInteger/Boolean/String, fmi2SetRealInputDerivatives */
    CALLS_SET = IN(PHASE_INSTANTIATED) | IN(PHASE_INITIALIZATION) | IN(PHASE_STEP_COMPLETE) | IN(PHASE_EVENT_MODE),
    /* fmi2SetReal: also in continuousTimeMode (continuous inputs only, settable() says) */
    CALLS_SET_REAL = CALLS_SET | IN(PHASE_CONTINUOUS_TIME),
    CALLS_OUTPUT_DERIVATIVES = CALLS_GET & ~IN(PHASE_INITIALIZATION),
    CALLS_DO_STEP = IN(PHASE_STEP_COMPLETE),
    CALLS_CANCEL_STEP = IN(PHASE_STEP_IN_PROGRESS),
    /* Co-Simulation only: an ME instance is refused in terminated too (cosimulation_only) */
    CALLS_STATUS = IN(PHASE_STEP_COMPLETE) | IN(PHASE_STEP_IN_PROGRESS) | IN(PHASE_STEP_FAILED) | IN(PHASE_TERMINATED),
    /* Model Exchange only (FMI 2.0 §3.2.3); a Co-Simulation instance is refused in every state (model_exchange_only) */
    CALLS_ENTER_EVENT_MODE = ME_MODES,
    CALLS_NEW_DISCRETE_STATES = IN(PHASE_EVENT_MODE),
    CALLS_ENTER_CONTINUOUS_TIME = IN(PHASE_EVENT_MODE),
    CALLS_CONTINUOUS_TIME = IN(PHASE_CONTINUOUS_TIME),     /* fmi2CompletedIntegratorStep, fmi2SetTime, fmi2SetContinuousStates */
    /* fmi2GetEventIndicators, fmi2GetContinuousStates, fmi2GetDerivatives */
    CALLS_GET_STATES = IN(PHASE_INITIALIZATION) | ME_MODES | IN(PHASE_TERMINATED) | IN(PHASE_ERROR),
    CALLS_NOMINALS = CALLS_GET_STATES | IN(PHASE_INSTANTIATED),
};

static const char *phase_name(Phase p) {
    switch (p) {
    case PHASE_INSTANTIATED: return "instantiated (before fmi2EnterInitializationMode)";
    case PHASE_INITIALIZATION: return "initializationMode";
    case PHASE_STEP_COMPLETE: return "stepComplete";
    case PHASE_STEP_FAILED: return "stepFailed (the last fmi2DoStep returned fmi2Discard)";
    case PHASE_STEP_IN_PROGRESS: return "stepInProgress";
    case PHASE_STEP_CANCELED: return "stepCanceled";
    case PHASE_TERMINATED: return "terminated";
    case PHASE_FATAL: return "fatal";
    case PHASE_EVENT_MODE: return "eventMode";
    case PHASE_CONTINUOUS_TIME: return "continuousTimeMode";
    default: return "error (after a failed initialization)";
    }
}

/* 1 if `call` is allowed now, else an fmi2Error message and 0: the instance is left as it was, so a host
 * that made a wrong call can still go on (FMI 2.0 puts the master, not the FMU, in charge of the sequence) */
static int allowed(Instance *inst, const char *call, unsigned phases) {
    if (phases & IN(inst->phase)) return 1;
    const char *next = inst->phase == PHASE_STEP_FAILED ? ": fmi2SetFMUstate (to retry), fmi2Terminate or fmi2Reset "
                       "come next" : "";
    log_labelled(inst, fmi2Error, "%s called in state %s: FMI 2.0 (section %s) does not allow it there%s; nothing "
                 "was changed", call, phase_name(inst->phase), inst->model_exchange ? "3.2.3" : "4.2.4", next);
    return 0;
}

/* a function of the other interface: refused whatever the state, the instance unchanged */
static int interface_is(Instance *inst, const char *call, int model_exchange) {
    if (inst->model_exchange == model_exchange) return 1;
    log_labelled(inst, fmi2Error, "%s is a %s function, and this instance was instantiated for %s; nothing was changed",
                 call, model_exchange ? "Model Exchange" : "Co-Simulation",
                 inst->model_exchange ? "Model Exchange" : "Co-Simulation");
    return 0;
}

#define INSTANCE(c, call, phases, fail_status)                                                          \
    Instance *inst = (Instance *)(c);                                                                   \
    if (!inst) return fmi2Error;                                                                        \
    if (!allowed(inst, call, phases)) return fail_status;

/* the instance itself is broken (memory exhausted): fmi2Fatal, and only fmi2FreeInstance from now on */
static fmi2Status fatal(Instance *inst, const char *call) {
    log_labelled(inst, fmi2Fatal, "%s: out of memory; the instance cannot go on (free it)", call);
    inst->phase = PHASE_FATAL;
    return fmi2Fatal;
}

/* -- values ---------------------------------------------------------------------------------------- */

static void set_start_values(Instance *inst) {
    for (int vr = 0; vr < N_VARS; vr++) {
        const VarInfo *v = &VAR(vr);
        inst->real[vr] = 0.0;
        inst->integer[vr] = 0;
        switch (v->type) {
        case TYPE_REAL: inst->real[vr] = v->start; break;
        case TYPE_INTEGER:
        case TYPE_BOOLEAN: inst->integer[vr] = (int)v->start; break;
        case TYPE_STRING:
            free(inst->string[vr]);
            inst->string[vr] = text_copy(v->start_string ? v->start_string : "");
            break;
        }
    }
}

static const char *type_name(VarType t) {
    return t == TYPE_REAL ? "Real" : t == TYPE_INTEGER ? "Integer" : t == TYPE_BOOLEAN ? "Boolean" : "String";
}

/* both arrays given, every value reference in range and of the call's type, else fmi2Error naming the
 * first bad one */
static int check_references(Instance *inst, const fmi2ValueReference vr[], size_t nvr, const void *values,
                            VarType type, const char *call) {
    if (nvr > 0 && (!vr || !values)) {
        log_labelled(inst, fmi2Error, "%s: the %s array is NULL (%zu values asked for)", call,
                     vr ? "value" : "value reference", nvr);
        return 0;
    }
    for (size_t i = 0; i < nvr; i++) {
        if (vr[i] >= (fmi2ValueReference)N_VARS) {
            log_labelled(inst, fmi2Error, "%s: value reference %u is not a variable of this FMU (valid range: 0 to "
                         "%d, see modelDescription.xml)", call, (unsigned)vr[i], N_VARS - 1);
            return 0;
        }
        if (VAR(vr[i]).type != type) {
            const char *other = type_name(VAR(vr[i]).type);
            log_labelled(inst, fmi2Error, "%s: value reference %u is %s, a%s %s variable, not a%s %s (use the %s "
                         "functions)", call, (unsigned)vr[i], VAR(vr[i]).name, other[0] == 'I' ? "n" : "", other,
                         type_name(type)[0] == 'I' ? "n" : "", type_name(type), other);
            return 0;
        }
    }
    return 1;
}

/* "name = value" for the Python twin's messages, of the values in `values` (an instance's or a state's) */
static void describe_value_in(const Values *values, int vr, char *buf, size_t size) {
    char value[MESSAGE_SIZE];
    const VarInfo *v = &VAR(vr);
    if (v->type == TYPE_REAL) py_repr_double(values->real[vr], value, sizeof value);
    else if (v->type == TYPE_STRING) py_repr_string(values->string[vr], value, sizeof value);
    else if (v->type == TYPE_BOOLEAN) snprintf(value, sizeof value, "%s", values->integer[vr] ? "True" : "False");
    else snprintf(value, sizeof value, "%d", values->integer[vr]);
    text_set(buf, size, "%s = %s", v->name, value);
}

static Values values_of(Instance *inst) {
    Values values = {inst->real, inst->integer, inst->string};
    return values;
}

static void describe_value(Instance *inst, int vr, char *buf, size_t size) {
    Values values = values_of(inst);
    describe_value_in(&values, vr, buf, size);
}

/* Variable.check: 1 if the parameter's value is in its range */
static int value_ok(const Values *values, int vr) {
    const VarInfo *v = &VAR(vr);
    if (v->type == TYPE_REAL) {
        double x = values->real[vr];
        if (!isfinite(x)) return 0;
        if (v->has_min && !(v->exclusive ? x > v->min : x >= v->min)) return 0;
        if (v->has_max && !(v->exclusive ? x < v->max : x <= v->max)) return 0;
        return 1;
    }
    if (v->type == TYPE_INTEGER) {
        int x = values->integer[vr];
        if (v->n_choices) {
            int found = 0;
            for (int k = 0; k < v->n_choices; k++) found |= v->choices[k] == x;
            if (!found) return 0;
        }
        if (v->has_min && !(x >= v->min)) return 0;
        if (v->has_max && !(x <= v->max)) return 0;
    }
    return 1;
}

/* all parameter problems "p = v unit is invalid: valid range is R; ..." of `values` into buf; 0 if none
 * (also what fmu_state.c checks a deserialized state's parameters with) */
int parameter_problems_in(const Values *values, char *buf, size_t size) {
    int n = 0;
    buf[0] = '\0';
    for (int vr = 0; vr < N_VARS; vr++) {
        if (VAR(vr).causality != CAUSALITY_PARAMETER || value_ok(values, vr)) continue;
        char what[MESSAGE_SIZE];
        describe_value_in(values, vr, what, sizeof what);
        text_append(buf, size, "%s%s%s is invalid: valid range is %s", n ? "; " : "", what, VAR(vr).unit_suffix,
                    VAR(vr).range_text);
        n++;
    }
    return n;
}

static int parameter_problems(Instance *inst, char *buf, size_t size) {
    Values values = values_of(inst);
    return parameter_problems_in(&values, buf, size);
}

/* "a = nan, b = inf" of the non-finite Real values of one causality; 0 if all finite */
static int non_finite(Instance *inst, Causality causality, char *buf, size_t size) {
    int n = 0;
    buf[0] = '\0';
    const int *list = causality == CAUSALITY_INPUT ? inst->real_inputs : inst->real_outputs;
    int count = causality == CAUSALITY_INPUT ? inst->n_real_inputs : inst->n_real_outputs;
    for (int k = 0; k < count; k++) {
        int vr = list[k];
        if (isfinite(inst->real[vr])) continue;
        char what[256];
        describe_value(inst, vr, what, sizeof what);
        text_append(buf, size, "%s%s", n ? ", " : "", what);
        n++;
    }
    return n;
}

/* the outputs and the model state, to restore after a failed evaluation or step (the instance's buffers:
 * a step allocates nothing) */
typedef struct {
    double *real;
    int *integer;
    void *state;
} Saved;

static void save(Instance *inst, Saved *s) {
    s->real = inst->saved_real;
    s->integer = inst->saved_integer;
    s->state = inst->saved_state;
    memcpy(s->real, inst->real, sizeof(double) * (size_t)N_VARS);
    memcpy(s->integer, inst->integer, sizeof(int) * (size_t)N_VARS);
    memcpy(s->state, inst->state, model_state_size);
}

/* restore the outputs and the state (parameters and inputs are never written by a model) */
static void restore(Instance *inst, Saved *s) {
    for (int vr = 0; vr < N_VARS; vr++) {
        if (VAR(vr).causality != CAUSALITY_OUTPUT && VAR(vr).causality != CAUSALITY_LOCAL) continue;
        inst->real[vr] = s->real[vr];
        inst->integer[vr] = s->integer[vr];
    }
    memcpy(inst->state, s->state, model_state_size);
}

/* Recompute direct-feedthrough outputs; on failure log an fmi2Error from `call` and leave the outputs invalid:
 * inputs_changed stays set, so every get of an output fails the same way until an input makes them
 * computable again (the caller returns fmi2Error, never the previous outputs with fmi2OK). */
static int refresh_outputs(Instance *inst, const char *call) {
    char bad[MESSAGE_SIZE];
    Saved s;
    save(inst, &s);
    int ok;
    if (non_finite(inst, CAUSALITY_INPUT, bad, sizeof bad)) {
        text_set(inst->message, sizeof inst->message, "non-finite input: %s (valid range: finite)", bad);
        ok = 0;
    } else {
        ok = model_evaluate(inst) == STATUS_OK;
        if (ok && non_finite(inst, CAUSALITY_OUTPUT, bad, sizeof bad)) {
            text_set(inst->message, sizeof inst->message, "the evaluation produced non-finite outputs: %s", bad);
            ok = 0;
        }
    }
    if (!ok) {
        restore(inst, &s);
        log_labelled(inst, fmi2Error, "%s: the outputs cannot be computed from the present inputs: %s; they stay "
                     "invalid until an input makes them computable", call, inst->message);
    } else {
        inst->inputs_changed = 0;
    }
    return ok;
}

/* the state variables that are locals of their own (ContinuousModel.state_vrs), from the model's states */
static void sync_state_variables(Instance *inst) {
    const ContinuousModel *m = model_info.continuous;
    if (!m || !m->state_vrs || !m->n_states) return;
    double x[64];
    if (m->n_states > 64) return;
    m->get_states(inst, x);
    for (int i = 0; i < m->n_states; i++) inst->real[m->state_vrs[i]] = x[i];
}

void release_setup(Instance *inst) {
    model_release(inst);
    inst->provisional_setup = 0;
}

/* Initialization mode: outputs from the parameters and inputs set so far, silently (libcosim reads
 * them to propagate initial values, setting inputs and getting outputs many times); a failure leaves the
 * outputs as they were. The setup built for them is kept while only inputs change: a direct-feedthrough
 * model then only evaluates, and its data files are read again only when a parameter changed. */
static void provisional_outputs(Instance *inst) {
    if (!inst->init_dirty) return;
    inst->init_dirty = 0;
    char problems[MESSAGE_SIZE];
    if (parameter_problems(inst, problems, sizeof problems)) return;
    Saved s;
    save(inst, &s);
    inst->provisional = 1;
    int ok;
    if (inst->provisional_setup && !inst->parameters_changed && model_info.direct_feedthrough) {
        ok = model_evaluate(inst) == STATUS_OK;
    } else {
        release_setup(inst);
        ok = model_initialize(inst) == STATUS_OK;
        if (ok && model_info.direct_feedthrough) ok = model_evaluate(inst) == STATUS_OK;
        inst->provisional_setup = ok;
        inst->parameters_changed = 0;
        if (!ok) release_setup(inst);
    }
    if (ok) ok = !non_finite(inst, CAUSALITY_OUTPUT, problems, sizeof problems);
    if (!ok) restore(inst, &s);
    inst->initialized = 0;
    inst->provisional = 0;
}

/* -- FMI 2.0: common functions ----------------------------------------------------------------------- */

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }

const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories, const fmi2String categories[]) {
    INSTANCE(c, "fmi2SetDebugLogging", CALLS_DEBUG_LOGGING, fmi2Error)
    /* no categories: all of them (FMI 2.0 §2.1.5); else the named ones, all known or none changed */
    unsigned chosen = nCategories == 0 ? LOG_ALL : 0u;
    if (nCategories > 0 && !categories) {
        log_labelled(inst, fmi2Error, "fmi2SetDebugLogging: the categories array is NULL (%zu asked for)", nCategories);
        return fmi2Error;
    }
    for (size_t i = 0; i < nCategories; i++) {
        const char *name = categories[i] ? categories[i] : "";
        int found = strcmp(name, "logAll") == 0;
        if (found) chosen = LOG_ALL;
        for (int k = 0; k < N_LOG_CATEGORIES && !found; k++)
            if (strcmp(name, LOG_CATEGORY[k]) == 0) {
                chosen |= 1u << k;
                found = 1;
            }
        if (!found) {
            char quoted[512];
            py_repr_string(name, quoted, sizeof quoted);
            log_labelled(inst, fmi2Error, "fmi2SetDebugLogging: %s is not a log category of this FMU (those of "
                         "modelDescription.xml: logEvents, logStatusWarning, logStatusDiscard, logStatusError, "
                         "logStatusFatal, logAll); nothing was changed", quoted);
            return fmi2Error;
        }
    }
    if (loggingOn != fmi2False) inst->log_categories |= chosen;
    else inst->log_categories &= ~chosen;
    return fmi2OK;
}

static void free_instance(Instance *inst) {
    if (!inst) return;
    release_setup(inst);
    if (model_info.owned && inst->owned) model_info.owned->free_instance(inst);
    if (inst->string)
        for (int vr = 0; vr < N_VARS; vr++) free(inst->string[vr]);
    free(inst->string);
    free(inst->saved_real);
    free(inst->saved_integer);
    free(inst->saved_state);
    free(inst->real_inputs);
    free(inst->real_outputs);
    free(inst->real);
    free(inst->integer);
    free(inst->state);
    free(inst->resource_dir);
    free(inst->resource_uri);
    free(inst->name);
    free(inst);
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation, const fmi2CallbackFunctions *functions,
                              fmi2Boolean visible, fmi2Boolean loggingOn) {
    (void)visible;
    fmi2CallbackLogger logger = functions ? functions->logger : NULL;
    fmi2ComponentEnvironment env = functions ? functions->componentEnvironment : NULL;
    const char *name = instanceName ? instanceName : "";
    char text[1024];
    if (fmuType != fmi2CoSimulation && !(fmuType == fmi2ModelExchange && model_info.continuous)) {
        text_set(text, sizeof text, "%s '%s': fmi2Instantiate: this FMU implements FMI 2.0 Co-Simulation only, "
                 "not Model Exchange", model_info.model_name, name);
        send_text(logger, env, name, fmi2Error, text);
        return NULL;
    }
    if (!fmuGUID || strcmp(fmuGUID, model_info.guid) != 0) {
        text_set(text, sizeof text, "%s '%s': fmi2Instantiate: GUID %s does not match this binary's %s: the "
                 "modelDescription.xml belongs to another build", model_info.model_name, name,
                 fmuGUID ? fmuGUID : "(null)", model_info.guid);
        send_text(logger, env, name, fmi2Error, text);
        return NULL;
    }
    text_set(text, sizeof text, "%s '%s': fmi2Instantiate: out of memory", model_info.model_name, name);
    Instance *inst = calloc(1, sizeof *inst);
    if (!inst) {
        send_text(logger, env, name, fmi2Fatal, text);
        return NULL;
    }
    inst->logger = logger;
    inst->environment = env;
    inst->model_exchange = fmuType == fmi2ModelExchange;
    inst->log_categories = loggingOn != fmi2False ? LOG_ALL : LOG_STATUS;
    inst->name = text_copy(name);
    inst->real = calloc((size_t)N_VARS, sizeof(double));
    inst->integer = calloc((size_t)N_VARS, sizeof(int));
    inst->string = calloc((size_t)N_VARS, sizeof(char *));
    inst->state = calloc(1, model_state_size ? model_state_size : 1);
    inst->saved_real = calloc((size_t)N_VARS, sizeof(double));
    inst->saved_integer = calloc((size_t)N_VARS, sizeof(int));
    inst->saved_state = calloc(1, model_state_size ? model_state_size : 1);
    inst->real_inputs = calloc((size_t)N_VARS, sizeof(int));
    inst->real_outputs = calloc((size_t)N_VARS, sizeof(int));
    if (!inst->name || !inst->real || !inst->integer || !inst->string || !inst->state || !inst->saved_real ||
        !inst->saved_integer || !inst->saved_state || !inst->real_inputs || !inst->real_outputs) {
        free_instance(inst);
        send_text(logger, env, name, fmi2Fatal, text);
        return NULL;
    }
    for (int vr = 0; vr < N_VARS; vr++) {
        if (VAR(vr).type != TYPE_REAL) continue;
        if (VAR(vr).causality == CAUSALITY_INPUT) inst->real_inputs[inst->n_real_inputs++] = vr;
        if (VAR(vr).causality == CAUSALITY_OUTPUT) inst->real_outputs[inst->n_real_outputs++] = vr;
    }
    inst->resource_dir = resource_path_from_uri(fmuResourceLocation);
    if (fmuResourceLocation && fmuResourceLocation[0] && !(inst->resource_uri = text_copy(fmuResourceLocation))) {
        free_instance(inst);
        send_text(logger, env, name, fmi2Fatal, text);
        return NULL;
    }
    if (!inst->resource_dir && fmuResourceLocation && fmuResourceLocation[0])
        /* said now, not first when a data file is not found (FMI 2.0 §2.1.5: a file: URI, RFC 8089) */
        log_labelled(inst, fmi2Warning, "fmi2Instantiate: fmuResourceLocation '%s' is not a local file: URI "
                     "(file:///path): the FMU's data files in resources/ cannot be read", fmuResourceLocation);
    inst->phase = PHASE_INSTANTIATED;
    set_start_values(inst);
    return inst;
}

void fmi2FreeInstance(fmi2Component c) { free_instance((Instance *)c); }

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
    INSTANCE(c, "fmi2SetupExperiment", CALLS_SETUP, fmi2Error)
    (void)toleranceDefined; (void)tolerance; (void)stopTimeDefined; (void)stopTime;
    if (!isfinite(startTime)) {
        char g[FMT_G_SIZE];
        log_labelled(inst, fmi2Error, "fmi2SetupExperiment: start time = %s s is invalid: valid range is finite",
                     fmt_g(g, startTime, 6));
        return fmi2Error;
    }
    inst->start_time = inst->time = startTime;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
    INSTANCE(c, "fmi2EnterInitializationMode", CALLS_SETUP, fmi2Error)
    inst->phase = PHASE_INITIALIZATION;
    inst->init_dirty = 1;
    return fmi2OK;
}

/* logEvents: the initialization summary */
static void initialized_event(Instance *inst) {
    char g[FMT_G_SIZE];
    int n_parameters = 0;
    for (int vr = 0; vr < N_VARS; vr++) n_parameters += VAR(vr).causality == CAUSALITY_PARAMETER;
    log_labelled(inst, fmi2OK, "initialized at t = %s s: %d parameters in range, %d Real inputs, %d Real outputs%s",
                 fmt_g(g, inst->start_time, 9), n_parameters, inst->n_real_inputs, inst->n_real_outputs,
                 inst->warned ? " (with the warnings above)" : "");
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    INSTANCE(c, "fmi2ExitInitializationMode", CALLS_EXIT_INIT, fmi2Error)
    /* a warning logged here is fmi2Warning returned: a normalized q0, a non-finite input start value,
     * initial outputs that the inputs do not allow yet (not fmi2Error: masters differ in what the inputs
     * hold now -- libcosim copies not-yet-initialized outputs into them -- so only parameters fail) */
    inst->warned = 0;
    char problems[MESSAGE_SIZE];
    if (parameter_problems(inst, problems, sizeof problems)) {
        log_labelled(inst, fmi2Error, "%s", problems);
        inst->phase = PHASE_ERROR;
        return fmi2Error;
    }
    /* a non-finite input start value is set aside for the initial outputs and reported; every step
     * is discarded until the input is finite */
    double *held = malloc(sizeof(double) * (size_t)N_VARS);
    if (!held) return fatal(inst, "fmi2ExitInitializationMode");
    char bad[MESSAGE_SIZE];
    int n_bad = non_finite(inst, CAUSALITY_INPUT, bad, sizeof bad);
    memcpy(held, inst->real, sizeof(double) * (size_t)N_VARS);
    for (int vr = 0; vr < N_VARS; vr++)
        if (VAR(vr).type == TYPE_REAL && VAR(vr).causality == CAUSALITY_INPUT && !isfinite(inst->real[vr]))
            inst->real[vr] = VAR(vr).start;
    release_setup(inst);
    inst->message[0] = '\0';
    Status st = model_initialize(inst);
    for (int vr = 0; vr < N_VARS; vr++)
        if (VAR(vr).type == TYPE_REAL && VAR(vr).causality == CAUSALITY_INPUT) inst->real[vr] = held[vr];
    free(held);
    if (st != STATUS_OK) {
        log_labelled(inst, fmi2Error, "%s", inst->message[0] ? inst->message : "initialization failed");
        release_setup(inst);
        inst->phase = PHASE_ERROR;
        return fmi2Error;
    }
    if (n_bad)
        log_labelled(inst, fmi2Warning, "non-finite input start value %s (valid range: finite): the initial outputs "
                     "use the declared start, and every step is discarded until the input is finite", bad);
    inst->initialized = 1;
    /* Model Exchange enters eventMode (FMI 2.0 §3.2.3), Co-Simulation stepComplete */
    inst->phase = inst->model_exchange ? PHASE_EVENT_MODE : PHASE_STEP_COMPLETE;
    inst->time = inst->start_time;
    sync_state_variables(inst);
    if (model_info.direct_feedthrough) {
        if (!refresh_outputs(inst, "fmi2ExitInitializationMode")) return fmi2Error;
        initialized_event(inst);
        return inst->warned ? fmi2Warning : fmi2OK;
    }
    if (non_finite(inst, CAUSALITY_OUTPUT, bad, sizeof bad)) {
        log_labelled(inst, fmi2Error, "initialization produced non-finite outputs: %s", bad);
        release_setup(inst);
        inst->initialized = 0;
        inst->phase = PHASE_ERROR;
        return fmi2Error;
    }
    inst->inputs_changed = 0;
    initialized_event(inst);
    return inst->warned ? fmi2Warning : fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component c) {
    INSTANCE(c, "fmi2Terminate", CALLS_TERMINATE, fmi2Error)
    inst->phase = PHASE_TERMINATED;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component c) {
    INSTANCE(c, "fmi2Reset", CALLS_ANY_SETTLED, fmi2Error)
    release_setup(inst);
    memset(inst->state, 0, model_state_size);
    set_start_values(inst);
    inst->phase = PHASE_INSTANTIATED;
    inst->start_time = inst->time = 0.0;
    inst->initialized = inst->inputs_changed = inst->init_dirty = 0;
    return fmi2OK;
}

/* -- get and set --------------------------------------------------------------------------------------- */

/* Are the outputs functions of the present inputs (recomputed by model_evaluate after a set)? In Co-Simulation
 * those of a direct-feedthrough model; in Model Exchange every model's: its outputs are those of the host's
 * time, states and inputs, with no step between (a stateful model's evaluate computes them from its states). */
static int outputs_follow_inputs(const Instance *inst) { return model_info.direct_feedthrough || inst->model_exchange; }

/* Before a get: provisional outputs in initialization mode; after a set, the direct-feedthrough outputs
 * recomputed, when the get asks for an output. 0 (an fmi2Error logged) if they cannot be computed. */
static int outputs_ready(Instance *inst, const fmi2ValueReference vr[], size_t nvr, const char *call) {
    int wants_output = 0;
    for (size_t i = 0; i < nvr; i++)
        wants_output |= VAR(vr[i]).causality == CAUSALITY_OUTPUT || VAR(vr[i]).causality == CAUSALITY_LOCAL;
    if (!wants_output) return 1;
    if (inst->phase == PHASE_INITIALIZATION && !inst->initialized) provisional_outputs(inst);
    /* in stepFailed the outputs are those of the last successful step (fmi2LastSuccessfulTime), whatever
     * inputs the failed step was given */
    else if (outputs_follow_inputs(inst) && inst->inputs_changed &&
             (inst->phase == PHASE_STEP_COMPLETE || inst->phase == PHASE_TERMINATED ||
              inst->phase == PHASE_EVENT_MODE || inst->phase == PHASE_CONTINUOUS_TIME))
        return refresh_outputs(inst, call);
    return 1;
}

#define GET_PHASES CALLS_GET

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
    INSTANCE(c, "fmi2GetReal", GET_PHASES, fmi2Error)
    if (!check_references(inst, vr, nvr, value, TYPE_REAL, "getReal") ||
        !outputs_ready(inst, vr, nvr, "fmi2GetReal"))
        return fmi2Error;
    for (size_t i = 0; i < nvr; i++) value[i] = inst->real[vr[i]];
    return fmi2OK;
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[]) {
    INSTANCE(c, "fmi2GetInteger", GET_PHASES, fmi2Error)
    if (!check_references(inst, vr, nvr, value, TYPE_INTEGER, "getInteger") ||
        !outputs_ready(inst, vr, nvr, "fmi2GetInteger"))
        return fmi2Error;
    for (size_t i = 0; i < nvr; i++) value[i] = inst->integer[vr[i]];
    return fmi2OK;
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[]) {
    INSTANCE(c, "fmi2GetBoolean", GET_PHASES, fmi2Error)
    if (!check_references(inst, vr, nvr, value, TYPE_BOOLEAN, "getBoolean") ||
        !outputs_ready(inst, vr, nvr, "fmi2GetBoolean"))
        return fmi2Error;
    for (size_t i = 0; i < nvr; i++) value[i] = inst->integer[vr[i]] ? fmi2True : fmi2False;
    return fmi2OK;
}

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2String value[]) {
    INSTANCE(c, "fmi2GetString", GET_PHASES, fmi2Error)
    if (!check_references(inst, vr, nvr, value, TYPE_STRING, "getString")) return fmi2Error;
    for (size_t i = 0; i < nvr; i++) value[i] = inst->string[vr[i]];
    return fmi2OK;
}

/* may the variable be set now? (FMI 2.0 §4.2.4: parameters and inputs before initialization ends,
 * inputs after it; never outputs or calculated parameters; the states that allow no set at all are
 * refused by the table first) */
static int settable(Instance *inst, fmi2ValueReference vr, const char *call) {
    const VarInfo *v = &VAR(vr);
    const char *why = NULL;
    if (v->causality == CAUSALITY_OUTPUT || v->causality == CAUSALITY_CALCULATED_PARAMETER ||
        v->causality == CAUSALITY_LOCAL)
        why = "is computed by the FMU and cannot be set";
    else if (v->fixed && (inst->phase == PHASE_STEP_COMPLETE || inst->phase == PHASE_EVENT_MODE ||
                          inst->phase == PHASE_CONTINUOUS_TIME))
        why = "is a fixed parameter: it is set before fmi2ExitInitializationMode, not after";
    else if (inst->phase == PHASE_CONTINUOUS_TIME && v->causality != CAUSALITY_INPUT)
        why = "is not an input: in continuousTimeMode only continuous inputs are set (FMI 2.0 §3.2.3)";
    if (!why) return 1;
    log_labelled(inst, fmi2Error, "%s: %s %s; no value was changed", call, v->name, why);
    return 0;
}

static int check_settable(Instance *inst, const fmi2ValueReference vr[], size_t nvr, const char *call) {
    for (size_t i = 0; i < nvr; i++)
        if (!settable(inst, vr[i], call)) return 0;
    return 1;
}

static void after_set(Instance *inst, const fmi2ValueReference vr[], size_t nvr) {
    inst->inputs_changed = 1;
    if (inst->phase == PHASE_INITIALIZATION) inst->init_dirty = 1;
    for (size_t i = 0; i < nvr; i++)
        if (VAR(vr[i]).causality == CAUSALITY_PARAMETER) inst->parameters_changed = 1;
}

#define SET_PHASES CALLS_SET

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[]) {
    INSTANCE(c, "fmi2SetReal", CALLS_SET_REAL, fmi2Error)
    if (!check_references(inst, vr, nvr, value, TYPE_REAL, "setReal") || !check_settable(inst, vr, nvr, "setReal"))
        return fmi2Error;
    for (size_t i = 0; i < nvr; i++) inst->real[vr[i]] = value[i];
    after_set(inst, vr, nvr);
    return fmi2OK;
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Integer value[]) {
    INSTANCE(c, "fmi2SetInteger", SET_PHASES, fmi2Error)
    if (!check_references(inst, vr, nvr, value, TYPE_INTEGER, "setInteger") || !check_settable(inst, vr, nvr, "setInteger"))
        return fmi2Error;
    for (size_t i = 0; i < nvr; i++) inst->integer[vr[i]] = value[i];
    after_set(inst, vr, nvr);
    return fmi2OK;
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Boolean value[]) {
    INSTANCE(c, "fmi2SetBoolean", SET_PHASES, fmi2Error)
    if (!check_references(inst, vr, nvr, value, TYPE_BOOLEAN, "setBoolean") || !check_settable(inst, vr, nvr, "setBoolean"))
        return fmi2Error;
    for (size_t i = 0; i < nvr; i++) inst->integer[vr[i]] = value[i] != fmi2False;
    after_set(inst, vr, nvr);
    return fmi2OK;
}

/* strings longer than this are refused (a path or a library name; a larger one is a host's bug) */
#define MAX_STRING 65536

fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2String value[]) {
    INSTANCE(c, "fmi2SetString", SET_PHASES, fmi2Error)
    if (!check_references(inst, vr, nvr, value, TYPE_STRING, "setString") || !check_settable(inst, vr, nvr, "setString"))
        return fmi2Error;
    for (size_t i = 0; i < nvr; i++) {
        const char *s = value[i] ? value[i] : "";
        if (strlen(s) > MAX_STRING) {
            log_labelled(inst, fmi2Error, "setString: %s: a string of %zu characters is invalid: valid range is at "
                         "most %d characters", VAR(vr[i]).name, strlen(s), MAX_STRING);
            return fmi2Error;
        }
    }
    for (size_t i = 0; i < nvr; i++) {
        char *copy = text_copy(value[i] ? value[i] : "");
        if (!copy) return fatal(inst, "fmi2SetString");
        free(inst->string[vr[i]]);
        inst->string[vr[i]] = copy;
    }
    after_set(inst, vr, nvr);
    return fmi2OK;
}

/* -- what this FMU does not provide (modelDescription.xml says so) ----------------------------------- */

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference vUnknown_ref[], size_t nUnknown,
                                        const fmi2ValueReference vKnown_ref[], size_t nKnown,
                                        const fmi2Real dvKnown[], fmi2Real dvUnknown[]) {
    INSTANCE(c, "fmi2GetDirectionalDerivative", CALLS_GET, fmi2Error)
    (void)vUnknown_ref; (void)nUnknown; (void)vKnown_ref; (void)nKnown; (void)dvKnown; (void)dvUnknown;
    log_labelled(inst, fmi2Error, "fmi2GetDirectionalDerivative is not provided (providesDirectionalDerivative "
                 "is false)");
    return fmi2Error;
}

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[]) {
    INSTANCE(c, "fmi2SetRealInputDerivatives", CALLS_SET, fmi2Error)
    if (!interface_is(inst, "fmi2SetRealInputDerivatives", 0)) return fmi2Error;
    (void)vr; (void)nvr; (void)order; (void)value;
    log_labelled(inst, fmi2Error, "fmi2SetRealInputDerivatives is not provided (canInterpolateInputs is false)");
    return fmi2Error;
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                        const fmi2Integer order[], fmi2Real value[]) {
    INSTANCE(c, "fmi2GetRealOutputDerivatives", CALLS_OUTPUT_DERIVATIVES, fmi2Error)
    if (!interface_is(inst, "fmi2GetRealOutputDerivatives", 0)) return fmi2Error;
    (void)vr; (void)nvr; (void)order; (void)value;
    log_labelled(inst, fmi2Error, "fmi2GetRealOutputDerivatives is not provided (maxOutputDerivativeOrder is 0)");
    return fmi2Error;
}

fmi2Status fmi2CancelStep(fmi2Component c) {
    INSTANCE(c, "fmi2CancelStep", CALLS_CANCEL_STEP, fmi2Error)
    if (!interface_is(inst, "fmi2CancelStep", 0)) return fmi2Error;
    log_labelled(inst, fmi2Error, "fmi2CancelStep: fmi2DoStep never runs asynchronously here");
    return fmi2Error;
}

/* -- stepping -------------------------------------------------------------------------------------------- */

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
    (void)noSetFMUStatePriorToCurrentPoint;
    INSTANCE(c, "fmi2DoStep", CALLS_DO_STEP, fmi2Error)
    if (!interface_is(inst, "fmi2DoStep", 0)) return fmi2Error;
    if (!(isfinite(t) && fabs(t - inst->time) <= 1e-9 * fmax(1.0, fabs(inst->time)))) {
        char g1[FMT_G_SIZE], g2[FMT_G_SIZE];
        log_labelled(inst, fmi2Error, "communication point %s s is not where the last step ended (%s s): a step "
                     "cannot jump back or skip time", fmt_g(g1, t, 9), fmt_g(g2, inst->time, 9));
        return fmi2Error;
    }
    if (!(isfinite(h) && h > 0.0)) {
        char v[64];
        py_repr_double(h, v, sizeof v);
        log_labelled(inst, fmi2Error, "communication step size = %s s is invalid: valid range is (0, inf)", v);
        return fmi2Error;
    }
    char bad[MESSAGE_SIZE], gt[FMT_G_SIZE], gh[FMT_G_SIZE];     /* formatted only for a message */
    if (non_finite(inst, CAUSALITY_INPUT, bad, sizeof bad)) {
        log_labelled(inst, fmi2Discard, "at t = %s s, non-finite input: %s (valid range: finite); the step was "
                     "rejected and the state kept", fmt_g(gt, t, 9), bad);
        inst->phase = PHASE_STEP_FAILED;
        return fmi2Discard;
    }
    Saved s;
    save(inst, &s);
    inst->message[0] = '\0';
    int ok = model_step(inst, t - inst->start_time, h) == STATUS_OK;
    if (ok && non_finite(inst, CAUSALITY_OUTPUT, bad, sizeof bad)) {
        text_set(inst->message, sizeof inst->message, "the step from t = %s s produced non-finite outputs: %s",
                 fmt_g(gt, t, 9), bad);
        ok = 0;
    }
    if (!ok) {
        restore(inst, &s);
            log_labelled(inst, fmi2Discard, "step from t = %s s by %s s failed: %s; the state was kept at its last valid "
                     "value", fmt_g(gt, t, 9), fmt_g(gh, h, 9), inst->message);
        inst->phase = PHASE_STEP_FAILED;
        return fmi2Discard;
    }
    inst->time = t + h;
    inst->inputs_changed = 0;
    sync_state_variables(inst);
    return fmi2OK;
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value) {
    INSTANCE(c, "fmi2GetStatus", CALLS_STATUS, fmi2Error)
    if (!interface_is(inst, "fmi2GetStatus", 0)) return fmi2Error;
    if (s != fmi2DoStepStatus || !value) {
        log_labelled(inst, fmi2Discard, "fmi2GetStatus: only fmi2DoStepStatus is defined for fmi2Status");
        return fmi2Discard;
    }
    *value = fmi2OK;    /* fmi2DoStep is synchronous: never pending */
    return fmi2OK;
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value) {
    INSTANCE(c, "fmi2GetRealStatus", CALLS_STATUS, fmi2Error)
    if (!interface_is(inst, "fmi2GetRealStatus", 0)) return fmi2Error;
    if (s != fmi2LastSuccessfulTime || !value) {
        log_labelled(inst, fmi2Discard, "fmi2GetRealStatus: only fmi2LastSuccessfulTime is defined for fmi2Real");
        return fmi2Discard;
    }
    *value = inst->time;
    return fmi2OK;
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value) {
    INSTANCE(c, "fmi2GetIntegerStatus", CALLS_STATUS, fmi2Error)
    if (!interface_is(inst, "fmi2GetIntegerStatus", 0)) return fmi2Error;
    (void)s; (void)value;
    log_labelled(inst, fmi2Discard, "fmi2GetIntegerStatus: no status of type fmi2Integer is defined");
    return fmi2Discard;
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value) {
    INSTANCE(c, "fmi2GetBooleanStatus", CALLS_STATUS, fmi2Error)
    if (!interface_is(inst, "fmi2GetBooleanStatus", 0)) return fmi2Error;
    if (s != fmi2Terminated || !value) {
        log_labelled(inst, fmi2Discard, "fmi2GetBooleanStatus: only fmi2Terminated is defined for fmi2Boolean");
        return fmi2Discard;
    }
    *value = fmi2False;   /* these FMUs never end a simulation themselves: a discard is a failed step */
    return fmi2OK;
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value) {
    INSTANCE(c, "fmi2GetStringStatus", CALLS_STATUS, fmi2Error)
    if (!interface_is(inst, "fmi2GetStringStatus", 0)) return fmi2Error;
    if (s != fmi2PendingStatus || !value) {
        log_labelled(inst, fmi2Discard, "fmi2GetStringStatus: only fmi2PendingStatus is defined for fmi2String");
        return fmi2Discard;
    }
    *value = "";
    return fmi2OK;
}

/* -- FMI 2.0: Model Exchange (§3.2) ------------------------------------------------------------------ */

#define ME_INSTANCE(c, call, phases)                                                                    \
    INSTANCE(c, call, phases, fmi2Error)                                                                \
    if (!interface_is(inst, call, 1)) return fmi2Error;

#define N_STATES (model_info.continuous ? model_info.continuous->n_states : 0)
#define N_INDICATORS (model_info.continuous ? model_info.continuous->n_event_indicators : 0)

/* an array argument of `n` values where the FMU has `expected` */
static int sized(Instance *inst, const char *call, const void *array, size_t n, int expected, const char *what) {
    if (n != (size_t)expected) {
        log_labelled(inst, fmi2Error, "%s: %zu %s asked for; this FMU has %d (modelDescription.xml)", call, n, what,
                     expected);
        return 0;
    }
    if (n > 0 && !array) {
        log_labelled(inst, fmi2Error, "%s: the array is NULL (%zu values)", call, n);
        return 0;
    }
    return 1;
}

fmi2Status fmi2EnterEventMode(fmi2Component c) {
    ME_INSTANCE(c, "fmi2EnterEventMode", CALLS_ENTER_EVENT_MODE)
    inst->phase = PHASE_EVENT_MODE;
    return fmi2OK;
}

/* the outputs of the present time, states and inputs, before the model's event functions read them */
static int outputs_current(Instance *inst, const char *call) {
    int settled = inst->phase == PHASE_EVENT_MODE || inst->phase == PHASE_CONTINUOUS_TIME || inst->phase == PHASE_TERMINATED;
    if (!(settled && outputs_follow_inputs(inst) && inst->inputs_changed)) return 1;
    return refresh_outputs(inst, call);
}

fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *info) {
    ME_INSTANCE(c, "fmi2NewDiscreteStates", CALLS_NEW_DISCRETE_STATES)
    if (!info) { log_labelled(inst, fmi2Error, "fmi2NewDiscreteStates: fmi2EventInfo is NULL"); return fmi2Error; }
    EventUpdate ev = {0, 0, 0, 0, 0.0};
    inst->warned = 0;
    if (model_info.continuous->event_update) {
        if (!outputs_current(inst, "fmi2NewDiscreteStates")) return fmi2Error;
        inst->message[0] = '\0';
        if (model_info.continuous->event_update(inst, &ev) != STATUS_OK) {
            char g[FMT_G_SIZE];
            log_labelled(inst, fmi2Error, "fmi2NewDiscreteStates at t = %s s: %s", fmt_g(g, inst->time, 9),
                         inst->message);
            return fmi2Error;
        }
        if (ev.values_changed) {
            inst->inputs_changed = 1;     /* outputs of the changed states at the next get */
            sync_state_variables(inst);
        }
    }
    /* the model's discrete changes are made in one call: the event iteration ends with it */
    info->newDiscreteStatesNeeded = fmi2False;
    info->terminateSimulation = ev.terminate ? fmi2True : fmi2False;
    info->nominalsOfContinuousStatesChanged = ev.nominals_changed ? fmi2True : fmi2False;
    info->valuesOfContinuousStatesChanged = ev.values_changed ? fmi2True : fmi2False;
    info->nextEventTimeDefined = ev.next_time_defined ? fmi2True : fmi2False;
    info->nextEventTime = ev.next_time_defined ? ev.next_time + inst->start_time : 0.0;
    return inst->warned ? fmi2Warning : fmi2OK;
}

fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c) {
    ME_INSTANCE(c, "fmi2EnterContinuousTimeMode", CALLS_ENTER_CONTINUOUS_TIME)
    inst->phase = PHASE_CONTINUOUS_TIME;
    return fmi2OK;
}

fmi2Status fmi2CompletedIntegratorStep(fmi2Component c, fmi2Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi2Boolean *enterEventMode, fmi2Boolean *terminateSimulation) {
    (void)noSetFMUStatePriorToCurrentPoint;
    ME_INSTANCE(c, "fmi2CompletedIntegratorStep", CALLS_CONTINUOUS_TIME)
    if (!enterEventMode || !terminateSimulation) {
        log_labelled(inst, fmi2Error, "fmi2CompletedIntegratorStep: NULL argument");
        return fmi2Error;
    }
    *enterEventMode = fmi2False;
    *terminateSimulation = fmi2False;
    return fmi2OK;
}

fmi2Status fmi2SetTime(fmi2Component c, fmi2Real time) {
    ME_INSTANCE(c, "fmi2SetTime", CALLS_CONTINUOUS_TIME)
    if (!isfinite(time)) {
        char v[64];
        py_repr_double(time, v, sizeof v);
        log_labelled(inst, fmi2Error, "fmi2SetTime: time = %s s is invalid: valid range is finite", v);
        return fmi2Error;
    }
    inst->time = time;
    if (model_info.continuous->set_time) {
        inst->message[0] = '\0';
        if (model_info.continuous->set_time(inst, time - inst->start_time) != STATUS_OK) {
            char g[FMT_G_SIZE];
            log_labelled(inst, fmi2Error, "fmi2SetTime(%s): %s", fmt_g(g, time, 9), inst->message);
            return fmi2Error;
        }
        inst->inputs_changed = 1;           /* outputs of the new time: recomputed at the next get */
    }
    return fmi2OK;
}

fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx) {
    ME_INSTANCE(c, "fmi2SetContinuousStates", CALLS_CONTINUOUS_TIME)
    if (!sized(inst, "fmi2SetContinuousStates", x, nx, N_STATES, "states")) return fmi2Error;
    if (nx == 0) return fmi2OK;
    for (size_t i = 0; i < nx; i++)
        if (!isfinite(x[i])) {
            char v[64];
            py_repr_double(x[i], v, sizeof v);
            log_labelled(inst, fmi2Error, "fmi2SetContinuousStates: x[%zu] = %s is invalid: valid range is finite; "
                         "the states were not changed", i + 1, v);
            return fmi2Error;
        }
    model_info.continuous->set_states(inst, x);
    sync_state_variables(inst);
    inst->inputs_changed = 1;               /* direct-feedthrough outputs of the new states: at the next get */
    return fmi2OK;
}

fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real derivatives[], size_t nx) {
    ME_INSTANCE(c, "fmi2GetDerivatives", CALLS_GET_STATES)
    if (!sized(inst, "fmi2GetDerivatives", derivatives, nx, N_STATES, "derivatives")) return fmi2Error;
    if (inst->phase == PHASE_INITIALIZATION && !inst->initialized) provisional_outputs(inst);   /* the initial states */
    if (nx == 0) return fmi2OK;
    if (inst->phase == PHASE_ERROR) {
        /* for a host's diagnosis (FMI 2.0 §3.2.3 allows the call there): the derivatives last computed, not new
         * ones from states an error left undefined */
        for (size_t i = 0; i < nx; i++) derivatives[i] = inst->real[model_info.continuous->derivative_vrs[i]];
        return fmi2OK;
    }
    char bad[MESSAGE_SIZE];
    if (non_finite(inst, CAUSALITY_INPUT, bad, sizeof bad)) {
        log_labelled(inst, fmi2Error, "fmi2GetDerivatives: non-finite input: %s (valid range: finite)", bad);
        return fmi2Error;
    }
    inst->message[0] = '\0';
    if (model_info.continuous->derivatives(inst, derivatives) != STATUS_OK || !all_finite(derivatives, nx)) {
        log_labelled(inst, fmi2Error, "fmi2GetDerivatives at t = %s s: %s", fmt_g(bad, inst->time, 9),
                     inst->message[0] ? inst->message : "the derivatives are not finite");
        return fmi2Error;
    }
    for (size_t i = 0; i < nx; i++) inst->real[model_info.continuous->derivative_vrs[i]] = derivatives[i];
    return fmi2OK;
}

fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real eventIndicators[], size_t ni) {
    ME_INSTANCE(c, "fmi2GetEventIndicators", CALLS_GET_STATES)
    if (!sized(inst, "fmi2GetEventIndicators", eventIndicators, ni, N_INDICATORS, "event indicators")) return fmi2Error;
    if (inst->phase == PHASE_INITIALIZATION && !inst->initialized) provisional_outputs(inst);   /* the initial states */
    else if (!outputs_current(inst, "fmi2GetEventIndicators")) return fmi2Error;
    if (ni == 0) return fmi2OK;
    inst->message[0] = '\0';
    if (model_info.continuous->event_indicators(inst, eventIndicators) != STATUS_OK || !all_finite(eventIndicators, ni)) {
        char g[FMT_G_SIZE];
        log_labelled(inst, fmi2Error, "fmi2GetEventIndicators at t = %s s: %s", fmt_g(g, inst->time, 9),
                     inst->message[0] ? inst->message : "the event indicators are not finite");
        return fmi2Error;
    }
    return fmi2OK;
}

fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx) {
    ME_INSTANCE(c, "fmi2GetContinuousStates", CALLS_GET_STATES)
    if (!sized(inst, "fmi2GetContinuousStates", x, nx, N_STATES, "states")) return fmi2Error;
    if (inst->phase == PHASE_INITIALIZATION && !inst->initialized) provisional_outputs(inst);   /* the initial states */
    if (nx) model_info.continuous->get_states(inst, x);
    return fmi2OK;
}

fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x_nominal[], size_t nx) {
    ME_INSTANCE(c, "fmi2GetNominalsOfContinuousStates", CALLS_NOMINALS)
    if (!sized(inst, "fmi2GetNominalsOfContinuousStates", x_nominal, nx, N_STATES, "states")) return fmi2Error;
    if (nx) model_info.continuous->nominals(inst, x_nominal);
    return fmi2OK;
}

/* -- FMU state ------------------------------------------------------------------------------------------ */

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *FMUstate) {
    INSTANCE(c, "fmi2GetFMUstate", CALLS_ANY_SETTLED, fmi2Error)
    if (!FMUstate) { log_labelled(inst, fmi2Error, "fmi2GetFMUstate: FMUstate is NULL"); return fmi2Error; }
    /* captured as it is: outputs not yet recomputed after a set are recomputed after a restore */
    FmuState *s = fmu_state_capture(inst, (FmuState *)*FMUstate);
    if (!s) return fatal(inst, "fmi2GetFMUstate");
    *FMUstate = s;
    return fmi2OK;
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate) {
    INSTANCE(c, "fmi2SetFMUstate", CALLS_ANY_SETTLED, fmi2Error)
    if (!FMUstate) { log_labelled(inst, fmi2Error, "fmi2SetFMUstate: FMUstate is NULL"); return fmi2Error; }
    inst->message[0] = '\0';
    if (fmu_state_restore(inst, (const FmuState *)FMUstate) != STATUS_OK) {
        log_labelled(inst, fmi2Error, "fmi2SetFMUstate failed: %s", inst->message);
        return fmi2Error;
    }
    char g[FMT_G_SIZE];
    log_labelled(inst, fmi2OK, "fmi2SetFMUstate: back to t = %s s, state %s", fmt_g(g, inst->time, 9),
                 phase_name(inst->phase));
    return fmi2OK;
}

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *FMUstate) {
    INSTANCE(c, "fmi2FreeFMUstate", CALLS_ANY_SETTLED, fmi2Error)
    if (FMUstate) {
        fmu_state_free((FmuState *)*FMUstate);
        *FMUstate = NULL;
    }
    return fmi2OK;
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate FMUstate, size_t *size) {
    INSTANCE(c, "fmi2SerializedFMUstateSize", CALLS_ANY_SETTLED, fmi2Error)
    if (!FMUstate || !size) { log_labelled(inst, fmi2Error, "fmi2SerializedFMUstateSize: NULL argument"); return fmi2Error; }
    *size = fmu_state_serialized_size((const FmuState *)FMUstate);
    return fmi2OK;
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate FMUstate, fmi2Byte serializedState[], size_t size) {
    INSTANCE(c, "fmi2SerializeFMUstate", CALLS_ANY_SETTLED, fmi2Error)
    if (!FMUstate || !serializedState) { log_labelled(inst, fmi2Error, "fmi2SerializeFMUstate: NULL argument"); return fmi2Error; }
    size_t need = fmu_state_serialized_size((const FmuState *)FMUstate);
    if (size < need) {
        log_labelled(inst, fmi2Error, "fmi2SerializeFMUstate: the buffer holds %zu bytes, the state needs %zu", size, need);
        return fmi2Error;
    }
    fmu_state_serialize((const FmuState *)FMUstate, (unsigned char *)serializedState);
    return fmi2OK;
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serializedState[], size_t size, fmi2FMUstate *FMUstate) {
    INSTANCE(c, "fmi2DeSerializeFMUstate", CALLS_ANY_SETTLED, fmi2Error)
    if (!serializedState || !FMUstate) { log_labelled(inst, fmi2Error, "fmi2DeSerializeFMUstate: NULL argument"); return fmi2Error; }
    inst->message[0] = '\0';
    FmuState *s = fmu_state_deserialize(inst, (const unsigned char *)serializedState, size);
    if (!s) {
        log_labelled(inst, fmi2Error, "fmi2DeSerializeFMUstate: %s", inst->message);
        return fmi2Error;
    }
    if (*FMUstate) fmu_state_free((FmuState *)*FMUstate);
    *FMUstate = s;
    return fmi2OK;
}
