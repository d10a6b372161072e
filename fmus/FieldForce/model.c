/* FieldForce, native flavor: force and torque on one extended charged body in an external field (README.md
 * beside this file). The twin of FieldForce.py: field_force.c, the body's MSM charges (body_models.c,
 * linalg.c) or the E-Glider electrodes, the field model of field_grid.c for method 2. */
#include "numerics/numerics.h"

#include <stdlib.h>
#include <string.h>

#include "physics/airless_body.h"
#include "physics/body_models.h"
#include "physics/field_force.h"
#include "numerics/linalg.h"
#include "runtime/model.h"
#include "io/pyformat.h"
#include "numerics/rotations.h"
#include "variables.h"

typedef struct {
    int eglider;
    BodyModel body;
    double *unit_charges, *charges;   /* the body's sphere charges at 1 V, and at the present potential */
    ChargeMoments unit;
    FieldGrid *grid;
} Setup;

typedef struct {
    int unused;                        /* no state: the outputs are functions of the inputs */
} ModelState;

const size_t model_state_size = sizeof(ModelState);

#define R(name) (inst->real[VR_##name])

void model_release(Instance *inst) {
    Setup *s = inst->setup;
    if (!s) return;
    body_model_free(&s->body);
    free(s->unit_charges);
    free(s->charges);
    if (s->grid) field_grid_free(s->grid);
    free(s->grid);
    free(s);
    inst->setup = NULL;
}

const char *model_state_problem(const Values *v, const void *model_state, char *buf, size_t size) {
    (void)v; (void)buf; (void)size;
    return ((const ModelState *)model_state)->unused == 0 ? NULL : "a state-less model's state is not empty";
}

Status model_initialize(Instance *inst) {
    Setup *s = model_alloc(inst, 1, sizeof(Setup));
    if (!s) return STATUS_ERROR;
    inst->setup = s;
    s->eglider = inst->integer[VR_charge_model] == 2;
    char why[4096], quoted[4200];
    if (!s->eglider) {
        if (load_body_model(inst->resource_dir, inst->string[VR_geometry], &s->body, why, sizeof why) != 0) {
            py_repr_string(inst->string[VR_geometry], quoted, sizeof quoted);
            return model_fail(inst, "geometry = %s is invalid: %s", quoted, why);
        }
        py_repr_string(inst->string[VR_geometry], quoted, sizeof quoted);
        model_event(inst, "geometry = %s read: %d sphere%s", quoted, s->body.n, s->body.n == 1 ? "" : "s");
        /* sphere charges at 1 V: the body alone in vacuum (its size << the Debye length, README) */
        int n = s->body.n;
        double *S = model_alloc(inst, (size_t)n * n, sizeof(double));
        s->unit_charges = model_alloc(inst, (size_t)n, sizeof(double));
        s->charges = model_alloc(inst, (size_t)n, sizeof(double));
        if (!S || !s->unit_charges || !s->charges) {
            free(S);
            return STATUS_ERROR;
        }
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++) {
                const double *pi = &s->body.positions[3 * i], *pj = &s->body.positions[3 * j];
                double x = pi[0] - pj[0], y = pi[1] - pj[1], z = pi[2] - pj[2];
                S[(size_t)i * n + j] = i == j ? K_COULOMB / s->body.radii[i] : K_COULOMB / sqrt(x * x + y * y + z * z);
            }
        for (int i = 0; i < n; i++) s->charges[i] = 1.0;
        int factored = cholesky_factor(S, n) == 0;
        if (factored) cholesky_solve(S, n, s->charges, s->unit_charges);
        free(S);
        if (!factored)
            return model_fail(inst, "geometry: the body model's elastance is not positive definite (spheres inside "
                              "each other?)");
        charge_moments(s->body.positions, s->unit_charges, n, &s->unit);
    }
    if (inst->integer[VR_method] == 2) {
        s->grid = model_alloc(inst, 1, sizeof(FieldGrid));
        if (!s->grid) return STATUS_ERROR;
        if (field_grid_load(inst->resource_dir, inst->string[VR_field_file], R(field_decay_length), s->grid, why,
                            sizeof why) != 0) {
            free(s->grid);
            s->grid = NULL;
            py_repr_string(inst->string[VR_field_file], quoted, sizeof quoted);
            return model_fail(inst, "field_file = %s is invalid: %s", quoted, why);
        }
        py_repr_string(inst->string[VR_field_file], quoted, sizeof quoted);
        model_event(inst, "field_file = %s read: a %d x %d grid", quoted, s->grid->nx, s->grid->nr);
    }
    return STATUS_OK;
}

static void grid_field(const double p[3], double E[3], void *ctx) { sheath_E((const FieldGrid *)ctx, p, E); }

Status model_evaluate(Instance *inst) {
    Setup *s = inst->setup;
    const double *q = &inst->real[VR_q_1];
    if (!(sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]) > 0.0)) {
        char v[256];
        py_repr_vector(q, 4, v, sizeof v);
        return model_fail(inst, "q = %s is invalid: valid range is any non-zero quaternion", v);
    }
    double C[3][3];
    dcm_from_quaternion(q, C);
    if (inst->integer[VR_attitude_frame] == 2) {
        double H[3][3], BN[3][3];
        memcpy(BN, C, sizeof C);
        hill_dcm_NH(R(theta), H);
        matmul3(BN, H, C);                               /* [BW] = [BN][NW] */
    }
    ChargeMoments m;
    double e_pos[12], e_q[4];
    const double *positions;
    const double *charges;
    int n;
    if (s->eglider) {
        eglider_electrodes(R(Q_net), inst->real[VR_q_diff_1], inst->real[VR_q_diff_1 + 1], R(arm), e_pos, e_q);
        charge_moments(e_pos, e_q, 4, &m);
        positions = e_pos;
        charges = e_q;
        n = 4;
    } else {
        double V = R(V);
        n = s->body.n;
        for (int i = 0; i < n; i++) s->charges[i] = s->unit_charges[i] * V;
        m.Q = s->unit.Q * V;
        for (int a = 0; a < 3; a++) {
            m.q[a] = s->unit.q[a] * V;
            for (int b = 0; b < 3; b++) m.QT[a][b] = s->unit.QT[a][b] * V;
        }
        positions = s->body.positions;
        charges = s->charges;
    }
    double F[3], L[3];
    if (!s->grid) {
        double G[3][3];
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) G[i][j] = inst->real[VR_G_e_1_1 + 3 * i + j];
        moments_force_torque(&m, &inst->real[VR_E_1], (const double (*)[3])G, (const double (*)[3])C, F, L);
    } else {
        parts_force_torque(positions, charges, n, &inst->real[VR_r_1], (const double (*)[3])C, grid_field, s->grid, F, L);
    }
    for (int i = 0; i < 3; i++) {
        inst->real[VR_F_1 + i] = F[i];
        inst->real[VR_L_1 + i] = L[i];
        inst->real[VR_S_q_1 + i] = m.q[i];
    }
    R(Q) = m.Q;
    return STATUS_OK;
}

Status model_step(Instance *inst, double t, double h) {
    (void)t;
    (void)h;
    return model_evaluate(inst);
}

/* Model Exchange: algebraic (no continuous states, outputs from the inputs alone) */
const ContinuousModel model_continuous = {.n_states = 0};
