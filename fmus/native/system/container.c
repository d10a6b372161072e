/* container.c: the model of a system FMU (container.h): its components' instances, their initialization
 * and stepping as the master does it, and their FMU states beside the system's own.
 *
 * The master's calls, in its order (python/coulombfmu/cosim/master.py, the zero-order-hold coupling):
 * - initialization, per component in the dependency order: fmi2SetupExperiment(start time),
 *   fmi2EnterInitializationMode, its parameters, fmi2ExitInitializationMode; then every component's
 *   outputs read, and once more in that order each component's inputs set from the outputs so far and
 *   its outputs read (the first step starts from consistent inputs);
 * - a step of the system's `step` h from t_k = t0 + k h: Gauss-Seidel sets each component's inputs from
 *   the newest outputs, steps it and reads its outputs, in the dependency order; Jacobi sets every
 *   input from the outputs at t_k, steps every component, then reads every output.
 * A system doStep of n h runs n such steps. A component's failure fails the system's step with the
 * component's name, the time and the component's own message (fmi2Discard; the glue keeps the system's
 * outputs, and fmi2SetFMUstate, which restores the components too, fmi2Terminate or fmi2Reset follow).
 */
#include "numerics/numerics.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "system/container.h"
#include "io/pyformat.h"

typedef struct {
    int64_t k;                 /* communication steps of `step` taken since the start time */
} ModelState;

const size_t model_state_size = sizeof(ModelState);

/* -- the components' instances ---------------------------------------------------------------------- */

/* the logger environment of one component: what it reported as failed, for the system's message */
typedef struct {
    Instance *system;
    char errors[MESSAGE_SIZE];
} Link;

typedef struct {
    fmi2Component *instances;
    Link *links;
    fmi2CallbackFunctions *callbacks;
    double *real_buffer;       /* one component's Real inputs, gathered for its fmi2SetReal */
} Components;

#define SPEC(i) (&system_spec.components[(i)])

/* A component's message: a printf format whose '%' are doubled and that has no arguments (how the glue
 * sends it). Events and warnings go on to the system's host; what comes with fmi2Discard or worse is
 * kept for the system's own message about the failure. */
static void component_logger(fmi2ComponentEnvironment env, fmi2String instance_name, fmi2Status status,
                             fmi2String category, fmi2String message, ...) {
    (void)instance_name; (void)category;
    Link *link = (Link *)env;
    char text[MESSAGE_SIZE];
    size_t n = 0;
    for (const char *m = message ? message : ""; *m && n + 1 < sizeof text; m++) {
        text[n++] = *m;
        if (m[0] == '%' && m[1] == '%') m++;
    }
    text[n] = '\0';
    if (status < fmi2Discard) {
        model_forward(link->system, (Status)status, text);
        return;
    }
    size_t used = strlen(link->errors);
    if (used && used + 2 < sizeof link->errors) {
        memcpy(link->errors + used, "; ", 3);
        used += 2;
    }
    if (used + 1 < sizeof link->errors) text_set(link->errors + used, sizeof link->errors - used, "%s", text);
}

static void free_components(Instance *inst) {
    Components *c = (Components *)inst->owned;
    if (!c) return;
    for (int i = 0; i < system_spec.n_components; i++)
        if (c->instances && c->instances[i]) SPEC(i)->model->free_instance(c->instances[i]);
    free(c->instances);
    free(c->links);
    free(c->callbacks);
    free(c->real_buffer);
    free(c);
    inst->owned = NULL;
}

static const char *reported(const Components *c, int i) {
    return c->links[i].errors[0] ? c->links[i].errors : "(the component logged no message)";
}

/* The components' instances, made at the first need and kept until the system's fmi2FreeInstance (a
 * reset resets them). Each finds its model's data files in resources/<Model>/ of the system FMU. */
