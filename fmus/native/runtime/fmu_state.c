/* fmu_state.c: FMU states and their serialized form (see fmu_state.h).
 *
 * Serialized layout (native byte order; a state is read back by the same FMU build on the same kind
 * of machine, as FMI 2.0 allows): the magic "CFMUSTA2", the GUID, the number of variables and the
 * ModelState size (both checked), phase, initialized and dirty flags, start time and time, then per
 * variable its double and its int, then every string (length, bytes), the ModelState bytes, for a model
 * that owns other instances (a system FMU) their states (length, bytes: model_info.owned->serialize) and
 * last a checksum of everything before it (FNV-1a, 64 bits).
 *
 * The bytes come from outside (a host may keep them in a file or a database): before anything is built
 * from them the checksum must match (a damaged buffer), the GUID and sizes must be this build's, the
 * phase one of ours, the times finite, and every parameter in the range fmi2ExitInitializationMode
 * checks (an edited buffer with its checksum redone: `n_bodies = 9` would index past the 8 bodies).
 */
#include "numerics/numerics.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "runtime/fmu_state.h"
#include "io/pyformat.h"

struct FmuState {
    Phase phase;
    int initialized, inputs_changed, init_dirty;
    double start_time, time;
    int n;
    double *real;
    int *integer;
    char **string;
    void *model_state;
    Instance *owner;           /* the instance that made it (the owned states belong to its components) */
    void *owned;               /* model_info.owned's capture, NULL for a component model */
};

#define OWNED model_info.owned

static const char MAGIC[8] = {'C', 'F', 'M', 'U', 'S', 'T', 'A', '2'};

/* FNV-1a, 64 bits: any change of one byte changes it (not a defence against a forger: the parameter
 * checks below are the defence against a deliberately edited state) */
static uint64_t checksum(const unsigned char *p, size_t n) {
    uint64_t h = 14695981039346656037u;
    for (size_t i = 0; i < n; i++) {
        h ^= p[i];
        h *= 1099511628211u;
    }
    return h;
}

static void free_strings(FmuState *s) {
    if (!s->string) return;
    for (int i = 0; i < s->n; i++) free(s->string[i]);
}

void fmu_state_free(FmuState *s) {
    if (!s) return;
    free_strings(s);
    free(s->string);
    free(s->real);
    free(s->integer);
    free(s->model_state);
    if (OWNED && s->owned) OWNED->free_state(s->owner, s->owned);
    free(s);
}

static FmuState *allocate(int n) {
    FmuState *s = calloc(1, sizeof *s);
    if (!s) return NULL;
    s->n = n;
    s->real = calloc((size_t)n, sizeof(double));
    s->integer = calloc((size_t)n, sizeof(int));
    s->string = calloc((size_t)n, sizeof(char *));
    s->model_state = calloc(1, model_state_size ? model_state_size : 1);
    if (!s->real || !s->integer || !s->string || !s->model_state) {
        fmu_state_free(s);
        return NULL;
    }
    return s;
}

FmuState *fmu_state_capture(Instance *inst, FmuState *reuse) {
    int n = model_info.n_variables;
    FmuState *s = reuse ? reuse : allocate(n);
    if (!s) return NULL;
    free_strings(s);
    for (int i = 0; i < n; i++) {
        s->string[i] = NULL;
        if (inst->string[i] && !(s->string[i] = text_copy(inst->string[i]))) {
            if (!reuse) fmu_state_free(s);
            return NULL;
        }
    }
    s->phase = inst->phase;
    s->initialized = inst->initialized;
    s->inputs_changed = inst->inputs_changed;
    s->init_dirty = inst->init_dirty;
    s->start_time = inst->start_time;
    s->time = inst->time;
    memcpy(s->real, inst->real, sizeof(double) * (size_t)n);
    memcpy(s->integer, inst->integer, sizeof(int) * (size_t)n);
    memcpy(s->model_state, inst->state, model_state_size);
    if (OWNED) {
        void *owned = OWNED->capture(inst, reuse ? reuse->owned : NULL);
        if (!owned) {                          /* capture freed what it could not reuse */
            if (reuse) reuse->owned = NULL;
            else fmu_state_free(s);
            return NULL;
        }
        s->owner = inst;
        s->owned = owned;
    }
    return s;
}

/* do the state's parameters equal the instance's (so its setup can stay)? */
static int same_parameters(const Instance *inst, const FmuState *s) {
    for (int i = 0; i < s->n; i++) {
        const VarInfo *v = &model_info.variables[i];
        if (v->causality != CAUSALITY_PARAMETER) continue;
        if (v->type == TYPE_REAL && memcmp(&inst->real[i], &s->real[i], sizeof(double)) != 0) return 0;
        if ((v->type == TYPE_INTEGER || v->type == TYPE_BOOLEAN) && inst->integer[i] != s->integer[i]) return 0;
        if (v->type == TYPE_STRING && strcmp(inst->string[i] ? inst->string[i] : "", s->string[i] ? s->string[i] : ""))
            return 0;
    }
    return 1;
}

