/* PlasmaEnvironment, native flavor: the ambient plasma versus time (README.md beside this file).
 * The twin of PlasmaEnvironment.py; the physics is plasma.c (physics/plasma.py, environment_model.py). */
#include "numerics/numerics.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "runtime/model.h"
#include "physics/plasma.h"
#include "io/pyformat.h"
#include "variables.h"

/* everything comes from the parameters (the environment file among them): the setup, rebuilt from them
 * when an FMU state with other parameters is restored, never copied from a state's bytes */
typedef struct {
    Environment env;
    double debye_const;
    LocalTimeDebye debye_model;
    int fixed;
} Setup;

typedef struct {
    /* the outputs are functions of the parameters and of time; Model Exchange keeps the eclipse flag as a
     * discrete state, changed only at its time events (1 sunlit, 0 in eclipse) */
    int lit;
} ModelState;

const size_t model_state_size = sizeof(ModelState);

#define R(name) (inst->real[VR_##name])

static Status publish(Instance *inst, double t) {
    const ModelState *st = inst->state;
    const Setup *s = inst->setup;
    double M = R(M0) + R(mean_motion) * t;
    if (s->fixed) {
        R(lambda_D) = s->debye_const;
    } else {
        double value = local_time_debye(&s->debye_model, M, R(Kp));
        if (!(value > 0.0)) {
            char v[40], m[40], kp[40];
            fmt_g(v, value, 6);
            fmt_g(m, M, 6);
            fmt_g(kp, R(Kp), 6);
            return model_fail(inst, "the local-time Debye model gives lambda_D = %s m at M = %s rad, Kp = %s: valid "
                              "range is (0, inf); reduce the Fourier coefficients", v, m, kp);
        }
        R(lambda_D) = value;
    }
    int lit = inst->model_exchange ? st->lit : is_sunlit(t, R(eclipse_start), R(eclipse_duration), R(eclipse_period));
    R(sunlit) = lit ? 1.0 : 0.0;
    R(j_ph) = lit ? s->env.photo_current_density : 0.0;
    return STATUS_OK;
}

const char *model_state_problem(const Values *v, const void *model_state, char *buf, size_t size) {
    (void)v; (void)buf; (void)size;
    int lit = ((const ModelState *)model_state)->lit;
    return lit == 0 || lit == 1 ? NULL : "the eclipse flag is neither 0 nor 1";
}

Status model_initialize(Instance *inst) {
    memset(inst->state, 0, sizeof(ModelState));
    ((ModelState *)inst->state)->lit = is_sunlit(0.0, R(eclipse_start), R(eclipse_duration), R(eclipse_period));
    Setup *s = model_alloc(inst, 1, sizeof(Setup));
    if (!s) return STATUS_ERROR;
    inst->setup = s;
    char why[4096], quoted[4200];
    if (load_environment(inst->resource_dir, inst->string[VR_environment], R(distance_au), &s->env, why, sizeof why)) {
        py_repr_string(inst->string[VR_environment], quoted, sizeof quoted);
        return model_fail(inst, "environment = %s is invalid: %s", quoted, why);
    }
    py_repr_string(inst->string[VR_environment], quoted, sizeof quoted);
    model_event(inst, "environment = %s read: %d electron and %d ion population%s", quoted, s->env.n_electrons,
                s->env.n_ions, s->env.n_ions == 1 ? "" : "s");
    const char *kinds[2] = {"electron", "ion"};
    int counts[2] = {s->env.n_electrons, s->env.n_ions};
    for (int k = 0; k < 2; k++) {
        if (counts[k] < 1 || counts[k] > 2) {
            py_repr_string(s->env.name, quoted, sizeof quoted);
            return model_fail(inst, "environment %s has %d %s populations: valid range is 1 to 2", quoted, counts[k],
                              kinds[k]);
        }
    }
    s->debye_const = debye_length(&s->env);
    s->debye_model.lambda_mean = R(lambda_mean);
    for (int k = 0; k < 3; k++) {
        s->debye_model.cos_k[k] = inst->real[VR_lambda_cos_1 + k];
        s->debye_model.sin_k[k] = inst->real[VR_lambda_sin_1 + k];
    }
    s->debye_model.kp_sensitivity = R(kp_sensitivity);
    s->fixed = inst->integer[VR_debye_model] == 0;
    for (int k = 0; k < 2; k++) {
        const Population *e = k < s->env.n_electrons ? &s->env.electrons[k] : NULL;
        const Population *i = k < s->env.n_ions ? &s->env.ions[k] : NULL;
        inst->real[VR_n_e_1 + k] = e ? e->density : 0.0;
        inst->real[VR_T_e_1 + k] = e ? e->temperature : s->env.electrons[0].temperature;
        inst->real[VR_n_i_1 + k] = i ? i->density : 0.0;
        inst->real[VR_T_i_1 + k] = i ? i->temperature : s->env.ions[0].temperature;
    }
    R(T_ph) = s->env.photo_temperature;
    return publish(inst, 0.0);
}

Status model_evaluate(Instance *inst) {
    (void)inst;
    return STATUS_OK;
}

Status model_step(Instance *inst, double t, double h) { return publish(inst, t + h); }

void model_release(Instance *inst) {
    free(inst->setup);
    inst->setup = NULL;
}

/* -- Model Exchange ----------------------------------------------------------------------------------------
 * No continuous state: the outputs follow the host's time. Eclipse entry and exit are time events
 * (fmi2EventInfo.nextEventTime): at each the eclipse flag -- and with it sunlit and j_ph -- changes, and
 * between two of them it is constant, so a host's integrator never steps across the photocurrent's jump. */

static Status me_set_time(Instance *inst, double t) { return publish(inst, t); }

/* the flag on the interval that starts at t (t at a boundary, to a relative 1e-12: the one after it) */
static Status me_event_update(Instance *inst, EventUpdate *ev) {
    ModelState *st = inst->state;
    double t = inst->time - inst->start_time, start = R(eclipse_start), duration = R(eclipse_duration);
    double period = R(eclipse_period), next;
    int defined = next_eclipse_boundary(t, start, duration, period, &next);
    if (defined && next - t <= 1e-12 * fmax(1.0, fabs(t))) {
        t = next;
        defined = next_eclipse_boundary(t, start, duration, period, &next);
    }
    st->lit = is_sunlit(defined ? t + 0.5 * (next - t) : t + fmax(1.0, duration), start, duration, period);
    ev->next_time_defined = defined;
    ev->next_time = next;
    return publish(inst, inst->time - inst->start_time);
}

const ContinuousModel model_continuous = {.set_time = me_set_time, .event_update = me_event_update};
