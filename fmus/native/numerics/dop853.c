/* dop853.c: see dop853.h. Each function mirrors its namesake in physics/integrators.py. */
#include "numerics/numerics.h"

#include <stdio.h>
#include <string.h>

#include "numerics/dop853.h"
#include "numerics/dop853_tableau.h"
#include "io/pyformat.h"

#define SAFETY 0.9
#define MIN_FACTOR 0.2
#define MAX_FACTOR 10.0
#define EXPONENT (-1.0 / 8.0)

void dop853_init(Dop853 *I, int n, double rtol, const double *atol) {
    memset(I, 0, sizeof *I);
    I->n = n;
    I->rtol = rtol;
    for (int i = 0; i < n; i++) I->atol[i] = atol[i];
    I->max_step = INFINITY;
}

const char *dop853_problem(const Dop853 *I, int n) {
    if (I->n != n) return "the integrator's dimension is not the model's";
    if (!(isfinite(I->rtol) && I->rtol > 0.0)) return "the integrator's relative tolerance is not positive and finite";
    for (int i = 0; i < n; i++)
        if (!(isfinite(I->atol[i]) && I->atol[i] > 0.0)) return "an absolute tolerance is not positive and finite";
    if (!(I->max_step > 0.0)) return "the integrator's step limit is not positive";
    if (I->has_h != 0 && I->has_h != 1) return "the integrator's step flag is neither 0 nor 1";
    if (I->has_h && !(isfinite(I->h) && I->h > 0.0)) return "the integrator's next step size is not positive and finite";
    if (I->steps < 0 || I->evaluations < 0 || I->max_steps < 0) return "the integrator's counters are negative";
    return NULL;
}

static double scaled_norm(int n, const double *v, const double *scale) {
    double acc = 0.0;
    for (int i = 0; i < n; i++) {
        double q = v[i] / scale[i];
        acc += q * q;
    }
    return sqrt(acc);
}

/* Hairer's starting step (Solving ODEs I, §II.4) */
static double initial_step(Dop853 *I, OdeRhs f, void *ctx, double t0, const double *y0, const double *f0, double span) {
    int n = I->n;
    double scale[DOP853_MAX_N], y1[DOP853_MAX_N], f1[DOP853_MAX_N], df[DOP853_MAX_N];
    for (int i = 0; i < n; i++) scale[i] = I->atol[i] + fabs(y0[i]) * I->rtol;
    double d0 = scaled_norm(n, y0, scale), d1 = scaled_norm(n, f0, scale);
    double h0 = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
    h0 = fmin(h0, span);
    for (int i = 0; i < n; i++) y1[i] = y0[i] + h0 * f0[i];
    f(t0 + h0, y1, f1, ctx);
    I->evaluations++;
    for (int i = 0; i < n; i++) df[i] = f1[i] - f0[i];
    double d2 = scaled_norm(n, df, scale) / h0;
    double h1 = (d1 <= 1e-15 && d2 <= 1e-15) ? fmax(1e-6, h0 * 1e-3) : pow(0.01 / fmax(d1, d2), 1.0 / 8.0);
    return fmin(fmin(100 * h0, h1), span);
}

/* y + h sum_pairs a K[j] (the pairs of one tableau row, zeros left out) */
static void combine(int n, const double *y, double h, double K[][DOP853_MAX_N], int count, const int *j,
                    const double *a, double *out) {
    double acc[DOP853_MAX_N] = {0.0};
    for (int p = 0; p < count; p++) {
        const double *k = K[j[p]];
        for (int i = 0; i < n; i++) acc[i] += a[p] * k[i];
    }
    for (int i = 0; i < n; i++) out[i] = y[i] + h * acc[i];
}

