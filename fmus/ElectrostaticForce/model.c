/* ElectrostaticForce, native flavor: forces, torques and charges of 2 to 8 charged bodies (README.md beside
 * this file). The twin of ElectrostaticForce.py: point charges (interaction.c), the Multi-Sphere Method
 * (msm.c) or Appropriate Fidelity Measures (afm.c), the body models read by body_models.c. */
#include "numerics/numerics.h"

#include <stdlib.h>
#include <string.h>

#include "physics/afm.h"
#include "physics/body_models.h"
#include "physics/electrostatics.h"
#include "physics/interaction.h"
#include "runtime/model.h"
#include "physics/msm.h"
#include "io/pyformat.h"
#include "numerics/rotations.h"
#include "variables.h"

#define MAX_BODIES 8
enum { MODEL_POINT = 1, MODEL_MSM = 2, MODEL_AFM = 3 };

/* what the parameters build: the body models and what each model precomputes from them */
typedef struct {
    int n, kind, law, mutual, shielding, solver, order, attitude_frame, two_points;
    double two_limit;
    BodyModel bodies[MAX_BODIES];
    Susceptibilities sus[MAX_BODIES];
    double C_S[MAX_BODIES];
    Msm msm;
} Setup;

typedef struct {
    int unused;                /* no state: the outputs are functions of the inputs */
} ModelState;

const size_t model_state_size = sizeof(ModelState);

/* the value reference of body b's (1-based) variable, from body 1's and the stride of the table */
#define BODY_VR(first, b) ((first) + ((b) - 1) * (VR_body_2_geometry - VR_body_1_geometry))

void model_release(Instance *inst) {
    Setup *s = inst->setup;
    if (!s) return;
    for (int b = 0; b < MAX_BODIES; b++) body_model_free(&s->bodies[b]);
    msm_free(&s->msm);
    free(s);
    inst->setup = NULL;
}

const char *model_state_problem(const Values *v, const void *model_state, char *buf, size_t size) {
    (void)v; (void)buf; (void)size;
    return ((const ModelState *)model_state)->unused == 0 ? NULL : "a state-less model's state is not empty";
}

Status model_initialize(Instance *inst) {
    model_release(inst);
    Setup *s = model_alloc(inst, 1, sizeof(Setup));
    if (!s) return STATUS_ERROR;
    inst->setup = s;
    s->n = inst->integer[VR_n_bodies];
    s->kind = inst->integer[VR_model];
    s->law = inst->integer[VR_point_law] == 1 ? LAW_GRADIENT : LAW_KING;
    s->mutual = inst->integer[VR_mutual_capacitance] != 0;
    s->solver = inst->integer[VR_msm_solver];
    s->order = inst->integer[VR_afm_order];
    s->attitude_frame = inst->integer[VR_attitude_frame];
    s->shielding = inst->integer[VR_debye_shielding] != 0 && s->kind != MODEL_AFM;
    char why[4096], quoted[4200];
    for (int b = 1; b <= s->n; b++) {
        const char *name = inst->string[BODY_VR(VR_body_1_geometry, b)];
        if (load_body_model(inst->resource_dir, name, &s->bodies[b - 1], why, sizeof why) != 0) {
            py_repr_string(name, quoted, sizeof quoted);
            return model_fail(inst, "body[%d].geometry = %s is invalid: %s", b, quoted, why);
        }
        py_repr_string(name, quoted, sizeof quoted);
        model_event(inst, "body[%d].geometry = %s read: %d sphere%s", b, quoted, s->bodies[b - 1].n,
                    s->bodies[b - 1].n == 1 ? "" : "s");
    }
    if (s->kind == MODEL_MSM) {
        if (msm_setup(&s->msm, s->bodies, s->n, s->solver != MSM_FIRST_ORDER, why, sizeof why) != 0)
            return model_fail(inst, "%s", why);
    } else {
        for (int b = 0; b < s->n; b++) {
            if (afm_susceptibilities(&s->bodies[b], &s->sus[b], why, sizeof why) != 0)
                return model_fail(inst, "body[%d]: %s", b + 1, why);
            s->C_S[b] = s->sus[b].C_S;
        }
    }
    s->two_points = s->kind == MODEL_POINT && s->n == 2 && !s->mutual;
    if (s->two_points) {
        s->two_limit = s->bodies[0].bounding_radius + s->bodies[1].bounding_radius;
        for (int b = 1; b <= 2; b++)
            for (int i = 0; i < 3; i++) {
                inst->real[BODY_VR(VR_body_1_L_1, b) + i] = 0.0;
                inst->real[BODY_VR(VR_body_1_dipole_1, b) + i] = 0.0;
            }
    }
    return STATUS_OK;
}

