/* fmi3_glue.c: the FMI 3.0 interface (Co-Simulation and Model Exchange) of every native FMU, written once.
 *
 * The same models and the same work as the FMI 2.0 glue (runtime/instance.c does it for both); what is
 * FMI 3.0's own is here:
 *
 * - arrays: a vector or matrix of the variable table (r[1], r[2], r[3]; G_g[1,1] .. G_g[3,3], row-major) is one
 *   FMI 3.0 variable whose value reference is its first element's (packaging/model_description3.py), so
 *   fmi3GetFloat64 copies consecutive values; nValues must be the sum of the variables' sizes;
 * - the independent variable `time` (value reference N_VARIABLES: one past the table);
 * - the call sequence of FMI 3.0 §2.3, §3.2 (Model Exchange) and §4.2 (Co-Simulation), CALLS_* below: a call
 *   that a state does not allow returns fmi3Error; an fmi3Error puts the instance in Terminated (§2.3.1),
 *   from where fmi3Reset, fmi3SetFMUState or fmi3FreeInstance go on; after fmi3Fatal only fmi3FreeInstance;
 * - fmi3DoStep: a failed step returns fmi3Discard with the state and outputs of the last successful step, and
 *   the instance stays in Step Mode ("in the same state as before the call", §2.2.3): the importer may retry
 *   with a smaller step or go back with fmi3SetFMUState; lastSuccessfulTime says where the FMU is. No event
 *   mode, no early return, no intermediate update (hasEventMode and canReturnEarlyAfterIntermediateUpdate are
 *   false): no model has events in Co-Simulation;
 * - the logger takes the message as it is (no printf format, §2.3.1);
 * - resourcePath is a file system path (FMI 3.0 §2.3.1), not a URI;
 * - what the FMUs do not have -- structural parameters, clocks, the other integer and float types, binaries,
 *   directional and adjoint derivatives, variable dependencies, Scheduled Execution -- is refused with a
 *   message saying so (the functions exist: an importer may look them all up).
 */
#include "numerics/numerics.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi3/fmi3Functions.h"
#include "runtime/fmu_state.h"
#include "runtime/instance.h"
#include "runtime/model.h"
#include "io/pyformat.h"

#define N_VARS (model_info.n_variables)
#define VAR(vr) (model_info.variables[(vr)])
/* the independent variable's value reference: one past the table's; a Model Exchange model's event indicators
 * (FMI 3.0 declares them as variables) the array after it */
#define TIME_VR ((fmi3ValueReference)N_VARS)
#define INDICATORS_VR (TIME_VR + 1)
#define HAS_INDICATORS (N_INDICATORS > 0)

/* -- logging: fmi3LogMessageCallback ------------------------------------------------------------------ */

static void send_fmi3(const Instance *inst, Status status, const char *category, const char *text) {
    fmi3LogMessageCallback logger = (fmi3LogMessageCallback)inst->logger;
    if (logger) logger(inst->environment, (fmi3Status)status, category, text);
}

static const Standard FMI3 = {"FMI 3.0", "fmi3", "3.2", {"Float64", "Int32", "Boolean", "String"}, send_fmi3};

/* -- the call sequence: FMI 3.0 §2.3 (common states), §3.2 (ME), §4.2 (CS) ------------------------------- */

#define IN(p) (1u << (p))

/* stepMode is PHASE_STEP_COMPLETE (Co-Simulation's state between steps in both standards); the FMI 2.0 states
 * stepFailed, stepInProgress, stepCanceled and error are never entered by an FMI 3.0 instance (a discarded step
 * stays in stepMode, an error ends in terminated). Configuration, reconfiguration, clock activation and
 * intermediate update mode are never entered either: no structural parameters, no clocks, no intermediate
 * update. */
#define ME_MODES (IN(PHASE_EVENT_MODE) | IN(PHASE_CONTINUOUS_TIME))
enum {
    /* the super state FMU State Settable (§2.3.1): every state but fatal */
    CALLS_ANY = IN(PHASE_INSTANTIATED) | IN(PHASE_INITIALIZATION) | IN(PHASE_STEP_COMPLETE) | IN(PHASE_TERMINATED) |
                IN(PHASE_ERROR) | IN(PHASE_STEP_FAILED) | ME_MODES,
    CALLS_ENTER_INIT = IN(PHASE_INSTANTIATED),
    CALLS_EXIT_INIT = IN(PHASE_INITIALIZATION),
    CALLS_TERMINATE = IN(PHASE_STEP_COMPLETE) | ME_MODES,
    /* fmi3Get{VariableType}: start values in instantiated, then every state */
    CALLS_GET = IN(PHASE_INSTANTIATED) | IN(PHASE_INITIALIZATION) | IN(PHASE_STEP_COMPLETE) | ME_MODES |
                IN(PHASE_TERMINATED),
    /* fmi3Set{VariableType}: what the variable allows decides further (instance.c settable) */
    CALLS_SET = IN(PHASE_INSTANTIATED) | IN(PHASE_INITIALIZATION) | IN(PHASE_STEP_COMPLETE) | IN(PHASE_EVENT_MODE),
    /* fmi3SetFloat64: also continuous inputs in continuousTimeMode */
    CALLS_SET_FLOAT64 = CALLS_SET | IN(PHASE_CONTINUOUS_TIME),
    CALLS_DERIVATIVES = IN(PHASE_INITIALIZATION) | IN(PHASE_STEP_COMPLETE) | ME_MODES | IN(PHASE_TERMINATED),
    /* Co-Simulation (§4.2) */
    CALLS_DO_STEP = IN(PHASE_STEP_COMPLETE),
    CALLS_ENTER_STEP_MODE = IN(PHASE_EVENT_MODE),
    CALLS_OUTPUT_DERIVATIVES = IN(PHASE_STEP_COMPLETE) | IN(PHASE_TERMINATED),
    /* Model Exchange (§3.2) */
    CALLS_ENTER_EVENT_MODE = IN(PHASE_CONTINUOUS_TIME),
    CALLS_EVENT_MODE = IN(PHASE_EVENT_MODE),              /* fmi3UpdateDiscreteStates, fmi3EnterContinuousTimeMode */
    CALLS_CONTINUOUS_TIME = IN(PHASE_CONTINUOUS_TIME),    /* fmi3CompletedIntegratorStep, fmi3SetContinuousStates */
    CALLS_SET_TIME = ME_MODES,
    /* fmi3GetContinuousStateDerivatives, fmi3GetEventIndicators, fmi3GetContinuousStates, nominals */
    CALLS_GET_STATES = IN(PHASE_INITIALIZATION) | ME_MODES | IN(PHASE_TERMINATED),
};

