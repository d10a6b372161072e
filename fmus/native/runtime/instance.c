/* instance.c: the work behind every FMI call, written once for both standards (instance.h).
 *
 * What the glue of each standard (fmi2_glue.c, fmi3_glue.c) does not do itself is here:
 *
 * - values by value reference in three arrays (model.h), start values, the parameter range checks with the
 *   Python twin's messages (`<Model> '<instance>': mass = -1.0 kg is invalid: valid range is (0, inf)`);
 * - a step: non-finite inputs and failed steps are discarded with the state and outputs kept at their last
 *   valid values (the glue reports its standard's Discard);
 * - direct feedthrough: outputs recomputed from the inputs at the next get of an output after a set; if the
 *   inputs leave them uncomputable, that get fails, as every one after it until an input makes them
 *   computable (never the previous outputs with OK);
 * - the status returned is the status logged: a warning logged makes the call return Warning, and every
 *   message goes out in the category of its status (logStatusDiscard for a Discard);
 * - initialization mode: a get computes provisional outputs from the values set so far (libcosim iterates
 *   initial values that way); problems are reported at ExitInitializationMode;
 * - Model Exchange for a model that gives its ContinuousModel (model.h): sizes and finiteness checked, the
 *   outputs recomputed from the host's time, states and inputs before they are read;
 * - Fatal only when the instance itself is broken (memory exhausted).
 */
#include "numerics/numerics.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "runtime/fmu_state.h"
#include "runtime/instance.h"
#include "io/pyformat.h"

#define N_VARS (model_info.n_variables)
#define VAR(vr) (model_info.variables[(vr)])

/* -- logging -------------------------------------------------------------------------------------- */

const char *const LOG_CATEGORY[N_LOG_CATEGORIES] = {
    "logEvents", "logStatusWarning", "logStatusDiscard", "logStatusError", "logStatusFatal"};

static int category_index(Status status) {
    switch (status) {
    case STATUS_WARNING: return LOG_WARNING;
    case STATUS_DISCARD: return LOG_DISCARD;
    case STATUS_ERROR: return LOG_ERROR;
    case STATUS_FATAL: return LOG_FATAL;
    default: return LOG_EVENTS;
    }
}

const char *log_category(Status status) { return LOG_CATEGORY[category_index(status)]; }

/* A message goes out when its category is on; an error's or a fatal's always (the host must be
 * able to learn why a call failed, whatever it asked for). */
static void log_text(Instance *inst, Status status, const char *text) {
    if (status == STATUS_WARNING) inst->warned = 1;
    if (status < STATUS_ERROR && !(inst->log_categories & (1u << category_index(status)))) return;
    inst->standard->send(inst, status, log_category(status), text);
}

