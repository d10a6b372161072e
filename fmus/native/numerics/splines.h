/* splines.h: the interpolating bicubic spline (not-a-knot) of gridded data; the twin of
 * physics/splines.py, bit for bit (the function scipy's RectBivariateSpline(s=0) computes). */
#ifndef COULOMBFMU_SPLINES_H
#define COULOMBFMU_SPLINES_H

typedef struct {
    int nx, ny;
    double *x, *y;             /* nx, ny grid values (owned) */
    double *cells;             /* (nx - 1)(ny - 1) cells of 16 coefficients A[k][l] */
} BicubicSpline;

/* from z[i * ny + j] on x[i] times y[j] (at least 4 x 4 points); 0, or -1 when out of memory */
int bicubic_spline_build(BicubicSpline *s, const double *x, int nx, const double *y, int ny, const double *z);

void bicubic_spline_free(BicubicSpline *s);

/* f, f_x, f_y, f_xx, f_xy, f_yy at (xq, yq) */
void bicubic_spline_evaluate(const BicubicSpline *s, double xq, double yq, double out[6]);

#endif