static const char *phase_name(Phase p) {
    switch (p) {
    case PHASE_INSTANTIATED: return "Instantiated";
    case PHASE_INITIALIZATION: return "Initialization Mode";
    case PHASE_STEP_COMPLETE: return "Step Mode";
    case PHASE_TERMINATED: return "Terminated";
    case PHASE_FATAL: return "fatal (only fmi3FreeInstance)";
    case PHASE_EVENT_MODE: return "Event Mode";
    case PHASE_CONTINUOUS_TIME: return "Continuous-Time Mode";
    default: return "Terminated (after an error)";
    }
}

/* An fmi3Error ends in Terminated (FMI 3.0 §2.3.1, super state FMU State Settable); fmi3Fatal stays fatal. */
static fmi3Status finish(Instance *inst, Status st) {
    if (st == STATUS_ERROR && inst->phase != PHASE_FATAL) inst->phase = PHASE_TERMINATED;
    return (fmi3Status)st;
}

/* 1 if `call` is allowed now, else an fmi3Error message (the caller finishes in Terminated) and 0 */
static int allowed(Instance *inst, const char *call, unsigned phases) {
    if (phases & IN(inst->phase)) return 1;
    log_labelled(inst, STATUS_ERROR, "%s called in state %s: FMI 3.0 (sections 2.3, %s) does not allow it there; "
                 "the instance is now Terminated (fmi3Reset or fmi3SetFMUState go on)", call, phase_name(inst->phase),
                 inst->model_exchange ? "3.2" : "4.2");
    return 0;
}

/* a function of the other interface: refused whatever the state */
static int interface_is(Instance *inst, const char *call, int model_exchange) {
    if (inst->model_exchange == model_exchange) return 1;
    log_labelled(inst, STATUS_ERROR, "%s is a %s function, and this instance was instantiated for %s", call,
                 model_exchange ? "Model Exchange" : "Co-Simulation",
                 inst->model_exchange ? "Model Exchange" : "Co-Simulation");
    return 0;
}

#define INSTANCE(c, call, phases)                                                                       \
    Instance *inst = (Instance *)(c);                                                                   \
    if (!inst) return fmi3Error;                                                                        \
    if (inst->phase == PHASE_FATAL) return fmi3Error;                                                   \
    if (!allowed(inst, call, phases)) return finish(inst, STATUS_ERROR);

#define CS_INSTANCE(c, call, phases)                                                                    \
    INSTANCE(c, call, phases)                                                                           \
    if (!interface_is(inst, call, 0)) return finish(inst, STATUS_ERROR);

#define ME_INSTANCE(c, call, phases)                                                                    \
    INSTANCE(c, call, phases)                                                                           \
    if (!interface_is(inst, call, 1)) return finish(inst, STATUS_ERROR);

/* -- value references and arrays ------------------------------------------------------------------------ */

/* The values of `nvr` FMI 3.0 variables (each an array or a scalar; `time` for TIME_VR) of one type: every
 * reference a variable of this FMU and of the call's type, and nValues the sum of their sizes, else an error
 * naming the first bad one. *wants_output: an output (or local) is among them. */
static int check_references(Instance *inst, const fmi3ValueReference vr[], size_t nvr, const void *values,
                            size_t n_values, VarType type, const char *call, int *wants_output) {
    *wants_output = 0;
    if (nvr > 0 && (!vr || (!values && n_values > 0))) {
        log_labelled(inst, STATUS_ERROR, "%s: the %s array is NULL (%zu variables asked for)", call,
                     vr ? "value" : "value reference", nvr);
        return 0;
    }
    size_t total = 0;
    for (size_t i = 0; i < nvr; i++) {
        if (vr[i] == TIME_VR) {
            if (type != TYPE_REAL) {
                log_labelled(inst, STATUS_ERROR, "%s: value reference %u is time, a Float64 variable, not a%s %s "
                             "(use fmi3GetFloat64)", call, (unsigned)vr[i], type == TYPE_INTEGER ? "n" : "",
                             type_name(inst, type));
                return 0;
            }
            total += 1;
            continue;
        }
        if (vr[i] == INDICATORS_VR && HAS_INDICATORS) {
            if (type != TYPE_REAL) {
                log_labelled(inst, STATUS_ERROR, "%s: value reference %u is event_indicators, a Float64 variable",
                             call, (unsigned)vr[i]);
                return 0;
            }
            total += (size_t)N_INDICATORS;
            continue;
        }
        if (vr[i] > TIME_VR || VAR(vr[i]).fmi3_elements == 0) {
            log_labelled(inst, STATUS_ERROR, "%s: value reference %u is not a variable of this FMU (see "
                         "modelDescription.xml: an array's value reference is its first element's)", call,
                         (unsigned)vr[i]);
            return 0;
        }
        if (VAR(vr[i]).type != type) {
            const char *other = type_name(inst, VAR(vr[i]).type);
            log_labelled(inst, STATUS_ERROR, "%s: value reference %u is %s, a%s %s variable, not a%s %s (use "
                         "fmi3Get%s / fmi3Set%s)", call, (unsigned)vr[i], VAR(vr[i]).name, other[0] == 'I' ? "n" : "",
                         other, type_name(inst, type)[0] == 'I' ? "n" : "", type_name(inst, type), other, other);
            return 0;
        }
        total += (size_t)VAR(vr[i]).fmi3_elements;
        *wants_output |= VAR(vr[i]).causality == CAUSALITY_OUTPUT || VAR(vr[i]).causality == CAUSALITY_LOCAL;
    }
    if (total != n_values) {
        log_labelled(inst, STATUS_ERROR, "%s: nValues = %zu, but the %zu variables asked for have %zu values "
                     "(arrays count all their elements)", call, n_values, nvr, total);
        return 0;
    }
    return 1;
}

