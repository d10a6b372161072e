/* fmi2_glue.c: the FMI 2.0 interface (Co-Simulation and Model Exchange) of every native FMU, written once.
 *
 * A model (fmus/<Name>/model.c) provides model_initialize/evaluate/step/release and its state size
 * (model.h); its variable table comes generated (variables.c). The work behind each call is shared with the
 * FMI 3.0 glue (runtime/instance.c); what is FMI 2.0's own is here:
 *
 * - lifecycle: fmi2Instantiate (checks the GUID and the interface type) .. fmi2FreeInstance, fmi2Reset;
 * - the call sequence of FMI 2.0 §4.2.4 (§3.2.3 for Model Exchange): a call in a state that does not allow it
 *   returns fmi2Error with a message saying what was called when, and leaves the instance as it was;
 * - get/set by value reference: every reference is bounds- and type-checked (fmi2Error naming it);
 *   a fixed parameter after fmi2ExitInitializationMode or an output is refused with fmi2Error;
 * - parameters are range-checked at fmi2ExitInitializationMode (fmi2Error; the instance can still be reset
 *   or freed);
 * - fmi2DoStep: non-finite inputs and failed steps return fmi2Discard with the state and outputs kept at their
 *   last valid values, in state stepFailed: the master goes back with fmi2SetFMUstate (and retries, say with a
 *   smaller step) or terminates;
 * - the logger's message is a printf format (FMI 2.0 §2.1.5): every '%' of a text is doubled;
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

#include "fmi2/fmi2Functions.h"
#include "runtime/fmu_state.h"
#include "runtime/instance.h"
#include "runtime/model.h"
#include "io/pyformat.h"
#include "io/resources.h"

#define N_VARS (model_info.n_variables)
#define VAR(vr) (model_info.variables[(vr)])

/* -- logging: the fmi2CallbackLogger -------------------------------------------------------------------- */

/* The logger's message is a printf format (FMI 2.0 §2.1.5). The text goes as the format itself with every
 * '%' doubled, and no arguments: a formatting logger prints the text, and a logger that cannot format (a
 * ctypes callback, which cannot receive variadic arguments; FMPy-style loggers print the format) still
 * gets all of it, with "%%" for '%'. */
static void send_text(fmi2CallbackLogger logger, fmi2ComponentEnvironment env, const char *name,
                      Status status, const char *category, const char *text) {
    char escaped[4 * MESSAGE_SIZE];
    size_t n = 0;
    if (!logger) return;
    for (const char *c = text; *c && n + 2 < sizeof escaped; c++) {
        if (*c == '%') escaped[n++] = '%';
        escaped[n++] = *c;
    }
    escaped[n] = '\0';
    logger(env, name, (fmi2Status)status, category, escaped);
}

static void send_fmi2(const Instance *inst, Status status, const char *category, const char *text) {
    send_text((fmi2CallbackLogger)inst->logger, inst->environment, inst->name, status, category, text);
}

static const Standard FMI2 = {"FMI 2.0", "fmi2", "3.2.3", {"Real", "Integer", "Boolean", "String"}, send_fmi2};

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
    log_labelled(inst, STATUS_ERROR, "%s called in state %s: FMI 2.0 (section %s) does not allow it there%s; nothing "
                 "was changed", call, phase_name(inst->phase), inst->model_exchange ? "3.2.3" : "4.2.4", next);
    return 0;
}

/* a function of the other interface: refused whatever the state, the instance unchanged */
static int interface_is(Instance *inst, const char *call, int model_exchange) {
    if (inst->model_exchange == model_exchange) return 1;
    log_labelled(inst, STATUS_ERROR, "%s is a %s function, and this instance was instantiated for %s; nothing was changed",
                 call, model_exchange ? "Model Exchange" : "Co-Simulation",
                 inst->model_exchange ? "Model Exchange" : "Co-Simulation");
    return 0;
}

