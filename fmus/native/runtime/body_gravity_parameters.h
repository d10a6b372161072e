/* body_gravity_parameters.h: the rotating body's gravity parameters of a model, read alike by AirlessBody and
 * OrbitalPropagator model 5 (<prefix>gravity_file, _degree, rotation_rate, rotation_axis[1..3],
 * rotation_angle0); the twin of fmi/body_gravity.py. The field itself is physics/body_gravity.h. */
#ifndef COULOMBFMU_BODY_GRAVITY_PARAMETERS_H
#define COULOMBFMU_BODY_GRAVITY_PARAMETERS_H

#include "physics/body_gravity.h"
#include "runtime/model.h"

/* Model setup: the field (malloc'ed, freed with rotating_body_gravity_free) and its reference radius into
 * *inner_radius if larger; with an empty <prefix>gravity_file *field = NULL where optional is true (a point
 * mass instead: OrbitalPropagator model 5), else the file name is refused as any unreadable one. */
Status body_gravity_setup(Instance *inst, const char *prefix, double mu, int optional, RotatingBodyGravity **field,
                          double *inner_radius);

#endif