/* the 12 stages of one step of size h: y(t + h), y'(t + h) and the squared scaled error norms */
static void try_step(Dop853 *I, OdeRhs f, void *ctx, double t, const double *y, const double *fy, double h,
                     double *y_new, double *f_new, double *e5, double *e3) {
    int n = I->n;
    double K[DOP853_N_STAGES + 1][DOP853_MAX_N], ys[DOP853_MAX_N];
    memcpy(K[0], fy, sizeof(double) * (size_t)n);
    for (int s = 1; s < DOP853_N_STAGES; s++) {
        combine(n, y, h, K, DOP853_STAGE_COUNT[s], DOP853_STAGE_J[s], DOP853_STAGE_A[s], ys);
        f(t + DOP853_NODES[s] * h, ys, K[s], ctx);
    }
    combine(n, y, h, K, DOP853_WEIGHT_COUNT, DOP853_WEIGHT_J, DOP853_WEIGHT_B, y_new);
    f(t + h, y_new, f_new, ctx);
    memcpy(K[DOP853_N_STAGES], f_new, sizeof(double) * (size_t)n);
    double s5 = 0.0, s3 = 0.0;
    for (int i = 0; i < n; i++) {
        double scale = I->atol[i] + fmax(fabs(y[i]), fabs(y_new[i])) * I->rtol;
        double a5 = 0.0, a3 = 0.0;
        for (int p = 0; p < DOP853_ERROR5_COUNT; p++) a5 += DOP853_ERROR5_E[p] * K[DOP853_ERROR5_J[p]][i];
        for (int p = 0; p < DOP853_ERROR3_COUNT; p++) a3 += DOP853_ERROR3_E[p] * K[DOP853_ERROR3_J[p]][i];
        a5 /= scale;
        a3 /= scale;
        s5 += a5 * a5;
        s3 += a3 * a3;
    }
    *e5 = s5;
    *e3 = s3;
}

/* one accepted step from (t, y): the step taken and the one proposed next; -1 on failure */
static int advance(Dop853 *I, OdeRhs f, void *ctx, double t, double *y, double *fy, double h, double *h_used,
                   double *h_next, char *why, size_t why_size) {
    int n = I->n, rejected = 0;
    double y_new[DOP853_MAX_N], f_new[DOP853_MAX_N];
    for (;;) {
        if (h < 10 * fabs(nextafter(t, INFINITY) - t)) {
            {
                char g1[FMT_G_SIZE], g2[FMT_G_SIZE];
                text_set(why, why_size, "the step size fell to %s s at t = %s s", fmt_g(g1, h, 3), fmt_g(g2, t, 9));
            }
            return -1;
        }
        double e5, e3;
        try_step(I, f, ctx, t, y, fy, h, y_new, f_new, &e5, &e3);
        I->evaluations += DOP853_N_STAGES;
        double norm = (e5 == 0 && e3 == 0) ? 0.0 : h * e5 / sqrt((e5 + 0.01 * e3) * n);
        if (!isfinite(norm)) {
            {
                char g[FMT_G_SIZE];
                text_set(why, why_size, "non-finite derivative at t = %s s", fmt_g(g, t, 9));
            }
            return -1;
        }
        if (norm < 1.0) {
            double factor = norm == 0 ? MAX_FACTOR : fmin(MAX_FACTOR, SAFETY * pow(norm, EXPONENT));
            if (rejected) factor = fmin(1.0, factor);
            I->steps++;
            memcpy(y, y_new, sizeof(double) * (size_t)n);
            memcpy(fy, f_new, sizeof(double) * (size_t)n);
            *h_used = h;
            *h_next = h * factor;
            return 0;
        }
        h *= fmax(MIN_FACTOR, SAFETY * pow(norm, EXPONENT));
        rejected = 1;
    }
}

/* the region is checked at EVENT_SAMPLES points of each accepted step (the cubic Hermite interpolant of its
 * ends, the end itself last), so that a solution cannot cross it between two steps' ends; a crossing is then
 * bisected EVENT_BISECTIONS times (the time to 2^-40 of the step), every trial an RK step from the step's start */
#define EVENT_SAMPLES 16
#define EVENT_BISECTIONS 40

/* did the step (t, y0, f0) -> (t + h, y1, f1) leave the region? 1 with the first time outside in *t_event and the
 * state there in y_event; 0 if it stayed inside (an interpolated point outside that no RK step confirms is not
 * a crossing) */
