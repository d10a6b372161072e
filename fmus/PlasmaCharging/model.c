/* PlasmaCharging, native flavor: the potential of one craft in a plasma with a charge-control beam
 * (README.md beside this file). The twin of PlasmaCharging.py; the physics is charging.c and plasma.c. */
#include "numerics/numerics.h"

#include <string.h>

#include "physics/charging.h"
#include "runtime/model.h"
#include "io/pyformat.h"
#include "variables.h"

typedef struct {
    double V;                  /* the state: the craft potential */
    int stuck;                 /* Model Exchange: V held at 0, where the currents of both sides push toward 0 */
} ModelState;

const size_t model_state_size = sizeof(ModelState);

#define R(name) (inst->real[VR_##name])
#define CAPACITANCE_MIN 1e-15
#define CAPACITANCE_MAX 1.0

static void collector(Instance *inst, Collector *c) {
    c->model = inst->integer[VR_collection_model];
    c->radius = R(radius);
    for (int k = 0; k < 3; k++) c->cuboid[k] = inst->real[VR_cuboid_1 + k];
    c->wire_radius = R(wire_radius);
    c->wire_length = R(wire_length);
    c->flow_factor = R(flow_factor);
}

static void emitter(Instance *inst, Emitter *e) {
    e->I_max = R(I_max);
    e->P_max = R(P_max);
    e->ion_mass = R(ion_mass);
    e->response_time = R(response_time);
}

/* the ambient plasma from the inputs, with the Python twin's checks */
static Status environment(Instance *inst, Environment *env) {
    memset(env, 0, sizeof *env);
    text_set(env->name, sizeof env->name, "input");
    env->n_electrons = env->n_ions = 2;
    for (int k = 0; k < 2; k++) {
        env->electrons[k] = (Population){inst->real[VR_n_e_1 + k], inst->real[VR_T_e_1 + k], ELECTRON_MASS, -1};
        env->ions[k] = (Population){inst->real[VR_n_i_1 + k], inst->real[VR_T_i_1 + k], PROTON_MASS, +1};
    }
    char why[256], a[40], b[40];
    for (int k = 0; k < 4; k++) {
        const Population *p = k < 2 ? &env->electrons[k] : &env->ions[k - 2];
        if (population_problem(p, why, sizeof why))
            return model_fail(inst, "environment input invalid: %s (check n_e, T_e, n_i, T_i)", why);
    }
    env->photo_current_density = fmax(R(j_ph), 0.0);
    env->photo_temperature = R(T_ph);
    if (!(R(lambda_D) > 0)) {
        py_repr_double(R(lambda_D), a, sizeof a);
        return model_fail(inst, "lambda_D = %s m is invalid: valid range is (0, inf)", a);
    }
    if (R(j_ph) < 0 || !(R(T_ph) > 0)) {
        py_repr_double(R(j_ph), a, sizeof a);
        py_repr_double(R(T_ph), b, sizeof b);
        return model_fail(inst, "j_ph = %s A/m2, T_ph = %s eV are invalid: valid ranges are [0, inf), (0, inf)", a, b);
    }
    return STATUS_OK;
}

static double capacitance(Instance *inst) {
    if (R(capacitance) > 0) return R(capacitance);
    if (inst->integer[VR_sheath_capacitance]) return sphere_capacitance_sheath(R(radius), R(lambda_D));
    return sphere_capacitance(R(radius));
}

/* a charge command is the potential command Q_cmd / C (mode 3) */
static int physics_mode(Instance *inst) { return inst->integer[VR_mode] == 3 ? CHARGING_POTENTIAL : inst->integer[VR_mode]; }

static double command(Instance *inst, double C) {
    int mode = inst->integer[VR_mode];
    if (mode == 3) return R(Q_cmd) / C;
    return mode == 2 ? R(V_cmd) : R(I_cmd);
}

static void publish(Instance *inst, const ChargingStep *r) {
    Emitter em;
    emitter(inst, &em);
    double C = capacitance(inst);
    R(V) = r->V;
    R(Q) = C * r->V;
    R(C) = C;
    R(I_plasma) = r->I_plasma;
    R(I_beam) = r->I_beam;
    R(P_beam) = fabs(r->V * r->I_beam);
    R(mdot) = beam_mass_flow(r->I_beam, &em);
    inst->integer[VR_saturated] = r->saturated != 0;
}

