/* splines.c: see splines.h; each function mirrors its namesake in physics/splines.py. */
#include "numerics/numerics.h"

#include <stdlib.h>
#include <string.h>

#include "numerics/splines.h"

/* the cubic of each interval (a, b, c, d per interval, 4 (n - 1) values) of the not-a-knot spline of y on x */
static int not_a_knot(const double *x, const double *y, int n, double *coef) {
    double *h = malloc(sizeof(double) * (size_t)n * 6), *delta = h + n, *lo = delta + n, *di = lo + n, *up = di + n,
           *rhs = up + n;
    double *M = malloc(sizeof(double) * (size_t)n);
    if (!h || !M) {
        free(h);
        free(M);
        return -1;
    }
    for (int i = 0; i < n - 1; i++) {
        h[i] = x[i + 1] - x[i];
        delta[i] = (y[i + 1] - y[i]) / h[i];
    }
    for (int k = 0; k < n; k++) lo[k] = di[k] = up[k] = rhs[k] = 0.0;
    for (int k = 1; k < n - 1; k++) {
        lo[k] = h[k - 1];
        di[k] = 2.0 * (h[k - 1] + h[k]);
        up[k] = h[k];
        rhs[k] = 6.0 * (delta[k] - delta[k - 1]);
    }
    double a = h[0], b = h[1];
    di[1] = (a + b) * (a + 2.0 * b);
    up[1] = b * b - a * a;
    rhs[1] = rhs[1] * b;
    a = h[n - 3];
    b = h[n - 2];
    lo[n - 2] = a * a - b * b;
    di[n - 2] = (a + b) * (2.0 * a + b);
    rhs[n - 2] = rhs[n - 2] * a;
    for (int k = 2; k < n - 1; k++) {
        double w = lo[k] / di[k - 1];
        di[k] = di[k] - w * up[k - 1];
        rhs[k] = rhs[k] - w * rhs[k - 1];
    }
    M[n - 2] = rhs[n - 2] / di[n - 2];
    for (int k = n - 3; k > 0; k--) M[k] = (rhs[k] - up[k] * M[k + 1]) / di[k];
    M[0] = ((h[0] + h[1]) * M[1] - h[0] * M[2]) / h[1];
    M[n - 1] = ((h[n - 3] + h[n - 2]) * M[n - 2] - h[n - 2] * M[n - 3]) / h[n - 3];
    for (int i = 0; i < n - 1; i++) {
        coef[4 * i] = y[i];
        coef[4 * i + 1] = delta[i] - h[i] * (2.0 * M[i] + M[i + 1]) / 6.0;
        coef[4 * i + 2] = M[i] / 2.0;
        coef[4 * i + 3] = (M[i + 1] - M[i]) / (6.0 * h[i]);
    }
    free(h);
    free(M);
    return 0;
}

void bicubic_spline_free(BicubicSpline *s) {
    free(s->x);
    free(s->y);
    free(s->cells);
    memset(s, 0, sizeof *s);
}

int bicubic_spline_build(BicubicSpline *s, const double *x, int nx, const double *y, int ny, const double *z) {
    memset(s, 0, sizeof *s);
    s->nx = nx;
    s->ny = ny;
    s->x = malloc(sizeof(double) * (size_t)nx);
    s->y = malloc(sizeof(double) * (size_t)ny);
    s->cells = malloc(sizeof(double) * 16 * (size_t)(nx - 1) * (size_t)(ny - 1));
    double *columns = malloc(sizeof(double) * 4 * (size_t)(nx - 1) * (size_t)ny);   /* [j][i][k] */
    double *data = malloc(sizeof(double) * (size_t)(nx > ny ? nx : ny));
    double *along_y = malloc(sizeof(double) * 4 * 4 * (size_t)(ny - 1));           /* [k][j][l] */
    int ok = s->x && s->y && s->cells && columns && data && along_y;
    if (ok) {
        memcpy(s->x, x, sizeof(double) * (size_t)nx);
        memcpy(s->y, y, sizeof(double) * (size_t)ny);
        for (int j = 0; ok && j < ny; j++) {
            for (int i = 0; i < nx; i++) data[i] = z[(size_t)i * ny + j];
            ok = not_a_knot(s->x, data, nx, columns + (size_t)j * 4 * (nx - 1)) == 0;
        }
        for (int i = 0; ok && i < nx - 1; i++) {
            for (int k = 0; ok && k < 4; k++) {
                for (int j = 0; j < ny; j++) data[j] = columns[(size_t)j * 4 * (nx - 1) + 4 * i + k];
                ok = not_a_knot(s->y, data, ny, along_y + (size_t)k * 4 * (ny - 1)) == 0;
            }
            for (int j = 0; ok && j < ny - 1; j++)
                for (int k = 0; k < 4; k++)
                    for (int l = 0; l < 4; l++)
                        s->cells[((size_t)i * (ny - 1) + j) * 16 + 4 * k + l] = along_y[(size_t)k * 4 * (ny - 1) + 4 * j + l];
        }
    }
    free(columns);
    free(data);
    free(along_y);
    if (!ok) bicubic_spline_free(s);
    return ok ? 0 : -1;
}

/* the largest i with grid[i] <= v, within [0, n - 2] */
static int interval(const double *grid, int n, double v) {
    int lo = 0, hi = n - 2;
    while (lo < hi) {
        int mid = (lo + hi + 1) / 2;
        if (grid[mid] <= v) lo = mid;
        else hi = mid - 1;
    }
    return lo;
}

void bicubic_spline_evaluate(const BicubicSpline *s, double xq, double yq, double out[6]) {
    int i = interval(s->x, s->nx, xq), j = interval(s->y, s->ny, yq);
    const double *A = s->cells + ((size_t)i * (s->ny - 1) + j) * 16;
    double t = xq - s->x[i], u = yq - s->y[j];
    double pt[4] = {1.0, t, t * t, t * t * t}, dt[4] = {0.0, 1.0, 2.0 * t, 3.0 * t * t}, ddt[4] = {0.0, 0.0, 2.0, 6.0 * t};
    double ps[4] = {1.0, u, u * u, u * u * u}, ds[4] = {0.0, 1.0, 2.0 * u, 3.0 * u * u}, dds[4] = {0.0, 0.0, 2.0, 6.0 * u};
    double f = 0.0, fx = 0.0, fy = 0.0, fxx = 0.0, fxy = 0.0, fyy = 0.0;
    for (int k = 0; k < 4; k++) {
        const double *row = A + 4 * k;
        double g = row[0] * ps[0] + row[1] * ps[1] + row[2] * ps[2] + row[3] * ps[3];
        double gs = row[0] * ds[0] + row[1] * ds[1] + row[2] * ds[2] + row[3] * ds[3];
        double gss = row[0] * dds[0] + row[1] * dds[1] + row[2] * dds[2] + row[3] * dds[3];
        f += pt[k] * g;
        fx += dt[k] * g;
        fxx += ddt[k] * g;
        fy += pt[k] * gs;
        fxy += dt[k] * gs;
        fyy += pt[k] * gss;
    }
    out[0] = f;
    out[1] = fx;
    out[2] = fy;
    out[3] = fxx;
    out[4] = fxy;
    out[5] = fyy;
}
