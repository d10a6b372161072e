/* rotations.c: see rotations.h; the same operations in the same order as physics/rotations.py. */
#include "numerics/numerics.h"

#include "numerics/rotations.h"

void dcm_from_quaternion(const double q[4], double C[3][3]) {
    double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    double q0 = q[0] / n, q1 = q[1] / n, q2 = q[2] / n, q3 = q[3] / n;
    C[0][0] = q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3;
    C[0][1] = 2 * (q1 * q2 + q0 * q3);
    C[0][2] = 2 * (q1 * q3 - q0 * q2);
    C[1][0] = 2 * (q1 * q2 - q0 * q3);
    C[1][1] = q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3;
    C[1][2] = 2 * (q2 * q3 + q0 * q1);
    C[2][0] = 2 * (q1 * q3 + q0 * q2);
    C[2][1] = 2 * (q2 * q3 - q0 * q1);
    C[2][2] = q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3;
}

void quaternion_rate(const double q[4], const double w[3], double dq[4]) {
    double q0 = q[0], q1 = q[1], q2 = q[2], q3 = q[3], w1 = w[0], w2 = w[1], w3 = w[2];
    dq[0] = 0.5 * (-q1 * w1 - q2 * w2 - q3 * w3);
    dq[1] = 0.5 * (q0 * w1 - q3 * w2 + q2 * w3);
    dq[2] = 0.5 * (q3 * w1 + q0 * w2 - q1 * w3);
    dq[3] = 0.5 * (-q2 * w1 + q1 * w2 + q0 * w3);
}

void quaternion_multiply(const double p[4], const double q[4], double out[4]) {
    double p0 = p[0], p1 = p[1], p2 = p[2], p3 = p[3], q0 = q[0], q1 = q[1], q2 = q[2], q3 = q[3];
    out[0] = p0 * q0 - p1 * q1 - p2 * q2 - p3 * q3;
    out[1] = p1 * q0 + p0 * q1 + p3 * q2 - p2 * q3;
    out[2] = p2 * q0 - p3 * q1 + p0 * q2 + p1 * q3;
    out[3] = p3 * q0 + p2 * q1 - p1 * q2 + p0 * q3;
}

void hill_dcm_NH(double theta, double C[3][3]) {
    double c = cos(theta), s = sin(theta);
    C[0][0] = c; C[0][1] = -s; C[0][2] = 0.0;
    C[1][0] = s; C[1][1] = c; C[1][2] = 0.0;
    C[2][0] = 0.0; C[2][1] = 0.0; C[2][2] = 1.0;
}

void matmul3(const double A[3][3], const double B[3][3], double out[3][3]) {
    double M[3][3];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) M[i][j] = A[i][0] * B[0][j] + A[i][1] * B[1][j] + A[i][2] * B[2][j];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) out[i][j] = M[i][j];
}