/* everything the charging equation takes besides the potential, from the parameters and inputs */
typedef struct {
    Environment env;
    Collector col;
    Emitter em;
    double C, cmd;
    int mode, sunlit;
} Loop;

static Status loop_of(Instance *inst, Loop *l) {
    Status st = environment(inst, &l->env);
    if (st != STATUS_OK) return st;
    collector(inst, &l->col);
    emitter(inst, &l->em);
    l->C = capacitance(inst);
    l->mode = physics_mode(inst);
    l->sunlit = R(sunlit) >= 0.5;
    l->cmd = command(inst, l->C);
    return STATUS_OK;
}

/* the step's result: at h = 0 the currents at the present potential */
static Status step_result(Instance *inst, double h, ChargingStep *r) {
    ModelState *s = inst->state;
    Loop l;
    Status st = loop_of(inst, &l);
    if (st != STATUS_OK) return st;
    if (h == 0.0) {
        r->V = s->V;
        charging_rhs(s->V, &l.env, &l.col, l.C, &l.em, l.mode, l.cmd, l.sunlit, R(lambda_D), &r->I_beam, &r->saturated);
        r->I_plasma = plasma_current(s->V, &l.env, &l.col, l.sunlit, R(lambda_D));
        return STATUS_OK;
    }
    char why[512];
    if (propagate_potential(s->V, h, inst->integer[VR_max_internal_steps], &l.env, &l.col, l.C, &l.em, l.mode, l.cmd,
                            l.sunlit, R(lambda_D), r, why, sizeof why))
        return model_fail(inst, "%s", why);
    return STATUS_OK;
}

const char *model_state_problem(const Values *v, const void *model_state, char *buf, size_t size) {
    (void)v; (void)buf; (void)size;
    const ModelState *s = model_state;
    if (!isfinite(s->V)) return "the potential is not finite";
    if (!(s->stuck == 0 || s->stuck == 1)) return "the hold at 0 V is neither on nor off";
    return NULL;
}

Status model_initialize(Instance *inst) {
    ModelState *s = inst->state;
    double C = R(capacitance);
    if (C != 0.0 && !(CAPACITANCE_MIN <= C && C <= CAPACITANCE_MAX)) {
        char v[40];
        py_repr_double(C, v, sizeof v);
        return model_fail(inst, "capacitance = %s F is invalid: valid range is 0 (from the radius) or [1e-15, 1] F", v);
    }
    s->V = R(V0);
    ChargingStep r;
    if (step_result(inst, 0.0, &r) != STATUS_OK) {
        /* masters differ in what inputs hold at initialization (libcosim passes the environment's
         * not-yet-initialized zeros): report it, start from V0 with no current, check again at doStep */
        model_warn(inst, "environment inputs not valid at initialization (%s); currents are zero until they are",
                   inst->message);
        r = (ChargingStep){R(V0), 0.0, 0.0, 0};
    }
    publish(inst, &r);
    return STATUS_OK;
}

Status model_evaluate(Instance *inst) {
    if (!inst->model_exchange) return STATUS_OK;
    /* Model Exchange: the currents at the host's potential and inputs */
    ChargingStep r;
    Status st = step_result(inst, 0.0, &r);
    if (st == STATUS_OK) publish(inst, &r);
    return st;
}

Status model_step(Instance *inst, double t, double h) {
    (void)t;
    ModelState *s = inst->state;
    ChargingStep r;
    Status st = step_result(inst, h, &r);
    if (st != STATUS_OK) return st;
    s->V = r.V;
    publish(inst, &r);
    return STATUS_OK;
}

void model_release(Instance *inst) { (void)inst; }