/* may these variables be set now (every element of an array is of its first element's kind)? *any_parameter:
 * a parameter is among them */
static int check_settable(Instance *inst, const fmi3ValueReference vr[], size_t nvr, const char *call,
                          int *any_parameter) {
    *any_parameter = 0;
    for (size_t i = 0; i < nvr; i++) {
        if (vr[i] == INDICATORS_VR && HAS_INDICATORS) {
            log_labelled(inst, STATUS_ERROR, "%s: event_indicators are computed by the FMU and cannot be set; no value "
                         "was changed", call);
            return 0;
        }
        if (vr[i] == TIME_VR) {
            log_labelled(inst, STATUS_ERROR, "%s: time is the independent variable: the FMU computes it (fmi3DoStep) "
                         "or the importer sets it with fmi3SetTime (Model Exchange); no value was changed", call);
            return 0;
        }
        if (!settable(inst, (int)vr[i], call)) return 0;
        *any_parameter |= VAR(vr[i]).causality == CAUSALITY_PARAMETER;
    }
    return 1;
}

#define GET_CHECKS(call, type)                                                                           \
    INSTANCE(c, call, CALLS_GET)                                                                        \
    int wants_output;                                                                                   \
    if (!check_references(inst, valueReferences, nValueReferences, values, nValues, type, call,         \
                          &wants_output) ||                                                             \
        !outputs_ready(inst, wants_output, call))                                                       \
        return finish(inst, STATUS_ERROR);

#define SET_CHECKS(call, phases, type)                                                                   \
    INSTANCE(c, call, phases)                                                                           \
    int wants_output, any_parameter;                                                                    \
    if (!check_references(inst, valueReferences, nValueReferences, values, nValues, type, call,         \
                          &wants_output) ||                                                             \
        !check_settable(inst, valueReferences, nValueReferences, call, &any_parameter))                 \
        return finish(inst, STATUS_ERROR);                                                              \
    (void)wants_output;

#define ELEMENTS(vr) ((vr) == TIME_VR ? 1 : (size_t)VAR(vr).fmi3_elements)

/* the event indicators as the variable event_indicators: computed now (zero before initialization) */
static int indicator_values(Instance *inst, double *z, const char *call) {
    if (inst->phase == PHASE_INSTANTIATED) {
        for (int i = 0; i < N_INDICATORS; i++) z[i] = 0.0;
        return 1;
    }
    return me_event_indicators(inst, z, (size_t)N_INDICATORS, call) == STATUS_OK;
}

fmi3Status fmi3GetFloat64(fmi3Instance c, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                          fmi3Float64 values[], size_t nValues) {
    GET_CHECKS("fmi3GetFloat64", TYPE_REAL)
    size_t k = 0;
    for (size_t i = 0; i < nValueReferences; i++) {
        fmi3ValueReference vr = valueReferences[i];
        if (vr == TIME_VR) {
            values[k++] = inst->time;
            continue;
        }
        if (vr == INDICATORS_VR && HAS_INDICATORS) {
            if (!indicator_values(inst, values + k, "fmi3GetFloat64")) return finish(inst, STATUS_ERROR);
            k += (size_t)N_INDICATORS;
            continue;
        }
        size_t n = ELEMENTS(vr);
        memcpy(values + k, &inst->real[vr], n * sizeof(double));
        k += n;
    }
    return fmi3OK;
}

fmi3Status fmi3GetInt32(fmi3Instance c, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                        fmi3Int32 values[], size_t nValues) {
    GET_CHECKS("fmi3GetInt32", TYPE_INTEGER)
    size_t k = 0;
    for (size_t i = 0; i < nValueReferences; i++)
        for (size_t j = 0, n = ELEMENTS(valueReferences[i]); j < n; j++)
            values[k++] = (fmi3Int32)inst->integer[valueReferences[i] + j];
    return fmi3OK;
}

fmi3Status fmi3GetBoolean(fmi3Instance c, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                          fmi3Boolean values[], size_t nValues) {
    GET_CHECKS("fmi3GetBoolean", TYPE_BOOLEAN)
    size_t k = 0;
    for (size_t i = 0; i < nValueReferences; i++)
        for (size_t j = 0, n = ELEMENTS(valueReferences[i]); j < n; j++)
            values[k++] = inst->integer[valueReferences[i] + j] != 0;
    return fmi3OK;
}

fmi3Status fmi3GetString(fmi3Instance c, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                         fmi3String values[], size_t nValues) {
    INSTANCE(c, "fmi3GetString", CALLS_GET)
    int wants_output;
    if (!check_references(inst, valueReferences, nValueReferences, values, nValues, TYPE_STRING, "fmi3GetString",
                          &wants_output))
        return finish(inst, STATUS_ERROR);
    size_t k = 0;
    for (size_t i = 0; i < nValueReferences; i++)
        for (size_t j = 0, n = ELEMENTS(valueReferences[i]); j < n; j++)
            values[k++] = inst->string[valueReferences[i] + j];
    return fmi3OK;
}

fmi3Status fmi3SetFloat64(fmi3Instance c, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                          const fmi3Float64 values[], size_t nValues) {
    SET_CHECKS("fmi3SetFloat64", CALLS_SET_FLOAT64, TYPE_REAL)
    size_t k = 0;
    for (size_t i = 0; i < nValueReferences; i++) {
        size_t n = ELEMENTS(valueReferences[i]);
        memcpy(&inst->real[valueReferences[i]], values + k, n * sizeof(double));
        k += n;
    }
    after_set(inst, any_parameter);
    return fmi3OK;
}