static Components *components_of(Instance *inst) {
    if (inst->owned) return (Components *)inst->owned;
    int n = system_spec.n_components, most = 1;
    for (int i = 0; i < n; i++) most = SPEC(i)->n_real_inputs > most ? SPEC(i)->n_real_inputs : most;
    Components *c = calloc(1, sizeof *c);
    if (!c) { model_fail(inst, "out of memory"); return NULL; }
    inst->owned = c;
    c->instances = calloc((size_t)n, sizeof *c->instances);
    c->links = calloc((size_t)n, sizeof *c->links);
    c->callbacks = calloc((size_t)n, sizeof *c->callbacks);
    c->real_buffer = calloc((size_t)most, sizeof(double));
    if (!c->instances || !c->links || !c->callbacks || !c->real_buffer) {
        free_components(inst);
        model_fail(inst, "out of memory");
        return NULL;
    }
    for (int i = 0; i < n; i++) {
        const ComponentSpec *spec = SPEC(i);
        c->links[i].system = inst;
        c->callbacks[i].logger = component_logger;
        c->callbacks[i].allocateMemory = calloc;
        c->callbacks[i].freeMemory = free;
        c->callbacks[i].componentEnvironment = &c->links[i];
        char *uri = NULL;
        if (inst->resource_uri) {
            size_t len = strlen(inst->resource_uri);
            int slash = len > 0 && inst->resource_uri[len - 1] == '/';
            size_t size = len + strlen(spec->model->model_name) + 3;
            uri = malloc(size);
            if (!uri) { free_components(inst); model_fail(inst, "out of memory"); return NULL; }
            text_set(uri, size, "%s%s%s/", inst->resource_uri, slash ? "" : "/", spec->model->model_name);
        }
        c->instances[i] = spec->model->instantiate(spec->name, fmi2CoSimulation, spec->model->guid, uri,
                                                   &c->callbacks[i], fmi2False, fmi2True);
        free(uri);
        if (!c->instances[i]) {
            model_fail(inst, "component '%s' (%s) could not be instantiated: %s", spec->name,
                       spec->model->model_name, reported(c, i));
            free_components(inst);
            return NULL;
        }
    }
    return c;
}

static const char *status_name(fmi2Status s) {
    switch (s) {
    case fmi2OK: return "fmi2OK";
    case fmi2Warning: return "fmi2Warning";
    case fmi2Discard: return "fmi2Discard";
    case fmi2Error: return "fmi2Error";
    case fmi2Fatal: return "fmi2Fatal";
    default: return "fmi2Pending";
    }
}

/* the master's message: component, time, call, status and the component's own message */
static Status component_failed(Instance *inst, const Components *c, int i, double t, const char *call,
                               fmi2Status status) {
    char g[FMT_G_SIZE];
    return model_fail(inst, "component '%s' failed at t = %s s in %s with %s: %s", SPEC(i)->name, fmt_g(g, t, 9),
                      call, status_name(status), reported(c, i));
}

#define CHECKED(call, what)                                                    \
    do {                                                                       \
        fmi2Status st_ = (call);                                               \
        if (st_ > fmi2Warning) return component_failed(inst, c, i, t, what, st_); \
    } while (0)

/* one component's parameters, from the system's (initialization mode) */
static Status set_parameters(Instance *inst, Components *c, int i, double t) {
    const ComponentSpec *spec = SPEC(i);
    fmi2Component comp = c->instances[i];
    for (int j = 0; j < spec->n_parameters; j++) {
        const Binding *b = &spec->parameters[j];
        switch (b->type) {
        case TYPE_REAL: CHECKED(spec->model->set_real(comp, &b->vr, 1, &inst->real[b->system_vr]), "fmi2SetReal"); break;
        case TYPE_INTEGER: CHECKED(spec->model->set_integer(comp, &b->vr, 1, &inst->integer[b->system_vr]), "fmi2SetInteger"); break;
        case TYPE_BOOLEAN: CHECKED(spec->model->set_boolean(comp, &b->vr, 1, &inst->integer[b->system_vr]), "fmi2SetBoolean"); break;
        case TYPE_STRING: {
            fmi2String s = inst->string[b->system_vr] ? inst->string[b->system_vr] : "";
            CHECKED(spec->model->set_string(comp, &b->vr, 1, &s), "fmi2SetString");
            break;
        }
        }
    }
    return STATUS_OK;
}

