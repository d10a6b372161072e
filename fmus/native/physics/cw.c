/* cw.c: see cw.h; the same expressions, in the same order, as physics/cw.py. */
#include "numerics/numerics.h"

#include "physics/cw.h"

static double one_minus_cos(double th) {
    double s = sin(0.5 * th);
    return 2.0 * s * s;
}

/* th - sin(th) without cancellation for small th (series to th^11) */
static double th_minus_sin(double th) {
    if (fabs(th) < 0.1) {
        double t2 = th * th;
        return th * t2 * (1.0 / 6 - t2 * (1.0 / 120 - t2 * (1.0 / 5040 - t2 * (1.0 / 362880 - t2 / 39916800))));
    }
    return th - sin(th);
}

void cw_stm(double n, double t, double P[6][6]) {
    double th = n * t, s = sin(th), c = cos(th), omc = one_minus_cos(th);
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) P[i][j] = 0.0;
    P[0][0] = 1 + 3 * omc; P[0][3] = s / n; P[0][4] = 2 * omc / n;
    P[1][0] = 6 * (s - th); P[1][1] = 1.0; P[1][3] = -2 * omc / n; P[1][4] = (4 * s - 3 * th) / n;
    P[2][2] = c; P[2][5] = s / n;
    P[3][0] = 3 * n * s; P[3][3] = c; P[3][4] = 2 * s;
    P[4][0] = -6 * n * omc; P[4][3] = -2 * s; P[4][4] = 1 - 4 * omc;
    P[5][2] = -n * s; P[5][5] = c;
}

void cw_forced_response(double n, double t, double G[6][3]) {
    double th = n * t, s = sin(th), omc = one_minus_cos(th), tms = th_minus_sin(th), n2 = n * n;
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 3; j++) G[i][j] = 0.0;
    G[0][0] = omc / n2; G[0][1] = 2 * tms / n2;
    G[1][0] = -2 * tms / n2; G[1][1] = (4 * omc - 1.5 * th * th) / n2;
    G[2][2] = omc / n2;
    G[3][0] = s / n; G[3][1] = 2 * omc / n;
    G[4][0] = -2 * omc / n; G[4][1] = (4 * s - 3 * th) / n;
    G[5][2] = s / n;
}

void cw_propagate(const double P[6][6], const double G[6][3], const double X0[6], const double *a, double X[6]) {
    double out[6];
    for (int i = 0; i < 6; i++) {
        double acc = 0.0;
        for (int j = 0; j < 6; j++) acc += P[i][j] * X0[j];
        if (a) acc += G[i][0] * a[0] + G[i][1] * a[1] + G[i][2] * a[2];
        out[i] = acc;
    }
    for (int i = 0; i < 6; i++) X[i] = out[i];
}

void cw_rhs(double n, const double X[6], const double a[3], double dX[6]) {
    dX[0] = X[3];
    dX[1] = X[4];
    dX[2] = X[5];
    dX[3] = 3.0 * n * n * X[0] + 2.0 * n * X[4] + a[0];
    dX[4] = -2.0 * n * X[3] + a[1];
    dX[5] = -(n * n) * X[2] + a[2];
}