fmi3Status fmi3SetInt32(fmi3Instance c, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                        const fmi3Int32 values[], size_t nValues) {
    SET_CHECKS("fmi3SetInt32", CALLS_SET, TYPE_INTEGER)
    size_t k = 0;
    for (size_t i = 0; i < nValueReferences; i++)
        for (size_t j = 0, n = ELEMENTS(valueReferences[i]); j < n; j++)
            inst->integer[valueReferences[i] + j] = (int)values[k++];
    after_set(inst, any_parameter);
    return fmi3OK;
}

fmi3Status fmi3SetBoolean(fmi3Instance c, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                          const fmi3Boolean values[], size_t nValues) {
    SET_CHECKS("fmi3SetBoolean", CALLS_SET, TYPE_BOOLEAN)
    size_t k = 0;
    for (size_t i = 0; i < nValueReferences; i++)
        for (size_t j = 0, n = ELEMENTS(valueReferences[i]); j < n; j++)
            inst->integer[valueReferences[i] + j] = values[k++] ? 1 : 0;
    after_set(inst, any_parameter);
    return fmi3OK;
}

fmi3Status fmi3SetString(fmi3Instance c, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                         const fmi3String values[], size_t nValues) {
    SET_CHECKS("fmi3SetString", CALLS_SET, TYPE_STRING)
    size_t k = 0;
    for (size_t i = 0; i < nValueReferences; i++)
        for (size_t j = 0, n = ELEMENTS(valueReferences[i]); j < n; j++, k++)
            if (!string_fits(inst, (int)(valueReferences[i] + j), values[k], "fmi3SetString"))
                return finish(inst, STATUS_ERROR);
    k = 0;
    for (size_t i = 0; i < nValueReferences; i++)
        for (size_t j = 0, n = ELEMENTS(valueReferences[i]); j < n; j++, k++)
            if (!set_string(inst, (int)(valueReferences[i] + j), values[k], "fmi3SetString")) return fmi3Fatal;
    after_set(inst, any_parameter);
    return fmi3OK;
}

/* The types this FMU has no variable of (Float32, the other integers, Binary, Clock): no references is fine,
 * any reference is an error naming what it is. */
static fmi3Status no_variables_of(fmi3Instance c, const char *call, const char *type,
                                  const fmi3ValueReference vr[], size_t nvr, unsigned phases) {
    INSTANCE(c, call, phases)
    if (nvr == 0) return fmi3OK;
    if (!vr) {
        log_labelled(inst, STATUS_ERROR, "%s: the value reference array is NULL", call);
        return finish(inst, STATUS_ERROR);
    }
    if (vr[0] == TIME_VR || (vr[0] == INDICATORS_VR && HAS_INDICATORS) || (vr[0] < TIME_VR && VAR(vr[0]).fmi3_elements > 0))
        log_labelled(inst, STATUS_ERROR, "%s: value reference %u is %s, a %s variable: this FMU has no %s variables",
                     call, (unsigned)vr[0], vr[0] == TIME_VR ? "time" : vr[0] == INDICATORS_VR ? "event_indicators" :
                     VAR(vr[0]).name, vr[0] >= TIME_VR ? "Float64" : type_name(inst, VAR(vr[0]).type), type);
    else
        log_labelled(inst, STATUS_ERROR, "%s: value reference %u is not a variable of this FMU, which has no %s "
                     "variables", call, (unsigned)vr[0], type);
    return finish(inst, STATUS_ERROR);
}