#define INSTANCE(c, call, phases, fail_status)                                                          \
    Instance *inst = (Instance *)(c);                                                                   \
    if (!inst) return fmi2Error;                                                                        \
    if (!allowed(inst, call, phases)) return fail_status;



/* -- values ---------------------------------------------------------------------------------------- */

/* both arrays given, every value reference in range and of the call's type, else fmi2Error naming the
 * first bad one */
static int check_references(Instance *inst, const fmi2ValueReference vr[], size_t nvr, const void *values,
                            VarType type, const char *call) {
    if (nvr > 0 && (!vr || !values)) {
        log_labelled(inst, STATUS_ERROR, "%s: the %s array is NULL (%zu values asked for)", call,
                     vr ? "value" : "value reference", nvr);
        return 0;
    }
    for (size_t i = 0; i < nvr; i++) {
        if (vr[i] >= (fmi2ValueReference)N_VARS) {
            log_labelled(inst, STATUS_ERROR, "%s: value reference %u is not a variable of this FMU (valid range: 0 to "
                         "%d, see modelDescription.xml)", call, (unsigned)vr[i], N_VARS - 1);
            return 0;
        }
        if (VAR(vr[i]).type != type) {
            const char *other = type_name(inst, VAR(vr[i]).type);
            log_labelled(inst, STATUS_ERROR, "%s: value reference %u is %s, a%s %s variable, not a%s %s (use the %s "
                         "functions)", call, (unsigned)vr[i], VAR(vr[i]).name, other[0] == 'I' ? "n" : "", other,
                         type_name(inst, type)[0] == 'I' ? "n" : "", type_name(inst, type), other);
            return 0;
        }
    }
    return 1;
}


/* -- FMI 2.0: common functions ----------------------------------------------------------------------- */

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }

const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories, const fmi2String categories[]) {
    INSTANCE(c, "fmi2SetDebugLogging", CALLS_DEBUG_LOGGING, fmi2Error)
    return set_log_categories(inst, loggingOn != fmi2False, nCategories, categories, "fmi2SetDebugLogging")
               ? fmi2OK : fmi2Error;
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
        send_text(logger, env, name, STATUS_ERROR, log_category(STATUS_ERROR), text);
        return NULL;
    }
    if (!fmuGUID || strcmp(fmuGUID, model_info.guid) != 0) {
        text_set(text, sizeof text, "%s '%s': fmi2Instantiate: GUID %s does not match this binary's %s: the "
                 "modelDescription.xml belongs to another build", model_info.model_name, name,
                 fmuGUID ? fmuGUID : "(null)", model_info.guid);
        send_text(logger, env, name, STATUS_ERROR, log_category(STATUS_ERROR), text);
        return NULL;
    }
    text_set(text, sizeof text, "%s '%s': fmi2Instantiate: out of memory", model_info.model_name, name);
    Instance *inst = instance_new(&FMI2, name, fmuType == fmi2ModelExchange, loggingOn != fmi2False);
    if (!inst) {
        send_text(logger, env, name, STATUS_FATAL, log_category(STATUS_FATAL), text);
        return NULL;
    }
    inst->logger = (void (*)(void))logger;
    inst->environment = env;
    inst->resource_dir = resource_path_from_uri(fmuResourceLocation);
    if (fmuResourceLocation && fmuResourceLocation[0] && !(inst->resource_uri = text_copy(fmuResourceLocation))) {
        instance_free(inst);
        send_text(logger, env, name, STATUS_FATAL, log_category(STATUS_FATAL), text);
        return NULL;
    }
    if (!inst->resource_dir && fmuResourceLocation && fmuResourceLocation[0])
        /* said now, not first when a data file is not found (FMI 2.0 §2.1.5: a file: URI, RFC 8089) */
        log_labelled(inst, STATUS_WARNING, "fmi2Instantiate: fmuResourceLocation '%s' is not a local file: URI "
                     "(file:///path): the FMU's data files in resources/ cannot be read", fmuResourceLocation);
    return inst;
}

