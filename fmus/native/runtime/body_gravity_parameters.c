/* body_gravity_parameters.c: see body_gravity_parameters.h. */
#include "numerics/numerics.h"

#include <stdlib.h>
#include <string.h>

#include "io/pyformat.h"
#include "runtime/body_gravity_parameters.h"

static int reference(const char *prefix, const char *name) {
    char full[128];
    text_set(full, sizeof full, "%s%s", prefix, name);
    return variable_reference(full);
}

Status body_gravity_setup(Instance *inst, const char *prefix, double mu, int optional, RotatingBodyGravity **field,
                          double *inner_radius) {
    int vr_file = reference(prefix, "gravity_file");
    const char *file = inst->string[vr_file];
    *field = NULL;
    if ((!file || !file[0]) && optional) return STATUS_OK;
    char v[64], quoted[4200], why[4096];
    if (strcmp(prefix, "body_") == 0 && !(mu > 0.0)) {     /* OrbitalPropagator: body_mu with a file */
        py_repr_double(mu, v, sizeof v);
        return model_fail(inst, "body_mu = %s m3/s2 is invalid with a body_gravity_file: valid range is (0, inf)", v);
    }
    RotatingBodyGravity *b = model_alloc(inst, 1, sizeof *b);
    if (!b) return STATUS_ERROR;
    int degree = inst->integer[reference(prefix, "gravity_degree")];
    if (sh_load_field(inst->resource_dir, file, mu, degree, &b->field, why, sizeof why) != 0) {
        free(b);
        py_repr_string(file, quoted, sizeof quoted);
        return model_fail(inst, "%sgravity_file = %s is invalid: %s", prefix, quoted, why);
    }
    int vr_axis = reference(prefix, "rotation_axis[1]");
    for (int i = 0; i < 3; i++) b->axis[i] = inst->real[vr_axis + i];
    if (!(sqrt(b->axis[0] * b->axis[0] + b->axis[1] * b->axis[1] + b->axis[2] * b->axis[2]) > 0.0)) {
        rotating_body_gravity_free(b);
        return model_fail(inst, "%srotation_axis = [0, 0, 0] is invalid: valid range is any non-zero vector", prefix);
    }
    b->rate = inst->real[reference(prefix, "rotation_rate")];
    b->angle0 = inst->real[reference(prefix, "rotation_angle0")];
    *field = b;
    if (b->field.R > *inner_radius) *inner_radius = b->field.R;
    py_repr_string(file, quoted, sizeof quoted);
    model_event(inst, "%sgravity_file = %s read: degree and order %d", prefix, quoted, b->field.degree);
    return STATUS_OK;
}

