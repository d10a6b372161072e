/* body_gravity.c: see body_gravity.h; the same operations in the same order as the Python twins. */
#include "numerics/numerics.h"

#include <stdlib.h>
#include <string.h>

#include "physics/body_gravity.h"
#include "numerics/rotations.h"

static void axis_angle_dcm(const double axis[3], double angle, double C[3][3]) {
    double n = sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
    double c = cos(0.5 * angle), s = sin(0.5 * angle);
    double q[4] = {c, s * (axis[0] / n), s * (axis[1] / n), s * (axis[2] / n)};
    dcm_from_quaternion(q, C);
}

void body_fixed_dcm(double t, double nu, double rate, const double axis[3], double angle0, double C[3][3]) {
    static const double z[3] = {0.0, 0.0, 1.0};
    double C_FN[3][3], C_RN[3][3];
    axis_angle_dcm(axis, angle0 + rate * t, C_FN);
    axis_angle_dcm(z, nu, C_RN);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            C[i][j] = C_FN[i][0] * C_RN[j][0] + C_FN[i][1] * C_RN[j][1] + C_FN[i][2] * C_RN[j][2];
}

void rotating_body_gravity(const RotatingBodyGravity *b, double t, double nu, const double r[3], double g[3],
                           double G[3][3]) {
    double C[3][3], r_F[3], g_F[3], G_F[3][3], CtG[3][3];
    body_fixed_dcm(t, nu, b->rate, b->axis, b->angle0, C);
    matvec3(C, r, r_F);
    sh_gravity(&b->field, r_F, g_F, G ? G_F : NULL);
    matTvec3(C, g_F, g);
    if (!G) return;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) CtG[i][j] = C[0][i] * G_F[0][j] + C[1][i] * G_F[1][j] + C[2][i] * G_F[2][j];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) G[i][j] = CtG[i][0] * C[0][j] + CtG[i][1] * C[1][j] + CtG[i][2] * C[2][j];
}

void rotating_body_acceleration(const RotatingBodyGravity *b, double t, double nu, const double r[3], double g[3]) {
    rotating_body_gravity(b, t, nu, r, g, NULL);
}

void rotating_body_gravity_free(RotatingBodyGravity *b) {
    if (!b) return;
    sh_release(&b->field);
    free(b);
}