void fmi2FreeInstance(fmi2Component c) { instance_free((Instance *)c); }

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
    INSTANCE(c, "fmi2SetupExperiment", CALLS_SETUP, fmi2Error)
    (void)toleranceDefined; (void)tolerance; (void)stopTimeDefined; (void)stopTime;
    if (!isfinite(startTime)) {
        char g[FMT_G_SIZE];
        log_labelled(inst, STATUS_ERROR, "fmi2SetupExperiment: start time = %s s is invalid: valid range is finite",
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

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    INSTANCE(c, "fmi2ExitInitializationMode", CALLS_EXIT_INIT, fmi2Error)
    return (fmi2Status)instance_exit_initialization(inst, "fmi2ExitInitializationMode");
}

fmi2Status fmi2Terminate(fmi2Component c) {
    INSTANCE(c, "fmi2Terminate", CALLS_TERMINATE, fmi2Error)
    inst->phase = PHASE_TERMINATED;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component c) {
    INSTANCE(c, "fmi2Reset", CALLS_ANY_SETTLED, fmi2Error)
    instance_reset(inst);
    return fmi2OK;
}

/* -- get and set --------------------------------------------------------------------------------------- */

/* does a get of these (checked) references ask for an output? */
static int asks_output(const fmi2ValueReference vr[], size_t nvr) {
    for (size_t i = 0; i < nvr; i++)
        if (VAR(vr[i]).causality == CAUSALITY_OUTPUT || VAR(vr[i]).causality == CAUSALITY_LOCAL) return 1;
    return 0;
}

#define GET_CHECKS(call, type, short_call)                                                               \
    INSTANCE(c, call, CALLS_GET, fmi2Error)                                                             \
    if (!check_references(inst, vr, nvr, value, type, short_call) ||                                    \
        !outputs_ready(inst, asks_output(vr, nvr), call))                                               \
        return fmi2Error;

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
    GET_CHECKS("fmi2GetReal", TYPE_REAL, "getReal")
    for (size_t i = 0; i < nvr; i++) value[i] = inst->real[vr[i]];
    return fmi2OK;
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[]) {
    GET_CHECKS("fmi2GetInteger", TYPE_INTEGER, "getInteger")
    for (size_t i = 0; i < nvr; i++) value[i] = inst->integer[vr[i]];
    return fmi2OK;
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[]) {
    GET_CHECKS("fmi2GetBoolean", TYPE_BOOLEAN, "getBoolean")
    for (size_t i = 0; i < nvr; i++) value[i] = inst->integer[vr[i]] ? fmi2True : fmi2False;
    return fmi2OK;
}

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2String value[]) {
    INSTANCE(c, "fmi2GetString", CALLS_GET, fmi2Error)
    if (!check_references(inst, vr, nvr, value, TYPE_STRING, "getString")) return fmi2Error;
    for (size_t i = 0; i < nvr; i++) value[i] = inst->string[vr[i]];
    return fmi2OK;
}

/* every reference settable now (instance.c settable); 1 if a parameter is among them in *any_parameter */
static int check_settable(Instance *inst, const fmi2ValueReference vr[], size_t nvr, const char *call,
                          int *any_parameter) {
    *any_parameter = 0;
    for (size_t i = 0; i < nvr; i++) {
        if (!settable(inst, (int)vr[i], call)) return 0;
        *any_parameter |= VAR(vr[i]).causality == CAUSALITY_PARAMETER;
    }
    return 1;
}