void log_labelled(Instance *inst, Status status, const char *fmt, ...) {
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
static void model_message(Instance *inst, Status status, const char *fmt, va_list ap) {
    if (inst->provisional) return;
    char text[MESSAGE_SIZE];
    vsnprintf(text, sizeof text, fmt, ap);
    log_labelled(inst, status, "%s", text);
}

void model_event(Instance *inst, const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    model_message(inst, STATUS_OK, fmt, ap);
    va_end(ap);
}

void model_forward(Instance *inst, Status status, const char *text) {
    if (inst->provisional && status < STATUS_ERROR) return;
    log_text(inst, status, text);
}

void model_warn(Instance *inst, const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    model_message(inst, STATUS_WARNING, fmt, ap);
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

const char *type_name(const Instance *inst, VarType t) { return inst->standard->type_names[t]; }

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
int non_finite(Instance *inst, Causality causality, char *buf, size_t size) {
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

/* Recompute direct-feedthrough outputs; on failure log an STATUS_ERROR from `call` and leave the outputs invalid:
 * inputs_changed stays set, so every get of an output fails the same way until an input makes them
 * computable again (the caller returns STATUS_ERROR, never the previous outputs with STATUS_OK). */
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
        log_labelled(inst, STATUS_ERROR, "%s: the outputs cannot be computed from the present inputs: %s; they stay "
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

/* -- lifecycle -------------------------------------------------------------------------------------------- */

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

void instance_free(Instance *inst) { free_instance(inst); }

Instance *instance_new(const Standard *standard, const char *name, int model_exchange, int logging_on) {
    Instance *inst = calloc(1, sizeof *inst);
    if (!inst) return NULL;
    inst->standard = standard;
    inst->model_exchange = model_exchange;
    inst->log_categories = logging_on ? LOG_ALL : LOG_STATUS;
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
        return NULL;
    }
    for (int vr = 0; vr < N_VARS; vr++) {
        if (VAR(vr).type != TYPE_REAL) continue;
        if (VAR(vr).causality == CAUSALITY_INPUT) inst->real_inputs[inst->n_real_inputs++] = vr;
        if (VAR(vr).causality == CAUSALITY_OUTPUT) inst->real_outputs[inst->n_real_outputs++] = vr;
    }
    inst->phase = PHASE_INSTANTIATED;
    set_start_values(inst);
    if (inst->string)
        for (int vr = 0; vr < N_VARS; vr++)
            if (VAR(vr).type == TYPE_STRING && !inst->string[vr]) {
                free_instance(inst);
                return NULL;
            }
    return inst;
}

Status instance_fatal(Instance *inst, const char *call) {
    log_labelled(inst, STATUS_FATAL, "%s: out of memory; the instance cannot go on (free it)", call);
    inst->phase = PHASE_FATAL;
    return STATUS_FATAL;
}

void instance_reset(Instance *inst) {
    release_setup(inst);
    memset(inst->state, 0, model_state_size);
    set_start_values(inst);
    inst->phase = PHASE_INSTANTIATED;
    inst->start_time = inst->time = 0.0;
    inst->initialized = inst->inputs_changed = inst->init_dirty = 0;
}

int set_log_categories(Instance *inst, int on, size_t n, const char *const categories[], const char *call) {
    /* no categories: all of them (FMI 2.0 §2.1.5, FMI 3.0 §2.3.1); else the named ones, all known or none changed */
    unsigned chosen = n == 0 ? LOG_ALL : 0u;
    if (n > 0 && !categories) {
        log_labelled(inst, STATUS_ERROR, "%s: the categories array is NULL (%zu asked for)", call, n);
        return 0;
    }
    for (size_t i = 0; i < n; i++) {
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
            log_labelled(inst, STATUS_ERROR, "%s: %s is not a log category of this FMU (those of "
                         "modelDescription.xml: logEvents, logStatusWarning, logStatusDiscard, logStatusError, "
                         "logStatusFatal, logAll); nothing was changed", call, quoted);
            return 0;
        }
    }
    if (on) inst->log_categories |= chosen;
    else inst->log_categories &= ~chosen;
    return 1;
}

/* logEvents: the initialization summary */
static void initialized_event(Instance *inst) {
    char g[FMT_G_SIZE];
    int n_parameters = 0;
    for (int vr = 0; vr < N_VARS; vr++) n_parameters += VAR(vr).causality == CAUSALITY_PARAMETER;
    log_labelled(inst, STATUS_OK, "initialized at t = %s s: %d parameters in range, %d Real inputs, %d Real outputs%s",
                 fmt_g(g, inst->start_time, 9), n_parameters, inst->n_real_inputs, inst->n_real_outputs,
                 inst->warned ? " (with the warnings above)" : "");
}

Status instance_exit_initialization(Instance *inst, const char *call) {
    /* a warning logged here is Warning returned: a normalized q0, a non-finite input start value, initial
     * outputs that the inputs do not allow yet (not Error: masters differ in what the inputs hold now --
     * libcosim copies not-yet-initialized outputs into them -- so only parameters fail) */
    inst->warned = 0;
    char problems[MESSAGE_SIZE];
    if (parameter_problems(inst, problems, sizeof problems)) {
        log_labelled(inst, STATUS_ERROR, "%s", problems);
        inst->phase = PHASE_ERROR;
        return STATUS_ERROR;
    }
    /* a non-finite input start value is set aside for the initial outputs and reported; every step
     * is discarded until the input is finite */
    double *held = malloc(sizeof(double) * (size_t)N_VARS);
    if (!held) return instance_fatal(inst, call);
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
        log_labelled(inst, STATUS_ERROR, "%s", inst->message[0] ? inst->message : "initialization failed");
        release_setup(inst);
        inst->phase = PHASE_ERROR;
        return STATUS_ERROR;
    }
    if (n_bad)
        log_labelled(inst, STATUS_WARNING, "non-finite input start value %s (valid range: finite): the initial outputs "
                     "use the declared start, and every step is discarded until the input is finite", bad);
    inst->initialized = 1;
    /* Model Exchange enters eventMode (FMI 2.0 §3.2.3, FMI 3.0 §3.2), Co-Simulation stepComplete / stepMode */
    inst->phase = inst->model_exchange ? PHASE_EVENT_MODE : PHASE_STEP_COMPLETE;
    inst->time = inst->start_time;
    sync_state_variables(inst);
    if (model_info.direct_feedthrough) {
        if (!refresh_outputs(inst, call)) return STATUS_ERROR;
        initialized_event(inst);
        return inst->warned ? STATUS_WARNING : STATUS_OK;
    }
    if (non_finite(inst, CAUSALITY_OUTPUT, bad, sizeof bad)) {
        log_labelled(inst, STATUS_ERROR, "initialization produced non-finite outputs: %s", bad);
        release_setup(inst);
        inst->initialized = 0;
        inst->phase = PHASE_ERROR;
        return STATUS_ERROR;
    }
    inst->inputs_changed = 0;
    initialized_event(inst);
    return inst->warned ? STATUS_WARNING : STATUS_OK;
}

/* -- get and set ---------------------------------------------------------------------------------------- */

/* In Co-Simulation the outputs of a direct-feedthrough model follow its inputs; in Model Exchange every model's:
 * its outputs are those of the host's time, states and inputs, with no step between (a stateful model's
 * evaluate computes them from its states). */
int outputs_follow_inputs(const Instance *inst) { return model_info.direct_feedthrough || inst->model_exchange; }

int outputs_ready(Instance *inst, int wants_output, const char *call) {
    if (!wants_output) return 1;
    if (inst->phase == PHASE_INITIALIZATION && !inst->initialized) provisional_outputs(inst);
    /* after a discarded step the outputs are those of the last successful step (lastSuccessfulTime), whatever
     * inputs the failed step was given */
    /* (no setup after a failed initialization: FMI 3.0's Terminated keeps the last outputs) */
    else if (outputs_follow_inputs(inst) && inst->inputs_changed && inst->initialized &&
             (inst->phase == PHASE_STEP_COMPLETE || inst->phase == PHASE_TERMINATED ||
              inst->phase == PHASE_EVENT_MODE || inst->phase == PHASE_CONTINUOUS_TIME))
        return refresh_outputs(inst, call);
    return 1;
}

/* parameters and inputs before initialization ends, inputs after it; never outputs or calculated parameters
 * (the states that allow no set at all are refused by the glue's table first) */
int settable(Instance *inst, int vr, const char *call) {
    const VarInfo *v = &VAR(vr);
    const char *why = NULL;
    char text[256];
    if (v->causality == CAUSALITY_OUTPUT || v->causality == CAUSALITY_CALCULATED_PARAMETER ||
        v->causality == CAUSALITY_LOCAL)
        why = "is computed by the FMU and cannot be set";
    else if (v->fixed && (inst->phase == PHASE_STEP_COMPLETE || inst->phase == PHASE_EVENT_MODE ||
                          inst->phase == PHASE_CONTINUOUS_TIME)) {
        text_set(text, sizeof text, "is a fixed parameter: it is set before %sExitInitializationMode, not after",
                 inst->standard->prefix);
        why = text;
    } else if (inst->phase == PHASE_CONTINUOUS_TIME && v->causality != CAUSALITY_INPUT) {
        text_set(text, sizeof text, "is not an input: in continuousTimeMode only continuous inputs are set (%s §%s)",
                 inst->standard->version, inst->standard->me_sequence);
        why = text;
    }
    if (!why) return 1;
    log_labelled(inst, STATUS_ERROR, "%s: %s %s; no value was changed", call, v->name, why);
    return 0;
}

void after_set(Instance *inst, int any_parameter) {
    inst->inputs_changed = 1;
    if (inst->phase == PHASE_INITIALIZATION) inst->init_dirty = 1;
    if (any_parameter) inst->parameters_changed = 1;
}

int string_fits(Instance *inst, int vr, const char *value, const char *call) {
    const char *s = value ? value : "";
    if (strlen(s) <= MAX_STRING) return 1;
    log_labelled(inst, STATUS_ERROR, "%s: %s: a string of %zu characters is invalid: valid range is at most %d "
                 "characters", call, VAR(vr).name, strlen(s), MAX_STRING);
    return 0;
}

int set_string(Instance *inst, int vr, const char *value, const char *call) {
    char *copy = text_copy(value ? value : "");
    if (!copy) {
        instance_fatal(inst, call);
        return 0;
    }
    free(inst->string[vr]);
    inst->string[vr] = copy;
    return 1;
}

/* -- stepping -------------------------------------------------------------------------------------------- */

Status instance_do_step(Instance *inst, double t, double h) {
    if (!(isfinite(t) && fabs(t - inst->time) <= 1e-9 * fmax(1.0, fabs(inst->time)))) {
        char g1[FMT_G_SIZE], g2[FMT_G_SIZE];
        log_labelled(inst, STATUS_ERROR, "communication point %s s is not where the last step ended (%s s): a step "
                     "cannot jump back or skip time", fmt_g(g1, t, 9), fmt_g(g2, inst->time, 9));
        return STATUS_ERROR;
    }
    if (!(isfinite(h) && h > 0.0)) {
        char v[64];
        py_repr_double(h, v, sizeof v);
        log_labelled(inst, STATUS_ERROR, "communication step size = %s s is invalid: valid range is (0, inf)", v);
        return STATUS_ERROR;
    }
    char bad[MESSAGE_SIZE], gt[FMT_G_SIZE], gh[FMT_G_SIZE];     /* formatted only for a message */
    if (non_finite(inst, CAUSALITY_INPUT, bad, sizeof bad)) {
        log_labelled(inst, STATUS_DISCARD, "at t = %s s, non-finite input: %s (valid range: finite); the step was "
                     "rejected and the state kept", fmt_g(gt, t, 9), bad);
        inst->phase = PHASE_STEP_FAILED;
        return STATUS_DISCARD;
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
        log_labelled(inst, STATUS_DISCARD, "step from t = %s s by %s s failed: %s; the state was kept at its last "
                     "valid value", fmt_g(gt, t, 9), fmt_g(gh, h, 9), inst->message);
        inst->phase = PHASE_STEP_FAILED;
        return STATUS_DISCARD;
    }
    inst->time = t + h;
    inst->inputs_changed = 0;
    sync_state_variables(inst);
    return STATUS_OK;
}

/* -- Model Exchange ---------------------------------------------------------------------------------------- */

int sized(Instance *inst, const char *call, const void *array, size_t n, int expected, const char *what) {
    if (n != (size_t)expected) {
        log_labelled(inst, STATUS_ERROR, "%s: %zu %s asked for; this FMU has %d (modelDescription.xml)", call, n,
                     what, expected);
        return 0;
    }
    if (n > 0 && !array) {
        log_labelled(inst, STATUS_ERROR, "%s: the array is NULL (%zu values)", call, n);
        return 0;
    }
    return 1;
}

/* the outputs of the present time, states and inputs, before the model's event functions read them */
static int outputs_current(Instance *inst, const char *call) {
    int settled = (inst->phase == PHASE_EVENT_MODE || inst->phase == PHASE_CONTINUOUS_TIME ||
                   inst->phase == PHASE_TERMINATED) && inst->initialized;
    if (!(settled && outputs_follow_inputs(inst) && inst->inputs_changed)) return 1;
    return refresh_outputs(inst, call);
}

Status me_update_discrete_states(Instance *inst, EventUpdate *ev, const char *call) {
    EventUpdate none = {0, 0, 0, 0, 0.0};
    *ev = none;
    inst->warned = 0;
    if (model_info.continuous->event_update) {
        if (!outputs_current(inst, call)) return STATUS_ERROR;
        inst->message[0] = '\0';
        if (model_info.continuous->event_update(inst, ev) != STATUS_OK) {
            char g[FMT_G_SIZE];
            log_labelled(inst, STATUS_ERROR, "%s at t = %s s: %s", call, fmt_g(g, inst->time, 9), inst->message);
            return STATUS_ERROR;
        }
        if (ev->values_changed) {
            inst->inputs_changed = 1;     /* outputs of the changed states at the next get */
            sync_state_variables(inst);
        }
    }
    if (ev->next_time_defined) ev->next_time += inst->start_time;
    return inst->warned ? STATUS_WARNING : STATUS_OK;
}

Status me_set_time(Instance *inst, double time, const char *call) {
    if (!isfinite(time)) {
        char v[64];
        py_repr_double(time, v, sizeof v);
        log_labelled(inst, STATUS_ERROR, "%s: time = %s s is invalid: valid range is finite", call, v);
        return STATUS_ERROR;
    }
    inst->time = time;
    if (model_info.continuous->set_time) {
        inst->message[0] = '\0';
        if (model_info.continuous->set_time(inst, time - inst->start_time) != STATUS_OK) {
            char g[FMT_G_SIZE];
            log_labelled(inst, STATUS_ERROR, "%s(%s): %s", call, fmt_g(g, time, 9), inst->message);
            return STATUS_ERROR;
        }
        inst->inputs_changed = 1;           /* outputs of the new time: recomputed at the next get */
    }
    return STATUS_OK;
}

Status me_set_states(Instance *inst, const double *x, size_t nx, const char *call) {
    if (!sized(inst, call, x, nx, N_STATES, "states")) return STATUS_ERROR;
    if (nx == 0) return STATUS_OK;
    for (size_t i = 0; i < nx; i++)
        if (!isfinite(x[i])) {
            char v[64];
            py_repr_double(x[i], v, sizeof v);
            log_labelled(inst, STATUS_ERROR, "%s: x[%zu] = %s is invalid: valid range is finite; the states were not "
                         "changed", call, i + 1, v);
            return STATUS_ERROR;
        }
    model_info.continuous->set_states(inst, x);
    sync_state_variables(inst);
    inst->inputs_changed = 1;               /* direct-feedthrough outputs of the new states: at the next get */
    return STATUS_OK;
}

Status me_derivatives(Instance *inst, double *dx, size_t nx, const char *call) {
    if (!sized(inst, call, dx, nx, N_STATES, "derivatives")) return STATUS_ERROR;
    if (inst->phase == PHASE_INITIALIZATION && !inst->initialized) provisional_outputs(inst);   /* the initial states */
    if (nx == 0) return STATUS_OK;
    if (inst->phase == PHASE_ERROR || (!inst->initialized && !inst->provisional_setup)) {
        /* for a host's diagnosis (the standards allow the call there): the derivatives last computed, not new
         * ones from states an error left undefined (or without the setup a failed initialization did not build) */
        for (size_t i = 0; i < nx; i++) dx[i] = inst->real[model_info.continuous->derivative_vrs[i]];
        return STATUS_OK;
    }
    char bad[MESSAGE_SIZE];
    if (non_finite(inst, CAUSALITY_INPUT, bad, sizeof bad)) {
        log_labelled(inst, STATUS_ERROR, "%s: non-finite input: %s (valid range: finite)", call, bad);
        return STATUS_ERROR;
    }
    inst->message[0] = '\0';
    if (model_info.continuous->derivatives(inst, dx) != STATUS_OK || !all_finite(dx, nx)) {
        log_labelled(inst, STATUS_ERROR, "%s at t = %s s: %s", call, fmt_g(bad, inst->time, 9),
                     inst->message[0] ? inst->message : "the derivatives are not finite");
        return STATUS_ERROR;
    }
    for (size_t i = 0; i < nx; i++) inst->real[model_info.continuous->derivative_vrs[i]] = dx[i];
    return STATUS_OK;
}

Status me_event_indicators(Instance *inst, double *z, size_t nz, const char *call) {
    if (!sized(inst, call, z, nz, N_INDICATORS, "event indicators")) return STATUS_ERROR;
    if (inst->phase == PHASE_INITIALIZATION && !inst->initialized) provisional_outputs(inst);   /* the initial states */
    else if (!outputs_current(inst, call)) return STATUS_ERROR;
    if (nz == 0) return STATUS_OK;
    inst->message[0] = '\0';
    if (model_info.continuous->event_indicators(inst, z) != STATUS_OK || !all_finite(z, nz)) {
        char g[FMT_G_SIZE];
        log_labelled(inst, STATUS_ERROR, "%s at t = %s s: %s", call, fmt_g(g, inst->time, 9),
                     inst->message[0] ? inst->message : "the event indicators are not finite");
        return STATUS_ERROR;
    }
    return STATUS_OK;
}

Status me_states(Instance *inst, double *x, size_t nx, const char *call) {
    if (!sized(inst, call, x, nx, N_STATES, "states")) return STATUS_ERROR;
    if (inst->phase == PHASE_INITIALIZATION && !inst->initialized) provisional_outputs(inst);   /* the initial states */
    if (nx) model_info.continuous->get_states(inst, x);
    return STATUS_OK;
}

Status me_nominals(Instance *inst, double *nominal, size_t nx, const char *call) {
    if (!sized(inst, call, nominal, nx, N_STATES, "states")) return STATUS_ERROR;
    if (nx) model_info.continuous->nominals(inst, nominal);
    return STATUS_OK;
}

/* -- FMU state ------------------------------------------------------------------------------------------- */

Status state_get(Instance *inst, void **state, const char *call) {
    if (!state) { log_labelled(inst, STATUS_ERROR, "%s: FMUState is NULL", call); return STATUS_ERROR; }
    /* captured as it is: outputs not yet recomputed after a set are recomputed after a restore */
    FmuState *s = fmu_state_capture(inst, (FmuState *)*state);
    if (!s) return instance_fatal(inst, call);
    *state = s;
    return STATUS_OK;
}

Status state_set(Instance *inst, const void *state, const char *call) {
    if (!state) { log_labelled(inst, STATUS_ERROR, "%s: FMUState is NULL", call); return STATUS_ERROR; }
    inst->message[0] = '\0';
    if (fmu_state_restore(inst, (const FmuState *)state) != STATUS_OK) {
        log_labelled(inst, STATUS_ERROR, "%s failed: %s", call, inst->message);
        return STATUS_ERROR;
    }
    return STATUS_OK;
}

Status state_serialize(Instance *inst, const void *state, unsigned char *out, size_t size, const char *call) {
    if (!state || !out) { log_labelled(inst, STATUS_ERROR, "%s: NULL argument", call); return STATUS_ERROR; }
    size_t need = fmu_state_serialized_size((const FmuState *)state);
    if (size < need) {
        log_labelled(inst, STATUS_ERROR, "%s: the buffer holds %zu bytes, the state needs %zu", call, size, need);
        return STATUS_ERROR;
    }
    fmu_state_serialize((const FmuState *)state, out);
    return STATUS_OK;
}

Status state_deserialize(Instance *inst, const unsigned char *bytes, size_t size, void **state, const char *call) {
    if (!bytes || !state) { log_labelled(inst, STATUS_ERROR, "%s: NULL argument", call); return STATUS_ERROR; }
    inst->message[0] = '\0';
    FmuState *s = fmu_state_deserialize(inst, bytes, size);
    if (!s) {
        log_labelled(inst, STATUS_ERROR, "%s: %s", call, inst->message);
        return STATUS_ERROR;
    }
    if (*state) fmu_state_free((FmuState *)*state);
    *state = s;
    return STATUS_OK;
}