/* one component's connected inputs from the system's values: one fmi2SetReal for the Real ones */
static Status set_inputs(Instance *inst, Components *c, int i, double t) {
    const ComponentSpec *spec = SPEC(i);
    fmi2Component comp = c->instances[i];
    if (spec->n_real_inputs) {
        for (int j = 0; j < spec->n_real_inputs; j++) c->real_buffer[j] = inst->real[spec->real_input_sources[j]];
        CHECKED(spec->model->set_real(comp, spec->real_input_vrs, (size_t)spec->n_real_inputs, c->real_buffer),
                "fmi2SetReal");
    }
    for (int j = 0; j < spec->n_discrete_inputs; j++) {
        const Binding *b = &spec->discrete_inputs[j];
        if (b->type == TYPE_INTEGER)
            CHECKED(spec->model->set_integer(comp, &b->vr, 1, &inst->integer[b->system_vr]), "fmi2SetInteger");
        else
            CHECKED(spec->model->set_boolean(comp, &b->vr, 1, &inst->integer[b->system_vr]), "fmi2SetBoolean");
    }
    return STATUS_OK;
}

/* one component's outputs into the system's, in place */
static Status get_outputs(Instance *inst, Components *c, int i, double t) {
    const ComponentSpec *spec = SPEC(i);
    fmi2Component comp = c->instances[i];
    if (spec->n_real_outputs)
        CHECKED(spec->model->get_real(comp, spec->real_output_vrs, (size_t)spec->n_real_outputs,
                                      &inst->real[spec->real_output_first]), "fmi2GetReal");
    if (spec->n_integer_outputs)
        CHECKED(spec->model->get_integer(comp, spec->integer_output_vrs, (size_t)spec->n_integer_outputs,
                                         &inst->integer[spec->integer_output_first]), "fmi2GetInteger");
    if (spec->n_boolean_outputs)
        CHECKED(spec->model->get_boolean(comp, spec->boolean_output_vrs, (size_t)spec->n_boolean_outputs,
                                         &inst->integer[spec->boolean_output_first]), "fmi2GetBoolean");
    return STATUS_OK;
}

static Status do_step(Instance *inst, Components *c, int i, double t, double h) {
    char call[96], g1[FMT_G_SIZE], g2[FMT_G_SIZE];
    c->links[i].errors[0] = '\0';
    fmi2Status st = SPEC(i)->model->do_step(c->instances[i], t, h, fmi2True);
    if (st <= fmi2Warning) return STATUS_OK;
    text_set(call, sizeof call, "doStep(%s, %s)", fmt_g(g1, t, 9), fmt_g(g2, h, 9));
    return component_failed(inst, c, i, t, call, st);
}

#define TRY(x) do { if ((x) != STATUS_OK) return STATUS_ERROR; } while (0)

/* -- the model interface ---------------------------------------------------------------------------- */

Status model_initialize(Instance *inst) {
    Components *c = components_of(inst);
    if (!c) return STATUS_ERROR;
    double t = inst->start_time;
    for (int k = 0; k < system_spec.n_components; k++) {
        int i = system_spec.order[k];
        const ComponentModel *m = SPEC(i)->model;
        c->links[i].errors[0] = '\0';
        CHECKED(m->setup_experiment(c->instances[i], fmi2False, 0.0, t, fmi2False, 0.0), "fmi2SetupExperiment");
        CHECKED(m->enter_initialization_mode(c->instances[i]), "fmi2EnterInitializationMode");
        TRY(set_parameters(inst, c, i, t));
        CHECKED(m->exit_initialization_mode(c->instances[i]), "fmi2ExitInitializationMode");
    }
    for (int k = 0; k < system_spec.n_components; k++) TRY(get_outputs(inst, c, system_spec.order[k], t));
    for (int k = 0; k < system_spec.n_components; k++) {
        int i = system_spec.order[k];
        TRY(set_inputs(inst, c, i, t));
        TRY(get_outputs(inst, c, i, t));
    }
    ((ModelState *)inst->state)->k = 0;
    return STATUS_OK;
}

