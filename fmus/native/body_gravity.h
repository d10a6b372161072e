/* body_gravity.h: the spherical-harmonics field of a rotating main body, seen in its RIC frame; the twin of
 * physics/airless_body.py (RotatingBodyGravity, body_fixed_dcm) and fmi/body_gravity.py (the parameters
 * <prefix>gravity_file, _degree, rotation_rate, rotation_axis[1..3], rotation_angle0, read alike by
 * AirlessBody and OrbitalPropagator model 5). */
#ifndef COULOMBFMU_BODY_GRAVITY_H
#define COULOMBFMU_BODY_GRAVITY_H

#include "model.h"
#include "spherical_harmonics.h"

typedef struct {
    GravityField field;
    double rate, axis[3], angle0;
} RotatingBodyGravity;

/* [F RIC] at t and true anomaly nu: F turns at rate about axis (in N) from angle0 at t = 0 */
void body_fixed_dcm(double t, double nu, double rate, const double axis[3], double angle0, double C[3][3]);

/* g and (unless G is NULL) G_g in RIC at r in RIC */
void rotating_body_gravity(const RotatingBodyGravity *b, double t, double nu, const double r[3], double g[3],
                           double G[3][3]);

void rotating_body_acceleration(const RotatingBodyGravity *b, double t, double nu, const double r[3], double g[3]);

/* Model setup: the field (malloc'ed, freed with rotating_body_gravity_free) and its reference radius into
 * *inner_radius if larger; with an empty <prefix>gravity_file *field = NULL where optional is true (a point
 * mass instead: OrbitalPropagator model 5), else the file name is refused as any unreadable one. */
Status body_gravity_setup(Instance *inst, const char *prefix, double mu, int optional, RotatingBodyGravity **field,
                          double *inner_radius);

void rotating_body_gravity_free(RotatingBodyGravity *b);

#endif
