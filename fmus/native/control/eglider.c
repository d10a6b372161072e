/* eglider.c: see eglider.h; the same operations in the same order as control/eglider.py. */
#include "numerics/numerics.h"

#include "control/eglider.h"
#include "numerics/linalg.h"

void eglider_accelerations(const double err[3], const double err_dot[3], const double integral[3],
                           const EGliderParams *p, double accel[3]) {
    for (int i = 0; i < 3; i++) accel[i] = -(p->kp[i] * err[i] + p->ki[i] * integral[i] + p->kd[i] * err_dot[i]);
}

int eglider_charges(const double accel[3], const double s[2], double theta, const double E[2], const double G[2][2],
                    const EGliderParams *p, double *Q, double *q1, double *q2, int *saturated) {
    double ax = accel[0], ar = accel[1], ath = accel[2], dQ, S[2];
    if (fabs(s[1]) < p->deadband) {                                  /* Eq. 3.8 (control/eglider.py docstring) */
        dQ = p->mass * ax / E[0];
        S[0] = 0.0;
        S[1] = -p->inertia * ath / E[0];
    } else {                                                          /* Eq. 3.5 inverted */
        double M[3][3] = {{E[0] / p->mass, G[0][0] / p->mass, G[0][1] / p->mass},
                          {E[1] / p->mass, G[1][0] / p->mass, G[1][1] / p->mass},
                          {0.0, E[1] / p->inertia, -E[0] / p->inertia}};
        double b[3] = {ax, ar, ath}, x[3];
        if (solve3(M, b, x) != 0) return -1;
        dQ = x[0];
        S[0] = x[1];
        S[1] = x[2];
    }
    double c = cos(theta), sn = sin(theta);
    double a1 = (c * S[0] + sn * S[1]) / p->arm;                      /* Eq. 3.7, R(-theta) S / L */
    double a2 = (-sn * S[0] + c * S[1]) / p->arm;
    double q = p->Q0 + dQ;
    int sat = 0;
    if (fabs(q) > p->Q_max) {
        q = copysign(p->Q_max, q);
        sat = 1;
    }
    double peak = fmax(fabs(a1), fabs(a2));
    if (peak > p->q_max) {                                            /* direction-preserving saturation */
        a1 = a1 * p->q_max / peak;
        a2 = a2 * p->q_max / peak;
        sat = 1;
    }
    *Q = q;
    *q1 = a1;
    *q2 = a2;
    *saturated = sat;
    return 0;
}

void planar_attitude(const double C[3][3], const double omega_B[3], double frame_rate, double *theta, double *theta_dot) {
    *theta = atan2(C[0][1], C[0][0]);
    *theta_dot = omega_B[2] - frame_rate;
}