Status model_evaluate(Instance *inst) {
    (void)inst;                /* no direct feedthrough: outputs change in fmi2DoStep only */
    return STATUS_OK;
}

static Status step_once(Instance *inst, Components *c, double t, double h) {
    int n = system_spec.n_components;
    if (system_spec.jacobi) {
        for (int i = 0; i < n; i++) TRY(set_inputs(inst, c, i, t));
        for (int i = 0; i < n; i++) TRY(do_step(inst, c, i, t, h));
        for (int i = 0; i < n; i++) TRY(get_outputs(inst, c, i, t));
        return STATUS_OK;
    }
    for (int k = 0; k < n; k++) {
        int i = system_spec.order[k];
        TRY(set_inputs(inst, c, i, t));
        TRY(do_step(inst, c, i, t, h));
        TRY(get_outputs(inst, c, i, t));
    }
    return STATUS_OK;
}

Status model_step(Instance *inst, double t, double H) {
    (void)t;                   /* the steps run on the system's own grid t0 + k h */
    Components *c = components_of(inst);
    if (!c) return STATUS_ERROR;
    ModelState *s = (ModelState *)inst->state;
    double h = inst->real[system_spec.step_vr];
    double n = floor(H / h + 0.5);
    if (!(n >= 1.0 && fabs(n * h - H) <= 1e-9 * fmax(H, h) && n <= 1e15)) {
        char g1[FMT_G_SIZE], g2[FMT_G_SIZE];
        return model_fail(inst, "the communication step %s s is not a whole number of the system's step = %s s "
                          "(its parameter step)", fmt_g(g1, H, 12), fmt_g(g2, h, 12));
    }
    for (int64_t j = 0; j < (int64_t)n; j++) {
        TRY(step_once(inst, c, inst->start_time + (double)s->k * h, h));
        s->k++;
    }
    return STATUS_OK;
}

const char *model_state_problem(const Values *values, const void *model_state, char *buf, size_t size) {
    (void)values; (void)buf; (void)size;
    const ModelState *s = (const ModelState *)model_state;
    if (s->k < 0 || s->k > ((int64_t)1 << 53)) return "the step count is negative or beyond 2^53";
    return NULL;
}

/* before a re-initialization, a reset and fmi2FreeInstance: the components back to instantiated */
void model_release(Instance *inst) {
    Components *c = (Components *)inst->owned;
    if (!c) return;
    for (int i = 0; i < system_spec.n_components; i++) SPEC(i)->model->reset(c->instances[i]);
}

/* -- the components' FMU states (runtime/fmu_state.c keeps them beside the system's) ------------------ */

typedef struct {
    fmi2FMUstate *states;      /* one per component, in the .ssd's order */
} Captured;

static void free_captured(Instance *inst, void *p) {
    Captured *cap = (Captured *)p;
    Components *c = (Components *)inst->owned;
    if (!cap) return;
    for (int i = 0; cap->states && i < system_spec.n_components; i++)
        if (cap->states[i] && c) SPEC(i)->model->free_fmu_state(c->instances[i], &cap->states[i]);
    free(cap->states);
    free(cap);
}

static void *capture(Instance *inst, void *reuse) {
    Components *c = components_of(inst);
    if (!c) return NULL;
    Captured *cap = reuse ? (Captured *)reuse : calloc(1, sizeof *cap);
    if (cap && !cap->states) cap->states = calloc((size_t)system_spec.n_components, sizeof(fmi2FMUstate));
    if (!cap || !cap->states) {
        if (cap && !reuse) free(cap);
        model_fail(inst, "out of memory");
        return NULL;
    }
    for (int i = 0; i < system_spec.n_components; i++) {
        c->links[i].errors[0] = '\0';
        if (SPEC(i)->model->get_fmu_state(c->instances[i], &cap->states[i]) > fmi2Warning) {
            model_fail(inst, "component '%s': fmi2GetFMUstate failed: %s", SPEC(i)->name, reported(c, i));
            free_captured(inst, cap);
            return NULL;
        }
    }
    return cap;
}

