/* rigid_body.c: see rigid_body.h; the same operations in the same order as physics/rigid_body.py. */
#include "numerics/numerics.h"

#include "physics/rigid_body.h"
#include "numerics/rotations.h"

void angular_acceleration(const double J[3][3], const double J_inv[3][3], const double w[3], const double L[3],
                          double dw[3]) {
    double h[3], rhs[3];
    matvec3(J, w, h);
    rhs[0] = L[0] - (w[1] * h[2] - w[2] * h[1]);
    rhs[1] = L[1] - (w[2] * h[0] - w[0] * h[2]);
    rhs[2] = L[2] - (w[0] * h[1] - w[1] * h[0]);
    matvec3(J_inv, rhs, dw);
}

void attitude_rhs(const double y[7], const double J[3][3], const double J_inv[3][3], const double L[3], double dy[7]) {
    quaternion_rate(y, y + 4, dy);
    angular_acceleration(J, J_inv, y + 4, L, dy + 4);
}

void gravity_gradient_tensor(const double R[3], double mu, double G[3][3]) {
    double r = sqrt(R[0] * R[0] + R[1] * R[1] + R[2] * R[2]);
    double u[3] = {R[0] / r, R[1] / r, R[2] / r};
    double k = mu / (r * r * r);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) G[i][j] = k * (3.0 * u[i] * u[j] - (i == j ? 1.0 : 0.0));
}

void gravity_gradient_torque(const double G[3][3], const double J[3][3], double T[3]) {
    double half_tr = 0.5 * (J[0][0] + J[1][1] + J[2][2]), P[3][3], M[3][3];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) P[i][j] = (i == j ? half_tr : 0.0) - J[i][j];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) M[i][j] = G[i][0] * P[0][j] + G[i][1] * P[1][j] + G[i][2] * P[2][j];
    T[0] = M[2][1] - M[1][2];
    T[1] = M[0][2] - M[2][0];
    T[2] = M[1][0] - M[0][1];
}

double inverse_3x3(const double A[3][3], double out[3][3]) {
    double c00 = A[1][1] * A[2][2] - A[1][2] * A[2][1];
    double c01 = A[1][2] * A[2][0] - A[1][0] * A[2][2];
    double c02 = A[1][0] * A[2][1] - A[1][1] * A[2][0];
    double det = A[0][0] * c00 + A[0][1] * c01 + A[0][2] * c02;
    out[0][0] = c00 / det;
    out[0][1] = (A[0][2] * A[2][1] - A[0][1] * A[2][2]) / det;
    out[0][2] = (A[0][1] * A[1][2] - A[0][2] * A[1][1]) / det;
    out[1][0] = c01 / det;
    out[1][1] = (A[0][0] * A[2][2] - A[0][2] * A[2][0]) / det;
    out[1][2] = (A[0][2] * A[1][0] - A[0][0] * A[1][2]) / det;
    out[2][0] = c02 / det;
    out[2][1] = (A[0][1] * A[2][0] - A[0][0] * A[2][1]) / det;
    out[2][2] = (A[0][0] * A[1][1] - A[0][1] * A[1][0]) / det;
    return det;
}

void symmetric_eigenvalues_3x3(const double A[3][3], double w[3]) {
    double p1 = A[0][1] * A[0][1] + A[0][2] * A[0][2] + A[1][2] * A[1][2];
    double q = (A[0][0] + A[1][1] + A[2][2]) / 3.0;
    if (p1 == 0.0) {                                     /* diagonal */
        double a = A[0][0], b = A[1][1], c = A[2][2], t;
        if (a > b) { t = a; a = b; b = t; }
        if (b > c) { t = b; b = c; c = t; }
        if (a > b) { t = a; a = b; b = t; }
        w[0] = a; w[1] = b; w[2] = c;
        return;
    }
    double p2 = (A[0][0] - q) * (A[0][0] - q) + (A[1][1] - q) * (A[1][1] - q) + (A[2][2] - q) * (A[2][2] - q) + 2 * p1;
    double p = sqrt(p2 / 6.0), B[3][3];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) B[i][j] = (A[i][j] - (i == j ? q : 0.0)) / p;
    double r = (B[0][0] * (B[1][1] * B[2][2] - B[1][2] * B[2][1]) - B[0][1] * (B[1][0] * B[2][2] - B[1][2] * B[2][0]) +
                B[0][2] * (B[1][0] * B[2][1] - B[1][1] * B[2][0])) / 2.0;
    double phi = r <= -1.0 ? M_PI / 3.0 : (r >= 1.0 ? 0.0 : acos(r) / 3.0);
    double big = q + 2.0 * p * cos(phi), small = q + 2.0 * p * cos(phi + 2.0 * M_PI / 3.0);
    w[0] = small;
    w[1] = 3.0 * q - big - small;
    w[2] = big;
}

const char *validate_inertia(const double J[3][3], double w[3]) {
    double scale = 0.0;
    w[0] = w[1] = w[2] = 0.0;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            if (!isfinite(J[i][j])) return "has non-finite entries";
            scale = fmax(scale, fabs(J[i][j]));
        }
    if (scale == 0.0) return "is zero";
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            if (fabs(J[i][j] - J[j][i]) > 1e-12 * scale) return "is not symmetric";
    symmetric_eigenvalues_3x3(J, w);
    if (w[0] <= 0.0) return "is not positive definite";
    if (w[2] > w[0] + w[1] + 1e-12 * scale) return "violates the triangle inequality of principal moments";
    return 0;
}