static int copy_values(Instance *inst, const FmuState *s) {
    int n = s->n;
    for (int i = 0; i < n; i++) {
        char *c = text_copy(s->string[i] ? s->string[i] : "");
        if (!c) return 0;
        free(inst->string[i]);
        inst->string[i] = c;
    }
    memcpy(inst->real, s->real, sizeof(double) * (size_t)n);
    memcpy(inst->integer, s->integer, sizeof(int) * (size_t)n);
    return 1;
}

Status fmu_state_restore(Instance *inst, const FmuState *s) {
    int rebuild = s->initialized && !(inst->initialized && same_parameters(inst, s));
    if (!copy_values(inst, s)) return model_fail(inst, "out of memory");
    if (rebuild) {
        /* the setup of the state's parameters: initialize from them, then take the state's own values */
        release_setup(inst);
        inst->provisional = 1;
        Status st = model_initialize(inst);
        inst->provisional = 0;
        if (st != STATUS_OK) {
            inst->initialized = 0;
            inst->phase = PHASE_ERROR;
            return st;
        }
        if (!copy_values(inst, s)) return model_fail(inst, "out of memory");
    } else if (!s->initialized) {
        release_setup(inst);
    }
    if (OWNED) {
        Status st = OWNED->restore(inst, s->owned);
        if (st != STATUS_OK) {
            inst->initialized = 0;
            inst->phase = PHASE_ERROR;
            return st;
        }
    }
    memcpy(inst->state, s->model_state, model_state_size);
    inst->phase = s->phase;
    inst->initialized = s->initialized;
    inst->inputs_changed = s->inputs_changed;
    inst->init_dirty = s->init_dirty;
    inst->start_time = s->start_time;
    inst->time = s->time;
    return STATUS_OK;
}

/* -- serialization ------------------------------------------------------------------------------------ */

static size_t header_size(void) {
    return sizeof MAGIC + strlen(model_info.guid) + 1 + 2 * sizeof(uint64_t) + 4 * sizeof(int32_t) + 2 * sizeof(double);
}

size_t fmu_state_serialized_size(const FmuState *s) {
    size_t size = header_size() + (size_t)s->n * (sizeof(double) + sizeof(int32_t)) + model_state_size +
                  sizeof(uint64_t);
    for (int i = 0; i < s->n; i++) size += sizeof(uint64_t) + (s->string[i] ? strlen(s->string[i]) : 0);
    if (OWNED) size += sizeof(uint64_t) + OWNED->serialized_size(s->owner, s->owned);
    return size;
}

static unsigned char *put(unsigned char *p, const void *data, size_t n) {
    memcpy(p, data, n);
    return p + n;
}

void fmu_state_serialize(const FmuState *s, unsigned char *out) {
    unsigned char *p = put(out, MAGIC, sizeof MAGIC);
    p = put(p, model_info.guid, strlen(model_info.guid) + 1);
    uint64_t n = (uint64_t)s->n, ms = (uint64_t)model_state_size;
    p = put(p, &n, sizeof n);
    p = put(p, &ms, sizeof ms);
    int32_t flags[4] = {(int32_t)s->phase, s->initialized, s->inputs_changed, s->init_dirty};
    p = put(p, flags, sizeof flags);
    p = put(p, &s->start_time, sizeof(double));
    p = put(p, &s->time, sizeof(double));
    for (int i = 0; i < s->n; i++) {
        int32_t v = s->integer[i];
        p = put(p, &s->real[i], sizeof(double));
        p = put(p, &v, sizeof v);
    }
    for (int i = 0; i < s->n; i++) {
        uint64_t len = s->string[i] ? strlen(s->string[i]) : 0;
        p = put(p, &len, sizeof len);
        if (len) p = put(p, s->string[i], (size_t)len);
    }
    p = put(p, s->model_state, model_state_size);
    if (OWNED) {
        uint64_t len = (uint64_t)OWNED->serialized_size(s->owner, s->owned);
        p = put(p, &len, sizeof len);
        OWNED->serialize(s->owner, s->owned, p);
        p += len;
    }
    uint64_t sum = checksum(out, (size_t)(p - out));
    put(p, &sum, sizeof sum);
}

typedef struct {
    const unsigned char *p, *end;
} Reader;

static int take(Reader *r, void *data, size_t n) {
    if ((size_t)(r->end - r->p) < n) return 0;
    memcpy(data, r->p, n);
    r->p += n;
    return 1;
}

