/* kepler.c: see kepler.h; the same operations in the same order as physics/kepler.py. */
#include "numerics/numerics.h"

#include "physics/kepler.h"
#include "numerics/roots.h"

#define KEPLER_TOL 1e-14
#define KEPLER_MAX_ITER 20

typedef struct { double e, m; } KeplerArgs;

static double kepler_residual(double E, void *data) {
    const KeplerArgs *a = data;
    return E - a->e * sin(E) - a->m;
}

double kepler_eccentric_anomaly(double M, double e) {
    if (!(isfinite(e) && e >= 0.0 && e < 1.0) || !isfinite(M)) return NAN;
    double turns = floor((M + M_PI) / (2.0 * M_PI));
    double m = M - 2.0 * M_PI * turns;
    if (e == 0.0) return M;
    double s = sin(m), c = cos(m), x;
    if (e <= 0.8)
        x = m + e * s + e * e * s * c + 0.5 * pow(e, 3.0) * s * (3.0 * c * c - 1.0);   /* Eq. A2.5 */
    else
        x = m + 0.85 * e * copysign(1.0, s != 0.0 ? s : 1.0);                          /* Danby */
    for (int i = 0; i < KEPLER_MAX_ITER; i++) {
        double es = e * sin(x), ec = e * cos(x);
        double f = x - es - m;
        double eps = f / (1.0 - ec);                                   /* Eq. A2.9a-c chained */
        eps = f / (1.0 - ec - 0.5 * es * eps);
        eps = f / (1.0 - ec - (0.5 * es - ec * eps / 6.0) * eps);
        x -= eps;
        if (fabs(eps) < KEPLER_TOL) break;
    }
    double residual = x - e * sin(x) - m;
    if (!(fabs(residual) <= fmax(KEPLER_TOL, 4e-16 * fabs(m)) * 10)) {
        KeplerArgs a = {e, m};
        int ok;
        x = brent_root(kepler_residual, &a, m - e - 1e-12, m + e + 1e-12, 1e-15, 4.5e-16, 200, &ok);
    }
    return x + 2.0 * M_PI * turns;
}

double kepler_true_from_eccentric(double E, double e) {
    double half = 0.5 * E;
    return 2.0 * atan2(sqrt(1.0 + e) * sin(half), sqrt(1.0 - e) * cos(half));
}

double kepler_true_anomaly(double M, double e) { return kepler_true_from_eccentric(kepler_eccentric_anomaly(M, e), e); }

double kepler_mean_from_true(double nu, double e) {
    double E = 2.0 * atan2(sqrt(1.0 - e) * sin(0.5 * nu), sqrt(1.0 + e) * cos(0.5 * nu));
    return E - e * sin(E);
}