#define SET_CHECKS(call, phases, type, short_call)                                                       \
    INSTANCE(c, call, phases, fmi2Error)                                                                \
    int any_parameter;                                                                                  \
    if (!check_references(inst, vr, nvr, value, type, short_call) ||                                    \
        !check_settable(inst, vr, nvr, short_call, &any_parameter))                                     \
        return fmi2Error;

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[]) {
    SET_CHECKS("fmi2SetReal", CALLS_SET_REAL, TYPE_REAL, "setReal")
    for (size_t i = 0; i < nvr; i++) inst->real[vr[i]] = value[i];
    after_set(inst, any_parameter);
    return fmi2OK;
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Integer value[]) {
    SET_CHECKS("fmi2SetInteger", CALLS_SET, TYPE_INTEGER, "setInteger")
    for (size_t i = 0; i < nvr; i++) inst->integer[vr[i]] = value[i];
    after_set(inst, any_parameter);
    return fmi2OK;
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Boolean value[]) {
    SET_CHECKS("fmi2SetBoolean", CALLS_SET, TYPE_BOOLEAN, "setBoolean")
    for (size_t i = 0; i < nvr; i++) inst->integer[vr[i]] = value[i] != fmi2False;
    after_set(inst, any_parameter);
    return fmi2OK;
}

fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2String value[]) {
    SET_CHECKS("fmi2SetString", CALLS_SET, TYPE_STRING, "setString")
    for (size_t i = 0; i < nvr; i++)
        if (!string_fits(inst, (int)vr[i], value[i], "setString")) return fmi2Error;
    for (size_t i = 0; i < nvr; i++)
        if (!set_string(inst, (int)vr[i], value[i], "fmi2SetString")) return fmi2Fatal;
    after_set(inst, any_parameter);
    return fmi2OK;
}

/* -- what this FMU does not provide (modelDescription.xml says so) ----------------------------------- */

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference vUnknown_ref[], size_t nUnknown,
                                        const fmi2ValueReference vKnown_ref[], size_t nKnown,
                                        const fmi2Real dvKnown[], fmi2Real dvUnknown[]) {
    INSTANCE(c, "fmi2GetDirectionalDerivative", CALLS_GET, fmi2Error)
    (void)vUnknown_ref; (void)nUnknown; (void)vKnown_ref; (void)nKnown; (void)dvKnown; (void)dvUnknown;
    log_labelled(inst, STATUS_ERROR, "fmi2GetDirectionalDerivative is not provided (providesDirectionalDerivative "
                 "is false)");
    return fmi2Error;
}

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[]) {
    INSTANCE(c, "fmi2SetRealInputDerivatives", CALLS_SET, fmi2Error)
    if (!interface_is(inst, "fmi2SetRealInputDerivatives", 0)) return fmi2Error;
    (void)vr; (void)nvr; (void)order; (void)value;
    log_labelled(inst, STATUS_ERROR, "fmi2SetRealInputDerivatives is not provided (canInterpolateInputs is false)");
    return fmi2Error;
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                        const fmi2Integer order[], fmi2Real value[]) {
    INSTANCE(c, "fmi2GetRealOutputDerivatives", CALLS_OUTPUT_DERIVATIVES, fmi2Error)
    if (!interface_is(inst, "fmi2GetRealOutputDerivatives", 0)) return fmi2Error;
    (void)vr; (void)nvr; (void)order; (void)value;
    log_labelled(inst, STATUS_ERROR, "fmi2GetRealOutputDerivatives is not provided (maxOutputDerivativeOrder is 0)");
    return fmi2Error;
}

fmi2Status fmi2CancelStep(fmi2Component c) {
    INSTANCE(c, "fmi2CancelStep", CALLS_CANCEL_STEP, fmi2Error)
    if (!interface_is(inst, "fmi2CancelStep", 0)) return fmi2Error;
    log_labelled(inst, STATUS_ERROR, "fmi2CancelStep: fmi2DoStep never runs asynchronously here");
    return fmi2Error;
}

