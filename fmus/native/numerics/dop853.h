/* dop853.h: the embedded Runge-Kutta of the FMUs, Dormand-Prince 8(5,3) with the step size carried from
 * one communication step to the next; the twin of physics/integrators.py (Dop853), step for step and bit
 * for bit: the same tableau (dop853_tableau.h, written by `coulombfmu build` from the Python module's),
 * the same sums in the same order, the same step control (Hairer, Norsett & Wanner, Solving ODEs I,
 * §II.5, §II.10; safety 0.9, factors 0.2-10, exponent -1/8). */
#ifndef COULOMBFMU_DOP853_H
#define COULOMBFMU_DOP853_H

#include <stddef.h>

#define DOP853_MAX_N 8

/* dy/dt at (t, y); ctx is the caller's */
typedef void (*OdeRhs)(double t, const double *y, double *dydt, void *ctx);

/* plain data: an instance's integrator is part of its FMU state */
typedef struct {
    int n;
    double rtol;
    double atol[DOP853_MAX_N];
    double max_step;
    int has_h;                 /* 0 until the first call chose a starting step */
    double h;                  /* the step the controller proposes next */
    long steps, evaluations;   /* accepted steps and right-hand sides (for benchmarks) */
    long max_steps;            /* accepted steps one dop853_integrate may take; 0: no limit */
} Dop853;

void dop853_init(Dop853 *I, int n, double rtol, const double *atol);

/* NULL if an integrator from outside (a deserialized FMU state) can go on: n as the model sets it up,
 * positive finite tolerances, and a positive finite proposed step; else what is wrong */
const char *dop853_problem(const Dop853 *I, int n);

/* y(t1) of y' = f(t, y) from y(t0) = y, in place; 0 on success, else -1 with the reason in why
 * (the step size fell below what double precision resolves, a derivative is not finite, or more than
 * max_steps steps) and y as given */
int dop853_integrate(Dop853 *I, OdeRhs f, void *ctx, double t0, double *y, double t1, char *why, size_t why_size);

/* 1 where y is outside the region the equations hold in (inside a body's surface) */
typedef int (*OdeOutside)(const double *y, void *ctx);

/* dop853_integrate that checks `outside` after every accepted step: 1 if the solution left the region,
 * with *t_event the first time outside (bisected to 2^-40 of the step that left it, each trial point an
 * RK step from that step's start) and y the state there; 0 and -1 as dop853_integrate. The Python twin:
 * physics/integrators.py Dop853.integrate(outside=...). */
int dop853_integrate_inside(Dop853 *I, OdeRhs f, void *ctx, double t0, double *y, double t1, OdeOutside outside,
                            void *outside_ctx, double *t_event, char *why, size_t why_size);

#endif
