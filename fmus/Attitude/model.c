/* Attitude, native flavor: rigid-body rotation of one craft, quaternion N->B and body rate (README.md
 * beside this file). The twin of Attitude.py, step for step: DOP853 (dop853.c) on rigid_body.c. */
#include "numerics/numerics.h"

#include <string.h>

#include "numerics/dop853.h"
#include "runtime/model.h"
#include "io/pyformat.h"
#include "physics/rigid_body.h"
#include "numerics/rotations.h"
#include "variables.h"

/* allowed drift of |q| within one step before renormalization: more means the tolerance is too loose */
#define QUATERNION_NORM_DRIFT_LIMIT 1e-6

typedef struct {
    double J[3][3], J_inv[3][3];
    double y[7];               /* q_BN, w_BN_B */
    int gravity_gradient;
    double mu;
    Dop853 integrator;
} ModelState;

const size_t model_state_size = sizeof(ModelState);

#define R(name) (inst->real[VR_##name])

typedef struct {
    const ModelState *s;
    double L[3], R_N[3];
} AttitudeArgs;

static void rhs(double t, const double *y, double *dy, void *ctx) {
    (void)t;
    const AttitudeArgs *a = ctx;
    double torque[3] = {a->L[0], a->L[1], a->L[2]};
    if (a->s->gravity_gradient) {
        double C[3][3], R_B[3], G[3][3], gg[3];
        dcm_from_quaternion(y, C);
        matvec3(C, a->R_N, R_B);
        gravity_gradient_tensor(R_B, a->s->mu, G);
        gravity_gradient_torque(G, a->s->J, gg);
        torque[0] = a->L[0] + gg[0];
        torque[1] = a->L[1] + gg[1];
        torque[2] = a->L[2] + gg[2];
    }
    attitude_rhs(y, a->s->J, a->s->J_inv, torque, dy);
}

static void publish(Instance *inst) {
    ModelState *s = inst->state;
    const double *q = s->y, *w = s->y + 4;
    double C[3][3], Jw[3], H[3];
    dcm_from_quaternion(q, C);
    matvec3(s->J, w, Jw);
    matTvec3(C, Jw, H);
    for (int i = 0; i < 4; i++) inst->real[VR_q_1 + i] = q[i];
    for (int i = 0; i < 3; i++) inst->real[VR_omega_1 + i] = w[i];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) inst->real[VR_C_BN_1_1 + 3 * i + j] = C[i][j];
    for (int i = 0; i < 3; i++) inst->real[VR_H_N_1 + i] = H[i];
    R(energy) = 0.5 * (w[0] * Jw[0] + w[1] * Jw[1] + w[2] * Jw[2]);
}

const char *model_state_problem(const Values *v, const void *model_state, char *buf, size_t size) {
    (void)buf; (void)size;
    const ModelState *s = model_state;
    double J_inv[3][3];
    if (memcmp(s->J, &v->real[VR_J_1_1], sizeof s->J) != 0) return "the inertia tensor is not the parameter J";
    inverse_3x3(s->J, J_inv);
    if (memcmp(s->J_inv, J_inv, sizeof J_inv) != 0) return "the inverse inertia tensor is not the inverse of J";
    if (s->gravity_gradient != (v->integer[VR_gravity_gradient] != 0) || s->mu != v->real[VR_mu])
        return "the gravity-gradient settings are not the parameters'";
    if (!all_finite(s->y, 7)) return "the attitude or the body rate is not finite";
    double qq = s->y[0] * s->y[0] + s->y[1] * s->y[1] + s->y[2] * s->y[2] + s->y[3] * s->y[3];
    if (!(fabs(qq - 1.0) < 1e-6)) return "the attitude quaternion is not of unit norm";
    if (s->integrator.max_steps != v->integer[VR_max_internal_steps]) return "the step limit is not max_internal_steps";
    return dop853_problem(&s->integrator, 7);
}

Status model_initialize(Instance *inst) {
    ModelState *s = inst->state;
    memset(s, 0, sizeof *s);
    double J[3][3], moments[3];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) J[i][j] = inst->real[VR_J_1_1 + 3 * i + j];
    const char *why = validate_inertia(J, moments);
    if (why) {
        char rows[3][256], list[900], extra[400] = "";
        for (int i = 0; i < 3; i++) py_repr_vector(J[i], 3, rows[i], sizeof rows[i]);
        text_set(list, sizeof list, "[%s, %s, %s]", rows[0], rows[1], rows[2]);
        if (strstr(why, "positive definite") || strstr(why, "triangle")) {
            char m[256];
            py_repr_vector(moments, 3, m, sizeof m);
            text_set(extra, sizeof extra, strstr(why, "positive") ? " (principal moments %s kg m2)" : " (%s kg m2)", m);
        }
        return model_fail(inst, "J = %s kg.m2 is invalid: the inertia tensor %s%s (valid range: symmetric positive "
                          "definite with triangle inequality)", list, why, extra);
    }
    memcpy(s->J, J, sizeof J);
    inverse_3x3(J, s->J_inv);
    const double *q0 = &inst->real[VR_q0_1];
    double norm = sqrt(q0[0] * q0[0] + q0[1] * q0[1] + q0[2] * q0[2] + q0[3] * q0[3]);
    if (!(norm > 0.0 && isfinite(norm))) {
        char v[256];
        py_repr_vector(q0, 4, v, sizeof v);
        return model_fail(inst, "q0 = %s is invalid: valid range is any non-zero quaternion of finite norm", v);
    }
    if (fabs(norm - 1.0) > 1e-9) {
        char g[FMT_G_SIZE];
        model_warn(inst, "q0 has norm %s; it was normalized", fmt_g(g, norm, 12));
    }
    s->gravity_gradient = inst->integer[VR_gravity_gradient] != 0;
    s->mu = R(mu);
    double rtol = R(tolerance);
    const double *w0 = &inst->real[VR_omega0_1];
    double w_scale = fmax(sqrt(w0[0] * w0[0] + w0[1] * w0[1] + w0[2] * w0[2]), 1e-6);
    double atol[7] = {rtol, rtol, rtol, rtol, rtol * w_scale, rtol * w_scale, rtol * w_scale};
    dop853_init(&s->integrator, 7, rtol, atol);
    s->integrator.max_steps = inst->integer[VR_max_internal_steps];
    for (int i = 0; i < 4; i++) s->y[i] = q0[i] / norm;
    for (int i = 0; i < 3; i++) s->y[4 + i] = w0[i];
    publish(inst);
    return STATUS_OK;
}

