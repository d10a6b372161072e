/* radau.c: see radau.h; each function mirrors its namesake in physics/integrators.py. */
#include "numerics/numerics.h"

#include <string.h>

#include "numerics/linalg.h"
#include "io/pyformat.h"
#include "numerics/radau.h"
#include "numerics/radau_tableau.h"

#define SAFETY 0.9
#define MIN_FACTOR 0.2
#define MAX_FACTOR 10.0

void radau_init(Radau5Scalar *R, double rtol, double atol) {
    memset(R, 0, sizeof *R);
    R->rtol = rtol;
    R->atol = atol;
    R->newton_tol = fmax(10.0 * 2.220446049250313e-16 / rtol, fmin(0.03, pow(rtol, 0.5)));
}

static double initial_step(Radau5Scalar *R, ScalarRhs f, void *ctx, double y, double fy, double span) {
    double scale = R->atol + fabs(y) * R->rtol;
    double d0 = fabs(y) / scale, d1 = fabs(fy) / scale;
    double h0 = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
    h0 = fmin(h0, span);
    double f1 = f(y + h0 * fy, ctx);
    R->evaluations++;
    double d2 = fabs(f1 - fy) / scale / h0;
    double h1 = (d1 <= 1e-15 && d2 <= 1e-15) ? fmax(1e-6, h0 * 1e-3) : pow(0.01 / fmax(d1, d2), 1.0 / 6.0);
    return fmin(fmin(100 * h0, h1), span);
}

/* simplified Newton on the collocation system: 1 if converged (Z holds the stages) */
static int collocation(Radau5Scalar *R, ScalarRhs f, void *ctx, double y, double h, double J, double scale,
                       double Z[3], int *iterations) {
    double M[3][3];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) M[i][j] = (i == j ? 1.0 : 0.0) - h * J * RADAU_A[i][j];
    Z[0] = Z[1] = Z[2] = 0.0;
    double norm_old = 0.0, rate = 0.0;
    int have_old = 0, have_rate = 0;
    for (int k = 0; k < RADAU_NEWTON_MAXITER; k++) {
        double F[3] = {f(y + Z[0], ctx), f(y + Z[1], ctx), f(y + Z[2], ctx)};
        R->evaluations += 3;
        *iterations = k + 1;
        if (!(isfinite(F[0]) && isfinite(F[1]) && isfinite(F[2]))) return 0;
        double Rs[3], dZ[3];
        for (int i = 0; i < 3; i++)
            Rs[i] = -Z[i] + h * (RADAU_A[i][0] * F[0] + RADAU_A[i][1] * F[1] + RADAU_A[i][2] * F[2]);
        if (solve3(M, Rs, dZ) != 0) return 0;             /* a singular Newton matrix: not converged */
        double acc = 0.0;
        for (int i = 0; i < 3; i++) {
            double q = dZ[i] / scale;
            acc += q * q;
        }
        double dz_norm = sqrt(acc / 3.0);
        if (have_old) {
            rate = dz_norm / norm_old;
            have_rate = 1;
        }
        if (have_rate && (rate >= 1.0 || pow(rate, (double)(RADAU_NEWTON_MAXITER - k)) / (1.0 - rate) * dz_norm >
                                             R->newton_tol))
            return 0;
        Z[0] = Z[0] + dZ[0];
        Z[1] = Z[1] + dZ[1];
        Z[2] = Z[2] + dZ[2];
        if (k == 0 && R->has_faccon) {
            /* at an equilibrium the first correction is round-off, and a second one only measures round-off's
             * ratio (often >= 1: "diverging"): the contraction rate of the last step decides instead */
            R->faccon = pow(fmax(R->faccon, 2.220446049250313e-16), 0.8);
            if (R->faccon * dz_norm < R->newton_tol) return 1;
        }
        if (dz_norm == 0.0) return 1;
        if (have_rate && rate / (1.0 - rate) * dz_norm < R->newton_tol) {
            R->faccon = rate / (1.0 - rate);
            R->has_faccon = 1;
            return 1;
        }
        norm_old = dz_norm;
        have_old = 1;
    }
    *iterations = RADAU_NEWTON_MAXITER;
    return 0;
}