FmuState *fmu_state_deserialize(Instance *inst, const unsigned char *bytes, size_t size) {
    Reader r = {bytes, bytes + size};
    char magic[sizeof MAGIC];
    size_t glen = strlen(model_info.guid) + 1;
    if (!take(&r, magic, sizeof magic) || memcmp(magic, MAGIC, sizeof MAGIC) != 0) {
        model_fail(inst, "the %zu bytes are not a serialized state of a coulombfmu native FMU", size);
        return NULL;
    }
    uint64_t sum;
    if (size < sizeof MAGIC + sizeof sum ||
        (memcpy(&sum, bytes + size - sizeof sum, sizeof sum), sum != checksum(bytes, size - sizeof sum))) {
        model_fail(inst, "the serialized state is damaged: its checksum does not match its %zu bytes", size);
        return NULL;
    }
    r.end -= sizeof sum;
    if ((size_t)(r.end - r.p) < glen || memcmp(r.p, model_info.guid, glen) != 0) {
        model_fail(inst, "the serialized state belongs to another FMU (its GUID is not %s)", model_info.guid);
        return NULL;
    }
    r.p += glen;
    uint64_t n, ms;
    int32_t flags[4] = {0, 0, 0, 0};
    if (!take(&r, &n, sizeof n) || !take(&r, &ms, sizeof ms) || n != (uint64_t)model_info.n_variables ||
        ms != (uint64_t)model_state_size) {
        model_fail(inst, "the serialized state was written by another build of this FMU (sizes differ)");
        return NULL;
    }
    FmuState *s = allocate((int)n);
    if (!s) { model_fail(inst, "out of memory"); return NULL; }
    int ok = take(&r, flags, sizeof flags) && take(&r, &s->start_time, sizeof(double)) && take(&r, &s->time, sizeof(double));
    /* a state can be captured in every phase but stepInProgress, stepCanceled (never entered) and fatal; an
     * instance takes the states of its own interface only (Model Exchange's eventMode, continuousTimeMode;
     * Co-Simulation's stepComplete, stepFailed) */
    int me_phase = flags[0] == PHASE_EVENT_MODE || flags[0] == PHASE_CONTINUOUS_TIME;
    int cs_phase = flags[0] == PHASE_STEP_COMPLETE || flags[0] == PHASE_STEP_FAILED;
    if (ok && !((flags[0] >= PHASE_INSTANTIATED && flags[0] <= PHASE_ERROR) || cs_phase || me_phase)) ok = 0;
    if (ok && ((me_phase && !inst->model_exchange) || (cs_phase && inst->model_exchange))) {
        fmu_state_free(s);
        model_fail(inst, "the serialized state is one of a %s instance; this instance was instantiated for %s",
                   me_phase ? "Model Exchange" : "Co-Simulation", inst->model_exchange ? "Model Exchange" : "Co-Simulation");
        return NULL;
    }
    /* after initialization means a model set up from the parameters; the glue steps it without asking */
    if (ok && (cs_phase || me_phase || flags[0] == PHASE_TERMINATED) && !flags[1]) ok = 0;
    s->phase = (Phase)flags[0];
    s->initialized = flags[1] != 0;
    s->inputs_changed = flags[2] != 0;
    s->init_dirty = flags[3] != 0;
    for (int i = 0; ok && i < s->n; i++) {
        int32_t v = 0;
        ok = take(&r, &s->real[i], sizeof(double)) && take(&r, &v, sizeof v);
        s->integer[i] = v;
    }
    for (int i = 0; ok && i < s->n; i++) {
        uint64_t len;
        ok = take(&r, &len, sizeof len) && len <= (uint64_t)(r.end - r.p);
        if (!ok) break;
        s->string[i] = malloc((size_t)len + 1);
        if (!s->string[i]) { ok = 0; break; }
        memcpy(s->string[i], r.p, (size_t)len);
        s->string[i][len] = '\0';
        r.p += len;
    }
    ok = ok && take(&r, s->model_state, model_state_size);
    uint64_t owned_len = 0;
    if (ok && OWNED) ok = take(&r, &owned_len, sizeof owned_len) && owned_len == (uint64_t)(r.end - r.p);
    else ok = ok && r.p == r.end;
    if (!ok) {
        fmu_state_free(s);
        model_fail(inst, "the serialized state is truncated or malformed (%zu bytes)", size);
        return NULL;
    }
    if (!isfinite(s->start_time) || !isfinite(s->time)) {
        fmu_state_free(s);
        model_fail(inst, "the serialized state's time is not finite");
        return NULL;
    }
    char problems[MESSAGE_SIZE];
    Values values = {s->real, s->integer, s->string};
    if (s->initialized && parameter_problems_in(&values, problems, sizeof problems)) {
        fmu_state_free(s);
        model_fail(inst, "the serialized state's parameters are invalid: %s", problems);
        return NULL;
    }
    const char *why = s->initialized ? model_state_problem(&values, s->model_state, problems, sizeof problems) : NULL;
    if (why) {
        model_fail(inst, "the serialized state's %s model state is invalid: %s", model_info.model_name, why);
        fmu_state_free(s);
        return NULL;
    }
    if (OWNED) {
        /* the components' own states, each checked by its component as it is read */
        s->owner = inst;
        s->owned = OWNED->deserialize(inst, r.p, (size_t)owned_len);
        if (!s->owned) {
            fmu_state_free(s);
            return NULL;
        }
    }
    return s;
}