static Status zero_quaternion(Instance *inst, int b, const double *q) {
    char v[256];
    py_repr_vector(q, 4, v, sizeof v);
    return model_fail(inst, "body[%d].q = %s is invalid: valid range is any non-zero quaternion", b, v);
}

Status model_evaluate(Instance *inst) {
    Setup *s = inst->setup;
    double lam = inst->real[VR_lambda_D];
    char why[1024];
    if (!(lam > 0.0)) {
        char v[64];
        py_repr_double(lam, v, sizeof v);
        return model_fail(inst, "lambda_D = %s m is invalid: valid range is (0, inf)", v);
    }
    double debye = s->shielding ? lam : INFINITY;
    int n = s->n;
    double r[3 * MAX_BODIES], V[MAX_BODIES], C[MAX_BODIES][3][3], F[MAX_BODIES][3], L[MAX_BODIES][3];
    double Q[MAX_BODIES], dip[MAX_BODIES][3];
    for (int b = 1; b <= n; b++) {
        const double *q = &inst->real[BODY_VR(VR_body_1_q_1, b)];
        if (!(sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]) > 0.0)) return zero_quaternion(inst, b, q);
        for (int i = 0; i < 3; i++) r[3 * (b - 1) + i] = inst->real[BODY_VR(VR_body_1_r_1, b) + i];
        V[b - 1] = inst->real[BODY_VR(VR_body_1_V, b)];
    }
    if (s->two_points) {                    /* the two-craft hot path (PointChargeModel.two_on_floats) */
        double x = r[3] - r[0], y = r[4] - r[1], z = r[5] - r[2];
        double d = sqrt(x * x + y * y + z * z);
        if (!(d > s->two_limit)) {
            separation_message(1, 2, d, s->two_limit, EXPANSION_LIMIT, why, sizeof why);
            return model_fail(inst, "%s", why);
        }
        double q1 = s->C_S[0] * V[0], q2 = s->C_S[1] * V[1];
        double w = pair_force_weight(q1, q2, d, debye, s->law);
        double F2[3] = {w * x, w * y, w * z};
        for (int i = 0; i < 3; i++) {
            inst->real[VR_body_1_F_1 + i] = -F2[i];
            inst->real[BODY_VR(VR_body_1_F_1, 2) + i] = F2[i];
        }
        inst->real[VR_body_1_Q] = q1;
        inst->real[BODY_VR(VR_body_1_Q, 2)] = q2;
        return STATUS_OK;
    }
    if (s->kind != MODEL_POINT) {           /* [BW] of every body: W = N, or W the Hill frame at theta */
        double frame[3][3];
        hill_dcm_NH(inst->real[VR_theta], frame);
        for (int b = 1; b <= n; b++) {
            double BN[3][3];
            dcm_from_quaternion(&inst->real[BODY_VR(VR_body_1_q_1, b)], BN);
            if (s->attitude_frame == 2) matmul3(BN, frame, C[b - 1]);   /* [BW] = [BN][NW] */
            else memcpy(C[b - 1], BN, sizeof BN);
        }
    }
    int rc;
    if (s->kind == MODEL_MSM) {
        if (msm_check_overlap(s->bodies, n, r, (const double (*)[3][3])C, why, sizeof why) != 0)
            return model_fail(inst, "%s", why);
        rc = msm_evaluate(&s->msm, r, (const double (*)[3][3])C, V, debye, s->law, s->solver, F, L, Q, dip, why,
                          sizeof why);
    } else {
        if (check_separation(s->bodies, n, r, why, sizeof why) != 0) return model_fail(inst, "%s", why);
        if (s->kind == MODEL_POINT) {
            rc = point_charges_evaluate(s->C_S, n, s->mutual, r, V, debye, s->law, F, Q, why, sizeof why);
            for (int b = 0; b < n; b++)
                for (int i = 0; i < 3; i++) L[b][i] = dip[b][i] = 0.0;
        } else {
            afm_evaluate(s->sus, n, r, (const double (*)[3][3])C, V, s->order, F, L, Q, dip);
            rc = 0;
        }
    }
    if (rc != 0) return model_fail(inst, "%s", why);
    for (int b = 1; b <= n; b++) {
        for (int i = 0; i < 3; i++) {
            inst->real[BODY_VR(VR_body_1_F_1, b) + i] = F[b - 1][i];
            inst->real[BODY_VR(VR_body_1_L_1, b) + i] = L[b - 1][i];
            inst->real[BODY_VR(VR_body_1_dipole_1, b) + i] = dip[b - 1][i];
        }
        inst->real[BODY_VR(VR_body_1_Q, b)] = Q[b - 1];
    }
    return STATUS_OK;
}

Status model_step(Instance *inst, double t, double h) {
    (void)t;
    (void)h;
    return model_evaluate(inst);
}

/* Model Exchange: algebraic (no continuous states, outputs from the inputs alone) */
const ContinuousModel model_continuous = {.n_states = 0};