/* -- stepping -------------------------------------------------------------------------------------------- */

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
    (void)noSetFMUStatePriorToCurrentPoint;
    INSTANCE(c, "fmi2DoStep", CALLS_DO_STEP, fmi2Error)
    if (!interface_is(inst, "fmi2DoStep", 0)) return fmi2Error;
    return (fmi2Status)instance_do_step(inst, t, h);
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value) {
    INSTANCE(c, "fmi2GetStatus", CALLS_STATUS, fmi2Error)
    if (!interface_is(inst, "fmi2GetStatus", 0)) return fmi2Error;
    if (s != fmi2DoStepStatus || !value) {
        log_labelled(inst, STATUS_DISCARD, "fmi2GetStatus: only fmi2DoStepStatus is defined for fmi2Status");
        return fmi2Discard;
    }
    *value = fmi2OK;    /* fmi2DoStep is synchronous: never pending */
    return fmi2OK;
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value) {
    INSTANCE(c, "fmi2GetRealStatus", CALLS_STATUS, fmi2Error)
    if (!interface_is(inst, "fmi2GetRealStatus", 0)) return fmi2Error;
    if (s != fmi2LastSuccessfulTime || !value) {
        log_labelled(inst, STATUS_DISCARD, "fmi2GetRealStatus: only fmi2LastSuccessfulTime is defined for fmi2Real");
        return fmi2Discard;
    }
    *value = inst->time;
    return fmi2OK;
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value) {
    INSTANCE(c, "fmi2GetIntegerStatus", CALLS_STATUS, fmi2Error)
    if (!interface_is(inst, "fmi2GetIntegerStatus", 0)) return fmi2Error;
    (void)s; (void)value;
    log_labelled(inst, STATUS_DISCARD, "fmi2GetIntegerStatus: no status of type fmi2Integer is defined");
    return fmi2Discard;
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value) {
    INSTANCE(c, "fmi2GetBooleanStatus", CALLS_STATUS, fmi2Error)
    if (!interface_is(inst, "fmi2GetBooleanStatus", 0)) return fmi2Error;
    if (s != fmi2Terminated || !value) {
        log_labelled(inst, STATUS_DISCARD, "fmi2GetBooleanStatus: only fmi2Terminated is defined for fmi2Boolean");
        return fmi2Discard;
    }
    *value = fmi2False;   /* these FMUs never end a simulation themselves: a discard is a failed step */
    return fmi2OK;
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value) {
    INSTANCE(c, "fmi2GetStringStatus", CALLS_STATUS, fmi2Error)
    if (!interface_is(inst, "fmi2GetStringStatus", 0)) return fmi2Error;
    if (s != fmi2PendingStatus || !value) {
        log_labelled(inst, STATUS_DISCARD, "fmi2GetStringStatus: only fmi2PendingStatus is defined for fmi2String");
        return fmi2Discard;
    }
    *value = "";
    return fmi2OK;
}


/* -- FMI 2.0: Model Exchange (§3.2) ------------------------------------------------------------------ */

#define ME_INSTANCE(c, call, phases)                                                                    \
    INSTANCE(c, call, phases, fmi2Error)                                                                \
    if (!interface_is(inst, call, 1)) return fmi2Error;

fmi2Status fmi2EnterEventMode(fmi2Component c) {
    ME_INSTANCE(c, "fmi2EnterEventMode", CALLS_ENTER_EVENT_MODE)
    inst->phase = PHASE_EVENT_MODE;
    return fmi2OK;
}

fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *info) {
    ME_INSTANCE(c, "fmi2NewDiscreteStates", CALLS_NEW_DISCRETE_STATES)
    if (!info) { log_labelled(inst, STATUS_ERROR, "fmi2NewDiscreteStates: fmi2EventInfo is NULL"); return fmi2Error; }
    EventUpdate ev;
    Status st = me_update_discrete_states(inst, &ev, "fmi2NewDiscreteStates");
    if (st > STATUS_WARNING) return (fmi2Status)st;
    /* the model's discrete changes are made in one call: the event iteration ends with it */
    info->newDiscreteStatesNeeded = fmi2False;
    info->terminateSimulation = ev.terminate ? fmi2True : fmi2False;
    info->nominalsOfContinuousStatesChanged = ev.nominals_changed ? fmi2True : fmi2False;
    info->valuesOfContinuousStatesChanged = ev.values_changed ? fmi2True : fmi2False;
    info->nextEventTimeDefined = ev.next_time_defined ? fmi2True : fmi2False;
    info->nextEventTime = ev.next_time_defined ? ev.next_time : 0.0;
    return (fmi2Status)st;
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
        log_labelled(inst, STATUS_ERROR, "fmi2CompletedIntegratorStep: NULL argument");
        return fmi2Error;
    }
    *enterEventMode = fmi2False;
    *terminateSimulation = fmi2False;
    return fmi2OK;
}