Status model_evaluate(Instance *inst) {
    (void)inst;
    return STATUS_OK;
}

/* the right-hand side's inputs: the torque and, for the gravity gradient, the position */
static Status read_inputs(Instance *inst, AttitudeArgs *a) {
    for (int i = 0; i < 3; i++) {
        a->L[i] = inst->real[VR_L_1 + i];
        a->R_N[i] = inst->real[VR_R_N_1 + i];
    }
    if (a->s->gravity_gradient && a->R_N[0] == 0.0 && a->R_N[1] == 0.0 && a->R_N[2] == 0.0)
        return model_fail(inst, "R_N = [0, 0, 0] m is invalid with gravity_gradient: valid range is any non-zero vector");
    return STATUS_OK;
}

Status model_step(Instance *inst, double t, double h) {
    ModelState *s = inst->state;
    AttitudeArgs a = {s, {0}, {0}};
    if (read_inputs(inst, &a) != STATUS_OK) return STATUS_ERROR;
    if (!s->gravity_gradient && a.L[0] == 0.0 && a.L[1] == 0.0 && a.L[2] == 0.0 && s->y[4] == 0.0 && s->y[5] == 0.0 &&
        s->y[6] == 0.0)
        return STATUS_OK;   /* at rest with no torque: q' = 0 and omega' = 0 exactly, the outputs stand */
    double x[7];
    memcpy(x, s->y, sizeof x);
    char reason[256];
    if (dop853_integrate(&s->integrator, rhs, &a, t, x, t + h, reason, sizeof reason) != 0)
        return model_fail(inst, "integrator failed: %s", reason);
    double n = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3]);
    double drift = fabs(n - 1.0);
    if (drift > QUATERNION_NORM_DRIFT_LIMIT) {
        char g1[FMT_G_SIZE], g2[FMT_G_SIZE];
        return model_fail(inst, "quaternion norm drifted by %s in one step (limit %s): reduce tolerance or the step size",
                          fmt_g(g1, drift, 3), fmt_g(g2, QUATERNION_NORM_DRIFT_LIMIT, 6));
    }
    for (int i = 0; i < 4; i++) s->y[i] = x[i] / n;
    for (int i = 4; i < 7; i++) s->y[i] = x[i];
    publish(inst);
    return STATUS_OK;
}

void model_release(Instance *inst) { (void)inst; }

/* -- Model Exchange ----------------------------------------------------------------------------------------
 * The states are q[1..4] and omega[1..3] (the outputs), their derivatives the right-hand side the Co-Simulation
 * interface integrates (rhs above). Under a host's integrator |q| is not renormalized: the exact flow keeps it
 * 1, so it drifts only by the host's integration error; C_BN, H_N and the energy are computed from q as given. */

static void me_get_states(const Instance *inst, double *x) { memcpy(x, ((const ModelState *)inst->state)->y, 7 * sizeof(double)); }

static void me_set_states(Instance *inst, const double *x) {
    memcpy(((ModelState *)inst->state)->y, x, 7 * sizeof(double));
    publish(inst);
}

static Status me_derivatives(Instance *inst, double *dx) {
    ModelState *s = inst->state;
    AttitudeArgs a = {s, {0}, {0}};
    if (read_inputs(inst, &a) != STATUS_OK) return STATUS_ERROR;
    rhs(0.0, s->y, dx, &a);
    return STATUS_OK;
}

/* the unit quaternion's components are of order 1; the rates of the scale of the initial rate (the CS
 * integrator's absolute tolerances use the same scales) */
static void me_nominals(const Instance *inst, double *nominal) {
    const double *w0 = &inst->real[VR_omega0_1];
    double w_scale = fmax(sqrt(w0[0] * w0[0] + w0[1] * w0[1] + w0[2] * w0[2]), 1e-6);
    for (int i = 0; i < 4; i++) nominal[i] = 1.0;
    for (int i = 4; i < 7; i++) nominal[i] = w_scale;
}

static const int DERIVATIVE_VRS[7] = {VR_der_q_1, VR_der_q_2, VR_der_q_3, VR_der_q_4, VR_der_omega_1, VR_der_omega_2,
                                      VR_der_omega_3};

const ContinuousModel model_continuous = {.n_states = 7, .get_states = me_get_states, .set_states = me_set_states,
                                          .derivatives = me_derivatives, .nominals = me_nominals,
                                          .derivative_vrs = DERIVATIVE_VRS};
