/* radau.h: three-stage Radau IIA for one stiff state, the twin of physics/integrators.py (Radau5Scalar),
 * step for step and bit for bit (its coefficients in radau_tableau.h, written from the Python module's). */
#ifndef COULOMBFMU_RADAU_H
#define COULOMBFMU_RADAU_H

#include <stddef.h>

typedef double (*ScalarRhs)(double y, void *ctx);

typedef struct {
    double rtol, atol, newton_tol;
    int has_h;
    double h;
    long steps, evaluations;
    long max_steps;            /* accepted steps one radau_integrate may take; 0: no limit */
    /* Hairer's FACCON (RADAU5): the last converged Newton's contraction rate / (1 - rate), raised to 0.8 at each
     * use; with it a step whose first correction is already below the tolerance converges at once */
    int has_faccon;
    double faccon;
} Radau5Scalar;

void radau_init(Radau5Scalar *R, double rtol, double atol);

/* y(span) of y' = f(y) from y(0) = *y, in place; 0, or -1 with the reason in why (also more than max_steps) */
int radau_integrate(Radau5Scalar *R, ScalarRhs f, void *ctx, double *y, double span, char *why, size_t why_size);

#endif