/* set_phases: where fmi3Set<T> is allowed (a float type also in continuousTimeMode, for continuous inputs) */
#define NO_GET(T, CT, set_phases)                                                                        \
    fmi3Status fmi3Get##T(fmi3Instance c, const fmi3ValueReference valueReferences[], size_t nValueReferences, \
                          CT values[], size_t nValues) {                                                 \
        (void)values; (void)nValues;                                                                    \
        return no_variables_of(c, "fmi3Get" #T, #T, valueReferences, nValueReferences, CALLS_GET);      \
    }                                                                                                   \
    fmi3Status fmi3Set##T(fmi3Instance c, const fmi3ValueReference valueReferences[], size_t nValueReferences, \
                          const CT values[], size_t nValues) {                                           \
        (void)values; (void)nValues;                                                                    \
        return no_variables_of(c, "fmi3Set" #T, #T, valueReferences, nValueReferences, set_phases);     \
    }

NO_GET(Float32, fmi3Float32, CALLS_SET_FLOAT64)
NO_GET(Int8, fmi3Int8, CALLS_SET)
NO_GET(UInt8, fmi3UInt8, CALLS_SET)
NO_GET(Int16, fmi3Int16, CALLS_SET)
NO_GET(UInt16, fmi3UInt16, CALLS_SET)
NO_GET(UInt32, fmi3UInt32, CALLS_SET)
NO_GET(Int64, fmi3Int64, CALLS_SET)
NO_GET(UInt64, fmi3UInt64, CALLS_SET)

fmi3Status fmi3GetBinary(fmi3Instance c, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                         size_t valueSizes[], fmi3Binary values[], size_t nValues) {
    (void)valueSizes; (void)values; (void)nValues;
    return no_variables_of(c, "fmi3GetBinary", "Binary", valueReferences, nValueReferences, CALLS_GET);
}

fmi3Status fmi3SetBinary(fmi3Instance c, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                         const size_t valueSizes[], const fmi3Binary values[], size_t nValues) {
    (void)valueSizes; (void)values; (void)nValues;
    return no_variables_of(c, "fmi3SetBinary", "Binary", valueReferences, nValueReferences, CALLS_SET);
}

fmi3Status fmi3GetClock(fmi3Instance c, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                        fmi3Clock values[]) {
    (void)values;
    return no_variables_of(c, "fmi3GetClock", "Clock", valueReferences, nValueReferences, CALLS_ANY);
}

fmi3Status fmi3SetClock(fmi3Instance c, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                        const fmi3Clock values[]) {
    (void)values;
    return no_variables_of(c, "fmi3SetClock", "Clock", valueReferences, nValueReferences, CALLS_ANY);
}

fmi3Status fmi3GetIntervalDecimal(fmi3Instance c, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                                  fmi3Float64 intervals[], fmi3IntervalQualifier qualifiers[]) {
    (void)intervals; (void)qualifiers;
    return no_variables_of(c, "fmi3GetIntervalDecimal", "Clock", valueReferences, nValueReferences, CALLS_ANY);
}

fmi3Status fmi3GetIntervalFraction(fmi3Instance c, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                                   fmi3UInt64 counters[], fmi3UInt64 resolutions[], fmi3IntervalQualifier qualifiers[]) {
    (void)counters; (void)resolutions; (void)qualifiers;
    return no_variables_of(c, "fmi3GetIntervalFraction", "Clock", valueReferences, nValueReferences, CALLS_ANY);
}

fmi3Status fmi3GetShiftDecimal(fmi3Instance c, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                               fmi3Float64 shifts[]) {
    (void)shifts;
    return no_variables_of(c, "fmi3GetShiftDecimal", "Clock", valueReferences, nValueReferences, CALLS_ANY);
}

fmi3Status fmi3GetShiftFraction(fmi3Instance c, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                                fmi3UInt64 counters[], fmi3UInt64 resolutions[]) {
    (void)counters; (void)resolutions;
    return no_variables_of(c, "fmi3GetShiftFraction", "Clock", valueReferences, nValueReferences, CALLS_ANY);
}

fmi3Status fmi3SetIntervalDecimal(fmi3Instance c, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                                  const fmi3Float64 intervals[]) {
    (void)intervals;
    return no_variables_of(c, "fmi3SetIntervalDecimal", "Clock", valueReferences, nValueReferences, CALLS_ANY);
}

fmi3Status fmi3SetIntervalFraction(fmi3Instance c, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                                   const fmi3UInt64 counters[], const fmi3UInt64 resolutions[]) {
    (void)counters; (void)resolutions;
    return no_variables_of(c, "fmi3SetIntervalFraction", "Clock", valueReferences, nValueReferences, CALLS_ANY);
}

fmi3Status fmi3SetShiftDecimal(fmi3Instance c, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                               const fmi3Float64 shifts[]) {
    (void)shifts;
    return no_variables_of(c, "fmi3SetShiftDecimal", "Clock", valueReferences, nValueReferences, CALLS_ANY);
}

fmi3Status fmi3SetShiftFraction(fmi3Instance c, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                                const fmi3UInt64 counters[], const fmi3UInt64 resolutions[]) {
    (void)counters; (void)resolutions;
    return no_variables_of(c, "fmi3SetShiftFraction", "Clock", valueReferences, nValueReferences, CALLS_ANY);
}

/* -- a function this FMU does not provide (modelDescription.xml says so) ----------------------------------- */

static fmi3Status not_provided(fmi3Instance c, const char *call, unsigned phases, const char *why) {
    INSTANCE(c, call, phases)
    log_labelled(inst, STATUS_ERROR, "%s is not provided (%s)", call, why);
    return finish(inst, STATUS_ERROR);
}

fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance c, fmi3ValueReference valueReference, size_t *nDependencies) {
    (void)valueReference; (void)nDependencies;
    return not_provided(c, "fmi3GetNumberOfVariableDependencies", CALLS_ANY, "providesPerElementDependencies is "
                        "false: the dependencies are those of <ModelStructure>");
}

fmi3Status fmi3GetVariableDependencies(fmi3Instance c, fmi3ValueReference dependent, size_t elementIndicesOfDependent[],
                                       fmi3ValueReference independents[], size_t elementIndicesOfIndependents[],
                                       fmi3DependencyKind dependencyKinds[], size_t nDependencies) {
    (void)dependent; (void)elementIndicesOfDependent; (void)independents; (void)elementIndicesOfIndependents;
    (void)dependencyKinds; (void)nDependencies;
    return not_provided(c, "fmi3GetVariableDependencies", CALLS_ANY, "providesPerElementDependencies is false: the "
                        "dependencies are those of <ModelStructure>");
}

fmi3Status fmi3GetDirectionalDerivative(fmi3Instance c, const fmi3ValueReference unknowns[], size_t nUnknowns,
                                        const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[],
                                        size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity) {
    (void)unknowns; (void)nUnknowns; (void)knowns; (void)nKnowns; (void)seed; (void)nSeed; (void)sensitivity;
    (void)nSensitivity;
    return not_provided(c, "fmi3GetDirectionalDerivative", CALLS_DERIVATIVES, "providesDirectionalDerivatives is false");
}

fmi3Status fmi3GetAdjointDerivative(fmi3Instance c, const fmi3ValueReference unknowns[], size_t nUnknowns,
                                    const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[],
                                    size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity) {
    (void)unknowns; (void)nUnknowns; (void)knowns; (void)nKnowns; (void)seed; (void)nSeed; (void)sensitivity;
    (void)nSensitivity;
    return not_provided(c, "fmi3GetAdjointDerivative", CALLS_DERIVATIVES, "providesAdjointDerivatives is false");
}

fmi3Status fmi3EnterConfigurationMode(fmi3Instance c) {
    return not_provided(c, "fmi3EnterConfigurationMode", IN(PHASE_INSTANTIATED) | IN(PHASE_STEP_COMPLETE) |
                        IN(PHASE_EVENT_MODE), "this FMU has no structural parameters");
}

fmi3Status fmi3ExitConfigurationMode(fmi3Instance c) {
    /* configurationMode and reconfigurationMode are never entered: refused in every state */
    return not_provided(c, "fmi3ExitConfigurationMode", 0u, "this FMU has no structural parameters");
}

fmi3Status fmi3GetOutputDerivatives(fmi3Instance c, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                                    const fmi3Int32 orders[], fmi3Float64 values[], size_t nValues) {
    (void)valueReferences; (void)nValueReferences; (void)orders; (void)values; (void)nValues;
    return not_provided(c, "fmi3GetOutputDerivatives", CALLS_OUTPUT_DERIVATIVES, "maxOutputDerivativeOrder is 0");
}

