/* roots.h: Brent's bracketing root finder, the twin of coulombfmu.physics.roots.brent_root. */
#ifndef COULOMBFMU_ROOTS_H
#define COULOMBFMU_ROOTS_H

typedef double (*RootFunction)(double x, void *data);

/* A root of f in [a, b] (f(a), f(b) of opposite signs or one of them zero) to xtol + rtol |x|,
 * Brent's method in Charles Harris' formulation (inverse quadratic extrapolation or bisection).
 * *ok is 0 when the bracket is invalid or iterations run out (the last estimate is returned). */
double brent_root(RootFunction f, void *data, double a, double b, double xtol, double rtol, int max_iter, int *ok);

#endif