static int step(Radau5Scalar *R, ScalarRhs f, void *ctx, double t, double *y_io, double *fy_io, double h,
                double *h_used, double *h_next, char *why, size_t why_size) {
    double y = *y_io, fy = *fy_io;
    double delta = 1.4901161193847656e-08 * fmax(fabs(y), R->atol / R->rtol);
    double J = (f(y + delta, ctx) - fy) / delta;
    R->evaluations++;
    int rejected = 0;
    for (;;) {
        if (h < 10 * fabs(nextafter(t, INFINITY) - t)) {
            {
                char g1[FMT_G_SIZE], g2[FMT_G_SIZE];
                text_set(why, why_size, "the step size fell to %s s at t = %s s", fmt_g(g1, h, 3), fmt_g(g2, t, 9));
            }
            return -1;
        }
        double scale = R->atol + fabs(y) * R->rtol, Z[3];
        int n_iter = 0;
        if (!collocation(R, f, ctx, y, h, J, scale, Z, &n_iter)) {
            h *= 0.5;
            rejected = 1;
            continue;
        }
        double y_new = y + Z[2];
        double EZ = RADAU_E[0] * Z[0] + RADAU_E[1] * Z[1] + RADAU_E[2] * Z[2];
        double denominator = RADAU_MU - h * J;
        double error = (h * fy + EZ) / denominator;
        scale = R->atol + fmax(fabs(y), fabs(y_new)) * R->rtol;
        double error_norm = fabs(error) / scale;
        if (rejected && error_norm > 1.0) {
            error = (h * f(y + error, ctx) + EZ) / denominator;
            R->evaluations++;
            error_norm = fabs(error) / scale;
        }
        double safety = SAFETY * (2 * RADAU_NEWTON_MAXITER + 1) / (2 * RADAU_NEWTON_MAXITER + n_iter);
        if (!isfinite(error_norm)) {
            {
                char g[FMT_G_SIZE];
                text_set(why, why_size, "non-finite derivative at t = %s s", fmt_g(g, t, 9));
            }
            return -1;
        }
        if (error_norm > 1.0) {
            h *= fmax(MIN_FACTOR, safety * pow(error_norm, -0.25));
            rejected = 1;
            continue;
        }
        double factor = error_norm == 0.0 ? MAX_FACTOR : fmin(MAX_FACTOR, safety * pow(error_norm, -0.25));
        if (rejected) factor = fmin(1.0, factor);
        R->steps++;
        *fy_io = f(y_new, ctx);
        R->evaluations++;
        *y_io = y_new;
        *h_used = h;
        *h_next = h * factor;
        return 0;
    }
}

int radau_integrate(Radau5Scalar *R, ScalarRhs f, void *ctx, double *y_io, double span, char *why, size_t why_size) {
    double y = *y_io, t = 0.0, t1 = span;
    double fy = f(y, ctx);
    R->evaluations++;
    if (!R->has_h) {
        R->h = initial_step(R, f, ctx, y, fy, t1);
        R->has_h = 1;
    }
    long taken = 0;
    while (t < t1) {
        if (R->max_steps > 0 && taken >= R->max_steps) {
            char g[FMT_G_SIZE];
            text_set(why, why_size, "%ld internal steps did not cover the %s s step (max_internal_steps = %ld): the "
                     "potential needs smaller steps than that at this tolerance", taken, fmt_g(g, t1, 9), R->max_steps);
            return -1;
        }
        taken++;
        double proposed = R->h, h = proposed, h_used, h_next;
        int last = h >= t1 - t;
        if (last) h = t1 - t;
        if (step(R, f, ctx, t, &y, &fy, h, &h_used, &h_next, why, why_size) != 0) return -1;
        int rejected = h_used < h;
        last = last && !rejected;
        t = last ? t1 : t + h_used;
        R->h = (last && h_used < proposed && !rejected) ? fmax(h_next, proposed) : h_next;
    }
    *y_io = y;
    return 0;
}