fmi2Status fmi2SetTime(fmi2Component c, fmi2Real time) {
    ME_INSTANCE(c, "fmi2SetTime", CALLS_CONTINUOUS_TIME)
    return (fmi2Status)me_set_time(inst, time, "fmi2SetTime");
}

fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx) {
    ME_INSTANCE(c, "fmi2SetContinuousStates", CALLS_CONTINUOUS_TIME)
    return (fmi2Status)me_set_states(inst, x, nx, "fmi2SetContinuousStates");
}

fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real derivatives[], size_t nx) {
    ME_INSTANCE(c, "fmi2GetDerivatives", CALLS_GET_STATES)
    return (fmi2Status)me_derivatives(inst, derivatives, nx, "fmi2GetDerivatives");
}

fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real eventIndicators[], size_t ni) {
    ME_INSTANCE(c, "fmi2GetEventIndicators", CALLS_GET_STATES)
    return (fmi2Status)me_event_indicators(inst, eventIndicators, ni, "fmi2GetEventIndicators");
}

fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx) {
    ME_INSTANCE(c, "fmi2GetContinuousStates", CALLS_GET_STATES)
    return (fmi2Status)me_states(inst, x, nx, "fmi2GetContinuousStates");
}

fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x_nominal[], size_t nx) {
    ME_INSTANCE(c, "fmi2GetNominalsOfContinuousStates", CALLS_NOMINALS)
    return (fmi2Status)me_nominals(inst, x_nominal, nx, "fmi2GetNominalsOfContinuousStates");
}

/* -- FMU state ------------------------------------------------------------------------------------------ */

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *FMUstate) {
    INSTANCE(c, "fmi2GetFMUstate", CALLS_ANY_SETTLED, fmi2Error)
    return (fmi2Status)state_get(inst, FMUstate, "fmi2GetFMUstate");
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate) {
    INSTANCE(c, "fmi2SetFMUstate", CALLS_ANY_SETTLED, fmi2Error)
    if (state_set(inst, FMUstate, "fmi2SetFMUstate") != STATUS_OK) return fmi2Error;
    char g[FMT_G_SIZE];
    log_labelled(inst, STATUS_OK, "fmi2SetFMUstate: back to t = %s s, state %s", fmt_g(g, inst->time, 9),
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
    if (!FMUstate || !size) { log_labelled(inst, STATUS_ERROR, "fmi2SerializedFMUstateSize: NULL argument"); return fmi2Error; }
    *size = fmu_state_serialized_size((const FmuState *)FMUstate);
    return fmi2OK;
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate FMUstate, fmi2Byte serializedState[], size_t size) {
    INSTANCE(c, "fmi2SerializeFMUstate", CALLS_ANY_SETTLED, fmi2Error)
    return (fmi2Status)state_serialize(inst, FMUstate, (unsigned char *)serializedState, size, "fmi2SerializeFMUstate");
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serializedState[], size_t size, fmi2FMUstate *FMUstate) {
    INSTANCE(c, "fmi2DeSerializeFMUstate", CALLS_ANY_SETTLED, fmi2Error)
    return (fmi2Status)state_deserialize(inst, (const unsigned char *)serializedState, size, FMUstate,
                                         "fmi2DeSerializeFMUstate");
}