/* -- Model Exchange ----------------------------------------------------------------------------------------
 * The state is V; its derivative the charging equation the CS step integrates ((I_plasma + I_beam) / C).
 * It is stiff (the time constant C / |dI/dV| is microseconds to milliseconds against orbits of hours): a host
 * needs an implicit integrator (CVODE's BDF, Radau). Its right-hand side switches at three places, each an
 * event indicator: the potential's sign (the collected currents change law at V = 0: sheath-limited attraction
 * against Boltzmann repulsion, photoemission on or off), the beam's current limit (the wanted beam against
 * min(I_max, P_max / |V|)), and the power limit's corner (I_max |V| = P_max). Where the currents of both
 * sides of V = 0 push toward 0 (a sliding equilibrium: the Co-Simulation step's across_zero holds V there too)
 * the event at V = 0 holds V at 0 with a zero derivative -- a host would otherwise chatter across the jump --
 * until one side's current turns (the first indicator, while held: the smaller of the two pushes). */

static void me_get_states(const Instance *inst, double *x) { x[0] = ((const ModelState *)inst->state)->V; }

/* while the potential is held at 0 a host may still set others (CVODE perturbs the states for its Jacobian):
 * the derivative stays 0 until the event that releases it */
static void me_set_states(Instance *inst, const double *x) { ((ModelState *)inst->state)->V = x[0]; }

static double rate_at(Instance *inst, const Loop *l, double V) {
    return charging_rhs(V, &l->env, &l->col, l->C, &l->em, l->mode, l->cmd, l->sunlit, R(lambda_D), NULL, NULL);
}

static Status me_derivatives(Instance *inst, double *dx) {
    const ModelState *s = inst->state;
    Loop l;
    Status st = loop_of(inst, &l);
    if (st != STATUS_OK) return st;
    dx[0] = s->stuck ? 0.0 : rate_at(inst, &l, s->V);
    return STATUS_OK;
}

/* how much both sides of V = 0 push toward it: positive while the potential slides at 0 */
static double push_toward_zero(Instance *inst, const Loop *l) {
    return fmin(rate_at(inst, l, -CHARGING_EDGE), -rate_at(inst, l, CHARGING_EDGE));
}

/* a potential at the V = 0 event, to the host's root finding (its time to 1e-12 relative gives micro-volts at
 * these rates; the potentials that matter are volts to kilovolts) */
#define AT_ZERO_V 1e-3

static Status me_event_update(Instance *inst, EventUpdate *ev) {
    ModelState *s = inst->state;
    Loop l;
    Status st = loop_of(inst, &l);
    if (st != STATUS_OK) return st;
    int sliding = push_toward_zero(inst, &l) > 0;
    if (!s->stuck && sliding && fabs(s->V) <= AT_ZERO_V) {
        s->stuck = 1;
        s->V = 0.0;
        ev->values_changed = 1;
    } else if (s->stuck && !sliding) {
        s->stuck = 0;
    }
    return STATUS_OK;
}

static void me_nominals(const Instance *inst, double *nominal) { nominal[0] = fmax(fabs(inst->real[VR_V0]), 1.0); }

static Status me_event_indicators(Instance *inst, double *z) {
    const ModelState *s = inst->state;
    Loop l;
    Status st = loop_of(inst, &l);
    if (st != STATUS_OK) return st;
    double limit = beam_limit(s->V, &l.em), wanted = 0.0;
    if (l.mode == CHARGING_CURRENT) {
        wanted = l.cmd;
    } else if (l.mode == CHARGING_POTENTIAL) {
        double Ip = plasma_current(s->V, &l.env, &l.col, l.sunlit, R(lambda_D));
        wanted = -Ip + l.C * (l.cmd - s->V) / l.em.response_time;
    }
    z[0] = s->stuck ? push_toward_zero(inst, &l) : s->V;
    z[1] = l.mode == CHARGING_FLOATING ? 1.0 : limit - fabs(wanted);
    z[2] = isfinite(l.em.P_max) ? l.em.I_max * fabs(s->V) - l.em.P_max : -1.0;
    return STATUS_OK;
}

static const int DERIVATIVE_VRS[1] = {VR_der_V};

const ContinuousModel model_continuous = {.n_states = 1, .n_event_indicators = 3, .get_states = me_get_states,
                                          .set_states = me_set_states, .derivatives = me_derivatives,
                                          .nominals = me_nominals, .derivative_vrs = DERIVATIVE_VRS,
                                          .event_indicators = me_event_indicators, .event_update = me_event_update};
