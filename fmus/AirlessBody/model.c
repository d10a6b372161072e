/* AirlessBody, native flavor: gravity, sunlight and the plasma-sheath field around a small airless main body
 * (README.md beside this file). The twin of AirlessBody.py: airless_body.c, the rotating spherical-harmonics
 * field of body_gravity.c and the grid of field_grid.c. */
#include "numerics/numerics.h"

#include <stdlib.h>
#include <string.h>

#include "physics/airless_body.h"
#include "runtime/body_gravity_parameters.h"
#include "runtime/model.h"
#include "io/pyformat.h"
#include "variables.h"

typedef struct {
    RotatingBodyGravity *harmonics;
    FieldGrid *grid;
} Setup;

typedef struct {
    HeliocentricOrbit orbit;
    double time, inner_radius;
    int lit;                   /* Model Exchange: the sunlit flag, a discrete state changed at the shadow's events */
} ModelState;

const size_t model_state_size = sizeof(ModelState);

#define R(name) (inst->real[VR_##name])

void model_release(Instance *inst) {
    Setup *s = inst->setup;
    if (!s) return;
    rotating_body_gravity_free(s->harmonics);
    if (s->grid) field_grid_free(s->grid);
    free(s->grid);
    free(s);
    inst->setup = NULL;
}

const char *model_state_problem(const Values *v, const void *model_state, char *buf, size_t size) {
    (void)buf; (void)size;
    const ModelState *st = model_state;
    HeliocentricOrbit orbit = {v->real[VR_orbit_sma], v->real[VR_orbit_eccentricity], v->real[VR_orbit_M0], MU_SUN};
    if (memcmp(&st->orbit, &orbit, sizeof orbit) != 0) return "the heliocentric orbit is not the parameters' orbit";
    if (!isfinite(st->time)) return "the time is not finite";
    if (!(isfinite(st->inner_radius) && st->inner_radius >= v->real[VR_radius])) return "the inner radius is below the body's";
    if (!(st->lit == 0 || st->lit == 1)) return "the sunlit flag is neither 0 nor 1";
    return NULL;
}

Status model_initialize(Instance *inst) {
    ModelState *st = inst->state;
    memset(st, 0, sizeof *st);
    Setup *s = model_alloc(inst, 1, sizeof(Setup));
    if (!s) return STATUS_ERROR;
    inst->setup = s;
    st->orbit = (HeliocentricOrbit){R(orbit_sma), R(orbit_eccentricity), R(orbit_M0), MU_SUN};
    st->inner_radius = R(radius);
    if (inst->integer[VR_gravity_model] == 2) {
        double inner = R(radius);
        Status r = body_gravity_setup(inst, "", R(mu), 0, &s->harmonics, &inner);
        if (r != STATUS_OK) return r;
        st->inner_radius = inner;
    }
    if (inst->integer[VR_field_model] == 1) {
        char why[4096], quoted[4200];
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
    st->time = 0.0;
    st->lit = sunlit_ric(&inst->real[VR_r_1], R(radius));
    inst->real[VR_sun_dir_1] = -1.0;   /* the Sun is along -X of RIC by the frame's definition */
    inst->real[VR_sun_dir_1 + 1] = 0.0;
    inst->real[VR_sun_dir_1 + 2] = 0.0;
    return STATUS_OK;
}

Status model_evaluate(Instance *inst) {
    Setup *s = inst->setup;
    ModelState *st = inst->state;
    const double *r = &inst->real[VR_r_1];
    double dist = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    char v[300], g1[40], g2[40];
    if (!(dist > R(radius))) {
        py_repr_vector(r, 3, v, sizeof v);
        fmt_g(g1, R(radius), 6);
        return model_fail(inst, "r = %s m is inside the body (|r| = %s m, radius = %s m): valid range is |r| > radius",
                          v, fmt_g(g2, dist, 6), g1);
    }
    double nu, d, nu_dot, nu_ddot, g[3], G[3][3], phi = 0.0, E[3] = {0.0, 0.0, 0.0}, Ge[3][3] = {{0.0}};
    heliocentric_state(&st->orbit, st->time, &nu, &d, &nu_dot, &nu_ddot);
    if (!s->harmonics) {
        point_mass_gravity(r, R(mu), g, G);
    } else {
        if (!(dist > st->inner_radius)) {
            py_repr_vector(r, 3, v, sizeof v);
            fmt_g(g1, s->harmonics->field.R, 6);
            fmt_g(g2, st->inner_radius, 6);
            return model_fail(inst, "r = %s m is inside the reference sphere of the spherical-harmonics field (radius %s "
                              "m), where the expansion diverges: valid range is |r| > %s m", v, g1, g2);
        }
        rotating_body_gravity(s->harmonics, st->time, nu, r, g, G);
    }
    if (s->grid) sheath_field(s->grid, r, &phi, E, Ge);
    else if (inst->integer[VR_field_model] == 2) yukawa_sheath(r, R(sheath_potential), R(radius), R(sheath_length), &phi, E, Ge);
    for (int i = 0; i < 3; i++) {
        inst->real[VR_g_1 + i] = g[i];
        inst->real[VR_E_1 + i] = E[i];
        for (int j = 0; j < 3; j++) {
            inst->real[VR_G_g_1_1 + 3 * i + j] = G[i][j];
            inst->real[VR_G_e_1_1 + 3 * i + j] = Ge[i][j];
        }
    }
    R(phi) = phi;
    R(sunlit) = (inst->model_exchange ? st->lit : sunlit_ric(r, R(radius))) ? 1.0 : 0.0;
    R(solar_flux) = solar_flux_at(d);
    R(sun_distance) = d;
    R(frame_rate) = nu_dot;
    R(frame_acceleration) = nu_ddot;
    return STATUS_OK;
}

Status model_step(Instance *inst, double t, double h) {
    ModelState *st = inst->state;
    st->time = t + h;
    return model_evaluate(inst);
}

/* -- Model Exchange ----------------------------------------------------------------------------------------
 * No continuous state: the outputs follow the host's time and the input r. The shadow's boundary is an event
 * indicator (shadow_indicator: continuous in r, its sign sunlit's); the sunlit output is a discrete state
 * changed at its events, so that a host's integrator never steps across the photocurrent's jump. */

static Status me_set_time(Instance *inst, double t) {
    ((ModelState *)inst->state)->time = t;
    return STATUS_OK;           /* the outputs: model_evaluate, at the next get */
}

static Status me_event_indicators(Instance *inst, double *z) {
    z[0] = shadow_indicator(&inst->real[VR_r_1], R(radius));
    return STATUS_OK;
}

static Status me_event_update(Instance *inst, EventUpdate *ev) {
    (void)ev;
    ModelState *st = inst->state;
    st->lit = shadow_indicator(&inst->real[VR_r_1], R(radius)) > 0.0;
    return model_evaluate(inst);
}

const ContinuousModel model_continuous = {.n_event_indicators = 1, .set_time = me_set_time,
                                          .event_indicators = me_event_indicators, .event_update = me_event_update};