fmi3Status fmi3ActivateModelPartition(fmi3Instance c, fmi3ValueReference clockReference, fmi3Float64 activationTime) {
    (void)clockReference; (void)activationTime;
    return not_provided(c, "fmi3ActivateModelPartition", 0u, "this FMU has no Scheduled Execution interface");
}

/* -- common functions ------------------------------------------------------------------------------------- */

const char *fmi3GetVersion(void) { return fmi3Version; }

fmi3Status fmi3SetDebugLogging(fmi3Instance c, fmi3Boolean loggingOn, size_t nCategories, const fmi3String categories[]) {
    INSTANCE(c, "fmi3SetDebugLogging", CALLS_ANY)
    return finish(inst, set_log_categories(inst, loggingOn, nCategories, categories, "fmi3SetDebugLogging")
                            ? STATUS_OK : STATUS_ERROR);
}

/* an instantiation problem, through the logger the instance would have had */
static void instantiation_message(fmi3LogMessageCallback logger, fmi3InstanceEnvironment env, Status status,
                                  const char *text) {
    if (logger) logger(env, (fmi3Status)status, log_category(status), text);
}

static Instance *instantiate(const char *call, int model_exchange, fmi3String instanceName, fmi3String token,
                             fmi3String resourcePath, fmi3Boolean loggingOn, fmi3InstanceEnvironment env,
                             fmi3LogMessageCallback logger) {
    const char *name = instanceName ? instanceName : "";
    char text[1024];
    if (model_exchange && !model_info.continuous) {
        text_set(text, sizeof text, "%s '%s': %s: this FMU implements FMI 3.0 Co-Simulation only, not Model "
                 "Exchange", model_info.model_name, name, call);
        instantiation_message(logger, env, STATUS_ERROR, text);
        return NULL;
    }
    if (!token || strcmp(token, model_info.guid) != 0) {
        text_set(text, sizeof text, "%s '%s': %s: instantiationToken %s does not match this binary's %s: the "
                 "modelDescription.xml belongs to another build", model_info.model_name, name, call,
                 token ? token : "(null)", model_info.guid);
        instantiation_message(logger, env, STATUS_ERROR, text);
        return NULL;
    }
    text_set(text, sizeof text, "%s '%s': %s: out of memory", model_info.model_name, name, call);
    Instance *inst = instance_new(&FMI3, name, model_exchange, loggingOn);
    if (!inst) {
        instantiation_message(logger, env, STATUS_FATAL, text);
        return NULL;
    }
    inst->logger = (void (*)(void))logger;
    inst->environment = env;
    if (resourcePath && resourcePath[0]) {
        /* a directory path with a trailing separator (FMI 3.0 §2.3.1): kept without it */
        inst->resource_uri = text_copy(resourcePath);
        inst->resource_dir = text_copy(resourcePath);
        if (!inst->resource_uri || !inst->resource_dir) {
            instance_free(inst);
            instantiation_message(logger, env, STATUS_FATAL, text);
            return NULL;
        }
        size_t n = strlen(inst->resource_dir);
        while (n > 1 && (inst->resource_dir[n - 1] == '/' || inst->resource_dir[n - 1] == '\\'))
            inst->resource_dir[--n] = '\0';
    }
    return inst;
}

fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName, fmi3String instantiationToken,
                                          fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                          fmi3InstanceEnvironment instanceEnvironment, fmi3LogMessageCallback logMessage) {
    (void)visible;
    return instantiate("fmi3InstantiateModelExchange", 1, instanceName, instantiationToken, resourcePath, loggingOn,
                       instanceEnvironment, logMessage);
}

fmi3Instance fmi3InstantiateCoSimulation(fmi3String instanceName, fmi3String instantiationToken, fmi3String resourcePath,
                                         fmi3Boolean visible, fmi3Boolean loggingOn, fmi3Boolean eventModeUsed,
                                         fmi3Boolean earlyReturnAllowed, const fmi3ValueReference requiredIntermediateVariables[],
                                         size_t nRequiredIntermediateVariables, fmi3InstanceEnvironment instanceEnvironment,
                                         fmi3LogMessageCallback logMessage, fmi3IntermediateUpdateCallback intermediateUpdate) {
    /* hasEventMode and providesIntermediateUpdate are false: no step ever needs event mode or returns early,
     * whatever the importer could handle */
    (void)visible; (void)eventModeUsed; (void)earlyReturnAllowed; (void)requiredIntermediateVariables;
    (void)nRequiredIntermediateVariables; (void)intermediateUpdate;
    return instantiate("fmi3InstantiateCoSimulation", 0, instanceName, instantiationToken, resourcePath, loggingOn,
                       instanceEnvironment, logMessage);
}

fmi3Instance fmi3InstantiateScheduledExecution(fmi3String instanceName, fmi3String instantiationToken,
                                               fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                               fmi3InstanceEnvironment instanceEnvironment, fmi3LogMessageCallback logMessage,
                                               fmi3ClockUpdateCallback clockUpdate, fmi3LockPreemptionCallback lockPreemption,
                                               fmi3UnlockPreemptionCallback unlockPreemption) {
    (void)instantiationToken; (void)resourcePath; (void)visible; (void)loggingOn; (void)clockUpdate;
    (void)lockPreemption; (void)unlockPreemption;
    char text[512];
    text_set(text, sizeof text, "%s '%s': fmi3InstantiateScheduledExecution: this FMU implements Co-Simulation%s, "
             "not Scheduled Execution", model_info.model_name, instanceName ? instanceName : "",
             model_info.continuous ? " and Model Exchange" : "");
    instantiation_message(logMessage, instanceEnvironment, STATUS_ERROR, text);
    return NULL;
}

void fmi3FreeInstance(fmi3Instance c) { instance_free((Instance *)c); }