static int left_region(Dop853 *I, OdeRhs f, void *ctx, double t, const double *y0, const double *f0, const double *y1,
                       const double *f1, double h, OdeOutside outside, void *outside_ctx, double *t_event,
                       double *y_event) {
    int n = I->n;
    double ys[DOP853_MAX_N], y_mid[DOP853_MAX_N], f_mid[DOP853_MAX_N], y_hit[DOP853_MAX_N], e5, e3;
    for (int k = 1; k <= EVENT_SAMPLES; k++) {
        double s = (double)k / EVENT_SAMPLES;
        if (k == EVENT_SAMPLES) {
            memcpy(ys, y1, sizeof(double) * (size_t)n);
        } else {
            double h00 = 2 * s * s * s - 3 * s * s + 1, h10 = s * s * s - 2 * s * s + s;
            double h01 = -2 * s * s * s + 3 * s * s, h11 = s * s * s - s * s;
            for (int i = 0; i < n; i++) ys[i] = h00 * y0[i] + h10 * h * f0[i] + h01 * y1[i] + h11 * h * f1[i];
        }
        if (!outside(ys, outside_ctx)) continue;
        double lo = (double)(k - 1) / EVENT_SAMPLES * h, hi = s * h;
        int found = k == EVENT_SAMPLES;
        memcpy(y_hit, ys, sizeof(double) * (size_t)n);
        for (int b = 0; b < EVENT_BISECTIONS; b++) {
            double mid = 0.5 * (lo + hi);
            try_step(I, f, ctx, t, y0, f0, mid, y_mid, f_mid, &e5, &e3);
            I->evaluations += DOP853_N_STAGES;
            if (outside(y_mid, outside_ctx)) {
                hi = mid;
                memcpy(y_hit, y_mid, sizeof(double) * (size_t)n);
                found = 1;
            } else {
                lo = mid;
            }
        }
        if (found) {
            *t_event = t + hi;
            memcpy(y_event, y_hit, sizeof(double) * (size_t)n);
            return 1;
        }
    }
    return 0;
}

int dop853_integrate_inside(Dop853 *I, OdeRhs f, void *ctx, double t0, double *y_io, double t1, OdeOutside outside,
                            void *outside_ctx, double *t_event, char *why, size_t why_size) {
    int n = I->n;
    double y[DOP853_MAX_N], fy[DOP853_MAX_N], y0[DOP853_MAX_N], f0[DOP853_MAX_N];
    memcpy(y, y_io, sizeof(double) * (size_t)n);
    double t = t0;
    long taken = 0;
    f(t, y, fy, ctx);
    I->evaluations++;
    if (!I->has_h) {
        I->h = initial_step(I, f, ctx, t, y, fy, t1 - t);
        I->has_h = 1;
    }
    while (t < t1) {
        if (I->max_steps > 0 && taken >= I->max_steps) {
            char g1[FMT_G_SIZE], g2[FMT_G_SIZE];
            text_set(why, why_size, "%ld internal steps from t = %s s did not reach t = %s s (max_internal_steps = "
                     "%ld): the motion needs smaller steps than that at this tolerance", taken, fmt_g(g1, t0, 9),
                     fmt_g(g2, t1, 9), I->max_steps);
            return -1;
        }
        double proposed = I->h;
        double h = fmin(proposed, I->max_step);
        int last = h >= t1 - t;
        if (last) h = t1 - t;
        double h_used, h_next;
        memcpy(y0, y, sizeof(double) * (size_t)n);
        memcpy(f0, fy, sizeof(double) * (size_t)n);
        if (advance(I, f, ctx, t, y, fy, h, &h_used, &h_next, why, why_size) != 0) return -1;
        taken++;
        if (outside && left_region(I, f, ctx, t, y0, f0, y, fy, h_used, outside, outside_ctx, t_event, y_io)) return 1;
        int rejected = h_used < h;
        last = last && !rejected;               /* a rejected last step falls short of t1: go on */
        t = last ? t1 : t + h_used;
        h = h_used;
        /* a step shortened to land on t1 leaves the controller's proposal for the next call */
        I->h = (last && h < proposed && !rejected) ? fmax(h_next, proposed) : h_next;
    }
    memcpy(y_io, y, sizeof(double) * (size_t)n);
    return 0;
}

int dop853_integrate(Dop853 *I, OdeRhs f, void *ctx, double t0, double *y_io, double t1, char *why, size_t why_size) {
    double unused;
    return dop853_integrate_inside(I, f, ctx, t0, y_io, t1, NULL, NULL, &unused, why, why_size);
}
