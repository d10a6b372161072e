/* airless_body.c: see airless_body.h; the same operations in the same order as the Python twin. */
#include "numerics/numerics.h"

#include "physics/airless_body.h"
#include "physics/kepler.h"
#include "physics/rigid_body.h"

void heliocentric_state(const HeliocentricOrbit *o, double t, double *nu, double *d, double *nu_dot, double *nu_ddot) {
    double n = sqrt(o->mu_sun / pow(o->a, 3.0));
    *nu = kepler_true_anomaly(o->M0 + n * t, o->e);
    double p = o->a * (1.0 - square(o->e));
    double c = 1.0 + o->e * cos(*nu);
    *d = p / c;
    *nu_dot = sqrt(o->mu_sun * p) / square(*d);
    *nu_ddot = -2.0 * o->e * sin(*nu) / c * square(*nu_dot);
}

double solar_flux_at(double d) { return SOLAR_FLUX_1AU * square(AU_M / d); }

void point_mass_gravity(const double r[3], double mu, double g[3], double G[3][3]) {
    double n2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    double k = -mu / (n2 * sqrt(n2));
    g[0] = k * r[0];
    g[1] = k * r[1];
    g[2] = k * r[2];
    gravity_gradient_tensor(r, mu, G);
}

int sunlit_ric(const double r[3], double radius) { return !(r[0] > 0.0 && sqrt(r[1] * r[1] + r[2] * r[2]) < radius); }

double shadow_indicator(const double r[3], double radius) {
    double rho2 = r[1] * r[1] + r[2] * r[2];
    return r[0] > 0.0 ? sqrt(rho2) - radius : sqrt(r[0] * r[0] + rho2) - radius;
}

void yukawa_sheath(const double r[3], double phi_s, double R, double lam, double *phi, double E[3], double G[3][3]) {
    double d = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    double ph = phi_s * R / d * exp(-(d - R) / lam);
    double dphi = -ph * (lam + d) / (lam * d);
    double f = -dphi / d;
    double f_prime = -ph * (square(lam + d) + lam * (d + 2.0 * lam)) / (lam * lam * pow(d, 3.0));
    *phi = ph;
    for (int i = 0; i < 3; i++) {
        E[i] = f * r[i];
        for (int j = 0; j < 3; j++) G[i][j] = f * (i == j ? 1.0 : 0.0) + (f_prime / d) * (r[i] * r[j]);
    }
}

void sheath_field(const FieldGrid *g, const double r[3], double *phi, double E[3], double G[3][3]) {
    double p[3] = {-r[0], r[1], r[2]}, Eg[3], Gg[3][3];
    field_grid_evaluate(g, p, phi, Eg, Gg);
    double D[3] = {-1.0, 1.0, 1.0};
    for (int i = 0; i < 3; i++) {
        E[i] = D[i] * Eg[i];
        for (int j = 0; j < 3; j++) G[i][j] = D[i] * Gg[i][j] * D[j];
    }
}

void sheath_E(const FieldGrid *g, const double r[3], double E[3]) {
    double p[3] = {-r[0], r[1], r[2]}, Eg[3];
    field_grid_field(g, p, Eg);
    E[0] = -Eg[0];
    E[1] = Eg[1];
    E[2] = Eg[2];
}