fmi3Status fmi3EnterInitializationMode(fmi3Instance c, fmi3Boolean toleranceDefined, fmi3Float64 tolerance,
                                       fmi3Float64 startTime, fmi3Boolean stopTimeDefined, fmi3Float64 stopTime) {
    INSTANCE(c, "fmi3EnterInitializationMode", CALLS_ENTER_INIT)
    (void)toleranceDefined; (void)tolerance; (void)stopTimeDefined; (void)stopTime;
    if (!isfinite(startTime)) {
        char g[FMT_G_SIZE];
        log_labelled(inst, STATUS_ERROR, "fmi3EnterInitializationMode: start time = %s s is invalid: valid range is "
                     "finite", fmt_g(g, startTime, 6));
        return finish(inst, STATUS_ERROR);
    }
    inst->start_time = inst->time = startTime;
    inst->phase = PHASE_INITIALIZATION;
    inst->init_dirty = 1;
    return fmi3OK;
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance c) {
    INSTANCE(c, "fmi3ExitInitializationMode", CALLS_EXIT_INIT)
    return finish(inst, instance_exit_initialization(inst, "fmi3ExitInitializationMode"));
}

fmi3Status fmi3Terminate(fmi3Instance c) {
    INSTANCE(c, "fmi3Terminate", CALLS_TERMINATE)
    inst->phase = PHASE_TERMINATED;
    return fmi3OK;
}

fmi3Status fmi3Reset(fmi3Instance c) {
    INSTANCE(c, "fmi3Reset", CALLS_ANY)
    instance_reset(inst);
    return fmi3OK;
}

/* -- FMU state -------------------------------------------------------------------------------------------- */

fmi3Status fmi3GetFMUState(fmi3Instance c, fmi3FMUState *FMUState) {
    INSTANCE(c, "fmi3GetFMUState", CALLS_ANY)
    return finish(inst, state_get(inst, FMUState, "fmi3GetFMUState"));
}

fmi3Status fmi3SetFMUState(fmi3Instance c, fmi3FMUState FMUState) {
    INSTANCE(c, "fmi3SetFMUState", CALLS_ANY)
    if (state_set(inst, FMUState, "fmi3SetFMUState") != STATUS_OK) return finish(inst, STATUS_ERROR);
    char g[FMT_G_SIZE];
    log_labelled(inst, STATUS_OK, "fmi3SetFMUState: back to t = %s s, state %s", fmt_g(g, inst->time, 9),
                 phase_name(inst->phase));
    return fmi3OK;
}

fmi3Status fmi3FreeFMUState(fmi3Instance c, fmi3FMUState *FMUState) {
    INSTANCE(c, "fmi3FreeFMUState", CALLS_ANY)
    if (FMUState) {
        fmu_state_free((FmuState *)*FMUState);
        *FMUState = NULL;
    }
    return fmi3OK;
}

fmi3Status fmi3SerializedFMUStateSize(fmi3Instance c, fmi3FMUState FMUState, size_t *size) {
    INSTANCE(c, "fmi3SerializedFMUStateSize", CALLS_ANY)
    if (!FMUState || !size) {
        log_labelled(inst, STATUS_ERROR, "fmi3SerializedFMUStateSize: NULL argument");
        return finish(inst, STATUS_ERROR);
    }
    *size = fmu_state_serialized_size((const FmuState *)FMUState);
    return fmi3OK;
}

fmi3Status fmi3SerializeFMUState(fmi3Instance c, fmi3FMUState FMUState, fmi3Byte serializedState[], size_t size) {
    INSTANCE(c, "fmi3SerializeFMUState", CALLS_ANY)
    return finish(inst, state_serialize(inst, FMUState, serializedState, size, "fmi3SerializeFMUState"));
}

fmi3Status fmi3DeserializeFMUState(fmi3Instance c, const fmi3Byte serializedState[], size_t size, fmi3FMUState *FMUState) {
    INSTANCE(c, "fmi3DeserializeFMUState", CALLS_ANY)
    return finish(inst, state_deserialize(inst, serializedState, size, FMUState, "fmi3DeserializeFMUState"));
}

/* -- Co-Simulation (§4.2) ----------------------------------------------------------------------------------- */

fmi3Status fmi3EnterStepMode(fmi3Instance c) {
    CS_INSTANCE(c, "fmi3EnterStepMode", CALLS_ENTER_STEP_MODE)
    inst->phase = PHASE_STEP_COMPLETE;
    return fmi3OK;
}

fmi3Status fmi3DoStep(fmi3Instance c, fmi3Float64 currentCommunicationPoint, fmi3Float64 communicationStepSize,
                      fmi3Boolean noSetFMUStatePriorToCurrentPoint, fmi3Boolean *eventHandlingNeeded,
                      fmi3Boolean *terminateSimulation, fmi3Boolean *earlyReturn, fmi3Float64 *lastSuccessfulTime) {
    (void)noSetFMUStatePriorToCurrentPoint;
    CS_INSTANCE(c, "fmi3DoStep", CALLS_DO_STEP)
    if (!eventHandlingNeeded || !terminateSimulation || !earlyReturn || !lastSuccessfulTime) {
        log_labelled(inst, STATUS_ERROR, "fmi3DoStep: NULL argument (eventHandlingNeeded, terminateSimulation, "
                     "earlyReturn and lastSuccessfulTime are the FMU's to write)");
        return finish(inst, STATUS_ERROR);
    }
    Status st = instance_do_step(inst, currentCommunicationPoint, communicationStepSize);
    /* a discarded step leaves the FMU "in the same state as before the call" (FMI 3.0 §2.2.3): stepMode, at the
     * last successful time, from where the importer may retry */
    if (st == STATUS_DISCARD) inst->phase = PHASE_STEP_COMPLETE;
    *eventHandlingNeeded = fmi3False;
    *terminateSimulation = fmi3False;
    *earlyReturn = fmi3False;
    *lastSuccessfulTime = inst->time;
    return finish(inst, st);
}

/* -- Model Exchange (§3.2) --------------------------------------------------------------------------------- */

fmi3Status fmi3EnterEventMode(fmi3Instance c) {
    /* Co-Simulation has no event mode here (hasEventMode is false) */
    ME_INSTANCE(c, "fmi3EnterEventMode", CALLS_ENTER_EVENT_MODE)
    inst->phase = PHASE_EVENT_MODE;
    return fmi3OK;
}

fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance c) {
    /* no clocked partitions and no discrete states besides those fmi3UpdateDiscreteStates changes: nothing to do */
    ME_INSTANCE(c, "fmi3EvaluateDiscreteStates", CALLS_EVENT_MODE)
    return fmi3OK;
}

fmi3Status fmi3UpdateDiscreteStates(fmi3Instance c, fmi3Boolean *discreteStatesNeedUpdate, fmi3Boolean *terminateSimulation,
                                    fmi3Boolean *nominalsOfContinuousStatesChanged,
                                    fmi3Boolean *valuesOfContinuousStatesChanged, fmi3Boolean *nextEventTimeDefined,
                                    fmi3Float64 *nextEventTime) {
    ME_INSTANCE(c, "fmi3UpdateDiscreteStates", CALLS_EVENT_MODE)
    if (!discreteStatesNeedUpdate || !terminateSimulation || !nominalsOfContinuousStatesChanged ||
        !valuesOfContinuousStatesChanged || !nextEventTimeDefined || !nextEventTime) {
        log_labelled(inst, STATUS_ERROR, "fmi3UpdateDiscreteStates: NULL argument");
        return finish(inst, STATUS_ERROR);
    }
    EventUpdate ev;
    Status st = me_update_discrete_states(inst, &ev, "fmi3UpdateDiscreteStates");
    if (st > STATUS_WARNING) return finish(inst, st);
    /* the model's discrete changes are made in one call: the event iteration ends with it */
    *discreteStatesNeedUpdate = fmi3False;
    *terminateSimulation = ev.terminate ? fmi3True : fmi3False;
    *nominalsOfContinuousStatesChanged = ev.nominals_changed ? fmi3True : fmi3False;
    *valuesOfContinuousStatesChanged = ev.values_changed ? fmi3True : fmi3False;
    *nextEventTimeDefined = ev.next_time_defined ? fmi3True : fmi3False;
    *nextEventTime = ev.next_time_defined ? ev.next_time : 0.0;
    return (fmi3Status)st;
}

fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance c) {
    ME_INSTANCE(c, "fmi3EnterContinuousTimeMode", CALLS_EVENT_MODE)
    inst->phase = PHASE_CONTINUOUS_TIME;
    return fmi3OK;
}

fmi3Status fmi3CompletedIntegratorStep(fmi3Instance c, fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi3Boolean *enterEventMode, fmi3Boolean *terminateSimulation) {
    (void)noSetFMUStatePriorToCurrentPoint;
    ME_INSTANCE(c, "fmi3CompletedIntegratorStep", CALLS_CONTINUOUS_TIME)
    if (!enterEventMode || !terminateSimulation) {
        log_labelled(inst, STATUS_ERROR, "fmi3CompletedIntegratorStep: NULL argument");
        return finish(inst, STATUS_ERROR);
    }
    *enterEventMode = fmi3False;
    *terminateSimulation = fmi3False;
    return fmi3OK;
}

fmi3Status fmi3SetTime(fmi3Instance c, fmi3Float64 time) {
    ME_INSTANCE(c, "fmi3SetTime", CALLS_SET_TIME)
    return finish(inst, me_set_time(inst, time, "fmi3SetTime"));
}

fmi3Status fmi3SetContinuousStates(fmi3Instance c, const fmi3Float64 continuousStates[], size_t nContinuousStates) {
    ME_INSTANCE(c, "fmi3SetContinuousStates", CALLS_CONTINUOUS_TIME)
    return finish(inst, me_set_states(inst, continuousStates, nContinuousStates, "fmi3SetContinuousStates"));
}

fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance c, fmi3Float64 derivatives[], size_t nContinuousStates) {
    ME_INSTANCE(c, "fmi3GetContinuousStateDerivatives", CALLS_GET_STATES)
    return finish(inst, me_derivatives(inst, derivatives, nContinuousStates, "fmi3GetContinuousStateDerivatives"));
}

fmi3Status fmi3GetEventIndicators(fmi3Instance c, fmi3Float64 eventIndicators[], size_t nEventIndicators) {
    ME_INSTANCE(c, "fmi3GetEventIndicators", CALLS_GET_STATES)
    return finish(inst, me_event_indicators(inst, eventIndicators, nEventIndicators, "fmi3GetEventIndicators"));
}

fmi3Status fmi3GetContinuousStates(fmi3Instance c, fmi3Float64 continuousStates[], size_t nContinuousStates) {
    ME_INSTANCE(c, "fmi3GetContinuousStates", CALLS_GET_STATES)
    return finish(inst, me_states(inst, continuousStates, nContinuousStates, "fmi3GetContinuousStates"));
}

fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance c, fmi3Float64 nominals[], size_t nContinuousStates) {
    ME_INSTANCE(c, "fmi3GetNominalsOfContinuousStates", CALLS_GET_STATES | IN(PHASE_INSTANTIATED))
    return finish(inst, me_nominals(inst, nominals, nContinuousStates, "fmi3GetNominalsOfContinuousStates"));
}

fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance c, size_t *nEventIndicators) {
    ME_INSTANCE(c, "fmi3GetNumberOfEventIndicators", CALLS_ANY)
    if (!nEventIndicators) {
        log_labelled(inst, STATUS_ERROR, "fmi3GetNumberOfEventIndicators: NULL argument");
        return finish(inst, STATUS_ERROR);
    }
    *nEventIndicators = (size_t)N_INDICATORS;
    return fmi3OK;
}

fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance c, size_t *nContinuousStates) {
    ME_INSTANCE(c, "fmi3GetNumberOfContinuousStates", CALLS_ANY)
    if (!nContinuousStates) {
        log_labelled(inst, STATUS_ERROR, "fmi3GetNumberOfContinuousStates: NULL argument");
        return finish(inst, STATUS_ERROR);
    }
    *nContinuousStates = (size_t)N_STATES;
    return fmi3OK;
}
