/* body_gravity.h: the spherical-harmonics field of a rotating main body, seen in its RIC frame; the twin of
 * physics/airless_body.py (RotatingBodyGravity, body_fixed_dcm); its parameters are read by
 * runtime/body_gravity_parameters.c. */
#ifndef COULOMBFMU_BODY_GRAVITY_H
#define COULOMBFMU_BODY_GRAVITY_H

#include "physics/spherical_harmonics.h"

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

void rotating_body_gravity_free(RotatingBodyGravity *b);

#endif
