/* relative_motion.c: see relative_motion.h; the same operations in the same order as the Python twin. */
#include "numerics/numerics.h"

#include "physics/kepler.h"
#include "physics/relative_motion.h"

void chief_init(ChiefOrbit *c, double mu, double n, double e, double M0) {
    c->mu = mu;
    c->n = n;
    c->e = e;
    c->M0 = M0;
    c->a = pow(mu / square(n), 1.0 / 3.0);
    c->p = c->a * (1.0 - square(e));
    c->h = sqrt(mu * c->p);
    c->sqrt_mu_p = sqrt(mu / c->p);
}

void chief_rates_from_anomaly(const ChiefOrbit *c, double nu, double *d, double *nu_dot, double *nu_ddot) {
    double k = 1.0 + c->e * cos(nu);
    *d = c->p / k;                                                    /* Eq. 4.12 */
    *nu_dot = c->h / (*d * *d);                                       /* Eq. 4.13 */
    *nu_ddot = -2.0 * c->e * sin(nu) / k * *nu_dot * *nu_dot;         /* Eq. 4.14 */
}

void chief_anomaly_rates(const ChiefOrbit *c, double t, double *nu, double *d, double *nu_dot, double *nu_ddot) {
    if (c->e == 0.0) {
        *nu = c->M0 + c->n * t;
        *d = c->a;
        *nu_dot = c->n;
        *nu_ddot = 0.0;
        return;
    }
    *nu = kepler_true_anomaly(c->M0 + c->n * t, c->e);
    chief_rates_from_anomaly(c, *nu, d, nu_dot, nu_ddot);
}

void chief_state_from_anomaly(const ChiefOrbit *c, double nu, double d, double nu_dot, double R[3], double V[3]) {
    double cs = cos(nu), s = sin(nu);
    double r_dot = c->sqrt_mu_p * c->e * s;
    R[0] = d * cs; R[1] = d * s; R[2] = 0.0;
    V[0] = r_dot * cs - d * nu_dot * s;
    V[1] = r_dot * s + d * nu_dot * cs;
    V[2] = 0.0;
}

void differential_gravity(const double r[3], const double d[3], double mu, double out[3]) {
    double d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    double q = (r[0] * (r[0] + 2.0 * d[0]) + r[1] * (r[1] + 2.0 * d[1]) + r[2] * (r[2] + 2.0 * d[2])) / d2;
    double s = pow(1.0 + q, 1.5);
    double g = (q * (3.0 + 3.0 * q + q * q) / (1.0 + s)) / s;
    double k = -mu / (d2 * sqrt(d2));
    for (int i = 0; i < 3; i++) out[i] = k * (r[i] - g * (d[i] + r[i]));
}

void rotating_frame_acceleration(const double r[3], const double v[3], double d, double w, double w_dot, double mu,
                                 const double accel[3], double out[3]) {
    double dg[3], dv[3] = {d, 0.0, 0.0};
    differential_gravity(r, dv, mu, dg);
    double x = r[0], y = r[1], vx = v[0], vy = v[1];
    /* -2 W x v - W x (W x r) - W' x r with W = (0, 0, w) */
    double a0 = accel[0] + dg[0] + 2.0 * w * vy + w * w * x + w_dot * y;
    double a1 = accel[1] + dg[1] - 2.0 * w * vx + w * w * y - w_dot * x;
    double a2 = accel[2] + dg[2];
    out[0] = a0;
    out[1] = a1;
    out[2] = a2;
}

void hill_to_inertial(const double r[3], const double v[3], double theta, double omega, double dR[3], double dV[3]) {
    double c = cos(theta), s = sin(theta);
    double ux = v[0] - omega * r[1], uy = v[1] + omega * r[0];
    double R0 = c * r[0] - s * r[1], R1 = s * r[0] + c * r[1], R2 = r[2];
    double V0 = c * ux - s * uy, V1 = s * ux + c * uy, V2 = v[2];
    dR[0] = R0; dR[1] = R1; dR[2] = R2;
    dV[0] = V0; dV[1] = V1; dV[2] = V2;
}

void inertial_to_hill(const double dR[3], const double dV[3], double theta, double omega, double r[3], double v[3]) {
    double c = cos(theta), s = sin(theta);
    /* [HN] = [NH]^T: rows (c, s, 0), (-s, c, 0), (0, 0, 1) */
    double r0 = c * dR[0] + s * dR[1], r1 = -s * dR[0] + c * dR[1], r2 = dR[2];
    double v0 = c * dV[0] + s * dV[1], v1 = -s * dV[0] + c * dV[1], v2 = dV[2];
    r[0] = r0; r[1] = r1; r[2] = r2;
    v[0] = v0 + omega * r1;           /* minus w x r, w = omega z: w x r = (-omega r1, omega r0, 0) */
    v[1] = v1 - omega * r0;
    v[2] = v2;
}

void reference_state_N(double t, double mu, double radius, double theta0, double R[3], double V[3]) {
    double omega = sqrt(mu / pow(radius, 3.0));
    double th = theta0 + omega * t, c = cos(th), s = sin(th);
    R[0] = radius * c; R[1] = radius * s; R[2] = 0.0;
    V[0] = radius * omega * -s; V[1] = radius * omega * c; V[2] = 0.0;
}
