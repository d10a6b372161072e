/* body_models.h: sphere models of conducting bodies (MSM body models), read from the library
 * (resources/bodies/<name>.json) or a user's JSON file; the twin of physics/body_models.py's reader with
 * its refusals: {"name": ..., "spheres": [{"position": [x, y, z], "radius": R}, ...]}, positions in the
 * body frame about the centre of mass [m]. */
#ifndef COULOMBFMU_BODY_MODELS_H
#define COULOMBFMU_BODY_MODELS_H

#include <stddef.h>

#define MAX_SPHERES 2000       /* per body: the direct MSM solve grows as the cube of the sphere count */

typedef struct {
    int n;
    double *positions;         /* n x 3, row-major */
    double *radii;             /* n */
    double bounding_radius;    /* the smallest CM-centred sphere holding every sphere */
} BodyModel;

/* 0, or -1 with the Python twin's message (as load_body_model raises it) in why */
int load_body_model(const char *resource_dir, const char *name, BodyModel *m, char *why, size_t why_size);

void body_model_free(BodyModel *m);

#endif