static Status restore(Instance *inst, const void *p) {
    const Captured *cap = (const Captured *)p;
    Components *c = components_of(inst);
    if (!c) return STATUS_ERROR;
    for (int i = 0; i < system_spec.n_components; i++) {
        c->links[i].errors[0] = '\0';
        if (SPEC(i)->model->set_fmu_state(c->instances[i], cap->states[i]) > fmi2Warning)
            return model_fail(inst, "component '%s': fmi2SetFMUstate failed: %s", SPEC(i)->name, reported(c, i));
    }
    return STATUS_OK;
}

static size_t component_size(Instance *inst, const Captured *cap, int i) {
    size_t n = 0;
    Components *c = (Components *)inst->owned;
    SPEC(i)->model->serialized_fmu_state_size(c->instances[i], cap->states[i], &n);
    return n;
}

/* layout: the number of components, then per component its serialized state's length and bytes */
static size_t serialized_size(Instance *inst, const void *p) {
    size_t size = sizeof(uint64_t);
    for (int i = 0; i < system_spec.n_components; i++)
        size += sizeof(uint64_t) + component_size(inst, (const Captured *)p, i);
    return size;
}

static void serialize(Instance *inst, const void *p, unsigned char *out) {
    const Captured *cap = (const Captured *)p;
    Components *c = (Components *)inst->owned;
    uint64_t n = (uint64_t)system_spec.n_components;
    memcpy(out, &n, sizeof n);
    out += sizeof n;
    for (int i = 0; i < system_spec.n_components; i++) {
        uint64_t len = (uint64_t)component_size(inst, cap, i);
        memcpy(out, &len, sizeof len);
        out += sizeof len;
        SPEC(i)->model->serialize_fmu_state(c->instances[i], cap->states[i], (fmi2Byte *)out, (size_t)len);
        out += len;
    }
}

static void *deserialize(Instance *inst, const unsigned char *bytes, size_t size) {
    Components *c = components_of(inst);
    if (!c) return NULL;
    uint64_t n = 0;
    if (size < sizeof n || (memcpy(&n, bytes, sizeof n), n != (uint64_t)system_spec.n_components)) {
        model_fail(inst, "the serialized state does not hold the states of this system's %d components",
                   system_spec.n_components);
        return NULL;
    }
    Captured *cap = calloc(1, sizeof *cap);
    if (cap) cap->states = calloc((size_t)system_spec.n_components, sizeof(fmi2FMUstate));
    if (!cap || !cap->states) {
        free(cap);
        model_fail(inst, "out of memory");
        return NULL;
    }
    size_t at = sizeof n;
    for (int i = 0; i < system_spec.n_components; i++) {
        uint64_t len = 0;
        if (size - at < sizeof len || (memcpy(&len, bytes + at, sizeof len), len > (uint64_t)(size - at - sizeof len))) {
            model_fail(inst, "the serialized state of component '%s' is truncated", SPEC(i)->name);
            free_captured(inst, cap);
            return NULL;
        }
        at += sizeof len;
        c->links[i].errors[0] = '\0';
        if (SPEC(i)->model->deserialize_fmu_state(c->instances[i], (const fmi2Byte *)(bytes + at), (size_t)len,
                                                  &cap->states[i]) > fmi2Warning) {
            model_fail(inst, "component '%s': %s", SPEC(i)->name, reported(c, i));
            free_captured(inst, cap);
            return NULL;
        }
        at += (size_t)len;
    }
    if (at != size) {
        model_fail(inst, "the serialized state has %zu bytes after its components' states", size - at);
        free_captured(inst, cap);
        return NULL;
    }
    return cap;
}

const OwnedInstances container_owned = {free_components, capture, restore, free_captured, serialized_size,
                                        serialize, deserialize};
