/* field_force.c: see field_force.h; the same operations in the same order as the Python twins. */
#include "numerics/numerics.h"

#include "physics/field_force.h"
#include "physics/rigid_body.h"

void charge_moments(const double *positions, const double *charges, int n, ChargeMoments *m) {
    m->Q = 0.0;
    for (int a = 0; a < 3; a++) {
        m->q[a] = 0.0;
        for (int b = 0; b < 3; b++) m->QT[a][b] = 0.0;
    }
    for (int i = 0; i < n; i++) {
        const double *r = positions + 3 * i;
        double c = charges[i], r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
        m->Q += c;
        for (int a = 0; a < 3; a++) {
            m->q[a] += c * r[a];
            for (int b = 0; b < 3; b++) m->QT[a][b] += c * ((a == b ? r2 : 0.0) - r[a] * r[b]);
        }
    }
}

void eglider_electrodes(double Q, double q1, double q2, double arm, double p[12], double c[4]) {
    double h = 0.5 * arm, quarter = 0.25 * Q;
    double pos[12] = {h, 0.0, 0.0, -h, 0.0, 0.0, 0.0, h, 0.0, 0.0, -h, 0.0};
    for (int i = 0; i < 12; i++) p[i] = pos[i];
    c[0] = quarter + q1;
    c[1] = quarter - q1;
    c[2] = quarter + q2;
    c[3] = quarter - q2;
}

void moments_force_torque(const ChargeMoments *m, const double E[3], const double G[3][3], const double C[3][3],
                          double F[3], double L[3]) {
    double Sw[3], GS[3], E_B[3], CG[3][3], G_B[3][3], a[3], b[3];
    matTvec3(C, m->q, Sw);                      /* S_q rotated into W */
    matvec3(G, Sw, GS);
    for (int i = 0; i < 3; i++) F[i] = m->Q * E[i] + GS[i];                 /* Eq. 4.58 */
    matvec3(C, E, E_B);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) CG[i][j] = C[i][0] * G[0][j] + C[i][1] * G[1][j] + C[i][2] * G[2][j];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) G_B[i][j] = CG[i][0] * C[j][0] + CG[i][1] * C[j][1] + CG[i][2] * C[j][2];
    cross3(m->q, E_B, a);
    gravity_gradient_torque(G_B, m->QT, b);     /* T_eG of Eq. 4.62 */
    for (int i = 0; i < 3; i++) L[i] = a[i] + b[i];                          /* Eq. 4.61 */
}

void parts_force_torque(const double *positions, const double *charges, int n, const double r[3], const double C[3][3],
                        FieldAt field, void *ctx, double F[3], double L[3]) {
    double L_W[3] = {0.0, 0.0, 0.0};
    F[0] = F[1] = F[2] = 0.0;
    for (int k = 0; k < n; k++) {
        double d[3], p[3], e[3], t[3];
        matTvec3(C, positions + 3 * k, d);      /* [BW]^T p_k */
        for (int i = 0; i < 3; i++) p[i] = r[i] + d[i];
        field(p, e, ctx);
        cross3(d, e, t);
        for (int i = 0; i < 3; i++) {
            F[i] += charges[k] * e[i];          /* Eq. 4.59 */
            L_W[i] += charges[k] * t[i];        /* Eq. 4.63 */
        }
    }
    matvec3(C, L_W, L);
}
